//! The contact manifold of a touching polyhedron pair (`ContactEnergy::Manifold`, issue #13):
//! several points per face–face, edge–face and vertex–face contact, each with its own
//! Walton–Braun history, kept from step to step by the features that make the point.
//!
//! The points are those of the incident face clipped by the reference face's side planes
//! ([`super::contact_point`]): P = the incident face ∩ the reference face's prism, so P holds
//! the incident vertices over the reference face, the crossings of incident edges with its
//! side planes and its corners where they lie under the incident face. Point k lies at depth
//! d_k = offset − n·x_k below the reference plane (n its outward normal) and carries
//!
//! ```text
//! w_k = a_k / Σ_j a_j,   a_k = ½ (A(g, x_{k−1}, x_k) + A(g, x_k, x_{k+1}))
//! F_k = Walton–Braun(max(d_k, 0); δ_max,k)  (spec §3: K_nl d loading, K_nu (d − δ_0) unloading)
//! force on b: w_k F_k along n at p_k = x_k + n d_k / 2
//! ```
//! a_k the polygon's area lumped to its corners: each triangle of the fan from P's area centroid
//! g gives half its area to each of its two corners. So Σ w_k = 1: a face pressed flat by d is
//! the spec's one spring, F = F(d) (restitution ε, independent of speed). The weights are those
//! of the whole clipped face, the points above the plane included (they push with F = 0), so
//! they do not change as the face tilts: while the incident face lies inside the reference face
//! they are constants of the incident face (1/3 at each corner of a triangle, whatever its
//! shape: a rock's vertex pressed into a face is a spring of K_nl/3, an edge two of K_nl/3, for
//! either face beside them, all of a rock's faces being triangles; 1/4 at each corner of a
//! rectangle), each point's depth is a function of the relative pose and its force the exact
//! gradient of w_k U_k(d_k): the contact is conservative and power-consistent, and a point
//! lands (d_k = 0) and lifts off with zero force. Where the incident face crosses a side plane
//! the weights change as it slides, continuously (points appear where two meet, their shares
//! adding up). The pair's normal force is F = Σ w_k F_k, acting at the resultant
//! c = Σ w_k F_k p_k / F (the points' forces are parallel: the same wrench); the pair's one
//! tangential spring acts at c with the Coulomb limit μ F (`tangential_law`). The
//! loading work breakage reads (spec §4) is Σ_k w_k ∫ F_k dd_k over each point's loading flank;
//! the elastic energy and the hysteresis dissipation are Σ_k w_k of the points' own, so the
//! energy books close up to the work of the weights' changes, Σ_k E_k dw_k (below).
//!
//! Persistence: a point is keyed by the two lines it lies on (an incident edge or a side plane
//! of the reference face: an incident vertex is its two edges, a crossing its edge and the
//! side, a reference corner its two sides), which stay the same while the pair keeps its
//! reference and incident faces; a point whose key is new (or every point when the faces
//! change) takes over the history of the previous step's nearest point, where it was born from
//! (a vertex entering the reference face is the meeting of the two crossings beside it, a vertex
//! of a new incident face one of the old face's); deeper than that history reached, it adopts
//! its depth instead of loading its spring to it (`Manifold::update`). This is the persistent contact manifold of
//! game physics (Box2D's feature-keyed contact ids, E. Catto 2006; Bullet's
//! `btPersistentManifold`, which matches points by distance), here carrying a penalty spring's
//! history instead of an impulse, on the vertex–face penalty springs of the common-plane method
//! (P. A. Cundall, 1988, "Formulation of a three-dimensional distinct element model — Part I",
//! Int. J. Rock Mech. Min. Sci. 25). With a history per point, the landing of an edge or a
//! vertex of a rocking rock is a loading of its own spring, which dissipates (1 − ε²) of it, as
//! at the impacts of Housner's rocking block (G. W. Housner, 1963, "The behavior of inverted
//! pendulum structures during earthquakes", Bull. Seismol. Soc. Am. 53); one overlap for the
//! whole contact (`Volume`) hardly changes as the contact rolls over its edges.
//!
//! Limits (measured, bench/RESULTS.md, issue #13): the points push along n, where the exact
//! gradient of a crossing's or a reference corner's depth also has a part along the reference
//! plane (the crossing slides along its edge as b moves; a corner's depth is measured to a
//! tilted face); the energy jumps where the pair changes its faces (the reference face, or an
//! incident face that the reference face's sides clip: the clipped polygon and its weights
//! change) and where the clipped face loses every point below the plane while the facet still
//! overlaps (an edge crossing an edge: one point at the facet's witness with the facet's
//! depth, weight 1, against a vertex's 1/3); the weights also change with the slide where the
//! incident face crosses the reference face's sides (Σ E_k dw_k, work no book records). So
//! tumbling rocks (100 rocks, ε = 1, μ = 0) gain 29 % in 1 s, while resting and rocking
//! contacts keep their energy (the exact gradients of the crossings and corners, tried, lower
//! the gain to 14 % but let resting rocks creep). A vertex is softer than a face (K_nl/3 on a
//! rock). A contact of more than [`MANIFOLD_POINTS`] points (faces of n and m vertices,
//! n + m > 16) drops its points of least area, the energy of their springs unbooked (a face of
//! a default rock is a triangle: at most 6 points on another rock, 7 on a box). Against walls the contact stays the smooth
//! maximum of `plane_contact`.
use super::clip::{ClipPoint, Polygon, MAX_POLYGON};
use super::contact_geometry::{ContactGeometry, Placed};
use super::contact_point::{with_faces, Faces, OnFaces};
use super::kept_faces::{FaceChoice, FaceLoop, KeptFaces};
use super::kept_scans::AlignedFace;
use super::normal_law::{walton_braun, NormalHistory, NormalStiffness};
use crate::math::Vec3;
use std::cell::RefCell;

