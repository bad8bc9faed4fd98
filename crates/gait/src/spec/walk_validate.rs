//! The positioned checks of a walk spec: the fields a walk does not take, the numbers of the
//! `walk` block, the footstep plan (its [`FootstepError`]s placed on the spec's fields), the
//! overrides against the plan, the phases against the sample period and the memory cap, each
//! footstep's span, and last the [`WalkProblem`](crate::problem::WalkProblem)'s own checks, so
//! that a walk that passes `egait check` builds in `egait run`.

use super::error::SpecError;
use super::fields::accepted;
use super::structure::{RobotFacts, left_sole_at_zero_pose};
use super::types::{FootstepsSpec, GaitSpec, StartSpec, WalkSpec};
use super::validate::{Check, num};
use super::walk::{
    PhaseField, Refusal, footstep_field, footstep_plan, override_refusal, phase_durations, walk_conflict,
};
use crate::footsteps::{FootstepError, FootstepPlan};
use crate::problem::cost::{max_samples, step_samples};
use crate::robot::WalkingRobot;
use std::f64::consts::FRAC_PI_2;

impl Check<'_> {
    fn written(&self, path: &str) -> bool {
        self.map.find(self.text, path).is_some_and(|f| f.exact)
    }

    fn refusal(&self, r: Refusal) -> SpecError {
        self.error(&r.field, r.value, r.message, r.accepted)
    }

    /// A walk takes one template step and none of a periodic gait's fields.
    pub(super) fn walk_kind(&self, spec: &GaitSpec) -> Result<(), SpecError> {
        match walk_conflict(spec, |path| self.written(path)) {
            Some(r) => Err(self.refusal(r)),
            None => Ok(()),
        }
    }

    fn finite(&self, path: &str, v: f64) -> Result<(), SpecError> {
        if v.is_finite() { Ok(()) } else { Err(self.bad(path, num(v), "not a finite number")) }
    }

    fn at_least(&self, path: &str, v: f64, positive: bool) -> Result<(), SpecError> {
        self.finite(path, v)?;
        let (ok, rule) = if positive { (v > 0.0, "must be > 0") } else { (v >= 0.0, "must be >= 0") };
        if ok { Ok(()) } else { Err(self.bad(path, num(v), rule)) }
    }

    /// Every number of the `walk` block in its range (the template step's are checked with
    /// the periodic gait's).
    pub(super) fn walk_numbers(&self, spec: &GaitSpec) -> Result<(), SpecError> {
        let Some(walk) = &spec.walk else { return Ok(()) };
        self.at_least("walk.double_support", walk.double_support, false)?;
        self.at_least("walk.start_double_support", walk.start_double_support, true)?;
        self.at_least("walk.end_double_support", walk.end_double_support, true)?;
        if let Some(limits) = &walk.limits {
            if let Some(v) = limits.max_length {
                self.at_least("walk.limits.max_length", v, true)?;
            }
            if let Some(v) = limits.width {
                self.at_least("walk.limits.width", v, true)?;
            }
            if let Some(v) = limits.max_turn {
                self.finite("walk.limits.max_turn", v)?;
                if !(v > 0.0 && v <= FRAC_PI_2) {
                    return Err(self.bad("walk.limits.max_turn", num(v), "out of range"));
                }
            }
        }
        self.footstep_numbers(walk)?;
        for (j, o) in walk.overrides.iter().enumerate() {
            if let Some(d) = o.double_support {
                self.at_least(&format!("walk.overrides[{j}].double_support"), d, false)?;
            }
        }
        Ok(())
    }

    fn footstep_numbers(&self, walk: &WalkSpec) -> Result<(), SpecError> {
        let at = |field: &str| format!("walk.footsteps.{field}");
        match &walk.footsteps {
            FootstepsSpec::Explicit { start, steps } => {
                match start {
                    StartSpec::ZeroPose => {}
                    StartSpec::Width(w) => self.at_least("walk.footsteps.start.0", *w, true)?,
                    StartSpec::Soles { left, right } => {
                        for (side, p) in [("left", left), ("right", right)] {
                            for (k, v) in [("x", p.x), ("y", p.y), ("yaw", p.yaw)] {
                                self.finite(&format!("walk.footsteps.start.{side}.{k}"), v)?;
                            }
                        }
                    }
                }
                if steps.is_empty() {
                    return Err(self.bad(&at("steps"), "[]".into(), "a walk takes at least one footstep"));
                }
                for (i, s) in steps.iter().enumerate() {
                    for (k, v) in [("x", s.x), ("y", s.y), ("yaw", s.yaw)] {
                        self.finite(&format!("walk.footsteps.steps[{i}].{k}"), v)?;
                    }
                }
            }
            FootstepsSpec::Straight { distance } => {
                self.finite(&at("distance"), *distance)?;
                if *distance <= 0.0 {
                    return Err(self.bad(
                        &at("distance"),
                        num(*distance),
                        "a walk takes at least one footstep",
                    ));
                }
            }
            FootstepsSpec::Arc { radius, angle } => {
                self.at_least(&at("radius"), *radius, true)?;
                self.finite(&at("angle"), *angle)?;
                if *angle == 0.0 {
                    return Err(self.bad(&at("angle"), num(*angle), "a walk takes at least one footstep"));
                }
            }
            FootstepsSpec::TurnInPlace { angle } => {
                self.finite(&at("angle"), *angle)?;
                if *angle == 0.0 {
                    return Err(self.bad(&at("angle"), num(*angle), "a walk takes at least one footstep"));
                }
            }
            FootstepsSpec::Waypoints(points) => {
                for (i, &(x, y)) in points.iter().enumerate() {
                    self.finite(&format!("walk.footsteps.0[{i}].0"), x)?;
                    self.finite(&format!("walk.footsteps.0[{i}].1"), y)?;
                }
            }
        }
        Ok(())
    }

    /// The footstep plan, its errors on the spec's fields; the overrides against it.
    pub(super) fn walk_plan(&self, spec: &GaitSpec, robot: &WalkingRobot) -> Result<FootstepPlan, SpecError> {
        let (Some(walk), Some(template)) = (&spec.walk, spec.steps.first()) else {
            return Err(self.bad("walk", "None".into(), "not a walk"));
        };
        let left = left_sole_at_zero_pose(robot);
        let plan =
            footstep_plan(walk, template, [left[0], left[1]]).map_err(|e| self.footstep_error(spec, &e))?;
        if plan.is_empty() {
            return Err(self.bad(
                "walk.footsteps",
                "no footsteps".into(),
                "a walk takes at least one footstep",
            ));
        }
        if let Some(r) = override_refusal(walk, plan.len()) {
            return Err(self.refusal(r));
        }
        Ok(plan)
    }

    /// A [`FootstepError`] on the spec field it is about; its own text says what is accepted.
    fn footstep_error(&self, spec: &GaitSpec, e: &FootstepError) -> SpecError {
        let field = footstep_field(spec, e);
        let text = e.to_string();
        let (message, accept) = match text.split_once("; accepted: ") {
            Some((m, a)) => (m.to_owned(), a.to_owned()),
            None => (text.clone(), accepted(&field).to_owned()),
        };
        let value = match e {
            FootstepError::NotFinite { value, .. } | FootstepError::OutOfRange { value, .. } => num(*value),
            FootstepError::RadiusTooSmall { radius, .. } => num(*radius),
            FootstepError::TooFewWaypoints { count } => format!("{count} point(s)"),
            FootstepError::CoincidentWaypoints { x, y, .. } => format!("({}, {})", num(*x), num(*y)),
            FootstepError::NotAlternating { foot, .. } => foot.name().into(),
            FootstepError::FeetCrossed { lateral, .. } => {
                format!("y = {} m in the other sole's frame", num(*lateral))
            }
            FootstepError::TooManySteps { max } => format!("more than {max} footsteps"),
        };
        self.error(&field, value, message, accept)
    }

    /// The sample period fits the shortest phase, the samples the memory cap; durations that
    /// are no whole number of sample periods are warnings.
    pub(super) fn walk_cost(
        &mut self,
        spec: &GaitSpec,
        plan: &FootstepPlan,
        joints: usize,
        bodies: usize,
    ) -> Result<(), SpecError> {
        let (Some(walk), Some(template)) = (&spec.walk, spec.steps.first()) else { return Ok(()) };
        let phases = phase_durations(walk, template, plan.len());
        let period = spec.sample_period;
        if let Some(&(shortest, field)) = phases.iter().min_by(|a, b| a.0.total_cmp(&b.0))
            && period > shortest
        {
            return Err(self.error(
                "sample_period",
                num(period),
                format!("longer than the shortest phase ({} s, {})", num(shortest), field.path()),
                format!("a finite number in (0, {}] [s]", num(shortest)),
            ));
        }
        let samples = phases.iter().fold(0usize, |n, &(d, _)| n.saturating_add(step_samples(d, period)));
        let max = max_samples(joints, bodies);
        if samples > max {
            let total: f64 = phases.iter().map(|p| p.0).sum();
            let needed = total / (max as f64 - phases.len() as f64).max(1.0);
            return Err(self.error(
                "sample_period",
                num(period),
                format!(
                    "the walk's {} phases ({} footsteps, {:.3} s) make {samples} samples at {} s; a run holds at most {max} on this robot",
                    phases.len(),
                    plan.len(),
                    total,
                    num(period)
                ),
                format!("a sample_period of at least {:.3e} s, or fewer footsteps", needed),
            ));
        }
        let mut warned = Vec::new();
        for &(d, field) in &phases {
            let r = d / period;
            // Single-support durations are warned about with the steps' (`sampling_warnings`).
            if matches!(field, PhaseField::Single(_)) || warned.contains(&field) {
                continue;
            }
            if (r - r.round()).abs() > 1e-6 * r.max(1.0) {
                warned.push(field);
                {
                    self.warn(
                        &field.path(),
                        format!(
                            "{} s is not a whole number of sample periods ({} s): the last sample of the phase falls short of its end",
                            num(d),
                            num(period)
                        ),
                    );
                }
            }
        }
        Ok(())
    }

    /// Each footstep lands within the legs' span of its stance sole.
    pub(super) fn walk_reach(
        &self,
        spec: &GaitSpec,
        plan: &FootstepPlan,
        facts: &RobotFacts,
    ) -> Result<(), SpecError> {
        let reach = facts.sole_reach;
        if !reach.is_finite() {
            return Ok(());
        }
        let explicit =
            matches!(spec.walk.as_ref().map(|w| &w.footsteps), Some(FootstepsSpec::Explicit { .. }));
        for (k, step) in plan.relative_steps().iter().enumerate() {
            let span = step.length.hypot(step.width);
            if span <= reach {
                continue;
            }
            let field = if explicit {
                format!("walk.footsteps.steps[{k}]")
            } else {
                let given = spec.walk.as_ref().and_then(|w| w.limits).unwrap_or_default();
                let long = step.length.abs() >= step.width;
                match (long, given.max_length.is_some(), given.width.is_some()) {
                    (true, true, _) => "walk.limits.max_length".into(),
                    (true, false, _) => "steps[0].length".into(),
                    (false, _, true) => "walk.limits.width".into(),
                    (false, _, false) => "steps[0].width".into(),
                }
            };
            return Err(self.error(
                &field,
                format!("footstep {k}: length {}, width {}", num(step.length), num(step.width)),
                format!(
                    "footstep {k} would land {span:.3} m from its stance sole; the legs span at most {reach:.3} m from sole to sole, straight"
                ),
                format!("footsteps with sqrt(length^2 + width^2) < {reach:.3} m from their stance sole"),
            ));
        }
        Ok(())
    }

    /// The walk problem builds: whatever its own checks refuse that the checks above did not
    /// place, placed on `walk`.
    pub(super) fn walk_builds(&self, spec: &GaitSpec, robot: WalkingRobot) -> Result<(), SpecError> {
        match spec.walk_on(robot) {
            Ok(_) => Ok(()),
            Err(e) => Err(self.error(
                "walk",
                "(...)".into(),
                format!("the walk problem refuses it: {e}"),
                "a walk the problem's checks accept (see specs/README.md)",
            )),
        }
    }
}
