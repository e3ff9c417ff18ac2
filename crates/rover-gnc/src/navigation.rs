//! Navigation: the measured state the autopilot sees.
//!
//! The paper's Fig. 2 feeds the controller a measured position `(x, y)`,
//! heading `psi` and velocity. [`Navigation`] turns the simulator's true
//! state into that measurement: ideal by default, or with seeded,
//! reproducible Gaussian noise.

use rover_dynamics::frames::wrap_angle;
use serde::{Deserialize, Serialize};

use crate::GncError;
use crate::config::NoiseConfig;
use crate::rng::NoiseRng;

/// The planar state of the rover as navigation reports it.
///
/// Frames as in Fossen: Earth north-east-down (x north, y east), body x
/// forward, y right. `psi` is measured from north, clockwise positive, and a
/// positive yaw rate `r` turns the rover to the right.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NavState {
    /// Time (s).
    pub t: f64,
    /// North position (m).
    pub x: f64,
    /// East position (m).
    pub y: f64,
    /// Yaw, heading from north, clockwise (rad).
    pub psi: f64,
    /// Surge velocity, body x (m/s).
    pub u: f64,
    /// Sway velocity, body y (m/s).
    pub v: f64,
    /// Yaw rate (rad/s), positive turning right.
    pub r: f64,
}

impl NavState {
    /// Speed over ground `sqrt(u^2 + v^2)` (m/s), unsigned.
    #[must_use]
    pub fn speed(&self) -> f64 {
        crate::waypoints::magnitude(self.u, self.v)
    }

    /// Speed over ground with the sign of the surge velocity (m/s): negative when rolling backwards.
    #[must_use]
    pub fn signed_speed(&self) -> f64 {
        self.speed().copysign(self.u)
    }

    /// True when every field is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        [self.t, self.x, self.y, self.psi, self.u, self.v, self.r].iter().all(|q| q.is_finite())
    }
}

/// Validated noise standard deviations.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Noise {
    position_std: f64,
    heading_std: f64,
    velocity_std: f64,
    yaw_rate_std: f64,
}

/// Turns the true state into the measured state.
///
/// Ideal ([`Navigation::ideal`], the default) returns the truth unchanged.
/// Noisy ([`Navigation::with_noise`]) adds independent zero-mean Gaussian
/// noise to each measured quantity, drawn from a [`NoiseRng`]
/// seeded from the configuration, so a run is reproducible bit for bit.
///
/// ```
/// use rover_gnc::{NavState, Navigation, NoiseConfig};
///
/// let truth = NavState { x: 1.0, ..NavState::default() };
/// assert_eq!(Navigation::ideal().measure(&truth), truth);
///
/// let noise = NoiseConfig { seed: 9, position_std: 0.01, ..NoiseConfig::default() };
/// let a = Navigation::with_noise(&noise).unwrap().measure(&truth);
/// let b = Navigation::with_noise(&noise).unwrap().measure(&truth);
/// assert_eq!(a, b);
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Navigation {
    noise: Option<(Noise, NoiseRng)>,
}

impl Navigation {
    /// Perfect navigation: the measurement is the truth.
    #[must_use]
    pub fn ideal() -> Self {
        Self { noise: None }
    }

    /// Navigation with seeded Gaussian noise.
    ///
    /// # Errors
    /// As [`NoiseConfig::validate`].
    pub fn with_noise(config: &NoiseConfig) -> Result<Self, GncError> {
        config.validate()?;
        let noise = Noise {
            position_std: config.position_std,
            heading_std: config.heading_std,
            velocity_std: config.velocity_std,
            yaw_rate_std: config.yaw_rate_std,
        };
        Ok(Self { noise: Some((noise, NoiseRng::new(config.seed))) })
    }

    /// True when no noise is added.
    #[must_use]
    pub fn is_ideal(&self) -> bool {
        self.noise.is_none()
    }

    /// The measured state for the true state `truth`.
    ///
    /// With noise, six standard normal samples are drawn per call, always in
    /// the order x, y, psi, u, v, r (also for a zero standard deviation, so
    /// changing one deviation does not reshuffle the others' noise):
    ///
    /// ```text
    /// x_m = x + sigma_pos n1     y_m = y + sigma_pos n2     psi_m = wrap(psi + sigma_psi n3)
    /// u_m = u + sigma_vel n4     v_m = v + sigma_vel n5     r_m = r + sigma_r n6
    /// ```
    ///
    /// Time is passed through.
    pub fn measure(&mut self, truth: &NavState) -> NavState {
        let Some((noise, rng)) = &mut self.noise else {
            return *truth;
        };
        let mut draw = |std: f64| std * rng.next_gaussian();
        NavState {
            t: truth.t,
            x: truth.x + draw(noise.position_std),
            y: truth.y + draw(noise.position_std),
            psi: wrap_angle(truth.psi + draw(noise.heading_std)),
            u: truth.u + draw(noise.velocity_std),
            v: truth.v + draw(noise.velocity_std),
            r: truth.r + draw(noise.yaw_rate_std),
        }
    }
}
