//! Contact history: the persistent state of one candidate pair, kept from step to step and
//! carried over when the broad phase rebuilds its list (keyed by body ids, so adding or
//! removing bodies never disturbs the other pairs).
use super::contact_geometry::ContactGeometry;
use super::pair_cache::PairCache;
use super::normal_law::NormalHistory;
use crate::math::Vec3;

/// What body a of a pair touches.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Contactee {
    /// Another body, by id.
    Body(u64),
    /// A wall, by index (in the order walls were added).
    Wall(usize),
}

/// State of one candidate pair (body a, contactee b): what the contact laws and the
/// accumulation read and write. The narrow phase's cache of the pair lies in its own array
/// beside it ([`PairList`]), so that the laws' and the accumulation's passes stream through
/// these alone; the laws' pass also reads the cache's contact manifold of a pair that has one
/// (`PairCache::manifold`, `ContactEnergy::Manifold` only; `PairGate::manifold`).
#[derive(Clone, Debug, PartialEq)]
pub struct PairState {
    /// Id of body a (the lower id for body pairs).
    pub a: u64,
    /// What a touches.
    pub b: Contactee,
    /// Index of a in the body arrays (valid between structural changes).
    pub ia: usize,
    /// Index of b (body index or wall index).
    pub ib: usize,
    /// Current contact geometry; `None` when apart.
    pub geometry: Option<ContactGeometry>,
    /// Walton–Braun history.
    pub normal_history: NormalHistory,
    /// Tangential spring force on a (N).
    pub spring: Vec3,
    /// Twisting spring moment on a about the contact normal (N m; `twisting_law`).
    pub twist: f64,
    /// Normal force magnitude (N).
    pub normal_force: f64,
    /// The normal law's force F(δ) (N); `normal_force` is it times the geometry's force factor.
    pub law_force: f64,
    /// Overlap at the previous evaluation (m).
    pub last_overlap: f64,
    /// Work done by the normal force while the overlap increased, since the contact opened (J).
    pub loading_work: f64,
    /// Share of `loading_work` that body a receives (the rest, or all under the full split, goes to b).
    pub share_a: f64,
    /// Share of `loading_work` that body b receives.
    pub share_b: f64,
    /// Elastic energy stored now, normal + tangential (J).
    pub elastic: f64,
    /// Hysteresis dissipation of the last evaluation (J).
    pub dissipated_normal: f64,
    /// Friction dissipation of the last evaluation (J).
    pub dissipated_friction: f64,
    /// Energy removed by the temporary contact damping over the last step (J).
    pub dissipated_damping: f64,
    /// Elastic energy the contact was born with when a newborn body already overlapped at its
    /// first evaluation (J; 0 otherwise).
    pub adopted: f64,
    /// Total force on a (N); b receives its opposite.
    pub force_a: Vec3,
    /// Torque on a about its centroid (N m).
    pub torque_a: Vec3,
    /// Torque on b about its centroid (N m).
    pub torque_b: Vec3,
}

impl PairState {
    /// A fresh pair with no contact history.
    pub fn new(a: u64, b: Contactee, ia: usize, ib: usize) -> Self {
        PairState {
            a,
            b,
            ia,
            ib,
            geometry: None,
            normal_history: NormalHistory::default(),
            spring: Vec3::ZERO,
            twist: 0.0,
            normal_force: 0.0,
            law_force: 0.0,
            last_overlap: 0.0,
            loading_work: 0.0,
            share_a: 0.0,
            share_b: 0.0,
            elastic: 0.0,
            dissipated_normal: 0.0,
            dissipated_friction: 0.0,
            dissipated_damping: 0.0,
            adopted: 0.0,
            force_a: Vec3::ZERO,
            torque_a: Vec3::ZERO,
            torque_b: Vec3::ZERO,
        }
    }

    /// Sort key (a id, contactee).
    pub fn key(&self) -> (u64, Contactee) {
        (self.a, self.b)
    }

    /// Whether the pair carries no contact history (nothing to forget).
    pub fn is_open(&self) -> bool {
        self.last_overlap == 0.0 && self.normal_history.max_overlap == 0.0 && self.spring == Vec3::ZERO && self.twist == 0.0 && self.force_a == Vec3::ZERO && self.elastic == 0.0
    }

