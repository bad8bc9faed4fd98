//! The walk's boundary-value problem by multiple shooting (see the module [`super`]): the
//! unknowns' layout, each phase's start (the rest posture, an exchange, or the same rooting
//! continued), its segments, the residual, the block-banded Jacobian by per-phase forward
//! differences, and Gauss-Newton with minimum-norm steps on the ZMP corrections.

use super::min_norm::Objective;
use super::phases::{
    CORRECTION_DIM, LANDING_COM_WEIGHT, PhaseZmp, WalkPhaseDef, corrections_of, hold_still,
    landing_midpoints, zmp_paths,
};
use super::support::HeldPoint;
use crate::exchange::{Exchange, exchange, post_exchange_state};
use crate::guess::{bent_knee_guess, solve_with_continuation};
use crate::plan::{StanceStep, plan_ignores_the_com, plan_step};
use crate::problem::DesiredZmp;
use crate::robot::WalkingRobot;
use crate::shooting::{Budget, EvaluatedStep, Infeasible};
use egait_essential::ode::Options;
use egait_essential::{EssentialModel, StepEnd, StepSolution, integrate_step};
use egait_kinematics::{
    COM_Z, FIRST_JOINT, IkOptions, JointLimitPolicy, PELVIS_PITCH, PELVIS_ROLL, PELVIS_YAW, SWING_X, SWING_Y,
    SWING_YAW, TaskData, joint_velocities, wrap_angle,
};
use egait_rbd::Se3;
use rayon::prelude::*;

/// Where each phase's unknowns and residuals are.
///
/// Unknowns: per phase p, the CoM states at its interior nodes (4 each), then its end state
/// `e_p` (4; the last phase has none: it must end at rest); after all phases, the ZMP
/// corrections, [`CORRECTION_DIM`] per double support. Residuals: per phase, one block of 4
/// per segment (continuity with the next node; the last segment's end against `e_p`, or the
/// rest state for the last phase).
#[derive(Clone, Debug)]
pub(crate) struct WalkLayout {
    segments: Vec<usize>,
    state_offset: Vec<usize>,
    row_offset: Vec<usize>,
    n_states: usize,
    n_corrections: usize,
    n_rows: usize,
}

impl WalkLayout {
    pub(crate) fn new(phases: &[WalkPhaseDef]) -> WalkLayout {
        let n = phases.len();
        let segments: Vec<usize> = phases.iter().map(|p| p.segments).collect();
        let (mut state_offset, mut row_offset) = (Vec::with_capacity(n), Vec::with_capacity(n));
        let (mut s, mut r) = (0, 0);
        for (p, &k) in segments.iter().enumerate() {
            state_offset.push(s);
            row_offset.push(r);
            s += 4 * (k - 1) + if p + 1 < n { 4 } else { 0 };
            r += 4 * k;
        }
        let doubles = phases.iter().filter(|p| p.double_index.is_some()).count();
        WalkLayout {
            segments,
            state_offset,
            row_offset,
            n_states: s,
            n_corrections: CORRECTION_DIM * doubles,
            n_rows: r,
        }
    }
    /// Number of unknowns.
    pub(crate) fn n_unknowns(&self) -> usize {
        self.n_states + self.n_corrections
    }
    /// Number of residuals.
    pub(crate) fn n_rows(&self) -> usize {
        self.n_rows
    }
    /// Number of state unknowns (the corrections follow them).
    pub(crate) fn n_states(&self) -> usize {
        self.n_states
    }
    /// Segments of phase p.
    pub(crate) fn segments(&self, p: usize) -> usize {
        self.segments[p]
    }
    /// The rows of the rest conditions (the last phase's last block).
    pub(crate) fn rest_rows(&self) -> std::ops::Range<usize> {
        let p = self.segments.len() - 1;
        let r = self.row(p, self.segments[p] - 1);
        r..r + 4
    }
    /// Index of the first entry of node j (1..K) of phase p.
    pub(crate) fn node(&self, p: usize, j: usize) -> usize {
        debug_assert!(j >= 1 && j < self.segments[p]);
        self.state_offset[p] + 4 * (j - 1)
    }
    /// Index of the first entry of `e_p` (p is not the last phase).
    pub(crate) fn end(&self, p: usize) -> usize {
        self.state_offset[p] + 4 * (self.segments[p] - 1)
    }
    /// First row of block (p, j).
    pub(crate) fn row(&self, p: usize, j: usize) -> usize {
        self.row_offset[p] + 4 * j
    }
    /// The corrections within the unknowns.
    pub(crate) fn corrections<'u>(&self, unknowns: &'u [f64]) -> &'u [f64] {
        &unknowns[self.n_states..]
    }
}

