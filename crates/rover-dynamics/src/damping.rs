//! Damping `D(nu)` of equation (1): the paper's surge air drag plus optional
//! linear terms.

use nalgebra::Vector6;
use serde::{Deserialize, Serialize};

use crate::DynamicsError;
use crate::error::non_negative;

/// Body damping: quadratic surge air drag `0.5 rho Cd A u|u|` (paper section II-A)
/// plus an optional diagonal linear damping `d_i nu_i`.
///
/// The slip model uses air drag only: all ground friction comes from the tyres.
/// The torque model's linear ground damping lives with the torque model, not here.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Damping {
    surge_drag: f64,
    linear: [f64; 6],
}

impl Damping {
    /// No damping at all.
    pub const NONE: Self = Self { surge_drag: 0.0, linear: [0.0; 6] };

    /// Surge air drag from air density `rho` (kg/m^3), drag coefficient `cd` and
    /// frontal area `area` (m^2). The reference rover: rho 1.29, Cd 0.89,
    /// A 0.0316 m^2, giving 0.0181 N s^2/m^2; on Mars rho is about 0.020.
    ///
    /// # Errors
    /// [`DynamicsError::OutOfRange`] for negative or non-finite values.
    pub fn air_drag(rho: f64, cd: f64, area: f64) -> Result<Self, DynamicsError> {
        non_negative("air_density", rho)?;
        non_negative("drag_coefficient", cd)?;
        non_negative("frontal_area", area)?;
        Ok(Self { surge_drag: 0.5 * rho * cd * area, linear: [0.0; 6] })
    }

    /// Adds linear damping coefficients for (u, v, w, p, q, r) in N s/m and N m s/rad.
    ///
    /// # Errors
    /// [`DynamicsError::OutOfRange`] for negative or non-finite coefficients.
    pub fn with_linear(mut self, linear: [f64; 6]) -> Result<Self, DynamicsError> {
        const NAMES: [&str; 6] = ["linear.u", "linear.v", "linear.w", "linear.p", "linear.q", "linear.r"];
        for (name, value) in NAMES.iter().zip(linear) {
            non_negative(name, value)?;
        }
        self.linear = linear;
        Ok(self)
    }

    /// Quadratic surge coefficient `0.5 rho Cd A` in N s^2/m^2.
    #[must_use]
    pub fn surge_drag_coefficient(&self) -> f64 {
        self.surge_drag
    }

    /// The damping force vector `D(nu)` (it opposes motion and enters equation (1) with a minus sign).
    #[must_use]
    #[inline]
    pub fn force(&self, nu: &Vector6<f64>) -> Vector6<f64> {
        let mut d = Vector6::from_fn(|i, _| self.linear[i] * nu[i]);
        d[0] += self.surge_drag * nu[0] * nu[0].abs();
        d
    }
}
