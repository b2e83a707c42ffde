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
    /// State at the start of the middle substep of [`Rk4::interval_with_midpoint`].
    y0: Vec<f64>,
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
            y0: vec![0.0; dim],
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

    /// Advances `y` over one interval H = `sub`·`h` from `t` in `sub` RK4 steps and reports
    /// the solution at the interval's midpoint t + H/2 and at its end t + H.
    ///
    /// On entry `dy` = f(t, y) (e.g. from the previous interval); on exit `y` = y(t + H) and
    /// `dy` = f(t + H, y(t + H)), ready for the next interval. `report(sys, k, y_k, f_k)` is
    /// called once for the midpoint (k = 0) and once for the end (k = 1), each right after the
    /// rhs evaluation at that state, so by-products of [`OdeSystem::rhs`] held by `sys` (e.g.
    /// contact forces) refer to the reported state. The order is midpoint then end, except for
    /// `sub` = 1, where the end is reported first (its derivative is needed to interpolate).
    ///
    /// The midpoint is a step boundary for even `sub`. For odd `sub` it is the midpoint of the
    /// middle step [t₀, t₀ + h], taken from the cubic Hermite interpolant of y and f = y′ at
    /// both ends of that step (RK4 dense output; Hairer, Nørsett & Wanner, *Solving Ordinary
    /// Differential Equations I*, 2nd ed., §II.6):
    /// ```text
    /// y(t₀ + h/2) ≈ (y₀ + y₁)/2 + h/8 · (f₀ − f₁)        interpolation error O(h⁴)
    /// ```
    /// the same order as RK4's global error, after which f is evaluated there (one rhs call).
    /// Cost: 4·`sub` + 1 rhs calls per interval for odd `sub`, 4·`sub` for even `sub`
    /// (the endpoint derivative doubles as the next step's first stage, see [`Rk4::step_from`]).
    /// `sub` = 0 is treated as 1.
    ///
    /// ```
    /// use gearscope::sim::dynamics::rk4::{OdeSystem, Rk4};
    /// // y' = cos t, y(0) = 0: y = sin t. One step of h = 0.1: midpoint sin 0.05 to O(h⁴).
    /// struct Cos;
    /// impl OdeSystem for Cos {
    ///     fn dim(&self) -> usize { 1 }
    ///     fn rhs(&mut self, t: f64, _y: &[f64], dy: &mut [f64]) { dy[0] = t.cos(); }
    /// }
    /// let (mut y, mut dy, mut rk) = (vec![0.0], vec![1.0], Rk4::new(1));
    /// let mut got = [0.0; 2];
    /// rk.interval_with_midpoint(&mut Cos, 0.0, 0.1, 1, &mut y, &mut dy, |_, k, y, _| got[k] = y[0]);
    /// // Interpolation error ≈ 1.1e-8, RK4 (here Simpson's rule) error ≈ 3.5e-9.
    /// assert!((got[0] - 0.05f64.sin()).abs() < 2e-8, "{}", got[0]);
    /// assert!((got[1] - 0.1f64.sin()).abs() < 5e-9 && got[1] == y[0]);
    /// assert!((dy[0] - 0.1f64.cos()).abs() < 1e-15);
    /// ```
    #[allow(clippy::too_many_arguments)]
    pub fn interval_with_midpoint<S, F>(
        &mut self,
        sys: &mut S,
        t: f64,
        h: f64,
        sub: usize,
        y: &mut [f64],
        dy: &mut [f64],
        mut report: F,
    ) where
        S: OdeSystem + ?Sized,
        F: FnMut(&S, usize, &[f64], &[f64]),
    {
        let sub = sub.max(1);
        let middle = sub / 2; // the step holding the midpoint (odd sub) or ending at it (even)
        for j in 0..sub {
            let tj = t + j as f64 * h;
            let interpolate = !sub.is_multiple_of(2) && j == middle;
            if interpolate {
                self.y0.copy_from_slice(y);
            }
            self.step_from(sys, tj, h, y, dy);
            sys.rhs(tj + h, y, dy);
            let last = j + 1 == sub;
            if last && interpolate {
                report(sys, 1, y, dy);
            }
            if interpolate {
                // k1 still holds f₀; tmp and k2 are free after the step.
                for (((m, a), b), (f0, f1)) in self
                    .tmp
                    .iter_mut()
                    .zip(&self.y0)
                    .zip(y.iter())
                    .zip(self.k1.iter().zip(dy.iter()))
                {
                    *m = 0.5 * (a + b) + 0.125 * h * (f0 - f1);
                }
                sys.rhs(tj + 0.5 * h, &self.tmp, &mut self.k2);
                report(sys, 0, &self.tmp, &self.k2);
            } else if sub.is_multiple_of(2) && j + 1 == middle {
                report(sys, 0, y, dy);
            }
            if last && !interpolate {
                report(sys, 1, y, dy);
            }
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// y'' = −y, y = (cos t, −sin t).
    struct Osc;
    impl OdeSystem for Osc {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = y[1];
            dy[1] = -y[0];
        }
    }

    /// Midpoint and end of an interval for even and odd substep counts, against the exact
    /// solution, and the same end state as plain stepping.
    #[test]
    fn midpoint_and_end_for_every_substep_count() {
        let big_h = 0.2;
        for sub in 1..=5 {
            let h = big_h / sub as f64;
            let (mut y, mut dy, mut rk) = (vec![1.0, 0.0], vec![0.0, -1.0], Rk4::new(2));
            let mut got = Vec::new();
            rk.interval_with_midpoint(&mut Osc, 0.0, h, sub, &mut y, &mut dy, |_, k, y, f| {
                // f is the derivative at the reported state.
                assert_eq!((f[0], f[1]), (y[1], -y[0]));
                got.push((k, y[0], y[1]));
            });
            let order: Vec<usize> = got.iter().map(|g| g.0).collect();
            assert_eq!(order, if sub == 1 { vec![1, 0] } else { vec![0, 1] });
            for &(k, a, b) in &got {
                let t = big_h * (k as f64 + 1.0) / 2.0;
                let err = (a - t.cos()).abs().max((b + t.sin()).abs());
                assert!(err < h.powi(4) / 50.0, "sub {sub} k {k}: {err}");
            }
            let mut z = vec![1.0, 0.0];
            for j in 0..sub {
                rk.step(&mut Osc, j as f64 * h, h, &mut z);
            }
            assert_eq!(z, y);
            assert_eq!(dy, vec![y[1], -y[0]]);
        }
    }
}
