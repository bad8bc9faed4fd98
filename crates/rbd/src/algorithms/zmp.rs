//! The zero-moment point of a ground wrench.

use crate::spatial::{Force, Vec3};

/// Why a ZMP does not exist.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ZmpError {
    /// The normal force is not positive: the foot is not pressed on the ground.
    #[error("normal ground force Fz = {fz} N is not positive; the ZMP is undefined")]
    NoContact {
        /// The normal force.
        fz: f64,
    },
}

/// The ZMP `(-My/Fz, Mx/Fz)` (eqs. 15-16) of a ground wrench given about the origin of a
/// frame on the ground plane, in that frame's axes (z normal to the ground).
pub fn zmp(ground_wrench: &Force) -> Result<[f64; 2], ZmpError> {
    let fz = ground_wrench.linear.z();
    if fz <= 0.0 || !fz.is_finite() {
        return Err(ZmpError::NoContact { fz });
    }
    Ok([-ground_wrench.angular.y() / fz, ground_wrench.angular.x() / fz])
}

/// The wrench at the ZMP point `p` on the ground: `M = M0 - p x F0` (eq. 14); its x and y
/// moments vanish exactly when `p` is the ZMP.
#[must_use]
pub fn wrench_at_point(ground_wrench: &Force, p: [f64; 2]) -> Force {
    ground_wrench.moment_about(Vec3::new(p[0], p[1], 0.0))
}
