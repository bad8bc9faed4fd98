//! The robot as the spec sets it up, checked before any solve: the pelvis on the chain
//! between the soles, six moving joints per leg, the soles on the right sides, a mirror E
//! that maps each leg onto the other, and the figures the later checks need (the CoM height
//! with straight legs, how far apart the soles can be). `egait check` and `egait run` both
//! get here through [`super::validate`], so a spec that passes `check` builds its robot in
//! `run`.

use super::error::SpecError;
use super::types::{GaitSpec, RobotSource, SoleFrame};
use super::validate::{Check, num};
use crate::robot::{RobotError, WalkingRobot};
use crate::symmetry::SymmetryError;
use crate::tree_path::{parent_joints, path};
use egait_kinematics::TaskModelError;
use egait_rbd::urdf::{JointType, UrdfRobot};
use egait_rbd::{Data, Model, center_of_mass, forward_kinematics, frame_pose};

/// Moving joints per leg the task coordinates need: CoM 3, swing-sole pose 6 and pelvis
/// orientation 3 make 12 equations for the two legs, and the mirror E maps one leg onto the
/// other, so 6 each.
pub const LEG_JOINTS: usize = 6;

/// The robot as the spec sets it up, measured at the zero pose.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotFacts {
    /// Height of the CoM above the stance sole at the zero pose (straight legs on the URDFs
    /// we know), the lower of the two stances \[m\]: a CoM height at or above it is out of
    /// the legs' reach.
    pub straight_leg_com_height: f64,
    /// The left sole's origin in the right sole's frame at the zero pose \[m\].
    pub left_sole_in_right: [f64; 3],
    /// The moving joints of the left and right legs, pelvis first.
    pub legs: [Vec<String>; 2],
    /// The farthest the two soles can be apart \[m\]: the sum of the rigid segments from
    /// sole to sole through the leg joints (the triangle inequality).
    pub sole_reach: f64,
    /// Moving joints of the robot.
    pub joints: usize,
    /// Bodies of the model (each sample stores a position for each).
    pub bodies: usize,
}

/// Builds the walking robot the spec describes and measures it at the zero pose. The spec
/// must have passed [`super::validate`] (which calls this and places any error on its
/// field); here the errors are the bare [`RobotError`].
///
/// ```
/// use egait_gait::spec::{DEFAULT_SPEC, DEFAULT_SPEC_NAME, load_spec_str, robot_facts};
///
/// let (spec, urdf, _) = load_spec_str(DEFAULT_SPEC, DEFAULT_SPEC_NAME)?;
/// let (_robot, facts) = robot_facts(&spec, &urdf).expect("ROMEO walks");
/// assert!((facts.straight_leg_com_height - 0.704).abs() < 5e-4);
/// assert_eq!(facts.legs[0].first().map(String::as_str), Some("LHipYaw"));
/// # Ok::<(), egait_gait::spec::SpecError>(())
/// ```
pub fn robot_facts(spec: &GaitSpec, urdf: &UrdfRobot) -> Result<(WalkingRobot, RobotFacts), RobotError> {
    let robot = WalkingRobot::new(urdf, &spec.robot_setup())?;
    let legs = leg_joints(spec, urdf).unwrap_or_default();
    let names = |side: &[usize]| side.iter().map(|&j| urdf.joints[j].name.clone()).collect::<Vec<_>>();
    let facts = measure(&robot, [names(&legs[0]), names(&legs[1])]);
    Ok((robot, facts))
}

/// The moving joints from the pelvis to each sole's link, pelvis first (URDF joint indices);
/// `None` when a name is unknown.
fn leg_joints(spec: &GaitSpec, urdf: &UrdfRobot) -> Option<[Vec<usize>; 2]> {
    let parent = parent_joints(urdf);
    let pelvis = urdf.link_index(&spec.pelvis)?;
    let leg = |sole: &SoleFrame| {
        let link = urdf.link_index(sole_link(sole))?;
        let (_, joints) = path(urdf, &parent, pelvis, link);
        Some(joints.into_iter().filter(|&j| urdf.joints[j].kind != JointType::Fixed).collect::<Vec<_>>())
    };
    Some([leg(&spec.soles.left)?, leg(&spec.soles.right)?])
}

