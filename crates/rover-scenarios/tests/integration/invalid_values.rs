//! Every number of every scenario file, made invalid one at a time: reading and validating
//! must fail (never pass, never panic) with an error that names exactly that number's full
//! key path, its allowed range and the value given.
//!
//! The scenarios are the built-ins and variants that between them hold every key a file
//! can have (`common::coverage_scenarios`; `the_walk_reaches_every_key_the_schema_documents`
//! checks them against the schema's documented keys, `annotate::documented_keys`, so that
//! the numbers tested are generated from the schema, not listed by hand). Each is printed as TOML and walked: every
//! number (floats and integers, in tables, arrays and arrays of tables) is set to NaN,
//! +inf and -inf in turn and, where `rover show` documents a range for the key (`> 0`,
//! `>= 0`, `>= 1`, `in (0, 1)`, `in (0, 1]`, `strictly between A and B`), to the range's
//! edges and beyond, exhaustively; a property test draws a number and an invalid value
//! for it at random, out-of-range values with random magnitudes.

use crate::common;

use std::sync::LazyLock;

use proptest::prelude::*;
use rayon::prelude::*;
use rover_scenarios::{FrictionKind, Scenario, annotate, from_toml, to_toml, validate};
use toml::{Table, Value};

/// A number of a scenario file: where it is and what it must be.
#[derive(Debug, Clone)]
struct Leaf {
    scenario: usize,
    path: String,
    /// The path as keys and indices, to set the value.
    steps: Vec<Step>,
    integer: bool,
    range: Option<Range>,
}

#[derive(Debug, Clone)]
enum Step {
    Key(String),
    Index(usize),
}

/// The allowed ranges `rover show` documents.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Range {
    Positive,
    NonNegative,
    AtLeastOne,
    /// `in (0, 1)`.
    Open01,
    /// `in (0, 1]`.
    HalfOpen01,
    /// `strictly between a and b`.
    Between(f64, f64),
}

impl Range {
    /// The range a key's comment gives, if it gives one this test knows.
    fn from_doc(doc: &str) -> Option<Self> {
        if doc.contains("in (0, 1)") {
            return Some(Self::Open01);
        }
        if doc.contains("in (0, 1]") {
            return Some(Self::HalfOpen01);
        }
        if let Some(rest) = doc.split("strictly between ").nth(1) {
            let mut words = rest.split_whitespace();
            let a = words.next()?.parse().ok()?;
            let b = words.nth(1)?.trim_end_matches([',', ')']).parse().ok()?;
            return Some(Self::Between(a, b));
        }
        if doc.contains(">= 1") {
            return Some(Self::AtLeastOne);
        }
        if doc.contains(">= 0") {
            return Some(Self::NonNegative);
        }
        doc.contains("> 0").then_some(Self::Positive)
    }

    /// Values outside the range, with random magnitudes.
    fn invalid(self) -> BoxedStrategy<f64> {
        match self {
            Self::Positive => prop_oneof![Just(0.0), Just(-0.0), Just(-f64::MIN_POSITIVE), -1e12..-1e-12].boxed(),
            Self::NonNegative => prop_oneof![Just(-f64::MIN_POSITIVE), -1e12..-1e-12].boxed(),
            Self::AtLeastOne => prop_oneof![Just(0.0), -1e6..-1.0].boxed(),
            Self::Open01 => prop_oneof![Just(0.0), Just(1.0), -1e6..0.0, 1.0 + 1e-9..1e6].boxed(),
            Self::HalfOpen01 => prop_oneof![Just(0.0), -1e6..0.0, 1.0 + 1e-9..1e6].boxed(),
            Self::Between(a, b) => prop_oneof![Just(a), Just(b), -1e6..a, b + 1e-9..1e6].boxed(),
        }
    }
}

fn display(steps: &[Step]) -> String {
    let mut out = String::new();
    for step in steps {
        match step {
            Step::Key(key) if out.is_empty() => out.push_str(key),
            Step::Key(key) => {
                out.push('.');
                out.push_str(key);
            }
            Step::Index(index) => out.push_str(&format!("[{index}]")),
        }
    }
    out
}

