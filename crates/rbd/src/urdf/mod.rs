//! Reading a URDF into a validated, tree-agnostic link graph.
//!
//! The graph keeps links and joints exactly as the URDF writes them; rooting the tree at a
//! chosen link or frame is the private `tree` module's job.

use crate::error::RbdError;
use crate::spatial::{Inertia, Mat3, Se3, Vec3, rotation};
use std::collections::HashMap;

mod collision;

pub use collision::{Collision, Geometry};

/// Kind of a URDF joint that egait models.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointType {
    /// Rotation about an axis, with position limits.
    Revolute,
    /// Rotation about an axis, without position limits.
    Continuous,
    /// Translation along an axis.
    Prismatic,
    /// No motion: the child is welded to the parent.
    Fixed,
}

/// Position, velocity and effort limits of a joint, as the URDF gives them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Lower position limit \[rad or m\].
    pub lower: f64,
    /// Upper position limit \[rad or m\].
    pub upper: f64,
    /// Effort limit \[N m or N\].
    pub effort: f64,
    /// Velocity limit \[rad/s or m/s\].
    pub velocity: f64,
}

/// A URDF link: name, inertia and collision geometry in the link frame.
#[derive(Clone, Debug)]
pub struct UrdfLink {
    /// Link name.
    pub name: String,
    /// Spatial inertia in the link frame.
    pub inertia: Inertia,
    /// The link's `<collision>` shapes in URDF order (empty when it has none), each placed
    /// in the link frame: what a tool needs to find, e.g., the lowest point of a foot.
    pub collisions: Vec<Collision>,
}

/// A URDF joint between two links.
#[derive(Clone, Debug)]
pub struct UrdfJoint {
    /// Joint name.
    pub name: String,
    /// Joint kind.
    pub kind: JointType,
    /// Index of the parent link.
    pub parent: usize,
    /// Index of the child link.
    pub child: usize,
    /// Pose of the joint frame (= child frame at zero angle) in the parent link frame.
    pub origin: Se3,
    /// Unit axis in the joint frame (zero for fixed joints).
    pub axis: Vec3,
    /// Limits (None for fixed and continuous joints).
    pub limits: Option<JointLimits>,
}

/// A physically questionable but usable property of the URDF.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelWarning {
    /// The principal moments of inertia break the triangle inequality
    /// (`I1 + I2 >= I3`), which no real mass distribution does.
    ImpossibleInertia {
        /// The link.
        link: String,
        /// Principal moments about the CoM, ascending.
        principal_moments: [f64; 3],
    },
}

impl std::fmt::Display for ModelWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ModelWarning::ImpossibleInertia { link, principal_moments: [a, b, c] } => write!(
                f,
                "link `{link}`: principal moments {a:.3e}, {b:.3e}, {c:.3e} kg m^2 break the triangle inequality ({a:.3e} + {b:.3e} < {c:.3e}); loaded as written"
            ),
        }
    }
}

/// A URDF read and checked: links, joints, and the index of the root link.
#[derive(Clone, Debug)]
pub struct UrdfRobot {
    /// Robot name.
    pub name: String,
    /// Links in URDF order.
    pub links: Vec<UrdfLink>,
    /// Joints in URDF order.
    pub joints: Vec<UrdfJoint>,
    /// The link without parent joint.
    pub root_link: usize,
    /// Physically questionable properties found while reading.
    pub warnings: Vec<ModelWarning>,
}

impl UrdfRobot {
    /// Reads a URDF file.
    pub fn from_file(path: impl AsRef<std::path::Path>) -> Result<UrdfRobot, RbdError> {
        let path = path.as_ref();
        let text =
            std::fs::read_to_string(path).map_err(|source| RbdError::Io { path: path.to_owned(), source })?;
        UrdfRobot::from_str(&text)
    }

    /// Parses URDF text.
    #[allow(clippy::should_implement_trait)]
    pub fn from_str(text: &str) -> Result<UrdfRobot, RbdError> {
        check_joint_types(text)?;
        let robot = urdf_rs::read_from_string(text).map_err(|e| RbdError::Xml { message: e.to_string() })?;
        build(robot)
    }

    /// Index of the link with this name.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }
}

