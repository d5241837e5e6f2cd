//! Random rock shapes from spherical harmonics with a power-law spectrum (spec §2).
//!
//! The surface is the star-shaped radius function on the unit sphere
//!
//!   r(u) = max(0.05, 1 + σ f(u) / rms(f)),   f = Σ_{n=2..N} Σ_{m=−n..n} c_nm Y_n^m(u),
//!
//! with orthonormal real harmonics Y_n^m, |c_n| = n^−β and a random phase ψ per (n, |m|)
//! (c_n,m = n^−β cos ψ, c_n,−m = n^−β sin ψ; c_n0 = n^−β cos ψ), rms(f) = √(Σ c²/4π) by
//! Parseval, and σ the RMS relative roughness. Degree 0 is the mean radius, degree 1 (a
//! shift) is left out; elongation b/a and flatness c/b are an affine stretch of the axes to
//! (1, b/a, (b/a)(c/b)). The decay exponent comes from the fractal dimension D_f through the
//! Hurst exponent H = 3 − D_f of the surface profile, β = H + 1 = 4 − D_f (spec §2; a
//! self-affine profile has a power spectrum ∝ n^−2(H+1)), unless β is given directly. The
//! points r(u)·u at near-uniform directions are hulled, simplified to at most `max_vertices`
//! and scaled to the exact size (volume-equivalent diameter), centroid at the origin.
use super::error::GeometryError;
use super::polyhedron::ConvexPolyhedron;
use super::simplify::simplify;
use super::sphere::{fibonacci_sphere, harmonic_index, real_harmonics};
use crate::math::Vec3;
use crate::rng::stream;
use rand::RngExt;
use std::f64::consts::TAU;

/// Shape parameters of [`random_rock`]; defaults from spec §2.
#[derive(Clone, Debug, PartialEq)]
pub struct RockParams {
    /// Fractal dimension D_f of the surface, in [2, 3]; β = 4 − D_f unless `spectral_exponent` is set.
    pub fractal_dimension: f64,
    /// Spectral decay exponent β of |c_n| ∝ n^−β, in [0, 10]; `None`: β = 4 − D_f.
    pub spectral_exponent: Option<f64>,
    /// RMS relative deviation σ of the radius from degrees 2..N, in [0, 0.5].
    pub roughness: f64,
    /// Elongation b/a, in (0, 1].
    pub elongation: f64,
    /// Flatness c/b, in (0, 1].
    pub flatness: f64,
    /// Highest harmonic degree N, in [2, 40].
    pub max_degree: usize,
    /// Number of sampled surface directions, in [max_vertices, 20000].
    pub directions: usize,
    /// Most hull vertices kept after simplification, in [8, 1000].
    pub max_vertices: usize,
}

impl Default for RockParams {
    fn default() -> Self {
        RockParams {
            fractal_dimension: 2.3,
            spectral_exponent: None,
            roughness: 0.1,
            elongation: 0.8,
            flatness: 0.8,
            max_degree: 15,
            directions: 300,
            max_vertices: 60,
        }
    }
}

impl RockParams {
    /// Check every parameter; the error names the parameter, its value and the allowed range.
    pub fn validate(&self) -> Result<(), GeometryError> {
        let bad = |name, value, allowed| Err(GeometryError::OutOfRange { name, value, allowed });
        let in_range = |x: f64, lo: f64, hi: f64| x.is_finite() && x >= lo && x <= hi;
        if !in_range(self.fractal_dimension, 2.0, 3.0) {
            return bad("fractal_dimension", self.fractal_dimension, "in [2, 3]");
        }
        if let Some(beta) = self.spectral_exponent {
            if !in_range(beta, 0.0, 10.0) {
                return bad("spectral_exponent", beta, "in [0, 10]");
            }
        }
        if !in_range(self.roughness, 0.0, 0.5) {
            return bad("roughness", self.roughness, "in [0, 0.5]");
        }
        if !(in_range(self.elongation, 0.0, 1.0) && self.elongation > 0.0) {
            return bad("elongation", self.elongation, "in (0, 1]");
        }
        if !(in_range(self.flatness, 0.0, 1.0) && self.flatness > 0.0) {
            return bad("flatness", self.flatness, "in (0, 1]");
        }
        if !(2..=40).contains(&self.max_degree) {
            return bad("max_degree", self.max_degree as f64, "an integer in [2, 40]");
        }
        if !(8..=1000).contains(&self.max_vertices) {
            return bad("max_vertices", self.max_vertices as f64, "an integer in [8, 1000]");
        }
        if !(self.max_vertices..=20_000).contains(&self.directions) {
            return bad("directions", self.directions as f64, "an integer in [max_vertices, 20000]");
        }
        Ok(())
    }

