//! Sleeping: a settled pile falls asleep, and an impact wakes the bodies it reaches.
//!
//! Not yet shown: that sleeping keeps a resting bed's forces. A damped-then-free pile keeps a
//! residual ringing of a few mm/s (Walton–Braun has no damping below δ_max, and the rock–rock
//! contact is not exactly conservative), and its awake contact forces swing by ~30 % of the
//! weights (measured: mean 0.29, largest 1.44 weights between the sleeping and awake runs), so
//! the sleeping pile freezes a snapshot of that ringing rather than the mean forces.
mod engine_common;
use engine_common::*;
use rockfrag_core::dynamics::sleep::UNBALANCED_WAKE;
use rockfrag_core::dynamics::{BodyDesc, SleepSettings, WakeBy, World};
use rockfrag_core::math::Vec3;

const ROCKS: usize = 20;
const RESTING: SleepSettings = SleepSettings { enabled: true, speed: 2e-2, duration: 0.02, wake_speed: 0.2, unbalanced_wake: UNBALANCED_WAKE, wake_by: WakeBy::Force };

/// The box and its ROCKS rocks of 0.1 m in a 3 x 3 lattice of layers, not yet stepped; the
/// rocks' material has restitution `restitution` (μ = 0.59).
fn poured_pile(restitution: f64) -> World {
    let mut w = awake_world(Vec3::new(0.0, 0.0, -9.81));
    let m = w.add_material(material(restitution, 0.59, 1e-4)).unwrap();
    w.add_box(0.35, 0.35, 2.0, m);
    for k in 0..ROCKS {
        let (i, j, l) = (k % 3, (k / 3) % 3, k / 9);
        let position = Vec3::new(-0.11 + 0.11 * i as f64, -0.11 + 0.11 * j as f64, 0.07 + 0.12 * l as f64);
        w.add_body(BodyDesc { orientation: random_orientation(k as u64), ..body(random_rock(k as u64, 0.1), m, position, Vec3::ZERO) }).unwrap();
    }
    w
}

/// 20 rocks dropped into a 0.35 m box and settled for 2.5 s with deposition damping
/// (c = 5 /s), then damping off; sleeping off.
fn settled_pile() -> World {
    let mut w = poured_pile(0.38);
    w.set_numerical_damping(5.0);
    w.step((2.5 / w.dt()) as usize).unwrap();
    w.set_numerical_damping(0.0);
    w
}

#[test]
fn an_impact_wakes_the_pile() {
    let mut w = settled_pile();
    w.set_sleep(RESTING);
    w.step((0.1 / w.dt()) as usize).unwrap();
    let before = w.asleep_flags().iter().filter(|&&a| a).count();
    let frozen = w.contacts().len();
    let m = w.body_materials()[0];
    let top = w.positions().iter().fold(0.0f64, |z, p| z.max(p.z));
    w.add_body(body(random_rock(99, 0.15), m, Vec3::new(0.0, 0.0, top + 0.2), Vec3::new(0.0, 0.0, -3.0))).unwrap();
    w.step((0.1 / w.dt()) as usize).unwrap();
    let after = w.asleep_flags().iter().filter(|&&a| a).count();
    println!("asleep before the impact {before}/{ROCKS}, 0.1 s after {after}/{}", ROCKS + 1);
    assert!(before >= ROCKS - 2 && after < before - 5 && frozen > ROCKS, "{frozen} frozen contacts");
}

