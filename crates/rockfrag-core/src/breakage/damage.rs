//! Damage accumulation of one breakable body (spec §4).
use super::formulas::breakage_probability;
use crate::material::BreakageParams;
use crate::rng;
use rand::RngExt;

/// Cumulative specific energy with the loading-peak rule, and the body's strength U.
///
/// Each step, with the current specific contact energy e_c (J/kg) and the body's E_min:
/// while e_c > E_min and e_c exceeds the peak e_max reached since the last unloading,
/// `E_cum += e_c − max(e_max, E_min)` and `e_max = e_c`; when e_c drops below E_min the peak
/// is reset. Every loading event therefore adds (its peak e_c − E_min) to E_cum (spec §4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Damage {
    /// Cumulative specific energy E_cum (J/kg).
    pub e_cum: f64,
    /// Peak e_c since the last unloading below E_min (J/kg).
    pub peak: f64,
    /// Strength U in [0, 1): the body breaks at the first instant P(E_cum) > U.
    pub strength: f64,
    /// e_c of the last update (J/kg): whether the load is still rising.
    pub last: f64,
}

impl Damage {
    /// Undamaged, with strength `strength`.
    pub fn new(strength: f64) -> Self {
        Damage { e_cum: 0.0, peak: 0.0, strength, last: 0.0 }
    }

    /// Undamaged, with the strength U ~ Uniform(0, 1) of `rng::stream(seed, "strength", body_id)`.
    pub fn for_body(seed: u64, body_id: u64) -> Self {
        Damage::new(rng::stream(seed, "strength", body_id).random::<f64>())
    }

    /// Advance by one step with the current specific contact energy `e_c` and minimum energy
    /// `e_min` (J/kg); returns the increment of E_cum.
    pub fn update(&mut self, e_c: f64, e_min: f64) -> f64 {
        self.last = e_c;
        if e_c < e_min {
            self.peak = 0.0;
            return 0.0;
        }
        let floor = self.peak.max(e_min);
        self.peak = self.peak.max(e_c);
        if e_c > floor {
            self.e_cum += e_c - floor;
            e_c - floor
        } else {
            0.0
        }
    }

    /// Start from a loading already under way: E_cum grows by `e_c` (J/kg, the specific work
    /// of the overlaps a newborn fragment is charged with) and the peak of the current event is
    /// `e_c`, so the rest of the event adds only what exceeds it.
    pub fn charge(&mut self, e_c: f64) {
        self.e_cum += e_c;
        self.peak = e_c;
        self.last = e_c;
    }

    /// P(E_cum) for a body of size `size` (m).
    pub fn probability(&self, size: f64, p: &BreakageParams) -> f64 {
        breakage_probability(self.e_cum, size, p)
    }

    /// Whether the body breaks now: P(E_cum) > U.
    pub fn breaks(&self, size: f64, p: &BreakageParams) -> bool {
        self.probability(size, p) > self.strength
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// e_c history of a triangular loading pulse 0 → peak → 0 in `n` steps each way.
    fn pulse(peak: f64, n: usize) -> impl Iterator<Item = f64> {
        (0..=n).map(move |i| peak * i as f64 / n as f64).chain((0..n).rev().map(move |i| peak * i as f64 / n as f64))
    }

    #[test]
    fn loading_events_add_peak_minus_emin() {
        let mut d = Damage::new(0.5);
        for e in pulse(300.0, 50).chain(pulse(300.0, 37)) {
            d.update(e, 100.0);
        }
        assert!((d.e_cum - 2.0 * 200.0).abs() < 1e-12, "{}", d.e_cum);
        // A load that never exceeds E_min adds nothing.
        let mut q = Damage::new(0.5);
        for e in pulse(99.9, 40) {
            q.update(e, 100.0);
        }
        assert_eq!(q.e_cum, 0.0);
        // Partial unloading that stays above E_min is one event: only the new peak counts.
        let mut r = Damage::new(0.5);
        for e in [150.0, 300.0, 200.0, 250.0, 400.0, 120.0, 0.0] {
            r.update(e, 100.0);
        }
        assert!((r.e_cum - 300.0).abs() < 1e-12);
    }

    #[test]
    fn a_charged_body_counts_its_birth_work_once() {
        let mut d = Damage::new(0.5);
        d.charge(250.0);
        assert_eq!(d.e_cum, 250.0);
        // The event goes on to 300: only the 50 above the charged peak is added.
        for e in [260.0, 300.0, 200.0, 50.0] {
            d.update(e, 100.0);
        }
        assert!((d.e_cum - 300.0).abs() < 1e-12, "{}", d.e_cum);
    }

    #[test]
    fn strengths_are_uniform_and_reproducible() {
        assert_eq!(Damage::for_body(3, 9).strength, Damage::for_body(3, 9).strength);
        let n = 20000;
        let mean: f64 = (0..n).map(|i| Damage::for_body(11, i).strength).sum::<f64>() / n as f64;
        assert!((mean - 0.5).abs() < 4.0 * (1.0 / 12.0f64 / n as f64).sqrt(), "{mean}");
    }
}
