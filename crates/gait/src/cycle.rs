//! The periodic-orbit search (section 5): Newton's method on the step map, by multiple
//! shooting.
//!
//! The step map is strongly unstable (eigenvalues about +-6 for Case I) and the CoM range
//! the legs reach at the end of a step is narrow, so single shooting from the LIP state runs
//! the CoM ahead until a knee straightens. Each step is therefore cut into `K` segments whose
//! start states are unknowns too, seeded with the LIP periodic trajectory at their nodes.
//!
//! Unknowns, per step `k` of the cycle: its end state `e_k` (just before the exchange, its
//! own Sigma0) and the CoM states `n_{k,j}` at the interior nodes `t_j = j T / K`. Residuals:
//! continuity at each node and, at the end, `e_k` (time phase) or, for virtual constraints
//! (the step ends at x = x_e), `(y, xdot, ydot)` at the end and the duration against T.
//! The start of step `k` is the exchange of the previous step's end: a real step of the
//! other stance (two-step cycle) or the mirror image of this step (mirror cycle).

use crate::exchange::{Exchange, ExchangeError, exchange};
use crate::guess::{bent_knee_guess, solve_with_continuation};
use crate::plan::{StepDef, StepPlan, plan_step};
use crate::problem::Phase;
use crate::robot::WalkingRobot;
use crate::symmetry::mirror_state;
use egait_essential::ode::{OdeError, Options};
use egait_essential::trajectory::TrajectoryError;
use egait_essential::{EssentialError, EssentialModel, StepEnd, StepSolution, integrate_step};
use egait_kinematics::{IkOptions, JointLimitPolicy, TaskData, joint_velocities};
use faer::Mat;
use faer::linalg::solvers::Solve;
use std::time::{Duration, Instant};

/// Why a trial point of the search cannot be evaluated (the solver backs off from it).
#[derive(Debug, Clone, thiserror::Error)]
pub enum Infeasible {
    /// The configuration at the end of the previous step is out of reach.
    #[error("step {step}: the configuration before the exchange is unreachable: {source}")]
    EndConfiguration {
        /// Cycle step.
        step: usize,
        /// The IK failure.
        source: Box<egait_kinematics::IkError>,
    },
    /// `J_xi` singular at the end configuration.
    #[error("step {step}: J_xi is singular before the exchange: {source}")]
    EndVelocity {
        /// Cycle step.
        step: usize,
        /// The failure.
        source: egait_kinematics::KinematicsError,
    },
    /// The exchange failed.
    #[error("step {step}: exchange: {source}")]
    Exchange {
        /// Cycle step.
        step: usize,
        /// The failure.
        source: ExchangeError,
    },
    /// The step's trajectories cannot be built (e.g. an empty abscissa interval).
    #[error("step {step}: trajectories: {source}")]
    Trajectory {
        /// Cycle step.
        step: usize,
        /// The failure.
        source: TrajectoryError,
    },
    /// The essential model set-up failed.
    #[error("step {step}: {source}")]
    Model {
        /// Cycle step.
        step: usize,
        /// The failure.
        source: Box<EssentialError>,
    },
    /// Integrating a segment failed (typically the IK at some state: which variable, when).
    #[error("step {step}, segment {segment}: {source}")]
    Integration {
        /// Cycle step.
        step: usize,
        /// Segment.
        segment: usize,
        /// The failure.
        source: Box<OdeError<EssentialError>>,
    },
    /// The virtual-constraint step never reached its end abscissa.
    #[error("step {step}: the CoM never reached x = {x_end} (it stopped at {x_reached})")]
    EndNotReached {
        /// Cycle step.
        step: usize,
        /// Target x.
        x_end: f64,
        /// Where it stopped.
        x_reached: f64,
    },
}

