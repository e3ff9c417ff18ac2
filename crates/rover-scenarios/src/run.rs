//! Running a scenario and summarising the run.

use rover_friction::slip::magnitude;
use rover_gnc::NavState;
use rover_sim::rover::index;
use rover_sim::{Simulation, Snapshot};
use serde::{Deserialize, Serialize};

use crate::ScenarioError;
use crate::build::{FrictionKind, Prepared, prepare};
use crate::config::Scenario;
use crate::output::RowLayout;

/// Receives the run as it happens: one snapshot per control instant, from `t = 0`.
pub trait RunObserver {
    /// Called once before the first snapshot.
    ///
    /// # Errors
    /// I/O errors of the observer.
    fn start(&mut self, _layout: &RowLayout) -> Result<(), ScenarioError> {
        Ok(())
    }

    /// Called at every control instant, after the inputs for the next period are set.
    ///
    /// # Errors
    /// I/O errors of the observer.
    fn record(&mut self, snapshot: &Snapshot) -> Result<(), ScenarioError>;
}

/// An observer that ignores everything.
#[derive(Debug, Default, Clone, Copy)]
pub struct Discard;

impl RunObserver for Discard {
    fn record(&mut self, _snapshot: &Snapshot) -> Result<(), ScenarioError> {
        Ok(())
    }
}

/// Final planar state of a run.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct FinalState {
    /// North (m).
    pub x: f64,
    /// East (m).
    pub y: f64,
    /// Heading (rad).
    pub psi: f64,
    /// Surge (m/s).
    pub u: f64,
    /// Sway (m/s).
    pub v: f64,
}

/// Yaw rate above which an instant counts as turning for the slip statistics (rad/s).
pub const TURNING_YAW_RATE: f64 = 0.1;

/// Speed below which sideslip and slip statistics are not taken (m/s): 10 % of the
/// reference mission's 0.1 m/s. Below it the sideslip angle of a rover turning almost on
/// the spot says nothing about drift.
pub const MOVING_SPEED: f64 = 0.01;

/// What a run did, written as `summary.json` (documented in `docs/output.md`). It holds
/// no wall-clock time or other per-run data, so the same input gives the same file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Scenario name.
    pub scenario: String,
    /// Friction model (`slip` or `torque`).
    pub friction: String,
    /// Tyre model(s) in use.
    pub tyre: String,
    /// Integrator.
    pub integrator: String,
    /// Simulated time reached (s).
    pub sim_time_s: f64,
    /// Control periods completed.
    pub steps: u64,
    /// Integrator steps accepted.
    pub integrator_steps: u64,
    /// Integrator steps rejected.
    pub rejected_steps: u64,
    /// Right-hand-side evaluations of the rover model, Jacobians and output included (a
    /// repeated state under unchanged inputs reuses the last one and is not counted).
    pub rhs_evals: u64,
    /// True if the run reached its end (and, for closed-loop runs, its last waypoint).
    pub completed: bool,
    /// Why the run stopped early or did not complete, if so.
    pub failure: Option<String>,
    /// Waypoints reached (0 for open-loop runs).
    pub waypoints_reached: usize,
    /// Waypoints in the mission (0 for open-loop runs).
    pub waypoints_total: usize,
    /// Largest body sideslip angle `abs(asin(v / sqrt(u^2 + v^2)))` while faster than [`MOVING_SPEED`] (deg).
    pub max_sideslip_deg: f64,
    /// Largest distance from the active path segment (closed loop; 0 open loop) (m).
    pub max_cross_track_m: f64,
    /// Mean resultant wheel slip over moving instants with `abs(r) >= 0.1 rad/s` (0 if none).
    pub mean_slip_turning: f64,
    /// Mean resultant wheel slip over moving instants with `abs(r) < 0.1 rad/s` (0 if none).
    pub mean_slip_straight: f64,
    /// Energy drawn from the supply (J).
    pub supply_energy_j: f64,
    /// Control instants at which a wheel load was clamped at zero.
    pub lift_off_steps: u64,
    /// Control instants at which the weight-transfer loop found no balance (the rover would tip).
    pub load_unconverged_steps: u64,
    /// Final state.
    #[serde(rename = "final")]
    pub final_state: FinalState,
    /// What the soil did (soil model runs only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub soil: Option<SoilSummary>,
}

/// What the soil did to a run of the soil model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SoilSummary {
    /// Largest sinkage of any wheel at any control instant (m).
    pub max_sinkage_m: f64,
    /// The wheel (1-based) and time (s) of that sinkage.
    pub max_sinkage_wheel: usize,
    /// Time of the largest sinkage (s).
    pub max_sinkage_t_s: f64,
    /// Whether the rover was immobilised: a wheel embedded (the soil cannot carry its load
    /// with the wheel sunk to its axle), or every wheel at full voltage (at least 95 % of
    /// its supply limit) spinning with at least 95 % slip (the body's speed over ground at
    /// most 5 % of the wheels' mean rim speed) for [`IMMOBILE_HOLD`] seconds. The run stops
    /// there.
    pub immobilised: bool,
    /// When it was immobilised (s): the start of the spinning, or the embedding.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub immobilised_at_s: Option<f64>,
    /// Why: `embedded` or `spinning`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub immobilised_cause: Option<String>,
}

