//! The `[sweep]` table: a slope range (`from_deg`, `to_deg`, `step_deg`, `uphill_deg`: the
//! paper's slope sweep), or a grid of any numeric fields (`[[sweep.axis]]`, each a key path
//! and its values; axes combine, every point of their product is one run).

use serde::{Deserialize, Serialize};

/// A parameter study of the scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SweepTable", into = "SweepTable")]
pub enum SweepConfig {
    /// The scenario on an inclined plane at each slope of a range.
    Slope(SlopeSweep),
    /// The scenario at every point of the grid the axes span (the last axis varies fastest).
    Grid(Vec<SweepAxis>),
}

impl SweepConfig {
    /// A slope sweep.
    #[must_use]
    pub const fn slope(from_deg: f64, to_deg: f64, step_deg: f64, uphill_deg: f64) -> Self {
        Self::Slope(SlopeSweep { from_deg, to_deg, step_deg, uphill_deg })
    }

    /// The slope range, for a slope sweep.
    #[must_use]
    pub fn as_slope(&self) -> Option<&SlopeSweep> {
        match self {
            Self::Slope(slope) => Some(slope),
            Self::Grid(_) => None,
        }
    }

    /// The slope range, to change, for a slope sweep.
    pub fn as_slope_mut(&mut self) -> Option<&mut SlopeSweep> {
        match self {
            Self::Slope(slope) => Some(slope),
            Self::Grid(_) => None,
        }
    }
}

/// The slope range of a slope sweep (the same as one axis on
/// `environment.terrain.slope_deg` of an inclined plane rising towards `uphill_deg`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SlopeSweep {
    /// First slope (deg), strictly between -90 and 90.
    pub from_deg: f64,
    /// Last slope (deg), at least `from_deg`, strictly below 90.
    pub to_deg: f64,
    /// Step between slopes (deg), > 0.
    pub step_deg: f64,
    /// Direction of steepest ascent (deg from north, clockwise).
    pub uphill_deg: f64,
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

/// The table as a file holds it: the four slope keys, or axes.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepTable {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    from_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    to_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    step_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    uphill_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    axis: Vec<SweepAxis>,
}

impl TryFrom<SweepTable> for SweepConfig {
    type Error = String;

    fn try_from(table: SweepTable) -> Result<Self, String> {
        let slope = [
            ("from_deg", table.from_deg),
            ("to_deg", table.to_deg),
            ("step_deg", table.step_deg),
            ("uphill_deg", table.uphill_deg),
        ];
        if !table.axis.is_empty() {
            if let Some((key, _)) = slope.iter().find(|(_, v)| v.is_some()) {
                return Err(format!(
                    "`{key}` is a key of a slope sweep, and this [sweep] has [[sweep.axis]] entries: give one or the other (a slope axis is path = \"environment.terrain.slope_deg\")"
                ));
            }
            return Ok(Self::Grid(table.axis));
        }
        let mut values = [0.0; 4];
        for (value, (key, given)) in values.iter_mut().zip(slope) {
            *value = given.ok_or_else(|| {
                format!("missing field `{key}` (a slope sweep has from_deg, to_deg, step_deg and uphill_deg; a grid has [[sweep.axis]] entries)")
            })?;
        }
        Ok(Self::slope(values[0], values[1], values[2], values[3]))
    }
}

impl From<SweepConfig> for SweepTable {
    fn from(config: SweepConfig) -> Self {
        match config {
            SweepConfig::Slope(s) => Self {
                from_deg: Some(s.from_deg),
                to_deg: Some(s.to_deg),
                step_deg: Some(s.step_deg),
                uphill_deg: Some(s.uphill_deg),
                axis: Vec::new(),
            },
            SweepConfig::Grid(axis) => Self { from_deg: None, to_deg: None, step_deg: None, uphill_deg: None, axis },
        }
    }
}
