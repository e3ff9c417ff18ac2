//! Gravity `g(eta)` of equation (1), derived in NED.

use nalgebra::Vector6;

use crate::frames::EulerTrig;

/// Standard gravity on Earth, m/s^2 (the reference model uses 9.81).
pub const STANDARD_GRAVITY: f64 = 9.81;

/// The restoring vector `g(eta)` of equation (1) for a body whose CoG is the origin.
///
/// Weight `(0, 0, m g)` in NED, rotated into the body frame by `J1^T`, is
/// `m g (-sin(theta), cos(theta) sin(phi), cos(theta) cos(phi))`. Fossen writes
/// gravity on the left of the equation as `g(eta) = -J1^T (0, 0, m g)`:
///
/// ```text
/// g(eta) = [ m g sin(theta), -m g cos(theta) sin(phi), -m g cos(theta) cos(phi), 0, 0, 0 ]
/// ```
///
/// The paper's equation (2) has the opposite surge sign, which would make a
/// nose-up rover accelerate uphill; see `docs/model.md`. No moment, because the
/// CoG is the origin.
#[must_use]
pub fn gravity_restoring(mass: f64, gravity: f64, phi: f64, theta: f64) -> Vector6<f64> {
    gravity_restoring_trig(mass, gravity, &EulerTrig::new(phi, theta, 0.0))
}

/// [`gravity_restoring`] from the sines and cosines already computed for `J(eta)`.
#[must_use]
#[inline]
pub fn gravity_restoring_trig(mass: f64, gravity: f64, trig: &EulerTrig) -> Vector6<f64> {
    let weight = mass * gravity;
    let EulerTrig { sin_phi: sphi, cos_phi: cphi, sin_theta: sth, cos_theta: cth, .. } = *trig;
    Vector6::new(weight * sth, -weight * cth * sphi, -weight * cth * cphi, 0.0, 0.0, 0.0)
}
