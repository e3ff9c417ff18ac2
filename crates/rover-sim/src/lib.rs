//! The composed rover and its time integration.
//!
//! A [`Rover`] joins a rigid body ([`rover_dynamics`]), one motor per wheel
//! ([`rover_actuator`]), a friction model ([`rover_friction`]) and a terrain into one
//! [`OdeSystem`]. A [`Simulation`] steps it with the motor voltages held constant over
//! each control period (a zero-order hold), using any [`Integrator`].
//!
//! ```
//! use std::sync::Arc;
//!
//! use rover_actuator::{DcMotor, DcMotorParams};
//! use rover_dynamics::{Damping, RigidBody};
//! use rover_friction::*;
//! use rover_sim::{IntegratorConfig, RoverBuilder, Simulation};
//!
//! let layout = [(0.1, -0.1245), (-0.1, -0.1245), (0.1, 0.1245), (-0.1, 0.1245)]
//!     .map(|(x, y)| WheelGeometry { x, y, radius: 0.0635 });
//! let tyre: Arc<dyn TyreModel> = Arc::new(PaperPacejka::new(PaperPacejkaParams::default()).unwrap());
//! let wheels = layout.iter().map(|&geometry| SlipWheel { geometry, tyre: Arc::clone(&tyre) }).collect();
//! let friction = SlipFriction::new(wheels, SlipModelParams::default()).unwrap();
//! let mut builder = RoverBuilder::new(RigidBody::new(2.148, [0.0140, 0.0252, 0.0334]).unwrap())
//!     .damping(Damping::air_drag(1.29, 0.89, 0.0316).unwrap())
//!     .friction(Box::new(friction));
//! for geometry in layout {
//!     builder = builder.wheel(geometry, Box::new(DcMotor::new(DcMotorParams::LYNXMOTION).unwrap()));
//! }
//! let rover = builder.build().unwrap();
//! let integrator = IntegratorConfig::stiff_default().build().unwrap();
//! let mut sim = Simulation::new(rover, integrator, 0.01).unwrap();
//! sim.set_voltages(&[6.0; 4]).unwrap();
//! for _ in 0..100 {
//!     sim.step().unwrap();
//! }
//! let u = sim.snapshot().unwrap().nu[0];
//! assert!(u > 0.3, "after 1 s at 6 V the rover moves forward, u = {u}");
//! ```

mod error;
pub mod integrate;
pub mod rover;
mod simulation;

pub use error::SimError;
pub use integrate::{AdvanceStats, Integrator, IntegratorConfig, OdeSystem, RosenbrockSettings, Tolerances};
pub use rover::{Rover, RoverBuilder, Wheel};
pub use simulation::{Simulation, Snapshot, WheelSnapshot};
