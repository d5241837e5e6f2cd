//! A world's contact history taken out and put back: what a bed file keeps so that a loaded bed
//! restarts where its deposition stopped. A contact's force is F_n(δ) along the normal plus the
//! tangential spring, a history variable (the elastic tangential displacement times K_t, capped
//! by μ F_n: `contact::tangential_law`). Rebuilt from positions alone, every contact's spring is
//! zero and a settled rock is out of balance by the friction that held it (0.3–0.8 of its
//! weight, quartiles measured on a deposited 96-rock bed); woken, it rings at ~1 cm/s on its
//! fresh springs and wakes its neighbours in turn (measured on a 1651-rock bed loaded asleep:
//! all woke within 2 ms of a 0.4 m block's touch, 1074 of 1649 wakes by an awake neighbour at
//! 1–5 cm/s of rotation). The springs are what is kept. The normal law's history (δ_max of
//! Walton–Braun) is not: a bed is settled elastically (ε = 1, `scenario::deposit`, step 5), so its
//! contacts lie on the loading line F = K δ, which is what a fresh contact adopts. Nor is the
//! overlap-volume contact's twisting moment (`contact::twisting_law`): a bed of `Volume`
//! contacts restarts with it at zero.
use super::body::BodyId;
use super::error::EngineError;
use super::world::World;
use crate::contact::history::{Contactee, PairState};
use crate::math::Vec3;
use std::collections::HashMap;

/// What a kept contact touches, by position: a body of the list of ids the history was taken
/// with, or a wall counted from the first wall given.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SavedContactee {
    /// The body at this position in the list of ids.
    Body(usize),
    /// The wall at this index counted from the first wall given.
    Wall(usize),
}

/// The history of one touching contact (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SavedContact {
    /// Position of body a in the list of ids.
    pub a: usize,
    /// What a touches.
    pub b: SavedContactee,
    /// Tangential spring force on a (N).
    pub spring: Vec3,
}

impl World {
    /// The touching contacts among the bodies `ids` and of those bodies with the walls from
    /// `first_wall` on, each with its tangential spring, by position in `ids` (see the module
    /// documentation). Contacts with other bodies or walls are left out.
    pub fn contact_history(&self, ids: &[BodyId], first_wall: usize) -> Vec<SavedContact> {
        let position: HashMap<BodyId, usize> = ids.iter().enumerate().map(|(k, &id)| (id, k)).collect();
        self.pairs
            .states
            .iter()
            .chain(&self.wall_pairs.states)
            .filter(|p| p.geometry.is_some())
            .filter_map(|p| {
                let a = *position.get(&p.a)?;
                let b = match p.b {
                    Contactee::Body(id) => SavedContactee::Body(*position.get(&id)?),
                    Contactee::Wall(w) => SavedContactee::Wall(w.checked_sub(first_wall)?),
                };
                Some(SavedContact { a, b, spring: p.spring })
            })
            .collect()
    }

    /// Put back the contact history `saved` taken by [`World::contact_history`] from bodies that
    /// are now `ids` (same positions) and walls from `first_wall` on: the pairs are rebuilt and
    /// evaluated (a newborn body adopts its overlaps, as always), each kept spring is set on its
    /// pair, and the forces are evaluated again with it (the spring turned into the tangent plane
    /// and capped by μ F_n, as every step does). A kept contact that does not touch now is
    /// skipped: a contact that opened has no history. The spring energy put back is booked under
    /// `restructured`, as the adopted overlaps are. Returns how many contacts were restored. An id
    /// or position out of range is an error and changes nothing.
    pub fn restore_contact_history(&mut self, ids: &[BodyId], first_wall: usize, saved: &[SavedContact]) -> Result<usize, EngineError> {
        let body = |k: usize| -> Result<BodyId, EngineError> {
            ids.get(k).copied().ok_or(EngineError::InvalidInput { name: "contact history body", value: k.to_string(), allowed: "a position in the list of bed bodies" })
        };
        let mut keyed = Vec::with_capacity(saved.len());
        for c in saved {
            let a = body(c.a)?;
            self.body_index(a).ok_or(EngineError::UnknownBody(a))?;
            keyed.push(match c.b {
                SavedContactee::Body(k) => {
                    let b = body(k)?;
                    self.body_index(b).ok_or(EngineError::UnknownBody(b))?;
                    // Pairs are keyed by the lower id; the spring is the force on a.
                    if a < b { (a, Contactee::Body(b), c.spring) } else { (b, Contactee::Body(a), -c.spring) }
                }
                SavedContactee::Wall(w) => {
                    let wall = first_wall + w;
                    if wall >= self.walls.len() {
                        return Err(EngineError::InvalidInput { name: "contact history wall", value: w.to_string(), allowed: "a wall of the bed's box" });
                    }
                    (a, Contactee::Wall(wall), c.spring)
                }
            });
        }
        super::parallel::in_pool(|| self.refresh_forces())?;
        let elastic_before: f64 = self.pairs.states.iter().chain(&self.wall_pairs.states).map(|p| p.elastic).sum();
        let mut restored = 0;
        for (a, b, spring) in keyed {
            let states = if matches!(b, Contactee::Body(_)) { &mut self.pairs.states } else { &mut self.wall_pairs.states };
            if let Ok(k) = states.binary_search_by(|p: &PairState| p.key().cmp(&(a, b))) {
                let p = &mut states[k];
                if p.geometry.is_some() {
                    p.spring = spring;
                    restored += 1;
                }
            }
        }
        self.forces_valid = false;
        super::parallel::in_pool(|| self.refresh_forces())?;
        let elastic_after: f64 = self.pairs.states.iter().chain(&self.wall_pairs.states).map(|p| p.elastic).sum();
        self.restructured -= elastic_after - elastic_before;
        Ok(restored)
    }
}
