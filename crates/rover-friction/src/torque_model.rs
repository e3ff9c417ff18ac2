//! The "torque model" baseline of the paper (Worrall 2008), exactly as the reference
//! MATLAB model implements it (`fourWheelModel.m`; docs/sources.md \[G1\]).

use serde::{Deserialize, Serialize};

use crate::error::{check, non_negative, positive};
use crate::slip::{LowSpeed, wheel_kinematics};
use crate::{Friction, FrictionError, FrictionInput, FrictionOutput, FrictionReads, WheelContact, WheelGeometry};

/// Parameters of the torque model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TorqueModelParams {
    /// Intercept of the current-to-force efficiency `eta(i) = a + b i` (default 0.6).
    pub efficiency_intercept: f64,
    /// Slope of the efficiency per ampere, current signed (default -0.133 1/A).
    pub efficiency_slope: f64,
    /// Linear ground damping on surge u (N s/m); the reference uses 0.22 W = 4.6358.
    pub damping_u: f64,
    /// Linear ground damping on sway v (N s/m); the reference uses W = 21.0719.
    pub damping_v: f64,
    /// Linear ground damping on yaw rate r (N m s/rad); the reference uses 0.4722.
    pub damping_r: f64,
}

impl Default for TorqueModelParams {
    fn default() -> Self {
        Self {
            efficiency_intercept: 0.6,
            efficiency_slope: -0.133,
            damping_u: 4.6358,
            damping_v: 21.0719,
            damping_r: 0.4722,
        }
    }
}

impl TorqueModelParams {
    /// Checks the ranges.
    ///
    /// # Errors
    /// [`FrictionError::OutOfRange`] naming the first bad parameter.
    pub fn validate(&self) -> Result<(), FrictionError> {
        check("efficiency_intercept", self.efficiency_intercept, "finite", |_| true)?;
        check("efficiency_slope", self.efficiency_slope, "finite", |_| true)?;
        non_negative("damping_u", self.damping_u)?;
        non_negative("damping_v", self.damping_v)?;
        non_negative("damping_r", self.damping_r)?;
        Ok(())
    }

    /// The efficiency `eta(i) = a + b i` of the current-to-torque transformation.
    #[must_use]
    pub fn efficiency(&self, current: f64) -> f64 {
        self.efficiency_intercept + self.efficiency_slope * current
    }
}

/// One wheel of the torque model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueWheel {
    /// Position and radius.
    pub geometry: WheelGeometry,
    /// Torque constant Kt of the wheel's motor (N m/A), > 0.
    pub torque_constant: f64,
}

/// The torque model: each motor turns freely (no load torque) and its current becomes a
/// push on the body, `F_n = Kt i_n eta(i_n) / r_W`, rotated by the sideslip angle
/// `beta = asin(v / sqrt(u^2 + v^2))` (0 at rest), with linear ground damping:
///
/// ```text
/// X = sum(F_n) cos(beta) - d_u u
/// Y = sum(F_n) sin(beta) - d_v v
/// N = sum(-Y_n F_n)      - d_r r     (= (F_1 + F_2 - F_3 - F_4) * half track)
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueFriction {
    wheels: Vec<TorqueWheel>,
    params: TorqueModelParams,
}

impl TorqueFriction {
    /// A validated torque model.
    ///
    /// # Errors
    /// [`FrictionError`] for bad parameters.
    pub fn new(wheels: Vec<TorqueWheel>, params: TorqueModelParams) -> Result<Self, FrictionError> {
        params.validate()?;
        for wheel in &wheels {
            wheel.geometry.validate()?;
            positive("torque_constant", wheel.torque_constant)?;
        }
        if wheels.is_empty() {
            return Err(FrictionError::InvalidLayout { reason: "the torque model needs at least one wheel".into() });
        }
        Ok(Self { wheels, params })
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &TorqueModelParams {
        &self.params
    }
}

impl Friction for TorqueFriction {
    fn name(&self) -> &'static str {
        "torque"
    }

    fn wheel_count(&self) -> usize {
        self.wheels.len()
    }

    /// The push is the motor current's; the ground is the same everywhere.
    fn reads(&self) -> FrictionReads {
        FrictionReads { motor_current: true, drive_torque_sum_only: false, position: false }
    }

    fn tyre_description(&self) -> String {
        "none (current-to-force)".into()
    }

    fn evaluate(
        &self,
        input: &FrictionInput<'_>,
        state: &[f64],
        state_derivative: &mut [f64],
        out: &mut FrictionOutput,
    ) {
        self.evaluate_forces(input, state, state_derivative, out);
        // The per-wheel detail, for comparison with the slip model; none of it feeds back.
        let (sin_beta, cos_beta) = sideslip(input.u, input.v);
        let share = input.supported_weight / self.wheels.len() as f64;
        for (((wheel, contact), &omega), &current) in
            self.wheels.iter().zip(out.wheels.iter_mut()).zip(input.wheel_speed).zip(input.motor_current)
        {
            let push = self.push(wheel, current);
            *contact = WheelContact {
                force_x: push * cos_beta,
                force_y: push * sin_beta,
                load: share,
                aligning_moment: 0.0,
                load_torque: 0.0,
                mu_x: if share > 0.0 { push * cos_beta / share } else { 0.0 },
                mu_y: if share > 0.0 { -push * sin_beta / share } else { 0.0 },
                ..wheel_kinematics(input, &wheel.geometry, omega, &LowSpeed::PAPER)
            };
        }
        out.lift_off = false;
        out.load_iterations = 0;
        out.load_converged = true;
    }

    /// The body wrench alone; the wheels turn freely (no load torque).
    fn evaluate_forces(
        &self,
        input: &FrictionInput<'_>,
        _state: &[f64],
        _state_derivative: &mut [f64],
        out: &mut FrictionOutput,
    ) -> bool {
        let (sin_beta, cos_beta) = sideslip(input.u, input.v);
        let (mut total, mut moment) = (0.0, 0.0);
        for ((wheel, contact), &current) in self.wheels.iter().zip(out.wheels.iter_mut()).zip(input.motor_current) {
            let push = self.push(wheel, current);
            total += push;
            moment += -wheel.geometry.y * push;
            contact.load_torque = 0.0;
        }
        out.force_x = total * cos_beta - self.params.damping_u * input.u;
        out.force_y = total * sin_beta - self.params.damping_v * input.v;
        out.moment_z = moment - self.params.damping_r * input.r;
        false
    }
}

impl TorqueFriction {
    /// `F_n = Kt i_n eta(i_n) / r_W`.
    fn push(&self, wheel: &TorqueWheel, current: f64) -> f64 {
        wheel.torque_constant * current * self.params.efficiency(current) / wheel.geometry.radius
    }
}

/// `(sin(beta), cos(beta))` of the sideslip `beta = asin(v / V)`, `(0, 1)` at rest. `beta`
/// lies in [-pi/2, pi/2] (an `asin`, as in `fourWheelModel.m`: docs/sources.md \[G1\]), so `sin(beta) = v / V` and
/// `cos(beta) = |u| / V`, without the trigonometry.
fn sideslip(u: f64, v: f64) -> (f64, f64) {
    let speed = crate::slip::magnitude(u, v);
    let sin_beta = if speed > 0.0 { (v / speed).clamp(-1.0, 1.0) } else { 0.0 };
    let cos_beta = if speed > 0.0 { (u.abs() / speed).min(1.0) } else { 1.0 };
    (sin_beta, cos_beta)
}
