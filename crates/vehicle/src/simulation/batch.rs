//! Independent runs spread over threads: the CLI's `compare` and the Python `compare` batch.

use std::sync::atomic::{AtomicUsize, Ordering};

/// Calls `job(i)` for every `i` in `0..count` on `threads` scoped worker threads that take the
/// next index from a shared counter, and returns the results in index order. A job that panicked
/// (a bug, never bad input: runs report errors as values) leaves `None` in its slot.
pub fn run_batch<R: Send>(
    count: usize,
    threads: usize,
    job: impl Fn(usize) -> R + Sync,
) -> Vec<Option<R>> {
    let next = AtomicUsize::new(0);
    let mut slots: Vec<Option<R>> = (0..count).map(|_| None).collect();
    let finished: Vec<(usize, R)> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads.clamp(1, count.max(1)))
            .map(|_| {
                scope.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        if i >= count {
                            break mine;
                        }
                        mine.push((i, job(i)));
                    }
                })
            })
            .collect();
        workers.into_iter().filter_map(|worker| worker.join().ok()).flatten().collect()
    });
    for (i, result) in finished {
        slots[i] = Some(result);
    }
    slots
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_job_runs_once_and_results_keep_their_order() {
        let calls = AtomicUsize::new(0);
        let results = run_batch(37, 3, |i| {
            calls.fetch_add(1, Ordering::Relaxed);
            i * i
        });
        assert_eq!(calls.load(Ordering::Relaxed), 37);
        assert_eq!(results, (0..37).map(|i| Some(i * i)).collect::<Vec<_>>());
        assert!(run_batch(0, 4, |i| i).is_empty());
        assert_eq!(run_batch(2, 0, |i| i + 1), vec![Some(1), Some(2)], "0 threads means 1");
    }
}
