//! One-degree-of-freedom joint models: the motion a joint adds between two bodies.

use crate::spatial::{Force, Inertia, Mat3, Motion, Se3, Vec3, rotation};

/// How a joint moves its body relative to the parent body.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis through the body frame origin.
    Revolute,
    /// Translation along the axis.
    Prismatic,
}

/// How a joint frame is turned in its parent body, as forward kinematics uses it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum JointFrame {
    /// Not turned (`x_tree.rot` is the identity), as most URDF joints are.
    Aligned,
    /// Turned about the joint's own coordinate axis (an elbow's fixed roll before its roll
    /// joint, say): the joint frame's rotation is then the turn of sine `s`, cosine `c` of the
    /// plane `(a, b)` the axis turns (`s = R_ba`, `c = R_aa`), to which the joint's adds.
    TurnedAboutAxis {
        /// `R_ba` of the joint frame's rotation.
        s: f64,
        /// `R_aa` of the joint frame's rotation.
        c: f64,
    },
    /// Any other rotation, or a prismatic joint's frame.
    General,
}

impl JointFrame {
    /// Classifies the joint frame `x_tree` of `joint` by exact entries: a turn about the
    /// joint's axis has exact zeros and an exact one on the axis's row and column.
    pub(crate) fn of(joint: &JointModel, x_tree: &Se3) -> JointFrame {
        let r = &x_tree.rot.0;
        if x_tree.rot == Mat3::IDENTITY {
            return JointFrame::Aligned;
        }
        // An exactly unit coordinate axis: `poses` multiplies the sine by its sign twice.
        let coordinate = coordinate_axis(joint.axis).filter(|&e| joint.axis[e].abs() == 1.0);
        let Some(e) = coordinate.filter(|_| joint.kind == JointKind::Revolute) else {
            return JointFrame::General;
        };
        let (a, b) = ((e + 1) % 3, (e + 2) % 3);
        let axis_kept = r[e][e] == 1.0 && [r[e][a], r[e][b], r[a][e], r[b][e]] == [0.0; 4];
        if axis_kept && r[a][a] == r[b][b] && r[a][b] == -r[b][a] {
            JointFrame::TurnedAboutAxis { s: r[b][a], c: r[a][a] }
        } else {
            JointFrame::General
        }
    }
}

/// A joint as the rooted tree sees it: its kind and its unit axis in the child body frame.
///
/// A URDF joint traversed backwards (its URDF child is the tree parent) has its axis
/// negated, so that the same joint value keeps its URDF meaning in every rooting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointModel {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Unit axis in the child body frame.
    pub axis: Vec3,
}

impl JointModel {
    /// The motion subspace `S` (the body twist per unit joint rate), in the body frame.
    #[inline]
    #[must_use]
    pub fn motion_subspace(&self) -> Motion {
        match self.kind {
            JointKind::Revolute => Motion::new(self.axis, Vec3::ZERO),
            JointKind::Prismatic => Motion::new(Vec3::ZERO, self.axis),
        }
    }

    /// The body twist `S qd`.
    #[inline]
    #[must_use]
    pub fn twist(&self, qd: f64) -> Motion {
        self.motion_subspace() * qd
    }

    /// The pose of the body in its parent for joint value `q`: `x_tree * X_J(q)`, where
    /// `x_tree` is the joint frame in the parent body.
    #[inline]
    #[must_use]
    pub fn placement(&self, x_tree: &Se3, q: f64) -> Se3 {
        match self.kind {
            JointKind::Revolute => {
                let (s, c) = q.sin_cos();
                Se3 { rot: rotate_about(&x_tree.rot, self.axis, s, c), trans: x_tree.trans }
            }
            JointKind::Prismatic => {
                Se3 { rot: x_tree.rot, trans: x_tree.trans + x_tree.rot * (self.axis * q) }
            }
        }
    }

