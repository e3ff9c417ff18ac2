//! Friction on deformable soil: each wheel sinks until the soil carries its load, and the
//! soil's normal and shear stresses along the contact arc give its drawbar pull, lateral
//! force and the torque on its motor (`rover_terramechanics`). Soil lies in patches over
//! the terrain ([`SoilLayout`]); where none is laid the wheel rolls on rigid ground with
//! its tyre model.

use std::sync::{Arc, Mutex};

use rover_terramechanics::{ContactTable, MotionSlice, SoilParams, SoilWheel, WheelOnSoil, resolve};
use serde::{Deserialize, Serialize};

use crate::error::{check, positive};
use crate::load::{LoadModel, WeightDistribution};
use crate::load_transfer::{self, Spin, WarmStart};
use crate::slip::{LowSpeed, Slip, magnitude, wheel_velocities};
use crate::slip_model::{LoadBalance, resultant_rule};
use crate::soil_ground::SoilLayout;
use crate::tyre::{TyreConditions, TyreModel};
use crate::{Friction, FrictionError, FrictionInput, FrictionOutput, FrictionReads, WheelContact, WheelGeometry};

/// Parameters of the soil model that are not per wheel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SoilModelParams {
    /// Floor of the slip's denominator (m/s), > 0: below it the forces fade smoothly to zero
    /// at standstill, where slip is undefined (`rover_terramechanics::Resolved::fade`), and
    /// the direction of travel changes smoothly. Default 0.01, the slip model's.
    pub velocity_floor: f64,
    /// Lateral attenuation `k_y` of the rigid ground's tyres (the slip model's equation
    /// 14), in (0, 1]. Default 0.9.
    pub k_y: f64,
    /// How the weight is shared among the wheels. Default the paper's product form.
    pub load_model: LoadModel,
    /// Which moments the weight-transfer balance holds. Default with the wheels' spin.
    pub load_balance: LoadBalance,
    /// Convergence tolerance of the weight-transfer loop, a fraction of the weight.
    /// Default 1e-10.
    pub load_tolerance: f64,
    /// Limit on passes of the weight-transfer map. Default 50.
    pub max_load_iterations: u32,
}

impl Default for SoilModelParams {
    fn default() -> Self {
        Self {
            velocity_floor: 0.01,
            k_y: 0.9,
            load_model: LoadModel::Product,
            load_balance: LoadBalance::WithWheelSpin,
            load_tolerance: 1e-10,
            max_load_iterations: 50,
        }
    }
}

impl SoilModelParams {
    /// Checks the ranges.
    ///
    /// # Errors
    /// [`FrictionError::OutOfRange`] naming the first bad parameter.
    pub fn validate(&self) -> Result<(), FrictionError> {
        positive("velocity_floor", self.velocity_floor)?;
        check("k_y", self.k_y, "in (0, 1]", |k| k > 0.0 && k <= 1.0)?;
        positive("load_tolerance", self.load_tolerance)?;
        check("max_load_iterations", f64::from(self.max_load_iterations), "at least 1", |n| n >= 1.0)?;
        Ok(())
    }
}

/// One wheel of the soil model.
#[derive(Debug, Clone)]
pub struct SoilModelWheel {
    /// Position and radius.
    pub geometry: WheelGeometry,
    /// Width and grousers (its radius is the geometry's).
    pub width: f64,
    /// Grouser height (m).
    pub grouser_height: f64,
    /// Number of grousers.
    pub grouser_count: u32,
    /// The tyre on rigid ground.
    pub tyre: Arc<dyn TyreModel>,
}

/// A named soil for the soil model.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedSoil {
    /// Its name, for summaries.
    pub name: String,
    /// Its parameters.
    pub params: SoilParams,
}

