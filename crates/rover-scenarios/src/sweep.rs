//! Parameter sweeps: a scenario run once per slope angle, with one summary per run and
//! a table of the whole study.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::build::invalid;
use crate::columnar::{self, Column, ColumnData};
use crate::config::{Scenario, SweepConfig, TerrainConfig};
use crate::output::{io_error, push_number, write_summary, write_text};
use crate::run::{Discard, RunSummary, run_prepared};
use crate::{FrictionKind, ScenarioError};

/// One column of the sweep table: its name and how a row (slope, summary) gives its value, the
/// one description of the table for `sweep.csv` ([`write_table`]) and `sweep.parquet`
/// ([`write_table_parquet`]).
pub(crate) struct SweepColumn {
    pub(crate) name: &'static str,
    value: Value,
}

/// A column's type, with the value of a row.
enum Value {
    /// A number (`DOUBLE`).
    Number(fn(f64, &RunSummary) -> f64),
    /// A count (`INT64`).
    Count(fn(&RunSummary) -> u64),
    /// A flag (`BOOLEAN`).
    Flag(fn(&RunSummary) -> bool),
    /// Text (UTF-8), quoted in the CSV file.
    Text(fn(&RunSummary) -> &str),
}

/// The columns of every sweep, in order.
const COLUMNS: [SweepColumn; 12] = [
    SweepColumn { name: "slope_deg", value: Value::Number(|slope, _| slope) },
    SweepColumn { name: "completed", value: Value::Flag(|s| s.completed) },
    SweepColumn { name: "time_s", value: Value::Number(|_, s| s.sim_time_s) },
    SweepColumn { name: "waypoints_reached", value: Value::Count(|s| s.waypoints_reached as u64) },
    SweepColumn { name: "waypoints_total", value: Value::Count(|s| s.waypoints_total as u64) },
    SweepColumn { name: "max_cross_track_m", value: Value::Number(|_, s| s.max_cross_track_m) },
    SweepColumn { name: "max_sideslip_deg", value: Value::Number(|_, s| s.max_sideslip_deg) },
    SweepColumn { name: "mean_slip_turning", value: Value::Number(|_, s| s.mean_slip_turning) },
    SweepColumn { name: "mean_slip_straight", value: Value::Number(|_, s| s.mean_slip_straight) },
    SweepColumn { name: "supply_energy_j", value: Value::Number(|_, s| s.supply_energy_j) },
    SweepColumn { name: "load_unconverged_steps", value: Value::Count(|s| s.load_unconverged_steps) },
    SweepColumn { name: "failure", value: Value::Text(|s| s.failure.as_deref().unwrap_or("")) },
];

/// The columns a sweep of the soil model adds, before `failure` (a table has them only when
/// every run has its soil block, so the fallbacks are never read).
const SOIL_COLUMNS: [SweepColumn; 2] = [
    SweepColumn {
        name: "max_sinkage_m",
        value: Value::Number(|_, s| s.soil.as_ref().map_or(f64::NAN, |x| x.max_sinkage_m)),
    },
    SweepColumn { name: "immobilised", value: Value::Flag(|s| s.soil.as_ref().is_some_and(|x| x.immobilised)) },
];

/// Columns of `sweep.csv`.
pub const SWEEP_COLUMNS: [&str; 12] = names(&COLUMNS);

/// Columns a sweep of the soil model adds, before `failure`.
pub const SOIL_SWEEP_COLUMNS: [&str; 2] = names(&SOIL_COLUMNS);

/// The names of `columns`, in order (for the public constants above).
const fn names<const N: usize>(columns: &[SweepColumn; N]) -> [&'static str; N] {
    let mut out = [""; N];
    let mut i = 0;
    while i < N {
        out[i] = columns[i].name;
        i += 1;
    }
    out
}

/// The columns of the table of `rows`: those of [`COLUMNS`], with [`SOIL_COLUMNS`] before
/// `failure` if every run is one of the soil model.
fn table_columns(rows: &[(f64, RunSummary)]) -> Vec<&'static SweepColumn> {
    let soil = !rows.is_empty() && rows.iter().all(|(_, s)| s.soil.is_some());
    std::iter::once(&COLUMNS[0]).chain(summary_columns(soil)).collect()
}

