//! The positioned checks of a spec's `optimize` and `sweep` blocks: what they cannot go with
//! (a `walk` block, `model: Lip`), every place (its name, its ZMP form, its joint, each at
//! most once), every bound and sweep value against the step's own number rules, the
//! constraints' numbers and limit overrides and the optimizer's options (the rules of
//! `optimize::error`, placed on the spec's fields), and last the typed
//! [`Optimization`](crate::optimize::Optimization) and [`Sweep`](crate::optimize::Sweep)
//! themselves, so that a spec that passes `egait check` builds them in `egait run` and
//! `egait sweep`.

use super::error::{NameKind, SpecError, closest};
use super::structure::RobotFacts;
use super::types::{GaitSpec, OptimizeSpec, SweepSpec, ZmpSpec};
use super::validate::{Check, CheckedStep, num};
use crate::optimize::{Constraints, MAX_SWEEP_POINTS, Place, PlaceError, Subject};
use crate::problem::{ReducedModel, SwingShape};
use crate::robot::WalkingRobot;
use egait_rbd::urdf::{JointType, UrdfRobot};

/// Every place name but `upper_body.<joint>`, in the order `specs/README.md` lists them.
const PLACE_NAMES: [&str; 15] = [
    "length",
    "width",
    "duration",
    "com_height",
    "com_bump",
    "swing_height",
    "pelvis_end.roll",
    "pelvis_end.pitch",
    "zmp.x",
    "zmp.y",
    "zmp.x0",
    "zmp.x1",
    "zmp.y0",
    "zmp.y1",
    "zmp.y2",
];

/// Most evaluations an optimization may take (`optimize::error::check_options`).
const MAX_EVALUATIONS: usize = 10_000;

/// The accepted place names, in words.
fn place_names_text(spec: &GaitSpec, movable: &[String]) -> String {
    let names: Vec<&str> = if spec.is_walk() {
        // A walk's lengths and widths are its plan's; its double support is a place.
        PLACE_NAMES
            .iter()
            .copied()
            .filter(|n| !matches!(*n, "length" | "width"))
            .chain(["double_support"])
            .collect()
    } else {
        PLACE_NAMES.to_vec()
    };
    format!(
        "a place of the step: {}, or upper_body.<joint> with a moving joint off the legs ({})",
        names.join(", "),
        movable.join(", ")
    )
}

/// A block that varies places: its name and the path of each place's field.
#[derive(Clone, Copy)]
enum Block {
    Optimize,
    Sweep,
}

impl Block {
    fn name(self) -> &'static str {
        match self {
            Block::Optimize => "optimize",
            Block::Sweep => "sweep",
        }
    }
    /// The list the places are written in.
    fn list(self) -> &'static str {
        match self {
            Block::Optimize => "optimize.variables",
            Block::Sweep => "sweep.axes",
        }
    }
}

/// The robot's joints as the places and overrides name them.
struct Joints {
    /// Moving joints off the legs: what `upper_body.<joint>` takes.
    movable: Vec<String>,
    /// Every moving joint: what a limit override takes.
    moving: Vec<String>,
}

impl Joints {
    fn of(urdf: &UrdfRobot, facts: &RobotFacts) -> Joints {
        let moving: Vec<String> =
            urdf.joints.iter().filter(|j| j.kind != JointType::Fixed).map(|j| j.name.clone()).collect();
        let movable =
            moving.iter().filter(|n| !facts.legs.iter().any(|leg| leg.contains(n))).cloned().collect();
        Joints { movable, moving }
    }
}

