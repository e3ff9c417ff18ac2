//! Scenarios built from random valid parameters: a short run never panics, never reports a
//! non-finite number, and either completes or says why not.

use proptest::prelude::*;
use rover_friction::{CombinedSlip, TyreSpec};
use rover_scenarios::{Discard, FrictionKind, Scenario, TerrainConfig, builtin, run};

fn scenario() -> impl Strategy<Value = (Scenario, FrictionKind)> {
    (
        (0usize..2, 0usize..TyreSpec::MODEL_NAMES.len(), 0usize..3, proptest::bool::ANY),
        (0.5..8.0f64, 0.5..3.0f64, 1.0..8.0f64, 0.1..0.6f64, 0.002..0.02f64),
        (-25.0..25.0f64, 0.0..360.0f64, 0.02..0.15f64, 0.7..1.0f64),
    )
        .prop_map(
            |(
                (base, tyre, combined, slip),
                (mass, inertia_scale, resistance, constant, rotor),
                (slope, uphill, cog, k_y),
            )| {
                let mut s = builtin(if base == 0 { "straight-line" } else { "serpentine-2d" }).unwrap();
                s.duration = 2.0;
                s.rover.mass = mass;
                s.rover.inertia = s.rover.inertia.map(|i| i * inertia_scale);
                s.rover.cog_height = cog;
                s.rover.slip.k_y = k_y;
                s.rover.slip.combined =
                    [CombinedSlip::Resultant, CombinedSlip::FrictionEllipse, CombinedSlip::Model][combined];
                let spec = TyreSpec::default_for(TyreSpec::MODEL_NAMES[tyre]).unwrap();
                for wheel in &mut s.rover.wheels {
                    wheel.tyre = spec.into();
                    let motor = wheel.motor.as_dc_mut().unwrap();
                    motor.resistance = resistance;
                    motor.torque_constant = constant;
                    motor.back_emf_constant = constant;
                    motor.inertia = rotor;
                }
                s.environment.terrain = TerrainConfig::InclinedPlane { slope_deg: slope, uphill_deg: uphill };
                (s, if slip { FrictionKind::Slip } else { FrictionKind::Torque })
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn random_valid_scenarios_run_cleanly((scenario, kind) in scenario()) {
        // Any valid input must give a result a user can trust or an explanation, never a
        // crash or a NaN presented as data.
        let s = run(&scenario, kind, &mut Discard).unwrap();
        let numbers = [s.sim_time_s, s.max_sideslip_deg, s.max_cross_track_m, s.mean_slip_turning, s.mean_slip_straight,
            s.supply_energy_j, s.final_state.x, s.final_state.y, s.final_state.psi, s.final_state.u, s.final_state.v];
        prop_assert!(numbers.iter().all(|v| v.is_finite()), "{s:?}");
        prop_assert!(s.completed || s.failure.is_some(), "{s:?}");
        prop_assert!(s.sim_time_s <= scenario.duration + 1e-9);
    }
}
