//! Classical fixed-step fourth-order Runge–Kutta integration.
//!
//! ```text
//! k1 = f(t, y)            k2 = f(t + h/2, y + h k1/2)
//! k3 = f(t + h/2, y + h k2/2)   k4 = f(t + h, y + h k3)
//! y(t + h) = y + h (k1 + 2 k2 + 2 k3 + k4) / 6          local error O(h⁵), global O(h⁴)
//! ```
//!
//! Why hand-written and fixed-step: the gear models are small (≤ 100 states), their mesh
//! stiffness is discontinuous at every change of the number of teeth in contact (an adaptive
//! controller would shrink the step at each of thousands of discontinuities per second), and
//! the output must be sampled on a uniform grid. A fixed step chosen from the highest natural
//! frequency (ω_max·h ≤ 0.5, well inside RK4's stability limit |ωh| ≤ 2.78 on the imaginary
//! axis; see [`super::planetary::PlanetaryModel::stable_step`]) is accurate and allocation-free.
//! crates.md measured hand-written RK4 faster than the ODE crates for this workload.

/// A first-order system y' = f(t, y).
pub trait OdeSystem {
    /// Number of states.
    fn dim(&self) -> usize;
    /// Writes f(t, y) into `dy` (`dy.len() == y.len() == dim()`).
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]);
}

/// Work buffers of [`Rk4`], allocated once per integration.
#[derive(Debug, Clone)]
pub struct Rk4 {
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    tmp: Vec<f64>,
}

impl Rk4 {
    /// Buffers for a system of `dim` states.
    pub fn new(dim: usize) -> Rk4 {
        Rk4 {
            k1: vec![0.0; dim],
            k2: vec![0.0; dim],
            k3: vec![0.0; dim],
            k4: vec![0.0; dim],
            tmp: vec![0.0; dim],
        }
    }

    /// Advances `y` from `t` to `t + h` in place.
    ///
    /// ```
    /// use gearscope::sim::dynamics::rk4::{OdeSystem, Rk4};
    /// // y'' = −y: after one period 2π the state returns to (1, 0) to O(h⁴).
    /// struct Osc;
    /// impl OdeSystem for Osc {
    ///     fn dim(&self) -> usize { 2 }
    ///     fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) { dy[0] = y[1]; dy[1] = -y[0]; }
    /// }
    /// let (mut y, n) = (vec![1.0, 0.0], 1000);
    /// let h = 2.0 * std::f64::consts::PI / n as f64;
    /// let mut rk = Rk4::new(2);
    /// for i in 0..n { rk.step(&mut Osc, i as f64 * h, h, &mut y); }
    /// assert!((y[0] - 1.0).abs() < 1e-10 && y[1].abs() < 1e-10);
    /// ```
    pub fn step<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, t: f64, h: f64, y: &mut [f64]) {
        sys.rhs(t, y, &mut self.k1);
        self.finish_step(sys, t, h, y);
    }

    /// As [`Rk4::step`] with the first stage f(t, y) already known (`dy0`), e.g. because the
    /// caller evaluated it to record the output at `t`.
    pub fn step_from<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        h: f64,
        y: &mut [f64],
        dy0: &[f64],
    ) {
        self.k1.copy_from_slice(dy0);
        self.finish_step(sys, t, h, y);
    }

    fn finish_step<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, t: f64, h: f64, y: &mut [f64]) {
        let stage = |tmp: &mut [f64], y: &[f64], k: &[f64], c: f64| {
            for ((t, a), b) in tmp.iter_mut().zip(y).zip(k) {
                *t = a + c * b;
            }
        };
        stage(&mut self.tmp, y, &self.k1, 0.5 * h);
        sys.rhs(t + 0.5 * h, &self.tmp, &mut self.k2);
        stage(&mut self.tmp, y, &self.k2, 0.5 * h);
        sys.rhs(t + 0.5 * h, &self.tmp, &mut self.k3);
        stage(&mut self.tmp, y, &self.k3, h);
        sys.rhs(t + h, &self.tmp, &mut self.k4);
        for ((((v, a), b), c), d) in y
            .iter_mut()
            .zip(&self.k1)
            .zip(&self.k2)
            .zip(&self.k3)
            .zip(&self.k4)
        {
            *v += h / 6.0 * (a + 2.0 * (b + c) + d);
        }
    }
}
