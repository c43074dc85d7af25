//! Deterministic data parallelism on the platform's threads
//! ([`crate::platform::par_map`]: rayon natively, a plain loop on wasm).
//!
//! Sums are split into a fixed number of chunks whatever the thread count,
//! and the partial results are combined in chunk order, so every run gives
//! bit-identical floating-point results.

/// Number of chunks a range is split into for [`map_reduce`].
const CHUNKS: usize = 64;

/// Splits `0..n` into fixed chunks, folds each chunk with `fold` starting
/// from `identity()`, and combines the chunk results in order with `reduce`.
pub fn map_reduce<T, I, F, R>(n: usize, identity: I, fold: F, reduce: R) -> T
where
    T: Send,
    I: Fn() -> T + Sync + Send,
    F: Fn(&mut T, usize) + Sync + Send,
    R: Fn(T, T) -> T,
{
    let chunk = n.div_ceil(CHUNKS).max(1);
    let ranges: Vec<(usize, usize)> = (0..n).step_by(chunk).map(|s| (s, (s + chunk).min(n))).collect();
    let run = |&(s, e): &(usize, usize)| {
        let mut acc = identity();
        for i in s..e {
            fold(&mut acc, i);
        }
        acc
    };
    let parts: Vec<T> = crate::platform::par_map(&ranges, run);
    let mut parts = parts.into_iter();
    let first = parts.next().unwrap_or_else(&identity);
    parts.fold(first, reduce)
}

/// `(0..n).map(f).collect()`, in parallel natively.
pub fn map<T, F>(n: usize, f: F) -> Vec<T>
where
    T: Send,
    F: Fn(usize) -> T + Sync + Send,
{
    crate::platform::par_map_range(n, f)
}
