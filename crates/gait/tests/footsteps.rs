//! Footstep plans: random straight lines, arcs, turns on the spot and polylines within their
//! limits alternate the feet, keep every step within `max_length` and `max_turn` of its
//! stance sole, never bring a foot closer than `width / 2` to its own side of the other, and
//! end standing side by side at the goal with its heading; their relative steps compose back
//! into the world poses; explicit plans are checked; bad input gets a typed error that names
//! the field, the value and what is accepted; and the relative steps, written for a right
//! stance and resolved the way the gait resolves its steps, land where the plan says.

use egait_gait::footsteps::{
    Footstep, FootstepError, FootstepPlan, RelativeStep, StepLimits, standing_soles,
};
use egait_gait::plan::StanceStep;
use egait_gait::problem::{Phase, Step};
use egait_gait::symmetry::Mirror;
use egait_gait::{GroundPose, Stance};
use egait_kinematics::wrap_angle;
use egait_rbd::{Model, Rooting};
use egait_test_support::{Worst, romeo, run_property};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Cases per property: the plans are cheap, but the suite shares two cores.
const CASES: u32 = 64;

// ---------------------------------------------------------------------------------------
// Strategies
// ---------------------------------------------------------------------------------------

fn limits() -> impl Strategy<Value = StepLimits> {
    (0.05..0.5f64, 0.08..0.35f64, 0.05..=FRAC_PI_2, any::<bool>()).prop_map(
        |(max_length, width, max_turn, left)| StepLimits {
            max_length,
            width,
            max_turn,
            first_foot: if left { Stance::Left } else { Stance::Right },
        },
    )
}

fn start_pose() -> impl Strategy<Value = GroundPose> {
    (-5.0..5.0f64, -5.0..5.0f64, -PI..PI).prop_map(|(x, y, yaw)| GroundPose { x, y, yaw })
}

/// A polyline of 2 to 6 points, consecutive ones 0.05 to 2 m apart.
fn polyline() -> impl Strategy<Value = Vec<[f64; 2]>> {
    ((-3.0..3.0f64, -3.0..3.0f64), prop::collection::vec((0.05..2.0f64, -PI..PI), 1..=5)).prop_map(
        |((x, y), legs)| {
            let mut points = vec![[x, y]];
            for (length, direction) in legs {
                let [x, y] = *points.last().unwrap();
                points.push([x + length * direction.cos(), y + length * direction.sin()]);
            }
            points
        },
    )
}

// ---------------------------------------------------------------------------------------
// Checks
// ---------------------------------------------------------------------------------------

/// The sole of `foot` when the midpoint between the soles is `centre`, `width` apart.
fn sole_beside(centre: &GroundPose, foot: Stance, width: f64) -> GroundPose {
    let side = if foot == Stance::Left { 0.5 * width } else { -0.5 * width };
    let [x, y] = centre.to_world([0.0, side]);
    GroundPose { x, y, yaw: centre.yaw }
}

/// The larger of the position error and the (wrapped) heading error between two poses.
fn pose_error(a: &GroundPose, b: &GroundPose) -> f64 {
    (a.x - b.x).abs().max((a.y - b.y).abs()).max(wrap_angle(a.yaw - b.yaw).abs())
}

fn slot(foot: Stance) -> usize {
    if foot == Stance::Left { 0 } else { 1 }
}

/// `pose` in the frame of `frame`, written out here (not the library's) for an independent check.
fn local(frame: &GroundPose, pose: &GroundPose) -> [f64; 3] {
    let (s, c) = frame.yaw.sin_cos();
    let (dx, dy) = (pose.x - frame.x, pose.y - frame.y);
    [c * dx + s * dy, -s * dx + c * dy, wrap_angle(pose.yaw - frame.yaw)]
}

