//! The essential model (eqs. 21-36): the CoM horizontal accelerations that put the ZMP of
//! the complete model exactly at the desired point.
//!
//! Pipeline at one state (Fig. 2 of the paper): `xi_d = f_d(theta)` (eq. 39) -> IK
//! `q = f^-1(xi_d)` (eq. 47) -> `qd = J_theta thetadot` (eq. 48) -> the columns of `J_theta`
//! (eq. 50) and `Jdot_theta thetadot` (eq. 51) -> the ground wrench affine in thetaddot
//! (eq. 27) -> the two ZMP conditions (eqs. 30-32) -> `(xddot, yddot)` (eq. 33).

use crate::desired::{DesiredMotion, DesiredSample};
use crate::error::EssentialError;
use crate::ground_wrench::{AffineWrench, JointMotion, by_parts_momentum_at_drift, by_parts_newton_euler};
use crate::warm_start::WarmStart;
use crate::zmp_path::ZmpPath;
use egait_kinematics::{
    IkOptions, TaskData, TaskModel, inverse_kinematics, joint_accelerations, joint_velocities,
};
use egait_rbd::{Data, Force, Model, RootJoint, Se3};
use std::sync::Arc;

/// How the ground wrench is assembled (both give the same numbers; a test proves it).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum WrenchMethod {
    /// Rate of momentum minus gravity: rows 1-6 without a backward pass (the default, faster).
    #[default]
    Momentum,
    /// The appendix's Newton-Euler "by parts" (eqs. A.1-A.3).
    NewtonEulerByParts,
}

/// The essential model of one step: a robot rooted at its stance sole, the desired motion of
/// its controlled variables and the desired ZMP.
#[derive(Clone, Debug)]
pub struct EssentialModel {
    task: Arc<TaskModel>,
    /// `q_c^d(theta)` (eq. 39).
    pub desired: DesiredMotion,
    /// `(p_x,d, p_y,d)` (eqs. 21-22).
    pub zmp: ZmpPath,
    /// How the ground wrench is assembled.
    pub method: WrenchMethod,
    /// Options of the IK solve at each evaluation (but for `estimate_condition`: the
    /// essential model reports no condition number, so it never estimates one).
    pub ik: IkOptions,
}

/// Every buffer an evaluation needs, and its results.
#[derive(Debug)]
pub struct EssentialData {
    /// IK and task-Jacobian workspace.
    pub task: TaskData,
    /// Dynamics workspace of the Newton-Euler ground wrench (the momentum form works in the
    /// task's workspace, on the poses the IK left there).
    pub rbd: Data,
    /// `xi_d`, `J_d` and their rates at the last state.
    pub desired: DesiredSample,
    /// Joint positions at the last state (the next IK solve starts from them, moved along
    /// the motion to second order: `warm_start`).
    pub q: Vec<f64>,
    /// Joint velocities (eq. 48).
    pub qd: Vec<f64>,
    /// Joint accelerations (eq. 25) for the accelerations returned.
    pub qdd: Vec<f64>,
    /// Columns of `J_theta` (eq. 50); only those with a non-zero thetaddot are current.
    pub j_theta: Vec<Vec<f64>>,
    /// `Jdot_theta thetadot` (eq. 51).
    pub j_theta_dot_theta_dot: Vec<f64>,
    /// The ground wrench, affine in thetaddot (eq. 27).
    pub wrench: AffineWrench,
    /// The desired ZMP at the last state.
    pub zmp_desired: [f64; 2],
    /// `thetaddot` at the last state: `[xddot, yddot, phiddot..]`.
    pub theta_ddot: Vec<f64>,
    /// Newton iterations of the last IK solve.
    pub ik_iterations: usize,
    /// Residual `max |xi(q) - xi_d|` of the last IK solve.
    pub ik_residual: f64,
    scratch: Vec<f64>,
    needed: Vec<bool>,
    warm_start: WarmStart,
}