/// Every number below `value`, in document order.
fn numbers(value: &Value, steps: &mut Vec<Step>, tyre_model: Option<&str>, out: &mut Vec<(Vec<Step>, bool, bool)>) {
    match value {
        Value::Table(table) => {
            // The tyre keys documented are pacejka-paper's; other models' keys of the same
            // name (magic-formula's `c`) have ranges of their own.
            let model = table.get("model").and_then(Value::as_str).or(tyre_model);
            for (key, v) in table {
                steps.push(Step::Key(key.clone()));
                numbers(v, steps, model, out);
                steps.pop();
            }
        }
        Value::Array(array) => {
            for (index, v) in array.iter().enumerate() {
                steps.push(Step::Index(index));
                numbers(v, steps, tyre_model, out);
                steps.pop();
            }
        }
        Value::Integer(_) | Value::Float(_) => {
            let documented = tyre_model.is_none_or(|m| m == "pacejka-paper");
            out.push((steps.clone(), matches!(value, Value::Integer(_)), documented));
        }
        _ => {}
    }
}

/// The scenarios, as TOML documents; the ranges of grids cut to three points to keep the test fast.
static DOCUMENTS: LazyLock<Vec<(String, Table)>> = LazyLock::new(|| {
    common::coverage_scenarios()
        .into_iter()
        .map(|(label, mut scenario)| {
            if let Some(sweep) = scenario.sweep.as_mut() {
                for axis in &mut sweep.axis {
                    if let (Some(from), Some(to)) = (axis.from, axis.to) {
                        axis.step = Some((to - from) / 2.0);
                    }
                }
            }
            (label, to_toml(&scenario).unwrap().parse::<Table>().unwrap())
        })
        .collect()
});

static LEAVES: LazyLock<Vec<Leaf>> = LazyLock::new(|| {
    let mut leaves = Vec::new();
    for (scenario, (_, doc)) in DOCUMENTS.iter().enumerate() {
        let mut found = Vec::new();
        numbers(&Value::Table(doc.clone()), &mut Vec::new(), None, &mut found);
        for (steps, integer, documented) in found {
            let path = display(&steps);
            let range = annotate::key_doc(&path).filter(|_| documented).and_then(Range::from_doc);
            leaves.push(Leaf { scenario, path, steps, integer, range });
        }
    }
    leaves
});

/// `doc` with the number at `steps` replaced by `value`.
fn with_value(doc: &Table, steps: &[Step], value: Value) -> Table {
    let mut doc = doc.clone();
    let Some((Step::Key(first), rest)) = steps.split_first() else { panic!("paths start with a key") };
    let mut slot = doc.get_mut(first).unwrap();
    for step in rest {
        slot = match (step, slot) {
            (Step::Key(key), Value::Table(t)) => t.get_mut(key).unwrap(),
            (Step::Index(index), Value::Array(a)) => &mut a[*index],
            _ => panic!("no such path"),
        };
    }
    *slot = value;
    doc
}

/// Reads and validates `leaf`'s scenario with `value` in its place: the error must name
/// exactly the leaf (its path, then `:`), the value given and, for a range error, the range.
fn check(leaf: &Leaf, value: Value) -> Result<(), String> {
    let (label, doc) = &DOCUMENTS[leaf.scenario];
    // As Rust prints it, which is how the errors give it.
    let shown = match &value {
        Value::Float(f) => f.to_string(),
        other => other.to_string(),
    };
    let text = toml::to_string(&with_value(doc, &leaf.steps, value)).map_err(|e| e.to_string())?;
    let context = || format!("{label}: {} = {shown}", leaf.path);
    let expect_named = |message: &str| -> Result<(), String> {
        let rest = message
            .strip_prefix(&format!("{}: ", leaf.path))
            .ok_or_else(|| format!("{}: the error does not name the key first: {message}", context()))?;
        if !rest.contains(&shown) {
            return Err(format!("{}: the error does not give the value: {message}", context()));
        }
        Ok(())
    };
    let scenario: Scenario = match from_toml(&text, "f.toml") {
        Ok(scenario) => scenario,
        // Integers given a float: a type error, named like the range errors.
        Err(e) => return expect_named(e.to_string().strip_prefix("f.toml: ").unwrap_or_default()),
    };
    for kind in FrictionKind::BOTH {
        match validate(&scenario, kind) {
            Ok(()) => return Err(format!("{}: accepted with the {kind} model", context())),
            Err(e) => {
                if !e.is_input_error() {
                    return Err(format!("{}: not an input error: {e}", context()));
                }
                let message = e.to_string();
                expect_named(&message)?;
                if !message.contains("must") {
                    return Err(format!("{}: no allowed range in: {message}", context()));
                }
            }
        }
    }
    Ok(())
}

impl Range {
    /// The edges of the range and a value beyond each.
    fn edges(self) -> Vec<f64> {
        match self {
            Self::Positive => vec![0.0, -0.0, -1.0],
            Self::NonNegative => vec![-f64::MIN_POSITIVE, -1.0],
            Self::AtLeastOne => vec![0.0, -1.0],
            Self::Open01 => vec![0.0, 1.0, -0.5, 1.5],
            Self::HalfOpen01 => vec![0.0, -0.5, 1.5],
            Self::Between(a, b) => vec![a, b, a - 1.0, b + 1.0],
        }
    }
}

