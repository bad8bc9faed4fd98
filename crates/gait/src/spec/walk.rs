//! From a walk spec to the typed [`WalkProblem`]: the footstep plan (explicit or generated),
//! the template step and its per-footstep overrides, and what a walk refuses (the fields of
//! a periodic gait). [`GaitSpec::to_run`] is the one entry point for either kind of spec.

use super::problem::{BuildError, contact, impact, step};
use super::structure::left_sole_at_zero_pose;
use super::types::{FootstepsSpec, GaitSpec, PoseSpec, StartSpec, StepSpec, WalkSpec, defaults};
use crate::footsteps::{Footstep, FootstepError, FootstepPlan, StepLimits, standing_soles};
use crate::problem::{GaitProblem, Phase, ReducedModel, SolverOptions, WalkProblem};
use crate::result::{GroundPose, Stance};
use crate::robot::WalkingRobot;
use egait_rbd::urdf::UrdfRobot;
use std::sync::Arc;

/// What a spec describes, ready for the algorithms: a periodic gait or a walk.
#[derive(Clone, Debug)]
pub enum SpecProblem {
    /// The periodic gait (no `walk` block): `run::generate`.
    Periodic(GaitProblem),
    /// A walk from standing to standing: `run::generate_walk`.
    Walk(WalkProblem),
}

/// A field a walk cannot take as it is: where, what and what would do.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Refusal {
    pub field: String,
    pub value: String,
    pub message: String,
    pub accepted: String,
}

impl From<Refusal> for BuildError {
    fn from(r: Refusal) -> BuildError {
        BuildError::Walk { field: r.field, value: r.value, message: r.message, accepted: r.accepted }
    }
}

impl GaitSpec {
    /// Whether the spec is a walk (it has a `walk` block).
    pub fn is_walk(&self) -> bool {
        self.walk.is_some()
    }

    /// The problem the spec describes, on `urdf` (the robot the spec names, loaded): a
    /// periodic gait without a `walk` block, a walk with one.
    ///
    /// ```
    /// use egait_gait::spec::{SpecProblem, load_spec};
    ///
    /// let specs = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../specs");
    /// let (spec, urdf, _) = load_spec(&specs.join("romeo_walk.ron"))?;
    /// let SpecProblem::Walk(walk) = spec.to_run(&urdf)? else { panic!("a walk") };
    /// assert_eq!(walk.footsteps().len(), 10);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn to_run(&self, urdf: &UrdfRobot) -> Result<SpecProblem, BuildError> {
        let robot = WalkingRobot::new(urdf, &self.robot_setup())?;
        if self.is_walk() {
            Ok(SpecProblem::Walk(self.walk_on(robot)?))
        } else {
            Ok(SpecProblem::Periodic(self.problem_on(robot)?))
        }
    }

    /// The walk the spec describes, on a robot already set up (its set-up stands, as in
    /// [`GaitSpec::problem_on`]). Refuses a spec without a `walk` block and the fields of a
    /// periodic gait ([`BuildError::Walk`]), a plan that cannot be made
    /// ([`BuildError::Footsteps`]) and whatever [`WalkProblem`]'s own checks refuse.
    pub fn walk_on(&self, robot: impl Into<Arc<WalkingRobot>>) -> Result<WalkProblem, BuildError> {
        let robot = robot.into();
        let Some(walk) = &self.walk else { return Err(BuildError::NotAWalk) };
        if let Some(refusal) = walk_conflict(self, |_| false) {
            return Err(refusal.into());
        }
        let template = &self.steps[0];
        let left = left_sole_at_zero_pose(&robot);
        let plan = footstep_plan(walk, template, [left[0], left[1]])
            .map_err(|source| BuildError::Footsteps { field: footstep_field(self, &source), source })?;
        if let Some(refusal) = override_refusal(walk, plan.len()) {
            return Err(refusal.into());
        }
        let mut builder = WalkProblem::builder(robot, plan, step(template))
            .double_support(walk.double_support)
            .start_double_support(walk.start_double_support)
            .end_double_support(walk.end_double_support);
        for o in &walk.overrides {
            let double_support = o.double_support.unwrap_or(walk.double_support);
            builder = builder.footstep(o.footstep, step(&o.applied_to(template)), double_support);
        }
        Ok(builder
            .impact(impact(self.impact))
            .solver(self.solver.clone())
            .contact(contact(self))
            .sample_period(self.sample_period)
            .enforce(self.fail_on)
            .build()?)
    }
}