impl EssentialModel {
    /// The essential model for `task` (rooted at the stance sole: fixed root, identity
    /// placement, so the world frame is Sigma0), with the desired motion and ZMP.
    ///
    /// The task (and the robot model inside it) is shared, not copied: a search builds one
    /// essential model per step and trial from the same `Arc<TaskModel>`; a `TaskModel`
    /// given by value is moved into a new `Arc`.
    pub fn new(
        task: impl Into<Arc<TaskModel>>,
        desired: DesiredMotion,
        zmp: ZmpPath,
    ) -> Result<EssentialModel, EssentialError> {
        let task = task.into();
        if desired.n_task() != task.n() {
            return Err(EssentialError::ControlledVariableCount {
                given: desired.variables.len(),
                needed: task.n() - 2,
            });
        }
        if desired.n_theta() > MAX_THETA {
            return Err(EssentialError::TooManyExternalVariables {
                given: desired.n_external,
                max: MAX_THETA - 2,
            });
        }
        // The momentum form takes moments about the world origin: it must be Sigma0.
        let fixed_at_identity =
            matches!(task.model().root_joint(), RootJoint::Fixed { placement } if placement == Se3::IDENTITY);
        if !fixed_at_identity {
            return Err(EssentialError::NotRootedAtStanceSole);
        }
        Ok(EssentialModel { task, desired, zmp, method: WrenchMethod::default(), ik: IkOptions::default() })
    }

    /// The task model (and through it the rooted robot).
    pub fn task(&self) -> &TaskModel {
        &self.task
    }

    /// The robot model rooted at the stance sole.
    pub fn model(&self) -> &Model {
        self.task.model()
    }

    /// Number of theta components, m + 2.
    pub fn n_theta(&self) -> usize {
        self.desired.n_theta()
    }

    /// Buffers for this model, with `q_warm` as the first IK start.
    pub fn data(&self, q_warm: &[f64]) -> EssentialData {
        let n = self.task.n();
        let nt = self.n_theta();
        EssentialData {
            task: TaskData::new(&self.task),
            rbd: Data::new(self.model()),
            desired: DesiredSample::new(n, nt),
            q: q_warm.to_vec(),
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
            j_theta: vec![vec![0.0; n]; nt],
            j_theta_dot_theta_dot: vec![0.0; n],
            wrench: AffineWrench::new(nt),
            zmp_desired: [0.0; 2],
            theta_ddot: vec![0.0; nt],
            ik_iterations: 0,
            ik_residual: 0.0,
            scratch: vec![0.0; n],
            needed: vec![true; nt],
            warm_start: WarmStart::new(n),
        }
    }

    /// The essential model (eq. 33, with eq. 35 for theta = q_f and eq. 36 for
    /// theta = (q_f, t)): `qddot_f = -A_f^-1 (A_phi phiddot + d_R)` at state `theta`,
    /// `theta_dot` and external accelerations `phi_ddot`. Leaves q, qd, qdd and the ground
    /// wrench of the complete model in `data`.
    pub fn accelerations(
        &self,
        data: &mut EssentialData,
        theta: &[f64],
        theta_dot: &[f64],
        phi_ddot: &[f64],
    ) -> Result<[f64; 2], EssentialError> {
        let nt = self.n_theta();
        assert!(
            theta.len() == nt && theta_dot.len() == nt && phi_ddot.len() == nt - 2,
            "theta has {nt} components"
        );
        self.joint_motion(data, theta, theta_dot, phi_ddot)?;
        let motion = JointMotion {
            q: &data.q,
            qd: &data.qd,
            j_theta: &[],
            j_theta_dot_theta_dot: &data.j_theta_dot_theta_dot,
        };
        // Borrow the needed columns without allocating: at most a handful of theta components.
        let mut columns: [Option<&[f64]>; MAX_THETA] = [None; MAX_THETA];
        for (c, slot) in columns.iter_mut().enumerate().take(nt) {
            if data.needed[c] {
                *slot = Some(&data.j_theta[c]);
            }
        }
        let motion = JointMotion { j_theta: &columns[..nt], ..motion };
        match self.method {
            // `joint_accelerations` has just left the poses, twists and drift accelerations
            // at (q, qd) in the task's workspace: the momentum form starts from them.
            WrenchMethod::Momentum => {
                by_parts_momentum_at_drift(self.model(), data.task.rbd_mut(), &motion, &mut data.wrench)
            }
            WrenchMethod::NewtonEulerByParts => by_parts_newton_euler(
                self.model(),
                &mut data.rbd,
                &motion,
                &mut data.scratch,
                &mut data.wrench,
            ),
        }
        let p = self.zmp.at(theta);
        data.zmp_desired = p;
        let conditions = zmp_conditions(&data.wrench, p, phi_ddot);
        let free = solve_free_accelerations(&conditions).ok_or_else(|| EssentialError::SingularAf {
            theta: theta.to_vec(),
            theta_dot: theta_dot.to_vec(),
            determinant: conditions.determinant(),
            zmp_x: p[0],
            zmp_y: p[1],
        })?;
        data.theta_ddot[0] = free[0];
        data.theta_ddot[1] = free[1];
        data.theta_ddot[2..].copy_from_slice(phi_ddot);
        joint_accelerations_of_needed_columns(data);
        Ok(free)
    }

