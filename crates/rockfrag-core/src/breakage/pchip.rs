//! Monotone piecewise-cubic Hermite interpolation (PCHIP).
//!
//! Hand-written: no maintained Rust crate offers a monotone cubic interpolant (the
//! interpolation crates give linear/cubic splines that overshoot). The derivatives follow
//! Fritsch & Carlson (1980) in the form of Fritsch & Butland (1984) used by Moler's `pchip`
//! and `scipy.interpolate.PchipInterpolator`: at interior nodes the weighted harmonic mean of
//! the neighbouring secant slopes (zero where they change sign), at the ends the one-sided
//! three-point formula limited to keep monotonicity. The result is monotone wherever the data
//! are, and equal to scipy's to round-off (a Python test holds them equal).

/// A monotone cubic through strictly increasing `x` and the values `y`.
#[derive(Clone, Debug, PartialEq)]
pub struct Pchip {
    x: Vec<f64>,
    y: Vec<f64>,
    d: Vec<f64>,
}

impl Pchip {
    /// Build the interpolant; `x` strictly increasing, at least two points.
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Result<Self, String> {
        if x.len() < 2 || x.len() != y.len() {
            return Err(format!("pchip needs >= 2 points and equal lengths, got {} and {}", x.len(), y.len()));
        }
        if x.windows(2).any(|w| !(w[1] > w[0])) {
            return Err("pchip: x must be strictly increasing".into());
        }
        let n = x.len();
        let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        let m: Vec<f64> = (0..n - 1).map(|k| (y[k + 1] - y[k]) / h[k]).collect();
        let mut d = vec![0.0; n];
        if n == 2 {
            d[0] = m[0];
            d[1] = m[0];
        } else {
            for k in 1..n - 1 {
                if m[k - 1] * m[k] > 0.0 {
                    let w1 = 2.0 * h[k] + h[k - 1];
                    let w2 = h[k] + 2.0 * h[k - 1];
                    d[k] = (w1 + w2) / (w1 / m[k - 1] + w2 / m[k]);
                }
            }
            d[0] = end_slope(h[0], h[1], m[0], m[1]);
            d[n - 1] = end_slope(h[n - 2], h[n - 3], m[n - 2], m[n - 3]);
        }
        Ok(Pchip { x, y, d })
    }

    /// The value at `t` (clamped to the node range).
    pub fn eval(&self, t: f64) -> f64 {
        let n = self.x.len();
        let t = t.clamp(self.x[0], self.x[n - 1]);
        let k = self.x.partition_point(|&xk| xk <= t).clamp(1, n - 1) - 1;
        let h = self.x[k + 1] - self.x[k];
        let s = (t - self.x[k]) / h;
        let (h00, h10) = ((1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s), s * (1.0 - s) * (1.0 - s));
        let (h01, h11) = (s * s * (3.0 - 2.0 * s), s * s * (s - 1.0));
        h00 * self.y[k] + h10 * h * self.d[k] + h01 * self.y[k + 1] + h11 * h * self.d[k + 1]
    }

    /// The node abscissae.
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// The node values.
    pub fn y(&self) -> &[f64] {
        &self.y
    }
}

/// One-sided three-point end derivative, limited so the end interval stays monotone
/// (Moler, Numerical Computing with MATLAB, §3.4).
fn end_slope(h0: f64, h1: f64, m0: f64, m1: f64) -> f64 {
    let d = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1);
    if d.signum() != m0.signum() || m0 == 0.0 {
        0.0
    } else if m0.signum() != m1.signum() && d.abs() > 3.0 * m0.abs() {
        3.0 * m0
    } else {
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_cubics_nodes_and_stays_monotone() {
        let x = vec![0.0, 1.0, 2.0, 3.0, 4.5];
        let y = vec![0.0, 0.1, 0.1, 0.8, 1.0];
        let p = Pchip::new(x.clone(), y.clone()).unwrap();
        for (xi, yi) in x.iter().zip(&y) {
            assert!((p.eval(*xi) - yi).abs() < 1e-15);
        }
        let mut prev = -1.0;
        for i in 0..=450 {
            let v = p.eval(i as f64 / 100.0);
            assert!(v >= prev - 1e-15, "not monotone at {i}");
            prev = v;
        }
        // The flat segment stays flat (zero derivatives at both of its ends).
        assert!((p.eval(1.5) - 0.1).abs() < 1e-15);
        // Straight-line data is reproduced exactly.
        let q = Pchip::new(vec![0.0, 1.0, 3.0], vec![1.0, 3.0, 7.0]).unwrap();
        assert!((q.eval(2.2) - 5.4).abs() < 1e-14);
        assert!(Pchip::new(vec![0.0, 0.0], vec![1.0, 2.0]).is_err());
    }
}
