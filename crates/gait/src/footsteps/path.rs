//! The path the midpoint between the soles follows, in pieces (straight, arc, turn in
//! place), and the fewest equal steps that walk a piece within the limits.

use super::{FootstepError, MAX_STEPS, StepLimits};
use crate::result::{GroundPose, Stance};

/// A piece of the midpoint's path, starting where the previous one ended, along its heading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Segment {
    /// Straight ahead by `distance` \[m\], >= 0.
    Straight { distance: f64 },
    /// Along a circle of `radius` \[m\] through the signed `angle` \[rad\] (positive: to the left).
    Arc { radius: f64, angle: f64 },
    /// Turning on the spot by the signed `angle` \[rad\] (positive: to the left).
    Turn { angle: f64 },
}

impl Segment {
    /// The midpoint's pose after the fraction `t` of the piece, in the frame of the midpoint at
    /// its start.
    pub(super) fn at(&self, t: f64) -> GroundPose {
        match *self {
            Segment::Straight { distance } => GroundPose { x: t * distance, y: 0.0, yaw: 0.0 },
            Segment::Arc { radius, angle } => {
                // On the circle centred at (0, +-radius): the left turn's centre is on the left.
                let phi = t * angle;
                let side = angle.signum();
                GroundPose { x: radius * phi.abs().sin(), y: side * radius * (1.0 - phi.cos()), yaw: phi }
            }
            Segment::Turn { angle } => GroundPose { x: 0.0, y: 0.0, yaw: t * angle },
        }
    }

    /// True for a piece that goes nowhere and turns by nothing.
    fn is_empty(&self) -> bool {
        match *self {
            Segment::Straight { distance } => distance == 0.0,
            Segment::Arc { angle, .. } | Segment::Turn { angle } => angle == 0.0,
        }
    }

    /// The fewest equal steps that walk this piece within `limits` when the foot `first`
    /// moves first (0 for an empty piece).
    ///
    /// One step lands `first` only; from two on, both feet land and every limit is met by
    /// all the larger counts too (the steps only get shorter and turn less, and the limits
    /// hold while a step turns by at most pi/2), so a doubling then a bisection find the
    /// fewest.
    pub(super) fn steps_needed(&self, first: Stance, limits: &StepLimits) -> Result<usize, FootstepError> {
        if self.is_empty() {
            return Ok(0);
        }
        if self.fits(1, first, limits) {
            return Ok(1);
        }
        let (mut fails, mut fits) = (1, 2);
        while !self.fits(fits, first, limits) {
            if fits >= MAX_STEPS {
                return Err(FootstepError::TooManySteps { max: MAX_STEPS });
            }
            fails = fits;
            fits = (2 * fits).min(MAX_STEPS);
        }
        while fits - fails > 1 {
            let mid = fails + (fits - fails) / 2;
            if self.fits(mid, first, limits) {
                fits = mid;
            } else {
                fails = mid;
            }
        }
        Ok(fits)
    }

    /// Whether `n` equal steps of this piece, `first` landing first, respect `limits`.
    fn fits(&self, n: usize, first: Stance, limits: &StepLimits) -> bool {
        let increment = self.at(1.0 / n as f64);
        let landing = if n == 1 { &[first][..] } else { &[first, first.other()][..] };
        landing.iter().all(|&foot| step_fits(&increment, foot, limits))
    }
}

/// Whether the step that moves the midpoint by `increment` (in its frame) by landing `foot`
/// respects `limits`: the landing sole, in the stance sole's frame, within `max_length` ahead
/// or behind, turned by at most `max_turn`, and at least `width / 2` to its own side (the
/// lateral clearance: the feet never come closer than half their nominal width, so they
/// cannot cross or collide).
fn step_fits(increment: &GroundPose, foot: Stance, limits: &StepLimits) -> bool {
    let stance = sole_of(&GroundPose::default(), foot.other(), limits.width);
    let landing = sole_of(increment, foot, limits.width);
    let step = stance.relative(&landing);
    step.x.abs() <= limits.max_length
        && step.yaw.abs() <= limits.max_turn
        && outward(foot, step.y) >= 0.5 * limits.width
}

