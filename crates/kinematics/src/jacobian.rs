//! xi(q) (eq. 37), its Jacobian `J_xi` (eq. 40) and the drift `Jdot_xi qd` (eq. 41), all
//! analytic: positions from forward kinematics, the orientation rows through the inverse of
//! the roll/pitch/yaw rate map.

use crate::coordinates::{COM_X, FIRST_JOINT, N_TASK, PELVIS_ROLL, SWING_ROLL, SWING_X, TaskModel};
use crate::error::KinematicsError;
use crate::workspace::{JacobianState, TaskData};
use egait_rbd::spatial::rotation::to_rpy;
use egait_rbd::{
    JointKind, Mat3, Vec3, body_drift, center_of_mass, com_acceleration, com_jacobian, forward_kinematics,
};
use faer::MatRef;

/// The inverse of the rpy rate map: `d/dt [roll, pitch, yaw] = E(rpy)^-1 omega` for
/// `R = Rz(yaw) Ry(pitch) Rx(roll)` and `omega` in the fixed frame (the inverse of
/// [`egait_rbd::spatial::rotation::rpy_rate_to_angular_velocity`]). Singular at pitch = +-pi/2.
#[must_use]
pub fn angular_velocity_to_rpy_rate(rpy: Vec3) -> Mat3 {
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    let (c, t) = (1.0 / cp, sp / cp);
    Mat3([[cy * c, sy * c, 0.0], [-sy, cy, 0.0], [cy * t, sy * t, 1.0]])
}

/// `Edot(rpy, rpy_dot) rpy_dot`, the velocity-product term of `omega_dot = E rpy_ddot + Edot
/// rpy_dot` (the time derivative of the rpy rate map along the motion).
#[must_use]
pub fn rpy_rate_map_drift(rpy: Vec3, rate: Vec3) -> Vec3 {
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    let [dr, dp, dy] = rate.0;
    Vec3::new(
        dr * (-sy * cp * dy - cy * sp * dp) - cy * dy * dp,
        dr * (cy * cp * dy - sy * sp * dp) - sy * dy * dp,
        -cp * dp * dr,
    )
}

/// Fills `data.xi` at `q`, and with `jacobian` the blocks `A`, `B` of `J_xi` (the state then
/// says `Evaluated`, for the configuration held in `data.jac.q` only when the caller copies it).
pub(crate) fn evaluate(task: &TaskModel, data: &mut TaskData, q: &[f64], jacobian: bool) {
    let model = &task.model;
    let com = if jacobian {
        com_jacobian(model, &mut data.rbd, q);
        data.rbd.com
    } else {
        center_of_mass(model, &mut data.rbd, q)
    };
    data.xi_at.copy_from_slice(q);
    data.poses_at.copy_from_slice(q);
    let rbd = &data.rbd;
    let swing = rbd.o_m_i[task.swing_body] * task.swing_placement;
    let pelvis_rot = rbd.o_m_i[task.pelvis_body].rot * task.pelvis_rot;
    let swing_rpy = to_rpy(&swing.rot);
    let pelvis_rpy = to_rpy(&pelvis_rot);
    let xi = &mut data.xi;
    for r in 0..3 {
        xi[COM_X + r] = com[r];
        xi[SWING_X + r] = swing.trans[r];
        xi[SWING_ROLL + r] = swing_rpy[r];
        xi[PELVIS_ROLL + r] = pelvis_rpy[r];
    }
    for (k, &j) in task.other_joints.iter().enumerate() {
        xi[FIRST_JOINT + k] = q[j];
    }
    if !jacobian {
        return;
    }
    // Eq. (40): the rows of A, column by column (one leg joint each).
    let swing_rate = angular_velocity_to_rpy_rate(swing_rpy);
    let pelvis_rate = angular_velocity_to_rpy_rate(pelvis_rpy);
    let jac = &mut data.jac;
    let com_j = &rbd.com_jacobian;
    for k in 0..N_TASK {
        let (b, col) = (task.leg_bodies[k], task.leg_joints[k]);
        let pose = &rbd.o_m_i[b];
        let w = pose.rot * model.joint_models()[b].axis;
        let (angular, linear) = match model.joint_models()[b].kind {
            JointKind::Revolute => (w, w.cross(swing.trans - pose.trans)),
            JointKind::Prismatic => (Vec3::ZERO, w),
        };
        let (swing_lin, swing_ang) =
            if task.moves_swing[k] { (linear, swing_rate * angular) } else { (Vec3::ZERO, Vec3::ZERO) };
        let pelvis_ang = if task.moves_pelvis[k] { pelvis_rate * angular } else { Vec3::ZERO };
        for r in 0..3 {
            jac.a[COM_X + r][k] = com_j[(r, col)];
            jac.a[SWING_X + r][k] = swing_lin[r];
            jac.a[SWING_ROLL + r][k] = swing_ang[r];
            jac.a[PELVIS_ROLL + r][k] = pelvis_ang[r];
        }
    }
    for (k, &j) in task.other_joints.iter().enumerate() {
        jac.b[k] = [com_j[(0, j)], com_j[(1, j)], com_j[(2, j)]];
    }
    jac.state = JacobianState::Evaluated;
}

