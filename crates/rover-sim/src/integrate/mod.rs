//! Time integrators behind one trait.
//!
//! Inputs are held constant over each call of [`Integrator::advance`] (a zero-order
//! hold), so the system seen by an integrator is autonomous over that interval.
//! Integrators own their work vectors: after the first call they never allocate.

mod dopri5;
mod explicit;
mod lu;
mod rk4;
mod ros2;
mod rosenbrock;
mod small_inverse;
mod stage_matrix;

use std::fmt::Debug;

use serde::{Deserialize, Serialize};

pub use dopri5::Dopri5;
pub use rk4::Rk4;
pub use ros2::Ros2;
pub use rosenbrock::Rosenbrock23;

use crate::SimError;
use crate::error::check;

/// A system `dx/dt = f(t, x)`.
pub trait OdeSystem {
    /// Length of the state vector.
    fn dim(&self) -> usize;
    /// Writes `f(t, x)` into `dx`.
    ///
    /// # Errors
    /// A [`SimError`] when the state is outside the model's domain.
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), SimError>;

    /// True when no component of `f` depends on state `i` (a quadrature such as an
    /// energy integral, or a position on uniform ground). Implicit integrators skip such
    /// columns of the Jacobian, which are exactly zero. The default, `false`, is always
    /// correct; `true` must be exact.
    fn is_inert(&self, _i: usize) -> bool {
        false
    }

    /// Writes column `j` of the Jacobian `df/dx` at `(t, x)` into `column` when the system
    /// can give it more cheaply than a full evaluation of `f` (a state that only a small
    /// part of `f` reads), and returns true; the default returns false and the integrator
    /// differences `f` itself. Called before the integrator's own differences move the
    /// system away from `x`.
    ///
    /// # Errors
    /// As [`OdeSystem::rhs`].
    fn jacobian_column(&mut self, _t: f64, _x: &[f64], _j: usize, _column: &mut [f64]) -> Result<bool, SimError> {
        Ok(false)
    }

    /// A number that changes whenever the system's inputs change (for the rover: the
    /// motor voltages), or `None` when the system cannot tell. Under unchanged inputs
    /// an integrator may answer a call from a step it took beyond the previous call's
    /// end ([`Integrator::advance_within`]); the default, `None`, never allows that.
    fn input_generation(&self) -> Option<u64> {
        None
    }
}

/// Work done by one call of [`Integrator::advance`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct AdvanceStats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps.
    pub rejected: u64,
    /// Right-hand-side evaluations (including those for Jacobians).
    pub rhs_evals: u64,
    /// Jacobian evaluations.
    pub jacobians: u64,
}

impl std::ops::AddAssign for AdvanceStats {
    fn add_assign(&mut self, other: Self) {
        self.steps += other.steps;
        self.rejected += other.rejected;
        self.rhs_evals += other.rhs_evals;
        self.jacobians += other.jacobians;
    }
}

/// Advances a state over an interval.
pub trait Integrator: Send + Debug {
    /// Identifier (`rk4`, `dopri5`, `rosenbrock23`, `ros2`).
    fn name(&self) -> &'static str;
    /// Advances `x` from `t` to `t + dt`.
    ///
    /// # Errors
    /// Errors of the system, or of the integrator when it cannot meet its tolerance.
    fn advance(&mut self, system: &mut dyn OdeSystem, t: f64, dt: f64, x: &mut [f64])
    -> Result<AdvanceStats, SimError>;

    /// [`Integrator::advance`] when the inputs are expected to hold until `horizon`
    /// (`>= t + dt`): an integrator with a continuous extension may take its steps on to
    /// `horizon`, give `x(t + dt)` by interpolation, and answer the next calls from the
    /// same steps. Correct whatever the expectation: a change of inputs
    /// ([`OdeSystem::input_generation`]) or of `x` starts afresh from the `x` given. The
    /// default ignores `horizon`.
    ///
    /// # Errors
    /// As [`Integrator::advance`].
    fn advance_within(
        &mut self,
        system: &mut dyn OdeSystem,
        t: f64,
        dt: f64,
        _horizon: f64,
        x: &mut [f64],
    ) -> Result<AdvanceStats, SimError> {
        self.advance(system, t, dt, x)
    }
}

/// Error tolerances of the adaptive integrators: a component's error is scaled by
/// `atol + rtol * |x|`, and a step is accepted when the RMS of the scaled errors is <= 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerances {
    /// Relative tolerance, in (0, 1).
    pub rtol: f64,
    /// Absolute tolerance, > 0 (state units: m, rad, m/s, rad/s, A, J).
    pub atol: f64,
    /// Smallest step before the integrator gives up (s), > 0.
    pub min_step: f64,
    /// Largest step (s), > 0.
    pub max_step: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self { rtol: 1e-6, atol: 1e-8, min_step: 1e-12, max_step: 0.01 }
    }
}

