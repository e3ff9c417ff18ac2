//! The rover as an FMI 2.0 and 3.0 co-simulation FMU (docs/fmu.md).
//!
//! Built as a `cdylib`, this crate is the FMU's shared library: the `fmi2…` and `fmi3…`
//! functions of the standards' C APIs (`ffi/`), each instance an [`Instance`] over the same
//! [`rover_sim::Simulation`] that `rover run` steps, built from the scenario packed in the
//! FMU's resources. Built as an `rlib`, it gives `rover fmu` the variable table and the
//! model description that go with the library, so that the two always agree.
//!
//! No global state: every instance owns its scenario, simulation and logger, so several
//! run side by side in one process.

mod error;
mod ffi;
pub mod instance;
pub mod model_description;
pub mod variables;

pub use error::FmuError;
pub use instance::{Instance, Phase};
pub use model_description::{FmiVersion, MODEL_IDENTIFIER, TIME_VALUE_REFERENCE, guid, model_description};
pub use variables::{Causality, Variable, Variables};

/// The resource file holding the scenario (`resources/scenario.toml` in the FMU).
pub const SCENARIO_RESOURCE: &str = "scenario.toml";
/// The resource file naming the default friction model (`resources/friction.txt`).
pub const FRICTION_RESOURCE: &str = "friction.txt";
