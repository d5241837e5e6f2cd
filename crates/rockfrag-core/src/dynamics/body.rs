//! Body storage: structure of arrays, one entry per body in index order (insertion order of
//! the bodies still present). Ids are stable and never reused; indices shift on removal.
use crate::contact::shape::ContactShape;
use crate::geometry::ConvexPolyhedron;
use crate::math::{Rot3, Vec3};
use std::sync::Arc;

/// Stable body identifier (never reused).
pub type BodyId = u64;

/// Description of a body to add.
#[derive(Clone, Debug)]
pub struct BodyDesc {
    /// Shape in any frame: the engine recentres it at its centroid and rotates it to its
    /// principal axes internally.
    pub shape: ConvexPolyhedron,
    /// Material index (from `World::add_material`).
    pub material: usize,
    /// Where the shape's centroid goes (m).
    pub position: Vec3,
    /// Rotation applied to the shape as given.
    pub orientation: Rot3,
    /// Velocity of the centroid (m/s).
    pub velocity: Vec3,
    /// Angular velocity, world frame (rad/s).
    pub angular_velocity: Vec3,
    /// Fixed bodies never move (infinite mass); their velocities are ignored.
    pub fixed: bool,
    /// Whether the breakage model may break it.
    pub breakable: bool,
}

impl BodyDesc {
    /// A free body at rest at `position`, shape as given, not breakable.
    pub fn new(shape: ConvexPolyhedron, material: usize, position: Vec3) -> Self {
        BodyDesc { shape, material, position, orientation: Rot3::IDENTITY, velocity: Vec3::ZERO, angular_velocity: Vec3::ZERO, fixed: false, breakable: false }
    }
}

/// The bodies, structure of arrays.
#[derive(Clone, Debug, Default)]
pub struct Bodies {
    pub ids: Vec<BodyId>,
    pub positions: Vec<Vec3>,
    pub orientations: Vec<Rot3>,
    pub velocities: Vec<Vec3>,
    /// World frame.
    pub angular_velocities: Vec<Vec3>,
    /// World frame; the integrator's rotational state.
    pub angular_momenta: Vec<Vec3>,
    pub forces: Vec<Vec3>,
    pub torques: Vec<Vec3>,
    pub masses: Vec<f64>,
    /// Principal moments of inertia (kg m²), body frame = principal axes.
    pub inertias: Vec<Vec3>,
    /// Volume-equivalent diameters (m).
    pub sizes: Vec<f64>,
    /// Bounding radii about the centroid (m).
    pub radii: Vec<f64>,
    /// Particle stiffness K_p = f_s E L (N/m).
    pub stiffnesses: Vec<f64>,
    pub materials: Vec<usize>,
    pub fixed: Vec<bool>,
    pub breakable: Vec<bool>,
    pub asleep: Vec<bool>,
    /// Consecutive time spent below the sleep threshold (s).
    pub quiet_time: Vec<f64>,
    /// For a body put to sleep where it was loaded (`World::start_asleep`): the contact force and
    /// torque it was left with, against which its forces are judged out of balance; None: the
    /// balance of a body that fell asleep, F = −m g and τ = 0 (see `sleep`).
    pub held_at: Vec<Option<(Vec3, Vec3)>>,
    /// For a sleeper judged by [`WakeBy::Impulse`](super::sleep::WakeBy): the impulse and
    /// angular impulse of its unbalanced force and torque since it fell asleep,
    /// (∫ (F − F_0) dt, ∫ (τ − τ_0) dt) (N s, N m s).
    pub unbalanced_impulse: Vec<(Vec3, Vec3)>,
    /// Body-frame shapes (centroid at the origin, principal axes).
    pub shapes: Vec<Arc<ConvexPolyhedron>>,
    pub contact_shapes: Vec<Arc<ContactShape>>,
    /// Σ over current contacts of the body's share of their loading work (J).
    pub loading_energies: Vec<f64>,
    /// Contact point delivering the most loading work to the body, and that work.
    pub peak_contacts: Vec<Option<(Vec3, f64)>>,
    /// Positions at the last broad-phase rebuild.
    pub anchors: Vec<Vec3>,
    /// Added since the last force evaluation: contacts it already overlaps at its first
    /// evaluation are adopted (see `World::restructured`).
    pub newborn: Vec<bool>,
}

