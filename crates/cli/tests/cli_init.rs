//! A new robot in two commands: `egait init URDF -o spec.ron`, then `egait run spec.ron`
//! converges with the ZMP exactly in place, on humanoids the project does not special-case;
//! `egait model URDF` prints what a spec needs; `init` never overwrites by accident.

use egait_test_support::files::{scratch_dir, test_robot as robot};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn egait(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_egait")).args(args).current_dir(cwd).output().expect("egait runs")
}

fn scratch(name: &str) -> PathBuf {
    scratch_dir("egait-cli-init", name)
}

fn num(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("{key} is a number: {v}"))
}

/// `egait init` into a fresh folder, then `egait run` on a cheaper copy of what it wrote
/// (2 output steps sampled at 10 ms instead of 4 at 1 ms: the same gait, the same solve);
/// returns the spec text, the summary and the trajectory CSV.
fn init_and_run(name: &str, urdf: &str) -> (String, Value, String) {
    let dir = scratch(name);
    let out = egait(&["init", robot(urdf).to_str().unwrap(), "-o", "spec.ron"], &dir);
    assert!(out.status.success(), "{name}: init: {}", String::from_utf8_lossy(&out.stderr));
    let spec = std::fs::read_to_string(dir.join("spec.ron")).unwrap();
    for (from, _) in CHEAPER {
        assert!(spec.contains(from), "{name}: the spec has `{from}`");
    }
    let cheap = CHEAPER.iter().fold(spec.clone(), |s, (from, to)| s.replace(from, to));
    std::fs::write(dir.join("cheap.ron"), cheap).unwrap();
    let out = egait(&["run", "cheap.ron", "--out", "out", "--quiet"], &dir);
    assert!(out.status.success(), "{name}: run: {}\n{spec}", String::from_utf8_lossy(&out.stderr));
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/summary.json")).unwrap()).unwrap();
    let csv = std::fs::read_to_string(dir.join("out/trajectory.csv")).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    (spec, summary, csv)
}

/// The largest |value| of a CSV column.
fn column_max_abs(csv: &str, column: &str) -> f64 {
    let mut lines = csv.lines();
    let k = lines.next().unwrap().split(',').position(|c| c == column).unwrap_or_else(|| panic!("{column}"));
    lines.map(|l| l.split(',').nth(k).unwrap().parse::<f64>().unwrap().abs()).fold(0.0, f64::max)
}

const CHEAPER: [(&str, &str); 2] =
    [("output_steps: 4,", "output_steps: 2,"), ("sample_period: 0.001,", "sample_period: 0.01,")];

/// What every starter gait must give: a converged periodic orbit, the ZMP exactly where the
/// spec asks on the complete model, inside the sole, the feet on the ground.
fn check_converged(name: &str, s: &Value) {
    let p = &s["periodic"];
    assert_eq!(p["converged"], Value::Bool(true), "{name}: {s}");
    assert!(num(p, "residual") <= 1e-10, "{name}: residual {}", p["residual"]);
    assert!(num(s, "zmp_max_error") < 1e-8, "{name}: zmp error {}", s["zmp_max_error"]);
    assert!(num(s, "zmp_min_margin") > 0.0, "{name}: the ZMP stays inside the sole: {}", s["zmp_min_margin"]);
    assert!(num(s, "fz_min") > 0.0, "{name}: the stance foot stays on the ground");
    assert!(num(s, "friction_ratio_max") < 0.7, "{name}: no slipping at mu = 0.7");
}

#[test]
fn talos_starter_gait_converges_on_its_sole_links() {
    // Talos names its soles; its feet are meshes, so the polygon is a stated guess.
    let (spec, s, _) = init_and_run("talos", "talos/talos_reduced.urdf");
    check_converged("talos", &s);
    assert!(spec.contains("pelvis: \"base_link\""), "{spec}");
    assert!(spec.contains("left: Frame(\"left_sole_link\")"), "{spec}");
    assert!(spec.contains("A GUESS, CHECK IT"), "the polygon guess is said: {spec}");
    // 93% of the 0.928 m straight-leg CoM height.
    assert!(spec.contains("com_height: 0.862,"), "{spec}");
    assert!(spec.contains("width: 0.17,"), "{spec}");
}

#[test]
fn g1_starter_gait_converges_on_soles_under_its_contact_spheres() {
    // G1 has no sole frame: the soles are the ankle roll links 35 mm down (the bottom of
    // their contact spheres), the polygon the hull of those spheres.
    let (spec, s, _) = init_and_run("g1", "g1/g1_29dof_rev_1_0.urdf");
    check_converged("g1", &s);
    assert!(spec.contains("left: Offset(link: \"left_ankle_roll_link\", xyz: (0.0, 0.0, -0.035))"), "{spec}");
    assert!(
        spec.contains("sole_polygon: [(-0.05, -0.025), (0.12, -0.03), (0.12, 0.03), (-0.05, 0.025)]"),
        "{spec}"
    );
    assert!(spec.contains("pelvis: \"pelvis\""), "{spec}");
}

