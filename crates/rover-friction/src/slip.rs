//! Wheel-centre velocities (equation 7) and slip (equations 8 to 10).

use serde::{Deserialize, Serialize};

use crate::error::positive;
use crate::{FrictionError, FrictionInput, WheelContact, WheelGeometry};

/// Velocity of a wheel centre in the body frame, equation (7):
/// `u_wc = u - r Y_n`, `v_wc = v + r X_n`.
///
/// With y to the right, left wheels (`Y_n < 0`) move faster in a right turn (`r > 0`).
#[must_use]
pub fn wheel_centre_velocity(u: f64, v: f64, r: f64, wheel: &WheelGeometry) -> (f64, f64) {
    (u - r * wheel.y, v + r * wheel.x)
}

/// A wheel's kinematics and slips (equations 7 to 10) at wheel speed `omega` (rad/s):
/// the contact with nothing else set yet. Both friction models start from it.
pub(crate) fn wheel_kinematics(
    input: &FrictionInput<'_>,
    geometry: &WheelGeometry,
    omega: f64,
    low_speed: &LowSpeed,
) -> WheelContact {
    let mut contact = wheel_velocities(input, geometry, omega);
    let slip = Slip::compute(contact.u_wc, contact.v_wc, contact.u_tan, low_speed);
    (contact.slip_x, contact.slip_y) = (slip.x, slip.y);
    contact
}

/// The wheel-centre and tangential velocities of [`wheel_kinematics`], without the slip
/// (for a wheel whose slip comes from its contact patch's deflection instead).
pub(crate) fn wheel_velocities(input: &FrictionInput<'_>, geometry: &WheelGeometry, omega: f64) -> WheelContact {
    let (u_wc, v_wc) = wheel_centre_velocity(input.u, input.v, input.r, geometry);
    WheelContact { u_wc, v_wc, u_tan: geometry.radius * omega, ..WheelContact::default() }
}

/// The slip normalisation: which speeds it takes the larger of, and how it is kept away
/// from 0/0.
///
/// The paper's denominators vanish at standstill. The floor replaces the
/// denominator by `max(..., v_floor)`: above `v_floor` the slip is unchanged; below it
/// the slip is the slip velocity over `v_floor`, so the tyre acts as a stiff linear
/// damper and the force goes smoothly through zero when the rover stops or reverses.
/// Project Chrono's TMeasy uses 0.01 m/s (`ChTMeasyTire.cpp`, docs/sources.md \[C1\]);
/// 0.1 m/s, as in Chrono's Pac02, would distort the slip of a rover that drives at
/// 0.1-1.5 m/s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LowSpeed {
    /// Velocity floor of the slip denominator (m/s), > 0. Default 0.01.
    pub velocity_floor: f64,
    /// The speeds of the denominator. Default [`SlipNormalisation::WheelCentreSpeed`];
    /// files written before this key existed get it too.
    #[serde(default)]
    pub normalisation: SlipNormalisation,
    /// What holds a wheel at standstill. Default [`Standstill::Damper`], which carries no
    /// state; [`Standstill::Elastic`] holds a parked rover (docs/model.md, "Standing still").
    #[serde(default)]
    pub standstill: Standstill,
    /// Relaxation length sigma of the elastic contact patch (m), > 0: the distance a wheel
    /// travels (or rolls) while its deflection settles to a new slip. Read only by
    /// [`Standstill::Elastic`]. Default 0.004: the brush model's relaxation length is the
    /// contact patch's half-length, which at the reference rover's static wheel load is
    /// `sqrt(r_W F_z / c_z)` = 4.1 mm, the half-length the caster trail uses
    /// ([`crate::CasterOffset`]; docs/model.md, "Standing still").
    #[serde(default = "default_relaxation_length")]
    pub relaxation_length: f64,
}

fn default_relaxation_length() -> f64 {
    0.004
}

/// How a tyre holds, or fails to hold, a wheel that stands still.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Standstill {
    /// The velocity floor alone: below `velocity_floor` the slip is the slip velocity over
    /// the floor, so the tyre is a stiff viscous damper. It stops a rover on flat ground
    /// exactly, but one parked on a slope creeps at the speed at which the damper carries
    /// the slope's pull (about 0.1 mm/s across 10 degrees). The paper's formulation has
    /// no standstill treatment; this is its regularisation.
    #[default]
    Damper,
    /// An elastic contact patch per wheel, in the manner of Pacejka's transient slip with a
    /// relaxation length and the low-speed damping of MF-Tyre (*Tire and Vehicle Dynamics*,
    /// docs/sources.md \[T1\]): the patch's deflection `d` (m, two states per wheel)
    /// follows `dd/dt = V_s - (rho / sigma) d` for the slip velocity `V_s = (u_tan - u_wc,
    /// v_wc)` and the normalising speed `rho` without its floor, and the tyre sees the slip
    /// `d / sigma + w(rho) V_s / v_floor`, with `w` fading from 1 at rest to 0 at the
    /// floor. In steady motion above the floor the slip is that of the normalisation,
    /// exactly; at rest the patch is a spring with damping, so a wheel holds any force the
    /// tyre's curve can carry and slides beyond it. Tyres with states of their own
    /// ([`crate::tyre::DynamicTyre`]) hold by those and get no deflection.
    Elastic,
}