fn state_at(unknowns: &[f64], i: usize) -> [f64; 4] {
    [unknowns[i], unknowns[i + 1], unknowns[i + 2], unknowns[i + 3]]
}

/// One evaluated phase: the integrated step (its start, plan, model and segments) and the
/// definition it ran.
#[derive(Clone, Debug)]
pub struct EvaluatedPhase {
    /// The phase as a step: its start (an exchange, or the same rooting continued), plan,
    /// essential model and segments.
    pub step: EvaluatedStep,
    /// Its definition (targets of every controlled variable, ZMP path).
    pub(crate) def: StanceStep,
}

/// The walk's shooting problem.
pub(crate) struct WalkShooting<'a> {
    robot: &'a WalkingRobot,
    pub(crate) phases: Vec<WalkPhaseDef>,
    pub(crate) layout: WalkLayout,
    rest: [[f64; 2]; 2],
    /// The phase-0 start: standing still above the rest point.
    rest_start: Exchange,
    /// The state the last phase must end in (its frame).
    rest_end: [f64; 4],
    impact: bool,
    ode: Options,
    /// The Jacobian's looser integration ([`JACOBIAN_TOLERANCE_FACTOR`]).
    jacobian_ode: Options,
    ik: IkOptions,
    /// Per phase p >= 1: IK warm start of the configuration at the end of phase p - 1.
    end_warm: Vec<Vec<f64>>,
    /// Per phase, per segment: IK warm starts of the last accepted evaluation.
    segment_warm: Vec<Vec<Vec<f64>>>,
    /// Points of double-support ZMP paths held on the support hull's edge: residual rows
    /// after the layout's.
    held: Vec<HeldPoint>,
}

