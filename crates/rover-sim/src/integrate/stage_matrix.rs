//! The linear algebra of the linearly implicit (Rosenbrock and W) methods: a
//! finite-difference Jacobian reused over several steps, and the stage matrix
//! `W = I - h gamma J`, factorised only when `J` changes or `h` leaves a reuse band.

use super::small_inverse::{self, SmallInverse};
use super::{OdeSystem, difference_step, ensure_len, lu};
use crate::SimError;

/// A factorised `W = I - h' gamma J` also serves steps `h` in `[W_REUSE * h', h']`: for a
/// W-method that is the exact formula with the approximation `(h' / h) J` of the
/// Jacobian, so the order holds, and the larger `h'` damps the stiff modes more, not
/// less. It saves refactorising for the step that is shortened to end on a control
/// instant, and for the rounding of the period.
const W_REUSE: f64 = 0.5;
/// Step growth below this factor is not taken, so that `W` can be reused (as in Hairer
/// and Wanner's RADAU5, which keeps `h` for growth factors in `[1, 1.2]`).
const GROWTH_HYSTERESIS: f64 = 1.2;

/// Jacobian, time derivative and factorised stage matrix of one integrator.
#[derive(Debug, Clone)]
pub(crate) struct StageMatrix {
    gamma: f64,
    max_age: u32,
    age: u32,
    /// Rejected steps since the last accepted one.
    rejected_in_a_row: u32,
    factored_step: f64,
    jacobian: Vec<f64>,
    time_derivative: Vec<f64>,
    w: Vec<f64>,
    /// The factors of `w`, column-major, for the solves of a large system.
    w_columns: Vec<f64>,
    /// The inverse of `w` for the solves of a system of at most `small_inverse::SMALL` states.
    small: Box<SmallInverse>,
    pivots: Vec<usize>,
    probe: Vec<f64>,
    probe_derivative: Vec<f64>,
    /// Columns of the refresh under way that are already known.
    column_done: Vec<bool>,
}

impl StageMatrix {
    /// For `W = I - h gamma J`, with the Jacobian refreshed after `max_age` accepted steps.
    pub(crate) fn new(gamma: f64, max_age: u32) -> Self {
        let max_age = max_age.max(1);
        Self {
            gamma,
            max_age,
            age: max_age,
            rejected_in_a_row: 0,
            factored_step: f64::NAN,
            jacobian: Vec::new(),
            time_derivative: Vec::new(),
            w: Vec::new(),
            w_columns: Vec::new(),
            small: Box::default(),
            pivots: Vec::new(),
            probe: Vec::new(),
            probe_derivative: Vec::new(),
            column_done: Vec::new(),
        }
    }

    /// Sizes the buffers for `n` states (allocates only when `n` changes).
    pub(crate) fn allocate(&mut self, n: usize) {
        ensure_len(&mut self.jacobian, n * n);
        ensure_len(&mut self.w, n * n);
        ensure_len(&mut self.w_columns, n * n);
        if self.pivots.len() != n {
            self.pivots = vec![0; n];
            self.column_done = vec![false; n];
        }
        for v in [&mut self.time_derivative, &mut self.probe, &mut self.probe_derivative] {
            ensure_len(v, n);
        }
    }

    /// True when the Jacobian is due for a refresh.
    pub(crate) fn is_stale(&self) -> bool {
        self.age >= self.max_age
    }

    /// Starts an interval of steps: no rejection yet.
    pub(crate) fn begin_interval(&mut self) {
        self.rejected_in_a_row = 0;
    }

    /// False right after a rejection, when the next step must not be stretched (or the
    /// rejected step would come back).
    pub(crate) fn may_stretch(&self) -> bool {
        self.rejected_in_a_row == 0
    }

    /// Counts an accepted step.
    pub(crate) fn accepted(&mut self) {
        self.age += 1;
        self.rejected_in_a_row = 0;
    }

    /// Asks for a refresh before the next step.
    pub(crate) fn expire(&mut self) {
        self.age = self.max_age;
    }

    /// `df/dt` at the last refresh.
    pub(crate) fn time_derivative(&self) -> &[f64] {
        &self.time_derivative
    }

