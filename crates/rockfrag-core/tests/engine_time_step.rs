//! The time step: automatic from the stability bound, a fixed step above it is refused.
mod engine_common;
use engine_common::*;
use rockfrag_core::dynamics::{EngineError, TimeStep};
use rockfrag_core::math::Vec3;

#[test]
fn fixed_step_above_the_bound_is_refused_with_its_values() {
    let mut w = awake_world(Vec3::new(0.0, 0.0, -9.81));
    let m = w.add_material(material(0.38, 0.59, 1.0)).unwrap();
    w.add_box(2.0, 2.0, 2.0, m);
    w.add_body(body(cuboid(0.2, 0.2, 0.2), m, Vec3::new(0.0, 0.0, 0.5), Vec3::ZERO)).unwrap();
    let bound = w.dt_bound();
    // Cube of 0.2 m, ore: m = 23.44 kg, K_p = 52e9 · 0.2481 m, K_nl = K_p / 2, K_nu = K_nl / 0.38², times 2 for multi-vertex faces.
    let size = (6.0 * 0.008 / std::f64::consts::PI).cbrt();
    let expected = (2930.0 * 0.008 / (2.0 * 52e9 * size / 2.0 / 0.38f64.powi(2))).sqrt();
    println!("stability bound {bound:.4e} s (expected {expected:.4e}), auto dt {:.4e} s", w.dt());
    assert!((bound / expected - 1.0).abs() < 1e-9);
    assert!((w.dt() - 0.15 * bound).abs() < 1e-15);
    let err = w.set_time_step(TimeStep::Fixed(2.0 * bound)).unwrap_err();
    let msg = err.to_string();
    println!("{msg}");
    assert!(matches!(err, EngineError::TimeStepTooLarge { .. }) && msg.contains("dt") && msg.contains(&format!("{:e}", 2.0 * bound)));
    w.set_time_step(TimeStep::Fixed(0.5 * bound)).unwrap();
    assert_eq!(w.dt(), 0.5 * bound);
    // A body added later that lowers the bound makes the fixed step fail at the next step.
    let small = w.add_body(body(cuboid(0.01, 0.01, 0.01), m, Vec3::new(0.5, 0.5, 0.5), Vec3::ZERO)).unwrap();
    assert!(matches!(w.step_once(), Err(EngineError::TimeStepTooLarge { .. })));
    w.remove_body(small).unwrap();
    w.step_once().unwrap();
}

#[test]
fn bad_inputs_name_the_parameter() {
    let mut w = awake_world(Vec3::ZERO);
    let err = w.add_material(material(1.5, 0.5, 1.0)).unwrap_err().to_string();
    assert!(err.contains("restitution") && err.contains("1.5"), "{err}");
    let err = w.add_body(body(cuboid(1.0, 1.0, 1.0), 3, Vec3::ZERO, Vec3::ZERO)).unwrap_err().to_string();
    assert!(err.contains("material = 3"), "{err}");
    let m = w.add_material(material(0.5, 0.5, 1.0)).unwrap();
    w.add_plane(Vec3::ZERO, Vec3::ZERO, m);
    let err = w.step_once().unwrap_err().to_string();
    assert!(err.contains("plane.normal"), "{err}");
    let err = w.set_time_step(TimeStep::Fixed(-1.0)).unwrap_err().to_string();
    assert!(err.contains("dt = -1"), "{err}");
    assert!(w.remove_body(42).unwrap_err().to_string().contains("42"));
}

#[test]
fn an_exploding_body_stops_the_run_with_its_speed() {
    // 9000 m/s passes the check (limit 1e4 m/s); 2e4 m/s fails it at the next step, naming the
    // quantity, the body and its value, and the run keeps its state for the caller.
    let mut w = awake_world(Vec3::ZERO);
    let m = w.add_material(material(0.38, 0.59, 1.0)).unwrap();
    let slow = w.add_body(body(cuboid(0.2, 0.2, 0.2), m, Vec3::ZERO, Vec3::new(9000.0, 0.0, 0.0))).unwrap();
    w.step_once().unwrap();
    let fast = w.add_body(body(cuboid(0.2, 0.2, 0.2), m, Vec3::new(0.0, 5.0, 0.0), Vec3::new(0.0, 0.0, -2e4))).unwrap();
    let err = w.step_once().unwrap_err();
    println!("{err}");
    assert!(matches!(err, EngineError::Unstable { quantity: "speed", body, value, .. } if body == fast && (value - 2e4).abs() < 1e-9), "{err:?}");
    assert_ne!(slow, fast);
}
