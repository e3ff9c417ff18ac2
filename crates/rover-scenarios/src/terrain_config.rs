//! The ground in a scenario file: a built-in terrain or one from the installed registry.

use rover_dynamics::{FlatTerrain, HeightMap, InclinedPlane, Terrain};
use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use toml::{Table, Value};

use crate::ScenarioError;
use crate::build::invalid;
use crate::error::at;
use crate::registry::{self, BUILTIN_TERRAINS};

/// The ground: `kind = "NAME"` and the terrain's keys beside it.
#[derive(Debug, Clone, PartialEq)]
pub enum TerrainConfig {
    /// Level ground.
    Flat,
    /// A plane rising at `slope_deg` towards `uphill_deg` (from north, clockwise).
    InclinedPlane {
        /// Inclination (deg), strictly between -90 and 90.
        slope_deg: f64,
        /// Direction of steepest ascent (deg from north, clockwise).
        uphill_deg: f64,
    },
    /// Heights on a regular grid, interpolated bilinearly, read from a CSV file: one row per
    /// north grid line (the first row at `origin_x`), values running east from `origin_y`.
    HeightMap {
        /// Path of the CSV file (relative paths are taken from the working directory).
        file: String,
        /// North coordinate of the first row (m).
        origin_x: f64,
        /// East coordinate of the first column (m).
        origin_y: f64,
        /// Row spacing, northwards (m), > 0.
        dx: f64,
        /// Column spacing, eastwards (m), > 0.
        dy: f64,
    },
    /// A terrain registered by user code ([`crate::registry::Registry::terrain`]).
    Registered {
        /// Its name.
        kind: String,
        /// Its keys, as the file gives them.
        params: Table,
    },
}

/// The built-in terrains, as serde reads and writes them.
#[derive(Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
enum Builtin {
    Flat,
    InclinedPlane { slope_deg: f64, uphill_deg: f64 },
    HeightMap { file: String, origin_x: f64, origin_y: f64, dx: f64, dy: f64 },
}

impl Serialize for TerrainConfig {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let builtin = match self {
            Self::Flat => Builtin::Flat,
            &Self::InclinedPlane { slope_deg, uphill_deg } => Builtin::InclinedPlane { slope_deg, uphill_deg },
            Self::HeightMap { file, origin_x, origin_y, dx, dy } => {
                Builtin::HeightMap { file: file.clone(), origin_x: *origin_x, origin_y: *origin_y, dx: *dx, dy: *dy }
            }
            Self::Registered { kind, params } => return registry::serialize_tagged(serializer, "kind", kind, params),
        };
        builtin.serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for TerrainConfig {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let mut table = Table::deserialize(deserializer)?;
        let names = || registry::current().terrain_names();
        if let Some(kind) = registry::registered_tag(&mut table, "kind", &BUILTIN_TERRAINS, names, "terrain")
            .map_err(D::Error::custom)?
        {
            return Ok(Self::Registered { kind, params: table });
        }
        let builtin = Builtin::deserialize(Value::Table(table)).map_err(|e| D::Error::custom(e.message()))?;
        Ok(match builtin {
            Builtin::Flat => Self::Flat,
            Builtin::InclinedPlane { slope_deg, uphill_deg } => Self::InclinedPlane { slope_deg, uphill_deg },
            Builtin::HeightMap { file, origin_x, origin_y, dx, dy } => {
                Self::HeightMap { file, origin_x, origin_y, dx, dy }
            }
        })
    }
}

impl TerrainConfig {
    /// The terrain's name as written in files (`kind`).
    #[must_use]
    pub fn kind(&self) -> &str {
        match self {
            Self::Flat => "flat",
            Self::InclinedPlane { .. } => "inclined-plane",
            Self::HeightMap { .. } => "height-map",
            Self::Registered { kind, .. } => kind,
        }
    }

    /// Builds the validated terrain; errors name the key under `environment.terrain`.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] for a bad value, an unreadable height map, an unknown key
    /// of a registered terrain or a terrain that is not registered in this process.
    pub fn build(&self) -> Result<Box<dyn Terrain>, ScenarioError> {
        const PATH: &str = "environment.terrain";
        Ok(match *self {
            Self::HeightMap { ref file, origin_x, origin_y, dx, dy } => {
                Box::new(read_height_map(file, [origin_x, origin_y], [dx, dy])?)
            }
            Self::Flat => Box::new(FlatTerrain),
            Self::InclinedPlane { slope_deg, uphill_deg } => {
                if !(slope_deg.is_finite() && slope_deg.abs() < 90.0) {
                    return Err(invalid(
                        "environment.terrain.slope_deg",
                        "must be finite and strictly between -90 and 90",
                        slope_deg,
                    ));
                }
                if !uphill_deg.is_finite() {
                    return Err(invalid("environment.terrain.uphill_deg", "must be finite", uphill_deg));
                }
                Box::new(InclinedPlane::new(slope_deg.to_radians(), uphill_deg.to_radians()).map_err(|e| at(PATH, e))?)
            }
            Self::Registered { ref kind, ref params } => {
                let registry = registry::current();
                let Some(factory) = registry.terrain_factory(kind) else {
                    return Err(registry::not_registered(format!("{PATH}.kind"), "terrain", kind));
                };
                registry::build_registered(PATH, params, |p| factory(p))?
            }
        })
    }
}

/// The height map in `file`, with errors on the spacing and origin naming the scenario's
/// keys and errors on the grid naming the file's cells.
fn read_height_map(file: &str, origin: [f64; 2], spacing: [f64; 2]) -> Result<HeightMap, ScenarioError> {
    // The name is quoted (it may hold any character, a line break too), and only a regular
    // file is read: a device or a pipe (`/dev/zero`, `/dev/stdin`) never ends.
    let cannot = |why: String| ScenarioError::Invalid {
        path: "environment.terrain.file".into(),
        message: format!("cannot read {file:?}: {why}"),
    };
    match std::fs::metadata(file) {
        Ok(meta) if meta.is_file() => {}
        Ok(_) => return Err(cannot("not a regular file".into())),
        Err(e) => return Err(cannot(e.to_string())),
    }
    let text = std::fs::read_to_string(file).map_err(|e| cannot(e.to_string()))?;
    HeightMap::from_csv_str(&text, origin, spacing).map_err(|e| {
        let text = e.to_string();
        let key = match text.split_once(": ") {
            Some(("spacing.dx", m)) => Some(("dx", m)),
            Some(("spacing.dy", m)) => Some(("dy", m)),
            Some(("origin.x", m)) => Some(("origin_x", m)),
            Some(("origin.y", m)) => Some(("origin_y", m)),
            _ => None,
        };
        match key {
            Some((key, message)) => {
                ScenarioError::Invalid { path: format!("environment.terrain.{key}"), message: message.into() }
            }
            None => {
                ScenarioError::Invalid { path: "environment.terrain.file".into(), message: format!("{file:?}: {text}") }
            }
        }
    })
}
