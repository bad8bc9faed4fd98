//! The `optimize` and `sweep` blocks of a spec: every kind of place reaches the typed
//! [`Optimization`] and [`Sweep`] with its bounds or values and the step's start value, the
//! defaults are the library's, and every refusal names its field, where it is written and
//! what is accepted. Nothing here runs an optimization or a sweep (building them is instant).

mod common;

use common::{position, refused_in};
use egait_gait::optimize::{
    Constraints, JointLimitOverride, Objective, Optimization, OptimizerOptions, Place, Sweep,
};
use egait_gait::spec::*;

const FILE: &str = "specs/optimize.ron";

/// A periodic spec on the Case I step (`step_extra` inside the step, `top` at the top level).
fn spec_text(step_extra: &str, top: &str) -> String {
    format!(
        "(\n    steps: [(length: 0.3, width: 0.15, duration: 0.5, com_height: 0.65, swing_height: 0.05{step_extra})],\n{top})\n"
    )
}

/// A spec whose `optimize` block has these variables (and `extra` after them).
fn optimize_text(variables: &str, extra: &str) -> String {
    spec_text("", &format!("    optimize: (\n        variables: [{variables}],\n{extra}    ),\n"))
}

/// A spec whose `sweep` block has these axes (and `extra` after them).
fn sweep_text(axes: &str, extra: &str) -> String {
    spec_text("", &format!("    sweep: (\n        axes: [{axes}],\n{extra}    ),\n"))
}

/// The loaded spec and its problem (no warnings).
fn built(text: &str) -> (GaitSpec, egait_gait::problem::GaitProblem) {
    let (spec, urdf, warnings) = load_spec_str(text, FILE).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert!(warnings.is_empty(), "{warnings:?}");
    let problem = spec.to_problem(&urdf).unwrap_or_else(|e| panic!("{e}"));
    (spec, problem)
}

fn optimization_of(text: &str) -> Optimization {
    let (spec, problem) = built(text);
    spec.optimization(&problem).unwrap_or_else(|e| panic!("{e}")).expect("an optimize block")
}

fn sweep_of(text: &str) -> Sweep {
    let (spec, problem) = built(text);
    spec.sweep_of(&problem).unwrap_or_else(|e| panic!("{e}")).expect("a sweep block")
}

/// The error of `text`, which must name `field` at the first `needle` and contain `parts`.
fn refused(text: &str, field: &str, needle: &str, parts: &[&str]) -> String {
    refused_in(FILE, text, field, needle, parts)
}

/// (place, min, max) as written in a variable.
fn variable(place: &str, min: f64, max: f64) -> String {
    format!("(place: \"{place}\", min: {min:?}, max: {max:?})")
}

#[test]
fn every_place_of_a_fixed_zmp_step_reaches_the_optimization_with_its_start() {
    // (place, min, max, start): a polynomial swing, so that the CoM bump is a place.
    let places = [
        ("length", 0.2, 0.4, 0.3),
        ("width", 0.1, 0.2, 0.15),
        ("duration", 0.4, 0.7, 0.5),
        ("com_height", 0.6, 0.68, 0.65),
        ("com_bump", -0.02, 0.02, 0.0),
        ("swing_height", 0.02, 0.08, 0.05),
        ("pelvis_end.roll", -0.1, 0.1, 0.0),
        ("pelvis_end.pitch", -0.1, 0.2, 0.0),
        ("zmp.x", -0.02, 0.05, 0.01),
        ("zmp.y", -0.01, 0.01, 0.0),
        ("upper_body.RShoulderPitch", 1.5, 1.9, 1.7),
        ("upper_body.TrunkYaw", -0.2, 0.2, 0.0),
    ];
    let variables: Vec<String> = places.iter().map(|&(p, lo, hi, _)| variable(p, lo, hi)).collect();
    let text = spec_text(
        ", swing: Polynomial, zmp: Fixed(0.01, 0.0), upper_body: [(\"RShoulderPitch\", Ramp(1.8, 1.7))]",
        &format!("    optimize: (variables: [{}]),\n", variables.join(", ")),
    );
    let o = optimization_of(&text);
    assert_eq!(o.variables().len(), places.len());
    let step = &o.subject().periodic().expect("a periodic gait").steps()[0];
    for (v, &(name, min, max, start)) in o.variables().iter().zip(&places) {
        assert_eq!(v.place, Place::parse(name).unwrap());
        assert_eq!(v.place.to_string(), name);
        assert_eq!((v.min, v.max), (min, max), "{name}");
        assert_eq!(v.place.read(step), Ok(start), "{name}");
    }
}

