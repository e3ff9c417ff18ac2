//! Studies: a scenario run once per sample, with the fields of its `[monte_carlo]` table
//! drawn from their distributions, or once per point of the grid its `[[sweep.axis]]`
//! entries span (`docs/monte-carlo.md`). Both run, shard and merge the same way.
//!
//! [`Study::new`] checks everything first: every key path names a numeric field, every
//! distribution's support lies in that field's valid range (found by asking the scenario's
//! own validation, so that the range is the one `rover run` enforces), and normal and
//! log-normal distributions are truncated to that range by inverse-CDF sampling (which keeps
//! the strata of Latin-hypercube and Sobol designs). Sample `i`'s values depend only on the
//! table and `i` ([`rover_uncertainty::Design`]), so samples can run on any machine in any
//! order ([`shard`]) and give the same bytes.

pub mod aggregate;
mod columns;
mod config;
mod fields;
pub mod files;
mod key_path;
pub mod shard;

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use toml::Table;

use rover_uncertainty::{Design, Distribution, Matrix, Role};

pub use config::{MonteCarloConfig, Sampling, VaryConfig};
pub use fields::{ScenarioFields, valid_range};

use crate::run::{Discard, RunObserver, RunSummary, run_prepared};
use crate::{FrictionKind, Prepared, Scenario, ScenarioError};

/// A planned study: the scenario, its varied fields and the design, all checked.
#[derive(Debug, Clone)]
pub struct Study {
    /// The scenario without its `[monte_carlo]` or `[sweep]` table (what each run changes).
    base: Scenario,
    /// `base` as TOML, into which each run's values are written.
    doc: Table,
    plan: Plan,
    fields: Vec<Field>,
    kind: FrictionKind,
    /// The scenario file (with its `[monte_carlo]` table) as `rover show` would print it.
    scenario_toml: String,
    hash: String,
}

/// Where the runs' values come from.
#[derive(Debug, Clone)]
enum Plan {
    /// Drawn: the `[monte_carlo]` table and its design.
    Sampled { config: MonteCarloConfig, design: Design },
    /// Every point of a grid: each axis's values; the last axis varies fastest.
    Grid { axes: Vec<Vec<f64>> },
}

/// One varied field, resolved.
#[derive(Debug, Clone)]
struct Field {
    /// The key path as written (a column name).
    label: String,
    /// The concrete paths (`[*]` expanded).
    paths: Vec<String>,
    integer: bool,
    /// Its distribution (a sampled study's fields).
    distribution: Option<Distribution>,
    /// The entry as the file gives it, for the page.
    description: String,
}

/// One finished sample: its index, its values (one per varied field) and its run's summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleRow {
    /// Sample index, from 0.
    pub sample: usize,
    /// The varied fields' values, in the order of `[[monte_carlo.vary]]`.
    pub values: Vec<f64>,
    /// The run's summary.
    pub summary: RunSummary,
}

/// A sample ready to run: its values written into the scenario, checked and built.
#[derive(Debug)]
pub struct PreparedSample {
    /// Sample index.
    pub sample: usize,
    /// The varied fields' values.
    pub values: Vec<f64>,
    /// The sample's scenario.
    pub scenario: Scenario,
    prepared: Prepared,
    kind: FrictionKind,
}

impl PreparedSample {
    /// Runs it (no time series unless `observer` records them).
    ///
    /// # Errors
    /// The run's errors (an interruption among them).
    pub fn run(self, observer: &mut dyn RunObserver) -> Result<SampleRow, ScenarioError> {
        let summary = run_prepared(&self.scenario, self.kind, self.prepared, observer)?;
        Ok(SampleRow { sample: self.sample, values: self.values, summary })
    }
}

