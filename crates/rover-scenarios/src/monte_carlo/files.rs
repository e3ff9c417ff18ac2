//! Running a study and its files: `samples.csv` (one row per run) and `aggregate.json` in
//! the result folder; with a shard, `parts/part-K-of-N.json` instead, which `rover merge`
//! turns into exactly the files of the unsharded run. Every run's row goes to a journal
//! as it finishes, so that `--resume` continues an interrupted study (or shard) where it
//! stopped. Formats: `docs/monte-carlo.md`.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::fs;
use std::io::{BufRead, BufReader, Write as _};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::aggregate::{Aggregate, aggregate};
use super::columns::{SummaryColumn, column_data, push_field, summary_columns};
use super::shard::Shard;
use super::{SampleRow, Study, matrix_name};
use crate::columnar::{self, Column, ColumnData, scenario_metadata};
use crate::output::{io_error, push_number, write_json, write_text};
use crate::run::Discard;
use crate::series_file::{Format, SeriesFile};
use crate::{FrictionKind, ScenarioError};

pub use super::columns::{SOIL_SUMMARY_COLUMNS, SUMMARY_COLUMNS};

/// The `format` of part files.
pub const PART_FORMAT: &str = "rover-monte-carlo-part/1";

/// A shard's results (`parts/part-K-of-N.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Part {
    /// [`PART_FORMAT`].
    pub format: String,
    /// The study's hash ([`Study::hash`]).
    pub scenario_hash: String,
    /// Friction model.
    pub friction: String,
    /// Runs of the whole study.
    pub runs: usize,
    /// This shard, from 1.
    pub shard: usize,
    /// Number of shards.
    pub shards: usize,
    /// The scenario file, canonical (from which `rover merge` plans the study again).
    pub scenario_toml: String,
    /// This shard's rows, by sample.
    pub rows: Vec<SampleRow>,
}

/// How to run a study.
pub struct StudyOptions<'a> {
    /// Only this shard's samples (and a part file instead of the results).
    pub shard: Option<Shard>,
    /// Keep the rows a journal holds from an interrupted run and run only the rest.
    pub resume: bool,
    /// Write each run's time series to `timeseries/sample_NNNNNN.csv` (`.parquet`).
    pub timeseries: bool,
    /// The format of the time series, and whether the table of runs gets a Parquet copy.
    pub format: Format,
    /// Called with each sample as it finishes.
    pub done: &'a (dyn Fn(usize) + Sync),
}

/// What [`run_study`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub enum StudyOutcome {
    /// The whole study: `samples.csv` and `aggregate.json`, and the rows.
    Complete {
        /// Every run, by sample.
        rows: Vec<SampleRow>,
        /// The aggregate.
        aggregate: Box<Aggregate>,
    },
    /// A shard's part file.
    Part {
        /// Its path.
        path: PathBuf,
        /// Its rows.
        rows: Vec<SampleRow>,
    },
}

