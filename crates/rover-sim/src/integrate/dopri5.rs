use super::explicit::{DOPRI5, ExplicitStepper};
use super::{AdvanceStats, Integrator, OdeSystem, Tolerances, clip_step, ensure_len};
use crate::SimError;

/// Dormand-Prince 5(4): adaptive, explicit, first-same-as-last. Accurate and cheap where
/// the dynamics are not stiff; near standstill the slip model's stiffness forces it to
/// take steps of a fraction of a millisecond.
#[derive(Debug, Clone)]
pub struct Dopri5 {
    tolerances: Tolerances,
    step: f64,
    stepper: ExplicitStepper<7>,
    next: Vec<f64>,
    error: Vec<f64>,
}

impl Dopri5 {
    /// An integrator with the given (validated) tolerances.
    #[must_use]
    pub fn new(tolerances: Tolerances) -> Self {
        Self {
            step: tolerances.max_step * 0.1,
            tolerances,
            stepper: ExplicitStepper::default(),
            next: Vec::new(),
            error: Vec::new(),
        }
    }
}

impl Integrator for Dopri5 {
    fn name(&self) -> &'static str {
        "dopri5"
    }

    fn advance(
        &mut self,
        system: &mut dyn OdeSystem,
        t: f64,
        dt: f64,
        x: &mut [f64],
    ) -> Result<AdvanceStats, SimError> {
        let n = system.dim();
        self.stepper.open(n);
        ensure_len(&mut self.next, n);
        ensure_len(&mut self.error, n);
        let tol = self.tolerances;
        let end = t + dt;
        let mut stats = AdvanceStats::default();
        let mut time = t;
        self.stepper.first_stage(system, time, x)?;
        stats.rhs_evals += 1;
        let mut h = self.step.min(tol.max_step);
        while time < end {
            let (step, last) = clip_step(time, h, end);
            self.stepper.later_stages(&DOPRI5, system, time, step, x)?;
            stats.rhs_evals += 6;
            self.stepper.solution(&DOPRI5, step, x, &mut self.next);
            self.stepper.error(&DOPRI5, step, &mut self.error);
            let err = tol.error_norm(&self.error, x, &self.next);
            let factor = if err > 0.0 { (0.9 * err.powf(-0.2)).clamp(0.2, 5.0) } else { 5.0 };
            if err <= 1.0 && err.is_finite() {
                x.copy_from_slice(&self.next);
                self.stepper.reuse_last_stage();
                time = if last { end } else { time + step };
                stats.steps += 1;
                if !last || factor < 1.0 {
                    h = (step * factor).min(tol.max_step);
                }
            } else {
                stats.rejected += 1;
                h = step * if err.is_finite() { factor.min(0.9) } else { 0.2 };
                if h < tol.min_step {
                    return Err(SimError::StepSizeTooSmall { time, integrator: "dopri5", step: h });
                }
            }
        }
        self.step = h;
        Ok(stats)
    }
}
