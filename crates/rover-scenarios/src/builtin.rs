//! The built-in scenarios: the paper's test cases on the reference rover.

use crate::ScenarioError;
use rover_gnc::{AutopilotConfig, Waypoint};

use crate::config::{
    EnvironmentConfig, InputConfig, PatchConfig, RectangleConfig, SLOPE_PATH, Scenario, SimulationConfig,
    SoilLayoutConfig, StartConfig, SweepAxis, SweepConfig, TerrainConfig, VoltageSegment, reference_rover,
};

/// Names of the built-in scenarios.
pub const BUILTIN_NAMES: [&str; 7] = [
    "straight-line",
    "serpentine-2d",
    "serpentine-3d",
    "slope-sweep",
    "sand-trap",
    "soil-slope-sweep",
    "serpentine-mc",
];

/// The built-in scenario `name`.
///
/// # Errors
/// [`ScenarioError::UnknownScenario`] listing the valid names.
pub fn builtin(name: &str) -> Result<Scenario, ScenarioError> {
    match name {
        "straight-line" => Ok(straight_line()),
        "serpentine-2d" => Ok(serpentine_2d()),
        "serpentine-3d" => Ok(serpentine_3d()),
        "slope-sweep" => Ok(slope_sweep()),
        "sand-trap" => Ok(sand_trap()),
        "soil-slope-sweep" => Ok(soil_slope_sweep()),
        "serpentine-mc" => Ok(serpentine_mc()),
        _ => Err(ScenarioError::unknown_scenario(name, &BUILTIN_NAMES)),
    }
}

/// Section IV-A, Table I: every motor gets 10, 6, 2, 0, -2, -6, -10 and 0 V for five
/// seconds each, from rest on flat ground.
#[must_use]
pub fn straight_line() -> Scenario {
    let table_one = [10.0, 6.0, 2.0, 0.0, -2.0, -6.0, -10.0, 0.0];
    Scenario {
        name: "straight-line".into(),
        description: "Paper section IV-A, Table I: the same voltage on all four motors, changed every 5 s".into(),
        duration: 40.0,
        simulation: SimulationConfig::default(),
        environment: EnvironmentConfig::default(),
        rover: reference_rover(),
        start: StartConfig::default(),
        sweep: None,
        monte_carlo: None,
        input: InputConfig::VoltageSchedule {
            segments: table_one
                .iter()
                .enumerate()
                .map(|(k, &voltage)| VoltageSegment { until: 5.0 * (k as f64 + 1.0), voltage })
                .collect(),
        },
    }
}

/// The serpentine of the closed-loop scenarios (the paper gives no coordinates; designed
/// like its Fig. 10): six waypoints advancing 1 m north each, alternating 0.6 m east and
/// west of the centre line, so the rover turns right, left, right, ... by 80-100 degrees.
/// About 7.6 m of path.
#[must_use]
pub fn serpentine_waypoints() -> Vec<Waypoint> {
    [(1.0, 0.6), (2.0, -0.6), (3.0, 0.6), (4.0, -0.6), (5.0, 0.6), (6.0, 0.0)]
        .iter()
        .map(|&(x, y)| Waypoint { x, y })
        .collect()
}

/// Section IV-B: closed-loop waypoint following on flat ground, at the reference mission's
/// desired speed of 0.1 m/s (`src.m`, docs/sources.md \[G1\]), with a 200 s time limit.
#[must_use]
pub fn serpentine_2d() -> Scenario {
    Scenario {
        name: "serpentine-2d".into(),
        description:
            "Paper section IV-B: LOS guidance with PID speed and PD heading control through a serpentine, flat ground"
                .into(),
        duration: 200.0,
        simulation: SimulationConfig::default(),
        environment: EnvironmentConfig::default(),
        rover: reference_rover(),
        start: StartConfig::default(),
        input: InputConfig::Autopilot { waypoints: serpentine_waypoints(), autopilot: AutopilotConfig::default() },
        sweep: None,
        monte_carlo: None,
    }
}

/// Section IV-C: the serpentine on a 10 degree plane rising to the east, so that the
/// path runs across the slope and its legs climb and descend it.
#[must_use]
pub fn serpentine_3d() -> Scenario {
    let mut scenario = serpentine_2d();
    scenario.name = "serpentine-3d".into();
    scenario.description =
        "Paper section IV-C: the serpentine on a 10 degree slope rising to the east (across the path)".into();
    scenario.environment.terrain = TerrainConfig::InclinedPlane { slope_deg: 10.0, uphill_deg: 90.0 };
    scenario
}

/// Section IV-C's envelope: the serpentine on slopes from 0 to 35 degrees in 1 degree steps,
/// a grid of one axis on the slope of `serpentine-3d`'s plane (which rises to the east).
#[must_use]
pub fn slope_sweep() -> Scenario {
    let mut scenario = serpentine_3d();
    scenario.name = "slope-sweep".into();
    scenario.description =
        "The serpentine on slopes from 0 to 35 degrees (rising to the east), one run per degree".into();
    scenario.sweep = Some(SweepConfig { axis: vec![SweepAxis::range(SLOPE_PATH, 0.0, 35.0, 1.0)] });
    scenario
}

