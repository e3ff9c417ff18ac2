//! The paper's slip-based friction model, section III.

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::error::{check, positive};
use crate::load::{LoadModel, LoadStatus, WeightDistribution};
use crate::load_transfer::{self, Spin};
use crate::slip::{LowSpeed, magnitude, wheel_kinematics, wheel_velocities};
use crate::standstill::{DEFLECTION_STATES, has_deflection, transient_slip};
use crate::tyre::{SlipVelocity, TyreConditions, TyreModel};
use crate::{
    CasterOffset, Friction, FrictionError, FrictionInput, FrictionOutput, FrictionReads, WheelContact, WheelGeometry,
};

/// Parameters of the slip model that are not per wheel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlipModelParams {
    /// Lateral attenuation k_y of equation (14), in (0, 1]. Kiencke and Nielsen give
    /// 0.8-0.95; default 0.9.
    pub k_y: f64,
    /// Height h of the centre of gravity above the ground (m), > 0. Default 0.09
    /// (an assumption: the reference model does not give it). A property of the body:
    /// scenario files give it once, as `rover.cog_height`, and the builder copies it here.
    #[serde(skip, default = "default_cog_height")]
    pub cog_height: f64,
    /// How the weight is shared among the wheels.
    pub load_model: LoadModel,
    /// Low-speed treatment of the slip normalisation, and what holds a wheel at standstill.
    pub low_speed: LowSpeed,
    /// Caster offset behind the aligning torque.
    pub caster: CasterOffset,
    /// Convergence tolerance of the weight-transfer loop: the tyre-force sums must reproduce
    /// themselves within this fraction of the weight. Default 1e-10.
    pub load_tolerance: f64,
    /// Limit on evaluations of the weight-transfer map (each is one tyre-force pass over the
    /// wheels). Default 50; Newton's method needs 4 for load-independent tyres.
    pub max_load_iterations: u32,
    /// How the longitudinal and lateral forces are combined. Default
    /// [`CombinedSlip::Resultant`], the paper's equation (14); files written before this
    /// key existed get that default.
    #[serde(default)]
    pub combined: CombinedSlip,
    /// Which moments the pitch and roll balance of the weight transfer holds. Default
    /// [`LoadBalance::WithWheelSpin`]; files written before this key existed get it too.
    #[serde(default)]
    pub load_balance: LoadBalance,
}

/// The moments in the whole-rover pitch and roll balance behind equation (5), about the
/// CoG, with the ground a height `h` below it (`crate::load` derives the paper's form).
///
/// The wheels and rotors spin about the body's lateral axis with angular momentum
/// `L = sum J_k omega_k`; spinning them up takes a pitch moment, and yawing at `r` turns
/// `L` and takes a roll moment (the gyroscopic couple). With `tau_k` each wheel's drive
/// torque and `r_k F_x,k` the ground's torque on it, `J_k domega_k/dt = tau_k - r_k F_x,k`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LoadBalance {
    /// The paper's balance, the chassis alone: `sum X_i N_i = -h sum F_x,i`,
    /// `sum Y_i N_i = -h sum F_y,i`.
    Paper,
    /// The whole rover, wheels' spin included: `sum X_i N_i = -h sum F_x,i - sum J_k
    /// domega_k/dt` and `sum Y_i N_i = -h sum F_y,i - r sum J_k omega_k`. Spinning the
    /// wheels up lifts the nose (it can lift the front wheels at a hard start); braking
    /// them loads it. A friction model evaluated without actuators (empty
    /// [`FrictionInput::drive_torque`]) takes the spin as steady.
    #[default]
    WithWheelSpin,
}

