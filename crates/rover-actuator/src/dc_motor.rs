//! Permanent-magnet DC motor driving one wheel directly (no gearbox).

use serde::{Deserialize, Serialize};

use crate::{Actuator, ActuatorError, ActuatorHints, ActuatorOutputs, StateOutputs};

/// Parameters of a DC motor, referred to the wheel shaft.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DcMotorParams {
    /// Armature resistance R (ohm), > 0.
    pub resistance: f64,
    /// Armature inductance L (H), >= 0; 0 makes the current quasi-static.
    pub inductance: f64,
    /// Torque constant Kt (N m/A), > 0.
    pub torque_constant: f64,
    /// Back-EMF constant Ke (V s/rad), > 0.
    pub back_emf_constant: f64,
    /// Rotor plus wheel inertia Jm (kg m^2), > 0.
    pub inertia: f64,
    /// Viscous friction b of the motor (N m s/rad), >= 0.
    pub viscous_friction: f64,
    /// Viscous friction zeta of the wheel bearing (N m s/rad), >= 0.
    pub wheel_friction: f64,
    /// Supply limit: commands are clamped to +-this voltage (V), > 0.
    pub supply_limit: f64,
}

impl DcMotorParams {
    /// The Lynxmotion 4WD3 motor of the reference model (`fourWheelModel.m`, docs/sources.md \[G1\]),
    /// with a 12 V supply limit (an assumption: the lab battery was 7.4 V, the
    /// paper's Table I asks for +-10 V).
    pub const LYNXMOTION: Self = Self {
        resistance: 4.0,
        inductance: 0.1,
        torque_constant: 0.35,
        back_emf_constant: 0.35,
        inertia: 0.005,
        viscous_friction: 0.008,
        wheel_friction: 0.002,
        supply_limit: 12.0,
    };

    /// Checks every parameter's range.
    ///
    /// # Errors
    /// [`ActuatorError::OutOfRange`] naming the first offending parameter.
    pub fn validate(&self) -> Result<(), ActuatorError> {
        let positive = [
            ("resistance", self.resistance),
            ("torque_constant", self.torque_constant),
            ("back_emf_constant", self.back_emf_constant),
            ("inertia", self.inertia),
            ("supply_limit", self.supply_limit),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(ActuatorError::OutOfRange { field, allowed: "finite and greater than 0", value });
            }
        }
        let non_negative = [
            ("inductance", self.inductance),
            ("viscous_friction", self.viscous_friction),
            ("wheel_friction", self.wheel_friction),
        ];
        for (field, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ActuatorError::OutOfRange { field, allowed: "finite and at least 0", value });
            }
        }
        Ok(())
    }
}

impl Default for DcMotorParams {
    fn default() -> Self {
        Self::LYNXMOTION
    }
}

/// A DC motor: `L di/dt = V - R i - Ke omega`, `Jm domega/dt = Kt i - (b + zeta) omega - tau_load`.
///
/// States: `[omega, i]` when `L > 0`; `[omega]` when `L = 0`, where the current is
/// the quasi-static `i = (V - Ke omega) / R`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcMotor {
    params: DcMotorParams,
    /// `1 / J` and `1 / L` (0 without inductance): the derivatives multiply by them.
    per_inertia: f64,
    per_inductance: f64,
}

