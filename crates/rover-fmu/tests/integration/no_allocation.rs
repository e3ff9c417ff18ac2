//! A communication step allocates nothing once the instance runs: inputs set, one step,
//! every output read (counted by `allocation-counter`'s global allocator).

use rover_scenarios::builtin;

use crate::common::{output_names, started, vr};

#[test]
fn a_communication_step_allocates_nothing() {
    // The counter must see an allocation, or the test could not fail.
    let probe = allocation_counter::measure(|| drop(std::hint::black_box(vec![1u8; 64])));
    assert!(probe.count_total > 0, "the counting allocator is not active");
    let mut instance = started(&builtin("straight-line").unwrap(), "slip");
    let outputs: Vec<u32> = output_names(instance.variables()).iter().map(|n| vr(&instance, n)).collect();
    let inputs: Vec<u32> = (1..=4).map(|k| vr(&instance, &format!("V_{k}"))).collect();
    // Warm-up: the first step and snapshot size every buffer.
    instance.do_step(0.0, 0.01).unwrap();
    let _ = instance.get_real(outputs[0]).unwrap();
    let mut sum = 0.0;
    let counted = allocation_counter::measure(|| {
        for n in 1..300_u32 {
            for &r in &inputs {
                instance.set_real(r, if n < 150 { 10.0 } else { -4.0 }).unwrap();
            }
            instance.do_step(f64::from(n) * 0.01, 0.01).unwrap();
            for &r in &outputs {
                sum += instance.get_real(r).unwrap();
            }
        }
    })
    .count_total;
    assert!(sum.is_finite());
    assert_eq!(counted, 0, "{counted} allocations in 299 communication steps");
}