/// Everything needed to push one body.
pub struct NewBody {
    pub id: BodyId,
    pub position: Vec3,
    pub orientation: Rot3,
    pub velocity: Vec3,
    pub angular_velocity: Vec3,
    pub angular_momentum: Vec3,
    pub mass: f64,
    pub inertia: Vec3,
    pub size: f64,
    pub stiffness: f64,
    pub material: usize,
    pub fixed: bool,
    pub breakable: bool,
    pub shape: Arc<ConvexPolyhedron>,
    pub contact_shape: Arc<ContactShape>,
}

impl Bodies {
    /// Number of bodies.
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    /// True if there are none.
    pub fn is_empty(&self) -> bool {
        self.ids.is_empty()
    }

    /// Append a body.
    pub fn push(&mut self, b: NewBody) {
        self.ids.push(b.id);
        self.positions.push(b.position);
        self.orientations.push(b.orientation);
        self.velocities.push(b.velocity);
        self.angular_velocities.push(b.angular_velocity);
        self.angular_momenta.push(b.angular_momentum);
        self.forces.push(Vec3::ZERO);
        self.torques.push(Vec3::ZERO);
        self.masses.push(b.mass);
        self.inertias.push(b.inertia);
        self.sizes.push(b.size);
        self.radii.push(b.contact_shape.bounding_radius);
        self.stiffnesses.push(b.stiffness);
        self.materials.push(b.material);
        self.fixed.push(b.fixed);
        self.breakable.push(b.breakable);
        self.asleep.push(false);
        self.quiet_time.push(0.0);
        self.held_at.push(None);
        self.unbalanced_impulse.push((Vec3::ZERO, Vec3::ZERO));
        self.shapes.push(b.shape);
        self.contact_shapes.push(b.contact_shape);
        self.loading_energies.push(0.0);
        self.peak_contacts.push(None);
        self.anchors.push(b.position);
        self.newborn.push(true);
    }

    /// Remove the body at index `i`, keeping the order of the others.
    pub fn remove(&mut self, i: usize) {
        self.ids.remove(i);
        self.positions.remove(i);
        self.orientations.remove(i);
        self.velocities.remove(i);
        self.angular_velocities.remove(i);
        self.angular_momenta.remove(i);
        self.forces.remove(i);
        self.torques.remove(i);
        self.masses.remove(i);
        self.inertias.remove(i);
        self.sizes.remove(i);
        self.radii.remove(i);
        self.stiffnesses.remove(i);
        self.materials.remove(i);
        self.fixed.remove(i);
        self.breakable.remove(i);
        self.asleep.remove(i);
        self.quiet_time.remove(i);
        self.held_at.remove(i);
        self.unbalanced_impulse.remove(i);
        self.shapes.remove(i);
        self.contact_shapes.remove(i);
        self.loading_energies.remove(i);
        self.peak_contacts.remove(i);
        self.anchors.remove(i);
        self.newborn.remove(i);
    }

    /// Whether body i is integrated this step.
    pub fn moves(&self, i: usize) -> bool {
        moving(&self.fixed, &self.asleep, i)
    }

    /// Wake body i (it is integrated again and its quiet time restarts).
    pub fn wake(&mut self, i: usize) {
        self.asleep[i] = false;
        self.quiet_time[i] = 0.0;
        self.held_at[i] = None;
    }

    /// Put body i to sleep (its velocities already zeroed), judged from now on against the
    /// forces `held` (None: its weight; see `Bodies::held_at`), with no unbalanced impulse yet.
    pub fn fall_asleep(&mut self, i: usize, held: Option<(Vec3, Vec3)>) {
        self.asleep[i] = true;
        self.held_at[i] = held;
        self.unbalanced_impulse[i] = (Vec3::ZERO, Vec3::ZERO);
    }
}

/// Whether body i is integrated this step, from the fixed and asleep flags alone (for loops
/// that hold other fields of `Bodies` mutably).
pub(super) fn moving(fixed: &[bool], asleep: &[bool], i: usize) -> bool {
    !fixed[i] && !asleep[i]
}
