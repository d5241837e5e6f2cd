//! Wall-clock time spent in each phase of the step, accumulated since the last reset.

/// Seconds spent per phase, and the number of steps they cover.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepTimings {
    /// Steps timed.
    pub steps: u64,
    /// Broad phase (candidate pair rebuilds and their trigger check).
    pub broad_phase: f64,
    /// Narrow phase: the contact geometry of candidate pairs and, in the same pass, the contact
    /// laws of the body pairs (`world_forces`).
    pub narrow_phase: f64,
    /// The wall contacts' laws and the force accumulation.
    pub laws: f64,
    /// Integration (kicks, drift, rotation, sleeping).
    pub integration: f64,
}

impl StepTimings {
    /// Total seconds.
    pub fn total(&self) -> f64 {
        self.broad_phase + self.narrow_phase + self.laws + self.integration
    }
}
