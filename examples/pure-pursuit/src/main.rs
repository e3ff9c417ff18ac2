//! A controller of your own in the scenario runner: pure pursuit on the paper's serpentine.
//!
//! [`PurePursuit`] implements [`rover_scenarios::Controller`]: each control period it
//! picks the point of the waypoint path one look-ahead distance away, steers for it on
//! the arc through it (curvature `2 sin(alpha) / L`, Coulter 1992), and turns the speed and
//! yaw-rate set-points into left and right voltages (feed-forward through the motor's
//! steady state, proportional feedback on the measured surge and yaw rate). Set as the
//! prepared scenario's controller, it runs through the same runner as the built-in
//! autopilot, with the same `timeseries.csv`, `summary.json` and waypoint accounting.
//!
//! ```sh
//! cargo run --release -p example-pure-pursuit            # writes out/pure-pursuit/serpentine-2d/slip
//! ```
//!
//! It runs the serpentine with both the paper's line-of-sight autopilot and pure pursuit and
//! prints the two summaries side by side.

use std::path::Path;

use anyhow::{Context, bail};
use rover_actuator::DcMotor;
use rover_gnc::Waypoint;
use rover_scenarios::{
    ControlStatus, Controller, Discard, FrictionKind, InputConfig, Progress, RunSummary, builtin, prepare,
    run_prepared_to_dir,
};
use rover_sim::Simulation;
use rover_sim::rover::index;

/// Pure-pursuit path following for a skid-steer rover.
#[derive(Debug)]
struct PurePursuit {
    waypoints: Vec<Waypoint>,
    /// Look-ahead distance L (m).
    look_ahead: f64,
    /// A waypoint counts as reached within this distance (m).
    acceptance_radius: f64,
    /// Speed set-point (m/s).
    speed: f64,
    /// Wheel speed per volt of the unloaded motor in steady state (rad/s per V).
    speed_per_volt: f64,
    /// Feedback gains on the surge error (V per m/s) and the yaw-rate error (V per rad/s).
    speed_gain: f64,
    yaw_rate_gain: f64,
    /// Half the track and the wheel radius (m), and which wheels are on the left.
    half_track: f64,
    radius: f64,
    is_left: Vec<bool>,
    supply_limit: f64,
    /// Waypoints reached so far (the next one is `waypoints[reached]`).
    reached: usize,
}

impl PurePursuit {
    /// The look-ahead point: where the circle of radius L around `(x, y)` leaves the path
    /// segment into the next waypoint, or that waypoint if the circle holds the segment's end.
    fn target(&self, x: f64, y: f64) -> (f64, f64) {
        let to = self.waypoints[self.reached];
        let from = match self.reached {
            0 => Waypoint { x, y },
            k => self.waypoints[k - 1],
        };
        let (dx, dy) = (to.x - from.x, to.y - from.y);
        let (fx, fy) = (from.x - x, from.y - y);
        // |from + s d - p| = L for s in [0, 1], the larger root.
        let (a, b, c) = (dx * dx + dy * dy, 2.0 * (fx * dx + fy * dy), fx * fx + fy * fy - self.look_ahead.powi(2));
        let disc = b * b - 4.0 * a * c;
        if a <= f64::EPSILON || disc < 0.0 {
            return (to.x, to.y);
        }
        let s = ((-b + disc.sqrt()) / (2.0 * a)).clamp(0.0, 1.0);
        (from.x + s * dx, from.y + s * dy)
    }
}

