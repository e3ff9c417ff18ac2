use super::stage_matrix::{StageMatrix, combine, next_step};
use super::{AdvanceStats, Integrator, OdeSystem, Tolerances, ensure_len, plan_step};
use crate::SimError;

/// `gamma = 1 + 1 / sqrt 2`, which makes the method L-stable.
const GAMMA: f64 = 1.0 + std::f64::consts::FRAC_1_SQRT_2;

/// ROS2, the two-stage L-stable Rosenbrock method of Verwer, Spee, Blom and Hundsdorfer
/// ("A second-order Rosenbrock method applied to photochemical dispersion problems",
/// SIAM J. Sci. Comput. 20, 1999), with its embedded first-order solution for the error:
///
/// ```text
/// W  = I - gamma h J,  gamma = 1 + 1/sqrt 2,  T = df/dt
/// k1 = W^-1 (f(t, x) + gamma h T)
/// k2 = W^-1 (f(t + h, x + h k1) - 2 k1 - gamma h T)
/// x' = x + 3/2 h k1 + 1/2 h k2,      err = x' - (x + h k1) = h/2 (k1 + k2)
/// ```
///
/// Second order for any `W` (a W-method), so the finite-difference Jacobian is reused as
/// in [`super::Rosenbrock23`]. A step costs two evaluations and two solves against three
/// solves and two new evaluations there (whose third stage serves only the error
/// estimate): cheaper where the control period bounds the step, as in closed loop, where
/// a new input every period voids the first-same-as-last reuse.
#[derive(Debug, Clone)]
pub struct Ros2 {
    tolerances: Tolerances,
    step: f64,
    matrix: StageMatrix,
    f0: Vec<f64>,
    f1: Vec<f64>,
    k1: Vec<f64>,
    k2: Vec<f64>,
    stage: Vec<f64>,
    next: Vec<f64>,
    error: Vec<f64>,
}

impl Ros2 {
    /// An integrator with the given (validated) tolerances that refreshes its Jacobian
    /// after every `max_jacobian_age` accepted steps (1: every step) and after a second
    /// rejected step in a row taken with an older one.
    #[must_use]
    pub fn new(tolerances: Tolerances, max_jacobian_age: u32) -> Self {
        Self {
            step: tolerances.max_step * 0.1,
            tolerances,
            matrix: StageMatrix::new(GAMMA, max_jacobian_age),
            f0: Vec::new(),
            f1: Vec::new(),
            k1: Vec::new(),
            k2: Vec::new(),
            stage: Vec::new(),
            next: Vec::new(),
            error: Vec::new(),
        }
    }

    fn allocate(&mut self, n: usize) {
        self.matrix.allocate(n);
        for v in
            [&mut self.f0, &mut self.f1, &mut self.k1, &mut self.k2, &mut self.stage, &mut self.next, &mut self.error]
        {
            ensure_len(v, n);
        }
    }
}

impl Integrator for Ros2 {
    fn name(&self) -> &'static str {
        "ros2"
    }

    fn advance(
        &mut self,
        system: &mut dyn OdeSystem,
        t: f64,
        dt: f64,
        x: &mut [f64],
    ) -> Result<AdvanceStats, SimError> {
        let n = system.dim();
        self.allocate(n);
        let tol = self.tolerances;
        let end = t + dt;
        let mut stats = AdvanceStats::default();
        let mut time = t;
        let mut h = self.step.min(tol.max_step);
        self.matrix.begin_interval();
        let mut f0_current = false;
        while time < end {
            if !f0_current {
                system.rhs(time, x, &mut self.f0)?;
                stats.rhs_evals += 1;
                f0_current = true;
            }
            if self.matrix.is_stale() {
                stats.rhs_evals += self.matrix.refresh(system, time, x, &self.f0)?;
                stats.jacobians += 1;
            }
            let (step, last) = plan_step(time, h, end, tol.max_step, self.matrix.may_stretch());
            self.matrix.prepare(step, time, "ros2")?;
            let gh = GAMMA * step;
            combine(&mut self.k1, &self.f0, gh, self.matrix.time_derivative());
            self.matrix.solve(&mut self.k1);
            combine(&mut self.stage, x, step, &self.k1);
            system.rhs(time + step, &self.stage, &mut self.f1)?;
            stats.rhs_evals += 1;
            let second = self.f1.iter().zip(&self.k1).zip(self.matrix.time_derivative());
            for (k2, ((&f1, &k1), &t)) in self.k2.iter_mut().zip(second) {
                *k2 = f1 - 2.0 * k1 - gh * t;
            }
            self.matrix.solve(&mut self.k2);
            let stages = self.k1.iter().zip(&self.k2);
            for ((next, error), ((&k1, &k2), &xi)) in
                self.next.iter_mut().zip(&mut self.error).zip(stages.zip(x.iter()))
            {
                *next = xi + 1.5 * step * k1 + 0.5 * step * k2;
                *error = 0.5 * step * (k1 + k2);
            }
            let err = tol.error_norm(&self.error, x, &self.next);
            // The estimate is of the first-order solution: the error scales with h^2.
            let factor = if err > 0.0 { (0.9 / err.sqrt()).clamp(0.2, 5.0) } else { 5.0 };
            if err <= 1.0 && err.is_finite() {
                x.copy_from_slice(&self.next);
                f0_current = false;
                time = if last { end } else { time + step };
                stats.steps += 1;
                self.matrix.accepted();
                h = next_step(step, factor, last, h, tol.max_step);
            } else {
                stats.rejected += 1;
                h = self.matrix.after_rejection(step, err, factor);
                if h < tol.min_step {
                    return Err(SimError::StepSizeTooSmall { time, integrator: "ros2", step: h });
                }
            }
        }
        self.step = h;
        Ok(stats)
    }
}