/// Most points of a manifold.
pub const MANIFOLD_POINTS: usize = 16;

/// The key of the one point of a contact with no clipped point (the facet's witness).
const WITNESS_KEY: u32 = u32::MAX;

thread_local! {
    /// One keyed clipping polygon per thread.
    static POLYGON: RefCell<Polygon<Keyed>> = RefCell::new(Polygon::new());
}

/// A clipped point with the labels of the lines it lies on: the polygon's edge before it and
/// the one after it.
#[derive(Clone, Copy, Debug, Default)]
struct Keyed {
    at: Vec3,
    before: u16,
    after: u16,
}

impl Keyed {
    fn key(&self) -> u32 {
        (self.before as u32) << 16 | self.after as u32
    }
}

impl ClipPoint for Keyed {
    fn position(&self) -> Vec3 {
        self.at
    }

    fn crossing(p: &Keyed, q: &Keyed, t: f64, plane: u16, leaving: bool) -> Keyed {
        // The edge from p to q lies on p's line after it.
        let at = p.at + (q.at - p.at) * t;
        if leaving { Keyed { at, before: p.after, after: plane } } else { Keyed { at, before: plane, after: p.after } }
    }
}

/// One point of a manifold: where and how deep it is this step, its weight, and its history.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ManifoldPoint {
    /// The lines it lies on (module doc).
    pub key: u32,
    /// Where its force acts, x + n d / 2 (world frame).
    pub point: Vec3,
    /// Its depth d ≥ 0 below the reference plane (m).
    pub depth: f64,
    /// Its weight w (Σ w = 1).
    pub weight: f64,
    /// Its Walton–Braun history.
    pub history: NormalHistory,
    /// Its depth at the previous evaluation (m).
    pub last_depth: f64,
    /// Its law force F(d) at the previous evaluation (N).
    pub last_force: f64,
    /// Handed another point's history deeper than that history reached: the next response
    /// takes its depth as loaded ([`Manifold::update`]).
    pub adopt: bool,
}

/// The points of a touching pair's manifold with their histories (module doc); empty while the
/// pair is apart or its contact energy is not `Manifold`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Manifold {
    count: u8,
    /// The faces the keys refer to (`None`: the witness point, or nothing).
    choice: Option<FaceChoice>,
    points: [ManifoldPoint; MANIFOLD_POINTS],
}

