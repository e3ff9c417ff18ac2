//! Whole-rover physics: analytic references, the paper's observations, symmetry,
//! standstill and energy.

use crate::common;

use approx::assert_relative_eq;
use common::*;
use rover_actuator::DcMotorParams;
use rover_dynamics::InclinedPlane;
use rover_friction::{SlipModelParams, WheelGeometry};
use rover_sim::IntegratorConfig;
use rover_sim::rover::index;

#[test]
fn motor_steady_state_matches_the_closed_form() {
    // At steady state di/dt = domega/dt = 0, so omega = (Kt V - R tau_load) / (Kt Ke + R (b + zeta))
    // with tau_load = r_W F_XT, whatever the friction model makes F_XT.
    let mut sim = simulation(rover(slip_friction(&layout()), None), stiff());
    run_for(&mut sim, &[6.0; 4], 8.0);
    let snapshot = sim.snapshot().unwrap().clone();
    for wheel in &snapshot.wheels {
        let tau = RADIUS * wheel.contact.force_x;
        let expected = (0.35 * 6.0 - 4.0 * tau) / (0.35 * 0.35 + 4.0 * 0.010);
        assert_relative_eq!(wheel.omega, expected, max_relative = 1e-6);
    }
}

#[test]
fn coast_down_with_air_drag_follows_the_closed_form() {
    // With no ground friction, m du/dt = -k u^2 gives u(t) = u0 / (1 + k u0 t / m).
    let mut sim = simulation(rover(Box::new(Frictionless(4)), None), stiff());
    let mut state = sim.state().to_vec();
    state[index::U] = 2.0;
    sim.set_state(&state).unwrap();
    run_for(&mut sim, &[0.0; 4], 10.0);
    let expected = 2.0 / (1.0 + DRAG * 2.0 * 10.0 / MASS);
    assert_relative_eq!(sim.state()[index::U], expected, max_relative = 1e-6);
    let distance = MASS / DRAG * (1.0 + DRAG * 2.0 * 10.0 / MASS).ln();
    assert_relative_eq!(sim.state()[index::X], distance, max_relative = 1e-6);
}

#[test]
fn steady_straight_driving_has_almost_no_slip() {
    // Paper Fig. 7: once the rover cruises, the tyres only need to overcome air drag, so the
    // wheel-centre and tangential velocities are nearly equal.
    let mut sim = simulation(rover(slip_friction(&layout()), None), stiff());
    run_for(&mut sim, &[10.0; 4], 5.0);
    for wheel in &sim.snapshot().unwrap().wheels {
        let c = wheel.contact;
        assert!(c.u_wc > 1.3);
        assert_relative_eq!(c.u_wc, c.u_tan, max_relative = 1e-3);
    }
}

#[test]
fn slip_model_is_slower_than_the_torque_model() {
    // Paper Fig. 8: the torque model's current-to-force mapping pushes the rover harder than the
    // loaded motors of the slip model, which are held back by back-EMF at u = r_W omega.
    let mut slip = simulation(rover(slip_friction(&layout()), None), stiff());
    let mut torque = simulation(rover(torque_friction(&layout()), None), IntegratorConfig::REFERENCE_RK4);
    run_for(&mut slip, &[10.0; 4], 5.0);
    run_for(&mut torque, &[10.0; 4], 5.0);
    let (u_slip, u_torque) = (slip.state()[index::U], torque.state()[index::U]);
    assert!(u_slip < u_torque, "slip {u_slip}, torque {u_torque}");
    assert!(u_slip > 0.8 * u_torque, "same general behaviour: slip {u_slip}, torque {u_torque}");
}

#[test]
fn left_right_mirror_gives_a_mirrored_path() {
    // Swapping left and right voltages mirrors the problem about the x axis:
    // x and u are unchanged, y, psi, v and r change sign.
    let run = |left: f64, right: f64| {
        let mut sim = simulation(rover(slip_friction(&layout()), None), stiff());
        run_for(&mut sim, &[left, left, right, right], 3.0);
        sim.state().to_vec()
    };
    let (a, b) = (run(8.0, 4.0), run(4.0, 8.0));
    assert!(a[index::R].abs() > 0.1, "the rover turns");
    for i in [index::X, index::U] {
        assert_relative_eq!(a[i], b[i], epsilon = 1e-6, max_relative = 1e-5);
    }
    for i in [index::Y, index::PSI, index::V, index::R] {
        assert_relative_eq!(a[i], -b[i], epsilon = 1e-6, max_relative = 1e-5);
    }
    // More voltage on the left turns the rover right (positive r in NED).
    assert!(a[index::R] > 0.0 && a[index::PSI] > 0.0);
}