/// How a wheel's longitudinal and lateral forces are combined from its two slips.
///
/// In every rule the longitudinal force has the sign of `S_x` (it drives when the tyre
/// turns faster than the ground passes) and the lateral force opposes `v_wc`. Tyres
/// with internal states ([`crate::tyre::DynamicTyre`]) make both forces from their
/// states and do not use this choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CombinedSlip {
    /// The paper's equation (14): one coefficient of the resultant slip
    /// `S_res = hypot(S_x, S_y)` (equation 10), shared in proportion to the slips:
    /// `F_x = mu(S_res) F_z S_x / S_res`, `F_y = -k_y mu(S_res) F_z S_y / S_res`.
    #[default]
    Resultant,
    /// A friction ellipse: each direction from its own slip, `mu_x0 = mu(S_x)` and
    /// `mu_y0 = k_y mu(S_y)`; where `(mu_x0 / mu_peak)^2 + (mu_y0 / (k_y mu_peak))^2 = l^2`
    /// exceeds 1, both are divided by `l`, onto the ellipse of semi-axes `mu_peak` and
    /// `k_y mu_peak`. Below saturation the two directions do not interact.
    FrictionEllipse,
    /// The tyre model's own combined-slip rule ([`crate::tyre::CombinedTyre`], for example
    /// Dugoff's or the brush model's); `k_y` is not applied, the model's own lateral
    /// stiffness takes its part. A model without a rule of its own uses `Resultant`.
    Model,
}

fn default_cog_height() -> f64 {
    0.09
}

impl Default for SlipModelParams {
    fn default() -> Self {
        Self {
            k_y: 0.9,
            cog_height: default_cog_height(),
            load_model: LoadModel::Product,
            low_speed: LowSpeed::default(),
            caster: CasterOffset::default(),
            load_tolerance: 1e-10,
            max_load_iterations: 50,
            combined: CombinedSlip::Resultant,
            load_balance: LoadBalance::WithWheelSpin,
        }
    }
}

impl SlipModelParams {
    /// Checks the ranges.
    ///
    /// # Errors
    /// [`FrictionError::OutOfRange`] naming the first bad parameter.
    pub fn validate(&self) -> Result<(), FrictionError> {
        check("k_y", self.k_y, "in (0, 1]", |k| k > 0.0 && k <= 1.0)?;
        positive("cog_height", self.cog_height)?;
        self.low_speed.validate()?;
        self.caster.validate()?;
        positive("load_tolerance", self.load_tolerance)?;
        check("max_load_iterations", f64::from(self.max_load_iterations), "at least 1", |n| n >= 1.0)?;
        Ok(())
    }
}

/// One wheel of the slip model.
#[derive(Debug)]
pub struct SlipWheel {
    /// Position and radius.
    pub geometry: WheelGeometry,
    /// Friction-coefficient model of this wheel's tyre. Wheels may share one instance
    /// (`Arc::clone`): the slip model then evaluates their coefficients together, in one
    /// vectorised batch where the model has one ([`crate::tyre::BatchTyre`]).
    pub tyre: Arc<dyn TyreModel>,
}

/// Friction from slip: weight distribution (equations 3-5), wheel-centre velocities (7),
/// slip (8-10), a tyre model for mu (11-13), combined forces (14, or another
/// [`CombinedSlip`] rule), aligning torque (section III-E) and the body wrench (15-19).
///
/// # States
/// Wheel `k` owns the entries [`SlipFriction::state_range`]`(k)` of the model's state, in
/// wheel order, [`Friction::state_len`] in all. A wheel whose tyre has internal states
/// ([`crate::tyre::DynamicTyre`], for example LuGre) owns the tyre's: [`Friction::evaluate`]
/// hands the tyre its slice with its slip velocity `(u_tan - u_wc, v_wc)` and rolling speed
/// `|u_tan|`, writes the derivatives it returns into the same slice of `state_derivative`,
/// and multiplies the coefficients it returns by the loads of the weight-transfer solution.
/// Any other wheel owns, under [`crate::slip::Standstill::Elastic`], its contact patch's
/// deflection `(d_x, d_y)` (m), and its tyre sees the transient slip of that deflection.
///
/// Evaluated with an empty state (a model on its own, for curves and tests) when no tyre
/// has states of its own, the deflections are not read: the slip is the instantaneous
/// slip under the velocity floor ([`crate::slip::Standstill::Damper`]).
#[derive(Debug)]
pub struct SlipFriction {
    wheels: Vec<SlipWheel>,
    params: SlipModelParams,
    distribution: WeightDistribution,
    /// `state_offsets[k]..state_offsets[k + 1]` are wheel k's states.
    state_offsets: Vec<usize>,
    /// What each wheel's tyre declares, asked once here rather than at every evaluation.
    facts: Vec<TyreFacts>,
    /// Whether some wheel's coefficients must be evaluated in every pass of the
    /// weight-transfer loop.
    any_load_dependent: bool,
    /// Whether some wheel's tyre has states of its own, which every evaluation must be given.
    any_dynamic: bool,
    /// Whether every wheel shares one load-free tyre whose coefficients come from the
    /// resultant rule, so that one batch gives them all ([`SlipFriction::shared_coefficients`]).
    shared_curve: bool,
}