/// Friction on soil where soil lies and on the tyres elsewhere, with the slip model's weight
/// transfer (equations 3 to 5 as a moment balance) closing the loop between the loads and
/// the forces.
///
/// Per wheel, from its load, its centre's velocity `(u_wc, v_wc)` (equation 7) and its rim
/// speed `r omega`: the slip and lateral slip of the terramechanics literature
/// ([`rover_terramechanics::resolve`]), then from a [`ContactTable`] the sinkage that
/// carries the load and, at it, the drawbar pull (the longitudinal force), the lateral force
/// and the soil's torque on the wheel (the motor's load). The soil's torque is not the
/// radius times the drawbar pull: the compaction resistance takes its share.
#[derive(Debug)]
pub struct SoilFriction {
    wheels: Vec<SoilModelWheel>,
    soils: Vec<NamedSoil>,
    /// `tables[k][i]`: wheel `k` on soil `i`.
    tables: Vec<Vec<Arc<ContactTable>>>,
    layout: SoilLayout,
    params: SoilModelParams,
    distribution: WeightDistribution,
    low_speed: LowSpeed,
    /// Whether anything depends on where the rover is (some patch is laid).
    reads_position: bool,
    /// The last weight-transfer balance, where the next one starts.
    warm: WarmStart,
    /// Each wheel's grounds at the evaluation under way, so that evaluating allocates nothing.
    scratch: Mutex<Vec<Prepared>>,
}

impl SoilFriction {
    /// A validated soil model: `soils` in the layout's numbering, tabulated for every wheel
    /// under gravity `gravity` for loads up to `max_load` (N, the rover's weight). Equal
    /// wheels on equal soils share one table, and tables are cached for the process
    /// ([`rover_terramechanics::ContactTable::shared`]).
    ///
    /// # Errors
    /// [`FrictionError`] for a bad parameter, wheel, soil or layout.
    pub fn new(
        wheels: Vec<SoilModelWheel>,
        soils: Vec<NamedSoil>,
        layout: SoilLayout,
        params: SoilModelParams,
        cog_height: f64,
        gravity: f64,
        max_load: f64,
    ) -> Result<Self, FrictionError> {
        params.validate()?;
        layout.validate(soils.len())?;
        positive("max_load", max_load)?;
        let geometry: Vec<WheelGeometry> = wheels.iter().map(|w| w.geometry).collect();
        for g in &geometry {
            g.validate()?;
        }
        let distribution = WeightDistribution::new(params.load_model, &geometry, cog_height)?;
        let mut tables = Vec::with_capacity(wheels.len());
        for wheel in &wheels {
            let soil_wheel = SoilWheel {
                radius: wheel.geometry.radius,
                width: wheel.width,
                grouser_height: wheel.grouser_height,
                grouser_count: wheel.grouser_count,
            };
            let mut row = Vec::with_capacity(soils.len());
            for soil in &soils {
                let contact = WheelOnSoil::new(soil.params, soil_wheel, gravity).map_err(|e| {
                    FrictionError::InvalidLayout { reason: format!("soil `{}` on a wheel: {e}", soil.name) }
                })?;
                row.push(ContactTable::shared(&contact, max_load));
            }
            tables.push(row);
        }
        let low_speed = LowSpeed { velocity_floor: params.velocity_floor, ..LowSpeed::default() };
        let reads_position = !layout.patches.is_empty();
        let scratch = Mutex::new(vec![Prepared::default(); wheels.len()]);
        Ok(Self {
            wheels,
            soils,
            tables,
            layout,
            params,
            distribution,
            low_speed,
            reads_position,
            warm: WarmStart::default(),
            scratch,
        })
    }

    /// The soils, in the layout's numbering.
    #[must_use]
    pub fn soils(&self) -> &[NamedSoil] {
        &self.soils
    }

    /// The layout.
    #[must_use]
    pub fn layout(&self) -> &SoilLayout {
        &self.layout
    }

    /// Wheel `k` on rigid ground under `load`, with its slip `slip` and ground speed `speed`
    /// (fixed over the weight-transfer loop): its tyre and the slip model's resultant rule,
    /// equation (14).
    fn on_rigid_ground(&self, k: usize, load: f64, slip: &Slip, speed: f64) -> Part {
        let wheel = &self.wheels[k];
        let per_slip = wheel.tyre.mu_over_slip(slip.resultant, &TyreConditions { load, speed });
        let [mu_x, mu_y] = resultant_rule(self.params.k_y, per_slip, slip.x, slip.y);
        // The lateral force opposes the lateral wheel-centre velocity.
        let force = [mu_x * load, -mu_y * load];
        Part { force, torque: wheel.geometry.radius * force[0], sinkage: 0.0, embedded: false, slip: [slip.x, slip.y] }
    }

