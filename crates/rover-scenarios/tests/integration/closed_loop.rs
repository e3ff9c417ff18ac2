//! The paper's closed-loop claims (section IV-B and IV-C) as tests, and closed-loop bad input.

use rover_scenarios::monte_carlo::Study;
use rover_scenarios::{
    Discard, FrictionKind, InputConfig, RunObserver, Scenario, ScenarioError, SweepAxis, TerrainConfig, builtin,
    prepare, run,
};
use rover_sim::Snapshot;

/// Records each wheel's tangential velocity at every control instant.
#[derive(Default)]
struct WheelSpeeds(Vec<Vec<f64>>);

impl RunObserver for WheelSpeeds {
    fn record(&mut self, snapshot: &Snapshot) -> Result<(), ScenarioError> {
        self.0.push(snapshot.wheels.iter().map(|w| w.contact.u_tan).collect());
        Ok(())
    }
}

fn on_slope(mut scenario: Scenario, slope_deg: f64) -> Scenario {
    scenario.environment.terrain = TerrainConfig::InclinedPlane { slope_deg, uphill_deg: 90.0 };
    scenario
}

#[test]
fn flat_serpentine_reaches_every_waypoint_and_slips_more_in_turns() {
    // Paper IV-B and Fig. 9: the closed loop turns the rover through every waypoint, and the
    // opposing forces of the two sides in a skid-steer turn make the wheels slip more there.
    let scenario = builtin("serpentine-2d").unwrap();
    for kind in FrictionKind::BOTH {
        let s = run(&scenario, kind, &mut Discard).unwrap();
        assert!(s.completed, "{kind}: {:?}", s.failure);
        assert_eq!((s.waypoints_reached, s.waypoints_total), (6, 6));
    }
    let slip = run(&scenario, FrictionKind::Slip, &mut Discard).unwrap();
    assert!(slip.mean_slip_turning > 10.0 * slip.mean_slip_straight, "{slip:?}");
}

#[test]
fn ten_degree_slope_changes_the_wheel_speeds_little() {
    // Paper IV-C: on a 10 degree slope the rover still follows the serpentine, and its wheel
    // speeds differ little from the flat run (compared over the time both runs last).
    let mut flat = WheelSpeeds::default();
    let mut slope = WheelSpeeds::default();
    let s2 = run(&builtin("serpentine-2d").unwrap(), FrictionKind::Slip, &mut flat).unwrap();
    let s3 = run(&builtin("serpentine-3d").unwrap(), FrictionKind::Slip, &mut slope).unwrap();
    assert!(s2.completed && s3.completed, "{:?} {:?}", s2.failure, s3.failure);
    let n = flat.0.len().min(slope.0.len());
    let mean_abs = |a: &[Vec<f64>]| a[..n].iter().flatten().map(|v| v.abs()).sum::<f64>() / (4 * n) as f64;
    let mean_diff = flat.0[..n]
        .iter()
        .zip(&slope.0[..n])
        .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
        .sum::<f64>()
        / (4 * n) as f64;
    // Differences are a fraction of the speeds themselves (measured: see docs/validation.md).
    assert!(mean_diff < 0.5 * mean_abs(&flat.0), "mean difference {mean_diff}");
}

#[test]
fn slip_model_follows_the_serpentine_on_a_thirty_degree_slope() {
    // Paper IV-C: the friction model lets the rover follow the waypoints up to 30 degrees.
    let s = run(&on_slope(builtin("serpentine-2d").unwrap(), 30.0), FrictionKind::Slip, &mut Discard).unwrap();
    assert!(s.completed, "{:?}", s.failure);
    assert_eq!(s.waypoints_reached, 6);
}

#[test]
fn torque_model_breaks_down_on_a_slope() {
    // Paper IV-C: in 3D the torque model's sideslip grows until it breaks down. It has no
    // lateral grip but a linear damping, so the weight component across the slope makes it
    // drift sideways at v = m g sin(slope) / 21.07 N s/m, twice the mission speed at 10 degrees.
    let s = run(&builtin("serpentine-3d").unwrap(), FrictionKind::Torque, &mut Discard).unwrap();
    assert!(!s.completed);
    assert!(s.max_sideslip_deg > 60.0, "{s:?}");
    assert!(s.failure.unwrap().contains("time limit"));
}

