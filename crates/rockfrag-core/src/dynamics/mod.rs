//! Rigid-body dynamics: body storage (structure of arrays), integrator, walls, time step,
//! energy bookkeeping, sleeping, and the [`World`] that ties them to the contact layer.
mod accumulate;
pub mod body;
pub mod contact_history;
pub mod energy;
pub mod error;
pub mod parallel;
pub mod periodic;
pub mod rotation;
pub mod sleep;
pub mod time_step;
pub mod timings;
pub mod wall;
pub mod world;
mod world_forces;
mod world_material;
mod world_step;

pub use body::{BodyDesc, BodyId};
pub use contact_history::{SavedContact, SavedContactee};
pub use energy::EnergyBalance;
pub use periodic::Periodic;
pub use error::EngineError;
pub use sleep::{SleepSettings, WakeBy};
pub use time_step::TimeStep;
pub use timings::StepTimings;
pub use wall::Wall;
pub use world::{ContactInfo, EnergyPartition, World};
pub use crate::contact::Contactee;