#[test]
fn standstill_at_zero_volts_is_exact() {
    // On flat ground at 0 V nothing drives the rover: every force is zero and it must stay put.
    let mut sim = simulation(rover(slip_friction(&layout()), None), stiff());
    run_for(&mut sim, &[0.0; 4], 60.0);
    let s = sim.state();
    assert!(s[index::U].hypot(s[index::V]) < 1e-9);
    assert!(s[index::X].hypot(s[index::Y]) < 1e-9);
}

#[test]
fn parked_on_a_slope_the_rover_creeps_at_the_back_emf_limit() {
    // The motors have no gearbox and are backdrivable: at 0 V (terminals shorted) a rover facing
    // uphill rolls back until the tyre forces balance the weight component (less the air drag),
    // and each wheel's back-EMF braking torque balances its tyre force:
    // sum F_x = m g sin(alpha) - k u^2 and omega_k = -r_W F_x,k / (Kt Ke / R + b + zeta).
    let slope = 10f64.to_radians();
    let plane = InclinedPlane::new(slope, 0.0).unwrap();
    let mut sim = simulation(rover(slip_friction(&layout()), Some(Box::new(plane))), stiff());
    run_for(&mut sim, &[0.0; 4], 10.0);
    let u = sim.state()[index::U];
    let snapshot = sim.snapshot().unwrap().clone();
    let total: f64 = snapshot.wheels.iter().map(|w| w.contact.force_x).sum();
    assert_relative_eq!(total, MASS * 9.81 * slope.sin() - DRAG * u * u, max_relative = 1e-6);
    let braking = 0.35 * 0.35 / 4.0 + 0.010;
    for wheel in &snapshot.wheels {
        assert_relative_eq!(wheel.omega, -RADIUS * wheel.contact.force_x / braking, max_relative = 1e-6);
    }
    // Rolling without slip would give this creep; braking slip lets the body slide slightly
    // faster than its wheels turn (about 1 % at mu = 0.18 on the default tyre).
    let rolling = RADIUS * RADIUS * MASS * 9.81 * slope.sin() / 4.0 / braking;
    assert!(-u > rolling && -u < 1.02 * rolling, "creep {u} m/s, rolling estimate {rolling}");
}

#[test]
fn supply_energy_covers_the_mechanical_energy() {
    // Energy drawn from the supply = mechanical energy gained + losses (resistive, viscous,
    // slip, drag), and the losses are positive.
    let mut sim = simulation(rover(slip_friction(&layout()), None), stiff());
    run_for(&mut sim, &[10.0; 4], 3.0);
    let snapshot = sim.snapshot().unwrap();
    assert!(snapshot.mechanical_energy > 0.0);
    assert!(snapshot.supply_energy > snapshot.mechanical_energy);
}

#[test]
fn a_six_wheel_rover_needs_no_code_change() {
    // Three axles on each side; the product load model spreads the weight linearly over axles.
    let layout: Vec<WheelGeometry> = [0.15, 0.0, -0.15]
        .iter()
        .flat_map(|&x| [(x, -0.15), (x, 0.15)])
        .map(|(x, y)| WheelGeometry { x, y, radius: RADIUS })
        .collect();
    let friction = slip_friction(&layout);
    let mut sim = simulation(rover_with(layout, friction, None), stiff());
    run_for(&mut sim, &[6.0; 6], 3.0);
    let snapshot = sim.snapshot().unwrap();
    assert!(snapshot.nu[0] > 0.7);
    let total: f64 = snapshot.wheels.iter().map(|w| w.contact.load).sum();
    assert_relative_eq!(total, MASS * 9.81, max_relative = 1e-9);
}

#[test]
fn builder_rejects_mismatched_parts() {
    let friction = torque_friction(&layout()[..3]);
    let err = rover_sim::RoverBuilder::new(rover_dynamics::RigidBody::new(1.0, [1.0; 3]).unwrap())
        .friction(friction)
        .build()
        .unwrap_err();
    assert!(err.to_string().contains("wheel"), "{err}");
}

