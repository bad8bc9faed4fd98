//! `egait sweep` end to end: the paper's Case I step swept over a 2 x 2 grid of step
//! length and duration (and over the length alone): `sweep.csv`'s header, one row per
//! point in grid order, figures that agree with each other, the summary's counts and
//! fastest feasible point, a well-formed `sweep.svg` with every ratio printed; a spec
//! without a `sweep` block is bad input (exit 2), and the output folder is the one `egait
//! run` uses (a folder egait did not write is refused and left alone).

#[path = "support/svg.rs"]
mod svg;

use egait_test_support::files::scratch_dir;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use svg::parse_svg;

fn egait(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_egait")).args(args).current_dir(cwd).output().expect("egait runs")
}

/// Case I on ROMEO with `block` after its solver settings (a `sweep: (...)`, or nothing).
/// The heaviest joints' effort limits are raised so that some points are feasible.
fn spec_text(block: &str) -> String {
    format!(
        r#"GaitSpec(
    robot: Romeo,
    steps: [(
        length: 0.3, width: 0.15, duration: 0.5, com_height: 0.65, swing_height: 0.05,
        swing: Cycloid, zmp: Fixed(0.0, 0.0),
        upper_body: [
            ("RShoulderPitch", Constant(1.7)), ("RShoulderYaw", Constant(0.2)), ("RElbowYaw", Constant(0.05)),
            ("LShoulderPitch", Constant(1.7)), ("LShoulderYaw", Constant(-0.2)), ("LElbowYaw", Constant(-0.05)),
        ],
    )],
    solver: (symmetry: MirrorThenTwoStep),
    {block}
)
"#
    )
}

const CONSTRAINTS: &str = r#"constraints: (joint_limits: false, joints: [
        (joint: "LKneePitch", effort: 80.0), (joint: "RKneePitch", effort: 80.0),
        (joint: "LHipPitch", effort: 70.0), (joint: "RHipPitch", effort: 70.0),
        (joint: "LHipYaw", effort: 25.0), (joint: "RHipYaw", effort: 25.0)])"#;

/// Writes the spec into a fresh folder `tag` and runs `egait sweep` on it with `args`.
fn sweep(tag: &str, block: &str, args: &[&str]) -> (PathBuf, Output) {
    let dir = scratch_dir("egait-cli-sweep", tag);
    std::fs::write(dir.join("case1_sweep.ron"), spec_text(block)).unwrap();
    let out = egait(&[&["sweep", "case1_sweep.ron"], args].concat(), &dir);
    (dir, out)
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn cell(row: &[&str], header: &[&str], name: &str) -> String {
    row[header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("column {name}"))].to_owned()
}

fn number(text: &str) -> f64 {
    text.parse().unwrap_or_else(|_| panic!("a number: {text:?}"))
}