/// Cube A rests on cube B on the floor, both asleep (judged by `wake_by`); B is removed after
/// 10 steps: (A's fall over the next 0.1 s, free fall ½ g t² over those 0.1 s).
fn fall_of_a_sleeper_losing_its_support(wake_by: WakeBy) -> (f64, f64) {
    let mut w = World::new(Vec3::new(0.0, 0.0, -9.81));
    w.set_sleep(SleepSettings { wake_by, ..SleepSettings::default() });
    let m = w.add_material(material(0.38, 0.59, 1e-3)).unwrap();
    w.add_box(2.0, 2.0, 2.0, m);
    let b = w.add_body(body(cuboid(0.2, 0.2, 0.2), m, Vec3::new(0.0, 0.0, 0.1), Vec3::ZERO)).unwrap();
    let a = w.add_body(body(cuboid(0.2, 0.2, 0.2), m, Vec3::new(0.0, 0.0, 0.3), Vec3::ZERO)).unwrap();
    w.set_numerical_damping(50.0);
    w.step((0.5 / w.dt()) as usize).unwrap();
    w.set_numerical_damping(0.0);
    w.set_asleep(a, true).unwrap();
    w.set_asleep(b, true).unwrap();
    w.step(10).unwrap();
    let ia = w.body_index(a).unwrap();
    assert!(w.asleep_flags()[ia], "a resting sleeper stays asleep while its support is there");
    let z0 = w.positions()[ia].z;
    w.remove_body(b).unwrap();
    let steps = (0.1 / w.dt()).round() as usize;
    w.step(steps).unwrap();
    let ia = w.body_index(a).unwrap();
    assert!(!w.asleep_flags()[ia], "{wake_by:?}: the sleeper woke");
    (z0 - w.positions()[ia].z, 0.5 * 9.81 * (steps as f64 * w.dt()).powi(2))
}

#[test]
fn a_sleeper_whose_support_goes_away_wakes_and_falls() {
    // A's only contact is gone, its forces no longer balance its weight, so it must wake and
    // fall freely (½ g t²) instead of hanging in the air until something fast touches it.
    let (fallen, expected) = fall_of_a_sleeper_losing_its_support(WakeBy::Force);
    println!("force: fallen {fallen:.6} m, free fall {expected:.6} m");
    assert!((fallen - expected).abs() < 0.02 * expected, "fallen {fallen}, expected {expected}");
    // Judged by the impulse, it hangs until g t reaches the wake speed (t_w = v_w / g, 1.02 ms),
    // then falls freely: ½ g (t − t_w)² to within a step or two of that delay.
    let (fallen, expected) = fall_of_a_sleeper_losing_its_support(WakeBy::Impulse);
    let t_w = SleepSettings::default().wake_speed / 9.81;
    let delayed = 0.5 * 9.81 * ((2.0 * expected / 9.81).sqrt() - t_w).powi(2);
    println!("impulse: fallen {fallen:.6} m, free fall {expected:.6} m, after a delay of {t_w:.5} s {delayed:.6} m");
    assert!((fallen - delayed).abs() < 2e-3 * delayed && expected - fallen > 0.015 * expected, "fallen {fallen}, delayed {delayed}");
}

/// Cube A asleep on a frictionless floor, cube B sliding into it at `speed`: whether A is
/// awake 0.05 s later, and B's speed then.
fn tap(wake_by: WakeBy, speed: f64) -> (bool, f64) {
    let mut w = World::new(Vec3::new(0.0, 0.0, -9.81));
    w.set_sleep(SleepSettings { wake_by, ..SleepSettings::default() });
    let m = w.add_material(material(0.38, 0.0, 0.1)).unwrap();
    w.add_box(2.0, 2.0, 2.0, m);
    let a = w.add_body(body(cuboid(0.2, 0.2, 0.2), m, Vec3::new(0.0, 0.0, 0.1), Vec3::ZERO)).unwrap();
    w.step((0.05 / w.dt()) as usize).unwrap();
    w.set_asleep(a, true).unwrap();
    let b = w.add_body(body(cuboid(0.2, 0.2, 0.2), m, Vec3::new(-0.2002, 0.0, w.positions()[0].z), Vec3::new(speed, 0.0, 0.0))).unwrap();
    w.step((0.05 / w.dt()) as usize).unwrap();
    let (ia, ib) = (w.body_index(a).unwrap(), w.body_index(b).unwrap());
    (!w.asleep_flags()[ia], w.velocities()[ib].x)
}

#[test]
fn a_slow_tap_wakes_a_sleeper_by_its_force_not_by_its_impulse() {
    // B (21.6 kg) at 5 mm/s, below the wake speed (1 cm/s), bounces off A: a peak force of
    // ~v·sqrt(K m/2) ≈ 500 N, five times the half weight of the force criterion, but an impulse
    // (1 + ε) m v ≈ 0.15 N s, below m·v_w = 0.22 N s. A faster tap (9 mm/s: 0.27 N s) wakes A
    // by its impulse too.
    let slow = 5e-3;
    let (woken_force, _) = tap(WakeBy::Force, slow);
    let (woken_impulse, rebound) = tap(WakeBy::Impulse, slow);
    let (woken_faster, _) = tap(WakeBy::Impulse, 9e-3);
    println!("slow tap: woken by force {woken_force}, by impulse {woken_impulse} (B rebounds at {rebound:.2e} m/s); 9 mm/s: {woken_faster}");
    assert!(woken_force && !woken_impulse && woken_faster);
    assert!(rebound < -0.2 * slow, "B bounced off the sleeper as off a wall: {rebound}");
}

