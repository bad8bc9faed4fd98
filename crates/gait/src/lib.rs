//! Periodic walking gaits with the essential model: support exchange (the left/right
//! relabeling E of eq. 3 and the rigid impact map of eq. 4), the step map, the periodic-orbit
//! search and contact feasibility, all taking a typed [`problem::GaitProblem`]; footstep
//! plans from standing to standing ([`footsteps`]); and, behind the default feature `spec`,
//! the RON gait spec that describes one.
//!
//! A periodic gait in code: the paper's Case I on the embedded ROMEO, four steps sampled on
//! the complete model.
//!
//! ```
//! use egait_gait::problem::{GaitProblem, JointTarget, Step};
//! use egait_gait::robot::{RobotSetup, WalkingRobot};
//! use egait_rbd::{robots::ROMEO_URDF, urdf::UrdfRobot};
//!
//! let urdf = UrdfRobot::from_str(ROMEO_URDF)?;
//! let robot = WalkingRobot::new(&urdf, &RobotSetup::romeo())?;
//! // S = 0.3 m, D = 0.15 m, T = 0.5 s, z0 = 0.65 m, hz = 0.05 m; the arms of Table 2.
//! let mut step = Step::new(0.3, 0.15, 0.5, 0.65, 0.05);
//! for (joint, q) in [
//!     ("RShoulderPitch", 1.7), ("RShoulderYaw", 0.2), ("RElbowYaw", 0.05),
//!     ("LShoulderPitch", 1.7), ("LShoulderYaw", -0.2), ("LElbowYaw", -0.05),
//! ] {
//!     step = step.with_joint(joint, JointTarget::Constant(q));
//! }
//! let problem = GaitProblem::builder(robot).step(step).build()?;
//! let gait = egait_gait::run::generate(&problem)?;
//! // The step map closes on itself ...
//! let periodic = gait.periodic.as_ref().expect("a periodic gait");
//! assert!(periodic.converged && periodic.residual < 1e-10);
//! // ... near the paper's x-* = [0.147532, 0.075440, 0.663698, 0.189616] ...
//! let v = periodic.end_state.velocity;
//! assert!((v[0] - 0.663698).abs() < 0.01 * 0.663698);
//! // ... and the complete model's ZMP (an independent RNEA) sits on the desired point.
//! assert!(gait.feasibility.zmp_max_error < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The same from the shipped spec (feature `spec`):
//!
//! ```
//! # #[cfg(feature = "spec")] {
//! use egait_gait::spec::{DEFAULT_SPEC, DEFAULT_SPEC_NAME, load_spec_str};
//!
//! let (spec, urdf, _warnings) = load_spec_str(DEFAULT_SPEC, DEFAULT_SPEC_NAME)?;
//! let gait = egait_gait::run::generate(&spec.to_problem(&urdf)?)?;
//! let periodic = gait.periodic.expect("a periodic gait");
//! assert!((periodic.end_state.velocity[0] - 0.663698).abs() < 0.01 * 0.663698);
//! # }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

pub mod double_support;
pub mod exchange;
pub mod feasibility;
pub mod footsteps;
mod guess;
pub mod optimize;
pub mod plan;
mod polygon;
pub mod problem;
pub mod result;
pub mod robot;
pub mod run;
pub mod sampling;
pub mod search;
pub mod setup;
pub mod shooting;
#[cfg(feature = "spec")]
pub mod spec;
pub mod symmetry;
mod tree_path;
pub mod walking;

pub use problem::{GaitProblem, Step, WalkProblem};
pub use result::{
    CoMState, Feasibility, FeetFeasibility, FootFeasibility, FootWrenches, Footprint, GaitResult, GroundPose,
    ImpactCheck, JointSide, PeriodicReport, PhaseSupport, Pose, Sample, Side, Stance, Support, WalkPhase,
    WalkReport, Wrench,
};
pub use robot::{RobotSetup, SoleFrame, WalkingRobot};
#[cfg(feature = "spec")]
pub use spec::{
    DEFAULT_SPEC, DEFAULT_SPEC_NAME, GaitSpec, SpecError, SpecWarning, load_spec, load_spec_str, parse_spec,
};
pub use symmetry::{Mirror, SymmetryError, mirror_state};