/// Which speeds normalise the slip velocities `(u_tan - u_wc, v_wc)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SlipNormalisation {
    /// The paper's equations (8) and (9): `max(|u_wc|, |r_W omega|)`. The lateral slip is
    /// the tangent of the slip angle and has no bound: a wheel that slides sideways
    /// (`u_wc` and `omega` near 0) has `S_y = v_wc / v_floor`, far out on the tyre
    /// curve's tail, where the magic formula falls to `mu_max sin(C pi / 2)` (0.16 of
    /// the peak at the defaults): it loses most of its sliding friction.
    Paper,
    /// `max(sqrt(u_wc^2 + v_wc^2), |r_W omega|)`: the slip velocity over the larger of the
    /// wheel centre's travel speed `|V_c|` and its rolling speed. Both slips are bounded,
    /// `|S_y| <= 1` and `|S_x| <= 2`, and the slip keeps the direction of the sliding
    /// velocity. While the wheel travels faster than it rolls the lateral slip is
    /// `v_wc / |V_c| = sin(alpha)`, the sine of the slip angle whose tangent the paper
    /// uses (the slip angle as Pacejka defines it, `tan(alpha) = V_cy / V_cx`: *Tire and
    /// Vehicle Dynamics*, docs/sources.md \[T1\]), so a wheel sliding sideways has
    /// `S_y = 1`, full slip, and keeps the friction of full slip. Where `v_wc = 0`
    /// (straight driving) it is the paper's normalisation exactly. The choice and its
    /// effect on the paper's runs: docs/model.md, "Slip at any sliding direction".
    #[default]
    WheelCentreSpeed,
}

impl Default for LowSpeed {
    fn default() -> Self {
        Self {
            velocity_floor: 0.01,
            normalisation: SlipNormalisation::default(),
            standstill: Standstill::default(),
            relaxation_length: default_relaxation_length(),
        }
    }
}

impl LowSpeed {
    /// The paper's normalisation (equations 8 and 9) with the default floor, and no state:
    /// the floor's damper holds the wheels at standstill.
    pub const PAPER: Self = Self {
        velocity_floor: 0.01,
        normalisation: SlipNormalisation::Paper,
        standstill: Standstill::Damper,
        relaxation_length: 0.004,
    };

    /// The speed that normalises the slip velocities, before the floor: the larger of the
    /// rolling speed `|u_tan|` and the travel speed the normalisation takes.
    #[inline]
    #[must_use]
    pub fn normalising_speed(&self, u_wc: f64, v_wc: f64, u_tan: f64) -> f64 {
        let travel = match self.normalisation {
            SlipNormalisation::Paper => u_wc.abs(),
            SlipNormalisation::WheelCentreSpeed => magnitude(u_wc, v_wc),
        };
        travel.max(u_tan.abs())
    }

    /// Checks the range (the error names the key as nested in the slip model's parameters).
    ///
    /// # Errors
    /// [`FrictionError::OutOfRange`] when the floor or the relaxation length is not finite
    /// and positive.
    pub fn validate(&self) -> Result<(), FrictionError> {
        positive("low_speed.velocity_floor", self.velocity_floor)?;
        positive("low_speed.relaxation_length", self.relaxation_length).map(|_| ())
    }
}

/// Slip of one wheel: signed components and the resultant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Slip {
    /// Signed longitudinal slip `(u_tan - u_wc) / den`: positive when driving, negative
    /// when braking. Its magnitude is the paper's `S_x`, equation (8).
    pub x: f64,
    /// Signed lateral slip `v_wc / den`; its magnitude is the paper's `S_y`, equation (9).
    pub y: f64,
    /// Resultant `S_res = sqrt(S_x^2 + S_y^2)`, equation (10).
    pub resultant: f64,
}

impl Slip {
    /// Slip from the wheel-centre velocity and the tangential tyre velocity `u_tan = r_W omega`.
    #[must_use]
    pub fn compute(u_wc: f64, v_wc: f64, u_tan: f64, low_speed: &LowSpeed) -> Self {
        let den = low_speed.normalising_speed(u_wc, v_wc, u_tan).max(low_speed.velocity_floor);
        // One division for both slips.
        let per_speed = 1.0 / den;
        let x = (u_tan - u_wc) * per_speed;
        let y = v_wc * per_speed;
        Self { x, y, resultant: magnitude(x, y) }
    }
}

/// `sqrt(x^2 + y^2)` without `hypot`'s guard against overflow: slips and velocities are
/// far below 1e150, and libm's `hypot` costs several times a square root.
#[inline]
#[must_use]
pub fn magnitude(x: f64, y: f64) -> f64 {
    (x * x + y * y).sqrt()
}
