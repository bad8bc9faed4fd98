//! Footstep plans: where each sole lands, one foot after the other, from standing to
//! standing. Explicit (validated) or generated from a path (a straight line, an arc, a turn on
//! the spot, a polyline of waypoints) within [`StepLimits`]; and each step seen from its
//! stance sole ([`RelativeStep`]), the frame the steps of a gait are written in.
//!
//! Conventions: soles are [`GroundPose`]s in the world (x, y, heading); a plan starts with
//! both soles on the ground, and each [`Footstep`] lifts one foot and puts it down while the
//! other stays (its stance). Headings are continuous along a generated plan (not wrapped: a
//! full circle ends at the start heading plus 2 pi); relative yaws are wrapped to (-pi, pi].
//!
//! A generated plan walks the path of the midpoint between the soles, which starts and ends
//! with the soles side by side, `width` apart, facing the heading:
//! - each piece of the path is split into the fewest *equal* steps whose landing soles, in
//!   the stance sole's frame, are at most `max_length` ahead or behind, turned by at most
//!   `max_turn`, and at least `width / 2` to their own side (so the feet never cross);
//! - the feet alternate from `first_foot`, each landing at the midpoint of its step offset by
//!   `width / 2` to its side (on an arc the inner and outer soles thus follow the radii
//!   `radius -+ width / 2`);
//! - a last step brings the trailing foot beside the leading one, at the goal.
//!
//! ```
//! use egait_gait::footsteps::{Footstep, FootstepPlan, StepLimits};
//! use egait_gait::{GroundPose, Stance};
//!
//! let limits = StepLimits { max_length: 0.3, width: 0.2, max_turn: 0.3, first_foot: Stance::Right };
//! let plan = FootstepPlan::straight(GroundPose::default(), 0.6, &limits)?;
//! // Two steps of 0.3 m (the right foot first), then the right foot beside the left one.
//! let feet: Vec<Stance> = plan.steps().iter().map(|s| s.foot).collect();
//! assert_eq!(feet, [Stance::Right, Stance::Left, Stance::Right]);
//! // Seen from the stance sole: the first step stands on the left sole and lands the right
//! // one 0.3 m ahead and 0.2 m to the right.
//! let first = plan.relative_steps()[0];
//! assert_eq!((first.stance, first.length, first.width, first.lateral()), (Stance::Left, 0.3, 0.2, -0.2));
//!
//! // Explicit footsteps are checked: the left foot may not land to the right of the right one.
//! let start = plan.start();
//! let crossing = Footstep { foot: Stance::Left, pose: GroundPose { x: 0.2, y: -0.3, yaw: 0.0 } };
//! assert!(FootstepPlan::new(start, vec![crossing]).is_err());
//! # Ok::<(), egait_gait::footsteps::FootstepError>(())
//! ```

mod error;
mod generate;
mod limits;
mod path;
mod relative;

pub use error::FootstepError;
pub use limits::StepLimits;
pub use relative::{RelativeStep, RightStanceStep};

use crate::result::{GroundPose, Stance};
use limits::finite_pose;
use path::outward;

/// The most steps a plan may have (a generated plan that needs more is refused, rather than
/// filling the memory).
pub const MAX_STEPS: usize = 1_000_000;

/// One foot lifted and put down at `pose`, the other foot staying where it stands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Footstep {
    /// The foot that is placed.
    pub foot: Stance,
    /// Where its sole lands, in the world.
    pub pose: GroundPose,
}

/// Footsteps from standing: both soles on the ground at `start`, then the feet in turn.
/// Always valid: finite poses, alternating feet, each foot landing on its own side of the
/// other one (the left sole at y > 0 in the right sole's frame, and the other way round).
#[derive(Clone, Debug, PartialEq)]
pub struct FootstepPlan {
    start: [GroundPose; 2],
    steps: Vec<Footstep>,
}

impl FootstepPlan {
    /// The plan of explicit footsteps from standing on the soles `start` (left, right).
    ///
    /// Refuses a non-finite number, the same foot placed twice in a row, and a sole on the
    /// wrong side of the other one, at the start or where it lands (the feet crossed).
    pub fn new(start: [GroundPose; 2], steps: Vec<Footstep>) -> Result<FootstepPlan, FootstepError> {
        finite_pose("start[0]", &start[0])?;
        finite_pose("start[1]", &start[1])?;
        let lateral = start[slot(Stance::Right)].relative(&start[slot(Stance::Left)]).y;
        if lateral <= 0.0 {
            return Err(FootstepError::FeetCrossed { field: "start".into(), foot: Stance::Left, lateral });
        }
        let mut soles = start;
        for (i, step) in steps.iter().enumerate() {
            finite_pose(&format!("steps[{i}].pose"), &step.pose)?;
            if i > 0 && steps[i - 1].foot == step.foot {
                return Err(FootstepError::NotAlternating { index: i, foot: step.foot });
            }
            let lateral = soles[slot(step.foot.other())].relative(&step.pose).y;
            if outward(step.foot, lateral) <= 0.0 {
                return Err(FootstepError::FeetCrossed {
                    field: format!("steps[{i}]"),
                    foot: step.foot,
                    lateral,
                });
            }
            soles[slot(step.foot)] = step.pose;
        }
        Ok(FootstepPlan { start, steps })
    }

    /// The soles standing before the first step: `[left, right]`.
    #[must_use]
    pub fn start(&self) -> [GroundPose; 2] {
        self.start
    }

    /// The footsteps, in order.
    #[must_use]
    pub fn steps(&self) -> &[Footstep] {
        &self.steps
    }

    /// The number of footsteps.
    #[must_use]
    pub fn len(&self) -> usize {
        self.steps.len()
    }

    /// True for a plan that only stands.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }

    /// The soles standing after the last step: `[left, right]`.
    #[must_use]
    pub fn end(&self) -> [GroundPose; 2] {
        let mut soles = self.start;
        for step in &self.steps {
            soles[slot(step.foot)] = step.pose;
        }
        soles
    }

    /// Every step seen from its stance sole (the foot that stays): see [`RelativeStep`] for
    /// the sign conventions. Composing them from the start gives back the footsteps:
    /// `stance_sole.compose(&step.landing_in_stance())` is where the step lands.
    #[must_use]
    pub fn relative_steps(&self) -> Vec<RelativeStep> {
        let mut soles = self.start;
        let mut relative = Vec::with_capacity(self.steps.len());
        for step in &self.steps {
            let stance = step.foot.other();
            relative.push(RelativeStep::between(stance, &soles[slot(stance)], &step.pose));
            soles[slot(step.foot)] = step.pose;
        }
        relative
    }
}

/// The soles of a robot standing with the midpoint between them at `centre`, `width` apart,
/// both facing `centre`'s heading: `[left, right]`.
#[must_use]
pub fn standing_soles(centre: &GroundPose, width: f64) -> [GroundPose; 2] {
    [Stance::Left, Stance::Right].map(|foot| path::sole_of(centre, foot, width))
}

/// The index of `foot`'s sole in `[left, right]`.
fn slot(foot: Stance) -> usize {
    match foot {
        Stance::Left => 0,
        Stance::Right => 1,
    }
}