/// The most wheels whose coefficients are evaluated in one batch (on the stack).
const MAX_SHARED_WHEELS: usize = 8;

/// When the slip model evaluates a wheel's coefficients, fixed by its tyre.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Coefficients {
    /// From the tyre's internal states ([`crate::tyre::DynamicTyre`]), once per evaluation.
    Dynamic,
    /// From the curve, once per evaluation: the load never enters it.
    LoadFree,
    /// From the curve, in every pass of the weight-transfer loop.
    LoadDependent,
}

/// What the slip model needs to know of a wheel's tyre, asked once when it is built:
/// the answers are fixed, and asking through `dyn TyreModel` at every evaluation costs.
#[derive(Debug, Clone, Copy, PartialEq)]
struct TyreFacts {
    coefficients: Coefficients,
    /// `[slope_at_zero, peak]` for the caster trail, when the tyre declares them the same
    /// under every condition ([`crate::tyre::TyreReads::shape_conditions`] false).
    constant_shape: Option<[f64; 2]>,
    /// Whether the tyre reads the wheel's ground speed ([`crate::tyre::TyreReads::speed`]).
    reads_speed: bool,
    /// Whether the wheel carries a contact-patch deflection ([`crate::slip::Standstill::Elastic`]).
    deflection: bool,
}

impl TyreFacts {
    fn of(tyre: &dyn TyreModel, low_speed: &LowSpeed) -> Self {
        let reads = tyre.reads();
        let coefficients = if tyre.as_dynamic().is_some() {
            Coefficients::Dynamic
        } else if reads.load {
            Coefficients::LoadDependent
        } else {
            Coefficients::LoadFree
        };
        let reference = TyreConditions::REFERENCE;
        let constant_shape = (!reads.shape_conditions).then(|| [tyre.slope_at_zero(&reference), tyre.peak(&reference)]);
        let deflection = coefficients != Coefficients::Dynamic && has_deflection(low_speed);
        Self { coefficients, constant_shape, reads_speed: reads.speed, deflection }
    }
}

impl SlipFriction {
    /// A validated slip model.
    ///
    /// # Errors
    /// [`FrictionError`] for bad parameters or a layout the load model cannot carry.
    pub fn new(wheels: Vec<SlipWheel>, params: SlipModelParams) -> Result<Self, FrictionError> {
        params.validate()?;
        for wheel in &wheels {
            wheel.geometry.validate()?;
        }
        let geometry: Vec<WheelGeometry> = wheels.iter().map(|w| w.geometry).collect();
        let distribution = WeightDistribution::new(params.load_model, &geometry, params.cog_height)?;
        let facts: Vec<TyreFacts> = wheels.iter().map(|w| TyreFacts::of(w.tyre.as_ref(), &params.low_speed)).collect();
        let mut state_offsets = Vec::with_capacity(wheels.len() + 1);
        state_offsets.push(0);
        for (wheel, facts) in wheels.iter().zip(&facts) {
            let len = match wheel.tyre.as_dynamic() {
                Some(dynamic) => dynamic.state_len(),
                None if facts.deflection => DEFLECTION_STATES,
                None => 0,
            };
            state_offsets.push(state_offsets.last().copied().unwrap_or(0) + len);
        }
        let any_load_dependent = facts.iter().any(|f| f.coefficients == Coefficients::LoadDependent);
        let any_dynamic = facts.iter().any(|f| f.coefficients == Coefficients::Dynamic);
        let shared_curve = wheels.len() <= MAX_SHARED_WHEELS
            && wheels.first().is_some_and(|first| {
                let resultant = match params.combined {
                    CombinedSlip::Resultant => true,
                    CombinedSlip::Model => first.tyre.as_combined().is_none(),
                    CombinedSlip::FrictionEllipse => false,
                };
                resultant
                    && facts[0].coefficients == Coefficients::LoadFree
                    && wheels.iter().all(|w| Arc::ptr_eq(&w.tyre, &first.tyre))
            });
        Ok(Self { wheels, params, distribution, state_offsets, facts, any_load_dependent, any_dynamic, shared_curve })
    }

