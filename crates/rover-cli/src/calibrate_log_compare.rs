//! `rover calibrate --log FILE --scenario S --compare A,B,...`: each tyre model fitted to a
//! drive log on every wheel, and the models ranked by AIC, BIC and held-out error
//! (docs/calibration.md, "Tyre models compared on a drive log").

use std::path::Path;
use std::process::ExitCode;

use rover_calibrate::log_compare::{compare_models, holdout_error, log_models, second_stage_weights, shared_weights};
use rover_calibrate::{CalibrateError, DriveLog, FitOptions, LogFit, RankedModel, fit_log, rank_fits, refit_log};
use rover_scenarios::FrictionKind;
use rover_scenarios::output::{write_json, write_text};
use serde::Serialize;

use crate::calibrate_cmd::{
    CalibrateArgs, NOT_CONVERGED, check_out, invalid, options, parse_free, parse_pair, report_error, write_error,
};
use crate::calibrate_log::{FitOut, LogEstimates};

/// One model's `estimates.json`: a drive log's, with the model and its held-out error.
#[derive(Debug, Serialize)]
struct ModelEstimates<'a> {
    model: &'a str,
    #[serde(flatten)]
    log: LogEstimates<'a>,
    /// The user's tyre paths this model has no parameter for.
    skipped_free: &'a [String],
    holdout_rmse: Option<f64>,
    holdout_n: usize,
}

/// `ranking.json`.
#[derive(Debug, Serialize)]
struct Ranking<'a> {
    data: &'a str,
    scenario: &'a str,
    holdout: Option<String>,
    criteria: &'static str,
    weights: Vec<(String, f64)>,
    notes: &'a [String],
    models: &'a [RankedModel],
}

