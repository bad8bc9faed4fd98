//! One-degree-of-freedom joint models: the motion a joint adds between two bodies.

use crate::spatial::{Mat3, Motion, Se3, Vec3, rotation};

/// How a joint moves its body relative to the parent body.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis through the body frame origin.
    Revolute,
    /// Translation along the axis.
    Prismatic,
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
    pub fn motion_subspace(&self) -> Motion {
        match self.kind {
            JointKind::Revolute => Motion::new(self.axis, Vec3::ZERO),
            JointKind::Prismatic => Motion::new(Vec3::ZERO, self.axis),
        }
    }

    /// The body twist `S qd`.
    #[inline]
    pub fn twist(&self, qd: f64) -> Motion {
        self.motion_subspace() * qd
    }

    /// The pose of the body in its parent for joint value `q`: `x_tree * X_J(q)`, where
    /// `x_tree` is the joint frame in the parent body.
    #[inline]
    pub fn placement(&self, x_tree: &Se3, q: f64) -> Se3 {
        match self.kind {
            JointKind::Revolute => {
                let (s, c) = q.sin_cos();
                Se3 { rot: x_tree.rot * rotation_about(self.axis, s, c), trans: x_tree.trans }
            }
            JointKind::Prismatic => {
                Se3 { rot: x_tree.rot, trans: x_tree.trans + x_tree.rot * (self.axis * q) }
            }
        }
    }

    /// `S . f`: the generalized force of this joint for the wrench `f` acting on its body.
    #[inline]
    pub fn project(&self, f: &crate::spatial::Force) -> f64 {
        match self.kind {
            JointKind::Revolute => self.axis.dot(f.angular),
            JointKind::Prismatic => self.axis.dot(f.linear),
        }
    }
}

/// Rotation about a unit axis, with a fast path for the (signed) coordinate axes that most
/// URDFs use.
#[inline]
fn rotation_about(axis: Vec3, s: f64, c: f64) -> Mat3 {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coordinate_axis_fast_path_equals_rodrigues() {
        for axis in [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z] {
            let (s, c) = 0.7_f64.sin_cos();
            let fast = rotation_about(axis, s, c);
            let general = rotation::axis_angle_sin_cos(axis, s, c);
            assert!((fast - general).max_abs() < 1e-15, "axis {axis:?}");
        }
    }
}