/// Runs `study` (or its shard) into `dir`. Every sample's scenario is built, and so checked,
/// before anything runs.
///
/// # Errors
/// Input errors (nothing written), I/O errors and run errors; an interruption leaves the
/// journal of the finished runs for `resume`.
pub fn run_study(study: &Study, dir: &Path, options: &StudyOptions<'_>) -> Result<StudyOutcome, ScenarioError> {
    let samples: Vec<usize> = match options.shard {
        Some(shard) => shard.samples(study.runs()).collect(),
        None => (0..study.runs()).collect(),
    };
    samples.par_iter().try_for_each(|&sample| study.scenario(sample).map(|_| ()))?;
    let folder = match options.shard {
        Some(_) => dir.join("parts"),
        None => dir.to_path_buf(),
    };
    fs::create_dir_all(&folder).map_err(|e| io_error(&folder, e))?;
    if options.timeseries {
        fs::create_dir_all(dir.join("timeseries")).map_err(|e| io_error(dir, e))?;
    }
    let journal_path = journal_path(dir, options.shard);
    let mut kept = if options.resume { read_journal(&journal_path, study.hash()) } else { BTreeMap::new() };
    kept.retain(|sample, _| samples.binary_search(sample).is_ok());
    let journal = Mutex::new(Journal::open(&journal_path, study.hash(), &kept)?);
    let todo: Vec<usize> = samples.iter().copied().filter(|s| !kept.contains_key(s)).collect();
    for &sample in kept.keys() {
        (options.done)(sample);
    }
    let fresh = todo
        .par_iter()
        .map(|&sample| {
            let prepared = study.prepare(sample)?;
            let row = if options.timeseries {
                let name = format!("sample_{sample:06}.{}", options.format.extension());
                let path = dir.join("timeseries").join(name);
                let mut writer = SeriesFile::create(&path, options.format, &prepared.scenario, study.kind())?;
                let row = prepared.run(&mut writer)?;
                writer.finish()?;
                row
            } else {
                prepared.run(&mut Discard)?
            };
            journal.lock().map_err(|_| poisoned(&journal_path))?.append(&row)?;
            (options.done)(sample);
            Ok(row)
        })
        .collect::<Result<Vec<_>, ScenarioError>>()?;
    drop(journal);
    let mut rows: Vec<SampleRow> = kept.into_values().chain(fresh).collect();
    rows.sort_by_key(|r| r.sample);
    let outcome = match options.shard {
        Some(shard) => {
            let path = folder.join(shard.file_name());
            let part = Part {
                format: PART_FORMAT.into(),
                scenario_hash: study.hash().into(),
                friction: study.kind().name().into(),
                runs: study.runs(),
                shard: shard.index,
                shards: shard.count,
                scenario_toml: study.scenario_toml().into(),
                rows,
            };
            write_json(&path, &part)?;
            StudyOutcome::Part { path, rows: part.rows }
        }
        None => {
            let aggregate = write_results(dir, study, &rows, options.format)?;
            StudyOutcome::Complete { rows, aggregate: Box::new(aggregate) }
        }
    };
    // Results are in place: the journal has done its job.
    let _ = fs::remove_file(&journal_path);
    Ok(outcome)
}

/// Where the journal of the study (or shard) in `dir` is.
#[must_use]
pub fn journal_path(dir: &Path, shard: Option<Shard>) -> PathBuf {
    match shard {
        Some(shard) => dir.join("parts").join(format!(".{}.journal", shard.file_name())),
        None => dir.join(".samples.journal"),
    }
}

/// The finished runs of `study` the journal in `dir` holds (after an interruption).
#[must_use]
pub fn journal_rows(study: &Study, dir: &Path, shard: Option<Shard>) -> usize {
    read_journal(&journal_path(dir, shard), study.hash()).len()
}

/// Writes `samples.csv` (a grid's `sweep.csv`; with [`Format::Parquet`] also its `.parquet`)
/// and `aggregate.json` of the complete study into `dir`.
///
/// # Errors
/// [`ScenarioError::Io`].
pub fn write_results(
    dir: &Path,
    study: &Study,
    rows: &[SampleRow],
    format: Format,
) -> Result<Aggregate, ScenarioError> {
    fs::create_dir_all(dir).map_err(|e| io_error(dir, e))?;
    let aggregate = aggregate(study, rows);
    write_text(&dir.join(study.table_name()), &samples_csv(study, rows))?;
    if format == Format::Parquet {
        let path = dir.join(study.table_name()).with_extension(Format::Parquet.extension());
        write_samples_parquet(&path, study, rows)?;
    }
    write_json(&dir.join("aggregate.json"), &aggregate)?;
    Ok(aggregate)
}

/// The text of `samples.csv` (a grid's `sweep.csv`): the run's index (`sample`, a grid's
/// `point`), its matrix (Sobol designs), the varied fields' values (a column each, named by
/// its key path), then the summary columns ([`SUMMARY_COLUMNS`], with
/// [`SOIL_SUMMARY_COLUMNS`] before `failure` when every run is of the soil model).
#[must_use]
pub fn samples_csv(study: &Study, rows: &[SampleRow]) -> String {
    let layout = TableLayout::of(study, rows);
    let mut header: Vec<String> = vec![layout.index.into()];
    if layout.sobol {
        header.push("matrix".into());
    }
    header.extend(study.labels().iter().map(|l| csv_field(l)));
    header.extend(layout.columns.iter().map(|c| c.name.to_string()));
    let mut text = header.join(",");
    text.push('\n');
    for r in rows {
        let _ = write!(text, "{},", r.sample);
        if layout.sobol {
            let _ = write!(text, "{},", matrix_name(&study.role(r.sample)));
        }
        for &value in &r.values {
            push_number(&mut text, value);
            text.push(',');
        }
        for (index, column) in layout.columns.iter().enumerate() {
            if index > 0 {
                text.push(',');
            }
            push_field(&mut text, column, &r.summary);
        }
        text.push('\n');
    }
    text
}