#[test]
fn every_place_of_a_path_zmp_reaches_the_optimization() {
    let places = [
        ("zmp.x0", -0.04, 0.0),
        ("zmp.x1", 0.03, 0.08),
        ("zmp.y0", -0.01, 0.01),
        ("zmp.y1", -0.01, 0.02),
        ("zmp.y2", -0.01, 0.01),
    ];
    let variables: Vec<String> = places.iter().map(|&(p, lo, hi)| variable(p, lo, hi)).collect();
    let text = spec_text(
        ", zmp: Path(x: (-0.02, 0.05), y: (0.0, 0.01, 0.0))",
        &format!("    optimize: (variables: [{}]),\n", variables.join(", ")),
    );
    let o = optimization_of(&text);
    let step = &o.subject().periodic().expect("a periodic gait").steps()[0];
    let starts = [-0.02, 0.05, 0.0, 0.01, 0.0];
    for ((v, &(name, min, max)), start) in o.variables().iter().zip(&places).zip(starts) {
        assert_eq!(v.place.to_string(), name);
        assert_eq!((v.min, v.max), (min, max));
        assert_eq!(v.place.read(step), Ok(start), "{name}");
    }
}

#[test]
fn an_optimize_block_defaults_to_the_library_defaults() {
    let o = optimization_of(&optimize_text(&variable("com_height", 0.6, 0.68), ""));
    assert_eq!(o.objective(), Objective::MaxTorqueRatio);
    assert_eq!(o.constraints(), &Constraints::default());
    assert_eq!(o.options(), OptimizerOptions::default());
    assert_eq!(o.options().max_evaluations, 150);
}

#[test]
fn an_optimize_block_takes_every_field() {
    let o = optimization_of(&optimize_text(
        &variable("pelvis_end.pitch", -0.1, 0.2),
        "        objective: Energy,\n        constraints: (joint_limits: false, effort_limits: true, zmp_margin: Some(0.01), friction: false, swing_clearance: 0.02,\n            joints: [(joint: \"RKneePitch\", effort: 80.0), (joint: \"LKneePitch\", lower: 0.0, upper: 2.0)]),\n        max_evaluations: 40,\n        initial_step: 0.5,\n        tolerance: 0.01,\n        restarts: 1,\n",
    ));
    assert_eq!(o.objective(), Objective::Energy);
    let c = o.constraints();
    assert_eq!((c.joint_limits, c.effort_limits, c.friction), (false, true, false));
    assert_eq!((c.zmp_margin, c.swing_clearance), (Some(0.01), Some(0.02)));
    assert_eq!(
        c.joints,
        vec![
            JointLimitOverride { joint: "RKneePitch".into(), lower: None, upper: None, effort: Some(80.0) },
            JointLimitOverride {
                joint: "LKneePitch".into(),
                lower: Some(0.0),
                upper: Some(2.0),
                effort: None
            },
        ]
    );
    assert_eq!(
        o.options(),
        OptimizerOptions { max_evaluations: 40, initial_step: 0.5, tolerance: 0.01, restarts: 1 }
    );
    let knee = o.limits().names.iter().position(|n| n == "LKneePitch").unwrap();
    assert_eq!(o.limits().position[knee], Some((0.0, 2.0)));
    for (name, objective) in [
        ("MaxTorqueRatio", Objective::MaxTorqueRatio),
        ("RmsTorque", Objective::RmsTorque),
        ("Speed", Objective::Speed),
    ] {
        let o = optimization_of(&optimize_text(
            &variable("length", 0.2, 0.4),
            &format!("        objective: {name},\n"),
        ));
        assert_eq!(o.objective(), objective);
    }
}

