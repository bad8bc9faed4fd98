//! `egait run` on a spec with an `optimize` block, end to end: a small optimization of the
//! paper's Case I step (two variables, six trials, the heaviest joints' effort limits and
//! the ankles' range widened so that the start is feasible). The summary's `optimization`
//! block has its fields; every constraint it reports is recomputed from the written
//! `trajectory.csv` against the embedded ROMEO URDF's limits (read from the URDF text here,
//! the test's overrides applied) and must agree, satisfied or not; the objective does not
//! get worse than the start's; a second run gives the same numbers; `optimization.svg` is
//! well-formed SVG; `optimized_spec.ron` runs, without optimizing, to the same gait.

#[path = "support/svg.rs"]
mod svg;

use egait_test_support::files::scratch_dir;
use serde_json::Value;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use svg::parse_svg;

fn egait(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_egait")).args(args).current_dir(cwd).output().expect("egait runs")
}

/// The test's limit overrides: (joint, effort) and (joint, lower position limit).
const EFFORTS: [(&str, f64); 6] = [
    ("LKneePitch", 80.0),
    ("RKneePitch", 80.0),
    ("LHipPitch", 70.0),
    ("RHipPitch", 70.0),
    ("LHipYaw", 25.0),
    ("RHipYaw", 25.0),
];
const LOWERS: [(&str, f64); 2] = [("LAnklePitch", -1.5), ("RAnklePitch", -1.5)];

/// Case I (S = 0.3 m, T = 0.5 s on ROMEO), two output steps, its pelvis pitch and fixed
/// ZMP's x optimized for the worst torque ratio in six trials.
fn spec_text() -> String {
    let efforts: Vec<String> =
        EFFORTS.iter().map(|(j, e)| format!("(joint: \"{j}\", effort: {e:?})")).collect();
    let lowers: Vec<String> = LOWERS.iter().map(|(j, l)| format!("(joint: \"{j}\", lower: {l:?})")).collect();
    format!(
        r#"GaitSpec(
    robot: Romeo,
    output_steps: 2,
    steps: [(
        length: 0.3, width: 0.15, duration: 0.5, com_height: 0.65, swing_height: 0.05,
        swing: Cycloid, zmp: Fixed(0.0, 0.0),
        upper_body: [
            ("RShoulderPitch", Constant(1.7)), ("RShoulderYaw", Constant(0.2)), ("RElbowYaw", Constant(0.05)),
            ("LShoulderPitch", Constant(1.7)), ("LShoulderYaw", Constant(-0.2)), ("LElbowYaw", Constant(-0.05)),
        ],
    )],
    solver: (symmetry: MirrorThenTwoStep),
    optimize: (
        variables: [
            (place: "pelvis_end.pitch", min: -0.1, max: 0.2),
            (place: "zmp.x", min: -0.02, max: 0.05),
        ],
        objective: MaxTorqueRatio,
        constraints: (joints: [{}]),
        max_evaluations: 6,
    ),
)
"#,
        [efforts, lowers].concat().join(", ")
    )
}

/// Runs the spec in a fresh folder `tag`; returns the output folder.
fn run_optimization(tag: &str) -> PathBuf {
    let dir = scratch_dir("egait-cli-optimize", tag);
    std::fs::write(dir.join("case1_opt.ron"), spec_text()).unwrap();
    let out = egait(&["run", "case1_opt.ron", "--out", "result"], &dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.starts_with("optimization of MaxTorqueRatio (minimized): "), "{text}");
    dir.join("result")
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("a number: {v}"))
}

/// Asserts that the JSON object `v` has exactly the keys `expected`.
fn assert_keys(v: &Value, expected: &[&str]) {
    let mut found: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    let mut expected = expected.to_vec();
    found.sort_unstable();
    expected.sort_unstable();
    assert_eq!(found, expected, "{v}");
}