impl<'a> WalkShooting<'a> {
    /// The walk of `phases` between the rest points `rest` (world, start and end).
    pub(crate) fn new(
        robot: &'a WalkingRobot,
        phases: Vec<WalkPhaseDef>,
        rest: [[f64; 2]; 2],
        impact: bool,
        ode: Options,
    ) -> Result<WalkShooting<'a>, Infeasible> {
        let ik = IkOptions {
            joint_limits: JointLimitPolicy::default(),
            estimate_condition: false,
            ..IkOptions::default()
        };
        let layout = WalkLayout::new(&phases);
        let rest_start = standing_start(robot, &phases, rest[0], &ik)?;
        let last = phases.last().expect("a walk has phases");
        let r = last.frame.to_local(rest[1]);
        let end_warm = vec![rest_start.post.q.clone(); phases.len()];
        let segment_warm = vec![Vec::new(); phases.len()];
        Ok(WalkShooting {
            robot,
            phases,
            layout,
            rest,
            rest_start,
            rest_end: [r[0], r[1], 0.0, 0.0],
            impact,
            ode,
            jacobian_ode: Options::with_tolerances(
                ode.rtol * JACOBIAN_TOLERANCE_FACTOR,
                ode.atol * JACOBIAN_TOLERANCE_FACTOR,
            ),
            ik,
            end_warm,
            segment_warm,
            held: Vec::new(),
        })
    }

    /// Number of residuals: the layout's, then the held points'.
    pub(crate) fn n_rows(&self) -> usize {
        self.layout.n_rows() + self.held.len()
    }

    /// Holds more paths inside the support hull's edges (a path already held on an edge
    /// keeps one row for it); returns how many rows are new or changed.
    pub(crate) fn hold(&mut self, points: Vec<HeldPoint>) -> usize {
        let mut changed = 0;
        for point in points {
            match self.held.iter_mut().find(|h| h.same_edge(&point)) {
                Some(h) if *h == point => {}
                Some(h) => {
                    *h = point;
                    changed += 1;
                }
                None => {
                    self.held.push(point);
                    changed += 1;
                }
            }
        }
        changed
    }

    fn write_held(&self, unknowns: &[f64], out: &mut [f64]) {
        let first = self.layout.n_rows();
        for (i, h) in self.held.iter().enumerate() {
            out[first + i] = h.residual(unknowns);
        }
    }

    /// What the least-norm steps minimize: the ZMP corrections, and the CoM at the end of
    /// every single support away from the midpoint between the stance sole and the landing
    /// sole ([`super::phases::landing_midpoints`]; where a periodic gait has it, and what keeps
    /// the landing foot within the leg's reach).
    pub(crate) fn objective(&self) -> Objective {
        let n = self.layout.n_unknowns();
        let mut weights = vec![0.0; n];
        let mut reference = vec![0.0; n];
        for w in &mut weights[self.layout.n_states()..] {
            *w = 1.0;
        }
        for (p, mid) in landing_midpoints(&self.phases) {
            let local = self.phases[p].frame.to_local(mid);
            let e = self.layout.end(p);
            for i in 0..2 {
                weights[e + i] = LANDING_COM_WEIGHT;
                reference[e + i] = local[i];
            }
        }
        Objective { weights, reference }
    }

    /// The desired ZMP of every phase for `unknowns`' corrections.
    pub(crate) fn zmp_paths(&self, unknowns: &[f64]) -> Vec<PhaseZmp> {
        zmp_paths(&self.phases, self.layout.corrections(unknowns), self.rest)
    }

    /// Phase p's start: exchange (or continuation) from the previous phase's end `e_{p-1}`,
    /// its definition and plan, its model.
    fn start_phase(
        &self,
        unknowns: &[f64],
        p: usize,
        previous: Option<&StanceStep>,
        zmp: PhaseZmp,
        end_warm: &mut [f64],
    ) -> Result<(EvaluatedStep, StanceStep), Infeasible> {
        let phase = &self.phases[p];
        let this = self.robot.stance(phase.planned.stance);
        let (start, q_before, qd_before) = match previous {
            None => {
                (self.rest_start.clone(), self.rest_start.post.q.clone(), self.rest_start.post.qd.clone())
            }
            Some(prev) => {
                let prev_stance = self.robot.stance(self.phases[p - 1].planned.stance);
                let e = state_at(unknowns, self.layout.end(p - 1));
                let (xi, xi_dot) = prev.end_task_state(&prev_stance.task, e);
                let mut tdata = TaskData::new(&prev_stance.task);
                let mut q = end_warm.to_vec();
                solve_with_continuation(&prev_stance.task, &mut tdata, &xi, &mut q, &self.ik)
                    .map_err(|source| Infeasible::EndConfiguration { step: p, source: Box::new(source) })?;
                let mut qd = vec![0.0; q.len()];
                joint_velocities(&prev_stance.task, &mut tdata, &xi_dot, &mut qd)
                    .map_err(|source| Infeasible::EndVelocity { step: p, source })?;
                end_warm.copy_from_slice(&q);
                let start = if prev_stance.stance == this.stance {
                    let post = post_exchange_state(this, &q, &qd)
                        .map_err(|source| Infeasible::Exchange { step: p, source })?;
                    same_rooting(post)
                } else {
                    exchange(prev_stance, this, &q, &qd, self.impact)
                        .map_err(|source| Infeasible::Exchange { step: p, source })?
                };
                (start, q, qd)
            }
        };
        let def = match &phase.step {
            Some(step) => step.clone(),
            None => {
                let [x, y] = zmp.start();
                let start_point = DesiredZmp::Fixed { x, y };
                hold_still(this.stance, &this.task, &start.post.xi, phase.planned.duration, start_point)
            }
        };
        let mut plan = plan_step(&def, &this.task, &start.post, [0.0; 4])
            .map_err(|source| Infeasible::Trajectory { step: p, source })?;
        plan.zmp =
            zmp.path(phase.planned.duration).map_err(|source| Infeasible::Trajectory { step: p, source })?;
        let model = EssentialModel::new(this.task.clone(), plan.desired.clone(), plan.zmp.clone())
            .map_err(|source| Infeasible::Model { step: p, source: Box::new(source) })?;
        let step = EvaluatedStep {
            exchange: start,
            plan,
            model,
            segments: Vec::new(),
            segment_warm_starts: Vec::new(),
            q_before,
            qd_before,
            duration: phase.planned.duration,
        };
        Ok((step, def))
    }

    fn node_time(&self, p: usize, j: usize) -> f64 {
        self.phases[p].planned.duration * j as f64 / self.layout.segments(p) as f64
    }

    /// Integrates segment j of phase p from `start` with IK warm start `warm` and the
    /// integrator's options `ode`.
    fn integrate_segment(
        &self,
        p: usize,
        j: usize,
        step: &EvaluatedStep,
        start: [f64; 4],
        warm: &[f64],
        ode: &Options,
    ) -> Result<(StepSolution, Vec<f64>), Infeasible> {
        let (model, plan) = (&step.model, &step.plan);
        let mut data = model.data(warm);
        let t0 = self.node_time(p, j);
        let end = StepEnd::Time(self.node_time(p, j + 1));
        let sol = integrate_step(model, &mut data, &plan.external, t0, start, end, ode)
            .map_err(|source| Infeasible::Integration { step: p, segment: j, source: Box::new(source) })?;
        Ok((sol, data.q))
    }

    /// The residual block of segment j of phase p for its solution `sol`.
    fn segment_residual(&self, unknowns: &[f64], p: usize, j: usize, sol: &StepSolution) -> [f64; 4] {
        let end = sol.end_state();
        let target = if j + 1 < self.layout.segments(p) {
            state_at(unknowns, self.layout.node(p, j + 1))
        } else if p + 1 < self.phases.len() {
            state_at(unknowns, self.layout.end(p))
        } else {
            self.rest_end
        };
        std::array::from_fn(|i| end[i] - target[i])
    }

    /// Evaluates phase p completely (start, then its segments in turn, each IK warm-started
    /// from the one before) after the phase whose definition is `previous`; returns it and its
    /// residual blocks.
    fn evaluate_phase(
        &self,
        unknowns: &[f64],
        p: usize,
        previous: Option<&StanceStep>,
        zmp: PhaseZmp,
        end_warm: &mut [f64],
        ode: &Options,
    ) -> Result<(EvaluatedPhase, Vec<[f64; 4]>), Infeasible> {
        let (mut step, def) = self.start_phase(unknowns, p, previous, zmp, end_warm)?;
        let k = self.layout.segments(p);
        let mut warm = step.exchange.post.q.clone();
        let mut blocks = Vec::with_capacity(k);
        for j in 0..k {
            let start = if j == 0 { step.plan.start } else { state_at(unknowns, self.layout.node(p, j)) };
            let (sol, next) = match self.integrate_segment(p, j, &step, start, &warm, ode) {
                Ok(x) => x,
                Err(e) => match self.segment_warm[p].get(j) {
                    Some(w) if j > 0 => self.integrate_segment(p, j, &step, start, w, ode).map_err(|_| e)?,
                    _ => return Err(e),
                },
            };
            blocks.push(self.segment_residual(unknowns, p, j, &sol));
            step.segment_warm_starts.push(std::mem::replace(&mut warm, next));
            step.segments.push(sol);
        }
        Ok((EvaluatedPhase { step, def }, blocks))
    }

    /// The whole residual. The phases' starts in order (each from the one before: inverse
    /// kinematics and exchange), then every segment of every phase in parallel, each IK
    /// warm-started from the last accepted evaluation's (the first evaluation chains them).
    pub(crate) fn residual(
        &mut self,
        unknowns: &[f64],
        out: &mut [f64],
    ) -> Result<Vec<EvaluatedPhase>, Infeasible> {
        let zmp = self.zmp_paths(unknowns);
        let n = self.phases.len();
        // The phases' starts in turn, up to the first that cannot start (its failure is
        // reported only if no phase before it fails in its segments).
        let mut starts: Vec<(EvaluatedStep, StanceStep)> = Vec::with_capacity(n);
        let mut end_warm = std::mem::take(&mut self.end_warm);
        let mut start_failure = None;
        for p in 0..n {
            let previous = starts.last().map(|s: &(EvaluatedStep, StanceStep)| &s.1);
            match self.start_phase(unknowns, p, previous, zmp[p], &mut end_warm[p]) {
                Ok(start) => starts.push(start),
                Err(e) => {
                    start_failure = Some(e);
                    break;
                }
            }
        }
        self.end_warm = end_warm;
        if self.segment_warm.iter().any(Vec::is_empty) || start_failure.is_some() {
            // No warm starts kept yet (or a phase cannot start): each phase chains its own
            // segments, the phases in parallel; the first failure in the phases' order is
            // reported.
            let this = &*self;
            let phases: Vec<Result<Vec<IntegratedSegment>, Infeasible>> = starts
                .par_iter()
                .enumerate()
                .map(|(p, (step, _))| {
                    let mut warm = step.exchange.post.q.clone();
                    (0..this.layout.segments(p))
                        .map(|j| {
                            let start = if j == 0 {
                                step.plan.start
                            } else {
                                state_at(unknowns, this.layout.node(p, j))
                            };
                            let (sol, next) = this.integrate_segment(p, j, step, start, &warm, &this.ode)?;
                            let block = this.segment_residual(unknowns, p, j, &sol);
                            Ok((sol, std::mem::replace(&mut warm, next), block))
                        })
                        .collect()
                })
                .collect();
            let mut evaluated = Vec::with_capacity(n);
            if let Some(e) = start_failure {
                phases.into_iter().try_for_each(|segments| segments.map(drop))?;
                return Err(e);
            }
            for (p, ((mut step, def), segments)) in starts.into_iter().zip(phases).enumerate() {
                for (j, (sol, warm, block)) in segments?.into_iter().enumerate() {
                    let row = self.layout.row(p, j);
                    out[row..row + 4].copy_from_slice(&block);
                    step.segment_warm_starts.push(warm);
                    step.segments.push(sol);
                }
                evaluated.push(EvaluatedPhase { step, def });
            }
            self.write_held(unknowns, out);
            return Ok(evaluated);
        }
        let tasks: Vec<(usize, usize)> =
            (0..n).flat_map(|p| (0..self.layout.segments(p)).map(move |j| (p, j))).collect();
        let this = &*self;
        let solutions: Vec<(StepSolution, Vec<f64>, [f64; 4])> = tasks
            .par_iter()
            .map(|&(p, j)| {
                let step = &starts[p].0;
                let start = if j == 0 { step.plan.start } else { state_at(unknowns, this.layout.node(p, j)) };
                let warm = &this.segment_warm[p][j];
                let (sol, next) = this.integrate_segment(p, j, step, start, warm, &this.ode)?;
                let block = this.segment_residual(unknowns, p, j, &sol);
                Ok((sol, next, block))
            })
            .collect::<Result<_, Infeasible>>()?;
        let mut evaluated: Vec<EvaluatedPhase> =
            starts.into_iter().map(|(step, def)| EvaluatedPhase { step, def }).collect();
        // This evaluation's configurations at the segments' starts, for the next ones: the
        // exchange's at a phase's start, the end of the segment before elsewhere (the node
        // state differs from that segment's end by the continuity residual only).
        let mut previous_end: Option<Vec<f64>> = None;
        for (&(p, j), (sol, next, block)) in tasks.iter().zip(solutions) {
            let row = self.layout.row(p, j);
            out[row..row + 4].copy_from_slice(&block);
            let step = &mut evaluated[p].step;
            let warm = match previous_end.take() {
                Some(q) if j > 0 => q,
                _ => step.exchange.post.q.clone(),
            };
            step.segment_warm_starts.push(warm);
            step.segments.push(sol);
            previous_end = Some(next);
        }
        self.write_held(unknowns, out);
        Ok(evaluated)
    }

    /// Keeps an accepted evaluation's segment warm starts.
    pub(crate) fn accept(&mut self, evaluated: &[EvaluatedPhase]) {
        for (p, e) in evaluated.iter().enumerate() {
            self.segment_warm[p] = e.step.segment_warm_starts.clone();
        }
    }

    /// The Jacobian's non-zero entries `(row, col, value)` at `unknowns` (residual
    /// `residual`, evaluation `evaluated`): per phase, forward differences in its own inputs
    /// (the previous end state and its ZMP correction: the whole phase again; an interior
    /// node: its segment only), every column in parallel, and the -I blocks of the continuity
    /// conditions exactly.
    pub(crate) fn jacobian(
        &self,
        unknowns: &[f64],
        residual: &[f64],
        evaluated: &[EvaluatedPhase],
        budget: &Budget,
    ) -> Result<Vec<(usize, usize, f64)>, JacobianStop> {
        let n_phases = self.phases.len();
        let mut entries = Vec::new();
        let mut tasks = Vec::new();
        for p in 0..n_phases {
            let k = self.layout.segments(p);
            // Exact: d(block) / d(its target) = -I.
            for j in 0..k {
                let target = if j + 1 < k {
                    Some(self.layout.node(p, j + 1))
                } else if p + 1 < n_phases {
                    Some(self.layout.end(p))
                } else {
                    None
                };
                if let Some(t) = target {
                    for i in 0..4 {
                        entries.push((self.layout.row(p, j) + i, t + i, -1.0));
                    }
                }
            }
            if p > 0 {
                // e_{p-1} moves only phase p's start state, not its trajectories, when the
                // previous phase ends at rest but for the CoM (see plan_ignores_the_com).
                let start_only = plan_ignores_the_com(&evaluated[p - 1].def, &evaluated[p].def, self.impact);
                tasks.extend((0..4).map(|i| {
                    let col = self.layout.end(p - 1) + i;
                    if start_only { Column::Start { p, col } } else { Column::Phase { p, col } }
                }));
            }
            tasks.extend(
                corrections_of(&self.phases, p).map(|c| Column::Phase { p, col: self.layout.n_states() + c }),
            );
            for j in 1..k {
                tasks.extend((0..4).map(|i| Column::Segment { p, j, col: self.layout.node(p, j) + i }));
            }
        }
        let base = self.loose_residual(unknowns, residual, evaluated).map_err(JacobianStop::Infeasible)?;
        let columns: Vec<Vec<(usize, usize, f64)>> = tasks
            .par_iter()
            .map(|task| {
                if budget.is_spent() {
                    return Err(JacobianStop::OutOfTime);
                }
                self.column(unknowns, &base, evaluated, *task).map_err(JacobianStop::Infeasible)
            })
            .collect::<Result<_, _>>()?;
        entries.extend(columns.into_iter().flatten());
        let first = self.layout.n_rows();
        for (i, h) in self.held.iter().enumerate() {
            entries.push((first + i, h.first, h.coefficients[0]));
            entries.push((first + i, h.first + 1, h.coefficients[1]));
        }
        Ok(entries)
    }

    /// The residual at `unknowns` integrated with the Jacobian's looser options (the base of
    /// its differences: the same integrator on both sides of each difference), every
    /// segment in parallel from the evaluation's starts and warm starts; the other rows as
    /// `residual`.
    fn loose_residual(
        &self,
        unknowns: &[f64],
        residual: &[f64],
        evaluated: &[EvaluatedPhase],
    ) -> Result<Vec<f64>, Infeasible> {
        let tasks: Vec<(usize, usize)> =
            (0..self.phases.len()).flat_map(|p| (0..self.layout.segments(p)).map(move |j| (p, j))).collect();
        let blocks: Vec<[f64; 4]> = tasks
            .par_iter()
            .map(|&(p, j)| {
                let step = &evaluated[p].step;
                let start = if j == 0 { step.plan.start } else { state_at(unknowns, self.layout.node(p, j)) };
                let warm = &step.segment_warm_starts[j];
                let (sol, _) = self.integrate_segment(p, j, step, start, warm, &self.jacobian_ode)?;
                Ok(self.segment_residual(unknowns, p, j, &sol))
            })
            .collect::<Result<_, Infeasible>>()?;
        let mut base = residual.to_vec();
        for (&(p, j), block) in tasks.iter().zip(blocks) {
            let row = self.layout.row(p, j);
            base[row..row + 4].copy_from_slice(&block);
        }
        Ok(base)
    }

    /// One column's entries by a forward difference.
    fn column(
        &self,
        unknowns: &[f64],
        residual: &[f64],
        evaluated: &[EvaluatedPhase],
        task: Column,
    ) -> Result<Vec<(usize, usize, f64)>, Infeasible> {
        let mut perturbed = unknowns.to_vec();
        match task {
            Column::Phase { p, col } => {
                let h = jacobian_step(unknowns[col]);
                perturbed[col] += h;
                let zmp = zmp_paths(&self.phases, self.layout.corrections(&perturbed), self.rest);
                let mut warm = self.end_warm[p].clone();
                let previous = if p > 0 { Some(&evaluated[p - 1].def) } else { None };
                let (_, blocks) =
                    self.evaluate_phase(&perturbed, p, previous, zmp[p], &mut warm, &self.jacobian_ode)?;
                let row0 = self.layout.row(p, 0);
                Ok(blocks
                    .iter()
                    .flatten()
                    .enumerate()
                    .map(|(r, v)| (row0 + r, col, (v - residual[row0 + r]) / h))
                    .collect())
            }
            Column::Start { p, col } => {
                let h = jacobian_step(unknowns[col]);
                perturbed[col] += h;
                let mut warm = self.end_warm[p].clone();
                let zmp = zmp_paths(&self.phases, self.layout.corrections(unknowns), self.rest)[p];
                let (start, _) =
                    self.start_phase(&perturbed, p, Some(&evaluated[p - 1].def), zmp, &mut warm)?;
                let step = &evaluated[p].step;
                let (sol, _) = self.integrate_segment(
                    p,
                    0,
                    step,
                    start.plan.start,
                    &step.segment_warm_starts[0],
                    &self.jacobian_ode,
                )?;
                let block = self.segment_residual(unknowns, p, 0, &sol);
                let row = self.layout.row(p, 0);
                Ok(block
                    .iter()
                    .enumerate()
                    .map(|(r, v)| (row + r, col, (v - residual[row + r]) / h))
                    .collect())
            }
            Column::Segment { p, j, col } => {
                let h = jacobian_step(unknowns[col]);
                perturbed[col] += h;
                let step = &evaluated[p].step;
                let start = state_at(&perturbed, self.layout.node(p, j));
                let (sol, _) = self.integrate_segment(
                    p,
                    j,
                    step,
                    start,
                    &step.segment_warm_starts[j],
                    &self.jacobian_ode,
                )?;
                let block = self.segment_residual(unknowns, p, j, &sol);
                let row = self.layout.row(p, j);
                Ok(block
                    .iter()
                    .enumerate()
                    .map(|(r, v)| (row + r, col, (v - residual[row + r]) / h))
                    .collect())
            }
        }
    }
}

