//! The force pass of a step: narrow phase and contact laws of the body pairs in one parallel
//! pass (each pair's laws right after its narrow phase, while its state and cache are in the
//! processor's cache), the wall pairs' narrow phase and laws, then accumulation onto the bodies
//! (`super::accumulate`: two fixed halves of the pairs on two threads, the same sums on any
//! number of threads). Pairs whose two sides are asleep or fixed are frozen: not recomputed,
//! their forces kept. A body pair whose gate (`contact::history::PairGate`) shows a clearance
//! larger than the bodies' reach over the step is apart and open: the passes read only its
//! gate.
use super::body::Bodies;
use super::error::EngineError;
use super::parallel::{each_light_mut, each_mut, each_mut2, each_selected_mut3, prefetch};
use super::periodic::Periodic;
use super::world::{EnergyPartition, World};
use crate::contact::history::{Contactee, PairGate, PairState};
use crate::contact::manifold::Manifold;
use crate::contact::{NarrowPhase, PairCache, Placed};
use crate::contact::normal_law::walton_braun;
use crate::contact::pair_law::{pair_law, particle_stiffness, PairLaw};
use crate::contact::tangential_law::{coulomb_spring, TangentialResponse};
use crate::contact::twisting_law::sliding_and_twisting;
use crate::material::Material;
use crate::math::Vec3;
use std::time::Instant;

/// Read-only view of what the laws need.
struct LawContext<'a> {
    bodies: &'a Bodies,
    materials: &'a [Material],
    walls: &'a [super::wall::Wall],
    tangential_ratio: f64,
    partition: EnergyPartition,
    /// Newborns start with the loading work of their birth overlaps.
    charge_newborns: bool,
    /// Time over which velocities turn into tangential displacement (0: re-evaluation).
    dt: f64,
    /// Damping ratio of the temporary contact damping (0: off).
    contact_damping: f64,
    /// Periodic lateral boundaries, if any.
    periodic: Option<Periodic>,
}

fn placed(b: &Bodies, i: usize) -> Placed<'_> {
    placed_at(b, i, Vec3::ZERO)
}

/// Body i placed at its image shifted by `shift` (`super::periodic`).
fn placed_at(b: &Bodies, i: usize, shift: Vec3) -> Placed<'_> {
    Placed { shape: &b.contact_shapes[i], position: b.positions[i] + shift, orientation: b.orientations[i] }
}

/// The shift of body `ib`'s image nearest to body `ia` (zero without periodic boundaries).
pub(super) fn image_shift(b: &Bodies, periodic: Option<Periodic>, ia: usize, ib: usize) -> Vec3 {
    periodic.map_or(Vec3::ZERO, |p| p.image(b.positions[ia], b.positions[ib]))
}

/// Whether the pair can change this step (one side moves).
fn active(b: &Bodies, p: &PairState) -> bool {
    b.moves(p.ia) || matches!(p.b, Contactee::Body(_)) && b.moves(p.ib)
}

/// How far any point of body i can have moved over `dt` (upper bound).
fn reach_of_motion(b: &Bodies, i: usize, dt: f64) -> f64 {
    (b.velocities[i].length() + b.angular_velocities[i].length() * b.radii[i]) * dt
}

/// Whether a body pair goes to the narrow phase this step; `reach[i]` is [`reach_of_motion`]
/// of body i. A pair whose gate clearance stays positive after the bodies' reach is apart and
/// is not read: its gate keeps the lowered clearance.
fn gate_open(b: &Bodies, gate: &mut PairGate, reach: &[f64]) -> bool {
    gate.evaluated = false;
    if !(b.moves(gate.ia as usize) || b.moves(gate.ib as usize)) {
        return false;
    }
    let clearance = gate.clearance - reach[gate.ia as usize] - reach[gate.ib as usize];
    if clearance > 0.0 {
        gate.clearance = clearance;
        return false;
    }
    true
}

/// Narrow phase of a body pair that [`gate_open`] let through.
fn narrow_body_pair(b: &Bodies, narrow: &dyn NarrowPhase, p: &mut PairState, gate: &mut PairGate, cache: &mut PairCache, periodic: Option<Periodic>) {
    gate.evaluated = true;
    let radii = b.radii[p.ia] + b.radii[p.ib];
    let shift = image_shift(b, periodic, p.ia, p.ib);
    let distance = (b.positions[p.ia] - (b.positions[p.ib] + shift)).length();
    p.geometry = if distance > radii {
        cache.clearance = distance - radii;
        None
    } else {
        narrow.polyhedra(placed(b, p.ia), placed_at(b, p.ib, shift), cache)
    };
    gate.clearance = cache.clearance;
    gate.touching = p.geometry.is_some();
    gate.manifold = cache.manifold.is_some();
}

/// The velocity of body i's image shifted by `shift` at `point`.
fn point_velocity(b: &Bodies, i: usize, shift: Vec3, point: Vec3) -> Vec3 {
    b.velocities[i] + b.angular_velocities[i].cross(point - (b.positions[i] + shift))
}

