//! The integration tests of `rover-cli`, one module per topic, linked into one
//! test binary so that the suite builds and links once per crate.

mod calibrate;
mod cli;
mod fmu;
mod monte_carlo;
mod parquet_output;
mod soil;
mod soil_input;
mod soil_scenarios;
mod tyre;