impl Study {
    /// Plans the study of `scenario` with `kind`: its `[monte_carlo]` table, or the grid of
    /// its `[[sweep.axis]]` entries.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming the `monte_carlo.*` or `sweep.axis[k].*` entry at
    /// fault and, for a value outside a field's range, the field's own rule.
    pub fn new(scenario: &Scenario, kind: FrictionKind) -> Result<Self, ScenarioError> {
        if scenario.monte_carlo.is_none()
            && let Some(sweep) = &scenario.sweep
        {
            return Self::grid(scenario, &sweep.axis, kind);
        }
        let config = scenario
            .monte_carlo
            .clone()
            .ok_or_else(|| invalid("monte_carlo", "the scenario has no [monte_carlo] table and no [[sweep.axis]]"))?;
        if scenario.sweep.is_some() {
            return Err(invalid("monte_carlo", "a scenario has either a [sweep] or a [monte_carlo] table, not both"));
        }
        if config.samples == 0 {
            return Err(invalid("monte_carlo.samples", "must be at least 1, got 0"));
        }
        if config.vary.is_empty() {
            return Err(invalid("monte_carlo.vary", "give at least one [[monte_carlo.vary]] entry"));
        }
        if config.bootstrap == 0 {
            return Err(invalid("monte_carlo.bootstrap", "must be at least 1, got 0"));
        }
        if i64::try_from(config.seed).is_err() {
            return Err(invalid("monte_carlo.seed", &format!("must be at most {}, got {}", i64::MAX, config.seed)));
        }
        let design = Design::new(config.sampling, config.seed, config.samples, config.vary.len())
            .map_err(|e| crate::error::at("monte_carlo", e))?;
        let mut study = Self::empty(scenario, kind, Plan::Sampled { config: config.clone(), design })?;
        for (index, vary) in config.vary.iter().enumerate() {
            let field = study.plan_field(index, vary)?;
            study.fields.push(field);
        }
        study.check_distinct("monte_carlo.vary")?;
        Ok(study)
    }

    /// The grid study of `axes`.
    fn grid(scenario: &Scenario, axes: &[crate::SweepAxis], kind: FrictionKind) -> Result<Self, ScenarioError> {
        if axes.is_empty() {
            return Err(invalid("sweep.axis", "give at least one [[sweep.axis]] entry"));
        }
        let mut study = Self::empty(scenario, kind, Plan::Grid { axes: Vec::new() })?;
        let mut values = Vec::new();
        let mut points: usize = 1;
        for (index, axis) in axes.iter().enumerate() {
            let (field, axis_values) = study.plan_axis(index, axis)?;
            points = points.saturating_mul(axis_values.len());
            if points > MAX_GRID_POINTS {
                return Err(invalid("sweep.axis", &format!("the grid has more than {MAX_GRID_POINTS} points")));
            }
            study.fields.push(field);
            values.push(axis_values);
        }
        study.plan = Plan::Grid { axes: values };
        study.check_distinct("sweep.axis")?;
        Ok(study)
    }

    /// The study with no fields yet: the base scenario, checked, as TOML.
    fn empty(scenario: &Scenario, kind: FrictionKind, plan: Plan) -> Result<Self, ScenarioError> {
        let mut base = scenario.clone();
        base.monte_carlo = None;
        base.sweep = None;
        // The base scenario itself must be valid: every range below is relative to it.
        crate::prepare(&base, kind)?;
        let doc = match toml::Value::try_from(&base) {
            Ok(toml::Value::Table(doc)) => doc,
            _ => return Err(invalid("monte_carlo", "the scenario cannot be written as TOML (a non-finite number?)")),
        };
        let scenario_toml = crate::to_toml(scenario)?;
        let hash = scenario_hash(&scenario_toml, kind);
        Ok(Self { base, doc, plan, fields: Vec::new(), kind, scenario_toml, hash })
    }

    /// No field may be varied twice.
    fn check_distinct(&self, table: &str) -> Result<(), ScenarioError> {
        let mut labels: Vec<&str> = self.fields.iter().map(|f| f.label.as_str()).collect();
        labels.sort_unstable();
        if let Some(pair) = labels.windows(2).find(|w| w[0] == w[1]) {
            return Err(invalid(table, &format!("{} is varied twice", pair[0])));
        }
        Ok(())
    }

    /// The number of runs (for Sobol sampling, `samples * (fields + 2)`).
    #[must_use]
    pub fn runs(&self) -> usize {
        match &self.plan {
            Plan::Sampled { design, .. } => design.runs(),
            Plan::Grid { axes } => axes.iter().map(Vec::len).product(),
        }
    }

