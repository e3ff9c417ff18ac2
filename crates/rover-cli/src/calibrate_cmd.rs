//! `rover calibrate`: parameters fitted to measurements (docs/calibration.md).
//!
//! ```text
//! rover calibrate --wheel-table data/soil/cmu-k10mini-smooth-beta0.csv --radius 0.058 --width 0.05 \
//!     --model burckhardt --out out/cal
//! rover calibrate --wheel-table T.csv --radius 0.058 --width 0.05 --compare linear,burckhardt,tmeasy \
//!     --holdout-fraction 0.2 --out out/cal
//! rover calibrate --log drive.csv --scenario straight-line --free 'rover.wheels[*].tyre.mu_max=0.2:1.5' \
//!     --free rover.mass=1:4 --out out/cal
//! rover calibrate --log drive.csv --scenario straight-line --compare linear,pacejka-paper,tmeasy \
//!     --free rover.mass=1:4 --holdout-fraction 0.25 --out out/cal
//! ```
//!
//! Everything is checked before anything is written: bad input is one line on stderr and
//! exit code 2, with no file written. A fit that does not converge writes its results with
//! `converged: false` and its last values, warns on stderr, and exits with 3.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;
use rover_calibrate::{CalibrateError, FitOptions, RankedModel, TyreFit, TyreFitSpec, WheelTable, fit_tyre, rank};
use rover_scenarios::output::{write_json, write_text};
use serde::Serialize;

/// Exit codes of `rover calibrate`.
pub const AFTER_HELP: &str = "\
Exit codes:
  0    the fit converged; every result written
  1    a failure while writing (the message says which file)
  2    refused: bad input (file, line and column, or the option, named); nothing written
  3    every result written, but a fit did not converge: estimates.json says
       converged: false with its last values";

/// Exit code: written, but a fit did not converge.
pub(crate) const NOT_CONVERGED: u8 = 3;

/// Options of `rover calibrate`.
#[derive(Debug, Clone, Args)]
pub struct CalibrateArgs {
    /// A single-wheel table: CSV with slip, load_n, drawbar_pull_n and optionally
    /// skid_angle_deg (0 when absent), lateral_force_n, torque_nm, sinkage_m.
    #[arg(long, value_name = "FILE", conflicts_with = "log", required_unless_present = "log")]
    pub wheel_table: Option<PathBuf>,
    /// The tested wheel's radius (m), > 0: the soil fit's wheel (tyre curves do not read it).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub radius: Option<f64>,
    /// The tested wheel's width (m), > 0 (likewise).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub width: Option<f64>,
    /// The tyre model to fit (`rover tyre --list`).
    #[arg(long, value_name = "NAME", conflicts_with = "compare")]
    pub model: Option<String>,
    /// Fit a soil instead of a tyre: this catalogue soil (`rover soil --list`) is the
    /// start, with --fix KEY=VALUE held and --free KEY=LOW:HIGH fitted (by default n,
    /// k_phi or k_phi_prime, c, phi and k), through the rigid-wheel terramechanics.
    #[arg(long, value_name = "NAME", conflicts_with_all = ["model", "compare"])]
    pub soil: Option<String>,
    /// Fit each of these tyre models (comma separated) and rank them by AIC, BIC and held-out
    /// error; with --log, each on every wheel with its curve parameters free.
    #[arg(long, value_name = "A,B,...")]
    pub compare: Option<String>,
    /// Held-out data for the ranking: a table like --wheel-table, or a second drive log
    /// like --log (replayed with each fitted scenario).
    #[arg(long, value_name = "FILE", conflicts_with = "holdout_fraction")]
    pub holdout: Option<PathBuf>,
    /// Hold out this share (in [0, 0.9]): of a table's tests, chosen by --seed; of a
    /// drive log's duration, its last part (with --compare).
    #[arg(long, value_name = "F", allow_hyphen_values = true)]
    pub holdout_fraction: Option<f64>,
    /// A drive log: CSV with t, V_1..V_n and measured time-series columns.
    #[arg(long, value_name = "FILE")]
    pub log: Option<PathBuf>,
    /// The rover of a drive log: a built-in scenario or a TOML file.
    #[arg(long, value_name = "NAME_OR_TOML")]
    pub scenario: Option<String>,
    /// Friction model of a drive log's simulation: slip, torque or soil.
    #[arg(long, default_value = "slip")]
    pub friction: String,
    /// A parameter to fit with its bounds, KEY=LOW:HIGH (repeatable): a tyre parameter's
    /// key for --wheel-table, a scenario key path for --log (`rover.wheels[*].tyre.mu_max`).
    #[arg(long = "free", value_name = "KEY=LOW:HIGH", allow_hyphen_values = true)]
    pub free: Vec<String>,
    /// A tyre or soil parameter held at a value, KEY=VALUE (repeatable; --wheel-table only).
    #[arg(long = "fix", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub fix: Vec<String>,
    /// A channel's noise standard deviation, CHANNEL=VALUE (repeatable; a drive log's
    /// columns, or a soil fit's drawbar_pull_n, lateral_force_n, torque_nm, sinkage_m); the
    /// others are estimated from their residuals.
    #[arg(long = "sigma", value_name = "CHANNEL=VALUE")]
    pub sigma: Vec<String>,
    /// Seed of the multi-start's Latin hypercube (and of --holdout-fraction's split).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Number of starts (at least 1): default 8 for --wheel-table, 2 for --log.
    #[arg(long)]
    pub starts: Option<usize>,
    /// The optimiser's budget: at most N (p + 1) residual evaluations a start (MINPACK's
    /// `maxfev` per parameter); a fit that runs out says `converged: false`.
    #[arg(long, value_name = "N", default_value_t = 100)]
    pub patience: usize,
    /// Output directory.
    #[arg(long, default_value = "out/calibrate")]
    pub out: PathBuf,
    /// Replace results already in the output directory.
    #[arg(long)]
    pub force: bool,
    /// Print nothing but errors and warnings.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs `rover calibrate`.
pub fn main(args: &CalibrateArgs) -> ExitCode {
    let result = if args.log.is_some() { crate::calibrate_log::main(args) } else { wheel_table(args) };
    match result {
        Ok(code) => code,
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::from(if error.is_input_error() { 2 } else { 1 })
        }
    }
}

