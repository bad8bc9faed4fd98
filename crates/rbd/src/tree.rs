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

/// Builds the tree rooted at URDF link `root_link`, which sits at `root_offset` in the root
/// body frame (the identity: the link frame is the root body frame).
pub(crate) fn root_at(robot: &UrdfRobot, root_link: usize, root_offset: Se3) -> Tree {
    let n_links = robot.links.len();
    let incident = Incidence::new(robot);
    let mut builder = Builder {
        robot,
        incident,
        visited_joint: vec![false; robot.joints.len()],
        cluster: Vec::new(),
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
    builder.build(Entry {
        parent: usize::MAX,
        joint: root_joint,
        x_tree: Se3::IDENTITY,
        urdf_joint: usize::MAX,
        reversed: false,
        start: root_link,
        start_offset: root_offset,
    });
    builder.tree
}

/// The joints touching each link, in URDF joint order, in one flat array (compressed rows:
/// two allocations for the whole robot instead of one per link).
struct Incidence {
    /// Joints of link `l`: `joints[start[l]..start[l + 1]]`.
    start: Vec<usize>,
    joints: Vec<usize>,
}

impl Incidence {
    fn new(robot: &UrdfRobot) -> Incidence {
        let mut start = vec![0; robot.links.len() + 1];
        for j in &robot.joints {
            start[j.parent + 1] += 1;
            start[j.child + 1] += 1;
        }
        for l in 0..robot.links.len() {
            start[l + 1] += start[l];
        }
        let mut fill = start.clone();
        let mut joints = vec![0; start[robot.links.len()]];
        for (ji, j) in robot.joints.iter().enumerate() {
            for link in [j.parent, j.child] {
                joints[fill[link]] = ji;
                fill[link] += 1;
            }
        }
        Incidence { start, joints }
    }

    fn of(&self, link: usize) -> &[usize] {
        &self.joints[self.start[link]..self.start[link + 1]]
    }
}

/// A body still to add: entered through a joint, its frame holding URDF link `start` at pose
/// `start_offset`.
struct Entry {
    parent: usize,
    joint: JointModel,
    x_tree: Se3,
    urdf_joint: usize,
    reversed: bool,
    start: usize,
    start_offset: Se3,
}

struct Builder<'a> {
    robot: &'a UrdfRobot,
    incident: Incidence,
    visited_joint: Vec<bool>,
    /// Scratch list of the links of the body being added, kept to reuse its memory.
    cluster: Vec<(usize, Se3)>,
    tree: Tree,
}

impl Builder<'_> {
    /// Adds the body of `root` and every body below it, depth first, the children of each
    /// body in URDF joint order. The pending bodies live on an explicit stack (children
    /// pushed in reverse order, so the first is popped first): the preorder of a recursive
    /// walk, with no recursion whose depth grows with the robot.
    fn build(&mut self, root: Entry) {
        let mut pending = vec![root];
        let mut moving = Vec::new();
        while let Some(entry) = pending.pop() {
            let body = self.add_body(&entry, &mut moving);
            let first_child = pending.len();
            for &(ji, link, offset) in &moving {
                let j = &self.robot.joints[ji];
                let kind =
                    if j.kind == JointType::Prismatic { JointKind::Prismatic } else { JointKind::Revolute };
                pending.push(if j.parent == link {
                    // Forward: child frame = joint frame after the motion.
                    Entry {
                        parent: body,
                        joint: JointModel { kind, axis: j.axis },
                        x_tree: offset * j.origin,
                        urdf_joint: ji,
                        reversed: false,
                        start: j.child,
                        start_offset: Se3::IDENTITY,
                    }
                } else {
                    // Backward: (origin * X(a, q))^-1 = X(-a, q) * origin^-1, so the new body
                    // frame sits at the URDF child frame and the URDF parent link is at
                    // origin^-1 in it.
                    Entry {
                        parent: body,
                        joint: JointModel { kind, axis: -j.axis },
                        x_tree: offset,
                        urdf_joint: ji,
                        reversed: true,
                        start: j.parent,
                        start_offset: j.origin.inverse(),
                    }
                });
            }
            pending[first_child..].reverse();
        }
    }

    /// Adds the body of `entry` with the cluster of links welded to its start link by fixed
    /// joints (their inertias merged), and leaves in `moving` the moving joints leaving the
    /// cluster, in URDF joint order: (URDF joint, cluster link it leaves from, that link's
    /// pose in the body frame). Returns the new body's index.
    fn add_body(&mut self, entry: &Entry, moving: &mut Vec<(usize, usize, Se3)>) -> usize {
        let body = self.tree.parent.len();
        self.tree.parent.push(entry.parent);
        self.tree.joint.push(entry.joint);
        self.tree.x_tree.push(entry.x_tree);
        self.tree.urdf_joint.push(entry.urdf_joint);
        self.tree.reversed.push(entry.reversed);
        self.tree.body_name.push(self.robot.links[entry.start].name.clone());
        self.tree.inertia.push(Inertia::ZERO);

        // The cluster of links welded to `start` by fixed joints, with their offsets.
        let cluster = &mut self.cluster;
        cluster.clear();
        cluster.push((entry.start, entry.start_offset));
        moving.clear();
        let mut k = 0;
        while k < cluster.len() {
            let (link, offset) = cluster[k];
            k += 1;
            self.tree.link_frame[link] = (body, offset);
            self.tree.inertia[body] += self.robot.links[link].inertia.transformed(&offset);
            for &ji in self.incident.of(link) {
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
        body
    }
}
