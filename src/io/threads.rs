//! How many threads a command may compute on.

/// The most threads a command computes on. One per core is the fastest; far more than cores
/// only costs memory and start-up (100,000 threads abort the process, and a signal waits for
/// each to stop), so a larger count is refused rather than started.
pub const MAX_THREADS: usize = 256;
