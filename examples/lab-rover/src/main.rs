//! A lab's own `rover` command: a tyre model, a terrain, a controller and a friction model
//! written or configured here, registered by name, named in a scenario file and run by
//! `rover run`, the slope sweep and `rover compare`, with no change to the library.
//!
//! - **`measured-curve`**, a tyre model: the friction coefficient tabulated against the
//!   slip, as a single-wheel testbed measures it, interpolated linearly and odd in the slip
//!   (`slips = [...]`, `mu = [...]` in the file). The default table samples the paper's
//!   magic formula at seven slips, so a run with it lands near the built-in tyre's.
//! - **`ripples`**, a terrain: sand ripples, `h = A sin(2 pi s / lambda)` along the
//!   direction `crest_normal_deg` (Curiosity's drivers met them in Gale crater).
//! - **`speed-hold`**, a controller: PI control of the surge speed and PD control of the
//!   start heading, finished when the rover has gone `distance` along it.
//! - **`isotropic-slip`**, a friction model: the paper's slip model without its lateral
//!   attenuation (`k_y = 1` unless `[rover.friction.isotropic-slip]` says otherwise), for
//!   the question whether the guidance copes when sideways grip is as strong as forward.
//!
//! A lab's binary is the `main` below without the demonstration: `Registry::new()`, the
//! four registrations, `rover_cli::main_with(registry)`.
//!
//! ```sh
//! cargo run --release -p example-lab-rover [-- OUT_DIR]
//! ```

use std::process::ExitCode;

use anyhow::ensure;
use nalgebra::Vector3;
use rover_dynamics::Terrain;
use rover_friction::{Friction, SlipFriction, SlipModelParams, TyreConditions, TyreModel};
use rover_scenarios::registry::toml::{Table, Value};
use rover_scenarios::registry::{ControllerContext, FrictionContext, ParamError, Params, Registry};
use rover_scenarios::{
    ControlStatus, Controller, InputConfig, Progress, SLOPE_PATH, SweepAxis, SweepConfig, TerrainConfig, TyreConfig,
};
use rover_sim::Simulation;
use rover_sim::rover::index;

/// A friction curve tabulated at increasing slips from 0, linear between the points, held
/// beyond the last, odd in the slip.
#[derive(Debug, Clone)]
struct MeasuredCurve {
    slips: Vec<f64>,
    mu: Vec<f64>,
}

/// The paper's magic formula (`rover tyre --model pacejka-paper`) at these slips.
const DEFAULT_SLIPS: [f64; 8] = [0.0, 0.02, 0.05, 0.1, 0.2, 0.4, 0.7, 1.0];
const DEFAULT_MU: [f64; 8] = [0.0, 0.362, 0.736, 0.956, 0.999, 0.971, 0.939, 0.913];

impl MeasuredCurve {
    fn from_params(p: &Params<'_>) -> Result<Self, ParamError> {
        let slips = numbers(p, "slips", &DEFAULT_SLIPS)?;
        let mu = numbers(p, "mu", &DEFAULT_MU)?;
        if slips.len() < 2 || slips.len() != mu.len() {
            return Err(ParamError::new("mu", format!("must have one value per slip ({}), at least two", slips.len())));
        }
        if slips[0] != 0.0 || slips.windows(2).any(|w| w[1] <= w[0]) {
            return Err(ParamError::new("slips", "must start at 0 and increase strictly"));
        }
        if mu[0] != 0.0 || mu.iter().any(|m| !(0.0..=2.0).contains(m)) {
            return Err(ParamError::new("mu", "must start at 0 (no force without slip), each in [0, 2]"));
        }
        Ok(Self { slips, mu })
    }
}

/// The array of numbers `key`, or `default`.
fn numbers(p: &Params<'_>, key: &str, default: &[f64]) -> Result<Vec<f64>, ParamError> {
    let Some(value) = p.value(key) else { return Ok(default.to_vec()) };
    let not_numbers = || ParamError::new(key, "expected an array of finite numbers");
    let array = value.as_array().ok_or_else(not_numbers)?;
    array
        .iter()
        .map(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)).filter(|v| v.is_finite()))
        .collect::<Option<Vec<f64>>>()
        .ok_or_else(not_numbers)
}