    /// The entries of the model's state that belong to wheel `wheel`: its tyre's states, or
    /// its patch deflection `(d_x, d_y)`, or none.
    ///
    /// # Panics
    /// If `wheel` is not a wheel of the model.
    #[must_use]
    pub fn state_range(&self, wheel: usize) -> std::ops::Range<usize> {
        self.state_offsets[wheel]..self.state_offsets[wheel + 1]
    }

    /// The model parameters.
    #[must_use]
    pub fn params(&self) -> &SlipModelParams {
        &self.params
    }

    /// The wheels.
    #[must_use]
    pub fn wheels(&self) -> &[SlipWheel] {
        &self.wheels
    }

    /// Tyre forces on every wheel for the loads already in `contacts`; returns their sums.
    /// Wheels whose coefficients do not depend on the load use those already in `contacts`
    /// (from [`SlipFriction::fixed_coefficients`]); the others get theirs here.
    /// The tyre forces under the loads in `contacts`, and their sums as the balance counts
    /// them ([`Spin::balance_sums`]).
    fn tyre_forces(&self, contacts: &mut [WheelContact], spin: &Spin) -> [f64; 2] {
        let (mut sum_x, mut sum_y, mut ground_torque) = (0.0, 0.0, 0.0);
        for ((wheel, contact), facts) in self.wheels.iter().zip(contacts.iter_mut()).zip(&self.facts) {
            if facts.coefficients == Coefficients::LoadDependent {
                let conditions = TyreConditions { load: contact.load, speed: magnitude(contact.u_wc, contact.v_wc) };
                [contact.mu_x, contact.mu_y] =
                    self.combine(wheel.tyre.as_ref(), contact.slip_x, contact.slip_y, &conditions);
            }
            contact.force_x = contact.mu_x * contact.load;
            // The lateral force opposes the lateral wheel-centre velocity.
            contact.force_y = -contact.mu_y * contact.load;
            sum_x += contact.force_x;
            sum_y += contact.force_y;
            ground_torque += wheel.geometry.radius * contact.force_x;
        }
        spin.balance_sums(sum_x, sum_y, ground_torque)
    }

    /// Wheel `k`'s coefficients into `contact` where they do not depend on the loads, so
    /// that they are fixed before the weight-transfer loop, whose passes then only rescale
    /// them: a dynamic tyre's from its states (and the states' derivatives), a load-free
    /// curve's at the static share `share` (the load is not read; the share keeps the
    /// conditions physical). A load-dependent wheel gets its coefficients in every pass.
    fn fixed_coefficients(
        &self,
        k: usize,
        contact: &mut WheelContact,
        share: f64,
        state: &[f64],
        derivative: &mut [f64],
    ) {
        let tyre = self.wheels[k].tyre.as_ref();
        match self.facts[k].coefficients {
            Coefficients::Dynamic => {
                if let Some(dynamic) = tyre.as_dynamic() {
                    let range = self.state_range(k);
                    let velocity =
                        SlipVelocity { x: contact.u_tan - contact.u_wc, y: contact.v_wc, rolling: contact.u_tan.abs() };
                    [contact.mu_x, contact.mu_y] =
                        dynamic.evaluate(&velocity, &state[range.clone()], &mut derivative[range]);
                }
            }
            Coefficients::LoadFree => {
                let conditions = TyreConditions { load: share, speed: magnitude(contact.u_wc, contact.v_wc) };
                [contact.mu_x, contact.mu_y] = self.combine(tyre, contact.slip_x, contact.slip_y, &conditions);
            }
            Coefficients::LoadDependent => {}
        }
    }

