//! The scenario file format. Every key is documented in `docs/output.md` and in the
//! comments of the files under `scenarios/`; unknown keys are rejected.

use std::collections::BTreeMap;

use rover_actuator::DcMotorParams;

use crate::monte_carlo::MonteCarloConfig;
use crate::motor_config::MotorConfig;
use rover_friction::{SlipModelParams, TorqueModelParams};

use rover_sim::IntegratorConfig;
use serde::{Deserialize, Serialize};

pub use crate::input_config::InputConfig;
pub use crate::soil_config::{PatchConfig, RectangleConfig, RoverSoilConfig, SoilLayoutConfig};
pub use crate::sweep_config::{SLOPE_PATH, SweepAxis, SweepConfig};
pub use crate::terrain_config::TerrainConfig;
use crate::tyre_config::TyreConfig;

/// A complete scenario: rover, environment, inputs and simulation settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Identifier, used for the output folder.
    pub name: String,
    /// One-line description.
    pub description: String,
    /// Simulated time (s), > 0 and a whole number of control periods.
    pub duration: f64,
    /// Time stepping.
    pub simulation: SimulationConfig,
    /// Gravity, air and ground.
    pub environment: EnvironmentConfig,
    /// The rover.
    pub rover: RoverConfig,
    /// Where the rover starts (at rest).
    pub start: StartConfig,
    /// What drives the motors.
    pub input: InputConfig,
    /// Optional: run the scenario once per point of a grid of fields (`[[sweep.axis]]`; the
    /// slope sweep is one axis on `environment.terrain.slope_deg`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepConfig>,
    /// Optional: run the scenario once per sample of uncertain fields (`docs/monte-carlo.md`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub monte_carlo: Option<MonteCarloConfig>,
}

/// Time stepping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationConfig {
    /// Control period (s): inputs are held constant over it and one output row is written
    /// per period. Default 0.01 s, as the reference model.
    pub control_period: f64,
    /// Integrator for the slip model (stiff near standstill).
    pub slip_integrator: IntegratorConfig,
    /// Integrator for the torque model (the reference uses RK4 at 0.01 s).
    pub torque_integrator: IntegratorConfig,
    /// Whether an input that knows when its voltages change next (the open-loop schedule)
    /// lets the integrator step across the control instants until then
    /// (`rover_sim::Simulation::hold_inputs_until`). `false` lands a step on every control
    /// instant, as a co-simulation master that cannot see its inputs ahead makes the FMU do
    /// (docs/fmu.md). Default `true`.
    #[serde(default = "input_lookahead_default")]
    pub input_lookahead: bool,
}

fn input_lookahead_default() -> bool {
    true
}

impl Default for SimulationConfig {
    fn default() -> Self {
        Self {
            control_period: 0.01,
            slip_integrator: IntegratorConfig::stiff_default(),
            torque_integrator: IntegratorConfig::REFERENCE_RK4,
            input_lookahead: true,
        }
    }
}

/// Gravity, air and ground.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentConfig {
    /// Gravitational acceleration (m/s^2), > 0: 9.81 Earth, 3.711 Mars.
    pub gravity: f64,
    /// Air density (kg/m^3), >= 0: 1.29 Earth (the reference), about 0.020 Mars.
    pub air_density: f64,
    /// The ground.
    pub terrain: TerrainConfig,
    /// Deformable soil over the terrain, for the soil model (none by default).
    #[serde(default, skip_serializing_if = "SoilLayoutConfig::is_empty")]
    pub soil: SoilLayoutConfig,
}

impl Default for EnvironmentConfig {
    fn default() -> Self {
        Self { gravity: 9.81, air_density: 1.29, terrain: TerrainConfig::Flat, soil: SoilLayoutConfig::default() }
    }
}

/// The rover: body, shared model parameters and wheels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoverConfig {
    /// Mass (kg), > 0.
    pub mass: f64,
    /// Principal inertias `[Ix, Iy, Iz]` about the CoG (kg m^2), each > 0.
    pub inertia: [f64; 3],
    /// Height of the CoG above the ground (m), > 0.
    pub cog_height: f64,
    /// Surge drag coefficient Cd, >= 0.
    pub drag_coefficient: f64,
    /// Frontal area (m^2), >= 0.
    pub frontal_area: f64,
    /// Parameters of the slip friction model.
    pub slip: SlipModelParams,
    /// Parameters of the torque friction model.
    pub torque: TorqueModelParams,
    /// The wheels' width and grousers, for the soil model.
    #[serde(default, skip_serializing_if = "RoverSoilConfig::is_default")]
    pub soil: RoverSoilConfig,
    /// Parameters of friction models registered by user code, one table per model name
    /// (`[rover.friction.NAME]`); a registered model without a table gets its defaults.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub friction: BTreeMap<String, toml::Table>,
    /// The wheels, in the paper's order: 1 front-left, 2 rear-left, 3 front-right, 4 rear-right.
    pub wheels: Vec<WheelConfig>,
}

/// One wheel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelConfig {
    /// Longitudinal offset from the CoG (m, forward positive).
    pub x: f64,
    /// Lateral offset from the CoG (m, right positive; left wheels negative).
    pub y: f64,
    /// Rolling radius (m), > 0.
    pub radius: f64,
    /// Its motor: the built-in DC motor's parameters, or a registered actuator.
    pub motor: MotorConfig,
    /// Its tyre (used by the slip model): a built-in model or a registered one.
    pub tyre: TyreConfig,
    /// Its width and grousers on soil, where they differ from `[rover.soil]`'s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub soil: Option<RoverSoilConfig>,
}

/// Where the rover starts, at rest.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartConfig {
    /// North (m).
    pub x: f64,
    /// East (m).
    pub y: f64,
    /// Heading (deg from north, clockwise).
    pub heading_deg: f64,
}

/// A piece of a voltage schedule: `voltage` on every motor until `until`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VoltageSegment {
    /// End of the segment (s); segments must end in increasing order.
    pub until: f64,
    /// Voltage on every motor (V).
    pub voltage: f64,
}

/// The reference Lynxmotion 4WD3 rover of the Glasgow MATLAB model (`fourWheelModel.m`, docs/sources.md \[G1\]).
#[must_use]
pub fn reference_rover() -> RoverConfig {
    // Wheelbase and CoG height are assumptions (the reference model gives neither):
    // wheels at x = +-0.10 m, CoG 0.09 m above the ground.
    let wheel = |x: f64, y: f64| WheelConfig {
        x,
        y,
        radius: 0.0635,
        motor: MotorConfig::Dc(DcMotorParams::LYNXMOTION),
        tyre: TyreConfig::default(),
        soil: None,
    };
    RoverConfig {
        mass: 2.148,
        inertia: [0.0140, 0.0252, 0.0334],
        cog_height: 0.09,
        drag_coefficient: 0.89,
        frontal_area: 0.0316,
        slip: SlipModelParams::default(),
        torque: TorqueModelParams::default(),
        soil: RoverSoilConfig::default(),
        friction: BTreeMap::new(),
        wheels: vec![wheel(0.10, -0.1245), wheel(-0.10, -0.1245), wheel(0.10, 0.1245), wheel(-0.10, 0.1245)],
    }
}