impl Tolerances {
    /// Checks the ranges.
    ///
    /// # Errors
    /// [`SimError::OutOfRange`] naming the field.
    pub fn validate(&self) -> Result<(), SimError> {
        check("rtol", self.rtol, "in (0, 1)", |v| v > 0.0 && v < 1.0)?;
        check("atol", self.atol, "finite and greater than 0", |v| v > 0.0)?;
        check("min_step", self.min_step, "finite and greater than 0", |v| v > 0.0)?;
        check("max_step", self.max_step, "finite and greater than min_step", |v| v > self.min_step)?;
        Ok(())
    }

    /// RMS norm of `error` scaled by the tolerances at `x0` and `x1`.
    pub(crate) fn error_norm(&self, error: &[f64], x0: &[f64], x1: &[f64]) -> f64 {
        let sum: f64 = error
            .iter()
            .zip(x0.iter().zip(x1))
            .map(|(e, (a, b))| {
                let scale = self.atol + self.rtol * a.abs().max(b.abs());
                (e / scale).powi(2)
            })
            .sum();
        (sum / error.len().max(1) as f64).sqrt()
    }
}

/// Relative tolerance of the default stiff integrator: the loosest of the work-precision
/// study (docs/performance.md) that keeps every benchmark scenario within issue 6's
/// accuracy rule (1 mm, 1 mm/s) with a margin of at least 4, with the Jacobian reused
/// for [`STIFF_JACOBIAN_AGE`] steps (reusing it for 50 saves 1 to 3 % of the
/// evaluations but leaves the straight line a margin of only 1.4).
pub const STIFF_RTOL: f64 = 1e-4;
/// Absolute tolerance of the default stiff integrator (state units).
pub const STIFF_ATOL: f64 = 1e-6;

/// Largest step of the default stiff integrator (s). Closed loop every control instant
/// ends a step anyway; open loop, under voltages held for many periods, steps may span
/// control instants ([`Integrator::advance_within`]) and this caps them at ten periods
/// of the reference (15 cm of travel at 1.5 m/s), short enough for the error control to
/// see a terrain feature of that size.
pub const STIFF_MAX_STEP: f64 = 0.1;

/// Jacobian reuse of the default stiff integrator (accepted steps per refresh).
pub const STIFF_JACOBIAN_AGE: u32 = 20;

/// Which integrator to use, as data.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "kebab-case", deny_unknown_fields)]
pub enum IntegratorConfig {
    /// Classical fourth-order Runge-Kutta at a fixed step: `substeps` steps per control period.
    Rk4 {
        /// Steps per control period, >= 1.
        substeps: u32,
    },
    /// Dormand-Prince 5(4), adaptive, explicit.
    Dopri5(Tolerances),
    /// Rosenbrock 2(3) (Shampine's ode23s), adaptive and linearly implicit: L-stable, for stiff slip dynamics.
    Rosenbrock23(RosenbrockSettings),
    /// ROS2 (Verwer et al.), two-stage, adaptive and linearly implicit: L-stable, two
    /// evaluations and two solves a step.
    Ros2(RosenbrockSettings),
}

/// Settings of the Rosenbrock 2(3) integrator: tolerances and Jacobian reuse.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RosenbrockSettings {
    /// Relative tolerance, in (0, 1).
    pub rtol: f64,
    /// Absolute tolerance, > 0.
    pub atol: f64,
    /// Smallest step before the integrator gives up (s), > 0.
    pub min_step: f64,
    /// Largest step (s), > min_step.
    pub max_step: f64,
    /// Accepted steps a finite-difference Jacobian is reused for, >= 1 (1: refresh every step).
    pub max_jacobian_age: u32,
}

impl RosenbrockSettings {
    /// The tolerance part.
    #[must_use]
    pub fn tolerances(&self) -> Tolerances {
        Tolerances { rtol: self.rtol, atol: self.atol, min_step: self.min_step, max_step: self.max_step }
    }

    /// Checks the ranges.
    ///
    /// # Errors
    /// [`SimError::OutOfRange`] naming the field.
    pub fn validate(&self) -> Result<(), SimError> {
        self.tolerances().validate()?;
        check("max_jacobian_age", f64::from(self.max_jacobian_age), "at least 1", |v| v >= 1.0)?;
        Ok(())
    }

