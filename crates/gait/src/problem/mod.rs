//! A periodic gait problem, typed: what the algorithms ([`crate::search`], [`crate::run`])
//! take. Build one in code with [`GaitProblem::builder`], or from a RON spec with
//! `GaitSpec::to_problem` (feature `spec`).
//!
//! The parts are problem-independent on purpose: a [`Step`], the [`Contact`], the
//! [`SolverOptions`] and the robot ([`crate::robot::WalkingRobot`]) are what a walk from
//! standing to standing along a footstep plan will be made of too, beside the periodic
//! [`GaitProblem`].
//!
//! ```
//! use egait_gait::problem::{DesiredZmp, GaitProblem, Step};
//! use egait_gait::robot::{RobotSetup, WalkingRobot};
//! use egait_rbd::urdf::UrdfRobot;
//! use egait_rbd::robots::ROMEO_URDF;
//!
//! let urdf = UrdfRobot::from_str(ROMEO_URDF)?;
//! let robot = WalkingRobot::new(&urdf, &RobotSetup::romeo())?;
//! let problem = GaitProblem::builder(robot)
//!     .step(Step::new(0.3, 0.15, 0.5, 0.65, 0.05).with_zmp(DesiredZmp::Fixed { x: 0.02, y: 0.0 }))
//!     .build()?;
//! assert_eq!(problem.steps().len(), 1);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod builder;
mod check;
pub(crate) mod cost;
mod options;
pub mod paper;
mod step;
mod walk;

pub use builder::{GaitProblem, GaitProblemBuilder};
pub use check::{Inconsistency, MAX_OUTPUT_STEPS, MAX_SEGMENTS, PolygonDefect, ProblemError, polygon_defect};
pub use cost::{MAX_SAMPLE_MEMORY, MAX_SAMPLES};
pub use options::{
    Contact, Enforce, ImpactModel, Phase, ReducedModel, Sampling, SearchMethod, SolverOptions, SymmetryMethod,
};
pub use step::{DesiredZmp, JointTarget, PelvisTarget, Step, Swing, SwingShape};
pub use walk::{
    DEFAULT_DOUBLE_SUPPORT, DEFAULT_REST_DOUBLE_SUPPORT, PlannedPhase, WalkProblem, WalkProblemBuilder,
    WalkStep,
};
