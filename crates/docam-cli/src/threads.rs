//! The `--threads` argument: 0 (all cores) to [`MAX_THREADS`].

use docam::scan::MAX_THREADS;

/// Parses `--threads N`, refusing more than [`MAX_THREADS`] before any pool is made.
pub fn parse(text: &str) -> Result<usize, String> {
    let threads: usize = text
        .parse()
        .map_err(|_| format!("`{text}` is not a whole number of threads"))?;
    if threads > MAX_THREADS {
        return Err(format!("at most {MAX_THREADS} threads, got {threads}"));
    }
    Ok(threads)
}
