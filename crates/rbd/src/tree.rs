//! Rooting a URDF link graph at any link or frame: the kinematic tree in topological order.
//!
//! Links welded by fixed joints are merged into one body; each URDF link stays a named frame
//! of its body. Moving joints become the tree's joints; a joint whose URDF child is on the
//! root side is traversed backwards: its placement is inverted and its axis negated, so the
//! joint value means what the URDF says in every rooting.

use crate::joint::{JointKind, JointModel};
use crate::spatial::{Inertia, Se3};
use crate::urdf::{JointType, UrdfRobot};

/// The rooted tree, in depth-first preorder (body 0 is the root body).
#[derive(Clone, Debug)]
pub(crate) struct Tree {
    pub parent: Vec<usize>,
    pub joint: Vec<JointModel>,
    pub x_tree: Vec<Se3>,
    pub inertia: Vec<Inertia>,
    /// URDF joint index moving body i (usize::MAX for the root).
    pub urdf_joint: Vec<usize>,
    /// Whether body i's joint is traversed against its URDF direction.
    pub reversed: Vec<bool>,
    /// Name of the URDF link that names the body.
    pub body_name: Vec<String>,
    /// For every URDF link: (body, pose of the link frame in the body frame).
    pub link_frame: Vec<(usize, Se3)>,
}

/// Builds the tree rooted at URDF link `root_link`, whose frame becomes the root body frame.
pub(crate) fn root_at(robot: &UrdfRobot, root_link: usize) -> Tree {
    let n_links = robot.links.len();
    let mut incident = vec![Vec::new(); n_links];
    for (ji, j) in robot.joints.iter().enumerate() {
        incident[j.parent].push(ji);
        incident[j.child].push(ji);
    }
    let mut builder = Builder {
        robot,
        incident,
        visited_joint: vec![false; robot.joints.len()],
        tree: Tree {
            parent: Vec::new(),
            joint: Vec::new(),
            x_tree: Vec::new(),
            inertia: Vec::new(),
            urdf_joint: Vec::new(),
            reversed: Vec::new(),
            body_name: Vec::new(),
            link_frame: vec![(usize::MAX, Se3::IDENTITY); n_links],
        },
    };
    let root_joint = JointModel { kind: JointKind::Revolute, axis: crate::spatial::Vec3::ZERO };
    builder.add_body(usize::MAX, root_joint, Se3::IDENTITY, usize::MAX, false, root_link, Se3::IDENTITY);
    builder.tree
}

struct Builder<'a> {
    robot: &'a UrdfRobot,
    incident: Vec<Vec<usize>>,
    visited_joint: Vec<bool>,
    tree: Tree,
}

impl Builder<'_> {
    /// Adds a body entered through a joint, whose frame holds URDF link `start` at pose
    /// `start_offset`, then its subtree (depth first, URDF joint order).
    #[allow(clippy::too_many_arguments)]
    fn add_body(
        &mut self,
        parent: usize,
        joint: JointModel,
        x_tree: Se3,
        urdf_joint: usize,
        reversed: bool,
        start: usize,
        start_offset: Se3,
    ) {
        let body = self.tree.parent.len();
        self.tree.parent.push(parent);
        self.tree.joint.push(joint);
        self.tree.x_tree.push(x_tree);
        self.tree.urdf_joint.push(urdf_joint);
        self.tree.reversed.push(reversed);
        self.tree.body_name.push(self.robot.links[start].name.clone());
        self.tree.inertia.push(Inertia::ZERO);

        // The cluster of links welded to `start` by fixed joints, with their offsets.
        let mut cluster = vec![(start, start_offset)];
        let mut moving = Vec::new();
        let mut k = 0;
        while k < cluster.len() {
            let (link, offset) = cluster[k];
            k += 1;
            self.tree.link_frame[link] = (body, offset);
            self.tree.inertia[body] += self.robot.links[link].inertia.transformed(&offset);
            for &ji in &self.incident[link] {
                if self.visited_joint[ji] {
                    continue;
                }
                self.visited_joint[ji] = true;
                let j = &self.robot.joints[ji];
                if j.kind == JointType::Fixed {
                    if j.parent == link {
                        cluster.push((j.child, offset * j.origin));
                    } else {
                        cluster.push((j.parent, offset * j.origin.inverse()));
                    }
                } else {
                    moving.push((ji, link, offset));
                }
            }
        }
        moving.sort_by_key(|&(ji, _, _)| ji);
        for (ji, link, offset) in moving {
            let j = &self.robot.joints[ji];
            let kind =
                if j.kind == JointType::Prismatic { JointKind::Prismatic } else { JointKind::Revolute };
            if j.parent == link {
                // Forward: child frame = joint frame after the motion.
                let jm = JointModel { kind, axis: j.axis };
                self.add_body(body, jm, offset * j.origin, ji, false, j.child, Se3::IDENTITY);
            } else {
                // Backward: (origin * X(a, q))^-1 = X(-a, q) * origin^-1, so the new body frame
                // sits at the URDF child frame and the URDF parent link is at origin^-1 in it.
                let jm = JointModel { kind, axis: -j.axis };
                self.add_body(body, jm, offset, ji, true, j.parent, j.origin.inverse());
            }
        }
    }
}
