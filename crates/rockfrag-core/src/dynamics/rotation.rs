//! Free rigid-body rotation by symmetric splitting (Dullweber, Leimkuhler & McLachlan 1997,
//! J. Chem. Phys. 107, 5840; the "NO_SQUISH" family): the free-rotor flow is split into exact
//! rotations about the principal axes in the sequence x(h/2) y(h/2) z(h) y(h/2) x(h/2).
//! Each sub-step turns the body by θ = h L_k / I_k about principal axis k and the body-frame
//! angular momentum by −θ, so the world angular momentum is conserved to round-off and the
//! kinetic energy error stays bounded (symplectic, time-reversible, second order).
use crate::math::{Rot3, Vec3};

/// Largest |x| for which [`sin_cos`] uses its polynomials (the rotation of a body in one
/// step is far below it: 1e-5 rad at ω = 1 rad/s and dt = 1e-5 s).
const SMALL_ANGLE: f64 = 1.0 / 64.0;

/// sin x and cos x: for |x| ≤ [`SMALL_ANGLE`] by their Taylor polynomials to x⁹ and x¹⁰, whose
/// remainders (below x¹¹/11! and x¹²/12!, < 1e-27 relative) vanish against the rounding, and by
/// libm otherwise. Hand-written: libm's sincos costs ≈ 20 ns, and every awake body calls it
/// five times per step.
fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() > SMALL_ANGLE {
        return x.sin_cos();
    }
    // Horner's scheme in x² with the coefficients ±1/k! (no division at run time).
    let x2 = x * x;
    let sin = x + x * x2 * (-1.0 / 6.0 + x2 * (1.0 / 120.0 + x2 * (-1.0 / 5040.0 + x2 * (1.0 / 362880.0))));
    let cos = 1.0 + x2 * (-0.5 + x2 * (1.0 / 24.0 + x2 * (-1.0 / 720.0 + x2 * (1.0 / 40320.0 + x2 * (-1.0 / 3628800.0)))));
    (sin, cos)
}

/// One exact rotation about body axis `axis` (0, 1, 2) by the angle θ = h · L_k / I_k, from the
/// sine and cosine of θ/2 (sin θ = 2 sin(θ/2) cos(θ/2), cos θ = 1 − 2 sin²(θ/2)).
fn rotate_about(q: &mut Rot3, l_body: &mut Vec3, inertia: Vec3, axis: usize, h: f64) {
    let angle = h * l_body[axis] / inertia[axis];
    let (hs, hc) = sin_cos(0.5 * angle);
    let (s, c) = (2.0 * hs * hc, 1.0 - 2.0 * hs * hs);
    let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
    let (li, lj) = (l_body[i], l_body[j]);
    l_body[i] = c * li + s * lj;
    l_body[j] = -s * li + c * lj;
    let mut v = Vec3::ZERO;
    v[axis] = hs;
    *q = *q * Rot3::from_xyzw(v.x, v.y, v.z, hc);
}

/// Advance orientation `q` of a torque-free body with world angular momentum `l_world` and
/// principal moments `inertia` by `h`; `q` is renormalised.
pub fn free_rotor_step(q: &mut Rot3, l_world: Vec3, inertia: Vec3, h: f64) {
    let mut l_body = q.inverse() * l_world;
    for (axis, fraction) in [(0, 0.5), (1, 0.5), (2, 1.0), (1, 0.5), (0, 0.5)] {
        rotate_about(q, &mut l_body, inertia, axis, fraction * h);
    }
    *q = q.normalize();
}

/// World angular velocity ω = R I⁻¹ Rᵀ L.
pub fn angular_velocity(q: Rot3, l_world: Vec3, inertia: Vec3) -> Vec3 {
    q * ((q.inverse() * l_world) / inertia)
}