impl TyreModel for MeasuredCurve {
    fn name(&self) -> &'static str {
        "measured-curve"
    }

    fn mu(&self, slip: f64, _: &TyreConditions) -> f64 {
        let s = slip.abs();
        let last = self.slips.len() - 1;
        let i = self.slips.partition_point(|&x| x <= s).clamp(1, last);
        let (s0, s1, m0, m1) = (self.slips[i - 1], self.slips[i], self.mu[i - 1], self.mu[i]);
        let mu = if s >= self.slips[last] { self.mu[last] } else { m0 + (m1 - m0) * (s - s0) / (s1 - s0) };
        mu * slip.signum()
    }

    fn peak(&self, _: &TyreConditions) -> f64 {
        self.mu.iter().copied().fold(0.0, f64::max)
    }

    fn slope_at_zero(&self, _: &TyreConditions) -> f64 {
        self.mu[1] / self.slips[1]
    }

    fn parameters(&self) -> Vec<(&'static str, f64)> {
        vec![("points", self.slips.len() as f64), ("mu_peak", self.peak(&TyreConditions::REFERENCE))]
    }
}

/// Sand ripples: `h = A sin(k s)`, `s` the distance along the unit vector `(c, s)` (north,
/// east) across the crests, `k = 2 pi / lambda`.
#[derive(Debug)]
struct Ripples {
    amplitude: f64,
    wavenumber: f64,
    across: (f64, f64),
}

impl Ripples {
    fn from_params(p: &Params<'_>) -> Result<Self, ParamError> {
        let amplitude = p.number_in("amplitude", 0.02, "at least 0", |v| v >= 0.0)?;
        let wavelength = p.number_in("wavelength", 1.0, "greater than 0", |v| v > 0.0)?;
        let direction = p.number_in("crest_normal_deg", 0.0, "finite", |_| true)?.to_radians();
        let wavenumber = std::f64::consts::TAU / wavelength;
        // The steepest flank, atan(A k), must stay a slope a rover can stand on.
        if amplitude * wavenumber > 1.0 {
            return Err(ParamError::new(
                "amplitude",
                format!("makes flanks steeper than 45 degrees: at most wavelength / (2 pi) = {}", 1.0 / wavenumber),
            ));
        }
        Ok(Self { amplitude, wavenumber, across: (direction.cos(), direction.sin()) })
    }

    fn phase(&self, x: f64, y: f64) -> f64 {
        self.wavenumber * (x * self.across.0 + y * self.across.1)
    }
}

impl Terrain for Ripples {
    fn height(&self, x: f64, y: f64) -> f64 {
        self.amplitude * self.phase(x, y).sin()
    }

    fn up_normal(&self, x: f64, y: f64) -> Vector3<f64> {
        // Up is -z in NED: the normal of z = -h(x, y) is (-h_x, -h_y, -1), normalised.
        let slope = self.amplitude * self.wavenumber * self.phase(x, y).cos();
        Vector3::new(-slope * self.across.0, -slope * self.across.1, -1.0).normalize()
    }
}

/// PI on the surge speed, PD on the start heading; done after `distance` along it.
#[derive(Debug)]
struct SpeedHold {
    speed: f64,
    distance: f64,
    speed_gain: f64,
    integral_gain: f64,
    heading_gain: f64,
    period: f64,
    is_left: Vec<bool>,
    /// Where and how the run started, taken at the first update.
    origin: Option<(f64, f64, f64)>,
    integral: f64,
    done: bool,
}

impl SpeedHold {
    fn from_params(p: &Params<'_>, context: &ControllerContext<'_>) -> Result<Self, ParamError> {
        Ok(Self {
            speed: p.number_in("speed", 0.5, "in (0, 2] m/s", |v| v > 0.0 && v <= 2.0)?,
            distance: p.number_in("distance", 8.0, "greater than 0", |v| v > 0.0)?,
            speed_gain: p.number_in("speed_gain", 20.0, "at least 0", |v| v >= 0.0)?,
            integral_gain: p.number_in("integral_gain", 20.0, "at least 0", |v| v >= 0.0)?,
            heading_gain: p.number_in("heading_gain", 20.0, "at least 0", |v| v >= 0.0)?,
            period: context.control_period,
            is_left: context.rover.wheels().iter().map(|w| w.geometry.is_left()).collect(),
            origin: None,
            integral: 0.0,
            done: false,
        })
    }
}

