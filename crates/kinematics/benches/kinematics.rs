//! Criterion benchmarks on ROMEO (left stance): a warm-started IK solve for the next sample
//! 1 ms further along a walking step (`common::walking_step`; also with the dense solver,
//! without the condition estimate, and along a harder motion with all 31 joints moving),
//! one J_xi + drift evaluation, xi alone, and the qd / qdd maps. Run: `cargo bench -p egait-kinematics -- --warm-up-time 1 --measurement-time 3`.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use egait_kinematics::{
    IkOptions, LinearSolver, TaskData, TaskModel, inverse_kinematics, joint_accelerations, joint_velocities,
    task_coordinates, task_drift, task_jacobian,
};
use std::hint::black_box;

/// Walks the samples back and forth, so that consecutive solves are always 1 ms apart and
/// each starts from the previous solution (as the essential model's integrator does).
struct PingPong {
    k: usize,
    forward: bool,
    len: usize,
}

impl PingPong {
    fn next(&mut self) -> usize {
        if self.forward && self.k + 1 == self.len {
            self.forward = false;
        } else if !self.forward && self.k == 0 {
            self.forward = true;
        }
        self.k = if self.forward { self.k + 1 } else { self.k - 1 };
        self.k
    }
}

fn ik_warm(
    c: &mut Criterion,
    task: &TaskModel,
    step: &common::WalkingStep,
    oscillation: &common::WalkingStep,
) {
    let mut group = c.benchmark_group("ik_warm");
    for (id, motion, solver, options) in [
        ("romeo", step, LinearSolver::Block, IkOptions::default()),
        (
            "romeo_no_condition",
            step,
            LinearSolver::Block,
            IkOptions { estimate_condition: false, ..IkOptions::default() },
        ),
        ("romeo_dense", step, LinearSolver::Dense, IkOptions::default()),
        ("romeo_all_joints_moving", oscillation, LinearSolver::Block, IkOptions::default()),
    ] {
        let mut data = TaskData::with_solver(task, solver);
        let mut q = motion.q[0].clone();
        let mut walk = PingPong { k: 0, forward: true, len: motion.xi_d.len() };
        group.bench_function(id, |b| {
            b.iter(|| {
                let k = walk.next();
                let report =
                    inverse_kinematics(task, &mut data, black_box(&motion.xi_d[k]), &mut q, &options);
                black_box(report.expect("the motion is reachable"))
            })
        });
    }
    group.finish();
}

fn evaluations(c: &mut Criterion, task: &TaskModel, step: &common::WalkingStep) {
    let n = task.n();
    // Joint velocities along the step, by differences of the solutions.
    let qd: Vec<Vec<f64>> = (0..step.q.len())
        .map(|k| {
            let (a, b) = (k.saturating_sub(1), (k + 1).min(step.q.len() - 1));
            (0..n).map(|i| (step.q[b][i] - step.q[a][i]) / ((b - a) as f64 * common::DT)).collect()
        })
        .collect();
    let mut data = TaskData::new(task);
    let mut k = 0;
    c.bench_function("task_jacobian_drift/romeo", |b| {
        b.iter(|| {
            k = (k + 1) % step.q.len();
            task_jacobian(task, &mut data, black_box(&step.q[k])).unwrap();
            black_box(task_drift(task, &mut data, &step.q[k], &qd[k]));
        })
    });
    c.bench_function("task_coordinates/romeo", |b| {
        b.iter(|| {
            k = (k + 1) % step.q.len();
            black_box(task_coordinates(task, &mut data, black_box(&step.q[k])));
        })
    });
    let xi_dot = vec![0.1; n];
    let xi_ddot = vec![-0.2; n];
    let (mut out_qd, mut out_qdd) = (vec![0.0; n], vec![0.0; n]);
    task_jacobian(task, &mut data, &step.q[10]).unwrap();
    c.bench_function("joint_velocities/romeo", |b| {
        b.iter(|| joint_velocities(task, &mut data, black_box(&xi_dot), &mut out_qd).unwrap())
    });
    c.bench_function("joint_accelerations/romeo", |b| {
        b.iter(|| {
            joint_accelerations(task, &mut data, black_box(&qd[10]), black_box(&xi_ddot), &mut out_qdd)
                .unwrap()
        })
    });
}

fn benches(c: &mut Criterion) {
    let task = common::romeo("l_sole", "r_sole");
    let step = common::walking_step(&task);
    let oscillation = common::joint_oscillation(&task);
    ik_warm(c, &task, &step, &oscillation);
    evaluations(c, &task, &step);
}

criterion_group!(kinematics, benches);
criterion_main!(kinematics);