    /// Whether the study is a grid (`[[sweep.axis]]`) rather than sampled.
    #[must_use]
    pub fn is_grid(&self) -> bool {
        matches!(self.plan, Plan::Grid { .. })
    }

    /// The design: `random`, `latin-hypercube`, `sobol` or `grid`.
    #[must_use]
    pub fn design_name(&self) -> &'static str {
        match &self.plan {
            Plan::Sampled { config, .. } => match config.sampling {
                Sampling::Random => "random",
                Sampling::LatinHypercube => "latin-hypercube",
                Sampling::Sobol => "sobol",
            },
            Plan::Grid { .. } => "grid",
        }
    }

    /// The sampling of a sampled study.
    #[must_use]
    pub fn sampling(&self) -> Option<Sampling> {
        match &self.plan {
            Plan::Sampled { config, .. } => Some(config.sampling),
            Plan::Grid { .. } => None,
        }
    }

    /// The `[monte_carlo]` table of a sampled study.
    #[must_use]
    pub fn monte_carlo(&self) -> Option<&MonteCarloConfig> {
        match &self.plan {
            Plan::Sampled { config, .. } => Some(config),
            Plan::Grid { .. } => None,
        }
    }

    /// The name of the table of runs: `samples.csv`, or `sweep.csv` for a grid.
    #[must_use]
    pub fn table_name(&self) -> &'static str {
        if self.is_grid() { "sweep.csv" } else { "samples.csv" }
    }

    /// Each varied field's key path and its entry as the file gives it.
    #[must_use]
    pub fn field_descriptions(&self) -> Vec<(&str, &str)> {
        self.fields.iter().map(|f| (f.label.as_str(), f.description.as_str())).collect()
    }

    /// The friction model.
    #[must_use]
    pub fn kind(&self) -> FrictionKind {
        self.kind
    }

    /// The scenario without its `[monte_carlo]` table.
    #[must_use]
    pub fn base(&self) -> &Scenario {
        &self.base
    }

    /// The varied fields' key paths as written, in order.
    #[must_use]
    pub fn labels(&self) -> Vec<&str> {
        self.fields.iter().map(|f| f.label.as_str()).collect()
    }

    /// The scenario file as canonical TOML (with its `[monte_carlo]` table).
    #[must_use]
    pub fn scenario_toml(&self) -> &str {
        &self.scenario_toml
    }

    /// SHA-256 of the canonical scenario and the friction model, hex: parts of one study
    /// carry the same hash.
    #[must_use]
    pub fn hash(&self) -> &str {
        &self.hash
    }

    /// Which matrix of the design run `sample` belongs to (Saltelli's A, B, AB_k for Sobol
    /// sampling).
    #[must_use]
    pub fn role(&self, sample: usize) -> Role {
        match &self.plan {
            Plan::Sampled { design, .. } => design.role(sample),
            Plan::Grid { .. } => Role::Base { row: sample },
        }
    }

    /// The varied fields' values of run `sample`.
    #[must_use]
    pub fn values(&self, sample: usize) -> Vec<f64> {
        match &self.plan {
            Plan::Sampled { design, .. } => {
                let mut unit = vec![0.0; self.fields.len()];
                design.unit_point(sample, &mut unit);
                self.fields.iter().zip(&unit).map(|(field, &u)| field.value(u)).collect()
            }
            Plan::Grid { axes } => {
                // Mixed radix, the last axis fastest.
                let mut rest = sample;
                let mut values = vec![0.0; axes.len()];
                for (value, axis) in values.iter_mut().zip(axes).rev() {
                    *value = axis[rest % axis.len()];
                    rest /= axis.len();
                }
                values
            }
        }
    }

    /// Run `sample`'s values written into the scenario, checked and built, ready to run.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] if the values together make an invalid scenario (each alone
    /// is valid, but two fields can constrain each other).
    pub fn prepare(&self, sample: usize) -> Result<PreparedSample, ScenarioError> {
        let values = self.values(sample);
        let assignments = self.fields.iter().zip(&values).map(|(f, &v)| (f.paths.as_slice(), v, f.integer));
        match self.build(assignments) {
            Ok((scenario, prepared)) => Ok(PreparedSample { sample, values, scenario, prepared, kind: self.kind }),
            Err(ScenarioError::Invalid { path, message }) => Err(ScenarioError::Invalid {
                path: format!("monte_carlo sample {sample}: {path}"),
                message: format!("{message} (the sample's values: {})", self.describe(&values)),
            }),
            Err(other) => Err(other),
        }
    }

    /// The scenario of run `sample`.
    ///
    /// # Errors
    /// As [`Study::prepare`].
    pub fn scenario(&self, sample: usize) -> Result<Scenario, ScenarioError> {
        self.prepare(sample).map(|p| p.scenario)
    }

    /// Runs sample `sample` (no time series unless `observer` records them).
    ///
    /// # Errors
    /// As [`Study::prepare`], and the run's own errors (an interruption among them).
    pub fn run(&self, sample: usize, observer: &mut dyn RunObserver) -> Result<SampleRow, ScenarioError> {
        self.prepare(sample)?.run(observer)
    }

    /// Runs sample `sample` without recording anything.
    ///
    /// # Errors
    /// As [`Study::run`].
    pub fn run_quietly(&self, sample: usize) -> Result<SampleRow, ScenarioError> {
        self.run(sample, &mut Discard)
    }

    /// `path = value, ...`.
    fn describe(&self, values: &[f64]) -> String {
        let pairs: Vec<String> = self.fields.iter().zip(values).map(|(f, v)| format!("{} = {v}", f.label)).collect();
        pairs.join(", ")
    }

    /// The base scenario with each (paths, value, integer) of `assignments` written in, read
    /// back and built: what `rover run` would accept.
    fn build<'a>(
        &self,
        assignments: impl Iterator<Item = (&'a [String], f64, bool)>,
    ) -> Result<(Scenario, Prepared), ScenarioError> {
        let mut doc = self.doc.clone();
        for (paths, value, integer) in assignments {
            for path in paths {
                key_path::set(&mut doc, path, value, integer);
            }
        }
        let scenario: Scenario = toml::Value::Table(doc)
            .try_into()
            .map_err(|e: toml::de::Error| invalid("monte_carlo", e.to_string().trim().replace('\n', " ").as_str()))?;
        let prepared = crate::prepare(&scenario, self.kind)?;
        Ok((scenario, prepared))
    }

    /// Whether the base scenario with only `target` (not yet planned) set to `value` is valid.
    fn check_one(&self, target: &key_path::Target, value: f64) -> Result<(), ScenarioError> {
        self.build(std::iter::once((target.paths.as_slice(), value, target.integer))).map(drop)
    }

    /// `value` of the field `label` (`target`) checked for entry key `at`: finite, whole for
    /// an integer field, and inside the field's valid range.
    fn check_value(&self, at: &str, label: &str, target: &key_path::Target, value: f64) -> Result<(), ScenarioError> {
        if !value.is_finite() {
            return Err(invalid(at, &format!("must be finite ({label}), got {value}")));
        }
        if target.integer && value.fract() != 0.0 {
            return Err(invalid(at, &format!("must be a whole number ({label} takes whole numbers), got {value}")));
        }
        self.check_one(target, value)
            .map_err(|e| invalid(at, &format!("{value} is outside the valid range of {label}: {e}")))
    }

    /// Resolves entry `index` and checks its distribution against the field's range.
    fn plan_field(&self, index: usize, vary: &VaryConfig) -> Result<Field, ScenarioError> {
        let at = |key: &str| format!("monte_carlo.vary[{index}].{key}");
        let label = vary.path().to_string();
        let target = key_path::resolve(&self.doc, &label).map_err(|message| invalid(&at("path"), &message))?;
        let check = |key: &str, value: f64| self.check_value(&at(key), &label, &target, value);
        let entry = format!("monte_carlo.vary[{index}]");
        let validate = |d: &Distribution| d.validate().map_err(|e| crate::error::at(&entry, e));
        if target.integer && !matches!(vary, VaryConfig::Choice { .. }) {
            return Err(invalid(
                &at("distribution"),
                &format!("{label} takes whole numbers: use distribution = \"choice\" with values"),
            ));
        }
        let distribution = match vary {
            VaryConfig::Uniform { low, high, .. } => {
                let distribution = Distribution::Uniform { low: *low, high: *high };
                validate(&distribution)?;
                check("low", *low)?;
                check("high", *high)?;
                distribution
            }
            VaryConfig::Choice { values, .. } => {
                let distribution = Distribution::Choice { values: values.clone() };
                validate(&distribution)?;
                for (k, &value) in values.iter().enumerate() {
                    check(&format!("values[{k}]"), value)?;
                }
                distribution
            }
            VaryConfig::Normal { mean, sd, low, high, .. } => {
                let loose = Distribution::Normal { mean: *mean, sd: *sd, low: f64::NEG_INFINITY, high: f64::INFINITY };
                validate(&loose)?;
                check("mean", *mean)?;
                let (valid_low, valid_high) = self.valid_range(&target, *mean, *sd, false);
                let (low, high) = truncation(&at, *low, *high, valid_low, valid_high, &check)?;
                // The truncated one again: its interval must hold some probability.
                let truncated = Distribution::Normal { mean: *mean, sd: *sd, low, high };
                validate(&truncated)?;
                truncated
            }
            VaryConfig::Lognormal { mu, sigma, low, high, .. } => {
                let loose = Distribution::LogNormal { mu: *mu, sigma: *sigma, low: 0.0, high: f64::INFINITY };
                validate(&loose)?;
                let median = mu.exp();
                check("mu", median).map_err(|_| {
                    invalid(&at("mu"), &format!("the median exp(mu) = {median} is outside the valid range of {label}"))
                })?;
                let (valid_low, valid_high) = self.valid_range(&target, *mu, *sigma, true);
                let (low, high) = truncation(&at, *low, *high, valid_low.max(0.0), valid_high, &check)?;
                let truncated = Distribution::LogNormal { mu: *mu, sigma: *sigma, low, high };
                validate(&truncated)?;
                truncated
            }
        };
        let description = describe_vary(vary);
        Ok(Field { label, paths: target.paths, integer: target.integer, distribution: Some(distribution), description })
    }

    /// Resolves axis `index` of a grid and checks each of its values.
    fn plan_axis(&self, index: usize, axis: &crate::SweepAxis) -> Result<(Field, Vec<f64>), ScenarioError> {
        let at = |key: &str| format!("sweep.axis[{index}].{key}");
        let label = axis.path.clone();
        let target = key_path::resolve(&self.doc, &label).map_err(|message| invalid(&at("path"), &message))?;
        let values = match (&axis.values, axis.from, axis.to, axis.step) {
            (Some(values), None, None, None) => {
                if values.is_empty() {
                    return Err(invalid(&at("values"), "give at least one value"));
                }
                values.clone()
            }
            (None, Some(from), Some(to), Some(step)) => {
                for (key, v) in [("from", from), ("to", to), ("step", step)] {
                    if !v.is_finite() {
                        return Err(invalid(&at(key), &format!("must be finite, got {v}")));
                    }
                }
                if step <= 0.0 {
                    return Err(invalid(&at("step"), &format!("must be greater than 0, got {step}")));
                }
                if to < from {
                    return Err(invalid(&at("to"), &format!("must be at least from = {from}, got {to}")));
                }
                let count = ((to - from) / step + 1e-9).floor() + 1.0;
                if count > MAX_GRID_POINTS as f64 {
                    return Err(invalid(&at("step"), &format!("must give at most {MAX_GRID_POINTS} values")));
                }
                // From the index, so that small steps do not accumulate rounding.
                (0..count as usize).map(|k| from + k as f64 * step).collect()
            }
            _ => {
                return Err(invalid(
                    &format!("sweep.axis[{index}]"),
                    "give either values = [...] or from, to and step (not both, not part of a range)",
                ));
            }
        };
        for (k, &value) in values.iter().enumerate() {
            // A range's values run from `from` towards `to`: past its first, a value outside
            // the field's range is one that `to` lets in.
            let key = match (&axis.values, k) {
                (Some(_), _) => format!("values[{k}]"),
                (None, 0) => "from".into(),
                (None, _) => "to".into(),
            };
            self.check_value(&at(&key), &label, &target, value)?;
        }
        let description = match (&axis.values, axis.from, axis.to, axis.step) {
            (Some(v), ..) => format!("values = {v:?}"),
            (None, Some(from), Some(to), Some(step)) => format!("from {from} to {to} in steps of {step}"),
            _ => String::new(),
        };
        Ok((Field { label, paths: target.paths, integer: target.integer, distribution: None, description }, values))
    }

    /// The valid range of a field around `centre` (valid), as far as `2^6` spreads either
    /// side (beyond that, truncation changes the distribution by less than 1e-300): found by
    /// doubling, then bisection to 1e-12 of the edge or the spread. In log space for a log-normal.
    fn valid_range(&self, target: &key_path::Target, centre: f64, spread: f64, log: bool) -> (f64, f64) {
        let value = |x: f64| if log { x.exp() } else { x };
        valid_range(|x| self.check_one(target, value(x)).is_ok(), centre, spread, log)
    }
}

