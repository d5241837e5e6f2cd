//! The breakage model inside a running simulation (spec §4): per-step damage accumulation of
//! every breakable body, the breakage decision, replacement of a broken body by its fragments,
//! the event log, and the E_cum(t) record of the tracked block.
use super::choices::{CellWeights, FinesPolicy, GeneratorLayout, NewbornLoading, T10Energy};
use super::damage::Damage;
use super::formulas::{minimum_energy, t10};
use super::fragmenter::{fragment, CellRules};
use super::invariants::Before;
use super::progeny::ProgenyCurve;
use super::targets::target_sizes;
use crate::dynamics::{BodyDesc, BodyId, EnergyPartition, EngineError, World};
use crate::math::{Rot3, Vec3};
use crate::rng;
use std::collections::HashMap;

/// Settings of the breakage model.
#[derive(Clone, Debug, PartialEq)]
pub struct BreakageSettings {
    /// Seed of the strength and fragment streams (`rng::stream(seed, "strength", body_id)`).
    pub seed: u64,
    /// How a contact's loading work is shared between its bodies.
    pub energy_partition: EnergyPartition,
    /// Minimum fragment size as a fraction of the original block's size, in (0, 1): no smaller
    /// fragment is made, and a fragment no larger than it never breaks.
    pub min_fragment_fraction: f64,
    /// What happens to material finer than the minimum fragment size.
    pub fines: FinesPolicy,
    /// Which energy sets t10 and the progeny.
    pub t10_energy: T10Energy,
    /// How newborn fragments enter the contacts they are born into.
    pub newborn_loading: NewbornLoading,
    /// Where the Laguerre generators go.
    pub generators: GeneratorLayout,
    /// How the Laguerre cells are weighted.
    pub weights: CellWeights,
    /// Probe mode: record E_cum and P, never break.
    pub probe: bool,
    /// Share of the parent's E_cum a fragment starts with, in [0, 1] (0: fresh, the default).
    pub inherit_damage: f64,
    /// Conditional sampling of the original bodies' breakage, in (0, 1] (1: off, the default):
    /// their strengths are U·s, U ~ Uniform(0, 1). A body whose largest P(E_cum) over the run
    /// is P_j ≤ s then breaks with probability P_j/s, at the instant P(E_cum) crosses a strength
    /// uniform in (0, P_j) given that it breaks: the broken bodies are a rejection sample of the
    /// population of broken bodies (each trajectory weighted by its P_j, as without scaling),
    /// s/mean(P_j) times as many per run. Exact only while every P_j ≤ s; P itself is then
    /// not the fraction broken (use s = 1, or the probe estimator mean P_j). Fragments keep
    /// unscaled strengths.
    pub strength_scale: f64,
    /// Check at every breakage that mass, volume, linear and angular momentum are conserved
    /// (see [`invariants`](super::invariants)); a miss stops the step with
    /// [`EngineError::BreakageInvariant`]. Off by default (costs one pass over the fragments).
    pub check_invariants: bool,
}

impl Default for BreakageSettings {
    fn default() -> Self {
        BreakageSettings {
            seed: 0,
            energy_partition: EnergyPartition::Compliance,
            min_fragment_fraction: 0.05,
            fines: FinesPolicy::default(),
            t10_energy: T10Energy::default(),
            newborn_loading: NewbornLoading::Adopt,
            generators: GeneratorLayout::Shells,
            weights: CellWeights::Targets,
            probe: false,
            inherit_damage: 0.0,
            strength_scale: 1.0,
            check_invariants: false,
        }
    }
}

impl BreakageSettings {
    /// Check the ranges; the error names the setting.
    pub fn validate(&self) -> Result<(), EngineError> {
        let f = self.min_fragment_fraction;
        if !(f > 0.0 && f < 1.0) {
            return Err(EngineError::InvalidInput { name: "breakage.min_fragment_fraction", value: f.to_string(), allowed: "in (0, 1)" });
        }
        let s = self.inherit_damage;
        if !(0.0..=1.0).contains(&s) {
            return Err(EngineError::InvalidInput { name: "breakage.inherit_damage", value: s.to_string(), allowed: "in [0, 1]" });
        }
        let s = self.strength_scale;
        if !(s > 0.0 && s <= 1.0) {
            return Err(EngineError::InvalidInput { name: "breakage.strength_scale", value: s.to_string(), allowed: "in (0, 1]" });
        }
        Ok(())
    }
}