/// World angular momentum L = R I Rᵀ ω.
pub fn angular_momentum(q: Rot3, omega_world: Vec3, inertia: Vec3) -> Vec3 {
    q * ((q.inverse() * omega_world) * inertia)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference solution: Euler's equations I ω̇ = (I ω) × ω in the body frame and
    /// q̇ = ½ q ω, by classical RK4 with a tenth of the step.
    fn rk4_reference(mut q: Rot3, mut w: Vec3, inertia: Vec3, h: f64, steps: usize) -> Rot3 {
        let f = |q: Rot3, w: Vec3| ((inertia * w).cross(w) / inertia, q * Rot3::from_xyzw(0.5 * w.x, 0.5 * w.y, 0.5 * w.z, 0.0));
        let add = |q: Rot3, dq: Rot3, s: f64| Rot3::from_xyzw(q.x + s * dq.x, q.y + s * dq.y, q.z + s * dq.z, q.w + s * dq.w);
        for _ in 0..steps {
            let (w1, q1) = f(q, w);
            let (w2, q2) = f(add(q, q1, 0.5 * h), w + w1 * 0.5 * h);
            let (w3, q3) = f(add(q, q2, 0.5 * h), w + w2 * 0.5 * h);
            let (w4, q4) = f(add(q, q3, h), w + w3 * h);
            w += (w1 + w2 * 2.0 + w3 * 2.0 + w4) * (h / 6.0);
            let dq = Rot3::from_xyzw(q1.x + 2.0 * q2.x + 2.0 * q3.x + q4.x, q1.y + 2.0 * q2.y + 2.0 * q3.y + q4.y, q1.z + 2.0 * q2.z + 2.0 * q3.z + q4.z, q1.w + 2.0 * q2.w + 2.0 * q3.w + q4.w);
            q = add(q, dq, h / 6.0).normalize();
        }
        q
    }

    /// Validation 5: torque-free tumbling of an asymmetric top, 1e5 steps. The world angular
    /// momentum is the integrator's state and is conserved exactly by construction; the test
    /// checks the kinetic energy and the orientation against an RK4 reference.
    #[test]
    fn asymmetric_top_conserves_energy_and_follows_euler_equations() {
        let inertia = Vec3::new(1.0, 2.0, 3.0);
        let q0 = Rot3::from_rotation_y(0.3) * Rot3::from_rotation_x(0.2);
        // Near the intermediate axis: the unstable (flipping) motion, the hardest case.
        let w0 = Vec3::new(0.1, 5.0, 0.2);
        let l = angular_momentum(q0, q0 * w0, inertia);
        let energy = |q: Rot3| 0.5 * angular_velocity(q, l, inertia).dot(l);
        let e0 = energy(q0);
        let (mut q, mut max_de, mut flips) = (q0, 0.0f64, 0);
        let mut last_sign = true;
        for _ in 0..100_000 {
            free_rotor_step(&mut q, l, inertia, 1e-4);
            max_de = max_de.max((energy(q) - e0).abs() / e0);
            let sign = (q.inverse() * l).y > 0.0;
            flips += (sign != last_sign) as usize;
            last_sign = sign;
        }
        let reference = rk4_reference(q0, w0, inertia, 1e-5, 1_000_000);
        let angle_error = q.angle_between(reference);
        println!("tumbling, 1e5 steps of 1e-4 s: max |dE|/E = {max_de:.2e}, orientation vs RK4 = {angle_error:.2e} rad, intermediate-axis flips = {flips}");
        assert!(max_de < 1e-6, "energy drift {max_de}");
        assert!(angle_error < 1e-4, "orientation error {angle_error}");
        assert!(flips >= 2, "the intermediate-axis instability must show: {flips}");
    }

    #[test]
    fn small_angle_sine_and_cosine_are_libms_to_rounding() {
        let mut worst = 0.0f64;
        for k in 0..=20_000 {
            let x = SMALL_ANGLE * (k as f64 / 10_000.0 - 1.0) * (1.0 + 1e-3 * (k as f64).sin());
            let ((s, c), (ls, lc)) = (sin_cos(x), x.sin_cos());
            worst = worst.max((s - ls).abs() / ls.abs().max(f64::MIN_POSITIVE)).max((c - lc).abs());
        }
        assert!(worst <= 4.0 * f64::EPSILON, "largest difference from libm {worst:e}");
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(sin_cos(0.1), 0.1f64.sin_cos());
    }

    #[test]
    fn rotation_about_a_principal_axis_is_exact() {
        let inertia = Vec3::new(2.0, 3.0, 4.0);
        let mut q = Rot3::IDENTITY;
        let l = Vec3::new(0.0, 0.0, 4.0); // ω = 1 rad/s about z
        for _ in 0..1000 {
            free_rotor_step(&mut q, l, inertia, 1e-3);
        }
        let expected = Rot3::from_rotation_z(1.0);
        assert!(q.angle_between(expected) < 1e-12, "{q:?}");
    }
}
