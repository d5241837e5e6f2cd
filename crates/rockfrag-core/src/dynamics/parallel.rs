//! Data-parallel loops over bodies or pairs with rayon, sequential below a size where the
//! thread hand-off costs more than it saves. Each item is computed the same way on any number
//! of threads, so results are bit-identical for 1 or N threads.
//!
//! Two grains: `each_mut`/`each_mut2`/`each_mut3` for costly items (contact pairs, a narrow
//! phase or a contact law each, a body's rotation step), `each_light_mut`/`each_light_mut2` for the
//! few-nanosecond body updates of the integrator, where a fork-join (a few µs) only pays on
//! thousands of bodies (measured on 500 rocks: the integration took 70 µs per step on 1 thread
//! and 98 µs on 2 with the pairs' grain for every loop).
use rayon::prelude::*;

/// Below this many costly items a loop runs on the calling thread.
pub const PARALLEL_MIN: usize = 256;
/// Smallest share of costly items a thread takes.
const CHUNK: usize = 64;
/// Below this many light items a loop runs on the calling thread.
pub const LIGHT_PARALLEL_MIN: usize = 4096;
/// Smallest share of light items a thread takes.
const LIGHT_CHUNK: usize = 1024;

/// Runs `op` on a thread of rayon's pool, so that the loops inside it fork and join among the
/// pool's threads instead of each handing its work over from outside the pool and waking it
/// (a futex round trip per loop: on a 300-rock impact on 1 thread the kernel's scheduling took
/// 12 % of the time). The stepping loops of the world and the simulation run in it.
pub fn in_pool<R: Send>(op: impl FnOnce() -> R + Send) -> R {
    let mut result = None;
    rayon::scope(|_| result = Some(op()));
    result.expect("the scope ran")
}

/// Whether a loop of `len` items with threshold `min` runs in parallel (never on one thread).
fn parallel(len: usize, min: usize) -> bool {
    len >= min && rayon::current_num_threads() > 1
}

fn each<A: Send>(a: &mut [A], min: usize, chunk: usize, f: impl Fn(usize, &mut A) + Sync + Send) {
    if parallel(a.len(), min) {
        a.par_iter_mut().with_min_len(chunk).enumerate().for_each(|(i, x)| f(i, x));
    } else {
        a.iter_mut().enumerate().for_each(|(i, x)| f(i, x));
    }
}

fn each2<A: Send, B: Send>(a: &mut [A], b: &mut [B], min: usize, chunk: usize, f: impl Fn(usize, &mut A, &mut B) + Sync + Send) {
    if parallel(a.len(), min) {
        a.par_iter_mut().zip(b.par_iter_mut()).with_min_len(chunk).enumerate().for_each(|(i, (x, y))| f(i, x, y));
    } else {
        a.iter_mut().zip(b.iter_mut()).enumerate().for_each(|(i, (x, y))| f(i, x, y));
    }
}

/// `f(i, &mut a[i])` for every i (costly items).
pub fn each_mut<A: Send>(a: &mut [A], f: impl Fn(usize, &mut A) + Sync + Send) {
    each(a, PARALLEL_MIN, CHUNK, f);
}

/// `f(i, &mut a[i], &mut b[i])` for every i (equal lengths; costly items).
pub fn each_mut2<A: Send, B: Send>(a: &mut [A], b: &mut [B], f: impl Fn(usize, &mut A, &mut B) + Sync + Send) {
    each2(a, b, PARALLEL_MIN, CHUNK, f);
}

/// `f(i, &mut a[i], &mut b[i], &mut c[i])` for every i (equal lengths; costly items).
pub fn each_mut3<A: Send, B: Send, C: Send>(a: &mut [A], b: &mut [B], c: &mut [C], f: impl Fn(usize, &mut A, &mut B, &mut C) + Sync + Send) {
    if parallel(a.len(), PARALLEL_MIN) {
        a.par_iter_mut().zip(b.par_iter_mut()).zip(c.par_iter_mut()).with_min_len(CHUNK).enumerate().for_each(|(i, ((x, y), z))| f(i, x, y, z));
    } else {
        a.iter_mut().zip(b.iter_mut()).zip(c.iter_mut()).enumerate().for_each(|(i, ((x, y), z))| f(i, x, y, z));
    }
}

