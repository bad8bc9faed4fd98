//! The checks `egait check` and `egait run` make before any solve: the robot's structure as
//! the spec sets it up, what the run will cost, and what cannot succeed. Every refusal names
//! the file, line and column of the field that causes it, the field, its value and the
//! threshold or what is accepted.

mod common;

use common::position;
use egait_gait::spec::*;
use egait_test_support::files::{scratch_dir, specs_dir};
use std::path::{Path, PathBuf};

fn shipped(name: &str) -> String {
    std::fs::read_to_string(specs_dir().join(name)).expect("shipped spec")
}

/// `text` with the first `from` replaced by `to`; fails if `from` is not there.
fn edit(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "{from:?} not in the spec");
    text.replacen(from, to, 1)
}

/// Loads `text` as `specs/case.ron`, expects an error; returns its message and the error.
fn refused(text: &str) -> (String, SpecError) {
    match load_spec_str(text, "specs/case.ron") {
        Ok(_) => panic!("expected a refusal for:\n{text}"),
        Err(e) => {
            assert_eq!(e.exit_code(), 2);
            (e.to_string(), e)
        }
    }
}

/// Asserts the message starts at `needle`'s position in `text` and contains every part.
fn assert_at(message: &str, text: &str, needle: &str, parts: &[&str]) {
    let (l, c) = position(text, needle);
    assert!(
        message.starts_with(&format!("specs/case.ron:{l}:{c}: ")),
        "not at {l}:{c} ({needle:?}):\n{message}"
    );
    for p in parts {
        assert!(message.contains(p), "{p:?} missing from:\n{message}");
    }
}

fn scratch(tag: &str) -> PathBuf {
    scratch_dir("egait-robot-checks", tag)
}

/// A device and a FIFO are refused at once, with the path and what it is (a read of either
/// would never end).
#[cfg(unix)]
#[test]
fn devices_and_fifos_are_refused_without_reading() {
    let e = load_spec(Path::new("/dev/urandom")).unwrap_err();
    assert!(matches!(e, SpecError::Io { .. }));
    assert_eq!(e.exit_code(), 2);
    let m = e.to_string();
    assert!(m.contains("/dev/urandom") && m.contains("is a device, not a regular file"), "{m}");
    assert!(m.contains("at most 1024 KiB"), "{m}");

    let dir = scratch("fifo");
    let fifo = dir.join("spec.ron");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if made.is_ok_and(|s| s.success()) {
        let e = load_spec(&fifo).unwrap_err();
        assert!(e.to_string().contains("a FIFO"), "{e}");
    }
    // A spec over the cap is refused with its size.
    let big = dir.join("big.ron");
    std::fs::write(&big, vec![b' '; (MAX_SPEC_BYTES + 1) as usize]).unwrap();
    let m = load_spec(&big).unwrap_err().to_string();
    assert!(m.contains(&format!("{} bytes", MAX_SPEC_BYTES + 1)), "{m}");
    std::fs::remove_dir_all(&dir).ok();
}

/// `output_steps: 10000` and `sample_period: 1e-6` are refused with the sample count, the
/// memory and CSV size, the cap and what to change, on the field that makes them many.
#[test]
fn runs_too_large_for_memory_are_refused_with_their_cost() {
    let text = edit(&shipped("romeo_case1.ron"), "output_steps: 4", "output_steps: 10000");
    let (m, _) = refused(&text);
    assert_at(
        &m,
        &text,
        "output_steps: 10000",
        &[
            "`output_steps` = 10000: 10000 output steps at 0.001 s make 5010000 samples, about 11.8 GB of memory and a 16.2 GB trajectory.csv; a run holds at most 200000 samples on this robot",
            "accepted: output_steps <= 399 at sample_period 0.001 s, or sample_period >= 0.02632 s for 10000 output steps",
        ],
    );
    let text = edit(&shipped("romeo_case1.ron"), "sample_period: 0.001", "sample_period: 1e-6");
    let (m, _) = refused(&text);
    assert_at(
        &m,
        &text,
        "sample_period: 1e-6",
        &["`sample_period` = 1e-6: 4 output steps at 1e-6 s make 2000004 samples", "at most 200000 samples"],
    );
    // The estimate itself: 501 samples a step, 38 + 4 * 31 CSV columns on ROMEO.
    let (spec, _, _) = load_spec_str(&shipped("romeo_case3.ron"), "case3.ron").unwrap();
    let e = output_estimate(&spec, 31, 32);
    assert_eq!((e.samples, e.csv_columns, e.max_samples), (12 * 501, 162, MAX_SAMPLES));
    // About 2.2 KB a sample, as measured on a run (peak RSS against the sample count).
    let per_sample = e.memory_bytes / e.samples as f64;
    assert!((1800.0..2600.0).contains(&per_sample), "{per_sample} bytes a sample");
}