/// The limits a generated plan walks within: each field given, or its default (the template
/// step's length and width, [`defaults::max_turn`], the left foot first).
pub(super) fn limits(walk: &WalkSpec, template: &StepSpec) -> StepLimits {
    let given = walk.limits.unwrap_or_default();
    StepLimits {
        max_length: given.max_length.unwrap_or(template.length),
        width: given.width.unwrap_or(template.width),
        max_turn: given.max_turn.unwrap_or_else(defaults::max_turn),
        first_foot: given.first_foot.unwrap_or(Stance::Left),
    }
}

/// The footstep plan of a walk; `zero_pose_left` is the left sole's (x, y) in the right
/// sole's frame at the robot's zero pose (the default start of an explicit plan).
pub(super) fn footstep_plan(
    walk: &WalkSpec,
    template: &StepSpec,
    zero_pose_left: [f64; 2],
) -> Result<FootstepPlan, FootstepError> {
    let origin = GroundPose::default();
    let limits = limits(walk, template);
    match &walk.footsteps {
        FootstepsSpec::Explicit { start, steps } => {
            let start = match start {
                StartSpec::ZeroPose => {
                    let [x, y] = zero_pose_left;
                    [
                        GroundPose { x: 0.5 * x, y: 0.5 * y, yaw: 0.0 },
                        GroundPose { x: -0.5 * x, y: -0.5 * y, yaw: 0.0 },
                    ]
                }
                StartSpec::Width(width) => standing_soles(&origin, *width),
                StartSpec::Soles { left, right } => [pose(left), pose(right)],
            };
            let steps = steps
                .iter()
                .map(|s| Footstep { foot: s.foot, pose: GroundPose { x: s.x, y: s.y, yaw: s.yaw } })
                .collect();
            FootstepPlan::new(start, steps)
        }
        FootstepsSpec::Straight { distance } => FootstepPlan::straight(origin, *distance, &limits),
        FootstepsSpec::Arc { radius, angle } => FootstepPlan::arc(origin, *radius, *angle, &limits),
        FootstepsSpec::TurnInPlace { angle } => FootstepPlan::turn_in_place(origin, *angle, &limits),
        FootstepsSpec::Waypoints(points) => {
            let points: Vec<[f64; 2]> = points.iter().map(|&(x, y)| [x, y]).collect();
            FootstepPlan::waypoints(&points, &limits)
        }
    }
}

fn pose(p: &PoseSpec) -> GroundPose {
    GroundPose { x: p.x, y: p.y, yaw: p.yaw }
}

/// The spec field a [`FootstepError`] is about (`walk.footsteps.steps[3]`,
/// `walk.limits.max_length`, or `steps[0].length` when that limit is the template's).
pub(super) fn footstep_field(spec: &GaitSpec, e: &FootstepError) -> String {
    let given = spec.walk.as_ref().and_then(|w| w.limits).unwrap_or_default();
    let limit = |name: &str| -> String {
        let written = match name {
            "max_length" => given.max_length.is_some(),
            "width" => given.width.is_some(),
            _ => true,
        };
        match (written, name) {
            (false, "max_length") => "steps[0].length".into(),
            (false, _) => "steps[0].width".into(),
            _ => format!("walk.limits.{name}"),
        }
    };
    let named = |field: &str| -> String {
        if let Some(name) = field.strip_prefix("limits.") {
            return limit(name);
        }
        if let Some(rest) = field.strip_prefix("waypoints") {
            // `waypoints[2].x` -> `walk.footsteps.0[2].0`.
            let rest = rest.replace(".x", ".0").replace(".y", ".1");
            return format!("walk.footsteps.0{rest}");
        }
        if let Some(rest) = field.strip_prefix("steps") {
            return format!("walk.footsteps.steps{}", rest.replace(".pose", ""));
        }
        match field {
            "start[0].x" | "start[0].y" | "start[0].yaw" => {
                format!("walk.footsteps.start.left{}", &field["start[0]".len()..])
            }
            "start[1].x" | "start[1].y" | "start[1].yaw" => {
                format!("walk.footsteps.start.right{}", &field["start[1]".len()..])
            }
            "start" => "walk.footsteps.start".into(),
            "distance" | "radius" | "angle" => format!("walk.footsteps.{field}"),
            _ => "walk.footsteps".into(),
        }
    };
    match e {
        FootstepError::NotFinite { field, .. } => named(field),
        FootstepError::OutOfRange { field, .. } => named(field),
        FootstepError::RadiusTooSmall { .. } => "walk.footsteps.radius".into(),
        FootstepError::TooFewWaypoints { .. } => "walk.footsteps.0".into(),
        FootstepError::CoincidentWaypoints { index, .. } => format!("walk.footsteps.0[{index}]"),
        FootstepError::NotAlternating { index, .. } => format!("walk.footsteps.steps[{index}].foot"),
        FootstepError::FeetCrossed { field, .. } => named(field),
        FootstepError::TooManySteps { .. } => "walk.footsteps".into(),
    }
}