    /// Forget the contact (it opened): history, forces, loading work (the narrow phase's cache
    /// of the pair is kept, in its own array).
    pub fn open(&mut self) {
        *self = PairState::new(self.a, self.b, self.ia, self.ib);
    }
}

/// The part of a body pair's state that the force pass reads for every candidate pair, kept in
/// its own compact array beside the pairs (24 bytes against a `PairState`'s ~340): most
/// candidate pairs are apart, and for them the pass reads only this instead of streaming every
/// pair state through the cache. Measured with `examples/engine_bench` (1 thread): 2000 rocks
/// with 20721 candidate pairs, 8 of them touching, 2.3e6 -> 7.4e6 particle-steps/s; 500 rocks,
/// 4519 pairs, 157 touching, 0.93e6 -> 1.1-1.2e6; a 100-rock deposition is bit-identical.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairGate {
    /// Index of body a.
    pub ia: u32,
    /// Index of body b.
    pub ib: u32,
    /// A lower bound of the gap between the two bodies (m), 0 if unknown or touching: the
    /// pair's `PairCache::clearance`, lowered each step by how far the bodies can have moved.
    pub clearance: f64,
    /// Whether the narrow phase evaluated the pair this step (if not, it is apart and open, or
    /// frozen with its forces).
    pub evaluated: bool,
    /// Whether the pair's last evaluation found it touching (it has a contact geometry).
    pub touching: bool,
    /// Whether the pair's cache holds a contact manifold (`PairCache::manifold`,
    /// `ContactEnergy::Manifold`): only then does the laws' pass read the cache.
    pub manifold: bool,
}

impl PairGate {
    /// The gate of `p` with narrow-phase cache `cache`.
    pub fn of(p: &PairState, cache: &PairCache) -> Self {
        PairGate { ia: p.ia as u32, ib: p.ib as u32, clearance: cache.clearance, evaluated: false, touching: p.geometry.is_some(), manifold: cache.manifold.is_some() }
    }
}

/// Candidate pairs sorted by key, in two parallel arrays: `caches[k]` is the narrow phase's
/// cache (type `C`) of `states[k]`.
#[derive(Clone, Debug, Default)]
pub struct PairList<C> {
    /// The pairs' states.
    pub states: Vec<PairState>,
    /// Their narrow-phase caches.
    pub caches: Vec<C>,
}

impl<C: Default> PairList<C> {
    /// Number of pairs.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// Whether there is no pair.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// Rebuild the list as the sorted list `keys` ((a id, a index, contactee, b index)),
    /// keeping the state and cache of every pair present in both (both sorted by key), in
    /// place: the surviving pairs are moved down over the dropped ones, in order, then, from the
    /// back, each up to the position of its key (never down: the survivors are a subsequence of
    /// `keys`), the other keys getting fresh pairs. No second list: the pairs take the memory
    /// of the longer of the two lists, not of both (issue #15).
    pub fn merge(&mut self, keys: &[(u64, usize, Contactee, usize)]) {
        let key = |k: usize| (keys[k].0, keys[k].2);
        let (mut kept, mut k) = (0, 0);
        for j in 0..self.states.len() {
            let old = self.states[j].key();
            while k < keys.len() && key(k) < old {
                k += 1;
            }
            if k < keys.len() && key(k) == old {
                self.states.swap(kept, j);
                self.caches.swap(kept, j);
                kept += 1;
                k += 1;
            }
        }
        self.states.truncate(kept);
        self.caches.truncate(kept);
        // From here on the positions from `survivors` to the key being placed hold placeholders.
        self.states.resize_with(keys.len(), || PairState::new(0, Contactee::Wall(0), 0, 0));
        self.caches.resize_with(keys.len(), C::default);
        let mut survivors = kept;
        for (k, &(a, ia, b, ib)) in keys.iter().enumerate().rev() {
            if survivors > 0 && self.states[survivors - 1].key() == (a, b) {
                survivors -= 1;
                self.states.swap(survivors, k);
                self.caches.swap(survivors, k);
                let s = &mut self.states[k];
                (s.ia, s.ib) = (ia, ib);
            } else {
                self.states[k] = PairState::new(a, b, ia, ib);
                self.caches[k] = C::default();
            }
        }
    }

