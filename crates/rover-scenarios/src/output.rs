//! Result files: `timeseries.csv` and `summary.json`, written atomically (to a
//! temporary file renamed into place once complete), so that a killed run never
//! leaves a truncated file that looks finished. Formats: `docs/output.md`.

use std::fmt::Write as _;
use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use rover_sim::{Snapshot, WheelSnapshot};
use tempfile::NamedTempFile;

use crate::ScenarioError;
use crate::run::{RunObserver, RunSummary};
use crate::sync_ahead::SyncAhead;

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

/// The write buffer of an [`AtomicFile`]: 256 KiB, against `BufWriter`'s default 8 KiB,
/// cut the straight line's 4 MB time series from 517 `write` calls to 16, the command's
/// system time from 7 to 10 ms to about 4 ms, and the `fsync` that follows from 17 to 22 ms
/// to 10 to 18 ms (docs/performance.md, "Writing the time series"; 64 KiB measured about
/// the same).
const WRITE_BUFFER: usize = 1 << 18;

/// A file written under a temporary name beside its target (`.NAME.XXXXXX.tmp`, by
/// `tempfile`) and renamed into place by [`AtomicFile::commit`]; dropped before that (an
/// error, an interruption), it removes its temporary file.
#[derive(Debug)]
pub struct AtomicFile {
    target: PathBuf,
    writer: BufWriter<NamedTempFile>,
    /// Bytes written through `writer`, its buffer included.
    written: u64,
    /// The syncs asked for by [`AtomicFile::sync_ahead`].
    ahead: SyncAhead,
}

impl AtomicFile {
    /// Creates the temporary file next to `target`.
    ///
    /// # Errors
    /// [`ScenarioError::Io`] if it cannot be created.
    pub fn create(target: &Path) -> Result<Self, ScenarioError> {
        let file = temporary_beside(target).map_err(|e| io_error(target, e))?;
        Ok(Self {
            target: target.to_path_buf(),
            writer: BufWriter::with_capacity(WRITE_BUFFER, file),
            written: 0,
            ahead: SyncAhead::default(),
        })
    }

    /// Asks for the data written so far to be synced ahead on a thread of its own
    /// (`sync_ahead.rs`), so that [`AtomicFile::commit`]'s sync is left only the rest: a long
    /// file's sync then overlaps the writing instead of following it. Never blocks.
    pub fn sync_ahead(&mut self) {
        let handed_over = self.written - self.writer.buffer().len() as u64;
        self.ahead.written(self.writer.get_ref().as_file(), handed_over);
    }

    /// The file it becomes.
    #[must_use]
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Flushes, syncs and renames into place.
    ///
    /// # Errors
    /// [`ScenarioError::Io`] on failure (the temporary file is then removed).
    pub fn commit(mut self) -> Result<(), ScenarioError> {
        let target = self.target;
        let file = self.writer.into_inner().map_err(|e| io_error(&target, e.into_error()))?;
        file.as_file().sync_all().map_err(|e| io_error(&target, e))?;
        // After the final sync, which overlaps a sync ahead still running: an error of one
        // of those still stops the rename.
        self.ahead.finish().map_err(|e| io_error(&target, e))?;
        file.persist(&target).map(|_| ()).map_err(|e| io_error(&target, e.error))
    }
}

/// Writes go to the temporary file, through its buffer.
impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.writer.write(buf)?;
        self.written += n as u64;
        Ok(n)
    }

    /// A block of at least a quarter of the buffer (a batch of the time series) goes to
    /// the file directly: copying it into the buffer first would add a pass over it.
    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        if buf.len() >= WRITE_BUFFER / 4 {
            self.writer.flush()?;
            self.writer.get_mut().write_all(buf)?;
        } else {
            self.writer.write_all(buf)?;
        }
        self.written += buf.len() as u64;
        Ok(())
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
    let mut builder = tempfile::Builder::new();
    // A result is readable as any file the user creates (0666 less the umask, as
    // `File::create`), not only by its owner, tempfile's default for secrets.
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    builder.prefix(&prefix).suffix(".tmp").tempfile_in(dir)
}