/// The pile settled elastically (ε = 1, damped by a deposition's contact damping), as a
/// deposition ends: its forces are those of the loading line, F = K δ, which a fresh world
/// rebuilds from the overlaps (with ε < 1 a settled contact sits on its unloading line, far below
/// K δ). Then stopped: every velocity zero.
fn settled_elastic_pile() -> World {
    let mut pile = poured_pile(1.0);
    pile.set_numerical_damping(5.0);
    pile.set_contact_damping(0.3);
    pile.step((2.5 / pile.dt()) as usize).unwrap();
    pile.set_numerical_damping(0.0);
    pile.set_contact_damping(0.0);
    for id in pile.body_ids().to_vec() {
        pile.set_velocity(id, Vec3::ZERO).unwrap();
        pile.set_angular_velocity(id, Vec3::ZERO).unwrap();
    }
    pile
}

/// `pile` loaded in a fresh world as a bed file is (shapes and poses), with its contacts'
/// tangential springs if `history`, started asleep if `asleep`; the world, its rock material and
/// the rocks' ids.
fn loaded(pile: &World, history: bool, asleep: bool) -> (World, usize, Vec<u64>) {
    let mut w = World::new(Vec3::new(0.0, 0.0, -9.81));
    let m = w.add_material(pile.materials()[0].clone()).unwrap();
    w.add_box(0.35, 0.35, 2.0, m);
    let ids: Vec<u64> = (0..ROCKS)
        .map(|k| {
            let id = pile.body_ids()[k];
            let desc = BodyDesc { orientation: pile.orientations()[k], ..body(pile.shape(id).unwrap().clone(), m, pile.positions()[k], Vec3::ZERO) };
            w.add_body(desc).unwrap()
        })
        .collect();
    if history {
        let saved = pile.contact_history(pile.body_ids(), 0);
        assert_eq!(w.restore_contact_history(&ids, 0, &saved).unwrap(), saved.len(), "every kept contact touches again");
    }
    if asleep {
        w.start_asleep(&ids).unwrap();
    }
    (w, m, ids)
}

/// Largest surface speed |v| + |ω| r of the first ROCKS bodies (m/s), r the half size.
fn max_speed(w: &World) -> f64 {
    (0..ROCKS).map(|i| w.velocities()[i].length() + w.angular_velocities()[i].length() * 0.5 * w.sizes()[i]).fold(0.0, f64::max)
}

/// A settled pile loaded in a fresh world without its contact history and started asleep sleeps
/// on with the forces of its overlaps: none moves while nothing touches it, though its fresh
/// contacts (no tangential springs) leave rocks out of balance by a fair part of their weight; a
/// rock dropped on it wakes those it reaches. Loaded awake, the same pile rings on those contacts
/// and stays awake.
#[test]
fn a_pile_loaded_asleep_sleeps_on_with_its_forces_until_an_impact_wakes_it() {
    let pile = settled_elastic_pile();
    let (mut w, m, _) = loaded(&pile, false, true);
    let g = 9.81;
    let unbalanced: Vec<f64> = (0..ROCKS).map(|i| (w.contact_forces()[i] + w.masses()[i] * Vec3::new(0.0, 0.0, -g)).length() / (w.masses()[i] * g)).collect();
    println!("imbalance of the loaded rocks, in weights: {unbalanced:.3?}");
    assert!(unbalanced.iter().any(|&f| f > UNBALANCED_WAKE), "the loaded pile is out of balance without its tangential springs");
    let start = w.positions().to_vec();
    w.step((0.05 / w.dt()) as usize).unwrap();
    assert!(w.asleep_flags().iter().all(|&a| a) && w.positions() == &start[..], "nothing touched the pile: it sleeps on, unmoved");
    assert!(w.contacts().len() > ROCKS, "the sleepers' contacts keep their forces");
    let (mut awake, _, _) = loaded(&pile, false, false);
    awake.step((0.05 / awake.dt()) as usize).unwrap();
    let ringing = awake.asleep_flags().iter().filter(|&&a| !a).count();
    println!("loaded awake: {ringing}/{ROCKS} still awake after 0.05 s");
    assert!(ringing > ROCKS / 2);
    let top = w.positions().iter().fold(0.0f64, |z, p| z.max(p.z));
    w.add_body(body(random_rock(99, 0.15), m, Vec3::new(0.0, 0.0, top + 0.2), Vec3::new(0.0, 0.0, -3.0))).unwrap();
    w.step((0.1 / w.dt()) as usize).unwrap();
    let after = w.asleep_flags()[..ROCKS].iter().filter(|&&a| a).count();
    println!("asleep 0.1 s after a rock fell on the pile: {after}/{ROCKS}");
    assert!(after < ROCKS - 5);
}

