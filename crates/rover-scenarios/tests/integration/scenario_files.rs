//! Scenarios as data: printing, reading back, and the errors bad files get.

use crate::common;

use proptest::prelude::*;
use rover_scenarios::{BUILTIN_NAMES, Discard, FrictionKind, Scenario, builtin, from_toml, prepare, run, to_toml};

fn short(name: &str) -> Scenario {
    let mut scenario = builtin(name).unwrap();
    scenario.duration = 0.5;
    scenario
}

#[test]
fn every_builtin_round_trips_through_toml() {
    // `rover show NAME` must print a file that `rover run FILE` reads as the same scenario.
    for name in BUILTIN_NAMES {
        let scenario = builtin(name).unwrap();
        let text = to_toml(&scenario).unwrap();
        assert_eq!(from_toml(&text, name).unwrap(), scenario, "{name}");
    }
}

#[test]
fn every_variant_of_every_table_reads_back_and_is_valid() {
    // Every tyre model, integrator, caster, guidance law, terrain, noise: printed (plain and
    // commented) and read back it is the same scenario, and it is valid with both models, so
    // no key that is read is taken for an ignored one.
    for (label, scenario) in common::coverage_scenarios() {
        let text = to_toml(&scenario).unwrap();
        assert_eq!(from_toml(&text, &label).unwrap(), scenario, "{label}");
        let commented = rover_scenarios::to_commented_toml(&scenario).unwrap();
        assert_eq!(from_toml(&commented, &label).unwrap(), scenario, "{label}, commented");
        for kind in FrictionKind::BOTH {
            rover_scenarios::validate(&scenario, kind).unwrap_or_else(|e| panic!("{label}, {kind}: {e}"));
        }
    }
}

#[test]
fn text_with_line_breaks_is_shown_and_read_back_unchanged() {
    // `rover show` comments each key line; inside a string printed over several lines (a
    // description with line breaks) that comment became part of the string, and a line
    // looking like a header or a key got a comment of its own.
    let mut scenario = builtin("straight-line").unwrap();
    scenario.description = "two\n[rover.wheels.tyre]\nb = 3\nduration = 1 \"\"\" ''' lines".into();
    scenario.name = "a = b\n[x]".into();
    let shown = rover_scenarios::to_commented_toml(&scenario).unwrap();
    assert_eq!(from_toml(&shown, "shown").unwrap(), scenario, "{shown}");
    rover_scenarios::fuzz::scenario_file(shown.as_bytes());
}

#[test]
fn a_file_and_its_builtin_give_the_same_run() {
    // Same data, same deterministic integration: identical final states.
    let scenario = short("straight-line");
    let from_file = from_toml(&to_toml(&scenario).unwrap(), "file").unwrap();
    for kind in FrictionKind::BOTH {
        let a = run(&scenario, kind, &mut Discard).unwrap();
        let b = run(&from_file, kind, &mut Discard).unwrap();
        assert_eq!(a.final_state, b.final_state);
        assert_eq!(a.rhs_evals, b.rhs_evals);
    }
}

#[test]
fn unknown_keys_are_named() {
    let text = to_toml(&builtin("straight-line").unwrap()).unwrap().replacen("k_y = ", "k_why = ", 1);
    let err = from_toml(&text, "f.toml").unwrap_err().to_string();
    assert!(err.contains("k_why") && err.contains("did you mean `k_y`?") && err.contains("line"), "{err}");
}

/// `text` with the `nth` (0-based) occurrence of `from` replaced by `to`, and the line it is on.
fn replace_nth(text: &str, from: &str, nth: usize, to: &str) -> (String, usize) {
    let (at, _) = text.match_indices(from).nth(nth).unwrap_or_else(|| panic!("no {nth}th `{from}`"));
    let mut out = text.to_string();
    out.replace_range(at..at + from.len(), to);
    (out, text[..at].matches('\n').count() + 1)
}