#[test]
fn a_sweep_reaches_its_axes_and_a_spec_may_have_both_blocks() {
    let text = spec_text(
        "",
        "    optimize: (variables: [(place: \"length\", min: 0.2, max: 0.4)]),\n    sweep: (\n        axes: [(place: \"length\", from: 0.05, to: 0.3, count: 6), (place: \"duration\", from: 0.4, to: 0.6, count: 3)],\n        constraints: (zmp_margin: None),\n    ),\n",
    );
    let (spec, problem) = built(&text);
    assert!(spec.optimization(&problem).unwrap().is_some());
    let s = spec.sweep_of(&problem).unwrap().expect("a sweep");
    assert_eq!(s.axes().len(), 2);
    assert_eq!(s.axes()[0].place, Place::Length);
    assert_eq!(s.axes()[0].values.len(), 6);
    assert!((s.axes()[0].values[1] - 0.1).abs() < 1e-15 && s.axes()[0].values[5] == 0.3);
    assert_eq!(s.axes()[1].values, vec![0.4, 0.5, 0.6]);
    assert_eq!(s.constraints().zmp_margin, None);
    // One value: `from` alone; the default constraints.
    let one =
        sweep_of(&sweep_text("(place: \"upper_body.LShoulderPitch\", from: 1.2, to: 9.0, count: 1)", ""));
    assert_eq!(one.axes()[0].values, vec![1.2]);
    assert_eq!(one.constraints(), &Constraints::default());
    // A spec without either block has neither.
    let (spec, problem) = built(&spec_text("", ""));
    assert!(spec.optimization(&problem).unwrap().is_none() && spec.sweep_of(&problem).unwrap().is_none());
}

#[test]
fn bad_places_are_refused_on_the_place() {
    let t = optimize_text(&variable("com_heigth", 0.6, 0.68), "");
    refused(
        &t,
        "optimize.variables[0].place",
        "place: \"com_heigth\"",
        &[
            "not a place of the step (did you mean `com_height`?)",
            "pelvis_end.pitch",
            "zmp.y2",
            "upper_body.<joint>",
            "RShoulderPitch",
        ],
    );
    let path = spec_text(
        ", zmp: Path(x: (-0.02, 0.05), y: (0.0, 0.0, 0.0))",
        "    optimize: (variables: [(place: \"length\", min: 0.2, max: 0.4), (place: \"zmp.x\", min: -0.02, max: 0.05)]),\n",
    );
    refused(
        &path,
        "optimize.variables[1].place",
        "place: \"zmp.x\"",
        &["a place of a fixed desired ZMP; steps[0].zmp is a `Path`", "zmp.x0, zmp.x1"],
    );
    let t = sweep_text("(place: \"zmp.y1\", from: 0.0, to: 0.01, count: 2)", "");
    refused(
        &t,
        "sweep.axes[0].place",
        "place: \"zmp.y1\"",
        &["a place of a path desired ZMP; steps[0].zmp is a `Fixed`", "zmp.x, zmp.y"],
    );
    let t = optimize_text(&variable("upper_body.LKneePitch", -0.1, 0.1), "");
    refused(
        &t,
        "optimize.variables[0].place",
        "place: \"upper_body.LKneePitch\"",
        &["`LKneePitch` is a leg joint", "RShoulderPitch"],
    );
    let t = optimize_text(&variable("upper_body.RShoulderPich", -0.1, 0.1), "");
    refused(
        &t,
        "optimize.variables[0].place",
        "place: \"upper_body",
        &["no moving joint named `RShoulderPich` (did you mean `RShoulderPitch`?)"],
    );
    let t = optimize_text(
        &format!("{}, {}", variable("com_height", 0.6, 0.68), variable("com_height", 0.6, 0.7)),
        "",
    );
    let second = t.rfind("(place: \"com_height\"").unwrap() + 1;
    let needle = &t[second..];
    let e = load_spec_str(&t, FILE).unwrap_err();
    assert_eq!(e.field(), Some("optimize.variables[1].place"));
    assert_eq!(e.position(), Some(position(&t, needle)));
    assert!(e.to_string().contains("given twice (also at optimize.variables[0].place)"), "{e}");
    let t = optimize_text(&variable("double_support", 0.1, 0.3), "");
    refused(
        &t,
        "optimize.variables[0].place",
        "place: \"double_support\"",
        &["a walk's place: a periodic gait has no double support"],
    );
    // A cycloid ignores the CoM bump.
    let t = optimize_text(&variable("com_bump", -0.01, 0.01), "");
    refused(
        &t,
        "optimize.variables[0].place",
        "place: \"com_bump\"",
        &["a cycloid swing ignores `com_bump`"],
    );
}

