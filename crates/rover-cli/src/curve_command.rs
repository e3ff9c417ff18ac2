//! What `rover tyre` and `rover soil` share: their error and exit code, the plot they save,
//! a slip range `FROM:TO:STEP` printed as it was written, a finite number, a one-line
//! message.

use std::fmt;
use std::process::ExitCode;

/// A failure of `rover tyre` or `rover soil`, with its exit code.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CommandError {
    message: String,
    input: bool,
}

impl CommandError {
    /// Bad input (exit code 2), its message on one line.
    pub(crate) fn input(message: impl Into<String>) -> Self {
        Self { message: one_line(&message.into()), input: true }
    }

    /// A failure while writing (exit code 1), its message on one line.
    pub(crate) fn failure(message: impl Into<String>) -> Self {
        Self { message: one_line(&message.into()), input: false }
    }

    /// The message, on one line.
    pub(crate) fn message(&self) -> &str {
        &self.message
    }

    /// True for bad input (exit code 2), false for a failure while writing (exit code 1).
    #[must_use]
    pub fn is_input_error(&self) -> bool {
        self.input
    }
}

impl fmt::Display for CommandError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for CommandError {}

/// The exit code of a command's `result`, its error printed on one line.
pub(crate) fn exit_code(result: Result<(), CommandError>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::from(if error.is_input_error() { 2 } else { 1 })
        }
    }
}

/// Saves `figure` to `path` (`.png` or `.svg`, atomically) and says where it went: with
/// `--plot` nothing else is printed. A bad extension is input; a failed write is not.
pub(crate) fn save_plot(figure: &rover_plot::Figure, path: &std::path::Path) -> Result<(), CommandError> {
    figure.save(path).map_err(|error| match error {
        rover_plot::PlotError::Io { .. } => CommandError { message: one_line(&error.to_string()), input: false },
        other => CommandError::input(other.to_string()),
    })?;
    println!("wrote {}", path.display());
    Ok(())
}

/// Slips to evaluate, and the decimals to print them with.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SlipRange {
    pub(crate) slips: Vec<f64>,
    /// Decimal places of FROM and STEP as written (so that 0.15 prints as 0.15), or
    /// `None` for the shortest exact form when they were written with an exponent.
    pub(crate) decimals: Option<usize>,
}

/// What a command accepts as `--slip`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SlipRules {
    /// An example range for the messages.
    pub(crate) example: &'static str,
    /// Whether one slip alone is a range.
    pub(crate) single: bool,
    /// The slips allowed, `[min, max]`, if bounded.
    pub(crate) bounds: Option<[f64; 2]>,
}

impl SlipRange {
    /// `slip` as the CSV prints it (a negative zero as 0).
    pub(crate) fn format(&self, slip: f64) -> String {
        match self.decimals {
            Some(decimals) => format!("{:.decimals$}", slip + 0.0),
            None => format!("{}", slip + 0.0),
        }
    }

    /// `slip` as printed, so that the slip evaluated is the one in the CSV (FROM + i STEP
    /// has rounding errors: -0.5 + 10 x 0.05 is -2.8e-17, not 0).
    fn snap(&self, slip: f64) -> f64 {
        match self.decimals {
            Some(_) => self.format(slip).parse::<f64>().map_or(slip, |v| v + 0.0),
            None => slip,
        }
    }
}

/// Decimal places of a number as written, or `None` if it has an exponent.
fn decimals(text: &str) -> Option<usize> {
    let text = text.trim();
    if text.contains(['e', 'E']) {
        return None;
    }
    Some(text.split_once('.').map_or(0, |(_, fraction)| fraction.len()))
}

