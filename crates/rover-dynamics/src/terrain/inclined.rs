use nalgebra::Vector3;

use super::Terrain;
use crate::DynamicsError;

/// A plane through the origin rising at `slope` towards the compass direction `uphill`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InclinedPlane {
    slope: f64,
    uphill: f64,
    gradient: [f64; 2],
    normal: Vector3<f64>,
}

impl InclinedPlane {
    /// A plane of inclination `slope` (rad, strictly between -90 and 90 degrees) whose
    /// height grows fastest towards the heading `uphill` (rad from north, clockwise).
    ///
    /// # Errors
    /// [`DynamicsError::OutOfRange`] for a slope at or beyond +-90 degrees or non-finite input.
    pub fn new(slope: f64, uphill: f64) -> Result<Self, DynamicsError> {
        if !(slope.is_finite() && slope.abs() < std::f64::consts::FRAC_PI_2) {
            return Err(DynamicsError::OutOfRange {
                field: "slope",
                allowed: "finite and strictly between -90 and 90 degrees",
                value: slope.to_degrees(),
            });
        }
        if !uphill.is_finite() {
            return Err(DynamicsError::OutOfRange { field: "uphill", allowed: "finite", value: uphill });
        }
        let tan = slope.tan();
        let gradient = [tan * uphill.cos(), tan * uphill.sin()];
        let normal = Vector3::new(-gradient[0], -gradient[1], -1.0).normalize();
        Ok(Self { slope, uphill, gradient, normal })
    }

    /// Inclination in rad.
    #[must_use]
    pub fn slope(&self) -> f64 {
        self.slope
    }

    /// Uphill direction in rad from north.
    #[must_use]
    pub fn uphill(&self) -> f64 {
        self.uphill
    }
}

impl Terrain for InclinedPlane {
    fn height(&self, x: f64, y: f64) -> f64 {
        self.gradient[0] * x + self.gradient[1] * y
    }

    fn up_normal(&self, _x: f64, _y: f64) -> Vector3<f64> {
        self.normal
    }

    fn is_uniform(&self) -> bool {
        true
    }
}
