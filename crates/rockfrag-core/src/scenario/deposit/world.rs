//! The deposition's world: the box, the rocks, the materials and the sleeping it runs with.
use super::settings::{BedSpec, DepositSettings};
use crate::contact::ClipNarrowPhase;
use crate::dynamics::sleep::UNBALANCED_WAKE;
use crate::dynamics::{BodyDesc, SleepSettings, TimeStep, World};
use crate::material::Material;
use crate::math::Vec3;
use crate::scenario::bed::BedRock;

/// Material indices in a deposition world.
pub(super) const ROCK_MATERIAL: usize = 0;
pub(super) const WALL_MATERIAL: usize = 1;

/// A world with the box and the rocks, the spec's contact energy, both materials' stiffness
/// scales multiplied by `soften` and, if `elastic`, their restitution set to 1.
pub(super) fn build_world(
    spec: &BedSpec,
    soften: f64,
    elastic: bool,
    wall_height: f64,
    rocks: &[BedRock],
    settings: &DepositSettings,
) -> Result<World, String> {
    let mut world = World::new(Vec3::new(0.0, 0.0, -spec.gravity));
    world.set_narrow_phase(Box::new(ClipNarrowPhase { energy: spec.contact_energy }));
    let stage_material = |m: &Material| Material {
        stiffness_scale: m.stiffness_scale * soften,
        restitution: if elastic { 1.0 } else { m.restitution },
        ..m.clone()
    };
    for m in [&spec.material, &spec.wall_material] {
        world.add_material(stage_material(m)).map_err(|e| e.to_string())?;
    }
    if spec.periodic {
        world.add_plane(Vec3::ZERO, Vec3::Z, WALL_MATERIAL);
        world.set_periodic(Some([spec.length, spec.width])).map_err(|e| e.to_string())?;
    } else {
        world.add_box(spec.length, spec.width, wall_height, WALL_MATERIAL);
    }
    world.set_sleep(deposition_sleep(spec, settings));
    for r in rocks {
        add_rock(&mut world, r)?;
    }
    world.set_time_step(TimeStep::Auto { safety: settings.time_step_safety }).map_err(|e| e.to_string())?;
    Ok(world)
}

/// The engine's sleeping with sleepers woken at half the imbalance the hold rejects: a rock
/// pushed off balance by f·m g moves f g t²/2 in the hold, so f = `hold_displacement`·d /
/// (g·`hold_time`²) is half of what fails it (≈ 0.01 with the defaults, against the engine's
/// [`UNBALANCED_WAKE`] = 0.5, at which a sleeper leaning on its neighbours stays asleep and the
/// bed passes for at rest until the hold wakes it).
pub(super) fn deposition_sleep(spec: &BedSpec, settings: &DepositSettings) -> SleepSettings {
    let f = settings.hold_displacement * spec.particle_size / (spec.gravity * settings.hold_time * settings.hold_time);
    SleepSettings { unbalanced_wake: f.min(UNBALANCED_WAKE), ..SleepSettings::default() }
}

/// Add bed rock `r`, at rest, of the rock material.
pub(super) fn add_rock(world: &mut World, r: &BedRock) -> Result<(), String> {
    let desc = BodyDesc { orientation: r.orientation, ..BodyDesc::new(r.shape.clone(), ROCK_MATERIAL, r.position) };
    world.add_body(desc).map(|_| ()).map_err(|e| e.to_string())
}

/// The rocks' shapes and poses as the world holds them, in insertion order; in a periodic world
/// each centroid wrapped into the cell [−L_x/2, L_x/2) × [−L_y/2, L_y/2) (the box's place).
pub(super) fn read_rocks(world: &World) -> Result<Vec<BedRock>, String> {
    let (positions, orientations) = (world.positions(), world.orientations());
    let place = |p: Vec3| match world.periodic() {
        Some(cell) => {
            let half = 0.5 * Vec3::new(cell.lengths[0], cell.lengths[1], 0.0);
            cell.wrap(p + half) - half
        }
        None => p,
    };
    world
        .body_ids()
        .iter()
        .map(|&id| {
            let (Some(k), Some(shape)) = (world.body_index(id), world.shape(id)) else {
                return Err(format!("bed deposition: body {id} vanished from the world"));
            };
            Ok(BedRock { shape: shape.clone(), position: place(positions[k]), orientation: orientations[k] })
        })
        .collect()
}
