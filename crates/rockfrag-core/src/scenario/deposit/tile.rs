//! Beds larger than a pour can afford: a deposited cell repeated by mirror images across its side
//! walls, then relaxed and held like any deposition (module documentation of [`super`], 3).
//!
//! Why mirrors: the reflection of a convex polyhedron is convex ([`ConvexPolyhedron::mirrored`]),
//! and the mirror image of a cell that rested against a flat wall rests against the cell: a rock
//! pressed into the rigid wall by δ is pressed into its own image by 2δ along the wall normal,
//! and the pair's series stiffness K_p/2 (two equal rocks) gives the force K_p/2 · 2δ = K_p δ of
//! the wall contact (1/K = 1/K_p + 1/K_wall, K_wall ≫ K_p). So the tiled bed starts almost in
//! equilibrium: what is left at the seams (the overlap of two polyhedra against a wall's vertex
//! depths, friction that a wall gave and a sliding image cannot) is taken up by a relax with the
//! deposition's damping and sleeping, until at rest by the default criteria, and the bed must then
//! pass the undamped hold of a deposition. A periodic cell would avoid the seams' wall layering
//! (the rocks of the cell's wall layer lie flatter against the wall, and the seams keep that
//! order); mirror tiling needs no change to the broad and narrow phases.
use super::hold::hold;
use super::reports::{Deposit, Progress};
use super::settings::{validate_spec, BedSpec, DepositSettings};
use super::stage::StageRun;
use super::world::{build_world, read_rocks};
use crate::math::{Rot3, Vec3};
use crate::scenario::bed::{Bed, BedRock};

/// Largest number of tiles along one side.
pub const MAX_TILES: usize = 1000;

/// Tile `k` of `n` along one side of cell size `l`: whether it is a mirror image of the cell,
/// and the offset of its centre from the tiled bed's centre. Neighbours are mirror images of each
/// other across their common wall; tile n/2 is the cell itself (the centre tile when n is odd).
fn tile_along(k: usize, n: usize, l: f64) -> (bool, f64) {
    let mirrored = (k as i64 - (n / 2) as i64).rem_euclid(2) == 1;
    (mirrored, (k as f64 - 0.5 * (n as f64 - 1.0)) * l)
}

/// Rock `r` of the cell (box centred on x = y = 0) mirrored across the cell's x = 0 plane if
/// `mirror_x`, across y = 0 if `mirror_y`, then moved by `offset`. A reflection S of the world
/// frame takes R v + p to S R v + S p; S R is improper, so the body frame is mirrored too:
/// shape M v, rotation S R M with M the same reflection in the body frame, a proper rotation
/// whose quaternion is (w, x, −y, −z) for reflections across x (the rotation axis is a
/// pseudo-vector: it maps to −S a), (w, −x, y, −z) across y. Both exact: sign flips only.
fn mirrored_rock(r: &BedRock, mirror_x: bool, mirror_y: bool, offset: Vec3) -> BedRock {
    let (mut shape, mut q, mut p) = (r.shape.clone(), r.orientation, r.position);
    if mirror_x {
        shape = shape.mirrored(Vec3::X);
        q = Rot3::from_xyzw(q.x, -q.y, -q.z, q.w);
        p.x = -p.x;
    }
    if mirror_y {
        shape = shape.mirrored(Vec3::Y);
        q = Rot3::from_xyzw(-q.x, q.y, -q.z, q.w);
        p.y = -p.y;
    }
    BedRock { shape, orientation: q, position: p + offset }
}

/// The cell repeated `tiles[0]` × `tiles[1]` times by reflections across its side walls, in a
/// box `tiles[0]`·L × `tiles[1]`·W centred on x = y = 0; tile by tile (x-major), each in the
/// cell's rock order. Volumes and shapes are the cell's (mirror images of them).
pub fn mirror_tiles(cell: &Bed, tiles: [usize; 2]) -> Bed {
    let [nx, ny] = tiles;
    let mut rocks = Vec::with_capacity(cell.rocks.len() * nx * ny);
    for i in 0..nx {
        let (mirror_x, x) = tile_along(i, nx, cell.length);
        for j in 0..ny {
            let (mirror_y, y) = tile_along(j, ny, cell.width);
            rocks.extend(cell.rocks.iter().map(|r| mirrored_rock(r, mirror_x, mirror_y, Vec3::new(x, y, 0.0))));
        }
    }
    Bed { length: cell.length * nx as f64, width: cell.width * ny as f64, particle_size: cell.particle_size, rocks }
}

