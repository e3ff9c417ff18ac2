//! Physics of the DC motor: steady state, electrical time constant,
//! saturation, power balance and parameter validation.

use approx::{assert_abs_diff_eq, assert_relative_eq};
use proptest::prelude::*;
use rover_actuator::{Actuator, ActuatorError, DcMotor, DcMotorParams};

const LYNX: DcMotorParams = DcMotorParams::LYNXMOTION;

/// Classical fourth-order Runge-Kutta at a fixed step, holding the command and
/// the load torque constant: `steps` steps of `dt` from `state`.
fn rk4(motor: &impl Actuator, state: &mut [f64], voltage: f64, load: f64, dt: f64, steps: usize) {
    let n = motor.state_len();
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) = ([0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2]);
    for _ in 0..steps {
        motor.derivatives(state, voltage, load, &mut k1[..n]);
        for j in 0..n {
            tmp[j] = state[j] + 0.5 * dt * k1[j];
        }
        motor.derivatives(&tmp[..n], voltage, load, &mut k2[..n]);
        for j in 0..n {
            tmp[j] = state[j] + 0.5 * dt * k2[j];
        }
        motor.derivatives(&tmp[..n], voltage, load, &mut k3[..n]);
        for j in 0..n {
            tmp[j] = state[j] + dt * k3[j];
        }
        motor.derivatives(&tmp[..n], voltage, load, &mut k4[..n]);
        for j in 0..n {
            state[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
    }
}

const DT: f64 = 1e-4;

/// Runs `motor` from rest for `seconds` at constant voltage and load; returns the state.
fn settle(motor: &DcMotor, voltage: f64, load: f64, seconds: f64) -> [f64; 2] {
    let mut state = [0.0; 2];
    motor.initial_state(0.0, &mut state);
    rk4(motor, &mut state[..motor.state_len()], voltage, load, DT, (seconds / DT).round() as usize);
    state
}

/// The closed-form steady state: setting both derivatives to zero gives
/// `omega = (Kt V - R tau) / (Kt Ke + R (b + zeta))` and `i = (V - Ke omega) / R`.
fn analytic_steady_state(p: &DcMotorParams, voltage: f64, load: f64) -> (f64, f64) {
    let damping = p.viscous_friction + p.wheel_friction;
    let omega = (p.torque_constant * voltage - p.resistance * load)
        / (p.torque_constant * p.back_emf_constant + p.resistance * damping);
    (omega, (voltage - p.back_emf_constant * omega) / p.resistance)
}

const OPERATING_POINTS: [(f64, f64); 5] = [(10.0, 0.0), (6.0, 0.1), (-8.0, -0.05), (3.0, 0.4), (7.4, -0.2)];

#[test]
fn integrated_steady_state_matches_the_closed_form() {
    // Under constant voltage and load the linear motor ODE settles (its
    // eigenvalues, about -10 and -32 1/s here, are both negative) to the point
    // where both derivatives vanish; integrating for 3 s must land on the
    // algebraic solution, including when the load drives the wheel backwards.
    let motor = DcMotor::new(LYNX).unwrap();
    for (voltage, load) in OPERATING_POINTS {
        let state = settle(&motor, voltage, load, 3.0);
        let (omega, current) = analytic_steady_state(&LYNX, voltage, load);
        assert_relative_eq!(motor.omega(&state), omega, max_relative = 1e-6);
        assert_relative_eq!(motor.current(&state, voltage), current, max_relative = 1e-6);
        assert_relative_eq!(motor.steady_state_speed(voltage, load), omega, max_relative = 1e-12);
    }
}

#[test]
fn free_running_speed_at_ten_volts() {
    // The crate doc's reference number: no load, 10 V, so
    // omega = Kt V / (Kt Ke + R (b + zeta)) = 3.5 / 0.1625 = 21.54 rad/s.
    let omega = DcMotor::new(LYNX).unwrap().steady_state_speed(10.0, 0.0);
    assert_relative_eq!(omega, 3.5 / (0.35 * 0.35 + 4.0 * 0.010), max_relative = 1e-14);
    assert_abs_diff_eq!(omega, 21.538, epsilon = 1e-3);
}

#[test]
fn zero_inductance_is_quasi_static() {
    // Without inductance the current has no dynamics: it is Ohm's law on the
    // voltage left after the back-EMF, at every instant, and only the speed is a state.
    let motor = DcMotor::new(DcMotorParams { inductance: 0.0, ..LYNX }).unwrap();
    assert_eq!(motor.state_len(), 1);
    for (omega, voltage) in [(0.0, 5.0), (12.0, 3.0), (-4.0, -9.0), (30.0, 0.0)] {
        let state = [omega];
        assert_relative_eq!(
            motor.current(&state, voltage),
            (voltage - LYNX.back_emf_constant * omega) / LYNX.resistance,
            max_relative = 1e-15
        );
    }
    assert_eq!(DcMotor::new(LYNX).unwrap().state_len(), 2);
}

#[test]
fn zero_inductance_reaches_the_same_steady_state() {
    // Inductance only shapes the transient: at steady state di/dt = 0 and L drops
    // out of the equations, so both motors settle to the same speed and current.
    let inductive = DcMotor::new(LYNX).unwrap();
    let resistive = DcMotor::new(DcMotorParams { inductance: 0.0, ..LYNX }).unwrap();
    for (voltage, load) in OPERATING_POINTS {
        let a = settle(&inductive, voltage, load, 3.0);
        let b = settle(&resistive, voltage, load, 3.0);
        assert_relative_eq!(inductive.omega(&a), resistive.omega(&b), max_relative = 1e-6);
        assert_relative_eq!(inductive.current(&a, voltage), resistive.current(&b, voltage), max_relative = 1e-6);
    }
}

#[test]
fn current_rises_with_the_electrical_time_constant() {
    // With the shaft held still (an enormous inertia) the armature is an RL
    // circuit: after a voltage step the current rises as (V/R)(1 - exp(-t R/L)),
    // time constant L/R = 25 ms.
    let motor = DcMotor::new(DcMotorParams { inertia: 1e12, ..LYNX }).unwrap();
    let voltage = 6.0;
    let mut state = [0.0; 2];
    motor.initial_state(0.0, &mut state);
    assert_abs_diff_eq!(motor.current(&state, voltage), 0.0, epsilon = 0.0);
    let tau = LYNX.inductance / LYNX.resistance;
    let mut t = 0.0;
    for checkpoint in [0.2 * tau, tau, 2.0 * tau, 5.0 * tau] {
        let steps = ((checkpoint - t) / DT).round() as usize;
        rk4(&motor, &mut state, voltage, 0.0, DT, steps);
        t += steps as f64 * DT;
        let expected = voltage / LYNX.resistance * (1.0 - (-t / tau).exp());
        assert_relative_eq!(motor.current(&state, voltage), expected, max_relative = 1e-6);
        assert!(motor.omega(&state).abs() < 1e-9, "the held shaft must not turn");
    }
}

#[test]
fn initial_state_at_speed_carries_the_back_emf_current() {
    // A wheel already turning at omega with no voltage applied has the
    // short-circuit current -Ke omega / R flowing: that is the electrical rest
    // state, so di/dt = 0 there.
    let motor = DcMotor::new(LYNX).unwrap();
    let mut state = [0.0; 2];
    motor.initial_state(8.0, &mut state);
    assert_abs_diff_eq!(motor.omega(&state), 8.0, epsilon = 0.0);
    assert_relative_eq!(motor.current(&state, 0.0), -0.35 * 8.0 / 4.0, max_relative = 1e-15);
    let mut derivative = [0.0; 2];
    motor.derivatives(&state, 0.0, 0.0, &mut derivative);
    assert_abs_diff_eq!(derivative[1], 0.0, epsilon = 1e-14);
}

#[test]
fn commands_saturate_at_the_supply_limit() {
    // The driver cannot deliver more than its supply: commands beyond
    // +-supply_limit are clamped, and a NaN command (a broken controller) applies nothing.
    let motor = DcMotor::new(LYNX).unwrap();
    let limit = LYNX.supply_limit;
    assert_abs_diff_eq!(motor.applied_voltage(5.0), 5.0, epsilon = 0.0);
    assert_abs_diff_eq!(motor.applied_voltage(-11.9), -11.9, epsilon = 0.0);
    assert_abs_diff_eq!(motor.applied_voltage(20.0), limit, epsilon = 0.0);
    assert_abs_diff_eq!(motor.applied_voltage(-1e9), -limit, epsilon = 0.0);
    assert_abs_diff_eq!(motor.applied_voltage(f64::INFINITY), limit, epsilon = 0.0);
    assert_abs_diff_eq!(motor.applied_voltage(f64::NEG_INFINITY), -limit, epsilon = 0.0);
    assert_abs_diff_eq!(motor.applied_voltage(f64::NAN), 0.0, epsilon = 0.0);

    // The dynamics see the clamped voltage only.
    let state = [3.0, 0.5];
    let (mut over, mut at) = ([0.0; 2], [0.0; 2]);
    motor.derivatives(&state, 40.0, 0.1, &mut over);
    motor.derivatives(&state, limit, 0.1, &mut at);
    assert_abs_diff_eq!(over[0], at[0], epsilon = 0.0);
    assert_abs_diff_eq!(over[1], at[1], epsilon = 0.0);
    assert_relative_eq!(motor.steady_state_speed(40.0, 0.0), motor.steady_state_speed(limit, 0.0), max_relative = 0.0);
    let mut nan = [0.0; 2];
    motor.derivatives(&state, f64::NAN, 0.1, &mut nan);
    assert!(nan.iter().all(|d| d.is_finite()));

    // Quasi-static current and supply power also use the clamped voltage.
    let resistive = DcMotor::new(DcMotorParams { inductance: 0.0, ..LYNX }).unwrap();
    assert_relative_eq!(resistive.current(&[2.0], 100.0), (limit - 0.35 * 2.0) / 4.0, max_relative = 1e-15);
    assert_relative_eq!(
        resistive.supply_power(&[2.0], 100.0),
        limit * (limit - 0.35 * 2.0) / 4.0,
        max_relative = 1e-15
    );
}

#[test]
fn steady_state_power_balance() {
    // Energy conservation: at steady state nothing is stored, so the electrical
    // power V i drawn from the supply goes into copper loss R i^2, viscous loss
    // (b + zeta) omega^2 and the work on the load tau omega (Kt = Ke in SI units).
    for params in [LYNX, DcMotorParams { inductance: 0.0, ..LYNX }] {
        let motor = DcMotor::new(params).unwrap();
        for (voltage, load) in OPERATING_POINTS {
            let state = settle(&motor, voltage, load, 3.0);
            let omega = motor.omega(&state);
            let current = motor.current(&state, voltage);
            let losses = params.resistance * current * current
                + (params.viscous_friction + params.wheel_friction) * omega * omega
                + load * omega;
            let supply = motor.supply_power(&state, voltage);
            assert_relative_eq!(supply, losses, max_relative = 1e-6, epsilon = 1e-9);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn instantaneous_power_balance(
        omega in -40.0..40.0f64,
        current in -5.0..5.0f64,
        voltage in -15.0..15.0f64,
        load in -1.0..1.0f64,
    ) {
        // At every instant (not only at steady state) the supply power equals the
        // losses plus the load's work plus the rate of change of the stored energy
        // L i^2 / 2 + Jm omega^2 / 2: the motor model creates no energy.
        let motor = DcMotor::new(LYNX).unwrap();
        let state = [omega, current];
        let mut derivative = [0.0; 2];
        motor.derivatives(&state, voltage, load, &mut derivative);
        let stored_rate = LYNX.inductance * current * derivative[1] + LYNX.inertia * omega * derivative[0];
        let losses = LYNX.resistance * current * current
            + (LYNX.viscous_friction + LYNX.wheel_friction) * omega * omega
            + load * omega;
        let supply = motor.supply_power(&state, voltage);
        prop_assert!((supply - losses - stored_rate).abs() <= 1e-10 * (1.0 + supply.abs() + losses.abs()));
    }

    #[test]
    fn outputs_at_once_are_the_separate_queries(
        omega in -40.0..40.0f64,
        current in -5.0..5.0f64,
        voltage in prop_oneof![-30.0..30.0f64, Just(f64::NAN)],
        inductive: bool,
    ) {
        // The rover asks for speed, current and supply power in one call; the motor's
        // shared computation must give exactly what the three queries give, with and
        // without inductance, inside and beyond the supply limit, and for a NaN command.
        let params = if inductive { LYNX } else { DcMotorParams { inductance: 0.0, ..LYNX } };
        let motor = DcMotor::new(params).unwrap();
        let state = [omega, current];
        let state = &state[..motor.state_len()];
        let outputs = motor.outputs(state, voltage);
        prop_assert_eq!(outputs.omega.to_bits(), motor.omega(state).to_bits());
        prop_assert_eq!(outputs.current.to_bits(), motor.current(state, voltage).to_bits());
        prop_assert_eq!(outputs.supply_power.to_bits(), motor.supply_power(state, voltage).to_bits());
    }

    #[test]
    fn declared_independence_holds(
        omega in -40.0..40.0f64,
        current in -5.0..5.0f64,
        change in -3.0..3.0f64,
        voltage in -30.0..30.0f64,
        inductive: bool,
    ) {
        // What the motor declares about its states (which outputs each enters) and about
        // the voltage (whether the speed and current ignore it) must hold exactly: the
        // rover skips work on the strength of it.
        let params = if inductive { LYNX } else { DcMotorParams { inductance: 0.0, ..LYNX } };
        let motor = DcMotor::new(params).unwrap();
        let state = [omega, current];
        let state = &state[..motor.state_len()];
        let at = |s: &[f64], v: f64| (motor.omega(s).to_bits(), motor.current(s, v).to_bits());
        for s in 0..motor.state_len() {
            let mut moved = state.to_vec();
            moved[s] += change;
            let enters = motor.state_enters(s);
            if !enters.speed {
                prop_assert_eq!(at(&moved, voltage).0, at(state, voltage).0, "state {} speed", s);
            }
            if !enters.current {
                prop_assert_eq!(at(&moved, voltage).1, at(state, voltage).1, "state {} current", s);
            }
        }
        prop_assert_eq!(motor.state_enters(0).speed, true);
        if motor.hints().outputs_ignore_voltage {
            prop_assert_eq!(at(state, voltage), at(state, voltage + change));
        } else {
            // Within the supply limit the quasi-static current follows the voltage.
            prop_assert_ne!(at(state, 1.0).1, at(state, 2.0).1);
        }
    }

    #[test]
    fn invalid_parameters_are_named(field in 0usize..8, bad in invalid_value(), negative in -1e6..-1e-12f64) {
        // A motor with no resistance, no inertia or negative friction has no
        // physical meaning (infinite current, infinite acceleration, energy
        // creation). Validation must refuse it and name the parameter.
        let mut params = LYNX;
        let strictly_positive = field < 5;
        // Non-negative parameters accept 0: give them a negative value instead.
        let value = if !strictly_positive && bad.is_finite() && bad >= 0.0 { negative } else { bad };
        let name = set_field(&mut params, field, value);
        for result in [params.validate(), DcMotor::new(params).map(|_| ())] {
            match result {
                Err(ActuatorError::OutOfRange { field: got, .. }) => prop_assert_eq!(got, name),
                other => prop_assert!(false, "{} = {}: expected OutOfRange, got {:?}", name, value, other),
            }
        }
        let message = params.validate().unwrap_err().to_string();
        prop_assert!(message.contains(name), "{}", message);
    }
}

/// Values that no motor parameter accepts, or that only the non-negative ones accept (0).
fn invalid_value() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY), -1e6..-1e-12f64,]
}

/// Sets parameter `index` (the first five must be > 0, the last three >= 0); returns its name.
fn set_field(params: &mut DcMotorParams, index: usize, value: f64) -> &'static str {
    let (slot, name) = match index {
        0 => (&mut params.resistance, "resistance"),
        1 => (&mut params.torque_constant, "torque_constant"),
        2 => (&mut params.back_emf_constant, "back_emf_constant"),
        3 => (&mut params.inertia, "inertia"),
        4 => (&mut params.supply_limit, "supply_limit"),
        5 => (&mut params.inductance, "inductance"),
        6 => (&mut params.viscous_friction, "viscous_friction"),
        _ => (&mut params.wheel_friction, "wheel_friction"),
    };
    *slot = value;
    name
}

#[test]
fn boundary_values_that_are_physical_are_accepted() {
    // Zero inductance (quasi-static current) and zero friction (an ideal
    // bearing) are limits a model may legitimately use.
    let params = DcMotorParams { inductance: 0.0, viscous_friction: 0.0, wheel_friction: 0.0, ..LYNX };
    assert!(params.validate().is_ok());
    assert!(DcMotor::new(params).is_ok());
    assert_eq!(DcMotorParams::default(), LYNX);
}