    /// Every wheel's coefficients into `contacts` when all share one load-free tyre under
    /// the resultant rule: equation (14) as in [`SlipFriction::combine`], the tyre asked
    /// once for all the resultant slips. The same values, bit for bit, as wheel by wheel.
    fn shared_coefficients(&self, contacts: &mut [WheelContact], share: f64) {
        let n = contacts.len();
        let mut slips = [0.0; MAX_SHARED_WHEELS];
        let mut conditions = [TyreConditions::REFERENCE; MAX_SHARED_WHEELS];
        let reads_speed = self.facts[0].reads_speed;
        for ((slip, condition), contact) in slips.iter_mut().zip(&mut conditions).zip(contacts.iter()) {
            *slip = magnitude(contact.slip_x, contact.slip_y);
            // The tyre does not read the load, and the speed only if it says so.
            let speed = if reads_speed { magnitude(contact.u_wc, contact.v_wc) } else { 0.0 };
            *condition = TyreConditions { load: share, speed };
        }
        let mut per_slip = [0.0; MAX_SHARED_WHEELS];
        crate::tyre::mu_over_slip_batch(
            self.wheels[0].tyre.as_ref(),
            &slips[..n],
            &conditions[..n],
            &mut per_slip[..n],
        );
        for (contact, &per_slip) in contacts.iter_mut().zip(&per_slip) {
            [contact.mu_x, contact.mu_y] = self.resultant_rule(per_slip, contact.slip_x, contact.slip_y);
        }
    }

    /// The caster trail of wheel `k` (section III-E), with the tyre's slope at zero and
    /// peak as fixed when the model was built where the tyre declares them constant.
    fn trail(&self, k: usize, contact: &WheelContact) -> f64 {
        let (wheel, caster) = (&self.wheels[k], &self.params.caster);
        let [slope, peak] = match self.facts[k].constant_shape {
            Some(shape) => shape,
            // Only the brush trail reads them.
            None if !caster.uses_tyre_shape() => [0.0; 2],
            None => {
                let conditions = TyreConditions { load: contact.load, speed: magnitude(contact.u_wc, contact.v_wc) };
                [wheel.tyre.slope_at_zero(&conditions), wheel.tyre.peak(&conditions)]
            }
        };
        caster.trail(wheel.geometry.radius, contact.load, contact.slip_y, slope, peak)
    }

    /// Equation (14) by [`resultant_rule`] with this model's `k_y`.
    #[inline]
    fn resultant_rule(&self, per_slip: f64, slip_x: f64, slip_y: f64) -> [f64; 2] {
        resultant_rule(self.params.k_y, per_slip, slip_x, slip_y)
    }

    /// `[mu_x, mu_y]` with the signs of the slips, by the configured [`CombinedSlip`] rule.
    #[inline]
    fn combine(&self, tyre: &dyn TyreModel, slip_x: f64, slip_y: f64, conditions: &TyreConditions) -> [f64; 2] {
        let k_y = self.params.k_y;
        match self.params.combined {
            CombinedSlip::Model if tyre.as_combined().is_some() => {
                tyre.as_combined().map_or([0.0; 2], |c| c.mu_combined(slip_x, slip_y, conditions))
            }
            CombinedSlip::Resultant | CombinedSlip::Model => {
                self.resultant_rule(tyre.mu_over_slip(magnitude(slip_x, slip_y), conditions), slip_x, slip_y)
            }
            CombinedSlip::FrictionEllipse => {
                let (mu_x, mu_y) = (tyre.mu(slip_x, conditions), tyre.mu(slip_y, conditions));
                let peak = tyre.peak(conditions);
                // With mu_y0 = k_y mu(S_y) on the semi-axis k_y mu_peak, k_y cancels in l.
                let l = if peak > 0.0 { magnitude(mu_x, mu_y) / peak } else { 0.0 };
                let scale = if l > 1.0 { 1.0 / l } else { 1.0 };
                [scale * mu_x, scale * k_y * mu_y]
            }
        }
    }

    /// One pass of the weight-transfer map: loads from the tyre-force sums `sums`, then the
    /// tyre forces under those loads. Returns the new sums.
    fn load_map(
        &self,
        weight: f64,
        sums: [f64; 2],
        contacts: &mut [WheelContact],
        loads: &mut [f64],
        spin: &Spin,
    ) -> ([f64; 2], LoadStatus) {
        let status = self.distribution.distribute(weight, sums[0], sums[1], loads);
        contacts.iter_mut().zip(loads.iter()).for_each(|(c, &l)| c.load = l);
        (self.tyre_forces(contacts, spin), status)
    }

