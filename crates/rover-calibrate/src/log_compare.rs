//! Tyre models compared on a drive log (`rover calibrate --log --compare`): for each model,
//! the scenario with every wheel's tyre replaced by the model at its defaults, fitted with
//! the model's curve parameters free (the bounds of [`default_bounds`], those the
//! single-wheel `--compare` fits) besides the user's other free fields; then ranked by
//! AIC, BIC and the error on held-out data.
//!
//! The AICs compare only fits of the same weighted residuals, so every model gets the same
//! channel weights: a channel's `--sigma` where given, else the spread of its measured
//! values in the fitted rows ([`shared_weights`]). There is no second stage (sigmas from
//! each model's own residuals), which would make each model's RSS about `n - p` and its
//! AIC meaningless for the ranking.

use rover_friction::catalogue;
use rover_scenarios::monte_carlo::ScenarioFields;
use rover_scenarios::{FrictionKind, Scenario};

use crate::CalibrateError;
use crate::drive_log::{DriveLog, LogProblem, add_checked};
use crate::tyre_fit::default_bounds;

/// The prefix of a tyre parameter's key path that `--compare` fits on every wheel.
pub const TYRE_PREFIX: &str = "rover.wheels[*].tyre.";

/// One model's fit setup on a drive log.
#[derive(Debug, Clone)]
pub struct LogModel {
    /// The tyre model (`rover tyre --list`).
    pub model: String,
    /// The scenario with every wheel's tyre replaced by the model at its defaults.
    pub scenario: Scenario,
    /// The free fields: the user's non-tyre fields in their order, then the model's
    /// parameters (`rover.wheels[*].tyre.P`).
    pub fields: ScenarioFields,
    /// Their bounds.
    pub bounds: Vec<(f64, f64)>,
    /// The user's tyre paths this model has no parameter for, left out.
    pub skipped: Vec<String>,
}

/// Whether `path` names a tyre parameter (`rover.wheels[...].tyre.P`), and `P`.
fn tyre_parameter(path: &str) -> Option<(&str, bool)> {
    let rest = path.strip_prefix("rover.wheels[")?;
    let (_, key) = rest.split_once("].tyre.")?;
    Some((key, path.starts_with(TYRE_PREFIX)))
}

/// The settable parameters of `model`.
fn parameters_of(model: &str) -> Vec<&'static str> {
    catalogue()
        .into_iter()
        .find(|m| m.name == model)
        .map(|m| m.parameters.iter().map(|(k, _)| *k).filter(|k| !k.ends_with("(derived)")).collect())
        .unwrap_or_default()
}

/// The models to compare from `--compare A,B,...`: each must be a static model of the
/// catalogue with default bounds, named once.
///
/// # Errors
/// [`CalibrateError::Invalid`] naming `--compare`.
pub fn compare_models(list: &str) -> Result<Vec<String>, CalibrateError> {
    let models: Vec<String> = list.split(',').map(|m| m.trim().to_string()).filter(|m| !m.is_empty()).collect();
    if models.is_empty() {
        return Err(CalibrateError::invalid("--compare", "give at least one model"));
    }
    for (k, m) in models.iter().enumerate() {
        let Some(info) = catalogue().into_iter().find(|i| i.name == m) else {
            let names: Vec<&str> =
                catalogue().into_iter().filter(|i| !default_bounds(i.name).is_empty()).map(|i| i.name).collect();
            return Err(CalibrateError::invalid(
                "--compare",
                format!("unknown tyre model `{m}`; the models are: {}", names.join(", ")),
            ));
        };
        if info.states > 0 || default_bounds(m).is_empty() {
            return Err(CalibrateError::invalid(
                "--compare",
                format!("{m} has no default free parameters to compare (a dynamic model); give static models"),
            ));
        }
        if models[..k].contains(m) {
            return Err(CalibrateError::invalid("--compare", format!("{m} is named twice")));
        }
    }
    Ok(models)
}

