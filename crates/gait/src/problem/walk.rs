//! A walk from standing to standing along a footstep plan, typed: what
//! `walking::solve_walk` and `run::generate_walk` take.
//!
//! Phases: an initial double support at rest, then each footstep's single support followed
//! by a double support of its `double_support` duration (0: the paper's instantaneous
//! exchange), the last footstep followed by the final double support that ends at rest.
//!
//! ```
//! use egait_gait::footsteps::{FootstepPlan, StepLimits};
//! use egait_gait::problem::{Step, WalkProblem};
//! use egait_gait::robot::{RobotSetup, WalkingRobot};
//! use egait_gait::{GroundPose, Stance};
//! use egait_rbd::{robots::ROMEO_URDF, urdf::UrdfRobot};
//!
//! let urdf = UrdfRobot::from_str(ROMEO_URDF)?;
//! let robot = WalkingRobot::new(&urdf, &RobotSetup::romeo())?;
//! let limits = StepLimits { max_length: 0.2, width: 0.1, max_turn: 0.3, first_foot: Stance::Left };
//! let plan = FootstepPlan::straight(GroundPose::default(), 0.4, &limits)?;
//! let problem = WalkProblem::builder(robot, plan, Step::new(0.2, 0.1, 0.6, 0.65, 0.0))
//!     .double_support(0.2)
//!     .build()?;
//! // Two steps of 0.2 m and the closing step beside the leading foot.
//! assert_eq!(problem.steps().len(), 3);
//! assert_eq!(problem.phases().len(), 1 + 3 + 2 + 1);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use super::check::{Domain, ProblemError, check_contact, check_names, check_solver, check_step, number};
use super::cost::max_samples;
use super::options::{Contact, Enforce, ImpactModel, SolverOptions};
use super::step::Step;
use crate::footsteps::{FootstepPlan, RelativeStep};
use crate::result::{GroundPose, PhaseSupport, Stance};
use crate::robot::WalkingRobot;
use std::sync::Arc;

/// One footstep's motion: its [`Step`] (duration, CoM height and bump, swing, ZMP, pelvis,
/// upper body; its length, width and landing yaw are the footstep plan's) and the double
/// support that follows it.
#[derive(Clone, Debug, PartialEq)]
pub struct WalkStep {
    /// The single support (written for a right stance, as every [`Step`]; geometry from the
    /// plan).
    pub step: Step,
    /// Duration of the double support after it \[s\] (0: the instantaneous exchange; the last
    /// footstep's is the walk's final double support, [`WalkProblem::end_double_support`]).
    pub double_support: f64,
}

/// One phase of a walk, as planned (before it is solved).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlannedPhase {
    /// Single or double support.
    pub support: PhaseSupport,
    /// The footstep this phase belongs to: the single support of footstep k and the double
    /// support after it have `footstep = k`; the initial double support has `None`.
    pub footstep: Option<usize>,
    /// Duration \[s\].
    pub duration: f64,
    /// The sole Sigma0 is rooted at (a double support: the stance of the next single
    /// support, the final one: the last stance).
    pub stance: Stance,
    /// Both soles in the world, `[left, right]` (in single support, the swing foot's is
    /// where it lifted from).
    pub soles: [GroundPose; 2],
}

/// A walk from standing to standing: the robot, the footstep plan, each footstep's
/// [`WalkStep`], the double supports at both ends, and the options (exchange, solver,
/// contact, sampling, what to enforce). Built with [`WalkProblem::builder`]; every number
/// checked.
#[derive(Clone, Debug)]
pub struct WalkProblem {
    pub(crate) robot: Arc<WalkingRobot>,
    pub(crate) footsteps: FootstepPlan,
    pub(crate) steps: Vec<WalkStep>,
    pub(crate) start_double_support: f64,
    pub(crate) end_double_support: f64,
    pub(crate) impact: ImpactModel,
    pub(crate) solver: SolverOptions,
    pub(crate) contact: Contact,
    pub(crate) sample_period: f64,
    pub(crate) enforce: Enforce,
}

/// The default duration of the double supports at both ends \[s\].
pub const DEFAULT_REST_DOUBLE_SUPPORT: f64 = 1.0;
/// The default duration of the double support between two steps \[s\].
pub const DEFAULT_DOUBLE_SUPPORT: f64 = 0.2;