/// Items of a block of [`each_selected_mut3`].
const BLOCK: usize = 128;
/// How many selected items ahead [`each_selected_mut3`] prefetches.
const AHEAD: usize = 2;

/// `f(i, &mut a[i], &mut b[i], &mut c[i])` for every i for which `select(i, …)` (called first,
/// on every item) returned true; `ahead(&a[j], &c[j])` is called before, `AHEAD` selected items
/// ahead of item j in its block (of `BLOCK` items, each on one thread), to prefetch what `f`
/// will read of it. For the candidate pairs, most of which a cheap test passes over: the few
/// evaluated are scattered over arrays of tens of megabytes, and their first reads were cache
/// misses (a third of the narrow phase's samples on an impact, `perf`). Each item is
/// computed as by [`each_mut3`], so the results are too.
pub fn each_selected_mut3<A: Send + Sync, B: Send, C: Send + Sync>(
    a: &mut [A],
    b: &mut [B],
    c: &mut [C],
    select: impl Fn(usize, &mut A, &mut B, &mut C) -> bool + Sync + Send,
    ahead: impl Fn(&A, &C) + Sync + Send,
    f: impl Fn(usize, &mut A, &mut B, &mut C) + Sync + Send,
) {
    let block = |k: usize, (a, (b, c)): (&mut [A], (&mut [B], &mut [C]))| {
        let first = k * BLOCK;
        let mut chosen = [0u8; BLOCK];
        let mut n = 0;
        for (j, ((x, y), z)) in a.iter_mut().zip(b.iter_mut()).zip(c.iter_mut()).enumerate() {
            if select(first + j, x, y, z) {
                chosen[n] = j as u8;
                n += 1;
            }
        }
        for &j in &chosen[..n.min(AHEAD)] {
            ahead(&a[j as usize], &c[j as usize]);
        }
        for m in 0..n {
            if m + AHEAD < n {
                let j = chosen[m + AHEAD] as usize;
                ahead(&a[j], &c[j]);
            }
            let j = chosen[m] as usize;
            f(first + j, &mut a[j], &mut b[j], &mut c[j]);
        }
    };
    if parallel(a.len(), PARALLEL_MIN) {
        a.par_chunks_mut(BLOCK).zip(b.par_chunks_mut(BLOCK).zip(c.par_chunks_mut(BLOCK))).enumerate().for_each(|(k, x)| block(k, x));
    } else {
        a.chunks_mut(BLOCK).zip(b.chunks_mut(BLOCK).zip(c.chunks_mut(BLOCK))).enumerate().for_each(|(k, x)| block(k, x));
    }
}

/// Asks the processor to bring the memory of `x` into its caches (every 64-byte line of it),
/// without waiting for it; nothing is read, so results cannot change. A no-op off x86-64.
#[inline]
pub fn prefetch<T>(x: &T) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        let start = x as *const T as *const i8;
        for offset in (0..std::mem::size_of::<T>()).step_by(64) {
            // SAFETY: SSE is part of every x86-64 processor, and a prefetch reads nothing and
            // cannot fault, whatever the address.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(start.wrapping_add(offset)) };
        }
    }
}

/// `f(i, &mut a[i])` for every i (light items).
pub fn each_light_mut<A: Send>(a: &mut [A], f: impl Fn(usize, &mut A) + Sync + Send) {
    each(a, LIGHT_PARALLEL_MIN, LIGHT_CHUNK, f);
}

/// `f(i, &mut a[i], &mut b[i])` for every i (equal lengths; light items).
pub fn each_light_mut2<A: Send, B: Send>(a: &mut [A], b: &mut [B], f: impl Fn(usize, &mut A, &mut B) + Sync + Send) {
    each2(a, b, LIGHT_PARALLEL_MIN, LIGHT_CHUNK, f);
}