/// Finds joint `type` attributes that urdf-rs would reject or egait does not model, so the
/// error can name the joint and its line instead of a generic deserialisation failure.
/// Comments are skipped, and so are `<joint>` tags without a `type` attribute: those are
/// references to a joint (e.g. inside a ROS `<transmission>`), not joint definitions.
fn check_joint_types(text: &str) -> Result<(), RbdError> {
    let mut rest = text;
    let mut offset = 0;
    while let Some(pos) = rest.find("<joint") {
        let start = offset + pos;
        if let Some(c) = rest[..pos].find("<!--") {
            // A comment opens before this tag: resume after its end.
            let c = offset + c;
            offset = text[c..].find("-->").map_or(text.len(), |e| c + e + 3);
            rest = &text[offset..];
            continue;
        }
        let tag_end = text[start..].find('>').map_or(text.len(), |e| start + e);
        let tag = &text[start..tag_end];
        let next = tag.as_bytes().get(6).copied();
        if matches!(next, Some(b' ' | b'\t' | b'\n' | b'\r'))
            && let Some(kind) = attribute(tag, "type")
            && !matches!(kind, "revolute" | "continuous" | "prismatic" | "fixed")
        {
            let line = text[..start].matches('\n').count() + 1;
            return Err(RbdError::UnknownJointType {
                joint: attribute(tag, "name").unwrap_or("?").to_owned(),
                kind: kind.to_owned(),
                line,
            });
        }
        offset = tag_end.max(start + 1);
        rest = &text[offset..];
    }
    Ok(())
}

/// The value of `name="..."` (or `name='...'`) inside an XML start tag.
fn attribute<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let mut search = tag;
    while let Some(pos) = search.find(name) {
        let before_ok = pos == 0 || search.as_bytes()[pos - 1].is_ascii_whitespace();
        let after = search[pos + name.len()..].trim_start();
        if before_ok && let Some(after_eq) = after.strip_prefix('=') {
            let after_eq = after_eq.trim_start();
            let quote = after_eq.chars().next()?;
            if quote == '"' || quote == '\'' {
                let body = &after_eq[1..];
                return body.find(quote).map(|end| &body[..end]);
            }
        }
        search = &search[pos + name.len()..];
    }
    None
}

fn pose_to_se3(p: &urdf_rs::Pose) -> Se3 {
    let [r, pi, y] = p.rpy.0;
    Se3::new(rotation::from_rpy(r, pi, y), Vec3(p.xyz.0))
}

fn check_finite(what: &'static str, name: &str, values: &[f64]) -> Result<(), RbdError> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(RbdError::NonFinite { what, name: name.to_owned(), value }),
        None => Ok(()),
    }
}

