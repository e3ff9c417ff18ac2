//! The columns of a run's summary in a study's table of runs (`samples.csv`, a grid's
//! `sweep.csv`, and their Parquet copies): one description of each column, its name and how
//! a summary gives its value, for both formats.

use std::fmt::Write as _;

use crate::columnar::ColumnData;
use crate::output::push_number;
use crate::run::RunSummary;

/// One column of the table: its name and how a run's summary gives its value.
pub(crate) struct SummaryColumn {
    pub(crate) name: &'static str,
    value: Value,
}

/// A column's type, with the value of a run.
enum Value {
    /// A number (`DOUBLE`).
    Number(fn(&RunSummary) -> f64),
    /// A count (`INT64`).
    Count(fn(&RunSummary) -> u64),
    /// A flag (`BOOLEAN`).
    Flag(fn(&RunSummary) -> bool),
    /// Text (UTF-8), quoted in the CSV file.
    Text(fn(&RunSummary) -> &str),
}

/// The columns of every table, in order.
const COLUMNS: [SummaryColumn; 11] = [
    SummaryColumn { name: "completed", value: Value::Flag(|s| s.completed) },
    SummaryColumn { name: "time_s", value: Value::Number(|s| s.sim_time_s) },
    SummaryColumn { name: "waypoints_reached", value: Value::Count(|s| s.waypoints_reached as u64) },
    SummaryColumn { name: "waypoints_total", value: Value::Count(|s| s.waypoints_total as u64) },
    SummaryColumn { name: "max_cross_track_m", value: Value::Number(|s| s.max_cross_track_m) },
    SummaryColumn { name: "max_sideslip_deg", value: Value::Number(|s| s.max_sideslip_deg) },
    SummaryColumn { name: "mean_slip_turning", value: Value::Number(|s| s.mean_slip_turning) },
    SummaryColumn { name: "mean_slip_straight", value: Value::Number(|s| s.mean_slip_straight) },
    SummaryColumn { name: "supply_energy_j", value: Value::Number(|s| s.supply_energy_j) },
    SummaryColumn { name: "load_unconverged_steps", value: Value::Count(|s| s.load_unconverged_steps) },
    SummaryColumn { name: "failure", value: Value::Text(|s| s.failure.as_deref().unwrap_or("")) },
];

/// The columns a table of the soil model's runs adds, before `failure` (a table has them
/// only when every run has its soil block, so the fallbacks are never read).
const SOIL_COLUMNS: [SummaryColumn; 2] = [
    SummaryColumn {
        name: "max_sinkage_m",
        value: Value::Number(|s| s.soil.as_ref().map_or(f64::NAN, |x| x.max_sinkage_m)),
    },
    SummaryColumn { name: "immobilised", value: Value::Flag(|s| s.soil.as_ref().is_some_and(|x| x.immobilised)) },
];

/// The summary columns of a table of runs, after the run's index and varied fields.
pub const SUMMARY_COLUMNS: [&str; 11] = names(&COLUMNS);

/// The columns a table of the soil model's runs adds, before `failure`.
pub const SOIL_SUMMARY_COLUMNS: [&str; 2] = names(&SOIL_COLUMNS);

/// The names of `columns`, in order (for the public constants above).
const fn names<const N: usize>(columns: &[SummaryColumn; N]) -> [&'static str; N] {
    let mut out = [""; N];
    let mut i = 0;
    while i < N {
        out[i] = columns[i].name;
        i += 1;
    }
    out
}

/// The summary columns of a table of runs: [`COLUMNS`], with [`SOIL_COLUMNS`] before
/// `failure` if `soil`.
pub(crate) fn summary_columns(soil: bool) -> Vec<&'static SummaryColumn> {
    let (before, failure) = COLUMNS.split_at(COLUMNS.len() - 1);
    let soil_columns = if soil { &SOIL_COLUMNS[..] } else { &[] };
    before.iter().chain(soil_columns).chain(failure).collect()
}

/// Appends `column`'s CSV field for the run `s`.
pub(crate) fn push_field(text: &mut String, column: &SummaryColumn, s: &RunSummary) {
    match column.value {
        Value::Number(value) => push_number(text, value(s)),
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

/// `column` of the runs `summaries`, typed for Parquet.
pub(crate) fn column_data<'a>(column: &SummaryColumn, summaries: impl Iterator<Item = &'a RunSummary>) -> ColumnData {
    match column.value {
        Value::Number(value) => ColumnData::F64(summaries.map(value).collect()),
        Value::Count(value) => {
            ColumnData::I64(summaries.map(|s| i64::try_from(value(s)).unwrap_or(i64::MAX)).collect())
        }
        Value::Flag(value) => ColumnData::Bool(summaries.map(value).collect()),
        Value::Text(value) => ColumnData::Text(summaries.map(|s| value(s).to_string()).collect()),
    }
}
