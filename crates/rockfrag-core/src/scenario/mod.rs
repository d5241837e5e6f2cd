//! Scenarios composed from the engine: the rock bed deposition (spec §1.2) and the drop-weight
//! test (spec §7).
mod bed;
mod deposit;
pub mod drop_weight;
mod lattice;

pub use bed::{Bed, BedRock};
pub use deposit::{deposit_bed, mirror_tiles, rest_bed, tile_bed, tiled_spec, BedSpec, Deposit, DepositProgress, DepositSettings, Progress, StageReport, MAX_TILES};
