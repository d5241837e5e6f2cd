//! Rigid planar walls: the half-space behind a plane, with their own material.
use crate::math::Vec3;

/// A wall: bodies stay on the side `normal · (x − point) > 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wall {
    /// A point of the plane.
    pub point: Vec3,
    /// Unit normal pointing out of the wall, into the free space.
    pub normal: Vec3,
    /// Material index; its E and f_s give the wall stiffness K_wall = f_s E L_body for the
    /// body of size L_body touching it.
    pub material: usize,
}
