//! The desired ZMP `(p_x,d, p_y,d)` in Sigma0: a fixed point (Cases I, II) or a path
//! (Case III, section 6.3.2), each coordinate a profile of one component of theta.

use crate::desired::ControlledVariable;
use crate::trajectory::{Constant, Profile};

/// Desired ZMP path in the stance-sole frame Sigma0.
#[derive(Clone, Debug, PartialEq)]
pub struct ZmpPath {
    /// `p_x,d(theta)`.
    pub x: ControlledVariable,
    /// `p_y,d(theta)`.
    pub y: ControlledVariable,
}

impl ZmpPath {
    /// A fixed desired ZMP.
    pub fn fixed(x: f64, y: f64) -> ZmpPath {
        let constant = |v| ControlledVariable {
            profile: Profile::Constant(Constant(v)),
            abscissa: crate::desired::Abscissa::ComX,
        };
        ZmpPath { x: constant(x), y: constant(y) }
    }

    /// The desired ZMP at `theta`.
    pub fn at(&self, theta: &[f64]) -> [f64; 2] {
        [
            self.x.profile.eval(theta[self.x.abscissa.theta_index()]).value,
            self.y.profile.eval(theta[self.y.abscissa.theta_index()]).value,
        ]
    }
}