/// `FROM:TO:STEP` into the slips `FROM, FROM + STEP, ...` up to `TO` (inclusive, within
/// rounding; each as printed), or one slip where `rules` allow it.
///
/// # Errors
/// A message naming `--slip` and what is wrong.
pub(crate) fn parse_range(text: &str, rules: SlipRules) -> Result<SlipRange, String> {
    const MAX_POINTS: f64 = 1e6;
    let example = rules.example;
    let malformed = |why: &str| format!("--slip `{text}`: {why}");
    let number = |s: &str| s.trim().parse::<f64>().ok().filter(|v| v.is_finite());
    let allowed = |v: f64| rules.bounds.is_none_or(|[lo, hi]| (lo..=hi).contains(&v));
    let outside = || match rules.bounds {
        Some([lo, hi]) => malformed(&format!("slip must lie in [{lo}, {hi}]")),
        None => malformed("slip out of range"),
    };
    let parts: Vec<&str> = text.split(':').collect();
    let (from_text, to, step_text) = match parts.as_slice() {
        [one] if rules.single => {
            let Some(slip) = number(one) else {
                return Err(malformed("expected FROM:TO:STEP or one slip, finite numbers"));
            };
            if !allowed(slip) {
                return Err(outside());
            }
            return Ok(SlipRange { slips: vec![slip], decimals: decimals(one) });
        }
        [from, to, step] => (*from, *to, *step),
        _ if rules.single => {
            return Err(malformed(&format!("expected FROM:TO:STEP (for example {example}) or one slip")));
        }
        _ => return Err(malformed(&format!("expected FROM:TO:STEP, for example {example}"))),
    };
    let places = decimals(from_text).zip(decimals(step_text)).map(|(a, b)| a.max(b));
    let (Some(from), Some(to), Some(step)) = (number(from_text), number(to), number(step_text)) else {
        return Err(malformed("FROM, TO and STEP must be finite numbers"));
    };
    if step <= 0.0 {
        return Err(malformed("STEP must be greater than 0"));
    }
    if to < from {
        return Err(malformed("TO must not be less than FROM"));
    }
    if !allowed(from) || !allowed(to) {
        return Err(outside());
    }
    let intervals = ((to - from) / step * (1.0 + 1e-12)).floor();
    if intervals + 1.0 > MAX_POINTS {
        return Err(malformed("more than 1000000 points; use a larger STEP"));
    }
    // `intervals` is a whole number below 1e6 here; rounding must not leave [FROM, TO].
    let count = intervals as usize + 1;
    let mut range = SlipRange { slips: Vec::with_capacity(count), decimals: places };
    for i in 0..count {
        let slip = range.snap((from + step * i as f64).min(to));
        range.slips.push(slip);
    }
    Ok(range)
}

/// A finite number given as `option`.
///
/// # Errors
/// A message naming `option`.
pub(crate) fn parse_number(option: &str, text: &str) -> Result<f64, String> {
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| format!("{option}: `{text}` is not a finite number"))
}

/// A message on one line: its lines trimmed and joined by `; `.
pub(crate) fn one_line(text: &str) -> String {
    text.lines().map(str::trim).filter(|l| !l.is_empty()).collect::<Vec<_>>().join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;

    const TYRE: SlipRules = SlipRules { example: "0:1:0.01", single: false, bounds: None };
    const SOIL: SlipRules = SlipRules { example: "-0.5:0.9:0.05", single: true, bounds: Some([-1.0, 1.0]) };

    #[test]
    fn ranges_include_their_end_print_as_written_and_reject_nonsense() {
        let range = parse_range("0:1:0.1", TYRE).unwrap();
        assert_eq!(range.slips.len(), 11);
        assert!((range.slips[10] - 1.0).abs() < 1e-12);
        assert_eq!(range.format(range.slips[3]), "0.3");
        assert_eq!(parse_range("-1:1:0.5", TYRE).unwrap().slips.len(), 5);
        assert_eq!(parse_range("0:1:1e-1", TYRE).unwrap().decimals, None);
        for bad in ["0:1", "0:1:0", "1:0:0.1", "a:1:0.1", "0:1:-1", "0:1:0.1:2", "0:inf:0.1", "0:1:1e-9", "0.3"] {
            assert!(parse_range(bad, TYRE).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_bounded_range_with_single_slips_snaps_to_what_it_prints() {
        let range = parse_range("-1:1:0.1", SOIL).unwrap();
        assert_eq!(range.slips.len(), 21);
        assert_eq!(range.format(range.slips[10]), "0.0");
        assert!(range.slips[10] == 0.0 && range.slips[10].is_sign_positive());
        assert_eq!(range.format(range.slips[13]), "0.3");
        assert_eq!(parse_range("0.25", SOIL).unwrap().slips, vec![0.25]);
        for bad in ["-1.5:0:0.1", "0:2:0.5", "1.2", "x", "0:1"] {
            assert!(parse_range(bad, SOIL).is_err(), "{bad}");
        }
    }
}
