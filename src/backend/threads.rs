//! Worker-thread counts (`--threads`, a config's `threads`): capped at a small multiple of the
//! cores, because threads beyond that only cost memory and scheduling, and a typo such as
//! 100000 would otherwise spawn that many.

/// Threads allowed per core.
pub const PER_CORE: usize = 4;

/// The most worker threads a pool gets on this machine.
pub fn max_threads() -> usize {
    PER_CORE * std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// `requested` threads, capped at [`max_threads`] with a warning, once per process (results
/// never depend on the thread count, so capping changes only speed); at least 1.
pub fn capped(requested: usize) -> usize {
    static WARNED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
    let max = max_threads();
    if requested > max {
        if !WARNED.swap(true, std::sync::atomic::Ordering::Relaxed) {
            eprintln!(
                "warning: {requested} threads capped at {max} ({PER_CORE} per core of the {} here)",
                max / PER_CORE
            );
        }
        return max;
    }
    requested.max(1)
}

/// A rayon pool of [`capped`]`(requested)` threads.
pub fn pool(requested: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(capped(requested))
        .build()
        .expect("a pool of at most a few threads per core can be built")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absurd_counts_are_capped() {
        assert_eq!(capped(100_000), max_threads());
        assert_eq!(capped(0), 1);
        assert_eq!(pool(100_000).current_num_threads(), max_threads());
    }
}
