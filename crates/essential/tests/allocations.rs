//! The essential model's right-hand side allocates nothing once its data is built: a
//! counting global allocator around the evaluations of a whole step's states.

mod common;

use common::*;
use egait_essential::ode::Options;
use egait_essential::{External, StepEnd, ZmpPath, essential_rhs, integrate_step};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn essential_rhs_allocates_nothing_after_set_up() {
    // One test in this binary, so no other test thread allocates while we count.
    for zmp in [ZmpPath::fixed(0.0, 0.0), case3_zmp_path()] {
        let model = case1_model(zmp);
        let mut data = model.data(&romeo_walking_guess(model.task()));
        let external = External::time();
        let options = Options::with_tolerances(1e-10, 1e-11);
        let step = integrate_step(
            &model,
            &mut data,
            &external,
            0.0,
            exchange(PAPER_CASE1_END),
            StepEnd::Time(T),
            &options,
        )
        .expect("the step integrates");
        let states: Vec<(f64, [f64; 4])> = (0..=100)
            .map(|k| k as f64 * T / 100.0)
            .map(|t| (t, step.solution.state_at(t).unwrap()))
            .collect();
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        for (t, s) in &states {
            essential_rhs(&model, &mut data, &external, *t, s).unwrap();
        }
        let allocations = ALLOCATIONS.load(Ordering::SeqCst) - before;
        assert_eq!(allocations, 0, "{allocations} allocations over {} evaluations", states.len());
    }
}