#[test]
fn a_run_that_cannot_finish_stops_at_its_time_limit() {
    let mut scenario = builtin("serpentine-2d").unwrap();
    scenario.duration = 5.0;
    let s = run(&scenario, FrictionKind::Slip, &mut Discard).unwrap();
    assert!(!s.completed);
    assert!((s.sim_time_s - 5.0).abs() < 1e-9);
    assert!(s.failure.unwrap().contains("0 of 6 waypoints"));
}

fn error_for(mutate: impl Fn(&mut Scenario)) -> String {
    let mut scenario = builtin("serpentine-2d").unwrap();
    mutate(&mut scenario);
    let err = prepare(&scenario, FrictionKind::Slip).unwrap_err();
    assert!(err.is_input_error());
    err.to_string()
}

fn autopilot(scenario: &mut Scenario) -> (&mut Vec<rover_gnc::Waypoint>, &mut rover_gnc::AutopilotConfig) {
    match &mut scenario.input {
        InputConfig::Autopilot { waypoints, autopilot } => (waypoints, autopilot),
        _ => unreachable!("the serpentine is closed loop under the autopilot"),
    }
}

#[test]
fn closed_loop_bad_input_names_the_field() {
    let e = error_for(|s| autopilot(s).0.clear());
    assert!(e.starts_with("input.waypoints:"), "{e}");
    let e = error_for(|s| autopilot(s).0[3].x = f64::NAN);
    assert!(e.starts_with("input.waypoints[3].x:"), "{e}");
    let e = error_for(|s| autopilot(s).1.acceptance_radius = 0.0);
    assert!(e.starts_with("input.autopilot.acceptance_radius:"), "{e}");
    let e = error_for(|s| autopilot(s).1.control_period = 0.02);
    assert!(e.starts_with("input.autopilot.control_period:"), "{e}");
    let e = error_for(|s| s.simulation.control_period = -0.01);
    assert!(e.starts_with("simulation.control_period:"), "{e}");
    let e = error_for(|s| s.environment.terrain = TerrainConfig::InclinedPlane { slope_deg: 90.0, uphill_deg: 0.0 });
    assert!(e.starts_with("environment.terrain.slope_deg:"), "{e}");
}

/// The one axis of the slope sweep's grid.
fn slope_axis(scenario: &mut Scenario) -> &mut SweepAxis {
    &mut scenario.sweep.as_mut().expect("the slope sweep's grid").axis[0]
}

#[test]
fn sweep_ranges_are_validated() {
    let mut scenario = builtin("slope-sweep").unwrap();
    slope_axis(&mut scenario).step = Some(0.0);
    let e = rover_scenarios::validate(&scenario, FrictionKind::Slip).unwrap_err().to_string();
    assert!(e.starts_with("sweep.axis[0].step: must be greater than 0"), "{e}");
    slope_axis(&mut scenario).step = Some(1.0);
    slope_axis(&mut scenario).to = Some(90.0);
    let e = rover_scenarios::validate(&scenario, FrictionKind::Slip).unwrap_err().to_string();
    assert!(e.starts_with("sweep.axis[0].to: 90 is outside the valid range of environment.terrain.slope_deg"), "{e}");
    let study = Study::new(&builtin("slope-sweep").unwrap(), FrictionKind::Slip).unwrap();
    assert_eq!(study.labels(), [rover_scenarios::SLOPE_PATH]);
    assert_eq!(study.runs(), 36);
    assert_eq!((study.values(0), study.values(35)), (vec![0.0], vec![35.0]));
}

/// `scenario` with the paper's own formulation: slip normalised by `max(|u_wc|, |r omega|)`
/// the chassis-alone pitch and roll balance, and the velocity floor's damper at standstill.
fn with_paper_options(mut scenario: Scenario) -> Scenario {
    scenario.rover.slip.low_speed.normalisation = rover_friction::SlipNormalisation::Paper;
    scenario.rover.slip.load_balance = rover_friction::LoadBalance::Paper;
    scenario.rover.slip.low_speed.standstill = rover_friction::Standstill::Damper;
    scenario
}