/// The columns of a run's summary in a table of runs (all of [`COLUMNS`] but the slope), with
/// [`SOIL_COLUMNS`] before `failure` if `soil`: also the columns of a study's `samples.csv`.
pub(crate) fn summary_columns(soil: bool) -> Vec<&'static SweepColumn> {
    let (before, failure) = COLUMNS[1..].split_at(COLUMNS.len() - 2);
    let soil_columns = if soil { &SOIL_COLUMNS[..] } else { &[] };
    before.iter().chain(soil_columns).chain(failure).collect()
}

/// Appends `column`'s CSV field for a run (at `slope`, where the column is the slope).
pub(crate) fn push_field(text: &mut String, column: &SweepColumn, slope: f64, s: &RunSummary) {
    match column.value {
        Value::Number(value) => push_number(text, value(slope, s)),
        Value::Count(value) => {
            let _ = write!(text, "{}", value(s));
        }
        Value::Flag(value) => {
            let _ = write!(text, "{}", value(s));
        }
        // Quoted CSV fields.
        Value::Text(value) => {
            let _ = write!(text, "\"{}\"", value(s).replace('"', "\"\""));
        }
    }
}

/// `column` of the runs `rows` (slope, summary), typed for Parquet.
pub(crate) fn column_data<'a>(column: &SweepColumn, rows: impl Iterator<Item = (f64, &'a RunSummary)>) -> ColumnData {
    match column.value {
        Value::Number(value) => ColumnData::F64(rows.map(|(slope, s)| value(slope, s)).collect()),
        Value::Count(value) => {
            ColumnData::I64(rows.map(|(_, s)| i64::try_from(value(s)).unwrap_or(i64::MAX)).collect())
        }
        Value::Flag(value) => ColumnData::Bool(rows.map(|(_, s)| value(s)).collect()),
        Value::Text(value) => ColumnData::Text(rows.map(|(_, s)| value(s).to_string()).collect()),
    }
}

/// The slope angles of a sweep (deg), validated.
///
/// # Errors
/// [`ScenarioError::Invalid`] naming the `sweep.*` field.
pub fn slopes(sweep: &SweepConfig) -> Result<Vec<f64>, ScenarioError> {
    let Some(sweep) = sweep.as_slope() else {
        return Err(ScenarioError::Invalid {
            path: "sweep".into(),
            message:
                "a grid of [[sweep.axis]] entries, not a slope sweep: it runs as a study (monte_carlo::Study::grid)"
                    .into(),
        });
    };
    let inside = |v: f64| v.is_finite() && v.abs() < 90.0;
    if !inside(sweep.from_deg) {
        return Err(invalid("sweep.from_deg", "must be finite and strictly between -90 and 90", sweep.from_deg));
    }
    if !(inside(sweep.to_deg) && sweep.to_deg >= sweep.from_deg) {
        return Err(invalid("sweep.to_deg", "must be at least sweep.from_deg and strictly below 90", sweep.to_deg));
    }
    if !(sweep.step_deg.is_finite() && sweep.step_deg > 0.0) {
        return Err(invalid("sweep.step_deg", "must be finite and greater than 0", sweep.step_deg));
    }
    if !sweep.uphill_deg.is_finite() {
        return Err(invalid("sweep.uphill_deg", "must be finite", sweep.uphill_deg));
    }
    let count = ((sweep.to_deg - sweep.from_deg) / sweep.step_deg + 1e-9).floor() as usize + 1;
    if count > 10_000 {
        return Err(invalid("sweep.step_deg", "must give at most 10 000 runs", sweep.step_deg));
    }
    // Angles from the index, so that 0.1-degree steps do not accumulate rounding.
    Ok((0..count).map(|k| sweep.from_deg + k as f64 * sweep.step_deg).collect())
}

/// The scenario of one sweep point: the same scenario on an inclined plane at `slope_deg`.
#[must_use]
pub fn at_slope(scenario: &Scenario, sweep: &SweepConfig, slope_deg: f64) -> Scenario {
    let mut variant = scenario.clone();
    variant.sweep = None;
    // A grid has no slope range: the scenario's own terrain's direction, else north.
    let uphill_deg = match (sweep.as_slope(), &scenario.environment.terrain) {
        (Some(slope), _) => slope.uphill_deg,
        (None, TerrainConfig::InclinedPlane { uphill_deg, .. }) => *uphill_deg,
        (None, _) => 0.0,
    };
    variant.environment.terrain = TerrainConfig::InclinedPlane { slope_deg, uphill_deg };
    variant
}

/// Where the summary of the run at `slope_deg` goes.
#[must_use]
pub fn summary_path(dir: &Path, slope_deg: f64) -> PathBuf {
    dir.join("runs").join(format!("slope_{slope_deg:+07.2}.json"))
}