#[test]
fn bad_bounds_are_refused_on_the_bound() {
    let t = optimize_text("(place: \"com_height\", min: NaN, max: 0.68)", "");
    refused(&t, "optimize.variables[0].min", "min: NaN", &["= NaN: not a finite number"]);
    let t = optimize_text(&variable("com_height", 0.6, 0.6), "");
    refused(&t, "optimize.variables[0].max", "max: 0.6", &["must be > min (0.6)"]);
    let t = optimize_text(&variable("com_height", 0.66, 0.68), "");
    refused(
        &t,
        "optimize.variables[0].min",
        "min: 0.66",
        &["starts at the step's value, 0.65 m, below this bound", "min <= 0.65 <= max"],
    );
    let t = optimize_text(&variable("length", 0.1, 0.25), "");
    refused(&t, "optimize.variables[0].max", "max: 0.25", &["0.3 m, above this bound"]);
    // The step's own rules.
    let t = optimize_text(&variable("length", -0.1, 0.4), "");
    refused(
        &t,
        "optimize.variables[0].min",
        "min: -0.1",
        &["makes `steps[0].length` = -0.1: must be >= 0", "a finite number >= 0 [m]"],
    );
    let t = optimize_text(&variable("duration", 0.0, 0.6), "");
    refused(&t, "optimize.variables[0].min", "min: 0.0", &["makes `steps[0].duration` = 0.0: must be > 0"]);
    let t = optimize_text(&variable("duration", 0.0005, 0.6), "");
    refused(&t, "optimize.variables[0].min", "min: 0.0005", &["shorter than the sample period (0.001 s)"]);
    let t = optimize_text("", "");
    refused(&t, "optimize.variables", "variables: []", &["needs at least one variable"]);
}

#[test]
fn bad_constraints_are_refused_on_their_field() {
    let v = variable("length", 0.2, 0.4);
    let with = |constraints: &str| optimize_text(&v, &format!("        constraints: ({constraints}),\n"));
    refused(
        &with("zmp_margin: 0.6"),
        "optimize.constraints.zmp_margin",
        "zmp_margin: 0.6",
        &["out of range", "[-0.5, 0.5]"],
    );
    refused(
        &with("swing_clearance: -0.1"),
        "optimize.constraints.swing_clearance",
        "swing_clearance",
        &["a height in [0, 1] [m]"],
    );
    refused(
        &with("joints: [(joint: \"RKnee\", effort: 50.0)]"),
        "optimize.constraints.joints[0].joint",
        "joint: \"RKnee\"",
        &["the robot has no joint named `RKnee`", "its moving joints"],
    );
    refused(
        &with("joints: [(joint: \"RKneePitch\", effort: 0.0)]"),
        "optimize.constraints.joints[0].effort",
        "effort: 0.0",
        &["must be > 0"],
    );
    refused(
        &with("joints: [(joint: \"RKneePitch\", lower: 1.0, upper: 0.5)]"),
        "optimize.constraints.joints[0].upper",
        "upper: 0.5",
        &["must be above lower 1.0"],
    );
    refused(
        &with("joints: [(joint: \"RKneePitch\", lower: 10.0)]"),
        "optimize.constraints.joints[0].lower",
        "lower: 10.0",
        &["must be below the URDF's upper limit"],
    );
    refused(
        &with("joints: [(joint: \"RKneePitch\", lower: inf)]"),
        "optimize.constraints.joints[0].lower",
        "lower: inf",
        &["not a finite number"],
    );
    let t = with("joints: [(joint: \"RKneePitch\", effort: 50.0), (joint: \"RKneePitch\", effort: 60.0)]");
    let second = t.rfind("joint: \"RKneePitch\"").unwrap();
    let e = load_spec_str(&t, FILE).unwrap_err();
    assert_eq!(e.field(), Some("optimize.constraints.joints[1].joint"));
    assert_eq!(e.position(), Some(position(&t, &t[second..])));
    assert!(e.to_string().contains("overridden already by optimize.constraints.joints[0]"), "{e}");
    // A sweep's constraints are checked alike.
    let t = sweep_text(
        "(place: \"length\", from: 0.1, to: 0.3, count: 3)",
        "        constraints: (joints: [(joint: \"Nope\")]),\n",
    );
    refused(&t, "sweep.constraints.joints[0].joint", "joint: \"Nope\"", &["no joint named `Nope`"]);
}