/// The summary of a finished run, if `path` holds a complete one (summaries are written
/// atomically, so a file under its final name is whole).
#[must_use]
pub fn finished_run(path: &Path) -> Option<RunSummary> {
    let text = fs::read_to_string(path).ok()?;
    serde_json::from_str(&text).ok()
}

pub use crate::timeseries_csv::TimeseriesWriter;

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

/// Formats a number so that it reads back exactly, in plain decimal where that is short:
/// the shortest digits that round-trip (the closest to `value` of those), laid out as
/// `{value}` (Rust's `Display`) lays them out when `value` is 0 or `1e-5 <= |value| < 1e15`
/// (`0`, `-0`, `1`, `0.00001`, `123.25`) and as `{value:e}` (`LowerExp`) elsewhere
/// (`1.5e-7`, `-2e20`, `5e-324`, `NaN`, `inf`), byte for byte.
///
/// The digits are `zmij`'s (Schubfach), several times faster than the standard library's
/// formatting (docs/performance.md, "Writing the time series"). Both find the shortest
/// digits that round-trip, and the closest of those. Where two are equally close (the value
/// exactly halfway between them) zmij takes the even one and the standard library the upper
/// one (`2.9802322387695312e-8` against `2.9802322387695313e-8` for 2^-25): `halfway_form`
/// finds those values, rare in a time series, and they go to the standard library. The
/// rest is layout: zmij writes `1.0`, `1e+16` and `1234000000000000.0` where Rust writes
/// `1`, `1e16` and `1.234e15`. The integration test `number_format.rs` checks all of it
/// against `write!` on random bit patterns, ties and the edge cases.
pub fn push_number(out: &mut String, value: f64) {
    if !value.is_finite() {
        out.push_str(if value.is_nan() {
            "NaN"
        } else if value > 0.0 {
            "inf"
        } else {
            "-inf"
        });
        return;
    }
    let mut buffer = zmij::Buffer::new();
    let text = buffer.format_finite(value);
    if let Some(halfway) = halfway_form(value)
        && ends_halfway(text, halfway)
    {
        push_number_by_std(out, value);
        return;
    }
    if is_plain(value) {
        // zmij writes decimal exponents -5 to 15 in plain decimal, integers with a `.0`.
        out.push_str(text.strip_suffix(".0").unwrap_or(text));
        return;
    }
    // The `e` is at most 5 bytes from the end (`e-324`): a search from there. LowerExp has
    // the same mantissa and exponent, without the `+` of `2e+20`.
    match text.bytes().rposition(|byte| byte == b'e') {
        Some(at) if text.as_bytes()[at + 1] == b'+' => {
            out.push_str(&text[..=at]);
            out.push_str(&text[at + 2..]);
        }
        Some(_) => out.push_str(text),
        None => push_scientific(out, text),
    }
}

/// Whether [`push_number`] writes `value` in plain decimal.
fn is_plain(value: f64) -> bool {
    value == 0.0 || (1e-5..1e15).contains(&value.abs())
}

/// [`push_number`] by the standard library's formatting (what it was before zmij).
fn push_number_by_std(out: &mut String, value: f64) {
    if is_plain(value) {
        let _ = write!(out, "{value}");
    } else {
        let _ = write!(out, "{value:e}");
    }
}

/// Writes `text`, zmij's plain decimal of a number of at least 1 in magnitude
/// (`-1234000000000000.0`, `1000000000000000.1`: the decimal exponent 15, the one above
/// `push_number`'s plain range that zmij still writes plain), in `LowerExp`'s layout
/// (`-1.234e15`, `1.0000000000000001e15`).
fn push_scientific(out: &mut String, text: &str) {
    let (sign, unsigned) = text.strip_prefix('-').map_or(("", text), |rest| ("-", rest));
    let (integer, fraction) = unsigned.split_once('.').unwrap_or((unsigned, ""));
    let fraction = fraction.trim_end_matches('0');
    let (lead, rest) = integer.split_at(1);
    out.push_str(sign);
    out.push_str(lead);
    if fraction.is_empty() {
        let rest = rest.trim_end_matches('0');
        if !rest.is_empty() {
            out.push('.');
            out.push_str(rest);
        }
    } else {
        out.push('.');
        out.push_str(rest);
        out.push_str(fraction);
    }
    let _ = write!(out, "e{}", integer.len() - 1);
}

