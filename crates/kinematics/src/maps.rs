//! The joint motion from the task motion: `qd = J_xi^-1 xi_dot` (eq. 48) and
//! `qdd = J_xi^-1 (xi_ddot - Jdot_xi qd)` (eq. 49), through the factored `J_xi`; and the
//! condition number of `J_xi`.
//!
//! With columns ordered legs first, `J_xi = [[A, B], [0, I]]`, so `J_xi x = r` is
//! `x_other = r_other`, `A x_legs = r_task - B x_other`: one 12 x 12 LU whatever the robot's
//! size ([`LinearSolver::Block`]). [`LinearSolver::Dense`] factors the whole n x n matrix
//! with faer instead.

use crate::coordinates::{FIRST_JOINT, N_TASK, TaskModel};
use crate::error::{JointWeight, KinematicsError, NearNullMotion};
use crate::workspace::{Jacobian, JacobianState, LinearSolver, TaskData};
use faer::Par;
use faer::dyn_stack::MemStack;
use faer::linalg::lu::partial_pivoting::{factor as faer_factor, solve as faer_solve};

/// A relative LU pivot below this marks `J_xi` singular (about 450 ulp: a rank-deficient
/// 12 x 12 block lands near 1e-16).
pub(crate) const SINGULAR_PIVOT: f64 = 1e-13;

/// Assembles the full `J_xi` (xi rows, `q` columns) from the blocks.
pub(crate) fn assemble_full(task: &TaskModel, jac: &mut Jacobian) {
    let full = &mut jac.full;
    full.as_mut().fill(0.0);
    for (k, &col) in task.leg_joints.iter().enumerate() {
        for r in 0..N_TASK {
            full[(r, col)] = jac.a[r][k];
        }
    }
    for (k, &col) in task.other_joints.iter().enumerate() {
        for r in 0..3 {
            full[(r, col)] = jac.b[k][r];
        }
        full[(FIRST_JOINT + k, col)] = 1.0;
    }
}

/// Factors the evaluated `J_xi` with the data's solver; the state becomes `Factored` or
/// `Singular`.
pub(crate) fn factor(task: &TaskModel, data: &mut TaskData) {
    let jac = &mut data.jac;
    let relative_pivot = match jac.solver {
        LinearSolver::Block => {
            jac.lu.factor(&jac.a);
            jac.lu.relative_pivot
        }
        LinearSolver::Dense => {
            assemble_full(task, jac);
            // The block LU is kept too: the damped steps and diagnostics use it.
            jac.lu.factor(&jac.a);
            let dense = jac.dense.as_mut().expect("dense buffers exist for the dense solver");
            dense.lu.as_mut().copy_from(jac.full.as_ref());
            faer_factor::lu_in_place(
                dense.lu.as_mut(),
                &mut dense.perm,
                &mut dense.perm_inv,
                Par::Seq,
                MemStack::new(&mut dense.stack),
                Default::default(),
            );
            let n = task.n();
            let max_entry = (0..n)
                .flat_map(|j| (0..n).map(move |i| (i, j)))
                .fold(0.0_f64, |m, (i, j)| m.max(jac.full[(i, j)].abs()));
            let min_pivot = (0..n).fold(f64::INFINITY, |m, i| m.min(dense.lu[(i, i)].abs()));
            let ratio = min_pivot / max_entry;
            dense.relative_pivot = if ratio.is_finite() { ratio } else { 0.0 };
            dense.relative_pivot
        }
    };
    jac.state =
        if relative_pivot > SINGULAR_PIVOT { JacobianState::Factored } else { JacobianState::Singular };
}

/// The relative pivot of the active factorisation.
pub(crate) fn relative_pivot(jac: &Jacobian) -> f64 {
    match (jac.solver, &jac.dense) {
        (LinearSolver::Dense, Some(d)) => d.relative_pivot,
        _ => jac.lu.relative_pivot,
    }
}

/// `Ok` when the factored `J_xi` is regular, else the singular-Jacobian error.
pub(crate) fn check_regular(task: &TaskModel, data: &TaskData) -> Result<(), KinematicsError> {
    match data.jac.state {
        JacobianState::Factored => Ok(()),
        JacobianState::Singular => Err(KinematicsError::SingularJacobian {
            relative_pivot: relative_pivot(&data.jac),
            near_null: near_null_motion(task, &data.jac),
        }),
        _ => Err(KinematicsError::NotFactored),
    }
}

