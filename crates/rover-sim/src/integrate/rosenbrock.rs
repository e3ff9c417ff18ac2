use super::stage_matrix::{StageMatrix, combine, next_step};
use super::{AdvanceStats, Integrator, OdeSystem, Tolerances, ensure_len, plan_step};
use crate::SimError;

/// Rosenbrock 2(3), the L-stable modified Rosenbrock pair of Shampine and Reichelt
/// (MATLAB's `ode23s`, "The MATLAB ODE suite", SIAM J. Sci. Comput. 1997):
///
/// ```text
/// W  = I - h d J,  d = 1 / (2 + sqrt 2),  T = df/dt
/// k1 = W^-1 (f0 + h d T),                     f0 = f(t, x)
/// k2 = W^-1 (f1 - k1) + k1,                   f1 = f(t + h/2, x + h k1 / 2)
/// x' = x + h k2
/// k3 = W^-1 (f2 - e32 (k2 - f1) - 2 (k1 - f0) + h d T),  f2 = f(t + h, x'),  e32 = 6 + sqrt 2
/// err = h / 6 (k1 - 2 k2 + k3)
/// ```
///
/// Linearly implicit: each step solves with `W` instead of iterating Newton, so it is
/// robust where the slip dynamics are stiff (eigenvalues near -1e4 1/s at standstill).
/// The Jacobian `J` and `T` are forward finite differences, reused for a configurable
/// number of accepted steps (`T` is zero for the rover, whose inputs are held over each
/// call, but kept so that the method is right for any [`OdeSystem`]).
#[derive(Debug, Clone)]
pub struct Rosenbrock23 {
    tolerances: Tolerances,
    step: f64,
    matrix: StageMatrix,
    f0: Vec<f64>,
    f1: Vec<f64>,
    f2: Vec<f64>,
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    stage: Vec<f64>,
    next: Vec<f64>,
    /// The end of the last accepted step and `f` there (`f0`), kept between calls.
    state: Vec<f64>,
    /// What the last call returned, and under which inputs: a call that continues it
    /// resumes from the steps already taken.
    returned: Returned,
}

/// The last accepted step, `[t0, t1]` of length `h` from `next` (its start, after the
/// swap) with stages `k1`, `k2`, and the call that last returned from it.
#[derive(Debug, Clone, Default)]
struct Returned {
    valid: bool,
    generation: u64,
    t0: f64,
    t1: f64,
    h: f64,
    t: f64,
    x: Vec<f64>,
}

const D: f64 = 1.0 / (2.0 + std::f64::consts::SQRT_2);
const E32: f64 = 6.0 + std::f64::consts::SQRT_2;

/// The step's growth factor for the scaled error `err` of a third-order estimate,
/// `0.9 err^(-1/3)` within `[0.2, 5]` (5 for a zero or NaN error). Outside `[0.005, 100]`
/// the bounds decide whatever the root (`0.9 * 0.005^(-1/3)` = 5.26 and
/// `0.9 * 100^(-1/3)` = 0.19), so the power, a step's dearest single operation, is taken
/// only between; closed loop most steps' errors are below. (`powf`: the standard library's
/// `cbrt` measured slower.)
fn step_factor(err: f64) -> f64 {
    if err.is_nan() || err < 0.005 {
        5.0
    } else if err > 100.0 {
        0.2
    } else {
        (0.9 * err.powf(-1.0 / 3.0)).clamp(0.2, 5.0)
    }
}

impl Rosenbrock23 {
    /// An integrator with the given (validated) tolerances that refreshes its Jacobian
    /// after every `max_jacobian_age` accepted steps (1: every step) and after a second
    /// rejected step in a row taken with an older one. The formula is a W-method (Shampine
    /// and Reichelt): its order holds for any `W`, so a somewhat stale Jacobian costs
    /// accuracy only through the error control, and saves up to `n + 1` evaluations per
    /// reused step.
    #[must_use]
    pub fn new(tolerances: Tolerances, max_jacobian_age: u32) -> Self {
        Self {
            step: tolerances.max_step * 0.1,
            tolerances,
            matrix: StageMatrix::new(D, max_jacobian_age),
            f0: Vec::new(),
            f1: Vec::new(),
            f2: Vec::new(),
            k1: Vec::new(),
            k2: Vec::new(),
            k3: Vec::new(),
            stage: Vec::new(),
            next: Vec::new(),
            state: Vec::new(),
            returned: Returned::default(),
        }
    }

