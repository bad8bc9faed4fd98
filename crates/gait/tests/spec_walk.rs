//! Walk specs: the shipped walks load and become the walks their comments describe; every
//! kind of footstep plan reaches the [`WalkProblem`] where it was asked; overrides reach their
//! footstep; and every refusal names its field, where it is written and what is accepted.

mod common;

use common::refused_in;
use egait_gait::footsteps::{FootstepPlan, StepLimits};
use egait_gait::problem::WalkProblem;
use egait_gait::result::PhaseSupport;
use egait_gait::spec::*;
use egait_gait::{GroundPose, Stance};
use egait_test_support::files::specs_dir;
use egait_test_support::romeo;
use std::f64::consts::FRAC_PI_2;

const FILE: &str = "specs/walk.ron";

/// A walk spec on the Case I step: `footsteps` and `walk_extra` go in the walk block,
/// `top` at the top level.
fn walk_text(footsteps: &str, walk_extra: &str, top: &str) -> String {
    format!(
        "(\n    steps: [(length: 0.3, width: 0.15, duration: 0.5, com_height: 0.65, swing_height: 0.05)],\n{top}    walk: (\n        footsteps: {footsteps},\n{walk_extra}    ),\n)\n"
    )
}

fn walk_of(text: &str) -> WalkProblem {
    let (spec, urdf, warnings) = load_spec_str(text, FILE).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert!(warnings.is_empty(), "{warnings:?}");
    match spec.to_run(&urdf).unwrap_or_else(|e| panic!("{e}")) {
        SpecProblem::Walk(walk) => walk,
        SpecProblem::Periodic(_) => panic!("a walk spec made a periodic gait"),
    }
}

/// The error of `text`, which must name `field` at the first `needle` and contain `parts`.
fn refused(text: &str, field: &str, needle: &str, parts: &[&str]) -> String {
    refused_in(FILE, text, field, needle, parts)
}

fn limits(max_length: f64, width: f64, max_turn: f64, first_foot: Stance) -> StepLimits {
    StepLimits { max_length, width, max_turn, first_foot }
}

/// The plans are the same footsteps, to 1e-12 m and rad.
fn assert_same_plan(got: &FootstepPlan, expected: &FootstepPlan) {
    assert_eq!(got.len(), expected.len());
    let close = |a: &GroundPose, b: &GroundPose| {
        (a.x - b.x).abs() < 1e-12 && (a.y - b.y).abs() < 1e-12 && (a.yaw - b.yaw).abs() < 1e-12
    };
    for (a, b) in got.start().iter().zip(expected.start().iter()) {
        assert!(close(a, b), "start {a:?} != {b:?}");
    }
    for (k, (a, b)) in got.steps().iter().zip(expected.steps()).enumerate() {
        assert_eq!(a.foot, b.foot, "footstep {k}");
        assert!(close(&a.pose, &b.pose), "footstep {k}: {a:?} != {b:?}");
    }
}

