//! Property tests on ROMEO: IK inverts xi, the analytic Jacobian and drift match finite
//! differences, the joint maps invert the task motion, the convergence radius holds, and
//! the left- and right-stance rootings agree with each other and with rbd's FK.
//!
//! Configurations are random walking postures (`common::walking_posture`: knees 0.3-0.8
//! rad, trunk near upright, upper body in the middle half of its ranges). The runs are
//! deterministic (fixed proptest seed) so that the worst errors printed with `--nocapture`
//! are reproducible; a failure is shrunk as usual.

mod common;

use common::{romeo, walking_posture};
// A deterministic runner: the same cases on every run.
use egait_kinematics::{
    FIRST_JOINT, IkOptions, LinearSolver, N_TASK, SWING_ROLL, TaskData, TaskModel, inverse_kinematics,
    joint_accelerations, joint_velocities, task_coordinates, task_drift, task_jacobian,
    task_jacobian_condition, task_jacobian_matrix, wrap_angle,
};
use egait_rbd::spatial::rotation::from_rpy;
use egait_rbd::{Data, Mat3, Model, Rooting, Se3, Vec3, forward_kinematics, frame_pose, robots::ROMEO_URDF};
use egait_test_support::deterministic_runner as runner;
use faer::Mat;
use faer::linalg::solvers::DenseSolveCore;
use proptest::prelude::*;
use std::cell::{Cell, RefCell};

const N: usize = 31;

/// Knee angles and one number in [-1, 1] per joint: a walking posture.
fn posture() -> impl Strategy<Value = ([f64; 2], Vec<f64>)> {
    ([0.3..0.8_f64, 0.3..0.8_f64], proptest::collection::vec(-1.0..1.0_f64, N))
}

/// A posture and a second vector in [-1, 1]^n (a perturbation or a velocity).
fn posture_and_vector() -> impl Strategy<Value = ([f64; 2], Vec<f64>, Vec<f64>)> {
    (posture(), proptest::collection::vec(-1.0..1.0_f64, N)).prop_map(|((k, u), v)| (k, u, v))
}

/// `max_i |a_i - b_i|` over xi, the six angles compared modulo 2 pi.
fn xi_distance(a: &[f64], b: &[f64]) -> f64 {
    let mut m = 0.0_f64;
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        let d = if (SWING_ROLL..N_TASK).contains(&i) { wrap_angle(x - y) } else { x - y };
        m = m.max(d.abs());
    }
    m
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

fn record(worst: &Cell<f64>, value: f64) {
    worst.set(worst.get().max(value));
}

#[test]
fn ik_reproduces_targets_from_reachable_configurations() {
    // xi_d = xi(q*) for a random walking posture q*; IK from a warm start near q* must give
    // xi(q) = xi_d to 1e-11 (and, the solution being locally unique, q = q*).
    let task = romeo("l_sole", "r_sole");
    let data = RefCell::new(TaskData::new(&task));
    let (worst_xi, worst_q, worst_iter) = (Cell::new(0.0), Cell::new(0.0), Cell::new(0.0));
    runner(64)
        .run(&posture_and_vector(), |(knees, u, v)| {
            let mut data = data.borrow_mut();
            let q_star = walking_posture(task.model(), knees, &u);
            let xi_d = task_coordinates(&task, &mut data, &q_star).to_vec();
            let mut q: Vec<f64> = q_star.iter().zip(&v).map(|(q, v)| q + 0.05 * v).collect();
            let report = inverse_kinematics(&task, &mut data, &xi_d, &mut q, &IkOptions::default())
                .map_err(|e| TestCaseError::fail(e.to_string()))?;
            let xi = task_coordinates(&task, &mut data, &q).to_vec();
            let (e_xi, e_q) = (xi_distance(&xi, &xi_d), max_diff(&q, &q_star));
            record(&worst_xi, e_xi);
            record(&worst_q, e_q);
            record(&worst_iter, report.iterations as f64);
            prop_assert!(e_xi <= 1e-11, "|xi(IK(xi_d)) - xi_d| = {e_xi:e}");
            prop_assert!(report.residual <= 1e-12, "reported residual {:e}", report.residual);
            prop_assert!(e_q <= 1e-9, "|q - q*| = {e_q:e}");
            Ok(())
        })
        .unwrap();
    eprintln!(
        "IK round trip, 64 cases: worst |xi(IK(xi_d)) - xi_d| = {:e}, |q - q*| = {:e}, most iterations {}",
        worst_xi.get(),
        worst_q.get(),
        worst_iter.get()
    );
}