    fn allocate(&mut self, n: usize) {
        self.matrix.allocate(n);
        for v in [
            &mut self.f0,
            &mut self.f1,
            &mut self.f2,
            &mut self.k1,
            &mut self.k2,
            &mut self.k3,
            &mut self.stage,
            &mut self.next,
            &mut self.state,
            &mut self.returned.x,
        ] {
            ensure_len(v, n);
        }
    }
}

impl Rosenbrock23 {
    /// Whether a call from `(t, x)` continues the last one under the same inputs.
    fn resumes(&self, generation: Option<u64>, t: f64, x: &[f64]) -> bool {
        let r = &self.returned;
        r.valid
            && generation == Some(r.generation)
            && t.to_bits() == r.t.to_bits()
            && r.x.iter().zip(x).all(|(a, b)| a.to_bits() == b.to_bits())
    }

    /// The continuous extension of Shampine and Reichelt (MATLAB's `ntrp23s`) on the last
    /// accepted step, at `t` in `[t0, t1]`: `x0 + h (p1 k1 + p2 k2)` with
    /// `p1 = s (1 - s) / (1 - 2d)`, `p2 = s (s - 2d) / (1 - 2d)`, `s = (t - t0) / h`;
    /// second order, `x1` at `s = 1`. Built from the stages, which the stage matrix has
    /// damped, it follows the stiff transients better than a cubic Hermite interpolant of
    /// the ends' derivatives (twice the worst sampled velocity error on the straight line).
    fn interpolate(&self, t: f64, out: &mut [f64]) {
        let r = &self.returned;
        let s = (t - r.t0) / r.h;
        let (p1, p2) = (s * (1.0 - s) / (1.0 - 2.0 * D), s * (s - 2.0 * D) / (1.0 - 2.0 * D));
        for (o, (&x0, (&k1, &k2))) in out.iter_mut().zip(self.next.iter().zip(self.k1.iter().zip(&self.k2))) {
            *o = x0 + r.h * (p1 * k1 + p2 * k2);
        }
    }
}