/// The run's summary has the block, and the objective did not get worse.
fn check_the_block(out: &Path, s: &Value) {
    let o = &s["optimization"];
    assert_keys(
        o,
        &[
            "objective",
            "maximized",
            "start_objective",
            "objective_value",
            "feasible",
            "start_feasible",
            "variables",
            "constraints",
            "iterations",
            "evaluations",
            "failed_evaluations",
            "status",
            "seconds",
            "history",
        ],
    );
    // The block comes last in the file, after the gait's own figures.
    let text = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(text.find("\n  \"solve_seconds\":").unwrap() < text.find("\n  \"optimization\": {").unwrap());
    assert_eq!(o["objective"], "MaxTorqueRatio");
    assert_eq!(o["maximized"], false);
    assert_eq!(o["start_feasible"], true, "the overrides make the start feasible");
    assert_eq!(o["feasible"], true);
    assert!(num(&o["objective_value"]) <= num(&o["start_objective"]), "{o}");
    // Six trials, each in the history; one more gait generated for the output.
    assert_eq!(o["iterations"], 6);
    assert_eq!(o["evaluations"], 7);
    let history = o["history"].as_array().unwrap();
    assert_eq!(history.len(), 6);
    let failed = history.iter().filter(|h| h["objective"].is_null()).count();
    assert_eq!(o["failed_evaluations"].as_u64(), Some(failed as u64));
    for h in history {
        assert_keys(h, &["values", "objective", "worst_margin", "worst_constraint", "error"]);
        assert_eq!(h["values"].as_array().unwrap().len(), 2);
        assert_eq!(h["objective"].is_null(), h["error"].is_string(), "{h}");
    }
    // The first trial is the start.
    let start: Vec<f64> = o["variables"].as_array().unwrap().iter().map(|v| num(&v["start"])).collect();
    assert_eq!(start, [0.0, 0.0]);
    assert_eq!(history[0]["values"].as_array().unwrap().iter().map(num).collect::<Vec<_>>(), start);
    assert_eq!(num(&history[0]["objective"]), num(&o["start_objective"]));
    let places: Vec<&str> =
        o["variables"].as_array().unwrap().iter().map(|v| v["place"].as_str().unwrap()).collect();
    assert_eq!(places, ["pelvis_end.pitch", "zmp.x"]);
    for v in o["variables"].as_array().unwrap() {
        assert_keys(v, &["place", "unit", "min", "max", "start", "value"]);
        let value = num(&v["value"]);
        assert!(num(&v["min"]) <= value && value <= num(&v["max"]), "{v}");
    }
    assert_eq!(o["variables"][0]["unit"], "rad");
    assert_eq!(o["variables"][1]["unit"], "m");
    // The kept trial is one of the history's, at the optimized values, and the best
    // feasible one.
    let optimized: Vec<f64> = o["variables"].as_array().unwrap().iter().map(|v| num(&v["value"])).collect();
    let kept = history
        .iter()
        .find(|h| h["values"].as_array().unwrap().iter().map(num).collect::<Vec<_>>() == optimized)
        .expect("the optimized values are a trial's");
    let best = history
        .iter()
        .filter(|h| !h["objective"].is_null() && num(&h["worst_margin"]) >= 0.0)
        .map(|h| num(&h["objective"]))
        .fold(f64::INFINITY, f64::min);
    assert_eq!(num(&kept["objective"]), best);
    // The rest of the summary is the optimized gait's.
    assert_eq!(s["steps"], 2);
    assert_eq!(s["periodic"]["converged"], true);
    // The plot is well-formed SVG with a point per trial.
    let svg = parse_svg(&out.join("optimization.svg"));
    assert!(
        svg.texts
            .iter()
            .any(|t| t.contains("optimization of MaxTorqueRatio (minimized), 6 trials, feasible"))
    );
    assert!(svg.elements["circle"] >= 2 * 6, "a point per trial on both panels: {:?}", svg.elements);
}

/// One row of `trajectory.csv` by column name.
struct Csv {
    columns: HashMap<String, usize>,
    rows: Vec<Vec<String>>,
}

impl Csv {
    fn read(path: &Path) -> Csv {
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text.lines();
        let columns = lines.next().unwrap().split(',').enumerate().map(|(i, c)| (c.to_owned(), i)).collect();
        let rows = lines.map(|l| l.split(',').map(str::to_owned).collect()).collect();
        Csv { columns, rows }
    }
    fn column(&self, name: &str) -> Vec<f64> {
        let i = self.columns[name];
        self.rows.iter().map(|r| r[i].parse().unwrap()).collect()
    }
}

/// Every joint's (lower, upper, effort) in the URDF text, read with nothing but string
/// search (independent of the crate's parser).
fn urdf_limits(urdf: &str) -> HashMap<String, (f64, f64, f64)> {
    let attribute = |tag: &str, name: &str| -> Option<f64> {
        let start = tag.find(&format!(" {name}=\""))? + name.len() + 3;
        tag[start..].split('"').next()?.parse().ok()
    };
    let mut limits = HashMap::new();
    for joint in urdf.split("<joint ").skip(1) {
        let joint = &joint[..joint.find("</joint>").unwrap_or(joint.len())];
        let name = joint.split("name=\"").nth(1).unwrap().split('"').next().unwrap();
        if let Some(limit) = joint.split("<limit").nth(1) {
            let tag = &limit[..limit.find("/>").unwrap()];
            let (lo, hi, e) = (attribute(tag, "lower"), attribute(tag, "upper"), attribute(tag, "effort"));
            limits.insert(name.to_owned(), (lo.unwrap_or(0.0), hi.unwrap_or(0.0), e.unwrap_or(0.0)));
        }
    }
    limits
}

