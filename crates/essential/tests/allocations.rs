//! The essential model's right-hand side allocates nothing once its data is built: a
//! counting global allocator around the evaluations of a whole step's states.

mod common;

use common::*;
use egait_essential::{External, ZmpPath, essential_rhs};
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
        let states = case1_step_states(&model, &mut data, 100);
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        for (t, s) in &states {
            essential_rhs(&model, &mut data, &external, *t, s).unwrap();
        }
        let allocations = ALLOCATIONS.load(Ordering::SeqCst) - before;
        assert_eq!(allocations, 0, "{allocations} allocations over {} evaluations", states.len());
    }
}
