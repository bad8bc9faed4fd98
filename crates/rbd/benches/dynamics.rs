//! Criterion benchmarks of the hot algorithms on ROMEO (31 DoF), rooted (fixed) at l_sole
//! unless the id says otherwise, at a fixed, random-looking state.
//!
//! Ids: `rnea/romeo`, `rnea/romeo_free_flyer`, `crba/romeo`, `crba/romeo_free_flyer` (a
//! free-flyer at base_link, nv 37), `crba/romeo_base` (fixed at base_link, the URDF's root:
//! the tree of Pinocchio's fixed-base model), `fk_acceleration/romeo` (FK with velocities and
//! accelerations), `com_jacobian/romeo`, `frame_jacobian/romeo` (FK then the 6 x 31 Jacobian of
//! r_gripper).
//!
//! Run: `cargo bench -p egait-rbd -- --warm-up-time 1 --measurement-time 3`. Pinocchio on the
//! same trees, side by side: `bash crates/rbd/benches/pinocchio/run.sh` (README, "Speed").

use criterion::{Criterion, criterion_group, criterion_main};
use egait_rbd::{
    Data, Model, Motion, Rooting, Se3, Vec3, com_jacobian, crba, forward_kinematics,
    forward_kinematics_acceleration, frame_jacobian, rnea, robots::ROMEO_URDF, spatial::rotation,
};
use faer::Mat;
use std::hint::black_box;

/// A deterministic, random-looking state (a small LCG, so every run measures the same input).
fn state(n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = move |scale: f64| {
        x = x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        scale * (((x >> 11) as f64) / ((1u64 << 53) as f64) * 2.0 - 1.0)
    };
    let q = (0..n).map(|_| next(1.0)).collect();
    let qd = (0..n).map(|_| next(2.0)).collect();
    let qdd = (0..n).map(|_| next(5.0)).collect();
    (q, qd, qdd)
}

fn benches(c: &mut Criterion) {
    let model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("l_sole")).expect("ROMEO");
    let mut data = Data::new(&model);
    let (q, qd, qdd) = state(model.nq());

    c.benchmark_group("rnea").bench_function("romeo", |b| {
        b.iter(|| {
            black_box(rnea(&model, &mut data, black_box(&q), black_box(&qd), black_box(&qdd)));
        })
    });
    c.benchmark_group("crba").bench_function("romeo", |b| {
        b.iter(|| {
            black_box(crba(&model, &mut data, black_box(&q)));
        })
    });
    c.benchmark_group("fk_acceleration").bench_function("romeo", |b| {
        b.iter(|| {
            forward_kinematics_acceleration(
                &model,
                &mut data,
                black_box(&q),
                black_box(&qd),
                black_box(&qdd),
            );
            black_box(&data.a);
        })
    });
    c.benchmark_group("com_jacobian").bench_function("romeo", |b| {
        b.iter(|| {
            black_box(com_jacobian(&model, &mut data, black_box(&q)));
        })
    });
    let fid = model.frame_id("r_gripper").expect("r_gripper");
    let mut jac = Mat::<f64>::zeros(6, model.nv());
    c.benchmark_group("frame_jacobian").bench_function("romeo", |b| {
        b.iter(|| {
            forward_kinematics(&model, &mut data, black_box(&q));
            frame_jacobian(&model, &data, fid, jac.as_mut());
            black_box(&jac);
        })
    });

    let free = Model::from_urdf_str(ROMEO_URDF, &Rooting::free_flyer("base_link")).expect("ROMEO");
    let mut fdata = Data::new(&free);
    fdata.root.pose = Se3::new(rotation::from_rpy(0.1, -0.2, 0.3), Vec3::new(0.1, 0.2, 0.7));
    fdata.root.velocity = Motion::new(Vec3::new(0.1, 0.2, -0.3), Vec3::new(0.4, -0.1, 0.2));
    fdata.root.acceleration = Motion::new(Vec3::new(-0.5, 0.3, 0.2), Vec3::new(0.1, 0.6, -0.2));
    c.benchmark_group("rnea").bench_function("romeo_free_flyer", |b| {
        b.iter(|| {
            black_box(rnea(&free, &mut fdata, black_box(&q), black_box(&qd), black_box(&qdd)));
        })
    });
    c.benchmark_group("crba").bench_function("romeo_free_flyer", |b| {
        b.iter(|| {
            black_box(crba(&free, &mut fdata, black_box(&q)));
        })
    });
    // Fixed at the URDF's root link: the tree of Pinocchio's fixed-base model of the same URDF.
    let base = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("base_link")).expect("ROMEO");
    let mut bdata = Data::new(&base);
    c.benchmark_group("crba").bench_function("romeo_base", |b| {
        b.iter(|| {
            black_box(crba(&base, &mut bdata, black_box(&q)));
        })
    });
}

criterion_group!(dynamics, benches);
criterion_main!(dynamics);
