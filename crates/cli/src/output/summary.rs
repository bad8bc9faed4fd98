//! `summary.json`: the figures of a run (DESIGN.md, "Output files"), pretty-printed, keys in
//! the order of DESIGN.md's example:
//!
//! ```text
//! { "spec", "robot": {"name", "dof", "mass"}, "model", "phase",
//!   "periodic": {"converged", "residual", "iterations", "method", "residual_history",
//!                "start_state", "end_state"},                     // null for a walk
//!   "walk": {"phases": [{"kind": "double" | "single", "stance": "left" | "right" | "both",
//!                        "t0", "t1", "left_sole": [x, y, yaw], "right_sole": [x, y, yaw]}, ...],
//!            "start_state", "end_state",                          // CoM [x, y, xdot, ydot], world
//!            "rest_residual", "iterations",
//!            "converged", "residual", "residual_history", "continuation", "zmp_max_shift"},  // null for a periodic gait
//!   "lip_end_state",                                              // null for a walk
//!   "zmp_max_error", "zmp_min_margin", "fz_min", "friction_ratio_max", "friction",
//!   "feet": {"left": {"samples", "cop_min_margin", "fz_min", "friction_ratio_max"},
//!            "right": {...}},
//!   "torque_max_abs": {joint: N m, ...},
//!   "swing_min_height", "torque_over_limit": {joint: {"max_abs", "limit"}, ...},
//!   "joint_limit_excursions": {joint: rad, ...},
//!   "impacts": [{"normal_impulse", "friction_ratio", "takeoff_velocity"}, ...],
//!   "steps", "samples", "solve_seconds",
//!   "optimization": {...} }                                       // null unless optimized
//! ```
//!
//! The `optimization` block (an `optimize` spec: [`super::optimization`] gives its fields)
//! says what the optimization did; the figures above it are the optimized gait's.
//!
//! Objects keyed by joint keep URDF order. `friction` is the coefficient the friction
//! figures were checked against. The figures are over every sample of the gait (for a walk,
//! from the first standing sample to the last); `feet` gives each foot's own contact figures
//! over the samples it is on the ground (its CoP margin inside its sole polygon less the
//! margin, its least normal force, its largest friction ratio). JSON has no NaN or
//! infinity: a non-finite number is written `null` (e.g. `"residual": null` for a search
//! that diverged, `"cop_min_margin": null` for a foot that never carries load).

use super::OutputError;
use super::feet::{phase_kind_name, phase_stance_name};
use super::optimization::{OptimizationBlock, optimization_block};
use egait_gait::optimize::OptimizationReport;
use egait_gait::{FootFeasibility, GaitResult, GroundPose, ImpactCheck, WalkPhase, WalkReport};
use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};
use std::path::Path;

#[derive(Serialize)]
struct Summary<'a> {
    spec: &'a str,
    robot: Robot<'a>,
    model: &'a str,
    phase: &'a str,
    periodic: Option<Periodic>,
    walk: Option<Walk>,
    lip_end_state: Option<[Num; 4]>,
    zmp_max_error: Num,
    zmp_min_margin: Num,
    fz_min: Num,
    friction_ratio_max: Num,
    friction: Num,
    feet: Feet,
    torque_max_abs: JointMap<'a, Num>,
    swing_min_height: Num,
    torque_over_limit: JointMap<'a, OverLimit>,
    joint_limit_excursions: JointMap<'a, Num>,
    impacts: Vec<Impact>,
    steps: usize,
    samples: usize,
    solve_seconds: Num,
    optimization: Option<OptimizationBlock<'a>>,
}

/// The robot's line of a summary (a run's and a sweep's).
#[derive(Serialize)]
pub(super) struct Robot<'a> {
    pub(super) name: &'a str,
    pub(super) dof: usize,
    pub(super) mass: Num,
}

#[derive(Serialize)]
struct Periodic {
    converged: bool,
    residual: Num,
    iterations: usize,
    method: String,
    residual_history: Vec<Num>,
    start_state: [Num; 4],
    end_state: [Num; 4],
}

