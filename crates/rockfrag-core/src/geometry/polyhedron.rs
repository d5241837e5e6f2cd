//! `ConvexPolyhedron`: vertices, polygon faces with their planes, edges and mass properties.
use super::mass::{mass_properties, MassProperties};
use crate::math::{Mat3, Rot3, SymmetricEigen3, Vec3};
use std::f64::consts::PI;
use std::sync::OnceLock;

/// A closed convex polyhedron.
///
/// Faces are polygon loops of vertex indices, counter-clockwise seen from outside, one per
/// supporting plane (coplanar triangles merged). Face `k` lies in the plane
/// `face_normals()[k] · x = face_offsets()[k]` with an outward unit normal, so the solid is
/// `{x : n_k · x ≤ offset_k for all k}`. Edges and mass properties are computed once, when
/// first asked for (intermediate cells of a tessellation never need them).
#[derive(Clone, Debug, PartialEq)]
pub struct ConvexPolyhedron {
    vertices: Vec<Vec3>,
    faces: Vec<Vec<u32>>,
    normals: Vec<Vec3>,
    offsets: Vec<f64>,
    edges: OnceLock<Vec<(u32, u32)>>,
    mass: OnceLock<MassProperties>,
}

impl ConvexPolyhedron {
    /// Assemble from parts that already form a closed, outward-oriented convex mesh.
    /// Every vertex must be used by a face.
    pub(crate) fn from_parts(vertices: Vec<Vec3>, faces: Vec<Vec<u32>>, normals: Vec<Vec3>, offsets: Vec<f64>) -> Self {
        ConvexPolyhedron { vertices, faces, normals, offsets, edges: OnceLock::new(), mass: OnceLock::new() }
    }

    fn mass(&self) -> &MassProperties {
        self.mass.get_or_init(|| mass_properties(&self.vertices, &self.faces))
    }

    /// The vertices.
    pub fn vertices(&self) -> &[Vec3] {
        &self.vertices
    }

    /// The faces: vertex index loops, counter-clockwise seen from outside.
    pub fn faces(&self) -> &[Vec<u32>] {
        &self.faces
    }

    /// Outward unit normal of each face.
    pub fn face_normals(&self) -> &[Vec3] {
        &self.normals
    }

    /// Plane offset of each face: face k lies in `face_normals()[k] · x = face_offsets()[k]`.
    pub fn face_offsets(&self) -> &[f64] {
        &self.offsets
    }

    /// The unique edges as vertex index pairs (a < b).
    pub fn edges(&self) -> &[(u32, u32)] {
        // In a closed, consistently oriented mesh every edge is walked once in each direction:
        // keeping the a < b direction lists each edge exactly once.
        self.edges.get_or_init(|| {
            self.faces
                .iter()
                .flat_map(|f| (0..f.len()).map(move |k| (f[k], f[(k + 1) % f.len()])))
                .filter(|&(a, b)| a < b)
                .collect()
        })
    }

    /// Volume V.
    pub fn volume(&self) -> f64 {
        self.mass().volume
    }

    /// Centroid (centre of mass at uniform density).
    pub fn centroid(&self) -> Vec3 {
        self.mass().centroid
    }

    /// Inertia tensor about the centroid at unit density (m⁵): I = ∫ (|r|² 1 − r rᵀ) dV.
    pub fn inertia_unit(&self) -> Mat3 {
        self.mass().inertia_unit
    }

    /// Inertia tensor about the centroid at the given density (kg·m²).
    pub fn inertia(&self, density: f64) -> Mat3 {
        self.mass().inertia_unit * density
    }

    /// Principal moments (ascending) and axes (columns, right-handed) of the unit-density inertia.
    pub fn principal_inertia(&self) -> (Vec3, Mat3) {
        // parry's solver stops on an absolute tolerance: decomposed as given, the inertia of a
        // centimetre fragment (~1e-8 m⁵ per unit density) came back 10-50 % off. Scaled to
        // unit size first, it is exact to round-off.
        let inertia = self.mass().inertia_unit;
        let scale = inertia.to_cols_array().iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if !(scale > 0.0 && scale.is_finite()) {
            return (Vec3::ZERO, Mat3::IDENTITY);
        }
        let eig = SymmetricEigen3::new(inertia * (1.0 / scale));
        let mut axes = eig.eigenvectors;
        if axes.determinant() < 0.0 {
            axes.z_axis = -axes.z_axis;
        }
        (eig.eigenvalues * scale, axes)
    }

