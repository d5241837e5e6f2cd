//! A simulation: a [`World`] plus what drives it over time. The breakage model hooks in here
//! (it inspects loading energies after each step and replaces bodies that break).
use crate::breakage::{BreakageModel, BreakageSettings};
use crate::dynamics::parallel::in_pool;
use crate::dynamics::{EngineError, World};

/// A running simulation.
pub struct Simulation {
    /// The bodies, walls and contacts.
    pub world: World,
    /// The breakage model, when enabled: updated after every step.
    pub breakage: Option<BreakageModel>,
}

impl Simulation {
    /// Wrap a world.
    pub fn new(world: World) -> Self {
        Simulation { world, breakage: None }
    }

    /// Switch the breakage model on (spec §4) with `settings`.
    pub fn enable_breakage(&mut self, settings: BreakageSettings) -> Result<(), EngineError> {
        self.breakage = Some(BreakageModel::new(settings, &mut self.world)?);
        Ok(())
    }

    /// One world step, then the breakage update.
    fn step_once(&mut self) -> Result<(), EngineError> {
        self.world.step_once()?;
        match self.breakage.as_mut() {
            Some(b) => b.update(&mut self.world),
            None => Ok(()),
        }
    }

    /// Advance `n` steps.
    pub fn step(&mut self, n: usize) -> Result<(), EngineError> {
        in_pool(|| (0..n).try_for_each(|_| self.step_once()))
    }

    /// Advance by `duration` seconds: ceil(duration / dt) steps (the time step may change when
    /// bodies are added, so it is re-read after every step).
    pub fn run(&mut self, duration: f64) -> Result<(), EngineError> {
        if !(duration >= 0.0 && duration.is_finite()) {
            return Err(EngineError::InvalidInput { name: "duration", value: duration.to_string(), allowed: ">= 0 and finite" });
        }
        let end = self.world.time() + duration;
        in_pool(|| {
            while self.world.time() < end * (1.0 - 1e-12) {
                self.step_once()?;
            }
            Ok(())
        })
    }
}
