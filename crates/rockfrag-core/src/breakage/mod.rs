//! Breakage model of the study (spec §4): Ab-T10 / Vogel–Peukert / Shi–Kojovic instantaneous
//! breakage.
//!
//! - [`formulas`]: minimum energy, breakage probability, t10, t_n (pure functions of the
//!   material's [`BreakageParams`](crate::material::BreakageParams)).
//! - [`progeny`]: the cumulative passing curve of the progeny (monotone cubic in log size).
//! - [`pchip`]: the monotone piecewise-cubic interpolant it uses.
//! - [`targets`]: fragment target sizes drawn from the progeny curve.
//! - [`fragmenter`]: the Laguerre tessellation of a parent into fragments.
//! - [`model`]: the model inside a simulation (damage per step, breakage, events, E_cum(t)).
//! - [`invariants`]: the conservation checks of a breakage (mass, volume, momenta), on request.
//! - [`damage`]: the per-body damage state machine (E_cum with the loading-peak rule, strength U).
//! - [`choices`]: the open modelling choices of the breakage step, each a setting with its source.
pub mod choices;
pub mod damage;
pub mod formulas;
pub mod fragmenter;
pub mod invariants;
pub mod model;
pub mod pchip;
pub mod progeny;
pub mod targets;

pub use damage::Damage;
pub use choices::{CellWeights, FinesPolicy, GeneratorLayout, NewbornLoading, T10Energy};
pub use fragmenter::{fragment, CellRules, Fragment, Fragmentation};
pub use formulas::{breakage_probability, minimum_energy, t10, tn};
pub use model::{BodyDamage, BreakageEvent, BreakageModel, BreakageSettings};
pub use progeny::ProgenyCurve;
pub use targets::target_sizes;
