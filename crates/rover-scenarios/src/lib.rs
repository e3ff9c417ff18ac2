//! Scenarios as data, and running them.
//!
//! A [`Scenario`] is a complete, serialisable description of a run: rover, environment,
//! inputs and simulation settings. [`builtin`] gives the paper's test cases; any
//! scenario prints as TOML ([`to_toml`]) and reads back ([`from_toml`]) unchanged.
//! [`run`] executes one with either friction model; [`run_to_dir`] also writes
//! `timeseries.csv` and `summary.json`. [`columnar`] writes the time series and tables as
//! Parquet files.
//!
//! ```
//! use rover_scenarios::{builtin, from_toml, run, to_toml, Discard, FrictionKind};
//!
//! let mut scenario = builtin("straight-line").unwrap();
//! assert_eq!(from_toml(&to_toml(&scenario).unwrap(), "straight-line").unwrap(), scenario);
//! scenario.duration = 1.0;
//! let summary = run(&scenario, FrictionKind::Torque, &mut Discard).unwrap();
//! assert!(summary.completed && summary.final_state.u > 0.5);
//! ```

pub mod annotate;
mod build;
mod builtin;
pub mod columnar;
mod config;
mod controller;
mod error;
mod friction_kind;
pub mod fuzz;
mod input;
mod input_config;
pub mod interrupt;
pub mod monte_carlo;
mod motor_config;
pub mod output;
mod parse;
pub mod registry;
mod run;
pub mod series_file;
mod soil_config;
mod sweep_config;
mod sync_ahead;
mod terrain_config;
mod timeseries_csv;
mod tyre_config;
mod tyres;

use std::fs;
use std::path::Path;

pub use build::{FrictionKind, Prepared, prepare};
pub use builtin::{
    BUILTIN_NAMES, builtin, serpentine_2d, serpentine_3d, serpentine_mc, serpentine_waypoints, slope_sweep,
    straight_line,
};
pub use config::*;
pub use controller::{AutopilotController, ControlStatus, Controller, Progress};
pub use error::ScenarioError;
pub use input::VoltageSchedule;
pub use motor_config::MotorConfig;
pub use parse::{value_at, value_at_mut};
pub use run::{
    Discard, FinalState, MOVING_SPEED, RunObserver, RunSummary, TURNING_YAW_RATE, run, run_prepared, true_nav_state,
};
pub use series_file::Format;
pub use tyre_config::TyreConfig;
pub use tyres::{tyre_config_from_label, tyre_spec, tyre_spec_from_label};

/// Prints a scenario as a complete TOML file.
///
/// # Errors
/// [`ScenarioError::Parse`] if it cannot be represented (non-finite numbers).
pub fn to_toml(scenario: &Scenario) -> Result<String, ScenarioError> {
    toml::to_string(scenario)
        .map_err(|e| ScenarioError::Parse { source_name: scenario.name.clone(), message: e.to_string() })
}

/// Prints a scenario as a complete TOML file with a comment on every key (what `rover show`
/// prints and what the files under `scenarios/` hold).
///
/// # Errors
/// As [`to_toml`].
pub fn to_commented_toml(scenario: &Scenario) -> Result<String, ScenarioError> {
    to_toml(scenario).map(|text| annotate::annotate(&text))
}

/// Reads a scenario from TOML text; `source_name` names it in errors.
///
/// # Errors
/// [`ScenarioError::Parse`] with one line: the full key path of the value at fault (when
/// the error is about one), the parser's message, the nearest valid name for an unknown
/// key or variant, and the line and column: `rover.wheels[2].motor.resistance: invalid
/// type: string "x", expected f64 (line 105, column 14)`.
pub fn from_toml(text: &str, source_name: &str) -> Result<Scenario, ScenarioError> {
    parse::scenario(text).map_err(|message| ScenarioError::Parse { source_name: source_name.to_string(), message })
}

/// Whether `name_or_path` names a scenario file rather than a built-in scenario.
#[must_use]
pub fn is_file_name(name_or_path: &str) -> bool {
    name_or_path.ends_with(".toml") || Path::new(name_or_path).is_file()
}