#[test]
fn every_reading_error_names_the_full_key_path_and_the_line() {
    // Type errors, missing and unknown keys and variants: in plain tables, in arrays of
    // tables, and inside the tables serde reads whole before it knows their variant (the
    // tagged `input`, `tyre`, integrators, caster), whose values are found by reading the
    // tag and then the variant's own type (`parse/tagged.rs`).
    let straight = to_toml(&builtin("straight-line").unwrap()).unwrap();
    let serpentine = to_toml(&builtin("serpentine-2d").unwrap()).unwrap();
    for (text, from, nth, to, expect) in [
        (&straight, "name = \"straight-line\"", 0, "name = 3", "name: invalid type: integer `3`, expected a string"),
        (&straight, "mass = 2.148", 0, "mass = \"heavy\"", "rover.mass: invalid type: string \"heavy\", expected f64"),
        (&straight, "0.0252", 0, "\"a\"", "rover.inertia[1]: invalid type: string \"a\", expected f64"),
        (
            &straight,
            "resistance = 4.0",
            2,
            "resistance = \"x\"",
            "rover.wheels[2].motor.resistance: invalid type: string \"x\", expected f64",
        ),
        (&straight, "c = 1.9", 2, "c = \"x\"", "rover.wheels[2].tyre.c: invalid type: string \"x\", expected f64"),
        (&straight, "c = 1.9", 3, "c = [1.9]", "rover.wheels[3].tyre.c: invalid type: sequence, expected f64"),
        (&straight, "c = 1.9", 1, "cc = 1.9", "rover.wheels[1].tyre.cc: unknown field `cc`, expected one of"),
        (
            &straight,
            "substeps = 1",
            0,
            "substeps = 1.5",
            "simulation.torque_integrator.substeps: invalid type: floating point `1.5`, expected u32",
        ),
        (
            &straight,
            "max_jacobian_age = 20",
            0,
            "max_jacobian_age = -1",
            "simulation.slip_integrator.max_jacobian_age: invalid value: integer `-1`, expected u32",
        ),
        (
            &straight,
            "method = \"rk4\"",
            0,
            "method = \"rk5\"",
            "simulation.torque_integrator.method: unknown variant `rk5`",
        ),
        (
            &straight,
            "voltage = -6.0",
            0,
            "voltage = \"x\"",
            "input.segments[5].voltage: invalid type: string \"x\", expected f64",
        ),
        (&straight, "until = 15.0\n", 0, "", "input.segments[2]: missing field `until`"),
        (
            &straight,
            "vertical_stiffness = 20000.0",
            0,
            "vertical_stiffness = true",
            "rover.slip.caster.vertical_stiffness: invalid type: boolean `true`, expected f64",
        ),
        (
            &serpentine,
            "kp = 45.0",
            0,
            "kp = \"x\"",
            "input.autopilot.heading_gains.kp: invalid type: string \"x\", expected f64",
        ),
        (&serpentine, "x = 4.0", 0, "x = \"a\"", "input.waypoints[3].x: invalid type: string \"a\", expected f64"),
        (
            &serpentine,
            "enabled = true",
            0,
            "enabled = 1",
            "input.autopilot.heading_filter.enabled: invalid type: integer `1`, expected a boolean",
        ),
        // A tag of the wrong type is named by its own path, nested ones too.
        (
            &serpentine,
            "kind = \"autopilot\"",
            0,
            "kind = [1]",
            "input.kind: invalid type: sequence, expected variant identifier",
        ),
        (
            &serpentine,
            "kind = \"waypoint-los\"",
            0,
            "kind = 2",
            "input.autopilot.guidance.kind: invalid type: integer `2`, expected variant identifier",
        ),
        (
            &serpentine,
            "kind = \"waypoint-los\"",
            0,
            "kind = \"lookahead-los\"\nlookahead = \"far\"",
            "input.autopilot.guidance.lookahead: invalid type: string \"far\", expected f64",
        ),
        // serde ignores the keys beside a tag that names a variant without fields.
        (
            &straight,
            "kind = \"flat\"",
            0,
            "kind = \"flat\"\nslope_deg = 10.0",
            "environment.terrain.slope_deg: unknown field `slope_deg`: `kind = \"flat\"` takes no such key",
        ),
        (
            &straight,
            "kind = \"brush\"\nvertical_stiffness = 20000.0",
            0,
            "kind = \"none\"\ntrail = 0.01",
            "rover.slip.caster.trail: unknown field `trail`: `kind = \"none\"` takes no such key",
        ),
    ] {
        let (bad, line) = replace_nth(text, from, nth, to);
        let err = from_toml(&bad, "f.toml").unwrap_err().to_string();
        assert!(err.starts_with(&format!("f.toml: {expect}")), "{to:?}: {err}");
        // Missing keys point at their table's header, one line up; the rest at their own line
        // (the last one written).
        let line = if expect.contains("missing field") { line - 1 } else { line + to.matches('\n').count() };
        assert!(err.contains(&format!("(line {line}, column")), "{to:?}: {err}, expected line {line}");
    }
}

