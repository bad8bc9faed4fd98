"""Checks that Pinocchio and egait compute the same joint-space inertia matrix on the same
tree: the URDF rooted at a link by egait (examples/rooted_urdf), loaded by Pinocchio as a
fixed-base model. Proves the side-by-side timings compare the same work.

    python same_tree.py ROBOT.urdf ROOT_LINK ROOTED.urdf

ROOTED.urdf is `rooted_urdf ROBOT.urdf ROOT_LINK`'s output; egait's matrix comes from
`mass_matrix ROBOT.urdf ROOT_LINK` (both examples of egait-rbd, run through cargo).
"""

import json
import subprocess
import sys

import numpy as np
import pinocchio as pin


def egait_mass_matrix(urdf, root):
    """egait's inertia matrix of `urdf` fixed at `root`, with its joint names and state."""
    out = subprocess.run(
        ["cargo", "run", "-q", "--release", "-p", "egait-rbd", "--example", "mass_matrix", "--", urdf, root],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    return json.loads(out)


def main():
    urdf, root, rooted = sys.argv[1:4]
    ours = egait_mass_matrix(urdf, root)
    model = pin.buildModelFromUrdf(rooted)
    data = model.createData()
    q = np.zeros(model.nq)
    for name, value in zip(ours["joints"], ours["q"]):
        joint = model.joints[model.getJointId(name)]
        if joint.nq == 2:  # a continuous joint: (cos, sin) of its angle
            q[joint.idx_q : joint.idx_q + 2] = np.cos(value), np.sin(value)
        else:
            q[joint.idx_q] = value
    m = pin.crba(model, data, q)
    m = np.triu(m) + np.triu(m, 1).T  # Pinocchio fills the upper triangle only
    order = [model.joints[model.getJointId(name)].idx_v for name in ours["joints"]]
    theirs = m[np.ix_(order, order)]
    mine = np.array(ours["mass_matrix"])
    scale = np.abs(mine).max()
    diff = np.abs(theirs - mine).max()
    print(f"{rooted}: nv {model.nv}, max |A_egait - A_pinocchio| = {diff:.3e} (max |A| {scale:.3f})")
    if diff > 1e-12 * max(scale, 1.0):
        sys.exit("the two matrices differ: not the same tree")


if __name__ == "__main__":
    main()