/// One breakage.
#[derive(Clone, Debug, PartialEq)]
pub struct BreakageEvent {
    /// Simulated time (s).
    pub time: f64,
    /// The broken body.
    pub parent_id: BodyId,
    /// Its size (m).
    pub parent_size: f64,
    /// Its cumulative specific energy at breakage (J/kg).
    pub e_cum: f64,
    /// t10 of its progeny.
    pub t10: f64,
    /// The contact point that delivered the most loading work (m).
    pub contact_point: Vec3,
    /// The fragments' ids (the parent's own id when nothing split off: every child was below
    /// the minimum fragment size and absorbed, and the body, left as it was, cannot break again).
    pub fragment_ids: Vec<BodyId>,
    /// Sizes (m) of the fragments, in the order of `fragment_ids`.
    pub fragment_sizes: Vec<f64>,
    /// Volume booked as fines (m³; 0 with the absorb policy).
    pub fines_volume: f64,
}

/// Damage and lineage of one breakable body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyDamage {
    /// E_cum, peak and strength.
    pub damage: Damage,
    /// Generation: 0 for an original body, parent's + 1 for a fragment.
    pub generation: u32,
    /// Size of the original (generation-0) body this one came from (m).
    pub original_size: f64,
    /// Breakage decided (P(E_cum) > U) and waiting for the stressing event's peak
    /// ([`T10Energy::EventPeak`]).
    pub decided: bool,
    /// A newborn fragment to be charged with the loading work of its birth overlaps at its
    /// first update ([`NewbornLoading::Charge`]).
    pub to_charge: bool,
}

/// The breakage model of a simulation.
#[derive(Clone, Debug)]
pub struct BreakageModel {
    settings: BreakageSettings,
    bodies: HashMap<BodyId, BodyDamage>,
    events: Vec<BreakageEvent>,
    tracked: Option<BodyId>,
    history: Vec<(f64, f64)>,
}

impl BreakageModel {
    /// A model with `settings` (validated); `world` gets the energy partition.
    pub fn new(settings: BreakageSettings, world: &mut World) -> Result<Self, EngineError> {
        settings.validate()?;
        world.set_energy_partition(settings.energy_partition);
        world.set_charge_newborns(settings.newborn_loading == NewbornLoading::Charge);
        Ok(BreakageModel { settings, bodies: HashMap::new(), events: Vec::new(), tracked: None, history: Vec::new() })
    }

    /// The settings.
    pub fn settings(&self) -> &BreakageSettings {
        &self.settings
    }

    /// Every breakage so far, in time order.
    pub fn events(&self) -> &[BreakageEvent] {
        &self.events
    }

    /// Damage state of a breakable body seen by the model (after its first update).
    pub fn body(&self, id: BodyId) -> Option<&BodyDamage> {
        self.bodies.get(&id)
    }

    /// Track `id` (the block): its E_cum(t), then that of its largest fragment, is recorded.
    /// Without a call, the first breakable body (in index order) at the first update is tracked.
    pub fn track(&mut self, id: BodyId) {
        self.tracked = Some(id);
    }

    /// The tracked body now.
    pub fn tracked(&self) -> Option<BodyId> {
        self.tracked
    }

    /// (time, E_cum) of the tracked body at every step where it changed (and at its start).
    pub fn e_cum_history(&self) -> &[(f64, f64)] {
        &self.history
    }

    /// One update after a world step: accumulate damage, break what fails, record.
    pub fn update(&mut self, world: &mut World) -> Result<(), EngineError> {
        let mut failing = Vec::new();
        let (ids, flags, masses, sizes, energies) =
            (world.body_ids(), world.breakable_flags(), world.masses(), world.sizes(), world.loading_energies());
        let materials = world.body_materials();
        for i in 0..ids.len() {
            if !flags[i] {
                continue;
            }
            let Some(params) = world.materials()[materials[i]].breakage.as_ref() else { continue };
            let seed = self.settings.seed;
            let scale = self.settings.strength_scale;
            let state = self.bodies.entry(ids[i]).or_insert_with(|| BodyDamage {
                damage: Damage { strength: scale * Damage::for_body(seed, ids[i]).strength, ..Damage::for_body(seed, ids[i]) },
                generation: 0,
                original_size: sizes[i],
                decided: false,
                to_charge: false,
            });
            let before = state.damage.e_cum;
            let (e_c, e_min) = (energies[i] / masses[i], minimum_energy(sizes[i], params));
            let rising = e_c > state.damage.last;
            if std::mem::take(&mut state.to_charge) {
                state.damage.charge(e_c);
            } else {
                state.damage.update(e_c, e_min);
            }
            let may_break = sizes[i] > self.settings.min_fragment_fraction * state.original_size;
            if !self.settings.probe && may_break {
                match self.settings.t10_energy {
                    T10Energy::Crossing if state.damage.breaks(sizes[i], params) => failing.push(ids[i]),
                    // Decided: break once the event stops rising (its peak is in E_cum).
                    T10Energy::EventPeak if state.decided && (!rising || e_c < e_min) => failing.push(ids[i]),
                    T10Energy::EventPeak if state.damage.breaks(sizes[i], params) => state.decided = true,
                    _ => {}
                }
            }
            if self.tracked.is_none() {
                self.tracked = Some(ids[i]);
                self.history.push((world.time(), before));
            }
            if self.tracked == Some(ids[i]) && state.damage.e_cum != before {
                self.history.push((world.time(), state.damage.e_cum));
            }
        }
        for id in failing {
            self.break_body(world, id)?;
        }
        Ok(())
    }