#[test]
fn a_two_by_two_grid_writes_its_csv_map_and_summary() {
    let block = format!(
        "sweep: (axes: [(place: \"length\", from: 0.1, to: 0.2, count: 2), \
         (place: \"duration\", from: 0.5, to: 0.6, count: 2)], {CONSTRAINTS}),"
    );
    let (dir, out) = sweep("grid", &block, &["--output", "map"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.starts_with("case1_sweep: sweep of length 0.1..0.2 m (2 values) x duration 0.5..0.6 s"),
        "{text}"
    );
    let map = dir.join("map");
    let mut files: Vec<String> = std::fs::read_dir(&map)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert_eq!(files, [".egait-output", "summary.json", "sweep.csv", "sweep.svg"]);

    let csv = std::fs::read_to_string(map.join("sweep.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header,
        [
            "length",
            "duration",
            "converged",
            "feasible",
            "worst_ratio",
            "worst_limit",
            "speed",
            "zmp_depth",
            "max_effort_ratio",
            "worst_constraint",
            "worst_margin",
            "error"
        ]
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 4);
    let grid: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (number(&cell(r, &header, "length")), number(&cell(r, &header, "duration"))))
        .collect();
    assert_eq!(grid, [(0.1, 0.5), (0.1, 0.6), (0.2, 0.5), (0.2, 0.6)], "the first axis outer");
    let mut feasible = 0;
    let mut ratios = Vec::new();
    let mut fastest: Option<(f64, f64, f64)> = None;
    for (r, &(length, duration)) in rows.iter().zip(&grid) {
        assert_eq!(r.len(), header.len(), "{r:?}");
        assert_eq!(cell(r, &header, "converged"), "true", "Case I solves at every point: {r:?}");
        assert_eq!(cell(r, &header, "error"), "");
        let worst = number(&cell(r, &header, "worst_ratio"));
        let effort = number(&cell(r, &header, "max_effort_ratio"));
        assert!(effort <= worst && worst > 0.0, "{r:?}");
        // Position limits are not constrained here, but they count in the worst ratio.
        let limit = cell(r, &header, "worst_limit");
        assert!(limit.starts_with("effort ") || limit.starts_with("position "), "{limit}");
        if limit.starts_with("effort ") {
            assert_eq!(worst, effort);
        }
        let speed = number(&cell(r, &header, "speed"));
        assert!((speed - length / duration).abs() < 1e-9, "{speed} vs {length} / {duration}");
        assert!(number(&cell(r, &header, "zmp_depth")) > 0.02, "the ZMP under the ankle, inside the sole");
        let margin = number(&cell(r, &header, "worst_margin"));
        let is_feasible = cell(r, &header, "feasible") == "true";
        assert_eq!(is_feasible, margin >= 0.0, "{r:?}");
        assert!(!cell(r, &header, "worst_constraint").is_empty());
        if is_feasible {
            feasible += 1;
            if fastest.is_none_or(|f| speed > f.2) {
                fastest = Some((length, duration, speed));
            }
        }
        ratios.push(worst);
    }
    assert!(feasible > 0, "the raised limits make some points feasible: {csv}");

    let s = read_json(&map.join("summary.json"));
    assert_eq!(s["spec"], "case1_sweep");
    assert_eq!(s["robot"]["dof"], 31);
    assert_eq!((s["points"].as_u64(), s["failed"].as_u64()), (Some(4), Some(0)));
    assert_eq!(s["feasible"].as_u64(), Some(feasible));
    assert_eq!(s["axes"][0]["place"], "length");
    assert_eq!(s["axes"][1]["unit"], "s");
    assert_eq!(s["axes"][1]["values"], serde_json::json!([0.5, 0.6]));
    let (length, duration, speed) = fastest.unwrap();
    let f = &s["fastest_feasible"];
    assert_eq!(f["values"], serde_json::json!([length, duration]));
    assert_eq!(f["speed"].as_f64(), Some(speed));

    let svg = parse_svg(&map.join("sweep.svg"));
    assert!(
        svg.texts.iter().any(
            |t| t == &format!("case1_sweep: sweep of length x duration, {feasible} of 4 points feasible")
        ),
        "{:?}",
        svg.texts
    );
    for r in ratios {
        let label = format!("{r:.2}");
        assert!(svg.texts.contains(&label), "cell label {label}: {:?}", svg.texts);
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn one_axis_draws_the_ratio_against_it() {
    let block = format!("sweep: (axes: [(place: \"length\", from: 0.1, to: 0.2, count: 2)], {CONSTRAINTS}),");
    let (dir, out) = sweep("line", &block, &["--quiet"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stdout.is_empty(), "--quiet prints nothing");
    // The default folder: out/<name>_sweep, beside a run's out/<name>.
    let map = dir.join("out/case1_sweep_sweep");
    let csv = std::fs::read_to_string(map.join("sweep.csv")).unwrap();
    assert!(csv.starts_with("length,converged,feasible,"), "{csv}");
    assert_eq!(csv.lines().count(), 3);
    let svg = parse_svg(&map.join("sweep.svg"));
    assert!(svg.texts.iter().any(|t| t == "1.0: a limit reached"), "{:?}", svg.texts);
    assert!(svg.elements.get("circle").copied().unwrap_or(0) >= 2, "a point per value");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_spec_without_a_sweep_block_is_bad_input() {
    let (dir, out) = sweep("none", "", &[]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("case1_sweep: the spec has no `sweep` block"), "{err}");
    assert!(!dir.join("out").exists(), "nothing written");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_folder_egait_did_not_write_is_refused_before_the_sweep() {
    let block = "sweep: (axes: [(place: \"length\", from: 0.1, to: 0.2, count: 2)]),";
    let dir = scratch_dir("egait-cli-sweep", "foreign");
    std::fs::create_dir(dir.join("mine")).unwrap();
    std::fs::write(dir.join("mine/notes.txt"), "keep me").unwrap();
    std::fs::write(dir.join("case1_sweep.ron"), spec_text(block)).unwrap();
    let out = egait(&["sweep", "case1_sweep.ron", "--out", "mine"], &dir);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("`mine` cannot be the output folder") && err.contains("`notes.txt`"), "{err}");
    assert_eq!(std::fs::read_to_string(dir.join("mine/notes.txt")).unwrap(), "keep me");
    assert_eq!(std::fs::read_dir(dir.join("mine")).unwrap().count(), 1);
    std::fs::remove_dir_all(&dir).ok();
}
