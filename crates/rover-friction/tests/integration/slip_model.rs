//! Physics of the paper's slip friction model (section III): symmetry,
//! dissipation, friction limits, the weight-transfer loop and the body wrench.

use std::sync::Arc;

use approx::{assert_abs_diff_eq, assert_relative_eq};
use proptest::prelude::*;
use rover_friction::{
    CasterOffset, CombinedSlip, Friction, FrictionInput, FrictionOutput, LoadBalance, LoadModel, PaperPacejka,
    PaperPacejkaParams, SlipFriction, SlipModelParams, SlipWheel, TyreConditions, TyreModel, WeightDistribution,
    WheelGeometry,
};

pub(crate) const RADIUS: f64 = 0.0635;
/// Weight of the reference rover, 2.148 kg x 9.81 m/s^2.
pub(crate) const W: f64 = 21.0719;
/// Paper order: 1 front-left, 2 rear-left, 3 front-right, 4 rear-right (y to the right).
pub(crate) const GEOMETRY: [WheelGeometry; 4] = [
    WheelGeometry { x: 0.10, y: -0.1245, radius: RADIUS },
    WheelGeometry { x: -0.10, y: -0.1245, radius: RADIUS },
    WheelGeometry { x: 0.10, y: 0.1245, radius: RADIUS },
    WheelGeometry { x: -0.10, y: 0.1245, radius: RADIUS },
];
/// The wheel each wheel becomes under the left-right mirror.
const MIRROR: [usize; 4] = [2, 3, 0, 1];

fn tyre() -> PaperPacejka {
    PaperPacejka::new(PaperPacejkaParams::default()).unwrap()
}

fn model_with(params: SlipModelParams) -> SlipFriction {
    let wheels = GEOMETRY.map(|geometry| SlipWheel { geometry, tyre: Arc::new(tyre()) });
    SlipFriction::new(wheels.into(), params).unwrap()
}

fn model() -> SlipFriction {
    model_with(SlipModelParams::default())
}

/// Body velocities and wheel speeds of one evaluation.
#[derive(Debug, Clone, Copy)]
struct State {
    u: f64,
    v: f64,
    r: f64,
    omega: [f64; 4],
    weight: f64,
}

impl State {
    fn mirrored(&self) -> Self {
        Self { u: self.u, v: -self.v, r: -self.r, omega: MIRROR.map(|j| self.omega[j]), weight: self.weight }
    }
}

fn evaluate(model: &SlipFriction, s: &State) -> FrictionOutput {
    evaluate_spinning(model, s, &[], 0.0)
}

/// Driving states from near standstill (inside the velocity floor) up to the
/// rover's top speed and beyond, including spinning, locked and counter-rotating wheels.
fn state() -> impl Strategy<Value = State> {
    (
        -1.5..1.5f64,
        -0.5..0.5f64,
        -3.0..3.0f64,
        proptest::array::uniform4(-30.0..30.0f64),
        5.0..30.0f64,
        prop_oneof![Just(1.0), Just(1e-2), Just(1e-3)],
    )
        .prop_map(|(u, v, r, omega, weight, scale)| State {
            u: u * scale,
            v: v * scale,
            r: r * scale,
            omega: omega.map(|w| w * scale),
            weight,
        })
}

/// Skid-steer driving as a controller commands it: one speed per side.
fn skid_steer_state() -> impl Strategy<Value = State> {
    (-1.5..1.5f64, -0.3..0.3f64, -3.0..3.0f64, -25.0..25.0f64, -25.0..25.0f64, 5.0..30.0f64)
        .prop_map(|(u, v, r, left, right, weight)| State { u, v, r, omega: [left, left, right, right], weight })
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-9 * (scale + a.abs().max(b.abs()))
}