/// The fit setup of each of `models` on `scenario`: `free` (`(key path, low, high)`)
/// without its tyre paths, then each model's parameters with [`default_bounds`]. A user
/// path `rover.wheels[*].tyre.P` sets the bounds of `P` (or frees it) for the models that
/// have `P`, and is skipped for the others.
///
/// # Errors
/// [`CalibrateError::Invalid`] naming `--free PATH`: a tyre path of one wheel only, a tyre
/// parameter that none of the models has, and each field's own refusals
/// ([`crate::drive_log::free_fields`]).
pub fn log_models(
    scenario: &Scenario,
    kind: FrictionKind,
    models: &[String],
    free: &[(String, f64, f64)],
) -> Result<Vec<LogModel>, CalibrateError> {
    for (path, ..) in free {
        if let Some((key, every)) = tyre_parameter(path) {
            if !every {
                return Err(CalibrateError::invalid(
                    format!("--free {path}"),
                    format!("--compare puts each model on every wheel: give {TYRE_PREFIX}{key}"),
                ));
            }
            if !models.iter().any(|m| parameters_of(m).contains(&key)) {
                return Err(CalibrateError::invalid(
                    format!("--free {path}"),
                    format!("none of the compared models ({}) has a parameter `{key}`", models.join(", ")),
                ));
            }
        }
    }
    models
        .iter()
        .map(|model| {
            let spec = rover_scenarios::tyre_spec(model, None, &[])
                .map_err(|message| CalibrateError::invalid("--compare", message))?;
            let mut with = scenario.clone();
            with.rover.wheels.iter_mut().for_each(|w| w.tyre = spec.into());
            let mut fields = ScenarioFields::new(&with, kind)?;
            let mut bounds = Vec::new();
            for (path, low, high) in free.iter().filter(|(p, ..)| tyre_parameter(p).is_none()) {
                add_checked(&mut fields, path, *low, *high)?;
                bounds.push((*low, *high));
            }
            let has = parameters_of(model);
            let user = |key: &str| free.iter().find(|(p, ..)| tyre_parameter(p).is_some_and(|(k, _)| k == key));
            for &(key, low, high) in default_bounds(model) {
                let path = format!("{TYRE_PREFIX}{key}");
                match user(key) {
                    Some((_, low, high)) => add_checked(&mut fields, &path, *low, *high)?,
                    // The default bounds are the wheel-table fit's: not checked one by one
                    // (a point the scenario refuses is the fit's penalty).
                    None => {
                        fields
                            .add(&path)
                            .map_err(|message| CalibrateError::invalid(format!("--free {path}"), message))?;
                    }
                }
                bounds.push(user(key).map_or((low, high), |(_, l, h)| (*l, *h)));
            }
            let mut skipped = Vec::new();
            for (path, low, high) in free {
                let Some((key, _)) = tyre_parameter(path) else { continue };
                if default_bounds(model).iter().any(|(k, ..)| *k == key) {
                    continue;
                }
                if has.contains(&key) {
                    add_checked(&mut fields, path, *low, *high)?;
                    bounds.push((*low, *high));
                } else {
                    skipped.push(path.clone());
                }
            }
            Ok(LogModel { model: model.clone(), scenario: with, fields, bounds, skipped })
        })
        .collect()
}

/// Every channel of `log` given its shared weight: its sigma where given (`--sigma`), else
/// the standard deviation of its measured values (the first stage of [`crate::fit_log`]),
/// marked as given so that the fit keeps it.
#[must_use]
pub fn shared_weights(log: &DriveLog) -> DriveLog {
    let mut log = log.clone();
    for c in log.channels.iter_mut().filter(|c| !c.sigma_given) {
        let n = c.values.len().max(1) as f64;
        let mean = c.values.iter().map(|v| v.1).sum::<f64>() / n;
        let sd = (c.values.iter().map(|v| (v.1 - mean).powi(2)).sum::<f64>() / n).sqrt();
        c.sigma = if sd > 0.0 { sd } else { mean.abs().max(1.0) };
        c.sigma_given = true;
    }
    log
}

