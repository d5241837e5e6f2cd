//! Data-parallel loops over bodies or pairs with rayon, sequential below a size where the
//! thread hand-off costs more than it saves. Each item is computed the same way on any number
//! of threads, so results are bit-identical for 1 or N threads.
use rayon::prelude::*;

/// Below this many items a loop runs on the calling thread.
pub const PARALLEL_MIN: usize = 256;

/// `f(i, &mut a[i])` for every i.
pub fn each_mut<A: Send>(a: &mut [A], f: impl Fn(usize, &mut A) + Sync + Send) {
    if a.len() >= PARALLEL_MIN {
        a.par_iter_mut().with_min_len(64).enumerate().for_each(|(i, x)| f(i, x));
    } else {
        a.iter_mut().enumerate().for_each(|(i, x)| f(i, x));
    }
}

/// `f(i, &mut a[i], &mut b[i])` for every i (equal lengths).
pub fn each_mut2<A: Send, B: Send>(a: &mut [A], b: &mut [B], f: impl Fn(usize, &mut A, &mut B) + Sync + Send) {
    if a.len() >= PARALLEL_MIN {
        a.par_iter_mut().zip(b.par_iter_mut()).with_min_len(64).enumerate().for_each(|(i, (x, y))| f(i, x, y));
    } else {
        a.iter_mut().zip(b.iter_mut()).enumerate().for_each(|(i, (x, y))| f(i, x, y));
    }
}
