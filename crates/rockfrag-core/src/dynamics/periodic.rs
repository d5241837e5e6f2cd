//! Periodic lateral boundaries: the world repeats itself along x with period L_x and along y
//! with period L_y (either or both), as an unbounded bed would, without side walls.
//!
//! Minimum-image convention (Allen & Tildesley, *Computer Simulation of Liquids*, 2nd ed.,
//! §1.5.2): a pair of bodies a, b interacts through the image of b nearest to a,
//!
//! ```text
//! x_b' = x_b + s,   s = (L_x round((x_a − x_b)/L_x), L_y round((y_a − y_b)/L_y), 0)
//! ```
//!
//! and the contact point, the lever arms and the relative velocity are those of a against that
//! image (velocities are the same in every image). Positions are not wrapped: a body that leaves
//! the cell goes on with its own coordinates, and its pairs find it through the image. That is
//! exact while no body can touch two images of another at once, i.e. while every period exceeds
//! twice the largest reach of a pair, 2 (r_1 + r_2)(1 + Verlet margin) with r_1, r_2 the two
//! largest bounding radii, checked whenever the bodies change ([`Periodic::check`]).
//!
//! The broad phase sees the cell: every centre wrapped into [0, L), plus a copy shifted by ∓L of
//! each one within the largest pair reach of a boundary (and of a corner), so that the one
//! sort-and-sweep finds the pairs across the boundaries too; a pair found through a copy is the
//! pair of the two bodies (written by hand: parry's broad phases have no periodic mode).
use crate::math::Vec3;

/// The periods of the lateral boundaries (m); 0 on an axis that is not periodic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Periodic {
    /// L_x, L_y (m), each 0 (not periodic) or positive.
    pub lengths: [f64; 2],
}

/// The largest reach of a pair of two different bodies among `radii`: the sum of the two
/// largest (the largest alone for one body).
pub fn largest_pair_reach(radii: &[f64]) -> f64 {
    let (first, second) = radii.iter().fold((0.0f64, 0.0f64), |(a, b), &r| if r > a { (r, a) } else { (a, b.max(r)) });
    first + second
}

/// The shift k L (k integer) nearest to `d` on an axis of period `l` (0 for l = 0).
fn nearest(d: f64, l: f64) -> f64 {
    if l > 0.0 { l * (d / l).round() } else { 0.0 }
}

/// `x` wrapped into [0, l) (unchanged for l = 0).
fn wrap(x: f64, l: f64) -> f64 {
    if l > 0.0 { x - l * (x / l).floor() } else { x }
}

impl Periodic {
    /// The shift s that takes body b at `b` to its image nearest to a body at `a`.
    #[inline]
    pub fn image(&self, a: Vec3, b: Vec3) -> Vec3 {
        let d = a - b;
        Vec3::new(nearest(d.x, self.lengths[0]), nearest(d.y, self.lengths[1]), 0.0)
    }

    /// `p` wrapped into the cell [0, L_x) × [0, L_y) (z unchanged).
    pub fn wrap(&self, p: Vec3) -> Vec3 {
        Vec3::new(wrap(p.x, self.lengths[0]), wrap(p.y, self.lengths[1]), p.z)
    }

    /// The offending period, described, if a pair of reach `reach` (the sum of two inflated
    /// radii) could touch two images at once; `None` when every period is larger than twice it.
    pub fn check(&self, reach: f64) -> Option<String> {
        self.lengths.iter().zip(["x", "y"]).find(|(&l, _)| l > 0.0 && l <= 2.0 * reach).map(|(l, axis)| {
            format!("{l} m along {axis} (the largest pair reach is {reach} m)")
        })
    }

    /// The broad phase's view of the cell: `centres` wrapped, then the copies of those within
    /// `reach` of a boundary shifted by ∓L (and of a corner by both), into `out_centres`,
    /// `out_radii` and `origin` (the body of each entry).
    pub fn images(&self, centres: &[Vec3], radii: &[f64], reach: f64, out_centres: &mut Vec<Vec3>, out_radii: &mut Vec<f64>, origin: &mut Vec<usize>) {
        out_centres.clear();
        out_radii.clear();
        origin.clear();
        for (i, (&c, &r)) in centres.iter().zip(radii).enumerate() {
            let w = self.wrap(c);
            // Besides the body itself, a copy by +L of one near 0, by −L of one near L.
            let copy = |x: f64, l: f64| if l <= 0.0 { None } else if x < reach { Some(l) } else if x > l - reach { Some(-l) } else { None };
            for sx in std::iter::once(0.0).chain(copy(w.x, self.lengths[0])) {
                for sy in std::iter::once(0.0).chain(copy(w.y, self.lengths[1])) {
                    out_centres.push(w + Vec3::new(sx, sy, 0.0));
                    out_radii.push(r);
                    origin.push(i);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nearest_image_and_the_copies_near_the_boundaries() {
        let p = Periodic { lengths: [2.0, 3.0] };
        assert_eq!(p.image(Vec3::new(0.1, 0.2, 0.0), Vec3::new(1.9, 0.3, 5.0)), Vec3::new(-2.0, 0.0, 0.0));
        assert_eq!(p.image(Vec3::new(0.1, 2.9, 0.0), Vec3::new(4.05, 0.1, 0.0)), Vec3::new(-4.0, 3.0, 0.0));
        assert_eq!(p.wrap(Vec3::new(-0.5, 7.0, 1.0)), Vec3::new(1.5, 1.0, 1.0));
        let (mut c, mut r, mut o) = (Vec::new(), Vec::new(), Vec::new());
        // One body in the middle, one near x = 0, one near the corner (L_x, L_y).
        let centres = [Vec3::new(1.0, 1.5, 0.0), Vec3::new(0.1, 1.5, 0.0), Vec3::new(-0.05, 2.95 + 3.0, 0.0)];
        p.images(&centres, &[0.1; 3], 0.3, &mut c, &mut r, &mut o);
        assert_eq!(o, vec![0, 1, 1, 2, 2, 2, 2]);
        assert!((c[2] - Vec3::new(2.1, 1.5, 0.0)).length() < 1e-12);
        assert!((c[6] - Vec3::new(1.95 - 2.0, 2.95 - 3.0, 0.0)).length() < 1e-12);
        assert!(p.check(0.9).is_none());
        assert!(p.check(1.0).unwrap().contains("along x"));
        assert!(Periodic { lengths: [0.0, 3.0] }.check(1.2).is_none());
        assert_eq!(largest_pair_reach(&[0.1, 0.7, 0.2, 0.5]), 1.2);
        assert_eq!(largest_pair_reach(&[0.3]), 0.3);
    }
}
