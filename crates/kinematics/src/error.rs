//! Errors of task-model construction, of the Jacobian maps and of the inverse kinematics.

use std::fmt;

/// Why a [`crate::TaskModel`] cannot be built for a model and a choice of frames.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TaskModelError {
    /// A frame name is not in the model.
    #[error("no link or frame named `{name}` for the {role}; available: {}", .available.join(", "))]
    UnknownFrame {
        /// "pelvis" or "swing sole".
        role: &'static str,
        /// The requested name.
        name: String,
        /// The model's frames.
        available: Vec<String>,
    },
    /// The model has a free-flyer root; task coordinates need it rooted, fixed, at the
    /// stance sole.
    #[error(
        "the model is rooted at `{root}` with a free-flyer joint; task coordinates need the model rooted with a fixed root at the stance sole (Rooting::fixed)"
    )]
    FreeFlyerRoot {
        /// The root frame.
        root: String,
    },
    /// The pelvis is not strictly between the two soles on the leg chain.
    #[error(
        "the pelvis `{pelvis}` is not on the chain from the stance sole `{stance}` to the swing sole `{swing}` (strictly between them): its orientation would not be a coordinate the legs control"
    )]
    PelvisOffChain {
        /// The stance sole (the model's root).
        stance: String,
        /// The pelvis frame.
        pelvis: String,
        /// The swing sole frame.
        swing: String,
    },
    /// The legs do not have the 12 joints that make xi square.
    #[error(
        "xi is not square: the leg chain `{stance}` -> `{pelvis}` -> `{swing}` (stance sole -> pelvis -> swing sole) has {} joints ({to_pelvis} from the stance sole to the pelvis, {to_swing} from the pelvis to the swing sole: {}), but the legs control {needed} task coordinates (CoM 3, swing-sole pose 6, pelvis orientation 3) and need exactly {needed} joints, e.g. 6 per leg",
        .joints.len(),
        .joints.join(", ")
    )]
    LegsNotSquare {
        /// The stance sole (the model's root).
        stance: String,
        /// The pelvis frame.
        pelvis: String,
        /// The swing sole frame.
        swing: String,
        /// The joints on the chain, stance sole first.
        joints: Vec<String>,
        /// How many of them lie between the stance sole and the pelvis.
        to_pelvis: usize,
        /// How many lie between the pelvis and the swing sole.
        to_swing: usize,
        /// How many are needed (12).
        needed: usize,
    },
}

/// One joint's part in a joint motion.
#[derive(Debug, Clone, PartialEq)]
pub struct JointWeight {
    /// Index of the joint in `q`.
    pub joint: usize,
    /// Its name.
    pub name: String,
    /// Its component in the unit joint motion.
    pub weight: f64,
}

/// The joint motion closest to the null space of `J_xi` (the direction `J_xi` nearly loses):
/// what makes it singular, e.g. a stance knee at full stretch.
#[derive(Debug, Clone, PartialEq)]
pub enum NearNullMotion {
    /// The leg joints that move most in it: up to three with a weight of at least 0.1 in
    /// the unit motion, largest first, the sign chosen so that the largest is positive.
    Joints(Vec<JointWeight>),
    /// It could not be computed (a non-finite Jacobian).
    Unknown,
}

impl NearNullMotion {
    /// The joints that move most, largest first (none when unknown).
    pub fn joints(&self) -> &[JointWeight] {
        match self {
            NearNullMotion::Joints(joints) => joints,
            NearNullMotion::Unknown => &[],
        }
    }
}

impl fmt::Display for NearNullMotion {
    /// `LKneePitch +0.82, LHipPitch -0.41`, or `unknown (non-finite Jacobian)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NearNullMotion::Unknown => f.write_str("unknown (non-finite Jacobian)"),
            NearNullMotion::Joints(joints) => {
                for (k, j) in joints.iter().enumerate() {
                    let separator = if k == 0 { "" } else { ", " };
                    write!(f, "{separator}{} {:+.2}", j.name, j.weight)?;
                }
                Ok(())
            }
        }
    }
}