/// The task coordinates xi(q) of eq. (37), in Sigma0 (the model's world frame):
/// `[com x, y, z, swing-sole x, y, z, roll, pitch, yaw, pelvis roll, pitch, yaw, remaining
/// joints in URDF order]` (indices [`crate::COM_X`] ... [`crate::FIRST_JOINT`]). Angles are
/// in (-pi, pi], pitch within pi/2 of 0.
///
/// ```
/// use egait_kinematics::{SWING_Y, TaskData, TaskModel, task_coordinates};
/// use egait_rbd::{Model, Rooting, robots::ROMEO_URDF};
///
/// let model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("l_sole"))?;
/// let task = TaskModel::new(&model, "body", "r_sole")?;
/// let mut data = TaskData::new(&task);
/// // Standing straight, the right sole is 2 x 0.096 m to the right of the left one.
/// let xi = task_coordinates(&task, &mut data, &vec![0.0; task.n()]);
/// assert!((xi[SWING_Y] + 0.192).abs() < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn task_coordinates<'d>(task: &TaskModel, data: &'d mut TaskData, q: &[f64]) -> &'d [f64] {
    evaluate(task, data, q, false);
    &data.xi
}

/// Evaluates xi and `J_xi = d xi / d q` (eq. 40) at `q` and factors `J_xi` with the data's
/// [`crate::LinearSolver`], for [`crate::joint_velocities`] (eq. 48) and
/// [`crate::joint_accelerations`] (eq. 49) at this configuration.
///
/// The CoM rows are rbd's CoM Jacobian; the swing-sole position rows `w x (p - o)` for each
/// leg joint (axis `w` through `o`); the orientation rows `E(rpy)^-1 w`, the angular
/// velocity through the inverse rpy rate map; the remaining joints' rows are unit rows.
/// Fails when `J_xi` is singular (relative LU pivot below 1e-13).
pub fn task_jacobian(task: &TaskModel, data: &mut TaskData, q: &[f64]) -> Result<(), KinematicsError> {
    evaluate(task, data, q, true);
    data.jac.q.copy_from_slice(q);
    crate::maps::factor(task, data);
    crate::maps::check_regular(task, data)
}

/// The full n x n `J_xi` at the configuration of the last [`task_jacobian`] (or
/// inverse-kinematics solve), rows in xi order, columns in `q` order (URDF joints).
///
/// ```
/// use egait_kinematics::{FIRST_JOINT, TaskData, TaskModel, task_jacobian, task_jacobian_matrix};
/// use egait_rbd::{Model, Rooting, robots::ROMEO_URDF};
///
/// let model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("l_sole"))?;
/// let task = TaskModel::new(&model, "body", "r_sole")?;
/// let mut data = TaskData::new(&task);
/// let mut q = vec![0.0; task.n()];
/// for name in ["LKneePitch", "RKneePitch"] {
///     q[model.joint_index(name)?] = 0.6;
/// }
/// task_jacobian(&task, &mut data, &q)?;
/// let j = task_jacobian_matrix(&task, &mut data)?;
/// // The row of the first remaining joint is a unit row.
/// let first = task.other_joints()[0];
/// assert_eq!(j[(FIRST_JOINT, first)], 1.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn task_jacobian_matrix<'d>(
    task: &TaskModel,
    data: &'d mut TaskData,
) -> Result<MatRef<'d, f64>, KinematicsError> {
    if data.jac.state == JacobianState::Stale {
        return Err(KinematicsError::NotFactored);
    }
    crate::maps::assemble_full(task, &mut data.jac);
    Ok(data.jac.full.as_ref())
}

/// The drift `Jdot_xi(q, qd) qd` of eq. (41): xi's second time derivative when `qdd = 0`,
/// so that `xi_ddot = J_xi qdd + Jdot_xi qd`.
///
/// The CoM rows are rbd's CoM drift; the swing-sole rows the classical acceleration of the
/// sole origin with zero joint accelerations; the orientation rows
/// `E^-1 (alpha - Edot rpy_dot)` with `alpha` the drift angular acceleration and
/// `rpy_dot = E^-1 omega`; the remaining joints' rows are zero.
pub fn task_drift<'d>(task: &TaskModel, data: &'d mut TaskData, q: &[f64], qd: &[f64]) -> &'d [f64] {
    assert_eq!(qd.len(), task.n(), "qd has {} entries; the model has {} joints", qd.len(), task.n());
    forward_kinematics(&task.model, &mut data.rbd, q);
    data.poses_at.copy_from_slice(q);
    drift_at_poses(task, data, qd)
}

