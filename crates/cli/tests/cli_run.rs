//! `egait run` and `egait check` end to end on every shipped spec: the summary says what the
//! paper's cases should give (a converged orbit, the ZMP exactly in place on the complete
//! model for the essential model, away from it for the LIP), and bad input exits with 2.

use egait_test_support::files::{scratch_dir, specs_dir as specs};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn egait(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_egait")).args(args).current_dir(cwd).output().expect("egait runs")
}

fn scratch(name: &str) -> PathBuf {
    scratch_dir("egait-cli-run", name)
}

/// Runs a shipped spec into a fresh folder; returns the parsed summary and the CSV text.
fn run_spec(name: &str) -> (Value, String) {
    let dir = scratch(name);
    let spec = specs().join(format!("{name}.ron"));
    let out = egait(&["run", spec.to_str().unwrap(), "--out", "result", "--quiet"], &dir);
    assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stdout.is_empty(), "--quiet prints nothing");
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("result/summary.json")).unwrap()).unwrap();
    let csv = std::fs::read_to_string(dir.join("result/trajectory.csv")).unwrap();
    for file in ["top_view.svg", "com_velocity.svg", "ground_forces.svg", "torques.svg", "animation.html"] {
        assert!(dir.join("result").join(file).is_file(), "{name}: {file} written");
    }
    std::fs::remove_dir_all(&dir).ok();
    (summary, csv)
}

fn state(v: &Value) -> [f64; 4] {
    let a = v.as_array().expect("a state is an array");
    [0, 1, 2, 3].map(|i| a[i].as_f64().unwrap())
}

fn num(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("{key} is a number: {v}"))
}

/// Relative distance of our x-* to the paper's, per component.
fn relative(ours: [f64; 4], paper: [f64; 4]) -> f64 {
    ours.iter().zip(paper).map(|(a, b)| ((a - b) / b).abs()).fold(0.0, f64::max)
}

/// Checks shared by every essential-model run.
fn check_essential(name: &str, s: &Value, csv: &str, steps: usize) {
    let p = &s["periodic"];
    assert_eq!(p["converged"], Value::Bool(true), "{name}");
    assert!(num(p, "residual") <= 1e-10, "{name}: residual {}", p["residual"]);
    // The essential model's promise, checked on every sample by an independent RNEA.
    assert!(num(s, "zmp_max_error") < 1e-8, "{name}: zmp error {}", s["zmp_max_error"]);
    assert!(num(s, "fz_min") > 0.0, "{name}: the foot stays on the ground");
    assert!(num(s, "friction_ratio_max") < 0.7, "{name}: no slipping at mu = 0.7");
    assert!(num(s, "zmp_min_margin") > 0.0, "{name}: the ZMP stays inside the sole");
    assert_eq!(s["steps"].as_u64(), Some(steps as u64), "{name}");
    // One row per sample: 501 per 0.5 s step at 1 ms, both ends included.
    let rows = csv.lines().count() - 1;
    assert_eq!(rows, steps * 501, "{name}: CSV rows");
    assert_eq!(s["samples"].as_u64(), Some(rows as u64), "{name}");
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert_eq!(&header[..3], ["t", "step", "stance"]);
    assert_eq!(header.len(), 38 + 4 * 31, "{name}: 38 fixed columns and 4 x 31 joint columns");
    // In single support the stance foot carries the whole ground wrench (its sole frame is
    // Sigma0, so the numbers are those of fx..mz) and the foot in the air nothing.
    let column = |c: &str| header.iter().position(|h| *h == c).unwrap_or_else(|| panic!("{name}: no {c}"));
    let total: Vec<usize> = ["fx", "fy", "fz", "mx", "my", "mz"].iter().map(|c| column(c)).collect();
    let foot = |side: &str| -> Vec<usize> {
        ["fx", "fy", "fz", "mx", "my", "mz"].iter().map(|c| column(&format!("{side}_{c}"))).collect()
    };
    let (left, right) = (foot("left"), foot("right"));
    for row in csv.lines().skip(1) {
        let cells: Vec<&str> = row.split(',').collect();
        let (stance, air) = if cells[2] == "left" { (&left, &right) } else { (&right, &left) };
        for (t, f) in total.iter().zip(stance.iter()) {
            assert_eq!(cells[*t], cells[*f], "{name}: the stance foot carries the total");
        }
        assert!(air.iter().all(|&a| cells[a] == "0"), "{name}: the foot in the air carries nothing: {row}");
    }
}

