//! From a spec to the typed problem the algorithms take: the one place that turns spec
//! shapes (RON tuples, `impact: bool`, `ZmpSpec`) into [`crate::problem`] types.

use super::types::{GaitSpec, SoleFrame as SpecSole, StepSpec, ZmpSpec};
use crate::footsteps::FootstepError;
use crate::problem::{
    Contact, DesiredZmp, GaitProblem, ImpactModel, PelvisTarget, ProblemError, Sampling, Step, Swing,
};
use crate::robot::{RobotError, RobotSetup, SoleFrame, WalkingRobot};
use egait_rbd::urdf::UrdfRobot;

/// Why a spec could not become a problem (exit code 2 in the CLI: the input is at fault).
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    /// The robot does not suit walking as the spec describes it.
    #[error(transparent)]
    Robot(#[from] RobotError),
    /// The problem's own checks refused it (a spec that passed [`super::validate`] does not
    /// get here).
    #[error(transparent)]
    Problem(#[from] ProblemError),
    /// A periodic gait was asked of a walk spec.
    #[error(
        "the spec is a walk (it has a `walk` block): it has no periodic gait; build it with `GaitSpec::to_run` (or `walk_on`)"
    )]
    IsAWalk,
    /// A walk was asked of a spec without a `walk` block.
    #[error(
        "the spec has no `walk` block: it is a periodic gait; build it with `GaitSpec::to_run` (or `to_problem`)"
    )]
    NotAWalk,
    /// A walk spec sets a field a walk does not take (a periodic gait's), or an override that
    /// does not fit the plan.
    #[error("`{field}` = {value}: {message}; accepted: {accepted}")]
    Walk {
        /// The spec field.
        field: String,
        /// Its value.
        value: String,
        /// What is wrong.
        message: String,
        /// What would be accepted.
        accepted: String,
    },
    /// The `optimize` or `sweep` block cannot be posed (a spec that passed
    /// [`super::validate`] does not get here).
    #[error("`{field}`: {source}")]
    Optimize {
        /// The spec field the error is about.
        field: String,
        /// Why.
        source: crate::optimize::OptimizeError,
    },
    /// The footstep plan cannot be made.
    #[error("`{field}`: {source}")]
    Footsteps {
        /// The spec field the error is about (`walk.footsteps.steps[2]`).
        field: String,
        /// Why.
        source: FootstepError,
    },
}

impl GaitSpec {
    /// How the spec sets the robot up: pelvis, soles, gravity, mirror pairs.
    pub fn robot_setup(&self) -> RobotSetup {
        let sole = |s: &SpecSole| match s {
            SpecSole::Frame(name) => SoleFrame::Frame(name.clone()),
            SpecSole::Offset { link, xyz } => {
                SoleFrame::Offset { link: link.clone(), xyz: [xyz.0, xyz.1, xyz.2] }
            }
        };
        RobotSetup {
            pelvis: self.pelvis.clone(),
            left_sole: sole(&self.soles.left),
            right_sole: sole(&self.soles.right),
            gravity: self.gravity,
            mirror_pairs: self.mirror_pairs.clone(),
        }
    }

    /// The periodic gait the spec describes, on `urdf` (the robot the spec names, loaded).
    /// A walk spec is refused ([`BuildError::IsAWalk`]): [`GaitSpec::to_run`] builds either.
    pub fn to_problem(&self, urdf: &UrdfRobot) -> Result<GaitProblem, BuildError> {
        if self.is_walk() {
            return Err(BuildError::IsAWalk);
        }
        let robot = WalkingRobot::new(urdf, &self.robot_setup())?;
        self.problem_on(robot)
    }

    /// The periodic gait the spec describes, on a robot already set up (e.g. shared between
    /// the problems of a sweep). The robot's set-up stands: the spec's pelvis, soles, gravity
    /// and mirror pairs ([`GaitSpec::robot_setup`]) are not read again. A walk spec is
    /// refused ([`BuildError::IsAWalk`]; [`GaitSpec::walk_on`] builds it).
    pub fn problem_on(
        &self,
        robot: impl Into<std::sync::Arc<WalkingRobot>>,
    ) -> Result<GaitProblem, BuildError> {
        if self.is_walk() {
            return Err(BuildError::IsAWalk);
        }
        let steps: Vec<Step> = self.steps.iter().map(step).collect();
        let builder = GaitProblem::builder(robot);
        let builder = match steps.as_slice() {
            [one] => builder.step(one.clone()),
            [first, second] => builder.steps(first.clone(), second.clone()),
            _ => {
                return Err(ProblemError::Count { field: "steps", value: steps.len(), min: 1, max: 2 }.into());
            }
        };
        Ok(builder
            .first_stance(self.first_stance)
            .phase(self.phase)
            .model(self.model)
            .impact(impact(self.impact))
            .solver(self.solver.clone())
            .contact(contact(self))
            .sampling(Sampling { period: self.sample_period, steps: self.output_steps })
            .enforce(self.fail_on)
            .build()?)
    }
}

/// `impact: bool` as the exchange's model.
pub(super) fn impact(rigid: bool) -> ImpactModel {
    if rigid { ImpactModel::Rigid } else { ImpactModel::KeepVelocities }
}

/// The spec's sole polygon, margin and friction.
pub(super) fn contact(spec: &GaitSpec) -> Contact {
    Contact {
        sole_polygon: spec.sole_polygon.iter().map(|&(x, y)| [x, y]).collect(),
        zmp_margin: spec.zmp_margin,
        friction: spec.friction,
    }
}

/// A spec step as a problem step.
pub(super) fn step(s: &StepSpec) -> Step {
    Step {
        length: s.length,
        width: s.width,
        duration: s.duration,
        com_height: s.com_height,
        com_bump: s.com_bump,
        swing: Swing { height: s.swing_height, shape: s.swing, landing_velocity: s.landing_velocity },
        foot_yaw: s.foot_yaw_end,
        zmp: match s.zmp {
            ZmpSpec::Fixed(x, y) => DesiredZmp::Fixed { x, y },
            ZmpSpec::Path { x, y } => DesiredZmp::Path { x: [x.0, x.1], y: [y.0, y.1, y.2] },
        },
        pelvis: PelvisTarget { roll: s.pelvis_end.0, pitch: s.pelvis_end.1, yaw: s.pelvis_end.2 },
        upper_body: s.upper_body.clone(),
    }
}