    /// The body's pose in its parent and in the world, `(li_m_i, o_m_parent * li_m_i)`, for
    /// joint value `q`. For a revolute joint whose frame is aligned with the parent body
    /// (`x_tree.rot` is the identity, as for most URDF joints) `li_m_i.rot` is the joint
    /// rotation alone, and the world rotation is the parent's turned about the axis: 12
    /// products instead of a 3 x 3 product's 27. A frame turned about the joint's own axis
    /// is the same with the two turns added (angle addition, 4 products). The same numbers
    /// as the general products (to the sign of a zero): the terms those add are exact zeros
    /// times entries, and ones times entries, and the angle addition is the products' own
    /// sums in the same order.
    #[inline(always)]
    pub(crate) fn poses(&self, x_tree: &Se3, frame: JointFrame, q: f64, o_m_parent: &Se3) -> (Se3, Se3) {
        let turn = match (self.kind, frame) {
            (JointKind::Revolute, JointFrame::Aligned) => Some(q.sin_cos()),
            (JointKind::Revolute, JointFrame::TurnedAboutAxis { s: s0, c: c0 }) => {
                // In the plane's sense: the axis's sign turns the joint's sine (`rotate_about`).
                let sign = axis_sign(self.axis);
                let (s, c) = q.sin_cos();
                let s = s * sign;
                Some(((c * s0 + s * c0) * sign, c * c0 - s * s0))
            }
            _ => None,
        };
        match turn {
            Some((s, c)) => {
                let local = Se3 { rot: axis_rotation(self.axis, s, c), trans: x_tree.trans };
                let world = Se3 {
                    rot: rotate_about(&o_m_parent.rot, self.axis, s, c),
                    trans: o_m_parent.rot * x_tree.trans + o_m_parent.trans,
                };
                (local, world)
            }
            None => {
                let local = self.placement(x_tree, q);
                (local, *o_m_parent * local)
            }
        }
    }

    /// `inertia.transformed(li_m_i)`, the inertia of the body (its subtree's, in CRBA) in its
    /// parent, with `li_m_i` from [`JointModel::poses`]: for a revolute joint about a
    /// coordinate axis whose frame is aligned with its parent, or turned about that axis, the
    /// rotation is read back from `li_m_i` and applied in its plane only.
    #[inline]
    pub(crate) fn inertia_in_parent(&self, inertia: &Inertia, li_m_i: &Se3, frame: JointFrame) -> Inertia {
        match (self.kind, coordinate_axis(self.axis)) {
            (JointKind::Revolute, Some(e)) if frame != JointFrame::General => {
                // `axis_rotation`: R_aa = c and R_ba = s (the sign of the axis included).
                let (a, b) = ((e + 1) % 3, (e + 2) % 3);
                let (c, s, t) = (li_m_i.rot.0[a][a], li_m_i.rot.0[b][a], li_m_i.trans);
                match e {
                    0 => inertia.transformed_about_axis::<0>(s, c, t),
                    1 => inertia.transformed_about_axis::<1>(s, c, t),
                    _ => inertia.transformed_about_axis::<2>(s, c, t),
                }
            }
            _ => inertia.transformed(li_m_i),
        }
    }

    /// `a_m_b.act_motion(&self.motion_subspace())`: the motion subspace of a body whose pose
    /// in frame A is `a_m_b`, expressed in A, without the products by its zero half.
    #[inline]
    pub(crate) fn motion_subspace_in(&self, a_m_b: &Se3) -> Motion {
        let w = times_axis(&a_m_b.rot, self.axis);
        match self.kind {
            JointKind::Revolute => Motion::new(w, a_m_b.trans.cross(w)),
            JointKind::Prismatic => Motion::new(Vec3::ZERO, w),
        }
    }

    /// `inertia.mul_motion(&self.motion_subspace())`: the momentum of the body per unit joint
    /// rate, without the products by the zero half of `S`.
    #[inline]
    pub(crate) fn momentum_per_rate(&self, inertia: &Inertia) -> Force {
        let (a, h) = (self.axis, inertia.first_moment);
        match self.kind {
            JointKind::Revolute => Force::new(times_axis(&inertia.rot_at_origin, a), a.cross(h)),
            JointKind::Prismatic => Force::new(h.cross(a), a * inertia.mass),
        }
    }

    /// `S . f`: the generalized force of this joint for the wrench `f` acting on its body.
    #[inline]
    #[must_use]
    pub fn project(&self, f: &Force) -> f64 {
        match self.kind {
            JointKind::Revolute => self.axis.dot(f.angular),
            JointKind::Prismatic => self.axis.dot(f.linear),
        }
    }
}