/// Runs every point of the sweep with `kind`, writing `dir/runs/slope_*.json` as each run
/// finishes and `dir/sweep.csv` at the end. Everything is validated before anything runs.
///
/// # Errors
/// Input errors (nothing written) and I/O errors.
pub fn run_sweep(scenario: &Scenario, kind: FrictionKind, dir: &Path) -> Result<Vec<(f64, RunSummary)>, ScenarioError> {
    run_sweep_with(scenario, kind, dir, false, &|_| {})
}

/// As [`run_sweep`], calling `done(slope_deg)` as each run finishes. The points run in
/// parallel on all cores, each core taking the next from a queue, steepest first: the
/// steeper a slope, the longer its run, so the last runs to finish are the short ones
/// and the cores finish together (1.97 x on 2 cores instead of 1.74 x with halves split
/// in slope order). Each run is independent and deterministic, and the table is sorted
/// by slope, so the results do not depend on the number of threads.
///
/// With `resume`, a point whose summary `runs/slope_*.json` is already there (a finished
/// run of an interrupted sweep) is read back instead of run again; the table is then the
/// same as an uninterrupted sweep's.
///
/// # Errors
/// Input errors (nothing written) and I/O errors.
pub fn run_sweep_with(
    scenario: &Scenario,
    kind: FrictionKind,
    dir: &Path,
    resume: bool,
    done: &(dyn Fn(f64) + Sync),
) -> Result<Vec<(f64, RunSummary)>, ScenarioError> {
    let sweep = scenario.sweep.as_ref().ok_or_else(|| ScenarioError::Invalid {
        path: "sweep".into(),
        message: "the scenario has no [sweep] section".into(),
    })?;
    let angles = slopes(sweep)?;
    // The scenario itself (its own terrain too, which the points replace), then every point,
    // built (and so validated) before anything is written; the runs use these.
    crate::prepare(scenario, kind)?;
    let points = angles
        .iter()
        .map(|&slope| {
            let variant = at_slope(scenario, sweep, slope);
            let prepared = crate::prepare(&variant, kind)?;
            Ok((slope, variant, prepared))
        })
        .collect::<Result<Vec<_>, ScenarioError>>()?;
    std::fs::create_dir_all(dir.join("runs")).map_err(|e| io_error(dir, e))?;
    let mut rows = points
        .into_iter()
        .rev()
        .par_bridge()
        .map(|(slope, variant, prepared)| {
            let path = summary_path(dir, slope);
            if resume && let Some(summary) = crate::output::finished_run(&path) {
                done(slope);
                return Ok((slope, summary));
            }
            let summary = run_prepared(&variant, kind, prepared, &mut Discard)?;
            write_summary(&path, &summary)?;
            done(slope);
            Ok((slope, summary))
        })
        .collect::<Result<Vec<_>, ScenarioError>>()?;
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    write_table(&dir.join("sweep.csv"), &rows)?;
    Ok(rows)
}

/// Writes the sweep table atomically.
///
/// # Errors
/// [`ScenarioError::Io`].
pub fn write_table(path: &Path, rows: &[(f64, RunSummary)]) -> Result<(), ScenarioError> {
    let columns = table_columns(rows);
    let header: Vec<&str> = columns.iter().map(|c| c.name).collect();
    let mut text = header.join(",");
    text.push('\n');
    for (slope, s) in rows {
        for (index, column) in columns.iter().enumerate() {
            if index > 0 {
                text.push(',');
            }
            push_field(&mut text, column, *slope, s);
        }
        text.push('\n');
    }
    write_text(path, &text)
}

/// Writes the sweep table as Parquet (`sweep.parquet`), atomically, with the columns of
/// `sweep.csv` ([`write_table`]) typed: numbers `DOUBLE`, counts `INT64`, `completed` and
/// `immobilised` `BOOLEAN`, `failure` UTF-8 text (empty if the run completed); `metadata` is
/// the file's key-value metadata (see [`columnar::write_table`]).
///
/// # Errors
/// [`ScenarioError::Io`].
pub fn write_table_parquet(
    path: &Path,
    rows: &[(f64, RunSummary)],
    metadata: &[(String, String)],
) -> Result<(), ScenarioError> {
    let columns: Vec<Column> = table_columns(rows)
        .into_iter()
        .map(|column| Column {
            name: column.name.to_string(),
            data: column_data(column, rows.iter().map(|(slope, s)| (*slope, s))),
        })
        .collect();
    columnar::write_table(path, &columns, metadata)
}