    /// Given tolerances with a Jacobian refreshed every `max_jacobian_age` steps.
    #[must_use]
    pub fn new(tolerances: Tolerances, max_jacobian_age: u32) -> Self {
        let Tolerances { rtol, atol, min_step, max_step } = tolerances;
        Self { rtol, atol, min_step, max_step, max_jacobian_age }
    }
}

impl IntegratorConfig {
    /// The reference model's integrator: RK4 at the control period.
    pub const REFERENCE_RK4: Self = Self::Rk4 { substeps: 1 };

    /// The default for the stiff slip model: Rosenbrock 2(3) with default tolerances.
    #[must_use]
    pub fn stiff_default() -> Self {
        Self::Rosenbrock23(RosenbrockSettings::new(
            Tolerances { rtol: STIFF_RTOL, atol: STIFF_ATOL, max_step: STIFF_MAX_STEP, ..Tolerances::default() },
            STIFF_JACOBIAN_AGE,
        ))
    }

    /// Builds the integrator.
    ///
    /// # Errors
    /// [`SimError::OutOfRange`] for bad settings.
    pub fn build(&self) -> Result<Box<dyn Integrator>, SimError> {
        Ok(match *self {
            Self::Rk4 { substeps } => {
                check("substeps", f64::from(substeps), "at least 1", |v| v >= 1.0)?;
                Box::new(Rk4::new(substeps))
            }
            Self::Dopri5(tolerances) => {
                tolerances.validate()?;
                Box::new(Dopri5::new(tolerances))
            }
            Self::Rosenbrock23(settings) => {
                settings.validate()?;
                Box::new(Rosenbrock23::new(settings.tolerances(), settings.max_jacobian_age))
            }
            Self::Ros2(settings) => {
                settings.validate()?;
                Box::new(Ros2::new(settings.tolerances(), settings.max_jacobian_age))
            }
        })
    }
}

/// Ensures a work vector has length `n` (allocates only when the length changes).
pub(crate) fn ensure_len(v: &mut Vec<f64>, n: usize) {
    if v.len() != n {
        v.clear();
        v.resize(n, 0.0);
    }
}

/// Shortens a step so that it lands exactly on `end` when within a small margin.
pub(crate) fn clip_step(t: f64, h: f64, end: f64) -> (f64, bool) {
    let remaining = end - t;
    if h >= remaining * (1.0 - 1e-12) { (remaining, true) } else { (h, false) }
}

/// The forward-difference step of a Jacobian column at a state value (or any quantity)
/// `value`: `sqrt(eps)` relative, with a floor of 1e-2 for values near zero. One definition
/// for the integrators' columns and those the rover gives itself
/// ([`OdeSystem::jacobian_column`]), which must difference by the same step to give the
/// same bits.
pub(crate) fn difference_step(value: f64) -> f64 {
    f64::EPSILON.sqrt() * value.abs().max(1e-2)
}

/// The next step towards `end` for a proposed `h`, without a sliver of a step before
/// `end`: the rest is taken in one step if that stretches `h` by at most 25 % (and stays
/// within `max_step`), and in two equal steps if it is less than `2 h`. The error control
/// judges the stretched step like any other; after a rejection (`stretch` false) `h` is
/// not stretched, or the rejected step would be tried again. Returns the step and whether
/// it lands on `end`.
pub(crate) fn plan_step(t: f64, h: f64, end: f64, max_step: f64, stretch: bool) -> (f64, bool) {
    let remaining = end - t;
    if h >= remaining * (1.0 - 1e-12) || (stretch && 1.25 * h >= remaining && remaining <= max_step) {
        (remaining, true)
    } else if 2.0 * h > remaining {
        (0.5 * remaining, false)
    } else {
        (h, false)
    }
}

#[cfg(test)]
mod tests {
    use super::plan_step;

    #[test]
    fn steps_leave_no_sliver_before_the_end() {
        // Within 25 % of the rest: one stretched step onto the end.
        assert_eq!(plan_step(0.0, 0.009, 0.01, 0.01, true), (0.01, true));
        // After a rejection the same step must not come back.
        assert_eq!(plan_step(0.0, 0.009, 0.01, 0.01, false), (0.005, false));
        // Less than twice the step left: two equal halves, each smaller than h.
        assert_eq!(plan_step(0.0, 0.006, 0.01, 0.01, true), (0.005, false));
        // Far from the end: the proposed step; never stretched beyond max_step.
        assert_eq!(plan_step(0.0, 0.002, 0.01, 0.01, true), (0.002, false));
        assert_eq!(plan_step(0.0, 0.009, 0.01, 0.009, true), (0.005, false));
    }
}
