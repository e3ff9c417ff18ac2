//! The rover's right-hand side: equation (1) on the free rows, `eta_dot = J(eta) nu`, the
//! actuators' derivatives, and the Jacobian columns the actuators answer alone.

use super::*;
use crate::integrate::difference_step;

impl OdeSystem for Rover {
    fn dim(&self) -> usize {
        self.dim
    }

    /// Changes with every change of a commanded voltage, the rover's only input.
    fn input_generation(&self) -> Option<u64> {
        Some(self.input_generation)
    }

    /// The supplied energy never feeds back, and on uniform terrain, with a friction model
    /// that does not read it, neither does the position: the attitude, hence everything,
    /// depends only on the heading.
    fn is_inert(&self, i: usize) -> bool {
        i == index::ENERGY
            || (self.terrain.is_uniform() && !self.friction.reads().position && (i == index::X || i == index::Y))
    }

    /// A state of wheel `k`'s actuator that does not enter its speed: when it does not
    /// enter its current either, or the friction model does not read the currents, it moves
    /// only that actuator's derivatives and the supplied power, and its column is
    /// differenced on the actuator alone, with the load torques of the evaluation at `x`
    /// and the step of the integrators' own differences. When it enters the current and
    /// the model reads the motors only through the sum of the drive torques
    /// ([`rover_friction::FrictionReads::drive_torque_sum_only`]), the column adds the
    /// change of that sum times the response of every row to the sum, one evaluation
    /// shared by the columns of every wheel.
    ///
    /// On level uniform ground, with a friction model that does not read the position and
    /// heading, the heading only turns the body velocity into the Earth frame: its column is
    /// the forward difference of `(x_dot, y_dot)` alone, every other row being unchanged bit
    /// for bit. The same step and operations as the integrators' difference of the whole
    /// right-hand side, so the same bits, without an evaluation.
    fn jacobian_column(&mut self, t: f64, x: &[f64], j: usize, column: &mut [f64]) -> Result<bool, SimError> {
        if j == index::PSI {
            if !self.level || self.friction.reads().position {
                return Ok(false);
            }
            self.evaluate_at(t, x)?;
            let delta = difference_step(x[j]);
            let turned = self.terrain.euler_trig(x[index::X], x[index::Y], x[j] + delta).rotation_body_to_earth();
            let (u, v) = (x[index::U], x[index::V]);
            column.fill(0.0);
            column[index::X] = (turned[(0, 0)] * u + turned[(0, 1)] * v - self.last.derivative[index::X]) / delta;
            column[index::Y] = (turned[(1, 0)] * u + turned[(1, 1)] * v - self.last.derivative[index::Y]) / delta;
            return Ok(true);
        }
        let Some(k) = self.actuator_ranges.iter().position(|&(start, end)| (start..end).contains(&j)) else {
            return Ok(false);
        };
        let (start, end) = self.actuator_ranges[k];
        let enters = self.wheels[k].motor.state_enters(j - start);
        let reads = self.friction.reads();
        let through_torque_sum = enters.current && reads.motor_current;
        if enters.speed || (through_torque_sum && !reads.drive_torque_sum_only) {
            return Ok(false);
        }
        self.evaluate_at(t, x)?;
        let (motor, voltage, load) = (&self.wheels[k].motor, self.voltages[k], self.contact.wheels[k].load_torque);
        let len = end - start;
        let (probe, probe_derivative) = self.actuator_probe.split_at_mut(len);
        probe.copy_from_slice(&x[start..end]);
        let delta = difference_step(x[j]);
        probe[j - start] = x[j] + delta;
        motor.derivatives(probe, voltage, load, &mut probe_derivative[..len]);
        column.fill(0.0);
        for (c, (&moved, &at_x)) in
            column[start..end].iter_mut().zip(probe_derivative.iter().zip(&self.last.derivative[start..end]))
        {
            *c = (moved - at_x) / delta;
        }
        let power = |state: &[f64]| motor.outputs(state, voltage).supply_power;
        column[index::ENERGY] = (power(probe) - power(&x[start..end])) / delta;
        if through_torque_sum {
            let torque = |state: &[f64]| motor.outputs(state, voltage).drive_torque;
            let torque_per_state = (torque(probe) - torque(&x[start..end])) / delta;
            self.torque_sum_response(t, x)?;
            for (c, &response) in column.iter_mut().zip(&self.torque_response.derivative) {
                *c += response * torque_per_state;
            }
        }
        Ok(true)
    }

    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), SimError> {
        if self.last.matches(x) {
            copy_short(dx, &self.last.derivative);
            return Ok(());
        }
        // Until this evaluation succeeds, `contact` no longer describes the stored state.
        self.last.valid = false;
        self.torque_response.valid = false;
        self.evaluations += 1;
        self.derivative(t, x, dx, 0.0)?;
        copy_short(&mut self.last.state, x);
        copy_short(&mut self.last.derivative, dx);
        self.last.valid = true;
        Ok(())
    }
}

