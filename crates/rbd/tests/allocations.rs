//! The hot algorithms allocate nothing once `Data` exists (DESIGN.md: "a `Data` workspace
//! preallocated once, so hot algorithms allocate nothing").
//!
//! A counting global allocator wraps the system allocator. The count is per thread (a
//! thread-local counter, touched only while a measurement is armed), so other threads of the
//! test harness cannot disturb it; and this file holds a single #[test] anyway.

use egait_rbd::{
    Data, Force, Model, Motion, Rooting, Se3, Vec3, bias_forces, com_drift, com_jacobian, crba,
    forward_kinematics, forward_kinematics_acceleration, forward_kinematics_drift, frame_jacobian,
    momentum_rate, rnea, rnea_with_external_forces, robots::ROMEO_URDF, spatial::rotation, spatial_momentum,
};
use faer::Mat;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::hint::black_box;

struct Counting;

thread_local! {
    static ARMED: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

fn note() {
    // `try_with`: the allocator may run while thread-locals are torn down.
    let _ = ARMED.try_with(|armed| {
        if armed.get() {
            let _ = COUNT.try_with(|c| c.set(c.get() + 1));
        }
    });
}

// SAFETY: every call is forwarded to `System`; the bookkeeping does not allocate (const
// thread-locals of Cell<bool>/Cell<usize> need no lazy initialisation on the heap).
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Heap allocations made by `f` on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    COUNT.with(|c| c.set(0));
    ARMED.with(|a| a.set(true));
    f();
    ARMED.with(|a| a.set(false));
    COUNT.with(|c| c.get())
}

fn state(n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let q = (0..n).map(|i| 0.3 * ((i as f64) * 0.7).sin()).collect();
    let qd = (0..n).map(|i| 0.8 * ((i as f64) * 1.3).cos()).collect();
    let qdd = (0..n).map(|i| 2.0 * ((i as f64) * 0.4 + 1.0).sin()).collect();
    (q, qd, qdd)
}

fn check(model: &Model, label: &str) -> Vec<String> {
    let mut data = Data::new(model);
    if model.root_dofs() == 6 {
        data.root.pose = Se3::new(rotation::from_rpy(0.1, -0.2, 0.3), Vec3::new(0.1, 0.2, 0.7));
        data.root.velocity = Motion::new(Vec3::new(0.1, 0.2, -0.3), Vec3::new(0.4, -0.1, 0.2));
        data.root.acceleration = Motion::new(Vec3::new(-0.5, 0.3, 0.2), Vec3::new(0.1, 0.6, -0.2));
    }
    let (q, qd, qdd) = state(model.nq());
    let fid = model.frame_id("r_gripper").unwrap();
    let mut jac = Mat::<f64>::zeros(6, model.nv());
    let f_ext = vec![Force::new(Vec3::new(1.0, 2.0, 3.0), Vec3::new(-4.0, 5.0, 60.0)); model.n_bodies()];
    let mut failures = Vec::new();
    let d = &mut data;
    let mut measure = |name: &str, f: &mut dyn FnMut(&mut Data)| {
        f(d); // warm-up: anything lazily initialised on first use is not per-call cost
        let n = allocations(|| {
            for _ in 0..3 {
                f(d);
            }
        });
        println!("{label:<22} {name:<34} {n} allocations in 3 calls");
        if n != 0 {
            failures.push(format!("{label}: {name} allocates ({n} in 3 calls)"));
        }
    };
    measure("rnea", &mut |d| {
        black_box(rnea(model, d, &q, &qd, &qdd));
    });
    measure("rnea_with_external_forces", &mut |d| {
        black_box(rnea_with_external_forces(model, d, &q, &qd, &qdd, &f_ext));
    });
    measure("bias_forces", &mut |d| {
        black_box(bias_forces(model, d, &q, &qd));
    });
    measure("crba", &mut |d| {
        black_box(crba(model, d, &q));
    });
    measure("forward_kinematics_acceleration", &mut |d| {
        forward_kinematics_acceleration(model, d, &q, &qd, &qdd)
    });
    measure("forward_kinematics_drift", &mut |d| forward_kinematics_drift(model, d, &q, &qd));
    measure("com_jacobian", &mut |d| {
        black_box(com_jacobian(model, d, &q));
    });
    measure("com_drift", &mut |d| {
        black_box(com_drift(model, d, &q, &qd));
    });
    measure("forward_kinematics + frame_jacobian", &mut |d| {
        forward_kinematics(model, d, &q);
        frame_jacobian(model, d, fid, jac.as_mut());
    });
    measure("fk_acceleration + spatial_momentum", &mut |d| {
        forward_kinematics_acceleration(model, d, &q, &qd, &qdd);
        black_box(spatial_momentum(model, d));
    });
    measure("fk_acceleration + momentum_rate", &mut |d| {
        forward_kinematics_acceleration(model, d, &q, &qd, &qdd);
        black_box(momentum_rate(model, d));
    });
    failures
}

#[test]
fn hot_algorithms_do_not_allocate_on_romeo() {
    // The counter must see allocations, or a zero would prove nothing.
    let n = allocations(|| {
        black_box(vec![1u8; 10]);
    });
    assert_eq!(n, 1, "the counting allocator does not count");

    let mut failures = Vec::new();
    for rooting in [Rooting::fixed("l_sole"), Rooting::free_flyer("base_link"), Rooting::free_flyer("r_sole")]
    {
        let model = Model::from_urdf_str(ROMEO_URDF, &rooting).unwrap();
        let kind = if model.root_dofs() == 6 { "free-flyer" } else { "fixed" };
        let label = format!("{kind} at {}", rooting.frame);
        failures.extend(check(&model, &label));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
