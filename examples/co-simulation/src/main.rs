//! Your own controller in the loop, co-simulation style: the runner steps, you decide.
//!
//! The example takes the reference rover and its slip friction model from the built-in
//! `straight-line` scenario (the scenario's voltage schedule is replaced), starts it
//! already rolling at 0.3 m/s with [`rover_sim::Simulation::set_state`], and drives it
//! with a controller of its own, a [`rover_scenarios::Controller`]: each control period
//! the runner ([`rover_scenarios::run_prepared`]) asks it for the wheel voltages from the
//! simulation at that instant, holds them for the period (0.01 s) and steps. The
//! controller is a proportional speed loop to 0.5 m/s with a feed-forward term, plus a
//! timed left turn from 3 s to 5 s.
//!
//! An observer ([`rover_scenarios::RunObserver`]) prints the state once a second and
//! keeps the per-wheel slip, load and force in the middle of the turn; the run's summary
//! gives the final pose and the integrator's work.
//!
//! ```sh
//! cargo run --release -p example-co-simulation
//! ```
//!
//! `Controller::update` is where a co-simulation would exchange data with another tool
//! (send the state, receive the voltages), or where your own guidance and control code
//! would sit; through the runner it gets the same output files, summaries and
//! interruption handling as the built-in inputs.

use anyhow::Context;
use rover_actuator::DcMotor;
use rover_scenarios::{
    ControlStatus, Controller, FrictionKind, RunObserver, ScenarioError, builtin, prepare, run_prepared,
};
use rover_sim::rover::index;
use rover_sim::{Simulation, Snapshot};

/// Speed set-point (m/s).
const TARGET_SPEED: f64 = 0.5;
/// Speed at the start (m/s).
const START_SPEED: f64 = 0.3;
/// Proportional gain of the speed loop (V per m/s).
const SPEED_GAIN: f64 = 10.0;
/// The turn: from `TURN_START` to `TURN_END` (s) the right wheels get `TURN_VOLTS` more
/// and the left wheels `TURN_VOLTS` less, which turns the rover left.
const TURN_START: f64 = 3.0;
const TURN_END: f64 = 5.0;
const TURN_VOLTS: f64 = 1.5;
/// Simulated time (s).
const DURATION: f64 = 8.0;

/// Our controller: `V = V_ff + Kp (v_d - u)` on every wheel, +-`TURN_VOLTS` during the turn.
#[derive(Debug)]
struct SpeedAndTurn {
    feed_forward: f64,
    is_left: Vec<bool>,
}

impl Controller for SpeedAndTurn {
    fn update(&mut self, sim: &Simulation, voltages: &mut [f64]) -> ControlStatus {
        let (t, u) = (sim.time(), sim.state()[index::U]);
        let speed_command = self.feed_forward + SPEED_GAIN * (TARGET_SPEED - u);
        let turn = if (TURN_START..TURN_END).contains(&t) { TURN_VOLTS } else { 0.0 };
        for (v, &left) in voltages.iter_mut().zip(&self.is_left) {
            *v = if left { speed_command - turn } else { speed_command + turn };
        }
        ControlStatus::default()
    }

    /// No state: the voltages follow from the time and the speed alone.
    fn reset(&mut self) {}
}

/// Prints the state once a second and keeps the snapshot in the middle of the turn.
struct Printer {
    per_second: u64,
    mid_turn_step: u64,
    step: u64,
    mid_turn: Option<Snapshot>,
}

impl RunObserver for Printer {
    fn record(&mut self, snapshot: &Snapshot) -> Result<(), ScenarioError> {
        if !snapshot.load_converged {
            eprintln!("warning: the weight-transfer loop did not converge at t = {} s", snapshot.t);
        }
        if self.step.is_multiple_of(self.per_second) {
            print_state(snapshot);
        }
        if self.step == self.mid_turn_step {
            self.mid_turn = Some(snapshot.clone());
        }
        self.step += 1;
        Ok(())
    }
}

/// A state rolling straight ahead at `speed` from the origin: body surge `u = speed` and
/// every wheel turning at `speed / radius`, so that the wheels start without slip.
fn rolling_state(sim: &Simulation, speed: f64) -> Vec<f64> {
    let rover = sim.rover();
    let mut state = rover.initial_state(0.0, 0.0, 0.0);
    state[index::U] = speed;
    for (k, wheel) in rover.wheels().iter().enumerate() {
        // Wheel speed and, for a motor with inductance, the current of the motor at 0 V;
        // the current settles to the applied voltage within L/R = 25 ms.
        let range = rover.actuator_state_range(k);
        wheel.motor.initial_state(speed / wheel.geometry.radius, &mut state[range]);
    }
    state
}