#[test]
fn the_papers_options_reproduce_the_papers_formulation_bit_for_bit() {
    // Regression values: the summaries these runs gave before the bounded slip and the
    // wheels' spin existed (commit 2a60b36, `rover run NAME`, summary.json), where the
    // paper's formulation was the only one. Choosing the paper's options must give them
    // again exactly, so every figure of the paper stays reproducible.
    for (name, energy, x, y, evaluations) in [
        ("straight-line", 363.02987180862345, -0.004888910518718278, 1.2005551420366477e-10, 6630),
        ("serpentine-2d", 143.86824623940367, 5.847564390868514, 0.08507002671609852, 26207),
    ] {
        let summary = run(&with_paper_options(builtin(name).unwrap()), FrictionKind::Slip, &mut Discard).unwrap();
        assert_eq!(summary.supply_energy_j.to_bits(), f64::to_bits(energy), "{name}: {}", summary.supply_energy_j);
        assert_eq!(summary.final_state.x.to_bits(), f64::to_bits(x), "{name}: {}", summary.final_state.x);
        assert_eq!(summary.final_state.y.to_bits(), f64::to_bits(y), "{name}: {}", summary.final_state.y);
        // The cost may only fall: the Jacobian columns the rover gives itself since then
        // (the heading's on level ground, the actuators') take no evaluation.
        assert!(summary.rhs_evals <= evaluations, "{name}: {} evaluations", summary.rhs_evals);
    }
}

#[test]
fn parked_across_a_slope_steeper_than_its_grip_the_rover_slides_at_its_sliding_friction() {
    // At 0 V across a 42 degree slope (tan 0.90, more than the lateral grip k_y mu of the
    // tyres), the wheels slide sideways without rolling: the slope pulls with g sin(a) and
    // the tyres hold with their full-slip friction, k_y mu(1) g cos(a) (Coulomb sliding).
    // The paper's slip puts a sideways-sliding wheel far out on the curve's tail, where the
    // magic formula keeps 0.16 of its peak, and the rover runs away.
    let mut parked = builtin("straight-line").unwrap();
    parked.duration = 5.0;
    parked.input =
        InputConfig::VoltageSchedule { segments: vec![rover_scenarios::VoltageSegment { until: 5.0, voltage: 0.0 }] };
    parked.environment.terrain = TerrainConfig::InclinedPlane { slope_deg: 42.0, uphill_deg: 90.0 };
    let slide = run(&parked, FrictionKind::Slip, &mut Discard).unwrap();
    let tyre = rover_friction::PaperPacejka::new(rover_friction::PaperPacejkaParams::default()).unwrap();
    let full_slip = rover_friction::TyreModel::mu(&tyre, 1.0, &rover_friction::TyreConditions::REFERENCE);
    let (slope, k_y) = (42.0_f64.to_radians(), parked.rover.slip.k_y);
    let coulomb = 9.81 * (slope.sin() - k_y * full_slip * slope.cos());
    assert!(coulomb > 0.0, "the slope is steeper than the grip");
    let speed = slide.final_state.v.abs();
    assert!(
        (speed / (coulomb * 5.0) - 1.0).abs() < 0.1,
        "sliding at {speed} m/s after 5 s, Coulomb {} m/s",
        coulomb * 5.0
    );
    let runaway = run(&with_paper_options(parked.clone()), FrictionKind::Slip, &mut Discard).unwrap();
    assert!(runaway.final_state.v.abs() > 5.0 * speed, "the paper's slip: {} m/s", runaway.final_state.v);
    // The elastic patch holds only what the curve can carry: beyond it, the same slide.
    let elastic = run(&with_standstill(parked, rover_friction::Standstill::Elastic), FrictionKind::Slip, &mut Discard);
    let elastic_speed = elastic.unwrap().final_state.v.abs();
    assert!(
        (elastic_speed / (coulomb * 5.0) - 1.0).abs() < 0.1,
        "elastic patch: {elastic_speed} m/s after 5 s, Coulomb {} m/s",
        coulomb * 5.0
    );
}

/// `scenario` with the standstill treatment `standstill`.
fn with_standstill(mut scenario: Scenario, standstill: rover_friction::Standstill) -> Scenario {
    scenario.rover.slip.low_speed.standstill = standstill;
    scenario
}

/// The reference rover parked at 0 V for an hour across a slope of `slope_deg`, the
/// voltage held, so the control period is long.
fn parked_for_an_hour(slope_deg: f64) -> Scenario {
    let mut parked = builtin("straight-line").unwrap();
    parked.duration = 3600.0;
    parked.simulation.control_period = 0.5;
    parked.input = InputConfig::VoltageSchedule {
        segments: vec![rover_scenarios::VoltageSegment { until: parked.duration, voltage: 0.0 }],
    };
    parked.environment.terrain = TerrainConfig::InclinedPlane { slope_deg, uphill_deg: 90.0 };
    parked
}

