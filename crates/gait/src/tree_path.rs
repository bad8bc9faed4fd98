//! Paths in a URDF's link tree, in time linear in the tree's depth (no recursion, no
//! quadratic search: a URDF may have 100k links).

use egait_rbd::urdf::UrdfRobot;

/// The joint whose child is each link (`None` for the root), by link index.
pub(crate) fn parent_joints(robot: &UrdfRobot) -> Vec<Option<usize>> {
    let mut parent = vec![None; robot.links.len()];
    for (j, joint) in robot.joints.iter().enumerate() {
        if let Some(slot) = parent.get_mut(joint.child) {
            *slot = Some(j);
        }
    }
    parent
}

/// The path between links `from` and `to`: the links in order (both ends included) and
/// the joints crossed in order (from `from` up to the lowest common ancestor, then down to
/// `to`). Bounded by the link count against malformed trees.
pub(crate) fn path(
    robot: &UrdfRobot,
    parent: &[Option<usize>],
    from: usize,
    to: usize,
) -> (Vec<usize>, Vec<usize>) {
    // (link, joint above it) from a link up to the root.
    let up = |mut link: usize| {
        let mut out = vec![(link, None)];
        for _ in 0..robot.links.len() {
            let Some(j) = parent.get(link).copied().flatten() else { break };
            let Some(joint) = robot.joints.get(j) else { break };
            if let Some(last) = out.last_mut() {
                last.1 = Some(j);
            }
            out.push((joint.parent, None));
            link = joint.parent;
        }
        out
    };
    let from_up = up(from);
    let to_up = up(to);
    // Where each link sits on `to`'s way up (a dense index: linear, no search).
    let mut on_to = vec![usize::MAX; robot.links.len()];
    for (k, (link, _)) in to_up.iter().enumerate() {
        if let Some(slot) = on_to.get_mut(*link) {
            *slot = k;
        }
    }
    let mut links = Vec::new();
    let mut joints = Vec::new();
    for (link, joint) in &from_up {
        let k = on_to.get(*link).copied().unwrap_or(usize::MAX);
        if k != usize::MAX {
            // The common ancestor: come down `to`'s side.
            links.push(*link);
            for (l, j) in to_up.iter().take(k).rev() {
                if let Some(j) = j {
                    joints.push(*j);
                }
                links.push(*l);
            }
            return (links, joints);
        }
        links.push(*link);
        if let Some(j) = joint {
            joints.push(*j);
        }
    }
    (links, joints)
}
