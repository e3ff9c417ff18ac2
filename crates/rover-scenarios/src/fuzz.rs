//! The body of the fuzz target `fuzz/fuzz_targets/scenario_file.rs`, here so that the
//! ordinary test suite runs it too (`tests/fuzz_corpus.rs`, on stable, over the seed
//! corpus and mutations of it) and the code the fuzzer exercises is always compiled.

use crate::{FrictionKind, from_toml, prepare, to_commented_toml, to_toml, validate};

/// Reads `data` as `rover run FILE` reads a scenario file and checks what must hold for
/// any input, panicking if it does not:
///
/// - reading, validating and building ([`from_toml`], [`validate`] and [`prepare`] for
///   both models) never panic;
/// - every error is an input error (exit code 2) on one line;
/// - a scenario that validates also prepares, and prints (plain and commented, as `rover
///   show`) to a file that reads back as the same scenario.
///
/// Bytes that are not UTF-8 are refused before the parser, as `rover run` refuses them.
///
/// # Panics
/// When one of these properties fails: that is what the fuzzer looks for.
pub fn scenario_file(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let scenario = match from_toml(text, "fuzz.toml") {
        Ok(scenario) => scenario,
        Err(error) => return assert_input_error(&error),
    };
    let mut valid = true;
    for kind in FrictionKind::BOTH {
        match validate(&scenario, kind) {
            Ok(()) => {
                if let Err(error) = prepare(&scenario, kind) {
                    panic!("validated for {kind} but does not prepare: {error}");
                }
            }
            Err(error) => {
                assert_input_error(&error);
                valid = false;
            }
        }
    }
    if valid {
        for (form, printed) in [("plain", to_toml(&scenario)), ("commented", to_commented_toml(&scenario))] {
            let printed = printed.unwrap_or_else(|e| panic!("a valid scenario does not print ({form}): {e}"));
            match from_toml(&printed, "printed.toml") {
                Ok(back) => {
                    assert!(back == scenario, "printed ({form}) and read back, the scenario differs:\n{printed}")
                }
                Err(e) => panic!("printed ({form}), the scenario does not read back: {e}\n{printed}"),
            }
        }
    }
}

fn assert_input_error(error: &crate::ScenarioError) {
    let message = error.to_string();
    assert!(error.is_input_error(), "not an input error: {message}");
    assert!(!message.contains('\n'), "an error on more than one line: {message:?}");
}
