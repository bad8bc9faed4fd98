//! The immutable robot model: a kinematic tree rooted at a chosen link or frame.

use crate::error::RbdError;
use crate::joint::{JointFrame, JointKind, JointModel};
use crate::spatial::{Inertia, Se3, Vec3};
use crate::tree;
use crate::urdf::{JointLimits, JointType, ModelWarning, UrdfRobot};
use std::collections::HashMap;

/// Standard gravity \[m/s^2\] along -z of the world frame (DESIGN.md).
pub const STANDARD_GRAVITY: f64 = 9.81;

/// How the root body is attached to the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RootJoint {
    /// Welded to the world at a fixed pose (the identity: the root frame is the world frame).
    Fixed {
        /// Pose of the root frame in the world.
        placement: Se3,
    },
    /// A free-flyer: six more velocity coordinates, the root twist in the root frame
    /// `[angular; linear]`, placed before the joint rates.
    FreeFlyer,
}

/// Where to root the tree and how: e.g. `Rooting::fixed("l_sole")` for a humanoid standing
/// on its left foot, with the sole frame as the world (Sigma0).
///
/// A URDF whose ankle link has no sole frame is rooted at a fixed offset from the ankle:
/// `Rooting::fixed("l_ankle").with_offset("l_sole", Se3::from_translation(..))` roots the
/// tree at a new frame `l_sole`, that offset from `l_ankle`.
#[derive(Clone, Debug, PartialEq)]
pub struct Rooting {
    /// A URDF link or frame name (fixed child links are frames).
    pub frame: String,
    /// The root frame when it is not `frame` itself but a new frame at a fixed offset from
    /// it (None: the root frame is `frame`).
    pub offset: Option<RootOffset>,
    /// Fixed or free-flyer root.
    pub joint: RootJoint,
}

/// A root frame that is not a URDF link: a new frame `name` at `placement` in a URDF link.
#[derive(Clone, Debug, PartialEq)]
pub struct RootOffset {
    /// Name of the new frame (it also names the root body).
    pub name: String,
    /// Pose of the new frame in the URDF link [`Rooting::frame`].
    pub placement: Se3,
}

impl Rooting {
    /// Fixed root at `frame`, the root frame being the world frame.
    #[must_use]
    pub fn fixed(frame: &str) -> Rooting {
        Rooting {
            frame: frame.to_owned(),
            offset: None,
            joint: RootJoint::Fixed { placement: Se3::IDENTITY },
        }
    }
    /// Free-flyer root at `frame`.
    #[must_use]
    pub fn free_flyer(frame: &str) -> Rooting {
        Rooting { frame: frame.to_owned(), offset: None, joint: RootJoint::FreeFlyer }
    }
    /// Roots at a new frame `name`, at `placement` in the rooting's URDF link or frame,
    /// instead of at that link itself (the model gets the frame, like
    /// [`Model::add_frame`] would add it).
    #[must_use]
    pub fn with_offset(self, name: &str, placement: Se3) -> Rooting {
        Rooting { offset: Some(RootOffset { name: name.to_owned(), placement }), ..self }
    }
}

/// A joint of the URDF, by its URDF index (the order of `q`).
#[derive(Clone, Debug, PartialEq)]
pub struct JointInfo {
    /// Joint name.
    pub name: String,
    /// Revolute (or continuous) or prismatic.
    pub kind: JointKind,
    /// True for continuous joints (no position limits).
    pub continuous: bool,
    /// Limits from the URDF (None for continuous joints).
    pub limits: Option<JointLimits>,
    /// Axis in the URDF joint frame.
    pub urdf_axis: Vec3,
    /// The tree body this joint moves.
    pub body: usize,
    /// True when the tree traverses the joint against its URDF parent-to-child direction.
    pub reversed: bool,
    /// URDF parent link name.
    pub parent_link: String,
    /// URDF child link name.
    pub child_link: String,
}

/// A named frame attached to a body (every URDF link, including fixed children such as
/// soles and sensor frames).
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Frame name (the URDF link name).
    pub name: String,
    /// Body carrying the frame.
    pub body: usize,
    /// Pose of the frame in the body frame.
    pub placement: Se3,
}

/// Index of a frame in [`Model::frames`].
pub type FrameId = usize;

