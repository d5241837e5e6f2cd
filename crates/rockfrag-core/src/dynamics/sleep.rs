//! Sleeping: a body whose speed (translational, and angular times its bounding radius) stays
//! below `speed` for `duration` seconds is put to sleep: its velocities are zeroed (the kinetic
//! energy is booked as numerical dissipation) and it is not integrated. Contacts between two
//! bodies that are asleep or fixed are frozen with their forces kept. A sleeping body wakes
//! when an awake body moving faster than `wake_speed` touches it (above `speed`, so that the
//! slight jitter of a resting neighbour does not keep a bed awake), or when the forces on it no
//! longer balance: |F + m g| > f·m g or |τ| > f·m g r, f = `unbalanced_wake` (for a body loaded
//! asleep by [`World::start_asleep`](super::World::start_asleep): |F − F_0| and |τ − τ_0|, the
//! forces it was loaded with), (a contact
//! under it opened, or a neighbour leans on it), so that no sleeper is left hanging in the air
//! when its support moves away slowly. This is how the part of a bed that an impact never
//! reaches costs nothing.
//!
//! How "out of balance" is judged is [`WakeBy`]: by the force now ([`WakeBy::Force`], the
//! default), or by the impulse of the unbalanced force since the body fell asleep
//! ([`WakeBy::Impulse`]): a sleeper wakes when that impulse would have given it a speed above
//! `wake_speed`, |∫ (F − F_0) dt| > m·v_w or |∫ (τ − τ_0) dt|·r / I_min > v_w (I_min its
//! smallest principal moment, so that the angular speed |ω| ≤ |L|/I_min is bounded from above).
//! A stiff bed carries an impact's elastic wave far beyond the rocks the block moves: its
//! forces exceed a rock's weight many times over for a few contact periods, at its front at
//! particle speeds of mm/s or less (measured on the 50 d bed of 28 650 rocks: a D = 2 m block at
//! 22 m/s woke 99.7 % of it within 5 ms of its touch by the force criterion; by the impulse, 98 %
//! within 7 ms and all within 10 ms, by when its far side moved at 1 cm/s; bench/RESULTS.md).
//! Judged by the impulse, a sleeper wakes when the
//! passing wave would have moved it as fast as a neighbour that wakes it by touch, and a
//! sleeper whose support went away still wakes, after v_w/g (1 ms for 1 cm/s).

/// Default fraction of its weight (and of its weight times its bounding radius, for torques) by
/// which the forces on a sleeping body may be out of balance before it wakes.
pub const UNBALANCED_WAKE: f64 = 0.5;

/// How the forces on a sleeper are judged out of balance (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum WakeBy {
    /// |F − F_0| > f·m g or |τ − τ_0| > f·m g r now, f = `SleepSettings::unbalanced_wake`.
    #[default]
    Force,
    /// The unbalanced impulse since it fell asleep would move it faster than `wake_speed`.
    Impulse,
}

/// Sleep settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SleepSettings {
    /// On or off (on by default).
    pub enabled: bool,
    /// Speed threshold (m/s).
    pub speed: f64,
    /// Time a body must stay below the threshold (s).
    pub duration: f64,
    /// Speed of an awake body (m/s) above which it wakes the sleeping bodies it touches.
    pub wake_speed: f64,
    /// Fraction of its weight (and of its weight times its bounding radius, for torques) by
    /// which the forces on a sleeper may be out of balance before it wakes (default
    /// [`UNBALANCED_WAKE`]; the bed deposition uses less, so that no sleeper is left leaning).
    pub unbalanced_wake: f64,
    /// How a sleeper's forces are judged out of balance.
    pub wake_by: WakeBy,
}

impl Default for SleepSettings {
    fn default() -> Self {
        SleepSettings { enabled: true, speed: 1e-3, duration: 0.02, wake_speed: 1e-2, unbalanced_wake: UNBALANCED_WAKE, wake_by: WakeBy::Force }
    }
}

impl super::World {
    /// Put the bodies `ids` to sleep at rest where they are, with the contact forces of their
    /// present overlaps: the pairs are rebuilt and every force evaluated once (as the first step
    /// would), then the bodies stop and sleep, and their contacts with each other stay frozen with
    /// those forces (see the module documentation). A settled bed loaded this way costs nothing
    /// until something wakes it: an awake body faster than `wake_speed` touching it, or its
    /// forces changing by more than `unbalanced_wake` of its weight from those it was loaded with
    /// (`Bodies::held_at`). Not from its weight: loaded from a bed file without its contact
    /// history (`World::restore_contact_history`), a rock's contacts have no tangential springs,
    /// and the normal forces alone leave it out of balance by 0.3–0.8 of its weight (quartiles
    /// measured on a deposited 96-rock bed; up to 1.5), which the awake rock takes up by slipping
    /// a few µm, ringing at ~1 cm/s (and waking its neighbours) as it does.
    pub fn start_asleep(&mut self, ids: &[super::BodyId]) -> Result<(), super::EngineError> {
        let indices = ids.iter().map(|&id| self.body_index(id).ok_or(super::EngineError::UnknownBody(id))).collect::<Result<Vec<_>, _>>()?;
        super::parallel::in_pool(|| self.refresh_forces())?;
        for i in indices {
            self.stop(i);
            let b = &mut self.bodies;
            b.fall_asleep(i, Some((b.forces[i], b.torques[i])));
        }
        Ok(())
    }
}
