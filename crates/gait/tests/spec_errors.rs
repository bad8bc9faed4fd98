//! The shipped specs load, and every kind of spec error says where (file, line, column),
//! which field, what value and what would be accepted.

use egait_gait::Stance;
use egait_gait::problem::*;
use egait_gait::spec::*;
use egait_test_support::files::{scratch_dir, specs_dir};
use std::path::Path;

fn shipped(name: &str) -> String {
    std::fs::read_to_string(specs_dir().join(name)).expect("shipped spec")
}

/// Loads `text` (as `case.ron`) and returns the error message, failing if it loads.
fn error_of(text: &str) -> (String, SpecError) {
    match load_spec_str(text, "specs/case.ron") {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => {
            assert_eq!(e.exit_code(), 2);
            (e.to_string(), e)
        }
    }
}

/// The error for Case I with the first `from` replaced by `to`.
fn case1_error(from: &str, to: &str) -> (String, SpecError) {
    let text = shipped("romeo_case1.ron");
    assert!(text.contains(from), "{from:?} not in romeo_case1.ron");
    error_of(&text.replacen(from, to, 1))
}

/// 1-based (line, column) of the first `needle` in Case I with `from` replaced by `to`.
fn position_in(from: &str, to: &str, needle: &str) -> (usize, usize) {
    let text = shipped("romeo_case1.ron").replacen(from, to, 1);
    let at = text.find(needle).expect("needle");
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

fn assert_contains(message: &str, parts: &[&str]) {
    for p in parts {
        assert!(message.contains(p), "{p:?} missing from:\n{message}");
    }
}

#[test]
fn every_shipped_spec_loads_against_romeo_without_warnings() {
    for name in ["romeo_case1.ron", "romeo_case1_lip.ron", "romeo_case2.ron", "romeo_case3.ron"] {
        let (spec, robot, warnings) =
            load_spec(&specs_dir().join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(spec.name.as_deref(), name.strip_suffix(".ron"));
        assert_eq!(robot.name, "romeo");
        assert!(warnings.is_empty(), "{name}: {warnings:?}");
        assert_eq!(spec.first_stance, Stance::Right);
        for step in &spec.steps {
            assert_eq!((step.duration, step.com_height, step.swing_height), (0.5, 0.65, 0.05));
        }
    }
    // The printed Case III parses, but its ZMP path leaves the sole: refused before any
    // solve (spec_robot_checks.rs has the message).
    let e = load_spec(&specs_dir().join("romeo_case3_printed.ron")).unwrap_err();
    assert_eq!(e.field(), Some("steps[0].zmp"), "{e}");
    assert_eq!(DEFAULT_SPEC, shipped("romeo_case1.ron"));
    let (spec, _, _) = load_spec_str(DEFAULT_SPEC, DEFAULT_SPEC_NAME).unwrap();
    assert_eq!(spec.name.as_deref(), Some("romeo_case1"));
}

#[test]
fn shipped_specs_are_the_papers_cases() {
    let load = |name: &str| load_spec(&specs_dir().join(name)).unwrap().0;
    let target =
        |step: &StepSpec, joint: &str| step.upper_body.iter().find(|(n, _)| n == joint).map(|(_, t)| *t);

    let case1 = load("romeo_case1.ron");
    assert_eq!((case1.model, case1.phase, case1.impact), (ReducedModel::Essential, Phase::Time, false));
    let s = &case1.steps[0];
    assert_eq!(
        (s.length, s.width, s.swing, s.zmp.clone()),
        (0.3, 0.15, SwingShape::Cycloid, ZmpSpec::Fixed(0.0, 0.0))
    );
    assert_eq!(target(s, "RShoulderPitch"), Some(JointTarget::Constant(1.7)));
    assert_eq!(target(s, "LElbowYaw"), Some(JointTarget::Constant(-0.05)));

    let lip = load("romeo_case1_lip.ron");
    assert_eq!(lip.model, ReducedModel::Lip);
    assert_eq!(lip.steps, case1.steps);

    let case2 = load("romeo_case2.ron");
    assert_eq!((case2.phase, case2.impact), (Phase::Com, true));
    let s = &case2.steps[0];
    assert_eq!((s.swing, s.com_bump, s.landing_velocity), (SwingShape::Polynomial, 0.05, -0.2));
    assert_eq!(target(s, "NeckPitch"), Some(JointTarget::Constant(0.37)));
    assert_eq!(target(s, "RElbowYaw"), Some(JointTarget::Constant(1.52)));
    assert_eq!(target(s, "LWristPitch"), Some(JointTarget::Constant(0.18)));
    assert_eq!(s.upper_body.len(), 13);

    let case3 = load("romeo_case3.ron");
    assert_eq!((case3.phase, case3.impact, case3.output_steps), (Phase::Time, true, 12));
    assert_eq!(case3.solver.symmetry, SymmetryMethod::TwoStep);
    let ten = 10f64.to_radians();
    let (s1, s2) = (&case3.steps[0], &case3.steps[1]);
    assert_eq!((s1.length, s1.width), (0.3, 0.15));
    assert_eq!((s2.length, s2.width), (0.2653, 0.2436));
    assert!((s1.foot_yaw_start.unwrap() - ten).abs() < 1e-15 && (s1.foot_yaw_end + ten).abs() < 1e-15);
    assert!((s2.foot_yaw_start.unwrap() + ten).abs() < 1e-15 && (s2.foot_yaw_end - ten).abs() < 1e-15);
    // The shipped Case III negates the printed ZMP path and bumps the CoM by 0.03 m (the spec's
    // header says why); `romeo_case3_printed.ron` keeps the printed values.
    let printed = parse_spec(&shipped("romeo_case3_printed.ron"), Path::new("printed.ron")).unwrap();
    for (s, p) in [s1, s2].into_iter().zip(&printed.steps) {
        assert_eq!(s.zmp, ZmpSpec::Path { x: (0.02, 0.10), y: (-0.01, 0.0, -0.01) });
        assert_eq!(p.zmp, ZmpSpec::Path { x: (-0.02, -0.10), y: (0.01, 0.0, 0.01) });
        assert_eq!((s.com_bump, p.com_bump), (0.03, 0.05));
        assert_eq!((s.upper_body.clone(), s.length, s.width), (p.upper_body.clone(), p.length, p.width));
        assert_eq!(target(s, "TrunkYaw"), Some(JointTarget::Ramp(-0.25, 0.25)));
        assert_eq!(target(s, "NeckYaw"), Some(JointTarget::Ramp(0.25, -0.25)));
        assert_eq!(target(s, "RShoulderPitch"), Some(JointTarget::Ramp(1.8, 1.6)));
        assert_eq!(target(s, "LShoulderPitch"), Some(JointTarget::Ramp(1.6, 1.8)));
        assert_eq!(target(s, "LElbowRoll"), Some(JointTarget::Constant(-1.9)));
    }
    // The default sole polygon (ROMEO's force sensors) stops at x = -0.04 m.
    assert!(printed.sole_polygon.iter().all(|(x, _)| *x >= -0.04));
}

#[test]
fn syntax_errors_name_position_field_token_and_accepted() {
    let (m, e) = case1_error("duration: 0.5", "duration: \"half\"");
    let (l, c) = position_in("duration: 0.5", "duration: \"half\"", "\"half\"");
    assert_contains(
        &m,
        &[
            &format!("specs/case.ron:{l}:{c}: "),
            "`steps[0].duration`",
            "`\"half\"`",
            "accepted: a finite number > 0 [s]",
        ],
    );
    assert!(matches!(e, SpecError::Syntax { .. }));
    assert_eq!(e.field(), Some("steps[0].duration"));
    assert_eq!(e.position(), Some((l, c)));

    // An unknown field lists the valid ones.
    let (m, _) = case1_error("swing_height:", "swing_hieght:");
    let (l, c) = position_in("swing_height:", "swing_hieght:", "swing_hieght");
    assert_eq!(
        m,
        format!(
            "specs/case.ron:{l}:{c}: `steps[0].swing_hieght`: unknown field `swing_hieght` in StepSpec (did you mean `swing_height`?); found `swing_hieght`; accepted: a field of StepSpec: `length` | `width` | `duration` | `com_height` | `swing_height` | `foot_yaw_end` | `foot_yaw_start` | `com_bump` | `landing_velocity` | `swing` | `zmp` | `pelvis_end` | `upper_body`"
        )
    );

    // A bad variant lists the variants.
    for (from, to, accepted) in [
        ("model: Essential", "model: Essentail", "accepted: `Essential` | `Lip`"),
        ("phase: Time", "phase: Clock", "accepted: `Time` | `Com`"),
        ("swing: Cycloid", "swing: Cycloidal", "accepted: `Cycloid` | `Polynomial`"),
        (
            "symmetry: MirrorThenTwoStep",
            "symmetry: Both",
            "accepted: `Mirror` | `MirrorThenTwoStep` | `TwoStep`",
        ),
        ("first_stance: right", "first_stance: Right", "accepted: `left` | `right`"),
        ("Constant(1.7)", "Const(1.7)", "accepted: `Constant` | `Ramp`"),
        ("Fixed(0.0, 0.0)", "Fix(0.0, 0.0)", "accepted: `Fixed` | `Path`"),
    ] {
        let (m, _) = case1_error(from, to);
        let bad = to.rsplit(": ").next().unwrap().split('(').next().unwrap();
        let (l, c) = position_in(from, to, bad);
        assert_contains(&m, &[&format!("specs/case.ron:{l}:{c}: "), &format!("found `{bad}`"), accepted]);
    }

    // A missing field, a wrong-length tuple, a missing comma, an unclosed bracket.
    let (m, _) = case1_error("            swing_height: 0.05,   // hz [m]\n", "");
    assert_contains(
        &m,
        &[
            "`steps[0].swing_height`: missing field `swing_height` in StepSpec",
            "found `)`",
            "a finite number >= 0 [m]",
        ],
    );
    let (m, _) = case1_error("Fixed(0.0, 0.0)", "Fixed(0.0)");
    assert_contains(&m, &["`steps[0].zmp`", "wrong number of elements (1)", "found `)`", "with 2 elements"]);
    let (m, _) = case1_error("output_steps: 4,", "output_steps: 4");
    assert_contains(&m, &["`output_steps`: expected `,`", "found `steps`", "accepted: `,`"]);
    let (m, _) = case1_error("output_steps: 4", "output_steps: 2.5");
    assert_contains(&m, &["`output_steps`", "found `2.5`", "a whole number >= 1"]);
    let (m, _) = case1_error("output_steps: 4", "output_steps: -3");
    assert_contains(&m, &["`output_steps`: whole number out of range", "found `-3`"]);
    let (m, _) = case1_error("model: Essential", "model: \"Lip\"");
    assert_contains(
        &m,
        &["`model`: expected a variant name, unquoted; found `\"Lip\"`; accepted: `Essential` | `Lip`"],
    );
    // A byte-order mark is skipped, and columns count from after it.
    let bom =
        format!("\u{feff}{}", shipped("romeo_case1.ron")).replacen("model: Essential", "model: Lipp", 1);
    let (m, _) = error_of(&bom);
    let (l, c) = position_in("model: Essential", "model: Lipp", "Lipp");
    assert!(m.starts_with(&format!("specs/case.ron:{l}:{c}: `model`")), "{m}");
    let text = shipped("romeo_case1.ron");
    let cut = &text[..text.find("upper_body").unwrap()];
    let (m, _) = error_of(cut);
    assert_contains(&m, &["specs/case.ron:", "found end of file"]);
}

#[test]
fn field_errors_name_position_field_value_and_accepted() {
    for (from, to, field, value, accepted) in [
        ("duration: 0.5", "duration: -0.5", "steps[0].duration", "-0.5", "a finite number > 0 [s]"),
        ("duration: 0.5", "duration: NaN", "steps[0].duration", "NaN", "a finite number > 0 [s]"),
        ("length: 0.3", "length: 1e999", "steps[0].length", "inf", "a finite number >= 0 [m]"),
        ("width: 0.15", "width: -0.15", "steps[0].width", "-0.15", ">= 0 [m]"),
        ("com_height: 0.65", "com_height: 0.0", "steps[0].com_height", "0.0", "> 0 [m]"),
        ("swing_height: 0.05", "swing_height: -0.05", "steps[0].swing_height", "-0.05", ">= 0 [m]"),
        ("friction: 0.7", "friction: 0.0", "friction", "0.0", "> 0"),
        ("gravity: 9.81", "gravity: -9.81", "gravity", "-9.81", "> 0 [m/s^2]"),
        ("sample_period: 0.001", "sample_period: 0.6", "sample_period", "0.6", "(0, 0.5] [s]"),
        ("output_steps: 4", "output_steps: 0", "output_steps", "0", "from 1 to 10000"),
        (
            "(symmetry: MirrorThenTwoStep)",
            "(symmetry: MirrorThenTwoStep, rtol: 0.0)",
            "solver.rtol",
            "0.0",
            "> 0",
        ),
        (
            "(symmetry: MirrorThenTwoStep)",
            "(symmetry: MirrorThenTwoStep, segments: 0)",
            "solver.segments",
            "0",
            "from 1 to 1000",
        ),
        (
            "(symmetry: MirrorThenTwoStep)",
            "(symmetry: MirrorThenTwoStep, max_iterations: 0)",
            "solver.max_iterations",
            "0",
            ">= 1",
        ),
        ("zmp: Fixed(0.0, 0.0)", "zmp: Fixed(0.0, inf)", "steps[0].zmp.1", "inf", "a finite number [m]"),
        ("Constant(1.7)", "Constant(NaN)", "steps[0].upper_body[0].1.0", "NaN", "finite angles [rad]"),
    ] {
        let (m, e) = case1_error(from, to);
        let key = field.rsplit('.').next().unwrap();
        let needle = if key.chars().all(|c| c.is_ascii_digit()) { value } else { key };
        let (l, c) = position_in(from, to, &to[to.find(needle).unwrap_or(0)..]);
        assert!(matches!(e, SpecError::Field { .. }), "{m}");
        assert_contains(
            &m,
            &[&format!("specs/case.ron:{l}:{c}: "), &format!("`{field}` = {value}"), accepted],
        );
    }

    // A landing velocity must point down (Case II).
    let text = shipped("romeo_case2.ron").replacen("landing_velocity: -0.2", "landing_velocity: 0.2", 1);
    let (m, _) = error_of(&text);
    assert_contains(
        &m,
        &["`steps[0].landing_velocity` = 0.2: must be <= 0", "accepted: a finite number <= 0 [m/s]"],
    );

    // Combinations: Com needs Polynomial, Lip needs Time, two steps need a two-step search.
    let (m, _) = case1_error("phase: Time", "phase: Com");
    let (l, c) = position_in("phase: Time", "phase: Com", "swing: Cycloid");
    assert_eq!(
        m,
        format!(
            "specs/case.ron:{l}:{c}: `steps[0].swing` = Cycloid: a cycloid is a law of time; with `phase: Com` the trajectories are polynomials of the CoM x; accepted: `swing: Polynomial` with `phase: Com`, or `phase: Time`"
        )
    );
    let text = shipped("romeo_case2.ron").replacen("model: Essential", "model: Lip", 1);
    let (m, _) = error_of(&text);
    assert_contains(
        &m,
        &[
            "`phase` = Com: the 3D LIP generates the CoM against time",
            "accepted: `phase: Time` with `model: Lip`",
        ],
    );
    let text = shipped("romeo_case3.ron").replacen("symmetry: TwoStep", "symmetry: Mirror", 1);
    let (m, _) = error_of(&text);
    assert_contains(&m, &["`solver.symmetry` = Mirror", "accepted: `TwoStep` or `MirrorThenTwoStep`"]);
    let text = shipped("romeo_case3.ron").replacen(
        "steps: [",
        "steps: [(length: 0.1, width: 0.1, duration: 0.5, com_height: 0.6, swing_height: 0.0),",
        1,
    );
    let (m, _) = error_of(&text);
    assert_contains(
        &m,
        &["`steps` = 3 steps: a gait has 1 or 2 distinct steps", "accepted: a list of 1 step"],
    );

    // The foot-yaw check: S2 lifts off as S1 landed.
    let text = shipped("romeo_case3.ron").replacen(
        "foot_yaw_start: -0.17453292519943295",
        "foot_yaw_start: 0.17453292519943295",
        1,
    );
    let (m, _) = error_of(&text);
    assert_contains(
        &m,
        &[
            "`steps[1].foot_yaw_start` = 0.17453292519943295",
            "accepted: `None` or -0.17453292519943295 (steps[0].foot_yaw_end)",
        ],
    );

    // A defaulted field is placed at its parent and said to be the default.
    let text = shipped("romeo_case1.ron")
        .replacen("    sample_period: 0.001,         // [s]\n", "", 1)
        .replacen("duration: 0.5", "duration: 0.0005", 1);
    let (m, _) = error_of(&text);
    assert_contains(
        &m,
        &[
            "`sample_period` = 0.001 (default): longer than the shortest step (0.0005 s)",
            "accepted: a finite number in (0, 0.0005] [s]",
        ],
    );
}

#[test]
fn sole_polygon_must_be_convex_counter_clockwise_around_the_origin() {
    let with = |poly: &str| {
        let to = format!("output_steps: 4,\n    sole_polygon: {poly},");
        case1_error("output_steps: 4,", &to).0
    };
    assert_contains(
        &with("[(0.1, 0.0), (0.0, 0.1)]"),
        &[
            "`sole_polygon` = [(0.1, 0.0), (0.0, 0.1)]: 2 vertices do not make a polygon",
            "accepted: a list of at least 3 (x, y) vertices",
        ],
    );
    assert_contains(
        &with("[(0.1, 0.1), (0.1, -0.1), (-0.1, -0.1), (-0.1, 0.1)]"),
        &["run clockwise", "counter-clockwise"],
    );
    assert_contains(
        &with("[(0.1, -0.1), (0.1, 0.1), (0.0, 0.0), (-0.1, 0.1), (-0.1, -0.1)]"),
        &["`sole_polygon[2]` = (0.0, 0.0): the polygon is not strictly convex at this vertex"],
    );
    assert_contains(
        &with("[(0.1, 0.1), (0.2, 0.1), (0.2, 0.2)]"),
        &["the origin (the sole frame's origin) is not inside the polygon"],
    );
    assert_contains(
        &with("[(0.1, 0.0), (NaN, 0.1), (-0.1, -0.1)]"),
        &["`sole_polygon[1].0` = NaN: not a finite number"],
    );
}

#[test]
fn unknown_names_list_the_valid_ones() {
    let (m, e) = case1_error("Frame(\"l_sole\")", "Frame(\"l_foot\")");
    let (l, c) = position_in("Frame(\"l_sole\")", "Frame(\"l_foot\")", "left:");
    assert!(matches!(e, SpecError::UnknownName { kind: NameKind::Link, .. }));
    assert_contains(
        &m,
        &[
            &format!(
                "specs/case.ron:{l}:{c}: `soles.left` = \"l_foot\": the robot has no link named `l_foot`; accepted: one of its links: "
            ),
            "l_sole, ",
            "r_sole, ",
            "body, ",
        ],
    );

    let (m, _) = case1_error("pelvis: \"body\"", "pelvis: \"bodi\"");
    assert_contains(
        &m,
        &[
            "`pelvis` = \"bodi\": the robot has no link named `bodi` (did you mean `body`?)",
            "one of its links: ",
        ],
    );

    let (m, _) = case1_error("Frame(\"r_sole\")", "Offset(link: \"r_ankel\", xyz: (0.0, 0.0, -0.07))");
    assert_contains(&m, &["`soles.right.link` = \"r_ankel\"", "(did you mean `r_ankle`?)"]);

    let (m, e) = case1_error("\"RElbowYaw\"", "\"RElbowYow\"");
    let (l, c) = position_in("\"RElbowYaw\"", "\"RElbowYow\"", "(\"RElbowYow\"");
    assert!(matches!(e, SpecError::UnknownName { kind: NameKind::Joint, .. }));
    assert_contains(
        &m,
        &[
            &format!(
                "specs/case.ron:{l}:{c}: `steps[0].upper_body[2]` = \"RElbowYow\": the robot has no joint named `RElbowYow` (did you mean `RElbowYaw`?); accepted: one of its moving joints off the legs: NeckYaw, "
            ),
            "TrunkYaw",
            "RWristPitch",
        ],
    );
    assert!(!m.contains("LKneePitch"), "{m}");

    // A leg joint says which leg.
    let (m, _) = case1_error("\"RElbowYaw\"", "\"LKneePitch\"");
    assert_contains(
        &m,
        &[
            "`steps[0].upper_body[2]` = \"LKneePitch\": a leg joint (on the chain from the pelvis `body` to the left sole `l_sole`)",
            "accepted: a moving joint off the legs: NeckYaw",
        ],
    );
    let (m, _) = case1_error("\"RElbowYaw\"", "\"gaze_joint\"");
    assert_contains(&m, &["\"gaze_joint\": a fixed joint has no angle to set"]);
    let (m, _) = case1_error("\"RElbowYaw\"", "\"RShoulderPitch\"");
    assert_contains(
        &m,
        &[
            "`steps[0].upper_body[2]` = \"RShoulderPitch\": given twice in this step (also at steps[0].upper_body[0])",
            "accepted: each joint at most once per step",
        ],
    );

    let (m, _) =
        case1_error("output_steps: 4,", "output_steps: 4,\n    mirror_pairs: [(\"LHipYaw\", \"RHipYew\")],");
    assert_contains(
        &m,
        &[
            "`mirror_pairs[0].1` = \"RHipYew\": the robot has no joint named `RHipYew` (did you mean `RHipYaw`?); accepted: one of its joints: ",
            "LKneePitch",
        ],
    );
}

#[test]
fn io_and_robot_failures_name_the_files() {
    let missing = specs_dir().join("no_such_spec.ron");
    let e = load_spec(&missing).unwrap_err();
    assert!(matches!(e, SpecError::Io { .. }));
    assert_eq!(e.exit_code(), 2);
    assert_contains(
        &e.to_string(),
        &["cannot read the spec file: ", "no_such_spec.ron", "accepted: a readable regular UTF-8 RON file"],
    );

    let (m, e) = case1_error("robot: Romeo", "robot: Urdf(\"robots/missing.urdf\")");
    let (l, c) = position_in("robot: Romeo", "robot: Urdf(\"robots/missing.urdf\")", "robot:");
    assert!(matches!(e, SpecError::Robot { .. }));
    assert_contains(
        &m,
        &[
            &format!(
                "specs/case.ron:{l}:{c}: `robot` = Urdf(\"robots/missing.urdf\"): cannot load the robot from specs/robots/missing.urdf: "
            ),
            "accepted: `Romeo` or `Urdf(\"path\")`",
        ],
    );

    // A URDF next to the spec is found relative to the spec's folder.
    let dir = scratch_dir("egait-spec-errors", "urdf-next-to-spec");
    std::fs::write(dir.join("robot.urdf"), egait_rbd::robots::ROMEO_URDF).unwrap();
    std::fs::write(dir.join("bad.urdf"), "<robot name='x'><link name='a'/><joint name='j' type='floating'><parent link='a'/><child link='b'/></joint><link name='b'/></robot>").unwrap();
    let spec = shipped("romeo_case1.ron").replacen("robot: Romeo", "robot: Urdf(\"robot.urdf\")", 1);
    std::fs::write(dir.join("mine.ron"), &spec).unwrap();
    let (loaded, robot, _) = load_spec(&dir.join("mine.ron")).unwrap();
    assert_eq!((loaded.name.as_deref(), robot.name.as_str()), (Some("mine"), "romeo"));
    std::fs::write(dir.join("bad.ron"), spec.replace("robot.urdf", "bad.urdf")).unwrap();
    let m = load_spec(&dir.join("bad.ron")).unwrap_err().to_string();
    assert_contains(&m, &["bad.ron:", "`robot` = Urdf(\"bad.urdf\")", "bad.urdf", "has type `floating`"]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn warnings_are_placed_on_their_fields() {
    let text = shipped("romeo_case1.ron").replacen("impact: false", "impact: true", 1);
    let (_, _, warnings) = load_spec_str(&text, "specs/case.ron").unwrap();
    assert_eq!(warnings.len(), 1);
    let (l, c) = position_in("impact: false", "impact: true", "impact: true");
    assert_eq!(
        warnings[0].to_string(),
        format!(
            "specs/case.ron:{l}:{c}: warning: `impact`: `impact: true` with `steps[0].swing: Cycloid`: the cycloid lands the swing foot with zero velocity, so the impact changes nothing; use `swing: Polynomial` with a negative `landing_velocity` for an impact"
        )
    );
    let text = shipped("romeo_case1.ron").replacen("Constant(0.2)", "Constant(0.9)", 1);
    let (_, _, warnings) = load_spec_str(&text, "specs/case.ron").unwrap();
    assert_contains(
        &warnings[0].to_string(),
        &[
            "`steps[0].upper_body[1]`",
            "target 0.9 rad of `RShoulderYaw` is outside its URDF limits [-1.14032, 0.430472]",
        ],
    );
    let text = shipped("romeo_case1.ron").replacen("sample_period: 0.001", "sample_period: 0.0003", 1);
    let (_, _, warnings) = load_spec_str(&text, "specs/case.ron").unwrap();
    assert_contains(
        &warnings[0].to_string(),
        &["`steps[0].duration`", "not a whole number of sample periods"],
    );
}

#[test]
fn minimal_spec_takes_the_defaults() {
    let text = "(steps: [(length: 0.3, width: 0.15, duration: 0.5, com_height: 0.65, swing_height: 0.05, foot_yaw_start: 0.0)])";
    let (spec, _, warnings) = load_spec_str(text, "dir/minimal.ron").unwrap();
    assert!(warnings.is_empty());
    assert_eq!(spec.name.as_deref(), Some("minimal"));
    assert_eq!(spec.pelvis, "body");
    assert_eq!(spec.soles, Soles::default());
    assert_eq!((spec.friction, spec.gravity, spec.sample_period, spec.output_steps), (0.7, 9.81, 1e-3, 4));
    assert_eq!(spec.solver, SolverOptions::default());
    assert_eq!(spec.steps[0].foot_yaw_start, Some(0.0));
    let text = text
        .replace("foot_yaw_start: 0.0", "foot_yaw_start: Some(0.0)")
        .replace("(steps", "(name: \"walk\", steps");
    let (spec, _, _) = load_spec_str(&text, "dir/minimal.ron").unwrap();
    assert_eq!(spec.name.as_deref(), Some("walk"));
}