/// The spec of the tiled bed: the cell's, `tiles` times as long, as wide and as many rocks.
pub fn tiled_spec(cell: &BedSpec, tiles: [usize; 2]) -> BedSpec {
    let [nx, ny] = tiles;
    BedSpec { count: cell.count * nx * ny, length: cell.length * nx as f64, width: cell.width * ny as f64, ..cell.clone() }
}

/// Rocks whose centroid lies farther than this many particle sizes from every seam are held
/// fixed in the relax: there they rest as they did in the cell, and the seams settle against
/// them. A rock touching its image across a seam has its centroid within its bounding radius
/// (≈ 0.6 d) of the seam. Asleep instead of fixed (`World::start_asleep`), they do not stay so:
/// loaded without tangential springs, every awake rock is out of balance by a fair part of its
/// weight, and with the deposition's waking (≈ 1 % of the weight) the seams' settling woke the
/// whole bed within 100 steps (measured: 30 of 41 275 rocks asleep after 100 steps).
const SEAM_ZONE: f64 = 1.0;

/// Horizontal distance from `x` to the nearest seam (a wall between two tiles) of the tiled bed;
/// infinite for a single tile.
fn seam_distance(x: Vec3, cell: &Bed, tiles: [usize; 2]) -> f64 {
    let along = |x: f64, n: usize, l: f64| (1..n).map(|k| (x - (k as f64 - 0.5 * n as f64) * l).abs()).fold(f64::INFINITY, f64::min);
    along(x.x, tiles[0], cell.length).min(along(x.y, tiles[1], cell.width))
}