/// The ZMP's depth inside the stance sole's polygon (the spec's default, ROMEO's sole;
/// mirrored for the right foot), from the world ZMP and stance sole of each row.
fn zmp_depth(csv: &Csv) -> f64 {
    let left: [(f64, f64); 4] = [(-0.04, -0.0337), (0.13, -0.0337), (0.13, 0.0337), (-0.04, 0.0337)];
    let (zx, zy) = (csv.column("zmp_x"), csv.column("zmp_y"));
    let (sx, sy, yaw) = (csv.column("sole_x"), csv.column("sole_y"), csv.column("sole_yaw"));
    let stance = csv.columns["stance"];
    let mut depth = f64::INFINITY;
    for (k, row) in csv.rows.iter().enumerate() {
        // The ZMP in the stance sole's frame.
        let (dx, dy) = (zx[k] - sx[k], zy[k] - sy[k]);
        let (c, s) = (yaw[k].cos(), yaw[k].sin());
        let (x, y) = (c * dx + s * dy, -s * dx + c * dy);
        let polygon: Vec<(f64, f64)> = match row[stance].as_str() {
            "left" => left.to_vec(),
            "right" => left.iter().rev().map(|&(px, py)| (px, -py)).collect(),
            other => panic!("a periodic gait stands on one foot: {other}"),
        };
        for i in 0..polygon.len() {
            let (a, b) = (polygon[i], polygon[(i + 1) % polygon.len()]);
            let (ex, ey) = (b.0 - a.0, b.1 - a.1);
            // Counter-clockwise: the interior is on the left of each edge.
            let inward = (ex * (y - a.1) - ey * (x - a.0)) / ex.hypot(ey);
            depth = depth.min(inward);
        }
    }
    depth
}

/// Every constraint the summary reports is what the written trajectory gives, satisfied or
/// not as reported.
fn check_the_constraints(out: &Path, s: &Value) {
    let csv = Csv::read(&out.join("trajectory.csv"));
    let mut limits = urdf_limits(egait_rbd::robots::ROMEO_URDF);
    for (joint, effort) in EFFORTS {
        limits.get_mut(joint).unwrap().2 = effort;
    }
    for (joint, lower) in LOWERS {
        limits.get_mut(joint).unwrap().0 = lower;
    }
    let constraints = s["optimization"]["constraints"].as_array().unwrap();
    let mut kinds = HashMap::<&str, usize>::new();
    for c in constraints {
        assert_keys(c, &["name", "value", "bound", "margin", "satisfied"]);
        let name = c["name"].as_str().unwrap();
        let (value, bound) = (num(&c["value"]), num(&c["bound"]));
        let (recomputed, holds) = if let Some(joint) = name.strip_prefix("effort ") {
            let (_, _, effort) = limits[joint];
            let peak = csv.column(&format!("tau_{joint}")).iter().fold(0.0_f64, |m, t| m.max(t.abs()));
            (peak / effort, peak <= effort)
        } else if let Some(joint) = name.strip_prefix("position ") {
            let (lo, hi, _) = limits[joint];
            let q = csv.column(&format!("q_{joint}"));
            let closest = q.iter().map(|&q| (q - lo).min(hi - q)).fold(f64::INFINITY, f64::min);
            (closest, q.iter().all(|&q| lo <= q && q <= hi))
        } else {
            match name {
                "zmp_margin" => {
                    let depth = zmp_depth(&csv);
                    (depth, depth >= bound)
                }
                "friction" => {
                    let (fx, fy, fz) = (csv.column("fx"), csv.column("fy"), csv.column("fz"));
                    let ratio = (0..fz.len()).map(|k| fx[k].hypot(fy[k]) / fz[k]).fold(0.0, f64::max);
                    (ratio, ratio <= bound)
                }
                "normal_force" => {
                    let least = csv.column("fz").into_iter().fold(f64::INFINITY, f64::min);
                    (least, least >= bound)
                }
                other => panic!("a constraint this spec does not ask for: {other}"),
            }
        };
        *kinds.entry(name.split(' ').next().unwrap()).or_default() += 1;
        assert!((recomputed - value).abs() <= 1e-9 * value.abs().max(1.0), "{name}: {recomputed} vs {value}");
        assert_eq!(c["satisfied"].as_bool(), Some(holds), "{name}: {c}");
    }
    // Every joint with limits is held to both, and the contact to its three.
    let limited = limits.values().filter(|l| l.2 > 0.0).count();
    assert_eq!(kinds["effort"], limited);
    assert_eq!(kinds["position"], limits.len());
    assert_eq!((kinds["zmp_margin"], kinds["friction"], kinds["normal_force"]), (1, 1, 1));
    assert_eq!(
        s["optimization"]["feasible"].as_bool(),
        Some(constraints.iter().all(|c| c["satisfied"] == true))
    );
}

