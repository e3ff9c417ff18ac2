//! Reusing the last right-hand-side evaluation, and what the Jacobian columns derive from it.

use rover_friction::FrictionOutput;

/// The last successful right-hand-side evaluation, reused when the same state comes again
/// under the same inputs. That happens every control period: an integrator's first stage
/// is the state its previous step ended on (open loop, the voltages unchanged), and the
/// output snapshot evaluates the contact at the state the integrator just evaluated.
/// The rover is autonomous (`f` does not depend on `t`), so the time is not part of the key.
#[derive(Debug)]
pub(super) struct LastEvaluation {
    /// False until an evaluation succeeds, and after an input changes.
    pub(super) valid: bool,
    pub(super) state: Vec<f64>,
    pub(super) derivative: Vec<f64>,
}

impl LastEvaluation {
    /// True when `state` is bit for bit the stored one.
    pub(super) fn matches(&self, state: &[f64]) -> bool {
        self.valid && self.state.iter().zip(state).all(|(a, b)| a.to_bits() == b.to_bits())
    }
}

/// How every row of the right-hand side at the last evaluation's state changes with the sum
/// of the drive torques the friction model reads (per N m), shared by the Jacobian columns
/// of every wheel's current when the model reads the motors only through that sum.
#[derive(Debug)]
pub(super) struct TorqueResponse {
    /// False until computed at the last evaluation's state, and after it changes.
    pub(super) valid: bool,
    pub(super) derivative: Vec<f64>,
    /// The contact of the perturbed evaluation, apart from the last evaluation's.
    pub(super) contact: FrictionOutput,
}