/// The `walk` block: the contract's fields (DESIGN.md), then the solver's figures.
#[derive(Serialize)]
struct Walk {
    phases: Vec<Phase>,
    start_state: [Num; 4],
    end_state: [Num; 4],
    rest_residual: Num,
    iterations: usize,
    converged: bool,
    residual: Num,
    residual_history: Vec<Num>,
    continuation: Vec<Num>,
    zmp_max_shift: Num,
}

#[derive(Serialize)]
struct Phase {
    kind: &'static str,
    stance: &'static str,
    t0: Num,
    t1: Num,
    left_sole: [Num; 3],
    right_sole: [Num; 3],
}

#[derive(Serialize)]
struct Feet {
    left: Foot,
    right: Foot,
}

#[derive(Serialize)]
struct Foot {
    samples: usize,
    cop_min_margin: Num,
    fz_min: Num,
    friction_ratio_max: Num,
}

#[derive(Serialize)]
struct OverLimit {
    max_abs: Num,
    limit: Num,
}

#[derive(Serialize)]
struct Impact {
    normal_impulse: Num,
    friction_ratio: Num,
    takeoff_velocity: Num,
}

/// A number that is written `null` when it is not finite (explicitly, whatever the JSON
/// library's own choice).
#[derive(Clone, Copy)]
pub(super) struct Num(pub(super) f64);

impl Serialize for Num {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        if self.0.is_finite() { s.serialize_f64(self.0) } else { s.serialize_none() }
    }
}

fn nums<const N: usize>(a: [f64; N]) -> [Num; N] {
    a.map(Num)
}

/// A JSON object from (joint, value) pairs, in the given order.
struct JointMap<'a, T>(Vec<(&'a str, T)>);

impl<T: Serialize> Serialize for JointMap<'_, T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

fn summary<'a>(
    r: &'a GaitResult,
    optimization: Option<&'a OptimizationReport>,
    spec_name: &'a str,
) -> Summary<'a> {
    let f = &r.feasibility;
    Summary {
        spec: spec_name,
        robot: Robot { name: &r.robot, dof: r.joint_names.len(), mass: Num(r.mass) },
        model: r.model.name(),
        phase: r.phase.name(),
        periodic: r.periodic.as_ref().map(|p| Periodic {
            converged: p.converged,
            residual: Num(p.residual),
            iterations: p.iterations,
            method: p.method_description(),
            residual_history: p.residual_history.iter().copied().map(Num).collect(),
            start_state: nums(p.start_state.to_array()),
            end_state: nums(p.end_state.to_array()),
        }),
        walk: r.walk.as_ref().map(walk),
        lip_end_state: r.lip_end_state.map(|s| nums(s.to_array())),
        zmp_max_error: Num(f.zmp_max_error),
        zmp_min_margin: Num(f.zmp_min_margin),
        fz_min: Num(f.fz_min),
        friction_ratio_max: Num(f.friction_ratio_max),
        friction: Num(f.friction),
        feet: Feet { left: foot(&f.feet.left), right: foot(&f.feet.right) },
        torque_max_abs: JointMap(f.torque_max_abs.iter().map(|(j, t)| (j.as_str(), Num(*t))).collect()),
        swing_min_height: Num(f.swing_min_height),
        torque_over_limit: JointMap(
            f.torque_over_limit
                .iter()
                .map(|(j, t, l)| (j.as_str(), OverLimit { max_abs: Num(*t), limit: Num(*l) }))
                .collect(),
        ),
        joint_limit_excursions: JointMap(
            f.joint_limit_excursions.iter().map(|(j, e)| (j.as_str(), Num(*e))).collect(),
        ),
        impacts: f.impacts.iter().map(impact).collect(),
        steps: r.steps,
        samples: r.samples.len(),
        solve_seconds: Num(r.solve_seconds),
        optimization: optimization.map(optimization_block),
    }
}