#[test]
fn parked_across_a_twenty_degree_slope_the_elastic_patch_holds_the_rover_for_an_hour() {
    // Issue 14: parked at 0 V across 20 degrees (tan 0.36, well inside the grip k_y mu_max =
    // 0.9), the rover must drift less than 1 mm in an hour. The elastic patch settles
    // at the deflection that carries the slope's pull, m g sin(a) / (k_y mu'(0) W cos(a) /
    // sigma) = 0.09 mm, and then holds exactly; the floor's damper creeps all hour at the
    // speed at which it carries that pull.
    let held = run(
        &with_standstill(parked_for_an_hour(20.0), rover_friction::Standstill::Elastic),
        FrictionKind::Slip,
        &mut Discard,
    )
    .unwrap();
    let drift = held.final_state.x.hypot(held.final_state.y);
    assert!(drift < 1e-3, "elastic patch drifted {drift} m in an hour");
    // The spring's deflection under the pull, from the curve's slope at zero, B C mu_max = 19.
    let (slope, sigma) = (20.0_f64.to_radians(), held_sigma());
    let settled = slope.tan() * sigma / (0.9 * 19.0);
    assert!((drift / settled - 1.0).abs() < 0.1, "drift {drift} m, the spring's deflection {settled} m");
    let crept = run(
        &with_standstill(parked_for_an_hour(20.0), rover_friction::Standstill::Damper),
        FrictionKind::Slip,
        &mut Discard,
    )
    .unwrap();
    assert!(crept.final_state.y.abs() > 0.3, "the damper creeps: {} m", crept.final_state.y);
}

/// Records where the rover is at and after `after` seconds.
struct PositionsAfter {
    after: f64,
    positions: Vec<[f64; 2]>,
}

impl RunObserver for PositionsAfter {
    fn record(&mut self, snapshot: &Snapshot) -> Result<(), ScenarioError> {
        if snapshot.t >= self.after {
            self.positions.push([snapshot.eta[0], snapshot.eta[1]]);
        }
        Ok(())
    }
}

#[test]
fn every_tyre_model_holds_the_parked_rover_across_twenty_degrees() {
    // The patch works with any curve: every catalogue model at its defaults keeps the
    // parked rover within 1 mm of where it stopped for an hour. LuGre, which holds by its
    // own bristles (no patch), first presettles by 41 mm: its default bristles are those
    // of a HMMWV tyre, soft for this rover (sigma0_y = 60 1/m); from 60 s on it holds too.
    for info in rover_friction::catalogue() {
        let mut parked = with_standstill(parked_for_an_hour(20.0), rover_friction::Standstill::Elastic);
        for wheel in &mut parked.rover.wheels {
            wheel.tyre = info.default_spec.into();
        }
        let mut observer = PositionsAfter { after: 60.0, positions: Vec::new() };
        let held = run(&parked, FrictionKind::Slip, &mut observer).unwrap();
        let end = [held.final_state.x, held.final_state.y];
        let settled = observer.positions[0];
        let since_settled = (end[0] - settled[0]).hypot(end[1] - settled[1]);
        assert!(since_settled < 1e-3, "{}: drifted {since_settled} m from 60 s to 3600 s", info.name);
        let drift = end[0].hypot(end[1]);
        let limit = if info.states > 0 { 0.05 } else { 1e-3 };
        assert!(drift < limit, "{}: drifted {drift} m in an hour", info.name);
    }
}

fn held_sigma() -> f64 {
    rover_friction::LowSpeed::default().relaxation_length
}

#[test]
fn parked_on_flat_ground_the_elastic_patch_keeps_the_rover_exactly_at_rest() {
    let mut flat = with_standstill(parked_for_an_hour(0.0), rover_friction::Standstill::Elastic);
    flat.environment.terrain = TerrainConfig::Flat;
    let rest = run(&flat, FrictionKind::Slip, &mut Discard).unwrap();
    let s = rest.final_state;
    assert_eq!([s.x, s.y, s.u, s.v].map(f64::to_bits), [0.0_f64.to_bits(); 4], "{s:?}");
}
