//! Accumulation of the pair forces onto the bodies, on two threads with the same sums on any
//! number of threads: the pair list is cut into two fixed halves (the first half of the body
//! pairs; the second half and the wall pairs), each summed in pair order, the first into the
//! bodies' arrays and the second into arrays of its own, which are then added to the first
//! (a body's force is the first half's sum plus the second's, however many threads there
//! are). Each half reads its pairs in order, as a serial loop would. The pairs' energy terms
//! are booked for pairs evaluated this step (one body moving before any waking), per half,
//! and added in half order; waking by a fast neighbour then runs over the touching pairs in
//! pair order, reading only their gates (`PairGate::touching`).
//!
//! A sleeping body none of whose pairs was evaluated this step keeps its sums: its pairs are
//! all frozen with the forces they had when it was last summed (a pair of two bodies at rest is
//! not re-evaluated, and the broad phase never drops a touching pair of bodies that have not
//! moved), so the sum would come out the same. Only the bodies that move or touch an evaluated
//! pair (`HalfSums::summed`) are summed, and a pair is read only if one of its bodies is: a bed
//! asleep costs the pass over the gates and the bodies' flags, not the reading of its pairs
//! (measured on the 41 275-rock bed, see bench/RESULTS.md). The sums of the bodies summed are
//! those of every pair in order, as before: the same bits.
use super::body::{moving, Bodies};
use super::parallel::prefetch;
use super::periodic::Periodic;
use super::sleep::WakeBy;
use super::world::World;
use crate::contact::history::{Contactee, PairGate, PairState};
use crate::math::Vec3;

/// Per-body sums of the second half of the pairs, and which bodies are summed this step.
#[derive(Clone, Debug, Default)]
pub(super) struct HalfSums {
    forces: Vec<Vec3>,
    torques: Vec<Vec3>,
    loading: Vec<f64>,
    peaks: Vec<Option<(Vec3, f64)>>,
    /// Whether body i is summed this step: it is not asleep, it fell asleep since the last
    /// accumulation, or a pair of it was evaluated.
    summed: Vec<bool>,
    /// The sleep flags after the last accumulation; empty after a structural change (the
    /// indices moved: every body is summed once).
    was_asleep: Vec<bool>,
}

impl HalfSums {
    /// Forget which bodies slept (the bodies' indices changed): all are summed next time.
    pub(super) fn forget(&mut self) {
        self.was_asleep.clear();
    }
}

/// Where one half's sums go: the bodies' own arrays or a [`HalfSums`].
struct Sums<'a> {
    forces: &'a mut [Vec3],
    torques: &'a mut [Vec3],
    loading: &'a mut [f64],
    peaks: &'a mut [Option<(Vec3, f64)>],
}

impl Sums<'_> {
    /// Zero the sums of the bodies summed.
    fn clear(&mut self, summed: &[bool]) {
        for i in (0..summed.len()).filter(|&i| summed[i]) {
            self.forces[i] = Vec3::ZERO;
            self.torques[i] = Vec3::ZERO;
            self.loading[i] = 0.0;
            self.peaks[i] = None;
        }
    }

    /// Add loading work `work` delivered to body i at `point`.
    fn load(&mut self, i: usize, point: Vec3, work: f64) {
        self.loading[i] += work;
        if self.peaks[i].is_none_or(|(_, w)| work > w) {
            self.peaks[i] = Some((point, work));
        }
    }
}

/// The energy terms of the pairs of one half: hysteresis, friction and contact-damping
/// dissipation, and the spring energy adopted by pairs with a newborn body.
#[derive(Clone, Copy, Debug, Default)]
struct Booked {
    normal: f64,
    friction: f64,
    damping: f64,
    adopted: f64,
}

/// Which bodies move and which are newborn; where they are (for a pair's point on b's own
/// image in a periodic world).
struct Flags<'a> {
    fixed: &'a [bool],
    asleep: &'a [bool],
    newborn: &'a [bool],
    positions: &'a [Vec3],
    periodic: Option<Periodic>,
}

impl Flags<'_> {
    fn moves(&self, i: usize) -> bool {
        moving(self.fixed, self.asleep, i)
    }
}

/// Sum the touching pairs among `pairs` (those that have a geometry) into `sums`, in order, for
/// the bodies summed.
fn sum_pairs<'p>(pairs: impl Iterator<Item = &'p PairState>, flags: &Flags, summed: &[bool], sums: &mut Sums) -> Booked {
    let mut booked = Booked::default();
    for p in pairs {
        let Some(g) = p.geometry else { continue };
        let (ia, ib) = (p.ia, p.ib);
        let is_body = matches!(p.b, Contactee::Body(_));
        if flags.moves(ia) || is_body && flags.moves(ib) {
            booked.normal += p.dissipated_normal;
            booked.friction += p.dissipated_friction;
            booked.damping += p.dissipated_damping;
        }
        if flags.newborn[ia] || is_body && flags.newborn[ib] {
            booked.adopted += p.adopted;
        }
        if summed[ia] {
            sums.forces[ia] += p.force_a;
            sums.torques[ia] += p.torque_a;
            sums.load(ia, g.point, p.share_a * p.loading_work);
        }
        if is_body && summed[ib] {
            sums.forces[ib] -= p.force_a;
            sums.torques[ib] += p.torque_b;
            let shift = flags.periodic.map_or(Vec3::ZERO, |q| q.image(flags.positions[ia], flags.positions[ib]));
            sums.load(ib, g.point - shift, p.share_b * p.loading_work);
        }
    }
    booked
}