#[test]
fn bad_options_are_refused_on_their_field() {
    let v = variable("length", 0.2, 0.4);
    let with = |options: &str| optimize_text(&v, &format!("        {options},\n"));
    refused(
        &with("max_evaluations: 0"),
        "optimize.max_evaluations",
        "max_evaluations",
        &["= 0: out of range", "from 1 to 10000"],
    );
    refused(&with("max_evaluations: 20000"), "optimize.max_evaluations", "max_evaluations", &["= 20000"]);
    refused(&with("initial_step: 1.5"), "optimize.initial_step", "initial_step", &["(0, 1]"]);
    refused(
        &with("tolerance: 0.3"),
        "optimize.tolerance",
        "tolerance",
        &["below initial_step (0.2)", "(0, initial_step)"],
    );
    // A defaulted field is placed on its block.
    let t = optimize_text(&v, "        initial_step: 0.0005,\n");
    refused(&t, "optimize.tolerance", "optimize:", &["= 0.001 (default)"]);
}

#[test]
fn bad_sweeps_are_refused_on_their_field() {
    refused(&sweep_text("", ""), "sweep.axes", "axes: []", &["0 axes", "one or two axes"]);
    let axis = |p: &str| format!("(place: \"{p}\", from: 0.1, to: 0.2, count: 2)");
    let three = format!("{}, {}, {}", axis("length"), axis("width"), axis("swing_height"));
    refused(&sweep_text(&three, ""), "sweep.axes", "axes: [", &["3 axes"]);
    refused(
        &sweep_text("(place: \"length\", from: 0.1, to: 0.2, count: 0)", ""),
        "sweep.axes[0].count",
        "count: 0",
        &["= 0: out of range"],
    );
    let big = "(place: \"length\", from: 0.1, to: 0.3, count: 200), (place: \"width\", from: 0.1, to: 0.2, count: 51)";
    refused(&sweep_text(big, ""), "sweep.axes[1].count", "count: 51", &["10200 points, more than 10000"]);
    refused(
        &sweep_text("(place: \"length\", from: -inf, to: 0.2, count: 3)", ""),
        "sweep.axes[0].from",
        "from: -inf",
        &["not a finite number"],
    );
    refused(
        &sweep_text("(place: \"length\", from: 0.1, to: NaN, count: 1)", ""),
        "sweep.axes[0].to",
        "to: NaN",
        &["not a finite number"],
    );
    let twice = format!("{}, {}", axis("width"), axis("width"));
    let t = sweep_text(&twice, "");
    let e = load_spec_str(&t, FILE).unwrap_err();
    assert_eq!(e.field(), Some("sweep.axes[1].place"));
    assert_eq!(e.position(), Some(position(&t, &t[t.rfind("place: \"width\"").unwrap()..])));
    assert!(e.to_string().contains("given twice (also at sweep.axes[0].place)"), "{e}");
    refused(
        &sweep_text("(place: \"duration\", from: -0.1, to: 0.6, count: 8)", ""),
        "sweep.axes[0].from",
        "from: -0.1",
        &["makes `steps[0].duration` = -0.1: must be > 0"],
    );
    refused(
        &sweep_text("(place: \"com_height\", from: 0.6, to: 0.0, count: 8)", ""),
        "sweep.axes[0].to",
        "to: 0.0",
        &["makes `steps[0].com_height` = 0.0: must be > 0"],
    );
    refused(
        &sweep_text("(place: \"swing_height\", from: -0.01, to: 0.1, count: 8)", ""),
        "sweep.axes[0].from",
        "from: -0.01",
        &["must be >= 0"],
    );
}