#[test]
fn standstill_has_exactly_zero_forces() {
    // A rover at rest with its wheels at rest has no relative motion at any
    // contact, so friction is exactly zero: there is no spurious creep force
    // for the integrator to act on, and the loads are the static quarter loads.
    let out = evaluate(&model(), &State { u: 0.0, v: 0.0, r: 0.0, omega: [0.0; 4], weight: W });
    assert_abs_diff_eq!(out.force_x, 0.0, epsilon = 0.0);
    assert_abs_diff_eq!(out.force_y, 0.0, epsilon = 0.0);
    assert_abs_diff_eq!(out.moment_z, 0.0, epsilon = 0.0);
    for contact in &out.wheels {
        assert_abs_diff_eq!(contact.force_x, 0.0, epsilon = 0.0);
        assert_abs_diff_eq!(contact.force_y, 0.0, epsilon = 0.0);
        assert_abs_diff_eq!(contact.aligning_moment, 0.0, epsilon = 0.0);
        assert_abs_diff_eq!(contact.load_torque, 0.0, epsilon = 0.0);
        assert_abs_diff_eq!(contact.slip_x, 0.0, epsilon = 0.0);
        assert_abs_diff_eq!(contact.slip_y, 0.0, epsilon = 0.0);
        assert_abs_diff_eq!(contact.load, W / 4.0, epsilon = 1e-14);
    }
    assert!(out.load_converged && !out.lift_off);
}

#[test]
fn faster_wheels_drive_and_slower_wheels_brake() {
    // Friction is the source of both propulsion and resistance (paper section
    // III): wheels turning faster than the ground passes push the rover forward,
    // slower ones hold it back, and the ground's torque on each wheel opposes its slip.
    let m = model();
    let u = 0.5;
    let rolling = u / RADIUS;
    let driving = evaluate(&m, &State { u, v: 0.0, r: 0.0, omega: [1.2 * rolling; 4], weight: W });
    let braking = evaluate(&m, &State { u, v: 0.0, r: 0.0, omega: [0.8 * rolling; 4], weight: W });
    let rolling_out = evaluate(&m, &State { u, v: 0.0, r: 0.0, omega: [rolling; 4], weight: W });
    assert!(driving.force_x > 0.0 && braking.force_x < 0.0);
    assert_abs_diff_eq!(rolling_out.force_x, 0.0, epsilon = 1e-12);
    for contact in &driving.wheels {
        assert!(contact.load_torque > 0.0, "the ground resists a driving wheel's rotation");
    }
    // Driving forward shifts weight to the rear axle (tyre forces below the CoG).
    assert!(driving.wheels[1].load > driving.wheels[0].load);
    assert!(braking.wheels[0].load > braking.wheels[1].load);
}

#[test]
fn skid_steer_spin_turns_right() {
    // Left wheels forward, right wheels backward: the left tyres push forward at
    // Y < 0 and the right tyres push back at Y > 0, a clockwise (seen from
    // above, z down: positive) yaw moment - the rover turns right on the spot.
    let out = evaluate(&model(), &State { u: 0.0, v: 0.0, r: 0.0, omega: [8.0, 8.0, -8.0, -8.0], weight: W });
    assert!(out.moment_z > 0.0, "moment {}", out.moment_z);
    assert_abs_diff_eq!(out.force_x, 0.0, epsilon = 1e-12);
    assert_abs_diff_eq!(out.force_y, 0.0, epsilon = 1e-12);
}