#[test]
fn a_reused_evaluation_is_the_fresh_one() {
    // The rover keeps its last evaluation and returns it when the same state comes again;
    // that must be invisible: the same derivative and contact as a rover that never saw
    // the state, and a change of voltage must take effect at once.
    use rover_sim::OdeSystem;
    let mut sim = simulation(rover(slip_friction(&layout()), None), stiff());
    run_for(&mut sim, &[6.0, 6.0, 4.0, 4.0], 1.0);
    let state = sim.state().to_vec();
    let mut moved = state.clone();
    moved[index::U] += 1e-3;
    let fresh = |voltages: &[f64], at: &[f64]| {
        let mut other = rover(slip_friction(&layout()), None);
        other.set_voltages(voltages).unwrap();
        let mut dx = vec![0.0; at.len()];
        other.rhs(0.0, at, &mut dx).unwrap();
        (dx, other.contact(0.0, at).unwrap().force_x)
    };
    let rover = sim.rover_mut();
    let mut dx = vec![0.0; state.len()];
    for (voltages, at) in
        [([6.0, 6.0, 4.0, 4.0], &state), ([6.0, 6.0, 4.0, 4.0], &moved), ([6.0, 6.0, 4.0, 4.0], &state)]
    {
        rover.set_voltages(&voltages).unwrap();
        rover.rhs(0.0, at, &mut dx).unwrap();
        rover.rhs(1.0, at, &mut dx).unwrap(); // again: reused
        let force = rover.contact(0.0, at).unwrap().force_x;
        assert_eq!((dx.clone(), force), fresh(&voltages, at));
    }
    // Same state, new voltages: the motors' derivatives must change.
    let before = dx.clone();
    rover.set_voltages(&[2.0; 4]).unwrap();
    rover.rhs(0.0, &state, &mut dx).unwrap();
    assert_ne!(before, dx);
    assert_eq!((dx, rover.contact(0.0, &state).unwrap().force_x), fresh(&[2.0; 4], &state));
}

#[test]
fn the_contact_is_complete_when_the_right_hand_side_skipped_the_detail() {
    // The torque model's right-hand side computes the forces alone; the contact the rover
    // reports at that state must still hold every wheel's detail (slips, loads), equal to
    // a fresh rover's full evaluation.
    use rover_sim::OdeSystem;
    let mut sim = simulation(rover(torque_friction(&layout()), None), IntegratorConfig::REFERENCE_RK4);
    run_for(&mut sim, &[6.0, 6.0, 3.0, 3.0], 1.0);
    let state = sim.state().to_vec();
    let rover = sim.rover_mut();
    let mut dx = vec![0.0; state.len()];
    rover.rhs(0.0, &state, &mut dx).unwrap();
    let reused = rover.contact(0.0, &state).unwrap().clone();
    // The friction model's own full evaluation at that state (motor states: omega, current).
    let ranges: Vec<_> = (0..4).map(|k| rover.actuator_state_range(k)).collect();
    let omega: Vec<f64> = ranges.iter().map(|r| state[r.start]).collect();
    let current: Vec<f64> = ranges.iter().map(|r| state[r.start + 1]).collect();
    let input = rover_friction::FrictionInput {
        position: [0.0; 2],
        heading: 0.0,
        u: state[index::U],
        v: state[index::V],
        r: state[index::R],
        supported_weight: MASS * 9.81,
        wheel_speed: &omega,
        motor_current: &current,
        drive_torque: &[],
        spin_momentum: 0.0,
    };
    let mut expected = rover_friction::FrictionOutput::with_wheels(4);
    torque_friction(&layout()).evaluate(&input, &[], &mut [], &mut expected);
    assert_eq!(reused, expected);
    assert!(expected.wheels.iter().all(|w| w.u_wc > 0.1 && w.load > 0.0 && w.slip_x != 0.0));
}

