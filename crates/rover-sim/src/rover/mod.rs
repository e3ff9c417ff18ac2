//! The composed rover: rigid body + wheels (each with a motor) + friction model + terrain.
//!
//! `builder.rs` validates and assembles it, `rhs.rs` is its right-hand side (equation (1)),
//! `last_evaluation.rs` the reuse of the last evaluation.

mod builder;
mod last_evaluation;
mod rhs;

use nalgebra::{Matrix3, Vector3, Vector6};
use rover_actuator::{Actuator, DcMotor};
use rover_dynamics::frames::{EulerTrig, PITCH_SINGULARITY_MARGIN};
use rover_dynamics::{Damping, FlatTerrain, RigidBody, STANDARD_GRAVITY, Terrain, gravity_restoring_trig};
use rover_friction::{Friction, FrictionInput, FrictionOutput, WheelGeometry};

pub use builder::RoverBuilder;
use last_evaluation::{LastEvaluation, TorqueResponse};

use crate::SimError;
use crate::error::check;
use crate::integrate::OdeSystem;

/// Index of each rigid-body state in the rover's state vector.
pub mod index {
    /// North position x (m).
    pub const X: usize = 0;
    /// East position y (m).
    pub const Y: usize = 1;
    /// Yaw psi (rad).
    pub const PSI: usize = 2;
    /// Surge u (m/s).
    pub const U: usize = 3;
    /// Sway v (m/s).
    pub const V: usize = 4;
    /// Yaw rate r (rad/s).
    pub const R: usize = 5;
    /// Energy drawn from the supply so far (J).
    pub const ENERGY: usize = 6;
    /// First actuator state.
    pub const FIRST_ACTUATOR: usize = 7;
}

/// The degrees of freedom the terrain leaves free: surge, sway and yaw (rows of nu).
const FREE: [usize; 3] = [0, 1, 5];

/// One wheel with its motor.
#[derive(Debug)]
pub struct Wheel {
    /// Where it is and how large.
    pub geometry: WheelGeometry,
    /// The motor that drives it.
    pub motor: Box<dyn Actuator>,
}

/// A rover ready to integrate: an [`OdeSystem`] whose inputs are the motor voltages.
///
/// State vector: `[x, y, psi, u, v, r, E]` ([`index`]), then each wheel's actuator
/// states, then the friction model's states. Heave, roll and pitch are not states:
/// the terrain imposes `z`, `phi` and `theta` at `(x, y, psi)` and holds
/// `w = p = q = 0` (see `docs/model.md`, "Terrain constraint").
#[derive(Debug)]
pub struct Rover {
    body: RigidBody,
    damping: Damping,
    gravity: f64,
    cog_height: f64,
    wheels: Vec<Wheel>,
    /// Every wheel's motor when all are [`DcMotor`]s (else empty), for the right-hand side
    /// to call directly ([`Actuator::as_dc_motor`]).
    dc_motors: Vec<DcMotor>,
    friction: Box<dyn Friction>,
    terrain: Box<dyn Terrain>,
    /// `(start, end)` of each wheel's actuator states in the state vector.
    actuator_ranges: Vec<(usize, usize)>,
    /// Whether the terrain is level everywhere (uniform with a vertical normal): the
    /// attitude is then zero whatever the heading.
    level: bool,
    friction_offset: usize,
    dim: usize,
    free_mass_inverse: Matrix3<f64>,
    voltages: Vec<f64>,
    actuated: ActuatedWheels,
    contact: FrictionOutput,
    /// False when `contact` holds only what feeds back ([`Friction::evaluate_forces`]).
    contact_complete: bool,
    scratch: Vec<f64>,
    /// A probe state and its derivative for one actuator ([`OdeSystem::jacobian_column`]).
    actuator_probe: Vec<f64>,
    last: LastEvaluation,
    /// The rows' response to the drive torques' sum at the last evaluation's state.
    torque_response: TorqueResponse,
    evaluations: u64,
    /// Counts the voltage changes ([`OdeSystem::input_generation`]).
    input_generation: u64,
}

