//! The robot as the gait needs it: one rooted model per stance (fixed at that sole, for the
//! single-support dynamics and the task coordinates) and one free-flyer model per sole (for
//! the impact of that foot landing), plus the mirror E.

use crate::result::{JointSide, Side, Stance};
use crate::symmetry::{Mirror, SymmetryError};
use egait_kinematics::{TaskModel, TaskModelError};
use egait_rbd::urdf::UrdfRobot;
use egait_rbd::{Data, Model, RbdError, Rooting, STANDARD_GRAVITY, Se3, Vec3, forward_kinematics};
use std::sync::Arc;

/// A sole frame: a URDF link or frame, or a link plus a fixed offset (many URDFs have no
/// sole frame: the ankle link's origin sits above the ground).
#[derive(Clone, Debug, PartialEq)]
pub enum SoleFrame {
    /// A URDF link (fixed child links are frames).
    Frame(String),
    /// A link and the sole origin's position in it \[m\] (axes of the link).
    Offset {
        /// The link.
        link: String,
        /// Position of the sole origin in the link frame \[m\].
        xyz: [f64; 3],
    },
}

impl SoleFrame {
    /// The URDF link or frame `name`.
    pub fn frame(name: &str) -> SoleFrame {
        SoleFrame::Frame(name.to_owned())
    }
}

/// How a URDF robot walks: its pelvis, its soles, gravity and the mirror pairs its joint
/// names do not tell.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotSetup {
    /// The link whose roll, pitch and yaw are controlled (between the legs).
    pub pelvis: String,
    /// The left sole.
    pub left_sole: SoleFrame,
    /// The right sole.
    pub right_sole: SoleFrame,
    /// Gravity \[m/s^2\], along -z.
    pub gravity: f64,
    /// Extra left/right joint pairs for the mirror E.
    pub mirror_pairs: Vec<(String, String)>,
}

impl RobotSetup {
    /// Pelvis `pelvis`, soles `left` and `right`, standard gravity, no extra mirror pairs.
    pub fn new(pelvis: &str, left: SoleFrame, right: SoleFrame) -> RobotSetup {
        RobotSetup {
            pelvis: pelvis.to_owned(),
            left_sole: left,
            right_sole: right,
            gravity: STANDARD_GRAVITY,
            mirror_pairs: Vec::new(),
        }
    }

    /// The embedded ROMEO ([`egait_rbd::robots::ROMEO_URDF`]): pelvis `body`, soles
    /// `l_sole` and `r_sole`.
    pub fn romeo() -> RobotSetup {
        RobotSetup::new("body", SoleFrame::frame("l_sole"), SoleFrame::frame("r_sole"))
    }
}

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
    /// Gravity is not a finite positive number.
    #[error("gravity = {0}: must be a finite number > 0 [m/s^2] (it points along -z)")]
    Gravity(f64),
    /// Both soles are the same frame.
    #[error("the left and right soles are the same frame `{0}`")]
    SameSole(String),
}

/// The models of one stance.
#[derive(Clone, Debug)]
pub struct StanceModel {
    /// Which foot stands.
    pub stance: Stance,
    /// Robot rooted (fixed) at the stance sole, task coordinates with the other sole swinging;
    /// shared by every essential model of this stance (one per step and trial of a search).
    pub task: Arc<TaskModel>,
    /// Robot with a free-flyer root at this stance's sole: the landing model of the impact
    /// that starts this stance.
    pub landing: Model,
    /// Where each body of the left stance's tree is in this stance's model, so that every
    /// sample reports its body positions in one order whatever foot it stands on.
    pub(crate) canonical_bodies: Vec<BodyPoint>,
}

/// A point of the canonical (left-stance) body order in one stance's model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BodyPoint {
    /// The origin of this body: the frame of the joint that moves it, the same physical
    /// point in every rooting.
    Body(usize),
    /// The origin of this frame (the left sole: the left stance's root body).
    Frame(egait_rbd::FrameId),
}

/// The canonical body order (the left stance's tree) in `model`: each moving body by the
/// joint that moves it, the left stance's root body by the left sole frame.
fn canonical_bodies(left: &Model, model: &Model, left_sole: &str) -> Result<Vec<BodyPoint>, RbdError> {
    let mut body_of_joint = vec![usize::MAX; model.nq()];
    for (b, &j) in model.body_q_indices().iter().enumerate() {
        if j != usize::MAX {
            body_of_joint[j] = b;
        }
    }
    let sole = model.frame_id(left_sole)?;
    Ok(left
        .body_q_indices()
        .iter()
        .map(|&j| if j == usize::MAX { BodyPoint::Frame(sole) } else { BodyPoint::Body(body_of_joint[j]) })
        .collect())
}

