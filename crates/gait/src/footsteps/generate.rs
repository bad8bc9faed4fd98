//! Plans generated from a path: the midpoint between the soles walks the path's pieces, each
//! split into the fewest equal steps that respect the limits, the feet alternating; a last
//! step brings the trailing foot beside the leading one.

use super::limits::{finite, finite_pose};
use super::path::{Segment, sole_of};
use super::{Footstep, FootstepError, FootstepPlan, MAX_STEPS, StepLimits, standing_soles};
use crate::result::GroundPose;
use egait_kinematics::wrap_angle;

impl FootstepPlan {
    /// Walks `distance` \[m\] (>= 0) straight ahead from standing at `start` (the midpoint
    /// between the soles; its yaw is the heading) to standing, `limits.width` apart.
    ///
    /// `n = ceil(distance / max_length)` equal steps of `distance / n` (the fewest, up to
    /// rounding), then one step that brings the trailing foot beside the leading one: `n + 1`
    /// steps, none for a zero distance.
    ///
    /// ```
    /// use egait_gait::footsteps::{FootstepPlan, StepLimits};
    /// use egait_gait::{GroundPose, Stance};
    ///
    /// let limits = StepLimits { max_length: 0.3, width: 0.2, max_turn: 0.3, first_foot: Stance::Left };
    /// let plan = FootstepPlan::straight(GroundPose::default(), 1.0, &limits)?;
    /// // Four steps of 0.25 m (left, right, left, right), then the left foot comes beside the right.
    /// assert_eq!(plan.len(), 5);
    /// let lengths: Vec<f64> = plan.relative_steps().iter().map(|s| s.length).collect();
    /// assert_eq!(lengths, [0.25, 0.25, 0.25, 0.25, 0.0]);
    /// let [left, right] = plan.end();
    /// assert_eq!((left.x, left.y, right.x, right.y), (1.0, 0.1, 1.0, -0.1));
    /// # Ok::<(), egait_gait::footsteps::FootstepError>(())
    /// ```
    pub fn straight(
        start: GroundPose,
        distance: f64,
        limits: &StepLimits,
    ) -> Result<FootstepPlan, FootstepError> {
        finite("distance", distance)?;
        if distance < 0.0 {
            return Err(FootstepError::OutOfRange {
                field: "distance",
                value: distance,
                accepted: "a finite distance >= 0 m (turn around to walk back)",
            });
        }
        walk(start, &[Segment::Straight { distance }], limits)
    }

    /// Walks an arc from standing at `start` (the midpoint between the soles, facing along
    /// the arc) to standing: the midpoint follows a circle of `radius` \[m\] (> width / 2)
    /// through the signed `angle` \[rad\] (positive turns left, any size: beyond 2 pi it
    /// circles again), the inner sole on the radius `radius - width / 2`, the outer one on
    /// `radius + width / 2`. The fewest equal steps whose landing soles are within
    /// `max_length` and `max_turn` of their stance soles, and at least `width / 2` to their
    /// own side; then the trailing foot comes beside the leading one. The plan ends turned by
    /// exactly `angle`.
    ///
    /// ```
    /// use egait_gait::footsteps::{FootstepPlan, StepLimits};
    /// use egait_gait::{GroundPose, Stance};
    /// use std::f64::consts::FRAC_PI_2;
    ///
    /// let limits = StepLimits { max_length: 0.3, width: 0.2, max_turn: 0.25, first_foot: Stance::Left };
    /// let plan = FootstepPlan::arc(GroundPose::default(), 1.0, FRAC_PI_2, &limits)?;
    /// // Turning by at most 0.25 rad a step: 7 steps of pi/14, then the closing step.
    /// assert_eq!(plan.len(), 8);
    /// let [left, right] = plan.end();
    /// assert!((left.yaw - FRAC_PI_2).abs() < 1e-15 && (right.yaw - FRAC_PI_2).abs() < 1e-15);
    /// // The arc's centre is (0, 1): the left (inner) sole ends at (0.9, 1), the right at (1.1, 1).
    /// assert!((left.x - 0.9).abs() < 1e-12 && (right.x - 1.1).abs() < 1e-12);
    /// # Ok::<(), egait_gait::footsteps::FootstepError>(())
    /// ```
    pub fn arc(
        start: GroundPose,
        radius: f64,
        angle: f64,
        limits: &StepLimits,
    ) -> Result<FootstepPlan, FootstepError> {
        finite("radius", radius)?;
        finite("angle", angle)?;
        limits.validate()?;
        if radius <= 0.5 * limits.width {
            return Err(FootstepError::RadiusTooSmall { radius, half_width: 0.5 * limits.width });
        }
        walk(start, &[Segment::Arc { radius, angle }], limits)
    }

