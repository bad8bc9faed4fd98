//! The task coordinates xi of eq. (37) and the [`TaskModel`] that knows, for one robot and one
//! stance, which joints move them.
//!
//! For a humanoid rooted at its stance sole (the world frame is Sigma0, the stance sole
//! frame), `xi = [x, y, z, swing-sole position, swing-sole roll/pitch/yaw, pelvis
//! roll/pitch/yaw, every remaining joint]`: the paper's section 6 choice for ROMEO, with the
//! two non-controlled variables `q_f = (x, y)` (the horizontal CoM) first. The legs, i.e. the
//! chain stance sole -> pelvis -> swing sole, must hold exactly [`N_TASK`] = 12 joints for xi
//! to be square; every other joint is its own coordinate.

use crate::error::TaskModelError;
use egait_rbd::{Data, FrameId, Mat3, Model, RootJoint, Se3, forward_kinematics};

/// The axes, in the pelvis body, from which the pelvis roll, pitch and yaw are measured
/// (DESIGN.md, Conventions): the body's orientation in Sigma0 at q = 0, transposed. Then
/// `R_pelvis(q) = R_body(q) R_body(0)^T` is the identity at the zero pose (flat feet), so a
/// URDF whose pelvis has x backward (iCub's `root_link`) asks for no half turn, and a pelvis
/// aligned with its sole at q = 0 (ROMEO) is measured exactly as before. A constant
/// rotation on the body's side, so angular velocities, `J_xi` and the drift keep their form.
fn zero_pose_pelvis_axes(model: &Model, pelvis_body: usize) -> Mat3 {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &vec![0.0; model.nq()]);
    data.o_m_i[pelvis_body].rot.transpose()
}

/// Number of task coordinates that the legs control: CoM (3), swing-sole position (3) and
/// roll/pitch/yaw (3), pelvis roll/pitch/yaw (3). The legs must hold exactly this many joints.
pub const N_TASK: usize = 12;

/// Index in xi of the CoM x coordinate (Sigma0), a non-controlled variable of the essential model.
pub const COM_X: usize = 0;
/// Index in xi of the CoM y coordinate (Sigma0), a non-controlled variable of the essential model.
pub const COM_Y: usize = 1;
/// Index in xi of the CoM height.
pub const COM_Z: usize = 2;
/// Index in xi of the swing-sole origin's x coordinate.
pub const SWING_X: usize = 3;
/// Index in xi of the swing-sole origin's y coordinate.
pub const SWING_Y: usize = 4;
/// Index in xi of the swing-sole origin's z coordinate.
pub const SWING_Z: usize = 5;
/// Index in xi of the swing-sole roll.
pub const SWING_ROLL: usize = 6;
/// Index in xi of the swing-sole pitch.
pub const SWING_PITCH: usize = 7;
/// Index in xi of the swing-sole yaw.
pub const SWING_YAW: usize = 8;
/// Index in xi of the pelvis roll.
pub const PELVIS_ROLL: usize = 9;
/// Index in xi of the pelvis pitch.
pub const PELVIS_PITCH: usize = 10;
/// Index in xi of the pelvis yaw.
pub const PELVIS_YAW: usize = 11;
/// Index in xi of the first remaining joint (the others follow in URDF order).
pub const FIRST_JOINT: usize = N_TASK;

/// What a task coordinate is.
///
/// ```
/// use egait_kinematics::Coordinate;
/// assert_eq!(Coordinate::SwingYaw.name(), Some("swing_yaw"));
/// assert!(Coordinate::PelvisRoll.is_angle() && !Coordinate::ComZ.is_angle());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Coordinate {
    /// CoM x in Sigma0 (m).
    ComX,
    /// CoM y in Sigma0 (m).
    ComY,
    /// CoM z in Sigma0 (m).
    ComZ,
    /// Swing-sole origin x in Sigma0 (m).
    SwingX,
    /// Swing-sole origin y in Sigma0 (m).
    SwingY,
    /// Swing-sole origin z in Sigma0 (m).
    SwingZ,
    /// Swing-sole roll (rad) (`R = Rz(yaw) Ry(pitch) Rx(roll)`, fixed axes of Sigma0).
    SwingRoll,
    /// Swing-sole pitch (rad).
    SwingPitch,
    /// Swing-sole yaw (rad).
    SwingYaw,
    /// Pelvis roll (rad).
    PelvisRoll,
    /// Pelvis pitch (rad).
    PelvisPitch,
    /// Pelvis yaw (rad).
    PelvisYaw,
    /// A joint that is not on the legs, by its index in `q` (URDF order).
    Joint(usize),
}

impl Coordinate {
    /// The twelve leg-controlled coordinates, in xi order.
    pub const TASK: [Coordinate; N_TASK] = [
        Coordinate::ComX,
        Coordinate::ComY,
        Coordinate::ComZ,
        Coordinate::SwingX,
        Coordinate::SwingY,
        Coordinate::SwingZ,
        Coordinate::SwingRoll,
        Coordinate::SwingPitch,
        Coordinate::SwingYaw,
        Coordinate::PelvisRoll,
        Coordinate::PelvisPitch,
        Coordinate::PelvisYaw,
    ];