impl Controller for SpeedHold {
    fn update(&mut self, sim: &Simulation, voltages: &mut [f64]) -> ControlStatus {
        let s = sim.state();
        let (x, y, psi, u, r) = (s[index::X], s[index::Y], s[index::PSI], s[index::U], s[index::R]);
        let (x0, y0, psi0) = *self.origin.get_or_insert((x, y, psi));
        let (along, across) =
            ((x - x0) * psi0.cos() + (y - y0) * psi0.sin(), (y - y0) * psi0.cos() - (x - x0) * psi0.sin());
        self.done |= along >= self.distance;
        if self.done {
            voltages.fill(0.0);
            return ControlStatus { finished: true, cross_track_error: across };
        }
        let error = self.speed - u;
        // Anti-windup: the integral alone never asks for more than the 12 V supply.
        self.integral = (self.integral + error * self.period)
            .clamp(-12.0 / self.integral_gain.max(1e-9), 12.0 / self.integral_gain.max(1e-9));
        let common = self.speed_gain * error + self.integral_gain * self.integral;
        let heading_error =
            (psi0 - psi + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
        // A positive error asks for a right turn (psi grows clockwise): the left wheels speed up.
        let turn = self.heading_gain * (heading_error - 0.3 * r);
        for (v, &left) in voltages.iter_mut().zip(&self.is_left) {
            *v = common + if left { turn } else { -turn };
        }
        ControlStatus { finished: false, cross_track_error: across }
    }

    fn reset(&mut self) {
        self.origin = None;
        self.integral = 0.0;
        self.done = false;
    }

    fn progress(&self) -> Option<Progress> {
        Some(Progress { reached: usize::from(self.done), total: 1 })
    }
}

/// The paper's slip model on the file's tyres with the lateral attenuation `k_y` (default 1).
fn isotropic_slip(p: &Params<'_>, context: &FrictionContext<'_>) -> Result<Box<dyn Friction>, ParamError> {
    let k_y = p.number_in("k_y", 1.0, "in (0, 1]", |v| v > 0.0 && v <= 1.0)?;
    let params = SlipModelParams { k_y, cog_height: context.cog_height, ..SlipModelParams::default() };
    Ok(Box::new(SlipFriction::new(context.slip_wheels(), params).map_err(|e| ParamError::new("k_y", e.to_string()))?))
}

/// The lab's registry: what its `rover` knows beside the built-ins.
fn registry() -> Registry {
    Registry::new()
        .tyre("measured-curve", "a tabulated mu(slip) from a testbed, linear between points", |p| {
            Ok(Box::new(MeasuredCurve::from_params(p)?))
        })
        .terrain("ripples", |p| Ok(Box::new(Ripples::from_params(p)?)))
        .controller("speed-hold", |p, context| Ok(Box::new(SpeedHold::from_params(p, context)?)))
        .friction("isotropic-slip", isotropic_slip)
}

fn table(entries: &[(&str, Value)]) -> Table {
    entries.iter().map(|(k, v)| ((*k).to_owned(), v.clone())).collect()
}

fn main() -> anyhow::Result<()> {
    let out = std::env::args().nth(1).map_or_else(|| std::env::temp_dir().join("lab-rover"), Into::into);
    std::fs::create_dir_all(&out)?;
    let registry = registry();

    // The scenario file a lab engineer writes: the reference rover on its measured tyres,
    // crossing ripples under the speed-hold controller.
    let mut scenario = rover_scenarios::builtin("straight-line")?;
    scenario.name = "ripple-traverse".into();
    scenario.description =
        "8 m across 5 cm sand ripples, 45 degrees to their crests, at 0.5 m/s on tabulated tyres".into();
    scenario.duration = 60.0;
    let curve = table(&[
        ("slips", Value::Array(DEFAULT_SLIPS.iter().map(|&s| s.into()).collect())),
        ("mu", Value::Array(DEFAULT_MU.iter().map(|&m| m.into()).collect())),
    ]);
    for wheel in &mut scenario.rover.wheels {
        wheel.tyre = TyreConfig::Registered { model: "measured-curve".into(), params: curve.clone() };
    }
    scenario.environment.terrain = TerrainConfig::Registered {
        kind: "ripples".into(),
        params: table(&[("amplitude", 0.05.into()), ("wavelength", 1.0.into()), ("crest_normal_deg", 45.0.into())]),
    };
    scenario.input = InputConfig::Registered {
        kind: "speed-hold".into(),
        params: table(&[("speed", 0.5.into()), ("distance", 8.0.into())]),
    };
    // The registry must be installed before the file is read back; the command does it.
    registry.clone().install();
    let traverse = out.join("ripple-traverse.toml");
    std::fs::write(&traverse, rover_scenarios::to_commented_toml(&scenario)?)?;
    // The slope sweep: one grid axis on the slope of a plane laid in place of the ripples.
    let mut sweep = scenario.clone();
    sweep.name = "ripple-traverse-sweep".into();
    sweep.description = "The traverse on planes of 0, 10 and 20 degrees in place of the ripples".into();
    sweep.environment.terrain = TerrainConfig::InclinedPlane { slope_deg: 0.0, uphill_deg: 0.0 };
    sweep.sweep = Some(SweepConfig { axis: vec![SweepAxis::range(SLOPE_PATH, 0.0, 20.0, 10.0)] });
    let sweep_file = out.join("ripple-traverse-sweep.toml");
    std::fs::write(&sweep_file, rover_scenarios::to_commented_toml(&sweep)?)?;

    let results = out.join("results").display().to_string();
    let rover = |args: &[&str]| -> anyhow::Result<()> {
        println!("\n$ rover {}", args.join(" "));
        let status = rover_cli::main_with_args(registry.clone(), std::iter::once("rover").chain(args.iter().copied()));
        ensure!(status == ExitCode::SUCCESS, "rover {} did not succeed", args.join(" "));
        Ok(())
    };
    let traverse = traverse.display().to_string();
    rover(&["tyre", "--model", "measured-curve", "--slip", "0:0.2:0.05"])?;
    rover(&["run", &traverse, "--friction", "both", "--out", &results, "--force", "--quiet"])?;
    println!("wrote {results}/ripple-traverse/{{slip,torque}}/");
    rover(&["run", &sweep_file.display().to_string(), "--friction", "slip", "--out", &results, "--force", "--quiet"])?;
    println!("wrote {results}/ripple-traverse-sweep/slip/sweep.csv");
    // Climbing costs work: the supply energy rises with the slope.
    let table = std::fs::read_to_string(out.join("results/ripple-traverse-sweep/slip/sweep.csv"))?;
    let energy_column = table.lines().next().and_then(|header| header.split(',').position(|c| c == "supply_energy_j"));
    let energy_column = energy_column.ok_or_else(|| anyhow::anyhow!("sweep.csv has no supply_energy_j column"))?;
    let energy: Vec<f64> =
        table.lines().skip(1).filter_map(|row| row.split(',').nth(energy_column)?.parse().ok()).collect();
    ensure!(energy.len() == 3 && energy.windows(2).all(|w| w[1] > w[0]), "energy against slope: {energy:?}");
    println!("supply energy at 0, 10, 20 degrees: {energy:.1?} J");
    rover(&[
        "compare",
        &traverse,
        "--friction",
        "slip,torque,isotropic-slip",
        "--tyre",
        "measured-curve,pacejka-paper",
        "--out",
        &results,
        "--force",
        "--quiet",
    ])?;
    print!("{}", std::fs::read_to_string(out.join("results/compare/ripple-traverse/compare.md"))?);
    println!("wrote {results}/compare/ripple-traverse/");
    Ok(())
}
