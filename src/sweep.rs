//! Many independent runs on all cores, deterministic whatever the thread count.
//!
//! Run `i` is computed by `f(i)` alone and stored at index `i` (rayon's
//! indexed `collect` keeps the order), so the result does not depend on how
//! the runs were spread over threads. On wasm32, where the browser gives no
//! threads, rayon runs every job on the calling thread.

use rayon::prelude::*;

/// Maps `f` over `0..n` on `threads` threads (0 = rayon's global pool, all
/// cores), keeping the order. Where a pool of `threads` cannot be built (no
/// threads on this platform) the runs go on the calling thread.
pub fn map_indexed<T: Send>(n: usize, threads: usize, f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    let run = || (0..n).into_par_iter().map(&f).collect::<Vec<T>>();
    if threads == 0 || cfg!(target_arch = "wasm32") {
        return run();
    }
    match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(pool) => pool.install(run),
        Err(_) => (0..n).map(&f).collect(),
    }
}
