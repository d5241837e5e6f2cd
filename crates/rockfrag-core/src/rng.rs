//! Deterministic random streams.
//!
//! Every random draw comes from a stream derived from (run seed, purpose, id), so results do
//! not depend on thread count or on the order of unrelated draws (docs/architecture.md).
use rand::SeedableRng;
use rand_pcg::Pcg64;

/// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mixer.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// FNV-1a hash of a purpose label, so streams are named, not numbered.
fn label_hash(label: &str) -> u64 {
    label
        .bytes()
        .fold(0xCBF2_9CE4_8422_2325, |h, b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01B3))
}

/// The random stream for `(seed, purpose, id)`, e.g. `stream(run_seed, "strength", body_id)`.
pub fn stream(seed: u64, purpose: &str, id: u64) -> Pcg64 {
    let key = mix(mix(mix(seed) ^ label_hash(purpose)) ^ id);
    Pcg64::seed_from_u64(key)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngExt;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let a: f64 = stream(7, "shape", 3).random();
        let b: f64 = stream(7, "shape", 3).random();
        let c: f64 = stream(7, "shape", 4).random();
        let d: f64 = stream(7, "strength", 3).random();
        let e: f64 = stream(8, "shape", 3).random();
        assert_eq!(a, b);
        assert!(a != c && a != d && a != e && c != d);
    }
}
