//! Wheel actuators driven by voltage.
//!
//! An [`Actuator`] owns a few continuous states (for a DC motor: armature
//! current and shaft speed), turns a commanded voltage into a drive torque on
//! its wheel and is loaded by the torque the ground puts back on the wheel
//! (`r_W F_XT` in the paper's slip model).
//!
//! ```
//! use rover_actuator::{Actuator, DcMotor, DcMotorParams};
//!
//! let motor = DcMotor::new(DcMotorParams::LYNXMOTION).unwrap();
//! // Free-running steady state at 10 V: omega = Kt V / (Kt Ke + R (b + zeta)).
//! let omega = motor.steady_state_speed(10.0, 0.0);
//! assert!((omega - 3.5 / (0.35 * 0.35 + 4.0 * 0.010)).abs() < 1e-12);
//! ```

mod actuator;
mod dc_motor;
mod error;

pub use actuator::{Actuator, ActuatorHints, ActuatorOutputs, StateOutputs};
pub use dc_motor::{DcMotor, DcMotorParams};
pub use error::ActuatorError;