/// 5^k for k = 0..=27, the powers that fit a `u64`.
const POW5: [u64; 28] = {
    let mut table = [1; 28];
    let mut k = 1;
    while k < 28 {
        table[k] = table[k - 1] * 5;
        k += 1;
    }
    table
};

/// `|value|` as `(t, q)` with `|value| = (t / 2) 10^q`, `t` odd, when there are such
/// integers (`t` within a `u64`): the values exactly halfway between the decimals
/// `(t - 1) / 2 x 10^q` and `(t + 1) / 2 x 10^q`, those whose exact decimal expansion is
/// short (the digits of `5 t`, at most 20). With `|value| = m 2^e`, `m` odd,
/// `m 2^e = t 5^q 2^(q - 1)` holds if and only if `q = e + 1` and `m = t 5^q` (for
/// `q >= 0`) or `t = m 5^-q` (for `q < 0`). A value whose 53 bits are all significant has
/// this form only from 2^46 (about 7e13) up: `m 5^-q` within 64 bits needs `-q <= 5`.
fn halfway_form(value: f64) -> Option<(u64, i32)> {
    let bits = value.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1 << 52) - 1);
    let (m, e) = if biased == 0 { (fraction, -1074) } else { (fraction | (1 << 52), biased - 1075) };
    if m == 0 {
        return None;
    }
    let zeros = m.trailing_zeros();
    let (m, q) = (m >> zeros, e + zeros as i32 + 1);
    let power = *POW5.get(q.unsigned_abs() as usize)?;
    if q >= 0 { m.is_multiple_of(power).then_some((m / power, q)) } else { m.checked_mul(power).map(|t| (t, q)) }
}

/// Whether zmij's `text` ends on either decimal next to `value` = `(t / 2) 10^q` (the
/// [`halfway_form`] of the value it was written from): its last digit stands for `10^q`
/// and its digits, read as an integer, are `(t - 1) / 2` or `(t + 1) / 2`.
fn ends_halfway(text: &str, (t, q): (u64, i32)) -> bool {
    let mantissa = text.split_once('e').map_or(text, |(mantissa, _)| mantissa);
    let exponent: i32 = text.split_once('e').map_or(0, |(_, exponent)| exponent.parse().unwrap_or(0));
    let mut digits = 0_u64;
    let mut decimals = 0_i32;
    let mut after_point = false;
    for byte in mantissa.bytes() {
        match byte {
            b'0'..=b'9' => {
                digits = digits * 10 + u64::from(byte - b'0');
                decimals += i32::from(after_point);
            }
            b'.' => after_point = true,
            _ => {}
        }
    }
    let mut last = exponent - decimals;
    while digits != 0 && digits.is_multiple_of(10) {
        digits /= 10;
        last += 1;
    }
    last == q && (digits == t / 2 || digits == t / 2 + 1)
}

/// The body's block of a row of `timeseries.csv`, in the order of [`BODY_COLUMNS`].
fn body_values(s: &Snapshot) -> [f64; BODY_COLUMNS.len()] {
    let [x, y, z, phi, theta, psi] = s.eta;
    let [u, v, w, p, q, r] = s.nu;
    [s.t, x, y, z, phi, theta, psi, u, v, w, p, q, r]
}