    /// Keep the pairs (with their caches) for which `keep` returns true, in order.
    pub fn retain(&mut self, mut keep: impl FnMut(&mut PairState) -> bool) {
        let mut kept = 0;
        for k in 0..self.states.len() {
            if keep(&mut self.states[k]) {
                self.states.swap(kept, k);
                self.caches.swap(kept, k);
                kept += 1;
            }
        }
        self.states.truncate(kept);
        self.caches.truncate(kept);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merge_keeps_history_of_surviving_pairs_only() {
        let states = vec![PairState::new(1, Contactee::Body(2), 0, 1), PairState::new(1, Contactee::Body(3), 0, 2), PairState::new(2, Contactee::Wall(0), 1, 0)];
        let mut pairs = PairList { states, caches: vec![1u32, 2, 3] };
        pairs.states[1].loading_work = 5.0;
        pairs.states[2].loading_work = 7.0;
        let keys = [(1, 0, Contactee::Body(3), 1), (2, 0, Contactee::Wall(0), 0), (4, 1, Contactee::Body(5), 2)];
        pairs.merge(&keys);
        let works: Vec<f64> = pairs.states.iter().map(|p| p.loading_work).collect();
        assert_eq!(works, vec![5.0, 7.0, 0.0]);
        assert_eq!(pairs.caches, vec![2, 3, 0], "caches travel with their pairs, new ones are fresh");
        assert_eq!((pairs.states[0].ia, pairs.states[0].ib), (0, 1), "indices refreshed");
    }

    #[test]
    fn merge_in_place_is_a_merge_into_a_new_list() {
        // Pairs dropped and added at the front, in the middle and at the back, the list growing
        // and shrinking: each kept pair's state and cache at its key's position, fresh ones
        // elsewhere, as a lookup of every key in the old list gives.
        let pair = |a: u64| (a, a as usize, Contactee::Body(a + 100), a as usize + 1);
        for (old, new) in [(vec![1, 2, 3, 5, 8, 9], vec![0, 2, 4, 5, 6, 7, 9, 10]), (vec![0, 1, 2, 3, 4, 5, 6], vec![3]), (vec![], vec![1, 2]), (vec![4, 5], vec![])] {
            let states = old.iter().map(|&a| PairState { loading_work: a as f64, ..PairState::new(a, Contactee::Body(a + 100), 0, 0) }).collect();
            let mut pairs = PairList { states, caches: old.iter().map(|&a| a as u32 + 1000).collect() };
            let keys: Vec<_> = new.iter().map(|&a| pair(a)).collect();
            pairs.merge(&keys);
            let kept = |a: u64| old.contains(&a);
            assert_eq!(pairs.states.iter().map(|p| p.key()).collect::<Vec<_>>(), keys.iter().map(|k| (k.0, k.2)).collect::<Vec<_>>());
            assert_eq!(pairs.states.iter().map(|p| p.loading_work).collect::<Vec<_>>(), new.iter().map(|&a| if kept(a) { a as f64 } else { 0.0 }).collect::<Vec<_>>());
            assert_eq!(pairs.caches, new.iter().map(|&a| if kept(a) { a as u32 + 1000 } else { 0 }).collect::<Vec<_>>());
            assert!(pairs.states.iter().zip(&keys).all(|(p, k)| (p.ia, p.ib) == (k.1, k.3)), "indices refreshed");
        }
    }

    #[test]
    fn retain_keeps_states_and_caches_together_in_order() {
        let states = (0..5).map(|k| PairState::new(k, Contactee::Wall(0), k as usize, 0)).collect();
        let mut pairs = PairList { states, caches: vec![10u32, 11, 12, 13, 14] };
        pairs.retain(|p| p.a % 2 == 0);
        assert_eq!(pairs.states.iter().map(|p| p.a).collect::<Vec<_>>(), vec![0, 2, 4]);
        assert_eq!(pairs.caches, vec![10, 12, 14]);
    }
}
