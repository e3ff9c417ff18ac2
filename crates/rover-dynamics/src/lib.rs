//! Rigid-body equations of motion of a ground rover in Fossen's form.
//!
//! The paper's equation (1),
//!
//! ```text
//! M nu_dot + C(nu) nu = tau - D(nu) - g(eta)
//! eta_dot             = J(eta) nu
//! ```
//!
//! with `nu = (u, v, w, p, q, r)` the body-fixed velocities and
//! `eta = (x, y, z, phi, theta, psi)` the Earth-fixed position and ZYX Euler
//! angles. Frames follow Fossen: body x forward, y right, z down; Earth
//! north-east-down.
//!
//! The crate holds the pieces of that equation and nothing about wheels:
//! [`RigidBody`] (M and C), [`Damping`] (D), [`gravity_restoring`] (g),
//! [`frames`] (J), and the [`Terrain`] that constrains heave, roll and pitch.
//!
//! ```
//! use rover_dynamics::{RigidBody, frames};
//! use nalgebra::Vector6;
//!
//! let body = RigidBody::new(2.148, [0.0140, 0.0252, 0.0334]).unwrap();
//! let nu = Vector6::new(0.5, 0.1, 0.0, 0.0, 0.0, 0.3);
//! // The Coriolis matrix does no work: nu^T C(nu) nu = 0.
//! assert!((nu.dot(&(body.coriolis_matrix(&nu) * nu))).abs() < 1e-12);
//! let j = frames::euler_transform(&Vector6::zeros()).unwrap();
//! assert_eq!(j, nalgebra::Matrix6::identity());
//! ```

mod damping;
mod error;
pub mod frames;
mod gravity;
mod rigid_body;
pub mod terrain;

pub use damping::Damping;
pub use error::DynamicsError;
pub use gravity::{STANDARD_GRAVITY, gravity_restoring, gravity_restoring_trig};
pub use rigid_body::RigidBody;
pub use terrain::{FlatTerrain, HeightMap, InclinedPlane, Terrain, TerrainAttitude};

/// Body-fixed velocity vector `nu = (u, v, w, p, q, r)` in m/s and rad/s.
pub type BodyVelocity = nalgebra::Vector6<f64>;
/// Earth-fixed pose `eta = (x, y, z, phi, theta, psi)` in m and rad (NED, ZYX Euler).
pub type Pose = nalgebra::Vector6<f64>;
