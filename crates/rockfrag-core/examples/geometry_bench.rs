//! Geometry benchmark: prints wall-clock figures, asserts nothing.
//!
//! `cargo run --release -p rockfrag-core --example geometry_bench` (single-threaded by
//! default: RAYON_NUM_THREADS=1 is set unless given).
use rockfrag_core::geometry::{fibonacci_sphere, laguerre_cells, random_rock, ConvexPolyhedron, RockParams};
use rockfrag_core::math::Vec3;
use rockfrag_core::rng::stream;
use rand::RngExt;
use std::time::Instant;

/// Median wall time (s) of `f` over enough repetitions to fill about 0.3 s (at least 3).
fn time<T>(mut f: impl FnMut() -> T) -> f64 {
    let mut samples = Vec::new();
    let start = Instant::now();
    while samples.len() < 3 || (start.elapsed().as_secs_f64() < 0.3 && samples.len() < 1000) {
        let t = Instant::now();
        std::hint::black_box(f());
        samples.push(t.elapsed().as_secs_f64());
    }
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

fn main() {
    if std::env::var_os("RAYON_NUM_THREADS").is_none() {
        std::env::set_var("RAYON_NUM_THREADS", "1");
    }
    println!("geometry benchmark (median wall time; threads: {})", rayon::current_num_threads());
    let sphere: Vec<Vec3> = fibonacci_sphere(300);
    println!("hull of 300 sphere points:          {:9.3} ms", 1e3 * time(|| ConvexPolyhedron::from_points(&sphere).unwrap()));
    let params = RockParams::default();
    println!("random_rock (defaults):             {:9.3} ms", 1e3 * time(|| random_rock(1.0, 7, &params).unwrap()));
    let rock = random_rock(1.0, 7, &RockParams { max_vertices: 40, ..params.clone() }).unwrap();
    println!("40-vertex rock: {} vertices, {} faces", rock.vertices().len(), rock.faces().len());
    let n = Vec3::new(0.3, -0.4, 0.8);
    println!("clip of the rock through its centroid:{:8.4} ms", 1e3 * time(|| rock.clip(n, 0.0)));
    let r = rock.bounding_radius();
    for count in [10, 50, 200, 2000] {
        let mut rng = stream(1, "bench", count as u64);
        let mut pts = Vec::with_capacity(count);
        while pts.len() < count {
            let p = Vec3::new(rng.random(), rng.random(), rng.random()) * (2.0 * r) - Vec3::splat(r);
            if rock.face_normals().iter().zip(rock.face_offsets()).all(|(n, d)| n.dot(p) <= *d) {
                pts.push(p);
            }
        }
        let w: Vec<f64> = (0..count).map(|_| rng.random::<f64>() * 1e-3 * r * r).collect();
        let secs = time(|| laguerre_cells(&rock, &pts, &w).unwrap());
        let cells = laguerre_cells(&rock, &pts, &w).unwrap();
        let sum: f64 = cells.iter().flatten().map(ConvexPolyhedron::volume).sum();
        println!(
            "laguerre_cells {count:5} cells:         {:9.3} ms   (volume sum rel. error {:.1e})",
            1e3 * secs,
            (sum - rock.volume()).abs() / rock.volume()
        );
    }
}