impl Check<'_> {
    /// `optimize` and `sweep` vary a gait of the essential model: refused with `model: Lip`.
    pub(super) fn optimize_kind(&self, spec: &GaitSpec) -> Result<(), SpecError> {
        for (block, given) in
            [(Block::Optimize, spec.optimize.is_some()), (Block::Sweep, spec.sweep.is_some())]
        {
            if !given {
                continue;
            }
            let name = block.name();
            if spec.model == ReducedModel::Lip {
                return Err(self.error(
                    name,
                    "(...)".into(),
                    "with `model: Lip` the CoM comes from the LIP, blind to the pelvis, swing and upper-body places, and the ZMP it gives on the complete model is not the one asked for: the torques and margins weighed would be those of an approximation",
                    format!("`model: Essential` (the default) with `{name}`"),
                ));
            }
        }
        Ok(())
    }

    /// The `optimize` and `sweep` blocks of a periodic spec on the essential model (after
    /// [`Check::optimize_kind`] and the step checks); `robot` is the robot as the spec sets it
    /// up, with which the typed optimization and sweep are built last.
    pub(super) fn optimize_blocks(
        &self,
        spec: &GaitSpec,
        urdf: &UrdfRobot,
        facts: &RobotFacts,
        robot: WalkingRobot,
    ) -> Result<(), SpecError> {
        if spec.optimize.is_none() && spec.sweep.is_none() {
            return Ok(());
        }
        let joints = Joints::of(urdf, facts);
        if let Some(o) = &spec.optimize {
            self.optimize_block(spec, o, &joints)?;
            self.constraints("optimize.constraints", &o.constraints, urdf, &joints)?;
            self.optimizer_options(o)?;
        }
        if let Some(s) = &spec.sweep {
            self.sweep_block(spec, s, &joints)?;
            self.constraints("sweep.constraints", &s.constraints, urdf, &joints)?;
        }
        self.optimize_builds(spec, robot)
    }

    /// The place named at `path`: a known name, an upper-body joint of the robot, the ZMP
    /// form of every step, and not already given at an earlier index of the block's list.
    fn place(
        &self,
        spec: &GaitSpec,
        block: Block,
        index: usize,
        names: &[&str],
        joints: &Joints,
    ) -> Result<Place, SpecError> {
        let path = format!("{}[{index}].place", block.list());
        let name = names[index];
        let value = format!("{name:?}");
        let place = Place::parse(name).map_err(|_| {
            let suggestion = closest(name, PLACE_NAMES.iter().copied())
                .map(|s| format!(" (did you mean `{s}`?)"))
                .unwrap_or_default();
            self.error(
                &path,
                value.clone(),
                format!("not a place of the step{suggestion}"),
                place_names_text(spec, &joints.movable),
            )
        })?;
        if let Place::Joint(joint) = &place {
            self.place_joint(&path, &value, joint, joints)?;
        }
        if !place.in_step() && !spec.is_walk() {
            return Err(self.error(
                &path,
                value,
                format!("`{name}` is a walk's place: a periodic gait has no double support"),
                place_names_text(spec, &joints.movable),
            ));
        }
        if spec.is_walk() && matches!(place, Place::Length | Place::Width) {
            return Err(self.error(
                &path,
                value,
                format!(
                    "a walk's step `{name}` is its footstep plan's (walk.footsteps), not a number of its step"
                ),
                place_names_text(spec, &joints.movable),
            ));
        }
        for (i, step) in spec.steps.iter().enumerate() {
            if let Err(PlaceError::ZmpForm { needs, .. }) = place.read(&super::problem::step(step)) {
                let (has, others) = match step.zmp {
                    ZmpSpec::Fixed(..) => ("Fixed", "zmp.x, zmp.y"),
                    ZmpSpec::Path { .. } => ("Path", "zmp.x0, zmp.x1, zmp.y0, zmp.y1, zmp.y2"),
                };
                return Err(self.error(
                    &path,
                    value,
                    format!("`{name}` is a place of a {needs} desired ZMP; steps[{i}].zmp is a `{has}`"),
                    format!("with a `{has}` ZMP: {others}"),
                ));
            }
        }
        if place == Place::ComBump && spec.steps.iter().all(|s| s.swing == SwingShape::Cycloid) {
            return Err(self.error(
                &path,
                value,
                "a cycloid swing ignores `com_bump` (the CoM height stays at com_height): there is nothing to vary",
                "`com_bump` with `swing: Polynomial`, or another place",
            ));
        }
        if let Some(first) = names[..index].iter().position(|n| Place::parse(n).as_ref() == Ok(&place)) {
            return Err(self.error(
                &path,
                value,
                format!("given twice (also at {}[{first}].place)", block.list()),
                "each place at most once",
            ));
        }
        Ok(place)
    }

    /// `upper_body.<joint>`: a moving joint of the robot, off the legs.
    fn place_joint(&self, path: &str, value: &str, joint: &str, joints: &Joints) -> Result<(), SpecError> {
        let accept =
            || format!("upper_body.<joint> with a moving joint off the legs: {}", joints.movable.join(", "));
        if joints.movable.iter().any(|n| n == joint) {
            return Ok(());
        }
        let message = if joints.moving.iter().any(|n| n == joint) {
            format!("`{joint}` is a leg joint: the legs follow from the CoM, the swing sole and the pelvis")
        } else {
            let suggestion = closest(joint, joints.movable.iter().map(String::as_str))
                .map(|s| format!(" (did you mean `{s}`?)"))
                .unwrap_or_default();
            format!("the robot has no moving joint named `{joint}`{suggestion}")
        };
        Err(self.error(path, value.into(), message, accept()))
    }

    /// `value` of `place`, written at `path`, keeps every step valid: the step number rules
    /// of [`Check::step_numbers`] on each step with the place set, and a duration no shorter
    /// than the sample period. The rules are intervals (and `com_height + com_bump > 0` is
    /// linear), so a range's two ends stand for all of it.
    fn place_value(&self, spec: &GaitSpec, path: &str, place: &Place, value: f64) -> Result<(), SpecError> {
        if !value.is_finite() {
            return Err(self.bad(path, num(value), "not a finite number"));
        }
        if *place == Place::DoubleSupport {
            // A walk's double support between two footsteps: 0 (the instantaneous exchange)
            // or longer, as `walk.double_support`.
            if value < 0.0 {
                return Err(self.bad(path, num(value), "a double support lasts 0 s or more"));
            }
            return Ok(());
        }
        for (i, step) in spec.steps.iter().enumerate() {
            let mut varied = step.clone();
            // A place of the other ZMP form leaves the step as it is (refused before:
            // [`Check::place`]).
            let _ = varied.set_place(place, value);
            if let Err(SpecError::Field { field, value: at, message, accepted, .. }) =
                self.step_numbers(&CheckedStep::written(i, varied))
            {
                return Err(self.error(
                    path,
                    num(value),
                    format!("makes `{field}` = {}: {message}", at.trim_end_matches(" (default)")),
                    format!("a value with which `{field}` is {accepted}"),
                ));
            }
        }
        if *place == Place::Duration && value < spec.sample_period {
            return Err(self.error(
                path,
                num(value),
                format!("a step shorter than the sample period ({} s)", num(spec.sample_period)),
                format!("a duration of at least sample_period, {} s", num(spec.sample_period)),
            ));
        }
        Ok(())
    }

    fn optimize_block(&self, spec: &GaitSpec, o: &OptimizeSpec, joints: &Joints) -> Result<(), SpecError> {
        if o.variables.is_empty() {
            return Err(self.bad(
                "optimize.variables",
                "[]".into(),
                "an optimization needs at least one variable",
            ));
        }
        let names: Vec<&str> = o.variables.iter().map(|v| v.place.as_str()).collect();
        for (i, v) in o.variables.iter().enumerate() {
            let place = self.place(spec, Block::Optimize, i, &names, joints)?;
            let at = |bound: &str| format!("optimize.variables[{i}].{bound}");
            self.place_value(spec, &at("min"), &place, v.min)?;
            self.place_value(spec, &at("max"), &place, v.max)?;
            if v.min >= v.max {
                return Err(self.bad(&at("max"), num(v.max), format!("must be > min ({})", num(v.min))));
            }
            let start = match (&spec.walk, place == Place::DoubleSupport) {
                (Some(walk), true) => walk.double_support,
                _ => place.read(&super::problem::step(&spec.steps[0])).unwrap_or(f64::NAN),
            };
            let outside = |bound: &str, value: f64, side: &str| {
                self.error(
                    &at(bound),
                    num(value),
                    format!(
                        "the variable starts at the step's value, {} {}, {side} this bound",
                        num(start),
                        place.unit()
                    ),
                    format!("bounds that hold the start value {}: min <= {} <= max", num(start), num(start)),
                )
            };
            if v.min > start {
                return Err(outside("min", v.min, "below"));
            }
            if v.max < start {
                return Err(outside("max", v.max, "above"));
            }
        }
        Ok(())
    }

    /// The optimizer's options in their domains (`optimize::error::check_options`).
    fn optimizer_options(&self, o: &OptimizeSpec) -> Result<(), SpecError> {
        if !(1..=MAX_EVALUATIONS).contains(&o.max_evaluations) {
            return Err(self.bad("optimize.max_evaluations", o.max_evaluations.to_string(), "out of range"));
        }
        if !(o.initial_step > 0.0 && o.initial_step <= 1.0) {
            return Err(self.bad("optimize.initial_step", num(o.initial_step), "out of range"));
        }
        if !(o.tolerance > 0.0 && o.tolerance < o.initial_step) {
            return Err(self.error(
                "optimize.tolerance",
                num(o.tolerance),
                format!("out of range: it must be below initial_step ({})", num(o.initial_step)),
                super::fields::accepted("optimize.tolerance"),
            ));
        }
        if o.restarts > 100 {
            return Err(self.bad("optimize.restarts", o.restarts.to_string(), "out of range"));
        }
        Ok(())
    }

    fn sweep_block(&self, spec: &GaitSpec, s: &SweepSpec, joints: &Joints) -> Result<(), SpecError> {
        let n = s.axes.len();
        if n == 0 || n > 2 {
            return Err(self.bad("sweep.axes", format!("{n} axes"), "a sweep has one or two axes"));
        }
        let names: Vec<&str> = s.axes.iter().map(|a| a.place.as_str()).collect();
        let mut points = 1usize;
        for (i, a) in s.axes.iter().enumerate() {
            let place = self.place(spec, Block::Sweep, i, &names, joints)?;
            let at = |field: &str| format!("sweep.axes[{i}].{field}");
            if a.count == 0 || a.count > MAX_SWEEP_POINTS {
                return Err(self.bad(&at("count"), a.count.to_string(), "out of range"));
            }
            points = points.saturating_mul(a.count);
            if points > MAX_SWEEP_POINTS {
                return Err(self.bad(
                    &at("count"),
                    a.count.to_string(),
                    format!("the sweep would solve {points} points, more than {MAX_SWEEP_POINTS}"),
                ));
            }
            self.place_value(spec, &at("from"), &place, a.from)?;
            // With one value, `to` is not used (but must still be a number).
            if a.count == 1 {
                if !a.to.is_finite() {
                    return Err(self.bad(&at("to"), num(a.to), "not a finite number"));
                }
            } else {
                self.place_value(spec, &at("to"), &place, a.to)?;
            }
        }
        Ok(())
    }

    /// A block's constraints (`optimize::error::check_constraints` and the overrides'
    /// joints, placed): `prefix` is `optimize.constraints` or `sweep.constraints`.
    fn constraints(
        &self,
        prefix: &str,
        c: &Constraints,
        urdf: &UrdfRobot,
        joints: &Joints,
    ) -> Result<(), SpecError> {
        let at = |field: &str| format!("{prefix}.{field}");
        if let Some(m) = c.zmp_margin
            && !(m.is_finite() && (-0.5..=0.5).contains(&m))
        {
            return Err(self.bad(&at("zmp_margin"), num(m), "out of range"));
        }
        if let Some(h) = c.swing_clearance
            && !(h.is_finite() && (0.0..=1.0).contains(&h))
        {
            return Err(self.bad(&at("swing_clearance"), num(h), "out of range"));
        }
        for (k, o) in c.joints.iter().enumerate() {
            let field = |f: &str| at(&format!("joints[{k}].{f}"));
            let Some(joint) = urdf.joints.iter().find(|j| j.name == o.joint && j.kind != JointType::Fixed)
            else {
                return Err(self.unknown(
                    &field("joint"),
                    NameKind::Joint,
                    &o.joint,
                    "its moving joints",
                    joints.moving.clone(),
                ));
            };
            if let Some(first) = c.joints[..k].iter().position(|p| p.joint == o.joint) {
                return Err(self.error(
                    &field("joint"),
                    format!("{:?}", o.joint),
                    format!("overridden already by {}", at(&format!("joints[{first}]"))),
                    "each joint in at most one override (one override may set lower, upper and effort)",
                ));
            }
            for (name, v) in [("lower", o.lower), ("upper", o.upper)] {
                if let Some(v) = v
                    && !v.is_finite()
                {
                    return Err(self.bad(&field(name), num(v), "not a finite number"));
                }
            }
            if let Some(e) = o.effort
                && !(e.is_finite() && e > 0.0)
            {
                return Err(self.bad(&field("effort"), num(e), "must be > 0"));
            }
            let urdf_limits = joint.limits.map(|l| (l.lower, l.upper));
            let lower = o.lower.or(urdf_limits.map(|l| l.0));
            let upper = o.upper.or(urdf_limits.map(|l| l.1));
            if let (Some(lo), Some(hi)) = (lower, upper)
                && (o.lower.is_some() || o.upper.is_some())
                && lo >= hi
            {
                let (name, v, other) = match o.upper {
                    Some(u) => ("upper", u, format!("lower {}", num(lo))),
                    None => ("lower", lo, format!("the URDF's upper limit {}", num(hi))),
                };
                let relation = if name == "upper" { "above" } else { "below" };
                return Err(self.error(
                    &field(name),
                    num(v),
                    format!("`{}` would have no range: {name} must be {relation} {other}", o.joint),
                    super::fields::accepted(&field(name)),
                ));
            }
        }
        Ok(())
    }

    /// The typed optimization and sweep build: whatever their own checks refuse that the
    /// checks above did not place, placed on the block.
    fn optimize_builds(&self, spec: &GaitSpec, robot: WalkingRobot) -> Result<(), SpecError> {
        let field = if spec.optimize.is_some() { "optimize" } else { "sweep" };
        let refused = |field: &str, e: &dyn std::fmt::Display| {
            self.error(
                field,
                "(...)".into(),
                format!("refused when built: {e}"),
                "see specs/README.md, Optimization and sweeps",
            )
        };
        let subject: Subject = if spec.is_walk() {
            spec.walk_on(robot).map_err(|e| refused(field, &e))?.into()
        } else {
            spec.problem_on(robot).map_err(|e| refused(field, &e))?.into()
        };
        spec.optimization(&subject).map_err(|e| refused("optimize", &e))?;
        spec.sweep_of(&subject).map_err(|e| refused("sweep", &e))?;
        Ok(())
    }
}
