//! Spatial motion vectors (twists, spatial accelerations) and their cross products.

use super::{Force, Vec3};
use std::ops::{Add, AddAssign, Mul, Neg, Sub};

/// A spatial motion vector `[angular; linear]` (Featherstone's ordering), expressed in some
/// frame and taken at that frame's origin.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// Angular velocity (or acceleration).
    pub angular: Vec3,
    /// Linear velocity of the body point at the frame origin (or the spatial linear
    /// acceleration).
    pub linear: Vec3,
}

impl Motion {
    /// The zero motion.
    pub const ZERO: Motion = Motion { angular: Vec3::ZERO, linear: Vec3::ZERO };

    /// Builds a motion from its parts.
    #[must_use]
    pub const fn new(angular: Vec3, linear: Vec3) -> Motion {
        Motion { angular, linear }
    }
    /// Motion cross product `self x m` (Featherstone's `crm(self) m`).
    #[inline]
    #[must_use]
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion {
            angular: self.angular.cross(m.angular),
            linear: self.angular.cross(m.linear) + self.linear.cross(m.angular),
        }
    }
    /// Force cross product `self x* f` (Featherstone's `crf(self) f`).
    #[inline]
    #[must_use]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            angular: self.angular.cross(f.angular) + self.linear.cross(f.linear),
            linear: self.angular.cross(f.linear),
        }
    }
    /// The power pairing `self . f`.
    #[inline]
    #[must_use]
    pub fn dot(&self, f: &Force) -> f64 {
        self.angular.dot(f.angular) + self.linear.dot(f.linear)
    }
    /// As a 6-array `[angular, linear]`.
    #[must_use]
    pub fn to_array(&self) -> [f64; 6] {
        let (a, l) = (self.angular.0, self.linear.0);
        [a[0], a[1], a[2], l[0], l[1], l[2]]
    }
}

impl Add for Motion {
    type Output = Motion;
    #[inline]
    fn add(self, o: Motion) -> Motion {
        Motion { angular: self.angular + o.angular, linear: self.linear + o.linear }
    }
}

impl AddAssign for Motion {
    #[inline]
    fn add_assign(&mut self, o: Motion) {
        self.angular += o.angular;
        self.linear += o.linear;
    }
}

impl Sub for Motion {
    type Output = Motion;
    #[inline]
    fn sub(self, o: Motion) -> Motion {
        Motion { angular: self.angular - o.angular, linear: self.linear - o.linear }
    }
}

impl Neg for Motion {
    type Output = Motion;
    #[inline]
    fn neg(self) -> Motion {
        Motion { angular: -self.angular, linear: -self.linear }
    }
}

impl Mul<f64> for Motion {
    type Output = Motion;
    #[inline]
    fn mul(self, s: f64) -> Motion {
        Motion { angular: self.angular * s, linear: self.linear * s }
    }
}