/// Why the periodic search failed. Each variant says its own part and chains its cause
/// ([`std::error::Error::source`]), down to the IK's reason (coordinate, residual,
/// near-singular joints).
#[derive(Debug, Clone, thiserror::Error)]
pub enum SearchError {
    /// The LIP seed could not be computed.
    #[error("the LIP seed of the search failed: {0}")]
    Seed(#[source] crate::search::SeedError),
    /// Neither the direct search nor the continuation from the simpler gait found an orbit;
    /// the cause chained is the failure of the stage beyond `reached`.
    #[error(
        "no periodic orbit from the LIP seed ({}); continuation from the same gait with the ZMP at the stance origin, no CoM bump, no landing velocity and no turn reached {:.1}% of the spec's values (lambda {:.4}), then the stage at lambda {:.4} failed",
        .direct.brief(), 100.0 * .reached, .reached, .failed_at
    )]
    Continuation {
        /// Why the direct search failed.
        direct: Box<SearchError>,
        /// The fraction of the refinements reached (the last converged stage).
        reached: f64,
        /// The lambda of the stage that failed last.
        failed_at: f64,
        /// Why that stage failed.
        #[source]
        last: Box<SearchError>,
    },
    /// The search ran out of its time budget (`solver.time_budget`); the cause chained is
    /// the last failure seen before (e.g. why the direct search failed), if any.
    #[error(
        "no periodic orbit within the {budget} s budget (solver.time_budget); {}, {}; raise solver.time_budget to search longer",
        if .best_residual.is_finite() { format!("best residual {:.3e}", .best_residual) } else { "no residual evaluated yet".to_owned() },
        match .reached { Some(l) => format!("reached lambda {l:.4} of the continuation"), None => "in the search from the LIP seed, before any continuation".to_owned() }
    )]
    OutOfTime {
        /// The budget \[s\].
        budget: f64,
        /// The smallest periodicity residual of the search that was running (max norm; NaN
        /// when the budget ran out between continuation stages, before the next one began).
        best_residual: f64,
        /// How far the continuation got (`None`: it had not started).
        reached: Option<f64>,
        /// The failure before the budget ran out.
        #[source]
        cause: Option<Box<SearchError>>,
    },
    /// The seed itself cannot be evaluated.
    #[error("the initial guess (LIP periodic state) cannot be evaluated: {0}")]
    InfeasibleSeed(#[source] Box<Infeasible>),
    /// Newton's method did not reach the tolerance.
    #[error(
        "no periodic orbit: residual {residual:.3e} after {iterations} iterations (tolerance {tolerance:.1e}); residual history: {}{}",
        .history.iter().map(|r| format!("{r:.3e}")).collect::<Vec<_>>().join(", "),
        .last_failure.as_ref().map(|f| format!("; last rejected trial: {f}")).unwrap_or_default()
    )]
    NoConvergence {
        /// Final residual.
        residual: f64,
        /// Iterations done.
        iterations: usize,
        /// Tolerance asked.
        tolerance: f64,
        /// Residual after each iteration.
        history: Vec<f64>,
        /// Why the last rejected trial was infeasible, if it was.
        #[source]
        last_failure: Option<Box<Infeasible>>,
    },
}

impl SearchError {
    /// A one-line summary without the causes (for messages that chain the cause elsewhere).
    pub fn brief(&self) -> String {
        match self {
            SearchError::Seed(_) => "the LIP seed failed".into(),
            SearchError::Continuation { reached, .. } => {
                format!("continuation reached lambda {reached:.4}")
            }
            SearchError::OutOfTime { budget, .. } => format!("out of the {budget} s budget"),
            SearchError::InfeasibleSeed(_) => "the LIP seed cannot be evaluated".into(),
            SearchError::NoConvergence { residual, iterations, .. } => {
                format!("residual {residual:.3e} after {iterations} iterations")
            }
        }
    }

    /// The smallest residual this failure reached (NaN when none was evaluated).
    pub fn best_residual(&self) -> f64 {
        match self {
            SearchError::NoConvergence { history, .. } => history.iter().copied().fold(f64::NAN, f64::min),
            SearchError::OutOfTime { best_residual, .. } => *best_residual,
            SearchError::Continuation { last, .. } => last.best_residual(),
            _ => f64::NAN,
        }
    }
}