/// A fixed ZMP just outside the sole, or a path that leaves it, is refused with the polygon
/// and the margin; a margin that leaves no room is refused too.
#[test]
fn a_zmp_outside_the_sole_is_refused_with_the_polygon_and_margin() {
    let text = edit(&shipped("romeo_case1.ron"), "zmp: Fixed(0.0, 0.0)", "zmp: Fixed(0.14, 0.0)");
    let (m, _) = refused(&text);
    assert_at(
        &m,
        &text,
        "zmp: Fixed(0.14",
        &[
            "`steps[0].zmp` = Fixed(0.14, 0.0): the desired ZMP is at (0.1400, 0.0000) m, 0.0100 m outside the stance sole's polygon",
            "[(-0.04, -0.0337), (0.13, -0.0337), (0.13, 0.0337), (-0.04, 0.0337)], zmp_margin 0.0 m",
            "accepted: a ZMP inside that polygon at least zmp_margin from its edges (within x in [-0.0400, 0.1300], y in [-0.0337, 0.0337] m",
        ],
    );
    // Inside the polygon but closer to the edge than the margin: with `fail_on.zmp_outside`
    // (the run would fail on it) it is refused ...
    let text = edit(&text, "zmp: Fixed(0.14, 0.0)", "zmp: Fixed(0.11, 0.0)");
    let text = edit(&text, "output_steps: 4,", "output_steps: 4,\n    zmp_margin: 0.03,");
    let failing = edit(&text, "output_steps: 4,", "output_steps: 4,\n    fail_on: (zmp_outside: true),");
    let (m, _) = refused(&failing);
    assert_at(
        &m,
        &failing,
        "zmp: Fixed(0.11",
        &[
            "only 0.0200 m inside",
            "zmp_margin 0.03 m",
            "`fail_on.zmp_outside` is set",
            "x in [-0.0100, 0.1000]",
        ],
    );
    // ... and without it (the default) the margin is a report threshold: a warning on the
    // field, and the spec loads.
    let (_, _, warnings) = load_spec_str(&text, "specs/case.ron").expect("a ZMP inside the sole loads");
    let w: Vec<String> = warnings.iter().map(ToString::to_string).collect();
    let (l, c) = position(&text, "zmp: Fixed(0.11");
    assert!(
        w.iter().any(|w| w.starts_with(&format!("specs/case.ron:{l}:{c}: warning: `steps[0].zmp`: "))
            && w.contains("only 0.0200 m inside")
            && w.contains("zmp_margin 0.03 m")
            && w.contains("fail_on: (zmp_outside: true)")),
        "{w:?}"
    );
    // Outside the polygon itself it is refused even with the flag off and no margin.
    let outside = edit(&text, "zmp: Fixed(0.11, 0.0)", "zmp: Fixed(0.131, 0.0)");
    let (m, _) = refused(&outside);
    assert_at(&m, &outside, "zmp: Fixed(0.131", &["0.0010 m outside", "so the foot would tip"]);
    // The printed Case III path leaves the sole at its end, behind the heel.
    let text = shipped("romeo_case3_printed.ron");
    let (m, _) = refused(&text);
    assert_at(
        &m,
        &text,
        "zmp: Path(x: (-0.02",
        &[
            "`steps[0].zmp` = Path(x: (-0.02, -0.1), y: (0.01, 0.0, 0.01))",
            "at 100% of the step is at (-0.1000, 0.0100) m, 0.0600 m outside",
        ],
    );
}