    /// What wheel `k` stands on at this evaluation, ready for several loads: the grounds
    /// under it (blended across a patch's edge), on soil both directions of travel while
    /// its centre reverses, each a slice of its contact table at its motion.
    fn prepare(&self, k: usize, contact: &WheelContact, input: &FrictionInput<'_>, prepared: &mut Prepared) {
        let at = self.wheel_position(k, input);
        let ground = self.layout.at(at[0], at[1]);
        let grounds = if ground.fraction >= 1.0 || ground.soil == ground.other {
            [(ground.soil, 1.0), (None, 0.0)]
        } else {
            [(ground.soil, ground.fraction), (ground.other, 1.0 - ground.fraction)]
        };
        let resolved = resolve(contact.u_tan, contact.u_wc, contact.v_wc, self.params.velocity_floor);
        prepared.rigid = 0.0;
        prepared.rigid_slip = Slip::compute(contact.u_wc, contact.v_wc, contact.u_tan, &self.low_speed);
        prepared.speed = magnitude(contact.u_wc, contact.v_wc);
        prepared.fade = resolved.fade;
        prepared.count = 0;
        for (soil, weight) in grounds {
            if weight <= 0.0 {
                continue;
            }
            let Some(i) = soil else {
                prepared.rigid += weight;
                continue;
            };
            let share = resolved.forward_share;
            for (motion, part) in [(&resolved.forward, share), (&resolved.backward, 1.0 - share)] {
                if part > 0.0 {
                    let term = &mut prepared.terms[prepared.count];
                    term.slice = self.tables[k][i].slice(&motion.kinematics);
                    term.soil = i;
                    term.weight = weight * part;
                    term.direction = motion.direction;
                    term.slip = [motion.direction * motion.kinematics.slip, motion.kinematics.lateral];
                    prepared.count += 1;
                }
            }
        }
    }

    /// Wheel `k` under `load` on what `prepared` holds.
    fn part(&self, k: usize, load: f64, prepared: &mut Prepared) -> Part {
        let mut part = Part { force: [0.0; 2], torque: 0.0, sinkage: 0.0, embedded: false, slip: [0.0; 2] };
        let mut largest = 0.0;
        for term in &mut prepared.terms[..prepared.count] {
            let sample = self.tables[k][term.soil].sample_slice(&mut term.slice, load);
            let (w, d) = (term.weight, term.direction);
            part.force[0] += w * d * sample.drawbar_pull * prepared.fade;
            part.force[1] += w * sample.lateral * prepared.fade;
            part.torque += w * d * sample.torque * prepared.fade;
            part.sinkage += w * sample.sinkage;
            if w > largest {
                largest = w;
                part.embedded = sample.embedded;
                part.slip = term.slip;
            }
        }
        if prepared.rigid > 0.0 {
            let rigid = self.on_rigid_ground(k, load, &prepared.rigid_slip, prepared.speed);
            let w = prepared.rigid;
            part.force[0] += w * rigid.force[0];
            part.force[1] += w * rigid.force[1];
            part.torque += w * rigid.torque;
            if w > largest {
                part.embedded = false;
                part.slip = rigid.slip;
            }
        }
        part
    }

    /// Where wheel `k` stands (north, east), from the rover's position and heading.
    fn wheel_position(&self, k: usize, input: &FrictionInput<'_>) -> [f64; 2] {
        let g = &self.wheels[k].geometry;
        let (sin, cos) = input.heading.sin_cos();
        [input.position[0] + cos * g.x - sin * g.y, input.position[1] + sin * g.x + cos * g.y]
    }

    /// One pass of the weight-transfer map: loads from the sums, then every wheel's forces
    /// (`part(k, load)`).
    fn load_map(
        &self,
        input: &FrictionInput<'_>,
        sums: [f64; 2],
        contacts: &mut [WheelContact],
        loads: &mut [f64],
        spin: &Spin,
        mut part: impl FnMut(usize, f64) -> Part,
    ) -> ([f64; 2], crate::LoadStatus) {
        let status = self.distribution.distribute(input.supported_weight, sums[0], sums[1], loads);
        let (mut sum_x, mut sum_y, mut ground_torque) = (0.0, 0.0, 0.0);
        for (k, (contact, &load)) in contacts.iter_mut().zip(loads.iter()).enumerate() {
            let part = part(k, load);
            contact.load = load;
            [contact.force_x, contact.force_y] = part.force;
            contact.load_torque = part.torque;
            contact.sinkage = part.sinkage;
            contact.embedded = part.embedded;
            [contact.slip_x, contact.slip_y] = part.slip;
            sum_x += part.force[0];
            sum_y += part.force[1];
            ground_torque += part.torque;
        }
        (spin.balance_sums(sum_x, sum_y, ground_torque), status)
    }
}

