//! The fragmenter (spec §4): exact conservation at breakage, no overlaps, and fragment
//! statistics that follow the progeny curve.
use rockfrag_core::breakage::{fragment, target_sizes, CellRules, FinesPolicy, Fragmentation, ProgenyCurve};
use rockfrag_core::geometry::{random_rock, ConvexPolyhedron, RockParams};
use rockfrag_core::material::BreakageParams;
use rockfrag_core::math::Vec3;
use rockfrag_core::rng;

/// A random rock of the spec's default shape (§2), size `size`, away from the origin.
fn parent(seed: u64, size: f64) -> ConvexPolyhedron {
    random_rock(size, seed, &RockParams::default()).unwrap().translated(Vec3::new(1.0, -2.0, 3.0))
}

/// The lowest vertex: where a block resting on a floor is loaded.
fn lowest_vertex(p: &ConvexPolyhedron) -> Vec3 {
    *p.vertices().iter().min_by(|a, b| a.z.total_cmp(&b.z)).unwrap()
}

fn break_once(seed: u64, t10: f64, fines: FinesPolicy) -> (ConvexPolyhedron, ProgenyCurve, Fragmentation, f64) {
    let p = parent(seed, 0.1);
    let curve = ProgenyCurve::new(t10, p.size(), &BreakageParams::ore()).unwrap();
    let min_size = 0.05 * p.size();
    let mut r = rng::stream(seed, "fragments", 0);
    let targets = target_sizes(&curve, p.volume(), min_size, &mut r);
    let (v, w) = (Vec3::new(0.3, -1.2, -4.0), Vec3::new(5.0, -2.0, 9.0));
    let f = fragment(&p, v, w, lowest_vertex(&p), &targets, min_size, fines, CellRules::default(), &mut r).unwrap();
    (p, curve, f, targets.fines_fraction)
}

/// Volume of the intersection of two convex polyhedra (clip one by the other's planes).
fn overlap(a: &ConvexPolyhedron, b: &ConvexPolyhedron) -> f64 {
    let mut cur = Some(a.clone());
    for (n, &o) in b.face_normals().iter().zip(b.face_offsets()) {
        cur = cur.and_then(|c| c.clip(*n, o));
    }
    cur.map_or(0.0, |c| c.volume())
}

#[test]
fn conservation_and_no_overlap() {
    let density = 2930.0;
    for seed in 0..5 {
        let (p, _, f, _) = break_once(seed, 0.3, FinesPolicy::Absorb);
        let (v, w) = (Vec3::new(0.3, -1.2, -4.0), Vec3::new(5.0, -2.0, 9.0));
        let n = f.fragments.len();
        assert!(n > 10, "seed {seed}: only {n} fragments");
        let vol: f64 = f.fragments.iter().map(|x| x.shape.volume()).sum();
        assert!((vol / p.volume() - 1.0).abs() < 1e-12, "volume {vol} vs {}", p.volume());
        let mass: f64 = f.fragments.iter().map(|x| density * x.shape.volume()).sum();
        assert!((mass / (density * p.volume()) - 1.0).abs() < 1e-12);
        let m = density * p.volume();
        let momentum: Vec3 = f.fragments.iter().map(|x| density * x.shape.volume() * x.velocity).sum();
        assert!((momentum - m * v).length() < 1e-10 * (m * v).length(), "{momentum:?}");
        // Angular momentum about the origin: orbital + spin of every fragment.
        let l_frag: Vec3 = f
            .fragments
            .iter()
            .map(|x| {
                let mk = density * x.shape.volume();
                mk * x.shape.centroid().cross(x.velocity) + x.shape.inertia(density) * x.angular_velocity
            })
            .sum();
        let l_parent = m * p.centroid().cross(v) + p.inertia(density) * w;
        assert!((l_frag - l_parent).length() < 1e-10 * l_parent.length(), "{l_frag:?} vs {l_parent:?}");
        // No fragment overlaps another by more than round-off.
        let mut worst = 0.0f64;
        for i in 0..n {
            for j in i + 1..n {
                let (a, b) = (&f.fragments[i].shape, &f.fragments[j].shape);
                if a.centroid().distance(b.centroid()) < a.bounding_radius() + b.bounding_radius() {
                    worst = worst.max(overlap(a, b));
                }
            }
        }
        assert!(worst < 1e-12 * p.volume(), "seed {seed}: overlap {worst:e}");
        assert!(f.fragments.iter().all(|x| x.shape.size() >= 0.05 * p.size()));
    }
}

/// Spearman rank correlation of two samples (no ties expected).
fn spearman(a: &[f64], b: &[f64]) -> f64 {
    let rank = |x: &[f64]| {
        let mut idx: Vec<usize> = (0..x.len()).collect();
        idx.sort_by(|&i, &j| x[i].total_cmp(&x[j]));
        let mut r = vec![0.0; x.len()];
        idx.iter().enumerate().for_each(|(k, &i)| r[i] = k as f64);
        r
    };
    let (ra, rb) = (rank(a), rank(b));
    let n = a.len() as f64;
    let mean = (n - 1.0) / 2.0;
    let cov: f64 = ra.iter().zip(&rb).map(|(x, y)| (x - mean) * (y - mean)).sum();
    let var: f64 = ra.iter().map(|x| (x - mean).powi(2)).sum();
    cov / var
}

#[test]
fn fragment_statistics_follow_the_progeny_curve() {
    let runs = 200;
    let t10 = 0.1;
    let (mut t10_m, mut t4_m, mut t2_m, mut rho_m, mut count) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let mut curve_t = (0.0, 0.0);
    for seed in 0..runs {
        let (p, curve, f, fines) = break_once(100 + seed, t10, FinesPolicy::Book);
        let d = p.size();
        let v = p.volume();
        let passing = |limit: f64| {
            fines + f.fragments.iter().filter(|x| x.shape.size() < limit).map(|x| x.shape.volume() / v).sum::<f64>()
        };
        t10_m += passing(d / 10.0) / runs as f64;
        t4_m += passing(d / 4.0) / runs as f64;
        t2_m += passing(d / 2.0) / runs as f64;
        curve_t = (curve.passing(d / 4.0), curve.passing(d / 2.0));
        let c = lowest_vertex(&p);
        let sizes: Vec<f64> = f.fragments.iter().map(|x| x.shape.size()).collect();
        let dist: Vec<f64> = f.fragments.iter().map(|x| x.shape.centroid().distance(c)).collect();
        if sizes.len() > 2 { rho_m += spearman(&sizes, &dist) / runs as f64; }
        count += f.fragments.len() as f64 / runs as f64;
    }
    eprintln!(
        "200 breakages at t10 = {t10}: measured t10 {t10_m:.4}, t4 {t4_m:.4} (curve {:.4}), t2 {t2_m:.4} (curve {:.4}), \
         mean Spearman(size, distance) {rho_m:.3}, mean fragments {count:.1}",
        curve_t.0, curve_t.1
    );
    assert!((t10_m - t10).abs() <= 0.05);
    assert!((t4_m - curve_t.0).abs() <= 0.08);
    assert!((t2_m - curve_t.1).abs() <= 0.08);
    assert!(rho_m > 0.5, "rank correlation {rho_m}");
}
