//! The integration loop allocates nothing: counted by `allocation-counter`'s global
//! allocator (which counts the calling thread's allocations and forwards every call).

use crate::common;
use common::*;
use rover_sim::{IntegratorConfig, RosenbrockSettings, Tolerances};

#[test]
fn stepping_and_observing_allocate_nothing() {
    // Every work vector is sized when a run starts; after that a control period (set voltages,
    // integrate, observe) must not touch the heap, for every integrator and friction model.
    // First, the counter must see an allocation, or the test could not fail.
    let probe = allocation_counter::measure(|| drop(std::hint::black_box(vec![1u8; 64])));
    assert!(probe.count_total > 0, "the counting allocator is not active");
    let tolerances = Tolerances { rtol: 1e-5, atol: 1e-7, ..Tolerances::default() };
    let integrators = [
        IntegratorConfig::Rk4 { substeps: 2 },
        IntegratorConfig::Dopri5(tolerances),
        IntegratorConfig::Rosenbrock23(RosenbrockSettings::new(tolerances, 1)),
        IntegratorConfig::Rosenbrock23(RosenbrockSettings::new(tolerances, 20)),
        IntegratorConfig::Ros2(RosenbrockSettings::new(tolerances, 20)),
        IntegratorConfig::Rosenbrock23(RosenbrockSettings::new(Tolerances { max_step: 0.5, ..tolerances }, 20)),
    ];
    for integrator in integrators {
        for model in ["slip", "torque", "soil"] {
            let friction = match model {
                "slip" => slip_friction(&layout()),
                "torque" => torque_friction(&layout()),
                _ => soil_friction(&layout()),
            };
            let mut sim = simulation(rover(friction, None), integrator);
            // Warm-up sizes the integrator's work vectors.
            sim.set_voltages(&[6.0; 4]).unwrap();
            sim.step().unwrap();
            let counted = allocation_counter::measure(|| {
                for k in 0..300 {
                    let v = if k < 150 { [8.0, 8.0, 4.0, 4.0] } else { [-3.0; 4] };
                    sim.set_voltages(&v).unwrap();
                    // Open loop: steps may run on to the next change, samples interpolated.
                    sim.hold_inputs_until(if k < 150 { 1.5 } else { 3.0 });
                    sim.step().unwrap();
                    let snapshot = sim.snapshot().unwrap();
                    assert!(snapshot.t > 0.0);
                }
            })
            .count_total;
            assert_eq!(counted, 0, "{integrator:?}, {model} model: {counted} allocations in 300 control periods");
        }
    }
}
