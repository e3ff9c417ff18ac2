//! The `[sweep]` table: a grid of any numeric fields (`[[sweep.axis]]`, each a key path and
//! its values; axes combine, every point of their product is one run). The paper's slope
//! sweep is one such axis, on `environment.terrain.slope_deg` of an inclined plane.

use serde::{Deserialize, Serialize};

/// A grid study of the scenario: one run at every point of the grid its axes span (the last
/// axis varies fastest).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SweepTable")]
pub struct SweepConfig {
    /// The axes, as `[[sweep.axis]]` entries in order.
    pub axis: Vec<SweepAxis>,
}

/// The key path of an inclined plane's slope: the axis of a slope sweep.
pub const SLOPE_PATH: &str = "environment.terrain.slope_deg";

/// One axis of a grid: a key path (as in `[[monte_carlo.vary]]`) and its values, listed
/// (`values`) or a range (`from`, `to`, `step`: `from + k step` up to `to`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepAxis {
    /// Key path of a numeric field (`[*]` for every element of an array).
    pub path: String,
    /// The values, in order.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<f64>>,
    /// First value of a range.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from: Option<f64>,
    /// Last value of a range (included when a step lands on it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to: Option<f64>,
    /// Step of a range, > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step: Option<f64>,
}

impl SweepAxis {
    /// The axis of `path` from `from` to `to` in steps of `step`.
    #[must_use]
    pub fn range(path: &str, from: f64, to: f64, step: f64) -> Self {
        Self { path: path.to_string(), values: None, from: Some(from), to: Some(to), step: Some(step) }
    }
}

/// The table as a file holds it: the axes, and the keys of the slope-sweep shorthand that
/// files written before the grid may still hold, read only to say what to write instead.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepTable {
    #[serde(default)]
    from_deg: Option<toml::Value>,
    #[serde(default)]
    to_deg: Option<toml::Value>,
    #[serde(default)]
    step_deg: Option<toml::Value>,
    #[serde(default)]
    uphill_deg: Option<toml::Value>,
    #[serde(default)]
    axis: Vec<SweepAxis>,
}

impl TryFrom<SweepTable> for SweepConfig {
    type Error = String;

    fn try_from(table: SweepTable) -> Result<Self, String> {
        let shorthand = [
            ("from_deg", &table.from_deg),
            ("to_deg", &table.to_deg),
            ("step_deg", &table.step_deg),
            ("uphill_deg", &table.uphill_deg),
        ];
        let given: Vec<String> =
            shorthand.iter().filter(|(_, value)| value.is_some()).map(|(key, _)| format!("`{key}`")).collect();
        if given.is_empty() {
            return Ok(Self { axis: table.axis });
        }
        // The file's own numbers where it gives them, so that the text can be copied as it is.
        let value =
            |given: &Option<toml::Value>, missing: &str| given.as_ref().map_or(missing.into(), |v| v.to_string());
        Err(format!(
            "{}: the old slope-sweep shorthand, no longer read (a slope sweep is a grid of one axis now). \
             Write instead of it [[sweep.axis]] with path = \"{SLOPE_PATH}\", from = {}, to = {}, step = {} \
             (one key a line), and put uphill_deg = {} in [environment.terrain] beside kind = \"inclined-plane\" \
             (its slope_deg is replaced at each point; docs/monte-carlo.md)",
            given.join(", "),
            value(&table.from_deg, "<first slope, deg>"),
            value(&table.to_deg, "<last slope, deg>"),
            value(&table.step_deg, "<step, deg>"),
            value(&table.uphill_deg, "<direction of steepest ascent, deg from north>"),
        ))
    }
}