/// Writes the table of runs as Parquet (`samples.parquet`, a grid's `sweep.parquet`): the
/// columns of [`samples_csv`], typed (the index `INT64`, the matrix text, the values and
/// numbers `DOUBLE`, counts `INT64`, `completed` and `immobilised` `BOOLEAN`, `failure`
/// UTF-8 text, empty if the run completed), with the scenario and its hash as metadata.
///
/// # Errors
/// [`ScenarioError::Io`].
pub fn write_samples_parquet(path: &Path, study: &Study, rows: &[SampleRow]) -> Result<(), ScenarioError> {
    let layout = TableLayout::of(study, rows);
    let mut out = vec![Column {
        name: layout.index.into(),
        data: ColumnData::I64(rows.iter().map(|r| i64::try_from(r.sample).unwrap_or(i64::MAX)).collect()),
    }];
    if layout.sobol {
        out.push(Column {
            name: "matrix".into(),
            data: ColumnData::Text(rows.iter().map(|r| matrix_name(&study.role(r.sample))).collect()),
        });
    }
    for (j, label) in study.labels().into_iter().enumerate() {
        out.push(Column { name: label.into(), data: ColumnData::F64(rows.iter().map(|r| r.values[j]).collect()) });
    }
    for column in layout.columns {
        out.push(Column { name: column.name.to_string(), data: column_data(column, rows.iter().map(|r| &r.summary)) });
    }
    columnar::write_table(path, &out, &scenario_metadata(study.scenario_toml(), study.kind()))
}

/// The shape of the table of runs, for `samples.csv` and `samples.parquet`: the index
/// column's name, whether a `matrix` column follows, then (after the varied fields) the
/// summary columns.
struct TableLayout {
    index: &'static str,
    sobol: bool,
    columns: Vec<&'static SummaryColumn>,
}

impl TableLayout {
    fn of(study: &Study, rows: &[SampleRow]) -> Self {
        let soil = !rows.is_empty() && rows.iter().all(|r| r.summary.soil.is_some());
        Self {
            index: if study.is_grid() { "point" } else { "sample" },
            sobol: study.sampling() == Some(super::Sampling::Sobol),
            columns: summary_columns(soil),
        }
    }
}

/// A CSV field, quoted when it holds a comma, a quote or a line break.
fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n']) { format!("\"{}\"", text.replace('"', "\"\"")) } else { text.to_string() }
}