#[test]
fn unknown_builtin_lists_the_valid_names() {
    let err = builtin("serpentine-9d").unwrap_err().to_string();
    assert!(err.contains("serpentine-9d") && err.contains("straight-line"), "{err}");
}

/// A scenario with one field set to `value`, and that field's full key path.
fn with_bad_value(field: usize, value: f64) -> (Scenario, &'static str) {
    let mut s = builtin("straight-line").unwrap();
    let path = match field {
        0 => {
            s.rover.mass = value;
            "rover.mass"
        }
        1 => {
            s.rover.inertia[2] = value;
            "rover.inertia[2]"
        }
        2 => {
            s.rover.wheels[2].radius = value;
            "rover.wheels[2].radius"
        }
        3 => {
            s.rover.wheels[1].motor.as_dc_mut().unwrap().resistance = value;
            "rover.wheels[1].motor.resistance"
        }
        4 => {
            s.rover.wheels[3].motor.as_dc_mut().unwrap().supply_limit = value;
            "rover.wheels[3].motor.supply_limit"
        }
        5 => {
            s.simulation.control_period = value;
            "simulation.control_period"
        }
        6 => {
            s.duration = value;
            "duration"
        }
        7 => {
            s.environment.gravity = value;
            "environment.gravity"
        }
        8 => {
            s.rover.cog_height = value;
            "rover.cog_height"
        }
        9 => {
            s.rover.wheels[0].motor.as_dc_mut().unwrap().inertia = value;
            "rover.wheels[0].motor.inertia"
        }
        10 => {
            s.rover.slip.k_y = value;
            "rover.slip.k_y"
        }
        11 => {
            if let rover_scenarios::TyreConfig::Builtin(rover_friction::TyreSpec::PacejkaPaper(p)) =
                &mut s.rover.wheels[1].tyre
            {
                p.b = value;
            }
            "rover.wheels[1].tyre.b"
        }
        12 => {
            s.rover.slip.low_speed.velocity_floor = value;
            "rover.slip.low_speed.velocity_floor"
        }
        13 => {
            s.rover.wheels[2].motor.as_dc_mut().unwrap().torque_constant = value;
            "rover.wheels[2].motor.torque_constant"
        }
        14 => {
            s.rover.slip.caster = rover_friction::CasterOffset::Brush { vertical_stiffness: value };
            "rover.slip.caster.vertical_stiffness"
        }
        _ => {
            s.rover.wheels[3].motor.as_dc_mut().unwrap().back_emf_constant = value;
            "rover.wheels[3].motor.back_emf_constant"
        }
    };
    (s, path)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn invalid_values_are_rejected_naming_their_field(
        field in 0usize..16,
        value in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY), -1e6..=0.0f64],
    ) {
        // Every one of these fields must be finite and positive; the error must say which one,
        // by its full key path.
        let (scenario, path) = with_bad_value(field, value);
        for kind in FrictionKind::BOTH {
            let err = prepare(&scenario, kind).unwrap_err();
            prop_assert!(err.is_input_error());
            prop_assert!(err.to_string().starts_with(&format!("{path}:")), "{} for {}", err, path);
        }
    }
}

#[test]
fn the_scenario_files_are_the_builtins() {
    // `scenarios/NAME.toml` must be exactly what `rover show NAME` prints, so the files a user
    // copies never drift from the code (regenerate with `rover show NAME > scenarios/NAME.toml`).
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    for name in BUILTIN_NAMES {
        let expected = rover_scenarios::to_commented_toml(&builtin(name).unwrap()).unwrap();
        let file = std::fs::read_to_string(dir.join(format!("{name}.toml"))).unwrap();
        assert_eq!(file, expected, "scenarios/{name}.toml differs from `rover show {name}`");
        assert_eq!(from_toml(&file, name).unwrap(), builtin(name).unwrap(), "{name} reads back");
    }
}

#[test]
fn every_key_of_every_builtin_is_documented() {
    // A key without a comment in the printed file is a key a user has to guess.
    for name in BUILTIN_NAMES {
        let text = to_toml(&builtin(name).unwrap()).unwrap();
        let missing = rover_scenarios::annotate::undocumented_keys(&text);
        assert!(missing.is_empty(), "{name}: undocumented {missing:?}");
    }
}
