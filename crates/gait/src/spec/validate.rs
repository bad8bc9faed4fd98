//! Validation of a parsed spec against itself and against the robot: ranges, combinations
//! of options, the sole polygon, and every link and joint name.

use super::error::{NameKind, SpecError, SpecWarning, closest};
use super::fields::accepted;
use super::source::{LineCol, SourceMap, strip_bom};
use super::types::{GaitSpec, OverrideSpec, SoleFrame, StepSpec, ZmpSpec};
use crate::problem::{
    JointTarget, MAX_OUTPUT_STEPS, MAX_SEGMENTS, Phase, PolygonDefect, ReducedModel, SwingShape,
    SymmetryMethod, polygon_defect,
};
use crate::tree_path::{parent_joints, path};
use egait_rbd::urdf::{JointType, UrdfRobot};
use std::borrow::Cow;
use std::path::Path;

/// Validates a parsed spec against `robot`, the URDF it names. `file` and `text` (the spec
/// as written) place each error on its field: the line and column of the field's key, or
/// of its nearest written parent when the field is defaulted.
///
/// Checks: 1 or 2 steps; every number finite and in range (step length and width >= 0,
/// duration, CoM height, friction, gravity, tolerances > 0, swing height >= 0, landing
/// velocity <= 0, `sample_period` in (0, shortest duration], `output_steps`, `segments`,
/// `max_iterations` >= 1); the sole polygon convex, counter-clockwise, with at least 3
/// vertices, around the origin; `phase: Com` needs `swing: Polynomial`; `model: Lip` needs
/// `phase: Time`; two steps need `solver.symmetry: TwoStep` or `MirrorThenTwoStep`; the
/// pelvis and sole links exist; every `upper_body` joint exists, moves, is off the legs and
/// appears once per step; `mirror_pairs` name joints; `foot_yaw_start`, when given, is the
/// yaw the previous step lands with.
///
/// An `optimize` or `sweep` block is refused with a `walk` block or `model: Lip`; its places
/// must exist in every step (the robot's upper-body joints, the step's ZMP form), each once;
/// its bounds and sweep values must keep every step within the step rules above and hold the
/// start value; its constraints and options must be in their domains; last, its typed
/// [`Optimization`](crate::optimize::Optimization) and [`Sweep`](crate::optimize::Sweep) are
/// built.
///
/// A walk (a spec with a `walk` block) is checked as well for what only a periodic gait
/// takes (two steps, `model: Lip`, `phase: Com`, `output_steps`, `solver.symmetry`,
/// `first_stance`, the template's foot yaws), the numbers of the walk block, the footstep
/// plan (its errors placed on their fields), the overrides against the plan, every
/// override's step as a step, each footstep's span, the sample period against the shortest
/// phase and the whole walk against the memory cap; last, its
/// [`WalkProblem`](crate::problem::WalkProblem) is built, so that a walk that validates
/// builds in the run.
///
/// Returns the warnings: `impact: true` with a cycloid swing (which lands with zero velocity:
/// no impact), fields a cycloid swing ignores, upper-body targets outside the URDF's limits,
/// durations that are no whole number of sample periods, a desired ZMP inside the sole but
/// closer to its edge than `zmp_margin` (refused instead with `fail_on.zmp_outside`).
pub fn validate(
    spec: &GaitSpec,
    robot: &UrdfRobot,
    file: &Path,
    text: &str,
) -> Result<Vec<SpecWarning>, SpecError> {
    let text = strip_bom(text);
    let mut check = Check { file, text, map: SourceMap::new(text), warnings: Vec::new() };
    check.name(spec)?;
    check.walk_kind(spec)?;
    check.optimize_kind(spec)?;
    check.step_count(spec)?;
    check.numbers(spec)?;
    check.walk_numbers(spec)?;
    check.polygon(spec)?;
    check.options(spec)?;
    check.robot_defaults(spec, robot)?;
    check.robot_names(spec, robot)?;
    check.foot_yaw(spec)?;
    let (walking, facts) = check.structure(spec, robot)?;
    if spec.is_walk() {
        let plan = check.walk_plan(spec, &walking)?;
        check.walk_cost(spec, &plan, facts.joints, facts.bodies)?;
        check.walk_reach(spec, &plan, &facts)?;
    } else {
        // The cost from the model the run builds: the same figures `egait check` prints.
        check.cost(spec, facts.joints, facts.bodies)?;
    }
    check.reach(spec, &facts)?;
    check.limit_warnings(spec, robot);
    check.sampling_warnings(spec);
    let varied = spec.optimize.is_some() || spec.sweep.is_some();
    match (spec.is_walk(), varied) {
        (true, false) => check.walk_builds(spec, walking)?,
        (true, true) => {
            // The walk must build as written before its optimization or sweep is built on it.
            check.walk_builds(spec, walking.clone())?;
            check.optimize_blocks(spec, robot, &facts, walking)?;
        }
        (false, _) => check.optimize_blocks(spec, robot, &facts, walking)?,
    }
    Ok(check.warnings)
}