/// The normal part of a pair's contact laws for one step: the normal force F (N) at `point`,
/// the law's own force F(δ) (N), the elastic and dissipated energies of the step (J) and the
/// loading work done in it (J).
struct NormalPart {
    force: f64,
    law_force: f64,
    point: Vec3,
    elastic: f64,
    dissipated: f64,
    loading_work: f64,
}

/// Contact laws for one pair: normal (Walton–Braun, one spring or one per point of the
/// pair's contact `manifold` when it has points), tangential (Coulomb spring), loading work.
fn apply_laws(cx: &LawContext, p: &mut PairState, manifold: Option<&mut Manifold>) {
    let Some(g) = p.geometry else {
        if !p.is_open() {
            p.open();
        }
        if let Some(m) = manifold {
            m.clear();
        }
        return;
    };
    let manifold = manifold.filter(|m| !m.is_empty());
    let b = cx.bodies;
    let (ia, ib) = (p.ia, p.ib);
    let mat_a = &cx.materials[b.materials[ia]];
    let k_a = b.stiffnesses[ia];
    let (mat_b, k_b) = match p.b {
        Contactee::Body(_) => (&cx.materials[b.materials[ib]], b.stiffnesses[ib]),
        Contactee::Wall(w) => {
            let m = &cx.materials[cx.walls[w].material];
            (m, particle_stiffness(m, b.sizes[ia]))
        }
    };
    let law = pair_law(k_a, k_b, mat_a, mat_b, cx.tangential_ratio);
    // A newborn body (a fragment, or a body placed overlapping) adopts the overlap it is born
    // with: as if loaded to it (no hysteresis booked, no loading work for the body), the
    // spring's energy booked under `restructured` instead of being created from nothing.
    let adopt = p.is_open() && (b.newborn[ia] || matches!(p.b, Contactee::Body(_)) && b.newborn[ib]);
    let normal = match manifold {
        Some(m) => {
            if adopt {
                // As below, for each point.
                let loaded = m.adopt();
                p.loading_work = if cx.charge_newborns { 0.5 * law.normal.loading * loaded } else { 0.0 };
            }
            let r = m.respond(&law.normal);
            NormalPart { force: r.force, law_force: r.force, point: r.point, elastic: r.elastic_energy, dissipated: r.dissipated, loading_work: r.loading_work }
        }
        None => {
            if adopt {
                p.normal_history.max_overlap = g.overlap;
                p.last_overlap = g.overlap;
                if cx.charge_newborns {
                    // The work ∫ K_nl δ dδ of loading the spring to the birth overlap.
                    p.loading_work = 0.5 * law.normal.loading * g.overlap * g.overlap;
                }
            }
            let r = walton_braun(&law.normal, g.overlap, &mut p.normal_history);
            let work = if g.overlap > p.last_overlap { 0.5 * (r.force + p.law_force) * (g.overlap - p.last_overlap) } else { 0.0 };
            NormalPart { force: r.force * g.force_factor, law_force: r.force, point: g.point, elastic: r.elastic_energy, dissipated: r.dissipated, loading_work: work }
        }
    };
    p.loading_work += normal.loading_work;
    let (normal_force, point) = (normal.force, normal.point);
    let shift = match p.b {
        Contactee::Body(_) => image_shift(b, cx.periodic, ia, ib),
        Contactee::Wall(_) => Vec3::ZERO,
    };
    let v_b = match p.b {
        Contactee::Body(_) => point_velocity(b, ib, shift, point),
        Contactee::Wall(_) => Vec3::ZERO,
    };
    let relative = point_velocity(b, ia, Vec3::ZERO, point) - v_b;
    // The tangential spring; with a patch radius (the overlap-volume contact) it and the
    // twisting spring under one limit (`twisting_law`), its torque `twisting`.
    let (tangential, twisting) = if g.twist_radius > 0.0 {
        let spin_b = if matches!(p.b, Contactee::Body(_)) { b.angular_velocities[ib] } else { Vec3::ZERO };
        let twist = (b.angular_velocities[ia] - spin_b).dot(g.normal) * cx.dt;
        let r = sliding_and_twisting(law.tangential, law.friction, normal_force, g.twist_radius, g.normal, relative * cx.dt, twist, &mut p.spring, &mut p.twist);
        (TangentialResponse { force: r.force, elastic_energy: r.elastic_energy, dissipated: r.dissipated }, Some(r.torque))
    } else {
        (coulomb_spring(law.tangential, law.friction, normal_force, g.normal, relative * cx.dt, &mut p.spring), None)
    };
    p.law_force = normal.law_force;
    p.normal_force = normal_force;
    p.last_overlap = g.overlap;
    (p.share_a, p.share_b) = match cx.partition {
        EnergyPartition::Compliance => (law.share_a, 1.0 - law.share_a),
        EnergyPartition::Full => (1.0, 1.0),
    };
    p.elastic = normal.elastic + tangential.elastic_energy;
    p.adopted = if adopt { p.elastic } else { 0.0 };
    p.dissipated_normal = normal.dissipated;
    p.dissipated_friction = tangential.dissipated;
    let damping = contact_damping(cx, p, &law, normal_force, g.normal, relative);
    p.dissipated_damping = -damping.dot(relative) * cx.dt;
    p.force_a = -g.normal * normal_force + tangential.force + damping;
    p.torque_a = (point - b.positions[ia]).cross(p.force_a) - g.couple * normal_force;
    p.torque_b = match p.b {
        Contactee::Body(_) => (point - (b.positions[ib] + shift)).cross(-p.force_a) + g.couple * normal_force,
        Contactee::Wall(_) => Vec3::ZERO,
    };
    if let Some(t) = twisting {
        p.torque_a += t;
        if matches!(p.b, Contactee::Body(_)) {
            p.torque_b -= t;
        }
    }
}