/// The summary's numbers, without the wall times.
fn without_times(mut s: Value) -> Value {
    s.as_object_mut().unwrap().remove("solve_seconds");
    s["optimization"].as_object_mut().unwrap().remove("seconds");
    s
}

/// A second run gives the same numbers.
fn check_reproducible(first: &Value) {
    let second = run_optimization("second");
    let summary = read_json(&second.join("summary.json"));
    assert_eq!(without_times(summary), without_times(first.clone()));
    std::fs::remove_dir_all(second.parent().unwrap()).ok();
}

/// `optimized_spec.ron` runs, without optimizing, to the same gait.
fn check_the_optimized_spec(out: &Path, s: &Value) {
    let spec = std::fs::read_to_string(out.join("optimized_spec.ron")).unwrap();
    assert!(!spec.contains("optimize:"), "{spec}");
    let dir = scratch_dir("egait-cli-optimize", "rerun");
    std::fs::write(dir.join("optimized_spec.ron"), &spec).unwrap();
    let run = egait(&["run", "optimized_spec.ron", "--out", "again", "--quiet"], &dir);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let again = read_json(&dir.join("again/summary.json"));
    assert!(again["optimization"].is_null(), "no optimization: the block is null");
    assert_eq!(again["spec"], "case1_opt_optimized");
    // The same gait (its orbit searched from the LIP this time, not from the last trial's).
    for (joint, tau) in s["torque_max_abs"].as_object().unwrap() {
        let t = num(&again["torque_max_abs"][joint]);
        assert!((t - num(tau)).abs() <= 1e-6 * num(tau).abs().max(1.0), "{joint}: {t} vs {tau}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// One optimization, checked; then a second one and the optimized spec's run.
#[test]
fn a_small_optimization_end_to_end() {
    let out = run_optimization("first");
    let summary = read_json(&out.join("summary.json"));
    check_the_block(&out, &summary);
    check_the_constraints(&out, &summary);
    check_reproducible(&summary);
    check_the_optimized_spec(&out, &summary);
    std::fs::remove_dir_all(out.parent().unwrap()).ok();
}

/// A walk spec is optimized too (two trials of a short walk): the walk written as usual,
/// with its optimization block; a place a walk does not have (its plan's step length) is
/// bad input (exit 2), nothing solved or written.
#[test]
fn a_walk_spec_is_optimized_and_refuses_a_length() {
    let walk = std::fs::read_to_string(egait_test_support::files::shipped_spec("romeo_walk")).unwrap();
    let walk = walk.replace("Straight(distance: 2.7)", "Straight(distance: 0.6)");
    let end = walk.rfind(')').unwrap();
    let block =
        "    optimize: (variables: [(place: \"com_height\", min: 0.62, max: 0.66)], max_evaluations: 2),\n";
    let spec = format!("{}{block}{}", &walk[..end], &walk[end..]);
    let dir = scratch_dir("egait-cli-optimize", "walk");
    std::fs::write(dir.join("walk_opt.ron"), &spec).unwrap();
    let out = egait(&["run", "walk_opt.ron", "--out", "result", "--quiet"], &dir);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let summary = read_json(&dir.join("result").join("summary.json"));
    assert!(summary["walk"].is_object(), "a walk's summary");
    let o = &summary["optimization"];
    assert_eq!(o["iterations"], 2);
    assert_eq!(o["variables"][0]["place"], "com_height");
    assert!(dir.join("result").join("optimized_spec.ron").exists());
    std::fs::write(
        dir.join("walk_length.ron"),
        spec.replace("\"com_height\", min: 0.62, max: 0.66", "\"length\", min: 0.2, max: 0.4"),
    )
    .unwrap();
    let out = egait(&["run", "walk_length.ron", "--out", "refused"], &dir);
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stderr).contains("footstep plan"));
    assert!(!dir.join("refused").exists());
    std::fs::remove_dir_all(&dir).ok();
}