impl Integrator for Rosenbrock23 {
    fn name(&self) -> &'static str {
        "rosenbrock23"
    }

    fn advance(
        &mut self,
        system: &mut dyn OdeSystem,
        t: f64,
        dt: f64,
        x: &mut [f64],
    ) -> Result<AdvanceStats, SimError> {
        self.advance_within(system, t, dt, t + dt, x)
    }

    /// Steps on to `horizon` under unchanged inputs and answers `x(t + dt)` from the
    /// continuous extension when a step passes `t + dt`; with `horizon = t + dt` the steps
    /// land on `t + dt`, as [`Integrator::advance`] does.
    fn advance_within(
        &mut self,
        system: &mut dyn OdeSystem,
        t: f64,
        dt: f64,
        horizon: f64,
        x: &mut [f64],
    ) -> Result<AdvanceStats, SimError> {
        let n = system.dim();
        self.allocate(n);
        let tol = self.tolerances;
        let end = t + dt;
        let horizon = horizon.max(end);
        let generation = system.input_generation();
        let mut stats = AdvanceStats::default();
        let mut time;
        if self.resumes(generation, t, x) {
            time = self.returned.t1;
            if end <= time {
                self.interpolate(end, x);
                self.returned.t = end;
                self.returned.x.copy_from_slice(x);
                return Ok(stats);
            }
        } else {
            time = t;
            self.state.copy_from_slice(x);
            system.rhs(time, x, &mut self.f0)?;
            stats.rhs_evals += 1;
        }
        self.returned.valid = false;
        let mut h = self.step.min(tol.max_step);
        self.matrix.begin_interval();
        while time < end {
            if self.matrix.is_stale() {
                stats.rhs_evals += self.matrix.refresh(system, time, &self.state, &self.f0)?;
                stats.jacobians += 1;
            }
            let x = &self.state;
            let (step, last) = plan_step(time, h, horizon, tol.max_step, self.matrix.may_stretch());
            self.matrix.prepare(step, time, "rosenbrock23")?;
            combine(&mut self.k1, &self.f0, step * D, self.matrix.time_derivative());
            self.matrix.solve(&mut self.k1);
            combine(&mut self.stage, x, 0.5 * step, &self.k1);
            system.rhs(time + 0.5 * step, &self.stage, &mut self.f1)?;
            combine(&mut self.k2, &self.f1, -1.0, &self.k1);
            self.matrix.solve(&mut self.k2);
            for ((k2, &k1), (next, &xi)) in self.k2.iter_mut().zip(&self.k1).zip(self.next.iter_mut().zip(x.iter())) {
                *k2 += k1;
                *next = xi + step * *k2;
            }
            system.rhs(time + step, &self.next, &mut self.f2)?;
            let earlier = self.k1.iter().zip(&self.k2).zip(self.f0.iter().zip(&self.f1));
            let latest = self.f2.iter().zip(self.matrix.time_derivative());
            for ((k3, (&f2, &t)), ((&k1, &k2), (&f0, &f1))) in self.k3.iter_mut().zip(latest).zip(earlier) {
                *k3 = f2 - E32 * (k2 - f1) - 2.0 * (k1 - f0) + step * D * t;
            }
            self.matrix.solve(&mut self.k3);
            stats.rhs_evals += 2;
            // Reuse k3 as the error estimate.
            for (k3, (&k1, &k2)) in self.k3.iter_mut().zip(self.k1.iter().zip(&self.k2)) {
                *k3 = step / 6.0 * (k1 - 2.0 * k2 + *k3);
            }
            let err = tol.error_norm(&self.k3, x, &self.next);
            let factor = step_factor(err);
            if err <= 1.0 && err.is_finite() {
                // `next` keeps the step's start, for the continuous extension.
                std::mem::swap(&mut self.state, &mut self.next);
                std::mem::swap(&mut self.f0, &mut self.f2);
                self.returned.t0 = time;
                self.returned.h = step;
                time = if last { horizon } else { time + step };
                self.returned.t1 = time;
                stats.steps += 1;
                self.matrix.accepted();
                h = next_step(step, factor, last, h, tol.max_step);
            } else {
                stats.rejected += 1;
                h = self.matrix.after_rejection(step, err, factor);
                if h < tol.min_step {
                    return Err(SimError::StepSizeTooSmall { time, integrator: "rosenbrock23", step: h });
                }
            }
        }
        if time.to_bits() == end.to_bits() {
            x.copy_from_slice(&self.state);
        } else {
            self.interpolate(end, x);
        }
        self.step = h;
        if let Some(generation) = generation {
            self.returned.valid = true;
            self.returned.generation = generation;
            self.returned.t = end;
            self.returned.x.copy_from_slice(x);
        }
        Ok(stats)
    }
}

#[cfg(test)]
mod tests {
    use super::step_factor;

    #[test]
    fn the_step_factor_is_the_clamped_root_at_every_error() {
        // The shortcut outside [0.005, 100] must give what the clamped power gives, bit for
        // bit, at the thresholds, across them and at the ends (0, infinity).
        let full = |err: f64| if err > 0.0 { (0.9 * err.powf(-1.0 / 3.0)).clamp(0.2, 5.0) } else { 5.0 };
        let mut err = 1e-300;
        while err < 1e300 {
            for e in [err, 0.005, 100.0, 0.005 * (1.0 - 1e-15), 100.0 * (1.0 + 1e-15)] {
                assert_eq!(step_factor(e).to_bits(), full(e).to_bits(), "err {e}");
            }
            err *= 1.37;
        }
        let bits = |x: f64| x.to_bits();
        assert_eq!(bits(step_factor(0.0)), bits(5.0));
        assert_eq!(bits(step_factor(f64::INFINITY)), bits(0.2));
        assert_eq!(bits(step_factor(f64::NAN)), bits(5.0));
        assert!(step_factor(0.5) > 1.0 && step_factor(2.0) < 1.0, "between, the root decides");
    }
}