/// The Earth-fixed pose and body velocity the terrain constraint implies for a state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// `eta = (x, y, z, phi, theta, psi)`, z of the CoG.
    pub eta: Vector6<f64>,
    /// `nu = (u, v, 0, 0, 0, r)`.
    pub nu: Vector6<f64>,
}

impl Rover {
    /// Number of wheels.
    #[must_use]
    pub fn wheel_count(&self) -> usize {
        self.wheels.len()
    }

    /// The wheels.
    #[must_use]
    pub fn wheels(&self) -> &[Wheel] {
        &self.wheels
    }

    /// The rigid body.
    #[must_use]
    pub fn body(&self) -> &RigidBody {
        &self.body
    }

    /// Gravitational acceleration (m/s^2).
    #[must_use]
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// The friction model.
    #[must_use]
    pub fn friction(&self) -> &dyn Friction {
        self.friction.as_ref()
    }

    /// The terrain.
    #[must_use]
    pub fn terrain(&self) -> &dyn Terrain {
        self.terrain.as_ref()
    }

    /// Sets the commanded voltage of every wheel's motor (held until set again).
    ///
    /// # Errors
    /// [`SimError::Assembly`] if the count is wrong; [`SimError::OutOfRange`] for a non-finite voltage.
    pub fn set_voltages(&mut self, voltages: &[f64]) -> Result<(), SimError> {
        if voltages.len() != self.voltages.len() {
            return Err(SimError::Assembly(format!(
                "expected {} voltages, got {}",
                self.voltages.len(),
                voltages.len()
            )));
        }
        for &v in voltages {
            check("voltage", v, "finite", |_| true)?;
        }
        let changed = self.voltages.iter().zip(voltages).any(|(a, b)| a.to_bits() != b.to_bits());
        self.voltages.copy_from_slice(voltages);
        self.input_generation += u64::from(changed);
        self.torque_response.valid &= !changed;
        if changed && self.last.valid {
            // The friction model sees speeds and currents, not voltages: when no actuator
            // output depends on the voltage, only the actuators' rows of the last
            // evaluation change. A closed loop sets new voltages every control period at
            // the state it just evaluated, so this saves one evaluation per period.
            if self.wheels.iter().all(|w| w.motor.hints().outputs_ignore_voltage) {
                self.update_actuator_rows();
            } else {
                self.last.valid = false;
            }
        }
        Ok(())
    }

    /// Recomputes the actuator and supplied-energy rows of the last evaluation under the
    /// current voltages, as [`OdeSystem::rhs`] computes them (bit for bit), with the load
    /// torques of the stored contact.
    fn update_actuator_rows(&mut self) {
        let mut derivative = std::mem::take(&mut self.last.derivative);
        let state = &self.last.state;
        let mut power = 0.0;
        for ((wheel, &(start, end)), &voltage) in self.wheels.iter().zip(&self.actuator_ranges).zip(&self.voltages) {
            power += wheel.motor.outputs(&state[start..end], voltage).supply_power;
        }
        derivative[index::ENERGY] = power;
        self.actuator_derivatives(state, &mut derivative);
        self.last.derivative = derivative;
    }

    /// The actuators' rows of `f` at `state`, under the current voltages and the load
    /// torques of the stored contact.
    fn actuator_derivatives(&self, state: &[f64], derivative: &mut [f64]) {
        if self.dc_motors.is_empty() {
            let motors = self.wheels.iter().map(|w| w.motor.as_ref());
            motor_derivatives(motors, &self.actuator_ranges, state, &self.voltages, &self.contact, derivative);
        } else {
            let motors = self.dc_motors.iter();
            motor_derivatives(motors, &self.actuator_ranges, state, &self.voltages, &self.contact, derivative);
        }
    }