    /// Solves the algebraic loop of weight transfer (`crate::load_transfer`): the balance
    /// without a pass over the wheels where it applies, else Newton's method on the map.
    ///
    /// On return `contacts` hold the loads and forces of the final iterate. Returns the load
    /// status, the number of map evaluations and whether the balance was reached.
    fn solve_load_transfer(
        &self,
        weight: f64,
        contacts: &mut [WheelContact],
        loads: &mut [f64],
        spin: &Spin,
    ) -> (LoadStatus, u32, bool) {
        let tolerance = self.params.load_tolerance * weight.abs();
        if let Some(solution) = self.solve_load_transfer_unclamped(weight, contacts, loads, tolerance, spin) {
            return solution;
        }
        load_transfer::solve_by_newton(weight, tolerance, self.params.max_load_iterations, |sums| {
            self.load_map(weight, sums, contacts, loads, spin)
        })
    }
}

impl SlipFriction {
    /// The weight-transfer balance when every coefficient is already fixed (no tyre depends
    /// on the load) and no wheel lifts off: with `m_i = (mu_x, -mu_y)` per unit load and
    /// the shares `N_i / W = a_i + b_i t_x + c_i t_y + d_i t_x t_y`
    /// ([`WeightDistribution::share_polynomials_unclamped`]), the balance
    /// `t = -h sum(m_i N_i) / W` is two bilinear equations in `t`, solved by Newton's
    /// method with the exact 2 x 2 Jacobian, with no pass over the wheels. One pass of the
    /// map at the solution then gives the loads and forces, and confirms it: `None` (the
    /// general solver takes over) if a wheel lifts off, the iteration fails, or the
    /// residual exceeds the tolerance.
    fn solve_load_transfer_unclamped(
        &self,
        weight: f64,
        contacts: &mut [WheelContact],
        loads: &mut [f64],
        tolerance: f64,
        spin: &Spin,
    ) -> Option<(LoadStatus, u32, bool)> {
        if weight <= 0.0 || self.any_load_dependent {
            return None;
        }
        let h = self.distribution.cog_height();
        // sum(m_i N_i) / W = A + B t_x + C t_y + D t_x t_y, each a 2-vector; the wheels'
        // spin scales each longitudinal force by (1 - r_i / h) and adds `offset`.
        let mut sums = [[0.0; 2]; 4];
        let wheels = contacts.iter().zip(self.distribution.share_polynomials_unclamped()).zip(&self.wheels);
        for ((contact, share), wheel) in wheels {
            let m = [spin.longitudinal_weight(wheel.geometry.radius) * contact.mu_x, -contact.mu_y];
            for (sum, &coefficient) in sums.iter_mut().zip(share) {
                sum[0] += m[0] * coefficient;
                sum[1] += m[1] * coefficient;
            }
        }
        let t = load_transfer::solve_bilinear(h, sums, spin.offset_per_weight(weight))?;
        let sums = [-weight * t[0] / h, -weight * t[1] / h];
        let (forces, status) = self.load_map(weight, sums, contacts, loads, spin);
        let residual = (forces[0] - sums[0]).abs().max((forces[1] - sums[1]).abs());
        (!status.lift_off && residual <= tolerance).then_some((status, 1, true))
    }
}

/// Equation (14) with signed slips, `[mu_x, mu_y] = mu(S_res) S / S_res` (the lateral one
/// times `k_y`), from `per_slip = mu(S_res) / S_res`, continuous at `S_res = 0`. The slip
/// model's rule, and the soil model's on rigid ground.
#[inline]
pub(crate) fn resultant_rule(k_y: f64, per_slip: f64, slip_x: f64, slip_y: f64) -> [f64; 2] {
    [per_slip * slip_x, k_y * per_slip * slip_y]
}