#[test]
fn icub_starter_gait_converges_with_its_elbows_held_inside_their_limits() {
    // iCub's root link has x backward (its left sole is at -y of the root frame) and its
    // elbows' range [0.096, 1.85] excludes 0: the left sole is still `l_sole` (at +y of the
    // right one in the sole axes), and the elbows are held at a value inside.
    let (spec, s, csv) = init_and_run("icub", "icub/icub_reduced.urdf");
    check_converged("icub", &s);
    // The pelvis walks as it stands at the zero pose, not turned round (hip yaws near 0,
    // not +-pi).
    for yaw in ["q_l_hip_yaw", "q_r_hip_yaw"] {
        assert!(column_max_abs(&csv, yaw) < 0.5, "{yaw}: {}", column_max_abs(&csv, yaw));
    }
    assert!(spec.contains("left: Frame(\"l_sole\")") && spec.contains("right: Frame(\"r_sole\")"), "{spec}");
    assert!(
        spec.contains("(\"l_elbow\", Constant(0.146))") && spec.contains("(\"r_elbow\", Constant(0.146))"),
        "{spec}"
    );
}

#[test]
fn simple_humanoid_starter_gait_converges_on_guessed_soles() {
    // A fourth humanoid, with placeholder inertias and no collision primitive on its feet:
    // every sole figure is a guess, said so in the spec, and the gait still converges.
    let (spec, s, _) = init_and_run("simple_humanoid", "simple_humanoid/simple_humanoid.urdf");
    check_converged("simple_humanoid", &s);
    assert!(spec.contains("left: Offset(link: \"l_ankle\""), "{spec}");
    assert!(spec.matches("A GUESS, CHECK IT").count() == 2, "sole and polygon guesses are said: {spec}");
}

#[test]
fn a_humanoid_whose_names_tell_nothing_gets_its_mirror_from_geometry() {
    // ROMEO with every side letter and sole name erased (`LHipYaw` -> `AHipYaw`,
    // `RHipYaw` -> `BHipYaw`, `l_sole` -> `foot_a_frame`): no name pairs a joint or says a
    // sole, so the feet are found as the lowest bodies, the soles guessed under the ankles,
    // and the mirror pairs found by geometry are written into the spec; the gait converges.
    let dir = scratch("anonymous");
    let romeo = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/romeo/romeo_small.urdf"),
    )
    .unwrap()
    .replace("\"L", "\"A")
    .replace("\"R", "\"B")
    .replace("l_sole", "foot_a_frame")
    .replace("r_sole", "foot_b_frame");
    std::fs::write(dir.join("anonymous.urdf"), romeo).unwrap();
    let out = egait(&["init", "anonymous.urdf", "-o", "spec.ron"], &dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let spec = std::fs::read_to_string(dir.join("spec.ron")).unwrap();
    assert!(
        spec.contains("(\"AHipRoll\", \"BHipRoll\"),")
            && spec.contains("(\"AShoulderPitch\", \"BShoulderPitch\"),"),
        "{spec}"
    );
    assert!(spec.contains("left: Offset(link: \"l_ankle\""), "{spec}");
    let cheap = CHEAPER.iter().fold(spec.clone(), |s, (from, to)| s.replace(from, to));
    std::fs::write(dir.join("cheap.ron"), cheap).unwrap();
    let out = egait(&["run", "cheap.ron", "--out", "out", "--quiet"], &dir);
    assert!(out.status.success(), "{}\n{spec}", String::from_utf8_lossy(&out.stderr));
    let s: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/summary.json")).unwrap()).unwrap();
    check_converged("anonymous ROMEO", &s);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn model_prints_the_soles_the_straight_leg_com_height_and_the_mirror() {
    // What a user needs to write a spec by hand, on G1 (no sole frame).
    let out = egait(&["model", robot("g1/g1_29dof_rev_1_0.urdf").to_str().unwrap()], &std::env::temp_dir());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("left:  Offset(link: \"left_ankle_roll_link\", xyz: (0.0000, 0.0000, -0.0350))"),
        "{text}"
    );
    assert!(text.contains("CoM height with straight legs: 0.7032 m"), "{text}");
    assert!(text.contains("foot separation: 0.2370 m"), "{text}");
    assert!(text.contains("pelvis -> left_hip_pitch_joint -> left_hip_roll_joint"), "{text}");
    let roll = text.lines().find(|l| l.contains("left_hip_roll_joint ") && l.contains("<->")).expect("pair");
    assert!(roll.contains("right_hip_roll_joint") && roll.trim_end().ends_with("-1"), "{roll}");
    let knee = text.lines().find(|l| l.contains("left_knee_joint ") && l.contains("<->")).expect("pair");
    assert!(knee.trim_end().ends_with("+1"), "{knee}");
}

