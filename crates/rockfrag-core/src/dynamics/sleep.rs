//! Sleeping: a body whose speed (translational, and angular times its bounding radius) stays
//! below `speed` for `duration` seconds is put to sleep: its velocities are zeroed (the kinetic
//! energy is booked as numerical dissipation) and it is not integrated. Contacts between two
//! bodies that are asleep or fixed are frozen with their forces kept. A sleeping body wakes
//! when an awake body moving faster than `wake_speed` touches it (above `speed`, so that the
//! slight jitter of a resting neighbour does not keep a bed awake), or when the forces on it no
//! longer balance: |F + m g| > f·m g or |τ| > f·m g r, f = `unbalanced_wake` (a contact
//! under it opened, or a neighbour leans on it), so that no sleeper is left hanging in the air
//! when its support moves away slowly. This is how the part of a bed that an impact never
//! reaches costs nothing.

/// Default fraction of its weight (and of its weight times its bounding radius, for torques) by
/// which the forces on a sleeping body may be out of balance before it wakes.
pub const UNBALANCED_WAKE: f64 = 0.5;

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
}

impl Default for SleepSettings {
    fn default() -> Self {
        SleepSettings { enabled: true, speed: 1e-3, duration: 0.02, wake_speed: 1e-2, unbalanced_wake: UNBALANCED_WAKE }
    }
}
