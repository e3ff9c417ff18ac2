//! Why an FMI call was refused: each becomes `fmi2Error` and one line through the
//! importer's logger.

use rover_scenarios::ScenarioError;

use crate::Phase;

/// An FMI call the instance refuses.
#[derive(Debug, thiserror::Error)]
pub enum FmuError {
    /// The scenario (as packed, or with the parameters given) is invalid: the message names
    /// the key path, as for scenario files.
    #[error("{0}")]
    Scenario(#[from] ScenarioError),
    /// A value given for a variable is out of its range.
    #[error("{variable}: {message}")]
    Invalid {
        /// The variable's name.
        variable: String,
        /// What is wrong.
        message: String,
    },
    /// No variable has this value reference.
    #[error("{call}: no variable has value reference {vr}")]
    ValueReference {
        /// The value reference.
        vr: u32,
        /// The FMI function.
        call: &'static str,
    },
    /// The variable is of another base type than the function.
    #[error("{call}: {name} (value reference {vr}) is not of this type")]
    WrongType {
        /// The value reference.
        vr: u32,
        /// Its variable's name.
        name: String,
        /// The FMI function.
        call: &'static str,
    },
    /// The variable cannot be set now.
    #[error("{name} cannot be set: {why}")]
    NotSettable {
        /// Its name.
        name: String,
        /// Why not.
        why: &'static str,
    },
    /// The function is not allowed in the instance's phase.
    #[error("{call} is not allowed now (the instance is {phase:?})")]
    State {
        /// The FMI function.
        call: &'static str,
        /// Where the instance is.
        phase: Phase,
    },
    /// The communication point is not where the last step ended.
    #[error("fmi2DoStep: the communication point {current} s is not the instance's time {expected} s")]
    Time {
        /// Given.
        current: f64,
        /// The instance's.
        expected: f64,
    },
    /// The step is not a whole number of control periods.
    #[error(
        "fmi2DoStep: the communication step {step} s is not a whole multiple of the control period {period} s (simulation.control_period)"
    )]
    StepSize {
        /// Given.
        step: f64,
        /// The control period.
        period: f64,
    },
    /// The simulation failed (integrator or model error).
    #[error("the simulation failed: {0}")]
    Simulation(String),
    /// Something an FMU cannot do (yet).
    #[error("{0}")]
    Unsupported(String),
}