/// A wheel's block of a row of `timeseries.csv`, in the order of [`WHEEL_COLUMNS`].
fn wheel_values(w: &WheelSnapshot) -> [f64; WHEEL_COLUMNS.len()] {
    let c = &w.contact;
    [w.voltage, w.current, w.omega, c.u_wc, c.v_wc, c.u_tan, c.slip_x, c.slip_y, c.force_x, c.force_y, c.load]
}

/// Calls `f` with each value of `s`'s row of `timeseries.csv` and its column's index, in the
/// order of [`timeseries_header`]: the one definition of a row (with `extend_row`, which
/// copies the same blocks), for the file and for [`TimeseriesColumns`].
pub fn for_each_value(s: &Snapshot, sinkage: bool, mut f: impl FnMut(usize, f64)) {
    let wheels = s.wheels.iter().flat_map(wheel_values);
    let sinkages = s.wheels.iter().map(|w| w.contact.sinkage).take(if sinkage { s.wheels.len() } else { 0 });
    for (index, value) in body_values(s).into_iter().chain(wheels).chain(sinkages).enumerate() {
        f(index, value);
    }
}

/// Appends `s`'s row of `timeseries.csv` to `out`, the values of [`for_each_value`] copied
/// in blocks: the run's thread does this for every row of the file, so it is kept short.
pub(crate) fn extend_row(s: &Snapshot, sinkage: bool, out: &mut Vec<f64>) {
    out.extend_from_slice(&body_values(s));
    for w in &s.wheels {
        out.extend_from_slice(&wheel_values(w));
    }
    if sinkage {
        out.extend(s.wheels.iter().map(|w| w.contact.sinkage));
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
    write_json(path, summary)
}

/// Writes `value` as pretty JSON and a line break, atomically (summaries, a study's
/// aggregate and part files).
///
/// # Errors
/// [`ScenarioError::Io`].
pub fn write_json(path: &Path, value: &impl serde::Serialize) -> Result<(), ScenarioError> {
    let text = serde_json::to_string_pretty(value).map_err(|e| io_error(path, e.into()))?;
    write_text(path, &(text + "\n"))
}

/// Writes `text` to `path` atomically.
///
/// # Errors
/// [`ScenarioError::Io`].
pub fn write_text(path: &Path, text: &str) -> Result<(), ScenarioError> {
    let mut file = AtomicFile::create(path)?;
    file.write_all(text.as_bytes()).map_err(|e| io_error(path, e))?;
    file.commit()
}

pub(crate) fn io_error(path: &Path, source: std::io::Error) -> ScenarioError {
    ScenarioError::Io { path: path.display().to_string(), source }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_and_large_writes_synced_ahead_keep_the_bytes_in_order() {
        // Small writes go through the buffer, large ones past it: a large one must
        // follow what the buffer still holds, and syncing ahead changes nothing.
        let dir = std::env::temp_dir().join(format!("rover-atomic-file-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("out.txt");
        let mut file = AtomicFile::create(&path).unwrap();
        let mut expected = Vec::new();
        for (k, len) in [10, WRITE_BUFFER / 4, 3, WRITE_BUFFER + 5, 1, WRITE_BUFFER / 4 - 1, 7].into_iter().enumerate()
        {
            let block = vec![b'a' + k as u8; len];
            file.write_all(&block).unwrap();
            file.sync_ahead();
            expected.extend_from_slice(&block);
        }
        assert!(!path.exists(), "not visible before commit");
        file.commit().unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), expected);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn a_result_gets_the_permissions_of_any_file_the_user_creates() {
        // Not tempfile's owner-only 0600: a colleague, a web server or a cluster's other
        // jobs read the results as they read any file the user makes (0666 less the umask).
        use std::os::unix::fs::PermissionsExt;
        let dir = std::env::temp_dir().join(format!("rover-atomic-mode-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("result.csv");
        let mut file = AtomicFile::create(&path).unwrap();
        file.write_all(b"t\n0\n").unwrap();
        file.commit().unwrap();
        let plain = dir.join("plain.csv");
        std::fs::File::create(&plain).unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&path), mode(&plain), "{:o} against {:o}", mode(&path), mode(&plain));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
