//! Errors of the essential model and of a step's integration.

use egait_kinematics::{IkError, KinematicsError};

/// Why the essential model could not be evaluated at a state.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EssentialError {
    /// The desired configuration is out of the robot's reach (eq. 47 has no solution).
    #[error("inverse kinematics failed at theta = {theta:?}: {source}")]
    InverseKinematics {
        /// The state (x, y, phi..) where it happened.
        theta: Vec<f64>,
        /// The IK failure (which coordinate, residual, iterations, why).
        source: Box<IkError>,
    },
    /// `J_xi` is singular at the desired configuration (eqs. 48-49).
    #[error("J_xi is singular at theta = {theta:?}: {source}")]
    Kinematics {
        /// The state where it happened.
        theta: Vec<f64>,
        /// The kinematic failure.
        source: KinematicsError,
    },
    /// `A_f` of eq. (32) is singular: the CoM horizontal accelerations cannot move the ZMP.
    #[error(
        "A_f of eq. (32) is singular at theta = {theta:?}, thetadot = {theta_dot:?} (determinant {determinant:e}, ZMP ({zmp_x}, {zmp_y})): the ZMP cannot be placed from this state"
    )]
    SingularAf {
        /// The state.
        theta: Vec<f64>,
        /// Its rate.
        theta_dot: Vec<f64>,
        /// det(A_f).
        determinant: f64,
        /// Desired ZMP x.
        zmp_x: f64,
        /// Desired ZMP y.
        zmp_y: f64,
    },
    /// The model was built with inconsistent pieces.
    #[error("essential model set-up: {0}")]
    Setup(String),
}
