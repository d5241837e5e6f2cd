//! Functions on the unit sphere: near-uniform directions and real spherical harmonics.
use crate::math::Vec3;
use std::f64::consts::PI;

/// `n` near-uniform unit directions: the Fibonacci (golden-angle) spiral, point k at
/// z = 1 − (2k+1)/n, azimuth k·π(3 − √5) (González 2010, Math. Geosci. 42:49–64).
pub fn fibonacci_sphere(n: usize) -> Vec<Vec3> {
    let golden = PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|k| {
            let z = 1.0 - (2 * k + 1) as f64 / n as f64;
            let r = (1.0 - z * z).max(0.0).sqrt();
            let (s, c) = (golden * k as f64).sin_cos();
            Vec3::new(r * c, r * s, z)
        })
        .collect()
}

/// Index of the real spherical harmonic Y_n^m (−n ≤ m ≤ n) in a flat table: n² + n + m.
pub fn harmonic_index(n: usize, m: isize) -> usize {
    ((n * n + n) as isize + m) as usize
}

/// All orthonormal real spherical harmonics up to degree `max_degree` at direction `u`
/// (unit), at [`harmonic_index`]`(n, m)`; (max_degree+1)² values.
///
/// Y_n^0 = P̄_n^0(cos θ), Y_n^m = √2 P̄_n^m(cos θ) cos mφ, Y_n^−m = √2 P̄_n^m(cos θ) sin mφ,
/// with the normalised associated Legendre functions from the standard stable recurrences
/// (no Condon–Shortley phase; e.g. Holmes & Featherstone 2002, J. Geodesy 76:279–299):
/// P̄_0^0 = 1/√(4π), P̄_m^m = √((2m+1)/(2m)) sin θ P̄_{m−1}^{m−1},
/// P̄_{m+1}^m = √(2m+3) cos θ P̄_m^m,
/// P̄_n^m = a_nm (cos θ P̄_{n−1}^m − b_nm P̄_{n−2}^m), a_nm = √((4n²−1)/(n²−m²)),
/// b_nm = √(((n−1)²−m²)/(4(n−1)²−1)). Then ∫ Y_n^m Y_n'^m' dΩ = δ_nn' δ_mm'.
pub fn real_harmonics(u: Vec3, max_degree: usize, out: &mut Vec<f64>) {
    let size = (max_degree + 1) * (max_degree + 1);
    out.clear();
    out.resize(size, 0.0);
    let x = u.z.clamp(-1.0, 1.0);
    let s = (1.0 - x * x).max(0.0).sqrt();
    let phi = u.y.atan2(u.x);
    let mut pmm = 1.0 / (4.0 * PI).sqrt();
    for m in 0..=max_degree {
        if m > 0 {
            pmm *= ((2 * m + 1) as f64 / (2 * m) as f64).sqrt() * s;
        }
        let (sin_m, cos_m) = (m as f64 * phi).sin_cos();
        let mut store = |n: usize, p: f64| {
            if m == 0 {
                out[harmonic_index(n, 0)] = p;
            } else {
                out[harmonic_index(n, m as isize)] = std::f64::consts::SQRT_2 * p * cos_m;
                out[harmonic_index(n, -(m as isize))] = std::f64::consts::SQRT_2 * p * sin_m;
            }
        };
        store(m, pmm);
        if m == max_degree {
            break;
        }
        let mut p_prev = pmm;
        let mut p = (2.0 * m as f64 + 3.0).sqrt() * x * pmm;
        store(m + 1, p);
        for n in (m + 2)..=max_degree {
            let (nf, mf) = (n as f64, m as f64);
            let a = ((4.0 * nf * nf - 1.0) / (nf * nf - mf * mf)).sqrt();
            let b = (((nf - 1.0) * (nf - 1.0) - mf * mf) / (4.0 * (nf - 1.0) * (nf - 1.0) - 1.0)).sqrt();
            let next = a * (x * p - b * p_prev);
            p_prev = p;
            p = next;
            store(n, p);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonics_are_orthonormal_and_match_closed_forms() {
        let dirs = fibonacci_sphere(20_000);
        let deg = 6;
        let k = (deg + 1) * (deg + 1);
        let mut gram = vec![0.0; k * k];
        let mut y = Vec::new();
        for u in &dirs {
            real_harmonics(*u, deg, &mut y);
            for a in 0..k {
                for b in 0..k {
                    gram[a * k + b] += y[a] * y[b] * 4.0 * PI / dirs.len() as f64;
                }
            }
        }
        for a in 0..k {
            for b in 0..k {
                let expected = if a == b { 1.0 } else { 0.0 };
                assert!((gram[a * k + b] - expected).abs() < 2e-3, "<{a},{b}> = {}", gram[a * k + b]);
            }
        }
        // Y_1^0 = √(3/4π) z, Y_2^2 = √(15/16π) (x² − y²).
        let u = Vec3::new(0.3, -0.5, 0.2).normalize();
        real_harmonics(u, 3, &mut y);
        assert!((y[harmonic_index(1, 0)] - (3.0 / (4.0 * PI)).sqrt() * u.z).abs() < 1e-14);
        assert!((y[harmonic_index(2, 2)] - (15.0 / (16.0 * PI)).sqrt() * (u.x * u.x - u.y * u.y)).abs() < 1e-14);
    }

    #[test]
    fn fibonacci_directions_are_unit_and_balanced() {
        let d = fibonacci_sphere(300);
        assert!(d.iter().all(|u| (u.length() - 1.0).abs() < 1e-14));
        let mean = d.iter().copied().sum::<Vec3>() / 300.0;
        assert!(mean.length() < 5e-3, "{mean:?}");
    }
}