/// How long the wheels must spin in place at full voltage before the run calls the rover
/// immobilised (s).
pub const IMMOBILE_HOLD: f64 = 2.0;

/// Watches a soil run for its largest sinkage and for immobilisation.
#[derive(Debug, Default)]
struct SoilWatch {
    max_sinkage: (f64, usize, f64),
    spinning_since: Option<f64>,
    immobilised: Option<(f64, &'static str, String)>,
}

impl SoilWatch {
    /// Records `s`; returns the failure message once the rover is immobilised.
    fn record(&mut self, s: &Snapshot, limits: &[f64]) -> Option<String> {
        for (k, w) in s.wheels.iter().enumerate() {
            if w.contact.sinkage > self.max_sinkage.0 {
                self.max_sinkage = (w.contact.sinkage, k + 1, s.t);
            }
        }
        if let Some(k) = s.wheels.iter().position(|w| w.contact.embedded) {
            let message = format!(
                "immobilised at {} s: wheel {} is embedded (the soil cannot carry its load of {:.3} N with the wheel sunk to its axle)",
                s.t,
                k + 1,
                s.wheels[k].contact.load
            );
            self.immobilised = Some((s.t, "embedded", message.clone()));
            return Some(message);
        }
        let n = s.wheels.len().max(1) as f64;
        let rim = s.wheels.iter().map(|w| w.contact.u_tan.abs()).sum::<f64>() / n;
        let full = s.wheels.iter().zip(limits).all(|(w, &limit)| w.voltage.abs() >= 0.95 * limit);
        let speed = magnitude(s.nu[0], s.nu[1]);
        if full && rim > 0.0 && speed <= 0.05 * rim {
            let since = *self.spinning_since.get_or_insert(s.t);
            if s.t - since >= IMMOBILE_HOLD - 1e-9 {
                let message = format!(
                    "immobilised at {since} s: every wheel spinning at full voltage with at least 95 % slip for {IMMOBILE_HOLD} s (rim speed {rim:.3} m/s, ground speed {speed:.4} m/s)"
                );
                self.immobilised = Some((since, "spinning", message.clone()));
                return Some(message);
            }
        } else {
            self.spinning_since = None;
        }
        None
    }

    fn summary(&self) -> SoilSummary {
        let (max_sinkage_m, max_sinkage_wheel, max_sinkage_t_s) = self.max_sinkage;
        SoilSummary {
            max_sinkage_m,
            max_sinkage_wheel,
            max_sinkage_t_s,
            immobilised: self.immobilised.is_some(),
            immobilised_at_s: self.immobilised.as_ref().map(|i| i.0),
            immobilised_cause: self.immobilised.as_ref().map(|i| i.1.to_owned()),
        }
    }
}

/// Running means of the slip while turning and while driving straight.
#[derive(Debug, Default, Clone, Copy)]
struct SlipStatistics {
    turning: (f64, u64),
    straight: (f64, u64),
}

impl SlipStatistics {
    fn record(&mut self, snapshot: &Snapshot) {
        let speed = magnitude(snapshot.nu[0], snapshot.nu[1]);
        if speed < MOVING_SPEED {
            return;
        }
        let n = snapshot.wheels.len().max(1) as f64;
        let slip = snapshot.wheels.iter().map(|w| magnitude(w.contact.slip_x, w.contact.slip_y)).sum::<f64>() / n;
        let bucket = if snapshot.nu[5].abs() >= TURNING_YAW_RATE { &mut self.turning } else { &mut self.straight };
        bucket.0 += slip;
        bucket.1 += 1;
    }