pub(crate) fn invalid(what: &str, message: impl Into<String>) -> CalibrateError {
    CalibrateError::Invalid { what: what.into(), message: message.into() }
}

/// `KEY=LOW:HIGH` of `--free`.
pub(crate) fn parse_free(text: &str) -> Result<(String, f64, f64), CalibrateError> {
    let bad = || invalid("--free", format!("give KEY=LOW:HIGH, got `{text}`"));
    let (key, range) = text.split_once('=').ok_or_else(bad)?;
    let (low, high) = range.split_once(':').ok_or_else(bad)?;
    let number = |s: &str| s.trim().parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(bad);
    let (low, high) = (number(low)?, number(high)?);
    if low >= high {
        return Err(invalid(&format!("--free {}", key.trim()), format!("LOW must be below HIGH, got {low}:{high}")));
    }
    Ok((key.trim().to_string(), low, high))
}

/// `KEY=VALUE`.
pub(crate) fn parse_pair(option: &str, text: &str) -> Result<(String, f64), CalibrateError> {
    let bad = || invalid(option, format!("give KEY=VALUE with a finite number, got `{text}`"));
    let (key, value) = text.split_once('=').ok_or_else(bad)?;
    let value = value.trim().parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(bad)?;
    Ok((key.trim().to_string(), value))
}

/// The fit options from the arguments.
pub(crate) fn options(args: &CalibrateArgs) -> Result<FitOptions, CalibrateError> {
    let starts = args.starts.unwrap_or(8);
    if starts == 0 {
        return Err(invalid("--starts", "must be at least 1, got 0"));
    }
    if args.patience == 0 {
        return Err(invalid("--patience", "must be at least 1, got 0"));
    }
    Ok(FitOptions { starts, seed: args.seed, patience: args.patience, ..FitOptions::default() })
}

/// Refuses an output directory that already holds results, unless `--force`.
pub(crate) fn check_out(args: &CalibrateArgs) -> Result<(), CalibrateError> {
    let existing = args.out.join("estimates.json");
    if existing.exists() && !args.force {
        return Err(invalid(
            "--out",
            format!(
                "{} already holds results ({}); give --force to replace them",
                args.out.display(),
                existing.display()
            ),
        ));
    }
    Ok(())
}

