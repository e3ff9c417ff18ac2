//! Arbitrary bytes as a scenario file, read, validated and built as `rover run FILE` does;
//! the checks are `rover_scenarios::fuzz::scenario_file`'s (no panic, errors on one line
//! with exit code 2, valid scenarios print and read back unchanged).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| rover_scenarios::fuzz::scenario_file(data));
