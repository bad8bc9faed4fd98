//! The robot as the gait needs it: one rooted model per stance (fixed at that sole, for the
//! single-support dynamics and the task coordinates) and one free-flyer model per sole (for
//! the impact of that foot landing), plus the mirror E.

use crate::result::Stance;
use crate::spec::{GaitSpec, SoleFrame};
use crate::symmetry::{Mirror, SymmetryError};
use egait_kinematics::{TaskModel, TaskModelError};
use egait_rbd::urdf::UrdfRobot;
use egait_rbd::{Model, RbdError, Rooting, Se3, Vec3};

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

/// The names under which the soles given as link + offset become frames.
const GENERATED_SOLE_NAMES: [&str; 2] = ["egait_left_sole", "egait_right_sole"];

/// A sole as the models see it: a frame of the URDF, or a new frame at an offset from a link.
enum Sole<'a> {
    Frame(&'a str),
    Offset { name: &'static str, link: &'a str, placement: Se3 },
}

impl<'a> Sole<'a> {
    fn new(sole: &'a SoleFrame, generated: &'static str) -> Sole<'a> {
        match sole {
            SoleFrame::Frame(name) => Sole::Frame(name),
            SoleFrame::Offset { link, xyz } => Sole::Offset {
                name: generated,
                link,
                placement: Se3::from_translation(Vec3::new(xyz.0, xyz.1, xyz.2)),
            },
        }
    }

    fn name(&self) -> &str {
        match self {
            Sole::Frame(name) => name,
            Sole::Offset { name, .. } => name,
        }
    }

    /// The rooting at this sole (`rooting` at its frame or link, with its offset).
    fn rooting(&self, rooting: fn(&str) -> Rooting) -> Rooting {
        match self {
            Sole::Frame(name) => rooting(name),
            Sole::Offset { name, link, placement } => rooting(link).with_offset(name, *placement),
        }
    }

    /// Adds the sole to `model` as a frame when it is not a frame of the URDF nor the root
    /// frame the rooting made.
    fn add_to(&self, model: &mut Model) -> Result<(), RbdError> {
        if let Sole::Offset { name, link, placement } = self
            && model.frames()[model.root_frame()].name != *name
        {
            let parent = model.frame_id(link)?;
            model.add_frame(name, parent, *placement)?;
        }
        Ok(())
    }
}

impl WalkingRobot {
    /// Builds the stance models for `robot` as the spec describes it (soles, pelvis, gravity,
    /// mirror pairs).
    pub fn new(robot: &UrdfRobot, spec: &GaitSpec) -> Result<WalkingRobot, RobotError> {
        let left_sole = Sole::new(&spec.soles.left, GENERATED_SOLE_NAMES[0]);
        let right_sole = Sole::new(&spec.soles.right, GENERATED_SOLE_NAMES[1]);
        let gravity = Vec3::new(0.0, 0.0, -spec.gravity);
        // Rooted at `sole`, with both soles as frames.
        let rooted = |sole: &Sole, rooting: fn(&str) -> Rooting| -> Result<Model, RbdError> {
            let mut model = Model::new(robot, &sole.rooting(rooting))?;
            model.set_gravity(gravity);
            left_sole.add_to(&mut model)?;
            right_sole.add_to(&mut model)?;
            Ok(model)
        };
        let stance = |stance: Stance, sole: &Sole, swing: &Sole| -> Result<StanceModel, RobotError> {
            let fixed = rooted(sole, Rooting::fixed)?;
            let landing = rooted(sole, Rooting::free_flyer)?;
            Ok(StanceModel { stance, task: TaskModel::new(&fixed, &spec.pelvis, swing.name())?, landing })
        };
        Ok(WalkingRobot {
            left: stance(Stance::Left, &left_sole, &right_sole)?,
            right: stance(Stance::Right, &right_sole, &left_sole)?,
            mirror: Mirror::from_urdf(robot, &spec.mirror_pairs)?,
            sole_names: [left_sole.name().to_owned(), right_sole.name().to_owned()],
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