/// The merged body of each link, by link index: links joined by fixed joints share one
/// representative (union-find with path halving, linear in the link count: no recursion).
pub(crate) fn merged_bodies(urdf: &UrdfRobot) -> Vec<usize> {
    let mut root: Vec<usize> = (0..urdf.links.len()).collect();
    let find = |root: &mut Vec<usize>, mut l: usize| {
        while root[l] != l {
            root[l] = root[root[l]];
            l = root[l];
        }
        l
    };
    for joint in urdf.joints.iter().filter(|j| j.kind == JointType::Fixed) {
        if joint.parent >= root.len() || joint.child >= root.len() {
            continue;
        }
        let (a, b) = (find(&mut root, joint.parent), find(&mut root, joint.child));
        root[b] = a;
    }
    (0..root.len()).map(|l| find(&mut root, l)).collect()
}

fn sole_link(sole: &SoleFrame) -> &str {
    match sole {
        SoleFrame::Frame(name) => name,
        SoleFrame::Offset { link, .. } => link,
    }
}

/// The left sole's origin in the right sole's frame at the robot's zero pose \[m\] (NaN
/// when the sole frame is missing): where an explicit walk plan stands by default.
pub(super) fn left_sole_at_zero_pose(robot: &WalkingRobot) -> [f64; 3] {
    let right = robot.right.task.model();
    let mut data = Data::new(right);
    forward_kinematics(right, &mut data, &vec![0.0; right.nq()]);
    right
        .frame_id(&robot.sole_names[0])
        .ok()
        .map(|f| frame_pose(right, &data, f).trans)
        .map_or([f64::NAN; 3], |p| [p.x(), p.y(), p.z()])
}

/// Zero-pose figures on the stance models.
fn measure(robot: &WalkingRobot, legs: [Vec<String>; 2]) -> RobotFacts {
    let com_height = |model: &Model| {
        let mut data = Data::new(model);
        center_of_mass(model, &mut data, &vec![0.0; model.nq()]).z()
    };
    let right = robot.right.task.model();
    let left = robot.left.task.model();
    let mut data = Data::new(right);
    let zeros = vec![0.0; right.nq()];
    forward_kinematics(right, &mut data, &zeros);
    let frame = |name: &str| right.frame_id(name).ok().map(|f| frame_pose(right, &data, f).trans);
    let left_sole = frame(&robot.sole_names[0]).map_or([f64::NAN; 3], |p| [p.x(), p.y(), p.z()]);
    // Sole to sole through the origins of the leg joints: consecutive ones are fixed in one
    // body, so each segment keeps its length whatever the joints do.
    let mut points = vec![[0.0; 3]];
    let chain = legs[1].iter().rev().chain(legs[0].iter());
    for joint in chain {
        let child = right.joints().iter().find(|j| &j.name == joint).map(|j| j.child_link.clone());
        if let Some(p) = child.and_then(|c| frame(&c)) {
            points.push([p.x(), p.y(), p.z()]);
        }
    }
    points.push(left_sole);
    let reach = points
        .windows(2)
        .map(|w| {
            ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2) + (w[1][2] - w[0][2]).powi(2)).sqrt()
        })
        .sum();
    RobotFacts {
        straight_leg_com_height: com_height(right).min(com_height(left)),
        left_sole_in_right: left_sole,
        legs,
        sole_reach: reach,
        joints: right.nq(),
        bodies: right.n_bodies(),
    }
}

/// At most `n` names, then how many more.
fn listing(names: &[String], n: usize) -> String {
    let shown: Vec<&str> = names.iter().take(n).map(String::as_str).collect();
    let more = names.len().saturating_sub(n);
    if more > 0 { format!("{}, ... ({more} more)", shown.join(", ")) } else { shown.join(", ") }
}