    /// The name of a leg-controlled coordinate (`"com_x"`, ..., `"pelvis_yaw"`); `None` for a
    /// joint, whose name is [`TaskModel::coordinate_name`]'s `q_<joint>`.
    #[must_use]
    pub fn name(self) -> Option<&'static str> {
        const NAMES: [&str; N_TASK] = [
            "com_x",
            "com_y",
            "com_z",
            "swing_x",
            "swing_y",
            "swing_z",
            "swing_roll",
            "swing_pitch",
            "swing_yaw",
            "pelvis_roll",
            "pelvis_pitch",
            "pelvis_yaw",
        ];
        Coordinate::TASK.iter().position(|&c| c == self).map(|i| NAMES[i])
    }

    /// True for the roll/pitch/yaw coordinates, whose errors are wrapped to (-pi, pi].
    #[must_use]
    pub fn is_angle(self) -> bool {
        matches!(
            self,
            Coordinate::SwingRoll
                | Coordinate::SwingPitch
                | Coordinate::SwingYaw
                | Coordinate::PelvisRoll
                | Coordinate::PelvisPitch
                | Coordinate::PelvisYaw
        )
    }
}

/// The task-space description of one robot in one stance (eq. 37): which frames and joints
/// define xi, built once from a [`Model`] rooted at the stance sole.
///
/// The model is kept inside (cloned at set-up), so that every evaluation uses the tree the
/// task was built for. The columns of `J_xi` that belong to the legs are the *leg joints*;
/// the remaining joints each have an identity row, so that (columns ordered legs first)
/// `J_xi = [[A, B], [0, I]]` with `A` the 12 x 12 leg block and `B` non-zero only in the CoM
/// rows.
///
/// ```
/// use egait_kinematics::{TaskModel, N_TASK};
/// use egait_rbd::{Model, Rooting, robots::ROMEO_URDF};
///
/// let model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("l_sole"))?;
/// let task = TaskModel::new(&model, "body", "r_sole")?;
/// assert_eq!(task.n(), 31);
/// assert_eq!(task.leg_joints().len(), N_TASK);
/// assert_eq!(task.coordinate_name(8), "swing_yaw");
/// assert_eq!(task.coordinate_name(12), "q_NeckYaw");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct TaskModel {
    pub(crate) model: Model,
    pub(crate) pelvis_frame: FrameId,
    pub(crate) swing_frame: FrameId,
    /// Body carrying the pelvis frame, and the axes its roll/pitch/yaw are measured in,
    /// in that body: `R_body(0)^T`, so that the pelvis orientation is
    /// `R_body(q) R_body(0)^T` (zero at the zero pose, see [`zero_pose_pelvis_axes`]).
    pub(crate) pelvis_body: usize,
    pub(crate) pelvis_rot: Mat3,
    /// Body carrying the swing sole, and the sole frame's pose in that body.
    pub(crate) swing_body: usize,
    pub(crate) swing_placement: Se3,
    /// The leg joints (indices into `q`), stance sole first, in tree order.
    pub(crate) leg_joints: [usize; N_TASK],
    /// The tree body each leg joint moves.
    pub(crate) leg_bodies: [usize; N_TASK],
    /// Whether leg joint `k` moves the swing sole, and the pelvis.
    pub(crate) moves_swing: [bool; N_TASK],
    pub(crate) moves_pelvis: [bool; N_TASK],
    /// The remaining joints (indices into `q`) in URDF order: `xi[N_TASK + k] = q[other[k]]`.
    pub(crate) other_joints: Vec<usize>,
    names: Vec<String>,
}

impl TaskModel {
    /// The task for `model` (rooted, with a fixed root, at the stance sole: its world frame
    /// is Sigma0), the pelvis frame `pelvis` and the swing sole frame `swing_sole` (URDF link
    /// or frame names).
    pub fn new(model: &Model, pelvis: &str, swing_sole: &str) -> Result<TaskModel, TaskModelError> {
        TaskModel::with_swing_sole_offset(model, pelvis, swing_sole, Se3::IDENTITY)
    }

