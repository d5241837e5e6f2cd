//! Validation 2: a box on an incline (gravity tilted by θ) sticks for tan θ < μ and slides
//! with a = g (sin θ − μ cos θ) above.
mod engine_common;
use engine_common::*;
use rockfrag_core::contact::{ClipNarrowPhase, ContactEnergy};
use rockfrag_core::dynamics::{BodyDesc, TimeStep, World};
use rockfrag_core::math::{Rot3, Vec3};

const G: f64 = 9.81;
const MU: f64 = 0.59;

/// Down-slope displacement at 0.1 s and 0.3 s of a 0.4 × 0.4 × 0.2 box, and its acceleration in
/// between, with the deposition's contact damping ratio `zeta` (0: off).
fn slide(theta_deg: f64, zeta: f64) -> (f64, f64, f64) {
    let theta = theta_deg.to_radians();
    let mut w = awake_world(Vec3::new(G * theta.sin(), 0.0, -G * theta.cos()));
    let m = w.add_material(material(0.38, MU, 0.01)).unwrap();
    w.add_plane(Vec3::ZERO, Vec3::Z, m);
    // Start at the static overlap of the loading line, F = m g cos θ.
    let shape = cuboid(0.4, 0.4, 0.2);
    let mass = 2930.0 * 0.032;
    let k = 0.5 * 0.01 * 52e9 * (6.0 * 0.032 / std::f64::consts::PI).cbrt();
    // A flat face of four vertices: δ = 4^(1/8) d and F = K_nl δ 4^(1/8) (smooth maximum).
    let overlap = mass * G * theta.cos() / (k * 2f64.sqrt());
    w.add_body(body(shape, m, Vec3::new(0.0, 0.0, 0.1 - overlap), Vec3::ZERO)).unwrap();
    w.set_contact_damping(zeta);
    measure(&mut w, 0)
}

/// Down-slope displacement of body `i` at 0.1 s and 0.3 s, and its acceleration in between
/// (after the start-up transient), at the time step 0.15 √(m/K).
fn measure(w: &mut World, i: usize) -> (f64, f64, f64) {
    w.set_time_step(TimeStep::Auto { safety: 0.15 }).unwrap();
    let steps = |t: f64| (t / w.dt()).round() as usize;
    let (n1, n2) = (steps(0.1), steps(0.3));
    w.step(n1).unwrap();
    let (x1, v1, t1) = (w.positions()[i].x, w.velocities()[i].x, w.time());
    w.step(n2 - n1).unwrap();
    let (x2, v2, t2) = (w.positions()[i].x, w.velocities()[i].x, w.time());
    (x1, x2, (v2 - v1) / (t2 - t1))
}

/// Run `slide_at` at each θ (degrees) of `thetas`: below atan μ the box must not move between
/// 0.1 and 0.3 s (after the start-up transient of the tangential spring, from zero to
/// m g sin θ), above it slide at g (sin θ − μ cos θ) within 2 %.
fn onset(label: &str, thetas: &[f64], slide_at: impl Fn(f64) -> (f64, f64, f64)) {
    let critical = MU.atan().to_degrees();
    for &theta in thetas {
        let (x1, x2, a) = slide_at(theta);
        let expected = G * (theta.to_radians().sin() - MU * theta.to_radians().cos());
        println!("{label}, θ = {theta:.2}° (atan μ = {critical:.2}°): displacement at 0.1 s {x1:.3e} m, at 0.3 s {x2:.3e} m, a = {a:.4} m/s², g(sin θ − μ cos θ) = {expected:.4}");
        if theta < critical {
            assert!((x2 - x1).abs() < 1e-5, "{label}: must stick at {theta}°: moved {} m between 0.1 and 0.3 s", x2 - x1);
        } else {
            assert!(x2 > 1e-3, "{label}: must slide at {theta}°");
            assert!((a / expected - 1.0).abs() < 0.02, "{label} at {theta}°: a = {a} vs {expected}");
        }
    }
}

#[test]
fn sticks_below_and_slides_above_atan_mu() {
    let critical = MU.atan().to_degrees();
    onset("on the wall", &[critical - 1.0, critical + 1.0, 40.0, 50.0], |theta| slide(theta, 0.0));
}


