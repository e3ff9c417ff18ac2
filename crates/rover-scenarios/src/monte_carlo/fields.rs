//! Numeric fields of a scenario named by key path, set to any values and built: what a
//! study varies and a calibration fits, with each field's valid range found from the
//! scenario's own validation ([`ScenarioFields::valid_range`]).

use toml::Table;

use super::key_path;
use crate::{FrictionKind, Prepared, Scenario, ScenarioError};

/// A scenario and the fields, by key path, that callers set.
#[derive(Debug, Clone)]
pub struct ScenarioFields {
    doc: Table,
    kind: FrictionKind,
    fields: Vec<(String, key_path::Target)>,
}

impl ScenarioFields {
    /// The fields of `scenario` built with `kind`.
    ///
    /// # Errors
    /// The scenario's own errors (it must be valid as it is).
    pub fn new(scenario: &Scenario, kind: FrictionKind) -> Result<Self, ScenarioError> {
        crate::prepare(scenario, kind)?;
        let doc = match toml::Value::try_from(scenario) {
            Ok(toml::Value::Table(doc)) => doc,
            _ => {
                return Err(ScenarioError::Invalid {
                    path: "scenario".into(),
                    message: "cannot be written as TOML (a non-finite number?)".into(),
                });
            }
        };
        Ok(Self { doc, kind, fields: Vec::new() })
    }

    /// Adds the field(s) `pattern` names (`[*]` for every element of an array), which must
    /// hold decimal numbers; returns its index.
    ///
    /// # Errors
    /// A message (starting with the path) when it names no field, a table, an array, a
    /// string, a boolean or an integer.
    pub fn add(&mut self, pattern: &str) -> Result<usize, String> {
        let target = key_path::resolve(&self.doc, pattern)?;
        if target.integer {
            return Err(format!("{pattern} holds whole numbers, which cannot be fitted"));
        }
        self.fields.push((pattern.to_string(), target));
        Ok(self.fields.len() - 1)
    }

    /// The labels (key paths as given), in order.
    #[must_use]
    pub fn labels(&self) -> Vec<&str> {
        self.fields.iter().map(|(l, _)| l.as_str()).collect()
    }

    /// The value field `index` has in the scenario (its first element's, for `[*]`).
    #[must_use]
    pub fn value(&self, index: usize) -> Option<f64> {
        let path = self.fields.get(index)?.1.paths.first()?;
        match crate::value_at(&self.doc, path) {
            Ok(Some(toml::Value::Float(v))) => Some(*v),
            _ => None,
        }
    }

    /// The scenario with every field set to its value in `values` (one per field).
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming the field the scenario's validation refuses.
    pub fn scenario(&self, values: &[f64]) -> Result<Scenario, ScenarioError> {
        let mut doc = self.doc.clone();
        for ((_, target), &value) in self.fields.iter().zip(values) {
            for path in &target.paths {
                key_path::set(&mut doc, path, value, false);
            }
        }
        toml::Value::Table(doc).try_into().map_err(|e: toml::de::Error| ScenarioError::Invalid {
            path: "scenario".into(),
            message: e.to_string().trim().replace('\n', " "),
        })
    }

    /// [`ScenarioFields::scenario`] validated and built.
    ///
    /// # Errors
    /// As [`crate::prepare`].
    pub fn build(&self, values: &[f64]) -> Result<(Scenario, Prepared), ScenarioError> {
        let scenario = self.scenario(values)?;
        let prepared = crate::prepare(&scenario, self.kind)?;
        Ok((scenario, prepared))
    }

    /// Whether the scenario with field `index` alone set to `value` is valid.
    ///
    /// # Errors
    /// The validation's error.
    pub fn check(&self, index: usize, value: f64) -> Result<(), ScenarioError> {
        let mut values: Vec<f64> = (0..self.fields.len()).map(|k| self.value(k).unwrap_or(0.0)).collect();
        values[index] = value;
        self.build(&values).map(drop)
    }

    /// The valid range of field `index` around `centre` (valid): [`valid_range`] on
    /// [`ScenarioFields::check`].
    #[must_use]
    pub fn valid_range(&self, index: usize, centre: f64, spread: f64) -> (f64, f64) {
        valid_range(|x| self.check(index, x).is_ok(), centre, spread, false)
    }
}

/// The valid range of a field around `centre` (valid), as far as `2^6` spreads either
/// side: found by doubling, then bisection to 1e-12 of the edge or the spread. In log
/// space (`centre` and the result's ends are then logarithms' exponentials) for a log-normal.
/// `ok(x)` says whether the value `x` (or `exp(x)` in log space) is valid.
pub fn valid_range(ok: impl Fn(f64) -> bool, centre: f64, spread: f64, log: bool) -> (f64, f64) {
    let value = |x: f64| if log { x.exp() } else { x };
    let edge = |direction: f64| -> f64 {
        let mut inside = centre;
        let mut outside = None;
        for k in 0..7 {
            let probe = centre + direction * spread * f64::from(1 << k);
            if ok(probe) {
                inside = probe;
            } else {
                outside = Some(probe);
                break;
            }
        }
        let Some(mut outside) = outside else { return direction * f64::INFINITY };
        // To 1e-12 of the larger of the edge and the spread (an edge at 0 is met to 1e-12 spreads).
        let tolerance = 1e-12 * inside.abs().max(outside.abs()).max(spread);
        while (outside - inside).abs() > tolerance {
            let middle = 0.5 * (inside + outside);
            if ok(middle) { inside = middle } else { outside = middle }
        }
        value(inside)
    };
    let low = edge(-1.0);
    let high = edge(1.0);
    (if log && low == f64::NEG_INFINITY { 0.0 } else { low }, high)
}
