//! [`Planner`]: one place that makes and caches FFT plans and window coefficients.

use std::collections::HashMap;
use std::fmt;
use std::sync::{Arc, Mutex};

use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use rustfft::{Fft, FftPlanner};

use super::fourstep::FourStepReal;
use super::window::Window;

/// Caches real FFT plans (realfft, or [`super::FourStepReal`] from 2²⁰ points), complex FFT
/// plans (rustfft) and periodic window coefficients, so that repeated analyses of the same
/// length plan once.
///
/// Every spectrum function that needs an FFT has a `*_with(&mut Planner, …)` form; the plain
/// form makes a temporary planner. FFT plans and windows are also kept in one process-wide,
/// least-recently-used list bounded to 2^23 points per kind (as scipy.fft keeps its plans),
/// so a new planner reuses those of earlier ones; work buffers stay per planner. Plans are `Arc<dyn …>` and `Send + Sync`: plan once, then
/// share them across threads.
///
/// ```
/// use gearscope::spectral::{Planner, Window};
/// use std::sync::Arc;
/// let mut p = Planner::new();
/// let a = p.forward(1024);
/// let b = p.forward(1024);
/// assert!(Arc::ptr_eq(&a, &b)); // reused
/// assert_eq!(a.len(), 1024);
/// let w = p.window(Window::Hann, 1024);
/// assert!(Arc::ptr_eq(&w, &p.window(Window::Hann, 1024)));
/// assert!((w.iter().sum::<f64>() - 512.0).abs() < 1e-9);
/// ```
pub struct Planner {
    forward: HashMap<usize, Arc<dyn RealToComplex<f64>>>,
    inverse: HashMap<usize, Arc<dyn ComplexToReal<f64>>>,
    complex_forward: HashMap<usize, Arc<dyn Fft<f64>>>,
    complex_inverse: HashMap<usize, Arc<dyn Fft<f64>>>,
    windows: HashMap<(Window, usize), Arc<[f64]>>,
    window_sums: HashMap<(Window, usize), (f64, f64)>,
    threads: usize,
    real_pool: Vec<Vec<f64>>,
    complex_pool: Vec<Vec<Complex<f64>>>,
}

/// Work buffers kept per kind: a large transform needs at most three at once.
const POOL_MAX: usize = 3;

impl Default for Planner {
    fn default() -> Self {
        Self::new()
    }
}

impl fmt::Debug for Planner {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Planner")
            .field("cached_windows", &self.windows.len())
            .field("threads", &self.threads)
            .finish_non_exhaustive()
    }
}

impl Planner {
    /// An empty planner that may use every available core
    /// ([`std::thread::available_parallelism`]) for large segment averages.
    pub fn new() -> Self {
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        Self::with_threads(threads)
    }

    /// An empty planner using at most `threads` threads (`0` is taken as 1).
    ///
    /// Welch-type averages over at least 2^18 FFT samples split their segments over up to this
    /// many scoped threads. Results do not depend on the thread count: partial sums are formed
    /// over fixed blocks of segments and added in order.
    pub fn with_threads(threads: usize) -> Self {
        Planner {
            forward: HashMap::new(),
            inverse: HashMap::new(),
            complex_forward: HashMap::new(),
            complex_inverse: HashMap::new(),
            windows: HashMap::new(),
            window_sums: HashMap::new(),
            threads: threads.max(1),
            real_pool: Vec::new(),
            complex_pool: Vec::new(),
        }
    }

    /// The maximum number of threads this planner lets an analysis use.
    pub fn threads(&self) -> usize {
        self.threads
    }

    // Each length is planned by a fresh rustfft/realfft planner and cached here and in the
    // process-wide `SHARED` list (so a new planner, e.g. one per file or per plain-form call,
    // does not plan again the lengths another planner already planned). A shared
    // rustfft planner is history-dependent: its AVX planner re-bases a new plan on the largest
    // already-cached FFT among the plan's sub-lengths (`replan_with_cache`), so the
    // decomposition of length N (and its last-digit rounding) depended on which lengths this
    // planner had transformed before. A fresh planner per length gives every length one plan.

