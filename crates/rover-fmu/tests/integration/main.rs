//! The integration tests of `rover-fmu`, one module per topic, linked into one test binary.
//! The C functions themselves are tested through FMPy (`crates/rover-fmu/tests/fmpy/`).

mod common;
mod instance_errors;
mod model_description;
mod no_allocation;
mod same_as_cli;