fn print_state(s: &Snapshot) {
    let n = s.wheels.len() as f64;
    let mean_slip = s.wheels.iter().map(|w| w.contact.slip_x.hypot(w.contact.slip_y)).sum::<f64>() / n;
    let (left, right) = (s.wheels[0].voltage, s.wheels[s.wheels.len() - 1].voltage);
    println!(
        "{:5.1} {:8.3} {:8.3} {:9.1} {:7.3} {:8.3} {:6.2} {:6.2} {:8.4}",
        s.t,
        s.eta[0],
        s.eta[1],
        s.eta[5].to_degrees(),
        s.nu[0],
        s.nu[5],
        left,
        right,
        mean_slip
    );
}

fn print_wheels(s: &Snapshot, weight: f64) {
    const NAMES: [&str; 4] = ["1 front-left", "2 rear-left", "3 front-right", "4 rear-right"];
    println!(
        "{:<14} {:>8} {:>8} {:>9} {:>9} {:>9} {:>9}",
        "wheel", "S_x", "S_y", "load (N)", "F_x (N)", "F_y (N)", "I (A)"
    );
    for (k, w) in s.wheels.iter().enumerate() {
        let c = &w.contact;
        println!(
            "{:<14} {:>8.4} {:>8.4} {:>9.3} {:>9.3} {:>9.3} {:>9.3}",
            NAMES.get(k).copied().unwrap_or("wheel"),
            c.slip_x,
            c.slip_y,
            c.load,
            c.force_x,
            c.force_y,
            w.current
        );
    }
    let total: f64 = s.wheels.iter().map(|w| w.contact.load).sum();
    println!("sum of the loads {total:.3} N; weight m g on flat ground {weight:.3} N");
}

fn main() -> anyhow::Result<()> {
    let mut scenario = builtin("straight-line")?;
    scenario.duration = DURATION;
    let mut prepared = prepare(&scenario, FrictionKind::Slip)?;
    let sim = &mut prepared.simulation;
    let is_left: Vec<bool> = sim.rover().wheels().iter().map(|w| w.geometry.is_left()).collect();
    let radius = sim.rover().wheels()[0].geometry.radius;
    let weight = sim.rover().body().mass() * sim.rover().gravity();
    // Feed-forward: the voltage at which the unloaded motor turns the wheel at the target speed.
    let volts_to_speed = DcMotor::new(*scenario.rover.wheels[0].motor.as_dc().context("a DC motor")?)?
        .steady_state_speed(1.0, 0.0)
        * radius;
    let feed_forward = TARGET_SPEED / volts_to_speed;

    let start = rolling_state(sim, START_SPEED);
    sim.set_state(&start).context("setting the rolling start state")?;

    println!(
        "Reference rover, slip model, integrator {}, control period {} s",
        sim.integrator_name(),
        sim.control_period()
    );
    println!(
        "Controller: V = {feed_forward:.2} V + {SPEED_GAIN} V/(m/s) x ({TARGET_SPEED} m/s - u), \
         left turn (right wheels +{TURN_VOLTS} V, left -{TURN_VOLTS} V) from {TURN_START} s to {TURN_END} s"
    );
    println!("(x north, y east; psi and r are positive turning right, so a left turn makes them negative)\n");
    println!(
        "{:>5} {:>8} {:>8} {:>9} {:>7} {:>8} {:>6} {:>6} {:>8}",
        "t (s)", "x (m)", "y (m)", "psi (deg)", "u (m/s)", "r (rad/s)", "V_l", "V_r", "mean S"
    );
    let period = sim.control_period();
    let mut printer = Printer {
        per_second: (1.0 / period).round() as u64,
        mid_turn_step: (0.5 * (TURN_START + TURN_END) / period).round() as u64,
        step: 0,
        mid_turn: None,
    };
    prepared.controller = Box::new(SpeedAndTurn { feed_forward, is_left });
    let summary = run_prepared(&scenario, FrictionKind::Slip, prepared, &mut printer)?;

    if let Some(s) = &printer.mid_turn {
        println!(
            "\nPer wheel at t = {:.1} s, in the left turn (S signed: S_x > 0 drives, S_y has the sign of v_wc):",
            s.t
        );
        print_wheels(s, weight);
    }
    let end = summary.final_state;
    println!(
        "\nFinal pose at t = {:.2} s: x = {:.3} m, y = {:.3} m, heading {:.1} deg, speed {:.3} m/s; \
         {:.1} J from the supply",
        summary.sim_time_s,
        end.x,
        end.y,
        end.psi.to_degrees(),
        end.u.hypot(end.v),
        summary.supply_energy_j
    );
    println!(
        "Integrator: {} accepted steps, {} rejected, {} right-hand-side evaluations",
        summary.integrator_steps, summary.rejected_steps, summary.rhs_evals
    );
    anyhow::ensure!(summary.completed, "the run stopped early: {:?}", summary.failure);
    Ok(())
}