impl Jacobian {
    /// `x = J_xi^-1 r`: `r` in xi order, `x` in `q` order.
    pub(crate) fn solve(&mut self, task: &TaskModel, r: &[f64], x: &mut [f64]) {
        match (self.solver, self.dense.as_mut()) {
            (LinearSolver::Dense, Some(dense)) => dense.solve(r, x, false),
            _ => {
                let mut t = [0.0; N_TASK];
                t.copy_from_slice(&r[..N_TASK]);
                for (k, &j) in task.other_joints.iter().enumerate() {
                    let xo = r[FIRST_JOINT + k];
                    x[j] = xo;
                    let b = &self.b[k];
                    t[0] -= b[0] * xo;
                    t[1] -= b[1] * xo;
                    t[2] -= b[2] * xo;
                }
                self.lu.solve(&mut t);
                for (k, &j) in task.leg_joints.iter().enumerate() {
                    x[j] = t[k];
                }
            }
        }
    }

    /// `w = J_xi^-T z`: `z` in `q` order, `w` in xi order.
    pub(crate) fn solve_transpose(&mut self, task: &TaskModel, z: &[f64], w: &mut [f64]) {
        match (self.solver, self.dense.as_mut()) {
            (LinearSolver::Dense, Some(dense)) => dense.solve(z, w, true),
            _ => {
                // J^T = [[A^T, 0], [B^T, I]]: A^T w_task = z_legs, w_other = z_other - B^T w_task.
                let mut t: [f64; N_TASK] = std::array::from_fn(|k| z[task.leg_joints[k]]);
                self.lu.solve_transpose(&mut t);
                w[..N_TASK].copy_from_slice(&t);
                for (k, &j) in task.other_joints.iter().enumerate() {
                    let b = &self.b[k];
                    w[FIRST_JOINT + k] = z[j] - (b[0] * t[0] + b[1] * t[1] + b[2] * t[2]);
                }
            }
        }
    }

    /// `||J_xi||_1`, the largest column sum of absolute values.
    pub(crate) fn norm1(&self) -> f64 {
        let legs = (0..N_TASK).map(|k| (0..N_TASK).map(|r| self.a[r][k].abs()).sum::<f64>());
        let others = self.b.iter().map(|b| 1.0 + b[0].abs() + b[1].abs() + b[2].abs());
        legs.chain(others).fold(0.0, f64::max)
    }
}

/// faer's permutation view of the stored LU permutation (checked, no allocation).
impl crate::workspace::DenseLu {
    /// `out = A^-1 b` (or `A^-T b` when `transpose`) through faer's LU factors, reusing the
    /// right-hand-side buffer and the scratch stack.
    fn solve(&mut self, b: &[f64], out: &mut [f64], transpose: bool) {
        for (i, &v) in b.iter().enumerate() {
            self.rhs[(i, 0)] = v;
        }
        let lu = self.lu.as_ref();
        let perm = perm_ref(&self.perm, &self.perm_inv);
        let stack = MemStack::new(&mut self.stack);
        if transpose {
            faer_solve::solve_transpose_in_place(lu, lu, perm, self.rhs.as_mut(), Par::Seq, stack);
        } else {
            faer_solve::solve_in_place(lu, lu, perm, self.rhs.as_mut(), Par::Seq, stack);
        }
        for (i, v) in out.iter_mut().enumerate() {
            *v = self.rhs[(i, 0)];
        }
    }
}

fn perm_ref<'a>(fwd: &'a [usize], inv: &'a [usize]) -> faer::perm::PermRef<'a, usize> {
    faer::perm::PermRef::new_checked(fwd, inv, fwd.len())
}

/// Estimate of `||J_xi^-1||_1` by Hager's algorithm (1984) with Higham's refinements (1988,
/// LAPACK's `xLACON`): at most five solves with `J_xi` and with its transpose, then the
/// alternating-sign test vector. A lower bound on the true norm, almost always within a
/// factor 3 of it. `x` (xi order) and `y` (`q` order) are n-vector scratch buffers.
pub(crate) fn inverse_norm1_estimate(
    task: &TaskModel,
    jac: &mut Jacobian,
    x: &mut [f64],
    y: &mut [f64],
) -> f64 {
    let n = x.len();
    x.fill(1.0 / n as f64);
    let mut estimate = 0.0_f64;
    let mut last = usize::MAX;
    for iteration in 0..5 {
        jac.solve(task, x, y);
        let norm = y.iter().map(|v| v.abs()).sum::<f64>();
        if iteration > 0 && norm <= estimate {
            break;
        }
        estimate = norm;
        for v in y.iter_mut() {
            *v = if *v >= 0.0 { 1.0 } else { -1.0 };
        }
        jac.solve_transpose(task, y, x);
        let (j, z_max) = x
            .iter()
            .enumerate()
            .fold((0, -1.0_f64), |(bj, bm), (i, v)| if v.abs() > bm { (i, v.abs()) } else { (bj, bm) });
        if iteration > 0 && (j == last || z_max <= x[last]) {
            break;
        }
        x.fill(0.0);
        x[j] = 1.0;
        last = j;
    }
    for (i, v) in x.iter_mut().enumerate() {
        let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
        *v = sign * (1.0 + i as f64 / (n as f64 - 1.0).max(1.0));
    }
    jac.solve(task, x, y);
    let alternating = 2.0 * y.iter().map(|v| v.abs()).sum::<f64>() / (3.0 * n as f64);
    estimate.max(alternating)
}