/// The lateral offset `y` measured towards `foot`'s own side (+y for the left foot).
pub(super) fn outward(foot: Stance, y: f64) -> f64 {
    match foot {
        Stance::Left => y,
        Stance::Right => -y,
    }
}

/// The pose of `foot`'s sole when the midpoint between the soles is at `centre` and the soles
/// are `width` apart, both facing the midpoint's heading.
pub(super) fn sole_of(centre: &GroundPose, foot: Stance, width: f64) -> GroundPose {
    let y = outward(foot, 0.5 * width);
    centre.compose(&GroundPose { x: 0.0, y, yaw: 0.0 })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits(max_length: f64, width: f64, max_turn: f64, first_foot: Stance) -> StepLimits {
        StepLimits { max_length, width, max_turn, first_foot }
    }

    #[test]
    fn an_arc_stays_on_its_circle_and_ends_turned_by_its_angle() {
        for angle in [0.7, -0.7, 4.0, -7.0] {
            let arc = Segment::Arc { radius: 0.8, angle };
            for k in 0..=10 {
                let p = arc.at(k as f64 / 10.0);
                // The centre is at (0, 0.8) for a left turn, (0, -0.8) for a right one.
                let distance = p.x.hypot(p.y - angle.signum() * 0.8);
                assert!((distance - 0.8).abs() < 1e-15, "{angle}: {p:?}");
            }
            assert_eq!(arc.at(1.0).yaw, angle);
        }
    }

    #[test]
    fn a_straight_piece_takes_the_fewest_steps_of_at_most_max_length() {
        let l = limits(0.25, 0.2, 0.3, Stance::Left);
        let steps = |distance| Segment::Straight { distance }.steps_needed(Stance::Left, &l).unwrap();
        assert_eq!(steps(0.0), 0);
        assert_eq!(steps(0.25), 1);
        assert_eq!(steps(1.0), 4);
        assert_eq!(steps(1.0001), 5);
        assert_eq!(steps(99.9), 400);
    }

    #[test]
    fn one_step_needs_only_the_first_foot_within_the_limits() {
        // A 0.7 rad left turn of radius 0.5: the inner (left) sole alone lands 0.4 sin 0.7 =
        // 0.26 m ahead, within 0.3 m; the outer one would land 0.6 sin 0.7 = 0.39 m ahead, so
        // with the right foot first the arc takes two steps (0.6 sin 0.35 = 0.21 m).
        let arc = Segment::Arc { radius: 0.5, angle: 0.7 };
        let l = limits(0.3, 0.2, 1.5, Stance::Left);
        assert_eq!(arc.steps_needed(Stance::Left, &l).unwrap(), 1);
        assert_eq!(arc.steps_needed(Stance::Right, &l).unwrap(), 2);
    }

    #[test]
    fn the_lateral_clearance_limits_long_outer_steps_on_tight_arcs() {
        // Radius 0.5, width 0.2: the outer sole keeps width / 2 to its side while
        // cos(turn) >= 0.5 / 0.6, i.e. turn <= 0.5857 rad; length and turn limits are loose.
        let l = limits(10.0, 0.2, 1.5, Stance::Right);
        let arc = |angle| Segment::Arc { radius: 0.5, angle };
        assert_eq!(arc(1.17).steps_needed(Stance::Right, &l).unwrap(), 2);
        assert_eq!(arc(1.18).steps_needed(Stance::Right, &l).unwrap(), 3);
    }

    #[test]
    fn a_path_beyond_the_step_budget_is_refused() {
        let l = limits(0.1, 0.2, 0.3, Stance::Left);
        let error = Segment::Straight { distance: 1e6 }.steps_needed(Stance::Left, &l).unwrap_err();
        assert_eq!(error, FootstepError::TooManySteps { max: MAX_STEPS });
    }
}