/// Links whose names suggest a foot (sole, foot, ankle, toe), in URDF order.
fn foot_links(urdf: &UrdfRobot) -> Vec<String> {
    urdf.links
        .iter()
        .map(|l| l.name.clone())
        .filter(|n| {
            let n = n.to_lowercase();
            ["sole", "foot", "ankle", "toe"].iter().any(|k| n.contains(k))
        })
        .collect()
}

impl Check<'_> {
    /// `pelvis: "body"` and the `l_sole`/`r_sole` soles are ROMEO's: a URDF robot must name
    /// its own.
    pub(super) fn robot_defaults(&self, spec: &GaitSpec, urdf: &UrdfRobot) -> Result<(), SpecError> {
        let RobotSource::Urdf(path) = &spec.robot else { return Ok(()) };
        let init = format!("`egait init {path}` writes a starter spec for this robot");
        let written = |field: &str| self.map.find(self.text, field).is_some_and(|f| f.exact);
        // Placed on `robot: Urdf(...)`, which makes the field required (an absent field has
        // no place of its own).
        let (at, _) = self.locate("robot");
        let missing = |field: &str, message: String, accepted: String| SpecError::Field {
            file: self.file.into(),
            line: at.line,
            column: at.column,
            field: field.into(),
            value: "not given".into(),
            message: message.into(),
            accepted: accepted.into(),
        };
        if !written("pelvis") {
            let root = urdf.links.get(urdf.root_link).map_or("?", |l| l.name.as_str());
            return Err(missing(
                "pelvis",
                format!(
                    "the default \"body\" is ROMEO's and applies only to `robot: Romeo`; this robot is Urdf({path:?})"
                ),
                format!(
                    "`pelvis: \"link\"`, the link between the legs whose orientation is controlled; candidates: {root:?} (the URDF root link); {init}"
                ),
            ));
        }
        if !written("soles") {
            let feet = foot_links(urdf);
            let candidates = if feet.is_empty() {
                "no link is named like a foot (sole, foot, ankle, toe)".to_owned()
            } else {
                format!("links named like a foot: {}", listing(&feet, 16))
            };
            return Err(missing(
                "soles",
                format!(
                    "the default (left: Frame(\"l_sole\"), right: Frame(\"r_sole\")) is ROMEO's and applies only to `robot: Romeo`; this robot is Urdf({path:?})"
                ),
                format!(
                    "`soles: (left: Frame(\"link\"), right: Frame(\"link\"))` or `Offset(link: \"link\", xyz: (x, y, z))`, the sole frames on the ground under each ankle; {candidates}; {init}"
                ),
            ));
        }
        Ok(())
    }

    /// The structural checks; returns the robot as the spec sets it up and its zero-pose
    /// figures.
    pub(super) fn structure(
        &mut self,
        spec: &GaitSpec,
        urdf: &UrdfRobot,
    ) -> Result<(WalkingRobot, RobotFacts), SpecError> {
        self.chain_between_soles(spec, urdf)?;
        let legs = leg_joints(spec, urdf).unwrap_or_default();
        self.leg_counts(spec, urdf, &legs)?;
        let robot = WalkingRobot::new(urdf, &spec.robot_setup()).map_err(|e| self.robot_error(spec, e))?;
        self.mirror(spec, urdf, &robot, &legs)?;
        let names = |side: &[usize]| side.iter().map(|&j| urdf.joints[j].name.clone()).collect::<Vec<_>>();
        let facts = measure(&robot, [names(&legs[0]), names(&legs[1])]);
        self.sides(spec, &robot, &facts)?;
        self.default_joint_warnings(spec, urdf, &legs);
        Ok((robot, facts))
    }

    /// The pelvis lies on the tree path from one sole to the other.
    fn chain_between_soles(&self, spec: &GaitSpec, urdf: &UrdfRobot) -> Result<(), SpecError> {
        let (Some(pelvis), Some(left), Some(right)) = (
            urdf.link_index(&spec.pelvis),
            urdf.link_index(sole_link(&spec.soles.left)),
            urdf.link_index(sole_link(&spec.soles.right)),
        ) else {
            return Ok(());
        };
        let parent = parent_joints(urdf);
        let (links, joints) = path(urdf, &parent, left, right);
        // The solver works on bodies merged across fixed joints: any link welded to a body
        // of the chain (a `base_link` fixed to the link that carries the hips) is that body.
        let body = merged_bodies(urdf);
        let pelvis_body = body.get(pelvis).copied();
        if links.iter().any(|&l| body.get(l).copied() == pelvis_body) {
            return Ok(());
        }
        // The common ancestor: the one link of the path whose parent joint is off it.
        let mut on_path = vec![false; urdf.joints.len()];
        for &j in &joints {
            if let Some(slot) = on_path.get_mut(j) {
                *slot = true;
            }
        }
        let meet = links
            .iter()
            .find(|&&l| {
                parent.get(l).copied().flatten().is_none_or(|j| !on_path.get(j).copied().unwrap_or(false))
            })
            .map_or("?", |&l| urdf.links[l].name.as_str());
        let names: Vec<String> = links.iter().map(|&l| urdf.links[l].name.clone()).collect();
        Err(self.error(
            "pelvis",
            format!("{:?}", spec.pelvis),
            format!(
                "the pelvis is not on the chain between the soles (from `{}` to `{}`: {}): its orientation would not be a coordinate the legs control",
                sole_link(&spec.soles.left),
                sole_link(&spec.soles.right),
                listing(&names, 16)
            ),
            format!("a link on that chain between the hips, usually the one where the legs meet: {meet:?}"),
        ))
    }

    /// Six moving joints per leg.
    fn leg_counts(&self, spec: &GaitSpec, urdf: &UrdfRobot, legs: &[Vec<usize>; 2]) -> Result<(), SpecError> {
        let [l, r] = [legs[0].len(), legs[1].len()];
        if l == LEG_JOINTS && r == LEG_JOINTS {
            return Ok(());
        }
        let names = |side: &[usize]| {
            let n: Vec<String> = side.iter().map(|&j| urdf.joints[j].name.clone()).collect();
            if n.is_empty() { "none".to_owned() } else { listing(&n, 12) }
        };
        let legs_text = format!(
            "from the pelvis `{}`, the left leg has {l} moving joints ({}) and the right leg {r} ({})",
            spec.pelvis,
            names(&legs[0]),
            names(&legs[1])
        );
        let need = format!(
            "the gait needs {LEG_JOINTS} per leg (CoM 3, swing-sole pose 6 and pelvis orientation 3 make 12 task coordinates, and the mirror maps one leg onto the other)"
        );
        let foot = "a link of that foot, below its ankle joints, e.g. one of: ";
        let feet = listing(&foot_links(urdf), 16);
        let sole_error = |side: &str, sole: &SoleFrame| {
            let field = match sole {
                SoleFrame::Frame(_) => format!("soles.{side}"),
                SoleFrame::Offset { .. } => format!("soles.{side}.link"),
            };
            self.error(
                &field,
                format!("{:?}", sole_link(sole)),
                format!("{legs_text}: {need}; is this sole on the {side} foot?"),
                format!("{foot}{feet}"),
            )
        };
        Err(if l + r == 2 * LEG_JOINTS {
            self.error(
                "pelvis",
                format!("{:?}", spec.pelvis),
                format!("{legs_text}: the pelvis splits the legs unevenly; {need}"),
                "the link where the two legs meet (above both hip joints)",
            )
        } else if l == LEG_JOINTS {
            sole_error("right", &spec.soles.right)
        } else if r == LEG_JOINTS {
            sole_error("left", &spec.soles.left)
        } else {
            self.error(
                "soles",
                format!("({:?}, {:?})", sole_link(&spec.soles.left), sole_link(&spec.soles.right)),
                format!("{legs_text}: {need}"),
                format!("each sole on a link of its foot, below the ankle joints, e.g. one of: {feet}"),
            )
        })
    }

    /// A [`RobotError`] left after the checks above, placed on the field that causes it.
    fn robot_error(&self, spec: &GaitSpec, e: RobotError) -> SpecError {
        let message = e.to_string();
        match &e {
            RobotError::Gravity(g) => self.error("gravity", num(*g), message, "a finite number > 0 [m/s^2]"),
            RobotError::SameSole(_) => self.error(
                "soles",
                format!("({:?}, {:?})", sole_link(&spec.soles.left), sole_link(&spec.soles.right)),
                message,
                "two different frames, one on each foot",
            ),
            RobotError::Task(TaskModelError::PelvisOffChain { .. } | TaskModelError::UnknownFrame { .. }) => {
                self.error(
                    "pelvis",
                    format!("{:?}", spec.pelvis),
                    message,
                    "a link on the chain between the soles",
                )
            }
            RobotError::Task(_) => self.error(
                "soles",
                format!("({:?}, {:?})", sole_link(&spec.soles.left), sole_link(&spec.soles.right)),
                message,
                "each sole on a link of its foot, below the ankle joints",
            ),
            RobotError::Symmetry(SymmetryError::AxisMismatch { joint, twin, .. }) => {
                let pair = spec
                    .mirror_pairs
                    .iter()
                    .position(|(a, b)| [a, b].iter().any(|n| *n == joint || *n == twin));
                match pair {
                    Some(k) => {
                        let (a, b) = &spec.mirror_pairs[k];
                        self.error(
                            &format!("mirror_pairs[{k}]"),
                            format!("({a:?}, {b:?})"),
                            message,
                            "a pair of joints that mirror each other through the sagittal plane (a left joint and its right twin)",
                        )
                    }
                    None => self.error(
                        "mirror_pairs",
                        format!("{:?}", spec.mirror_pairs),
                        message,
                        "pairs (\"LeftJoint\", \"RightJoint\") naming each joint's real twin",
                    ),
                }
            }
            RobotError::Symmetry(_) => self.error(
                "mirror_pairs",
                format!("{:?}", spec.mirror_pairs),
                message,
                "pairs of URDF joint names (\"LeftJoint\", \"RightJoint\")",
            ),
            RobotError::Model(_) => self.error(
                "robot",
                robot_value(spec),
                message,
                "a URDF whose tree can be rooted at each sole",
            ),
        }
    }

    /// E is an involution and maps the k-th joint of each leg onto the k-th of the other.
    fn mirror(
        &self,
        spec: &GaitSpec,
        urdf: &UrdfRobot,
        robot: &WalkingRobot,
        legs: &[Vec<usize>; 2],
    ) -> Result<(), SpecError> {
        let model = robot.right.task.model();
        let q = |urdf_joint: usize| model.joint_index(&urdf.joints[urdf_joint].name).ok();
        let name = |qi: usize| model.joints().get(qi).map_or("?", |j| j.name.as_str()).to_owned();
        let twin = &robot.mirror.twin;
        let in_pairs = |a: &str, b: &str| {
            spec.mirror_pairs
                .iter()
                .position(|(x, y)| [x, y].iter().any(|n| n.as_str() == a || n.as_str() == b))
        };
        let suggested: Vec<String> = legs[0]
            .iter()
            .zip(&legs[1])
            .map(|(&a, &b)| format!("({:?}, {:?})", urdf.joints[a].name, urdf.joints[b].name))
            .collect();
        let blame = |a: String, b: String, what: String| match in_pairs(&a, &b) {
            Some(k) => {
                let (x, y) = &spec.mirror_pairs[k];
                self.error(
                    &format!("mirror_pairs[{k}]"),
                    format!("({x:?}, {y:?})"),
                    what,
                    format!(
                        "pairs that map each leg onto the other, joint by joint from the pelvis: {}",
                        suggested.join(", ")
                    ),
                )
            }
            None => self.error(
                "mirror_pairs",
                format!("{:?}", spec.mirror_pairs),
                format!("{what} (paired by the joint names)"),
                format!("`mirror_pairs: [{}]`", suggested.join(", ")),
            ),
        };
        for (j, &t) in twin.iter().enumerate() {
            if twin.get(t) != Some(&j) {
                let back = twin.get(t).map_or("?".to_owned(), |&b| name(b));
                return Err(blame(
                    name(j),
                    name(t),
                    format!(
                        "the mirror E pairs `{}` with `{}` but `{}` with `{back}`: each joint must have one twin",
                        name(j),
                        name(t),
                        name(t)
                    ),
                ));
            }
        }
        for (&l, &r) in legs[0].iter().zip(&legs[1]) {
            let (Some(lq), Some(rq)) = (q(l), q(r)) else { continue };
            if twin.get(lq) != Some(&rq) {
                let got = twin.get(lq).map_or("?".to_owned(), |&t| name(t));
                return Err(blame(
                    name(lq),
                    got.clone(),
                    format!(
                        "the mirror E maps left-leg joint `{}` onto `{got}`, not onto `{}`, the right-leg joint at the same place from the pelvis",
                        name(lq),
                        name(rq)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The left sole at +y of the right one, the CoM above the soles.
    fn sides(&self, spec: &GaitSpec, robot: &WalkingRobot, facts: &RobotFacts) -> Result<(), SpecError> {
        let [x, y, z] = facts.left_sole_in_right;
        let value = format!("({:?}, {:?})", sole_link(&spec.soles.left), sole_link(&spec.soles.right));
        if y.is_nan() || y <= 0.0 {
            return Err(self.error(
                "soles",
                value,
                format!(
                    "at the zero pose the left sole `{}` is at ({:.4}, {:.4}, {:.4}) m in the right sole's frame `{}`, not at +y: the soles are swapped, or their frames do not have x forward and y to the left",
                    robot.sole_names[0], x, y, z, robot.sole_names[1]
                ),
                "`left:` a sole on the left foot (at +y of the right sole, in the right sole's frame), `right:` one on the right foot",
            ));
        }
        let h = facts.straight_leg_com_height;
        if h.is_nan() || h <= 0.0 {
            return Err(self.error(
                "soles",
                value,
                format!(
                    "at the zero pose the CoM is at z = {} m in the stance sole's frame: the sole frames' z axes do not point up toward the body",
                    num(h)
                ),
                "sole frames with z up (toward the body) and x forward at the zero pose",
            ));
        }
        Ok(())
    }

    /// Joints off the legs stay at 0 unless a step sets them: warn when 0 is outside a
    /// joint's limits (iCub's elbows: [0.096, 1.85]).
    fn default_joint_warnings(&mut self, spec: &GaitSpec, urdf: &UrdfRobot, legs: &[Vec<usize>; 2]) {
        for checked in &super::validate::checked_steps(spec) {
            let step = &*checked.step;
            if !checked.owns(&["upper_body"]) {
                continue;
            }
            let outside: Vec<String> = urdf
                .joints
                .iter()
                .enumerate()
                .filter(|(j, joint)| {
                    joint.kind != JointType::Fixed && !legs.iter().any(|leg| leg.contains(j))
                })
                .filter(|(_, joint)| !step.upper_body.iter().any(|(n, _)| *n == joint.name))
                .filter_map(|(_, joint)| {
                    let l = joint.limits?;
                    (l.lower > 0.0 || l.upper < 0.0)
                        .then(|| format!("{} [{}, {}]", joint.name, num(l.lower), num(l.upper)))
                })
                .collect();
            if !outside.is_empty() {
                self.warn(
                    &checked.path("upper_body"),
                    format!(
                        "the joints it does not list stay at 0, outside their URDF limits: {}; give each a target inside its limits (reported by the run, fatal with `fail_on.joint_limits`)",
                        listing(&outside, 24)
                    ),
                );
            }
        }
    }
}

pub(super) fn robot_value(spec: &GaitSpec) -> String {
    match &spec.robot {
        RobotSource::Romeo => "Romeo".into(),
        RobotSource::Urdf(p) => format!("Urdf({p:?})"),
    }
}
