//! The scenario-file fuzz target of `../fuzz_targets/scenario_file.rs` for AFL++ on stable
//! Rust: the same body, `rover_scenarios::fuzz::scenario_file`, whose checks panic (and
//! AFL++ records a crash) when reading, validating or building misbehaves.

fn main() {
    afl::fuzz!(|data: &[u8]| rover_scenarios::fuzz::scenario_file(data));
}