    /// Forward-difference Jacobian and `df/dt` at `(t, x)`, with `f0 = f(t, x)`, column by
    /// column; the columns of inert states ([`OdeSystem::is_inert`]) are zero without
    /// evaluation, and those the system gives itself ([`OdeSystem::jacobian_column`])
    /// are taken before the differences move the system away from `x`; `df/dt` first of
    /// all, at `x` itself, which a system that keeps its last evaluation answers at no
    /// cost when it is autonomous. Returns the evaluations made.
    pub(crate) fn refresh(
        &mut self,
        system: &mut dyn OdeSystem,
        t: f64,
        x: &[f64],
        f0: &[f64],
    ) -> Result<u64, SimError> {
        let n = x.len();
        let dt = f64::EPSILON.sqrt() * t.abs().max(1.0);
        system.rhs(t + dt, x, &mut self.probe_derivative)?;
        for ((d, &f1), &f0) in self.time_derivative.iter_mut().zip(&self.probe_derivative).zip(f0) {
            *d = (f1 - f0) / dt;
        }
        for j in 0..n {
            let known = if system.is_inert(j) {
                self.probe_derivative.fill(0.0);
                true
            } else {
                system.jacobian_column(t, x, j, &mut self.probe_derivative)?
            };
            if known {
                for (i, &d) in self.probe_derivative.iter().enumerate() {
                    self.jacobian[i * n + j] = d;
                }
            }
            self.column_done[j] = known;
        }
        self.probe.copy_from_slice(x);
        let mut evaluations = 1;
        for j in 0..n {
            if self.column_done[j] {
                continue;
            }
            evaluations += 1;
            let delta = difference_step(x[j]);
            self.probe[j] = x[j] + delta;
            system.rhs(t, &self.probe, &mut self.probe_derivative)?;
            self.probe[j] = x[j];
            for i in 0..n {
                self.jacobian[i * n + j] = (self.probe_derivative[i] - f0[i]) / delta;
            }
        }
        self.age = 0;
        self.factored_step = f64::NAN;
        Ok(evaluations)
    }

    /// Makes `W` ready for a step `step`: factorised again unless the current factors
    /// serve it (same Jacobian, step within the reuse band).
    ///
    /// # Errors
    /// [`SimError::SingularMatrix`] when `W` is singular.
    pub(crate) fn prepare(&mut self, step: f64, time: f64, integrator: &'static str) -> Result<(), SimError> {
        let ratio = step / self.factored_step;
        if (W_REUSE..=1.0 + 1e-12).contains(&ratio) {
            return Ok(());
        }
        let n = self.pivots.len();
        let scale = step * self.gamma;
        for (i, (w_row, j_row)) in self.w.chunks_exact_mut(n).zip(self.jacobian.chunks_exact(n)).enumerate() {
            for (w, &j) in w_row.iter_mut().zip(j_row) {
                *w = 0.0 - scale * j;
            }
            w_row[i] = 1.0 - scale * j_row[i];
        }
        let regular = if n <= small_inverse::SMALL {
            self.small.invert(&self.w, n)
        } else {
            let regular = lu::factor(&mut self.w, n, &mut self.pivots);
            lu::transpose(&self.w, n, &mut self.w_columns);
            regular
        };
        if !regular {
            return Err(SimError::SingularMatrix { time, integrator });
        }
        self.factored_step = step;
        Ok(())
    }

    /// The step to try after a rejected `step` whose scaled error `err` suggests `factor`:
    /// shrunk by at least 10 % (to a fifth for a non-finite error). A reused Jacobian may
    /// be what failed: after a first rejection the smaller step usually succeeds (the
    /// input changed, or the dynamics turned); after a second in a row the next step
    /// refreshes it.
    pub(crate) fn after_rejection(&mut self, step: f64, err: f64, factor: f64) -> f64 {
        self.rejected_in_a_row += 1;
        if self.age > 0 && (self.rejected_in_a_row > 1 || !err.is_finite()) {
            self.expire();
        }
        step * if err.is_finite() { factor.min(0.9) } else { 0.2 }
    }

    /// Solves `W x = b` in place with the current factors.
    pub(crate) fn solve(&self, b: &mut [f64]) {
        let n = self.pivots.len();
        if n <= small_inverse::SMALL {
            self.small.solve(b);
        } else {
            lu::solve_by_columns(&self.w_columns, n, &self.pivots, b);
        }
    }
}

/// The step after an accepted `step` whose error suggests `factor`: shrunk at once,
/// grown only past [`GROWTH_HYSTERESIS`] and not from a step shortened to end on the
/// control instant (`last`), where the proposal `h` stands.
pub(crate) fn next_step(step: f64, factor: f64, last: bool, h: f64, max_step: f64) -> f64 {
    if factor < 1.0 {
        step * factor
    } else if !last && factor > GROWTH_HYSTERESIS {
        (step * factor).min(max_step)
    } else {
        h
    }
}

/// `out = x + a y`, element by element.
pub(crate) fn combine(out: &mut [f64], x: &[f64], a: f64, y: &[f64]) {
    for (o, (&xi, &yi)) in out.iter_mut().zip(x.iter().zip(y)) {
        *o = xi + a * yi;
    }
}