#[test]
fn init_prints_to_stdout_and_never_overwrites_without_force() {
    let dir = scratch("overwrite");
    let urdf = robot("talos/talos_reduced.urdf");
    let urdf = urdf.to_str().unwrap();
    // Without -o: the spec on stdout, its URDF path absolute (it has no folder yet), and
    // its comment says so; saved anywhere, it loads.
    let out = egait(&["init", urdf], &dir);
    assert!(out.status.success());
    let printed = String::from_utf8(out.stdout).unwrap();
    assert!(
        printed.starts_with("// Starter gait for `talos`")
            && printed.contains(&format!("robot: Urdf({urdf:?})"))
            && printed.contains("// The URDF, an absolute path")
            && !printed.contains("relative to this file's folder."),
        "{printed}"
    );
    assert!(std::fs::read_dir(&dir).unwrap().next().is_none(), "nothing written without -o");
    let elsewhere = scratch("overwrite-printed");
    std::fs::create_dir_all(elsewhere.join("deep/er")).unwrap();
    std::fs::write(elsewhere.join("deep/er/talos.ron"), &printed).unwrap();
    let out = egait(&["check", "deep/er/talos.ron"], &elsewhere);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    std::fs::remove_dir_all(&elsewhere).ok();

    // An existing file is refused (exit 2) and left as it was ...
    std::fs::write(dir.join("mine.ron"), "my own spec").unwrap();
    let out = egait(&["init", urdf, "-o", "mine.ron"], &dir);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--force"));
    assert_eq!(std::fs::read_to_string(dir.join("mine.ron")).unwrap(), "my own spec");
    // ... unless --force, which replaces it whole, leaving no temporary file behind.
    let out = egait(&["init", urdf, "-o", "mine.ron", "--force"], &dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let written = std::fs::read_to_string(dir.join("mine.ron")).unwrap();
    assert!(written.starts_with("// Starter gait for `talos`"), "{written}");
    assert!(written.contains("// The URDF, relative to this file's folder."), "{written}");
    let files: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(files, ["mine.ron"]);

    // A folder is not a spec file; a robot without legs is bad input, with the reason.
    std::fs::create_dir(dir.join("sub")).unwrap();
    let out = egait(&["init", urdf, "-o", "sub"], &dir);
    assert_eq!(out.status.code(), Some(2));
    let arm = dir.join("arm.urdf");
    std::fs::write(
        &arm,
        r#"<robot name="arm"><link name="a"/><link name="b"><inertial><mass value="1"/>
           <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
           <joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 -1"/>
           <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#,
    )
    .unwrap();
    let out = egait(&["init", "arm.urdf", "-o", "arm.ron"], &dir);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("arm.urdf") && err.contains("no pair of feet"), "{err}");
    assert!(!dir.join("arm.ron").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn init_refuses_soles_whose_x_is_not_forward_as_bad_input() {
    // Proves a URDF whose sole frames are yawed by 90 degrees (ROMEO's, x sideways) is
    // refused by `init` as bad input (exit 2) asking for a sole frame with x forward, not
    // an "egait bug" (exit 1) from its own load-back; nothing is written.
    let dir = scratch("yawed");
    let mut urdf = egait_rbd::robots::ROMEO_URDF.to_owned();
    for joint in ["l_sole_joint", "r_sole_joint"] {
        let at = urdf.find(&format!("<joint name=\"{joint}\"")).unwrap();
        let rpy = at + urdf[at..].find("rpy=\"0 0 0\"").unwrap();
        urdf.replace_range(rpy..rpy + 11, "rpy=\"0 0 1.5708\"");
    }
    std::fs::write(dir.join("yawed.urdf"), urdf).unwrap();
    let out = egait(&["init", "yawed.urdf", "-o", "yawed.ron"], &dir);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("yawed.urdf") && err.contains("l_sole") && err.contains("x forward"), "{err}");
    assert!(!err.contains("egait bug"), "{err}");
    assert!(!dir.join("yawed.ron").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_urdf_path_is_relative_to_the_spec_folder() {
    // Written into a sub-folder, the spec still finds its robot: `egait check` loads it.
    let dir = scratch("relative");
    std::fs::create_dir_all(dir.join("a/b")).unwrap();
    std::fs::copy(robot("g1/g1_29dof_rev_1_0.urdf"), dir.join("g1.urdf")).unwrap();
    let out = egait(&["init", "g1.urdf", "-o", "a/b/g1.ron"], &dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let spec = std::fs::read_to_string(dir.join("a/b/g1.ron")).unwrap();
    assert!(spec.contains("robot: Urdf(\"../../g1.urdf\")"), "{spec}");
    let out = egait(&["check", "a/b/g1.ron"], &dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    std::fs::remove_dir_all(&dir).ok();
}