    /// The commanded voltages.
    #[must_use]
    pub fn voltages(&self) -> &[f64] {
        &self.voltages
    }

    /// Voltage actually applied to wheel `k` (after saturation).
    #[must_use]
    pub fn applied_voltage(&self, k: usize) -> f64 {
        self.wheels[k].motor.applied_voltage(self.voltages[k])
    }

    /// A state at rest at the given planar pose, with all wheels still.
    #[must_use]
    pub fn initial_state(&self, x: f64, y: f64, psi: f64) -> Vec<f64> {
        let mut state = vec![0.0; self.dim];
        state[index::X] = x;
        state[index::Y] = y;
        state[index::PSI] = psi;
        for (wheel, &(start, end)) in self.wheels.iter().zip(&self.actuator_ranges) {
            wheel.motor.initial_state(0.0, &mut state[start..end]);
        }
        self.friction.initial_state(&mut state[self.friction_offset..]);
        state
    }

    /// Where wheel `k`'s actuator states sit in the state vector.
    #[must_use]
    pub fn actuator_state_range(&self, k: usize) -> std::ops::Range<usize> {
        let (start, end) = self.actuator_ranges[k];
        start..end
    }

    /// Where the friction model's states sit in the state vector.
    #[must_use]
    pub fn friction_state_range(&self) -> std::ops::Range<usize> {
        self.friction_offset..self.dim
    }

    /// Name of state variable `i`, for messages.
    #[must_use]
    pub fn state_name(&self, i: usize) -> String {
        const BODY: [&str; 7] = ["x", "y", "psi", "u", "v", "r", "supply_energy"];
        if i < BODY.len() {
            return BODY[i].to_string();
        }
        for (k, (wheel, &(start, end))) in self.wheels.iter().zip(&self.actuator_ranges).enumerate() {
            let names = wheel.motor.state_names();
            if (start..end).contains(&i) {
                return format!("{}_{}", names[i - start], k + 1);
            }
        }
        format!("friction_state_{}", i - self.friction_offset)
    }

    /// Pose and velocity implied by `state` under the terrain constraint.
    #[must_use]
    pub fn kinematics(&self, state: &[f64]) -> Kinematics {
        let (x, y, psi) = (state[index::X], state[index::Y], state[index::PSI]);
        let attitude = self.terrain.attitude(x, y, psi);
        // The CoG sits cog_height above the ground along the normal.
        let up = self.terrain.up_normal(x, y);
        let z = attitude.ground_z - self.cog_height / up.z.abs().max(1e-12);
        Kinematics {
            eta: Vector6::new(x, y, z, attitude.phi, attitude.theta, psi),
            nu: Vector6::new(state[index::U], state[index::V], 0.0, 0.0, 0.0, state[index::R]),
        }
    }

    /// Evaluates the wheel-ground contact at `state` (as the right-hand side does) and
    /// returns it, for output.
    ///
    /// # Errors
    /// As [`OdeSystem::rhs`].
    pub fn contact(&mut self, t: f64, state: &[f64]) -> Result<&FrictionOutput, SimError> {
        self.evaluate_at(t, state)?;
        if !self.contact_complete {
            // The right-hand side asked for the forces alone; the output needs the rest.
            let trig = self.terrain.euler_trig(state[index::X], state[index::Y], state[index::PSI]);
            let weight = self.supported_weight(&trig);
            let input = friction_input(state, weight, &self.actuated);
            let friction_state = &state[self.friction_offset..];
            let derivative = &mut self.scratch[self.friction_offset..];
            self.friction.evaluate(&input, friction_state, derivative, &mut self.contact);
            self.contact_complete = true;
        }
        Ok(&self.contact)
    }

    /// Makes the last evaluation the one at `state` (answered from it when it is already).
    fn evaluate_at(&mut self, t: f64, state: &[f64]) -> Result<(), SimError> {
        let mut scratch = std::mem::take(&mut self.scratch);
        let result = self.rhs(t, state, &mut scratch);
        self.scratch = scratch;
        result
    }