#[test]
fn every_number_of_every_file_rejects_nan_infinities_and_its_range_edges_naming_its_path() {
    // About 8000 reads and validations: on every core.
    let failures: Vec<String> = LEAVES
        .par_iter()
        .flat_map_iter(|leaf| {
            let edges = leaf.range.map(Range::edges).unwrap_or_default();
            [f64::NAN, f64::INFINITY, f64::NEG_INFINITY].into_iter().chain(edges).filter_map(move |value| {
                let value =
                    if leaf.integer && value.is_finite() { Value::Integer(value as i64) } else { Value::Float(value) };
                check(leaf, value).err()
            })
        })
        .collect();
    // The walk must reach the keys a file can hold, nested ones included.
    for path in [
        "duration",
        "rover.inertia[2]",
        "rover.wheels[3].motor.supply_limit",
        "rover.wheels[2].tyre.c",
        "rover.slip.caster.trail",
        "input.segments[7].until",
        "input.waypoints[5].y",
        "input.autopilot.noise.seed",
        "input.autopilot.guidance.lookahead",
        "simulation.slip_integrator.max_jacobian_age",
        "environment.terrain.dx",
        "sweep.axis[0].step",
    ] {
        assert!(LEAVES.iter().any(|l| l.path == path), "{path} not walked");
    }
    assert!(LEAVES.len() > 1000, "{} numbers", LEAVES.len());
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
}

/// Every key path of `value` with indices dropped (`rover.wheels.radius`).
fn key_paths(value: &Value, prefix: &str, out: &mut std::collections::BTreeSet<String>) {
    match value {
        Value::Table(table) => {
            for (key, v) in table {
                let path = if prefix.is_empty() { key.clone() } else { format!("{prefix}.{key}") };
                out.insert(path.clone());
                key_paths(v, &path, out);
            }
        }
        Value::Array(array) => array.iter().for_each(|v| key_paths(v, prefix, out)),
        _ => {}
    }
}

#[test]
fn the_walk_reaches_every_key_the_schema_documents() {
    // The schema's documentation (`rover show`'s comments) lists every key a file can have;
    // the scenarios walked above must hold each of them, so a key added to the schema is
    // made invalid here without a line of this test changing.
    let mut reached = std::collections::BTreeSet::new();
    for (_, doc) in DOCUMENTS.iter() {
        key_paths(&Value::Table(doc.clone()), "", &mut reached);
    }
    let reached: std::collections::BTreeSet<String> = reached.iter().map(|p| annotate::schema_path(p)).collect();
    let missing: Vec<&str> = annotate::documented_keys().filter(|key| !reached.contains(*key)).collect();
    assert!(missing.is_empty(), "documented keys no walked scenario holds: {missing:?}");
}

#[test]
fn documented_ranges_are_known_for_the_keys_that_have_one() {
    // The property test below checks only keys whose range this test can read from the
    // comments: those must include the common ones.
    for (path, range) in [
        ("rover.mass", Range::Positive),
        ("rover.inertia[0]", Range::Positive),
        ("environment.air_density", Range::NonNegative),
        ("rover.slip.k_y", Range::HalfOpen01),
        ("simulation.slip_integrator.rtol", Range::Open01),
        ("simulation.torque_integrator.substeps", Range::AtLeastOne),
        ("rover.wheels[1].tyre.c", Range::Between(1.0, 2.0)),
        ("environment.terrain.slope_deg", Range::Between(-90.0, 90.0)),
        ("simulation.control_period", Range::Positive),
        ("sweep.axis[0].step", Range::Positive),
    ] {
        let leaf = LEAVES.iter().find(|l| l.path == path).unwrap_or_else(|| panic!("{path}"));
        assert_eq!(leaf.range, Some(range), "{path}");
    }
}

