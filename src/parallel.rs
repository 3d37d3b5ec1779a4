//! Splitting a table build over the machine's cores (std threads natively; one thread on wasm32,
//! where the page splits the work over Workers instead).
//!
//! Every split used by the crate is of independent pieces of work (load positions of the moving
//! kernel, frequencies of the stationary kernel and of ESD1) whose results are put together in a
//! fixed order, so a table is bit-identical however many threads built it
//! (`tests/fast/moving_irf.rs`).

use crate::error::Error;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};

thread_local! {
    /// The thread count set by [`with_threads`] on this thread.
    static OVERRIDE: std::cell::Cell<Option<usize>> = const { std::cell::Cell::new(None) };
}

/// Threads a build may use: on wasm32 one; natively the count [`with_threads`] set on this thread,
/// else `ROLLNOISE_THREADS` from the environment (for benchmarks), else the machine's available
/// parallelism. A part running on a thread of [`run_parts`] or [`join`] splits no further (1).
pub fn threads() -> usize {
    #[cfg(target_arch = "wasm32")]
    {
        1
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        OVERRIDE.with(|o| o.get()).unwrap_or_else(|| {
            std::env::var("ROLLNOISE_THREADS")
                .ok()
                .and_then(|v| v.parse::<usize>().ok())
                .filter(|&n| n >= 1)
                .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        })
    }
}

/// `f()` with [`threads`] = `n` (≥ 1) on this thread: a caller that runs several builds on threads of
/// its own (a sweep) gives each 1, and tests compare builds on different counts.
pub fn with_threads<R>(n: usize, f: impl FnOnce() -> R) -> R {
    let before = OVERRIDE.with(|o| o.replace(Some(n.max(1))));
    let out = f();
    OVERRIDE.with(|o| o.set(before));
    out
}

/// `0..n` split into `parts` contiguous ranges of sizes differing by at most one (fewer if n < parts).
pub fn split(n: usize, parts: usize) -> Vec<Range<usize>> {
    let parts = parts.clamp(1, n.max(1));
    (0..parts).map(|i| (i * n / parts)..((i + 1) * n / parts)).collect()
}

/// A part of a split build: `work(range, progress)` computes the part of `range`, reporting its own
/// progress (0 … 1) and stopping with [`Error::Cancelled`] when `progress` returns false.
pub type Part<'a, T> = dyn Fn(Range<usize>, &mut dyn FnMut(f64) -> bool) -> Result<T, Error> + Sync + 'a;

/// `work(range, progress)` for each of `ranges`, on one thread each (the first on the calling thread,
/// which alone reports to `progress`), results in the order of `ranges`. If `progress` returns false,
/// or any part fails, the others are asked to stop (their `progress` returns false) and the first
/// error in range order is returned.
///
/// # Errors
/// The first error of a part, in range order.
pub fn run_parts<T: Send>(
    ranges: &[Range<usize>],
    work: &Part<'_, T>,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<Vec<T>, Error> {
    let stop = AtomicBool::new(false);
    let results: Vec<Result<T, Error>> = if ranges.len() <= 1 || threads() == 1 {
        ranges.iter().map(|r| work(r.clone(), progress)).collect()
    } else {
        std::thread::scope(|s| {
            let handles: Vec<_> = ranges[1..]
                .iter()
                .map(|r| {
                    let stop = &stop;
                    s.spawn(move || {
                        let out = with_threads(1, || work(r.clone(), &mut |_| !stop.load(Ordering::Relaxed)));
                        if out.is_err() {
                            stop.store(true, Ordering::Relaxed);
                        }
                        out
                    })
                })
                .collect();
            let first = with_threads(1, || {
                work(ranges[0].clone(), &mut |x| {
                    let go = progress(x) && !stop.load(Ordering::Relaxed);
                    if !go {
                        stop.store(true, Ordering::Relaxed);
                    }
                    go
                })
            });
            if first.is_err() {
                stop.store(true, Ordering::Relaxed);
            }
            std::iter::once(first)
                .chain(handles.into_iter().map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p))))
                .collect()
        })
    };
    results.into_iter().collect()
}

/// `(a(), b())`, with `a` on a thread of its own beside `b` on the calling thread when there is more
/// than one thread ([`threads`]), else one after the other.
pub fn join<A: Send, B>(a: impl FnOnce() -> A + Send, b: impl FnOnce() -> B) -> (A, B) {
    if threads() == 1 {
        let x = a();
        return (x, b());
    }
    std::thread::scope(|s| {
        let h = s.spawn(|| with_threads(1, a));
        let y = b();
        (h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)), y)
    })
}

/// `f(i)` for `i in 0..n`, on up to [`threads`] threads, in order. Thread t takes `i = t, t + T, …`
/// (interleaved, so that a cost that grows along i, such as ESD1's at low frequencies, is shared
/// evenly).
pub fn map<T: Send>(n: usize, f: &(dyn Fn(usize) -> T + Sync)) -> Vec<T> {
    let count = threads().clamp(1, n.max(1));
    let parts = run_parts(
        &split(count, count),
        &|r, _| Ok((r.start..n).step_by(count).map(f).collect::<Vec<T>>()),
        &mut |_| true,
    )
    .unwrap_or_else(|_| unreachable!("the parts of a map never fail"));
    let mut iters: Vec<_> = parts.into_iter().map(|p| p.into_iter()).collect();
    (0..n).map(|i| iters[i % count].next().expect("each index computed once")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_covers_the_range_in_order_without_gaps() {
        for (n, parts) in [(32, 2), (32, 3), (5, 8), (0, 4), (7, 1)] {
            let r = split(n, parts);
            assert_eq!(r.first().unwrap().start, 0);
            assert_eq!(r.last().unwrap().end, n);
            assert!(r.windows(2).all(|w| w[0].end == w[1].start), "{r:?}");
            assert!(r.iter().all(|x| x.len() + 1 >= n / r.len()), "{r:?}");
        }
    }

    #[test]
    fn map_keeps_the_order_and_a_failing_part_stops_the_run() {
        for threads in [1, 2, 3, 16] {
            let got = with_threads(threads, || map(10, &|i| i * i));
            assert_eq!(got, (0..10).map(|i| i * i).collect::<Vec<_>>(), "{threads} threads");
        }
        assert!(map(0, &|i| i).is_empty());
        let out = run_parts(
            &split(8, 4),
            &|r, _| if r.start >= 4 { Err(Error::Setup(format!("part {}", r.start))) } else { Ok(r.len()) },
            &mut |_| true,
        );
        assert_eq!(out.unwrap_err().to_string(), Error::Setup("part 4".into()).to_string());
    }
}