/// Loaded with its contacts' tangential springs (`World::contact_history`), a stopped pile
/// restarts where it stopped: stepped undamped beside the pile itself it stays with it to
/// round-off (the shapes are re-centred on loading), its rocks in balance and still; loaded
/// without the springs it is out of balance and moves.
#[test]
fn a_pile_loaded_with_its_contact_history_restarts_where_it_stopped() {
    let mut pile = settled_elastic_pile();
    pile.set_sleep(SleepSettings { enabled: false, ..pile.sleep_settings() });
    let (mut kept, _, _) = loaded(&pile, true, false);
    let (mut fresh, _, _) = loaded(&pile, false, false);
    let g = Vec3::new(0.0, 0.0, -9.81);
    let imbalance = |w: &World| (0..ROCKS).map(|i| (w.contact_forces()[i] + w.masses()[i] * g).length() / (w.masses()[i] * 9.81)).fold(0.0, f64::max);
    println!("largest imbalance (weights): pile {:.3e}, loaded with history {:.3e}, without {:.3e}", imbalance(&pile), imbalance(&kept), imbalance(&fresh));
    for w in [&mut kept, &mut fresh] {
        w.set_sleep(SleepSettings { enabled: false, ..w.sleep_settings() });
    }
    let steps = (0.05 / pile.dt()) as usize;
    let (mut apart_kept, mut apart_fresh, mut speed_kept, mut speed_fresh) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for _ in 0..steps / 50 {
        for w in [&mut pile, &mut kept, &mut fresh] {
            w.step(50).unwrap();
        }
        let apart = |w: &World| (0..ROCKS).map(|i| w.positions()[i].distance(pile.positions()[i])).fold(0.0, f64::max);
        (apart_kept, apart_fresh) = (apart_kept.max(apart(&kept)), apart_fresh.max(apart(&fresh)));
        (speed_kept, speed_fresh) = (speed_kept.max(max_speed(&kept)), speed_fresh.max(max_speed(&fresh)));
    }
    println!("over 0.05 s undamped: farthest from the pile {apart_kept:.3e} m with history, {apart_fresh:.3e} m without; fastest {speed_kept:.3e} vs {speed_fresh:.3e} m/s");
    assert!(imbalance(&kept) < 1e-6 + imbalance(&pile) * 1.001 && imbalance(&fresh) > 0.1);
    assert!(apart_kept < 1e-9 && apart_fresh > 1e3 * apart_kept.max(1e-12), "{apart_kept} vs {apart_fresh}");
    assert!(speed_fresh > 10.0 * speed_kept.max(1e-9), "{speed_kept} vs {speed_fresh}");
}

#[test]
fn a_contact_history_that_names_no_body_of_the_list_is_refused() {
    let pile = settled_elastic_pile();
    let saved = pile.contact_history(pile.body_ids(), 0);
    let (mut w, _, ids) = loaded(&pile, false, false);
    let err = w.restore_contact_history(&ids[..ROCKS - 1], 0, &saved).unwrap_err().to_string();
    assert!(err.contains("contact history body"), "{err}");
    let err = w.restore_contact_history(&ids, 3, &saved).unwrap_err().to_string();
    assert!(err.contains("contact history wall"), "{err}");
}
