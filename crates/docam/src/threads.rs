//! The worker threads of the parallel stages (warp, enhance): rayon's global pool, or one pool
//! per calling thread and thread count asked for, made on first use and kept while the calling
//! thread lives. Callers on different threads (Python threads, say) asking for n threads each
//! get n workers of their own, not a share of one pool.

use std::cell::RefCell;
use std::sync::Arc;

use rayon::{ThreadPool, ThreadPoolBuildError, ThreadPoolBuilder};

thread_local! {
    /// The pools this thread has made so far, by thread count.
    static POOLS: RefCell<Vec<(usize, Arc<ThreadPool>)>> = const { RefCell::new(Vec::new()) };
}

/// Runs `op` on `threads` worker threads: 0 on rayon's global pool (all cores), n on this calling
/// thread's pool of n threads (made on its first call for n).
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

/// This thread's kept pool of `threads` threads.
fn pool(threads: usize) -> Result<Arc<ThreadPool>, ThreadPoolBuildError> {
    POOLS.with_borrow_mut(|pools| {
        if let Some((_, pool)) = pools.iter().find(|(n, _)| *n == threads) {
            return Ok(Arc::clone(pool));
        }
        let pool = Arc::new(ThreadPoolBuilder::new().num_threads(threads).build()?);
        pools.push((threads, Arc::clone(&pool)));
        Ok(pool)
    })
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

    #[test]
    fn callers_on_two_threads_get_a_pool_each() {
        let here = pool(1).unwrap();
        let there = std::thread::spawn(|| pool(1).unwrap()).join().unwrap();
        assert!(!Arc::ptr_eq(&here, &there));
    }
}
