//! Task-space coordinates of a humanoid rooted at its stance sole, their Jacobian and drift,
//! and Newton-Raphson inverse kinematics: section 4 of the essential-model paper
//! (De-León-Gómez et al., 2018).
//!
//! The controlled variables are `xi = [CoM x, y, z, swing-sole position, swing-sole
//! roll/pitch/yaw, pelvis roll/pitch/yaw, every remaining joint]` in Sigma0, the stance sole
//! frame (eq. 37; section 6's choice for ROMEO). A [`TaskModel`] finds the legs (the chain
//! stance sole -> pelvis -> swing sole, 12 joints) in a model rooted at the stance sole; a
//! [`TaskData`] holds every buffer, so that after set-up nothing allocates:
//!
//! - [`task_coordinates`]: xi(q), eq. (37);
//! - [`task_jacobian`]: `J_xi` (eq. 40), factored; [`task_jacobian_matrix`] the full matrix;
//! - [`task_drift`]: `Jdot_xi qd` (eq. 41);
//! - [`joint_velocities`], [`joint_accelerations`], [`solve_task_jacobian`]: eqs. (48)-(50);
//! - [`inverse_kinematics`]: `q = f^-1(xi_d)`, eq. (47), warm-started.
//!
//! `J_xi = [[A, B], [0, I]]` (columns legs first): every `J_xi^-1` is one 12 x 12 LU of the
//! leg block ([`LinearSolver::Block`]); [`LinearSolver::Dense`] uses faer's LU of the whole
//! matrix instead.
//!
//! ```
//! use egait_kinematics::{
//!     COM_X, COM_Z, IkOptions, TaskData, TaskModel, inverse_kinematics, joint_velocities,
//!     task_coordinates,
//! };
//! use egait_rbd::{Model, Rooting, robots::ROMEO_URDF};
//!
//! // ROMEO on its left sole (Sigma0), swinging the right one.
//! let model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("l_sole"))?;
//! let task = TaskModel::new(&model, "body", "r_sole")?;
//! let mut data = TaskData::new(&task);
//!
//! // A walking posture, knees bent.
//! let mut q = vec![0.0; task.n()];
//! for leg in ["L", "R"] {
//!     q[model.joint_index(&format!("{leg}HipPitch"))?] = -0.35;
//!     q[model.joint_index(&format!("{leg}KneePitch"))?] = 0.7;
//!     q[model.joint_index(&format!("{leg}AnklePitch"))?] = -0.35;
//! }
//! // Ask for the CoM 3 cm forward and 1 cm lower, the rest as it is.
//! let mut xi_d = task_coordinates(&task, &mut data, &q).to_vec();
//! xi_d[COM_X] += 0.03;
//! xi_d[COM_Z] -= 0.01;
//! let report = inverse_kinematics(&task, &mut data, &xi_d, &mut q, &IkOptions::default())?;
//! assert!(report.residual <= 1e-12);
//! println!("{} iterations, cond(J_xi) ~ {:.1}", report.iterations, report.condition);
//!
//! // At the solution J_xi is factored: joint velocities for a CoM moving at 0.4 m/s.
//! let mut xi_dot = vec![0.0; task.n()];
//! xi_dot[COM_X] = 0.4;
//! let mut qd = vec![0.0; task.n()];
//! joint_velocities(&task, &mut data, &xi_dot, &mut qd)?;
//!
//! let xi = task_coordinates(&task, &mut data, &q);
//! assert!((xi[COM_X] - xi_d[COM_X]).abs() <= 1e-12);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

mod coordinates;
mod error;
mod ik;
mod jacobian;
mod lu;
mod maps;
mod workspace;

pub use coordinates::{
    COM_X, COM_Y, COM_Z, Coordinate, FIRST_JOINT, N_TASK, PELVIS_PITCH, PELVIS_ROLL, PELVIS_YAW, SWING_PITCH,
    SWING_ROLL, SWING_X, SWING_Y, SWING_YAW, SWING_Z, TaskModel,
};
pub use error::{IkError, IkFailure, JointWeight, KinematicsError, NearNullMotion, TaskModelError};
pub use ik::{IkOptions, IkReport, JointLimitPolicy, LimitViolation, inverse_kinematics, wrap_angle};
pub use jacobian::{
    angular_velocity_to_rpy_rate, rpy_rate_map_drift, task_coordinates, task_drift, task_jacobian,
    task_jacobian_matrix,
};
pub use maps::{joint_accelerations, joint_velocities, solve_task_jacobian, task_jacobian_condition};
pub use workspace::{LinearSolver, TaskData};