/// The robot model: immutable tree, joint axes, fixed placements and inertias, in
/// topological (depth-first) order, body 0 being the root body.
///
/// Joint vectors `q`, `qd`, `qdd`, `tau` always have one entry per moving URDF joint, in
/// URDF order, whatever the rooting: one joint vector drives every rooting.
#[derive(Clone, Debug)]
pub struct Model {
    /// Robot name from the URDF.
    pub(crate) name: String,
    /// Moving joints in URDF order.
    pub(crate) joints: Vec<JointInfo>,
    /// Parent body of each body (`usize::MAX` for the root).
    pub(crate) parent: Vec<usize>,
    /// Joint model of each body (meaningless for the root body).
    pub(crate) joint: Vec<JointModel>,
    /// Pose of each body's joint frame in its parent body (the root's is the identity).
    pub(crate) x_tree: Vec<Se3>,
    /// How each body's joint frame is turned in its parent body: not at all (`x_tree[i].rot`
    /// is the identity), about the joint's own axis, or otherwise. In the first two cases
    /// forward kinematics turns the parent's rotation rather than multiply it.
    pub(crate) joint_frame: Vec<JointFrame>,
    /// Spatial inertia of each body in its frame (merged fixed links included).
    pub(crate) inertia: Vec<Inertia>,
    /// Index into `q` of the joint moving each body (`usize::MAX` for the root).
    pub(crate) q_index: Vec<usize>,
    /// End (exclusive) of each body's subtree: bodies `i..subtree_end[i]`.
    pub(crate) subtree_end: Vec<usize>,
    /// Name of each body (the URDF link it is entered through).
    pub(crate) body_names: Vec<String>,
    /// Named frames: every URDF link.
    pub(crate) frames: Vec<Frame>,
    /// How the root is attached.
    pub(crate) root: RootJoint,
    /// The frame the tree is rooted at.
    pub(crate) root_frame: FrameId,
    /// Gravity in the world frame \[m/s^2\].
    pub(crate) gravity: Vec3,
    /// Physically questionable properties of the URDF (loaded as written).
    pub(crate) warnings: Vec<ModelWarning>,
    frame_index: HashMap<String, FrameId>,
    /// The moving bodies, deepest first (then by index): an order in which every body comes
    /// after its children, and bodies of the same depth, whose updates are independent, come
    /// together (so the CPU can overlap them).
    pub(crate) deepest_first: Vec<usize>,
}

impl Model {
    /// Reads a URDF file and roots it.
    pub fn from_urdf_file(path: impl AsRef<std::path::Path>, rooting: &Rooting) -> Result<Model, RbdError> {
        Model::new(&UrdfRobot::from_file(path)?, rooting)
    }

    /// Parses URDF text and roots it.
    pub fn from_urdf_str(urdf: &str, rooting: &Rooting) -> Result<Model, RbdError> {
        Model::new(&UrdfRobot::from_str(urdf)?, rooting)
    }

    /// Roots a parsed URDF at `rooting.frame`; refuses a robot without mass or
    /// whose total mass overflows. Linear in the
    /// size of the robot (plus one sort of the bodies by depth).
    pub fn new(robot: &UrdfRobot, rooting: &Rooting) -> Result<Model, RbdError> {
        let root_link = robot.link_index(&rooting.frame).ok_or_else(|| RbdError::UnknownFrame {
            name: rooting.frame.clone(),
            available: robot.links.iter().map(|l| l.name.clone()).collect(),
        })?;
        // The root body frame is the root frame: the URDF link sits at the offset's inverse in it.
        let root_offset = rooting.offset.as_ref().map_or(Se3::IDENTITY, |o| o.placement.inverse());
        let mut t = tree::root_at(robot, root_link, root_offset);
        // Without mass the CoM (and with it the ZMP and every gait quantity) is 0/0.
        let mass: f64 = t.inertia.iter().map(|i| i.mass).sum();
        if mass.is_nan() || mass <= 0.0 {
            return Err(RbdError::ZeroTotalMass { robot: robot.name.clone(), mass });
        }
        // Each link mass is finite, but their sum can still overflow (a CoM of inf/inf).
        if !mass.is_finite() {
            return Err(RbdError::TotalMassNotFinite { robot: robot.name.clone(), mass });
        }
        let nb = t.parent.len();
        let mut q_index = vec![usize::MAX; nb];
        let mut joints = Vec::new();
        let mut body_of_urdf_joint = vec![usize::MAX; robot.joints.len()];
        for (b, &uj) in t.urdf_joint.iter().enumerate().skip(1) {
            body_of_urdf_joint[uj] = b;
        }
        for (uj, j) in robot.joints.iter().enumerate() {
            if j.kind == JointType::Fixed {
                continue;
            }
            let body = body_of_urdf_joint[uj];
            q_index[body] = joints.len();
            joints.push(JointInfo {
                name: j.name.clone(),
                kind: t.joint[body].kind,
                continuous: j.kind == JointType::Continuous,
                limits: j.limits,
                urdf_axis: j.axis,
                body,
                reversed: t.reversed[body],
                parent_link: robot.links[j.parent].name.clone(),
                child_link: robot.links[j.child].name.clone(),
            });
        }
        let mut subtree_end: Vec<usize> = (1..=nb).collect();
        for i in (1..nb).rev() {
            let p = t.parent[i];
            subtree_end[p] = subtree_end[p].max(subtree_end[i]);
        }
        let mut frames: Vec<Frame> = robot
            .links
            .iter()
            .zip(&t.link_frame)
            .map(|(l, &(body, placement))| Frame { name: l.name.clone(), body, placement })
            .collect();
        let mut root_frame = root_link;
        if let Some(offset) = &rooting.offset {
            if robot.link_index(&offset.name).is_some() {
                return Err(RbdError::DuplicateFrame { name: offset.name.clone() });
            }
            root_frame = frames.len();
            frames.push(Frame { name: offset.name.clone(), body: 0, placement: Se3::IDENTITY });
            t.body_name[0] = offset.name.clone();
        }
        let mut depth = vec![0usize; nb];
        for i in 1..nb {
            depth[i] = depth[t.parent[i]] + 1;
        }
        let mut deepest_first: Vec<usize> = (1..nb).collect();
        deepest_first.sort_by_key(|&i| (std::cmp::Reverse(depth[i]), i));
        let frame_index = frames.iter().enumerate().map(|(i, f)| (f.name.clone(), i)).collect();
        let joint_frame = t.joint.iter().zip(&t.x_tree).map(|(joint, x)| JointFrame::of(joint, x)).collect();
        Ok(Model {
            name: robot.name.clone(),
            joints,
            parent: t.parent,
            joint: t.joint,
            x_tree: t.x_tree,
            joint_frame,
            inertia: t.inertia,
            q_index,
            subtree_end,
            body_names: t.body_name,
            frames,
            root: rooting.joint,
            root_frame,
            gravity: Vec3::new(0.0, 0.0, -STANDARD_GRAVITY),
            warnings: robot.warnings.clone(),
            frame_index,
            deepest_first,
        })
    }