#[test]
fn ik_converges_from_random_starts_within_the_radius() {
    // The documented radius: every joint started anywhere within 0.3 rad of the solution
    // (uniform in the box), the solve converges to that same solution.
    const RADIUS: f64 = 0.3;
    let task = romeo("l_sole", "r_sole");
    let data = RefCell::new(TaskData::new(&task));
    let (worst_q, worst_iter) = (Cell::new(0.0), Cell::new(0.0));
    runner(128)
        .run(&posture_and_vector(), |(knees, u, v)| {
            let mut data = data.borrow_mut();
            let q_star = walking_posture(task.model(), knees, &u);
            let xi_d = task_coordinates(&task, &mut data, &q_star).to_vec();
            let mut q: Vec<f64> = q_star.iter().zip(&v).map(|(q, v)| q + RADIUS * v).collect();
            let report = inverse_kinematics(&task, &mut data, &xi_d, &mut q, &IkOptions::default())
                .map_err(|e| TestCaseError::fail(e.to_string()))?;
            let e_q = max_diff(&q, &q_star);
            record(&worst_q, e_q);
            record(&worst_iter, report.iterations as f64);
            prop_assert!(e_q <= 1e-9, "converged to another solution: |q - q*| = {e_q:e}");
            Ok(())
        })
        .unwrap();
    eprintln!(
        "IK from starts within {RADIUS} rad, 128 cases: worst |q - q*| = {:e}, most iterations {}",
        worst_q.get(),
        worst_iter.get()
    );
}

#[test]
fn poor_starts_converge_to_a_solution() {
    // Starts up to 0.6 rad off on every joint (twice the guaranteed radius): the safeguarded
    // solve still converges to some q with xi(q) = xi_d (possibly another branch), and the
    // straight-knee zero pose, where J_xi is singular, is a usable cold start.
    let task = romeo("l_sole", "r_sole");
    let data = RefCell::new(TaskData::new(&task));
    let (worst_xi, worst_iter, damped) = (Cell::new(0.0), Cell::new(0.0), Cell::new(0.0));
    runner(64)
        .run(&posture_and_vector(), |(knees, u, v)| {
            let mut data = data.borrow_mut();
            let q_star = walking_posture(task.model(), knees, &u);
            let xi_d = task_coordinates(&task, &mut data, &q_star).to_vec();
            for start in [q_star.iter().zip(&v).map(|(q, v)| q + 0.6 * v).collect::<Vec<f64>>(), vec![0.0; N]]
            {
                let mut q = start;
                let report = inverse_kinematics(&task, &mut data, &xi_d, &mut q, &IkOptions::default())
                    .map_err(|e| TestCaseError::fail(e.to_string()))?;
                let e = xi_distance(task_coordinates(&task, &mut data, &q), &xi_d);
                record(&worst_xi, e);
                record(&worst_iter, report.iterations as f64);
                record(&damped, report.damped_steps as f64);
                prop_assert!(e <= 1e-11, "|xi(q) - xi_d| = {e:e}");
            }
            Ok(())
        })
        .unwrap();
    eprintln!(
        "poor and cold starts, 64 x 2 cases: worst |xi - xi_d| = {:e}, most iterations {}, most damped steps {}",
        worst_xi.get(),
        worst_iter.get(),
        damped.get()
    );
}

