//! The Euler transform `J(eta)` of equation (1): body-fixed velocities to
//! Earth-fixed rates, ZYX (yaw-pitch-roll) convention as in Fossen.

use nalgebra::{Matrix3, Matrix6, Vector6};

use crate::DynamicsError;

/// Pitch angles closer than this to +-90 degrees are treated as singular (rad).
pub const PITCH_SINGULARITY_MARGIN: f64 = 1e-6;

/// `J1(eta2) = R_zyx(phi, theta, psi)`: rotates body-frame vectors into the Earth (NED) frame.
///
/// It is orthonormal with determinant +1 for every attitude.
#[must_use]
pub fn rotation_body_to_earth(phi: f64, theta: f64, psi: f64) -> Matrix3<f64> {
    EulerTrig::new(phi, theta, psi).rotation_body_to_earth()
}

/// `J2(eta2) = T(phi, theta)`: body angular rates `(p, q, r)` to Euler-angle rates.
///
/// # Errors
/// [`DynamicsError::EulerSingularity`] when `|theta|` is within
/// [`PITCH_SINGULARITY_MARGIN`] of 90 degrees, where `T` is singular.
pub fn angular_rate_transform(phi: f64, theta: f64) -> Result<Matrix3<f64>, DynamicsError> {
    if !theta.is_finite() || (theta.abs() - std::f64::consts::FRAC_PI_2).abs() < PITCH_SINGULARITY_MARGIN {
        return Err(DynamicsError::EulerSingularity { theta_deg: theta.to_degrees() });
    }
    EulerTrig::new(phi, theta, 0.0).angular_rate_transform()
}

/// The sines and cosines of the Euler angles `(phi, theta, psi)`, computed once per
/// evaluation and shared by `J1`, `J2` and `g(eta)`: trigonometry is most of the cost
/// of the rigid-body part of a right-hand side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerTrig {
    /// `sin(phi)`.
    pub sin_phi: f64,
    /// `cos(phi)`.
    pub cos_phi: f64,
    /// `sin(theta)`.
    pub sin_theta: f64,
    /// `cos(theta)`.
    pub cos_theta: f64,
    /// `sin(psi)`.
    pub sin_psi: f64,
    /// `cos(psi)`.
    pub cos_psi: f64,
}

impl EulerTrig {
    /// Level attitude (`phi = theta = 0`) with yaw `psi`.
    #[must_use]
    pub fn level(psi: f64) -> Self {
        let (sin_psi, cos_psi) = psi.sin_cos();
        Self { sin_phi: 0.0, cos_phi: 1.0, sin_theta: 0.0, cos_theta: 1.0, sin_psi, cos_psi }
    }

    /// The sines and cosines of the given angles (rad).
    #[must_use]
    pub fn new(phi: f64, theta: f64, psi: f64) -> Self {
        let (sin_phi, cos_phi) = phi.sin_cos();
        let (sin_theta, cos_theta) = theta.sin_cos();
        let (sin_psi, cos_psi) = psi.sin_cos();
        Self { sin_phi, cos_phi, sin_theta, cos_theta, sin_psi, cos_psi }
    }

    /// The pitch angle theta (rad), for messages.
    #[must_use]
    pub fn theta(&self) -> f64 {
        self.sin_theta.atan2(self.cos_theta)
    }

    /// `J1 = R(phi, theta, psi)`, as [`rotation_body_to_earth`].
    #[must_use]
    #[inline]
    pub fn rotation_body_to_earth(&self) -> Matrix3<f64> {
        let Self { sin_phi: sphi, cos_phi: cphi, sin_theta: sth, cos_theta: cth, sin_psi: spsi, cos_psi: cpsi } = *self;
        Matrix3::new(
            cpsi * cth,
            -spsi * cphi + cpsi * sth * sphi,
            spsi * sphi + cpsi * cphi * sth,
            spsi * cth,
            cpsi * cphi + sphi * sth * spsi,
            -cpsi * sphi + sth * spsi * cphi,
            -sth,
            cth * sphi,
            cth * cphi,
        )
    }

    /// `J2 = T(phi, theta)`, as [`angular_rate_transform`].
    ///
    /// # Errors
    /// [`DynamicsError::EulerSingularity`] when `|cos(theta)|` is below
    /// [`PITCH_SINGULARITY_MARGIN`].
    pub fn angular_rate_transform(&self) -> Result<Matrix3<f64>, DynamicsError> {
        let Self { sin_phi: sphi, cos_phi: cphi, sin_theta: sth, cos_theta: cth, .. } = *self;
        if cth.is_nan() || cth.abs() < PITCH_SINGULARITY_MARGIN {
            return Err(DynamicsError::EulerSingularity { theta_deg: self.theta().to_degrees() });
        }
        let tth = sth / cth;
        Ok(Matrix3::new(1.0, sphi * tth, cphi * tth, 0.0, cphi, -sphi, 0.0, sphi / cth, cphi / cth))
    }
}

/// The full 6x6 Euler transform `J(eta) = diag(J1, J2)` of equation (1).
///
/// # Errors
/// As [`angular_rate_transform`].
pub fn euler_transform(eta: &Vector6<f64>) -> Result<Matrix6<f64>, DynamicsError> {
    let mut j = Matrix6::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&rotation_body_to_earth(eta[3], eta[4], eta[5]));
    j.fixed_view_mut::<3, 3>(3, 3).copy_from(&angular_rate_transform(eta[3], eta[4])?);
    Ok(j)
}

/// Wraps an angle to `[-pi, pi)`.
#[must_use]
pub fn wrap_angle(angle: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    // Most angles need no wrapping; `rem_euclid` is a call into the C library (fmod).
    if (-PI..PI).contains(&angle) {
        return angle;
    }
    let wrapped = (angle + PI).rem_euclid(TAU) - PI;
    if wrapped >= PI { wrapped - TAU } else { wrapped }
}
