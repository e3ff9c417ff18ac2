//! Drive logs: the commanded voltages and measured channels of a run, replayed through the
//! scenario's simulation (the runner of `rover run`, [`rover_scenarios::run_prepared`]) to
//! fit any numeric fields of the scenario.
//!
//! The simulation starts at `t = 0` from the scenario's initial state, takes the logged
//! voltages with a zero-order hold (row `k`'s `V_1..V_n` from `t_k` until `t_(k+1)`; the
//! first row's also before `t_0`), and runs to the last logged time. The residual of
//! channel `c` at logged time `t_k` is `(measured - simulated) / sigma_c`, the simulated
//! value linearly interpolated between the two control instants around `t_k` (exact when
//! the log's times are on the control grid).

use std::path::Path;

use rover_scenarios::monte_carlo::ScenarioFields;
use rover_scenarios::output::{RowLayout, for_each_value, timeseries_header};
use rover_scenarios::{ControlStatus, Controller, FrictionKind, RunObserver, Scenario, ScenarioError, run_prepared};
use rover_sim::{Simulation, Snapshot};
use serde::{Deserialize, Serialize};

use crate::CalibrateError;
use crate::csv::Table;
use crate::fit::{Parameter, Residuals};

/// The smallest finite-difference step of a drive log's fit, as a fraction of each bound
/// width ([`crate::FitOptions::step`]): the replay's adaptive integrator (tolerance 1e-4 by
/// default) makes its outputs noisy at that level, and a smaller step differentiates the
/// noise (docs/calibration.md, "Jacobians").
pub const LOG_STEP: f64 = 1e-3;

/// One measured channel of a log.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Channel {
    /// Its name, a column of `timeseries.csv` (`u`, `omega_2`, `i_1`, `x`, ...).
    pub name: String,
    /// Its index among the time-series columns.
    #[serde(skip)]
    pub column: usize,
    /// `(row, value)` of every logged value (empty cells are missing).
    #[serde(skip)]
    pub values: Vec<(usize, f64)>,
    /// The noise standard deviation used as its weight.
    pub sigma: f64,
    /// Whether `sigma` was given (`--sigma`) or estimated from the residuals.
    pub sigma_given: bool,
}

/// A drive log.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveLog {
    /// The file's name.
    pub file: String,
    /// Logged times (s), strictly increasing, from 0 on.
    pub times: Vec<f64>,
    /// `voltages[k]`: `V_1..V_n` of row `k`.
    pub voltages: Vec<Vec<f64>>,
    /// The measured channels.
    pub channels: Vec<Channel>,
}

impl DriveLog {
    /// Reads the log at `path` for a rover of `wheels` wheels (`sinkage` when the friction
    /// model reports sinkage columns).
    ///
    /// # Errors
    /// [`CalibrateError`] naming the file, line and column: `t` or a `V_k` missing, a `V`
    /// column count other than `wheels`, a time not after the previous one or negative, a
    /// value that is not a finite number, a column that is not a time-series column, no
    /// measured channel.
    pub fn read(path: &Path, wheels: usize, sinkage: bool) -> Result<Self, CalibrateError> {
        Self::from_table(&Table::read(path)?, wheels, sinkage)
    }

    /// As [`DriveLog::read`], from text named `file`.
    ///
    /// # Errors
    /// As [`DriveLog::read`].
    pub fn parse(text: &str, file: &str, wheels: usize, sinkage: bool) -> Result<Self, CalibrateError> {
        Self::from_table(&Table::parse(text, file)?, wheels, sinkage)
    }