/// A built-in name or a path to a TOML file.
///
/// # Errors
/// As [`builtin`] and [`from_toml`], and [`ScenarioError::Io`] for unreadable files.
pub fn load(name_or_path: &str) -> Result<Scenario, ScenarioError> {
    let path = Path::new(name_or_path);
    if is_file_name(name_or_path) {
        let text = fs::read_to_string(path).map_err(|e| ScenarioError::Parse {
            source_name: name_or_path.to_string(),
            message: format!("cannot read the file: {e}"),
        })?;
        from_toml(&text, name_or_path)
    } else {
        builtin(name_or_path)
    }
}

/// The name under which the results of `name_or_path` are written: a built-in's name, or a
/// scenario file's stem (`runs/my.toml` gives `my`), so that an edited copy of a built-in
/// does not land on the built-in's results.
#[must_use]
pub fn results_name(name_or_path: &str, scenario: &Scenario) -> String {
    if is_file_name(name_or_path) {
        Path::new(name_or_path)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| scenario.name.clone())
    } else {
        scenario.name.clone()
    }
}

/// `error` with the file and line of the value at fault, for a scenario read from the file
/// `name_or_path` (an out-of-range value found after reading; reading errors name their file
/// and line already). Other errors are returned unchanged.
#[must_use]
pub fn locate(error: ScenarioError, name_or_path: &str) -> ScenarioError {
    match error {
        ScenarioError::Invalid { ref path, .. } if is_file_name(name_or_path) => {
            let line = fs::read_to_string(name_or_path).ok().and_then(|text| parse::line_of(&text, path));
            ScenarioError::InFile { file: name_or_path.to_string(), line, source: Box::new(error) }
        }
        other => other,
    }
}

/// Makes sure `dir` can hold results before anything runs: creates it and writes and removes
/// a probe file in it.
///
/// # Errors
/// [`ScenarioError::OutputUnusable`] naming `dir` and the reason.
pub fn ensure_output_dir(dir: &Path) -> Result<(), ScenarioError> {
    let unusable = |reason: String| ScenarioError::OutputUnusable { path: dir.display().to_string(), reason };
    if let Some(file) = dir.ancestors().find(|a| a.is_file()) {
        return Err(unusable(format!("{} is a file, not a folder", file.display())));
    }
    fs::create_dir_all(dir).map_err(|e| unusable(e.to_string()))?;
    // A name of its own (`.rover-write-probe.XXXXXX`): shards of a study started at once in
    // one folder (a Slurm array) probe it together, and a shared name let one remove the
    // other's probe.
    let probe = tempfile::Builder::new()
        .prefix(".rover-write-probe.")
        .tempfile_in(dir)
        .map_err(|e| unusable(format!("cannot write in it: {e}")))?;
    probe.close().map_err(|e| unusable(format!("cannot remove a file in it: {e}")))
}

/// Whether `scenario` is a study: a `[monte_carlo]` table or a grid of `[[sweep.axis]]`
/// entries (the slope sweep among them), run by [`monte_carlo::Study`] rather than as one run.
#[must_use]
pub fn is_study(scenario: &Scenario) -> bool {
    scenario.monte_carlo.is_some() || scenario.sweep.is_some()
}

/// Validates `scenario` for `kind` completely (every point of a study's grid too) without
/// running it.
///
/// # Errors
/// The first input error.
pub fn validate(scenario: &Scenario, kind: FrictionKind) -> Result<(), ScenarioError> {
    // A study replaces fields at each point; the scenario's own are checked all the same.
    prepare(scenario, kind)?;
    if is_study(scenario) {
        // Every field's range (every grid point); each sample is built before its study runs.
        return monte_carlo::Study::new(scenario, kind).map(|_| ());
    }
    Ok(())
}

/// Runs `scenario` with `kind` and writes `dir/timeseries.csv` and `dir/summary.json`.
/// Input is validated before anything is created. A study (a `[monte_carlo]` table or a
/// `[sweep]`) runs with [`monte_carlo::files::run_study`] instead.
///
/// # Errors
/// Input errors (nothing written) and I/O errors.
pub fn run_to_dir(scenario: &Scenario, kind: FrictionKind, dir: &Path) -> Result<RunOutcome, ScenarioError> {
    run_to_dir_with(scenario, kind, dir, false)
}

/// As [`run_to_dir`]; with `resume`, a run whose `summary.json` an interrupted command left
/// in `dir` is kept and read back instead of run again.
///
/// # Errors
/// As [`run_to_dir`].
pub fn run_to_dir_with(
    scenario: &Scenario,
    kind: FrictionKind,
    dir: &Path,
    resume: bool,
) -> Result<RunOutcome, ScenarioError> {
    run_to_dir_as(scenario, kind, dir, resume, Format::Csv)
}