/// A CoM height at or above the straight-leg CoM height (0.704 m on ROMEO) is refused with
/// the threshold; so is a CoM bump that reaches it at mid-step.
#[test]
fn a_com_height_beyond_straight_legs_is_refused_with_the_threshold() {
    let text = edit(&shipped("romeo_case1.ron"), "com_height: 0.65", "com_height: 0.9");
    let (m, _) = refused(&text);
    assert_at(
        &m,
        &text,
        "com_height: 0.9",
        &[
            "`steps[0].com_height` = 0.9: com_height 0.9 m is at or above 0.704 m, the CoM height with straight legs",
            "accepted: a com_height below 0.704 m",
        ],
    );
    let text = edit(&shipped("romeo_case2.ron"), "com_bump: 0.05", "com_bump: 0.06");
    let (m, _) = refused(&text);
    assert_at(
        &m,
        &text,
        "com_bump: 0.06",
        &[
            "`steps[0].com_bump` = 0.06: com_height + com_bump = 0.710 m at mid-step is at or above 0.704 m",
            "accepted: a com_bump below 0.05",
        ],
    );
    // A cycloid ignores the bump (with a warning), so it cannot be refused for it.
    let text = edit(&shipped("romeo_case1.ron"), "swing: Cycloid,", "swing: Cycloid, com_bump: 0.2,");
    let (_, _, warnings) = load_spec_str(&text, "specs/case.ron").unwrap();
    assert!(warnings.iter().any(|w| w.field == "steps[0].com_bump"), "{warnings:?}");
}

/// A step the legs cannot span even straight is refused with the reach.
#[test]
fn a_step_beyond_the_legs_reach_is_refused() {
    let text = edit(&shipped("romeo_case1.ron"), "length: 0.3", "length: 2.5");
    let (m, _) = refused(&text);
    assert_at(
        &m,
        &text,
        "length: 2.5",
        &[
            "`steps[0].length` = 2.5: the swing sole would land 2.504 m from the stance sole",
            "the legs span at most",
        ],
    );
    let (spec, urdf, _) = load_spec_str(&shipped("romeo_case1.ron"), "c.ron").unwrap();
    let (_, facts) = robot_facts(&spec, &urdf).unwrap();
    assert!((0.8..2.0).contains(&facts.sole_reach), "{}", facts.sole_reach);
    assert!((facts.left_sole_in_right[1] - 0.192).abs() < 2e-3, "{:?}", facts.left_sole_in_right);
}

