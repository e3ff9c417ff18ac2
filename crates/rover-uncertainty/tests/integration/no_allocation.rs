//! `Design::unit_point` allocates nothing, for every sampling: a study computes millions of
//! points, and the Sobol direction numbers are read once, when the design is made. Counted
//! by `allocation-counter`'s global allocator, as in rover-sim's test of its integration loop.

use rover_uncertainty::{Design, Sampling};

#[test]
fn unit_points_allocate_nothing() {
    // The counter must see an allocation, or the test could not fail.
    let probe = allocation_counter::measure(|| drop(std::hint::black_box(vec![1u8; 64])));
    assert!(probe.count_total > 0, "the counting allocator is not active");
    for sampling in [Sampling::Random, Sampling::LatinHypercube, Sampling::Sobol] {
        let design = Design::new(sampling, 17, 1000, 40).unwrap();
        let mut x = [0.0; 40];
        let counted = allocation_counter::measure(|| {
            for run in (0..design.runs()).step_by(7) {
                design.unit_point(run, &mut x);
            }
        });
        assert_eq!(counted.count_total, 0, "{sampling:?}");
        assert!(x.iter().all(|&c| c > 0.0 && c < 1.0));
    }
}
