//! Zero heap allocations after set-up: a counting global allocator (this file is its own
//! test binary, with a single test so no other test allocates meanwhile; the count is
//! per thread anyway) around warm IK solves along a walking step, J_xi + drift
//! evaluations, the qd / qdd maps and the condition estimate, with both solvers.

mod common;

use egait_kinematics::{
    IkOptions, LinearSolver, TaskData, inverse_kinematics, joint_accelerations, joint_velocities,
    solve_task_jacobian, task_coordinates, task_drift, task_jacobian, task_jacobian_condition,
    task_jacobian_matrix,
};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn bump() {
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        bump();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        bump();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        bump();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

/// Heap allocations made by `f` on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

#[test]
fn nothing_allocates_after_set_up() {
    // The counter works: a Vec allocates once.
    assert_eq!(allocations(|| drop(std::hint::black_box(vec![1.0_f64; 31]))), 1);

    let task = common::romeo("l_sole", "r_sole");
    let step = common::walking_step(&task);
    let n = task.n();
    let options = IkOptions::default();
    for solver in [LinearSolver::Block, LinearSolver::Dense] {
        let mut data = TaskData::with_solver(&task, solver);
        let mut q = step.q[0].clone();
        let (mut qd, mut qdd) = (vec![0.3; n], vec![0.0; n]);
        let xi_dot = vec![0.1; n];
        let xi_ddot = vec![-0.2; n];
        // Warm-up solve (sets the warm start), then every further sample must not allocate.
        let _ = inverse_kinematics(&task, &mut data, &step.xi_d[1], &mut q, &options).unwrap();
        let mut iterations = 0;
        let count = allocations(|| {
            for xi_d in &step.xi_d[2..] {
                let report = inverse_kinematics(&task, &mut data, xi_d, &mut q, &options).unwrap();
                iterations += report.iterations;
                // Eqs. (48), (49) at the solution.
                joint_velocities(&task, &mut data, &xi_dot, &mut qd).unwrap();
                joint_accelerations(&task, &mut data, &qd, &xi_ddot, &mut qdd).unwrap();
                solve_task_jacobian(&task, &mut data, &xi_ddot, &mut qdd).unwrap();
                std::hint::black_box(task_jacobian_condition(&task, &mut data).unwrap());
            }
        });
        assert!(iterations > step.xi_d.len(), "the solves did iterate ({iterations} iterations)");
        assert_eq!(
            count,
            0,
            "{solver:?}: {count} allocations in {} warm IK solves and maps",
            step.xi_d.len() - 2
        );

        let count = allocations(|| {
            for q in &step.q {
                task_jacobian(&task, &mut data, q).unwrap();
                std::hint::black_box(task_drift(&task, &mut data, q, &qd));
                std::hint::black_box(task_coordinates(&task, &mut data, q));
                std::hint::black_box(task_jacobian_matrix(&task, &mut data).unwrap());
            }
        });
        assert_eq!(count, 0, "{solver:?}: {count} allocations in J_xi + drift evaluations");

        // A cold solve with damped steps and line-search cuts does not allocate either.
        let mut q = vec![0.0; n];
        let count = allocations(|| {
            let report = inverse_kinematics(&task, &mut data, &step.xi_d[0], &mut q, &options).unwrap();
            assert!(report.damped_steps > 0);
        });
        assert_eq!(count, 0, "{solver:?}: {count} allocations in a cold solve");
    }
}
