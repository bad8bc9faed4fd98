//! The residual of the periodic cycle by multiple shooting: the step starts (exchange from
//! the previous step's end, plan, essential model), the segment integration, the warm-start
//! caches, and the continuity and periodicity residuals (see the module [`super`]).

mod jacobian;
mod segments;

use super::budget::Budget;
use super::error::{Infeasible, SearchError};
use super::layout::UnknownsLayout;
use super::newton::{self, Interrupt, NewtonFailure, NewtonOptions, NewtonSolution, Residual};
use super::step::{EvaluatedStep, StepStart};
use crate::exchange::exchange;
use crate::guess::{bent_knee_guess, solve_with_continuation};
use crate::plan::{StanceStep, StepPlan, plan_step};
use crate::problem::Phase;
use crate::robot::WalkingRobot;
use crate::symmetry::mirror_state;
use egait_essential::ode::Options;
use egait_essential::{EssentialModel, StepEnd, StepSolution, integrate_step};
use egait_kinematics::{IkOptions, JointLimitPolicy, TaskData, joint_velocities};
use faer::Mat;
use std::sync::atomic::{AtomicUsize, Ordering};

/// How the cycle closes onto itself: which step comes before its first.
#[derive(Clone, Debug)]
pub(crate) enum CycleClosure {
    /// One step, whose previous step is its mirror image: this is that mirrored step's
    /// definition (the exchange runs from the other stance's real model at the mirrored end
    /// state).
    Mirror(StanceStep),
    /// The steps in order, each on its real stance model; the last closes onto the first.
    Sequence,
}

/// The periodic cycle's multiple shooting: its unknowns ([`UnknownsLayout`]), their
/// residual ([`Residual`]), and Newton's method on it ([`PeriodicShooting::solve`]).
///
/// "Periodic" tells it from the shooting of a walk that does not close onto itself.
pub(crate) struct PeriodicShooting<'a> {
    robot: &'a WalkingRobot,
    /// The steps of the cycle, resolved for their stances.
    steps: Vec<StanceStep>,
    closure: CycleClosure,
    impact: bool,
    layout: UnknownsLayout,
    ode: Options,
    ik: IkOptions,
    /// IK warm start of the configuration before each step's exchange (updated by every
    /// evaluation, accepted or not).
    end_warm_starts: Vec<Vec<f64>>,
    /// Per step, per segment IK warm starts from the last accepted evaluation.
    segment_warm_starts: Vec<Vec<Vec<f64>>>,
    /// When [`PeriodicShooting::solve`] must give up.
    budget: Budget,
    /// Right-hand-side evaluations of every segment integrated so far (residuals and
    /// Jacobian columns alike; atomic so that columns may run in parallel).
    rhs_evaluations: AtomicUsize,
}