    fn from_table(table: &Table, wheels: usize, sinkage: bool) -> Result<Self, CalibrateError> {
        let t = table.required("t")?;
        let v_columns: Vec<&String> =
            table.header.iter().filter(|h| h.strip_prefix("V_").is_some_and(|k| k.parse::<usize>().is_ok())).collect();
        if v_columns.len() != wheels {
            return Err(CalibrateError::invalid(
                table.file.clone(),
                format!(
                    "{} voltage columns ({}) for a rover of {wheels} wheels: give V_1..V_{wheels}",
                    v_columns.len(),
                    v_columns.iter().map(|s| s.as_str()).collect::<Vec<_>>().join(", ")
                ),
            ));
        }
        let v: Vec<usize> = (1..=wheels).map(|k| table.required(&format!("V_{k}"))).collect::<Result<_, _>>()?;
        let names: Vec<String> =
            timeseries_header(&RowLayout { wheels, sinkage }).split(',').map(str::to_owned).collect();
        let mut channels = Vec::new();
        for (c, name) in table.header.iter().enumerate() {
            if c == t || v.contains(&c) {
                continue;
            }
            let column = names.iter().position(|n| n == name).ok_or_else(|| {
                CalibrateError::invalid(
                    format!("{}: column `{name}`", table.file),
                    format!(
                        "not a time-series column of this rover (docs/output.md; they are: {})",
                        names[1..].join(", ")
                    ),
                )
            })?;
            let values = table.rows.iter().enumerate().filter_map(|(r, (_, cells))| cells[c].map(|x| (r, x))).collect();
            channels.push(Channel { name: name.clone(), column, values, sigma: 1.0, sigma_given: false });
        }
        if channels.iter().all(|c| c.values.is_empty()) {
            return Err(CalibrateError::Empty {
                file: table.file.clone(),
                message: "no measured channel: give at least one time-series column besides t and V_1..V_n".into(),
            });
        }
        let mut times = Vec::with_capacity(table.rows.len());
        let mut voltages = Vec::with_capacity(table.rows.len());
        for row in 0..table.rows.len() {
            let time = table.value(row, t)?;
            if time < 0.0 {
                return Err(table.error(row, t, format!("times start at 0 or later, got {time}")));
            }
            if let Some(&previous) = times.last()
                && time <= previous
            {
                return Err(table.error(row, t, format!("time must increase: {time} after {previous}")));
            }
            times.push(time);
            voltages.push(v.iter().map(|&c| table.value(row, c)).collect::<Result<Vec<f64>, _>>()?);
        }
        Ok(Self { file: table.file.clone(), times, voltages, channels })
    }

    /// The number of measured values.
    #[must_use]
    pub fn measurements(&self) -> usize {
        self.channels.iter().map(|c| c.values.len()).sum()
    }
}

/// The logged voltages as a [`Controller`], held between rows.
#[derive(Debug, Clone)]
pub struct Replay {
    times: Vec<f64>,
    voltages: Vec<Vec<f64>>,
}

impl Replay {
    /// The replay of `log`.
    #[must_use]
    pub fn new(log: &DriveLog) -> Self {
        Self { times: log.times.clone(), voltages: log.voltages.clone() }
    }

    /// The row in force at `t` (a 1e-9 s margin for the control grid's rounding).
    fn row(&self, t: f64) -> usize {
        self.times.partition_point(|&tk| tk <= t + 1e-9).saturating_sub(1)
    }
}

impl Controller for Replay {
    fn update(&mut self, sim: &Simulation, voltages: &mut [f64]) -> ControlStatus {
        let row = &self.voltages[self.row(sim.time())];
        voltages.iter_mut().zip(row).for_each(|(v, r)| *v = *r);
        ControlStatus::default()
    }

    fn reset(&mut self) {}

    fn inputs_hold_until(&self, t: f64, period: f64) -> Option<f64> {
        // The first control instant at or after the next row whose voltages differ.
        let now = self.row(t);
        let next = (now + 1..self.times.len()).find(|&k| self.voltages[k] != self.voltages[now])?;
        let change = self.times[next];
        let mut k = ((change - 1e-9) / period).ceil().max(0.0);
        while k * period + 1e-9 < change {
            k += 1.0;
        }
        Some(k * period)
    }
}

/// Records the time and the wanted columns of every control instant.
struct Recorder {
    columns: Vec<usize>,
    sinkage: bool,
    times: Vec<f64>,
    values: Vec<Vec<f64>>,
}

impl RunObserver for Recorder {
    fn record(&mut self, s: &Snapshot) -> Result<(), ScenarioError> {
        self.times.push(s.t);
        let mut row = vec![f64::NAN; self.columns.len()];
        for_each_value(s, self.sinkage, |index, value| {
            if let Some(j) = self.columns.iter().position(|&c| c == index) {
                row[j] = value;
            }
        });
        self.values.push(row);
        Ok(())
    }
}

/// The simulated channels of a replay at the logged times.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulated {
    /// `values[c][k]`: channel `c` at logged row `k` (NaN past the end of a run that stopped).
    pub values: Vec<Vec<f64>>,
    /// Why the run stopped early, if it did.
    pub failure: Option<String>,
}