/// What the manifold's normal laws give for one step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ManifoldResponse {
    /// F = Σ w_k F_k (N).
    pub force: f64,
    /// The point Σ w_k F_k p_k / F (world frame; Σ w_k d_k p_k / Σ w_k d_k if F = 0).
    pub point: Vec3,
    /// Σ w_k of the points' elastic energies (J).
    pub elastic_energy: f64,
    /// Σ w_k of the points' hysteresis dissipation this step (J).
    pub dissipated: f64,
    /// Σ w_k of the work on the points that deepened this step (J, trapezoid).
    pub loading_work: f64,
}

impl Manifold {
    /// Its points.
    pub fn points(&self) -> &[ManifoldPoint] {
        &self.points[..self.count as usize]
    }

    /// Whether it has no point.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// Forget every point (the pair opened).
    pub fn clear(&mut self) {
        self.count = 0;
        self.choice = None;
    }

    /// Every point as if loaded to its depth (a newborn body adopting its overlap, as
    /// `world_forces` does for one spring): returns Σ w_k d_k², the loading work over ½ K_nl.
    pub fn adopt(&mut self) -> f64 {
        let mut sum = 0.0;
        for p in &mut self.points[..self.count as usize] {
            p.history.max_overlap = p.depth;
            p.last_depth = p.depth;
            sum += p.weight * p.depth * p.depth;
        }
        sum
    }

    /// One step of every point's Walton–Braun law with stiffness `k` (module doc).
    pub fn respond(&mut self, k: &NormalStiffness) -> ManifoldResponse {
        let mut r = ManifoldResponse::default();
        let mut moment = Vec3::ZERO;
        for p in &mut self.points[..self.count as usize] {
            if p.adopt {
                (p.history.max_overlap, p.last_depth, p.adopt) = (p.depth, p.depth, false);
            }
            let n = walton_braun(k, p.depth, &mut p.history);
            if p.depth > p.last_depth {
                r.loading_work += p.weight * 0.5 * (n.force + p.last_force) * (p.depth - p.last_depth);
            }
            (p.last_depth, p.last_force) = (p.depth, n.force);
            let f = p.weight * n.force;
            r.force += f;
            moment += p.point * f;
            r.elastic_energy += p.weight * n.elastic_energy;
            r.dissipated += p.weight * n.dissipated;
        }
        r.point = if r.force > 0.0 { moment / r.force } else { self.centre() };
        r
    }

    /// Σ w_k d_k p_k / Σ w_k d_k, where the points' forces act together on the loading line
    /// (Σ w_k p_k if no point is below the plane, which only a dropped point can leave).
    fn centre(&self) -> Vec3 {
        let (sum, weight) = self.points().iter().fold((Vec3::ZERO, 0.0), |(s, w), p| (s + p.point * (p.weight * p.depth), w + p.weight * p.depth));
        if weight > 0.0 { sum / weight } else { self.points().iter().fold(Vec3::ZERO, |s, p| s + p.point * p.weight) }
    }