impl StanceModel {
    /// A posture of this stance with the knees bent and the soles level, every non-leg joint
    /// at `others` (URDF order): away from the stretched-leg singularity of the task
    /// Jacobian, a start for the inverse kinematics.
    #[must_use]
    pub fn bent_knee_posture(&self, others: &[f64]) -> Vec<f64> {
        crate::guess::bent_knee_guess(&self.task, others)
    }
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
    /// Robot name (the URDF's).
    pub name: String,
    /// The URDF's root link (the base whose pose the trajectory reports).
    pub root_link: String,
    /// Gravity \[m/s^2\] along -z.
    gravity: f64,
    /// The side of each joint (URDF order) and whether it is a leg joint.
    sides: Vec<JointSide>,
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
                placement: Se3::from_translation(Vec3::new(xyz[0], xyz[1], xyz[2])),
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
    /// Builds the stance models of `robot` as `setup` describes it.
    pub fn new(robot: &UrdfRobot, setup: &RobotSetup) -> Result<WalkingRobot, RobotError> {
        if !(setup.gravity.is_finite() && setup.gravity > 0.0) {
            return Err(RobotError::Gravity(setup.gravity));
        }
        if setup.left_sole == setup.right_sole {
            let name = match &setup.left_sole {
                SoleFrame::Frame(name) | SoleFrame::Offset { link: name, .. } => name.clone(),
            };
            return Err(RobotError::SameSole(name));
        }
        let left_sole = Sole::new(&setup.left_sole, GENERATED_SOLE_NAMES[0]);
        let right_sole = Sole::new(&setup.right_sole, GENERATED_SOLE_NAMES[1]);
        let gravity = Vec3::new(0.0, 0.0, -setup.gravity);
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
            let task = Arc::new(TaskModel::new(&fixed, &setup.pelvis, swing.name())?);
            Ok(StanceModel { stance, task, landing, canonical_bodies: Vec::new() })
        };
        let mut left = stance(Stance::Left, &left_sole, &right_sole)?;
        let mut right = stance(Stance::Right, &right_sole, &left_sole)?;
        let left_task = Arc::clone(&left.task);
        left.canonical_bodies = canonical_bodies(left_task.model(), left_task.model(), left_sole.name())?;
        right.canonical_bodies = canonical_bodies(left_task.model(), right.task.model(), left_sole.name())?;
        let mirror = Mirror::from_urdf(robot, &setup.mirror_pairs)?;
        let sides = joint_sides(&left.task, &mirror);
        Ok(WalkingRobot {
            left,
            right,
            mirror,
            sole_names: [left_sole.name().to_owned(), right_sole.name().to_owned()],
            name: robot.name.clone(),
            root_link: robot.links[robot.root_link].name.clone(),
            gravity: setup.gravity,
            sides,
        })
    }

    /// Gravity \[m/s^2\] along -z.
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// The side of every joint (URDF order), and whether it is a leg joint: from the task
    /// coordinates and the mirror, not from the joint names.
    pub fn joint_sides(&self) -> &[JointSide] {
        &self.sides
    }

    /// The models of `stance`.
    pub fn stance(&self, stance: Stance) -> &StanceModel {
        match stance {
            Stance::Left => &self.left,
            Stance::Right => &self.right,
        }
    }
}

/// Each joint's side and role. A leg joint is on the side of the sole it leads to (the left
/// stance's task lists the left leg from the sole up, then the right leg down); any other
/// joint with a mirror twin is on the side where it sits at the zero pose (y in the left
/// stance sole frame, compared with its twin's); a joint that mirrors onto itself is central.
fn joint_sides(left_stance: &TaskModel, mirror: &Mirror) -> Vec<JointSide> {
    let model = left_stance.model();
    let legs = left_stance.leg_joints();
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &vec![0.0; model.nq()]);
    let y_of = |j: usize| data.o_m_i[model.joints()[j].body].trans.y();
    let pelvis_body = model.frames()[left_stance.pelvis()].body;
    (0..model.nq())
        .map(|j| {
            let leg = legs.contains(&j);
            let side = match leg {
                // The stance (left) leg runs from the sole up to the pelvis: its joints move it.
                true if model.in_subtree(model.joints()[j].body, pelvis_body) => Side::Left,
                true => Side::Right,
                false if mirror.twin[j] == j => Side::Centre,
                false => {
                    if y_of(j) >= y_of(mirror.twin[j]) {
                        Side::Left
                    } else {
                        Side::Right
                    }
                }
            };
            JointSide { side, leg, twin: mirror.twin[j] }
        })
        .collect()
}
