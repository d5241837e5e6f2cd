//! Sliding and twisting friction of a contact patch together: the tangential spring force F_t
//! and a twisting spring moment M about the normal, both carried in the contact history and
//! limited by one elliptic Coulomb limit, for the overlap-volume contact
//! (`ContactEnergy::Volume`, issue #13). Its force acts at the intersection's centroid, which a
//! relative turn of the bodies about the normal through it leaves in place: without M a rock
//! resting on one convex contact turns slowly about it.
//!
//! ```text
//! trial:  F* = F_t − K_t Δu_t,   M* = M − K_r Δθ,   Δθ = (ω_a − ω_b)·n Δt
//! K_r = K_t ρ²                          (the tangential stiffness spread evenly over the patch)
//! limit:  (|F|/F_c)² + (M/M_c)² ≤ 1,   F_c = μ F_n,   M_c = (2/3) μ F_n a,  a = √2 ρ
//! slip:   F = F*/(1 + s K_t/F_c²),  M = M*/(1 + s K_r/M_c²),  s ≥ 0 putting (F, M) on the limit
//! ```
//! ρ is the patch's radius of gyration about the normal (`ContactGeometry::twist_radius`, from
//! the intersection's second moment). K_r: a twist θ shears the patch at distance r from its
//! centre by r θ, and the traction stiffness K_t / A over the patch gives ∫ (K_t/A) r² θ dA =
//! K_t ρ² θ. M_c: a uniform pressure F_n / A sliding everywhere about the centre gives
//! ∫ μ (F_n/A) r dA, for a disc of radius a (2/3) μ F_n a (the uniformly loaded circular
//! contact in torsion, Johnson 1985, "Contact Mechanics", ch. 7), the disc being the one with
//! the patch's ρ (ρ² = a²/2). A patch that slides and spins at once has less of both than
//! either alone (the Contensou effect); the ellipse is the limit surface of a uniformly pressed
//! patch to within a few per cent (Goyal, Ruina & Papadopoulos 1991, "Planar sliding with dry
//! friction", Wear 143; Howe & Cutkosky 1996, "Practical force-motion models for sliding
//! manipulation", Int. J. Robotics Research 15), and the slip is its closest point in the
//! springs' energy norm (associated flow): a steady slide at v with spin ω then carries
//! F = F_c v / √(v² + (ω M_c/F_c)²). Without it, a single Coulomb spring at the centroid of
//! a spinning patch slides at full μ F_n in the direction of the centroid's small offset
//! from the spin axis, and rocks a spinning cube off its face. The twisting spring with a
//! Coulomb limit is that of the rolling–twisting resistance model of Jiang, Shen & Wang
//! (2015, "A novel three-dimensional contact model for granulates incorporating rolling and
//! twisting resistances", Computers and Geotechnics 65); here its stiffness and limit follow
//! from the patch instead of fitted constants.
//!
//! Energy: the springs store ½ |F|²/K_t + ½ M²/K_r; the dissipation of a step is the energy
//! before, plus the work the bodies do on the springs (trapezoid, −½ (F_old + F)·Δu_t −
//! ½ (M_old + M) Δθ), minus the energy after, as for the tangential spring alone.
use super::tangential_law::turned_into_plane;
use crate::math::Vec3;

/// The limit moment over the limit force, M_c / F_c = (2√2/3) ρ per unit ρ.
const MOMENT_ARM: f64 = 2.0 * std::f64::consts::SQRT_2 / 3.0;

/// What the sliding and twisting springs give for one step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrictionResponse {
    /// Tangential force on body a (N), in the contact plane.
    pub force: Vec3,
    /// Twisting torque on body a (N m), along the normal; b takes its opposite.
    pub torque: Vec3,
    /// Elastic energy stored in both springs (J).
    pub elastic_energy: f64,
    /// Energy dissipated by slip during this step (J), ≥ 0.
    pub dissipated: f64,
}

/// One step of the two springs (module doc): `spring` (F_t on a, N) turned into the plane
/// normal to `normal` and loaded by the tangential part of `displacement` (of a relative to b,
/// m), `moment` (M on a about `normal`, N m) by `twist` (Δθ of a against b about the normal,
/// rad); stiffnesses `stiffness` and `stiffness` ρ², limits `friction · normal_force` and
/// (2√2/3) `friction · normal_force` ρ, ρ = `radius` > 0.
#[allow(clippy::too_many_arguments)]
pub fn sliding_and_twisting(stiffness: f64, friction: f64, normal_force: f64, radius: f64, normal: Vec3, displacement: Vec3, twist: f64, spring: &mut Vec3, moment: &mut f64) -> FrictionResponse {
    let twist_stiffness = stiffness * radius * radius;
    let (rotated, magnitude) = turned_into_plane(*spring, normal);
    let slide = displacement - normal * displacement.dot(normal);
    let (trial_force, trial_moment) = (rotated - slide * stiffness, *moment - twist * twist_stiffness);
    let force_cap = friction * normal_force;
    let moment_cap = MOMENT_ARM * force_cap * radius;
    let (a, b) = if force_cap > 0.0 { ((trial_force.length() / force_cap).powi(2), (trial_moment / moment_cap).powi(2)) } else { (f64::INFINITY, f64::INFINITY) };
    let (force, new_moment) = if a + b <= 1.0 {
        (trial_force, trial_moment)
    } else if force_cap > 0.0 {
        let s = slip_multiplier(a, b, stiffness / (force_cap * force_cap), twist_stiffness / (moment_cap * moment_cap));
        let (p, q) = (1.0 / (1.0 + s * stiffness / (force_cap * force_cap)), 1.0 / (1.0 + s * twist_stiffness / (moment_cap * moment_cap)));
        // Newton stops within round-off of the limit; scale onto it, never beyond.
        let over = ((a * p * p + b * q * q).sqrt()).max(1.0);
        (trial_force * (p / over), trial_moment * (q / over))
    } else {
        (Vec3::ZERO, 0.0)
    };
    let before = 0.5 * magnitude * magnitude / stiffness + 0.5 * *moment * *moment / twist_stiffness;
    let elastic = 0.5 * force.length_squared() / stiffness + 0.5 * new_moment * new_moment / twist_stiffness;
    let work_in = -0.5 * (rotated + force).dot(slide) - 0.5 * (*moment + new_moment) * twist;
    let dissipated = if a + b <= 1.0 { 0.0 } else { (before + work_in - elastic).max(0.0) };
    *spring = force;
    *moment = new_moment;
    FrictionResponse { force, torque: normal * new_moment, elastic_energy: elastic, dissipated }
}