/// Every rule of a generated plan that starts standing at the midpoint `start` and must end
/// standing at the midpoint `goal`.
fn check_generated(
    plan: &FootstepPlan,
    limits: &StepLimits,
    start: &GroundPose,
    goal: &GroundPose,
    w: &Worst,
    context: &str,
) -> Result<(), TestCaseError> {
    let width = limits.width;
    for foot in [Stance::Left, Stance::Right] {
        let expected = sole_beside(start, foot, width);
        w.check(
            "start: soles side by side, width apart",
            pose_error(&plan.start()[slot(foot)], &expected),
            1e-12,
            context,
        )?;
    }
    let steps = plan.steps();
    if let Some(first) = steps.first() {
        prop_assert_eq!(first.foot, limits.first_foot, "{}", context);
    }
    for pair in steps.windows(2) {
        prop_assert_ne!(pair[0].foot, pair[1].foot, "the feet alternate ({})", context);
    }
    let mut soles = plan.start();
    for step in steps {
        let [x, y, yaw] = local(&soles[slot(step.foot.other())], &step.pose);
        w.check("|step length| - max_length", x.abs() - limits.max_length, 1e-12, context)?;
        w.check("|step yaw| - max_turn", yaw.abs() - limits.max_turn, 1e-12, context)?;
        let outward = if step.foot == Stance::Left { y } else { -y };
        w.check_min("lateral offset to the own side / width", outward / width, 0.5 - 1e-12, context)?;
        soles[slot(step.foot)] = step.pose;
    }
    let end = plan.end();
    for foot in [Stance::Left, Stance::Right] {
        let expected = sole_beside(goal, foot, width);
        w.check(
            "end: soles side by side at the goal",
            pose_error(&end[slot(foot)], &expected),
            1e-9,
            context,
        )?;
    }
    check_composes_back(plan, w, context)
}

