//! [`GaitProblem`] and its builder.

use super::check::{ProblemError, check_problem};
use super::options::{Contact, Enforce, ImpactModel, Phase, ReducedModel, Sampling, SolverOptions};
use super::step::Step;
use crate::result::Stance;
use crate::robot::WalkingRobot;
use std::sync::Arc;

/// A periodic gait to find: the robot, one step (a symmetric gait: the next step is its
/// mirror image) or two (an asymmetric gait, e.g. turning), and how to solve and sample it.
///
/// Built with [`GaitProblem::builder`], which checks every number and name, so that the
/// algorithms never see a problem they cannot pose. Cloning is cheap: the robot is shared.
#[derive(Clone, Debug)]
pub struct GaitProblem {
    pub(crate) robot: Arc<WalkingRobot>,
    pub(crate) steps: Vec<Step>,
    pub(crate) first_stance: Stance,
    pub(crate) phase: Phase,
    pub(crate) model: ReducedModel,
    pub(crate) impact: ImpactModel,
    pub(crate) solver: SolverOptions,
    pub(crate) contact: Contact,
    pub(crate) sampling: Sampling,
    pub(crate) enforce: Enforce,
}

impl GaitProblem {
    /// A builder for a gait of `robot` (a [`WalkingRobot`] or an `Arc` of one, to share it
    /// between problems), with the defaults of every option: essential model, time phase,
    /// first stance on the right foot (the paper's), no impact, [`SolverOptions::default`],
    /// [`Contact::default`] (ROMEO's sole), [`Sampling::default`], nothing enforced.
    pub fn builder(robot: impl Into<Arc<WalkingRobot>>) -> GaitProblemBuilder {
        GaitProblemBuilder {
            problem: GaitProblem {
                robot: robot.into(),
                steps: Vec::new(),
                first_stance: Stance::Right,
                phase: Phase::default(),
                model: ReducedModel::default(),
                impact: ImpactModel::default(),
                solver: SolverOptions::default(),
                contact: Contact::default(),
                sampling: Sampling::default(),
                enforce: Enforce::default(),
            },
        }
    }

    /// The robot.
    pub fn robot(&self) -> &WalkingRobot {
        &self.robot
    }
    /// The robot, shared.
    pub fn shared_robot(&self) -> &Arc<WalkingRobot> {
        &self.robot
    }
    /// The cycle's distinct steps (1 or 2), each written for a right stance.
    pub fn steps(&self) -> &[Step] {
        &self.steps
    }
    /// The stance foot of the first step.
    pub fn first_stance(&self) -> Stance {
        self.first_stance
    }
    /// The phase variable.
    pub fn phase(&self) -> Phase {
        self.phase
    }
    /// The reduced model.
    pub fn model(&self) -> ReducedModel {
        self.model
    }
    /// The exchange at landing.
    pub fn impact(&self) -> ImpactModel {
        self.impact
    }
    /// Solver settings.
    pub fn solver(&self) -> &SolverOptions {
        &self.solver
    }
    /// Sole-ground contact.
    pub fn contact(&self) -> &Contact {
        &self.contact
    }
    /// Output sampling.
    pub fn sampling(&self) -> Sampling {
        self.sampling
    }
    /// The violations that fail a run.
    pub fn enforce(&self) -> Enforce {
        self.enforce
    }
    /// Gravity \[m/s^2\] (the robot's, along -z).
    pub fn gravity(&self) -> f64 {
        self.robot.gravity()
    }

    /// The same problem with these steps, sampling and enforced checks, checked as
    /// [`GaitProblemBuilder::build`] checks: an optimization's or a sweep's trial.
    pub(crate) fn with_steps(
        &self,
        steps: Vec<Step>,
        sampling: Sampling,
        enforce: Enforce,
    ) -> Result<GaitProblem, ProblemError> {
        let problem = GaitProblem { steps, sampling, enforce, ..self.clone() };
        check_problem(&problem)?;
        Ok(problem)
    }

    /// The same problem with its refinements scaled by `lambda` (see
    /// [`Step::with_refinements_scaled`]): the continuation's stages.
    pub(crate) fn with_refinements_scaled(&self, lambda: f64) -> GaitProblem {
        let mut p = self.clone();
        p.steps = self.steps.iter().map(|s| s.with_refinements_scaled(lambda)).collect();
        p
    }
}

/// Builds a [`GaitProblem`]; [`GaitProblemBuilder::build`] checks it.
#[derive(Clone, Debug)]
#[must_use = "a builder does nothing until `build` is called"]
pub struct GaitProblemBuilder {
    problem: GaitProblem,
}

impl GaitProblemBuilder {
    /// A symmetric gait: this step, then its mirror image on the other foot.
    pub fn step(mut self, step: Step) -> Self {
        self.problem.steps = vec![step];
        self
    }
    /// An asymmetric gait: `first` on the first stance, `second` on the other foot (both
    /// written for a right stance; the one on the left foot runs mirrored).
    pub fn steps(mut self, first: Step, second: Step) -> Self {
        self.problem.steps = vec![first, second];
        self
    }
    /// The stance foot of the first step.
    pub fn first_stance(mut self, stance: Stance) -> Self {
        self.problem.first_stance = stance;
        self
    }
    /// The phase variable.
    pub fn phase(mut self, phase: Phase) -> Self {
        self.problem.phase = phase;
        self
    }
    /// The reduced model.
    pub fn model(mut self, model: ReducedModel) -> Self {
        self.problem.model = model;
        self
    }
    /// The exchange at landing.
    pub fn impact(mut self, impact: ImpactModel) -> Self {
        self.problem.impact = impact;
        self
    }
    /// Solver settings.
    pub fn solver(mut self, solver: SolverOptions) -> Self {
        self.problem.solver = solver;
        self
    }
    /// Sole-ground contact.
    pub fn contact(mut self, contact: Contact) -> Self {
        self.problem.contact = contact;
        self
    }
    /// Output sampling.
    pub fn sampling(mut self, sampling: Sampling) -> Self {
        self.problem.sampling = sampling;
        self
    }
    /// The violations that fail a run.
    pub fn enforce(mut self, enforce: Enforce) -> Self {
        self.problem.enforce = enforce;
        self
    }

    /// The problem, once every number is in its domain and every name is the robot's.
    pub fn build(self) -> Result<GaitProblem, ProblemError> {
        check_problem(&self.problem)?;
        Ok(self.problem)
    }
}