    /// Eqs. (39), (47)-(51): q, qd, the needed columns of `J_theta` and `Jdot_theta thetadot`.
    fn joint_motion(
        &self,
        data: &mut EssentialData,
        theta: &[f64],
        theta_dot: &[f64],
        phi_ddot: &[f64],
    ) -> Result<(), EssentialError> {
        self.desired.evaluate(theta, theta_dot, &mut data.desired);
        // The condition number of J_xi is not reported here: not worth its dozen solves.
        let ik = IkOptions { estimate_condition: false, ..self.ik };
        // data.qd is still the previous evaluation's, at the previous solution data.q.
        data.warm_start.predict(
            &self.task,
            &mut data.task,
            &data.desired.xi,
            &mut data.q,
            &data.qd,
            ik.max_step,
        );
        let report = inverse_kinematics(&self.task, &mut data.task, &data.desired.xi, &mut data.q, &ik)
            .map_err(|source| EssentialError::InverseKinematics {
                theta: theta.to_vec(),
                source: Box::new(source),
            })?;
        data.ik_iterations = report.iterations;
        data.ik_residual = report.residual;
        let kin_err = |source| EssentialError::Kinematics { theta: theta.to_vec(), source };
        joint_velocities(&self.task, &mut data.task, &data.desired.xi_dot, &mut data.qd).map_err(kin_err)?;
        // x and y columns always; an external variable's column only if it accelerates
        // (the appendix's saving: phi = t has phiddot = 0).
        for c in 0..self.n_theta() {
            data.needed[c] = c < 2 || phi_ddot[c - 2] != 0.0;
            if data.needed[c] {
                joint_velocities(&self.task, &mut data.task, &data.desired.jd[c], &mut data.j_theta[c])
                    .map_err(kin_err)?;
            }
        }
        joint_accelerations(
            &self.task,
            &mut data.task,
            &data.qd,
            &data.desired.jd_dot_theta_dot,
            &mut data.j_theta_dot_theta_dot,
        )
        .map_err(kin_err)?;
        data.warm_start.motion_complete();
        Ok(())
    }
}

/// The largest number of theta components (x, y and up to six external variables).
pub const MAX_THETA: usize = 8;

/// The ZMP conditions (eqs. 30-32) as `A_f qddot_f + A_phi phiddot + d_R = 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZmpConditions {
    /// `A_f` (2 x 2).
    pub a_f: [[f64; 2]; 2],
    /// `A_phi phiddot` (2).
    pub a_phi_phi_ddot: [f64; 2],
    /// `d_R` (2).
    pub d_r: [f64; 2],
}

impl ZmpConditions {
    /// det(A_f).
    pub fn determinant(&self) -> f64 {
        self.a_f[0][0] * self.a_f[1][1] - self.a_f[0][1] * self.a_f[1][0]
    }
}

/// Eqs. (30)-(32): `p_x,d Fz + My = 0` (eq. 21) and `p_y,d Fz - Mx = 0` (eq. 22) with the
/// wrench of eq. (29) substituted, split into the CoM part `A_f`, the external part
/// `A_phi phiddot` and the rest `d_R`.
pub fn zmp_conditions(wrench: &AffineWrench, p: [f64; 2], phi_ddot: &[f64]) -> ZmpConditions {
    let row_x = |w: &Force| p[0] * w.linear.z() + w.angular.y();
    let row_y = |w: &Force| p[1] * w.linear.z() - w.angular.x();
    let (cx, cy) = (&wrench.columns[0], &wrench.columns[1]);
    let mut a_phi = [0.0; 2];
    for (column, &a) in wrench.columns[2..].iter().zip(phi_ddot) {
        if a != 0.0 {
            a_phi[0] += row_x(column) * a;
            a_phi[1] += row_y(column) * a;
        }
    }
    ZmpConditions {
        a_f: [[row_x(cx), row_x(cy)], [row_y(cx), row_y(cy)]],
        a_phi_phi_ddot: a_phi,
        d_r: [row_x(&wrench.constant), row_y(&wrench.constant)],
    }
}