#[test]
fn the_shipped_walks_load_and_become_the_walks_their_comments_describe() {
    // (spec, footsteps, phases, total time [s]).
    for (name, footsteps, phases, total) in [
        ("romeo_walk.ron", 10, 21, 7.9),
        ("romeo_walk_turn.ron", 7, 15, 6.1),
        ("romeo_walk_speeds.ron", 6, 13, 5.5),
    ] {
        let (spec, urdf, warnings) =
            load_spec(&specs_dir().join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(warnings.is_empty(), "{name}: {warnings:?}");
        assert!(spec.is_walk());
        assert!(matches!(spec.to_problem(&urdf), Err(BuildError::IsAWalk)), "{name}");
        let SpecProblem::Walk(walk) = spec.to_run(&urdf).unwrap_or_else(|e| panic!("{name}: {e}")) else {
            panic!("{name} is not a walk")
        };
        assert_eq!(walk.footsteps().len(), footsteps, "{name}");
        assert_eq!(walk.steps().len(), footsteps, "{name}");
        let planned = walk.phases();
        assert_eq!(planned.len(), phases, "{name}");
        assert_eq!(planned[0].support, PhaseSupport::Double);
        assert_eq!(planned[phases - 1].support, PhaseSupport::Double);
        assert!((walk.duration() - total).abs() < 1e-12, "{name}: {} s", walk.duration());
        assert_eq!((walk.start_double_support(), walk.end_double_support()), (1.0, 1.0));
        for s in walk.steps() {
            assert_eq!((s.step.duration, s.step.com_height, s.step.swing.height), (0.5, 0.65, 0.05));
            assert_eq!(s.double_support, 0.1);
            assert_eq!(s.step.upper_body.len(), 6);
        }
        // The plan starts and ends standing side by side, 0.15 m apart.
        for soles in [walk.footsteps().start(), walk.footsteps().end()] {
            let [l, r] = soles;
            assert!(((l.x - r.x).hypot(l.y - r.y) - 0.15).abs() < 1e-12, "{name}: {soles:?}");
        }
    }
}

#[test]
fn romeo_walk_is_nine_case1_steps_and_the_closing_step() {
    let (spec, urdf, _) = load_spec(&specs_dir().join("romeo_walk.ron")).unwrap();
    let Ok(SpecProblem::Walk(walk)) = spec.to_run(&urdf) else { panic!("a walk") };
    let lengths: Vec<f64> = walk.relative_steps().iter().map(|s| s.length).collect();
    for (k, length) in lengths.iter().enumerate() {
        let expected = if k < 9 { 0.3 } else { 0.0 };
        assert!((length - expected).abs() < 1e-12, "footstep {k}: {length}");
    }
    let [l, r] = walk.footsteps().end();
    assert!((l.x - 2.7).abs() < 1e-12 && (r.x - 2.7).abs() < 1e-12);
    assert_eq!(walk.footsteps().steps()[0].foot, Stance::Left);
}

#[test]
fn romeo_walk_turn_ends_turned_by_a_quarter_circle() {
    let (spec, urdf, _) = load_spec(&specs_dir().join("romeo_walk_turn.ron")).unwrap();
    let Ok(SpecProblem::Walk(walk)) = spec.to_run(&urdf) else { panic!("a walk") };
    let [l, r] = walk.footsteps().end();
    assert!((l.yaw - FRAC_PI_2).abs() < 1e-12 && (r.yaw - FRAC_PI_2).abs() < 1e-12);
    // The arc's centre is (0, 1): the inner (left) sole ends at (0.925, 1), the outer at (1.075, 1).
    assert!((l.x - 0.925).abs() < 1e-12 && (l.y - 1.0).abs() < 1e-12, "{l:?}");
    assert!((r.x - 1.075).abs() < 1e-12 && (r.y - 1.0).abs() < 1e-12, "{r:?}");
}

#[test]
fn romeo_walk_speeds_takes_the_steps_it_lists() {
    let (spec, urdf, _) = load_spec(&specs_dir().join("romeo_walk_speeds.ron")).unwrap();
    let Ok(SpecProblem::Walk(walk)) = spec.to_run(&urdf) else { panic!("a walk") };
    let lengths: Vec<f64> = walk.relative_steps().iter().map(|s| s.length).collect();
    for (length, expected) in lengths.iter().zip([0.1, 0.2, 0.3, 0.2, 0.1, 0.0]) {
        assert!((length - expected).abs() < 1e-12, "{lengths:?}");
    }
    // The template's length and width are the plan's in each footstep's step.
    for (s, expected) in walk.steps().iter().zip([0.1, 0.2, 0.3, 0.2, 0.1, 0.0]) {
        assert!((s.step.length - expected).abs() < 1e-12 && (s.step.width - 0.15).abs() < 1e-12);
    }
}

#[test]
fn every_generated_plan_reaches_the_problem_where_it_was_asked() {
    let origin = GroundPose::default();
    // The template's length and width are the default limits.
    let template = limits(0.3, 0.15, 0.3, Stance::Left);
    let cases: Vec<(&str, &str, FootstepPlan)> = vec![
        ("Straight(distance: 1.0)", "", FootstepPlan::straight(origin, 1.0, &template).unwrap()),
        (
            "Straight(distance: 1.0)",
            "        limits: (max_length: 0.22, width: 0.18, max_turn: 0.2, first_foot: right),\n",
            FootstepPlan::straight(origin, 1.0, &limits(0.22, 0.18, 0.2, Stance::Right)).unwrap(),
        ),
        (
            "Arc(radius: 0.8, angle: -2.0)",
            "        limits: (max_turn: 0.25),\n",
            FootstepPlan::arc(origin, 0.8, -2.0, &limits(0.3, 0.15, 0.25, Stance::Left)).unwrap(),
        ),
        ("TurnInPlace(angle: 1.2)", "", FootstepPlan::turn_in_place(origin, 1.2, &template).unwrap()),
        (
            "Waypoints([(0.0, 0.0), (0.6, 0.0), (0.6, -0.5)])",
            "        limits: (first_foot: right),\n",
            FootstepPlan::waypoints(
                &[[0.0, 0.0], [0.6, 0.0], [0.6, -0.5]],
                &limits(0.3, 0.15, 0.3, Stance::Right),
            )
            .unwrap(),
        ),
    ];
    for (footsteps, extra, expected) in cases {
        let walk = walk_of(&walk_text(footsteps, extra, ""));
        assert_same_plan(walk.footsteps(), &expected);
        // Each footstep's step has the plan's geometry, written for a right stance.
        for (s, rel) in walk.steps().iter().zip(walk.relative_steps()) {
            let written = rel.as_right_stance_step();
            assert_eq!(
                (s.step.length, s.step.width, s.step.foot_yaw),
                (written.length, written.width, written.foot_yaw)
            );
        }
        assert_eq!(walk.phases().len(), 2 * expected.len() + 1, "{footsteps}");
    }
    // Where the generators say the plans end, independently of the generators.
    let walk = walk_of(&walk_text("Straight(distance: 1.0)", "", ""));
    let [l, r] = walk.footsteps().end();
    assert!((l.x - 1.0).abs() < 1e-12 && (l.y - 0.075).abs() < 1e-12 && (r.x - 1.0).abs() < 1e-12);
    let walk = walk_of(&walk_text("TurnInPlace(angle: 1.2)", "", ""));
    let [l, r] = walk.footsteps().end();
    assert!((l.yaw - 1.2).abs() < 1e-12 && (r.yaw - 1.2).abs() < 1e-12);
    assert!((0.5 * (l.x + r.x)).abs() < 1e-12 && (0.5 * (l.y + r.y)).abs() < 1e-12);
    let walk =
        walk_of(&walk_text("Arc(radius: 0.8, angle: -2.0)", "        limits: (max_turn: 0.25),\n", ""));
    let [l, r] = walk.footsteps().end();
    // Centre (0, -0.8): the midpoint ends at 0.8 (sin 2, cos 2 - 1), heading -2.
    let (mx, my) = (0.8 * 2f64.sin(), -0.8 * (1.0 - 2f64.cos()));
    assert!((0.5 * (l.x + r.x) - mx).abs() < 1e-12 && (0.5 * (l.y + r.y) - my).abs() < 1e-12);
    assert!((l.yaw + 2.0).abs() < 1e-12);
    let walk = walk_of(&walk_text("Waypoints([(0.0, 0.0), (0.6, 0.0), (0.6, -0.5)])", "", ""));
    let [l, r] = walk.footsteps().end();
    assert!((0.5 * (l.x + r.x) - 0.6).abs() < 1e-12 && (0.5 * (l.y + r.y) + 0.5).abs() < 1e-12);
    assert!((l.yaw + FRAC_PI_2).abs() < 1e-12);
}

#[test]
fn explicit_footsteps_land_where_written_from_each_kind_of_start() {
    let steps =
        "steps: [(foot: right, x: 0.2, y: -0.1, yaw: -0.1), (foot: left, x: 0.45, y: 0.05, yaw: 0.2)]";
    let (facts_spec, urdf, _) = load_spec_str(&walk_text("Straight(distance: 0.3)", "", ""), FILE).unwrap();
    let (_, facts) = robot_facts(&facts_spec, &urdf).unwrap();
    let [zx, zy, _] = facts.left_sole_in_right;
    for (start, left, right) in [
        ("", (0.5 * zx, 0.5 * zy, 0.0), (-0.5 * zx, -0.5 * zy, 0.0)),
        ("start: ZeroPose, ", (0.5 * zx, 0.5 * zy, 0.0), (-0.5 * zx, -0.5 * zy, 0.0)),
        ("start: Width(0.2), ", (0.0, 0.1, 0.0), (0.0, -0.1, 0.0)),
        (
            "start: Soles(left: (x: 0.01, y: 0.09, yaw: 0.05), right: (x: -0.02, y: -0.08)), ",
            (0.01, 0.09, 0.05),
            (-0.02, -0.08, 0.0),
        ),
    ] {
        let walk = walk_of(&walk_text(&format!("Explicit({start}{steps})"), "", ""));
        let plan = walk.footsteps();
        let [l, r] = plan.start();
        assert_eq!((l.x, l.y, l.yaw), left, "{start}");
        assert_eq!((r.x, r.y, r.yaw), right, "{start}");
        assert_eq!(plan.len(), 2);
        let [a, b] = [plan.steps()[0], plan.steps()[1]];
        assert_eq!((a.foot, a.pose), (Stance::Right, GroundPose { x: 0.2, y: -0.1, yaw: -0.1 }));
        assert_eq!((b.foot, b.pose), (Stance::Left, GroundPose { x: 0.45, y: 0.05, yaw: 0.2 }));
    }
    assert!(zy > 0.05 && zy < 0.3, "ROMEO's soles at the zero pose: {zy} m apart");
}

#[test]
fn overrides_reach_their_footstep_and_no_other() {
    let overrides = "        double_support: 0.25,\n        overrides: [\n            (footstep: 1, duration: 0.6, double_support: 0.4, com_height: 0.62, swing_height: 0.04),\n            (footstep: 3, double_support: 0.0, swing: Polynomial, com_bump: 0.01, landing_velocity: -0.1, zmp: Fixed(0.01, 0.0), pelvis_end: (0.0, 0.05, 0.0), upper_body: [(\"TrunkYaw\", Ramp(0.0, 0.1))]),\n            (footstep: 4, double_support: 0.0),\n        ],\n";
    let walk = walk_of(&walk_text("Straight(distance: 1.4)", overrides, ""));
    assert_eq!(walk.steps().len(), 6);
    let s = walk.steps();
    for k in [0, 2, 5] {
        assert_eq!(
            (s[k].step.duration, s[k].step.com_height, s[k].step.swing.height),
            (0.5, 0.65, 0.05),
            "{k}"
        );
        assert!(s[k].step.upper_body.is_empty());
    }
    assert_eq!((s[0].double_support, s[2].double_support), (0.25, 0.25));
    assert_eq!(
        (s[1].step.duration, s[1].double_support, s[1].step.com_height, s[1].step.swing.height),
        (0.6, 0.4, 0.62, 0.04)
    );
    assert_eq!(s[3].step.swing.shape, egait_gait::problem::SwingShape::Polynomial);
    assert_eq!((s[3].step.com_bump, s[3].step.swing.landing_velocity), (0.01, -0.1));
    assert_eq!(s[3].step.zmp, egait_gait::problem::DesiredZmp::Fixed { x: 0.01, y: 0.0 });
    assert_eq!(s[3].step.pelvis.pitch, 0.05);
    assert_eq!(s[3].step.upper_body.len(), 1);
    // Landing with a velocity needs the instantaneous exchange (a double support has both
    // soles still).
    assert_eq!((s[3].double_support, s[3].step.duration), (0.0, 0.5));
    assert_eq!(s[4].double_support, 0.0);
    // A zero double support is the instantaneous exchange: no phase.
    let phases = walk.phases();
    assert_eq!(phases.len(), 2 * 6 + 1 - 2);
    let total: f64 = 1.0 + 5.0 * 0.5 + 0.6 + 0.25 * 2.0 + 0.4 + 1.0;
    assert!((walk.duration() - total).abs() < 1e-12, "{}", walk.duration());
}

#[test]
fn a_periodic_spec_runs_as_before_and_a_walk_is_not_a_periodic_gait() {
    let text = std::fs::read_to_string(specs_dir().join("romeo_case1.ron")).unwrap();
    let (spec, urdf, _) = load_spec_str(&text, FILE).unwrap();
    assert!(!spec.is_walk());
    let SpecProblem::Periodic(run) = spec.to_run(&urdf).unwrap() else { panic!("periodic") };
    let direct = spec.to_problem(&urdf).unwrap();
    assert_eq!(format!("{:?}", run.steps()), format!("{:?}", direct.steps()));
    let robot = egait_gait::WalkingRobot::new(romeo(), &spec.robot_setup()).unwrap();
    assert!(matches!(spec.walk_on(robot), Err(BuildError::NotAWalk)));
    let walk = load_spec_str(&walk_text("Straight(distance: 0.6)", "", ""), FILE).unwrap().0;
    let robot = egait_gait::WalkingRobot::new(romeo(), &walk.robot_setup()).unwrap();
    let e = walk.problem_on(robot).unwrap_err();
    assert!(matches!(e, BuildError::IsAWalk));
    assert!(e.to_string().contains("to_run"), "{e}");
}

#[test]
fn a_periodic_gaits_fields_are_refused_in_a_walk() {
    let plan = "Straight(distance: 0.6)";
    let two = walk_text(plan, "", "").replacen(
        "steps: [(length",
        "steps: [(length: 0.3, width: 0.15, duration: 0.5, com_height: 0.65, swing_height: 0.05), (length",
        1,
    );
    refused(&two, "steps", "steps:", &["2 steps", "one template step", "walk.overrides"]);
    for (top, field, parts) in [
        ("    output_steps: 4,\n", "output_steps", &["whole walk"][..]),
        ("    output_steps: 6,\n", "output_steps", &["= 6"][..]),
        ("    solver: (symmetry: Mirror),\n", "solver.symmetry", &["Mirror"][..]),
        ("    solver: (symmetry: MirrorThenTwoStep),\n", "solver.symmetry", &["periodic orbit"][..]),
        ("    phase: Com,\n", "phase", &["functions of time", "`Time`"][..]),
        ("    model: Lip,\n", "model", &["essential model"][..]),
        ("    first_stance: right,\n", "first_stance", &["walk.limits.first_foot"][..]),
    ] {
        let text = walk_text(plan, "", top);
        let key = field.rsplit('.').next().unwrap();
        refused(&text, field, &format!("{key}:"), parts);
    }
    // Written in a walk, these still say what they would do in a periodic gait.
    assert!(load_spec_str(&walk_text(plan, "", "    phase: Time,\n    model: Essential,\n"), FILE).is_ok());
    for (step_field, field) in
        [("foot_yaw_end: 0.1", "steps[0].foot_yaw_end"), ("foot_yaw_start: 0.0", "steps[0].foot_yaw_start")]
    {
        let text = walk_text(plan, "", "").replacen(
            "swing_height: 0.05",
            &format!("swing_height: 0.05, {step_field}"),
            1,
        );
        let key = step_field.split(':').next().unwrap();
        refused(&text, field, key, &["footstep plan"]);
    }
    let text =
        walk_text("Explicit(steps: [(foot: left, x: 0.1, y: 0.1)])", "        limits: (width: 0.2),\n", "");
    refused(&text, "walk.limits", "limits:", &["generated plan"]);
}

#[test]
fn every_refusal_of_the_walk_block_names_its_field_and_where_it_is() {
    let e = "";
    let cases: Vec<(String, &str, &str, Vec<&str>)> = vec![
        (walk_text("Straight(distance: -1.0)", e, ""), "walk.footsteps.distance", "distance:", vec!["-1.0"]),
        (
            walk_text("Straight(distance: 0.0)", e, ""),
            "walk.footsteps.distance",
            "distance:",
            vec!["at least one footstep"],
        ),
        (walk_text("Straight(distance: NaN)", e, ""), "walk.footsteps.distance", "distance:", vec!["finite"]),
        (
            walk_text("Arc(radius: 0.05, angle: 1.0)", e, ""),
            "walk.footsteps.radius",
            "radius:",
            vec!["width / 2"],
        ),
        (walk_text("Arc(radius: 1.0, angle: inf)", e, ""), "walk.footsteps.angle", "angle:", vec!["finite"]),
        (walk_text("TurnInPlace(angle: 0.0)", e, ""), "walk.footsteps.angle", "angle:", vec!["at least one"]),
        (
            walk_text("Waypoints([(0.0, 0.0)])", e, ""),
            "walk.footsteps.0",
            "[(0.0, 0.0)]",
            vec!["1 point(s)", "at least 2"],
        ),
        (
            walk_text("Waypoints([(0.0, 0.0), (0.5, 0.0), (0.5, 0.0)])", e, ""),
            "walk.footsteps.0[2]",
            "(0.5, 0.0)]",
            vec!["undefined"],
        ),
        (
            walk_text("Waypoints([(0.0, 0.0), (0.5, NaN)])", e, ""),
            "walk.footsteps.0[1].1",
            "NaN",
            vec!["finite"],
        ),
        (
            walk_text("Straight(distance: 1.0)", "        limits: (max_turn: 2.0),\n", ""),
            "walk.limits.max_turn",
            "max_turn:",
            vec!["pi/2"],
        ),
        (
            walk_text("Straight(distance: 1.0)", "        limits: (max_length: 0.0),\n", ""),
            "walk.limits.max_length",
            "max_length:",
            vec!["> 0"],
        ),
        (
            walk_text("Straight(distance: 1.0)", "        limits: (width: -0.1),\n", ""),
            "walk.limits.width",
            "width: -",
            vec!["> 0"],
        ),
        (
            walk_text("Straight(distance: 1.0)", "        double_support: -0.1,\n", ""),
            "walk.double_support",
            "double_support:",
            vec![">= 0"],
        ),
        (
            walk_text("Straight(distance: 1.0)", "        start_double_support: 0.0,\n", ""),
            "walk.start_double_support",
            "start_double_support:",
            vec!["> 0"],
        ),
        (
            walk_text("Straight(distance: 1.0)", "        end_double_support: inf,\n", ""),
            "walk.end_double_support",
            "end_double_support:",
            vec!["finite"],
        ),
        (
            walk_text("Explicit(steps: [])", e, ""),
            "walk.footsteps.steps",
            "steps: []",
            vec!["at least one footstep"],
        ),
        (
            walk_text("Explicit(start: Width(0.0), steps: [(foot: left, x: 0.1, y: 0.1)])", e, ""),
            "walk.footsteps.start.0",
            "0.0)",
            vec!["> 0"],
        ),
        (
            walk_text(
                "Explicit(start: Soles(left: (x: 0.0, y: -0.1), right: (x: 0.0, y: 0.1)), steps: [(foot: left, x: 0.1, y: 0.1)])",
                e,
                "",
            ),
            "walk.footsteps.start",
            "start:",
            vec!["feet cross"],
        ),
        (
            walk_text("Explicit(steps: [(foot: left, x: 0.1, y: 0.1), (foot: left, x: 0.2, y: 0.1)])", e, ""),
            "walk.footsteps.steps[1].foot",
            "foot: left, x: 0.2",
            vec!["alternate"],
        ),
        (
            walk_text("Explicit(steps: [(foot: left, x: 0.1, y: -0.3)])", e, ""),
            "walk.footsteps.steps[0]",
            "(foot: left",
            vec!["feet cross"],
        ),
        (
            walk_text("Explicit(steps: [(foot: left, x: 0.1, y: NaN)])", e, ""),
            "walk.footsteps.steps[0].y",
            "y: NaN",
            vec!["finite"],
        ),
        (
            walk_text("Explicit(steps: [(foot: left, x: 2.0, y: 0.1)])", e, ""),
            "walk.footsteps.steps[0]",
            "(foot: left",
            vec!["legs span"],
        ),
        (
            walk_text("Straight(distance: 6.0)", "        limits: (max_length: 3.0),\n", ""),
            "walk.limits.max_length",
            "max_length:",
            vec!["legs span"],
        ),
        (
            walk_text("Straight(distance: 1.0)", "        overrides: [(footstep: 5)],\n", ""),
            "walk.overrides[0].footstep",
            "footstep: 5",
            vec!["5 footsteps", "from 0 to 4"],
        ),
        (
            walk_text(
                "Straight(distance: 1.0)",
                "        overrides: [(footstep: 1, duration: 0.6), (footstep: 1, com_height: 0.6)],\n",
                "",
            ),
            "walk.overrides[1].footstep",
            "footstep: 1, com",
            vec!["walk.overrides[0]"],
        ),
        (
            walk_text(
                "Straight(distance: 1.0)",
                "        overrides: [(footstep: 4, double_support: 0.3)],\n",
                "",
            ),
            "walk.overrides[0].double_support",
            "double_support: 0.3",
            vec!["end_double_support"],
        ),
        (
            walk_text("Straight(distance: 1.0)", "        overrides: [(footstep: 1, duration: -0.5)],\n", ""),
            "walk.overrides[0].duration",
            "duration: -0.5",
            vec!["> 0"],
        ),
        (
            walk_text(
                "Straight(distance: 1.0)",
                "        overrides: [(footstep: 1, com_height: 0.71)],\n",
                "",
            ),
            "walk.overrides[0].com_height",
            "com_height: 0.71",
            vec!["straight legs"],
        ),
        (
            walk_text(
                "Straight(distance: 1.0)",
                "        overrides: [(footstep: 1, zmp: Fixed(0.5, 0.0))],\n",
                "",
            ),
            "walk.overrides[0].zmp",
            "zmp:",
            vec!["outside the stance sole"],
        ),
        (
            walk_text(
                "Straight(distance: 1.0)",
                "        overrides: [(footstep: 1, upper_body: [(\"LKneePitch\", Constant(0.1))])],\n",
                "",
            ),
            "walk.overrides[0].upper_body[0]",
            "(\"LKneePitch\"",
            vec!["leg joint"],
        ),
        (
            walk_text(
                "Straight(distance: 1.0)",
                "        overrides: [(footstep: 1, double_support: 0.0005)],\n",
                "    sample_period: 0.001,\n",
            ),
            "sample_period",
            "sample_period:",
            vec!["shortest phase", "walk.overrides[0].double_support"],
        ),
        (
            walk_text(
                "Straight(distance: 1.0)",
                "        double_support: 0.0004,\n",
                "    sample_period: 0.001,\n",
            ),
            "sample_period",
            "sample_period:",
            vec!["walk.double_support"],
        ),
        (
            walk_text("Straight(distance: 400.0)", e, "    sample_period: 0.0001,\n"),
            "sample_period",
            "sample_period:",
            vec!["samples", "at most"],
        ),
    ];
    for (text, field, needle, parts) in cases {
        refused(&text, field, needle, &parts);
    }
}

#[test]
fn syntax_errors_in_the_walk_block_name_the_field() {
    let text = walk_text("Straight(distance: 1.0)", "        stride: 0.2,\n", "");
    let message = refused(&text, "walk.stride", "stride:", &["unknown field `stride`", "`double_support`"]);
    assert!(message.contains("`overrides`"), "{message}");
    let text = walk_text("Stright(distance: 1.0)", "", "");
    refused(&text, "walk.footsteps", "Stright", &["did you mean `Straight`?", "`Waypoints`"]);
    let text = walk_text("Straight(length: 1.0)", "", "");
    refused(&text, "walk.footsteps.length", "length: 1.0", &["unknown field", "`distance`"]);
    let text = walk_text("Straight(distance: 1.0)", "        overrides: [(footstep: 1, lenght: 0.2)],\n", "");
    refused(&text, "walk.overrides[0].lenght", "lenght", &["unknown field"]);
}

#[test]
fn durations_off_the_sample_grid_and_a_zero_double_support_are_as_documented() {
    let text = walk_text(
        "Straight(distance: 0.6)",
        "        double_support: 0.0,\n        end_double_support: 1.0005,\n",
        "",
    );
    let (spec, urdf, warnings) = load_spec_str(&text, FILE).unwrap();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert_eq!(warnings[0].field, "walk.end_double_support");
    let SpecProblem::Walk(walk) = spec.to_run(&urdf).unwrap() else { panic!("a walk") };
    // Three footsteps, no double support between them: start, 3 single supports, end.
    assert_eq!(walk.phases().len(), 5);
    assert!((walk.duration() - (1.0 + 1.5 + 1.0005)).abs() < 1e-12);
}

#[test]
fn a_walk_spec_writes_back_as_itself_and_walk_none_is_the_periodic_gait() {
    for name in ["romeo_walk.ron", "romeo_walk_turn.ron", "romeo_walk_speeds.ron"] {
        let text = std::fs::read_to_string(specs_dir().join(name)).unwrap();
        let spec = parse_spec(&text, std::path::Path::new(name)).unwrap();
        let written = ron::to_string(&spec).unwrap();
        let back = parse_spec(&written, std::path::Path::new(name)).unwrap();
        assert_eq!(back, spec, "{name}: {written}");
    }
    let case1 = std::fs::read_to_string(specs_dir().join("romeo_case1.ron")).unwrap();
    let spec = parse_spec(&case1, std::path::Path::new("case1.ron")).unwrap();
    // A periodic spec writes no `walk` field: its RON is what it was before walks.
    assert!(!ron::to_string(&spec).unwrap().contains("walk"));
    let none = case1.replacen("    solver:", "    walk: None,\n    solver:", 1);
    let (spec, _, _) = load_spec_str(&none, FILE).unwrap();
    assert!(!spec.is_walk());
}

#[test]
fn a_walks_solver_defaults_are_the_walks_and_written_fields_stand() {
    let walk = walk_of(&walk_text("Straight(distance: 0.6)", "", ""));
    assert_eq!(*walk.solver(), egait_gait::problem::SolverOptions::walk());
    let walk =
        walk_of(&walk_text("Straight(distance: 0.6)", "", "    solver: (rtol: 1e-11, segments: 2),\n"));
    let expected = egait_gait::problem::SolverOptions {
        rtol: 1e-11,
        segments: 2,
        ..egait_gait::problem::SolverOptions::walk()
    };
    assert_eq!(*walk.solver(), expected);
    // A periodic spec keeps the periodic search's defaults.
    let case1 = std::fs::read_to_string(specs_dir().join("romeo_case1.ron")).unwrap();
    let spec = parse_spec(&case1, std::path::Path::new("case1.ron")).unwrap();
    let periodic = egait_gait::problem::SolverOptions::default();
    assert_eq!(
        (spec.solver.rtol, spec.solver.atol, spec.solver.tolerance),
        (periodic.rtol, periodic.atol, periodic.tolerance)
    );
}
