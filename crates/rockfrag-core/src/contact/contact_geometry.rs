//! What a narrow-phase stage gets and gives: a shape at its world pose ([`Placed`]) and the
//! geometry of one contact ([`ContactGeometry`]: normal, overlap, point, force factor) that the
//! contact laws turn into a force.
use super::shape::ContactShape;
use crate::math::{Rot3, Vec3};

/// Geometry of one contact in the world frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactGeometry {
    /// Unit normal pointing from body a towards body b (or towards the wall).
    pub normal: Vec3,
    /// Overlap δ > 0 (m) along the normal.
    pub overlap: f64,
    /// Point where the force acts: the centre of the overlap region (see the implementation).
    pub point: Vec3,
    /// The force at `point` is the law's force F(δ) times this factor (1 unless the narrow
    /// phase makes the contact power-consistent: Σ ∂δ/∂d_k of a smooth maximum, see
    /// [`super::smooth_max`]).
    pub force_factor: f64,
    /// A couple on b per newton of normal force (m; a receives its opposite), beyond the
    /// lever arm of the force at `point`: zero except for the overlap-volume contact, whose
    /// exact gradient is a force at the overlap's centroid and a couple
    /// (`overlap_volume`).
    pub couple: Vec3,
    /// ρ (m), the radius of gyration of the contact's patch about the normal, for the twisting
    /// spring (`twisting_law`): the overlap-volume contact's, whose force point (the overlap's
    /// centroid) a twist leaves in place. 0 (no twisting spring) for the other contacts, whose
    /// force point moves with the bodies' twist and so stretches the tangential spring.
    pub twist_radius: f64,
}

/// A shape at its world pose.
#[derive(Clone, Copy, Debug)]
pub struct Placed<'a> {
    /// Shape in the body frame.
    pub shape: &'a ContactShape,
    /// World position of the body frame's origin (the centroid).
    pub position: Vec3,
    /// Orientation of the body frame.
    pub orientation: Rot3,
}

impl Placed<'_> {
    /// World coordinates of body-frame point `p`.
    pub fn to_world(&self, p: Vec3) -> Vec3 {
        self.position + self.orientation * p
    }
}