    /// The forward real-to-complex FFT of length `n` (unnormalised, `n/2 + 1` outputs).
    ///
    /// The plan depends only on `n` (never on what the planner planned before), so results
    /// are bit-identical for a fresh and a reused planner. From [`super::FOUR_STEP_MIN`]
    /// points it is a [`super::FourStepReal`] when `n` factors, else realfft's: planned in
    /// `O(√n)` (a cold realfft plan of 3 072 000 points took 70 ms, its transform 21 ms), at
    /// the price of a slower run (≈ 33 ms at that length), which a batch of equal-length
    /// records pays per record. Either way the input is work space: its contents are
    /// destroyed.
    pub fn forward(&mut self, n: usize) -> Arc<dyn RealToComplex<f64>> {
        self.forward
            .entry(n)
            .or_insert_with(|| {
                shared(&SHARED.forward, n, || match FourStepReal::new(n) {
                    Some(p) => Arc::new(p),
                    None => RealFftPlanner::new().plan_fft_forward(n),
                })
            })
            .clone()
    }

    /// The inverse complex-to-real FFT of length `n` (unnormalised, `n/2 + 1` inputs whose
    /// DC and, for even `n`, Nyquist imaginary parts must be zero). The plan depends only on
    /// `n`.
    pub fn inverse(&mut self, n: usize) -> Arc<dyn ComplexToReal<f64>> {
        self.inverse
            .entry(n)
            .or_insert_with(|| {
                shared(&SHARED.inverse, n, || {
                    RealFftPlanner::new().plan_fft_inverse(n)
                })
            })
            .clone()
    }

    /// The forward complex FFT of length `n` (unnormalised, `e^{−j2πkn/N}`). The plan depends
    /// only on `n`.
    pub fn complex_forward(&mut self, n: usize) -> Arc<dyn Fft<f64>> {
        self.complex_forward
            .entry(n)
            .or_insert_with(|| {
                shared(&SHARED.complex_forward, n, || {
                    FftPlanner::new().plan_fft_forward(n)
                })
            })
            .clone()
    }

    /// The inverse complex FFT of length `n` (unnormalised, `e^{+j2πkn/N}`). The plan depends
    /// only on `n`.
    pub fn complex_inverse(&mut self, n: usize) -> Arc<dyn Fft<f64>> {
        self.complex_inverse
            .entry(n)
            .or_insert_with(|| {
                shared(&SHARED.complex_inverse, n, || {
                    FftPlanner::new().plan_fft_inverse(n)
                })
            })
            .clone()
    }

    /// A zeroed complex work buffer of length `n`, reusing one returned by
    /// [`Planner::recycle_complex`] when possible. Large fresh allocations are mapped from the
    /// OS and page-faulted on first touch on every call (about as costly as a long FFT's
    /// arithmetic); reusing them avoids that. The planner keeps at most three buffers of
    /// each kind between calls.
    pub(crate) fn complex_buffer(&mut self, n: usize) -> Vec<Complex<f64>> {
        let mut v = take(&mut self.complex_pool, n);
        v.clear();
        v.resize(n, Complex::new(0.0, 0.0));
        v
    }

    /// A real work buffer of length `n` whose contents are unspecified (left over from an
    /// earlier use): for outputs that are overwritten whole, it saves the zeroing pass of
    /// [`Planner::real_buffer`].
    pub(crate) fn real_work(&mut self, n: usize) -> Vec<f64> {
        let mut v = take(&mut self.real_pool, n);
        v.resize(n, 0.0);
        v
    }

    /// A real work buffer holding a copy of `x` (one pass, no zeroing).
    pub(crate) fn real_copy(&mut self, x: &[f64]) -> Vec<f64> {
        let mut v = take(&mut self.real_pool, x.len());
        v.clear();
        v.extend_from_slice(x);
        v
    }