fn walk(w: &WalkReport) -> Walk {
    Walk {
        phases: w.phases.iter().map(phase).collect(),
        start_state: nums(w.start_state.to_array()),
        end_state: nums(w.end_state.to_array()),
        rest_residual: Num(w.rest_residual),
        iterations: w.iterations,
        converged: w.converged,
        residual: Num(w.residual),
        residual_history: w.residual_history.iter().copied().map(Num).collect(),
        continuation: w.continuation.iter().copied().map(Num).collect(),
        zmp_max_shift: Num(w.zmp_max_shift),
    }
}

fn phase(p: &WalkPhase) -> Phase {
    let sole = |g: &GroundPose| nums([g.x, g.y, g.yaw]);
    Phase {
        kind: phase_kind_name(p.support),
        stance: phase_stance_name(p.support),
        t0: Num(p.t0),
        t1: Num(p.t1),
        left_sole: sole(&p.left_sole),
        right_sole: sole(&p.right_sole),
    }
}

fn foot(f: &FootFeasibility) -> Foot {
    Foot {
        samples: f.samples,
        cop_min_margin: Num(f.cop_min_margin),
        fz_min: Num(f.fz_min),
        friction_ratio_max: Num(f.friction_ratio_max),
    }
}

fn impact(i: &ImpactCheck) -> Impact {
    Impact {
        normal_impulse: Num(i.normal_impulse),
        friction_ratio: Num(i.friction_ratio),
        takeoff_velocity: Num(i.takeoff_velocity),
    }
}

/// The summary as JSON text: pretty-printed, arrays of numbers on one line (as in
/// DESIGN.md's example), with a final newline.
#[allow(dead_code)] // the form without an optimization, for the writers' tests
pub fn summary_json(result: &GaitResult, spec_name: &str) -> Result<String, serde_json::Error> {
    summary_json_of(result, None, spec_name)
}

/// [`summary_json`] with the `optimization` block of `optimization` (null when `None`).
pub fn summary_json_of(
    result: &GaitResult,
    optimization: Option<&OptimizationReport>,
    spec_name: &str,
) -> Result<String, serde_json::Error> {
    json_text(&summary(result, optimization, spec_name))
}

/// `value` as summary text: pretty-printed, number arrays on one line, a final newline.
pub(super) fn json_text(value: &impl Serialize) -> Result<String, serde_json::Error> {
    let mut text = inline_number_arrays(&serde_json::to_string_pretty(value)?);
    text.push('\n');
    Ok(text)
}

/// Puts every array holding only numbers (or `null`) of pretty-printed JSON on one line:
/// `[1.0, 2.0]` instead of one element per line. Strings are left untouched.
fn inline_number_arrays(pretty: &str) -> String {
    let b = pretty.as_bytes();
    let mut out = String::with_capacity(pretty.len());
    let (mut i, mut copied, mut in_string) = (0, 0, false);
    while i < b.len() {
        match b[i] {
            b'\\' if in_string => i += 1,
            b'"' => in_string = !in_string,
            b'[' if !in_string => {
                let close = b[i + 1..]
                    .iter()
                    .position(|&c| matches!(c, b']' | b'[' | b'{' | b'"'))
                    .map(|k| i + 1 + k);
                if let Some(j) = close.filter(|&j| b[j] == b']') {
                    let items: Vec<&str> =
                        pretty[i + 1..j].split(',').map(str::trim).filter(|s| !s.is_empty()).collect();
                    out.push_str(&pretty[copied..i]);
                    out.push('[');
                    out.push_str(&items.join(", "));
                    out.push(']');
                    i = j + 1;
                    copied = i;
                    continue;
                }
            }
            _ => {}
        }
        i += 1;
    }
    out.push_str(&pretty[copied..]);
    out
}

/// Writes `summary.json` at `path`, with the `optimization` block of `optimization` (null
/// when `None`).
pub fn write_summary_of(
    result: &GaitResult,
    optimization: Option<&OptimizationReport>,
    spec_name: &str,
    path: &Path,
) -> Result<(), OutputError> {
    let text = summary_json_of(result, optimization, spec_name)
        .map_err(|source| OutputError::Json { path: path.to_owned(), source })?;
    super::write_text(path, &text)
}