/// A step as validation sees it: the path its fields are written under and the values it
/// runs with. A periodic spec's steps (`steps[i]`); a walk's template step (`steps[0]`) and
/// each override on it (`walk.overrides[j]`, the template's values where it sets none).
pub(super) struct CheckedStep<'a> {
    prefix: String,
    pub(super) step: Cow<'a, StepSpec>,
    over: Option<&'a OverrideSpec>,
}

impl CheckedStep<'_> {
    /// `steps[index]` with the values of `step` (a written step with one number varied).
    pub(super) fn written(index: usize, step: StepSpec) -> CheckedStep<'static> {
        CheckedStep { prefix: format!("steps[{index}]"), step: Cow::Owned(step), over: None }
    }

    /// The path of the step's field `field`: the override's when it sets it, else the
    /// template's (where the value comes from).
    pub(super) fn path(&self, field: &str) -> String {
        match self.over {
            Some(o) if !o.sets(field.split(['.', '[']).next().unwrap_or(field)) => {
                format!("steps[0].{field}")
            }
            _ => format!("{}.{field}", self.prefix),
        }
    }

    /// Whether the step's own text sets one of `fields` (always for a written step; for an
    /// override, the fields it gives): warnings about the template are not repeated on every
    /// override.
    pub(super) fn owns(&self, fields: &[&str]) -> bool {
        self.over.is_none_or(|o| fields.iter().any(|f| o.sets(f)))
    }
}

/// The steps to check, in order: see [`CheckedStep`].
pub(super) fn checked_steps(spec: &GaitSpec) -> Vec<CheckedStep<'_>> {
    let mut steps: Vec<CheckedStep<'_>> = spec
        .steps
        .iter()
        .enumerate()
        .map(|(i, s)| CheckedStep { prefix: format!("steps[{i}]"), step: Cow::Borrowed(s), over: None })
        .collect();
    if let (Some(walk), Some(template)) = (&spec.walk, spec.steps.first()) {
        for (j, o) in walk.overrides.iter().enumerate() {
            steps.push(CheckedStep {
                prefix: format!("walk.overrides[{j}]"),
                step: Cow::Owned(o.applied_to(template)),
                over: Some(o),
            });
        }
    }
    steps
}

/// How a number must lie.
#[derive(Clone, Copy)]
enum Range {
    Finite,
    NonNegative,
    Positive,
    NonPositive,
}

/// `{:?}` of a float: `0.5`, `-1e-12`, `NaN`, `inf`, never 300 digits.
pub(super) fn num(v: f64) -> String {
    format!("{v:?}")
}

pub(super) struct Check<'a> {
    pub(super) file: &'a Path,
    pub(super) text: &'a str,
    pub(super) map: SourceMap,
    pub(super) warnings: Vec<SpecWarning>,
}