impl Controller for PurePursuit {
    fn update(&mut self, sim: &Simulation, voltages: &mut [f64]) -> ControlStatus {
        let state = sim.state();
        let (x, y, psi) = (state[index::X], state[index::Y], state[index::PSI]);
        let (u, r) = (state[index::U], state[index::R]);
        while self.reached < self.waypoints.len() {
            let next = self.waypoints[self.reached];
            if (next.x - x).hypot(next.y - y) > self.acceptance_radius {
                break;
            }
            self.reached += 1;
        }
        if self.reached == self.waypoints.len() {
            voltages.fill(0.0);
            return ControlStatus { finished: true, cross_track_error: 0.0 };
        }
        let (tx, ty) = self.target(x, y);
        // Bearing clockwise from north, as the heading; alpha > 0: the target is to the right.
        let alpha = ((ty - y).atan2(tx - x) - psi + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        let distance = (tx - x).hypot(ty - y).max(1e-6);
        let yaw_rate = 2.0 * alpha.sin() / distance * self.speed;
        let common = self.speed_gain * (self.speed - u);
        let turn = self.yaw_rate_gain * (yaw_rate - r);
        for (v, &left) in voltages.iter_mut().zip(&self.is_left) {
            // A right turn (r > 0) speeds the left wheels: u_wc = u - r Y_n with Y_n < 0.
            let side = if left { 1.0 } else { -1.0 };
            let wheel_speed = (self.speed + side * yaw_rate * self.half_track) / self.radius;
            let command = wheel_speed / self.speed_per_volt + common + side * turn;
            *v = command.clamp(-self.supply_limit, self.supply_limit);
        }
        let segment_from =
            if self.reached == 0 { Waypoint { x: 0.0, y: 0.0 } } else { self.waypoints[self.reached - 1] };
        let to = self.waypoints[self.reached];
        let (dx, dy) = (to.x - segment_from.x, to.y - segment_from.y);
        let cross_track = (dx * (y - segment_from.y) - dy * (x - segment_from.x)) / dx.hypot(dy).max(1e-12);
        ControlStatus { finished: false, cross_track_error: cross_track }
    }

    fn reset(&mut self) {
        self.reached = 0;
    }

    fn progress(&self) -> Option<Progress> {
        Some(Progress { reached: self.reached, total: self.waypoints.len() })
    }
}

fn print_row(name: &str, s: &RunSummary) {
    println!(
        "{name:<22} {:>10} {:>8.2} {:>10.3} {:>12.3} {:>10.1} {:>9.3}",
        format!("{}/{}", s.waypoints_reached, s.waypoints_total),
        s.sim_time_s,
        s.max_cross_track_m,
        s.mean_slip_turning,
        s.supply_energy_j,
        s.max_sideslip_deg
    );
}

fn main() -> anyhow::Result<()> {
    let scenario = builtin("serpentine-2d")?;
    let kind = FrictionKind::Slip;
    let InputConfig::Autopilot { waypoints, autopilot } = &scenario.input else {
        bail!("serpentine-2d is a closed-loop scenario");
    };

    // The paper's autopilot, as `rover run serpentine-2d` runs it.
    let line_of_sight = rover_scenarios::run(&scenario, kind, &mut Discard)?;

    // The same scenario with our controller in the autopilot's place.
    let mut prepared = prepare(&scenario, kind)?;
    let rover = prepared.simulation.rover();
    let wheel = &scenario.rover.wheels[0];
    let dc = wheel.motor.as_dc().context("serpentine-2d's wheels have DC motors")?;
    let motor = DcMotor::new(*dc)?;
    prepared.controller = Box::new(PurePursuit {
        waypoints: waypoints.clone(),
        look_ahead: 0.35,
        acceptance_radius: autopilot.acceptance_radius,
        speed: autopilot.desired_speed,
        speed_per_volt: motor.steady_state_speed(1.0, 0.0),
        speed_gain: 20.0,
        yaw_rate_gain: 15.0,
        half_track: wheel.y.abs(),
        radius: wheel.radius,
        is_left: rover.wheels().iter().map(|w| w.geometry.is_left()).collect(),
        supply_limit: dc.supply_limit,
        reached: 0,
    });
    let dir = Path::new("out/pure-pursuit/serpentine-2d/slip");
    let pursuit = run_prepared_to_dir(&scenario, kind, prepared, dir, &mut Discard)
        .with_context(|| format!("writing {}", dir.display()))?;

    println!(
        "{:<22} {:>10} {:>8} {:>10} {:>12} {:>10} {:>9}",
        "serpentine-2d, slip", "waypoints", "time s", "max xte m", "slip turning", "energy J", "max beta"
    );
    print_row("line of sight (paper)", &line_of_sight);
    print_row("pure pursuit", &pursuit);
    println!("wrote {}/timeseries.csv and summary.json", dir.display());
    if !pursuit.completed {
        bail!("pure pursuit did not finish: {:?}", pursuit.failure);
    }
    Ok(())
}