#[test]
fn jacobian_and_drift_match_central_differences() {
    // J_xi (all n x n entries, the identity rows and structural zeros included) against
    // central differences of xi, step 1e-6, tolerance 1e-8. The drift Jdot_xi qd against
    // (a) central differences of J_xi qd along qd, step 1e-6, tolerance 2e-8, and (b) the
    // five-point second difference of xi along qd, step 1e-3, tolerance 1e-7 (independent
    // of J_xi). Joint rates up to 2 rad/s.
    let task = romeo("l_sole", "r_sole");
    let data = RefCell::new(TaskData::new(&task));
    let (worst_j, worst_d1, worst_d2) = (Cell::new(0.0), Cell::new(0.0), Cell::new(0.0));
    runner(32)
        .run(&posture_and_vector(), |(knees, u, v)| {
            let mut data = data.borrow_mut();
            let q = walking_posture(task.model(), knees, &u);
            let qd: Vec<f64> = v.iter().map(|v| 2.0 * v).collect();
            task_jacobian(&task, &mut data, &q).map_err(|e| TestCaseError::fail(e.to_string()))?;
            let j = task_jacobian_matrix(&task, &mut data).unwrap().to_owned();
            let h = 1e-6;
            let mut e_j = 0.0_f64;
            for c in 0..N {
                let mut qp = q.clone();
                qp[c] += h;
                let xp = task_coordinates(&task, &mut data, &qp).to_vec();
                qp[c] -= 2.0 * h;
                let xm = task_coordinates(&task, &mut data, &qp).to_vec();
                for r in 0..N {
                    let d = if (SWING_ROLL..N_TASK).contains(&r) {
                        wrap_angle(xp[r] - xm[r])
                    } else {
                        xp[r] - xm[r]
                    };
                    e_j = e_j.max((d / (2.0 * h) - j[(r, c)]).abs());
                }
            }
            record(&worst_j, e_j);
            prop_assert!(e_j <= 1e-8, "|J_xi - J_fd| = {e_j:e}");

            let drift = task_drift(&task, &mut data, &q, &qd).to_vec();
            let jqd = |data: &mut TaskData, t: f64| -> Vec<f64> {
                let qt: Vec<f64> = q.iter().zip(&qd).map(|(q, v)| q + t * v).collect();
                task_jacobian(&task, data, &qt).unwrap();
                let j = task_jacobian_matrix(&task, data).unwrap();
                (0..N).map(|r| (0..N).map(|c| j[(r, c)] * qd[c]).sum()).collect()
            };
            let (jp, jm) = (jqd(&mut data, h), jqd(&mut data, -h));
            let e_d1 = (0..N).map(|r| ((jp[r] - jm[r]) / (2.0 * h) - drift[r]).abs()).fold(0.0, f64::max);
            // Five-point second difference, step 1e-3 (truncation ~h^4, rounding ~1e-10).
            let h2 = 1e-3;
            let xi_at = |data: &mut TaskData, t: f64| -> Vec<f64> {
                let qt: Vec<f64> = q.iter().zip(&qd).map(|(q, v)| q + t * v).collect();
                task_coordinates(&task, data, &qt).to_vec()
            };
            let f: Vec<Vec<f64>> =
                [-2.0, -1.0, 0.0, 1.0, 2.0].iter().map(|k| xi_at(&mut data, k * h2)).collect();
            let e_d2 = (0..N)
                .map(|r| {
                    let d = |i: usize, j: usize| {
                        let d = f[i][r] - f[j][r];
                        if (SWING_ROLL..N_TASK).contains(&r) { wrap_angle(d) } else { d }
                    };
                    let second = (16.0 * (d(3, 2) - d(2, 1)) - (d(4, 2) - d(2, 0))) / (12.0 * h2 * h2);
                    (second - drift[r]).abs()
                })
                .fold(0.0, f64::max);
            record(&worst_d1, e_d1);
            record(&worst_d2, e_d2);
            prop_assert!(e_d1 <= 2e-8, "|drift - d/dt(J qd)| = {e_d1:e}");
            prop_assert!(e_d2 <= 1e-7, "|drift - second difference of xi| = {e_d2:e}");
            Ok(())
        })
        .unwrap();
    eprintln!(
        "finite differences, 32 cases: worst |J - J_fd| = {:e}, |drift - (J(q+h qd) - J(q-h qd)) qd / 2h| = {:e}, |drift - xi''_fd| = {:e}",
        worst_j.get(),
        worst_d1.get(),
        worst_d2.get()
    );
}

