//! Time step: automatic from the stiffest contact and the smallest mass, or fixed (spec §3).
//!
//! Stability bound `dt_max = min_i sqrt(m_i / K_i)`, where K_i is the stiffest unloading
//! stiffness a contact on moving body i can have: its particle stiffness K_p,i in series with
//! the stiffest partner (any body, itself included, or any wall seen from its size), divided
//! by ε_min² (K_nu = K_nl / ε²), times 2 for the smooth-maximum wall contacts through several
//! vertices (up to N^(2/p) stiffer, see `contact::smooth_max`; 2 covers N ≤ 16). For a pair of equal bodies this keeps ω·dt ≤ √2 < 2, the
//! leapfrog limit, with room for several simultaneous contacts. `Auto` uses `safety · dt_max`.
use super::error::EngineError;

/// Default safety factor c of dt = c · sqrt(m_min / K_max).
pub const DEFAULT_SAFETY: f64 = 0.15;

/// How the time step is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeStep {
    /// dt = safety · sqrt(m_min / K_max), re-evaluated when bodies are added or removed.
    Auto {
        /// The factor c in (0, 1].
        safety: f64,
    },
    /// A user-given dt (s); refused if above the stability bound.
    Fixed(f64),
}

impl Default for TimeStep {
    fn default() -> Self {
        TimeStep::Auto { safety: DEFAULT_SAFETY }
    }
}

impl TimeStep {
    /// Check the setting itself (not yet against the bound).
    pub fn validate(&self) -> Result<(), EngineError> {
        match *self {
            TimeStep::Auto { safety } if !(safety > 0.0 && safety <= 1.0) => {
                Err(EngineError::InvalidInput { name: "time_step.safety", value: safety.to_string(), allowed: "in (0, 1]" })
            }
            TimeStep::Fixed(dt) if !(dt > 0.0 && dt.is_finite()) => {
                Err(EngineError::InvalidInput { name: "dt", value: dt.to_string(), allowed: "> 0 and finite" })
            }
            _ => Ok(()),
        }
    }

    /// The step to use given the stability bound, or the refusal error.
    pub fn resolve(&self, bound: f64) -> Result<f64, EngineError> {
        match *self {
            TimeStep::Auto { safety } => Ok(safety * bound),
            TimeStep::Fixed(dt) if dt > bound => Err(EngineError::TimeStepTooLarge { dt, bound }),
            TimeStep::Fixed(dt) => Ok(dt),
        }
    }
}

/// sqrt(m / K) for a body of mass `mass`, particle stiffness `k_body`, stiffest partner
/// `k_partner` and smallest restitution `restitution`.
pub fn body_bound(mass: f64, k_body: f64, k_partner: f64, restitution: f64) -> f64 {
    let k_unloading = 2.0 * k_body * k_partner / (k_body + k_partner) / (restitution * restitution);
    (mass / k_unloading).sqrt()
}
