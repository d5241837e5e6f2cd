//! Linear tangential spring with a Coulomb limit (Cundall & Strack 1979; spec §3).
//!
//! The spring force F_t (acting on body a of the pair) is carried in the contact history. Each
//! step it is first rotated into the new contact plane keeping its magnitude, then loaded
//! incrementally, `F_t ← F_t − K_t Δu_t` with Δu_t the tangential displacement of a relative
//! to b over the step, and capped at `|F_t| ≤ μ F_n`. K_t = r_K · K_nl (r_K = 0.5 by default).
//!
//! Energy: the spring stores `½ |F_t|² / K_t`. The friction dissipation of a step is the
//! spring energy before, plus the work the bodies do on the spring over the step (trapezoid,
//! `−½ (F_old + F_new) · Δu_t`, as the velocity-Verlet kicks apply it), minus the energy after:
//! zero while sticking, `μ F_n · slip` while sliding.
use crate::math::Vec3;

/// What the tangential law returns for one step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TangentialResponse {
    /// Tangential force on body a (N), in the contact plane.
    pub force: Vec3,
    /// Elastic energy stored in the tangential spring (J).
    pub elastic_energy: f64,
    /// Energy dissipated by sliding during this step (J), ≥ 0.
    pub dissipated: f64,
}

/// Rotate `spring` into the plane normal to `normal` keeping its magnitude (the contact plane
/// turns with the bodies), load it by `displacement` (tangential displacement of a relative
/// to b, m), cap it at `friction · normal_force`.
pub fn coulomb_spring(stiffness: f64, friction: f64, normal_force: f64, normal: Vec3, displacement: Vec3, spring: &mut Vec3) -> TangentialResponse {
    let (rotated, magnitude) = turned_into_plane(*spring, normal);
    let tangential_displacement = displacement - normal * displacement.dot(normal);
    let trial = rotated - tangential_displacement * stiffness;
    let trial_length = trial.length();
    let cap = friction * normal_force;
    let (force, dissipated) = if trial_length > cap {
        let capped = if trial_length > 0.0 { trial * (cap / trial_length) } else { Vec3::ZERO };
        let work_in = -0.5 * (rotated + capped).dot(tangential_displacement);
        (capped, 0.5 * (magnitude * magnitude - cap * cap) / stiffness + work_in)
    } else {
        (trial, 0.0)
    };
    *spring = force;
    TangentialResponse { force, elastic_energy: 0.5 * force.length_squared() / stiffness, dissipated: dissipated.max(0.0) }
}

/// `spring` turned into the plane normal to `normal` keeping its magnitude, and the magnitude.
pub(super) fn turned_into_plane(spring: Vec3, normal: Vec3) -> (Vec3, f64) {
    let magnitude = spring.length();
    let projected = spring - normal * spring.dot(normal);
    let projected_length = projected.length();
    (if projected_length > 0.0 { projected * (magnitude / projected_length) } else { Vec3::ZERO }, magnitude)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sticks_below_the_cap_and_slides_at_it() {
        let n = Vec3::Z;
        let mut spring = Vec3::ZERO;
        let r = coulomb_spring(1e4, 0.5, 100.0, n, Vec3::new(1e-3, 0.0, 0.0), &mut spring);
        assert!((r.force - Vec3::new(-10.0, 0.0, 0.0)).length() < 1e-12 && r.dissipated == 0.0);
        // 0.1 m further: trial 1010 N, capped at 50 N.
        let r = coulomb_spring(1e4, 0.5, 100.0, n, Vec3::new(0.1, 0.0, 0.0), &mut spring);
        assert!((r.force.length() - 50.0).abs() < 1e-12);
        // From -10 N: ½ (100 − 2500)/K_t + ½ (10 + 50) N · 0.1 m = 2.88 J.
        assert!((r.dissipated - (0.5 * (100.0 - 2500.0) / 1e4 + 0.5 * 60.0 * 0.1)).abs() < 1e-9, "{}", r.dissipated);
        // Normal displacement is ignored.
        let before = spring;
        coulomb_spring(1e4, 0.5, 100.0, n, Vec3::new(0.0, 0.0, 1.0), &mut spring);
        assert_eq!(before, spring);
    }

    #[test]
    fn spring_turns_with_the_contact_plane_keeping_its_magnitude() {
        let mut spring = Vec3::new(-3.0, 0.0, 0.0);
        let tilted = Vec3::new(0.1, 0.0, 1.0).normalize();
        let r = coulomb_spring(1e4, 1.0, 100.0, tilted, Vec3::ZERO, &mut spring);
        assert!((r.force.length() - 3.0).abs() < 1e-12 && r.force.dot(tilted).abs() < 1e-12);
    }
}