#[test]
fn joint_maps_recover_the_joint_motion() {
    // Along q(t) = q* + t v + t^2/2 a, xi_dot(0) and xi_ddot(0) come from 5-point finite
    // differences of xi(q(t)) (step 1e-3); eq. (48) must give back qd = v (to 1e-8) and
    // eq. (49) qdd = a (to 1e-6), with both solvers.
    let task = romeo("l_sole", "r_sole");
    let block = RefCell::new(TaskData::new(&task));
    let dense = RefCell::new(TaskData::with_solver(&task, LinearSolver::Dense));
    let (worst_v, worst_a) = (Cell::new(0.0), Cell::new(0.0));
    let strategy = (posture_and_vector(), proptest::collection::vec(-1.0..1.0_f64, N));
    runner(32)
        .run(&strategy, |((knees, u, v), a)| {
            let mut block = block.borrow_mut();
            let mut dense = dense.borrow_mut();
            let q = walking_posture(task.model(), knees, &u);
            let a: Vec<f64> = a.iter().map(|a| 5.0 * a).collect();
            let at = |data: &mut TaskData, t: f64| -> Vec<f64> {
                let qt: Vec<f64> = (0..N).map(|i| q[i] + t * v[i] + 0.5 * t * t * a[i]).collect();
                task_coordinates(&task, data, &qt).to_vec()
            };
            let h = 1e-3;
            let f: Vec<Vec<f64>> =
                [-2.0, -1.0, 0.0, 1.0, 2.0].iter().map(|k| at(&mut block, k * h)).collect();
            let diff = |r: usize, i: usize, j: usize| {
                let d = f[i][r] - f[j][r];
                if (SWING_ROLL..N_TASK).contains(&r) { wrap_angle(d) } else { d }
            };
            let xi_dot: Vec<f64> =
                (0..N).map(|r| (8.0 * diff(r, 3, 1) - diff(r, 4, 0)) / (12.0 * h)).collect();
            let xi_ddot: Vec<f64> = (0..N)
                .map(|r| {
                    (16.0 * (diff(r, 3, 2) - diff(r, 2, 1)) - (diff(r, 4, 2) - diff(r, 2, 0)))
                        / (12.0 * h * h)
                })
                .collect();
            for data in [&mut block, &mut dense] {
                task_jacobian(&task, data, &q).map_err(|e| TestCaseError::fail(e.to_string()))?;
                let (mut qd, mut qdd) = (vec![0.0; N], vec![0.0; N]);
                joint_velocities(&task, data, &xi_dot, &mut qd).unwrap();
                joint_accelerations(&task, data, &v, &xi_ddot, &mut qdd).unwrap();
                let (e_v, e_a) = (max_diff(&qd, &v), max_diff(&qdd, &a));
                record(&worst_v, e_v);
                record(&worst_a, e_a);
                prop_assert!(e_v <= 1e-8, "{:?}: |J^-1 xi_dot - v| = {e_v:e}", data.solver());
                prop_assert!(e_a <= 1e-6, "{:?}: |qdd - a| = {e_a:e}", data.solver());
            }
            Ok(())
        })
        .unwrap();
    eprintln!(
        "joint maps, 32 cases x 2 solvers: worst |qd - v| = {:e}, |qdd - a| = {:e}",
        worst_v.get(),
        worst_a.get()
    );
}

/// The pose of the swing sole in Sigma0 from xi.
fn swing_pose(xi: &[f64]) -> Se3 {
    Se3::new(from_rpy(xi[6], xi[7], xi[8]), Vec3::new(xi[3], xi[4], xi[5]))
}

fn rot_err(a: &Mat3, b: &Mat3) -> f64 {
    (*a - *b).max_abs()
}