/// The second stage of the shared weights: each channel of `log` whose sigma was not
/// given (`estimated`) gets the RMS of `best`'s residuals on it times `sqrt(n / (n - p))`
/// (`best` being the first stage's best model by AIC), as one fit's second stage does,
/// but one value for every model.
#[must_use]
pub fn second_stage_weights(log: &DriveLog, estimated: &[bool], best: &crate::LogFit) -> DriveLog {
    let mut log = log.clone();
    let n = log.measurements() as f64;
    let p = best.fit.p as f64;
    let correction = if n > p { (n / (n - p)).sqrt() } else { 1.0 };
    for ((c, &e), sim) in log.channels.iter_mut().zip(estimated).zip(&best.simulated.values) {
        if !e || c.values.is_empty() {
            continue;
        }
        let sum: f64 = c.values.iter().map(|&(row, measured)| (measured - sim[row]).powi(2)).sum();
        let rms = (sum / c.values.len() as f64).sqrt() * correction;
        if rms.is_finite() && rms > 0.0 {
            c.sigma = rms;
        }
    }
    log
}

impl DriveLog {
    /// The rows with `t < (1 - fraction) t_end` (to fit) and the index of the first row
    /// after them (the held-out tail): a contiguous split, since a time series' neighbouring
    /// rows are correlated and a random split would score the fit on rows it has all but seen.
    ///
    /// # Errors
    /// A fraction outside [0, 0.9], or a split that leaves no measurement to fit.
    pub fn split_tail(&self, fraction: f64) -> Result<(DriveLog, usize), CalibrateError> {
        if !(0.0..=0.9).contains(&fraction) {
            return Err(CalibrateError::invalid("--holdout-fraction", format!("must lie in [0, 0.9], got {fraction}")));
        }
        let end = self.times.last().copied().unwrap_or(0.0);
        let cut =
            if fraction > 0.0 { self.times.partition_point(|&t| t < (1.0 - fraction) * end) } else { self.times.len() };
        let mut head = self.clone();
        head.times.truncate(cut);
        head.voltages.truncate(cut);
        for c in &mut head.channels {
            c.values.retain(|&(row, _)| row < cut);
        }
        if head.measurements() == 0 {
            return Err(CalibrateError::invalid(
                "--holdout-fraction",
                format!("{fraction} leaves no measurement of {} to fit", self.file),
            ));
        }
        Ok((head, cut))
    }
}

/// The weighted RMS error of `log`'s measurements from row `from` on, replayed through
/// `fields` at `values`: `sqrt(mean(((measured - simulated) / w_c)^2))`, where `w_c` is
/// the weight of the same channel in `weights` (the fitted log's shared weights), or the
/// channel's own spread when `weights` lacks it. `None` when there is nothing to score; NaN
/// when the replay broke down before the end. Also the number of values scored.
///
/// # Errors
/// The scenario's refusal of the values.
pub fn holdout_error(
    fields: &ScenarioFields,
    kind: FrictionKind,
    values: &[f64],
    log: &DriveLog,
    from: usize,
    weights: &DriveLog,
) -> Result<(Option<f64>, usize), CalibrateError> {
    let own = shared_weights(log);
    let problem = LogProblem { fields, log, kind };
    let (_, simulated) = problem.simulate(values)?;
    let mut sum = 0.0;
    let mut count = 0usize;
    for ((c, sim), mine) in log.channels.iter().zip(&simulated.values).zip(&own.channels) {
        let w = weights.channels.iter().find(|w| w.name == c.name).map_or(mine.sigma, |w| w.sigma);
        for &(row, measured) in c.values.iter().filter(|(row, _)| *row >= from) {
            sum += ((measured - sim[row]) / w).powi(2);
            count += 1;
        }
    }
    Ok(((count > 0).then(|| (sum / count as f64).sqrt()), count))
}