#[test]
fn a_current_column_through_the_drive_torque_sum_is_the_full_difference() {
    // With the balance that holds the wheels' spin, the slip model reads the currents
    // through the drive torques' sum alone, so the rover takes every current's column from
    // its motor plus one shared response to that sum. It must be the derivative of the
    // whole right-hand side, here a central difference (error of order 1e-10 of the
    // column): every row, the body's among them, within 1e-6 of the column's largest entry.
    use rover_sim::OdeSystem;
    let mut sim = simulation(rover(slip_friction(&layout()), None), stiff());
    run_for(&mut sim, &[6.0, 5.0, 2.0, 3.0], 1.0);
    let state = sim.state().to_vec();
    let n = state.len();
    let slip_rover = sim.rover_mut();
    assert!(slip_rover.friction().reads().drive_torque_sum_only);
    for k in 0..4 {
        let current = slip_rover.actuator_state_range(k).start + 1;
        let mut column = vec![f64::NAN; n];
        slip_rover.rhs(0.0, &state, &mut vec![0.0; n]).unwrap();
        assert!(slip_rover.jacobian_column(0.0, &state, current, &mut column).unwrap());
        let delta = 1e-5 * state[current].abs().max(1e-2);
        let at = |offset: f64, rover: &mut rover_sim::Rover| {
            let mut moved = state.clone();
            moved[current] += offset;
            let mut f = vec![0.0; n];
            rover.rhs(0.0, &moved, &mut f).unwrap();
            f
        };
        let (ahead, behind) = (at(delta, slip_rover), at(-delta, slip_rover));
        let full: Vec<f64> = ahead.iter().zip(&behind).map(|(a, b)| (a - b) / (2.0 * delta)).collect();
        let largest = full.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for i in 0..n {
            assert!((column[i] - full[i]).abs() <= 1e-6 * largest, "wheel {k}, row {i}: {} vs {}", column[i], full[i]);
        }
        // The torque moves load between the axles, so the body feels it.
        assert!(full[index::U].abs() > 1e-9 * largest && column[index::U] != 0.0, "wheel {k}");
    }
}

#[test]
fn a_current_column_from_the_motor_alone_is_the_full_difference() {
    // With the paper's balance the slip model never reads the currents, so a current's
    // Jacobian column comes from its motor alone. It must be the forward difference of the
    // whole right-hand side: the same motor rows to the bit, zero wherever the whole rover
    // is unchanged, and the supplied power's slope. Speeds, and any state under a model
    // that reads the currents otherwise than through the drive torques' sum (the torque
    // model), are left to the integrator.
    use rover_sim::OdeSystem;
    let paper = SlipModelParams { load_balance: rover_friction::LoadBalance::Paper, ..SlipModelParams::default() };
    let mut sim = simulation(rover(slip_friction_with(&layout(), paper), None), stiff());
    run_for(&mut sim, &[6.0, 5.0, 2.0, 3.0], 1.0);
    let state = sim.state().to_vec();
    let n = state.len();
    let slip_rover = sim.rover_mut();
    let mut f0 = vec![0.0; n];
    slip_rover.rhs(0.0, &state, &mut f0).unwrap();
    for k in 0..4 {
        let range = slip_rover.actuator_state_range(k);
        let (speed, current) = (range.start, range.start + 1);
        let mut column = vec![f64::NAN; n];
        assert!(!slip_rover.jacobian_column(0.0, &state, speed, &mut column).unwrap());
        assert!(slip_rover.jacobian_column(0.0, &state, current, &mut column).unwrap());
        let delta = f64::EPSILON.sqrt() * state[current].abs().max(1e-2);
        let mut moved = state.clone();
        moved[current] = state[current] + delta;
        let mut f1 = vec![0.0; n];
        slip_rover.rhs(0.0, &moved, &mut f1).unwrap();
        for i in 0..n {
            let full = (f1[i] - f0[i]) / delta;
            if i == index::ENERGY {
                assert_relative_eq!(column[i], full, max_relative = 1e-6);
                assert!(column[i].abs() > 1.0, "the power depends on the current");
            } else {
                assert_eq!(column[i].to_bits(), full.to_bits(), "wheel {k}, row {i}");
            }
        }
        assert!(column[current] < 0.0 && column[speed] > 0.0, "-R/L and Kt/J");
    }
    let mut torque = simulation(rover(torque_friction(&layout()), None), IntegratorConfig::REFERENCE_RK4);
    run_for(&mut torque, &[6.0; 4], 0.5);
    let state = torque.state().to_vec();
    let mut column = vec![0.0; n];
    for j in 0..n {
        // Only the heading's on level ground, the rover's own for every model (see
        // `the_heading_column_on_level_ground_is_the_full_difference_without_an_evaluation`).
        let own = torque.rover_mut().jacobian_column(0.0, &state, j, &mut column).unwrap();
        assert_eq!(own, j == index::PSI, "state {j}");
    }
}