    /// An empty real work buffer with capacity for `n` values (reusing a pooled buffer when
    /// one is large enough), for callers that fill it by `extend`.
    pub(crate) fn real_empty(&mut self, n: usize) -> Vec<f64> {
        let mut v = take(&mut self.real_pool, n);
        v.clear();
        v.reserve(n);
        v
    }

    /// A complex work buffer of length `n` with unspecified contents (see
    /// [`Planner::real_work`]).
    pub(crate) fn complex_work(&mut self, n: usize) -> Vec<Complex<f64>> {
        let mut v = take(&mut self.complex_pool, n);
        v.resize(n, Complex::new(0.0, 0.0));
        v
    }

    /// Returns a real work buffer for reuse.
    pub(crate) fn recycle_real(&mut self, v: Vec<f64>) {
        give(&mut self.real_pool, v);
    }

    /// Returns a complex work buffer for reuse.
    pub(crate) fn recycle_complex(&mut self, v: Vec<Complex<f64>>) {
        give(&mut self.complex_pool, v);
    }

    /// The periodic coefficients of `window` with length `n` ([`Window::coefficients`]),
    /// computed once per `(window, n)`.
    pub fn window(&mut self, window: Window, n: usize) -> Arc<[f64]> {
        self.windows
            .entry((window, n))
            .or_insert_with(|| {
                shared(&SHARED.windows, (window, n), || {
                    window.coefficients_shared(n)
                })
            })
            .clone()
    }

    /// `(Σw, Σw²)` of [`Planner::window`]`(window, n)`, summed in index order once per
    /// `(window, n)` (the coherent gain and ENBW of every spectrum of that length).
    pub(crate) fn window_sums(&mut self, window: Window, n: usize) -> (f64, f64) {
        if let Some(&s) = self.window_sums.get(&(window, n)) {
            return s;
        }
        let w = self.window(window, n);
        let s = w.iter().fold((0.0, 0.0), |(a, b), &v| (a + v, b + v * v));
        self.window_sums.insert((window, n), s);
        s
    }
}

/// Plans and windows shared by every [`Planner`] of the process, most recently used last
/// (the role of scipy.fft's process-wide plan cache). Each kind keeps the entries whose
/// lengths sum to at most [`SHARED_POINTS`]; a planner's own maps keep what it has used for
/// its lifetime.
struct SharedPlans {
    forward: SharedList<usize, dyn RealToComplex<f64>>,
    inverse: SharedList<usize, dyn ComplexToReal<f64>>,
    complex_forward: SharedList<usize, dyn Fft<f64>>,
    complex_inverse: SharedList<usize, dyn Fft<f64>>,
    windows: SharedList<(Window, usize), [f64]>,
}

/// Shared entries by key (a length, or a window and its length), least recently used first.
type SharedList<K, P> = Mutex<Vec<(K, Arc<P>)>>;

static SHARED: SharedPlans = SharedPlans {
    forward: Mutex::new(Vec::new()),
    inverse: Mutex::new(Vec::new()),
    complex_forward: Mutex::new(Vec::new()),
    complex_inverse: Mutex::new(Vec::new()),
    windows: Mutex::new(Vec::new()),
};

/// Total length each kind of [`SharedPlans`] keeps (2^23 points: a 3 M-point plan holds
/// ≈ 60 MB of twiddles, a window of that length 24 MB, so this bounds the shared cache to a
/// few hundred MB).
const SHARED_POINTS: usize = 1 << 23;

/// A key's length, points.
trait Points {
    fn points(&self) -> usize;
}

impl Points for usize {
    fn points(&self) -> usize {
        *self
    }
}

impl Points for (Window, usize) {
    fn points(&self) -> usize {
        self.1
    }
}

/// The shared entry of key `k`, made by `make` (outside the lock) when absent. Plans depend
/// only on their length (see [`Planner::forward`]) and windows on window and length, so
/// which planner made one does not matter.
fn shared<K: PartialEq + Points, P: ?Sized>(
    cache: &SharedList<K, P>,
    k: K,
    make: impl FnOnce() -> Arc<P>,
) -> Arc<P> {
    shared_within(cache, k, SHARED_POINTS, make)
}