/// The integrator's tolerances for the Jacobian's differences, relative to the residual's:
/// the chord steps only need the Jacobian to a few digits, and each difference is taken
/// between two integrations with the same options.
const JACOBIAN_TOLERANCE_FACTOR: f64 = 1000.0;

/// The forward-difference step of the Jacobian's columns: far above the looser
/// integration's error, far below the scale of the walk's nonlinearity.
fn jacobian_step(u: f64) -> f64 {
    1e-5 * u.abs().max(1.0)
}

/// An integrated segment: its solution, the IK configuration at its start, its residual
/// block.
type IntegratedSegment = (StepSolution, Vec<f64>, [f64; 4]);

/// One finite-difference column of the Jacobian.
#[derive(Clone, Copy, Debug)]
enum Column {
    /// An input of the whole phase p (the previous end state, its ZMP correction).
    Phase { p: usize, col: usize },
    /// The previous end state when it moves only phase p's start state (its trajectories
    /// stay): segment 0 only.
    Start { p: usize, col: usize },
    /// Interior node j of phase p: moves segment j only.
    Segment { p: usize, j: usize, col: usize },
}

/// Why a Jacobian stopped.
pub(crate) enum JacobianStop {
    /// A perturbed point cannot be evaluated.
    Infeasible(Infeasible),
    /// The budget ran out.
    OutOfTime,
}