    /// The manifold of this step, `fresh` (keys, points, depths and weights), its histories
    /// taken from the previous step's points: the same key under the same faces `choice` (or
    /// the witness point again), else the nearest point. A point handed the nearest point's
    /// history deeper than that history reached was not pressed there by the bodies: its depth
    /// is new geometry (another face pair, the witness against clipped points, a point born
    /// away from its neighbours), and loading its spring to it would book a hysteresis
    /// ½ K_nl (1 − ε²)(d² − δ_max²) and a loading work that no body did (measured: 4077 J of
    /// `dissipated_normal` in one 20 µs sample of a breaking run, the kinetic energy unchanged,
    /// issue 14). It adopts its depth instead, as a newborn body's overlap is adopted
    /// ([`Manifold::adopt`]): on its loading line, with no dissipation and no loading work.
    fn update(&mut self, fresh: &[ManifoldPoint], choice: Option<FaceChoice>) {
        let old = *self;
        let same_faces = old.choice == choice;
        for (j, f) in fresh.iter().enumerate() {
            let mut p = *f;
            let olds = old.points();
            let by_key = if same_faces { olds.get(j).filter(|o| o.key == f.key).or_else(|| olds.iter().find(|o| o.key == f.key)) } else { None };
            if let Some(o) = by_key {
                (p.history, p.last_depth, p.last_force) = (o.history, o.last_depth, o.last_force);
            } else if let Some(o) = olds.iter().min_by(|x, y| (x.point - f.point).length_squared().total_cmp(&(y.point - f.point).length_squared())) {
                (p.history, p.last_depth, p.last_force) = (o.history, o.last_depth, o.last_force);
                p.adopt = p.depth > o.history.max_overlap;
            }
            self.points[j] = p;
        }
        self.count = fresh.len() as u8;
        self.choice = choice;
    }
}

/// The `Manifold` contact of a and b (module doc; `depth`: the facet's δ along its axis at its
/// witness, `face`, `aligned` and `kept` as for `contact_point::clipped_centre`), its points and
/// their histories in `manifold`: the reference face's normal, the largest depth and the
/// points' centre Σ w_k d_k p_k / Σ w_k d_k.
pub fn manifold_contact(a: Placed, b: Placed, depth: ContactGeometry, face: Option<(bool, usize)>, aligned: &mut [AlignedFace; 2], kept: &mut KeptFaces, manifold: &mut Manifold) -> ContactGeometry {
    if let Some(g) = with_faces(a, b, depth.normal, face, aligned, kept, Build { manifold: &mut *manifold }) {
        return g;
    }
    let witness = ManifoldPoint { key: WITNESS_KEY, point: depth.point, depth: depth.overlap, weight: 1.0, ..ManifoldPoint::default() };
    manifold.update(&[witness], None);
    depth
}

/// Builds the manifold from a pair's faces; `None` if no clipped point lies below the
/// reference plane (or the polygon overflows).
struct Build<'m> {
    manifold: &'m mut Manifold,
}

impl OnFaces for Build<'_> {
    type Out = Option<ContactGeometry>;

    fn on<R: FaceLoop, I: FaceLoop>(self, faces: Faces<R, I>) -> Option<ContactGeometry> {
        let count = faces.incident_loop.vertex_count();
        let (n, offset) = (faces.normal, faces.offset);
        let mut fresh = [ManifoldPoint::default(); MANIFOLD_POINTS];
        let len = POLYGON.with_borrow_mut(|polygon| {
            // Incident vertex k lies on edges k − 1 and k.
            let vertex = |k: usize, at: Vec3| Keyed { at, before: ((k + count - 1) % count) as u16, after: k as u16 };
            if !faces.clip_into(polygon, vertex) {
                return None;
            }
            let points = polygon.points();
            if points.iter().all(|p| offset - n.dot(p.at) <= 0.0) {
                return None;
            }
            Some(weigh(points, n, offset, &faces.reference, &mut fresh))
        })?;
        let fresh = &fresh[..len];
        self.manifold.update(fresh, Some(faces.choice));
        let normal = faces.reference.orientation * n * faces.sign;
        let overlap = fresh.iter().map(|p| p.depth).fold(0.0, f64::max);
        Some(ContactGeometry { normal, overlap, point: self.manifold.centre(), force_factor: 1.0, couple: Vec3::ZERO, twist_radius: 0.0 })
    }
}