/// A drive log and the scenario fields fitted to it.
#[derive(Debug)]
pub struct LogProblem<'a> {
    /// The scenario's fields.
    pub fields: &'a ScenarioFields,
    /// The log, with each channel's sigma.
    pub log: &'a DriveLog,
    /// The friction model.
    pub kind: FrictionKind,
}

impl LogProblem<'_> {
    /// Replays the log through the scenario with the fields at `values`.
    ///
    /// # Errors
    /// The scenario's refusal of the values.
    pub fn simulate(&self, values: &[f64]) -> Result<(Scenario, Simulated), ScenarioError> {
        let (scenario, mut prepared) = self.fields.build(values)?;
        let period = prepared.simulation.control_period();
        let end = self.log.times.last().copied().unwrap_or(0.0);
        prepared.steps = ((end - 1e-9) / period).ceil().max(0.0) as u64;
        prepared.controller = Box::new(Replay::new(self.log));
        let wheels = prepared.simulation.rover().wheel_count();
        let mut recorder = Recorder {
            columns: self.log.channels.iter().map(|c| c.column).collect(),
            sinkage: self.kind == FrictionKind::Soil,
            times: Vec::with_capacity(prepared.steps as usize + 1),
            values: Vec::with_capacity(prepared.steps as usize + 1),
        };
        debug_assert_eq!(wheels, self.log.voltages[0].len());
        let summary = run_prepared(&scenario, self.kind, prepared, &mut recorder)?;
        let values = (0..self.log.channels.len())
            .map(|c| self.log.times.iter().map(|&t| interpolate(&recorder.times, &recorder.values, c, t)).collect())
            .collect();
        Ok((scenario, Simulated { values, failure: summary.failure }))
    }

    /// The fit's parameters from `(label, low, high)` with the scenario's values as initial values.
    #[must_use]
    pub fn parameters(&self, bounds: &[(f64, f64)]) -> Vec<Parameter> {
        self.fields
            .labels()
            .iter()
            .zip(bounds)
            .enumerate()
            .map(|(k, (label, &(low, high)))| Parameter {
                name: (*label).to_string(),
                low,
                high,
                initial: self.fields.value(k).filter(|v| (low..=high).contains(v)),
            })
            .collect()
    }

    /// Unweighted residuals (measured minus simulated) per channel at `values`.
    ///
    /// # Errors
    /// As [`LogProblem::simulate`].
    pub fn raw_residuals(&self, values: &[f64]) -> Result<Vec<Vec<f64>>, ScenarioError> {
        let (_, simulated) = self.simulate(values)?;
        Ok(self
            .log
            .channels
            .iter()
            .zip(&simulated.values)
            .map(|(c, sim)| c.values.iter().map(|&(row, measured)| measured - sim[row]).collect())
            .collect())
    }
}

/// Channel `c` of the recorded run at time `t`, linear between control instants.
fn interpolate(times: &[f64], values: &[Vec<f64>], c: usize, t: f64) -> f64 {
    let k = times.partition_point(|&tk| tk < t - 1e-9);
    if k >= times.len() {
        return f64::NAN;
    }
    if (times[k] - t).abs() <= 1e-9 || k == 0 {
        return values[k][c];
    }
    let (t0, t1) = (times[k - 1], times[k]);
    let w = (t - t0) / (t1 - t0);
    values[k - 1][c] * (1.0 - w) + values[k][c] * w
}

impl Residuals for LogProblem<'_> {
    fn len(&self) -> usize {
        self.log.measurements()
    }

    fn evaluate(&self, theta: &[f64], out: &mut [f64]) -> Result<(), String> {
        let (_, simulated) = self.simulate(theta).map_err(|e| e.to_string())?;
        let mut k = 0;
        for (c, sim) in self.log.channels.iter().zip(&simulated.values) {
            for &(row, measured) in &c.values {
                // A run that broke down before the end leaves NaN: the fitter's penalty.
                out[k] = (measured - sim[row]) / c.sigma;
                k += 1;
            }
        }
        Ok(())
    }
}

