//! Stepping a [`World`]: velocity Verlet (kick–drift–kick) for translation, the symmetric
//! free-rotor splitting of `rotation` for orientation, with contact forces evaluated once per
//! step at the drifted positions.
//!
//! ```text
//! v += (F/m + g) h/2;  L += τ h/2            (kick)
//! x += v h;  q ← free_rotor(q, L, I, h)     (drift)
//! F, τ ← contacts(x, q, v, ω)               (broad phase, narrow phase, laws)
//! v += (F/m + g) h/2;  L += τ h/2            (kick)
//! ```
//! Tangential displacements use the mid-step velocities, which are exactly those of the drift.
use super::body::moving;
use super::error::EngineError;
use super::parallel::{self, each_light_mut2, each_mut2, each_mut3};
use super::rotation::{angular_velocity, free_rotor_step};
use super::world::World;
use crate::contact::history::Contactee;
use crate::math::Vec3;
use std::time::Instant;

/// Speeds above this (m/s) are taken as a numerical explosion.
const EXPLOSION_SPEED: f64 = 1e4;

impl World {
    /// Advance one time step.
    pub fn step_once(&mut self) -> Result<(), EngineError> {
        if let Some(e) = self.pending_error.take() {
            return Err(e);
        }
        self.dt = self.time_step.resolve(self.dt_bound)?;
        if !self.dt.is_finite() {
            self.dt = 0.0;
            return Err(EngineError::InvalidInput { name: "dt", value: "automatic".into(), allowed: "a moving body to derive it from, or TimeStep::Fixed" });
        }
        let h = self.dt;
        let t0 = Instant::now();
        self.refresh_forces()?;
        let t1 = Instant::now();
        self.kick(0.5 * h);
        self.drift(h);
        let t2 = Instant::now();
        if self.needs_rebuild() {
            self.rebuild_pairs();
        }
        let t3 = Instant::now();
        let (narrow, laws) = self.compute_forces(h)?;
        let t4 = Instant::now();
        self.kick(0.5 * h);
        self.update_sleep(h);
        let t5 = Instant::now();
        self.time += h;
        let tm = &mut self.timings;
        tm.steps += 1;
        tm.broad_phase += (t1 - t0).as_secs_f64() + (t3 - t2).as_secs_f64();
        tm.narrow_phase += narrow;
        tm.laws += laws;
        tm.integration += (t2 - t1).as_secs_f64() + (t5 - t4).as_secs_f64();
        Ok(())
    }

    /// After a structural change, rebuild the pairs and evaluate the forces at the current
    /// state (without moving). Bodies are only added through a structural change, so this
    /// re-evaluation is their first: from then on they are ordinary bodies.
    pub(super) fn refresh_forces(&mut self) -> Result<(), EngineError> {
        if self.pairs_dirty || !self.forces_valid {
            self.rebuild_pairs();
            self.compute_forces(0.0)?;
            self.bodies.newborn.iter_mut().for_each(|n| *n = false);
        }
        Ok(())
    }

    /// Advance `n` steps (stops at the first error).
    pub fn step(&mut self, n: usize) -> Result<(), EngineError> {
        parallel::in_pool(|| (0..n).try_for_each(|_| self.step_once()))
    }

    /// Half kick: forces and torques of the last evaluation, gravity, optional damping.
    fn kick(&mut self, h: f64) {
        let b = &mut self.bodies;
        let (g, c) = (self.gravity, self.damping);
        let damp = (-c * h).exp();
        let (masses, forces, fixed, asleep) = (&b.masses, &b.forces, &b.fixed, &b.asleep);
        let moves = |i: usize| moving(fixed, asleep, i);
        self.scratch.clear();
        self.scratch.resize(b.len(), 0.0);
        each_light_mut2(&mut b.velocities, &mut self.scratch, |i, v, lost| {
            if moves(i) {
                *v += (forces[i] / masses[i] + g) * h;
                if c > 0.0 {
                    *lost = 0.5 * masses[i] * v.length_squared() * (1.0 - damp * damp);
                    *v *= damp;
                }
            }
        });
        let (torques, q, inertia) = (&b.torques, &b.orientations, &b.inertias);
        // L, then ω from L and the rotated inertia: tens of flops a body, the costly grain.
        each_mut2(&mut b.angular_momenta, &mut b.angular_velocities, |i, l, w| {
            if moves(i) {
                *l = (*l + torques[i] * h) * damp;
                *w = angular_velocity(q[i], *l, inertia[i]);
            }
        });
        if c > 0.0 {
            // Rotational energy removed: ½ ω·L (1 − e^{−2ch}) / e^{−2ch} of the damped state.
            let rotational: f64 = (0..b.len()).filter(|&i| moves(i)).map(|i| 0.5 * b.angular_velocities[i].dot(b.angular_momenta[i]) * (1.0 / (damp * damp) - 1.0)).sum();
            self.dissipated_numerical += self.scratch.iter().sum::<f64>() + rotational;
        }
    }