impl<'a> PeriodicShooting<'a> {
    /// A cycle of `steps` (1 for a mirror cycle), each cut into `segments` shooting segments.
    pub(crate) fn new(
        robot: &'a WalkingRobot,
        steps: Vec<StanceStep>,
        closure: CycleClosure,
        impact: bool,
        segments: usize,
        ode: Options,
    ) -> PeriodicShooting<'a> {
        let ik = IkOptions {
            joint_limits: JointLimitPolicy::default(),
            estimate_condition: false,
            ..IkOptions::default()
        };
        // The first IK seed before the exchange into step k: the bent-knee pose of the
        // mirrored step for a mirror cycle, of step k's own definition for a sequence.
        let end_warm_starts = steps
            .iter()
            .map(|d| {
                let seed_def = match &closure {
                    CycleClosure::Mirror(mirrored) => mirrored,
                    CycleClosure::Sequence => d,
                };
                bent_knee_guess(&robot.stance(seed_def.stance).task, &seed_def.joint_end)
            })
            .collect();
        let segment_warm_starts = vec![Vec::new(); steps.len()];
        let layout = UnknownsLayout::new(steps.len(), segments);
        PeriodicShooting {
            robot,
            steps,
            closure,
            impact,
            layout,
            ode,
            ik,
            end_warm_starts,
            segment_warm_starts,
            budget: Budget::unlimited(),
            rhs_evaluations: AtomicUsize::new(0),
        }
    }

    /// The same cycle, its [`PeriodicShooting::solve`] bounded by `budget`.
    pub(crate) fn with_budget(mut self, budget: Budget) -> PeriodicShooting<'a> {
        self.budget = budget;
        self
    }

    /// Number of unknowns.
    pub(crate) fn n_unknowns(&self) -> usize {
        self.layout.len()
    }

    /// The previous step of step k and its end state, in its own Sigma0.
    fn previous(&self, unknowns: &[f64], k: usize) -> (&StanceStep, [f64; 4]) {
        let end = match &self.closure {
            CycleClosure::Mirror(_) => mirror_state(self.layout.end_state(unknowns, k)),
            CycleClosure::Sequence => {
                self.layout.end_state(unknowns, (k + self.steps.len() - 1) % self.steps.len())
            }
        };
        (self.previous_def(k), end)
    }

    /// Node times of step k: `t_j = j T / K`.
    fn node_time(&self, k: usize, j: usize) -> f64 {
        self.steps[k].duration * j as f64 / self.layout.segments() as f64
    }

    /// Exchange into step k and plan it (the IK before the exchange from, and into, the
    /// step's kept warm start).
    pub(crate) fn start_step(&mut self, unknowns: &[f64], k: usize) -> Result<StepStart, Infeasible> {
        let mut warm = std::mem::take(&mut self.end_warm_starts[k]);
        let start = self.start_step_from(unknowns, k, &mut warm);
        self.end_warm_starts[k] = warm;
        start
    }

    /// Exchange into step k and plan it, the IK before the exchange from `end_warm` (which
    /// takes its solution when the exchange's joint state is found).
    fn start_step_from(
        &self,
        unknowns: &[f64],
        k: usize,
        end_warm: &mut [f64],
    ) -> Result<StepStart, Infeasible> {
        let (prev_def, prev_end) = self.previous(unknowns, k);
        let prev = self.robot.stance(prev_def.stance);
        let this = self.robot.stance(self.steps[k].stance);
        let (xi, xi_dot) = prev_def.end_task_state(&prev.task, prev_end);
        let mut tdata = TaskData::new(&prev.task);
        let mut q = end_warm.to_vec();
        solve_with_continuation(&prev.task, &mut tdata, &xi, &mut q, &self.ik)
            .map_err(|source| Infeasible::EndConfiguration { step: k, source: Box::new(source) })?;
        let mut qd = vec![0.0; q.len()];
        joint_velocities(&prev.task, &mut tdata, &xi_dot, &mut qd)
            .map_err(|source| Infeasible::EndVelocity { step: k, source })?;
        end_warm.copy_from_slice(&q);
        let ex = exchange(prev, this, &q, &qd, self.impact)
            .map_err(|source| Infeasible::Exchange { step: k, source })?;
        let plan = plan_step(&self.steps[k], &this.task, &ex.post, self.layout.end_state(unknowns, k))
            .map_err(|source| Infeasible::Trajectory { step: k, source })?;
        let model = EssentialModel::new(this.task.clone(), plan.desired.clone(), plan.zmp.clone())
            .map_err(|source| Infeasible::Model { step: k, source: Box::new(source) })?;
        Ok(StepStart { exchange: ex, plan, model, q_before: q, qd_before: qd })
    }

    /// The definition of the step before step k (for a mirror cycle, the mirrored step).
    fn previous_def(&self, k: usize) -> &StanceStep {
        match &self.closure {
            CycleClosure::Mirror(mirrored) => mirrored,
            CycleClosure::Sequence => &self.steps[(k + self.steps.len() - 1) % self.steps.len()],
        }
    }

    /// Integrates segment j of an evaluated step from `start` with IK warm start `warm`;
    /// returns the solution and the warm start for the next segment.
    fn integrate_segment(
        &self,
        k: usize,
        j: usize,
        model: &EssentialModel,
        plan: &StepPlan,
        start: [f64; 4],
        warm: &[f64],
    ) -> Result<(StepSolution, Vec<f64>), Infeasible> {
        let mut data = model.data(warm);
        let t0 = self.node_time(k, j);
        let last = j + 1 == self.layout.segments();
        let end = match (last, plan.end) {
            (true, end) => end,
            (false, _) => StepEnd::Time(self.node_time(k, j + 1)),
        };
        let sol = integrate_step(model, &mut data, &plan.external, t0, start, end, &self.ode)
            .map_err(|source| Infeasible::Integration { step: k, segment: j, source: Box::new(source) })?;
        self.rhs_evaluations.fetch_add(sol.solution.stats().rhs_evaluations, Ordering::Relaxed);
        if let (true, StepEnd::ComX { x_end, .. }) = (last, plan.end)
            && !sol.reached_end
        {
            return Err(Infeasible::EndNotReached { step: k, x_end, x_reached: sol.end_state()[0] });
        }
        Ok((sol, data.q))
    }

    /// The residual block of segment j of step k: continuity with the next node or, for the
    /// last segment, the step's end against `e_k`.
    fn segment_residual(&self, unknowns: &[f64], k: usize, j: usize, sol: &StepSolution) -> [f64; 4] {
        let end = sol.end_state();
        if j + 1 < self.layout.segments() {
            let n = self.layout.node_state(unknowns, k, j + 1);
            return [end[0] - n[0], end[1] - n[1], end[2] - n[2], end[3] - n[3]];
        }
        let e = self.layout.end_state(unknowns, k);
        match self.steps[k].phase {
            Phase::Time => [end[0] - e[0], end[1] - e[1], end[2] - e[2], end[3] - e[3]],
            // The step ends at x = x_e by construction: close y, the velocities and the duration.
            Phase::Com => [end[1] - e[1], end[2] - e[2], end[3] - e[3], sol.t_end() - self.steps[k].duration],
        }
    }

    /// Evaluates step k completely (the IK before its exchange from, and into, the step's
    /// kept warm start); writes its residual blocks into `residual`.
    pub(crate) fn evaluate_step(
        &mut self,
        unknowns: &[f64],
        k: usize,
        residual: &mut [f64],
    ) -> Result<EvaluatedStep, Infeasible> {
        let mut warm = std::mem::take(&mut self.end_warm_starts[k]);
        let evaluated = self.evaluate_step_from(unknowns, k, &mut warm, residual);
        self.end_warm_starts[k] = warm;
        evaluated
    }

    /// Evaluates step k completely, the IK before its exchange from `end_warm`
    /// ([`PeriodicShooting::start_step_from`]); writes its residual blocks into `residual`.
    fn evaluate_step_from(
        &self,
        unknowns: &[f64],
        k: usize,
        end_warm: &mut [f64],
        residual: &mut [f64],
    ) -> Result<EvaluatedStep, Infeasible> {
        let start = self.start_step_from(unknowns, k, end_warm)?;
        let mut evaluated = self.integrate_started(unknowns, vec![(k, start)], residual)?;
        Ok(evaluated.pop().expect("one step started, one evaluated"))
    }

    /// Newton's method ([`newton::solve`]) from `seed` to `tolerance` (max norm) in at most
    /// `max_iterations`, within the cycle's [`Budget`] ([`SearchError::OutOfTime`] with the
    /// best residual reached). The chord method ([`NewtonOptions::chord`]): a Jacobian costs
    /// one segment per unknown, a step one residual (every segment); from the LIP seed of Case
    /// I the first Jacobian serves the whole search.
    pub(crate) fn solve(
        &mut self,
        seed: Vec<f64>,
        tolerance: f64,
        max_iterations: usize,
    ) -> Result<Solved, SearchError> {
        let options = NewtonOptions { tolerance, max_iterations, budget: self.budget, chord: true };
        match newton::solve(self, seed, &options) {
            Ok(solution) => {
                let rhs_evaluations = self.rhs_evaluations.load(Ordering::Relaxed);
                Ok(Solved { rhs_evaluations, ..Solved::from(solution) })
            }
            Err(NewtonFailure::InfeasibleSeed(e)) => Err(SearchError::InfeasibleSeed(Box::new(e))),
            Err(NewtonFailure::OutOfTime { best_residual }) => Err(SearchError::OutOfTime {
                budget: self.budget.seconds(),
                best_residual,
                reached: None,
                cause: None,
            }),
            Err(NewtonFailure::NoConvergence {
                residual,
                iterations,
                tolerance,
                residual_history,
                last_failure,
            }) => Err(SearchError::NoConvergence {
                residual,
                iterations,
                tolerance,
                history: residual_history,
                last_failure: last_failure.map(Box::new),
            }),
        }
    }

    /// The seed: per step, the LIP periodic trajectory of the same step at the nodes.
    pub(crate) fn lip_seed(&self, lip_at: impl Fn(usize, f64) -> [f64; 4]) -> Vec<f64> {
        let mut unknowns = vec![0.0; self.layout.len()];
        for k in 0..self.steps.len() {
            unknowns[self.layout.block(k, 0)].copy_from_slice(&lip_at(k, self.steps[k].duration));
            for j in 1..self.layout.segments() {
                unknowns[self.layout.block(k, j)].copy_from_slice(&lip_at(k, self.node_time(k, j)));
            }
        }
        unknowns
    }
}