/// Eq. (33): `qddot_f = -A_f^-1 (A_phi phiddot + d_R)`; `None` when `A_f` is singular
/// (relative to its scale).
pub fn solve_free_accelerations(c: &ZmpConditions) -> Option<[f64; 2]> {
    let det = c.determinant();
    let scale = c.a_f.iter().flatten().fold(0.0_f64, |m, e| m.max(e.abs()));
    if !det.is_finite() || det.abs() <= 1e-12 * scale * scale {
        return None;
    }
    let r = [-(c.a_phi_phi_ddot[0] + c.d_r[0]), -(c.a_phi_phi_ddot[1] + c.d_r[1])];
    Some([(c.a_f[1][1] * r[0] - c.a_f[0][1] * r[1]) / det, (-c.a_f[1][0] * r[0] + c.a_f[0][0] * r[1]) / det])
}

/// Eq. (25): `qdd = Jdot_theta thetadot + J_theta thetaddot`, from `Jdot_theta thetadot` and
/// the columns of `J_theta` paired with their thetaddot (a column left out has a zero
/// thetaddot). The essential model's accelerations use it, and so does a replay of other
/// CoM accelerations (the LIP's) on the same joint motion.
pub fn joint_accelerations_from_theta<'a>(
    qdd: &mut [f64],
    j_theta_dot_theta_dot: &[f64],
    columns: impl IntoIterator<Item = (&'a [f64], f64)>,
) {
    qdd.copy_from_slice(j_theta_dot_theta_dot);
    for (column, theta_ddot) in columns {
        for (qdd, j) in qdd.iter_mut().zip(column) {
            *qdd += j * theta_ddot;
        }
    }
}

/// Eq. (25) on the columns of `J_theta` the desired motion needs (the others are not
/// current and have a zero thetaddot).
fn joint_accelerations_of_needed_columns(data: &mut EssentialData) {
    let EssentialData { qdd, j_theta_dot_theta_dot, j_theta, theta_ddot, needed, .. } = data;
    let needed_columns = j_theta
        .iter()
        .zip(theta_ddot.iter())
        .zip(needed.iter())
        .filter(|(_, needed)| **needed)
        .map(|((column, a), _)| (column.as_slice(), *a));
    joint_accelerations_from_theta(qdd, j_theta_dot_theta_dot, needed_columns);
}

#[cfg(test)]
mod tests {
    use super::*;
    use egait_rbd::Vec3;

    /// A ground wrench whose CoM-acceleration columns cannot move the ZMP (both columns
    /// proportional: x and y push the same way) makes A_f singular: no acceleration is
    /// returned, rather than an infinite one.
    #[test]
    fn a_singular_a_f_gives_no_accelerations() {
        let column = Force::new(Vec3::new(1.0, -2.0, 0.0), Vec3::new(3.0, 0.0, 5.0));
        let wrench = AffineWrench {
            columns: vec![column, column * 2.0],
            constant: Force::new(Vec3::new(0.1, 0.2, 0.0), Vec3::new(0.0, 0.0, 400.0)),
        };
        let conditions = zmp_conditions(&wrench, [0.01, -0.02], &[]);
        assert_eq!(conditions.determinant(), 0.0);
        assert!(solve_free_accelerations(&conditions).is_none());
    }

    /// Eq. (33) solves eqs. (30)-(31): the accelerations it returns zero both ZMP conditions.
    #[test]
    fn free_accelerations_zero_the_zmp_conditions() {
        let wrench = AffineWrench {
            columns: vec![
                Force::new(Vec3::new(0.3, -26.0, 0.1), Vec3::new(40.0, 0.2, 1.5)),
                Force::new(Vec3::new(25.0, 0.4, -0.2), Vec3::new(0.1, 40.0, -0.7)),
                Force::new(Vec3::new(1.0, 2.0, 3.0), Vec3::new(4.0, 5.0, 6.0)),
            ],
            constant: Force::new(Vec3::new(2.0, -3.0, 0.5), Vec3::new(0.5, 0.1, 398.0)),
        };
        let (p, phi_ddot) = ([0.03, -0.01], [0.7]);
        let c = zmp_conditions(&wrench, p, &phi_ddot);
        let a = solve_free_accelerations(&c).expect("regular A_f");
        let w = wrench.evaluate(&[a[0], a[1], phi_ddot[0]]);
        // Eqs. (21)-(22) on the resulting wrench.
        assert!((p[0] * w.linear.z() + w.angular.y()).abs() < 1e-12);
        assert!((p[1] * w.linear.z() - w.angular.x()).abs() < 1e-12);
    }
}
