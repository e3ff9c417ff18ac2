//! The calibration crate's integration tests, one module per topic (docs/testing.md).

mod common;
mod drive_log;
mod fit_problems;
mod soil_table;
mod wheel_table;
mod wheel_table_input;