#[test]
fn both_rootings_agree_with_each_other_and_with_rbd_fk() {
    // The same q rooted at l_sole (swing r_sole) and at r_sole (swing l_sole): the relative
    // sole poses are inverse to each other, the CoM and the pelvis orientation map by that
    // pose, and both match rbd's FK in a third rooting (at the pelvis `body`).
    let left = romeo("l_sole", "r_sole");
    let right = romeo("r_sole", "l_sole");
    let pelvis_model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("body")).unwrap();
    let pelvis_data = RefCell::new(Data::new(&pelvis_model));
    let (l_id, r_id) = (pelvis_model.frame_id("l_sole").unwrap(), pelvis_model.frame_id("r_sole").unwrap());
    let dl = RefCell::new(TaskData::new(&left));
    let dr = RefCell::new(TaskData::new(&right));
    let worst = Cell::new(0.0);
    runner(32)
        .run(&posture(), |(knees, u)| {
            let mut dl = dl.borrow_mut();
            let mut dr = dr.borrow_mut();
            let mut pelvis_data = pelvis_data.borrow_mut();
            let q = walking_posture(left.model(), knees, &u);
            let xl = task_coordinates(&left, &mut dl, &q).to_vec();
            let xr = task_coordinates(&right, &mut dr, &q).to_vec();
            let (l_m_r, r_m_l) = (swing_pose(&xl), swing_pose(&xr));
            let identity = l_m_r * r_m_l;
            let mut e = rot_err(&identity.rot, &Mat3::IDENTITY).max(identity.trans.max_abs());
            let com_l = Vec3::new(xl[0], xl[1], xl[2]);
            let com_r = Vec3::new(xr[0], xr[1], xr[2]);
            e = e.max((r_m_l.act_point(com_l) - com_r).max_abs());
            let pelvis_l = from_rpy(xl[9], xl[10], xl[11]);
            let pelvis_r = from_rpy(xr[9], xr[10], xr[11]);
            e = e.max(rot_err(&(r_m_l.rot * pelvis_l), &pelvis_r));
            forward_kinematics(&pelvis_model, &mut pelvis_data, &q);
            let (b_m_l, b_m_r) = (
                frame_pose(&pelvis_model, &pelvis_data, l_id),
                frame_pose(&pelvis_model, &pelvis_data, r_id),
            );
            let fk = b_m_l.inverse() * b_m_r;
            e = e.max(rot_err(&fk.rot, &l_m_r.rot)).max((fk.trans - l_m_r.trans).max_abs());
            // The pelvis axes are the `body` frame itself: its orientation in l_sole is b_m_l^-1.
            e = e.max(rot_err(&b_m_l.rot.transpose(), &pelvis_l));
            // Remaining joints are the same numbers in both rootings.
            e = e.max(max_diff(&xl[FIRST_JOINT..], &xr[FIRST_JOINT..]));
            record(&worst, e);
            prop_assert!(e <= 1e-12, "rootings disagree by {e:e}");
            Ok(())
        })
        .unwrap();
    eprintln!("rootings, 32 cases: worst disagreement {:e}", worst.get());
}

#[test]
fn right_stance_ik_round_trips_through_the_left_rooting() {
    // IK for the right-stance task (rooted at r_sole), from a start 0.1 rad off, to
    // xi_R(q*); the solution's left-stance coordinates must equal xi_L(q*): the round trip
    // right-stance IK -> rbd FK rooted at the left sole.
    let left = romeo("l_sole", "r_sole");
    let right = romeo("r_sole", "l_sole");
    let dl = RefCell::new(TaskData::new(&left));
    let dr = RefCell::new(TaskData::new(&right));
    let worst = Cell::new(0.0);
    runner(32)
        .run(&posture_and_vector(), |(knees, u, v)| {
            let mut dl = dl.borrow_mut();
            let mut dr = dr.borrow_mut();
            let q_star = walking_posture(left.model(), knees, &u);
            let xi_r = task_coordinates(&right, &mut dr, &q_star).to_vec();
            let xi_l = task_coordinates(&left, &mut dl, &q_star).to_vec();
            let mut q: Vec<f64> = q_star.iter().zip(&v).map(|(q, v)| q + 0.1 * v).collect();
            let report = inverse_kinematics(&right, &mut dr, &xi_r, &mut q, &IkOptions::default())
                .map_err(|e| TestCaseError::fail(e.to_string()))?;
            prop_assert!(report.residual <= 1e-12);
            let back = task_coordinates(&left, &mut dl, &q).to_vec();
            let e = xi_distance(&back, &xi_l);
            record(&worst, e);
            prop_assert!(e <= 1e-10, "xi_L(IK_R(xi_R(q*))) - xi_L(q*) = {e:e}");
            Ok(())
        })
        .unwrap();
    eprintln!("right-stance IK through the left rooting, 32 cases: worst {:e}", worst.get());
}

/// The exact `||J||_1 ||J^-1||_1` with faer's dense inverse (allocates; test only).
fn exact_condition(j: &Mat<f64>) -> f64 {
    let inv = j.partial_piv_lu().inverse();
    let norm1 = |m: &Mat<f64>| {
        (0..m.ncols()).map(|c| (0..m.nrows()).map(|r| m[(r, c)].abs()).sum::<f64>()).fold(0.0, f64::max)
    };
    norm1(j) * norm1(&inv)
}

