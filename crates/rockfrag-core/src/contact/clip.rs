//! Sutherland–Hodgman clipping of a small convex polygon by half-spaces, in fixed-size stack
//! buffers (no allocation in the narrow phase): two buffers, each clip reads one and writes the
//! other, so no points are copied. The points are positions ([`Vec3`]) or anything that knows
//! its position and how a crossing is made ([`ClipPoint`]: the contact manifold's points carry
//! the lines they lie on, `manifold`). Hand-written: parry's clipping works on its own polygon
//! types with heap vectors.
use crate::math::Vec3;

/// A polygon's point: its position, and the point where an edge crosses a clipping plane.
pub trait ClipPoint: Copy + Default {
    /// Its position.
    fn position(&self) -> Vec3;
    /// The point at fraction `t` from `p` to `q` on the polygon's edge from `p` to `q`, where
    /// it crosses the clipping plane labelled `plane`: leaving the kept side if `leaving`,
    /// else entering it.
    fn crossing(p: &Self, q: &Self, t: f64, plane: u16, leaving: bool) -> Self;
}

impl ClipPoint for Vec3 {
    fn position(&self) -> Vec3 {
        *self
    }

    fn crossing(p: &Vec3, q: &Vec3, t: f64, _plane: u16, _leaving: bool) -> Vec3 {
        *p + (*q - *p) * t
    }
}

/// Largest polygon handled; larger inputs are reported as `None` by the caller's fallback.
pub const MAX_POLYGON: usize = 64;

/// A polygon of at most [`MAX_POLYGON`] points on the stack.
pub struct Polygon<P: ClipPoint = Vec3> {
    /// The points are `buffers[current][..len]`; the other buffer receives the next clip.
    buffers: [[P; MAX_POLYGON]; 2],
    current: usize,
    len: usize,
    /// The points' signed distances from the plane of the clip under way.
    distances: [f64; MAX_POLYGON],
}

impl<P: ClipPoint> Polygon<P> {
    /// An empty polygon.
    pub fn new() -> Self {
        Polygon { buffers: [[P::default(); MAX_POLYGON]; 2], current: 0, len: 0, distances: [0.0; MAX_POLYGON] }
    }

    /// Remove every point.
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// Append a point; false if full.
    pub fn push(&mut self, p: P) -> bool {
        if self.len == MAX_POLYGON {
            return false;
        }
        self.buffers[self.current][self.len] = p;
        self.len += 1;
        true
    }

    /// The points.
    pub fn points(&self) -> &[P] {
        &self.buffers[self.current][..self.len]
    }

    /// Keep the part with `normal · x ≤ offset`; false if the result would overflow.
    pub fn clip(&mut self, normal: Vec3, offset: f64) -> bool {
        self.clip_by(normal, offset, 0)
    }

    /// [`Polygon::clip`] by the plane labelled `plane` (handed to the crossings it makes).
    /// Each point's signed distance from the plane is computed once, for the test of a plane
    /// that cuts nothing or everything and for the crossings (the same values as computed per
    /// edge: a cut triangle's three distances were computed three times each).
    pub fn clip_by(&mut self, normal: Vec3, offset: f64, plane: u16) -> bool {
        let count = self.len;
        let [first, second] = &mut self.buffers;
        let (pts, out) = if self.current == 0 { (&first[..count], second) } else { (&second[..count], first) };
        let distances = &mut self.distances[..count];
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (d, p) in distances.iter_mut().zip(pts) {
            *d = normal.dot(p.position()) - offset;
            (lo, hi) = (lo.min(*d), hi.max(*d));
        }
        // A plane that cuts nothing or everything: no copy (the same points as the loop).
        if hi <= 0.0 {
            return true;
        }
        if lo > 0.0 {
            self.len = 0;
            return true;
        }
        let mut len = 0;
        let mut push = |p: P| {
            if len == MAX_POLYGON {
                return false;
            }
            out[len] = p;
            len += 1;
            true
        };
        for k in 0..count {
            let next = if k + 1 == count { 0 } else { k + 1 };
            let (p, q, dp, dq) = (pts[k], pts[next], distances[k], distances[next]);
            if dp <= 0.0 && !push(p) {
                return false;
            }
            if (dp < 0.0) != (dq < 0.0) && dp != dq && (dp > 0.0 || dq > 0.0) && !push(P::crossing(&p, &q, dp / (dp - dq), plane, dp <= 0.0)) {
                return false;
            }
        }
        self.current = 1 - self.current;
        self.len = len;
        true
    }
}

impl<P: ClipPoint> Default for Polygon<P> {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_a_square_by_a_half_plane() {
        let mut poly = Polygon::new();
        for p in [Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(0.0, 1.0, 0.0)] {
            poly.push(p);
        }
        assert!(poly.clip(Vec3::X, 0.25));
        let xs: Vec<f64> = poly.points().iter().map(|p| p.x).collect();
        assert_eq!(poly.points().len(), 4);
        assert!(xs.iter().all(|&x| x <= 0.25 + 1e-15) && xs.iter().filter(|&&x| x == 0.25).count() == 2);
        // A second clip reads the other buffer: the corner y > 0.75 is cut off.
        assert!(poly.clip(Vec3::new(-1.0, 1.0, 0.0), 0.75));
        assert_eq!(poly.points(), [Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.25, 0.0, 0.0), Vec3::new(0.25, 1.0, 0.0), Vec3::new(0.0, 0.75, 0.0)]);
    }
}