/// The wall-clock budget of a search (`solver.time_budget`), checked cheaply (one clock
/// read) between Newton iterations, trial points, Jacobian columns and continuation stages.
/// A residual evaluation ([`Cycle::residual`]: every step's shooting segments integrated)
/// is not interrupted, so a search ends at most one residual evaluation (or one Jacobian
/// column) after its budget.
///
/// ```
/// use egait_gait::cycle::Budget;
/// assert!(!Budget::unlimited().is_spent());
/// assert!(Budget::new(0.0).is_spent());
/// assert_eq!(Budget::new(10.0).seconds(), 10.0);
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Budget {
    seconds: f64,
    deadline: Option<Instant>,
}

impl Budget {
    /// A budget of `seconds` from now (a budget too long for the clock is unlimited).
    pub fn new(seconds: f64) -> Budget {
        let deadline =
            Duration::try_from_secs_f64(seconds.max(0.0)).ok().and_then(|d| Instant::now().checked_add(d));
        Budget { seconds, deadline }
    }
    /// No limit.
    pub fn unlimited() -> Budget {
        Budget { seconds: f64::INFINITY, deadline: None }
    }
    /// The budget's length \[s\].
    pub fn seconds(&self) -> f64 {
        self.seconds
    }
    /// Whether the deadline has passed.
    pub fn is_spent(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }
}

/// Why a residual or Jacobian evaluation stopped: an infeasible point, or the budget.
enum Interrupt {
    Infeasible(Infeasible),
    OutOfTime,
}

impl From<Infeasible> for Interrupt {
    fn from(e: Infeasible) -> Self {
        Interrupt::Infeasible(e)
    }
}

/// How the cycle closes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CycleKind {
    /// One step; the previous step is its mirror image (exchange from the other stance's
    /// real model at the mirrored end state).
    Mirror,
    /// The steps in order, each on its real stance model; the last closes onto the first.
    Sequence,
}

/// A step after its exchange, before integration: the exchange, the plan, the essential
/// model, and the joint state before the exchange.
pub type StepStart = (Exchange, StepPlan, EssentialModel, Vec<f64>, Vec<f64>);

/// One evaluated step: its plan, model and integrated segments.
#[derive(Debug, Clone)]
pub struct EvaluatedStep {
    /// The exchange that starts it.
    pub exchange: Exchange,
    /// The plan (trajectories, ZMP, end condition).
    pub plan: StepPlan,
    /// The essential model of the step.
    pub model: EssentialModel,
    /// The integrated segments, in order.
    pub segments: Vec<StepSolution>,
    /// IK warm start at the start of each segment.
    pub warm: Vec<Vec<f64>>,
    /// Joint state before the exchange (end of the previous step).
    pub q_before: Vec<f64>,
    /// Joint velocities before the exchange.
    pub qd_before: Vec<f64>,
    /// Duration of the step (T, or when the CoM reached its end abscissa).
    pub duration: f64,
}

impl EvaluatedStep {
    /// A step that is planned but not integrated (its CoM motion comes from elsewhere, e.g.
    /// the LIP), lasting `duration`.
    pub fn planned(
        start: (Exchange, StepPlan, EssentialModel, Vec<f64>, Vec<f64>),
        duration: f64,
    ) -> EvaluatedStep {
        let (exchange, plan, model, q_before, qd_before) = start;
        let warm = vec![exchange.post.q.clone()];
        EvaluatedStep { exchange, plan, model, segments: Vec::new(), warm, q_before, qd_before, duration }
    }
    /// The CoM state at time `t` of the step (dense output of the segment holding `t`).
    pub fn state_at(&self, t: f64) -> [f64; 4] {
        if self.segments.is_empty() {
            return self.plan.start;
        }
        let seg = self
            .segments
            .iter()
            .find(|s| t <= s.t_end() + 1e-12)
            .unwrap_or_else(|| self.segments.last().expect("a step has segments"));
        let t = t.clamp(seg.solution.t_start(), seg.t_end());
        seg.solution.state_at(t).unwrap_or_else(|_| seg.end_state())
    }
    /// Index of the segment holding time `t`.
    pub fn segment_at(&self, t: f64) -> usize {
        self.segments.iter().position(|s| t <= s.t_end() + 1e-12).unwrap_or(self.segments.len() - 1)
    }
}