    /// Extents along the principal axes of inertia (max − min of the vertices' projections),
    /// largest first: the principal dimensions L ≥ I ≥ S.
    pub fn principal_dimensions(&self) -> Vec3 {
        let (_, axes) = self.principal_inertia();
        let extent = |a: Vec3| {
            let (lo, hi) = self.vertices.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                let s = a.dot(*v);
                (lo.min(s), hi.max(s))
            });
            hi - lo
        };
        let mut d = [extent(axes.x_axis), extent(axes.y_axis), extent(axes.z_axis)];
        d.sort_by(|a, b| b.total_cmp(a));
        Vec3::from_array(d)
    }

    /// Sieve size: the second-largest principal dimension (the spec's optional size measure,
    /// roughly the square mesh a particle passes).
    pub fn sieve_size(&self) -> f64 {
        self.principal_dimensions().y
    }

    /// Surface area A.
    pub fn surface_area(&self) -> f64 {
        self.mass().surface_area
    }

    /// Size: the volume-equivalent sphere diameter d = (6V/π)^(1/3).
    pub fn size(&self) -> f64 {
        (6.0 * self.mass().volume / PI).cbrt()
    }

    /// Largest distance of a vertex from the centroid.
    pub fn bounding_radius(&self) -> f64 {
        self.bounding_radius_about(self.mass().centroid)
    }

    /// Largest distance of a vertex from `point`.
    pub(crate) fn bounding_radius_about(&self, point: Vec3) -> f64 {
        self.vertices.iter().map(|v| v.distance_squared(point)).fold(0.0, f64::max).sqrt()
    }

    /// Wadell sphericity ψ = π^(1/3) (6V)^(2/3) / A: 1 for a sphere, ≈ 0.806 for a cube.
    pub fn sphericity(&self) -> f64 {
        PI.cbrt() * (6.0 * self.mass().volume).powf(2.0 / 3.0) / self.mass().surface_area
    }

    /// The polyhedron moved rigidly: x' = R x + t.
    pub fn transformed(&self, rotation: Rot3, translation: Vec3) -> ConvexPolyhedron {
        let vertices = self.vertices.iter().map(|&v| rotation * v + translation).collect();
        let normals: Vec<Vec3> = self.normals.iter().map(|&n| rotation * n).collect();
        let offsets = normals.iter().zip(&self.offsets).map(|(n, d)| d + n.dot(translation)).collect();
        ConvexPolyhedron::from_parts(vertices, self.faces.clone(), normals, offsets)
    }

    /// The mirror image across the plane through the origin with unit normal `n`:
    /// x' = x − 2 (n·x) n (a Householder reflection, det = −1). The image of a convex polyhedron
    /// is convex with the same volume and inertia moments; the reflection reverses orientation,
    /// so each face loop is reversed to stay counter-clockwise seen from outside. For n a
    /// coordinate axis the vertices are mirrored exactly (one sign flips).
    pub fn mirrored(&self, n: Vec3) -> ConvexPolyhedron {
        let reflect = |x: Vec3| x - 2.0 * n.dot(x) * n;
        let vertices = self.vertices.iter().map(|&v| reflect(v)).collect();
        let faces = self.faces.iter().map(|f| f.iter().rev().copied().collect()).collect();
        let normals = self.normals.iter().map(|&m| reflect(m)).collect();
        ConvexPolyhedron::from_parts(vertices, faces, normals, self.offsets.clone())
    }

    /// The polyhedron translated: x' = x + t.
    pub fn translated(&self, translation: Vec3) -> ConvexPolyhedron {
        self.transformed(Rot3::IDENTITY, translation)
    }

    /// The polyhedron scaled about the origin: x' = s x, for a finite factor s > 0.
    ///
    /// # Panics
    /// If `factor` is not finite and positive (a programming error, not a user input).
    pub fn scaled(&self, factor: f64) -> ConvexPolyhedron {
        assert!(factor.is_finite() && factor > 0.0, "scale factor must be finite and > 0, got {factor}");
        let vertices = self.vertices.iter().map(|&v| v * factor).collect();
        let offsets = self.offsets.iter().map(|d| d * factor).collect();
        ConvexPolyhedron::from_parts(vertices, self.faces.clone(), self.normals.clone(), offsets)
    }
}