fn build(robot: urdf_rs::Robot) -> Result<UrdfRobot, RbdError> {
    if robot.links.is_empty() {
        return Err(RbdError::Empty);
    }
    let mut link_index = HashMap::new();
    let mut links = Vec::with_capacity(robot.links.len());
    let mut warnings = Vec::new();
    for (i, l) in robot.links.iter().enumerate() {
        if link_index.insert(l.name.clone(), i).is_some() {
            return Err(RbdError::DuplicateName { what: "link", name: l.name.clone() });
        }
        links.push(read_link(l, &mut warnings)?);
    }

    let mut joint_names = HashMap::new();
    let mut joints = Vec::with_capacity(robot.joints.len());
    let mut has_parent: Vec<Option<usize>> = vec![None; links.len()];
    for (ji, j) in robot.joints.iter().enumerate() {
        if joint_names.insert(j.name.clone(), ji).is_some() {
            return Err(RbdError::DuplicateName { what: "joint", name: j.name.clone() });
        }
        let find = |role: &'static str, link: &str| {
            link_index.get(link).copied().ok_or_else(|| RbdError::UnknownLink {
                joint: j.name.clone(),
                role,
                link: link.to_owned(),
            })
        };
        let parent = find("parent", &j.parent.link)?;
        let child = find("child", &j.child.link)?;
        if has_parent[child].is_some() || parent == child {
            return Err(RbdError::Cycle { link: links[child].name.clone() });
        }
        has_parent[child] = Some(ji);
        check_finite("joint origin", &j.name, &[j.origin.xyz.0, j.origin.rpy.0].concat())?;
        let kind = match &j.joint_type {
            urdf_rs::JointType::Revolute => JointType::Revolute,
            urdf_rs::JointType::Continuous => JointType::Continuous,
            urdf_rs::JointType::Prismatic => JointType::Prismatic,
            urdf_rs::JointType::Fixed => JointType::Fixed,
            other => {
                return Err(RbdError::UnknownJointType {
                    joint: j.name.clone(),
                    kind: format!("{other:?}").to_lowercase(),
                    line: 0,
                });
            }
        };
        let axis = if kind == JointType::Fixed {
            Vec3::ZERO
        } else {
            let a = Vec3(j.axis.xyz.0);
            check_finite("joint axis", &j.name, &a.0)?;
            let n = a.norm();
            if n < 1e-12 {
                return Err(RbdError::ZeroAxis { joint: j.name.clone(), axis: a.0 });
            }
            a * (1.0 / n)
        };
        let limits = matches!(kind, JointType::Revolute | JointType::Prismatic).then(|| JointLimits {
            lower: j.limit.lower,
            upper: j.limit.upper,
            effort: j.limit.effort,
            velocity: j.limit.velocity,
        });
        joints.push(UrdfJoint {
            name: j.name.clone(),
            kind,
            parent,
            child,
            origin: pose_to_se3(&j.origin),
            axis,
            limits,
        });
    }

    let roots: Vec<usize> = (0..links.len()).filter(|&i| has_parent[i].is_none()).collect();
    let root_link = match roots.as_slice() {
        [r] => *r,
        [] => return Err(RbdError::Cycle { link: links[0].name.clone() }),
        many => {
            return Err(RbdError::MultipleRoots {
                roots: many.iter().map(|&i| links[i].name.clone()).collect(),
            });
        }
    };
    // With one parent per link and a single root, a link not reachable from the root sits on
    // a cycle of parent joints.
    let mut reached = vec![false; links.len()];
    let mut stack = vec![root_link];
    reached[root_link] = true;
    while let Some(l) = stack.pop() {
        for j in joints.iter().filter(|j| j.parent == l) {
            if !reached[j.child] {
                reached[j.child] = true;
                stack.push(j.child);
            }
        }
    }
    if let Some(l) = reached.iter().position(|r| !r) {
        return Err(RbdError::Cycle { link: links[l].name.clone() });
    }
    Ok(UrdfRobot { name: robot.name, links, joints, root_link, warnings })
}

fn read_link(l: &urdf_rs::Link, warnings: &mut Vec<ModelWarning>) -> Result<UrdfLink, RbdError> {
    let inertial = &l.inertial;
    let mass = inertial.mass.value;
    let i = &inertial.inertia;
    check_finite("mass", &l.name, &[mass])?;
    check_finite("inertia", &l.name, &[i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz])?;
    check_finite("inertial origin", &l.name, &[inertial.origin.xyz.0, inertial.origin.rpy.0].concat())?;
    if mass < 0.0 {
        return Err(RbdError::NegativeMass { link: l.name.clone(), mass });
    }
    let at_com_local = Mat3::symmetric(i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz);
    let eig = at_com_local.symmetric_eigenvalues();
    // A point mass (all-zero inertia) is a valid body; anything else must be positive definite.
    let point_mass = [i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz].iter().all(|&e| e == 0.0);
    if !point_mass && eig[0] <= 0.0 {
        return Err(RbdError::InertiaNotPositiveDefinite { link: l.name.clone(), eigenvalues: eig });
    }
    if !point_mass && eig[0] + eig[1] < eig[2] * (1.0 - 1e-9) {
        warnings.push(ModelWarning::ImpossibleInertia { link: l.name.clone(), principal_moments: eig });
    }
    let origin = pose_to_se3(&inertial.origin);
    let rot_at_com = Mat3::congruence(&origin.rot, &at_com_local);
    Ok(UrdfLink {
        name: l.name.clone(),
        inertia: Inertia::from_com(mass, origin.trans, rot_at_com),
        collisions: collision::read_collisions(&l.name, &l.collision)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn attribute_reader_handles_both_quotes_and_prefixed_names() {
        let tag = "<joint name=\"a\" xtype='no' type='revolute'";
        assert_eq!(attribute(tag, "type"), Some("revolute"));
        assert_eq!(attribute(tag, "name"), Some("a"));
    }
}