/// The deposition's contact damping acts along the normal only: it damps a contact's vibration
/// but does not brake a rock sliding into its place (a tangential dashpot η = 2 ζ √(m K) would
/// hold this box to a creep of m g (sin θ − μ cos θ) / η ≈ 2 mm/s).
#[test]
fn contact_damping_leaves_the_sliding_acceleration() {
    let theta = 40.0f64;
    let (_, x2, a) = slide(theta, 0.3);
    let expected = G * (theta.to_radians().sin() - MU * theta.to_radians().cos());
    println!("θ = {theta}°, ζ = 0.3: displacement at 0.3 s {x2:.3e} m, a = {a:.4} m/s², g(sin θ − μ cos θ) = {expected:.4}");
    assert!((a / expected - 1.0).abs() < 0.02, "a = {a} vs {expected}");
}

/// Down-slope displacement at 0.1 s and 0.3 s and acceleration (as `slide`) of the box on a
/// fixed 2 × 2 × 0.4 m block instead of the wall (a polyhedron pair, its contact formed by
/// `energy`), started at the static overlap, or `drop` (m) above the block if positive.
fn slide_on_a_block(theta_deg: f64, energy: ContactEnergy, drop: f64) -> (f64, f64, f64) {
    let theta = theta_deg.to_radians();
    let mut w = awake_world(Vec3::new(G * theta.sin(), 0.0, -G * theta.cos()));
    w.set_narrow_phase(Box::new(ClipNarrowPhase { energy }));
    let m = w.add_material(material(0.38, MU, 0.01)).unwrap();
    w.add_body(BodyDesc { fixed: true, orientation: Rot3::IDENTITY, ..body(cuboid(2.0, 2.0, 0.4), m, Vec3::new(0.0, 0.0, -0.2), Vec3::ZERO) }).unwrap();
    // Series springs of the box (size 0.394 m) and the block (1.451 m): K = f_s E L each.
    let size = |v: f64| (6.0 * v / std::f64::consts::PI).cbrt();
    let (k_box, k_block) = (0.01 * 52e9 * size(0.032), 0.01 * 52e9 * size(1.6));
    let k = 1.0 / (1.0 / k_box + 1.0 / k_block);
    // Smooth: four equally deep vertices, h = 4^(1/8) d and F = K h 4^(1/8) = √2 K d.
    // Volume: the overlap's thickness is d, F = K d.
    let stiffer = if energy == ContactEnergy::Smooth { 2f64.sqrt() } else { 1.0 };
    let overlap = if drop > 0.0 { -drop } else { 2930.0 * 0.032 * G * theta.cos() / (k * stiffer) };
    w.add_body(body(cuboid(0.4, 0.4, 0.2), m, Vec3::new(0.0, 0.0, 0.1 - overlap), Vec3::ZERO)).unwrap();
    measure(&mut w, 1)
}

/// The smooth energy on a polyhedron pair, from the static overlap. With the depth's energy the
/// box creeps down at θ = atan μ − 1° (0.05 m/s), and after a drop of 1 µm instead of the
/// static start both energies, and the wall, let it creep at 10° already (bench/RESULTS.md).
#[test]
fn a_box_on_a_block_sticks_below_and_slides_above_atan_mu_with_the_smooth_energy() {
    let critical = MU.atan().to_degrees();
    onset("on a block (Smooth)", &[critical - 1.0, critical + 1.0, 40.0], |theta| slide_on_a_block(theta, ContactEnergy::Smooth, 0.0));
}

/// The overlap-volume energy on the same pair, after a drop of 1 µm onto the block (4 mm/s):
/// it sticks on a slope of 10° and of atan μ − 1° and slides above atan μ at g (sin θ − μ cos θ).
/// (Started at the static overlap instead, it creeps at atan μ − 1°: 6e-4 m in 0.1–0.3 s,
/// slowing to 2e-4 m/s at 1 s; bench/RESULTS.md.)
#[test]
fn a_box_dropped_on_a_block_sticks_below_and_slides_above_atan_mu_with_the_volume_energy() {
    let critical = MU.atan().to_degrees();
    onset("on a block, dropped 1 µm (Volume)", &[10.0, critical - 1.0, critical + 1.0, 40.0], |theta| slide_on_a_block(theta, ContactEnergy::Volume, 1e-6));
}

