//! Result files: `timeseries.csv` and `summary.json`, written atomically (to a
//! temporary file renamed into place once complete), so that a killed run never
//! leaves a truncated file that looks finished. Formats: `docs/output.md`.

use std::fmt::Write as _;
use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use rover_sim::Snapshot;
use tempfile::NamedTempFile;

use crate::ScenarioError;
use crate::run::{RunObserver, RunSummary};

/// Columns of the rigid-body block of `timeseries.csv`.
pub const BODY_COLUMNS: [&str; 13] = ["t", "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"];
/// Per-wheel columns, suffixed `_k` for wheel k = 1..N.
pub const WHEEL_COLUMNS: [&str; 11] = ["V", "i", "omega", "u_wc", "v_wc", "u_tan", "sx", "sy", "fx", "fy", "fz"];

/// What a run's rows hold: how many wheels, and whether the friction model reports their
/// sinkage (the soil model), which adds a `sinkage_k` column per wheel after the others.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RowLayout {
    /// Number of wheels.
    pub wheels: usize,
    /// Whether the rows end with each wheel's sinkage.
    pub sinkage: bool,
}

/// A file written under a temporary name beside its target (`.NAME.XXXXXX.tmp`, by
/// `tempfile`) and renamed into place by [`AtomicFile::commit`]; dropped before that (an
/// error, an interruption), it removes its temporary file.
#[derive(Debug)]
pub struct AtomicFile {
    target: PathBuf,
    writer: BufWriter<NamedTempFile>,
}

impl AtomicFile {
    /// Creates the temporary file next to `target`.
    ///
    /// # Errors
    /// [`ScenarioError::Io`] if it cannot be created.
    pub fn create(target: &Path) -> Result<Self, ScenarioError> {
        let file = temporary_beside(target).map_err(|e| io_error(target, e))?;
        Ok(Self { target: target.to_path_buf(), writer: BufWriter::new(file) })
    }

    /// The buffered writer.
    pub fn writer(&mut self) -> &mut BufWriter<NamedTempFile> {
        &mut self.writer
    }

    /// Flushes, syncs and renames into place.
    ///
    /// # Errors
    /// [`ScenarioError::Io`] on failure (the temporary file is then removed).
    pub fn commit(self) -> Result<(), ScenarioError> {
        let target = self.target;
        let file = self.writer.into_inner().map_err(|e| io_error(&target, e.into_error()))?;
        file.as_file().sync_all().map_err(|e| io_error(&target, e))?;
        file.persist(&target).map(|_| ()).map_err(|e| io_error(&target, e.error))
    }
}

/// Writes go to the temporary file, through its buffer.
impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.writer.write(buf)
    }

    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        self.writer.write_all(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.writer.flush()
    }
}

/// A new temporary file in `target`'s directory, named after it (`.NAME.XXXXXX.tmp`), so that
/// the rename into place stays on one file system.
///
/// # Errors
/// The I/O error of creating it.
pub fn temporary_beside(target: &Path) -> std::io::Result<NamedTempFile> {
    let dir = match target.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    };
    let mut prefix = std::ffi::OsString::from(".");
    prefix.push(target.file_name().unwrap_or_default());
    prefix.push(".");
    tempfile::Builder::new().prefix(&prefix).suffix(".tmp").tempfile_in(dir)
}

/// The summary of a finished run, if `path` holds a complete one (summaries are written
/// atomically, so a file under its final name is whole).
#[must_use]
pub fn finished_run(path: &Path) -> Option<RunSummary> {
    let text = fs::read_to_string(path).ok()?;
    serde_json::from_str(&text).ok()
}

/// Writes one CSV row per control instant.
#[derive(Debug)]
pub struct TimeseriesWriter {
    file: AtomicFile,
    line: String,
    sinkage: bool,
}

impl TimeseriesWriter {
    /// Starts `path` (not visible under that name until [`TimeseriesWriter::finish`]).
    ///
    /// # Errors
    /// [`ScenarioError::Io`].
    pub fn create(path: &Path) -> Result<Self, ScenarioError> {
        Ok(Self { file: AtomicFile::create(path)?, line: String::with_capacity(1024), sinkage: false })
    }

