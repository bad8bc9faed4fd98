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
    /// The desired motion does not give one controlled variable per task coordinate
    /// besides the CoM's x and y.
    #[error(
        "essential model set-up: the desired motion has {given} controlled variables but the task needs {needed}"
    )]
    ControlledVariableCount {
        /// Controlled variables of the desired motion.
        given: usize,
        /// What the task needs (its coordinates less the CoM's x and y).
        needed: usize,
    },
    /// The desired motion uses more external variables than the model supports.
    #[error("essential model set-up: {given} external variables; at most {max} are supported")]
    TooManyExternalVariables {
        /// External variables of the desired motion.
        given: usize,
        /// The most supported.
        max: usize,
    },
    /// The robot is not rooted, fixed with identity placement, at its stance sole (the
    /// momentum form takes moments about the world origin, which must be Sigma0).
    #[error(
        "essential model set-up: the robot must be rooted (fixed, identity placement) at its stance sole"
    )]
    NotRootedAtStanceSole,
    /// A step is integrated with another number of external profiles than the desired
    /// motion uses.
    #[error("essential model set-up: {given} external variables given, the desired motion uses {used}")]
    ExternalProfileCount {
        /// External profiles given.
        given: usize,
        /// External variables the desired motion uses.
        used: usize,
    },
}
