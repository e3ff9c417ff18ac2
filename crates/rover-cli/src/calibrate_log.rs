//! `rover calibrate --log`: scenario fields fitted to a drive log.

use std::process::ExitCode;

use rover_calibrate::drive_log::free_fields;
use rover_calibrate::{CalibrateError, DriveLog, Estimate, Fit, FitOptions, fit_log};
use rover_scenarios::FrictionKind;
use rover_scenarios::output::{write_json, write_text};
use serde::Serialize;

use crate::calibrate_cmd::{
    CalibrateArgs, check_out, invalid, options, parse_free, parse_pair, report_error, write_error,
};

/// A fit as `estimates.json` writes it: the estimates keyed by name (with `parameter_order`
/// giving the rows and columns of `correlation`).
#[derive(Debug, Serialize)]
pub(crate) struct FitOut<'a> {
    parameters: std::collections::BTreeMap<&'a str, &'a Estimate>,
    parameter_order: Vec<&'a str>,
    correlation: &'a [Vec<Option<f64>>],
    covariance: &'a [Vec<Option<f64>>],
    rss: f64,
    n: usize,
    p: usize,
    residual_sd: Option<f64>,
    aic: f64,
    bic: f64,
    converged: bool,
    termination: &'a str,
    iterations: usize,
    evaluations: usize,
    t_quantile: Option<f64>,
    starts: usize,
    warnings: &'a [String],
}

impl<'a> FitOut<'a> {
    pub(crate) fn new(fit: &'a Fit) -> Self {
        Self {
            parameters: fit.parameters.iter().map(|e| (e.name.as_str(), e)).collect(),
            parameter_order: fit.parameters.iter().map(|e| e.name.as_str()).collect(),
            correlation: &fit.correlation,
            covariance: &fit.covariance,
            rss: fit.rss,
            n: fit.n,
            p: fit.p,
            residual_sd: fit.residual_sd,
            aic: fit.aic,
            bic: fit.bic,
            converged: fit.converged,
            termination: &fit.termination,
            iterations: fit.iterations,
            evaluations: fit.evaluations,
            t_quantile: fit.t_quantile,
            starts: fit.starts.len(),
            warnings: &fit.warnings,
        }
    }
}

/// `estimates.json` of a drive log.
#[derive(Debug, Serialize)]
pub(crate) struct LogEstimates<'a> {
    pub(crate) kind: &'static str,
    pub(crate) data: &'a str,
    pub(crate) scenario: &'a str,
    pub(crate) friction: &'a str,
    pub(crate) logged_rows: usize,
    #[serde(flatten)]
    pub(crate) fit: FitOut<'a>,
    pub(crate) channels: &'a [rover_calibrate::drive_log::ChannelFit],
    /// Why the replay at the estimates stopped early, if it did.
    pub(crate) replay_failure: Option<&'a str>,
    pub(crate) seed: u64,
}

pub(crate) fn main(args: &CalibrateArgs) -> Result<ExitCode, CalibrateError> {
    let path = args.log.as_deref().ok_or_else(|| invalid("--log", "give --log FILE"))?;
    let argument = args.scenario.as_deref().ok_or_else(|| invalid("--scenario", "required with --log"))?;
    for (option, given) in [
        ("--model", args.model.is_some()),
        ("--fix", !args.fix.is_empty()),
        ("--radius", args.radius.is_some() || args.width.is_some()),
    ] {
        if given {
            return Err(invalid(option, "applies to --wheel-table only"));
        }
    }
    if args.compare.is_some() {
        return crate::calibrate_log_compare::main(args, path, argument);
    }
    if args.holdout.is_some() || args.holdout_fraction.is_some() {
        return Err(invalid("--holdout", "applies to --compare and --wheel-table only"));
    }
    let kind = FrictionKind::from_name(&args.friction)
        .ok_or_else(|| invalid("--friction", format!("give slip, torque or soil, got `{}`", args.friction)))?;
    let scenario = rover_scenarios::load(argument)?;
    let free = args.free.iter().map(|f| parse_free(f)).collect::<Result<Vec<_>, _>>()?;
    let (fields, bounds) = free_fields(&scenario, kind, &free)?;
    let wheels = rover_scenarios::prepare(&scenario, kind)?.simulation.rover().wheel_count();
    let mut log = DriveLog::read(path, wheels, kind == FrictionKind::Soil)?;
    for text in &args.sigma {
        let (name, sigma) = parse_pair("--sigma", text)?;
        log.set_sigma(&name, sigma)?;
    }
    let options = FitOptions { starts: args.starts.unwrap_or(2), ..options(args)? };
    check_out(args)?;
    let started = std::time::Instant::now();
    let fitted = fit_log(&fields, &log, kind, &bounds, &options)?;
    let elapsed = started.elapsed().as_secs_f64();
    std::fs::create_dir_all(&args.out).map_err(|e| write_error(&args.out, e))?;
    let data = path.display().to_string();
    let estimates = LogEstimates {
        kind: "drive-log",
        data: &data,
        scenario: argument,
        friction: kind.name(),
        logged_rows: log.times.len(),
        fit: FitOut::new(&fitted.fit),
        channels: &fitted.channels,
        replay_failure: fitted.simulated.failure.as_deref(),
        seed: args.seed,
    };
    write_json(&args.out.join("estimates.json"), &estimates)?;
    let mut text = format!(
        "# {} with {} fitted to {data} by `rover calibrate` (docs/calibration.md); runs with `rover run`.\n",
        argument,
        fields.labels().join(", ")
    );
    text += &rover_scenarios::to_commented_toml(&fitted.scenario)?;
    write_text(&args.out.join("fitted_scenario.toml"), &text)?;
    rover_report::calibration::write_log_page(&args.out, &fitted).map_err(|e| report_error(&args.out, &e))?;
    for w in &fitted.fit.warnings {
        eprintln!("warning: {w}");
    }
    if let Some(failure) = &fitted.simulated.failure {
        eprintln!("warning: the replay at the estimates stopped early: {failure}");
    }
    if !args.quiet {
        for e in &fitted.fit.parameters {
            match e.std_error {
                Some(se) => println!("{} = {} +- {se:.3e}", e.name, e.estimate),
                None => println!("{} = {}", e.name, e.estimate),
            }
        }
        println!(
            "RSS {:.4e} over {} residuals; wrote {} ({elapsed:.2} s fitting)",
            fitted.fit.rss,
            fitted.fit.n,
            args.out.join("report.html").display()
        );
    }
    Ok(if fitted.fit.converged { ExitCode::SUCCESS } else { ExitCode::from(super::calibrate_cmd::NOT_CONVERGED) })
}