/// The temporary contact damping force on body a (see `World::set_contact_damping`):
/// −η (v_rel·n) n with η = 2 ζ √(m* K_nl), at most the spring's normal force the other way (no
/// pull). Normal only: it damps the contact's vibration and leaves sliding and rolling, the
/// motions that carry a rock to its place, to friction alone.
fn contact_damping(cx: &LawContext, p: &PairState, law: &PairLaw, normal_force: f64, normal: Vec3, relative: Vec3) -> Vec3 {
    if cx.contact_damping == 0.0 {
        return Vec3::ZERO;
    }
    let b = cx.bodies;
    let mass = match p.b {
        Contactee::Body(_) => b.masses[p.ia] * b.masses[p.ib] / (b.masses[p.ia] + b.masses[p.ib]),
        Contactee::Wall(_) => b.masses[p.ia],
    };
    // Along −normal the force on a pushes it away from b; a negative push would pull.
    let push = relative.dot(normal) * (2.0 * cx.contact_damping * (mass * law.normal.loading).sqrt());
    -normal * push.max(-normal_force)
}

impl World {
    /// Contact forces at the current positions; `dt` turns velocities into tangential
    /// displacement (0 re-evaluates without moving). Returns (narrow, laws) seconds: the body
    /// pairs' narrow phase and laws with the wall pairs' narrow phase, then the wall pairs'
    /// laws and the accumulation.
    pub(super) fn compute_forces(&mut self, dt: f64) -> Result<(f64, f64), EngineError> {
        let t0 = Instant::now();
        let b = &self.bodies;
        let narrow = &*self.narrow;
        self.reach.resize(b.len(), 0.0);
        each_light_mut(&mut self.reach, |i, r| *r = reach_of_motion(b, i, dt));
        let reach = &self.reach;
        let periodic = self.periodic;
        // The gates are made here, the first force pass after the pair list changed
        // (`store_gates` dropped the old ones).
        if self.gates.len() != self.pairs.len() {
            self.gates.clear();
            self.gates.extend(self.pairs.states.iter().zip(&self.pairs.caches).map(|(p, cache)| PairGate::of(p, cache)));
        }
        let walls = &self.walls;
        let cx = LawContext { bodies: b, materials: &self.materials, walls, tangential_ratio: self.tangential_ratio, partition: self.partition, charge_newborns: self.charge_newborns, dt, contact_damping: self.contact_damping, periodic };
        // A pair's laws read its geometry and the bodies alone, which no other pair's narrow
        // phase or laws write: run right after its narrow phase they give the same bits as in a
        // pass of their own, without reading the pair's state from memory a second time (on the
        // impact benchmark the laws' pass over the touching pairs' scattered states took a fifth
        // of the step). The cache is read only for a manifold (the laws of the other pairs read
        // their states alone).
        each_selected_mut3(&mut self.pairs.states, &mut self.gates, &mut self.pairs.caches, |_, _, gate, _| gate_open(b, gate, reach), |p, cache| {
            prefetch(p);
            prefetch(cache);
        }, |_, p, gate, cache| {
            narrow_body_pair(b, narrow, p, gate, cache, periodic);
            apply_laws(&cx, p, if gate.manifold { cache.manifold.as_deref_mut() } else { None });
        });
        each_mut2(&mut self.wall_pairs.states, &mut self.wall_pairs.caches, |_, p, near| {
            if active(b, p) {
                let w = walls[p.ib];
                p.geometry = narrow.plane(placed(b, p.ia), w.point, w.normal, near);
            }
        });
        let t1 = Instant::now();
        each_mut(&mut self.wall_pairs.states, |_, p| {
            if active(cx.bodies, p) {
                apply_laws(&cx, p, None);
            }
        });
        self.accumulate(dt);
        self.forces_valid = true;
        let t2 = Instant::now();
        self.check_state()?;
        Ok(((t1 - t0).as_secs_f64(), (t2 - t1).as_secs_f64()))
    }
}