#[test]
fn turning_resists_the_yaw_rate() {
    // A rover yawing with its wheels at rest scrubs every tyre sideways and
    // lengthways: friction opposes the rotation (negative moment for r > 0).
    let out = evaluate(&model(), &State { u: 0.0, v: 0.0, r: 1.0, omega: [0.0; 4], weight: W });
    assert!(out.moment_z < 0.0, "moment {}", out.moment_z);
    // And a sideways slide is resisted.
    let slide = evaluate(&model(), &State { u: 0.3, v: 0.1, r: 0.0, omega: [0.3 / RADIUS; 4], weight: W });
    assert!(slide.force_y < 0.0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn the_currents_enter_only_through_the_drive_torques(
        s in state(), currents in proptest::array::uniform4(-5.0..5.0f64),
    ) {
        // The simulator takes the currents' Jacobian columns from the motors alone when the
        // model declares it does not read them: with the paper's balance it reads no
        // current; with the wheels' spin it reads the drive torques (which the motors make
        // from their currents) and says so. Either way the currents themselves never
        // enter: any currents give the same output, bit for bit.
        let paper = model_with(SlipModelParams { load_balance: LoadBalance::Paper, ..SlipModelParams::default() });
        prop_assert!(!paper.reads().motor_current);
        let model = model();
        prop_assert!(model.reads().motor_current);
        let with_currents = {
            let mut out = FrictionOutput::with_wheels(4);
            let input = FrictionInput {
               position: [0.0; 2],
                heading: 0.0,
                u: s.u, v: s.v, r: s.r, supported_weight: s.weight, wheel_speed: &s.omega, motor_current: &currents, drive_torque: &[], spin_momentum: 0.0,
            };
            model.evaluate(&input, &[], &mut [], &mut out);
            out
        };
        let bits = |o: &FrictionOutput| {
            let mut b = vec![o.force_x.to_bits(), o.force_y.to_bits(), o.moment_z.to_bits()];
            b.extend(o.wheels.iter().flat_map(|w| [w.load_torque.to_bits(), w.load.to_bits(), w.slip_x.to_bits()]));
            b
        };
        prop_assert_eq!(bits(&with_currents), bits(&evaluate(&model, &s)));
    }

    #[test]
    fn the_drive_torques_enter_only_through_their_sum(
        s in state(), torques in proptest::array::uniform4(-0.5..0.5f64),
    ) {
        // The model declares it reads the motors only through the drive torques' sum (the
        // wheel-spin balance's pitch moment), so the simulator differences that sum once for
        // every wheel's current: torques moved between wheels with the sum kept give the same
        // output, bit for bit; another sum moves the loads.
        let model = model();
        prop_assert!(model.reads().drive_torque_sum_only);
        let with_torques = |drive_torque: &[f64]| {
            let mut out = FrictionOutput::with_wheels(4);
            let input = FrictionInput {
                position: [0.0; 2],
                heading: 0.0,
                u: s.u, v: s.v, r: s.r, supported_weight: s.weight, wheel_speed: &s.omega,
                motor_current: &[0.0; 4], drive_torque, spin_momentum: 0.0,
            };
            model.evaluate(&input, &[], &mut [], &mut out);
            out
        };
        let bits = |o: &FrictionOutput| {
            let mut b = vec![o.force_x.to_bits(), o.force_y.to_bits(), o.moment_z.to_bits()];
            b.extend(o.wheels.iter().flat_map(|w| [w.load_torque.to_bits(), w.load.to_bits(), w.force_x.to_bits()]));
            b
        };
        let [a, b, c, d] = torques;
        let given = with_torques(&torques);
        prop_assert_eq!(bits(&given), bits(&with_torques(&[a + b, 0.0, c, d])));
        let more = with_torques(&[a + 1.0, b, c, d]);
        prop_assert!(more.wheels.iter().zip(&given.wheels).any(|(m, g)| m.load.to_bits() != g.load.to_bits()));
    }

    #[test]
    fn mirror_symmetry(s in state()) {
        // The rover and the ground are symmetric about the x-z plane: mirroring
        // the motion (v -> -v, r -> -r, left and right wheel speeds swapped) must
        // mirror the response: X unchanged, Y and N reversed, wheel by wheel.
        let m = model();
        let out = evaluate(&m, &s);
        let mirrored = evaluate(&m, &s.mirrored());
        let scale = s.weight;
        prop_assert!(close(mirrored.force_x, out.force_x, scale), "{} vs {}", mirrored.force_x, out.force_x);
        prop_assert!(close(mirrored.force_y, -out.force_y, scale), "{} vs {}", mirrored.force_y, -out.force_y);
        prop_assert!(close(mirrored.moment_z, -out.moment_z, scale), "{} vs {}", mirrored.moment_z, -out.moment_z);
        prop_assert_eq!(mirrored.lift_off, out.lift_off);
        for (i, &j) in MIRROR.iter().enumerate() {
            let (a, b) = (&mirrored.wheels[i], &out.wheels[j]);
            prop_assert!(close(a.u_wc, b.u_wc, 1.0) && close(a.v_wc, -b.v_wc, 1.0));
            prop_assert!(close(a.u_tan, b.u_tan, 1.0));
            prop_assert!(close(a.slip_x, b.slip_x, 1.0) && close(a.slip_y, -b.slip_y, 1.0));
            prop_assert!(close(a.force_x, b.force_x, scale), "wheel {i}: {} vs {}", a.force_x, b.force_x);
            prop_assert!(close(a.force_y, -b.force_y, scale), "wheel {i}: {} vs {}", a.force_y, -b.force_y);
            prop_assert!(close(a.load, b.load, scale), "wheel {i}: {} vs {}", a.load, b.load);
            prop_assert!(close(a.aligning_moment, -b.aligning_moment, scale));
            prop_assert!(close(a.load_torque, b.load_torque, scale));
        }
    }

    #[test]
    fn lateral_force_opposes_lateral_velocity(s in state()) {
        // "The lateral force always acts in opposition to the direction of the
        // lateral wheel centre velocity" (paper, end of section III-D).
        let out = evaluate(&model(), &s);
        for contact in &out.wheels {
            prop_assert!(contact.force_y * contact.v_wc <= 0.0, "{contact:?}");
            if contact.v_wc.abs() > 1e-9 && contact.load > 0.0 {
                prop_assert!(contact.force_y * contact.v_wc < 0.0, "{contact:?}");
            }
        }
    }

    #[test]
    fn friction_never_does_positive_work_on_the_slip(s in state()) {
        // Friction at the contact opposes the sliding of the tyre over the ground:
        // the slip velocity is (u_wc - u_tan, v_wc), and the power of the contact
        // force on it can only take energy out, F_x (u_wc - u_tan) + F_y v_wc <= 0.
        // The wheel's motor is the only source of energy.
        let out = evaluate(&model(), &s);
        for contact in &out.wheels {
            let power = contact.force_x * (contact.u_wc - contact.u_tan) + contact.force_y * contact.v_wc;
            prop_assert!(power <= 1e-15 * s.weight, "power {power}: {contact:?}");
        }
    }

    #[test]
    fn friction_is_bounded_by_the_friction_circle(s in state()) {
        // Coulomb's limit: a tyre cannot transmit more than mu_max times its
        // load, whatever the combination of longitudinal and lateral slip.
        let out = evaluate(&model(), &s);
        let peak = tyre().peak(&TyreConditions::REFERENCE);
        for contact in &out.wheels {
            prop_assert!(contact.load >= 0.0);
            let resultant = contact.force_x.hypot(contact.force_y);
            prop_assert!(resultant <= peak * contact.load * (1.0 + 1e-12) + 1e-15, "{contact:?}");
            prop_assert!(contact.force_x.is_finite() && contact.force_y.is_finite());
        }
    }

    #[test]
    fn forces_follow_equation_14(s in state()) {
        // Equation (14): F_XT = mu(S_res) F_ZT S_x / S_res and
        // F_YT = -k_y mu(S_res) F_ZT S_y / S_res (sign: against v_wc), recomputed
        // here from each wheel's reported slip and load.
        let params = SlipModelParams::default();
        let out = evaluate(&model(), &s);
        let tyre = tyre();
        for contact in &out.wheels {
            let resultant = contact.slip_x.hypot(contact.slip_y);
            if resultant <= 1e-6 {
                continue;
            }
            let mu = tyre.mu(resultant, &TyreConditions { load: contact.load, speed: 0.0 });
            let fx = mu * contact.load * contact.slip_x / resultant;
            let fy = -params.k_y * mu * contact.load * contact.slip_y / resultant;
            prop_assert!(close(contact.force_x, fx, s.weight), "{} vs {fx}", contact.force_x);
            prop_assert!(close(contact.force_y, fy, s.weight), "{} vs {fy}", contact.force_y);
        }
    }

    #[test]
    fn body_wrench_is_equations_15_to_19(s in state()) {
        // The body force is the sum of the tyre forces (15); the yaw moment is
        // M_surge + M_sway + M_yaw = sum(-F_XT Y + F_YT X + M_ZT) (16)-(19); the
        // ground's torque on each wheel is r_W F_XT.
        let out = evaluate(&model(), &s);
        let (mut fx, mut fy, mut mz) = (0.0, 0.0, 0.0);
        for (contact, wheel) in out.wheels.iter().zip(GEOMETRY) {
            fx += contact.force_x;
            fy += contact.force_y;
            mz += -contact.force_x * wheel.y + contact.force_y * wheel.x + contact.aligning_moment;
            prop_assert!(close(contact.load_torque, RADIUS * contact.force_x, 1e-3));
        }
        prop_assert!(close(out.force_x, fx, s.weight));
        prop_assert!(close(out.force_y, fy, s.weight));
        prop_assert!(close(out.moment_z, mz, s.weight), "{} vs {mz}", out.moment_z);
    }

    #[test]
    fn aligning_torque_turns_the_wheel_towards_its_velocity(s in state()) {
        // The lateral force acts a caster offset behind the contact centre
        // (behind relative to the travel), so the aligning torque turns each wheel
        // towards its own velocity: its sign is that of u_wc v_wc.
        let out = evaluate(&model(), &s);
        for contact in &out.wheels {
            prop_assert!(contact.aligning_moment * contact.u_wc * contact.v_wc >= 0.0, "{contact:?}");
        }
    }

    #[test]
    fn weight_transfer_loop_converges_to_its_fixed_point(s in skid_steer_state(), compliant: bool) {
        // The loads depend on the tyre forces and the tyre forces on the loads
        // (moment balance of equation 5 written with the forces). For skid-steer
        // driving the loop must converge, and the loads must then be the
        // distribution of the forces they produce, with the whole weight carried.
        let load_model = if compliant { LoadModel::Compliant } else { LoadModel::Product };
        let params = SlipModelParams { load_model, ..SlipModelParams::default() };
        let out = evaluate(&model_with(params), &s);
        prop_assert!(out.load_converged, "{} iterations", out.load_iterations);
        // With mu_max = 1, h = 0.09 m and a 0.2 m wheelbase the product form never
        // lifts a wheel; the linear (compliant) form may unload a diagonal corner
        // under combined driving and side force, and then the clamped loads must
        // still be the fixed point.
        if !compliant {
            prop_assert!(!out.lift_off);
        }
        let distribution = WeightDistribution::new(load_model, &GEOMETRY, params.cog_height).unwrap();
        let mut loads = [0.0; 4];
        distribution.distribute(s.weight, out.force_x, out.force_y, &mut loads);
        for (contact, load) in out.wheels.iter().zip(loads) {
            prop_assert!((contact.load - load).abs() <= 1e-9 * s.weight, "{} vs {load}", contact.load);
        }
        let total: f64 = out.wheels.iter().map(|c| c.load).sum();
        prop_assert!((total - s.weight).abs() <= 1e-12 * s.weight);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn weight_transfer_loop_converges_for_any_wheel_speeds(s in state()) {
        // With arbitrary per-wheel speeds (front and rear wheels slipping in opposite
        // directions) a plain fixed-point pass shrinks the load error only by about
        // h/L (a_rear - a_front), up to 0.9 per pass. The Newton solve must reach the
        // fixed point within the default evaluation budget.
        let params = SlipModelParams::default();
        let out = evaluate(&model_with(params), &s);
        prop_assert!(out.load_converged, "{} evaluations", out.load_iterations);
        let distribution = WeightDistribution::new(params.load_model, &GEOMETRY, params.cog_height).unwrap();
        let mut loads = [0.0; 4];
        distribution.distribute(s.weight, out.force_x, out.force_y, &mut loads);
        for (contact, load) in out.wheels.iter().zip(loads) {
            prop_assert!((contact.load - load).abs() <= 1e-9 * s.weight, "{} vs {load}", contact.load);
        }
    }
}

#[test]
fn a_tipping_load_transfer_is_reported_not_hidden() {
    // On a tall rover (h/L = 1) front wheels braking and rear wheels driving make the load
    // transfer feed itself: moving weight to the rear raises the rear's forward force by as
    // much as it moved (loop gain 1), so no quasi-static balance with all wheels down exists.
    // The rover would tip; the model cannot follow that and must say so.
    let params = SlipModelParams { cog_height: 0.2, ..SlipModelParams::default() };
    let s = State {
        u: 0.000_827_248_875_106_939_6,
        v: 0.000_367_832_615_387_937_94,
        r: 0.001_369_767_908_532_669_7,
        omega: [
            -0.003_840_878_201_127_415_3,
            0.012_551_102_578_325_478,
            -0.009_758_199_376_571_802,
            0.015_272_544_821_351_786,
        ],
        weight: 5.0,
    };
    let out = evaluate(&model_with(params), &s);
    assert!(!out.load_converged);
    // Loads stay physical all the same.
    assert!(out.wheels.iter().all(|w| w.load >= 0.0));
    assert_relative_eq!(out.wheels.iter().map(|w| w.load).sum::<f64>(), 5.0, max_relative = 1e-12);
}

#[test]
fn brush_trail_at_zero_slip_is_a_third_of_the_half_contact_length() {
    // Brush model (Pacejka 2005, chapter 3; docs/sources.md [T1]): at small slip the lateral force acts
    // a_c / 3 behind the patch centre, and not at all once the patch slides.
    let caster = CasterOffset::Brush { vertical_stiffness: 20_000.0 };
    let load = W / 4.0;
    let half_length = (RADIUS * load / 20_000.0).sqrt();
    let tyre = tyre();
    let (slope, peak) = (tyre.slope_at_zero(&TyreConditions::REFERENCE), tyre.peak(&TyreConditions::REFERENCE));
    assert_abs_diff_eq!(caster.trail(RADIUS, load, 0.0, slope, peak), half_length / 3.0, epsilon = 1e-15);
    let sliding = 3.0 * peak / slope;
    assert_abs_diff_eq!(caster.trail(RADIUS, load, sliding, slope, peak), 0.0, epsilon = 0.0);
    // The trail shrinks as the slip grows.
    assert!(caster.trail(RADIUS, load, 0.5 * sliding, slope, peak) < half_length / 3.0);
    assert_abs_diff_eq!(caster.trail(RADIUS, 0.0, 0.0, slope, peak), 0.0, epsilon = 0.0);
    assert_abs_diff_eq!(CasterOffset::None.trail(RADIUS, load, 0.1, slope, peak), 0.0, epsilon = 0.0);
}

#[test]
fn invalid_slip_model_parameters_are_named() {
    // An attenuation k_y outside (0, 1] would make lateral grip exceed the
    // friction circle or vanish; the loop needs a tolerance and an iteration.
    let cases: [(SlipModelParams, &str); 5] = [
        (SlipModelParams { k_y: 0.0, ..SlipModelParams::default() }, "k_y"),
        (SlipModelParams { k_y: 1.5, ..SlipModelParams::default() }, "k_y"),
        (SlipModelParams { cog_height: -0.1, ..SlipModelParams::default() }, "cog_height"),
        (SlipModelParams { load_tolerance: 0.0, ..SlipModelParams::default() }, "load_tolerance"),
        (SlipModelParams { max_load_iterations: 0, ..SlipModelParams::default() }, "max_load_iterations"),
    ];
    for (params, field) in cases {
        let error = params.validate().unwrap_err();
        assert!(error.to_string().contains(field), "{error}");
        let wheels = GEOMETRY.map(|geometry| SlipWheel { geometry, tyre: Arc::new(tyre()) });
        assert!(SlipFriction::new(wheels.into(), params).is_err());
    }
    let caster = SlipModelParams { caster: CasterOffset::Constant { trail: -0.01 }, ..SlipModelParams::default() };
    assert!(caster.validate().unwrap_err().to_string().contains("caster.trail"));
}

/// The paper's Pacejka, declared load-dependent: the slip model then solves the weight
/// transfer by its general Newton iteration, one tyre pass per evaluation of the map.
#[derive(Debug)]
pub(crate) struct DeclaredLoadDependent(pub(crate) PaperPacejka);

impl TyreModel for DeclaredLoadDependent {
    fn name(&self) -> &'static str {
        "pacejka-paper, declared load-dependent"
    }
    fn mu(&self, slip: f64, conditions: &TyreConditions) -> f64 {
        self.0.mu(slip, conditions)
    }
    fn peak(&self, conditions: &TyreConditions) -> f64 {
        self.0.peak(conditions)
    }
    fn slope_at_zero(&self, conditions: &TyreConditions) -> f64 {
        self.0.slope_at_zero(conditions)
    }
    fn parameters(&self) -> Vec<(&'static str, f64)> {
        self.0.parameters()
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn closed_form_weight_transfer_is_the_newton_solution(s in state(), compliant: bool) {
        // With load-free tyres the balance is solved in closed form (two bilinear equations)
        // and confirmed by one pass of the map; it must be the solution the general
        // iteration finds, and it must be the path taken whenever no wheel lifts off.
        let load_model = if compliant { LoadModel::Compliant } else { LoadModel::Product };
        let params = SlipModelParams { load_model, ..SlipModelParams::default() };
        let fast = evaluate(&model_with(params), &s);
        let wheels = GEOMETRY.map(|geometry| SlipWheel { geometry, tyre: Arc::new(DeclaredLoadDependent(tyre())) });
        let general = evaluate(&SlipFriction::new(wheels.into(), params).unwrap(), &s);
        prop_assert!(fast.load_converged && general.load_converged);
        if !fast.lift_off {
            prop_assert_eq!(fast.load_iterations, 1);
        }
        for (a, b) in fast.wheels.iter().zip(&general.wheels) {
            prop_assert!((a.load - b.load).abs() <= 1e-9 * s.weight, "{} vs {}", a.load, b.load);
            prop_assert!((a.force_x - b.force_x).abs() <= 1e-9 * s.weight);
            prop_assert!((a.force_y - b.force_y).abs() <= 1e-9 * s.weight);
        }
        prop_assert!((fast.moment_z - general.moment_z).abs() <= 1e-9 * s.weight);
    }
}

/// The slip model's loads and forces with the given drive torques and spin momentum (none
/// and 0: a model evaluated without actuators), its tyre states at zero.
fn evaluate_spinning(model: &SlipFriction, s: &State, drive_torque: &[f64], spin_momentum: f64) -> FrictionOutput {
    let mut out = FrictionOutput::with_wheels(model.wheel_count());
    // The instantaneous slip: dynamic tyres need their states (at rest here), the elastic
    // patch is not read without them (tested in `standstill.rs`).
    let dynamic = model.wheels().iter().any(|w| w.tyre.as_dynamic().is_some());
    let state = vec![0.0; if dynamic { model.state_len() } else { 0 }];
    let mut derivative = vec![0.0; state.len()];
    let input = FrictionInput {
        position: [0.0; 2],
        heading: 0.0,
        u: s.u,
        v: s.v,
        r: s.r,
        supported_weight: s.weight,
        wheel_speed: &s.omega,
        motor_current: &[0.0; 4],
        drive_torque,
        spin_momentum,
    };
    model.evaluate(&input, &state, &mut derivative, &mut out);
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn the_loads_balance_the_whole_rover_with_its_spinning_wheels(
        s in skid_steer_state(),
        drive_torque in proptest::array::uniform4(-0.3..0.3f64),
        spin_momentum in -0.5..0.5f64,
    ) {
        // The terrain holds the rover's pitch and roll, so the ground's moments about the
        // CoG must equal the rate of change of the whole rover's angular momentum: the
        // wheels spin up at J domega/dt = tau - r F_x, which takes a pitch moment, and
        // yawing at r turns their momentum L = sum J omega, which takes a roll moment:
        // sum X N = -h sum F_x - sum(tau - r F_x) and sum Y N = -h sum F_y - r L.
        let params = SlipModelParams::default();
        let h = params.cog_height;
        let out = evaluate_spinning(&model_with(params), &s, &drive_torque, spin_momentum);
        prop_assume!(!out.lift_off && out.load_converged);
        let sum = |f: &dyn Fn(usize, &rover_friction::WheelContact) -> f64| {
            out.wheels.iter().enumerate().map(|(k, w)| f(k, w)).sum::<f64>()
        };
        let spin_up = drive_torque.iter().sum::<f64>() - sum(&|_, w| RADIUS * w.force_x);
        let pitch = sum(&|k, w| GEOMETRY[k].x * w.load) + h * out.force_x + spin_up;
        let roll = sum(&|k, w| GEOMETRY[k].y * w.load) + h * out.force_y + s.r * spin_momentum;
        prop_assert!(pitch.abs() <= 1e-8 * s.weight && roll.abs() <= 1e-8 * s.weight, "pitch {pitch}, roll {roll}");
        prop_assert!((sum(&|_, w| w.load) - s.weight).abs() <= 1e-9 * s.weight);

        // The paper's balance holds the chassis alone, whatever the wheels do.
        let paper = model_with(SlipModelParams { load_balance: LoadBalance::Paper, ..params });
        let out = evaluate_spinning(&paper, &s, &drive_torque, spin_momentum);
        prop_assume!(!out.lift_off && out.load_converged);
        let pitch: f64 = out.wheels.iter().zip(GEOMETRY).map(|(w, g)| g.x * w.load).sum::<f64>() + h * out.force_x;
        prop_assert!(pitch.abs() <= 1e-8 * s.weight, "paper pitch {pitch}");
    }
}

#[test]
fn spinning_the_wheels_up_lifts_the_nose() {
    // At a hard start from rest the motors' torque goes mostly into the wheels' spin; the
    // reaction on the chassis pitches it nose-up, unloading the front axle further than
    // the tyre forces alone do (and braking the wheels loads it). Here the tyres push with
    // about r mu N = 0.3 N m a wheel: 1 N m of drive spins them up, -1 N m brakes them.
    let s = State { u: 0.0, v: 0.0, r: 0.0, omega: [2.0; 4], weight: W };
    let front = |o: &FrictionOutput| o.wheels[0].load + o.wheels[2].load;
    let paper = model_with(SlipModelParams { load_balance: LoadBalance::Paper, ..SlipModelParams::default() });
    let chassis_alone = evaluate_spinning(&paper, &s, &[1.0; 4], 0.0);
    let spinning_up = evaluate_spinning(&model(), &s, &[1.0; 4], 0.0);
    let braking = evaluate_spinning(&model(), &s, &[-1.0; 4], 0.0);
    assert!(front(&spinning_up) < front(&chassis_alone) - 0.5, "{} {}", front(&spinning_up), front(&chassis_alone));
    assert!(front(&braking) > front(&chassis_alone));
    // Without actuators (no drive torques) the spin is steady: the paper's loads.
    let steady = evaluate_spinning(&model(), &s, &[], 0.0);
    assert_eq!(front(&steady).to_bits(), front(&chassis_alone).to_bits());
}

#[test]
fn a_wheel_sliding_sideways_keeps_its_sliding_friction_with_every_tyre() {
    // Stopped wheels on a rover pushed sideways at 0.3 m/s slide at full slip: each must
    // hold with at least 0.8 of its tyre's friction at full slip, mu(1), under every
    // combined-slip rule (k_y = 0.9 takes its share). The paper's slip puts such a wheel at
    // S_y = v / v_floor = 30, on the tail of the curve. Dynamic tyres (LuGre) make their
    // force from states that need time to build: they are tested through whole runs.
    let state = State { u: 0.0, v: 0.3, r: 0.0, omega: [0.0; 4], weight: W };
    for info in rover_friction::catalogue() {
        let spec = rover_friction::TyreSpec::default_for(info.name).unwrap();
        let tyre: Arc<dyn TyreModel> = Arc::from(spec.build().unwrap());
        if tyre.as_dynamic().is_some() {
            continue;
        }
        let full_slip = tyre.mu(1.0, &TyreConditions { load: W / 4.0, speed: 0.3 });
        for combined in [CombinedSlip::Resultant, CombinedSlip::FrictionEllipse, CombinedSlip::Model] {
            let wheels = GEOMETRY.map(|geometry| SlipWheel { geometry, tyre: Arc::clone(&tyre) });
            let params = SlipModelParams { combined, ..SlipModelParams::default() };
            let out = evaluate(&SlipFriction::new(wheels.into(), params).unwrap(), &state);
            let held = -out.force_y / state.weight;
            assert!(held >= 0.8 * full_slip, "{} {combined:?}: {held} of mu(1) = {full_slip}", info.name);
            assert!(out.force_x.abs() < 1e-9 * state.weight, "{} {combined:?}: no longitudinal force", info.name);
        }
    }
}
