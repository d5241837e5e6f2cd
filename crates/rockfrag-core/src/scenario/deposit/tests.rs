//! The deposition's parts: random rotations, the drift speed, the sleepers' wake-up and the errors.
use super::rest::Drift;
use super::start::uniform_rotation;
use super::world::deposition_sleep;
use super::{deposit_bed, BedSpec, DepositSettings};
use crate::dynamics::sleep::UNBALANCED_WAKE;
use crate::dynamics::{BodyDesc, TimeStep, World};
use crate::geometry::{ConvexPolyhedron, RockParams};
use crate::material::Material;
use crate::math::Vec3;
use crate::rng::stream;

#[test]
fn uniform_rotations_are_unit_and_isotropic() {
    // For R uniform on SO(3), R·x is uniform on the sphere: E[R x] = 0, E[(R x)_k²] = 1/3.
    let mut rng = stream(1, "test", 0);
    let n = 20000;
    let (mut mean, mut second) = (Vec3::ZERO, Vec3::ZERO);
    for _ in 0..n {
        let q = uniform_rotation(&mut rng);
        assert!((q.length() - 1.0).abs() < 1e-12);
        let v = q * Vec3::X;
        mean += v / n as f64;
        second += v * v / n as f64;
    }
    // Standard errors: sqrt(1/(3n)) = 0.004 for the mean, ≈ 0.002 for the second moment.
    assert!(mean.abs().max_element() < 0.02, "{mean:?}");
    assert!((second - Vec3::splat(1.0 / 3.0)).abs().max_element() < 0.01, "{second:?}");
}

#[test]
fn the_drift_speed_is_the_surface_motion_over_a_complete_window() {
    // A cube in free flight at v with spin ω about a principal axis: it drifts at |v| + ω r.
    let mut world = World::new(Vec3::ZERO);
    let m = world.add_material(Material::ore()).unwrap();
    let corners: Vec<Vec3> = (0..8).map(|i| Vec3::new((i & 1) as f64 - 0.5, ((i >> 1) & 1) as f64 - 0.5, ((i >> 2) & 1) as f64 - 0.5) * 0.2).collect();
    let cube = ConvexPolyhedron::from_points(&corners).unwrap();
    let r = cube.bounding_radius();
    let (v, w) = (Vec3::new(0.003, -0.004, 0.0), 0.02);
    let desc = BodyDesc { velocity: v, angular_velocity: Vec3::new(0.0, 0.0, w), ..BodyDesc::new(cube, m, Vec3::ZERO) };
    world.add_body(desc).unwrap();
    world.set_time_step(TimeStep::Fixed(1e-5)).unwrap();
    let mut drift = Drift::new(&world);
    world.step(4000).unwrap();
    assert_eq!(drift.update(&world, &[r], 0.045), f64::INFINITY, "no window complete yet");
    world.step(1000).unwrap();
    let speed = drift.update(&world, &[r], 0.045);
    let expected = v.length() + w * r;
    assert!((speed / expected - 1.0).abs() < 1e-6, "{speed} vs {expected}");
    // A new window started: the same motion gives the same drift only once it is complete.
    world.step(3000).unwrap();
    assert_eq!(drift.update(&world, &[r], 0.045), speed);
}

/// One ore rock of 0.2 m in a 1 m box.
fn one_rock() -> BedSpec {
    BedSpec {
        count: 1,
        particle_size: 0.2,
        length: 1.0,
        width: 1.0,
        material: Material::ore(),
        wall_material: Material::steel(),
        rock: RockParams::default(),
        gravity: 9.81,
        seed: 0,
        contact_energy: crate::contact::ContactEnergy::Depth,
        periodic: false,
    }
}

#[test]
fn deposition_sleepers_wake_at_half_the_imbalance_the_hold_rejects() {
    let spec = one_rock();
    let settings = DepositSettings::default();
    // A rock off balance by f m g moves f g t²/2 in the hold: at f it moves half the limit.
    let f = deposition_sleep(&spec, &settings).unbalanced_wake;
    let moved = 0.5 * f * spec.gravity * settings.hold_time * settings.hold_time;
    assert!((moved / (settings.hold_displacement * spec.particle_size) - 0.5).abs() < 1e-12, "f = {f}");
    let no_hold = DepositSettings { hold_time: 0.0, ..settings };
    assert_eq!(deposition_sleep(&spec, &no_hold).unbalanced_wake, UNBALANCED_WAKE);
}

#[test]
fn bad_settings_and_specs_are_named() {
    let mut s = DepositSettings::default();
    assert!(s.validate().is_ok());
    s.wave_layers = 0;
    assert!(s.validate().unwrap_err().contains("wave_layers"));
    let spec = BedSpec { count: 0, ..one_rock() };
    let err = deposit_bed(&spec, &DepositSettings::default(), &mut |_| Ok(())).unwrap_err();
    assert!(err.contains("bed.count = 0"), "{err}");
}

/// The largest rock speed |v| + |ω| r reported during each stage of a deposition of `spec` up to
/// the first relax, where it is stopped.
fn peak_speeds_up_to_the_relax(spec: &BedSpec) -> Vec<(&'static str, f64)> {
    let mut peaks: Vec<(&'static str, f64)> = Vec::new();
    let stopped = deposit_bed(spec, &DepositSettings::default(), &mut |p| {
        if p.stage == "relax" {
            return Err("stopped at the relax".into());
        }
        match peaks.last_mut() {
            Some((stage, peak)) if *stage == p.stage => *peak = peak.max(p.max_speed),
            _ => peaks.push((p.stage, p.max_speed)),
        }
        Ok(())
    });
    assert_eq!(stopped.unwrap_err(), "stopped at the relax");
    peaks
}

#[test]
fn the_stiffness_ramp_starts_from_an_elastic_rest_and_leaves_the_pile_still() {
    // The settle ends at rest on elastic contacts (`stiffen::set_elastic`): made at the ramp's
    // start instead, the switch from ε = 0.38 put every contact resting on an unloading line
    // back on its loading line at once, and a 331-rock pile at rest (0.011 m/s) was at 0.98 m/s
    // 500 steps later. This 80-rock pile peaks at 0.65 m/s in the ramp with the switch at its
    // start, at 0.14 m/s ramped from an elastic rest.
    let spec = BedSpec { count: 80, length: 0.8, width: 0.8, material: Material { stiffness_scale: 1.0, ..Material::ore() }, ..one_rock() };
    let peaks = peak_speeds_up_to_the_relax(&spec);
    let stiffen = peaks.iter().filter(|(s, _)| *s == "stiffen").map(|&(_, v)| v).fold(0.0, f64::max);
    assert!(stiffen < 0.3, "peak speed in the ramp {stiffen:.3} m/s; per stage {peaks:?}");
}