/// [`task_drift`] at the configuration of the poses already in `data.rbd`.
pub(crate) fn drift_at_poses<'d>(task: &TaskModel, data: &'d mut TaskData, qd: &[f64]) -> &'d [f64] {
    body_drift(&task.model, &mut data.rbd, qd);
    let com_dd = com_acceleration(&task.model, &data.rbd);
    let rbd = &data.rbd;
    // Swing sole: classical acceleration of the sole origin, world axes.
    let (body, p) = (task.swing_body, task.swing_placement.trans);
    let (v, a, rot) = (&rbd.v[body], &rbd.a[body], &rbd.o_m_i[body].rot);
    let v_p = v.linear + v.angular.cross(p);
    let a_p = *rot * (a.linear + a.angular.cross(p) + v.angular.cross(v_p));
    let swing_rot = *rot * task.swing_placement.rot;
    let swing_dd = rpy_drift(&swing_rot, *rot * v.angular, *rot * a.angular);
    let pb = task.pelvis_body;
    let (v, a, rot) = (&rbd.v[pb], &rbd.a[pb], &rbd.o_m_i[pb].rot);
    let pelvis_rot = *rot * task.pelvis_rot;
    let pelvis_dd = rpy_drift(&pelvis_rot, *rot * v.angular, *rot * a.angular);
    let drift = &mut data.drift;
    for r in 0..3 {
        drift[COM_X + r] = com_dd[r];
        drift[SWING_X + r] = a_p[r];
        drift[SWING_ROLL + r] = swing_dd[r];
        drift[PELVIS_ROLL + r] = pelvis_dd[r];
    }
    drift[FIRST_JOINT..].fill(0.0);
    &data.drift
}

/// Second derivative of the rpy angles of `rot` for angular velocity `omega` and angular
/// acceleration `alpha` (fixed-frame): `E^-1 (alpha - Edot rpy_dot)`.
fn rpy_drift(rot: &Mat3, omega: Vec3, alpha: Vec3) -> Vec3 {
    let rpy = to_rpy(rot);
    let inv = angular_velocity_to_rpy_rate(rpy);
    let rate = inv * omega;
    inv * (alpha - rpy_rate_map_drift(rpy, rate))
}

#[cfg(test)]
mod tests {
    use super::*;
    use egait_rbd::spatial::rotation::{from_rpy, rpy_rate_to_angular_velocity};

    #[test]
    fn the_inverse_rate_map_inverts_rbd_s_rate_map() {
        // E^-1 E = I, with E from rbd (the other direction, written independently).
        let rpy = Vec3::new(0.3, -0.9, 2.0);
        let p = angular_velocity_to_rpy_rate(rpy) * rpy_rate_to_angular_velocity(rpy);
        assert!((p - Mat3::IDENTITY).max_abs() < 1e-14, "{p:?}");
    }

    #[test]
    fn rpy_drift_matches_finite_differences_of_the_angles() {
        // A rotation moving as R(t) = R0 exp(t w0 + t^2/2 w1): its rpy(t) differentiated twice
        // numerically equals E^-1 (alpha - Edot rpy_dot) from omega, alpha at t = 0.
        let r0 = from_rpy(0.2, 0.4, -1.1);
        let w0 = Vec3::new(0.7, -0.2, 0.5);
        let w1 = Vec3::new(-0.3, 0.6, 0.1);
        let rot = |t: f64| {
            let phi = w0 * t + w1 * (t * t / 2.0);
            let n = phi.norm();
            if n == 0.0 {
                return r0;
            }
            r0 * egait_rbd::spatial::rotation::axis_angle(phi * (1.0 / n), n)
        };
        let h = 1e-4;
        let (rm, r, rp) = (to_rpy(&rot(-h)), to_rpy(&rot(0.0)), to_rpy(&rot(h)));
        let fd = (rp - r * 2.0 + rm) * (1.0 / (h * h));
        // Body-frame angular velocity w0, acceleration w1 (at t = 0, d/dt of the exponential
        // coordinates); world-frame omega = R0 w0, alpha = R0 w1.
        let analytic = rpy_drift(&r0, r0 * w0, r0 * w1);
        assert!((fd - analytic).max_abs() < 1e-6, "fd {fd:?} analytic {analytic:?}");
    }
}