    /// Turns on the spot by the signed `angle` \[rad\] (positive: to the left) from standing
    /// at `start` to standing: both soles step around the midpoint between them (the inner
    /// one a little back, the outer one a little ahead), in the fewest equal steps of at most
    /// `max_turn`, then the trailing foot comes beside the leading one.
    ///
    /// ```
    /// use egait_gait::footsteps::{FootstepPlan, StepLimits};
    /// use egait_gait::{GroundPose, Stance};
    ///
    /// let limits = StepLimits { max_length: 0.3, width: 0.2, max_turn: 0.4, first_foot: Stance::Right };
    /// let plan = FootstepPlan::turn_in_place(GroundPose::default(), -1.0, &limits)?;
    /// assert_eq!(plan.len(), 4); // three steps of -1/3 rad, then the closing step
    /// assert!(plan.end().iter().all(|sole| (sole.yaw + 1.0).abs() < 1e-15));
    /// # Ok::<(), egait_gait::footsteps::FootstepError>(())
    /// ```
    pub fn turn_in_place(
        start: GroundPose,
        angle: f64,
        limits: &StepLimits,
    ) -> Result<FootstepPlan, FootstepError> {
        finite("angle", angle)?;
        walk(start, &[Segment::Turn { angle }], limits)
    }

    /// Walks a polyline of (x, y) `points` \[m\] (at least 2, consecutive ones distinct) from
    /// standing at the first point, facing the first segment, to standing at the last point,
    /// facing the last segment. The heading follows the path: each segment is walked straight
    /// in the fewest equal steps of at most `max_length`, and each corner is turned on the spot
    /// (as [`FootstepPlan::turn_in_place`], by the corner's angle in (-pi, pi]); the midpoint
    /// between the soles stays on the polyline. For a smooth curve, prefer
    /// [`FootstepPlan::arc`] to a finely sampled polyline (every corner is a stop to turn).
    ///
    /// ```
    /// use egait_gait::footsteps::{FootstepPlan, StepLimits};
    /// use egait_gait::Stance;
    ///
    /// let limits = StepLimits { max_length: 0.25, width: 0.2, max_turn: 0.4, first_foot: Stance::Left };
    /// // 0.5 m east, a quarter turn to the left, 0.5 m north.
    /// let plan = FootstepPlan::waypoints(&[[0.0, 0.0], [0.5, 0.0], [0.5, 0.5]], &limits)?;
    /// // 2 steps, 4 steps of pi/8 on the spot, 2 steps, then the closing step.
    /// assert_eq!(plan.len(), 9);
    /// let [left, right] = plan.end();
    /// assert!((left.x - 0.4).abs() < 1e-12 && (right.x - 0.6).abs() < 1e-12);
    /// # Ok::<(), egait_gait::footsteps::FootstepError>(())
    /// ```
    pub fn waypoints(points: &[[f64; 2]], limits: &StepLimits) -> Result<FootstepPlan, FootstepError> {
        if points.len() < 2 {
            return Err(FootstepError::TooFewWaypoints { count: points.len() });
        }
        for (i, p) in points.iter().enumerate() {
            finite(format!("waypoints[{i}].x"), p[0])?;
            finite(format!("waypoints[{i}].y"), p[1])?;
        }
        let mut segments = Vec::with_capacity(2 * points.len());
        let mut heading = None;
        for (i, pair) in points.windows(2).enumerate() {
            let (dx, dy) = (pair[1][0] - pair[0][0], pair[1][1] - pair[0][1]);
            if dx == 0.0 && dy == 0.0 {
                return Err(FootstepError::CoincidentWaypoints {
                    index: i + 1,
                    x: pair[1][0],
                    y: pair[1][1],
                });
            }
            let direction = dy.atan2(dx);
            if let Some(previous) = heading {
                segments.push(Segment::Turn { angle: wrap_angle(direction - previous) });
            }
            heading = Some(direction);
            segments.push(Segment::Straight { distance: dx.hypot(dy) });
        }
        let start = GroundPose {
            x: points[0][0],
            y: points[0][1],
            yaw: (points[1][1] - points[0][1]).atan2(points[1][0] - points[0][0]),
        };
        walk(start, &segments, limits)
    }
}

/// The plan that walks `segments` one after the other from standing at `start` (the midpoint
/// between the soles), each in its fewest equal steps, the feet alternating from
/// `limits.first_foot`, and ends with the trailing foot beside the leading one.
fn walk(start: GroundPose, segments: &[Segment], limits: &StepLimits) -> Result<FootstepPlan, FootstepError> {
    finite_pose("start", &start)?;
    limits.validate()?;
    let standing = standing_soles(&start, limits.width);
    let mut steps = Vec::new();
    let mut foot = limits.first_foot;
    let mut centre = start;
    for segment in segments {
        let n = segment.steps_needed(foot, limits)?;
        if steps.len() + n >= MAX_STEPS {
            return Err(FootstepError::TooManySteps { max: MAX_STEPS });
        }
        // Each midpoint from the piece's start (not from the previous step), so that rounding
        // does not build up along the piece.
        for k in 1..=n {
            let midpoint = centre.compose(&segment.at(k as f64 / n as f64));
            steps.push(Footstep { foot, pose: sole_of(&midpoint, foot, limits.width) });
            foot = foot.other();
        }
        centre = centre.compose(&segment.at(1.0));
    }
    if !steps.is_empty() {
        steps.push(Footstep { foot, pose: sole_of(&centre, foot, limits.width) });
    }
    FootstepPlan::new(standing, steps)
}