impl WalkProblem {
    /// A walk of `robot` along `footsteps`, every footstep taking the `template` step (its
    /// length, width and landing yaw replaced by the plan's) until overridden.
    pub fn builder(
        robot: impl Into<Arc<WalkingRobot>>,
        footsteps: FootstepPlan,
        template: Step,
    ) -> WalkProblemBuilder {
        WalkProblemBuilder {
            robot: robot.into(),
            footsteps,
            template,
            double_support: DEFAULT_DOUBLE_SUPPORT,
            overrides: Vec::new(),
            start_double_support: DEFAULT_REST_DOUBLE_SUPPORT,
            end_double_support: DEFAULT_REST_DOUBLE_SUPPORT,
            impact: ImpactModel::default(),
            solver: SolverOptions::walk(),
            contact: Contact::default(),
            sample_period: 1e-3,
            enforce: Enforce::default(),
        }
    }

    /// The same walk with these footstep motions and enforced checks, checked as
    /// [`WalkProblemBuilder::build`] checks (the plan's geometry applied again): an
    /// optimization's or a sweep's trial.
    pub(crate) fn with_steps(
        &self,
        steps: Vec<WalkStep>,
        enforce: Enforce,
    ) -> Result<WalkProblem, ProblemError> {
        let template = steps.first().map_or_else(|| Step::new(0.0, 0.0, 1.0, 1.0, 0.0), |s| s.step.clone());
        let mut builder = WalkProblem::builder(self.robot.clone(), self.footsteps.clone(), template)
            .start_double_support(self.start_double_support)
            .end_double_support(self.end_double_support)
            .impact(self.impact)
            .solver(self.solver.clone())
            .contact(self.contact.clone())
            .sample_period(self.sample_period)
            .enforce(enforce);
        for (i, s) in steps.into_iter().enumerate() {
            builder = builder.footstep(i, s.step, s.double_support);
        }
        builder.build()
    }

    /// The walking robot.
    pub fn robot(&self) -> &WalkingRobot {
        &self.robot
    }
    /// The robot, shared.
    pub fn shared_robot(&self) -> &Arc<WalkingRobot> {
        &self.robot
    }
    /// The footstep plan.
    pub fn footsteps(&self) -> &FootstepPlan {
        &self.footsteps
    }
    /// One [`WalkStep`] per footstep, its geometry the plan's.
    pub fn steps(&self) -> &[WalkStep] {
        &self.steps
    }
    /// Each footstep seen from its stance sole.
    pub fn relative_steps(&self) -> Vec<RelativeStep> {
        self.footsteps.relative_steps()
    }
    /// Duration of the initial double support, at rest at its start \[s\].
    pub fn start_double_support(&self) -> f64 {
        self.start_double_support
    }
    /// Duration of the final double support, at rest at its end \[s\].
    pub fn end_double_support(&self) -> f64 {
        self.end_double_support
    }
    /// What happens when a swing foot lands.
    pub fn impact(&self) -> ImpactModel {
        self.impact
    }
    /// Solver and integrator settings (default [`SolverOptions::walk`]; `segments`: shooting
    /// segments per single support; a double support gets as many as segments of that length
    /// fit in it, at least one).
    pub fn solver(&self) -> &SolverOptions {
        &self.solver
    }
    /// The contact.
    pub fn contact(&self) -> &Contact {
        &self.contact
    }
    /// Sample period of the output \[s\].
    pub fn sample_period(&self) -> f64 {
        self.sample_period
    }
    /// What makes the run fail.
    pub fn enforce(&self) -> Enforce {
        self.enforce
    }
    /// Gravity \[m/s^2\].
    pub fn gravity(&self) -> f64 {
        self.robot.gravity()
    }
    /// Total duration \[s\].
    pub fn duration(&self) -> f64 {
        self.phases().iter().map(|p| p.duration).sum()
    }

    /// The phases in order, with their soles. A double support of duration 0 between two
    /// steps is no phase (the instantaneous exchange).
    pub fn phases(&self) -> Vec<PlannedPhase> {
        let relative = self.footsteps.relative_steps();
        let mut soles = self.footsteps.start();
        let first = relative[0].stance;
        let mut phases = vec![PlannedPhase {
            support: PhaseSupport::Double,
            footstep: None,
            duration: self.start_double_support,
            stance: first,
            soles,
        }];
        let n = self.steps.len();
        for (k, (step, footstep)) in self.steps.iter().zip(self.footsteps.steps()).enumerate() {
            let stance = footstep.foot.other();
            phases.push(PlannedPhase {
                support: PhaseSupport::Single(stance),
                footstep: Some(k),
                duration: step.step.duration,
                stance,
                soles,
            });
            soles[slot(footstep.foot)] = footstep.pose;
            let (duration, rooted) = if k + 1 == n {
                (self.end_double_support, stance)
            } else {
                (step.double_support, footstep.foot)
            };
            if duration > 0.0 {
                phases.push(PlannedPhase {
                    support: PhaseSupport::Double,
                    footstep: Some(k),
                    duration,
                    stance: rooted,
                    soles,
                });
            }
        }
        phases
    }