/// The s ≥ 0 with a/(1 + p s)² + b/(1 + q s)² = 1 (a + b > 1): Newton from s = 0, which the
/// convex, decreasing left side makes converge monotonically from below.
fn slip_multiplier(a: f64, b: f64, p: f64, q: f64) -> f64 {
    let mut s = 0.0;
    for _ in 0..50 {
        let (u, v) = (1.0 / (1.0 + p * s), 1.0 / (1.0 + q * s));
        let g = a * u * u + b * v * v - 1.0;
        if g <= 1e-14 {
            break;
        }
        let slope = -2.0 * (a * p * u * u * u + b * q * v * v * v);
        s -= g / slope;
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A disc of radius a = 0.1 m (ρ² = a²/2), K_t = 1e6 N/m, μ = 0.5, F_n = 100 N.
    const A: f64 = 0.1;
    fn step(displacement: Vec3, twist: f64, spring: &mut Vec3, moment: &mut f64) -> FrictionResponse {
        sliding_and_twisting(1e6, 0.5, 100.0, A / 2f64.sqrt(), Vec3::Z, displacement, twist, spring, moment)
    }

    #[test]
    fn a_twist_alone_sticks_with_k_t_rho_squared_and_slips_at_two_thirds_mu_f_a() {
        let (mut f, mut m) = (Vec3::ZERO, 0.0);
        let k = 1e6 * 0.5 * A * A;
        let r = step(Vec3::ZERO, 1e-6, &mut f, &mut m);
        assert!((m + k * 1e-6).abs() < 1e-15 && r.dissipated == 0.0 && f == Vec3::ZERO, "{m}");
        assert!((r.torque - Vec3::Z * m).length() < 1e-18 && (r.elastic_energy - 0.5 * m * m / k).abs() < 1e-18);
        let before = m;
        let r = step(Vec3::ZERO, 0.01, &mut f, &mut m);
        assert!((m + 2.0 / 3.0 * 0.5 * 100.0 * A).abs() < 1e-12, "{m}");
        let expected = 0.5 * before * before / k - 0.5 * (before + m) * 0.01 - 0.5 * m * m / k;
        assert!((r.dissipated - expected).abs() < 1e-12, "{} {expected}", r.dissipated);
        // Untwisting: it unloads elastically from the limit.
        let r = step(Vec3::ZERO, -1e-4, &mut f, &mut m);
        assert!((m - (-10.0 / 3.0 + k * 1e-4)).abs() < 1e-12 && r.dissipated == 0.0, "{m}");
    }

    #[test]
    fn a_slide_alone_is_the_coulomb_spring() {
        let (mut f, mut m) = (Vec3::ZERO, 0.0);
        let mut plain = Vec3::ZERO;
        for d in [1e-5, 1e-4, 1e-3, -2e-5] {
            let u = Vec3::new(d, 0.5 * d, 0.0);
            let r = step(u, 0.0, &mut f, &mut m);
            let c = crate::contact::tangential_law::coulomb_spring(1e6, 0.5, 100.0, Vec3::Z, u, &mut plain);
            assert!((r.force - c.force).length() < 1e-9 && (r.dissipated - c.dissipated).abs() < 1e-9 && m == 0.0, "{r:?} {c:?}");
        }
    }

    #[test]
    fn a_steady_slide_with_spin_carries_the_elliptic_limit_surface_force() {
        // Sliding at v along x while spinning at ω: F → F_c v / √(v² + (ω M_c/F_c)²), the
        // moment the rest of the ellipse; the energy books: the dissipation of a step is the
        // power F·v + M ω of the limit (steady: the springs' energy no longer changes).
        let (fc, mc) = (50.0, 2.0 / 3.0 * 50.0 * A);
        for (v, w) in [(0.01, 1.0), (0.05, 0.3), (0.001, 2.0)] {
            let (mut f, mut m) = (Vec3::ZERO, 0.0);
            let dt = 1e-5;
            let mut r = FrictionResponse::default();
            for _ in 0..20000 {
                r = step(Vec3::new(v * dt, 0.0, 0.0), w * dt, &mut f, &mut m);
            }
            let expected = fc * v / (v * v + (w * mc / fc).powi(2)).sqrt();
            assert!((-f.x - expected).abs() < 1e-6 * fc && f.y.abs() < 1e-9, "v {v}, ω {w}: {f:?} against {expected}");
            assert!(((f.x / fc).powi(2) + (m / mc).powi(2) - 1.0).abs() < 1e-12);
            assert!((r.dissipated - (-f.x * v - m * w) * dt).abs() < 1e-9 * r.dissipated, "{r:?}");
        }
    }
}