    /// Drift: positions and orientations over `h` with the mid-step velocities.
    fn drift(&mut self, h: f64) {
        let b = &mut self.bodies;
        let (fixed, asleep) = (&b.fixed, &b.asleep);
        let moves = |i: usize| moving(fixed, asleep, i);
        let (v, l, inertia) = (&b.velocities, &b.angular_momenta, &b.inertias);
        // The position, the free-rotor step (sines and cosines) and ω: the costly grain.
        each_mut3(&mut b.positions, &mut b.orientations, &mut b.angular_velocities, |i, x, q, w| {
            if moves(i) {
                *x += v[i] * h;
                if l[i] != Vec3::ZERO {
                    free_rotor_step(q, l[i], inertia[i], h);
                    *w = angular_velocity(*q, l[i], inertia[i]);
                }
            }
        });
    }

    /// Whether some moving body has left its Verlet margin since the last rebuild.
    fn needs_rebuild(&self) -> bool {
        let b = &self.bodies;
        let m = self.margin_fraction;
        (0..b.len()).any(|i| b.moves(i) && (b.positions[i] - b.anchors[i]).length_squared() > (m * b.radii[i]).powi(2))
    }

    /// Rebuild the candidate pairs (bodies and walls), keeping the history of surviving pairs.
    pub(super) fn rebuild_pairs(&mut self) {
        self.store_gates();
        let b = &mut self.bodies;
        let m = 1.0 + self.margin_fraction;
        self.inflated.clear();
        self.inflated.extend(b.radii.iter().map(|r| r * m));
        let fixed = &b.fixed;
        match self.periodic {
            None => self.sweep.pairs(&b.positions, &self.inflated, |i, j| fixed[i] && fixed[j], &mut self.index_pairs),
            Some(periodic) => {
                // The cell with the images near its boundaries; a pair found through an image is
                // the pair of its two bodies (`super::periodic`).
                let reach = super::periodic::largest_pair_reach(&self.inflated);
                periodic.images(&b.positions, &self.inflated, reach, &mut self.image_centres, &mut self.image_radii, &mut self.image_origin);
                let origin = &self.image_origin;
                self.sweep.pairs(&self.image_centres, &self.image_radii, |i, j| origin[i] == origin[j] || fixed[origin[i]] && fixed[origin[j]], &mut self.index_pairs);
                for pair in &mut self.index_pairs {
                    let (i, j) = (origin[pair.0], origin[pair.1]);
                    *pair = (i.min(j), i.max(j));
                }
                self.index_pairs.sort_unstable();
                self.index_pairs.dedup();
            }
        }
        self.candidate_keys.clear();
        self.candidate_keys.extend(self.index_pairs.iter().map(|&(i, j)| (b.ids[i], i, Contactee::Body(b.ids[j]), j)));
        self.pairs.merge(&self.candidate_keys);
        self.candidate_keys.clear();
        for i in (0..b.len()).filter(|&i| !b.fixed[i]) {
            for (w, wall) in self.walls.iter().enumerate() {
                if wall.normal.dot(b.positions[i] - wall.point) < self.inflated[i] {
                    self.candidate_keys.push((b.ids[i], i, Contactee::Wall(w), w));
                }
            }
        }
        self.wall_pairs.merge(&self.candidate_keys);
        b.anchors.copy_from_slice(&b.positions);
        self.pairs_dirty = false;
    }

    /// Write the gates' clearances back into their pairs and drop the gates (before the pair
    /// list changes; the next force pass makes new ones).
    pub(super) fn store_gates(&mut self) {
        for (cache, g) in self.pairs.caches.iter_mut().zip(&self.gates) {
            cache.clearance = g.clearance;
        }
        self.gates.clear();
    }

    /// Sleep bookkeeping after the step (see `sleep`).
    fn update_sleep(&mut self, h: f64) {
        if !self.sleep.enabled {
            return;
        }
        let s = self.sleep;
        for i in 0..self.bodies.len() {
            let b = &mut self.bodies;
            if !b.moves(i) {
                continue;
            }
            if b.velocities[i].length() < s.speed && b.angular_velocities[i].length() * b.radii[i] < s.speed {
                b.quiet_time[i] += h;
                if b.quiet_time[i] >= s.duration {
                    self.stop(i);
                    self.bodies.fall_asleep(i, None);
                }
            } else {
                b.quiet_time[i] = 0.0;
            }
        }
    }

    /// Error if a moving body's state is not finite or explodes.
    pub(super) fn check_state(&self) -> Result<(), EngineError> {
        let b = &self.bodies;
        // A body passes when its squared lengths are finite and its speed at most the limit;
        // the lengths are taken only for the others (no square roots for passing bodies).
        let sound = |i: usize| [b.positions[i], b.forces[i], b.torques[i]].iter().all(|x| x.length_squared().is_finite()) && b.velocities[i].length_squared() <= EXPLOSION_SPEED * EXPLOSION_SPEED;
        for i in (0..b.len()).filter(|&i| b.moves(i) && !sound(i)) {
            let checks = [("position", b.positions[i].length()), ("contact force", b.forces[i].length()), ("torque", b.torques[i].length()), ("speed", b.velocities[i].length())];
            for (quantity, value) in checks {
                if !value.is_finite() || (quantity == "speed" && value > EXPLOSION_SPEED) {
                    return Err(EngineError::Unstable { quantity, body: b.ids[i], value, time: self.time });
                }
            }
        }
        Ok(())
    }
}