/// As [`run_to_dir_with`], writing the time series in `format` (for [`Format::Parquet`],
/// `timeseries.parquet`).
///
/// # Errors
/// As [`run_to_dir`].
pub fn run_to_dir_as(
    scenario: &Scenario,
    kind: FrictionKind,
    dir: &Path,
    resume: bool,
    format: Format,
) -> Result<RunOutcome, ScenarioError> {
    if is_study(scenario) {
        return Err(ScenarioError::Invalid {
            path: if scenario.monte_carlo.is_some() { "monte_carlo" } else { "sweep.axis" }.into(),
            message: "a study (Monte Carlo or grid) runs with monte_carlo::run_study (rover run FILE), not as one run"
                .into(),
        });
    }
    if resume && let Some(summary) = output::finished_run(&dir.join("summary.json")) {
        return Ok(RunOutcome::Kept(Box::new(summary)));
    }
    run_prepared_to_dir_as(scenario, kind, prepare(scenario, kind)?, dir, format, &mut Discard)
        .map(|s| RunOutcome::Single(Box::new(s)))
}

/// Feeds a run to two observers.
struct Tee<'a>(series_file::SeriesFile, &'a mut dyn RunObserver);

impl RunObserver for Tee<'_> {
    fn start(&mut self, layout: &output::RowLayout) -> Result<(), ScenarioError> {
        self.0.start(layout)?;
        self.1.start(layout)
    }

    fn record(&mut self, snapshot: &rover_sim::Snapshot) -> Result<(), ScenarioError> {
        self.0.record(snapshot)?;
        self.1.record(snapshot)
    }
}

/// What [`run_to_dir`] produced.
#[derive(Debug, Clone, PartialEq)]
pub enum RunOutcome {
    /// One run.
    Single(Box<RunSummary>),
    /// One run that an earlier, interrupted command had finished, kept (`resume`).
    Kept(Box<RunSummary>),
}

impl RunOutcome {
    /// The run's summary.
    #[must_use]
    pub fn summary(&self) -> &RunSummary {
        match self {
            Self::Single(s) | Self::Kept(s) => s,
        }
    }
}

/// As [`run_to_dir`], also feeding every control instant to
/// `observer` (for example to keep series in memory for figures).
///
/// # Errors
/// Input errors (nothing written) and I/O errors.
pub fn run_observed_to_dir(
    scenario: &Scenario,
    kind: FrictionKind,
    dir: &Path,
    observer: &mut dyn RunObserver,
) -> Result<RunSummary, ScenarioError> {
    run_prepared_to_dir(scenario, kind, prepare(scenario, kind)?, dir, observer)
}

/// As [`run_observed_to_dir`] for a scenario already built by [`prepare`], perhaps with a
/// [`Controller`] of the caller's in place of the scenario's input: the same files and
/// summary as any run.
///
/// # Errors
/// I/O errors, and as [`run_prepared`].
pub fn run_prepared_to_dir(
    scenario: &Scenario,
    kind: FrictionKind,
    prepared: Prepared,
    dir: &Path,
    observer: &mut dyn RunObserver,
) -> Result<RunSummary, ScenarioError> {
    run_prepared_to_dir_as(scenario, kind, prepared, dir, Format::Csv, observer)
}

/// As [`run_prepared_to_dir`], with the time series in `format`.
///
/// # Errors
/// As [`run_prepared_to_dir`].
pub fn run_prepared_to_dir_as(
    scenario: &Scenario,
    kind: FrictionKind,
    prepared: Prepared,
    dir: &Path,
    format: Format,
    observer: &mut dyn RunObserver,
) -> Result<RunSummary, ScenarioError> {
    fs::create_dir_all(dir).map_err(|e| output::io_error(dir, e))?;
    let writer = series_file::SeriesFile::create(&dir.join(format.timeseries_name()), format, scenario, kind)?;
    let mut both = Tee(writer, observer);
    let summary = run::run_prepared(scenario, kind, prepared, &mut both)?;
    let Tee(writer, _) = both;
    writer.finish()?;
    output::write_summary(&dir.join("summary.json"), &summary)?;
    Ok(summary)
}
