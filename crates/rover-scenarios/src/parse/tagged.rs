//! The full key path of an error inside a tagged table (`input`, `environment.terrain`,
//! `rover.wheels[k].tyre`, `rover.wheels[k].motor`, the integrators, the caster, the
//! guidance law). serde reads such a table whole before it knows the variant, and its
//! errors carry no path below the table; here the tag is read first and the variant's own
//! type is read through `serde_path_to_error`, which gives the rest of the path. Only a
//! failing file pays for this.
//!
//! Each variant's type is the library's own where it has one (`Tolerances`, the tyre
//! models' parameters, `DcMotorParams`); struct variants get the mirror types below, which
//! the invalid-value tests keep honest (an error a mirror misses keeps the table's path
//! and fails them).

use rover_actuator::DcMotorParams;
use rover_friction::{
    BrushParams, BurckhardtSpec, CoulombParams, DugoffParams, KienckeParams, LinearSaturatedParams, LuGreParams,
    MagicFormulaSpec, PaperPacejkaParams, TmEasyParams,
};
use rover_gnc::{AutopilotConfig, Waypoint};
use rover_sim::{RosenbrockSettings, Tolerances};
use serde::Deserialize;
use serde::de::DeserializeOwned;
use toml::{Table, Value};

use super::{Segment, get};
use crate::config::VoltageSegment;

/// How a variant's table (without its tag) reads: `None` for a variant the site does not
/// have, else the path below the table of its first error (empty: the table itself).
type Variant = fn(Option<&str>, Value) -> Option<Result<(), Vec<Segment>>>;

/// A tagged table of the scenario format: where (its path without array indices), its
/// tag key, and how each variant reads.
struct Site {
    path: &'static str,
    tag: &'static str,
    /// False where a table without the tag is a variant of its own (the DC motor).
    tag_required: bool,
    variant: Variant,
}

/// `value` read as `T`, and where it fails.
fn read<T: DeserializeOwned>(value: Value) -> Option<Result<(), Vec<Segment>>> {
    Some(serde_path_to_error::deserialize::<_, T>(value).map(drop).map_err(|e| {
        e.path()
            .iter()
            .filter_map(|segment| match segment {
                serde_path_to_error::Segment::Map { key } => Some(Segment::Key(key.clone())),
                serde_path_to_error::Segment::Seq { index } => Some(Segment::Index(*index)),
                _ => None,
            })
            .collect()
    }))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Nothing {}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)] // read for its errors only