    /// Completes the file.
    ///
    /// # Errors
    /// [`ScenarioError::Io`].
    pub fn finish(self) -> Result<(), ScenarioError> {
        self.file.commit()
    }
}

/// The CSV header of rows laid out as `layout`.
#[must_use]
pub fn timeseries_header(layout: &RowLayout) -> String {
    let mut header: Vec<String> = BODY_COLUMNS.iter().map(ToString::to_string).collect();
    for k in 1..=layout.wheels {
        header.extend(WHEEL_COLUMNS.iter().map(|c| format!("{c}_{k}")));
    }
    if layout.sinkage {
        header.extend((1..=layout.wheels).map(|k| format!("sinkage_{k}")));
    }
    header.join(",")
}

/// Formats a number so that it reads back exactly, in plain decimal where that is short.
pub fn push_number(out: &mut String, value: f64) {
    let magnitude = value.abs();
    if value == 0.0 || (1e-5..1e15).contains(&magnitude) {
        let _ = write!(out, "{value}");
    } else {
        let _ = write!(out, "{value:e}");
    }
}

impl RunObserver for TimeseriesWriter {
    fn start(&mut self, layout: &RowLayout) -> Result<(), ScenarioError> {
        self.sinkage = layout.sinkage;
        let header = timeseries_header(layout);
        writeln!(self.file.writer(), "{header}").map_err(|e| io_error(&self.file.target, e))
    }

    fn record(&mut self, s: &Snapshot) -> Result<(), ScenarioError> {
        let line = &mut self.line;
        line.clear();
        for_each_value(s, self.sinkage, |index, value| {
            if index > 0 {
                line.push(',');
            }
            push_number(line, value);
        });
        line.push('\n');
        self.file.writer.write_all(line.as_bytes()).map_err(|e| io_error(&self.file.target, e))
    }
}

/// Calls `f` with each value of `s`'s row of `timeseries.csv` and its column's index, in the
/// order of [`timeseries_header`]: the one definition of a row, for the file and for
/// [`TimeseriesColumns`].
pub(crate) fn for_each_value(s: &Snapshot, sinkage: bool, mut f: impl FnMut(usize, f64)) {
    let body = std::iter::once(s.t).chain(s.eta.iter().copied()).chain(s.nu.iter().copied());
    let wheels = s.wheels.iter().flat_map(|w| {
        let c = &w.contact;
        [w.voltage, w.current, w.omega, c.u_wc, c.v_wc, c.u_tan, c.slip_x, c.slip_y, c.force_x, c.force_y, c.load]
    });
    let sinkages = s.wheels.iter().map(|w| w.contact.sinkage).take(if sinkage { s.wheels.len() } else { 0 });
    for (index, value) in body.chain(wheels).chain(sinkages).enumerate() {
        f(index, value);
    }
}

/// The columns of `timeseries.csv` in memory: the same values, bit for bit, one `Vec` per
/// column (for the Python package and other in-process users).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TimeseriesColumns {
    /// Column names, as in the file's header.
    pub names: Vec<String>,
    /// `values[j][i]`: column `j` at control instant `i`.
    pub values: Vec<Vec<f64>>,
    sinkage: bool,
}

impl RunObserver for TimeseriesColumns {
    fn start(&mut self, layout: &RowLayout) -> Result<(), ScenarioError> {
        self.names = timeseries_header(layout).split(',').map(str::to_owned).collect();
        self.values = vec![Vec::new(); self.names.len()];
        self.sinkage = layout.sinkage;
        Ok(())
    }

    fn record(&mut self, s: &Snapshot) -> Result<(), ScenarioError> {
        for_each_value(s, self.sinkage, |index, value| self.values[index].push(value));
        Ok(())
    }
}

/// Writes `summary.json` atomically.
///
/// # Errors
/// [`ScenarioError::Io`].
pub fn write_summary(path: &Path, summary: &RunSummary) -> Result<(), ScenarioError> {
    let mut file = AtomicFile::create(path)?;
    let text = serde_json::to_string_pretty(summary).map_err(|e| io_error(path, e.into()))?;
    writeln!(file.writer(), "{text}").map_err(|e| io_error(path, e))?;
    file.commit()
}

pub(crate) fn io_error(path: &Path, source: std::io::Error) -> ScenarioError {
    ScenarioError::Io { path: path.display().to_string(), source }
}