/// How many pairs ahead [`touching`] prefetches a touching pair's state.
const AHEAD: usize = 16;

/// The touching body pairs of `pairs[range]` with a body summed (by their gates: the pair states
/// of the others are not read). The state of a touching pair `AHEAD` pairs on is prefetched
/// (`parallel::prefetch`): the touching pairs are scattered over the list, and their reads
/// were cache misses.
fn touching<'p>(pairs: &'p [PairState], gates: &'p [PairGate], summed: &'p [bool], range: std::ops::Range<usize>) -> impl Iterator<Item = &'p PairState> {
    let end = range.end;
    range.filter(move |&k| {
        if k + AHEAD < end && gates[k + AHEAD].touching {
            prefetch(&pairs[k + AHEAD]);
        }
        let gate = &gates[k];
        gate.touching && (summed[gate.ia as usize] || summed[gate.ib as usize])
    }).map(move |k| &pairs[k])
}

impl World {
    /// Sum pair forces onto bodies (see the module doc); dissipation, loading energies, waking
    /// (`dt`: the step's length, 0 for a re-evaluation).
    pub(super) fn accumulate(&mut self, dt: f64) {
        let n = self.bodies.len();
        let half = &mut self.half_sums;
        half.forces.resize(n, Vec3::ZERO);
        half.torques.resize(n, Vec3::ZERO);
        half.loading.resize(n, 0.0);
        half.peaks.resize(n, None);
        let Bodies { forces, torques, loading_energies, peak_contacts, fixed, asleep, newborn, positions, .. } = &mut self.bodies;
        half.summed.clear();
        if half.was_asleep.len() == n {
            half.summed.extend(asleep.iter().zip(&half.was_asleep).map(|(&now, &before)| !(now && before)));
        } else {
            half.summed.resize(n, true);
        }
        for gate in self.gates.iter().filter(|gate| gate.evaluated) {
            half.summed[gate.ia as usize] = true;
            half.summed[gate.ib as usize] = true;
        }
        let summed = &half.summed;
        let flags = Flags { fixed, asleep, newborn, positions, periodic: self.periodic };
        let mut first = Sums { forces, torques, loading: loading_energies, peaks: peak_contacts };
        let mut second = Sums { forces: &mut half.forces, torques: &mut half.torques, loading: &mut half.loading, peaks: &mut half.peaks };
        let (pairs, gates, wall_pairs) = (&self.pairs.states, &self.gates, &self.wall_pairs.states);
        let mid = pairs.len() / 2;
        let (booked_first, booked_second) = rayon::join(
            || {
                first.clear(summed);
                sum_pairs(touching(pairs, gates, summed, 0..mid), &flags, summed, &mut first)
            },
            || {
                second.clear(summed);
                let walls = wall_pairs.iter().filter(|p| summed[p.ia]);
                sum_pairs(touching(pairs, gates, summed, mid..pairs.len()).chain(walls), &flags, summed, &mut second)
            },
        );
        for i in (0..n).filter(|&i| summed[i]) {
            first.forces[i] += second.forces[i];
            first.torques[i] += second.torques[i];
            first.loading[i] += second.loading[i];
            if let Some((point, work)) = second.peaks[i].filter(|&(_, w)| first.peaks[i].is_none_or(|(_, v)| w > v)) {
                first.peaks[i] = Some((point, work));
            }
        }
        for booked in [booked_first, booked_second] {
            self.dissipated_normal += booked.normal;
            self.dissipated_friction += booked.friction;
            self.dissipated_numerical += booked.damping;
            self.restructured -= booked.adopted;
        }
        let b = &mut self.bodies;
        let wake_speed = self.sleep.wake_speed;
        for gate in self.gates.iter().filter(|gate| gate.touching) {
            let (ia, ib) = (gate.ia as usize, gate.ib as usize);
            for (mover, sleeper) in [(ia, ib), (ib, ia)] {
                if b.asleep[sleeper] && b.moves(mover) && (b.velocities[mover].length() > wake_speed || b.angular_velocities[mover].length() * b.radii[mover] > wake_speed) {
                    b.wake(sleeper);
                }
            }
        }
        // A sleeper whose support went away (a contact opened under it) or that is pushed
        // off balance wakes: see `SleepSettings::wake_by`. One loaded asleep is judged against
        // the forces it was loaded with (`Bodies::held_at`).
        let (g, s) = (self.gravity.length(), self.sleep);
        for i in 0..b.len() {
            if !b.asleep[i] {
                continue;
            }
            let (force, torque) = b.held_at[i].unwrap_or((-(b.masses[i] * self.gravity), Vec3::ZERO));
            let unbalanced = match s.wake_by {
                // A sleeper not summed has the sums it had when it was last judged (it slept then).
                WakeBy::Force => {
                    let weight = b.masses[i] * g;
                    self.half_sums.summed[i] && ((b.forces[i] - force).length() > s.unbalanced_wake * weight || (b.torques[i] - torque).length() > s.unbalanced_wake * weight * b.radii[i])
                }
                // Every sleeper: a small steady imbalance adds up.
                WakeBy::Impulse => {
                    let (linear, angular) = &mut b.unbalanced_impulse[i];
                    *linear += (b.forces[i] - force) * dt;
                    *angular += (b.torques[i] - torque) * dt;
                    linear.length() > b.masses[i] * s.wake_speed || angular.length() * b.radii[i] > b.inertias[i].min_element() * s.wake_speed
                }
            };
            if unbalanced {
                b.wake(i);
            }
        }
        self.half_sums.was_asleep.clear();
        self.half_sums.was_asleep.extend_from_slice(&self.bodies.asleep);
    }
}