/// A 0.2 m cube resting face down on a fixed block (`Volume`), set spinning about the vertical
/// at `spin` rad/s and run undamped for `duration` s: (time, ω_z) every 0.5 ms, the angle it
/// turns through after `settled` s of it (the largest from its pose then), and its total
/// energy's change as a fraction of the spin's kinetic energy.
fn spin_on_a_block(spin: f64, duration: f64, settled: f64) -> (Vec<(f64, f64)>, f64, f64) {
    let mut w = awake_world(Vec3::new(0.0, 0.0, -G));
    let m = w.add_material(material(0.38, MU, 0.01)).unwrap();
    w.set_narrow_phase(Box::new(ClipNarrowPhase { energy: ContactEnergy::Volume }));
    w.add_body(BodyDesc { fixed: true, ..body(cuboid(1.0, 1.0, 0.4), m, Vec3::new(0.0, 0.0, -0.2), Vec3::ZERO) }).unwrap();
    let id = w.add_body(body(cuboid(0.2, 0.2, 0.2), m, Vec3::new(0.0, 0.0, 0.1 + 1e-6), Vec3::ZERO)).unwrap();
    w.set_numerical_damping(10.0);
    w.step((1.0 / w.dt()) as usize).unwrap();
    w.set_numerical_damping(0.0);
    w.set_angular_velocity(id, Vec3::new(0.0, 0.0, spin)).unwrap();
    let i = w.body_index(id).unwrap();
    let (start, e0) = (w.time(), w.energy().total());
    let kinetic = 0.5 * w.masses()[i] * 0.2 * 0.2 / 6.0 * spin * spin;
    let every = (5e-4 / w.dt()).round() as usize;
    let (mut trace, mut pose, mut turned) = (vec![], None, 0.0f64);
    while w.time() < start + duration {
        w.step(every).unwrap();
        trace.push((w.time() - start, w.angular_velocities()[i].z));
        let q = w.orientations()[i];
        if w.time() - start >= settled {
            let at: Rot3 = *pose.get_or_insert(q);
            turned = turned.max(q.angle_between(at));
        }
    }
    (trace, turned, (w.energy().total() - e0).abs() / kinetic)
}

/// Validation 2b (`Volume`, issue #13): a cube spinning on a face slows at M / I_z and then
/// sticks. Full slip under a uniform pressure over the s × s face gives M = μ m g s
/// (√2 + ln(1 + √2)) / 6 = 0.3826 μ m g s (the mean distance from the centre of a square);
/// the twisting spring's disc of the same polar moment, (2/3) μ m g a with a = s/√3, gives
/// 0.3849 (0.6 % more), so the deceleration must be within 1 % of the square's. Once stopped
/// it only rings on the twisting spring (by at most M_c / K_r ≈ 3e-5 rad), and the energy books
/// (the slip booked as friction) balance to 1e-4 of the spin's kinetic energy.
#[test]
fn a_spinning_cube_slows_at_the_twisting_friction_and_sticks() {
    let (trace, turned, de) = spin_on_a_block(3.0, 0.2, 0.1);
    let (s, i_per_m) = (0.2, 0.2 * 0.2 / 6.0);
    let expected = MU * G * s * (2f64.sqrt() + (1.0 + 2f64.sqrt()).ln()) / 6.0 / i_per_m;
    // The slope of ω_z over 0.25 .. 0.75 of the spin (least squares).
    let fit: Vec<(f64, f64)> = trace.iter().copied().filter(|&(_, w)| w > 0.75 && w < 2.25).collect();
    let n = fit.len() as f64;
    let (mt, mw) = (fit.iter().map(|p| p.0).sum::<f64>() / n, fit.iter().map(|p| p.1).sum::<f64>() / n);
    let slope = fit.iter().map(|p| (p.0 - mt) * (p.1 - mw)).sum::<f64>() / fit.iter().map(|p| (p.0 - mt).powi(2)).sum::<f64>();
    println!("spinning cube (Volume): dω/dt = {slope:.3} rad/s² over {} samples, the square's −{expected:.3} ({:+.2} %); turned {turned:.2e} rad from 0.1 s to 0.2 s; |ΔE| {de:.2e} of the spin's kinetic energy", fit.len(), 100.0 * (-slope / expected - 1.0));
    assert!(fit.len() > 20 && (-slope / expected - 1.0).abs() < 0.01, "dω/dt {slope} against −{expected}");
    assert!(turned < 1e-4, "still turning: {turned} rad");
    assert!(de < 1e-4, "energy books off by {de} of the spin's kinetic energy");
}
