//! Rigid-body dynamics from any URDF, for robots rooted where the physics is: at the stance
//! sole.
//!
//! A URDF becomes a kinematic tree rooted at any link or frame (fixed or free-flyer root);
//! every joint value keeps its URDF meaning in every rooting, so one joint vector drives
//! them all. Over an immutable [`Model`] and a preallocated [`Data`] the algorithms compute
//! forward kinematics, inverse dynamics (RNEA, with the root wrench: rooted at a sole, the
//! ground wrench `F0, M0` of the essential-model paper's eq. 7), the joint-space inertia
//! matrix (CRBA), the CoM with its Jacobian and drift, frame Jacobians and drifts, spatial
//! momentum and its rate, energies, and the ZMP. None of them allocates.
//!
//! ```
//! use egait_rbd::{Data, Model, Rooting, robots::ROMEO_URDF, rnea, zmp};
//!
//! // ROMEO standing on its left sole, which is the world frame (Sigma0).
//! let model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("l_sole"))?;
//! let mut data = Data::new(&model);
//! let n = model.nq();
//! assert_eq!(n, 31);
//! let (q, qd, qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
//! rnea(&model, &mut data, &q, &qd, &qdd);
//! // Standing still, the ground carries the whole weight ...
//! let ground = data.root_wrench;
//! assert!((ground.linear.z() - model.total_mass() * 9.81).abs() < 1e-9);
//! // ... and the ZMP is under the CoM.
//! let com = egait_rbd::center_of_mass(&model, &mut data, &q);
//! let p = zmp(&ground)?;
//! assert!((p[0] - com.x()).abs() < 1e-12 && (p[1] - com.y()).abs() < 1e-12);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

pub mod algorithms;
pub mod data;
pub mod error;
pub mod joint;
pub mod model;
mod passes;
pub mod robots;
pub mod spatial;
pub mod text_file;
mod tree;
pub mod urdf;

pub use algorithms::com::{
    center_of_mass, com_acceleration, com_drift, com_jacobian, com_velocity, subtree_moments,
};
pub use algorithms::crba::crba;
pub use algorithms::frames::{frame_acceleration, frame_jacobian, frame_pose, frame_velocity};
pub use algorithms::kinematics::{
    body_drift, body_twists, forward_kinematics, forward_kinematics_acceleration, forward_kinematics_drift,
    forward_kinematics_velocity,
};
pub use algorithms::momentum::{
    kinetic_energy, momentum_matrix, momentum_rate, potential_energy, spatial_momentum,
};
pub use algorithms::rnea::{bias_forces, rnea, rnea_with_external_forces};
pub use algorithms::zmp::{ZmpError, wrench_at_point, zmp};
pub use data::{Data, RootState};
pub use error::RbdError;
pub use joint::{JointKind, JointModel};
pub use model::{Frame, FrameId, JointInfo, Model, RootJoint, RootOffset, Rooting, STANDARD_GRAVITY};
pub use spatial::{Force, Inertia, Mat3, Motion, Se3, Vec3};
pub use urdf::{JointLimits, ModelWarning, UrdfRobot, position_limit_excess};