/// One soil term of a wheel: its contact table (soil `soil`) at one direction of travel,
/// and its share.
#[derive(Debug, Clone, Copy, Default)]
struct SoilTerm {
    slice: MotionSlice,
    soil: usize,
    weight: f64,
    direction: f64,
    slip: [f64; 2],
}

/// A wheel's grounds at one evaluation: up to four soil terms (two grounds across a
/// patch's edge, two directions of travel), the share of rigid ground with the slip and
/// ground speed its tyre sees, the standstill fade.
#[derive(Debug, Clone, Copy, Default)]
struct Prepared {
    terms: [SoilTerm; 4],
    count: usize,
    rigid: f64,
    rigid_slip: Slip,
    speed: f64,
    fade: f64,
}

/// One wheel's share of the ground's action on one ground.
#[derive(Debug, Clone, Copy)]
struct Part {
    force: [f64; 2],
    torque: f64,
    sinkage: f64,
    embedded: bool,
    slip: [f64; 2],
}

impl Friction for SoilFriction {
    fn name(&self) -> &'static str {
        "soil"
    }

    fn wheel_count(&self) -> usize {
        self.wheels.len()
    }

    fn tyre_description(&self) -> String {
        let mut names: Vec<&str> = self.soils.iter().map(|s| s.name.as_str()).collect();
        if self.layout.ground.is_none() {
            let mut tyres: Vec<&str> = self.wheels.iter().map(|w| w.tyre.name()).collect();
            tyres.dedup();
            names.push("rigid");
            names.extend(tyres);
        }
        names.join("+")
    }

    fn reads(&self) -> FrictionReads {
        // The wheel-spin balance reads the drive torques, and only their sum (`Spin`).
        let with_spin = self.params.load_balance == LoadBalance::WithWheelSpin;
        FrictionReads { motor_current: with_spin, drive_torque_sum_only: with_spin, position: self.reads_position }
    }

    fn evaluate(
        &self,
        input: &FrictionInput<'_>,
        _state: &[f64],
        _state_derivative: &mut [f64],
        out: &mut FrictionOutput,
    ) {
        let n = self.wheels.len();
        for (k, (contact, &omega)) in out.wheels.iter_mut().zip(input.wheel_speed).take(n).enumerate() {
            *contact = wheel_velocities(input, &self.wheels[k].geometry, omega);
        }
        let weight = input.supported_weight;
        let spin = Spin::of(self.params.load_balance, input, self.distribution.cog_height());
        let FrictionOutput { wheels: contacts, workspace: loads, .. } = out;
        let tolerance = self.params.load_tolerance * weight.abs();
        let max = self.params.max_load_iterations;
        // The wheels' grounds, prepared in scratch space kept for the purpose (sized when the
        // model was built); should another thread hold it, in space of this call's own.
        let mut guard = self.scratch.try_lock();
        let mut own;
        let prepared: &mut [Prepared] = match guard.as_deref_mut() {
            Ok(scratch) => scratch,
            Err(_) => {
                own = vec![Prepared::default(); n];
                &mut own
            }
        };
        for (k, slot) in prepared.iter_mut().enumerate().take(n) {
            self.prepare(k, &contacts[k], input, slot);
        }
        let (status, iterations, converged) = load_transfer::solve_warm(weight, tolerance, max, &self.warm, |sums| {
            self.load_map(input, sums, &mut contacts[..n], &mut loads[..n], &spin, |k, load| {
                self.part(k, load, &mut prepared[k])
            })
        });
        let (mut force_x, mut force_y, mut moment_z) = (0.0, 0.0, 0.0);
        for (contact, wheel) in contacts.iter_mut().zip(&self.wheels) {
            let g = &wheel.geometry;
            force_x += contact.force_x;
            force_y += contact.force_y;
            let per_load = if contact.load > 0.0 { 1.0 / contact.load } else { 0.0 };
            contact.mu_x = contact.force_x * per_load;
            contact.mu_y = -contact.force_y * per_load;
            contact.aligning_moment = 0.0;
            // Equations (17) to (19).
            moment_z += -contact.force_x * g.y + contact.force_y * g.x;
        }
        out.force_x = force_x;
        out.force_y = force_y;
        out.moment_z = moment_z;
        out.lift_off = status.lift_off;
        out.load_iterations = iterations;
        out.load_converged = converged;
    }
}