    /// The weight component the ground supports, `m g cos(theta) cos(phi)` (N).
    fn supported_weight(&self, trig: &EulerTrig) -> f64 {
        self.body.mass() * self.gravity * trig.cos_theta * trig.cos_phi
    }

    /// Right-hand-side evaluations computed so far, for cost accounting: calls answered
    /// from the last evaluation at the same state and inputs are not counted, nor are
    /// voltage changes answered by recomputing the actuators alone.
    #[must_use]
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }

    /// Motor current of each wheel in the last evaluation (A).
    #[must_use]
    pub fn motor_currents(&self) -> &[f64] {
        &self.actuated.motor_current
    }

    /// Wheel speed of each wheel in the last evaluation (rad/s).
    #[must_use]
    pub fn wheel_speeds(&self) -> &[f64] {
        &self.actuated.wheel_speed
    }

    /// Mechanical energy: body and wheel kinetic energy plus potential energy of the CoG (J).
    #[must_use]
    pub fn mechanical_energy(&self, state: &[f64]) -> f64 {
        self.mechanical_energy_with(state, &self.kinematics(state))
    }

    /// [`Rover::mechanical_energy`] with the kinematics of `state` already at hand.
    pub(crate) fn mechanical_energy_with(&self, state: &[f64], kin: &Kinematics) -> f64 {
        let [_, _, iz] = self.body.inertia();
        let m = self.body.mass();
        let body = 0.5 * m * (kin.nu[0].powi(2) + kin.nu[1].powi(2)) + 0.5 * iz * kin.nu[5].powi(2);
        let wheels: f64 = self
            .wheels
            .iter()
            .zip(&self.actuator_ranges)
            .map(|(w, &(start, end))| {
                let omega = w.motor.omega(&state[start..end]);
                0.5 * w.motor.rotor_inertia() * omega * omega
            })
            .sum();
        body + wheels - m * self.gravity * kin.eta[2]
    }
}

/// Every actuator's derivatives at `state` under `voltages` and the load torques of
/// `contact`. Generic so that the rover's DC motors get a copy in which their methods inline.
#[inline]
fn motor_derivatives<'a, M: Actuator + ?Sized + 'a>(
    motors: impl Iterator<Item = &'a M>,
    ranges: &[(usize, usize)],
    state: &[f64],
    voltages: &[f64],
    contact: &FrictionOutput,
    derivative: &mut [f64],
) {
    for (k, (motor, &(start, end))) in motors.zip(ranges).enumerate() {
        let load = contact.wheels[k].load_torque;
        motor.derivatives(&state[start..end], voltages[k], load, &mut derivative[start..end]);
    }
}

/// The actuators' outputs at the last evaluation that the friction model reads.
#[derive(Debug, Clone, Default)]
struct ActuatedWheels {
    /// Wheel speed of each wheel (rad/s).
    wheel_speed: Vec<f64>,
    /// Armature current of each wheel's motor (A).
    motor_current: Vec<f64>,
    /// Drive torque of each wheel's actuator (N m).
    drive_torque: Vec<f64>,
    /// The wheels' angular momentum `sum J omega` (kg m^2/s).
    spin_momentum: f64,
}

/// What the friction model reads at `state`, from the actuators' outputs there.
fn friction_input<'a>(state: &[f64], supported_weight: f64, wheels: &'a ActuatedWheels) -> FrictionInput<'a> {
    FrictionInput {
        position: [state[index::X], state[index::Y]],
        heading: state[index::PSI],
        u: state[index::U],
        v: state[index::V],
        r: state[index::R],
        supported_weight,
        wheel_speed: &wheels.wheel_speed,
        motor_current: &wheels.motor_current,
        drive_torque: &wheels.drive_torque,
        spin_momentum: wheels.spin_momentum,
    }
}