#[test]
fn case1_reproduces_the_paper_with_the_zmp_exactly_in_place() {
    let (s, csv) = run_spec("romeo_case1");
    check_essential("case 1", &s, &csv, 4);
    let ours = state(&s["periodic"]["end_state"]);
    // The paper's essential x-* (section 6.1.3); our URDF is not the authors' exact model.
    let paper = [0.147532, 0.075440, 0.663698, 0.189616];
    assert!(relative(ours, paper) < 0.01, "x-* {ours:?} vs the paper's {paper:?}");
    // The LIP periodic state matches the paper to all printed digits.
    let lip = state(&s["lip_end_state"]);
    for (a, b) in lip.iter().zip([0.15, 0.075, 0.777764, 0.218303]) {
        assert!((a - b).abs() < 5e-7, "LIP {lip:?}");
    }
    // Constant CoM height: the normal force is the weight.
    assert!((num(&s, "fz_min") - 40.52937 * 9.81).abs() < 1e-6);
}

#[test]
fn the_lip_gait_misplaces_the_zmp_on_the_complete_model() {
    let (s, _) = run_spec("romeo_case1_lip");
    // Fig. 8: the LIP's gait, replayed on ROMEO, moves the ZMP by centimetres.
    assert!(num(&s, "zmp_max_error") > 0.05, "zmp error {}", s["zmp_max_error"]);
    assert_eq!(s["model"], Value::String("lip".into()));
}

#[test]
fn case2_with_impacts_reproduces_the_paper() {
    let (s, csv) = run_spec("romeo_case2");
    check_essential("case 2", &s, &csv, 4);
    let ours = state(&s["periodic"]["end_state"]);
    let paper = [0.151838, 0.075902, 0.679682, 0.190554];
    assert!(relative(ours, paper) < 0.025, "x-* {ours:?} vs the paper's {paper:?}");
    let impacts = s["impacts"].as_array().expect("impacts listed");
    assert_eq!(impacts.len(), 4);
    for i in impacts {
        assert!(
            num(i, "normal_impulse") > 0.0
                && num(i, "friction_ratio") < 0.7
                && num(i, "takeoff_velocity") >= 0.0,
            "{i}"
        );
    }
}

#[test]
fn case3_turns_on_twelve_steps() {
    let (s, csv) = run_spec("romeo_case3");
    check_essential("case 3", &s, &csv, 12);
    // Two steps turning by 10 deg each way make 20 deg per cycle: eleven landings after the
    // first stance turn the robot by 5.5 cycles, -110 deg.
    let last = csv.lines().last().unwrap();
    let yaw: f64 = last.split(',').nth(5).unwrap().parse().unwrap();
    assert!((yaw + 110f64.to_radians()).abs() < 1e-6, "final heading {yaw}");
}

#[test]
fn run_without_a_spec_writes_the_default_gait_under_out() {
    let dir = scratch("default");
    let out = egait(&["run"], &dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("romeo_case1") && text.contains("converged"), "{text}");
    assert!(dir.join("out/romeo_case1/summary.json").is_file());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn check_describes_a_valid_spec() {
    let dir = scratch("check");
    let out = egait(&["check", specs().join("romeo_case2.ron").to_str().unwrap()], &dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("valid") && text.contains("virtual constraints") && text.contains("impact"),
        "{text}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_input_exits_with_2_and_the_position() {
    let dir = scratch("bad");
    let bad = dir.join("bad.ron");
    std::fs::write(
        &bad,
        "(steps: [(length: 0.3, width: 0.15, duration: -0.5, com_height: 0.65, swing_height: 0.05)])",
    )
    .unwrap();
    let bad = bad.to_str().unwrap();
    for args in [vec!["run", bad, "--quiet"], vec!["check", bad]] {
        let out = egait(&args, &dir);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("bad.ron:1:") && err.contains("steps[0].duration") && err.contains("-0.5"),
            "{err}"
        );
    }
    let out = egait(&["run", "missing.ron"], &dir);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.ron"));
    assert!(!dir.join("out").exists(), "a failed run writes nothing");
    std::fs::remove_dir_all(&dir).ok();
}