/// A phase that continues on the rooting of the one before (no support exchange): its start
/// is the state as it is.
fn same_rooting(post: crate::exchange::PostExchange) -> Exchange {
    Exchange { post, landing_pose: Se3::IDENTITY, landing_speed: 0.0, impact: None }
}

/// The first phase's start: the robot standing still with the CoM above `rest` (world) at
/// the first step's CoM height, both soles where the plan starts, the pelvis and the upper
/// body at the first step's targets.
fn standing_start(
    robot: &WalkingRobot,
    phases: &[WalkPhaseDef],
    rest: [f64; 2],
    ik: &IkOptions,
) -> Result<Exchange, Infeasible> {
    let first = &phases[0];
    let stance = robot.stance(first.planned.stance);
    let task = &stance.task;
    let step = phases.iter().find_map(|p| p.step.as_ref()).expect("a walk has a single support");
    let other = first.planned.soles[super::phases::slot(first.planned.stance.other())];
    let r = first.frame.to_local(rest);
    let o = first.frame.to_local([other.x, other.y]);
    let mut xi = vec![0.0; task.n()];
    xi[0] = r[0];
    xi[1] = r[1];
    xi[COM_Z] = first.com_height;
    xi[SWING_X] = o[0];
    xi[SWING_Y] = o[1];
    xi[SWING_YAW] = wrap_angle(other.yaw - first.frame.yaw);
    xi[PELVIS_ROLL] = step.pelvis_end[0];
    xi[PELVIS_PITCH] = step.pelvis_end[1];
    xi[PELVIS_YAW] = step.pelvis_end[2];
    for (i, &j) in task.other_joints().iter().enumerate() {
        xi[FIRST_JOINT + i] = step.joint_end[j];
    }
    let mut q = bent_knee_guess(task, &step.joint_end);
    let mut tdata = TaskData::new(task);
    solve_with_continuation(task, &mut tdata, &xi, &mut q, ik)
        .map_err(|source| Infeasible::EndConfiguration { step: 0, source: Box::new(source) })?;
    let qd = vec![0.0; q.len()];
    let post =
        post_exchange_state(stance, &q, &qd).map_err(|source| Infeasible::Exchange { step: 0, source })?;
    Ok(same_rooting(post))
}