impl Check<'_> {
    /// Where `path` is written (its key), and whether it is written at all.
    pub(super) fn locate(&self, path: &str) -> (LineCol, bool) {
        match self.map.find(self.text, path) {
            Some(found) => (found.at, found.exact),
            None => (LineCol { line: 1, column: 1 }, false),
        }
    }

    pub(super) fn error(
        &self,
        path: &str,
        value: String,
        message: impl Into<String>,
        accept: impl Into<String>,
    ) -> SpecError {
        let (at, written) = self.locate(path);
        SpecError::Field {
            file: self.file.into(),
            line: at.line,
            column: at.column,
            field: path.into(),
            value: if written { value } else { format!("{value} (default)") }.into(),
            message: message.into().into(),
            accepted: accept.into().into(),
        }
    }

    /// An error whose accepted text is the field's own description.
    pub(super) fn bad(&self, path: &str, value: String, message: impl Into<String>) -> SpecError {
        self.error(path, value, message, accepted(path))
    }

    pub(super) fn unknown(
        &self,
        path: &str,
        kind: NameKind,
        name: &str,
        among: &'static str,
        available: Vec<String>,
    ) -> SpecError {
        let (at, _) = self.locate(path);
        SpecError::UnknownName {
            file: self.file.into(),
            line: at.line,
            column: at.column,
            field: path.into(),
            kind,
            name: name.into(),
            suggestion: closest(name, available.iter().map(String::as_str)).map(String::into_boxed_str),
            among,
            available: available.into(),
        }
    }

    pub(super) fn warn(&mut self, path: &str, message: String) {
        let (at, _) = self.locate(path);
        self.warnings.push(SpecWarning {
            file: self.file.to_owned(),
            line: at.line,
            column: at.column,
            field: path.to_owned(),
            message,
        });
    }

    fn number(&self, path: &str, v: f64, range: Range) -> Result<(), SpecError> {
        if !v.is_finite() {
            return Err(self.bad(path, num(v), "not a finite number"));
        }
        let (ok, rule) = match range {
            Range::Finite => (true, ""),
            Range::NonNegative => (v >= 0.0, "must be >= 0"),
            Range::Positive => (v > 0.0, "must be > 0"),
            Range::NonPositive => (v <= 0.0, "must be <= 0"),
        };
        if ok { Ok(()) } else { Err(self.bad(path, num(v), rule)) }
    }

    fn name(&self, spec: &GaitSpec) -> Result<(), SpecError> {
        let Some(name) = &spec.name else { return Ok(()) };
        let bad = name.is_empty()
            || name == "."
            || name == ".."
            || name.chars().any(|c| c == '/' || c == '\\' || c.is_control());
        if bad {
            return Err(self.bad(
                "name",
                format!("{name:?}"),
                "not usable as a folder name (the default output is out/<name>)",
            ));
        }
        Ok(())
    }

    fn step_count(&self, spec: &GaitSpec) -> Result<(), SpecError> {
        let n = spec.steps.len();
        if n == 0 || n > 2 {
            return Err(self.bad("steps", format!("{n} steps"), "a gait has 1 or 2 distinct steps"));
        }
        Ok(())
    }

    fn numbers(&self, spec: &GaitSpec) -> Result<(), SpecError> {
        use Range::*;
        for (i, (x, y)) in spec.sole_polygon.iter().enumerate() {
            self.number(&format!("sole_polygon[{i}].0"), *x, Finite)?;
            self.number(&format!("sole_polygon[{i}].1"), *y, Finite)?;
        }
        for (side, sole) in [("left", &spec.soles.left), ("right", &spec.soles.right)] {
            if let SoleFrame::Offset { xyz, .. } = sole {
                for (k, v) in [xyz.0, xyz.1, xyz.2].into_iter().enumerate() {
                    self.number(&format!("soles.{side}.xyz.{k}"), v, Finite)?;
                }
            }
        }
        self.number("zmp_margin", spec.zmp_margin, NonNegative)?;
        self.number("friction", spec.friction, Positive)?;
        self.number("gravity", spec.gravity, Positive)?;
        self.number("sample_period", spec.sample_period, Positive)?;
        for step in &checked_steps(spec) {
            self.step_numbers(step)?;
        }
        let shortest = spec.steps.iter().map(|s| s.duration).fold(f64::INFINITY, f64::min);
        // A walk's shortest phase may be a double support: `walk_numbers` checks the period.
        if !spec.is_walk() && spec.sample_period > shortest {
            return Err(self.error(
                "sample_period",
                num(spec.sample_period),
                format!("longer than the shortest step ({} s)", num(shortest)),
                format!("a finite number in (0, {}] [s]", num(shortest)),
            ));
        }
        if spec.output_steps == 0 || spec.output_steps > MAX_OUTPUT_STEPS {
            return Err(self.error(
                "output_steps",
                spec.output_steps.to_string(),
                "out of range",
                format!("a whole number from 1 to {MAX_OUTPUT_STEPS}"),
            ));
        }
        let s = &spec.solver;
        self.number("solver.rtol", s.rtol, Positive)?;
        self.number("solver.atol", s.atol, Positive)?;
        self.number("solver.tolerance", s.tolerance, Positive)?;
        self.number("solver.time_budget", s.time_budget, Positive)?;
        if s.max_iterations == 0 {
            return Err(self.bad("solver.max_iterations", "0".into(), "must be >= 1"));
        }
        if s.segments == 0 || s.segments > MAX_SEGMENTS {
            return Err(self.bad("solver.segments", s.segments.to_string(), "out of range"));
        }
        Ok(())
    }

    pub(super) fn step_numbers(&self, checked: &CheckedStep<'_>) -> Result<(), SpecError> {
        use Range::*;
        let step = &*checked.step;
        let p = |f: &str| checked.path(f);
        self.number(&p("length"), step.length, NonNegative)?;
        self.number(&p("width"), step.width, NonNegative)?;
        self.number(&p("duration"), step.duration, Positive)?;
        self.number(&p("com_height"), step.com_height, Positive)?;
        self.number(&p("swing_height"), step.swing_height, NonNegative)?;
        self.number(&p("foot_yaw_end"), step.foot_yaw_end, Finite)?;
        if let Some(yaw) = step.foot_yaw_start {
            self.number(&p("foot_yaw_start"), yaw, Finite)?;
        }
        self.number(&p("com_bump"), step.com_bump, Finite)?;
        if step.com_height + step.com_bump <= 0.0 {
            return Err(self.bad(
                &p("com_bump"),
                num(step.com_bump),
                format!("puts the CoM at mid-step below the ground (com_height {})", num(step.com_height)),
            ));
        }
        self.number(&p("landing_velocity"), step.landing_velocity, NonPositive)?;
        match &step.zmp {
            ZmpSpec::Fixed(x, y) => {
                self.number(&p("zmp.0"), *x, Finite)?;
                self.number(&p("zmp.1"), *y, Finite)?;
            }
            ZmpSpec::Path { x, y } => {
                for (k, v) in [x.0, x.1].into_iter().enumerate() {
                    self.number(&p(&format!("zmp.x.{k}")), v, Finite)?;
                }
                for (k, v) in [y.0, y.1, y.2].into_iter().enumerate() {
                    self.number(&p(&format!("zmp.y.{k}")), v, Finite)?;
                }
            }
        }
        let (r, pi, yaw) = step.pelvis_end;
        for (k, v) in [r, pi, yaw].into_iter().enumerate() {
            self.number(&p(&format!("pelvis_end.{k}")), v, Finite)?;
        }
        for (j, (_, target)) in step.upper_body.iter().enumerate() {
            match target {
                JointTarget::Constant(v) => self.number(&p(&format!("upper_body[{j}].1.0")), *v, Finite)?,
                JointTarget::Ramp(a, b) => {
                    self.number(&p(&format!("upper_body[{j}].1.0")), *a, Finite)?;
                    self.number(&p(&format!("upper_body[{j}].1.1")), *b, Finite)?;
                }
            }
        }
        Ok(())
    }

    /// Convex, counter-clockwise, at least 3 vertices, the origin strictly inside (the
    /// rules of [`polygon_defect`], placed on the spec's field).
    fn polygon(&self, spec: &GaitSpec) -> Result<(), SpecError> {
        let poly: Vec<[f64; 2]> = spec.sole_polygon.iter().map(|&(x, y)| [x, y]).collect();
        let Some(defect) = polygon_defect(&poly) else { return Ok(()) };
        let show = || {
            let v: Vec<String> = poly.iter().map(|[x, y]| format!("({}, {})", num(*x), num(*y))).collect();
            format!("[{}]", v.join(", "))
        };
        let n = poly.len();
        Err(match defect {
            PolygonDefect::TooFewVertices(_) | PolygonDefect::NotFinite(_) | PolygonDefect::Clockwise => {
                self.bad("sole_polygon", show(), defect.to_string())
            }
            PolygonDefect::NotConvexAt(k) => {
                let [x, y] = poly[k];
                self.error(
                    &format!("sole_polygon[{k}]"),
                    format!("({}, {})", num(x), num(y)),
                    "the polygon is not strictly convex at this vertex (a right turn, or three vertices in line)",
                    accepted("sole_polygon"),
                )
            }
            PolygonDefect::OriginOutside(k) => self.error(
                "sole_polygon",
                show(),
                format!("the origin (the sole frame's origin) is not inside the polygon: the edge from vertex {k} to vertex {} leaves it out", (k + 1) % n),
                accepted("sole_polygon"),
            ),
            PolygonDefect::WindsMoreThanOnce => self.bad("sole_polygon", show(), defect.to_string()),
        })
    }

    fn options(&mut self, spec: &GaitSpec) -> Result<(), SpecError> {
        if spec.model == ReducedModel::Lip && spec.phase != Phase::Time {
            return Err(self.error(
                "phase",
                "Com".into(),
                "the 3D LIP generates the CoM against time",
                "`phase: Time` with `model: Lip`, or `model: Essential` with `phase: Com`",
            ));
        }
        if spec.steps.len() == 2 && spec.solver.symmetry == SymmetryMethod::Mirror {
            return Err(self.error(
                "solver.symmetry",
                "Mirror".into(),
                "two different steps (S1, S2) cannot be the mirror image of each other",
                "`TwoStep` or `MirrorThenTwoStep` with two steps (or a single step with `Mirror`)",
            ));
        }
        for checked in &checked_steps(spec) {
            let step = &*checked.step;
            let cycloid = step.swing == SwingShape::Cycloid;
            let swing = checked.path("swing");
            if spec.phase == Phase::Com && cycloid {
                return Err(self.error(
                    &swing,
                    "Cycloid".into(),
                    "a cycloid is a law of time; with `phase: Com` the trajectories are polynomials of the CoM x",
                    "`swing: Polynomial` with `phase: Com`, or `phase: Time`",
                ));
            }
            if cycloid && spec.impact && checked.owns(&["swing"]) {
                self.warn(
                    "impact",
                    format!(
                        "`impact: true` with `{swing}: Cycloid`: the cycloid lands the swing foot with zero velocity, so the impact changes nothing; use `swing: Polynomial` with a negative `landing_velocity` for an impact"
                    ),
                );
            }
            if cycloid && step.com_bump != 0.0 && checked.owns(&["swing", "com_bump"]) {
                self.warn(
                    &checked.path("com_bump"),
                    format!(
                        "ignored with `swing: Cycloid` (the CoM height stays at com_height); it is {}",
                        num(step.com_bump)
                    ),
                );
            }
            if cycloid && step.landing_velocity != 0.0 && checked.owns(&["swing", "landing_velocity"]) {
                self.warn(
                    &checked.path("landing_velocity"),
                    format!(
                        "ignored with `swing: Cycloid` (the cycloid lands with zero velocity); it is {}",
                        num(step.landing_velocity)
                    ),
                );
            }
            if spec.model == ReducedModel::Lip && step.com_bump != 0.0 && !cycloid {
                self.warn(
                    &checked.path("com_bump"),
                    "the 3D LIP assumes a constant CoM height: with a CoM bump, the LIP's CoM no longer puts the complete model's ZMP where asked".into(),
                );
            }
        }
        Ok(())
    }

    fn robot_names(&self, spec: &GaitSpec, robot: &UrdfRobot) -> Result<(), SpecError> {
        let links: Vec<String> = robot.links.iter().map(|l| l.name.clone()).collect();
        let link = |path: &str, name: &str| -> Result<usize, SpecError> {
            robot
                .link_index(name)
                .ok_or_else(|| self.unknown(path, NameKind::Link, name, "its links", links.clone()))
        };
        let pelvis = link("pelvis", &spec.pelvis)?;
        let sole_link = |side: &str, sole: &SoleFrame| match sole {
            SoleFrame::Frame(name) => link(&format!("soles.{side}"), name).map(|i| (i, name.clone())),
            SoleFrame::Offset { link: name, .. } => {
                link(&format!("soles.{side}.link"), name).map(|i| (i, name.clone()))
            }
        };
        let (left, left_name) = sole_link("left", &spec.soles.left)?;
        let (right, right_name) = sole_link("right", &spec.soles.right)?;
        if left == right {
            return Err(self.error(
                "soles.right",
                format!("{right_name:?}"),
                "the left and right soles are on the same link",
                "a link of the right foot, different from the left sole's",
            ));
        }
        for (side, index, name) in [("left", left, &left_name), ("right", right, &right_name)] {
            if index == pelvis {
                return Err(self.error(
                    "pelvis",
                    format!("{:?}", spec.pelvis),
                    format!("the pelvis is the {side} sole's link `{name}`"),
                    "the link between the legs whose orientation is controlled, e.g. \"body\" on ROMEO",
                ));
            }
        }
        let parent = parent_joints(robot);
        let mut side = vec![0u8; robot.joints.len()];
        for (mark, sole) in [(1u8, left), (2u8, right)] {
            for j in path(robot, &parent, pelvis, sole).1 {
                if let Some(slot) = side.get_mut(j) {
                    *slot = mark;
                }
            }
        }
        let leg = |j: usize| {
            if side.get(j) == Some(&1) {
                Some(("left", &left_name))
            } else if side.get(j) == Some(&2) {
                Some(("right", &right_name))
            } else {
                None
            }
        };
        let movable: Vec<String> = robot
            .joints
            .iter()
            .enumerate()
            .filter(|(j, joint)| joint.kind != JointType::Fixed && leg(*j).is_none())
            .map(|(_, joint)| joint.name.clone())
            .collect();
        let all_joints: Vec<String> = robot.joints.iter().map(|j| j.name.clone()).collect();
        let joint_index = |name: &str| robot.joints.iter().position(|j| j.name == name);
        for checked in &checked_steps(spec) {
            let step = &*checked.step;
            if !checked.owns(&["upper_body"]) {
                continue;
            }
            for (k, (name, _)) in step.upper_body.iter().enumerate() {
                let path = checked.path(&format!("upper_body[{k}]"));
                let Some(j) = joint_index(name) else {
                    return Err(self.unknown(
                        &path,
                        NameKind::Joint,
                        name,
                        "its moving joints off the legs",
                        movable.clone(),
                    ));
                };
                let moving = format!("a moving joint off the legs: {}", movable.join(", "));
                if robot.joints.get(j).is_some_and(|joint| joint.kind == JointType::Fixed) {
                    return Err(self.error(
                        &path,
                        format!("{name:?}"),
                        "a fixed joint has no angle to set",
                        moving,
                    ));
                }
                if let Some((side, sole)) = leg(j) {
                    return Err(self.error(
                        &path,
                        format!("{name:?}"),
                        format!(
                            "a leg joint (on the chain from the pelvis `{}` to the {side} sole `{sole}`): the legs follow from the CoM, the swing sole and the pelvis",
                            spec.pelvis
                        ),
                        moving,
                    ));
                }
                if let Some(first) = step.upper_body.iter().take(k).position(|(n, _)| n == name) {
                    return Err(self.error(
                        &path,
                        format!("{name:?}"),
                        format!(
                            "given twice in this step (also at {})",
                            checked.path(&format!("upper_body[{first}]"))
                        ),
                        "each joint at most once per step",
                    ));
                }
            }
        }
        for (k, (a, b)) in spec.mirror_pairs.iter().enumerate() {
            for (side, name) in [(0, a), (1, b)] {
                if joint_index(name).is_none() {
                    return Err(self.unknown(
                        &format!("mirror_pairs[{k}].{side}"),
                        NameKind::Joint,
                        name,
                        "its joints",
                        all_joints.clone(),
                    ));
                }
            }
            if a == b {
                return Err(self.error(
                    &format!("mirror_pairs[{k}]"),
                    format!("({a:?}, {b:?})"),
                    "a joint paired with itself",
                    "two different joints (\"LeftJoint\", \"RightJoint\")",
                ));
            }
        }
        Ok(())
    }

    fn foot_yaw(&self, spec: &GaitSpec) -> Result<(), SpecError> {
        let n = spec.steps.len();
        for (i, step) in spec.steps.iter().enumerate() {
            let Some(start) = step.foot_yaw_start else { continue };
            let previous = (i + n - 1) % n;
            let Some(expected) = spec.steps.get(previous).map(|s| s.foot_yaw_end) else { continue };
            if (start - expected).abs() > 1e-9 {
                return Err(self.error(
                    &format!("steps[{i}].foot_yaw_start"),
                    num(start),
                    format!(
                        "the swing foot lifts off with the yaw the previous step (steps[{previous}]) lands it with, {} rad (a step's start comes from the exchange)",
                        num(expected)
                    ),
                    format!("`None` or {} (steps[{previous}].foot_yaw_end)", num(expected)),
                ));
            }
        }
        Ok(())
    }

    fn sampling_warnings(&mut self, spec: &GaitSpec) {
        for checked in &checked_steps(spec) {
            let step = &*checked.step;
            if !checked.owns(&["duration"]) {
                continue;
            }
            let r = step.duration / spec.sample_period;
            if (r - r.round()).abs() > 1e-6 * r.max(1.0) {
                self.warn(
                    &checked.path("duration"),
                    format!(
                        "{} s is not a whole number of sample periods ({} s): the last sample of the step falls short of its end",
                        num(step.duration),
                        num(spec.sample_period)
                    ),
                );
            }
        }
    }

    /// Upper-body targets outside the URDF's joint limits (reported by the run, fatal only
    /// with `fail_on.joint_limits`).
    fn limit_warnings(&mut self, spec: &GaitSpec, robot: &UrdfRobot) {
        for checked in &checked_steps(spec) {
            let step = &*checked.step;
            if !checked.owns(&["upper_body"]) {
                continue;
            }
            for (k, (name, target)) in step.upper_body.iter().enumerate() {
                let Some(limits) = robot.joints.iter().find(|j| &j.name == name).and_then(|j| j.limits)
                else {
                    continue;
                };
                let values = match target {
                    JointTarget::Constant(v) => vec![*v],
                    JointTarget::Ramp(a, b) => vec![*a, *b],
                };
                for v in values {
                    if v < limits.lower || v > limits.upper {
                        self.warn(
                            &checked.path(&format!("upper_body[{k}]")),
                            format!(
                                "target {} rad of `{name}` is outside its URDF limits [{}, {}]; reported by the run, fatal with `fail_on.joint_limits`",
                                num(v),
                                num(limits.lower),
                                num(limits.upper)
                            ),
                        );
                    }
                }
            }
        }
    }
}