#[test]
fn block_and_dense_solvers_agree_and_the_condition_estimate_is_tight() {
    // The 12 x 12 block path and faer's n x n LU give the same qd, the same IK solution and
    // iteration count; the Hager-Higham estimate lies within [0.9 exact, exact] of the
    // exact 1-norm condition number (computed here from the dense inverse).
    let task = romeo("l_sole", "r_sole");
    let block = RefCell::new(TaskData::new(&task));
    let dense = RefCell::new(TaskData::with_solver(&task, LinearSolver::Dense));
    let (worst_qd, worst_q, worst_ratio) = (Cell::new(0.0), Cell::new(0.0), Cell::new(1.0_f64));
    runner(32)
        .run(&posture_and_vector(), |(knees, u, v)| {
            let mut block = block.borrow_mut();
            let mut dense = dense.borrow_mut();
            let q_star = walking_posture(task.model(), knees, &u);
            task_jacobian(&task, &mut block, &q_star).unwrap();
            task_jacobian(&task, &mut dense, &q_star).unwrap();
            let (mut qd_b, mut qd_d) = (vec![0.0; N], vec![0.0; N]);
            joint_velocities(&task, &mut block, &v, &mut qd_b).unwrap();
            joint_velocities(&task, &mut dense, &v, &mut qd_d).unwrap();
            let scale = qd_d.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
            let e_qd = max_diff(&qd_b, &qd_d) / scale;
            // And the block solve does solve J x = v with the assembled full matrix.
            let j = task_jacobian_matrix(&task, &mut block).unwrap().to_owned();
            let residual = (0..N)
                .map(|r| ((0..N).map(|c| j[(r, c)] * qd_b[c]).sum::<f64>() - v[r]).abs())
                .fold(0.0, f64::max);
            prop_assert!(residual <= 1e-12 * scale, "|J qd - xi_dot| = {residual:e}");
            let exact = exact_condition(&j);
            let estimate = task_jacobian_condition(&task, &mut block).unwrap();
            let estimate_dense = task_jacobian_condition(&task, &mut dense).unwrap();
            let ratio = estimate / exact;
            worst_ratio.set(worst_ratio.get().min(ratio));
            // Hager's estimate is a lower bound, in general within a factor 3; on these matrices
            // it has been exact, so a factor 0.9 is asked.
            prop_assert!((0.9..=1.0 + 1e-9).contains(&ratio), "estimate {estimate} vs exact {exact}");
            prop_assert!(
                (0.9..=1.0 + 1e-9).contains(&(estimate_dense / exact)),
                "dense estimate {estimate_dense}"
            );

            let xi_d = task_coordinates(&task, &mut block, &q_star).to_vec();
            let start: Vec<f64> = q_star.iter().zip(&v).map(|(q, v)| q + 0.1 * v).collect();
            let (mut q_b, mut q_d) = (start.clone(), start);
            let r_b = inverse_kinematics(&task, &mut block, &xi_d, &mut q_b, &IkOptions::default()).unwrap();
            let r_d = inverse_kinematics(&task, &mut dense, &xi_d, &mut q_d, &IkOptions::default()).unwrap();
            prop_assert_eq!(r_b.iterations, r_d.iterations);
            let e_q = max_diff(&q_b, &q_d);
            record(&worst_qd, e_qd);
            record(&worst_q, e_q);
            prop_assert!(e_qd <= 1e-12, "block vs dense qd differ by {e_qd:e} (relative)");
            prop_assert!(e_q <= 1e-12, "block vs dense IK differ by {e_q:e}");
            Ok(())
        })
        .unwrap();
    eprintln!(
        "block vs dense, 32 cases: worst relative qd difference {:e}, IK difference {:e}; smallest condition estimate / exact {:.3}",
        worst_qd.get(),
        worst_q.get(),
        worst_ratio.get()
    );
}

#[allow(dead_code)]
fn assert_task_model_is_send_sync() {
    fn is<T: Send + Sync>() {}
    is::<TaskModel>();
    is::<TaskData>();
}
