use super::explicit::{ExplicitStepper, RK4};
use super::{AdvanceStats, Integrator, OdeSystem};
use crate::SimError;

/// Classical fourth-order Runge-Kutta at a fixed step, as the reference MATLAB model
/// uses (0.01 s). Explicit: stable only while `h |lambda|` stays below about 2.8 for
/// the fastest eigenvalue, which the slip model violates near standstill.
#[derive(Debug, Clone, Default)]
pub struct Rk4 {
    substeps: u32,
    stepper: ExplicitStepper<4>,
}

impl Rk4 {
    /// RK4 with `substeps` (>= 1) equal steps per [`Integrator::advance`] call.
    #[must_use]
    pub fn new(substeps: u32) -> Self {
        Self { substeps: substeps.max(1), ..Self::default() }
    }
}

impl Integrator for Rk4 {
    fn name(&self) -> &'static str {
        "rk4"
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
        let h = dt / f64::from(self.substeps);
        for step in 0..self.substeps {
            let t0 = t + f64::from(step) * h;
            self.stepper.first_stage(system, t0, x)?;
            self.stepper.later_stages(&RK4, system, t0, h, x)?;
            self.stepper.advance_in_place(&RK4, h, x);
        }
        let steps = u64::from(self.substeps);
        Ok(AdvanceStats { steps, rejected: 0, rhs_evals: 4 * steps, jacobians: 0 })
    }
}