/// `r * rotation::axis_angle_sin_cos(axis, s, c)`: the joint frame `r` turned about the unit
/// `axis`. For a (signed) coordinate axis, the axis most URDF joints use, the joint rotation
/// only mixes the two columns of `r` spanning the plane it turns: 12 products instead of a
/// 3x3 matrix product's 27, on the path of every FK, RNEA and CRBA.
#[inline(always)]
fn rotate_about(r: &Mat3, axis: Vec3, s: f64, c: f64) -> Mat3 {
    let [x, y, z] = axis.0;
    if y == 0.0 && z == 0.0 {
        turn_columns(r, 1, 2, s * x, c)
    } else if x == 0.0 && z == 0.0 {
        turn_columns(r, 2, 0, s * y, c)
    } else if x == 0.0 && y == 0.0 {
        turn_columns(r, 0, 1, s * z, c)
    } else {
        *r * rotation::axis_angle_sin_cos(axis, s, c)
    }
}

/// `rotate_about(&Mat3::IDENTITY, axis, s, c)`, the joint rotation alone, written out: for a
/// coordinate axis its entries are `c`, `+-s`, ones and zeros, exactly those the turned
/// identity has, without the products that make them.
#[inline(always)]
fn axis_rotation(axis: Vec3, s: f64, c: f64) -> Mat3 {
    let [x, y, z] = axis.0;
    if y == 0.0 && z == 0.0 {
        let s = s * x;
        Mat3([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    } else if x == 0.0 && z == 0.0 {
        let s = s * y;
        Mat3([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    } else if x == 0.0 && y == 0.0 {
        let s = s * z;
        Mat3([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    } else {
        rotation::axis_angle_sin_cos(axis, s, c)
    }
}

/// The sign of a coordinate axis (`+-1`: its one non-zero component), 1 for another axis.
#[inline]
fn axis_sign(axis: Vec3) -> f64 {
    match coordinate_axis(axis) {
        Some(e) => axis[e],
        None => 1.0,
    }
}

/// The index (0, 1, 2) of the coordinate axis along which `axis` points, either way.
#[inline]
fn coordinate_axis(axis: Vec3) -> Option<usize> {
    let [x, y, z] = axis.0;
    if y == 0.0 && z == 0.0 {
        Some(0)
    } else if x == 0.0 && z == 0.0 {
        Some(1)
    } else if x == 0.0 && y == 0.0 {
        Some(2)
    } else {
        None
    }
}

/// `m * axis`, read off a column of `m` for a (signed) coordinate axis.
#[inline]
fn times_axis(m: &Mat3, axis: Vec3) -> Vec3 {
    let [x, y, z] = axis.0;
    if y == 0.0 && z == 0.0 {
        m.column(0) * x
    } else if x == 0.0 && z == 0.0 {
        m.column(1) * y
    } else if x == 0.0 && y == 0.0 {
        m.column(2) * z
    } else {
        *m * axis
    }
}

/// `r` times the rotation by angle (sine `s`, cosine `c`) that turns axis `a` towards axis
/// `b`: columns `a` and `b` become `c r_a + s r_b` and `c r_b - s r_a`; the third is kept.
#[inline(always)]
fn turn_columns(r: &Mat3, a: usize, b: usize, s: f64, c: f64) -> Mat3 {
    let mut out = *r;
    for (row, r_row) in out.0.iter_mut().zip(&r.0) {
        row[a] = c * r_row[a] + s * r_row[b];
        row[b] = c * r_row[b] - s * r_row[a];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotate_about_equals_the_matrix_product() {
        let r = rotation::from_rpy(0.3, -1.1, 2.4);
        let tilted = Vec3::new(0.48, -0.6, 0.64);
        for axis in [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z, tilted] {
            let (s, c) = (-0.9_f64).sin_cos();
            let fast = rotate_about(&r, axis, s, c);
            let product = r * rotation::axis_angle_sin_cos(axis, s, c);
            assert!((fast - product).max_abs() < 1e-15, "axis {axis:?}");
        }
    }

    #[test]
    fn the_written_out_joint_rotation_is_the_turned_identity() {
        let tilted = Vec3::new(0.48, -0.6, 0.64);
        for axis in [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z, tilted] {
            for angle in [-2.5_f64, -0.9, 0.0, 0.3, 3.0] {
                let (s, c) = angle.sin_cos();
                assert_eq!(
                    axis_rotation(axis, s, c),
                    rotate_about(&Mat3::IDENTITY, axis, s, c),
                    "axis {axis:?}"
                );
            }
        }
    }

    #[test]
    fn aligned_poses_equal_the_general_product() {
        // The shortcut for a joint frame without rotation in its parent gives the numbers of
        // the placement times the parent's pose.
        let parent = Se3::new(rotation::from_rpy(0.3, -1.1, 2.4), Vec3::new(0.2, -0.4, 0.9));
        let x_tree = Se3::new(Mat3::IDENTITY, Vec3::new(0.05, -0.02, 0.3));
        let tilted = Vec3::new(0.48, -0.6, 0.64);
        for axis in [Vec3::X, -Vec3::Y, Vec3::Z, tilted] {
            let joint = JointModel { kind: JointKind::Revolute, axis };
            assert_eq!(JointFrame::of(&joint, &x_tree), JointFrame::Aligned);
            let (local, world) = joint.poses(&x_tree, JointFrame::Aligned, 0.7, &parent);
            let expected = joint.placement(&x_tree, 0.7);
            assert_eq!(local, expected, "axis {axis:?}");
            assert_eq!(world, parent * expected, "axis {axis:?}");
        }
    }

    #[test]
    fn a_frame_turned_about_the_axis_gives_the_general_product_to_the_bit() {
        // A joint frame turned about the joint's own axis (ROMEO's shoulder yaws and elbow
        // rolls): the angle addition gives the numbers of the general product, bit for bit
        // (assert_eq: -0 == 0), for either sign of the axis and of both angles.
        let parent = Se3::new(rotation::from_rpy(0.3, -1.1, 2.4), Vec3::new(0.2, -0.4, 0.9));
        for (unit, rpy) in
            [(Vec3::X, [0.17452, 0.0, 0.0]), (Vec3::Y, [0.0, -2.1, 0.0]), (Vec3::Z, [0.0, 0.0, 0.430457])]
        {
            let x_tree = Se3::new(rotation::from_rpy(rpy[0], rpy[1], rpy[2]), Vec3::new(0.205, 0.01, -0.03));
            for axis in [unit, -unit] {
                let joint = JointModel { kind: JointKind::Revolute, axis };
                let frame = JointFrame::of(&joint, &x_tree);
                assert!(matches!(frame, JointFrame::TurnedAboutAxis { .. }), "axis {axis:?}: {frame:?}");
                for q in [-2.5, -0.3, 0.0, 0.9, 3.0] {
                    let (local, world) = joint.poses(&x_tree, frame, q, &parent);
                    let expected = joint.placement(&x_tree, q);
                    assert_eq!(local, expected, "axis {axis:?}, q {q}");
                    assert_eq!(world, parent * expected, "axis {axis:?}, q {q}");
                }
            }
        }
        // A turn about another axis, or a prismatic joint, stays general.
        let x_tree = Se3::new(rotation::from_rpy(0.0, 0.0, 0.4), Vec3::ZERO);
        let rolled = JointModel { kind: JointKind::Revolute, axis: Vec3::X };
        let sliding = JointModel { kind: JointKind::Prismatic, axis: Vec3::Z };
        assert_eq!(JointFrame::of(&rolled, &x_tree), JointFrame::General);
        assert_eq!(JointFrame::of(&sliding, &x_tree), JointFrame::General);
    }

    #[test]
    fn subspace_shortcuts_equal_the_spatial_products() {
        let pose = Se3::new(rotation::from_rpy(0.3, -1.1, 2.4), Vec3::new(0.2, -0.4, 0.9));
        let inertia = Inertia::from_com(
            1.7,
            Vec3::new(0.05, -0.1, 0.2),
            Mat3::symmetric(0.02, 0.001, -0.003, 0.03, 0.002, 0.015),
        );
        for kind in [JointKind::Revolute, JointKind::Prismatic] {
            let joint = JointModel { kind, axis: Vec3::new(0.48, -0.6, 0.64) };
            let s = joint.motion_subspace();
            let (j, expected) = (joint.motion_subspace_in(&pose), pose.act_motion(&s));
            assert!(
                (j.angular - expected.angular).max_abs() + (j.linear - expected.linear).max_abs() < 1e-15
            );
            let (f, expected) = (joint.momentum_per_rate(&inertia), inertia.mul_motion(&s));
            assert!(
                (f.angular - expected.angular).max_abs() + (f.linear - expected.linear).max_abs() < 1e-15
            );
        }
    }
}