pub(crate) fn main(args: &CalibrateArgs, path: &Path, argument: &str) -> Result<ExitCode, CalibrateError> {
    let models = compare_models(args.compare.as_deref().unwrap_or_default())?;
    let kind = FrictionKind::from_name(&args.friction)
        .ok_or_else(|| invalid("--friction", format!("give slip, torque or soil, got `{}`", args.friction)))?;
    let scenario = rover_scenarios::load(argument)?;
    let free = args.free.iter().map(|f| parse_free(f)).collect::<Result<Vec<_>, _>>()?;
    let wheels = rover_scenarios::prepare(&scenario, kind)?.simulation.rover().wheel_count();
    let sinkage = kind == FrictionKind::Soil;
    let mut log = DriveLog::read(path, wheels, sinkage)?;
    for text in &args.sigma {
        let (name, sigma) = parse_pair("--sigma", text)?;
        log.set_sigma(&name, sigma)?;
    }
    let estimated: Vec<bool> = log.channels.iter().map(|c| !c.sigma_given).collect();
    // The data fitted, the data scored and its first scored row.
    let (fitted_log, holdout, from, holdout_name) = match (&args.holdout, args.holdout_fraction) {
        (Some(file), _) => {
            (log.clone(), Some(DriveLog::read(file, wheels, sinkage)?), 0, Some(file.display().to_string()))
        }
        (None, Some(fraction)) => {
            let (head, cut) = log.split_tail(fraction)?;
            match log.times.get(cut) {
                Some(t) => {
                    let name = format!(
                        "the log's rows from t = {t} s on (the last {fraction} of its duration), scored on the same replay"
                    );
                    (head, Some(log.clone()), cut, Some(name))
                }
                // Nothing held out (a fraction of 0).
                None => (head, None, cut, None),
            }
        }
        (None, None) => (log.clone(), None, 0, None),
    };
    let setups = log_models(&scenario, kind, &models, &free)?;
    let options = FitOptions { starts: args.starts.unwrap_or(2), ..options(args)? };
    check_out(args)?;
    // Stage 1: every model with the channels' spreads as weights.
    let first_weights = shared_weights(&fitted_log);
    let started = std::time::Instant::now();
    let first = setups
        .iter()
        .map(|m| fit_log(&m.fields, &first_weights, kind, &m.bounds, &options))
        .collect::<Result<Vec<LogFit>, _>>()?;
    // Stage 2, where a sigma was not given: the noise from the best model's residuals, the
    // same for every model, and each refitted from its first estimate.
    let shared = if estimated.iter().any(|&e| e) {
        let best = (0..first.len()).min_by(|&a, &b| first[a].fit.aic.total_cmp(&first[b].fit.aic)).unwrap_or(0);
        second_stage_weights(&first_weights, &estimated, &first[best])
    } else {
        first_weights.clone()
    };
    let mut fits: Vec<(LogFit, Option<f64>, usize)> = Vec::with_capacity(setups.len());
    for (m, stage1) in setups.iter().zip(&first) {
        let mut fitted = if estimated.iter().any(|&e| e) {
            refit_log(&m.fields, &shared, kind, &m.bounds, &stage1.fit, &options)?
        } else {
            stage1.clone()
        };
        // The weights were shared, not given: say so.
        for (c, &e) in fitted.channels.iter_mut().zip(&estimated) {
            c.sigma_given = !e;
        }
        let (rmse, n) = match &holdout {
            Some(h) => holdout_error(&m.fields, kind, &fitted.fit.values(), h, from, &shared)?,
            None => (None, 0),
        };
        fits.push((fitted, rmse, n));
    }
    let elapsed = started.elapsed().as_secs_f64();
    std::fs::create_dir_all(&args.out).map_err(|e| write_error(&args.out, e))?;
    let data = path.display().to_string();
    let mut notes = Vec::new();
    for (m, (fitted, rmse, n)) in setups.iter().zip(&fits) {
        let dir = args.out.join(&m.model);
        std::fs::create_dir_all(&dir).map_err(|e| write_error(&dir, e))?;
        if !m.skipped.is_empty() {
            notes.push(format!("{}: {} skipped (not a parameter of {})", m.model, m.skipped.join(", "), m.model));
        }
        let estimates = ModelEstimates {
            model: &m.model,
            log: LogEstimates {
                kind: "drive-log",
                data: &data,
                scenario: argument,
                friction: kind.name(),
                logged_rows: fitted_log.times.len(),
                fit: FitOut::new(&fitted.fit),
                channels: &fitted.channels,
                replay_failure: fitted.simulated.failure.as_deref(),
                seed: args.seed,
            },
            skipped_free: &m.skipped,
            holdout_rmse: *rmse,
            holdout_n: *n,
        };
        write_json(&dir.join("estimates.json"), &estimates)?;
        let mut text = format!(
            "# {argument} with every tyre {} and {} fitted to {data} by `rover calibrate --compare` (docs/calibration.md); runs with `rover run`.\n",
            m.model,
            m.fields.labels().join(", ")
        );
        text += &rover_scenarios::to_commented_toml(&fitted.scenario)?;
        write_text(&dir.join("fitted_scenario.toml"), &text)?;
        rover_report::calibration::write_log_page(&dir, fitted).map_err(|e| report_error(&dir, &e))?;
    }
    let rows: Vec<(&str, &rover_calibrate::Fit, Option<f64>)> =
        setups.iter().zip(&fits).map(|(m, f)| (m.model.as_str(), &f.0.fit, f.1)).collect();
    let ranking = rank_fits(&rows);
    let out = Ranking {
        data: &data,
        scenario: argument,
        holdout: holdout_name,
        criteria: "sorted by AIC = n ln(RSS/n) + 2p; BIC = n ln(RSS/n) + p ln n; held-out RMS of the weighted residuals",
        weights: shared.channels.iter().map(|c| (c.name.clone(), c.sigma)).collect(),
        notes: &notes,
        models: &ranking,
    };
    write_json(&args.out.join("ranking.json"), &out)?;
    let mut all_converged = true;
    for (m, (fitted, ..)) in setups.iter().zip(&fits) {
        for w in &fitted.fit.warnings {
            eprintln!("warning: {}: {w}", m.model);
        }
        if let Some(failure) = &fitted.simulated.failure {
            eprintln!("warning: {}: the replay at the estimates stopped early: {failure}", m.model);
        }
        all_converged &= fitted.fit.converged;
    }
    if !args.quiet {
        for note in &notes {
            println!("note: {note}");
        }
        println!(
            "{:<16} {:>3} {:>6} {:>12} {:>12} {:>9} {:>12} {:>9} {:>9}  converged",
            "model", "p", "n", "RSS", "AIC", "dAIC", "BIC", "dBIC", "held-out"
        );
        for r in &ranking {
            let held = r.holdout_rmse.map_or_else(|| "-".to_string(), |h| format!("{h:.4}"));
            println!(
                "{:<16} {:>3} {:>6} {:>12.4e} {:>12.2} {:>9.2} {:>12.2} {:>9.2} {:>9}  {}",
                r.model,
                r.p,
                r.n,
                r.rss,
                r.aic,
                r.delta_aic,
                r.bic,
                r.delta_bic,
                held,
                if r.converged { "yes" } else { "NO" }
            );
        }
        println!("wrote {} ({elapsed:.2} s fitting)", args.out.join("ranking.json").display());
    }
    Ok(if all_converged { ExitCode::SUCCESS } else { ExitCode::from(NOT_CONVERGED) })
}