/// The search problem.
pub struct Cycle<'a> {
    robot: &'a WalkingRobot,
    /// The steps of the cycle, resolved for their stances.
    pub steps: Vec<StepDef>,
    /// For a mirror cycle: the mirror image of step 0 (the previous step).
    mirrored: Option<StepDef>,
    kind: CycleKind,
    impact: bool,
    segments: usize,
    ode: Options,
    ik: IkOptions,
    /// IK warm start of each step's end configuration.
    end_warm: Vec<Vec<f64>>,
    /// Per step, per segment IK warm starts from the last accepted evaluation.
    seg_warm: Vec<Vec<Vec<f64>>>,
    /// When [`Cycle::solve`] must give up.
    budget: Budget,
}

/// Size of one state block.
const B: usize = 4;

impl<'a> Cycle<'a> {
    /// A cycle of `steps` (1 for a mirror cycle).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        robot: &'a WalkingRobot,
        steps: Vec<StepDef>,
        mirrored: Option<StepDef>,
        kind: CycleKind,
        impact: bool,
        segments: usize,
        ode: Options,
    ) -> Cycle<'a> {
        let ik = IkOptions {
            joint_limits: JointLimitPolicy::default(),
            estimate_condition: false,
            ..IkOptions::default()
        };
        let end_warm = steps
            .iter()
            .map(|d| {
                let prev = mirrored.as_ref().unwrap_or(d);
                bent_knee_guess(&robot.stance(prev.stance).task, &prev.joint_end)
            })
            .collect();
        let seg_warm = vec![Vec::new(); steps.len()];
        let budget = Budget::unlimited();
        Cycle {
            robot,
            steps,
            mirrored,
            kind,
            impact,
            segments: segments.max(1),
            ode,
            ik,
            end_warm,
            seg_warm,
            budget,
        }
    }

    /// The same cycle, its [`Cycle::solve`] bounded by `budget`.
    pub fn with_budget(mut self, budget: Budget) -> Cycle<'a> {
        self.budget = budget;
        self
    }

    /// Number of unknowns.
    pub fn n_unknowns(&self) -> usize {
        B * self.segments * self.steps.len()
    }

    fn block(&self, k: usize, j: usize) -> usize {
        B * (self.segments * k + j)
    }

    /// End state of step k in `z`.
    fn end_of(&self, z: &[f64], k: usize) -> [f64; 4] {
        let o = self.block(k, 0);
        [z[o], z[o + 1], z[o + 2], z[o + 3]]
    }

    /// Node state `n_{k,j}` (j >= 1) in `z`.
    fn node_of(&self, z: &[f64], k: usize, j: usize) -> [f64; 4] {
        let o = self.block(k, j);
        [z[o], z[o + 1], z[o + 2], z[o + 3]]
    }

    /// The previous step of step k and its end state, in its own Sigma0.
    fn previous(&self, z: &[f64], k: usize) -> (&StepDef, [f64; 4]) {
        match (self.kind, &self.mirrored) {
            (CycleKind::Mirror, Some(m)) => (m, mirror_state(self.end_of(z, k))),
            _ => {
                let p = (k + self.steps.len() - 1) % self.steps.len();
                (&self.steps[p], self.end_of(z, p))
            }
        }
    }

    /// Node times of step k: `t_j = j T / K`.
    fn node_time(&self, k: usize, j: usize) -> f64 {
        self.steps[k].duration * j as f64 / self.segments as f64
    }

    /// Exchange into step k and plan it.
    pub fn start_step(&mut self, z: &[f64], k: usize) -> Result<StepStart, Infeasible> {
        let (prev_def, prev_end) = {
            let (d, e) = self.previous(z, k);
            (d.clone(), e)
        };
        let prev = self.robot.stance(prev_def.stance);
        let this = self.robot.stance(self.steps[k].stance);
        let (xi, xi_dot) = prev_def.end_task_state(&prev.task, prev_end);
        let mut tdata = TaskData::new(&prev.task);
        let mut q = self.end_warm[k].clone();
        solve_with_continuation(&prev.task, &mut tdata, &xi, &mut q, &self.ik)
            .map_err(|source| Infeasible::EndConfiguration { step: k, source: Box::new(source) })?;
        let mut qd = vec![0.0; q.len()];
        joint_velocities(&prev.task, &mut tdata, &xi_dot, &mut qd)
            .map_err(|source| Infeasible::EndVelocity { step: k, source })?;
        self.end_warm[k].copy_from_slice(&q);
        let ex = exchange(prev, this, &q, &qd, self.impact)
            .map_err(|source| Infeasible::Exchange { step: k, source })?;
        let plan = plan_step(&self.steps[k], &this.task, &ex.post, self.end_of(z, k))
            .map_err(|source| Infeasible::Trajectory { step: k, source })?;
        let model = EssentialModel::new(this.task.clone(), plan.desired.clone(), plan.zmp.clone())
            .map_err(|source| Infeasible::Model { step: k, source: Box::new(source) })?;
        Ok((ex, plan, model, q, qd))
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
        let last = j + 1 == self.segments;
        let end = match (last, plan.end) {
            (true, end) => end,
            (false, _) => StepEnd::Time(self.node_time(k, j + 1)),
        };
        let sol = integrate_step(model, &mut data, &plan.external, t0, start, end, &self.ode)
            .map_err(|source| Infeasible::Integration { step: k, segment: j, source: Box::new(source) })?;
        if let (true, StepEnd::ComX { x_end, .. }) = (last, plan.end)
            && !sol.reached_end
        {
            return Err(Infeasible::EndNotReached { step: k, x_end, x_reached: sol.end_state()[0] });
        }
        Ok((sol, data.q))
    }

    /// The residual blocks of one segment.
    fn segment_residual(&self, z: &[f64], k: usize, j: usize, sol: &StepSolution) -> [f64; 4] {
        let end = sol.end_state();
        if j + 1 < self.segments {
            let n = self.node_of(z, k, j + 1);
            return [end[0] - n[0], end[1] - n[1], end[2] - n[2], end[3] - n[3]];
        }
        let e = self.end_of(z, k);
        match self.steps[k].phase {
            Phase::Time => [end[0] - e[0], end[1] - e[1], end[2] - e[2], end[3] - e[3]],
            // The step ends at x = x_e by construction: close y, the velocities and the duration.
            Phase::Com => [end[1] - e[1], end[2] - e[2], end[3] - e[3], sol.t_end() - self.steps[k].duration],
        }
    }

    /// Evaluates step k completely; writes its residual blocks into `r`.
    pub fn evaluate_step(&mut self, z: &[f64], k: usize, r: &mut [f64]) -> Result<EvaluatedStep, Infeasible> {
        let (ex, plan, model, q_before, qd_before) = self.start_step(z, k)?;
        let mut segments = Vec::with_capacity(self.segments);
        let mut warm_list = Vec::with_capacity(self.segments);
        let mut warm = ex.post.q.clone();
        for j in 0..self.segments {
            let start = if j == 0 { plan.start } else { self.node_of(z, k, j) };
            // Prefer the stored warm start of this segment when the chain's is far off.
            let (sol, next) = match self.integrate_segment(k, j, &model, &plan, start, &warm) {
                Ok(x) => x,
                Err(e) => match self.seg_warm[k].get(j) {
                    Some(w) if j > 0 => {
                        self.integrate_segment(k, j, &model, &plan, start, w).map_err(|_| e)?
                    }
                    _ => return Err(e),
                },
            };
            let res = self.segment_residual(z, k, j, &sol);
            r[self.block(k, j)..self.block(k, j) + B].copy_from_slice(&res);
            warm_list.push(warm);
            warm = next;
            segments.push(sol);
        }
        let duration = segments.last().map_or(0.0, |s: &StepSolution| s.t_end());
        Ok(EvaluatedStep {
            exchange: ex,
            plan,
            model,
            segments,
            warm: warm_list,
            q_before,
            qd_before,
            duration,
        })
    }

    /// The whole residual.
    pub fn residual(&mut self, z: &[f64]) -> Result<(Vec<f64>, Vec<EvaluatedStep>), Infeasible> {
        let mut r = vec![0.0; self.n_unknowns()];
        let mut steps = Vec::with_capacity(self.steps.len());
        for k in 0..self.steps.len() {
            steps.push(self.evaluate_step(z, k, &mut r)?);
        }
        Ok((r, steps))
    }

    /// Finite-difference Jacobian, exploiting the structure: a node unknown moves one
    /// segment; an end unknown moves the next step's exchange (and, for virtual constraints,
    /// its own step's end).
    fn jacobian(&mut self, z: &[f64], r0: &[f64], base: &[EvaluatedStep]) -> Result<Mat<f64>, Interrupt> {
        let n = self.n_unknowns();
        let mut jac = Mat::<f64>::zeros(n, n);
        let n_steps = self.steps.len();
        let mut zp = z.to_vec();
        let mut r = r0.to_vec();
        for k in 0..n_steps {
            for j in 0..self.segments {
                for c in 0..B {
                    if self.budget.is_spent() {
                        return Err(Interrupt::OutOfTime);
                    }
                    let col = self.block(k, j) + c;
                    let h = 1e-7 * z[col].abs().max(1.0);
                    zp[col] = z[col] + h;
                    r.copy_from_slice(r0);
                    if j > 0 {
                        // Node n_{k,j}: the start of segment j and the target of segment j - 1.
                        let ev = &base[k];
                        let (sol, _) = self.integrate_segment(
                            k,
                            j,
                            &ev.model,
                            &ev.plan,
                            self.node_of(&zp, k, j),
                            &ev.warm[j],
                        )?;
                        let res = self.segment_residual(&zp, k, j, &sol);
                        r[self.block(k, j)..self.block(k, j) + B].copy_from_slice(&res);
                        let prev = self.block(k, j - 1) + c;
                        r[prev] = r0[prev] - h;
                    } else {
                        // End e_k: the next step's exchange, and this step's end.
                        let next = (k + 1) % n_steps;
                        self.evaluate_step(&zp, next, &mut r)?;
                        if next != k {
                            if self.steps[k].phase == Phase::Com {
                                self.evaluate_step(&zp, k, &mut r)?;
                            } else {
                                let last = self.block(k, self.segments - 1) + c;
                                r[last] = r0[last] - h;
                            }
                        }
                    }
                    for (row, (a, b)) in r.iter().zip(r0).enumerate() {
                        jac[(row, col)] = (a - b) / h;
                    }
                    zp[col] = z[col];
                }
            }
        }
        Ok(jac)
    }

    /// Newton's method from `seed` (with step halving when a trial is infeasible or does not
    /// lower the residual) to `tolerance` (max norm) in at most `max_iterations`, within the
    /// cycle's [`Budget`] (checked between iterations, trial points and Jacobian columns:
    /// [`SearchError::OutOfTime`] with the best residual reached).
    pub fn solve(
        &mut self,
        seed: Vec<f64>,
        tolerance: f64,
        max_iterations: usize,
    ) -> Result<Solved, SearchError> {
        let mut z = seed;
        let (mut r, mut steps) = self.residual(&z).map_err(|e| SearchError::InfeasibleSeed(Box::new(e)))?;
        self.remember(&steps);
        let norm = |r: &[f64]| r.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let mut history = vec![norm(&r)];
        let mut last_failure = None;
        let budget = self.budget.seconds();
        let out_of_time = |history: &[f64]| SearchError::OutOfTime {
            budget,
            best_residual: history.iter().copied().fold(f64::INFINITY, f64::min),
            reached: None,
            cause: None,
        };
        for iteration in 0..max_iterations {
            if norm(&r) <= tolerance {
                return Ok(Solved { z, steps, iterations: iteration, residual: norm(&r), history });
            }
            if self.budget.is_spent() {
                return Err(out_of_time(&history));
            }
            let jac = match self.jacobian(&z, &r, &steps) {
                Ok(j) => j,
                Err(Interrupt::OutOfTime) => return Err(out_of_time(&history)),
                Err(Interrupt::Infeasible(e)) => {
                    last_failure = Some(Box::new(e));
                    break;
                }
            };
            let rhs = Mat::<f64>::from_fn(r.len(), 1, |i, _| -r[i]);
            let delta = jac.partial_piv_lu().solve(&rhs);
            let mut lambda = 1.0;
            let mut accepted = false;
            for _ in 0..8 {
                if self.budget.is_spent() {
                    return Err(out_of_time(&history));
                }
                let trial: Vec<f64> = z.iter().enumerate().map(|(i, v)| v + lambda * delta[(i, 0)]).collect();
                match self.residual(&trial) {
                    Ok((rt, st)) if norm(&rt).is_finite() && norm(&rt) < norm(&r) => {
                        z = trial;
                        r = rt;
                        steps = st;
                        self.remember(&steps);
                        accepted = true;
                        break;
                    }
                    Ok(_) => {}
                    Err(e) => last_failure = Some(Box::new(e)),
                }
                lambda *= 0.5;
            }
            history.push(norm(&r));
            // Stop when Newton stalls: three iterations in a row each gaining less than 10%.
            let stalled = history.len() > 3 && history.windows(2).rev().take(3).all(|w| w[1] > 0.9 * w[0]);
            if !accepted || stalled {
                break;
            }
        }
        if norm(&r) <= tolerance {
            let iterations = history.len() - 1;
            return Ok(Solved { z, steps, iterations, residual: norm(&r), history });
        }
        Err(SearchError::NoConvergence {
            residual: norm(&r),
            iterations: history.len() - 1,
            tolerance,
            history,
            last_failure,
        })
    }

    fn remember(&mut self, steps: &[EvaluatedStep]) {
        for (k, s) in steps.iter().enumerate() {
            self.seg_warm[k] = s.warm.clone();
        }
    }

    /// The seed: per step, the LIP periodic trajectory of the same step at the nodes.
    pub fn lip_seed(&self, lip_at: impl Fn(usize, f64) -> [f64; 4]) -> Vec<f64> {
        let mut z = vec![0.0; self.n_unknowns()];
        for k in 0..self.steps.len() {
            let end = lip_at(k, self.steps[k].duration);
            let o = self.block(k, 0);
            z[o..o + B].copy_from_slice(&end);
            for j in 1..self.segments {
                let s = lip_at(k, self.node_time(k, j));
                let o = self.block(k, j);
                z[o..o + B].copy_from_slice(&s);
            }
        }
        z
    }
}

/// A converged cycle.
#[derive(Debug, Clone)]
pub struct Solved {
    /// The unknowns.
    pub z: Vec<f64>,
    /// The evaluated steps at the solution.
    pub steps: Vec<EvaluatedStep>,
    /// Newton iterations.
    pub iterations: usize,
    /// Final residual (max norm).
    pub residual: f64,
    /// Residual after each iteration (the first is the seed's).
    pub history: Vec<f64>,
}