    /// Robot name from the URDF.
    #[inline]
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The moving URDF joints, in URDF order: entry `i` is the joint of `q[i]`.
    #[inline]
    #[must_use]
    pub fn joints(&self) -> &[JointInfo] {
        &self.joints
    }
    /// Parent body of each body (`usize::MAX` for the root), bodies in topological order.
    #[inline]
    #[must_use]
    pub fn parents(&self) -> &[usize] {
        &self.parent
    }
    /// Joint model (kind and axis, in the body frame) of the joint entering each body, by
    /// body index (meaningless for the root body). For the URDF joints in `q` order see
    /// [`Model::joints`].
    #[inline]
    #[must_use]
    pub fn joint_models(&self) -> &[JointModel] {
        &self.joint
    }
    /// Pose of each body's joint frame in its parent body (the root's is the identity):
    /// `X_tree` in Featherstone's notation.
    #[inline]
    #[must_use]
    pub fn joint_placements(&self) -> &[Se3] {
        &self.x_tree
    }
    /// Spatial inertia of each body in its frame (merged fixed links included).
    #[inline]
    #[must_use]
    pub fn inertias(&self) -> &[Inertia] {
        &self.inertia
    }
    /// Index into `q` of the joint moving each body (`usize::MAX` for the root).
    #[inline]
    #[must_use]
    pub fn body_q_indices(&self) -> &[usize] {
        &self.q_index
    }
    /// End (exclusive) of each body's subtree: body `i`'s subtree is bodies
    /// `i..subtree_ends()[i]`.
    #[inline]
    #[must_use]
    pub fn subtree_ends(&self) -> &[usize] {
        &self.subtree_end
    }
    /// Name of each body (the URDF link it is entered through; the root body is named after
    /// the root frame).
    #[inline]
    #[must_use]
    pub fn body_names(&self) -> &[String] {
        &self.body_names
    }
    /// Named frames: every URDF link, then the frames of a rooting offset and of
    /// [`Model::add_frame`].
    #[inline]
    #[must_use]
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }
    /// How the root is attached.
    #[inline]
    #[must_use]
    pub fn root_joint(&self) -> RootJoint {
        self.root
    }
    /// The frame the tree is rooted at (the root body frame).
    #[inline]
    #[must_use]
    pub fn root_frame(&self) -> FrameId {
        self.root_frame
    }
    /// Gravity in the world frame \[m/s^2\] (default: [`STANDARD_GRAVITY`] along -z).
    #[inline]
    #[must_use]
    pub fn gravity(&self) -> Vec3 {
        self.gravity
    }
    /// Sets the gravity in the world frame \[m/s^2\].
    pub fn set_gravity(&mut self, gravity: Vec3) {
        self.gravity = gravity;
    }
    /// The model with gravity `gravity` in the world frame \[m/s^2\].
    #[must_use]
    pub fn with_gravity(mut self, gravity: Vec3) -> Model {
        self.gravity = gravity;
        self
    }
    /// Physically questionable properties of the URDF (loaded as written).
    #[inline]
    #[must_use]
    pub fn warnings(&self) -> &[ModelWarning] {
        &self.warnings
    }
    /// Number of moving joints (the length of `q`).
    #[must_use]
    pub fn nq(&self) -> usize {
        self.joints.len()
    }
    /// Number of velocity coordinates: `nq`, plus 6 for a free-flyer root.
    #[must_use]
    pub fn nv(&self) -> usize {
        self.joints.len() + self.root_dofs()
    }
    /// Velocity coordinates of the root: 0 (fixed) or 6 (free-flyer).
    #[must_use]
    pub fn root_dofs(&self) -> usize {
        match self.root {
            RootJoint::Fixed { .. } => 0,
            RootJoint::FreeFlyer => 6,
        }
    }
    /// Number of bodies (moving joints + 1).
    #[must_use]
    pub fn n_bodies(&self) -> usize {
        self.parent.len()
    }
    /// Total mass \[kg\].
    #[must_use]
    pub fn total_mass(&self) -> f64 {
        self.inertia.iter().map(|i| i.mass).sum()
    }
    /// The frame with this name.
    pub fn frame_id(&self, name: &str) -> Result<FrameId, RbdError> {
        self.frame_index.get(name).copied().ok_or_else(|| RbdError::UnknownFrame {
            name: name.to_owned(),
            available: self.frames.iter().map(|f| f.name.clone()).collect(),
        })
    }
    /// Adds a named frame at `placement_in_parent` in frame `parent` (Pinocchio's
    /// `addFrame`), on the body carrying `parent`: e.g. a sole under an ankle link. Returns
    /// its id; refuses a name the model already has.
    ///
    /// # Panics
    /// If `parent` is not a frame of this model.
    pub fn add_frame(
        &mut self,
        name: &str,
        parent: FrameId,
        placement_in_parent: Se3,
    ) -> Result<FrameId, RbdError> {
        if self.frame_index.contains_key(name) {
            return Err(RbdError::DuplicateFrame { name: name.to_owned() });
        }
        let parent = &self.frames[parent];
        let frame = Frame {
            name: name.to_owned(),
            body: parent.body,
            placement: parent.placement * placement_in_parent,
        };
        let id = self.frames.len();
        self.frames.push(frame);
        self.frame_index.insert(name.to_owned(), id);
        Ok(id)
    }
    /// Index into `q` of the joint with this name.
    pub fn joint_index(&self, name: &str) -> Result<usize, RbdError> {
        self.joints.iter().position(|j| j.name == name).ok_or_else(|| RbdError::UnknownJoint {
            name: name.to_owned(),
            available: self.joints.iter().map(|j| j.name.clone()).collect(),
        })
    }
    /// Names of the joints in `q` order.
    pub fn joint_names(&self) -> impl Iterator<Item = &str> {
        self.joints.iter().map(|j| j.name.as_str())
    }
    /// Column of joint `q_index` in velocity-space matrices (Jacobians, mass matrix).
    #[inline]
    #[must_use]
    pub fn v_index(&self, q_index: usize) -> usize {
        q_index + self.root_dofs()
    }
    /// The bodies from the root to `body` (root excluded), each before its children.
    pub fn support(&self, body: usize) -> impl Iterator<Item = usize> + '_ {
        let mut chain = Vec::new();
        let mut b = body;
        while b != 0 && b != usize::MAX {
            chain.push(b);
            b = self.parent[b];
        }
        chain.into_iter().rev()
    }
    /// True when `body` is `ancestor` or in its subtree.
    #[inline]
    #[must_use]
    pub fn in_subtree(&self, ancestor: usize, body: usize) -> bool {
        body >= ancestor && body < self.subtree_end[ancestor]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robots::ROMEO_URDF;

    #[test]
    fn romeos_joint_frames_turned_about_their_own_axes_are_found() {
        // ROMEO's shoulder yaws and elbow rolls sit on frames turned about their own axes
        // (rpy 0 0 0.43 before a yaw, 0.17 0 0 before a roll): forward kinematics adds the
        // turns rather than multiplying 3 x 3 matrices. The shoulder pitches' frames are
        // turned about all three axes and stay general.
        let model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("l_sole")).expect("ROMEO");
        let named = |kind: fn(&JointFrame) -> bool| {
            let mut names: Vec<&str> = (1..model.n_bodies())
                .filter(|&i| kind(&model.joint_frame[i]))
                .map(|i| model.body_names[i].as_str())
                .collect();
            names.sort_unstable();
            names
        };
        let turned = named(|f| matches!(f, JointFrame::TurnedAboutAxis { .. }));
        assert_eq!(turned, ["LElbowRollLink", "LShoulderYawLink", "RElbowRollLink", "RShoulderYawLink"]);
        let general = named(|f| *f == JointFrame::General);
        assert_eq!(general, ["LShoulderPitchLink", "RShoulderPitchLink"]);
    }
}
