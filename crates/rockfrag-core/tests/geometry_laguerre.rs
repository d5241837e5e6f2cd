//! Laguerre (power) tessellation: closed-form cells, conservation, power inequalities,
//! no overlap, degenerate generators.
mod common;
use common::*;
use rockfrag_core::geometry::{laguerre_cells, ConvexPolyhedron};
use rockfrag_core::math::Vec3;

fn power(x: Vec3, p: Vec3, w: f64) -> f64 {
    x.distance_squared(p) - w
}

fn total_volume(cells: &[Option<ConvexPolyhedron>]) -> f64 {
    cells.iter().flatten().map(ConvexPolyhedron::volume).sum()
}

/// Volume sum, containment in the parent, power inequalities at every cell vertex, and no
/// overlap: random points belong to exactly the cells of least power (up to `tol`).
fn check_tessellation(parent: &ConvexPolyhedron, pts: &[Vec3], w: &[f64], cells: &[Option<ConvexPolyhedron>], rng: &mut TestRng) {
    assert_eq!(cells.len(), pts.len());
    let total = total_volume(cells);
    assert!(((total - parent.volume()) / parent.volume()).abs() < 1e-10, "{total} vs {}", parent.volume());
    let scale = parent.bounding_radius();
    let tol = 1e-9 * scale * scale;
    for (i, c) in cells.iter().enumerate() {
        let Some(c) = c else { continue };
        assert_valid(c, 1e-9 * scale);
        for v in c.vertices() {
            for (n, d) in parent.face_normals().iter().zip(parent.face_offsets()) {
                assert!(n.dot(*v) - d <= 1e-9 * scale, "cell {i} leaves the parent");
            }
            let own = power(*v, pts[i], w[i]);
            for j in 0..pts.len() {
                assert!(own <= power(*v, pts[j], w[j]) + tol, "cell {i} vertex violates power vs {j}");
            }
        }
    }
    let inside = |c: &ConvexPolyhedron, x: Vec3, margin: f64| {
        c.face_normals().iter().zip(c.face_offsets()).all(|(n, d)| n.dot(x) - d < margin)
    };
    let lo = parent.vertices().iter().copied().fold(Vec3::splat(f64::INFINITY), Vec3::min);
    let hi = parent.vertices().iter().copied().fold(Vec3::splat(f64::NEG_INFINITY), Vec3::max);
    let mut tested = 0;
    while tested < 300 {
        let x = lo + (hi - lo) * Vec3::new(rng.uniform(), rng.uniform(), rng.uniform());
        if !inside(parent, x, -1e-6 * scale) {
            continue;
        }
        tested += 1;
        let containing: Vec<usize> =
            (0..cells.len()).filter(|&i| cells[i].as_ref().is_some_and(|c| inside(c, x, -1e-9 * scale))).collect();
        let best = (0..pts.len()).map(|i| power(x, pts[i], w[i])).fold(f64::INFINITY, f64::min);
        assert!(containing.len() <= 1, "cells {containing:?} overlap at {x:?}");
        for &i in &containing {
            assert!(power(x, pts[i], w[i]) <= best + tol);
        }
        // A point clearly closer (in power) to one generator lies inside that cell.
        let owners: Vec<usize> = (0..pts.len()).filter(|&i| power(x, pts[i], w[i]) <= best + 1e-6 * scale * scale).collect();
        if owners.len() == 1 {
            let c = cells[owners[0]].as_ref().expect("owner cell exists");
            assert!(inside(c, x, 1e-9 * scale), "point outside its own cell");
        }
    }
}

#[test]
fn voronoi_of_a_grid_gives_equal_cubes() {
    let cube = cuboid(1.0, 1.0, 1.0);
    let pts: Vec<Vec3> = (0..27).map(|k| Vec3::new((k % 3) as f64, ((k / 3) % 3) as f64, (k / 9) as f64) / 3.0 + Vec3::splat(1.0 / 6.0)).collect();
    let cells = laguerre_cells(&cube, &pts, &[0.0; 27]).unwrap();
    for (c, p) in cells.iter().zip(&pts) {
        let c = c.as_ref().unwrap();
        assert!(close(c.volume(), 1.0 / 27.0, 1e-13));
        assert!((c.centroid() - *p).length() < 1e-13);
        assert_eq!(c.faces().len(), 6);
    }
}

#[test]
fn weights_move_the_bisector_as_in_closed_form() {
    // Two generators at x = 1/4 and 3/4: the power bisector is x = 1/2 + (w1 - w2).
    let cube = cuboid(1.0, 1.0, 1.0);
    let pts = [Vec3::new(0.25, 0.5, 0.5), Vec3::new(0.75, 0.5, 0.5)];
    let cells = laguerre_cells(&cube, &pts, &[0.1, 0.0]).unwrap();
    assert!(close(cells[0].as_ref().unwrap().volume(), 0.6, 1e-14));
    assert!(close(cells[1].as_ref().unwrap().volume(), 0.4, 1e-14));
    // A weight advantage beyond the cube's width leaves the other cell empty.
    let cells = laguerre_cells(&cube, &pts, &[0.0, 0.6]).unwrap();
    assert!(cells[0].is_none());
    assert!(close(cells[1].as_ref().unwrap().volume(), 1.0, 1e-14));
}

