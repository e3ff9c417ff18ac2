//! The [`Friction`] trait: what the ground does to the rover.

use std::fmt::Debug;

/// State of the rover that a friction model needs.
#[derive(Debug, Clone, Copy)]
pub struct FrictionInput<'a> {
    /// Surge velocity u (m/s).
    pub u: f64,
    /// Sway velocity v (m/s).
    pub v: f64,
    /// Yaw rate r (rad/s, positive turning right).
    pub r: f64,
    /// Where the rover is: north and east of its body origin (m), for models whose ground
    /// varies from place to place (soil patches).
    pub position: [f64; 2],
    /// Heading psi (rad, clockwise from north).
    pub heading: f64,
    /// The weight component the ground supports, `m g cos(theta) cos(phi)` (N).
    pub supported_weight: f64,
    /// Angular speed of each wheel (rad/s).
    pub wheel_speed: &'a [f64],
    /// Armature current of each wheel's motor (A).
    pub motor_current: &'a [f64],
    /// Each wheel's drive torque less its motor's losses, before the ground's (N m): the
    /// wheel spins up as `J domega/dt = drive_torque - load_torque`. Empty when no actuator
    /// is known (a friction model evaluated on its own): the wheels' spin is then steady.
    pub drive_torque: &'a [f64],
    /// The wheels' and rotors' angular momentum about the body's lateral axis,
    /// `sum J_k omega_k` (kg m^2/s, positive rolling forward).
    pub spin_momentum: f64,
}

/// What happens at one wheel, in the body frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelContact {
    /// Longitudinal wheel-centre velocity u_wc (m/s), equation (7).
    pub u_wc: f64,
    /// Lateral wheel-centre velocity v_wc (m/s), equation (7).
    pub v_wc: f64,
    /// Tangential tyre velocity u_tan = r_W omega (m/s).
    pub u_tan: f64,
    /// Signed longitudinal slip (positive driving), |S_x| of equation (8).
    pub slip_x: f64,
    /// Signed lateral slip (sign of v_wc), |S_y| of equation (9).
    pub slip_y: f64,
    /// Longitudinal force on the body F_XT (N).
    pub force_x: f64,
    /// Lateral force on the body F_YT (N).
    pub force_y: f64,
    /// Vertical load F_ZT (N).
    pub load: f64,
    /// Sinkage of the wheel into the ground (m): 0 on rigid ground.
    pub sinkage: f64,
    /// True when the soil cannot carry the wheel's load even with it sunk to its axle.
    pub embedded: bool,
    /// Aligning moment M_ZT about the body z axis (N m).
    pub aligning_moment: f64,
    /// Torque the ground puts back on the wheel, opposing positive rotation (N m).
    pub load_torque: f64,
    /// Longitudinal friction coefficient in use, `F_XT / F_ZT` (equation 11), with the
    /// sign of the force.
    pub mu_x: f64,
    /// Lateral friction coefficient in use, with the sign of the lateral slip: the lateral
    /// force is `-mu_y F_ZT`, opposing `v_wc`.
    pub mu_y: f64,
}

/// Forces of the ground on the rover, in the body frame.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FrictionOutput {
    /// Total surge force X (N), equation (15).
    pub force_x: f64,
    /// Total sway force Y (N), equation (15).
    pub force_y: f64,
    /// Total yaw moment N (N m), equation (16).
    pub moment_z: f64,
    /// Per-wheel detail, one entry per wheel.
    pub wheels: Vec<WheelContact>,
    /// True when a wheel's load would have gone negative (see [`crate::LoadStatus`]).
    pub lift_off: bool,
    /// Iterations used to solve the weight-transfer loop (0 when the model has none).
    pub load_iterations: u32,
    /// False when the weight-transfer loop hit its iteration limit.
    pub load_converged: bool,
    /// Scratch space for models (one value per wheel), so that evaluation never allocates.
    pub workspace: Vec<f64>,
}

impl FrictionOutput {
    /// An output sized for `wheel_count` wheels.
    #[must_use]
    pub fn with_wheels(wheel_count: usize) -> Self {
        Self {
            wheels: vec![WheelContact::default(); wheel_count],
            load_converged: true,
            workspace: vec![0.0; wheel_count],
            ..Self::default()
        }
    }
}

/// What a friction model reads of [`FrictionInput`], declared once (in the manner of
/// rapier's `ActiveHooks` flags). A `false` must be exact: a property test checks the
/// slip model's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrictionReads {
    /// The model reads [`FrictionInput::motor_current`] (the torque model's push, the slip
    /// model's wheel-spin balance). If not, the simulator takes the Jacobian columns of
    /// states that enter only the currents from the actuators alone.
    pub motor_current: bool,
    /// With `motor_current`: the model reads the motors only through the sum of
    /// [`FrictionInput::drive_torque`] (the wheel-spin balance's pitch moment), never
    /// [`FrictionInput::motor_current`] itself nor one wheel's torque apart from the others.
    /// The simulator then takes the Jacobian columns of the states that enter only the
    /// currents from one evaluation under a perturbed sum, instead of one per state.
    pub drive_torque_sum_only: bool,
    /// The model reads [`FrictionInput::position`] and [`FrictionInput::heading`] (a ground
    /// that varies from place to place). If not, and the terrain is uniform, the position
    /// never feeds back.
    pub position: bool,
}

impl FrictionReads {
    /// Everything: the safe declaration.
    pub const ALL: Self = Self { motor_current: true, drive_torque_sum_only: false, position: true };
}

/// A model of the wheel-ground interaction: from body and wheel state to the body
/// wrench and the load torque on every wheel.
///
/// Models may carry continuous states of their own (for example bristle deflections):
/// they declare how many with [`Friction::state_len`], the simulator integrates them with
/// the rest, and [`Friction::evaluate`] writes their derivatives.
pub trait Friction: Send + Sync + Debug {
    /// Identifier of the model (`slip`, `torque`, ...).
    fn name(&self) -> &'static str;

    /// Number of wheels the model was built for.
    fn wheel_count(&self) -> usize;

    /// Short description of the tyre model(s) in use, for summaries.
    fn tyre_description(&self) -> String;

    /// Number of continuous states the model carries (default none).
    fn state_len(&self) -> usize {
        0
    }

    /// Writes the initial values of the model's states.
    fn initial_state(&self, _state: &mut [f64]) {}

    /// What the model reads of its inputs, declared once ([`FrictionReads`]). The default,
    /// everything, is always correct.
    fn reads(&self) -> FrictionReads {
        FrictionReads::ALL
    }

    /// Evaluates the ground forces into `out` (sized by [`FrictionOutput::with_wheels`])
    /// and the derivatives of the model's states into `state_derivative`. Must not allocate.
    fn evaluate(
        &self,
        input: &FrictionInput<'_>,
        state: &[f64],
        state_derivative: &mut [f64],
        out: &mut FrictionOutput,
    );

    /// [`Friction::evaluate`] restricted to what feeds back into the motion: the totals
    /// `force_x`, `force_y` and `moment_z`, every wheel's `load_torque` and the state
    /// derivatives, which must be exactly those of `evaluate`. A model may leave the other
    /// fields of `out` as they were, and then returns false; the simulator calls this in
    /// its right-hand side and `evaluate` only for output. The default calls `evaluate`
    /// and returns true (`out` complete).
    fn evaluate_forces(
        &self,
        input: &FrictionInput<'_>,
        state: &[f64],
        state_derivative: &mut [f64],
        out: &mut FrictionOutput,
    ) -> bool {
        self.evaluate(input, state, state_derivative, out);
        true
    }
}