/// The relative steps, composed from the start with `GroundPose::compose` (each from the
/// composed sole, not the plan's), give back every footstep.
fn check_composes_back(plan: &FootstepPlan, w: &Worst, context: &str) -> Result<(), TestCaseError> {
    let relative = plan.relative_steps();
    prop_assert_eq!(relative.len(), plan.len());
    let mut soles = plan.start();
    for (step, rel) in plan.steps().iter().zip(&relative) {
        prop_assert_eq!(rel.stance, step.foot.other(), "{}", context);
        prop_assert!(rel.width > 0.0 && rel.yaw.abs() <= PI, "{:?} ({})", rel, context);
        // A left stance lands the right sole at -y, a right stance the left sole at +y.
        let y = if rel.stance == Stance::Left { -rel.width } else { rel.width };
        let landing = soles[slot(rel.stance)].compose(&GroundPose { x: rel.length, y, yaw: rel.yaw });
        w.check(
            "relative steps composed back vs world poses",
            pose_error(&landing, &step.pose),
            1e-12,
            context,
        )?;
        soles[slot(step.foot)] = landing;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Generated plans
// ---------------------------------------------------------------------------------------

#[test]
fn straight_lines_take_the_fewest_equal_steps_and_close_beside() {
    run_property("straight", CASES, (limits(), start_pose(), 0.001..6.0f64), |(limits, start, d), w| {
        let context = format!("{limits:?}, start {start:?}, distance {d}");
        let plan = FootstepPlan::straight(start, d, &limits).unwrap();
        let goal = start.compose(&GroundPose { x: d, y: 0.0, yaw: 0.0 });
        check_generated(&plan, &limits, &start, &goal, w, &context)?;
        // ceil(d / max_length) equal steps, then the closing step.
        let n = (d / limits.max_length).ceil() as usize;
        prop_assert_eq!(plan.len(), n + 1, "{}", context);
        if n > 1 {
            prop_assert!(d / (n - 1) as f64 > limits.max_length, "not the fewest ({})", context);
        }
        let relative = plan.relative_steps();
        for step in &relative[..n] {
            w.check("straight: step length - d / n", (step.length - d / n as f64).abs(), 1e-12, &context)?;
            w.check("straight: step width - width", (step.width - limits.width).abs(), 1e-12, &context)?;
            w.check("straight: step yaw", step.yaw.abs(), 1e-12, &context)?;
        }
        let closing = relative[n];
        w.check("straight: closing step length", closing.length.abs(), 1e-12, &context)?;
        w.check("straight: closing step width - width", (closing.width - limits.width).abs(), 1e-12, &context)
    });
}

#[test]
fn arcs_keep_each_foot_on_its_radius_and_end_turned_by_the_angle() {
    let strategy = (limits(), start_pose(), 0.02..3.0f64, -TAU..TAU);
    run_property("arc", CASES, strategy, |(limits, start, extra, angle), w| {
        let radius = 0.5 * limits.width + extra;
        let context = format!("{limits:?}, start {start:?}, radius {radius}, angle {angle}");
        let plan = FootstepPlan::arc(start, radius, angle, &limits).unwrap();
        // The circle's centre is on the side of the turn; the goal is the start rotated about it.
        let side = angle.signum();
        let [cx, cy] = start.to_world([0.0, side * radius]);
        let (s, c) = angle.sin_cos();
        let (dx, dy) = (start.x - cx, start.y - cy);
        let goal = GroundPose { x: cx + c * dx - s * dy, y: cy + s * dx + c * dy, yaw: start.yaw + angle };
        check_generated(&plan, &limits, &start, &goal, w, &context)?;
        // Turned by exactly the angle, not modulo 2 pi.
        for sole in plan.end() {
            w.check(
                "arc: end heading - (start + angle)",
                (sole.yaw - start.yaw - angle).abs(),
                1e-9,
                &context,
            )?;
        }
        // The inner sole on radius - width / 2, the outer one on radius + width / 2.
        let inner = if angle > 0.0 { Stance::Left } else { Stance::Right };
        for step in plan.steps() {
            let expected =
                if step.foot == inner { radius - 0.5 * limits.width } else { radius + 0.5 * limits.width };
            let r = (step.pose.x - cx).hypot(step.pose.y - cy);
            w.check("arc: sole distance to the centre - its radius", (r - expected).abs(), 1e-9, &context)?;
        }
        // Equal turns; and the fewest: one step fewer (two or more, so that the outer foot
        // lands) would break the outer foot's length, turn or clearance limit.
        let n = plan.len() - 1;
        for step in &plan.relative_steps()[..n] {
            w.check("arc: step yaw - angle / n", (step.yaw - angle / n as f64).abs(), 1e-12, &context)?;
        }
        let outer_radius = radius + 0.5 * limits.width;
        let breaks_outer = |steps: usize| {
            let turn = angle.abs() / steps as f64;
            turn > limits.max_turn
                || outer_radius * turn.sin() > limits.max_length
                || turn.cos() < radius / outer_radius
        };
        if n >= 3 {
            prop_assert!(breaks_outer(n - 1), "{} steps would do ({})", n - 1, context);
        }
        Ok(())
    });
}

#[test]
fn turns_on_the_spot_stay_on_the_spot() {
    run_property("turn in place", CASES, (limits(), start_pose(), -TAU..TAU), |(limits, start, angle), w| {
        let context = format!("{limits:?}, start {start:?}, angle {angle}");
        let plan = FootstepPlan::turn_in_place(start, angle, &limits).unwrap();
        let goal = GroundPose { yaw: start.yaw + angle, ..start };
        check_generated(&plan, &limits, &start, &goal, w, &context)?;
        // Each sole steps around the midpoint, half the width away: x = +-(width / 2) sin(turn)
        // in the stance frame, so the turn per step is within max_turn and that length.
        let turn = limits.max_turn.min((2.0 * limits.max_length / limits.width).min(1.0).asin());
        let n = (angle.abs() / turn).ceil() as usize;
        prop_assert_eq!(plan.len(), n + 1, "{}", context);
        Ok(())
    });
}

#[test]
fn polylines_end_at_the_last_point_facing_the_last_segment() {
    run_property("waypoints", CASES, (limits(), polyline()), |(limits, points), w| {
        let context = format!("{limits:?}, waypoints {points:?}");
        let plan = FootstepPlan::waypoints(&points, &limits).unwrap();
        let heading = |a: [f64; 2], b: [f64; 2]| (b[1] - a[1]).atan2(b[0] - a[0]);
        let start = GroundPose { x: points[0][0], y: points[0][1], yaw: heading(points[0], points[1]) };
        let (last, before) = (points[points.len() - 1], points[points.len() - 2]);
        let goal = GroundPose { x: last[0], y: last[1], yaw: heading(before, last) };
        check_generated(&plan, &limits, &start, &goal, w, &context)?;
        // The midpoint between the soles stays on the polyline: after every step, the soles
        // are either side by side (a corner, the start, the end) or each beside a point of it.
        let on_polyline = |p: [f64; 2]| {
            points
                .windows(2)
                .map(|seg| {
                    let (a, b) = (seg[0], seg[1]);
                    let (ux, uy) = (b[0] - a[0], b[1] - a[1]);
                    let t = (((p[0] - a[0]) * ux + (p[1] - a[1]) * uy) / (ux * ux + uy * uy)).clamp(0.0, 1.0);
                    (p[0] - a[0] - t * ux).hypot(p[1] - a[1] - t * uy)
                })
                .fold(f64::INFINITY, f64::min)
        };
        for step in plan.steps() {
            let inward = if step.foot == Stance::Left { -0.5 * limits.width } else { 0.5 * limits.width };
            let midpoint = step.pose.to_world([0.0, inward]);
            w.check("waypoints: step midpoint off the polyline", on_polyline(midpoint), 1e-9, &context)?;
        }
        Ok(())
    });
}

// ---------------------------------------------------------------------------------------
// Explicit plans
// ---------------------------------------------------------------------------------------

#[test]
fn explicit_plans_give_back_their_relative_steps() {
    // Random relative steps (lateral offsets on the landing foot's own side), composed into
    // world footsteps here; the plan accepts them and gives back the same relative steps.
    let relative = prop::collection::vec((-0.4..0.4f64, 0.02..0.4f64, -1.5..1.5f64), 0..30);
    run_property("explicit", CASES, (start_pose(), 0.05..0.4f64, any::<bool>(), relative), |case, w| {
        let (centre, width, left_first, relative) = case;
        let context = format!("start {centre:?}, width {width}, steps {relative:?}");
        let start = standing_soles(&centre, width);
        let mut soles = start;
        let mut foot = if left_first { Stance::Left } else { Stance::Right };
        let mut steps = Vec::new();
        let mut expected = Vec::new();
        for (length, lateral, yaw) in relative {
            let stance = foot.other();
            let y = if foot == Stance::Left { lateral } else { -lateral };
            let pose = soles[slot(stance)].compose(&GroundPose { x: length, y, yaw });
            steps.push(Footstep { foot, pose });
            expected.push(RelativeStep { stance, length, width: lateral, yaw });
            soles[slot(foot)] = pose;
            foot = stance;
        }
        let plan = FootstepPlan::new(start, steps.clone()).unwrap();
        prop_assert_eq!(plan.steps(), &steps[..]);
        prop_assert_eq!(plan.end(), soles);
        for (got, want) in plan.relative_steps().iter().zip(&expected) {
            prop_assert_eq!(got.stance, want.stance);
            let err = (got.length - want.length)
                .abs()
                .max((got.width - want.width).abs())
                .max(wrap_angle(got.yaw - want.yaw).abs());
            w.check("explicit: relative step vs the one composed", err, 1e-12, &context)?;
        }
        check_composes_back(&plan, w, &context)
    });
}

#[test]
fn relative_steps_written_for_a_right_stance_resolve_to_where_the_plan_lands() {
    // The gait runs a step on the left foot as the mirror image of the step written for a
    // right stance (StanceStep::resolve): so each relative step, written with
    // as_right_stance_step and resolved for its stance, must land at (length, lateral) turned
    // by yaw in its stance frame.
    let model = Model::new(romeo(), &Rooting::fixed("r_sole")).unwrap();
    let mirror = Mirror::from_urdf(romeo(), &[]).unwrap();
    let template = Step::new(0.3, 0.15, 0.5, 0.65, 0.05);
    let limits = StepLimits { max_length: 0.3, width: 0.18, max_turn: 0.3, first_foot: Stance::Right };
    let start = GroundPose { x: 0.5, y: -1.0, yaw: 0.4 };
    let mut plans = vec![
        FootstepPlan::arc(start, 0.8, 2.0, &limits).unwrap(),
        FootstepPlan::arc(start, 0.8, -2.0, &limits).unwrap(),
        FootstepPlan::waypoints(&[[0.0, 0.0], [1.0, 0.2], [0.4, 1.0]], &limits).unwrap(),
    ];
    plans.push(FootstepPlan::straight(start, 1.0, &limits).unwrap());
    for plan in &plans {
        for rel in plan.relative_steps() {
            let step = rel.as_right_stance_step().applied_to(&template);
            assert_eq!((step.duration, step.com_height), (template.duration, template.com_height));
            let resolved = StanceStep::resolve(&step, rel.stance, Phase::Time, &mirror, &model);
            let lateral = if rel.stance == Stance::Left { -rel.width } else { rel.width };
            assert_eq!(resolved.landing, [rel.length, lateral], "{rel:?}");
            assert!((resolved.landing_yaw - rel.yaw).abs() < 1e-15, "{rel:?}: {}", resolved.landing_yaw);
        }
    }
}

// ---------------------------------------------------------------------------------------
// Bad input
// ---------------------------------------------------------------------------------------

fn good_limits() -> StepLimits {
    StepLimits { max_length: 0.3, width: 0.2, max_turn: 0.3, first_foot: Stance::Left }
}

/// The error's message names each of `words`.
fn assert_says(error: &FootstepError, words: &[&str]) {
    let message = error.to_string();
    for word in words {
        assert!(message.contains(word), "`{message}` does not say `{word}`");
    }
}

#[test]
fn bad_limits_are_refused_with_the_field_the_value_and_the_range() {
    let start = GroundPose::default();
    let cases: [(StepLimits, &str, &str, &str); 7] = [
        (StepLimits { max_length: 0.0, ..good_limits() }, "limits.max_length", "= 0", "> 0"),
        (StepLimits { max_length: -0.1, ..good_limits() }, "limits.max_length", "-0.1", "> 0"),
        (StepLimits { width: 0.0, ..good_limits() }, "limits.width", "= 0", "> 0"),
        (StepLimits { width: f64::NAN, ..good_limits() }, "limits.width", "NaN", "finite"),
        (StepLimits { max_turn: 0.0, ..good_limits() }, "limits.max_turn", "= 0", "0 < max_turn <= pi/2"),
        (StepLimits { max_turn: 2.0, ..good_limits() }, "limits.max_turn", "= 2", "0 < max_turn <= pi/2"),
        (StepLimits { max_length: f64::INFINITY, ..good_limits() }, "limits.max_length", "inf", "finite"),
    ];
    for (limits, field, value, accepted) in cases {
        let error = FootstepPlan::straight(start, 1.0, &limits).unwrap_err();
        assert!(
            matches!(error, FootstepError::OutOfRange { .. } | FootstepError::NotFinite { .. }),
            "{error:?}"
        );
        assert_says(&error, &[field, value, accepted]);
        // The same error from every generator (compared as text: NaN is not equal to itself).
        let others = [
            FootstepPlan::waypoints(&[[0.0, 0.0], [1.0, 0.0]], &limits),
            FootstepPlan::turn_in_place(start, 1.0, &limits),
            FootstepPlan::arc(start, 1.0, 1.0, &limits),
        ];
        for other in others {
            assert_eq!(other.unwrap_err().to_string(), error.to_string());
        }
    }
    // A valid but zero-length walk is just standing.
    let standing = FootstepPlan::straight(start, 0.0, &good_limits()).unwrap();
    assert!(standing.is_empty());
    assert_eq!(standing.end(), standing_soles(&start, 0.2));
}

#[test]
fn bad_paths_are_refused_with_the_field_the_value_and_the_range() {
    let (start, limits) = (GroundPose::default(), good_limits());
    let e = FootstepPlan::straight(start, -1.0, &limits).unwrap_err();
    assert_says(&e, &["distance", "-1", ">= 0"]);
    let e = FootstepPlan::straight(GroundPose { yaw: f64::NAN, ..start }, 1.0, &limits).unwrap_err();
    assert_says(&e, &["start.yaw", "NaN", "finite"]);
    let e = FootstepPlan::arc(start, 0.1, 1.0, &limits).unwrap_err();
    assert_eq!(e, FootstepError::RadiusTooSmall { radius: 0.1, half_width: 0.1 });
    assert_says(&e, &["radius = 0.1", "width / 2 = 0.1", "radius > width / 2"]);
    let e = FootstepPlan::arc(start, -1.0, 1.0, &limits).unwrap_err();
    assert!(matches!(e, FootstepError::RadiusTooSmall { .. }), "{e:?}");
    let e = FootstepPlan::arc(start, 1.0, f64::INFINITY, &limits).unwrap_err();
    assert_says(&e, &["angle", "inf", "finite"]);
    let e = FootstepPlan::turn_in_place(start, f64::NAN, &limits).unwrap_err();
    assert_says(&e, &["angle", "NaN"]);
    let e = FootstepPlan::waypoints(&[[0.0, 0.0]], &limits).unwrap_err();
    assert_eq!(e, FootstepError::TooFewWaypoints { count: 1 });
    assert_says(&e, &["1 point", "at least 2"]);
    let e = FootstepPlan::waypoints(&[[0.0, 0.0], [1.0, 0.0], [1.0, 0.0]], &limits).unwrap_err();
    assert_eq!(e, FootstepError::CoincidentWaypoints { index: 2, x: 1.0, y: 0.0 });
    assert_says(&e, &["waypoints[2] = (1, 0)", "waypoints[1]", "different places"]);
    let e = FootstepPlan::waypoints(&[[0.0, 0.0], [f64::NAN, 0.0]], &limits).unwrap_err();
    assert_says(&e, &["waypoints[1].x", "NaN"]);
    // A walk that would need more steps than a plan may have.
    let e = FootstepPlan::straight(start, 1e9, &limits).unwrap_err();
    assert!(matches!(e, FootstepError::TooManySteps { .. }), "{e:?}");
}

#[test]
fn explicit_footsteps_that_repeat_a_foot_or_cross_are_refused() {
    let start = standing_soles(&GroundPose::default(), 0.2);
    let at = |x: f64, y: f64| GroundPose { x, y, yaw: 0.0 };
    let left = |x, y| Footstep { foot: Stance::Left, pose: at(x, y) };
    let right = |x, y| Footstep { foot: Stance::Right, pose: at(x, y) };
    assert!(FootstepPlan::new(start, vec![left(0.2, 0.1), right(0.4, -0.1)]).is_ok());

    let e = FootstepPlan::new(start, vec![left(0.2, 0.1), left(0.4, 0.1)]).unwrap_err();
    assert_eq!(e, FootstepError::NotAlternating { index: 1, foot: Stance::Left });
    assert_says(&e, &["steps[1].foot = left", "steps[0]", "alternate"]);

    // The right foot landing to the left of the left sole (which stands at y = 0.1).
    let e = FootstepPlan::new(start, vec![left(0.2, 0.1), right(0.4, 0.15)]).unwrap_err();
    match &e {
        FootstepError::FeetCrossed { field, foot: Stance::Right, lateral } => {
            assert_eq!(field, "steps[1]");
            assert!((lateral - 0.05).abs() < 1e-15, "{lateral}");
        }
        other => panic!("{other:?}"),
    }
    assert_says(&e, &["steps[1]", "right sole", "left sole's frame", "y < 0"]);
    // Landing exactly in line with the stance sole is crossing too (no side).
    let e = FootstepPlan::new(start, vec![left(0.2, -0.1)]).unwrap_err();
    assert_says(&e, &["steps[0]", "left sole is at y = 0", "y > 0"]);

    let e = FootstepPlan::new([start[1], start[0]], vec![]).unwrap_err();
    assert_says(&e, &["start", "left sole is at y = -0.2", "y > 0"]);
    let mut bad = start;
    bad[1].x = f64::NEG_INFINITY;
    let e = FootstepPlan::new(bad, vec![]).unwrap_err();
    assert_says(&e, &["start[1].x", "-inf", "finite"]);
    let e = FootstepPlan::new(start, vec![left(0.2, f64::NAN)]).unwrap_err();
    assert_says(&e, &["steps[0].pose.y", "NaN"]);
}
