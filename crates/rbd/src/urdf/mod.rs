//! Reading a URDF into a validated, tree-agnostic link graph.
//!
//! The graph keeps links and joints exactly as the URDF writes them; rooting the tree at a
//! chosen link or frame is the private `tree` module's job.
//!
//! The reader is egait's own, on quick-xml's streaming parser (`document`), so that it is
//! linear in the file size, never recursive, and every error names the element, its link or
//! joint and its line. urdf-rs 0.10, used before, could not give that: its errors carry no
//! line (`custom: invalid float literal`), its XML layers recurse (12,300 nested elements
//! overflowed the stack), it silently drops unparsable vector entries (`xyz="1 x 0 0"` read
//! as `1 0 0`), it deserialises visuals (a bare `<texture/>` was fatal), and it parses at
//! about 0.1 ms per link (a 100,000-link file: over 10 s). Only what the dynamics and the shape tools use is read: `<visual>`,
//! `<material>`, `<transmission>`, `<gazebo>` and other extensions are skipped unread, so a
//! visual-only quirk (iCub's bare `<texture/>`) cannot stop a dynamics load.

use crate::error::RbdError;
use crate::spatial::{Inertia, Se3, Vec3};
use std::collections::HashMap;

mod collision;
mod document;
mod joint;
mod link;
mod values;
mod writer;

pub use collision::{Collision, Geometry};
pub use document::{MAX_ATTRIBUTES, MAX_XML_DEPTH};
pub use link::{INERTIA_TOLERANCE, inertia_scale};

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

impl JointLimits {
    /// How far `value` lies outside the position limits ([`position_limit_excess`]).
    pub fn position_excess(&self, value: f64) -> f64 {
        position_limit_excess(value, self.lower, self.upper)
    }
}

/// How far `value` lies outside `[lower, upper]`, signed: `value - lower` (negative) below,
/// `value - upper` (positive) above, 0 inside, on a bound, or for NaN.
pub fn position_limit_excess(value: f64, lower: f64, upper: f64) -> f64 {
    if value < lower {
        value - lower
    } else if value > upper {
        value - upper
    } else {
        0.0
    }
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
    /// Reads a URDF file: only a regular file of at most
    /// [`MAX_INPUT_BYTES`](crate::text_file::MAX_INPUT_BYTES), so that a FIFO, a device or a
    /// huge file is a clear error instead of a read that never ends.
    pub fn from_file(path: impl AsRef<std::path::Path>) -> Result<UrdfRobot, RbdError> {
        let text = crate::text_file::read_text_file(path.as_ref(), crate::text_file::MAX_INPUT_BYTES)?;
        UrdfRobot::from_str(&text)
    }

    /// Parses URDF text.
    #[allow(clippy::should_implement_trait)]
    pub fn from_str(text: &str) -> Result<UrdfRobot, RbdError> {
        build(&document::parse(text)?)
    }

    /// Index of the link with this name (a linear search: for one-off look-ups).
    #[must_use]
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }
}

