//! Scenarios composed from the engine: the rock bed deposition (spec §1.2).
mod bed;
mod deposit;
mod lattice;

pub use bed::{Bed, BedRock};
pub use deposit::{deposit_bed, BedSpec, Deposit, DepositProgress, DepositSettings, Progress, StageReport};