/// The first field of `spec` that only a periodic gait takes, or that the footstep plan
/// owns, as a [`Refusal`]; `written(path)` says whether a field at its default value is
/// written in the text (a written default is refused too: it says something the walk would
/// not do). `None` for a periodic spec.
pub(super) fn walk_conflict(spec: &GaitSpec, written: impl Fn(&str) -> bool) -> Option<Refusal> {
    let walk = spec.walk.as_ref()?;
    let refuse = |field: &str, value: String, message: &str, accepted: &str| {
        Some(Refusal { field: field.into(), value, message: message.into(), accepted: accepted.into() })
    };
    if spec.steps.len() != 1 {
        return refuse(
            "steps",
            format!("{} steps", spec.steps.len()),
            "a walk takes one template step, the motion of every footstep (the footstep plan gives each one's length, width and turn)",
            "one step; per-footstep changes in `walk.overrides`",
        );
    }
    if spec.model == ReducedModel::Lip {
        return refuse(
            "model",
            "Lip".into(),
            "a walk is solved on the essential model (the ZMP exact on the complete model)",
            "`Essential` (or leave `model` out)",
        );
    }
    if spec.phase == Phase::Com {
        return refuse(
            "phase",
            "Com".into(),
            "a walk's trajectories are functions of time (its double supports have no CoM abscissa)",
            "`Time` (or leave `phase` out)",
        );
    }
    if spec.output_steps != defaults::output_steps() || written("output_steps") {
        return refuse(
            "output_steps",
            spec.output_steps.to_string(),
            "a walk's output is the whole walk, from standing to standing",
            "no `output_steps` in a walk (the footstep plan says how many steps)",
        );
    }
    if spec.solver.symmetry != SolverOptions::default().symmetry || written("solver.symmetry") {
        return refuse(
            "solver.symmetry",
            format!("{:?}", spec.solver.symmetry),
            "the symmetry of a periodic orbit; a walk has none to exploit",
            "no `solver.symmetry` in a walk",
        );
    }
    if spec.first_stance != defaults::first_stance() || written("first_stance") {
        return refuse(
            "first_stance",
            spec.first_stance.name().into(),
            "in a walk the footstep plan says which foot moves first",
            "no `first_stance` in a walk: `walk.limits.first_foot` for a generated plan, the first footstep's `foot` for an explicit one",
        );
    }
    let template = &spec.steps[0];
    if let Some(yaw) = template.foot_yaw_start {
        return refuse(
            "steps[0].foot_yaw_start",
            super::validate::num(yaw),
            "in a walk the footstep plan gives every sole's yaw",
            "no `foot_yaw_start` in a walk's template step",
        );
    }
    if template.foot_yaw_end != 0.0 || written("steps[0].foot_yaw_end") {
        return refuse(
            "steps[0].foot_yaw_end",
            super::validate::num(template.foot_yaw_end),
            "in a walk the footstep plan gives every landing yaw",
            "no `foot_yaw_end` in a walk's template step (a turn: `Arc`, `TurnInPlace`, `Waypoints` or explicit yaws)",
        );
    }
    if walk.limits.is_some() && matches!(walk.footsteps, FootstepsSpec::Explicit { .. }) {
        return refuse(
            "walk.limits",
            "given".into(),
            "limits bound the steps of a generated plan; explicit footsteps are taken as written",
            "no `limits` with `Explicit(...)`; or a generated plan: `Straight`, `Arc`, `TurnInPlace`, `Waypoints`",
        );
    }
    None
}