#[test]
fn a_voltage_change_updates_the_motors_alone_and_exactly() {
    // A new voltage at the last evaluated state is answered by recomputing the motors'
    // rows, without evaluating the friction model again, when the motors' currents are
    // states; without inductance the current depends on the voltage and the rover must
    // evaluate afresh. Either way the result is bit for bit a fresh rover's.
    use rover_actuator::DcMotor;
    use rover_sim::OdeSystem;
    for inductance in [0.1, 0.0] {
        let motor = || Box::new(DcMotor::new(DcMotorParams { inductance, ..DcMotorParams::LYNXMOTION }).unwrap());
        let build = || {
            let mut builder =
                rover_sim::RoverBuilder::new(rover_dynamics::RigidBody::new(MASS, [0.0140, 0.0252, 0.0334]).unwrap())
                    .damping(rover_dynamics::Damping::air_drag(1.29, 0.89, 0.0316).unwrap())
                    .friction(slip_friction(&layout()));
            for geometry in layout() {
                builder = builder.wheel(geometry, motor());
            }
            builder.build().unwrap()
        };
        let mut sim = simulation(build(), stiff());
        run_for(&mut sim, &[6.0, 6.0, 4.0, 4.0], 1.0);
        let state = sim.state().to_vec();
        let rover = sim.rover_mut();
        let mut dx = vec![0.0; state.len()];
        rover.rhs(0.0, &state, &mut dx).unwrap();
        let before = rover.evaluations();
        // Beyond the supply limit on one wheel: the saturated voltage must be used.
        let voltages = [2.0, -3.0, 30.0, 5.5];
        rover.set_voltages(&voltages).unwrap();
        rover.rhs(0.0, &state, &mut dx).unwrap();
        let contact = rover.contact(0.0, &state).unwrap().clone();
        let expected_evaluations = before + u64::from(inductance == 0.0);
        assert_eq!(rover.evaluations(), expected_evaluations, "inductance {inductance}");
        let mut fresh = build();
        fresh.set_voltages(&voltages).unwrap();
        let mut reference = vec![0.0; state.len()];
        fresh.rhs(0.0, &state, &mut reference).unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&dx), bits(&reference), "inductance {inductance}");
        assert_eq!(&contact, fresh.contact(0.0, &state).unwrap(), "inductance {inductance}");
    }
}

#[test]
fn states_declared_inert_move_no_derivative() {
    // The stiff integrator skips the Jacobian columns of inert states, assuming they are
    // exactly zero. On flat ground and on a plane that must hold for the position and the
    // supplied energy, bit for bit, at a moving state; on any terrain for the energy.
    use rover_sim::OdeSystem;
    for terrain in [None, Some(Box::new(InclinedPlane::new(0.3, 1.0).unwrap()) as Box<dyn rover_dynamics::Terrain>)] {
        let mut sim = simulation(rover(slip_friction(&layout()), terrain), stiff());
        run_for(&mut sim, &[6.0, 6.0, 3.0, 3.0], 1.5);
        let state = sim.state().to_vec();
        let rover = sim.rover_mut();
        let mut reference = vec![0.0; state.len()];
        rover.rhs(0.0, &state, &mut reference).unwrap();
        let inert: Vec<usize> = (0..state.len()).filter(|&i| rover.is_inert(i)).collect();
        assert_eq!(inert, [index::X, index::Y, index::ENERGY]);
        for i in inert {
            let mut moved = state.clone();
            moved[i] += 0.37;
            let mut derivative = vec![0.0; state.len()];
            rover.rhs(0.0, &moved, &mut derivative).unwrap();
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&derivative), bits(&reference), "state {i}");
        }
    }
}

