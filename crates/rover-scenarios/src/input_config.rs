//! What drives the motors, as a scenario file says: a built-in input or a registered controller.

use rover_gnc::{AutopilotConfig, Waypoint};
use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use toml::{Table, Value};

use crate::config::VoltageSegment;
use crate::registry::{self, BUILTIN_INPUTS};

/// What drives the motors: `kind = "NAME"` and the input's keys beside it.
#[derive(Debug, Clone, PartialEq)]
pub enum InputConfig {
    /// Open-loop voltages, piecewise constant in time.
    VoltageSchedule {
        /// Segments in time order; after the last one every motor gets 0 V.
        segments: Vec<VoltageSegment>,
    },
    /// Closed loop (paper section II-C, Fig. 2): line-of-sight guidance to each waypoint in
    /// turn, PID speed and PD heading control, skid-steer voltage mixing. The run ends when
    /// the last waypoint is reached, or at `duration` (the time limit) with `completed: false`.
    Autopilot {
        /// Waypoints (north x, east y in m), visited in order.
        waypoints: Vec<Waypoint>,
        /// Guidance and controller settings; `control_period` must equal the simulation's.
        autopilot: AutopilotConfig,
    },
    /// A controller registered by user code ([`crate::registry::Registry::controller`]).
    Registered {
        /// Its name.
        kind: String,
        /// Its keys, as the file gives them.
        params: Table,
    },
}

/// The built-in inputs, as serde reads and writes them.
#[derive(Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
enum Builtin {
    VoltageSchedule { segments: Vec<VoltageSegment> },
    Autopilot { waypoints: Vec<Waypoint>, autopilot: AutopilotConfig },
}

impl Serialize for InputConfig {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::VoltageSchedule { segments } => {
                Builtin::VoltageSchedule { segments: segments.clone() }.serialize(serializer)
            }
            Self::Autopilot { waypoints, autopilot } => {
                Builtin::Autopilot { waypoints: waypoints.clone(), autopilot: *autopilot }.serialize(serializer)
            }
            Self::Registered { kind, params } => registry::serialize_tagged(serializer, "kind", kind, params),
        }
    }
}

impl<'de> Deserialize<'de> for InputConfig {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let mut table = Table::deserialize(deserializer)?;
        let names = || registry::current().controller_names();
        if let Some(kind) = registry::registered_tag(&mut table, "kind", &BUILTIN_INPUTS, names, "controller")
            .map_err(D::Error::custom)?
        {
            return Ok(Self::Registered { kind, params: table });
        }
        let builtin = Builtin::deserialize(Value::Table(table)).map_err(|e| D::Error::custom(e.message()))?;
        Ok(match builtin {
            Builtin::VoltageSchedule { segments } => Self::VoltageSchedule { segments },
            Builtin::Autopilot { waypoints, autopilot } => Self::Autopilot { waypoints, autopilot },
        })
    }
}

impl InputConfig {
    /// The mission's waypoints `(north, east)` and acceptance radius, for figures: the
    /// autopilot's, or a registered controller's `waypoints` (an array of `{ x, y }` tables)
    /// and `acceptance_radius` if its keys have them; none open loop.
    #[must_use]
    pub fn waypoints_to_draw(&self) -> (Vec<(f64, f64)>, f64) {
        match self {
            Self::Autopilot { waypoints, autopilot } => {
                (waypoints.iter().map(|w| (w.x, w.y)).collect(), autopilot.acceptance_radius)
            }
            Self::VoltageSchedule { .. } => (Vec::new(), 0.0),
            Self::Registered { params, .. } => {
                let number = |v: &Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
                let points = params
                    .get("waypoints")
                    .and_then(Value::as_array)
                    .map(|points| {
                        points.iter().filter_map(|p| Some((number(p.get("x")?)?, number(p.get("y")?)?))).collect()
                    })
                    .unwrap_or_default();
                (points, params.get("acceptance_radius").and_then(number).unwrap_or(0.0))
            }
        }
    }
}