/// The first override that cannot apply to a plan of `footsteps` footsteps: an index past
/// the last footstep, a footstep overridden twice, a double support after the last
/// footstep (that is the final double support).
pub(super) fn override_refusal(walk: &WalkSpec, footsteps: usize) -> Option<Refusal> {
    for (j, o) in walk.overrides.iter().enumerate() {
        if o.footstep >= footsteps {
            return Some(Refusal {
                field: format!("walk.overrides[{j}].footstep"),
                value: o.footstep.to_string(),
                message: format!("the plan has {footsteps} footsteps"),
                accepted: format!("a footstep index from 0 to {}", footsteps.saturating_sub(1)),
            });
        }
        if let Some(first) = walk.overrides[..j].iter().position(|p| p.footstep == o.footstep) {
            return Some(Refusal {
                field: format!("walk.overrides[{j}].footstep"),
                value: o.footstep.to_string(),
                message: format!("footstep {} is overridden already by walk.overrides[{first}]", o.footstep),
                accepted: "each footstep in at most one override (one override may set several fields)"
                    .into(),
            });
        }
        if let Some(ds) = o.double_support
            && o.footstep + 1 == footsteps
        {
            return Some(Refusal {
                field: format!("walk.overrides[{j}].double_support"),
                value: super::validate::num(ds),
                message: "the last footstep is followed by the final double support".into(),
                accepted: "`walk.end_double_support` for the final double support; `double_support` on the other footsteps"
                    .into(),
            });
        }
    }
    None
}

/// Where a phase's duration is written in a walk spec.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum PhaseField {
    /// `walk.start_double_support`.
    Start,
    /// A single support: `steps[0].duration`, or that of `walk.overrides[j]`.
    Single(Option<usize>),
    /// A double support between two steps: `walk.double_support`, or that of
    /// `walk.overrides[j]`.
    Double(Option<usize>),
    /// `walk.end_double_support`.
    End,
}

impl PhaseField {
    /// The spec field.
    pub(super) fn path(self) -> String {
        match self {
            PhaseField::Start => "walk.start_double_support".into(),
            PhaseField::End => "walk.end_double_support".into(),
            PhaseField::Single(None) => "steps[0].duration".into(),
            PhaseField::Single(Some(j)) => format!("walk.overrides[{j}].duration"),
            PhaseField::Double(None) => "walk.double_support".into(),
            PhaseField::Double(Some(j)) => format!("walk.overrides[{j}].double_support"),
        }
    }
}

/// The phases of a walk of `footsteps` footsteps, in order, as [`WalkProblem::phases`] makes
/// them (a double support of 0 between two steps is no phase): each one's duration and where
/// it is written. The overrides must fit the plan ([`override_refusal`]).
pub(super) fn phase_durations(
    walk: &WalkSpec,
    template: &StepSpec,
    footsteps: usize,
) -> Vec<(f64, PhaseField)> {
    let mut by_footstep: Vec<Option<usize>> = vec![None; footsteps];
    for (j, o) in walk.overrides.iter().enumerate() {
        if let Some(slot) = by_footstep.get_mut(o.footstep) {
            *slot = Some(j);
        }
    }
    let mut phases = vec![(walk.start_double_support, PhaseField::Start)];
    for (k, over) in by_footstep.iter().enumerate() {
        let o = over.map(|j| &walk.overrides[j]);
        match o.and_then(|o| o.duration) {
            Some(d) => phases.push((d, PhaseField::Single(*over))),
            None => phases.push((template.duration, PhaseField::Single(None))),
        }
        if k + 1 == footsteps {
            phases.push((walk.end_double_support, PhaseField::End));
        } else {
            let (d, field) = match o.and_then(|o| o.double_support) {
                Some(d) => (d, PhaseField::Double(*over)),
                None => (walk.double_support, PhaseField::Double(None)),
            };
            if d > 0.0 {
                phases.push((d, field));
            }
        }
    }
    phases
}

impl From<&SpecProblem> for crate::optimize::Subject {
    /// The gait an optimization or a sweep of the spec varies (a clone: the robot is shared).
    fn from(p: &SpecProblem) -> crate::optimize::Subject {
        match p {
            SpecProblem::Periodic(p) => p.into(),
            SpecProblem::Walk(w) => w.into(),
        }
    }
}
