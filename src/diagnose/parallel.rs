//! A small work queue: `n` independent jobs on `jobs` scoped threads, each thread with its
//! own state (an FFT [`Planner`](crate::spectral::Planner), say). Jobs are coarse (a file, a
//! simulated case), so a shared counter balances them; results come back in job order, so
//! the output does not depend on the thread count. (std threads rather than rayon: no
//! dependency is needed for this.)

use std::sync::Mutex;

/// Runs `f(&mut state, i)` for i = 0 … n−1 on `jobs` threads (clamped to 1 … n), each thread
/// starting from `init()`; returns the results in order of i.
///
/// ```
/// use gearscope::diagnose::parallel_map;
/// let squares = parallel_map(5, 3, || 0usize, |calls, i| { *calls += 1; i * i });
/// assert_eq!(squares, vec![0, 1, 4, 9, 16]);
/// ```
pub fn parallel_map<S, R, I, F>(n: usize, jobs: usize, init: I, f: F) -> Vec<R>
where
    R: Send,
    I: Fn() -> S + Sync,
    F: Fn(&mut S, usize) -> R + Sync,
{
    let next = Mutex::new(0usize);
    let out: Mutex<Vec<Option<R>>> = Mutex::new((0..n).map(|_| None).collect());
    std::thread::scope(|s| {
        for _ in 0..jobs.clamp(1, n.max(1)) {
            s.spawn(|| {
                let mut state = init();
                loop {
                    let i = {
                        let mut k = next.lock().expect("queue lock");
                        *k += 1;
                        *k - 1
                    };
                    if i >= n {
                        break;
                    }
                    let r = f(&mut state, i);
                    out.lock().expect("results lock")[i] = Some(r);
                }
            });
        }
    });
    out.into_inner()
        .expect("results lock")
        .into_iter()
        .map(|r| r.expect("every job ran"))
        .collect()
}