/// A number of some file and a value it must not take: non-finite for any of them, and
/// out of its documented range for those that document one.
fn leaf_and_invalid_value() -> impl Strategy<Value = (usize, Value)> {
    (0..LEAVES.len()).prop_flat_map(|index| {
        let leaf = &LEAVES[index];
        let non_finite = prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)];
        let value: BoxedStrategy<f64> = match leaf.range {
            Some(range) => prop_oneof![non_finite, range.invalid()].boxed(),
            None => non_finite.boxed(),
        };
        let integer = leaf.integer;
        (
            Just(index),
            value.prop_map(
                move |v| {
                    if integer && v.is_finite() { Value::Integer(v.round() as i64) } else { Value::Float(v) }
                },
            ),
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn a_random_number_set_out_of_range_is_rejected_naming_its_path((index, value) in leaf_and_invalid_value()) {
        let leaf = &LEAVES[index];
        let result = check(leaf, value);
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    }
}

#[test]
fn ranges_that_depend_on_another_key_name_the_key_and_its_value() {
    // Not drawn at random above: each rule broken once, by its key.
    let set = |name: &str, edits: &[(&str, &str)]| -> String {
        let mut text = to_toml(&rover_scenarios::builtin(name).unwrap()).unwrap();
        for (from, to) in edits {
            assert!(text.contains(from), "{from}");
            text = text.replacen(from, to, 1);
        }
        let scenario = from_toml(&text, "f.toml").unwrap();
        let errors: Vec<String> =
            FrictionKind::BOTH.iter().map(|&kind| validate(&scenario, kind).unwrap_err().to_string()).collect();
        assert_eq!(errors[0], errors[1]);
        errors[0].clone()
    };
    for (name, edits, expect) in [
        (
            "straight-line",
            &[("max_step = 0.1", "max_step = 0.000000000001")][..],
            "simulation.slip_integrator.max_step:",
        ),
        ("straight-line", &[("duration = 40.0", "duration = 40.015")], "duration: must be a whole number"),
        (
            "straight-line",
            &[("until = 20.0", "until = 12.0")],
            "input.segments[3].until: must be finite and greater than the previous",
        ),
        ("straight-line", &[("y = -0.1245", "y = 0.0")], "rover.wheels[0].y: must be finite and not 0"),
        (
            "serpentine-2d",
            &[("control_period = 0.01\nacceptance_radius", "control_period = 0.02\nacceptance_radius")],
            "input.autopilot.control_period: must equal simulation.control_period (0.01), got 0.02",
        ),
        ("slope-sweep", &[("\nto = 35.0", "\nto = -1.0")], "sweep.axis[0].to: must be at least from = 0, got -1"),
        (
            "slope-sweep",
            &[("\nto = 35.0", "\nto = 90.0")],
            "sweep.axis[0].to: 90 is outside the valid range of environment.terrain.slope_deg",
        ),
    ] {
        let err = set(name, edits);
        assert!(err.starts_with(expect), "{name} {edits:?}: {err}");
    }
}

#[test]
fn the_old_slope_sweep_keys_are_refused_naming_the_grid_axis_to_write_instead() {
    // A file from before the slope sweep became a grid: its four keys under [sweep].
    let grid = to_toml(&rover_scenarios::builtin("slope-sweep").unwrap()).unwrap();
    let axis = "[[sweep.axis]]\npath = \"environment.terrain.slope_deg\"\nfrom = 0.0\nto = 35.0\nstep = 1.0\n";
    assert!(grid.ends_with(axis), "{grid}");
    let shorthand = "[sweep]\nfrom_deg = 0.0\nto_deg = 35.0\nstep_deg = 1.0\nuphill_deg = 90.0\n";
    let old = grid.replace(axis, shorthand);
    let line = old[..old.find("[sweep]").unwrap()].lines().count() + 1;
    let message = from_toml(&old, "old.toml").unwrap_err().to_string();
    assert_eq!(
        message,
        format!(
            "old.toml: sweep: `from_deg`, `to_deg`, `step_deg`, `uphill_deg`: the old slope-sweep shorthand, no longer \
             read (a slope sweep is a grid of one axis now). Write instead of it [[sweep.axis]] with path = \
             \"environment.terrain.slope_deg\", from = 0.0, to = 35.0, step = 1.0 (one key a line), and put \
             uphill_deg = 90.0 in [environment.terrain] beside kind = \"inclined-plane\" (its slope_deg is replaced \
             at each point; docs/monte-carlo.md) (line {line}, column 1)"
        )
    );
    // Each key alone is refused by name, beside axes too; the numbers it lacks are named.
    for key in ["from_deg", "to_deg", "step_deg", "uphill_deg"] {
        let text = format!("{grid}\n[sweep]\n{key} = 1.0\n").replace(axis, "");
        let text = format!("{text}\n{axis}");
        let message = from_toml(&text, "old.toml").unwrap_err().to_string();
        assert!(message.starts_with(&format!("old.toml: sweep: `{key}`: the old slope-sweep shorthand")), "{message}");
        assert!(message.contains("path = \"environment.terrain.slope_deg\""), "{message}");
        assert!(!message.contains('\n'), "{message}");
        if key != "uphill_deg" {
            assert!(
                message.contains("put uphill_deg = <direction of steepest ascent, deg from north> in"),
                "{message}"
            );
        }
    }
}