/// Why `J_xi` cannot be used to map task velocities or accelerations to joint ones.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KinematicsError {
    /// `J_xi` is singular at the configuration (e.g. a stance knee at full stretch).
    #[error(
        "J_xi is singular at this configuration: smallest LU pivot {relative_pivot:.3e} of its largest entry; near-null joint motion: {near_null}"
    )]
    SingularJacobian {
        /// Smallest pivot of the LU factorisation over the largest entry of the matrix.
        relative_pivot: f64,
        /// The joints that move most in the near-null motion, with their weights.
        near_null: NearNullMotion,
    },
    /// No Jacobian was factored yet.
    #[error("J_xi has not been evaluated: call task_jacobian or inverse_kinematics first")]
    NotFactored,
}

/// Why the Newton-Raphson inverse kinematics stopped without a solution.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IkFailure {
    /// `J_xi` is singular at the iterate (smallest pivot below the threshold) and the damped
    /// step does not lower the residual either.
    #[error(
        "J_xi is singular (smallest LU pivot {relative_pivot:.3e} of its largest entry; near-null joint motion: {near_null}), e.g. a knee at full stretch"
    )]
    SingularJacobian {
        /// Smallest pivot of the LU factorisation over the largest entry of `A`.
        relative_pivot: f64,
        /// The joints that move most in the near-null motion.
        near_null: NearNullMotion,
    },
    /// Neither the Newton step nor a damped step lowers the residual: the target is out of
    /// reach from here (typically a leg at full stretch).
    #[error(
        "no Newton or damped step lowers the residual, so xi_d looks unreachable from here (condition number {condition:.3e}; near-null joint motion: {near_null})"
    )]
    Unreachable {
        /// The condition-number estimate of `J_xi` at the last iterate.
        condition: f64,
        /// The joints that move most in the near-null motion.
        near_null: NearNullMotion,
    },
    /// The residual still exceeds the tolerance after the maximum number of iterations
    /// (a large condition number says the iterates crawl along a singularity: out of reach).
    #[error(
        "no convergence in {max_iterations} iterations (tolerance {tolerance:e}; condition number of J_xi at the last iterate {condition:.3e})"
    )]
    MaxIterations {
        /// The iteration limit.
        max_iterations: usize,
        /// The tolerance on max |xi - xi_d|.
        tolerance: f64,
        /// The condition-number estimate of `J_xi` at the last iterate.
        condition: f64,
    },
    /// An input or an evaluated quantity is NaN or infinite.
    #[error("{what} is not finite")]
    NonFinite {
        /// What was not finite.
        what: &'static str,
    },
    /// The solution leaves a joint's URDF limits and the options make that an error.
    #[error(
        "the solution puts joint `{joint}` at {value:.6} beyond its limits [{lower}, {upper}] by {excess:+.6}"
    )]
    JointLimit {
        /// The joint's name.
        joint: String,
        /// The joint value.
        value: f64,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
        /// Signed excess: negative below the lower limit, positive above the upper.
        excess: f64,
    },
}

/// A failed inverse-kinematics solve: why, where the residual is largest, and how far it got.
/// On failure the joint vector holds the last accepted iterate (the one with the smallest
/// residual).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "inverse kinematics failed after {iterations} iteration(s): {reason}; largest residual: {coordinate_name} (xi_d - xi = {residual:+.3e}, norm of the whole residual {residual_norm:.3e})"
)]
pub struct IkError {
    /// Why it stopped.
    pub reason: IkFailure,
    /// Index in xi of the coordinate with the largest residual.
    pub coordinate: usize,
    /// Its name (`"com_z"`, `"q_TrunkYaw"`, ...).
    pub coordinate_name: String,
    /// Its residual `xi_d - xi` (angles wrapped to (-pi, pi]).
    pub residual: f64,
    /// Euclidean norm of the whole residual.
    pub residual_norm: f64,
    /// Newton iterations performed.
    pub iterations: usize,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_near_null_motion_reads_as_joint_weights() {
        let knee = JointWeight { joint: 3, name: "LKneePitch".to_owned(), weight: 0.8213 };
        let hip = JointWeight { joint: 2, name: "LHipPitch".to_owned(), weight: -0.4109 };
        let motion = NearNullMotion::Joints(vec![knee, hip]);
        assert_eq!(motion.to_string(), "LKneePitch +0.82, LHipPitch -0.41");
        assert_eq!(motion.joints()[1].joint, 2);
        assert_eq!(NearNullMotion::Unknown.to_string(), "unknown (non-finite Jacobian)");
        assert!(NearNullMotion::Unknown.joints().is_empty());
    }
}