impl Rover {
    /// `dx = f(t, x)` into `dx`, the contact into `self.contact`, with `torque_offset`
    /// added to the drive torques the friction model reads (to wheel 1's, which changes
    /// their sum by it).
    fn derivative(&mut self, t: f64, x: &[f64], dx: &mut [f64], torque_offset: f64) -> Result<(), SimError> {
        let (psi, u, v, r) = (x[index::PSI], x[index::U], x[index::V], x[index::R]);
        let trig = self.terrain.euler_trig(x[index::X], x[index::Y], psi);
        if trig.cos_theta.is_nan() || trig.cos_theta.abs() < PITCH_SINGULARITY_MARGIN {
            return Err(SimError::PitchLimit { time: t, theta_deg: trig.theta().to_degrees() });
        }

        let power = if self.dc_motors.is_empty() {
            let motors = self.wheels.iter().map(|w| w.motor.as_ref());
            actuate(motors, &self.actuator_ranges, x, &self.voltages, &mut self.actuated)
        } else {
            actuate(self.dc_motors.iter(), &self.actuator_ranges, x, &self.voltages, &mut self.actuated)
        };
        if torque_offset != 0.0
            && let Some(first) = self.actuated.drive_torque.first_mut()
        {
            *first += torque_offset;
        }

        let m = self.body.mass();
        let input = friction_input(x, self.supported_weight(&trig), &self.actuated);
        let (friction_state, friction_derivative) = (&x[self.friction_offset..], &mut dx[self.friction_offset..]);
        self.contact_complete =
            self.friction.evaluate_forces(&input, friction_state, friction_derivative, &mut self.contact);

        // Equation (1) on the free rows: M nu_dot = tau - C(nu) nu - D(nu) - g(eta).
        let nu = Vector6::new(u, v, 0.0, 0.0, 0.0, r);
        let tau = Vector6::new(self.contact.force_x, self.contact.force_y, 0.0, 0.0, 0.0, self.contact.moment_z);
        let rhs = tau
            - self.body.coriolis_force(&nu)
            - self.damping.force(&nu)
            - gravity_restoring_trig(m, self.gravity, &trig);
        let nu_dot = self.free_mass_inverse * Vector3::new(rhs[FREE[0]], rhs[FREE[1]], rhs[FREE[2]]);

        // eta_dot = J(eta) nu with nu = (u, v, 0, 0, 0, r): the first two columns of J1 for
        // the position, the (3, 3) entry of J2, cos(phi) / cos(theta), for the yaw.
        let j1 = trig.rotation_body_to_earth();
        dx[index::X] = j1[(0, 0)] * u + j1[(0, 1)] * v;
        dx[index::Y] = j1[(1, 0)] * u + j1[(1, 1)] * v;
        dx[index::PSI] = trig.cos_phi / trig.cos_theta * r;
        dx[index::U] = nu_dot.x;
        dx[index::V] = nu_dot.y;
        dx[index::R] = nu_dot.z;
        dx[index::ENERGY] = power;

        self.actuator_derivatives(x, dx);
        Ok(())
    }

    /// Makes `torque_response` the change of every row of `f` at `x` per unit change of
    /// the drive torques' sum the friction model reads, by a forward difference (one
    /// evaluation, into a contact of its own, so that the evaluation at `x` stays the last).
    fn torque_sum_response(&mut self, t: f64, x: &[f64]) -> Result<(), SimError> {
        if self.torque_response.valid {
            return Ok(());
        }
        let first = self.actuated.drive_torque.first().copied().unwrap_or(0.0);
        let sum: f64 = self.actuated.drive_torque.iter().sum();
        let delta = difference_step(sum);
        let mut moved = std::mem::take(&mut self.torque_response.derivative);
        std::mem::swap(&mut self.contact, &mut self.torque_response.contact);
        let complete = self.contact_complete;
        self.evaluations += 1;
        let result = self.derivative(t, x, &mut moved, delta);
        // The evaluation at `x` is the last one again: its contact, and its actuators'
        // outputs (the same bits, but for the torque moved).
        std::mem::swap(&mut self.contact, &mut self.torque_response.contact);
        self.contact_complete = complete;
        if let Some(torque) = self.actuated.drive_torque.first_mut() {
            *torque = first;
        }
        for (m, &at_x) in moved.iter_mut().zip(&self.last.derivative) {
            *m = (*m - at_x) / delta;
        }
        self.torque_response.derivative = moved;
        result?;
        self.torque_response.valid = true;
        Ok(())
    }
}

/// The actuators' outputs at `x` under `voltages` into `wheels`; returns the supplied power.
/// Generic so that the rover's DC motors get a copy in which their methods inline.
#[inline]
fn actuate<'a, M: Actuator + ?Sized + 'a>(
    motors: impl Iterator<Item = &'a M>,
    ranges: &[(usize, usize)],
    x: &[f64],
    voltages: &[f64],
    wheels: &mut ActuatedWheels,
) -> f64 {
    let (mut power, mut spin_momentum) = (0.0, 0.0);
    for (k, (motor, &(start, end))) in motors.zip(ranges).enumerate() {
        let outputs = motor.outputs(&x[start..end], voltages[k]);
        wheels.wheel_speed[k] = outputs.omega;
        wheels.motor_current[k] = outputs.current;
        wheels.drive_torque[k] = outputs.drive_torque;
        spin_momentum += motor.rotor_inertia() * outputs.omega;
        power += outputs.supply_power;
    }
    wheels.spin_momentum = spin_momentum;
    power
}

/// `dst.copy_from_slice(src)` for a state-sized vector, in fixed blocks of four that the
/// compiler copies inline: `copy_from_slice` of a run-time length is a call into the C
/// library, whose overhead for 15 values was 7 % of the torque model's integration.
#[inline]
fn copy_short(dst: &mut [f64], src: &[f64]) {
    assert_eq!(dst.len(), src.len(), "copy_short: lengths differ");
    let (mut to, mut from) = (dst.chunks_exact_mut(4), src.chunks_exact(4));
    for (t, f) in (&mut to).zip(&mut from) {
        let f: &[f64; 4] = f.try_into().expect("chunks of 4");
        let t: &mut [f64; 4] = t.try_into().expect("chunks of 4");
        *t = *f;
    }
    for (t, f) in to.into_remainder().iter_mut().zip(from.remainder()) {
        *t = *f;
    }
}