    /// Replace body `id` by its fragments.
    fn break_body(&mut self, world: &mut World, id: BodyId) -> Result<(), EngineError> {
        let i = world.body_index(id).ok_or(EngineError::UnknownBody(id))?;
        let state = self.bodies[&id];
        let material = world.body_materials()[i];
        let params = world.materials()[material].breakage.clone().expect("breakable bodies have breakage constants");
        let shape = world.world_shape(id).ok_or(EngineError::UnknownBody(id))?;
        let (v, w, size) = (world.velocities()[i], world.angular_velocities()[i], world.sizes()[i]);
        let before = self.settings.check_invariants.then(|| Before::of(world, i));
        let contact_point = world.body_peak_contact(id).map_or(shape.centroid(), |(p, _)| p);
        let t10 = t10(state.damage.e_cum, size, &params);
        let invalid = |msg: String| EngineError::InvalidInput { name: "breakage", value: msg, allowed: "a breakable parent" };
        let curve = ProgenyCurve::new(t10, size, &params).map_err(invalid)?;
        let min_size = self.settings.min_fragment_fraction * state.original_size;
        let mut r = rng::stream(self.settings.seed, "fragments", id);
        let mut targets = target_sizes(&curve, shape.volume(), min_size, &mut r);
        if self.settings.fines == FinesPolicy::Fragments {
            targets = targets.with_cutoff_fragments(shape.volume(), min_size);
        }
        if targets.sizes.len() < 2 && (self.settings.fines != FinesPolicy::Book || targets.fines_fraction == 0.0) {
            // Nothing to split off: every child the progeny curve asks for is below the minimum
            // fragment size and absorbed, so the body would "break" into itself, at every later
            // loading too (a larger t10 only makes the children finer). It stays as it is, with
            // its contacts and their history, and cannot break any more. The event is kept (the
            // breakage was decided: it counts for P), its one fragment the body itself.
            self.bodies.get_mut(&id).expect("followed").decided = false;
            world.set_breakable(id, false)?;
            let event = BreakageEvent { time: world.time(), parent_id: id, parent_size: size, e_cum: state.damage.e_cum, t10, contact_point, fragment_ids: vec![id], fragment_sizes: vec![size], fines_volume: 0.0 };
            self.events.push(event);
            return Ok(());
        }
        let rules = CellRules { generators: self.settings.generators, weights: self.settings.weights };
        let split = fragment(&shape, v, w, contact_point, &targets, min_size, self.settings.fines, rules, &mut r).map_err(invalid)?;
        let sizes: Vec<f64> = split.fragments.iter().map(|f| f.shape.size()).collect();
        let parts = split
            .fragments
            .into_iter()
            .map(|f| BodyDesc {
                position: f.shape.centroid(),
                shape: f.shape,
                material,
                orientation: Rot3::IDENTITY,
                velocity: f.velocity,
                angular_velocity: f.angular_velocity,
                fixed: false,
                breakable: true,
            })
            .collect();
        let new_ids = world.replace_body(id, parts)?;
        if let [only] = new_ids.as_slice() {
            // One piece left (the tessellation merged every other cell, or booked fines shrank
            // the body): the same argument as above, it cannot break any further.
            world.set_breakable(*only, false)?;
        }
        let to_charge = self.settings.newborn_loading == NewbornLoading::Charge;
        for &k in &new_ids {
            let mut damage = Damage::for_body(self.settings.seed, k);
            damage.e_cum = self.settings.inherit_damage * state.damage.e_cum;
            let body = BodyDamage { damage, generation: state.generation + 1, original_size: state.original_size, decided: false, to_charge };
            self.bodies.insert(k, body);
        }
        if self.tracked == Some(id) {
            let largest = new_ids.iter().zip(&sizes).max_by(|a, b| a.1.total_cmp(b.1)).map(|(&k, _)| k);
            self.tracked = largest;
            if let Some(k) = largest {
                self.history.push((world.time(), self.bodies[&k].damage.e_cum));
            }
        }
        let check = before.map(|b| b.check(world, &new_ids, split.fines_volume, world.materials()[material].density));
        let fines_volume = split.fines_volume;
        self.events.push(BreakageEvent { time: world.time(), parent_id: id, parent_size: size, e_cum: state.damage.e_cum, t10, contact_point, fragment_ids: new_ids, fragment_sizes: sizes, fines_volume });
        // Checked once the breakage is on the record, so a stopped run's state and event log
        // agree (the parent gone, its fragments listed).
        check.unwrap_or(Ok(()))
    }
}