/// A pelvis off the chain between the soles, soles on the knees, swapped soles and bad
/// mirror pairs are each refused on their field, before any solve.
#[test]
fn structural_errors_point_at_their_fields() {
    let case1 = shipped("romeo_case1.ron");
    let text = edit(&case1, "pelvis: \"body\"", "pelvis: \"HeadPitchLink\"");
    let (m, _) = refused(&text);
    assert_at(
        &m,
        &text,
        "pelvis:",
        &[
            "`pelvis` = \"HeadPitchLink\": the pelvis is not on the chain between the soles (from `l_sole` to `r_sole`: l_sole, ",
            "accepted: a link on that chain between the hips, usually the one where the legs meet: \"body\"",
        ],
    );

    let text = edit(&case1, "left: Frame(\"l_sole\")", "left: Frame(\"LKneePitchLink\")");
    let (m, _) = refused(&text);
    assert_at(
        &m,
        &text,
        "left: Frame",
        &[
            "`soles.left` = \"LKneePitchLink\": from the pelvis `body`, the left leg has 4 moving joints (LHipYaw, LHipRoll, LHipPitch, LKneePitch) and the right leg 6",
            "the gait needs 6 per leg",
            "is this sole on the left foot?",
            "accepted: a link of that foot, below its ankle joints, e.g. one of: LAnklePitchLink, l_ankle, l_sole",
        ],
    );
    let text = edit(
        &case1,
        "(left: Frame(\"l_sole\"), right: Frame(\"r_sole\"))",
        "(left: Frame(\"LKneePitchLink\"), right: Frame(\"RKneePitchLink\"))",
    );
    let (m, _) = refused(&text);
    assert_at(
        &m,
        &text,
        "soles:",
        &["`soles` = (\"LKneePitchLink\", \"RKneePitchLink\")", "the left leg has 4 moving joints"],
    );

    let text = edit(
        &case1,
        "(left: Frame(\"l_sole\"), right: Frame(\"r_sole\"))",
        "(left: Frame(\"r_sole\"), right: Frame(\"l_sole\"))",
    );
    let (m, _) = refused(&text);
    assert_at(
        &m,
        &text,
        "soles:",
        &[
            "`soles` = (\"r_sole\", \"l_sole\"): at the zero pose the left sole `r_sole` is at (",
            "-0.1920, ",
            "m in the right sole's frame `l_sole`, not at +y: the soles are swapped",
        ],
    );

    // An axis that does not mirror, a joint given two twins, a leg mapped off the other leg.
    for (pairs, at, parts) in [
        (
            "[(\"LHipYaw\", \"RHipRoll\")]",
            "(\"LHipYaw\"",
            vec![
                "`mirror_pairs[0]` = (\"LHipYaw\", \"RHipRoll\"): joint `",
                "accepted: a pair of joints that mirror each other",
            ],
        ),
        (
            "[(\"LHipPitch\", \"RKneePitch\")]",
            "(\"LHipPitch\"",
            vec![
                "`mirror_pairs[0]` = (\"LHipPitch\", \"RKneePitch\"): the mirror E pairs `LKneePitch` with `RKneePitch` but `RKneePitch` with `LHipPitch`: each joint must have one twin",
                "accepted: pairs that map each leg onto the other, joint by joint from the pelvis: (\"LHipYaw\", \"RHipYaw\"), ",
            ],
        ),
    ] {
        let text = edit(&case1, "output_steps: 4,", &format!("output_steps: 4,\n    mirror_pairs: {pairs},"));
        let (m, _) = refused(&text);
        assert_at(&m, &text, at, &parts);
    }
}

/// `robot: Urdf(...)` without `pelvis` or `soles` is refused: the defaults are ROMEO's. The
/// message names the field, the candidates and `egait init`.
#[test]
fn a_urdf_robot_must_name_its_pelvis_and_soles() {
    let dir = scratch("urdf");
    std::fs::write(dir.join("robot.urdf"), egait_rbd::robots::ROMEO_URDF).unwrap();
    let full = edit(&shipped("romeo_case1.ron"), "robot: Romeo", "robot: Urdf(\"robot.urdf\")");
    let load = |text: &str| {
        std::fs::write(dir.join("mine.ron"), text).unwrap();
        load_spec(&dir.join("mine.ron"))
    };
    assert!(load(&full).is_ok(), "pelvis and soles given: loads");
    let no_pelvis = edit(&full, "    pelvis: \"body\",", "");
    let m = load(&no_pelvis).unwrap_err().to_string();
    let (l, c) = position(&no_pelvis, "robot:");
    assert!(m.contains(&format!("mine.ron:{l}:{c}: `pelvis` = not given: the default \"body\" is ROMEO's and applies only to `robot: Romeo`; this robot is Urdf(\"robot.urdf\")")), "{m}");
    assert!(
        m.contains(
            "candidates: \"base_link\" (the URDF root link); `egait init robot.urdf` writes a starter spec"
        ),
        "{m}"
    );
    let no_soles = edit(&full, "    soles: (left: Frame(\"l_sole\"), right: Frame(\"r_sole\")),", "");
    let m = load(&no_soles).unwrap_err().to_string();
    assert!(
        m.contains(
            "`soles` = not given: the default (left: Frame(\"l_sole\"), right: Frame(\"r_sole\")) is ROMEO's"
        ),
        "{m}"
    );
    assert!(m.contains("links named like a foot: LAnklePitchLink, l_ankle, l_sole, RAnklePitchLink, r_ankle, r_sole; `egait init robot.urdf`"), "{m}");
    // ROMEO keeps its defaults.
    let romeo = edit(
        &edit(&shipped("romeo_case1.ron"), "    pelvis: \"body\",", ""),
        "    soles: (left: Frame(\"l_sole\"), right: Frame(\"r_sole\")),",
        "",
    );
    assert!(load_spec_str(&romeo, "specs/case.ron").is_ok());
    std::fs::remove_dir_all(&dir).ok();
}

