//! The worker threads of the parallel stages (warp, enhance): rayon's global pool, or one pool
//! per thread count asked for, made on first use and kept.

use std::sync::{Arc, Mutex, PoisonError};

use rayon::{ThreadPool, ThreadPoolBuildError, ThreadPoolBuilder};

/// The pools made so far, by thread count.
static POOLS: Mutex<Vec<(usize, Arc<ThreadPool>)>> = Mutex::new(Vec::new());

/// Runs `op` on `threads` worker threads: 0 on rayon's global pool (all cores), n on the pool of
/// n threads (made on the first call for n).
///
/// # Errors
/// The pool of n threads cannot be made.
pub(crate) fn install<R: Send>(
    threads: usize,
    op: impl FnOnce() -> R + Send,
) -> Result<R, ThreadPoolBuildError> {
    if threads == 0 {
        return Ok(op());
    }
    Ok(pool(threads)?.install(op))
}

/// The kept pool of `threads` threads.
fn pool(threads: usize) -> Result<Arc<ThreadPool>, ThreadPoolBuildError> {
    let mut pools = POOLS.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some((_, pool)) = pools.iter().find(|(n, _)| *n == threads) {
        return Ok(Arc::clone(pool));
    }
    let pool = Arc::new(ThreadPoolBuilder::new().num_threads(threads).build()?);
    pools.push((threads, Arc::clone(&pool)));
    Ok(pool)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pool_is_made_once_per_thread_count_and_runs_on_that_many_threads() {
        assert_eq!(install(3, rayon::current_num_threads).unwrap(), 3);
        let first = pool(3).unwrap();
        assert!(Arc::ptr_eq(&first, &pool(3).unwrap()));
        assert_eq!(install(0, || 7).unwrap(), 7);
    }
}