struct VoltageSchedule {
    segments: Vec<VoltageSegment>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct Autopilot {
    waypoints: Vec<Waypoint>,
    autopilot: AutopilotConfig,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct InclinedPlane {
    slope_deg: f64,
    uphill_deg: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct HeightMap {
    file: String,
    origin_x: f64,
    origin_y: f64,
    dx: f64,
    dy: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct Rk4 {
    substeps: u32,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct ConstantTrail {
    trail: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct BrushTrail {
    vertical_stiffness: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct LookaheadLos {
    #[serde(default)]
    lookahead: f64,
}

fn integrator(variant: Option<&str>, value: Value) -> Option<Result<(), Vec<Segment>>> {
    match variant? {
        "rk4" => read::<Rk4>(value),
        "dopri5" => read::<Tolerances>(value),
        "rosenbrock23" | "ros2" => read::<RosenbrockSettings>(value),
        _ => None,
    }
}

const SITES: [Site; 8] = [
    Site {
        path: "input",
        tag: "kind",
        tag_required: true,
        variant: |variant, value| match variant? {
            "voltage-schedule" => read::<VoltageSchedule>(value),
            "autopilot" => read::<Autopilot>(value),
            _ => None,
        },
    },
    Site {
        path: "environment.terrain",
        tag: "kind",
        tag_required: true,
        variant: |variant, value| match variant? {
            "flat" => read::<Nothing>(value),
            "inclined-plane" => read::<InclinedPlane>(value),
            "height-map" => read::<HeightMap>(value),
            _ => None,
        },
    },
    Site {
        path: "rover.wheels.tyre",
        tag: "model",
        tag_required: true,
        variant: |variant, value| match variant? {
            "pacejka-paper" => read::<PaperPacejkaParams>(value),
            "magic-formula" => read::<MagicFormulaSpec>(value),
            "linear" => read::<LinearSaturatedParams>(value),
            "burckhardt" => read::<BurckhardtSpec>(value),
            "kiencke" => read::<KienckeParams>(value),
            "dugoff" => read::<DugoffParams>(value),
            "brush" => read::<BrushParams>(value),
            "tmeasy" => read::<TmEasyParams>(value),
            "coulomb" => read::<CoulombParams>(value),
            "lugre" => read::<LuGreParams>(value),
            _ => None,
        },
    },
    Site {
        path: "rover.wheels.motor",
        tag: "model",
        tag_required: false,
        // Without `model`, the built-in DC motor; with it, a registered actuator, whose
        // table is read by its factory later.
        variant: |variant, value| match variant {
            None => read::<DcMotorParams>(value),
            Some(_) => None,
        },
    },
    Site { path: "simulation.slip_integrator", tag: "method", tag_required: true, variant: integrator },
    Site { path: "simulation.torque_integrator", tag: "method", tag_required: true, variant: integrator },
    Site {
        path: "rover.slip.caster",
        tag: "kind",
        tag_required: true,
        variant: |variant, value| match variant? {
            "none" => read::<Nothing>(value),
            "constant" => read::<ConstantTrail>(value),
            "brush" => read::<BrushTrail>(value),
            _ => None,
        },
    },
    Site {
        path: "input.autopilot.guidance",
        tag: "kind",
        tag_required: true,
        variant: |variant, value| match variant? {
            "waypoint-los" => read::<Nothing>(value),
            "lookahead-los" => read::<LookaheadLos>(value),
            _ => None,
        },
    },
];

/// `path` without array indices: `rover.wheels.tyre`.
fn plain(path: &[Segment]) -> String {
    let keys: Vec<&str> = path
        .iter()
        .filter_map(|s| match s {
            Segment::Key(k) => Some(k.as_str()),
            Segment::Index(_) => None,
        })
        .collect();
    keys.join(".")
}

/// The full path of the value an error is about, when `path` (where `serde_path_to_error`
/// stopped) is a tagged table: below it, through nested tagged tables, to the value; the
/// tag itself for a variant the table cannot have. `None` when `path` is already the
/// value's.
pub(super) fn locate(doc: &Table, path: &[Segment]) -> Option<Vec<Segment>> {
    let mut path = path.to_vec();
    let start = path.len();
    while let Some(Value::Table(table)) = get(doc, &path) {
        let here = plain(&path);
        let Some(site) = SITES.iter().find(|s| s.path == here) else { break };
        let variant = match table.get(site.tag) {
            Some(Value::String(name)) => Some(name.as_str()),
            Some(_) => {
                path.push(Segment::Key(site.tag.into()));
                break;
            }
            None if site.tag_required => break,
            None => None,
        };
        let mut rest = table.clone();
        rest.remove(site.tag);
        match (site.variant)(variant, Value::Table(rest)) {
            None => {
                path.push(Segment::Key(site.tag.into()));
                break;
            }
            Some(Err(below)) if !below.is_empty() => path.extend(below),
            Some(_) => break,
        }
    }
    (path.len() > start).then_some(path)
}

#[cfg(test)]
mod tests {
    use rover_friction::{CasterOffset, TyreSpec};
    use rover_gnc::GuidanceConfig;
    use rover_sim::IntegratorConfig;
    use serde::Serialize;

    use super::*;

    /// `value` as a file writes it, split into its tag and the rest.
    fn tagged(value: impl Serialize, tag: &str) -> (String, Value) {
        let Ok(Value::Table(mut table)) = Value::try_from(value) else { panic!("a table") };
        let name = table.remove(tag).and_then(|v| v.as_str().map(str::to_owned)).expect("a tag");
        (name, Value::Table(table))
    }

    fn site(path: &str) -> &'static Site {
        SITES.iter().find(|s| s.path == path).expect("a site")
    }

    #[test]
    fn every_variant_as_the_library_writes_it_reads_as_its_variant_type() {
        // A mirror that drifted from the library's type would refuse its own defaults here.
        for name in TyreSpec::MODEL_NAMES {
            let (tag, rest) = tagged(TyreSpec::default_for(name).unwrap(), "model");
            assert_eq!((site("rover.wheels.tyre").variant)(Some(&tag), rest), Some(Ok(())), "{name}");
        }
        for config in [IntegratorConfig::REFERENCE_RK4, IntegratorConfig::stiff_default()] {
            let (tag, rest) = tagged(config, "method");
            assert_eq!((site("simulation.slip_integrator").variant)(Some(&tag), rest), Some(Ok(())), "{tag}");
        }
        for caster in [CasterOffset::None, CasterOffset::Constant { trail: 0.01 }, CasterOffset::default()] {
            let (tag, rest) = tagged(caster, "kind");
            assert_eq!((site("rover.slip.caster").variant)(Some(&tag), rest), Some(Ok(())), "{tag}");
        }
        for guidance in [GuidanceConfig::WaypointLos, GuidanceConfig::LookaheadLos { lookahead: 0.5 }] {
            let (tag, rest) = tagged(guidance, "kind");
            assert_eq!((site("input.autopilot.guidance").variant)(Some(&tag), rest), Some(Ok(())), "{tag}");
        }
        for name in crate::BUILTIN_NAMES {
            let scenario = crate::builtin(name).unwrap();
            let (tag, rest) = tagged(&scenario.input, "kind");
            assert_eq!((site("input").variant)(Some(&tag), rest), Some(Ok(())), "{name}");
        }
        let map =
            crate::TerrainConfig::HeightMap { file: "h.csv".into(), origin_x: 0.0, origin_y: 0.0, dx: 1.0, dy: 1.0 };
        let plane = crate::TerrainConfig::InclinedPlane { slope_deg: 10.0, uphill_deg: 90.0 };
        for terrain in [crate::TerrainConfig::Flat, plane, map] {
            let (tag, rest) = tagged(&terrain, "kind");
            assert_eq!((site("environment.terrain").variant)(Some(&tag), rest), Some(Ok(())), "{tag}");
        }
        let motor = Value::try_from(DcMotorParams::LYNXMOTION).unwrap();
        assert_eq!((site("rover.wheels.motor").variant)(None, motor), Some(Ok(())));
    }

    #[test]
    fn a_name_the_site_does_not_have_is_the_tags_error() {
        assert_eq!((site("rover.wheels.tyre").variant)(Some("pacejka"), Value::Table(Table::new())), None);
        assert_eq!((site("environment.terrain").variant)(None, Value::Table(Table::new())), None);
    }
}
