//! What a footstep plan refuses, each error naming the field, its value and what is accepted.

use crate::result::Stance;

/// A footstep plan that cannot be made from its input.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FootstepError {
    /// A number that is NaN or infinite.
    #[error("{field} = {value} is not a finite number; accepted: a finite number")]
    NotFinite {
        /// The field, e.g. `limits.width` or `steps[3].pose.x`.
        field: String,
        /// Its value.
        value: f64,
    },
    /// A number outside its accepted range.
    #[error("{field} = {value} is out of range; accepted: {accepted}")]
    OutOfRange {
        /// The field, e.g. `limits.max_length`.
        field: &'static str,
        /// Its value.
        value: f64,
        /// The accepted range, in words.
        accepted: &'static str,
    },
    /// An arc so tight that its inner foot would pivot past the arc's centre.
    #[error(
        "radius = {radius} is at or below width / 2 = {half_width}: the inner foot would pivot past the \
         arc's centre; accepted: radius > width / 2 (turn in place for a zero radius)"
    )]
    RadiusTooSmall {
        /// The arc's radius \[m\].
        radius: f64,
        /// Half the nominal distance between the soles \[m\].
        half_width: f64,
    },
    /// A polyline of fewer than two points.
    #[error("waypoints has {count} point(s); accepted: at least 2")]
    TooFewWaypoints {
        /// How many were given.
        count: usize,
    },
    /// Two consecutive waypoints at the same place: the heading between them is undefined.
    #[error(
        "waypoints[{index}] = ({x}, {y}) is waypoints[{}]: the heading between them is undefined; \
         accepted: consecutive waypoints at different places",
        index - 1
    )]
    CoincidentWaypoints {
        /// The index of the second of the two points.
        index: usize,
        /// Its x \[m\].
        x: f64,
        /// Its y \[m\].
        y: f64,
    },
    /// Two consecutive footsteps placing the same foot.
    #[error(
        "steps[{index}].foot = {} places the same foot as steps[{}]; accepted: the feet alternate",
        foot.name(),
        index - 1
    )]
    NotAlternating {
        /// The index of the second of the two footsteps.
        index: usize,
        /// The foot both place.
        foot: Stance,
    },
    /// A sole on the wrong side of the other one: the feet would cross.
    #[error(
        "{field}: the {} sole is at y = {lateral} in the {} sole's frame (the feet cross); \
         accepted: y {} 0",
        foot.name(),
        foot.other().name(),
        if *foot == Stance::Left { ">" } else { "<" }
    )]
    FeetCrossed {
        /// The footstep (`steps[i]`) or the standing start (`start`).
        field: String,
        /// The foot on the wrong side.
        foot: Stance,
        /// Its lateral offset in the other sole's frame \[m\].
        lateral: f64,
    },
    /// A plan that would need more steps than a plan may have.
    #[error("the plan needs more than {max} steps; accepted: a path of at most {max} steps at these limits")]
    TooManySteps {
        /// The largest number of steps a plan may have.
        max: usize,
    },
}
