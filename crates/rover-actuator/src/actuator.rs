use std::fmt::Debug;

/// A voltage-driven wheel actuator with its own continuous states.
///
/// The simulator stores the states in its state vector and hands each actuator
/// its own slice; implementations must not allocate in these methods.
pub trait Actuator: Send + Sync + Debug {
    /// Number of continuous states (for example 2 for current and speed, 1 without inductance).
    fn state_len(&self) -> usize;

    /// A short name for each state, for messages and output (length [`Actuator::state_len`]).
    fn state_names(&self) -> &'static [&'static str];

    /// Writes the state of an actuator at rest whose wheel turns at `omega` (rad/s).
    fn initial_state(&self, omega: f64, state: &mut [f64]);

    /// Inertia of everything the actuator turns, rotor and wheel (kg m^2).
    fn rotor_inertia(&self) -> f64;

    /// Wheel angular speed (rad/s) in `state`.
    fn omega(&self, state: &[f64]) -> f64;

    /// Armature current (A) for `state` under the (unsaturated) command `voltage`.
    fn current(&self, state: &[f64], voltage: f64) -> f64;

    /// The voltage actually applied for a command (saturation at the supply limit).
    fn applied_voltage(&self, command: f64) -> f64;

    /// The torque the actuator puts on its wheel less its own losses, before the ground's
    /// (N m), at `state` under command `voltage`: the wheel's spin obeys
    /// `J domega/dt = drive_torque - load_torque` with `J` = [`Actuator::rotor_inertia`].
    /// The slip model reads it for the wheels' share of the pitch balance.
    fn drive_torque(&self, state: &[f64], voltage: f64) -> f64;

    /// Time derivatives of `state` under command `voltage` and external load
    /// torque `load_torque` (N m, opposing positive rotation when positive).
    fn derivatives(&self, state: &[f64], voltage: f64, load_torque: f64, derivative: &mut [f64]);

    /// Electrical power drawn from the supply (W) at `state` under command `voltage`.
    fn supply_power(&self, state: &[f64], voltage: f64) -> f64 {
        let applied = self.applied_voltage(voltage);
        applied * self.current(state, voltage)
    }

    /// What the simulator may rely on, declared once ([`ActuatorHints`]). The default,
    /// nothing, is always correct.
    fn hints(&self) -> ActuatorHints {
        ActuatorHints::NONE
    }

    /// Which outputs state `s` of this actuator enters: a state that enters neither the
    /// speed nor (for a friction model that reads currents) the current affects only the
    /// actuator's own derivatives and its supply power, so the rover differences its
    /// Jacobian column on the actuator alone. The default, both, is always correct;
    /// `false` must be exact.
    fn state_enters(&self, _s: usize) -> StateOutputs {
        StateOutputs { speed: true, current: true }
    }

    /// This actuator as the built-in [`DcMotor`](crate::DcMotor), if it is one: a rover
    /// whose motors all are calls their methods directly in its right-hand side, where they
    /// inline, instead of several calls through `dyn Actuator` per wheel and evaluation.
    fn as_dc_motor(&self) -> Option<&crate::DcMotor> {
        None
    }

    /// [`Actuator::omega`], [`Actuator::current`] and [`Actuator::supply_power`] at once:
    /// the rover needs all three from every actuator at every evaluation, and one call
    /// lets an implementation share the work (the saturated voltage, the current).
    fn outputs(&self, state: &[f64], voltage: f64) -> ActuatorOutputs {
        ActuatorOutputs {
            omega: self.omega(state),
            current: self.current(state, voltage),
            supply_power: self.supply_power(state, voltage),
            drive_torque: self.drive_torque(state, voltage),
        }
    }
}

/// Properties of an actuator's equations the simulator can exploit, declared once (in the
/// manner of rapier's `ActiveHooks` flags). A `true` must be exact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ActuatorHints {
    /// [`Actuator::omega`] and [`Actuator::current`] do not depend on the command voltage,
    /// which then enters only the derivatives and the supply power (a motor whose current
    /// is a state). The rover then answers a voltage change at an evaluated state by
    /// recomputing the actuators alone: the friction model sees only speeds and currents.
    pub outputs_ignore_voltage: bool,
}

impl ActuatorHints {
    /// Nothing assumed: the safe declaration.
    pub const NONE: Self = Self { outputs_ignore_voltage: false };
}

/// What the rest of the rover reads from an actuator at one state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ActuatorOutputs {
    /// Shaft (wheel) speed (rad/s).
    pub omega: f64,
    /// Armature current (A).
    pub current: f64,
    /// Electrical power drawn from the supply (W).
    pub supply_power: f64,
    /// [`Actuator::drive_torque`] (N m).
    pub drive_torque: f64,
}

/// The outputs an actuator state enters ([`Actuator::state_enters`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateOutputs {
    /// The state enters [`Actuator::omega`].
    pub speed: bool,
    /// The state enters [`Actuator::current`].
    pub current: bool,
}