/// The 1-norm condition number estimate `||J_xi||_1 est(||J_xi^-1||_1)` of the factored
/// `J_xi` (infinite when singular).
pub(crate) fn condition_estimate(task: &TaskModel, data: &mut TaskData) -> f64 {
    if data.jac.state != JacobianState::Factored {
        return f64::INFINITY;
    }
    let TaskData { jac, work_xi, work_q, .. } = data;
    jac.norm1() * inverse_norm1_estimate(task, jac, work_xi, work_q)
}

/// The leg joints that move most in the near-null motion of `A` (inverse iteration on
/// `A^T A` through a regularised LU), e.g. `LKneePitch +0.82, LHipPitch -0.41`. For
/// errors only (it allocates).
pub(crate) fn near_null_motion(task: &TaskModel, jac: &Jacobian) -> NearNullMotion {
    let lu = jac.lu.regularised(1e-15);
    let mut v = [1.0 / (N_TASK as f64).sqrt(); N_TASK];
    for _ in 0..4 {
        lu.solve_transpose(&mut v);
        lu.solve(&mut v);
        let norm = v.iter().map(|e| e * e).sum::<f64>().sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return NearNullMotion::Unknown;
        }
        v.iter_mut().for_each(|e| *e /= norm);
    }
    let mut order: Vec<usize> = (0..N_TASK).collect();
    order.sort_by(|&i, &j| v[j].abs().total_cmp(&v[i].abs()));
    let sign = if v[order[0]] < 0.0 { -1.0 } else { 1.0 };
    let joints = order
        .iter()
        .take(3)
        .filter(|&&k| v[k].abs() >= 0.1)
        .map(|&k| {
            let joint = task.leg_joints[k];
            JointWeight { joint, name: task.joint_name(joint).to_owned(), weight: sign * v[k] }
        })
        .collect();
    NearNullMotion::Joints(joints)
}

fn check_len(task: &TaskModel, what: &str, v: &[f64]) {
    assert_eq!(v.len(), task.n(), "{what} has {} entries; the task has {} coordinates", v.len(), task.n());
}

/// `x = J_xi^-1 r` at the configuration of the last [`crate::task_jacobian`] or successful
/// [`crate::inverse_kinematics`]: `r` in xi order, `x` in `q` order. With the columns of
/// `J_d` as `r` this gives `J_theta = J_xi^-1 J_d` (eq. 50).
pub fn solve_task_jacobian(
    task: &TaskModel,
    data: &mut TaskData,
    r: &[f64],
    x: &mut [f64],
) -> Result<(), KinematicsError> {
    check_len(task, "r", r);
    check_len(task, "x", x);
    check_regular(task, data)?;
    data.jac.solve(task, r, x);
    Ok(())
}

/// Joint velocities `qd = J_xi^-1 xi_dot` (eq. 48, with `xi_dot = J_d theta_dot`), at the
/// configuration of the last [`crate::task_jacobian`] or successful
/// [`crate::inverse_kinematics`].
///
/// ```
/// use egait_kinematics::{COM_X, TaskData, TaskModel, joint_velocities, task_jacobian};
/// use egait_rbd::{Model, Rooting, robots::ROMEO_URDF};
///
/// let model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("l_sole"))?;
/// let task = TaskModel::new(&model, "body", "r_sole")?;
/// let mut data = TaskData::new(&task);
/// let mut q = vec![0.0; task.n()];
/// for (name, value) in [("LKneePitch", 0.6), ("LHipPitch", -0.3), ("LAnklePitch", -0.3)] {
///     q[model.joint_index(name)?] = value;
/// }
/// for (name, value) in [("RKneePitch", 0.6), ("RHipPitch", -0.3), ("RAnklePitch", -0.3)] {
///     q[model.joint_index(name)?] = value;
/// }
/// task_jacobian(&task, &mut data, &q)?;
/// // Move the CoM forward at 0.3 m/s, everything else still.
/// let mut xi_dot = vec![0.0; task.n()];
/// xi_dot[COM_X] = 0.3;
/// let mut qd = vec![0.0; task.n()];
/// joint_velocities(&task, &mut data, &xi_dot, &mut qd)?;
/// // The upper body does not move; the stance shank leans forward over the foot, which
/// // (the stance foot being the root) decreases the ankle pitch.
/// assert_eq!(qd[model.joint_index("TrunkYaw")?], 0.0);
/// assert!(qd[model.joint_index("LAnklePitch")?] < 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn joint_velocities(
    task: &TaskModel,
    data: &mut TaskData,
    xi_dot: &[f64],
    qd: &mut [f64],
) -> Result<(), KinematicsError> {
    solve_task_jacobian(task, data, xi_dot, qd)
}