#[test]
fn the_heading_column_on_level_ground_is_the_full_difference_without_an_evaluation() {
    // On level ground nothing but the Earth-frame velocity depends on the heading, so the
    // rover differences those two rows alone: the column must be the integrators' forward
    // difference of the whole right-hand side bit for bit (zero in every other row), and
    // close to the derivative of the rotation, (-sin psi u - cos psi v, cos psi u - sin psi v).
    // On a plane the heading sets the attitude, and the column is left to the integrator.
    use rover_sim::OdeSystem;
    for terrain in [None, Some(Box::new(InclinedPlane::new(0.3, 1.0).unwrap()) as Box<dyn rover_dynamics::Terrain>)] {
        let level = terrain.is_none();
        let mut sim = simulation(rover(slip_friction(&layout()), terrain), stiff());
        run_for(&mut sim, &[6.0, 6.0, 3.0, 3.0], 1.5);
        let state = sim.state().to_vec();
        let n = state.len();
        let rover = sim.rover_mut();
        let mut column = vec![f64::NAN; n];
        let evaluations = rover.evaluations();
        assert_eq!(rover.jacobian_column(0.0, &state, index::PSI, &mut column).unwrap(), level);
        if !level {
            continue;
        }
        assert!(rover.evaluations() <= evaluations + 1, "at most the evaluation at the state itself");
        let mut at_state = vec![0.0; n];
        rover.rhs(0.0, &state, &mut at_state).unwrap();
        let psi = state[index::PSI];
        let delta = f64::EPSILON.sqrt() * psi.abs().max(1e-2);
        let mut moved = state.clone();
        moved[index::PSI] = psi + delta;
        let mut turned = vec![0.0; n];
        rover.rhs(0.0, &moved, &mut turned).unwrap();
        for i in 0..n {
            let full = (turned[i] - at_state[i]) / delta;
            assert_eq!(column[i].to_bits(), full.to_bits(), "row {i}");
        }
        let (u, v) = (state[index::U], state[index::V]);
        assert_relative_eq!(column[index::X], -psi.sin() * u - psi.cos() * v, max_relative = 1e-6);
        assert_relative_eq!(column[index::Y], psi.cos() * u - psi.sin() * v, max_relative = 1e-6);
        assert!(column[index::X].abs().max(column[index::Y].abs()) > 1e-3, "the rover moves");
    }
}

/// `sum X N + h sum F_x + sum J domega/dt` at the simulation's state, with `domega/dt` the
/// rover's own derivative, and whether a wheel lifted off.
fn pitch_balance_residual(sim: &mut rover_sim::Simulation) -> (f64, bool) {
    use rover_sim::OdeSystem;
    let state = sim.state().to_vec();
    let t = sim.time();
    let rover = sim.rover_mut();
    let mut derivative = vec![0.0; state.len()];
    rover.rhs(t, &state, &mut derivative).unwrap();
    let spin_up: f64 =
        (0..4).map(|k| DcMotorParams::LYNXMOTION.inertia * derivative[rover.actuator_state_range(k).start]).sum();
    let contact = rover.contact(t, &state).unwrap();
    let moments: f64 = contact.wheels.iter().zip(layout()).map(|(w, g)| g.x * w.load).sum();
    (moments + SlipModelParams::default().cog_height * contact.force_x + spin_up, contact.lift_off)
}

#[test]
fn the_wheels_spinning_up_enter_the_pitch_balance() {
    // The terrain holds the pitch, so the ground's moments about the CoG must match the
    // rate of change of the whole rover's angular momentum, the wheels' spin included:
    // sum X N = -h sum F_x - sum J domega/dt, with domega/dt the motors' own derivative.
    // Just after a 2 V step the wheels spin up and no wheel lifts; 80 ms after the Table I
    // 10 V step the reaction of spinning them up lifts the front wheels (loads clamped and
    // flagged, as for tipping), which the chassis-alone balance keeps on the ground.
    let mut sim = simulation(rover(slip_friction(&layout()), None), stiff());
    run_for(&mut sim, &[2.0; 4], 0.05);
    let (residual, lift_off) = pitch_balance_residual(&mut sim);
    assert!(!lift_off && residual.abs() < 1e-9 * MASS * 9.81, "residual {residual} N m");
    // The current rises with L / R = 25 ms; the front wheels are off from about 0.03 s to
    // 0.15 s.
    let mut hard_start = simulation(rover(slip_friction(&layout()), None), stiff());
    run_for(&mut hard_start, &[10.0; 4], 0.08);
    assert!(pitch_balance_residual(&mut hard_start).1, "the front wheels lift at the 10 V step");
    let paper = SlipModelParams { load_balance: rover_friction::LoadBalance::Paper, ..SlipModelParams::default() };
    let mut chassis_alone = simulation(rover(slip_friction_with(&layout(), paper), None), stiff());
    run_for(&mut chassis_alone, &[10.0; 4], 0.08);
    assert!(!pitch_balance_residual(&mut chassis_alone).1, "the paper's balance keeps them down");
}