impl DriveLog {
    /// Gives channel `name` the noise standard deviation `sigma` (`--sigma NAME=SIGMA`).
    ///
    /// # Errors
    /// A channel the log does not have, or a sigma that is not finite and positive.
    pub fn set_sigma(&mut self, name: &str, sigma: f64) -> Result<(), CalibrateError> {
        let at = format!("--sigma {name}");
        if !(sigma.is_finite() && sigma > 0.0) {
            return Err(CalibrateError::invalid(at, format!("must be finite and greater than 0, got {sigma}")));
        }
        let file = self.file.clone();
        let channel = self
            .channels
            .iter_mut()
            .find(|c| c.name == name)
            .ok_or_else(|| CalibrateError::invalid(at, format!("{file} has no channel `{name}`")))?;
        channel.sigma = sigma;
        channel.sigma_given = true;
        Ok(())
    }
}

/// The fields `free` (`(key path, low, high)`) of `scenario` built with `kind`, and their
/// bounds: each path must name decimal fields, and each bound must be a value the
/// scenario's validation accepts with the other fields at the scenario's values; a bound
/// that is not is refused with the field's valid range around the scenario's value
/// (bisected as studies bisect it, [`ScenarioFields::valid_range`]).
///
/// # Errors
/// [`CalibrateError::Invalid`] naming `--free PATH`, and the scenario's own errors.
pub fn free_fields(
    scenario: &Scenario,
    kind: FrictionKind,
    free: &[(String, f64, f64)],
) -> Result<(ScenarioFields, Vec<(f64, f64)>), CalibrateError> {
    if free.is_empty() {
        return Err(CalibrateError::invalid("--free", "give at least one PATH=LOW:HIGH to fit"));
    }
    let mut fields = ScenarioFields::new(scenario, kind)?;
    let mut bounds = Vec::with_capacity(free.len());
    for (label, low, high) in free {
        add_checked(&mut fields, label, *low, *high)?;
        bounds.push((*low, *high));
    }
    Ok((fields, bounds))
}

/// Adds `label` to `fields` with its bounds checked as [`free_fields`] checks them.
pub(crate) fn add_checked(fields: &mut ScenarioFields, label: &str, low: f64, high: f64) -> Result<(), CalibrateError> {
    let at = format!("--free {label}");
    if !(low.is_finite() && high.is_finite() && low < high) {
        return Err(CalibrateError::invalid(
            at,
            format!("the bounds must be finite with LOW < HIGH, got {low}:{high}"),
        ));
    }
    let index = fields.add(label).map_err(|message| CalibrateError::invalid(at.clone(), message))?;
    let current = fields.value(index).unwrap_or(0.5 * (low + high));
    for bound in [low, high] {
        if let Err(error) = fields.check(index, bound) {
            let (valid_low, valid_high) = fields.valid_range(index, current, high - low);
            return Err(CalibrateError::invalid(
                at,
                format!(
                    "the bound {bound} is outside the valid range of {label} (about [{}, {}] with the scenario's other values): {error}",
                    short(valid_low),
                    short(valid_high)
                ),
            ));
        }
    }
    Ok(())
}

/// A range's end in at most four significant digits.
fn short(value: f64) -> String {
    if value == 0.0 || !value.is_finite() || (1e-3..1e6).contains(&value.abs()) {
        format!("{}", (value * 1e4).round() / 1e4)
    } else {
        format!("{value:.3e}")
    }
}

/// A channel's weight and fit, for `estimates.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChannelFit {
    /// The channel.
    pub name: String,
    /// Measured values.
    pub n: usize,
    /// The noise standard deviation used.
    pub sigma: f64,
    /// Given (`--sigma`) or estimated from the first stage's residuals.
    pub sigma_given: bool,
    /// RMS of its unweighted residuals at the estimate.
    pub rms_residual: f64,
}

/// A drive log's fit.
#[derive(Debug, Clone)]
pub struct LogFit {
    /// The fit (of the weighted residuals).
    pub fit: crate::Fit,
    /// Per channel.
    pub channels: Vec<ChannelFit>,
    /// The scenario at the estimates.
    pub scenario: Scenario,
    /// The simulated channels at the estimates, at the logged times.
    pub simulated: Simulated,
    /// The log with the sigmas used.
    pub log: DriveLog,
}

