//! Rigid transforms and their action on points, motions and forces.

use super::{Force, Mat3, Motion, Vec3};
use std::ops::Mul;

/// The pose of a frame B in a frame A: `p_A = rot * p_B + trans`.
///
/// Read `a_m_b: Se3` as "B in A". Composition: `a_m_c = a_m_b * b_m_c`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Se3 {
    /// Rotation of B's axes in A (columns are B's axes expressed in A).
    pub rot: Mat3,
    /// Origin of B expressed in A.
    pub trans: Vec3,
}

impl Se3 {
    /// The identity transform.
    pub const IDENTITY: Se3 = Se3 { rot: Mat3::IDENTITY, trans: Vec3::ZERO };

    /// Builds a transform from rotation and translation.
    #[must_use]
    pub const fn new(rot: Mat3, trans: Vec3) -> Se3 {
        Se3 { rot, trans }
    }
    /// A pure translation.
    #[must_use]
    pub fn from_translation(trans: Vec3) -> Se3 {
        Se3 { rot: Mat3::IDENTITY, trans }
    }
    /// The inverse transform (A in B).
    #[inline]
    #[must_use]
    pub fn inverse(&self) -> Se3 {
        let rt = self.rot.transpose();
        Se3 { rot: rt, trans: -(rt * self.trans) }
    }
    /// A point given in B, expressed in A.
    #[inline]
    #[must_use]
    pub fn act_point(&self, p: Vec3) -> Vec3 {
        self.rot * p + self.trans
    }
    /// A point given in A, expressed in B.
    #[inline]
    #[must_use]
    pub fn act_inv_point(&self, p: Vec3) -> Vec3 {
        self.rot.transpose_mul(p - self.trans)
    }
    /// A motion (twist) given in B coordinates, expressed in A coordinates.
    #[inline]
    #[must_use]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let angular = self.rot * m.angular;
        Motion { angular, linear: self.rot * m.linear + self.trans.cross(angular) }
    }
    /// A motion given in A coordinates, expressed in B coordinates.
    #[inline]
    #[must_use]
    pub fn act_inv_motion(&self, m: &Motion) -> Motion {
        Motion {
            angular: self.rot.transpose_mul(m.angular),
            linear: self.rot.transpose_mul(m.linear - self.trans.cross(m.angular)),
        }
    }
    /// A force (wrench) given in B coordinates, expressed in A coordinates.
    #[inline]
    #[must_use]
    pub fn act_force(&self, f: &Force) -> Force {
        let linear = self.rot * f.linear;
        Force { angular: self.rot * f.angular + self.trans.cross(linear), linear }
    }
    /// A force given in A coordinates, expressed in B coordinates.
    #[inline]
    #[must_use]
    pub fn act_inv_force(&self, f: &Force) -> Force {
        Force {
            angular: self.rot.transpose_mul(f.angular - self.trans.cross(f.linear)),
            linear: self.rot.transpose_mul(f.linear),
        }
    }
    /// True when rotation and translation are finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.trans.is_finite() && self.rot.0.iter().flatten().all(|e| e.is_finite())
    }
}

impl Mul for Se3 {
    type Output = Se3;
    #[inline]
    fn mul(self, o: Se3) -> Se3 {
        Se3 { rot: self.rot * o.rot, trans: self.rot * o.trans + self.trans }
    }
}