    fn mean(bucket: (f64, u64)) -> f64 {
        if bucket.1 == 0 { 0.0 } else { bucket.0 / bucket.1 as f64 }
    }
}

/// The true navigation state of a simulation now, as the autopilot's navigation block
/// receives it (before any measurement noise).
#[must_use]
pub fn true_nav_state(sim: &Simulation) -> NavState {
    let s = sim.state();
    NavState {
        t: sim.time(),
        x: s[index::X],
        y: s[index::Y],
        psi: s[index::PSI],
        u: s[index::U],
        v: s[index::V],
        r: s[index::R],
    }
}

/// Runs `scenario` with the `kind` friction model, feeding every control instant to
/// `observer`. A failure while running ends the run and is reported in the summary
/// (`completed: false`, `failure`), not as an error; so is a closed-loop run that has
/// not reached its last waypoint by `duration`.
///
/// # Errors
/// Input errors (nothing is run) and the observer's I/O errors.
pub fn run(
    scenario: &Scenario,
    kind: FrictionKind,
    observer: &mut dyn RunObserver,
) -> Result<RunSummary, ScenarioError> {
    run_prepared(scenario, kind, prepare(scenario, kind)?, observer)
}

/// As [`run`], for a scenario already built by [`prepare`] (`prepared` must come from
/// `scenario` and `kind`), so that a caller who validated it first does not build it twice,
/// and a caller with a [`crate::Controller`] of their own can put it in
/// [`Prepared::controller`] first: the runner asks it for the voltages at every control
/// instant and summarises the run as for the scenario's own input.
///
/// # Errors
/// The observer's I/O errors, and [`ScenarioError::Interrupted`] once
/// [`crate::interrupt::request`] was called.
pub fn run_prepared(
    scenario: &Scenario,
    kind: FrictionKind,
    prepared: Prepared,
    observer: &mut dyn RunObserver,
) -> Result<RunSummary, ScenarioError> {
    let Prepared { simulation: mut sim, mut controller, steps } = prepared;
    let wheels = sim.rover().wheel_count();
    let mut voltages = vec![0.0; wheels];
    let mut max_sideslip: f64 = 0.0;
    let mut max_cross_track: f64 = 0.0;
    let mut slips = SlipStatistics::default();
    let (mut lift_off_steps, mut load_unconverged_steps) = (0, 0);
    let mut failure = None;
    let end = steps as f64 * sim.control_period();
    let waypoints_total = controller.progress().map_or(0, |p| p.total);
    let mut finished = false;
    let lookahead = scenario.simulation.input_lookahead;
    let on_soil = kind == FrictionKind::Soil;
    let mut soil = SoilWatch::default();
    let limits: Vec<f64> = sim.rover().wheels().iter().map(|w| w.motor.applied_voltage(f64::MAX).abs()).collect();
    observer.start(&RowLayout { wheels, sinkage: kind == FrictionKind::Soil })?;
    for step in 0..=steps {
        if crate::interrupt::requested() {
            return Err(ScenarioError::Interrupted);
        }
        // The controller sees the state at this instant; its voltages hold for the next period.
        let status = controller.update(&sim, &mut voltages);
        if lookahead && let Some(until) = controller.inputs_hold_until(sim.time(), sim.control_period()) {
            sim.hold_inputs_until(until.min(end));
        }
        max_cross_track = max_cross_track.max(status.cross_track_error.abs());
        finished = status.finished;
        sim.set_voltages(&voltages)?;
        let snapshot = match sim.snapshot() {
            Ok(s) => s,
            Err(e) => {
                failure = Some(e.to_string());
                break;
            }
        };
        let (u, v) = (snapshot.nu[0], snapshot.nu[1]);
        let speed = magnitude(u, v);
        if speed >= MOVING_SPEED {
            max_sideslip = max_sideslip.max((v / speed).clamp(-1.0, 1.0).asin().abs().to_degrees());
        }
        slips.record(snapshot);
        lift_off_steps += u64::from(snapshot.lift_off);
        load_unconverged_steps += u64::from(!snapshot.load_converged);
        observer.record(snapshot)?;
        if on_soil && let Some(message) = soil.record(snapshot, &limits) {
            failure = Some(message);
            break;
        }
        if step == steps || finished {
            break;
        }
        if let Err(e) = sim.step() {
            failure = Some(e.to_string());
            break;
        }
    }
    let waypoints_reached = controller.progress().map_or(0, |p| p.reached);
    if failure.is_none() && waypoints_reached < waypoints_total {
        failure = Some(if finished {
            format!(
                "the controller stopped at {} s with {waypoints_reached} of {waypoints_total} waypoints",
                sim.time()
            )
        } else {
            format!(
                "time limit of {} s reached with {waypoints_reached} of {waypoints_total} waypoints",
                scenario.duration
            )
        });
    }
    let state = sim.state();
    let stats = sim.stats();
    Ok(RunSummary {
        scenario: scenario.name.clone(),
        friction: kind.name().into(),
        tyre: sim.rover().friction().tyre_description(),
        integrator: sim.integrator_name().into(),
        sim_time_s: sim.time(),
        steps: (sim.time() / sim.control_period()).round() as u64,
        integrator_steps: stats.steps,
        rejected_steps: stats.rejected,
        rhs_evals: sim.rover().evaluations(),
        completed: failure.is_none(),
        failure,
        waypoints_reached,
        waypoints_total,
        max_sideslip_deg: max_sideslip,
        max_cross_track_m: max_cross_track,
        mean_slip_turning: SlipStatistics::mean(slips.turning),
        mean_slip_straight: SlipStatistics::mean(slips.straight),
        supply_energy_j: state[index::ENERGY],
        lift_off_steps,
        load_unconverged_steps,
        final_state: FinalState {
            x: state[index::X],
            y: state[index::Y],
            psi: state[index::PSI],
            u: state[index::U],
            v: state[index::V],
        },
        soil: on_soil.then(|| soil.summary()),
    })
}
