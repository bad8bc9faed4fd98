//! The robot as the gait needs it: one rooted model per stance (fixed at that sole, for the
//! single-support dynamics and the task coordinates) and one free-flyer model per sole (for
//! the impact of that foot landing), plus the mirror E.

use crate::result::Stance;
use crate::spec::{GaitSpec, SoleFrame};
use crate::symmetry::{Mirror, SymmetryError};
use egait_kinematics::{TaskModel, TaskModelError};
use egait_rbd::urdf::{JointType, UrdfJoint, UrdfLink, UrdfRobot};
use egait_rbd::{Inertia, Model, RbdError, Rooting, Se3, Vec3};

/// Why the robot could not be set up for walking.
#[derive(Debug, thiserror::Error)]
pub enum RobotError {
    /// Loading or rooting the URDF failed.
    #[error(transparent)]
    Model(#[from] RbdError),
    /// The legs do not make the task coordinates square, or a frame is missing.
    #[error(transparent)]
    Task(#[from] TaskModelError),
    /// The mirror E could not be derived.
    #[error(transparent)]
    Symmetry(#[from] SymmetryError),
}

/// The models of one stance.
#[derive(Clone, Debug)]
pub struct StanceModel {
    /// Which foot stands.
    pub stance: Stance,
    /// Robot rooted (fixed) at the stance sole, task coordinates with the other sole swinging.
    pub task: TaskModel,
    /// Robot with a free-flyer root at this stance's sole: the landing model of the impact
    /// that starts this stance.
    pub landing: Model,
}

/// Everything about the robot a gait needs.
#[derive(Clone, Debug)]
pub struct WalkingRobot {
    /// Standing on the left sole.
    pub left: StanceModel,
    /// Standing on the right sole.
    pub right: StanceModel,
    /// The relabeling E.
    pub mirror: Mirror,
    /// Names of the sole frames (left, right) in the models.
    pub sole_names: [String; 2],
}

/// Adds a massless frame `name` to `link` at `xyz` (link axes): a sole given as link +
/// offset becomes a frame like any other.
fn add_frame(robot: &mut UrdfRobot, name: &str, link: &str, xyz: (f64, f64, f64)) -> Result<(), RbdError> {
    let parent = robot.link_index(link).ok_or_else(|| RbdError::UnknownFrame {
        name: link.to_owned(),
        available: robot.links.iter().map(|l| l.name.clone()).collect(),
    })?;
    robot.links.push(UrdfLink { name: name.to_owned(), inertia: Inertia::ZERO, collisions: Vec::new() });
    robot.joints.push(UrdfJoint {
        name: format!("{name}_joint"),
        kind: JointType::Fixed,
        parent,
        child: robot.links.len() - 1,
        origin: Se3::from_translation(Vec3::new(xyz.0, xyz.1, xyz.2)),
        axis: Vec3::ZERO,
        limits: None,
    });
    Ok(())
}

fn sole_name(robot: &mut UrdfRobot, sole: &SoleFrame, generated: &str) -> Result<String, RbdError> {
    match sole {
        SoleFrame::Frame(name) => Ok(name.clone()),
        SoleFrame::Offset { link, xyz } => {
            add_frame(robot, generated, link, *xyz)?;
            Ok(generated.to_owned())
        }
    }
}

impl WalkingRobot {
    /// Builds the stance models for `robot` as the spec describes it (soles, pelvis, gravity,
    /// mirror pairs).
    pub fn new(robot: &UrdfRobot, spec: &GaitSpec) -> Result<WalkingRobot, RobotError> {
        let mut robot = robot.clone();
        let left_sole = sole_name(&mut robot, &spec.soles.left, "egait_left_sole")?;
        let right_sole = sole_name(&mut robot, &spec.soles.right, "egait_right_sole")?;
        let gravity = Vec3::new(0.0, 0.0, -spec.gravity);
        let stance = |stance: Stance, sole: &str, swing: &str| -> Result<StanceModel, RobotError> {
            let mut fixed = Model::new(&robot, &Rooting::fixed(sole))?;
            fixed.gravity = gravity;
            let mut landing = Model::new(&robot, &Rooting::free_flyer(sole))?;
            landing.gravity = gravity;
            Ok(StanceModel { stance, task: TaskModel::new(&fixed, &spec.pelvis, swing)?, landing })
        };
        Ok(WalkingRobot {
            left: stance(Stance::Left, &left_sole, &right_sole)?,
            right: stance(Stance::Right, &right_sole, &left_sole)?,
            mirror: Mirror::from_urdf(&robot, &spec.mirror_pairs)?,
            sole_names: [left_sole, right_sole],
        })
    }

    /// The models of `stance`.
    pub fn stance(&self, stance: Stance) -> &StanceModel {
        match stance {
            Stance::Left => &self.left,
            Stance::Right => &self.right,
        }
    }
}