/// A joint that stays at 0 (no `upper_body` target) but whose limits exclude 0 is a warning
/// naming it and its limits (iCub's elbows: [0.096, 1.85]); a target for it silences it.
#[test]
fn joints_left_at_zero_outside_their_limits_are_named() {
    let urdf = egait_rbd::robots::ROMEO_URDF;
    let at = urdf.find("joint name=\"NeckYaw\"").unwrap();
    let limit = at + urdf[at..].find("lower=\"-1.5708\" upper=\"1.5708\"").unwrap();
    let changed = format!("{}lower=\"0.096\" upper=\"1.85\"{}", &urdf[..limit], &urdf[limit + 30..]);
    let dir = scratch("limits");
    std::fs::write(dir.join("robot.urdf"), changed).unwrap();
    let text = edit(&shipped("romeo_case1.ron"), "robot: Romeo", "robot: Urdf(\"robot.urdf\")");
    std::fs::write(dir.join("mine.ron"), &text).unwrap();
    let (_, _, warnings) = load_spec(&dir.join("mine.ron")).unwrap();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    let w = warnings[0].to_string();
    let (l, c) = position(&text, "upper_body:");
    assert!(w.contains(&format!("mine.ron:{l}:{c}: warning: `steps[0].upper_body`: the joints it does not list stay at 0, outside their URDF limits: NeckYaw [0.096, 1.85]")), "{w}");
    let text = edit(&text, "upper_body: [", "upper_body: [(\"NeckYaw\", Constant(0.5)), ");
    std::fs::write(dir.join("mine.ron"), &text).unwrap();
    let (_, _, warnings) = load_spec(&dir.join("mine.ron")).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    std::fs::remove_dir_all(&dir).ok();
}

/// A pelvis link welded by fixed joints to the body that carries the hips is that body for
/// the solver: ROMEO's root `base_link` (fixed above `body`, off the URDF path between the
/// soles) and a heavy `battery` fixed below `body` are accepted as the pelvis, and Case I
/// solves to the same x-* as with `pelvis: "body"`.
#[test]
fn a_pelvis_welded_to_the_hip_body_is_accepted_and_walks_the_same() {
    let dir = scratch("welded");
    let battery = r#"<link name="battery"><inertial><mass value="50"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="battery_joint" type="fixed"><parent link="body"/><child link="battery"/><origin xyz="0 0 -0.1"/></joint>
  <link name="base_link"/>"#;
    let urdf = edit(egait_rbd::robots::ROMEO_URDF, r#"<link name="base_link"/>"#, battery);
    std::fs::write(dir.join("robot.urdf"), urdf).unwrap();
    // One output step: x-* comes from the periodic search, not from the output length.
    let base = edit(
        &edit(&shipped("romeo_case1.ron"), "robot: Romeo", "robot: Urdf(\"robot.urdf\")"),
        "output_steps: 4",
        "output_steps: 1",
    );
    let x_star = |pelvis: &str| {
        let text = edit(&base, "pelvis: \"body\"", &format!("pelvis: {pelvis:?}"));
        std::fs::write(dir.join("mine.ron"), &text).unwrap();
        let (spec, urdf, _) =
            load_spec(&dir.join("mine.ron")).unwrap_or_else(|e| panic!("pelvis {pelvis}: {e}"));
        let problem = spec.to_problem(&urdf).unwrap_or_else(|e| panic!("pelvis {pelvis}: {e}"));
        let r = egait_gait::run::generate(&problem).unwrap_or_else(|e| panic!("pelvis {pelvis}: {e}"));
        assert!(r.periodic.as_ref().unwrap().converged, "pelvis {pelvis}");
        r.periodic.as_ref().unwrap().end_state.to_array()
    };
    let body = x_star("body");
    for pelvis in ["base_link", "battery"] {
        let other = x_star(pelvis);
        for (a, b) in body.iter().zip(&other) {
            assert!((a - b).abs() < 1e-9, "pelvis {pelvis}: x-* {other:?} against {body:?}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}
