//! Footsteps in the frame of the stance sole: what a step of the solver is written in.

use crate::problem::Step;
use crate::result::{GroundPose, Stance};
use egait_kinematics::wrap_angle;

/// One step of a plan seen from the stance sole (the foot that stays on the ground): where the
/// other sole lands, in the stance sole's frame (x forward, y to the left, z up).
///
/// Sign conventions: the landing sole is always on its own side of the stance sole (a validated
/// plan never crosses the feet), so its lateral offset is `-width` on a left stance (the right
/// foot lands to the right) and `+width` on a right stance (the left foot lands to the left).
/// `yaw` is the landing sole's heading minus the stance sole's, in (-pi, pi], positive
/// counter-clockwise (turning left).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RelativeStep {
    /// The foot that stays on the ground.
    pub stance: Stance,
    /// x of the landing sole in the stance sole's frame \[m\] (negative: a step back).
    pub length: f64,
    /// |y| of the landing sole in the stance sole's frame \[m\], > 0.
    pub width: f64,
    /// Landing yaw relative to the stance sole \[rad\].
    pub yaw: f64,
}

impl RelativeStep {
    /// The step of the `stance` sole at `stance_pose` that lands the other sole at `landing`.
    pub(super) fn between(stance: Stance, stance_pose: &GroundPose, landing: &GroundPose) -> RelativeStep {
        let local = stance_pose.relative(landing);
        RelativeStep { stance, length: local.x, width: local.y.abs(), yaw: wrap_angle(local.yaw) }
    }

    /// The signed lateral offset of the landing sole in the stance frame: `-width` on a left
    /// stance, `+width` on a right stance.
    #[must_use]
    pub fn lateral(&self) -> f64 {
        match self.stance {
            Stance::Left => -self.width,
            Stance::Right => self.width,
        }
    }

    /// The landing sole's pose in the stance sole's frame.
    #[must_use]
    pub fn landing_in_stance(&self) -> GroundPose {
        GroundPose { x: self.length, y: self.lateral(), yaw: self.yaw }
    }

    /// The numbers of a [`Step`] that runs this step: steps are written for a right stance
    /// (the swing foot lands at +y, the paper's convention) and
    /// [`crate::plan::StanceStep::resolve`] mirrors them (y -> -y, yaw -> -yaw) for a left
    /// stance. So a right-stance step keeps its yaw and a left-stance one has it negated;
    /// length and width are the same for both.
    ///
    /// ```
    /// use egait_gait::footsteps::RelativeStep;
    /// use egait_gait::Stance;
    ///
    /// // On the left sole, the right sole lands 0.2 m ahead, 0.15 m to the right, turned
    /// // 0.1 rad to the left: written for a right stance, that step turns by -0.1 rad.
    /// let step = RelativeStep { stance: Stance::Left, length: 0.2, width: 0.15, yaw: 0.1 };
    /// let written = step.as_right_stance_step();
    /// assert_eq!((written.length, written.width, written.foot_yaw), (0.2, 0.15, -0.1));
    /// ```
    #[must_use]
    pub fn as_right_stance_step(&self) -> RightStanceStep {
        let foot_yaw = match self.stance {
            Stance::Right => self.yaw,
            Stance::Left => -self.yaw,
        };
        RightStanceStep { length: self.length, width: self.width, foot_yaw }
    }
}

/// A step's geometry as a [`Step`] holds it: written for a right stance, the swing foot
/// landing at `(length, +width)` turned by `foot_yaw`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RightStanceStep {
    /// [`Step::length`] \[m\].
    pub length: f64,
    /// [`Step::width`] \[m\].
    pub width: f64,
    /// [`Step::foot_yaw`] \[rad\].
    pub foot_yaw: f64,
}

impl RightStanceStep {
    /// `template` with this geometry (length, width and landing yaw), the rest kept.
    #[must_use]
    pub fn applied_to(&self, template: &Step) -> Step {
        Step { length: self.length, width: self.width, foot_yaw: self.foot_yaw, ..template.clone() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_undoes_compose() {
        let frames = [GroundPose { x: 1.0, y: -2.0, yaw: 0.7 }, GroundPose { x: -0.3, y: 0.4, yaw: -3.0 }];
        let pose = GroundPose { x: 0.25, y: 0.15, yaw: 0.2 };
        for frame in frames {
            let world = frame.compose(&pose);
            let back = frame.relative(&world);
            assert!((back.x - pose.x).abs() < 1e-15 && (back.y - pose.y).abs() < 1e-15, "{back:?}");
            assert!((back.yaw - pose.yaw).abs() < 1e-15, "{back:?}");
        }
    }

    #[test]
    fn a_right_stance_step_keeps_its_yaw_and_a_left_one_is_mirrored() {
        let right = RelativeStep { stance: Stance::Right, length: 0.2, width: 0.16, yaw: -0.3 };
        assert_eq!(right.lateral(), 0.16);
        assert_eq!(
            right.as_right_stance_step(),
            RightStanceStep { length: 0.2, width: 0.16, foot_yaw: -0.3 }
        );
        let left = RelativeStep { stance: Stance::Left, ..right };
        assert_eq!(left.lateral(), -0.16);
        assert_eq!(left.landing_in_stance(), GroundPose { x: 0.2, y: -0.16, yaw: -0.3 });
        assert_eq!(left.as_right_stance_step(), RightStanceStep { length: 0.2, width: 0.16, foot_yaw: 0.3 });
        let step = left.as_right_stance_step().applied_to(&Step::new(0.3, 0.15, 0.5, 0.65, 0.05));
        assert_eq!((step.length, step.width, step.foot_yaw, step.duration), (0.2, 0.16, 0.3, 0.5));
    }
}