    /// Like [`TaskModel::new`], with the swing sole a fixed `offset` from the frame
    /// `swing_sole` (the offset's pose in that frame), for URDFs whose ankle link has no sole
    /// frame on the ground.
    pub fn with_swing_sole_offset(
        model: &Model,
        pelvis: &str,
        swing_sole: &str,
        offset: Se3,
    ) -> Result<TaskModel, TaskModelError> {
        let stance = model.frames()[model.root_frame()].name.clone();
        if matches!(model.root_joint(), RootJoint::FreeFlyer) {
            return Err(TaskModelError::FreeFlyerRoot { root: stance });
        }
        let frame = |role: &'static str, name: &str| {
            model.frame_id(name).map_err(|_| TaskModelError::UnknownFrame {
                role,
                name: name.to_owned(),
                available: model.frames().iter().map(|f| f.name.clone()).collect(),
            })
        };
        let pelvis_frame = frame("pelvis", pelvis)?;
        let swing_frame = frame("swing sole", swing_sole)?;
        let pelvis_body = model.frames()[pelvis_frame].body;
        let swing_body = model.frames()[swing_frame].body;
        // The pelvis must sit strictly between the soles on the chain, or its orientation
        // rows would repeat the stance foot's (constant) or the swing foot's.
        if pelvis_body == 0 || pelvis_body == swing_body || !model.in_subtree(pelvis_body, swing_body) {
            return Err(TaskModelError::PelvisOffChain {
                stance,
                pelvis: pelvis.to_owned(),
                swing: swing_sole.to_owned(),
            });
        }
        let to_pelvis: Vec<usize> = model.support(pelvis_body).collect();
        let to_swing: Vec<usize> = model.support(swing_body).collect();
        // The pelvis is an ancestor of the swing sole: its support is a prefix of the swing's.
        let legs = to_swing;
        if legs.len() != N_TASK {
            let name = |b: &usize| model.joints()[model.body_q_indices()[*b]].name.clone();
            return Err(TaskModelError::LegsNotSquare {
                stance,
                pelvis: pelvis.to_owned(),
                swing: swing_sole.to_owned(),
                joints: legs.iter().map(name).collect(),
                to_pelvis: to_pelvis.len(),
                to_swing: legs.len() - to_pelvis.len(),
                needed: N_TASK,
            });
        }
        let mut leg_joints = [0; N_TASK];
        let mut leg_bodies = [0; N_TASK];
        let mut moves_swing = [false; N_TASK];
        let mut moves_pelvis = [false; N_TASK];
        for (k, &b) in legs.iter().enumerate() {
            leg_bodies[k] = b;
            leg_joints[k] = model.body_q_indices()[b];
            moves_swing[k] = model.in_subtree(b, swing_body);
            moves_pelvis[k] = model.in_subtree(b, pelvis_body);
        }
        let other_joints: Vec<usize> = (0..model.nq()).filter(|j| !leg_joints.contains(j)).collect();
        let mut names: Vec<String> =
            Coordinate::TASK.iter().map(|c| c.name().unwrap_or("").to_owned()).collect();
        names.extend(other_joints.iter().map(|&j| format!("q_{}", model.joints()[j].name)));
        Ok(TaskModel {
            model: model.clone(),
            pelvis_frame,
            swing_frame,
            pelvis_body,
            pelvis_rot: zero_pose_pelvis_axes(model, pelvis_body),
            swing_body,
            swing_placement: model.frames()[swing_frame].placement * offset,
            leg_joints,
            leg_bodies,
            moves_swing,
            moves_pelvis,
            other_joints,
            names,
        })
    }

    /// The pelvis orientation at the zero pose, in Sigma0 (the rotation its roll, pitch
    /// and yaw are measured from): `R_pelvis(q) = R_pelvis_body(q) R_zero^T`.
    #[must_use]
    pub fn pelvis_zero_pose(&self) -> Mat3 {
        self.pelvis_rot.transpose()
    }

    /// The rbd model the task evaluates (rooted at the stance sole).
    #[must_use]
    pub fn model(&self) -> &Model {
        &self.model
    }
    /// The number of coordinates (= joints = the length of xi and of q).
    #[must_use]
    pub fn n(&self) -> usize {
        self.model.nq()
    }
    /// The stance sole frame (the model's root, Sigma0).
    #[must_use]
    pub fn stance_sole(&self) -> FrameId {
        self.model.root_frame()
    }
    /// The swing sole frame (the offset of [`TaskModel::with_swing_sole_offset`] applies on top).
    #[must_use]
    pub fn swing_sole(&self) -> FrameId {
        self.swing_frame
    }
    /// The pelvis frame.
    #[must_use]
    pub fn pelvis(&self) -> FrameId {
        self.pelvis_frame
    }
    /// Indices into `q` of the leg joints, the columns of the 12 x 12 block `A` of `J_xi`:
    /// the chain from the stance sole to the pelvis, then on to the swing sole.
    #[must_use]
    pub fn leg_joints(&self) -> &[usize; N_TASK] {
        &self.leg_joints
    }
    /// Indices into `q` of the remaining joints, in URDF order: `xi[N_TASK + k]` is
    /// `q[other_joints()[k]]`.
    #[must_use]
    pub fn other_joints(&self) -> &[usize] {
        &self.other_joints
    }
    /// What coordinate `i` of xi is.
    #[must_use]
    pub fn coordinate(&self, i: usize) -> Coordinate {
        if i < N_TASK { Coordinate::TASK[i] } else { Coordinate::Joint(self.other_joints[i - N_TASK]) }
    }
    /// Name of coordinate `i` of xi, for messages: `"com_x"`, ..., `"pelvis_yaw"`, then
    /// `"q_<joint>"` (e.g. `"q_TrunkYaw"`).
    #[must_use]
    pub fn coordinate_name(&self, i: usize) -> &str {
        &self.names[i]
    }
    /// Name of joint `j` (index into `q`).
    #[must_use]
    pub fn joint_name(&self, j: usize) -> &str {
        &self.model.joints()[j].name
    }
}
