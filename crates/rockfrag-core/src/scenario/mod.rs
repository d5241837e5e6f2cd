//! Scenarios composed from the engine: the drop-weight test (spec §7).
pub mod drop_weight;