impl Friction for SlipFriction {
    fn name(&self) -> &'static str {
        "slip"
    }

    fn wheel_count(&self) -> usize {
        self.wheels.len()
    }

    fn tyre_description(&self) -> String {
        let mut names: Vec<&str> = self.wheels.iter().map(|w| w.tyre.name()).collect();
        names.dedup();
        names.join("+")
    }

    fn state_len(&self) -> usize {
        self.state_offsets.last().copied().unwrap_or(0)
    }

    /// Forces come from slip and load; the loads read the motors' drive torques (hence
    /// their currents) when the balance holds the wheels' spin, and only their sum
    /// (`load_transfer::Spin`).
    fn reads(&self) -> FrictionReads {
        let with_spin = self.params.load_balance == LoadBalance::WithWheelSpin;
        FrictionReads { motor_current: with_spin, drive_torque_sum_only: with_spin, position: false }
    }

    fn initial_state(&self, state: &mut [f64]) {
        for (k, wheel) in self.wheels.iter().enumerate() {
            if let Some(dynamic) = wheel.tyre.as_dynamic() {
                dynamic.initial_state(&mut state[self.state_range(k)]);
            } else {
                // An undeflected patch.
                state[self.state_range(k)].fill(0.0);
            }
        }
    }

    fn evaluate(
        &self,
        input: &FrictionInput<'_>,
        state: &[f64],
        state_derivative: &mut [f64],
        out: &mut FrictionOutput,
    ) {
        let len = self.state_len();
        // Without states the deflections are not read (see "States" above).
        let deflected = !state.is_empty() || self.any_dynamic;
        assert!(
            !deflected || (state.len() >= len && state_derivative.len() >= len),
            "the slip model has {len} tyre states; got {} states and {} derivatives",
            state.len(),
            state_derivative.len()
        );
        let weight = input.supported_weight;
        let share = weight / self.wheels.len().max(1) as f64;
        // One pass over the wheels for everything that does not depend on the loads.
        let wheels = out.wheels.iter_mut().zip(input.wheel_speed).take(self.wheels.len());
        for (k, (contact, &omega)) in wheels.enumerate() {
            let geometry = &self.wheels[k].geometry;
            if deflected && self.facts[k].deflection {
                // The slip is the patch's deflection's: the kinematic one is not needed.
                *contact = wheel_velocities(input, geometry, omega);
                let range = self.state_range(k);
                transient_slip(contact, &self.params.low_speed, &state[range.clone()], &mut state_derivative[range]);
            } else {
                *contact = wheel_kinematics(input, geometry, omega, &self.params.low_speed);
            }
            if !self.shared_curve {
                self.fixed_coefficients(k, contact, share, state, state_derivative);
            }
        }
        if self.shared_curve {
            self.shared_coefficients(&mut out.wheels[..self.wheels.len()], share);
        }

        let spin = Spin::of(self.params.load_balance, input, self.distribution.cog_height());
        let FrictionOutput { wheels: contacts, workspace: loads, .. } = out;
        let (status, iterations, converged) = self.solve_load_transfer(weight, contacts, loads, &spin);

        let floor = self.params.low_speed.velocity_floor;
        let (mut force_x, mut force_y, mut moment_z) = (0.0, 0.0, 0.0);
        for (k, contact) in contacts.iter_mut().enumerate().take(self.wheels.len()) {
            let geometry = &self.wheels[k].geometry;
            force_x += contact.force_x;
            force_y += contact.force_y;
            let trail = self.trail(k, contact);
            // The trail lies behind the patch centre relative to the direction of travel.
            // u_wc / max(|u_wc|, floor): the sign of travel, without a division above the floor.
            let travel =
                if contact.u_wc.abs() >= floor { 1.0_f64.copysign(contact.u_wc) } else { contact.u_wc / floor };
            contact.aligning_moment = -travel * trail * contact.force_y;
            contact.load_torque = geometry.radius * contact.force_x;
            // Equations (17), (18), (19).
            moment_z += -contact.force_x * geometry.y + contact.force_y * geometry.x + contact.aligning_moment;
        }
        out.force_x = force_x;
        out.force_y = force_y;
        out.moment_z = moment_z;
        out.lift_off = status.lift_off;
        out.load_iterations = iterations;
        out.load_converged = converged;
    }
}