#[test]
fn one_generator_is_the_parent() {
    let mut rng = TestRng(1);
    let p = rng.hull(40);
    let cells = laguerre_cells(&p, &[Vec3::new(5.0, 0.0, 0.0)], &[-3.0]).unwrap();
    let c = cells[0].as_ref().unwrap();
    assert!(close(c.volume(), p.volume(), 1e-14) && c.vertices().len() == p.vertices().len());
    assert!(laguerre_cells(&p, &[], &[]).unwrap().is_empty());
}

#[test]
fn five_hundred_random_generators() {
    let mut rng = TestRng(42);
    let parent = rng.hull(40).transformed(Default::default(), Vec3::new(100.0, -50.0, 20.0));
    let c = parent.centroid();
    let pts: Vec<Vec3> = (0..500).map(|_| c + rng.vec_in(-0.8, 0.8)).collect();
    let w: Vec<f64> = (0..500).map(|_| rng.range(0.0, 0.01)).collect();
    let cells = laguerre_cells(&parent, &pts, &w).unwrap();
    assert!(cells.iter().flatten().count() > 200);
    check_tessellation(&parent, &pts, &w, &cells, &mut rng);
}

#[test]
fn coincident_generators() {
    let mut rng = TestRng(7);
    let parent = rng.hull(30);
    let mut pts: Vec<Vec3> = (0..60).map(|_| rng.vec_in(-0.5, 0.5)).collect();
    let mut w = vec![0.0; 60];
    pts[10] = pts[3]; // equal weights: the lower index keeps the cell
    pts[20] = pts[4];
    w[20] = 0.01; // larger weight wins
    pts[21] = pts[4];
    let cells = laguerre_cells(&parent, &pts, &w).unwrap();
    assert!(cells[3].is_some() && cells[10].is_none());
    assert!(cells[20].is_some() && cells[4].is_none() && cells[21].is_none());
    check_tessellation(&parent, &pts, &w, &cells, &mut rng);
    // All generators at one point.
    let same = vec![Vec3::new(0.1, 0.0, 0.0); 5];
    let cells = laguerre_cells(&parent, &same, &[0.0; 5]).unwrap();
    assert_eq!(cells.iter().flatten().count(), 1);
    assert!(close(total_volume(&cells), parent.volume(), 1e-14));
}

#[test]
fn generators_outside_the_parent_and_degenerate_layouts() {
    let mut rng = TestRng(9);
    let parent = rng.hull(30);
    let pts: Vec<Vec3> = (0..80).map(|_| rng.vec_in(-3.0, 3.0)).collect();
    let w = vec![0.0; 80];
    let cells = laguerre_cells(&parent, &pts, &w).unwrap();
    assert!(cells.iter().any(Option::is_none));
    check_tessellation(&parent, &pts, &w, &cells, &mut rng);
    // Collinear and coplanar generators: slabs and prisms.
    let line: Vec<Vec3> = (0..10).map(|k| Vec3::new(k as f64 * 0.2 - 0.9, 0.0, 0.0)).collect();
    let cells = laguerre_cells(&parent, &line, &[0.0; 10]).unwrap();
    check_tessellation(&parent, &line, &[0.0; 10], &cells, &mut rng);
    let plane: Vec<Vec3> = (0..25).map(|k| Vec3::new((k % 5) as f64 * 0.4 - 0.8, (k / 5) as f64 * 0.4 - 0.8, 0.0)).collect();
    let cells = laguerre_cells(&parent, &plane, &[0.0; 25]).unwrap();
    check_tessellation(&parent, &plane, &[0.0; 25], &cells, &mut rng);
}

#[test]
fn huge_weight_differences() {
    let mut rng = TestRng(13);
    let parent = rng.hull(30);
    let pts: Vec<Vec3> = (0..100).map(|_| rng.vec_in(-0.7, 0.7)).collect();
    let mut w: Vec<f64> = (0..100).map(|k| if k % 10 == 0 { rng.range(0.0, 1e6) } else { rng.range(-1e-8, 1e-8) }).collect();
    let cells = laguerre_cells(&parent, &pts, &w).unwrap();
    assert_eq!(cells.iter().flatten().count(), 1, "the heaviest generator takes all");
    assert!(close(total_volume(&cells), parent.volume(), 1e-12));
    // Weights spanning many magnitudes but comparable to the cell sizes².
    for (k, x) in w.iter_mut().enumerate() {
        *x = 0.05 * (k as f64 / 100.0 - 0.5) * 10f64.powi((k % 7) as i32 - 6);
    }
    let cells = laguerre_cells(&parent, &pts, &w).unwrap();
    check_tessellation(&parent, &pts, &w, &cells, &mut rng);
}