    /// The same walk with every footstep's displacement scaled by `lambda` (x, y and heading
    /// of the foot, from where it stood before to where it lands): `lambda = 1` is this walk,
    /// smaller ones take shorter steps along the same pattern. `None` when the scaled plan
    /// crosses the feet.
    pub(crate) fn with_footsteps_scaled(&self, lambda: f64) -> Option<WalkProblem> {
        let start = self.footsteps.start();
        let (mut planned, mut scaled) = (start, start);
        let mut steps = Vec::with_capacity(self.footsteps.len());
        for f in self.footsteps.steps() {
            let k = slot(f.foot);
            let (before, after, from) = (planned[k], f.pose, scaled[k]);
            let pose = GroundPose {
                x: from.x + lambda * (after.x - before.x),
                y: from.y + lambda * (after.y - before.y),
                yaw: from.yaw + lambda * (after.yaw - before.yaw),
            };
            planned[k] = after;
            scaled[k] = pose;
            steps.push(crate::footsteps::Footstep { foot: f.foot, pose });
        }
        let footsteps = FootstepPlan::new(start, steps).ok()?;
        let relative = footsteps.relative_steps();
        let mut problem = self.clone();
        for (walk_step, rel) in problem.steps.iter_mut().zip(&relative) {
            walk_step.step = rel.as_right_stance_step().applied_to(&walk_step.step);
        }
        problem.footsteps = footsteps;
        Some(problem)
    }

    /// The point the CoM stands above at rest: midway between the sole origins (under the
    /// ankles) at the start (`end = false`) or at the end, in the world.
    pub fn rest_point(&self, end: bool) -> [f64; 2] {
        let [l, r] = if end { self.footsteps.end() } else { self.footsteps.start() };
        [0.5 * (l.x + r.x), 0.5 * (l.y + r.y)]
    }
}

fn slot(foot: Stance) -> usize {
    match foot {
        Stance::Left => 0,
        Stance::Right => 1,
    }
}

/// Builds a [`WalkProblem`]: the template step for every footstep, overrides per footstep,
/// the double supports and the options; [`WalkProblemBuilder::build`] checks them.
#[derive(Clone, Debug)]
pub struct WalkProblemBuilder {
    robot: Arc<WalkingRobot>,
    footsteps: FootstepPlan,
    template: Step,
    double_support: f64,
    overrides: Vec<(usize, WalkStep)>,
    start_double_support: f64,
    end_double_support: f64,
    impact: ImpactModel,
    solver: SolverOptions,
    contact: Contact,
    sample_period: f64,
    enforce: Enforce,
}

impl WalkProblemBuilder {
    /// The step every footstep takes (its length, width and landing yaw are replaced by the
    /// plan's).
    pub fn template(mut self, step: Step) -> Self {
        self.template = step;
        self
    }
    /// The duration of the double support after every footstep but the last \[s\].
    pub fn double_support(mut self, duration: f64) -> Self {
        self.double_support = duration;
        self
    }
    /// Footstep `index` (from 0) takes `step` and is followed by a double support of
    /// `double_support` seconds instead of the template's.
    pub fn footstep(mut self, index: usize, step: Step, double_support: f64) -> Self {
        self.overrides.push((index, WalkStep { step, double_support }));
        self
    }
    /// Duration of the initial double support \[s\] (> 0: the walk starts at rest).
    pub fn start_double_support(mut self, duration: f64) -> Self {
        self.start_double_support = duration;
        self
    }
    /// Duration of the final double support \[s\] (> 0: the walk ends at rest).
    pub fn end_double_support(mut self, duration: f64) -> Self {
        self.end_double_support = duration;
        self
    }
    /// What happens when a swing foot lands.
    pub fn impact(mut self, impact: ImpactModel) -> Self {
        self.impact = impact;
        self
    }
    /// Solver and integrator settings.
    pub fn solver(mut self, solver: SolverOptions) -> Self {
        self.solver = solver;
        self
    }
    /// The contact.
    pub fn contact(mut self, contact: Contact) -> Self {
        self.contact = contact;
        self
    }
    /// Sample period of the output \[s\].
    pub fn sample_period(mut self, period: f64) -> Self {
        self.sample_period = period;
        self
    }
    /// What makes the run fail.
    pub fn enforce(mut self, enforce: Enforce) -> Self {
        self.enforce = enforce;
        self
    }