/// The most points a grid may have.
pub const MAX_GRID_POINTS: usize = 10_000_000;

/// A `[[monte_carlo.vary]]` entry in words, for the page.
fn describe_vary(vary: &VaryConfig) -> String {
    let bounds = |low: &Option<f64>, high: &Option<f64>| match (low, high) {
        (None, None) => ", truncated to the field's valid range".to_string(),
        (l, h) => format!(
            ", truncated to [{}, {}]",
            l.map_or("its valid minimum".into(), |v| v.to_string()),
            h.map_or("its valid maximum".into(), |v| v.to_string())
        ),
    };
    match vary {
        VaryConfig::Uniform { low, high, .. } => format!("uniform on [{low}, {high}]"),
        VaryConfig::Normal { mean, sd, low, high, .. } => format!("normal, mean {mean}, sd {sd}{}", bounds(low, high)),
        VaryConfig::Lognormal { mu, sigma, low, high, .. } => {
            format!("log-normal, ln of it normal with mean {mu} and sd {sigma}{}", bounds(low, high))
        }
        VaryConfig::Choice { values, .. } => format!("one of {values:?}"),
    }
}

impl Field {
    fn value(&self, u: f64) -> f64 {
        let x = self.distribution.as_ref().map_or(f64::NAN, |d| d.quantile(u));
        if self.integer { x.round() } else { x }
    }
}

