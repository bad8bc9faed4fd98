//! The shooting segments of started steps, integrated: in parallel over every segment of
//! every step once each segment has a warm start kept from an accepted evaluation; until
//! then, in parallel over the steps, each step's segments one after the other (each from the
//! end of the one before).
//!
//! Each segment's numbers depend only on its own inputs (start state, plan, warm start), not
//! on which thread runs it or when, so the residual is the same either way.

use super::PeriodicShooting;
use crate::shooting::error::Infeasible;
use crate::shooting::step::{EvaluatedStep, StepStart};
use egait_essential::StepSolution;
use rayon::prelude::*;

/// A segment integrated: its solution and the IK solution at its end.
type Integrated = (StepSolution, Vec<f64>);
/// A step's segments integrated: the evaluated step and its residual blocks.
type Chained = (EvaluatedStep, Vec<[f64; 4]>);

impl PeriodicShooting<'_> {
    /// Integrates the segments of the started steps `starts` (step index, start) and writes
    /// their residual blocks into `residual`. The first failure in the steps' order is the
    /// error. The warm start recorded for segment j > 0 ([`EvaluatedStep::segment_warm_starts`])
    /// is the IK solution at the end of segment j - 1 of this evaluation.
    pub(super) fn integrate_started(
        &self,
        unknowns: &[f64],
        starts: Vec<(usize, StepStart)>,
        residual: &mut [f64],
    ) -> Result<Vec<EvaluatedStep>, Infeasible> {
        let n_segments = self.layout.segments();
        let kept = starts.iter().all(|(k, _)| self.segment_warm_starts[*k].len() == n_segments);
        let mut evaluated = Vec::with_capacity(starts.len());
        let mut blocks = Vec::with_capacity(starts.len());
        if kept {
            let tasks: Vec<(usize, usize)> =
                (0..starts.len()).flat_map(|i| (0..n_segments).map(move |j| (i, j))).collect();
            let mut first_tries: Vec<Result<Integrated, Infeasible>> = tasks
                .par_iter()
                .map(|&(i, j)| {
                    let (k, start) = &starts[i];
                    let warm = if j == 0 { &start.exchange.post.q } else { &self.segment_warm_starts[*k][j] };
                    self.integrate_node(unknowns, *k, j, start, warm)
                })
                .collect();
            let mut tries = first_tries.drain(..);
            for (k, start) in starts {
                let segments: Vec<Result<Integrated, Infeasible>> = tries.by_ref().take(n_segments).collect();
                let (step, step_blocks) = self.chain(unknowns, k, start, segments)?;
                evaluated.push(step);
                blocks.push((k, step_blocks));
            }
        } else {
            let chains: Vec<(usize, Result<Chained, Infeasible>)> = starts
                .into_par_iter()
                .map(|(k, start)| (k, self.chain(unknowns, k, start, Vec::new())))
                .collect();
            for (k, chain) in chains {
                let (step, step_blocks) = chain?;
                evaluated.push(step);
                blocks.push((k, step_blocks));
            }
        }
        for (k, step_blocks) in blocks {
            for (j, block) in step_blocks.iter().enumerate() {
                residual[self.layout.block(k, j)].copy_from_slice(block);
            }
        }
        Ok(evaluated)
    }

    /// Step k's segments in order, each taken from `tried` (integrated from its kept warm
    /// start) when that succeeded, else integrated from the end of the segment before (the
    /// IK solution there); with their residual blocks.
    fn chain(
        &self,
        unknowns: &[f64],
        k: usize,
        start: StepStart,
        tried: Vec<Result<Integrated, Infeasible>>,
    ) -> Result<Chained, Infeasible> {
        let n_segments = self.layout.segments();
        let mut blocks = Vec::with_capacity(n_segments);
        let mut segments = Vec::with_capacity(n_segments);
        let mut segment_warm_starts = Vec::with_capacity(n_segments);
        let mut warm = start.exchange.post.q.clone();
        let mut tried = tried.into_iter();
        for j in 0..n_segments {
            let (sol, next) = match tried.next() {
                Some(Ok(x)) => x,
                // The kept warm start is too far off: from the chain's, reporting the first error.
                Some(Err(e)) if j > 0 => self.integrate_node(unknowns, k, j, &start, &warm).map_err(|_| e)?,
                Some(Err(e)) => return Err(e),
                None => self.integrate_node(unknowns, k, j, &start, &warm)?,
            };
            blocks.push(self.segment_residual(unknowns, k, j, &sol));
            segment_warm_starts.push(std::mem::replace(&mut warm, next));
            segments.push(sol);
        }
        let duration = segments.last().map_or(0.0, |s: &StepSolution| s.t_end());
        let StepStart { exchange, plan, model, q_before, qd_before } = start;
        let step = EvaluatedStep {
            exchange,
            plan,
            model,
            segments,
            segment_warm_starts,
            q_before,
            qd_before,
            duration,
        };
        Ok((step, blocks))
    }

    /// Segment j of started step k, from its node (the step's start state for j = 0) with IK
    /// warm start `warm`.
    fn integrate_node(
        &self,
        unknowns: &[f64],
        k: usize,
        j: usize,
        start: &StepStart,
        warm: &[f64],
    ) -> Result<Integrated, Infeasible> {
        let from = if j == 0 { start.plan.start } else { self.layout.node_state(unknowns, k, j) };
        self.integrate_segment(k, j, &start.model, &start.plan, from, warm)
    }
}
