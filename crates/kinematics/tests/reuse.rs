//! What one evaluation leaves in `TaskData` is reused by the next only when it belongs to the
//! configuration asked for: the drift takes the poses of the Jacobian's configuration, a
//! warm-started solve the xi of its start. After anything that moved them elsewhere, the
//! results are exactly those of a workspace where nothing did.

mod common;

use common::{romeo, walking_posture};
use egait_kinematics::{
    COM_X, IkOptions, SWING_Z, TaskData, TaskModel, inverse_kinematics, joint_accelerations,
    task_coordinates, task_jacobian,
};
use egait_rbd::forward_kinematics;

fn postures(task: &TaskModel) -> (Vec<f64>, Vec<f64>) {
    let n = task.n();
    let u: Vec<f64> = (0..n).map(|i| (0.7 * i as f64).sin()).collect();
    let w: Vec<f64> = (0..n).map(|i| (1.3 * i as f64 + 0.4).cos()).collect();
    (walking_posture(task.model(), [0.5, 0.6], &u), walking_posture(task.model(), [0.7, 0.4], &w))
}

/// `joint_accelerations` at `q`'s Jacobian, after `meddle` has run on the workspace.
fn accelerations_after(task: &TaskModel, q: &[f64], meddle: impl Fn(&mut TaskData)) -> Vec<f64> {
    let n = task.n();
    let mut data = TaskData::new(task);
    task_jacobian(task, &mut data, q).unwrap();
    meddle(&mut data);
    let qd: Vec<f64> = (0..n).map(|i| 0.5 * (0.9 * i as f64).sin()).collect();
    let xi_ddot: Vec<f64> = (0..n).map(|i| 0.3 * (0.4 * i as f64).cos()).collect();
    let mut qdd = vec![0.0; n];
    joint_accelerations(task, &mut data, &qd, &xi_ddot, &mut qdd).unwrap();
    qdd
}

#[test]
fn the_drift_is_at_the_jacobian_s_configuration_whatever_moved_the_poses() {
    let task = romeo("l_sole", "r_sole");
    let (q, other) = postures(&task);
    let untouched = accelerations_after(&task, &q, |_| {});
    let after_coordinates = accelerations_after(&task, &q, |data| {
        task_coordinates(&task, data, &other);
    });
    let after_own_pass = accelerations_after(&task, &q, |data| {
        forward_kinematics(task.model(), data.rbd_mut(), &other);
    });
    assert_eq!(after_coordinates, untouched);
    assert_eq!(after_own_pass, untouched);
    // The workspaces did hold poses elsewhere: the drift there is another.
    let elsewhere = accelerations_after(&task, &other, |_| {});
    assert_ne!(elsewhere, untouched);
}

#[test]
fn a_warm_start_reads_xi_only_where_it_was_evaluated() {
    let task = romeo("l_sole", "r_sole");
    let (q0, other) = postures(&task);
    let options = IkOptions::default();
    let solve_twice = |meddle: &dyn Fn(&mut TaskData)| {
        let mut data = TaskData::new(&task);
        let mut q = q0.clone();
        let mut xi_d = task_coordinates(&task, &mut data, &q0).to_vec();
        xi_d[COM_X] += 0.01;
        let first = inverse_kinematics(&task, &mut data, &xi_d, &mut q, &options).unwrap();
        assert!(first.residual <= options.tolerance);
        meddle(&mut data);
        xi_d[SWING_Z] += 0.005;
        let report = inverse_kinematics(&task, &mut data, &xi_d, &mut q, &options).unwrap();
        (q, report.iterations)
    };
    let untouched = solve_twice(&|_| {});
    let after_coordinates = solve_twice(&|data| {
        task_coordinates(&task, data, &other);
    });
    assert_eq!(after_coordinates, untouched);
    assert!(untouched.1 > 0, "the second target needs a step");
}