#[test]
fn bad_inputs_are_errors() {
    let c = cuboid(1.0, 1.0, 1.0);
    let e = laguerre_cells(&c, &[Vec3::ZERO; 3], &[0.0; 2]).unwrap_err();
    assert!(e.to_string().contains("3 points but 2 weights"), "{e}");
    let e = laguerre_cells(&c, &[Vec3::ZERO, Vec3::ONE], &[0.0, f64::NAN]).unwrap_err();
    assert!(e.to_string().contains("weight 1"), "{e}");
    let e = laguerre_cells(&c, &[Vec3::new(f64::INFINITY, 0.0, 0.0)], &[0.0]).unwrap_err();
    assert!(e.to_string().contains("point 0"), "{e}");
}

#[test]
fn fragments_of_fragments_and_lattice_ties() {
    use rockfrag_core::geometry::{random_rock, RockParams};
    use rockfrag_core::math::Rot3;
    let mut rng = TestRng(21);
    let rock = random_rock(1.0, 4, &RockParams::default()).unwrap();
    let r = rock.bounding_radius();
    let pts: Vec<Vec3> = (0..50).map(|_| rng.vec_in(-r, r) * 0.8).collect();
    let cells = laguerre_cells(&rock, &pts, &[0.0; 50]).unwrap();
    let mut total = 0.0;
    for cell in cells.iter().flatten() {
        let c = cell.centroid();
        let s = cell.bounding_radius();
        let sub: Vec<Vec3> = (0..10).map(|_| c + rng.vec_in(-s, s) * 0.7).collect();
        let w: Vec<f64> = (0..10).map(|_| rng.range(0.0, 0.05 * s * s)).collect();
        let parts = laguerre_cells(cell, &sub, &w).unwrap();
        check_tessellation(cell, &sub, &w, &parts, &mut rng);
        total += total_volume(&parts);
    }
    assert!(close(total, rock.volume(), 1e-11), "{total} vs {}", rock.volume());
    // A 6×6×6 lattice in a rotated cube: every Voronoi vertex is shared by 8 cells.
    let q = Rot3::from_axis_angle(Vec3::new(1.0, 1.0, 0.3).normalize(), 0.9);
    let t = Vec3::new(3.0, -2.0, 1.0);
    let cube = cuboid(1.0, 1.0, 1.0).transformed(q, t);
    let lattice: Vec<Vec3> = (0..216)
        .map(|k| q * ((Vec3::new((k % 6) as f64, ((k / 6) % 6) as f64, (k / 36) as f64) + Vec3::splat(0.5)) / 6.0) + t)
        .collect();
    let cells = laguerre_cells(&cube, &lattice, &[0.0; 216]).unwrap();
    for c in &cells {
        assert!(close(c.as_ref().unwrap().volume(), 1.0 / 216.0, 1e-11));
    }
    check_tessellation(&cube, &lattice, &[0.0; 216], &cells, &mut rng);
}

#[test]
fn cells_add_up_to_the_parents_mass_properties() {
    use rockfrag_core::geometry::{random_rock, RockParams};
    use rockfrag_core::math::Mat3;
    let mut rng = TestRng(31);
    let rock = random_rock(0.8, 2, &RockParams::default()).unwrap().translated(Vec3::new(10.0, 0.0, -3.0));
    let c = rock.centroid();
    let r = rock.bounding_radius();
    let pts: Vec<Vec3> = (0..150).map(|_| c + rng.vec_in(-r, r) * 0.8).collect();
    let w: Vec<f64> = (0..150).map(|_| rng.range(0.0, 0.01 * r * r)).collect();
    let cells = laguerre_cells(&rock, &pts, &w).unwrap();
    let (mut moment, mut inertia) = (Vec3::ZERO, Mat3::ZERO);
    for cell in cells.iter().flatten() {
        // Parallel-axis shift of each cell's inertia to the parent's centroid.
        let (v, d) = (cell.volume(), cell.centroid() - c);
        moment += d * v;
        let shift = Mat3::from_diagonal(Vec3::splat(d.length_squared())) - Mat3::from_cols(d * d.x, d * d.y, d * d.z);
        inertia += cell.inertia_unit() + shift * v;
    }
    assert!(moment.length() < 1e-12 * rock.volume() * r);
    let scale = rock.inertia_unit().abs().to_cols_array().iter().copied().fold(0.0, f64::max);
    for (a, b) in inertia.to_cols_array().iter().zip(rock.inertia_unit().to_cols_array()) {
        assert!((a - b).abs() < 1e-10 * scale, "{inertia:?} vs {:?}", rock.inertia_unit());
    }
}
