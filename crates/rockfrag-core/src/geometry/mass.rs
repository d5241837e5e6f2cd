//! Mass properties of a closed, outward-oriented polygon mesh by signed tetrahedra.
//!
//! Every face is fanned into triangles (a, b, c) and each triangle forms a signed tetrahedron
//! with a reference point r (the vertex mean, for round-off). For a tetrahedron with vertices
//! v_0..v_3 (relative to r) and signed volume V = det[v1−v0, v2−v0, v3−v0]/6, the first and
//! second moments are closed form (Tonon 2004, J. Math. Stat. 1(1):8–11, eqs. for the
//! covariance; Mirtich 1996, J. Graphics Tools 1(2):31–50):
//!
//!   ∫ x dV = V (v0+v1+v2+v3)/4,     ∫ x xᵀ dV = V/20 · (Σ_i v_i v_iᵀ + s sᵀ),  s = Σ_i v_i.
//!
//! Summing over tetrahedra gives the solid's volume, centroid and covariance C; the inertia
//! about the centroid is I = tr(C_c)·1 − C_c with C_c = C − V d dᵀ (parallel-axis shift).
use crate::math::{Mat3, Vec3};

/// Volume, centroid, unit-density inertia about the centroid and surface area.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct MassProperties {
    pub volume: f64,
    pub centroid: Vec3,
    pub inertia_unit: Mat3,
    pub surface_area: f64,
}

/// Outer product a bᵀ.
pub(crate) fn outer(a: Vec3, b: Vec3) -> Mat3 {
    Mat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// Signed volume V, ∫ x dV and ∫ x xᵀ dV of the tetrahedron (0, a, b, c) (module doc).
pub(crate) fn tetrahedron_moments(a: Vec3, b: Vec3, c: Vec3) -> (f64, Vec3, Mat3) {
    let v = a.dot(b.cross(c)) / 6.0;
    let s = a + b + c;
    (v, s * (v / 4.0), (outer(a, a) + outer(b, b) + outer(c, c) + outer(s, s)) * (v / 20.0))
}

/// Mass properties of the closed mesh (`vertices`, outward CCW `faces`).
pub(crate) fn mass_properties(vertices: &[Vec3], faces: &[Vec<u32>]) -> MassProperties {
    let r = vertices.iter().copied().sum::<Vec3>() / vertices.len().max(1) as f64;
    let mut volume = 0.0;
    let mut first = Vec3::ZERO;
    let mut second = Mat3::ZERO;
    let mut area = 0.0;
    for face in faces {
        let a = vertices[face[0] as usize] - r;
        let mut face_area = Vec3::ZERO;
        for k in 1..face.len().saturating_sub(1) {
            let b = vertices[face[k] as usize] - r;
            let c = vertices[face[k + 1] as usize] - r;
            face_area += (b - a).cross(c - a);
            let (v, f, s) = tetrahedron_moments(a, b, c); // tetrahedron (r, a, b, c)
            volume += v;
            first += f;
            second += s;
        }
        area += 0.5 * face_area.length();
    }
    let d = if volume > 0.0 { first / volume } else { Vec3::ZERO };
    let cov = second - outer(d, d) * volume;
    let trace = cov.x_axis.x + cov.y_axis.y + cov.z_axis.z;
    MassProperties {
        volume,
        centroid: r + d,
        inertia_unit: Mat3::from_diagonal(Vec3::splat(trace)) - cov,
        surface_area: area,
    }
}