/// Tile the deposited bed `cell` of `cell_spec` (see the module documentation) and settle it:
/// a relax of the seams (the deposition's damping and sleeping, until at rest; the rocks away
/// from the seams held fixed, [`SEAM_ZONE`]), then the holds of a deposition (every rock free;
/// the relax after a failed hold again of the seams alone: a relax of the whole bed would cost
/// what depositing it whole costs).
/// The stage reports are those two stages' (and of the holds retried). Same inputs ->
/// bit-identical bed on any number of threads.
pub fn tile_bed(cell_spec: &BedSpec, cell: &Bed, tiles: [usize; 2], settings: &DepositSettings, progress: Progress) -> Result<Deposit, String> {
    for (k, n) in tiles.iter().enumerate() {
        if !(1..=MAX_TILES).contains(n) {
            return Err(format!("bed.tile = [{}, {}] is not allowed: tile {} of it = {n}; each must be a whole number in [1, {MAX_TILES}]", tiles[0], tiles[1], ["along x", "along y"][k]));
        }
    }
    if cell_spec.periodic {
        return Err("bed.tile of a periodic cell: it is tiled by translation (rockfrag.bed), not by mirror images".into());
    }
    let spec = tiled_spec(cell_spec, tiles);
    validate_spec(&spec)?;
    settings.validate()?;
    let mut rocks = mirror_tiles(cell, tiles).rocks;
    let radii: Vec<f64> = rocks.iter().map(|r| r.shape.bounding_radius()).collect();
    let wall_height = 2.0 * cell.height().max(spec.particle_size);
    let (mut stages, mut steps) = (Vec::new(), 0u64);
    let mut world = build_world(&spec, 1.0, true, wall_height, &rocks, settings)?;
    let inland: Vec<usize> = (0..rocks.len()).filter(|&k| seam_distance(rocks[k].position, cell, tiles) > SEAM_ZONE * spec.particle_size).collect();
    let ids: Vec<u64> = inland.iter().map(|&k| world.body_ids()[k]).collect();
    world.set_fixed_many(&ids, true).map_err(|e| e.to_string())?;
    let mut stage = StageRun { world: &mut world, radii: &radii, g: spec.gravity, stiffness: spec.material.stiffness_scale, steps: &mut steps };
    stages.push(stage.relax(&spec, settings, progress)?);
    rocks = read_rocks(&world)?;
    let held = hold(&spec, settings, wall_height, &radii, &mut rocks, &mut stages, &mut steps, progress, &inland)?;
    let bed = Bed { length: spec.length, width: spec.width, particle_size: spec.particle_size, rocks };
    Ok(Deposit { bed, stages, held })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{random_rock, ConvexPolyhedron, RockParams};
    use crate::rng::stream;
    use rand::RngExt;

    /// Whether `shape` (body frame) is the mirror image of `cell` across the body planes given,
    /// vertex by vertex to `tol` (m).
    fn is_mirror_image(shape: &ConvexPolyhedron, cell: &ConvexPolyhedron, mirror_x: bool, mirror_y: bool, tol: f64) -> bool {
        let flip = Vec3::new(if mirror_x { -1.0 } else { 1.0 }, if mirror_y { -1.0 } else { 1.0 }, 1.0);
        shape.vertices().len() == cell.vertices().len() && shape.vertices().iter().zip(cell.vertices()).all(|(a, b)| a.distance(*b * flip) <= tol)
    }

    /// A few random rocks at random poses in a 1 m × 0.8 m cell.
    fn cell() -> Bed {
        let mut rng = stream(3, "test", 0);
        let rocks = (0..6)
            .map(|k| {
                let shape = random_rock(0.2, k, &RockParams::default()).unwrap();
                let axis = Vec3::new(rng.random::<f64>() - 0.5, 0.3, 1.0).normalize();
                let orientation = Rot3::from_axis_angle(axis, 0.7 * k as f64 + 0.2);
                let position = Vec3::new(0.15 * k as f64 - 0.4, 0.3 - 0.1 * k as f64, 0.1 + 0.05 * k as f64);
                BedRock { shape, position, orientation }
            })
            .collect();
        Bed { length: 1.0, width: 0.8, particle_size: 0.2, rocks }
    }

    #[test]
    fn each_tile_is_the_cell_reflected_across_the_walls_it_shares_with_its_neighbours() {
        let cell = cell();
        let tiles = [3, 2];
        let tiled = mirror_tiles(&cell, tiles);
        assert_eq!((tiled.length, tiled.width, tiled.rocks.len()), (3.0, 1.6, 36));
        let n = cell.rocks.len();
        for i in 0..3 {
            let (mx, x) = tile_along(i, 3, 1.0);
            for j in 0..2 {
                let (my, y) = tile_along(j, 2, 0.8);
                for (k, rock) in cell.rocks.iter().enumerate() {
                    let image = &tiled.rocks[(i * 2 + j) * n + k];
                    // World vertices: those of the cell rock reflected across the tile's walls.
                    let expected: Vec<Vec3> = rock.world_shape().vertices().iter().map(|v| Vec3::new(if mx { -v.x } else { v.x } + x, if my { -v.y } else { v.y } + y, v.z)).collect();
                    for (a, b) in image.world_shape().vertices().iter().zip(&expected) {
                        assert!(a.distance(*b) < 1e-14, "tile ({i}, {j}) rock {k}: {a:?} vs {b:?}");
                    }
                    assert!((image.orientation.length() - 1.0).abs() < 1e-15);
                    assert!(is_mirror_image(&image.shape, &rock.shape, mx, my, 0.0));
                    let (v0, v1) = (rock.shape.volume(), image.shape.volume());
                    assert!((v1 / v0 - 1.0).abs() < 1e-13, "volume {v1} vs {v0}");
                    let (m0, m1) = (rock.shape.principal_inertia().0, image.shape.principal_inertia().0);
                    assert!((m1 - m0).abs().max_element() < 1e-12 * m0.max_element(), "{m1:?} vs {m0:?}");
                }
            }
        }
        // The middle tile along x (odd count) is the cell itself, unmoved; the two tiles along y
        // meet at y = 0, mirror images of each other.
        assert_eq!(tile_along(1, 3, 1.0), (false, 0.0));
        assert_eq!((tile_along(0, 2, 0.8), tile_along(1, 2, 0.8)), ((true, -0.4), (false, 0.4)));
    }

    #[test]
    fn the_seams_lie_between_the_tiles() {
        let cell = cell();
        // 3 tiles of 1 m along x: seams at x = ±0.5; 2 of 0.8 m along y: a seam at y = 0.
        assert!((seam_distance(Vec3::new(0.1, 0.3, 1.0), &cell, [3, 2]) - 0.3).abs() < 1e-15);
        assert!((seam_distance(Vec3::new(-0.45, 0.7, 0.0), &cell, [3, 2]) - 0.05).abs() < 1e-15);
        assert_eq!(seam_distance(Vec3::new(0.1, 0.3, 1.0), &cell, [1, 1]), f64::INFINITY);
    }

    #[test]
    fn bad_tile_counts_are_named() {
        let cell = cell();
        let spec = BedSpec {
            count: 6,
            particle_size: 0.2,
            length: 1.0,
            width: 0.8,
            material: crate::material::Material::ore(),
            wall_material: crate::material::Material::steel(),
            rock: RockParams::default(),
            gravity: 9.81,
            seed: 0,
            contact_energy: crate::contact::ContactEnergy::Depth,
            periodic: false,
        };
        let err = tile_bed(&spec, &cell, [2, 0], &DepositSettings::default(), &mut |_| Ok(())).unwrap_err();
        assert!(err.contains("bed.tile = [2, 0]") && err.contains("along y"), "{err}");
    }
}
