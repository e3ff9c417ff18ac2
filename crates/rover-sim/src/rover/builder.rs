//! Validating and assembling a [`Rover`].

use super::*;

/// A validating builder for a [`Rover`].
#[derive(Debug)]
#[must_use]
pub struct RoverBuilder {
    body: RigidBody,
    damping: Damping,
    gravity: f64,
    cog_height: f64,
    wheels: Vec<Wheel>,
    friction: Option<Box<dyn Friction>>,
    terrain: Box<dyn Terrain>,
}

impl RoverBuilder {
    /// Starts a rover with this body; flat terrain, Earth gravity and no damping until set.
    pub fn new(body: RigidBody) -> Self {
        Self {
            body,
            damping: Damping::NONE,
            gravity: STANDARD_GRAVITY,
            cog_height: 0.09,
            wheels: Vec::new(),
            friction: None,
            terrain: Box::new(FlatTerrain),
        }
    }

    /// Body damping `D(nu)`: for the paper's slip model, the surge air drag only.
    pub fn damping(mut self, damping: Damping) -> Self {
        self.damping = damping;
        self
    }

    /// Gravitational acceleration (m/s^2): 9.81 on Earth, 3.711 on Mars.
    pub fn gravity(mut self, gravity: f64) -> Self {
        self.gravity = gravity;
        self
    }

    /// Height of the CoG above the ground (m); used for the reported `z`. The friction
    /// model's weight transfer takes its own value, which should be the same.
    pub fn cog_height(mut self, height: f64) -> Self {
        self.cog_height = height;
        self
    }

    /// Adds a wheel. Order matters: the paper numbers 1 front-left, 2 rear-left,
    /// 3 front-right, 4 rear-right, and the friction model must use the same order.
    pub fn wheel(mut self, geometry: WheelGeometry, motor: Box<dyn Actuator>) -> Self {
        self.wheels.push(Wheel { geometry, motor });
        self
    }

    /// The friction model (built for the same wheels, in the same order).
    pub fn friction(mut self, friction: Box<dyn Friction>) -> Self {
        self.friction = Some(friction);
        self
    }

    /// The terrain (flat by default).
    pub fn terrain(mut self, terrain: Box<dyn Terrain>) -> Self {
        self.terrain = terrain;
        self
    }

    /// Builds the rover.
    ///
    /// # Errors
    /// [`SimError`] when a value is out of range or the parts do not fit together.
    pub fn build(self) -> Result<Rover, SimError> {
        check("gravity", self.gravity, "finite and greater than 0", |g| g > 0.0)?;
        check("cog_height", self.cog_height, "finite and greater than 0", |h| h > 0.0)?;
        if self.wheels.is_empty() {
            return Err(SimError::Assembly("a rover needs at least one wheel".into()));
        }
        for wheel in &self.wheels {
            wheel.geometry.validate()?;
        }
        let friction = self.friction.ok_or_else(|| SimError::Assembly("no friction model was given".into()))?;
        if friction.wheel_count() != self.wheels.len() {
            return Err(SimError::Assembly(format!(
                "the friction model has {} wheels but the rover has {}",
                friction.wheel_count(),
                self.wheels.len()
            )));
        }
        let mut actuator_ranges = Vec::with_capacity(self.wheels.len());
        let mut offset = index::FIRST_ACTUATOR;
        for wheel in &self.wheels {
            actuator_ranges.push((offset, offset + wheel.motor.state_len()));
            offset += wheel.motor.state_len();
        }
        let largest_actuator = actuator_ranges.iter().map(|(start, end)| end - start).max().unwrap_or(0);
        let friction_offset = offset;
        let dc_motors: Vec<DcMotor> = self.wheels.iter().filter_map(|w| w.motor.as_dc_motor().copied()).collect();
        let dc_motors = if dc_motors.len() == self.wheels.len() { dc_motors } else { Vec::new() };
        let level = self.terrain.is_uniform() && {
            let up = self.terrain.up_normal(0.0, 0.0);
            // Exactly vertical: only then is the attitude zero, bit for bit, at every heading.
            up.x.abs() == 0.0 && up.y.abs() == 0.0 && up.z.to_bits() == (-1.0_f64).to_bits()
        };
        let dim = offset + friction.state_len();
        let n = self.wheels.len();
        let mass_matrix = self.body.mass_matrix();
        let free_mass = Matrix3::from_fn(|i, j| mass_matrix[(FREE[i], FREE[j])]);
        let free_mass_inverse = free_mass
            .try_inverse()
            .ok_or_else(|| SimError::Assembly("the mass matrix is singular in surge, sway and yaw".into()))?;
        Ok(Rover {
            body: self.body,
            damping: self.damping,
            gravity: self.gravity,
            cog_height: self.cog_height,
            wheels: self.wheels,
            dc_motors,
            friction,
            terrain: self.terrain,
            actuator_ranges,
            level,
            friction_offset,
            dim,
            free_mass_inverse,
            voltages: vec![0.0; n],
            actuated: ActuatedWheels {
                wheel_speed: vec![0.0; n],
                motor_current: vec![0.0; n],
                drive_torque: vec![0.0; n],
                spin_momentum: 0.0,
            },
            contact: FrictionOutput::with_wheels(n),
            contact_complete: false,
            scratch: vec![0.0; dim],
            actuator_probe: vec![0.0; 2 * largest_actuator],
            last: LastEvaluation { valid: false, state: vec![0.0; dim], derivative: vec![0.0; dim] },
            torque_response: TorqueResponse {
                valid: false,
                derivative: vec![0.0; dim],
                contact: FrictionOutput::with_wheels(n),
            },
            evaluations: 0,
            input_generation: 0,
        })
    }
}