/// Fits the fields of `fields` within `bounds` to `log`. Channels without a given sigma
/// are weighted in two stages: first by the spread of their measured values (so that
/// channels in different units weigh alike), then by the RMS of that fit's residuals on
/// them (times `sqrt(n / (n - p))`), refitted from the first estimate.
///
/// # Errors
/// The scenario's refusal of the estimates (cannot happen for values inside valid bounds).
pub fn fit_log(
    fields: &ScenarioFields,
    log: &DriveLog,
    kind: FrictionKind,
    bounds: &[(f64, f64)],
    options: &crate::FitOptions,
) -> Result<LogFit, CalibrateError> {
    let mut log = log.clone();
    let estimate_some = log.channels.iter().any(|c| !c.sigma_given);
    for c in log.channels.iter_mut().filter(|c| !c.sigma_given) {
        let n = c.values.len().max(1) as f64;
        let mean = c.values.iter().map(|v| v.1).sum::<f64>() / n;
        let sd = (c.values.iter().map(|v| (v.1 - mean).powi(2)).sum::<f64>() / n).sqrt();
        c.sigma = if sd > 0.0 { sd } else { mean.abs().max(1.0) };
    }
    let options = crate::FitOptions { parallel_jacobian: true, step: options.step.max(LOG_STEP), ..*options };
    let first = {
        let problem = LogProblem { fields, log: &log, kind };
        crate::fit(&problem, &problem.parameters(bounds), &options)
    };
    let result = if estimate_some {
        let problem = LogProblem { fields, log: &log, kind };
        let raw = problem.raw_residuals(&first.values())?;
        let n = log.measurements() as f64;
        let p = bounds.len() as f64;
        let correction = if n > p { (n / (n - p)).sqrt() } else { 1.0 };
        for (c, r) in log.channels.iter_mut().zip(&raw) {
            if !c.sigma_given && !r.is_empty() {
                let rms = (r.iter().map(|x| x * x).sum::<f64>() / r.len() as f64).sqrt() * correction;
                c.sigma = if rms > 0.0 { rms } else { c.sigma };
            }
        }
        let problem = LogProblem { fields, log: &log, kind };
        let mut parameters = problem.parameters(bounds);
        for (q, v) in parameters.iter_mut().zip(first.values()) {
            q.initial = Some(v);
        }
        let mut second = crate::fit(&problem, &parameters, &crate::FitOptions { starts: 1, ..options });
        second.evaluations += first.evaluations;
        second
    } else {
        first
    };
    finish(fields, log, kind, result)
}

/// Refits `fields` to `log` with its channels' sigmas as they are, from one start: the
/// estimates of `from` (a fit of the same fields). `from`'s evaluations are counted in.
///
/// # Errors
/// As [`fit_log`].
pub fn refit_log(
    fields: &ScenarioFields,
    log: &DriveLog,
    kind: FrictionKind,
    bounds: &[(f64, f64)],
    from: &crate::Fit,
    options: &crate::FitOptions,
) -> Result<LogFit, CalibrateError> {
    let options =
        crate::FitOptions { parallel_jacobian: true, step: options.step.max(LOG_STEP), starts: 1, ..*options };
    let problem = LogProblem { fields, log, kind };
    let mut parameters = problem.parameters(bounds);
    for (q, v) in parameters.iter_mut().zip(from.values()) {
        q.initial = Some(v);
    }
    let mut result = crate::fit(&problem, &parameters, &options);
    result.evaluations += from.evaluations;
    finish(fields, log.clone(), kind, result)
}

/// The fit's scenario, replay and channel summaries at its estimates.
fn finish(
    fields: &ScenarioFields,
    log: DriveLog,
    kind: FrictionKind,
    result: crate::Fit,
) -> Result<LogFit, CalibrateError> {
    let problem = LogProblem { fields, log: &log, kind };
    let (scenario, simulated) = problem.simulate(&result.values())?;
    let raw = problem.raw_residuals(&result.values())?;
    let channels = log
        .channels
        .iter()
        .zip(&raw)
        .map(|(c, r)| ChannelFit {
            name: c.name.clone(),
            n: r.len(),
            sigma: c.sigma,
            sigma_given: c.sigma_given,
            rms_residual: (r.iter().map(|x| x * x).sum::<f64>() / r.len().max(1) as f64).sqrt(),
        })
        .collect();
    Ok(LogFit { fit: result, channels, scenario, simulated, log })
}
