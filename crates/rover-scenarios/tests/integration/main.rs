//! The integration tests of `rover-scenarios`, one module per topic, linked into one
//! test binary so that the suite builds and links once per crate.

mod closed_loop;
mod columns;
mod common;
mod controller;
mod fuzz_corpus;
mod invalid_values;
mod monte_carlo;
mod number_format;
mod parquet;
mod random_scenarios;
mod scenario_files;
mod self_contained_docs;
mod soil_builtins;
mod table_one;
mod terrain;