    /// Checks everything and builds the problem.
    pub fn build(self) -> Result<WalkProblem, ProblemError> {
        let n = self.footsteps.len();
        if n == 0 {
            return Err(ProblemError::Count { field: "footsteps", value: 0, min: 1, max: usize::MAX });
        }
        let relative = self.footsteps.relative_steps();
        let mut steps: Vec<WalkStep> =
            vec![WalkStep { step: self.template.clone(), double_support: self.double_support }; n];
        for (index, over) in self.overrides {
            if index >= n {
                return Err(ProblemError::Count {
                    field: "footstep override index",
                    value: index,
                    min: 0,
                    max: n - 1,
                });
            }
            steps[index] = over;
        }
        for (walk_step, rel) in steps.iter_mut().zip(&relative) {
            walk_step.step = rel.as_right_stance_step().applied_to(&walk_step.step);
        }
        for (i, s) in steps.iter().enumerate() {
            // The geometry is the plan's, valid by construction: a step may go back (length
            // < 0), and a closing step beside a turned sole has a length of +-1e-17 from
            // rounding, which the periodic gait's `length >= 0` would refuse.
            let motion = Step { length: 0.0, width: 0.0, foot_yaw: 0.0, ..s.step.clone() };
            check_step(i, &motion)?;
            check_names(i, &s.step, &self.robot)?;
            number(|| format!("steps[{i}].double_support"), s.double_support, Domain::NonNegative)?;
            // The last footstep is always followed by the final double support.
            let into_double = i + 1 == n || s.double_support > 0.0;
            let lands_moving =
                s.step.swing.shape == super::SwingShape::Polynomial && s.step.swing.landing_velocity != 0.0;
            if into_double && (lands_moving || self.impact == ImpactModel::Rigid) {
                return Err(ProblemError::Inconsistent(super::Inconsistency::LandingIntoDoubleSupport {
                    step: i,
                }));
            }
        }
        number(|| "start_double_support".into(), self.start_double_support, Domain::Positive)?;
        number(|| "end_double_support".into(), self.end_double_support, Domain::Positive)?;
        let c = &self.contact;
        check_contact(c)?;
        check_solver(&self.solver)?;
        // A single support's ZMP is the step's, exactly, and at the ends of a double support a
        // lone foot carries the whole load: its key points must be inside the sole less the
        // margin (steps are written for a right stance: the right sole's polygon).
        let right_sole = crate::sampling::stance_polygon(&c.sole_polygon, Stance::Right);
        for (i, s) in steps.iter().enumerate() {
            for p in s.step.zmp.key_points() {
                let inside = crate::polygon::depth_or_gap(&right_sole, p) - c.zmp_margin;
                if inside < 0.0 {
                    return Err(ProblemError::Number {
                        field: format!("steps[{i}].zmp ({}, {})", p[0], p[1]),
                        value: inside,
                        rule: "must be inside the sole polygon less the margin (the value: how far inside, m)",
                    });
                }
            }
        }
        let problem = WalkProblem {
            robot: self.robot,
            footsteps: self.footsteps,
            steps,
            start_double_support: self.start_double_support,
            end_double_support: self.end_double_support,
            impact: self.impact,
            solver: self.solver,
            contact: self.contact,
            sample_period: self.sample_period,
            enforce: self.enforce,
        };
        number(|| "sampling.period".into(), problem.sample_period, Domain::Positive)?;
        let shortest = problem.phases().iter().map(|p| p.duration).fold(f64::INFINITY, f64::min);
        if problem.sample_period > shortest {
            return Err(ProblemError::Number {
                field: "sampling.period".into(),
                value: problem.sample_period,
                rule: "must not be longer than the shortest phase",
            });
        }
        let model = problem.robot.left.task.model();
        let phases = problem.phases();
        let samples = phases.iter().fold(0usize, |n, p| {
            n.saturating_add(super::cost::step_samples(p.duration, problem.sample_period))
        });
        let max = max_samples(model.nq(), model.n_bodies());
        if samples > max {
            return Err(ProblemError::TooManySamples {
                samples,
                steps: phases.len(),
                period: problem.sample_period,
                max,
            });
        }
        Ok(problem)
    }
}