#[test]
fn a_walk_takes_its_own_places_and_the_lip_is_refused() {
    // A walk's step length and width are its plan's: refused as places, with the walk's
    // places as what is accepted (double_support among them, length not).
    let walk = spec_text(
        "",
        "    walk: (footsteps: Straight(distance: 1.0)),\n    optimize: (variables: [(place: \"length\", min: 0.2, max: 0.4)]),\n",
    );
    let message = refused(
        &walk,
        "optimize.variables[0].place",
        "place: \"length\"",
        &["is its footstep plan's", "double_support"],
    );
    assert!(!message.contains("step: length,"), "{message}");
    let walk = spec_text(
        "",
        "    walk: (footsteps: Straight(distance: 1.0)),\n    sweep: (axes: [(place: \"width\", from: 0.1, to: 0.3, count: 3)]),\n",
    );
    refused(&walk, "sweep.axes[0].place", "place: \"width\"", &["is its footstep plan's"]);
    // A walk's double support is a place; a negative bound is refused; the walk's own
    // `double_support` is the start.
    let walk = spec_text(
        "",
        "    walk: (footsteps: Straight(distance: 1.0), double_support: 0.15),\n    optimize: (variables: [(place: \"double_support\", min: -0.1, max: 0.3)]),\n",
    );
    refused(&walk, "optimize.variables[0].min", "min: -0.1", &["0 s or more"]);
    let ok = walk.replace("min: -0.1", "min: 0.1");
    let (spec, urdf, _) = load_spec_str(&ok, FILE).unwrap_or_else(|e| panic!("{e}"));
    let problem = spec.to_run(&urdf).unwrap();
    let o = spec.optimization(&problem).unwrap().expect("an optimize block");
    assert_eq!(o.subject().read(&o.variables()[0].place), Ok(0.15));
    assert!(o.subject().walk().is_some());
    let lip = spec_text(
        "",
        "    model: Lip,\n    sweep: (axes: [(place: \"length\", from: 0.1, to: 0.3, count: 3)]),\n",
    );
    refused(&lip, "sweep", "sweep:", &["with `model: Lip` the CoM comes from the LIP", "`model: Essential`"]);
    let lip = spec_text(
        "",
        "    model: Lip,\n    optimize: (variables: [(place: \"length\", min: 0.2, max: 0.4)]),\n",
    );
    refused(&lip, "optimize", "optimize:", &["`model: Essential` (the default) with `optimize`"]);
}

#[test]
fn two_steps_need_the_place_in_both() {
    let two = |zmp: &str| {
        format!(
            "(\n    solver: (symmetry: TwoStep),\n    steps: [\n        (length: 0.3, width: 0.15, duration: 0.5, com_height: 0.65, swing_height: 0.05),\n        (length: 0.3, width: 0.15, duration: 0.5, com_height: 0.65, swing_height: 0.05, zmp: {zmp}),\n    ],\n    optimize: (variables: [(place: \"zmp.x\", min: -0.02, max: 0.02)]),\n)\n"
        )
    };
    refused(
        &two("Path(x: (0.0, 0.0), y: (0.0, 0.0, 0.0))"),
        "optimize.variables[0].place",
        "place: \"zmp.x\"",
        &["steps[1].zmp is a `Path`"],
    );
    let o = optimization_of(&two("Fixed(0.0, 0.0)"));
    assert_eq!(o.variables()[0].place, Place::ZmpX);
}