impl Residual for PeriodicShooting<'_> {
    type Evaluation = Vec<EvaluatedStep>;
    type Error = Infeasible;

    fn n_unknowns(&self) -> usize {
        self.layout.len()
    }

    /// Every step evaluated in turn (its exchange, plan and segments).
    /// Every step evaluated: started in turn (each exchange's IK from its kept warm start),
    /// then their segments integrated ([`PeriodicShooting::integrate_started`]). A step that
    /// cannot start ends the evaluation, unless a segment of a step before it fails: that is
    /// the error then, as when the steps are evaluated one after the other.
    fn residual(&mut self, unknowns: &[f64], out: &mut [f64]) -> Result<Vec<EvaluatedStep>, Infeasible> {
        let mut starts = Vec::with_capacity(self.steps.len());
        let mut failed_start = None;
        for k in 0..self.steps.len() {
            match self.start_step(unknowns, k) {
                Ok(start) => starts.push((k, start)),
                Err(e) => {
                    failed_start = Some(e);
                    break;
                }
            }
        }
        let evaluated = self.integrate_started(unknowns, starts, out)?;
        match failed_start {
            Some(e) => Err(e),
            None => Ok(evaluated),
        }
    }

    /// Keeps the accepted point's segment warm starts for the next evaluations.
    fn accept(&mut self, steps: &Vec<EvaluatedStep>) {
        for (k, s) in steps.iter().enumerate() {
            self.segment_warm_starts[k] = s.segment_warm_starts.clone();
        }
    }

    fn jacobian(
        &mut self,
        unknowns: &[f64],
        residual: &[f64],
        steps: &Vec<EvaluatedStep>,
        budget: &Budget,
        jac: &mut Mat<f64>,
    ) -> Result<(), Interrupt<Infeasible>> {
        self.structured_jacobian(unknowns, residual, steps, budget, jac)
    }
}

/// A converged cycle.
#[derive(Debug, Clone)]
pub struct Solved {
    /// The unknowns: per step, its end state `e_k` (4 entries), then the CoM states at its
    /// interior nodes (4 each).
    pub unknowns: Vec<f64>,
    /// The evaluated steps at the solution.
    pub steps: Vec<EvaluatedStep>,
    /// Newton iterations.
    pub iterations: usize,
    /// Final residual (max norm).
    pub residual: f64,
    /// Residual after each iteration (the first is the seed's).
    pub residual_history: Vec<f64>,
    /// Right-hand-side evaluations of the essential model over the whole solve (the cost
    /// of the search: every residual and Jacobian column integrates segments).
    pub rhs_evaluations: usize,
}

impl From<NewtonSolution<Vec<EvaluatedStep>>> for Solved {
    fn from(s: NewtonSolution<Vec<EvaluatedStep>>) -> Solved {
        Solved {
            unknowns: s.unknowns,
            steps: s.evaluation,
            iterations: s.iterations,
            residual: s.residual,
            residual_history: s.residual_history,
            rhs_evaluations: 0,
        }
    }
}
