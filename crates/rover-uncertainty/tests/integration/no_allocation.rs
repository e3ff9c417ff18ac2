//! `Design::unit_point` allocates nothing, for every sampling: a study computes millions of
//! points, and the Sobol direction numbers are read once, when the design is made. Counted
//! with a global allocator wrapper, as in rover-sim's test of its integration loop.
#![allow(unsafe_code)] // A GlobalAlloc implementation is unsafe by definition; it only counts and forwards.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use rover_uncertainty::{Design, Sampling};

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

struct Counting;

// SAFETY: every call is forwarded unchanged to the system allocator; the counter is a
// const-initialised thread-local Cell, whose access never allocates.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

#[test]
fn unit_points_allocate_nothing() {
    // The counter must see an allocation, or the test could not fail.
    let before = allocations();
    let probe = std::hint::black_box(vec![1u8; 64]);
    assert!(allocations() > before && probe.len() == 64, "the counting allocator is not active");
    for sampling in [Sampling::Random, Sampling::LatinHypercube, Sampling::Sobol] {
        let design = Design::new(sampling, 17, 1000, 40).unwrap();
        let mut x = [0.0; 40];
        let before = allocations();
        for run in (0..design.runs()).step_by(7) {
            design.unit_point(run, &mut x);
        }
        assert_eq!(allocations(), before, "{sampling:?}");
        assert!(x.iter().all(|&c| c > 0.0 && c < 1.0));
    }
}