/// Joint accelerations `qdd = J_xi^-1 (xi_ddot - Jdot_xi qd)` (eq. 49, with
/// `xi_ddot = J_d theta_ddot + Jdot_d theta_dot`; the `Jdot_xi qd` part is the second term of
/// eq. 51), at the configuration of the last [`crate::task_jacobian`] or successful
/// [`crate::inverse_kinematics`]. Evaluates the drift there (see [`crate::task_drift`]).
pub fn joint_accelerations(
    task: &TaskModel,
    data: &mut TaskData,
    qd: &[f64],
    xi_ddot: &[f64],
    qdd: &mut [f64],
) -> Result<(), KinematicsError> {
    check_len(task, "xi_ddot", xi_ddot);
    check_len(task, "qdd", qdd);
    check_regular(task, data)?;
    // Just after a solve or `task_jacobian`, the poses at the Jacobian's configuration are
    // still in the workspace: the drift takes them rather than a new pose pass.
    if data.poses_at == data.jac.q {
        crate::jacobian::drift_at_poses(task, data, qd);
    } else {
        let q = std::mem::take(&mut data.jac.q);
        crate::jacobian::task_drift(task, data, &q, qd);
        data.jac.q = q;
    }
    let TaskData { jac, drift, work_xi, .. } = data;
    for ((w, a), d) in work_xi.iter_mut().zip(xi_ddot).zip(drift.iter()) {
        *w = a - d;
    }
    jac.solve(task, work_xi, qdd);
    Ok(())
}

/// The 1-norm condition number of `J_xi` at the configuration of the last
/// [`crate::task_jacobian`] or successful [`crate::inverse_kinematics`], estimated without
/// allocating (Hager-Higham, see [`crate::IkReport::condition`]); infinite when singular.
pub fn task_jacobian_condition(task: &TaskModel, data: &mut TaskData) -> Result<f64, KinematicsError> {
    match data.jac.state {
        JacobianState::Factored => Ok(condition_estimate(task, data)),
        JacobianState::Singular => Ok(f64::INFINITY),
        _ => Err(KinematicsError::NotFactored),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use egait_rbd::{Model, Rooting, robots::ROMEO_URDF};

    #[test]
    fn block_solves_invert_the_assembled_matrix_and_its_transpose() {
        // J x = r and J^T w = z, checked by multiplying with the assembled n x n J_xi.
        let model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("l_sole")).unwrap();
        let task = TaskModel::new(&model, "body", "r_sole").unwrap();
        let n = task.n();
        let mut data = TaskData::new(&task);
        let mut q = vec![0.1; n];
        for name in ["LKneePitch", "RKneePitch"] {
            q[model.joint_index(name).unwrap()] = 0.6;
        }
        crate::task_jacobian(&task, &mut data, &q).unwrap();
        assemble_full(&task, &mut data.jac);
        let j = data.jac.full.clone();
        let r: Vec<f64> = (0..n).map(|i| (0.3 * i as f64).sin()).collect();
        let (mut x, mut w) = (vec![0.0; n], vec![0.0; n]);
        data.jac.solve(&task, &r, &mut x);
        data.jac.solve_transpose(&task, &r, &mut w);
        for i in 0..n {
            let jx: f64 = (0..n).map(|k| j[(i, k)] * x[k]).sum();
            let jtw: f64 = (0..n).map(|k| j[(k, i)] * w[k]).sum();
            assert!((jx - r[i]).abs() < 1e-12, "(J x - r)[{i}] = {}", jx - r[i]);
            assert!((jtw - r[i]).abs() < 1e-12, "(J^T w - r)[{i}] = {}", jtw - r[i]);
        }
        assert!(
            (data.jac.norm1()
                - (0..n).map(|c| (0..n).map(|i| j[(i, c)].abs()).sum::<f64>()).fold(0.0, f64::max))
            .abs()
                < 1e-14
        );
    }
}