/// The truncation of a normal or log-normal: the user's `low` and `high` (each a valid value)
/// or the field's valid range.
fn truncation(
    at: &dyn Fn(&str) -> String,
    low: Option<f64>,
    high: Option<f64>,
    valid_low: f64,
    valid_high: f64,
    check: &dyn Fn(&str, f64) -> Result<(), ScenarioError>,
) -> Result<(f64, f64), ScenarioError> {
    let low = match low {
        Some(low) => {
            check("low", low)?;
            low
        }
        None => valid_low,
    };
    let high = match high {
        Some(high) => {
            check("high", high)?;
            high
        }
        None => valid_high,
    };
    if low >= high {
        return Err(invalid(&at("high"), &format!("must be greater than low = {low}, got {high}")));
    }
    Ok((low, high))
}

/// The name of run `sample`'s matrix in a Sobol design (`A`, `B`, `AB3` with fields from 1).
#[must_use]
pub fn matrix_name(role: &Role) -> String {
    match role {
        Role::Base { .. } => String::new(),
        Role::Saltelli { matrix: Matrix::A, .. } => "A".into(),
        Role::Saltelli { matrix: Matrix::B, .. } => "B".into(),
        Role::Saltelli { matrix: Matrix::Ab(k), .. } => format!("AB{}", k + 1),
    }
}

/// SHA-256 (hex) of the canonical scenario text and the friction model's name.
#[must_use]
pub fn scenario_hash(scenario_toml: &str, kind: FrictionKind) -> String {
    let mut hasher = Sha256::new();
    hasher.update(scenario_toml.as_bytes());
    hasher.update(b"\0friction=");
    hasher.update(kind.name().as_bytes());
    hasher.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

fn invalid(path: &str, message: &str) -> ScenarioError {
    ScenarioError::Invalid { path: path.to_string(), message: message.to_string() }
}