/// Reads the part files and plans their study again: every part must be of one study (the
/// same hash), no sample may come twice, and together they must hold every sample.
///
/// # Errors
/// [`ScenarioError::Invalid`] naming the part file, or the missing samples.
pub fn merge(parts: &[PathBuf]) -> Result<(Study, Vec<SampleRow>), ScenarioError> {
    let refuse = |path: &Path, message: String| ScenarioError::Invalid { path: path.display().to_string(), message };
    if parts.is_empty() {
        return Err(ScenarioError::Invalid { path: "PART".into(), message: "give at least one part file".into() });
    }
    let mut first: Option<(PathBuf, Part)> = None;
    let mut owner: BTreeMap<usize, PathBuf> = BTreeMap::new();
    let mut rows = Vec::new();
    for path in parts {
        let text = fs::read_to_string(path).map_err(|e| refuse(path, format!("cannot read the part file: {e}")))?;
        let mut part: Part = serde_json::from_str(&text)
            .map_err(|e| refuse(path, format!("not a part file of `rover run --shard` ({e})")))?;
        if part.format != PART_FORMAT {
            return Err(refuse(path, format!("format `{}`, expected `{PART_FORMAT}`", part.format)));
        }
        if let Some((first_path, first)) = &first
            && (first.scenario_hash != part.scenario_hash || first.runs != part.runs)
        {
            return Err(refuse(
                path,
                format!(
                    "a part of another study (scenario hash {}…) than {} ({}…): only parts of one scenario, friction model and [monte_carlo] table merge",
                    &part.scenario_hash[..12.min(part.scenario_hash.len())],
                    first_path.display(),
                    &first.scenario_hash[..12.min(first.scenario_hash.len())]
                ),
            ));
        }
        for row in &part.rows {
            if row.sample >= part.runs {
                return Err(refuse(path, format!("sample {} is beyond the study's {} runs", row.sample, part.runs)));
            }
            if let Some(other) = owner.insert(row.sample, path.clone()) {
                return Err(refuse(
                    path,
                    format!("sample {} is also in {}: a part given twice?", row.sample, other.display()),
                ));
            }
        }
        rows.append(&mut part.rows);
        if first.is_none() {
            first = Some((path.clone(), part));
        }
    }
    let Some((first_path, first)) = first else { unreachable!("parts is not empty") };
    let missing: Vec<usize> = (0..first.runs).filter(|s| !owner.contains_key(s)).collect();
    if !missing.is_empty() {
        let shown: Vec<String> = missing.iter().take(10).map(ToString::to_string).collect();
        return Err(ScenarioError::Invalid {
            path: "PART".into(),
            message: format!(
                "the parts miss {} of {} samples: {}{} (a shard not run or not finished? run it with --shard K/N, --resume continues it)",
                missing.len(),
                first.runs,
                shown.join(", "),
                if missing.len() > 10 { ", ..." } else { "" }
            ),
        });
    }
    let scenario = crate::from_toml(&first.scenario_toml, &first_path.display().to_string())?;
    let kind = FrictionKind::from_name(&first.friction).ok_or_else(|| {
        refuse(&first_path, format!("friction model `{}` is not known to this program", first.friction))
    })?;
    let study = Study::new(&scenario, kind)?;
    if study.hash() != first.scenario_hash {
        return Err(refuse(&first_path, "its scenario does not give its hash (edited by hand?)".into()));
    }
    rows.sort_by_key(|r| r.sample);
    Ok((study, rows))
}

/// Appends each finished row as a line of JSON; the first line holds the study's hash.
struct Journal {
    path: PathBuf,
    file: fs::File,
}

impl Journal {
    /// Starts the journal again with `kept`'s rows (a torn last line of an interrupted run
    /// is dropped this way).
    fn open(path: &Path, hash: &str, kept: &BTreeMap<usize, SampleRow>) -> Result<Self, ScenarioError> {
        let mut text = format!("{}\n", serde_json::json!({ "scenario_hash": hash }));
        for row in kept.values() {
            text.push_str(&serde_json::to_string(row).map_err(|e| io_error(path, e.into()))?);
            text.push('\n');
        }
        write_text(path, &text)?;
        let file = fs::OpenOptions::new().append(true).open(path).map_err(|e| io_error(path, e))?;
        Ok(Self { path: path.to_path_buf(), file })
    }

    fn append(&mut self, row: &SampleRow) -> Result<(), ScenarioError> {
        let mut line = serde_json::to_string(row).map_err(|e| io_error(&self.path, e.into()))?;
        line.push('\n');
        // One write per line: a kill leaves at most the last line torn.
        self.file.write_all(line.as_bytes()).map_err(|e| io_error(&self.path, e))
    }
}

/// The rows of a journal of the study with `hash` (none if it is another study's or absent).
fn read_journal(path: &Path, hash: &str) -> BTreeMap<usize, SampleRow> {
    let Ok(file) = fs::File::open(path) else { return BTreeMap::new() };
    let mut lines = BufReader::new(file).lines();
    let header: Option<serde_json::Value> =
        lines.next().and_then(Result::ok).and_then(|l| serde_json::from_str(&l).ok());
    if header.as_ref().and_then(|h| h.get("scenario_hash")).and_then(|h| h.as_str()) != Some(hash) {
        return BTreeMap::new();
    }
    lines
        .map_while(Result::ok)
        .filter_map(|line| serde_json::from_str::<SampleRow>(&line).ok())
        .map(|row| (row.sample, row))
        .collect()
}

fn poisoned(path: &Path) -> ScenarioError {
    io_error(path, std::io::Error::other("a run panicked while writing the journal"))
}
