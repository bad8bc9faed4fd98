//! Spatial force vectors (wrenches, momenta).

use super::Vec3;
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A spatial force vector `[moment; force]`, expressed in some frame, the moment taken about
/// that frame's origin.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Force {
    /// Moment about the frame origin (or angular momentum).
    pub angular: Vec3,
    /// Force (or linear momentum).
    pub linear: Vec3,
}

impl Force {
    /// The zero force.
    pub const ZERO: Force = Force { angular: Vec3::ZERO, linear: Vec3::ZERO };

    /// Builds a force from its parts.
    #[must_use]
    pub const fn new(angular: Vec3, linear: Vec3) -> Force {
        Force { angular, linear }
    }
    /// The same wrench with its moment taken about `point` (same axes).
    #[inline]
    #[must_use]
    pub fn moment_about(&self, point: Vec3) -> Force {
        Force { angular: self.angular - point.cross(self.linear), linear: self.linear }
    }
    /// As a 6-array `[moment, force]`.
    #[must_use]
    pub fn to_array(&self) -> [f64; 6] {
        let (a, l) = (self.angular.0, self.linear.0);
        [a[0], a[1], a[2], l[0], l[1], l[2]]
    }
}

impl Add for Force {
    type Output = Force;
    #[inline]
    fn add(self, o: Force) -> Force {
        Force { angular: self.angular + o.angular, linear: self.linear + o.linear }
    }
}

impl AddAssign for Force {
    #[inline]
    fn add_assign(&mut self, o: Force) {
        self.angular += o.angular;
        self.linear += o.linear;
    }
}

impl Sub for Force {
    type Output = Force;
    #[inline]
    fn sub(self, o: Force) -> Force {
        Force { angular: self.angular - o.angular, linear: self.linear - o.linear }
    }
}

impl SubAssign for Force {
    #[inline]
    fn sub_assign(&mut self, o: Force) {
        self.angular -= o.angular;
        self.linear -= o.linear;
    }
}

impl Neg for Force {
    type Output = Force;
    #[inline]
    fn neg(self) -> Force {
        Force { angular: -self.angular, linear: -self.linear }
    }
}

impl Mul<f64> for Force {
    type Output = Force;
    #[inline]
    fn mul(self, s: f64) -> Force {
        Force { angular: self.angular * s, linear: self.linear * s }
    }
}