    /// The decay exponent β in use: `spectral_exponent`, or H + 1 = 4 − D_f.
    pub fn beta(&self) -> f64 {
        self.spectral_exponent.unwrap_or(4.0 - self.fractal_dimension)
    }
}

/// A random rock of the given `size` (volume-equivalent diameter) with its centroid at the
/// origin. Its shape depends only on `seed` and `params` (stream "rock-shape", id 0): the
/// same inputs give bit-identical vertices.
pub fn random_rock(size: f64, seed: u64, params: &RockParams) -> Result<ConvexPolyhedron, GeometryError> {
    if !(size.is_finite() && size > 0.0) {
        return Err(GeometryError::OutOfRange { name: "size", value: size, allowed: "finite and > 0" });
    }
    params.validate()?;
    let coefficients = spectrum(seed, params);
    let rms = (coefficients.iter().map(|c| c * c).sum::<f64>() / (4.0 * std::f64::consts::PI)).sqrt();
    let gain = if rms > 0.0 { params.roughness / rms } else { 0.0 };
    let stretch = Vec3::new(1.0, params.elongation, params.elongation * params.flatness);
    let mut y = Vec::new();
    let points: Vec<Vec3> = fibonacci_sphere(params.directions)
        .into_iter()
        .map(|u| {
            real_harmonics(u, params.max_degree, &mut y);
            let f: f64 = coefficients.iter().zip(&y).map(|(c, y)| c * y).sum();
            u * (1.0 + gain * f).max(0.05) * stretch
        })
        .collect();
    let hull = simplify(ConvexPolyhedron::from_points(&points)?, params.max_vertices)?;
    let centred = hull.translated(-hull.centroid());
    Ok(centred.scaled(size / centred.size()))
}

/// Coefficients c_nm at [`harmonic_index`], degrees 0 and 1 zero (see the module doc).
fn spectrum(seed: u64, params: &RockParams) -> Vec<f64> {
    let mut rng = stream(seed, "rock-shape", 0);
    let beta = params.beta();
    let mut c = vec![0.0; (params.max_degree + 1) * (params.max_degree + 1)];
    for n in 2..=params.max_degree {
        let amplitude = (n as f64).powf(-beta);
        for m in 0..=n as isize {
            let (s, co) = (TAU * rng.random::<f64>()).sin_cos();
            c[harmonic_index(n, m)] = amplitude * co;
            if m > 0 {
                c[harmonic_index(n, -m)] = amplitude * s;
            }
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spectrum_decays_as_the_power_law() {
        let p = RockParams { fractal_dimension: 2.6, ..RockParams::default() };
        assert!((p.beta() - 1.4).abs() < 1e-15);
        let c = spectrum(3, &p);
        assert!(c[..4].iter().all(|&x| x == 0.0), "degrees 0 and 1 are empty");
        for n in 2..=p.max_degree {
            // Σ_m c_nm² = n^−2β (n + cos²ψ_n0): every |m| > 0 pair carries n^−2β.
            let power: f64 = (-(n as isize)..=n as isize).map(|m| c[harmonic_index(n, m)].powi(2)).sum();
            let m0 = c[harmonic_index(n, 0)].powi(2);
            let expected = (n as f64).powf(-2.0 * p.beta());
            assert!(((power - m0) / (n as f64) - expected).abs() < 1e-14 * expected.max(1e-300) * 10.0);
            assert!(m0 <= expected * (1.0 + 1e-12));
        }
    }
}