/// The soil of the sand trap's patch (a catalogue soil).
pub const SAND_TRAP_SOIL: &str = "lunar-nominal";

/// A soft patch across a straight traverse: the paper's autopilot and mission speed
/// (0.1 m/s) on flat rigid ground, six waypoints 1 m apart due north, and a rectangle of
/// [`SAND_TRAP_SOIL`] 2 m long (north 2 to 4 m) and 2 m wide across the path. With the
/// soil model the wheels sink into the patch and must slip to make the drawbar pull that
/// keeps the rover moving, so the speed loop drives them harder there; the other models
/// see rigid ground everywhere, the same mission without the patch. 120 s time limit.
#[must_use]
pub fn sand_trap() -> Scenario {
    let mut scenario = serpentine_2d();
    scenario.name = "sand-trap".into();
    scenario.description = format!(
        "A 6 m straight traverse under the paper's autopilot on flat rigid ground, crossing a 2 m patch of \
         {SAND_TRAP_SOIL} (north 2 to 4 m): with --friction soil the wheels sink and slip there; the other models \
         see rigid ground"
    );
    scenario.duration = 120.0;
    scenario.input = InputConfig::Autopilot {
        waypoints: (1..=6).map(|k| Waypoint { x: f64::from(k), y: 0.0 }).collect(),
        autopilot: AutopilotConfig::default(),
    };
    scenario.environment.soil = SoilLayoutConfig {
        patches: vec![PatchConfig {
            soil: SAND_TRAP_SOIL.into(),
            rectangle: Some(RectangleConfig { north: [2.0, 4.0], east: [-1.0, 1.0] }),
            polygon: None,
        }],
        ..SoilLayoutConfig::default()
    };
    scenario
}

/// The paper's slope question asked on soil: a short climb (two waypoints, 0.3 and 0.6 m
/// due north, straight up the slope) on a plane of toyoura-sand rising to the north, swept
/// from 0 to 30 degrees in 5 degree steps, 20 s time limit per run. Run it with
/// `--friction soil`; set `environment.soil.ground` to ask it of another soil (the other
/// models see rigid ground). The sweep is a grid of one axis on the plane's slope; without
/// its `[sweep]` it is the 15 degree climb.
#[must_use]
pub fn soil_slope_sweep() -> Scenario {
    let mut scenario = serpentine_2d();
    scenario.name = "soil-slope-sweep".into();
    scenario.description = "A 0.6 m climb straight up a plane of toyoura-sand, on slopes from 0 to 30 degrees \
                            (rising to the north), one run per 5 degrees; run with --friction soil, set \
                            environment.soil.ground for another soil"
        .into();
    scenario.duration = 20.0;
    scenario.environment.terrain = TerrainConfig::InclinedPlane { slope_deg: 15.0, uphill_deg: 0.0 };
    scenario.environment.soil = SoilLayoutConfig { ground: Some("toyoura-sand".into()), ..SoilLayoutConfig::default() };
    scenario.input = InputConfig::Autopilot {
        waypoints: vec![Waypoint { x: 0.3, y: 0.0 }, Waypoint { x: 0.6, y: 0.0 }],
        autopilot: AutopilotConfig::default(),
    };
    scenario.sweep = Some(SweepConfig { axis: vec![SweepAxis::range(SLOPE_PATH, 0.0, 30.0, 5.0)] });
    scenario
}

/// The mission planner's question of section IV-C: how likely is the serpentine across a
/// slope to reach every waypoint when the slope, the tyres' peak friction, the mass and the
/// height of the centre of gravity are uncertain, and which of them matters most? 200
/// Latin-hypercube samples of the serpentine on a plane rising to the east: slope uniform
/// from 5 to 25 degrees, `mu_max` of every wheel normal around 0.8 (sd 0.15, truncated to
/// its valid range), the mass log-normal around the reference's 2.148 kg (10 %), and the
/// CoG height uniform from 0.06 to 0.12 m.
#[must_use]
pub fn serpentine_mc() -> Scenario {
    use crate::monte_carlo::{MonteCarloConfig, Sampling, VaryConfig};
    let mut scenario = serpentine_3d();
    scenario.name = "serpentine-mc".into();
    scenario.description = "Monte Carlo: the serpentine across a 5-25 degree slope with uncertain friction, mass and \
                            CoG height; the probability of reaching every waypoint and what matters most"
        .into();
    scenario.monte_carlo = Some(MonteCarloConfig {
        samples: 200,
        seed: 20_261_222,
        sampling: Sampling::LatinHypercube,
        bootstrap: 1000,
        vary: vec![
            VaryConfig::Uniform { path: "environment.terrain.slope_deg".into(), low: 5.0, high: 25.0 },
            VaryConfig::Normal {
                path: "rover.wheels[*].tyre.mu_max".into(),
                mean: 0.8,
                sd: 0.15,
                low: None,
                high: None,
            },
            VaryConfig::Lognormal { path: "rover.mass".into(), mu: 2.148_f64.ln(), sigma: 0.1, low: None, high: None },
            VaryConfig::Uniform { path: "rover.cog_height".into(), low: 0.06, high: 0.12 },
        ],
    });
    scenario
}
