//! The deposition's temporary contact damping (`World::set_contact_damping`): a linear spring
//! with a viscous dashpot that never pulls rebounds with the closed-form restitution of
//! Schwager & Pöschel (2007, Phys. Rev. E 75, 051304): with β = ζ ω₀ and ω = ω₀ √(1 − ζ²),
//! the contact ends when K δ + η δ' = 0, at ω t = π − atan(2βω/(ω² − β²)), and ε = exp(−β t).
mod engine_common;
use engine_common::*;
use rockfrag_core::dynamics::TimeStep;
use rockfrag_core::math::Vec3;

/// ε of the linear spring-dashpot without attraction, damping ratio ζ < 1/√2.
fn restitution(zeta: f64) -> f64 {
    let root = (1.0 - zeta * zeta).sqrt();
    (-(zeta / root) * (std::f64::consts::PI - (2.0 * zeta * root / (1.0 - 2.0 * zeta * zeta)).atan())).exp()
}

/// Separation speed over approach speed of two elastic frictionless cubes meeting face-on.
fn head_on(zeta: f64, speed: f64) -> (f64, f64) {
    let mut w = awake_world(Vec3::ZERO);
    let m = w.add_material(material(1.0, 0.0, 0.01)).unwrap();
    let a = w.add_body(body(cuboid(0.2, 0.2, 0.2), m, Vec3::new(-0.1 - 1e-4, 0.0, 0.0), Vec3::new(0.5 * speed, 0.0, 0.0))).unwrap();
    let b = w.add_body(body(cuboid(0.2, 0.2, 0.2), m, Vec3::new(0.1 + 1e-4, 0.0, 0.0), Vec3::new(-0.5 * speed, 0.0, 0.0))).unwrap();
    w.set_contact_damping(zeta);
    // The dashpot uses the mid-step velocity (first order in ω dt): at a tenth of the default
    // step the rebound is within 1 % of the closed form (2 % at ζ = 0.2 at the default step).
    w.set_time_step(TimeStep::Auto { safety: 0.02 }).unwrap();
    let before = w.energy().total();
    run_through_contact(&mut w, 200_000);
    let (ia, ib) = (w.body_index(a).unwrap(), w.body_index(b).unwrap());
    let ratio = (w.velocities()[ib].x - w.velocities()[ia].x) / speed;
    let e = w.energy();
    (ratio, (e.total() - before).abs() / before)
}

#[test]
fn rebound_follows_the_spring_dashpot_restitution_and_the_energy_is_booked() {
    for zeta in [0.05, 0.2, 0.5] {
        for speed in [1.0, 5.0] {
            let (ratio, drift) = head_on(zeta, speed);
            let expected = restitution(zeta);
            println!("ζ = {zeta}, v = {speed} m/s: rebound {ratio:.5}, closed form {expected:.5} ({:+.3} %), energy total drift {drift:.1e}", 100.0 * (ratio / expected - 1.0));
            assert!((ratio / expected - 1.0).abs() < 0.01, "ζ {zeta}: {ratio} vs {expected}");
            // Booked as F·v·dt with the mid-step velocity, first order in dt (ζ = 0.2: 2.3e-2 of
            // the total at the default step, 2.7e-3 at this one); without the booking the total
            // would drop by 1 − ε² (26 % at ζ = 0.05, 67 % at 0.2).
            assert!(drift < 1e-2, "the damping's dissipation is booked: drift {drift}");
        }
    }
}