/// One fitted model's `estimates.json`.
#[derive(Debug, Serialize)]
struct WheelTableEstimates<'a> {
    kind: &'static str,
    data: &'a str,
    model: &'a str,
    radius_m: f64,
    width_m: f64,
    tests_fitted: usize,
    #[serde(flatten)]
    fit: crate::calibrate_log::FitOut<'a>,
    k_y: f64,
    holdout_rmse: Option<f64>,
    holdout_n: usize,
    /// The fitted tyre as a scenario file's `tyre` table.
    tyre: &'a rover_friction::TyreSpec,
    seed: u64,
}

/// `ranking.json`.
#[derive(Debug, Serialize)]
struct Ranking<'a> {
    data: &'a str,
    holdout: Option<String>,
    criteria: &'static str,
    models: &'a [RankedModel],
}

fn positive(option: &str, value: Option<f64>) -> Result<f64, CalibrateError> {
    match value {
        None => Err(invalid(option, "required with --wheel-table")),
        Some(v) if v.is_finite() && v > 0.0 => Ok(v),
        Some(v) => Err(invalid(option, format!("must be finite and greater than 0, got {v}"))),
    }
}

fn wheel_table(args: &CalibrateArgs) -> Result<ExitCode, CalibrateError> {
    let path =
        args.wheel_table.as_deref().ok_or_else(|| invalid("--wheel-table", "give --wheel-table FILE or --log FILE"))?;
    let radius = positive("--radius", args.radius)?;
    let width = positive("--width", args.width)?;
    if args.soil.is_some() {
        return crate::calibrate_soil::main(args, path, radius, width);
    }
    if !args.sigma.is_empty() {
        return Err(invalid("--sigma", "applies to --log and --soil only"));
    }
    if args.scenario.is_some() {
        return Err(invalid("--scenario", "applies to --log only"));
    }
    let models: Vec<String> = match (&args.model, &args.compare) {
        (Some(m), None) => vec![m.trim().to_string()],
        (None, Some(list)) => list.split(',').map(|m| m.trim().to_string()).filter(|m| !m.is_empty()).collect(),
        _ => return Err(invalid("--model", "give --model NAME or --compare A,B,...")),
    };
    if models.is_empty() {
        return Err(invalid("--compare", "give at least one model"));
    }
    let free = args.free.iter().map(|f| parse_free(f)).collect::<Result<Vec<_>, _>>()?;
    let fixed = args.fix.iter().map(|f| parse_pair("--fix", f)).collect::<Result<Vec<_>, _>>()?;
    let options = options(args)?;
    check_out(args)?;
    let table = WheelTable::read(path)?;
    let (fitted, holdout) = match (&args.holdout, args.holdout_fraction) {
        (Some(file), _) => (table.clone(), Some(WheelTable::read(file)?)),
        (None, Some(fraction)) => {
            if !(0.0..=0.9).contains(&fraction) {
                return Err(invalid("--holdout-fraction", format!("must lie in [0, 0.9], got {fraction}")));
            }
            let (fit, held) = table.split(fraction, args.seed);
            (fit, Some(held))
        }
        (None, None) => (table.clone(), None),
    };
    let specs = models
        .iter()
        .map(|m| {
            // With several models, a --free or --fix key applies to the models that have it.
            let has = |key: &str| {
                models.len() == 1
                    || key == rover_calibrate::tyre_fit::K_Y
                    || rover_friction::catalogue()
                        .iter()
                        .any(|i| i.name == m && i.parameters.iter().any(|(k, _)| *k == key))
            };
            let free: Vec<_> = free.iter().filter(|(k, ..)| has(k)).cloned().collect();
            let fixed: Vec<_> = fixed.iter().filter(|(k, _)| has(k)).cloned().collect();
            TyreFitSpec::new(m, &free, &fixed, fitted.has_lateral)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let started = std::time::Instant::now();
    let fits =
        specs.iter().map(|s| fit_tyre(s, &fitted, holdout.as_ref(), &options)).collect::<Result<Vec<TyreFit>, _>>()?;
    let elapsed = started.elapsed().as_secs_f64();
    // Everything is known to be valid: now write.
    std::fs::create_dir_all(&args.out).map_err(|e| write_error(&args.out, e))?;
    let data = path.display().to_string();
    let compare = args.compare.is_some();
    for f in &fits {
        let dir = if compare { args.out.join(&f.spec.model) } else { args.out.clone() };
        std::fs::create_dir_all(&dir).map_err(|e| write_error(&dir, e))?;
        let estimates = WheelTableEstimates {
            kind: "wheel-table",
            data: &data,
            model: &f.spec.model,
            radius_m: radius,
            width_m: width,
            tests_fitted: fitted.tests.len(),
            fit: crate::calibrate_log::FitOut::new(&f.fit),
            k_y: f.k_y,
            holdout_rmse: f.holdout_rmse,
            holdout_n: f.holdout_n,
            tyre: &f.tyre,
            seed: args.seed,
        };
        write_json(&dir.join("estimates.json"), &estimates)?;
        write_text(&dir.join("fitted_tyre.toml"), &fitted_tyre_toml(f, &data))?;
    }
    let ranking = compare.then(|| rank(&fits));
    if let Some(ranking) = &ranking {
        let holdout_name = match (&args.holdout, args.holdout_fraction) {
            (Some(file), _) => Some(file.display().to_string()),
            (None, Some(fr)) => Some(format!("{fr} of the table, seed {}", args.seed)),
            _ => None,
        };
        let out = Ranking {
            data: &data,
            holdout: holdout_name,
            criteria: "sorted by AIC = n ln(RSS/n) + 2p; BIC = n ln(RSS/n) + p ln n; held-out RMS error of the coefficients",
            models: ranking,
        };
        write_json(&args.out.join("ranking.json"), &out)?;
    }
    rover_report::calibration::write_wheel_table_page(&args.out, &fitted, &fits, ranking.as_deref())
        .map_err(|e| report_error(&args.out, &e))?;
    let mut all_converged = true;
    for f in &fits {
        for w in &f.fit.warnings {
            eprintln!("warning: {}: {w}", f.spec.model);
        }
        all_converged &= f.fit.converged;
        if !args.quiet {
            let values: Vec<String> = f
                .fit
                .parameters
                .iter()
                .map(|e| match e.std_error {
                    Some(se) => format!("{} = {:.5} +- {:.2e}", e.name, e.estimate, se),
                    None => format!("{} = {:.5}", e.name, e.estimate),
                })
                .collect();
            println!(
                "{}: {}; RSS {:.4e}, AIC {:.2}, BIC {:.2}",
                f.spec.model,
                values.join(", "),
                f.fit.rss,
                f.fit.aic,
                f.fit.bic
            );
        }
    }
    if !args.quiet {
        if let Some(ranking) = &ranking {
            let order: Vec<&str> = ranking.iter().map(|r| r.model.as_str()).collect();
            println!("ranking by AIC: {}", order.join(", "));
        }
        println!("wrote {} ({elapsed:.3} s fitting)", args.out.join("report.html").display());
    }
    Ok(if all_converged { ExitCode::SUCCESS } else { ExitCode::from(NOT_CONVERGED) })
}

/// A report that could not be written, as a write failure (exit code 1).
pub(crate) fn report_error(out: &Path, error: &rover_report::ReportError) -> CalibrateError {
    write_error(&out.join("report.html"), std::io::Error::other(error.to_string()))
}

pub(crate) fn write_error(path: &Path, source: std::io::Error) -> CalibrateError {
    CalibrateError::Scenario(rover_scenarios::ScenarioError::Io { path: path.display().to_string(), source })
}

/// The fitted tyre as a line to paste into a scenario's wheel: `tyre = { model = "...", ... }`.
fn fitted_tyre_toml(f: &TyreFit, data: &str) -> String {
    let mut line = String::new();
    if let Ok(toml::Value::Table(table)) = toml::Value::try_from(f.tyre) {
        let pairs: Vec<String> = table.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        line = format!("tyre = {{ {} }}", pairs.join(", "));
    }
    format!(
        "# {} fitted to {data} by `rover calibrate` (docs/calibration.md); k_y = {} for [rover.slip].\n# Paste into each [[rover.wheels]] entry of a scenario file.\n{line}\n",
        f.spec.model, f.k_y
    )
}
