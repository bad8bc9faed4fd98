//! The limits a generated plan respects, and the checks of every number a plan is made from.

use super::FootstepError;
use crate::result::{GroundPose, Stance};
use std::f64::consts::FRAC_PI_2;

/// What one step may do, for the generators of [`super::FootstepPlan`]. Every step is
/// measured in the frame of the stance sole (the foot that stays on the ground).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepLimits {
    /// The largest |x| of the landing sole in the stance sole's frame \[m\], > 0.
    pub max_length: f64,
    /// The nominal lateral distance between the soles, standing and walking straight \[m\], > 0.
    pub width: f64,
    /// The largest |yaw| of the landing sole relative to the stance sole \[rad\], in (0, pi/2]
    /// (a sole turned further would land across the stance foot).
    pub max_turn: f64,
    /// The foot that moves first.
    pub first_foot: Stance,
}

impl StepLimits {
    /// Refuses a non-finite or out-of-range limit.
    pub fn validate(&self) -> Result<(), FootstepError> {
        positive("limits.max_length", self.max_length)?;
        positive("limits.width", self.width)?;
        finite("limits.max_turn", self.max_turn)?;
        if !(self.max_turn > 0.0 && self.max_turn <= FRAC_PI_2) {
            return Err(FootstepError::OutOfRange {
                field: "limits.max_turn",
                value: self.max_turn,
                accepted: "0 < max_turn <= pi/2 rad",
            });
        }
        Ok(())
    }
}

/// Refuses NaN and infinities, naming `field`.
pub(super) fn finite(field: impl Into<String>, value: f64) -> Result<(), FootstepError> {
    if value.is_finite() { Ok(()) } else { Err(FootstepError::NotFinite { field: field.into(), value }) }
}

/// Refuses a pose with a non-finite coordinate; `field` names the pose (`start`, `steps[2].pose`).
pub(super) fn finite_pose(field: &str, pose: &GroundPose) -> Result<(), FootstepError> {
    finite(format!("{field}.x"), pose.x)?;
    finite(format!("{field}.y"), pose.y)?;
    finite(format!("{field}.yaw"), pose.yaw)
}

/// Refuses a value that is not finite and > 0.
fn positive(field: &'static str, value: f64) -> Result<(), FootstepError> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(FootstepError::OutOfRange { field, value, accepted: "a finite number > 0 m" })
    }
}