/// [`shared`] with the bound `limit` (total length kept) as a parameter.
fn shared_within<K: PartialEq + Points, P: ?Sized>(
    cache: &SharedList<K, P>,
    k: K,
    limit: usize,
    make: impl FnOnce() -> Arc<P>,
) -> Arc<P> {
    let lookup = |v: &mut Vec<(K, Arc<P>)>| {
        let i = v.iter().position(|(m, _)| *m == k)?;
        let e = v.remove(i);
        let plan = e.1.clone();
        v.push(e);
        Some(plan)
    };
    // A poisoned lock only means another thread panicked while holding it; the list is
    // still a valid cache.
    if let Some(p) = lookup(&mut cache.lock().unwrap_or_else(|e| e.into_inner())) {
        return p;
    }
    let plan = make();
    let mut v = cache.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(p) = lookup(&mut v) {
        return p;
    }
    v.push((k, plan.clone()));
    while v.len() > 1 && v.iter().map(|(m, _)| m.points()).sum::<usize>() > limit {
        v.remove(0);
    }
    plan
}

/// The smallest pooled buffer with capacity ≥ `n`, else the largest (to be grown), else new.
fn take<T>(pool: &mut Vec<Vec<T>>, n: usize) -> Vec<T> {
    let best = (0..pool.len())
        .filter(|&i| pool[i].capacity() >= n)
        .min_by_key(|&i| pool[i].capacity())
        .or_else(|| (0..pool.len()).max_by_key(|&i| pool[i].capacity()));
    match best {
        Some(i) => pool.swap_remove(i),
        None => Vec::new(),
    }
}

/// Keeps `v` in the pool, dropping the smallest buffer when the pool is full.
fn give<T>(pool: &mut Vec<Vec<T>>, v: Vec<T>) {
    if v.capacity() == 0 {
        return;
    }
    pool.push(v);
    if pool.len() > POOL_MAX {
        if let Some(i) = (0..pool.len()).min_by_key(|&i| pool[i].capacity()) {
            pool.swap_remove(i);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shared list returns the plan it made, keeps the most recently used plans within
    /// its bound and drops the least recently used one first.
    #[test]
    fn shared_plans_are_reused_and_bounded_least_recently_used_first() {
        let cache: SharedList<usize, dyn Fft<f64>> = Mutex::new(Vec::new());
        let mut made = 0;
        let mut get = |n: usize| {
            shared_within(&cache, n, 100, || {
                made += 1;
                FftPlanner::new().plan_fft_forward(n)
            })
        };
        let a = get(40);
        assert!(Arc::ptr_eq(&a, &get(40)));
        let _ = get(50); // 40 + 50 ≤ 100
        let _ = get(40); // 40 is now the most recent
        let _ = get(30); // 50 + 40 + 30 > 100: 50 goes
        assert!(Arc::ptr_eq(&a, &get(40)));
        let _ = get(50); // made again
        assert_eq!(made, 4, "40, 50, 30, 50 again");
        let lengths: Vec<usize> = cache.lock().unwrap().iter().map(|(n, _)| *n).collect();
        assert_eq!(
            lengths,
            vec![40, 50],
            "30 was the least recent when 50 came back"
        );
        assert_eq!(a.len(), 40);
    }

    /// Two planners share one plan per length, and one window per window and length (a
    /// periodic Hann window sums to N/2).
    #[test]
    fn new_planners_reuse_the_process_wide_plan() {
        // A length no other test uses, so no concurrent test evicts it in between.
        let n = 7 * 11 * 13 * 2;
        let a = Planner::new().forward(n);
        let b = Planner::new().forward(n);
        assert!(Arc::ptr_eq(&a, &b));
        let w = Planner::new().window(Window::Hann, n);
        assert!(Arc::ptr_eq(&w, &Planner::new().window(Window::Hann, n)));
        assert!((w.iter().sum::<f64>() - n as f64 / 2.0).abs() < 1e-9);
    }
}