impl DcMotor {
    /// A validated motor.
    ///
    /// # Errors
    /// As [`DcMotorParams::validate`].
    pub fn new(params: DcMotorParams) -> Result<Self, ActuatorError> {
        params.validate()?;
        let per_inductance = if params.inductance > 0.0 { 1.0 / params.inductance } else { 0.0 };
        Ok(Self { params, per_inertia: 1.0 / params.inertia, per_inductance })
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &DcMotorParams {
        &self.params
    }

    /// Steady-state shaft speed under constant `voltage` and constant `load_torque`:
    /// `omega = (Kt V - R tau_load) / (Kt Ke + R (b + zeta))`.
    #[must_use]
    pub fn steady_state_speed(&self, voltage: f64, load_torque: f64) -> f64 {
        let p = &self.params;
        let v = self.applied_voltage(voltage);
        (p.torque_constant * v - p.resistance * load_torque)
            / (p.torque_constant * p.back_emf_constant + p.resistance * (p.viscous_friction + p.wheel_friction))
    }

    fn quasi_static_current(&self, omega: f64, voltage: f64) -> f64 {
        let p = &self.params;
        (self.applied_voltage(voltage) - p.back_emf_constant * omega) / p.resistance
    }

    /// The motor's torque on the wheel less the viscous losses, `Kt i - (b + zeta) omega`.
    fn shaft_torque(&self, omega: f64, current: f64) -> f64 {
        let p = &self.params;
        p.torque_constant * current - (p.viscous_friction + p.wheel_friction) * omega
    }

    fn has_inductance(&self) -> bool {
        self.params.inductance > 0.0
    }
}

impl Actuator for DcMotor {
    fn state_len(&self) -> usize {
        if self.has_inductance() { 2 } else { 1 }
    }

    fn state_names(&self) -> &'static [&'static str] {
        if self.has_inductance() { &["omega", "current"] } else { &["omega"] }
    }

    fn initial_state(&self, omega: f64, state: &mut [f64]) {
        state[0] = omega;
        if self.has_inductance() {
            // At rest with no voltage applied the current is whatever the back-EMF drives.
            state[1] = self.quasi_static_current(omega, 0.0);
        }
    }

    #[inline]
    fn rotor_inertia(&self) -> f64 {
        self.params.inertia
    }

    fn omega(&self, state: &[f64]) -> f64 {
        state[0]
    }

    fn current(&self, state: &[f64], voltage: f64) -> f64 {
        if self.has_inductance() { state[1] } else { self.quasi_static_current(state[0], voltage) }
    }

    fn applied_voltage(&self, command: f64) -> f64 {
        let limit = self.params.supply_limit;
        // max/min rather than clamp: the limit is validated positive, and clamp's check
        // of its bounds costs a branch on every evaluation.
        if command.is_nan() { 0.0 } else { command.max(-limit).min(limit) }
    }

    fn supply_power(&self, state: &[f64], voltage: f64) -> f64 {
        self.applied_voltage(voltage) * self.current(state, voltage)
    }

    /// `omega` is the speed; with inductance the current is the second state, without
    /// it follows from the speed, `(V - Ke omega) / R`.
    fn state_enters(&self, s: usize) -> StateOutputs {
        StateOutputs { speed: s == 0, current: s == 1 || !self.has_inductance() }
    }

    fn as_dc_motor(&self) -> Option<&DcMotor> {
        Some(self)
    }

    /// With inductance the current is a state; without, it is `(V - Ke omega) / R`.
    fn hints(&self) -> ActuatorHints {
        ActuatorHints { outputs_ignore_voltage: self.has_inductance() }
    }

    #[inline]
    fn outputs(&self, state: &[f64], voltage: f64) -> ActuatorOutputs {
        let applied = self.applied_voltage(voltage);
        let omega = state[0];
        let current = if self.has_inductance() {
            state[1]
        } else {
            (applied - self.params.back_emf_constant * omega) / self.params.resistance
        };
        let drive_torque = self.shaft_torque(omega, current);
        ActuatorOutputs { omega, current, supply_power: applied * current, drive_torque }
    }

    /// `Kt i - (b + zeta) omega`.
    fn drive_torque(&self, state: &[f64], voltage: f64) -> f64 {
        self.shaft_torque(state[0], self.current(state, voltage))
    }

    #[inline]
    fn derivatives(&self, state: &[f64], voltage: f64, load_torque: f64, derivative: &mut [f64]) {
        let p = &self.params;
        let omega = state[0];
        let current = self.current(state, voltage);
        derivative[0] = (self.shaft_torque(omega, current) - load_torque) * self.per_inertia;
        if self.has_inductance() {
            let applied = self.applied_voltage(voltage);
            derivative[1] = (applied - p.resistance * current - p.back_emf_constant * omega) * self.per_inductance;
        }
    }
}