/// Interprets a parsed document: the links, then the joints (which refer to links by name),
/// then the graph check. Linear in the number of elements.
fn build(doc: &document::Document<'_>) -> Result<UrdfRobot, RbdError> {
    let root = &doc.elements[0];
    if root.name != "robot" {
        return Err(RbdError::NotARobot { found: root.name.to_string(), line: root.line });
    }
    let name = root.attribute("name").unwrap_or_default().to_owned();
    let mut link_index: HashMap<&str, usize> = HashMap::new();
    let mut link_lines = Vec::new();
    let mut links = Vec::new();
    let mut warnings = Vec::new();
    for e in doc.children_named(root, "link") {
        let link_name = values::required(e, "name", values::Owner { kind: "link", name: "" })?;
        if let Some(&first) = link_index.get(link_name) {
            return Err(RbdError::DuplicateName {
                what: "link",
                name: link_name.to_owned(),
                line: e.line,
                first_line: link_lines[first],
            });
        }
        link_index.insert(link_name, links.len());
        link_lines.push(e.line);
        links.push(link::read_link(doc, e, link_name, &mut warnings)?);
    }
    if links.is_empty() {
        return Err(RbdError::Empty);
    }

    let mut joint_index: HashMap<&str, usize> = HashMap::new();
    let mut joint_lines = Vec::new();
    let mut joints = Vec::new();
    // The joint whose child each link is.
    let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
    for e in doc.children_named(root, "joint") {
        let joint_name = values::required(e, "name", values::Owner { kind: "joint", name: "" })?;
        if let Some(&first) = joint_index.get(joint_name) {
            return Err(RbdError::DuplicateName {
                what: "joint",
                name: joint_name.to_owned(),
                line: e.line,
                first_line: joint_lines[first],
            });
        }
        let j = joint::read_joint(doc, e, joint_name, &link_index)?;
        if parent_joint[j.child].is_some() || j.parent == j.child {
            return Err(RbdError::Cycle { link: links[j.child].name.clone(), joint: j.name, line: e.line });
        }
        parent_joint[j.child] = Some(joints.len());
        joint_index.insert(joint_name, joints.len());
        joint_lines.push(e.line);
        joints.push(j);
    }

    let root_link = find_root(&links, &joints, &parent_joint, &link_lines, &joint_lines)?;
    Ok(UrdfRobot { name, links, joints, root_link, warnings })
}

/// The single link without a parent joint, after checking that every link hangs from it.
/// With one parent per link and a single root, a link not reachable from the root sits on a
/// cycle of parent joints. One pass over the joints (child lists as linked lists), one
/// depth-first walk.
fn find_root(
    links: &[UrdfLink],
    joints: &[UrdfJoint],
    parent_joint: &[Option<usize>],
    link_lines: &[usize],
    joint_lines: &[usize],
) -> Result<usize, RbdError> {
    let roots: Vec<usize> = (0..links.len()).filter(|&i| parent_joint[i].is_none()).collect();
    let cycle_at = |l: usize| {
        let j = parent_joint[l].expect("a link on a cycle has a parent joint");
        RbdError::Cycle { link: links[l].name.clone(), joint: joints[j].name.clone(), line: joint_lines[j] }
    };
    let root_link = match roots.as_slice() {
        [r] => *r,
        [] => return Err(cycle_at(0)),
        many => {
            return Err(RbdError::MultipleRoots {
                roots: many.iter().map(|&i| links[i].name.clone()).collect(),
                lines: many.iter().map(|&i| link_lines[i]).collect(),
            });
        }
    };
    const NONE: usize = usize::MAX;
    let mut first_child_joint = vec![NONE; links.len()];
    let mut next_sibling_joint = vec![NONE; joints.len()];
    for (ji, j) in joints.iter().enumerate().rev() {
        next_sibling_joint[ji] = first_child_joint[j.parent];
        first_child_joint[j.parent] = ji;
    }
    let mut reached = vec![false; links.len()];
    let mut stack = vec![root_link];
    reached[root_link] = true;
    while let Some(l) = stack.pop() {
        let mut ji = first_child_joint[l];
        while ji != NONE {
            let child = joints[ji].child;
            if !reached[child] {
                reached[child] = true;
                stack.push(child);
            }
            ji = next_sibling_joint[ji];
        }
    }
    match reached.iter().position(|r| !r) {
        Some(l) => Err(cycle_at(l)),
        None => Ok(root_link),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_limit_excess_is_signed_and_zero_inside() {
        assert_eq!(position_limit_excess(-1.5, -1.0, 2.0), -0.5);
        assert_eq!(position_limit_excess(2.25, -1.0, 2.0), 0.25);
        for inside in [-1.0, 0.0, 2.0, f64::NAN] {
            assert_eq!(position_limit_excess(inside, -1.0, 2.0), 0.0, "{inside}");
        }
        let limits = JointLimits { lower: 0.0, upper: 1.0, effort: 1.0, velocity: 1.0 };
        assert_eq!(limits.position_excess(1.5), 0.5);
    }
}