/// The fresh points of `points` (reference body's frame, the reference plane `n·x = offset`) into
/// `out`: keys, world force points, depths and the area weights of the module doc, the points
/// of least area dropped beyond [`MANIFOLD_POINTS`]. Returns how many.
fn weigh(points: &[Keyed], n: Vec3, offset: f64, reference: &Placed, out: &mut [ManifoldPoint; MANIFOLD_POINTS]) -> usize {
    let len = points.len();
    // The area centroid g (the fan from point 0), then each corner's half of its two fan
    // triangles from g.
    let (mut area, mut moment) = (0.0, Vec3::ZERO);
    for k in 1..len.saturating_sub(1) {
        let (p, q, r) = (points[0].at, points[k].at, points[k + 1].at);
        let a = (q - p).cross(r - p).length();
        area += a;
        moment += (p + q + r) * a;
    }
    let g = if area > 0.0 { moment / (3.0 * area) } else { points.iter().fold(Vec3::ZERO, |s, p| s + p.at) / len as f64 };
    let fan = |k: usize| (points[k].at - g).cross(points[(k + 1) % len].at - g).length();
    let mut shares = [0.0f64; MAX_POLYGON];
    for (k, share) in shares[..len].iter_mut().enumerate() {
        *share = 0.5 * (fan(k) + fan((k + len - 1) % len));
    }
    let (mut kept, mut kept_len): ([usize; MAX_POLYGON], usize) = (std::array::from_fn(|k| k), len);
    while kept_len > MANIFOLD_POINTS {
        let least = (0..kept_len).min_by(|&i, &j| shares[kept[i]].total_cmp(&shares[kept[j]])).expect("points");
        kept.copy_within(least + 1..kept_len, least);
        kept_len -= 1;
    }
    let total: f64 = kept[..kept_len].iter().map(|&k| shares[k]).sum();
    for (slot, &k) in out.iter_mut().zip(&kept[..kept_len]) {
        let p = points[k];
        let depth = (offset - n.dot(p.at)).max(0.0);
        let weight = if total > 0.0 { shares[k] / total } else { 1.0 / kept_len as f64 };
        *slot = ManifoldPoint { key: p.key(), point: reference.to_world(p.at + n * (0.5 * depth)), depth, weight, ..ManifoldPoint::default() };
    }
    kept_len
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::pair_cache::PairCache;
    use crate::contact::polyhedron_contact::polyhedron_contact;
    use crate::contact::shape::{cuboid, ContactShape};
    use crate::contact::ContactEnergy;
    use crate::geometry::ConvexPolyhedron;
    use crate::math::Rot3;

    fn placed(shape: &ContactShape, position: Vec3, orientation: Rot3) -> Placed<'_> {
        Placed { shape, position, orientation }
    }

    /// A 2 × 2 × 1 m block and a 0.5 m cube.
    fn block_and_cube() -> (ContactShape, ContactShape) {
        (ContactShape::new(&cuboid(2.0, 2.0, 1.0)).unwrap(), ContactShape::new(&cuboid(0.5, 0.5, 0.5)).unwrap())
    }

    /// The manifold of a and b after one evaluation from a fresh cache, and the contact.
    fn evaluate(a: Placed, b: Placed, cache: &mut PairCache) -> (ContactGeometry, Manifold) {
        let g = polyhedron_contact(a, b, cache, ContactEnergy::Manifold).expect("touching");
        (g, **cache.manifold.as_ref().expect("a manifold pair"))
    }

    /// Three points at `depths` (weights 1/3) under the faces `choice`, in a line 1 cm apart.
    fn three(depths: [f64; 3], key0: u32) -> [ManifoldPoint; 3] {
        std::array::from_fn(|k| ManifoldPoint { key: key0 + k as u32, point: Vec3::X * (0.01 * k as f64), depth: depths[k], weight: 1.0 / 3.0, ..ManifoldPoint::default() })
    }

    #[test]
    fn a_point_handed_a_shallower_history_adopts_its_depth_instead_of_loading_to_it() {
        let k = NormalStiffness::new(1e6, 0.5);
        let faces = |incident: u32| Some(FaceChoice { reference_is_a: true, reference: 0, incident });
        let mut m = Manifold::default();
        // Loaded by the bodies from 0 to 0.1 mm under one face pair: every point books the
        // hysteresis ½ K (1 − ε²) d² and its loading work.
        m.update(&three([0.0; 3], 0), faces(1));
        m.respond(&k);
        m.update(&three([1e-4; 3], 0), faces(1));
        let pressed = m.respond(&k);
        assert!((pressed.dissipated - 0.5 * 1e6 * 0.75 * 1e-8).abs() < 1e-12 && pressed.loading_work > 0.0, "{pressed:?}");
        // The next step under another incident face, its points 1 mm deep: new geometry, not a
        // pressing. Nothing is dissipated or loaded; each point is on its loading line at its depth.
        m.update(&three([1e-3; 3], 10), faces(2));
        assert!(m.points().iter().all(|p| p.adopt));
        let handed = m.respond(&k);
        assert_eq!((handed.dissipated, handed.loading_work), (0.0, 0.0), "{handed:?}");
        assert!((handed.force - 1e6 * 1e-3).abs() < 1e-9 && m.points().iter().all(|p| p.history.max_overlap == 1e-3 && !p.adopt), "{handed:?}");
        // Pressed on from there, by the same keys, it loads again.
        m.update(&three([1.1e-3; 3], 10), faces(2));
        let again = m.respond(&k);
        assert!((again.dissipated - 0.5 * 1e6 * 0.75 * (1.21e-6 - 1e-6)).abs() < 1e-12 && again.loading_work > 0.0, "{again:?}");
        // A history handed over that reached deeper is kept: the point unloads along its line.
        m.update(&three([0.5e-3; 3], 20), faces(3));
        assert!(m.points().iter().all(|p| !p.adopt && p.history.max_overlap == 1.1e-3));
    }

    #[test]
    fn a_face_pressed_flat_is_one_spring_at_its_centre_both_ways() {
        let (big, small) = block_and_cube();
        let a = placed(&big, Vec3::ZERO, Rot3::IDENTITY);
        let at = |depth: f64| placed(&small, Vec3::new(0.3, -0.4, 0.75 - depth), Rot3::from_rotation_z(0.3));
        let k = NormalStiffness::new(1e6, 0.5);
        let both = |b: Placed<'_>, sign: f64, cache: &mut PairCache| if sign > 0.0 { evaluate(a, b, cache) } else { evaluate(b, a, cache) };
        for sign in [1.0, -1.0] {
            let (g, mut m) = both(at(1e-3), sign, &mut PairCache::default());
            assert_eq!(m.points().len(), 4, "{m:?}");
            assert!(m.points().iter().all(|p| (p.weight - 0.25).abs() < 1e-12 && (p.depth - 1e-3).abs() < 1e-12), "{m:?}");
            let r = m.respond(&k);
            assert!((r.force - 1e3).abs() < 1e-6 && (r.point - Vec3::new(0.3, -0.4, 0.5 - 5e-4)).length() < 1e-12, "{r:?}");
            assert!((g.normal - Vec3::Z * sign).length() < 1e-12 && (g.overlap - 1e-3).abs() < 1e-12 && (g.point - r.point).length() < 1e-12, "{g:?}");
            // Unloading to 0.9 mm: every point on its unloading line, K_nu (d − δ_0).
            let mut cache = PairCache { manifold: Some(Box::new(m)), ..PairCache::default() };
            let (_, mut m) = both(at(0.9e-3), sign, &mut cache);
            let r = m.respond(&k);
            assert!((r.force - 4e6 * (0.9e-3 - 0.75e-3)).abs() < 1e-6, "{r:?}");
        }
    }

    #[test]
    fn an_edge_and_a_vertex_are_springs_of_their_corners_shares() {
        // A cube's edge (two corners of its square face, 1/4 each) and a vertex (one corner of a
        // square, 1/4) pressed into a block: F = K d Σ w of the deep corners, at the edge's
        // middle and at the vertex.
        let (big, cube) = block_and_cube();
        let a = placed(&big, Vec3::ZERO, Rot3::IDENTITY);
        let k = NormalStiffness::new(1e6, 0.5);
        let edge = placed(&cube, Vec3::new(0.1, 0.2, 0.5 + 0.25 * 2f64.sqrt() - 2e-3), Rot3::from_rotation_x(std::f64::consts::FRAC_PI_4));
        let q = Rot3::from_rotation_arc(Vec3::new(1.0, 1.0, 1.0).normalize(), -Vec3::Z);
        let vertex = placed(&cube, Vec3::new(-0.3, 0.0, 0.5 + 0.25 * 3f64.sqrt() - 1e-3), q);
        for (b, d, share, point) in [(edge, 2e-3, 0.5, Vec3::new(0.1, 0.2, 0.5 - 1e-3)), (vertex, 1e-3, 0.25, Vec3::new(-0.3, 0.0, 0.5 - 5e-4))] {
            let (g, mut m) = evaluate(a, b, &mut PairCache::default());
            let r = m.respond(&k);
            assert!((r.force - 1e6 * d * share).abs() < 1e-6 && (r.point - point).length() < 1e-9 && (g.point - point).length() < 1e-9, "{r:?} {g:?}");
            assert!((m.points().iter().map(|p| p.weight).sum::<f64>() - 1.0).abs() < 1e-12);
        }
    }

    /// The power the manifold's force delivers equals the rate of its elastic energy (ε = 1):
    /// a cube's face, tilted so that two corners lie deeper than the other two, sinks and turns
    /// on a block.
    #[test]
    fn the_force_is_the_gradient_of_the_points_energy_on_a_tilted_face() {
        let (big, cube) = block_and_cube();
        let a = placed(&big, Vec3::ZERO, Rot3::IDENTITY);
        let k = NormalStiffness::new(1e6, 1.0);
        let (v, omega) = (Vec3::new(0.02, 0.0, -0.001), Vec3::new(0.002, -0.001, 0.0));
        let pose = |t: f64| placed(&cube, Vec3::new(0.1, 0.2, 0.75 - 1e-3) + v * t, Rot3::from_scaled_axis(omega * t) * Rot3::from_rotation_x(6e-3));
        let energy = |t: f64| {
            let (_, mut m) = evaluate(a, pose(t), &mut PairCache::default());
            let r = m.respond(&k);
            (r, m)
        };
        let h = 1e-6;
        let ((r0, m0), (r1, _)) = (energy(0.0), energy(h));
        assert!(m0.points().iter().any(|p| p.depth == 0.0) && m0.points().iter().filter(|p| p.depth > 0.0).count() == 2, "{m0:?}");
        let rate = (r1.elastic_energy - r0.elastic_energy) / h;
        let b0 = pose(0.0);
        let power = r0.force * -(v + omega.cross(r0.point - b0.position)).dot(Vec3::Z);
        println!("dE/dt = {rate:.9e} W, F · (approach at the point) = {power:.9e} W");
        assert!((rate - power).abs() < 1e-5 * power.abs(), "{rate} {power}");
    }

    #[test]
    fn a_contact_of_more_points_than_the_manifold_holds_keeps_the_largest_shares() {
        // Two 20-gon prisms face to face, turned by half a side: their overlap is a 40-gon.
        let ring = |z: f64| (0..20).map(move |k| Vec3::new(0.2 * (0.1 * std::f64::consts::PI * k as f64).cos(), 0.2 * (0.1 * std::f64::consts::PI * k as f64).sin(), z));
        let prism = ContactShape::new(&ConvexPolyhedron::from_points(&ring(-0.1).chain(ring(0.1)).collect::<Vec<_>>()).unwrap()).unwrap();
        let a = placed(&prism, Vec3::ZERO, Rot3::IDENTITY);
        let b = placed(&prism, Vec3::new(0.0, 0.0, 0.2 - 1e-3), Rot3::from_rotation_z(0.05 * std::f64::consts::PI));
        let (_, mut m) = evaluate(a, b, &mut PairCache::default());
        assert_eq!(m.points().len(), MANIFOLD_POINTS);
        assert!((m.points().iter().map(|p| p.weight).sum::<f64>() - 1.0).abs() < 1e-12);
        let r = m.respond(&NormalStiffness::new(1e6, 0.5));
        assert!((r.force - 1e3).abs() < 1e-6 && (r.point.z - (0.1 - 5e-4)).abs() < 1e-12, "{r:?}");
    }
}
