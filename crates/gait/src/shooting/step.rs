//! One step of the cycle: as it starts (after its exchange, planned) and as evaluated (its
//! shooting segments integrated).

use crate::exchange::Exchange;
use crate::plan::StepPlan;
use egait_essential::{EssentialModel, StepSolution};

/// A step after its exchange, before integration: the exchange, the plan, the essential
/// model, and the joint state before the exchange.
#[derive(Debug, Clone)]
pub(crate) struct StepStart {
    pub(crate) exchange: Exchange,
    pub(crate) plan: StepPlan,
    pub(crate) model: EssentialModel,
    pub(crate) q_before: Vec<f64>,
    pub(crate) qd_before: Vec<f64>,
}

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
    /// IK warm start of each segment: the exchange's configuration for the first; for the
    /// others, a configuration near the segment's start (in the periodic search, the IK
    /// solution at the end of the segment before, from which the next evaluations integrate
    /// that segment).
    pub segment_warm_starts: Vec<Vec<f64>>,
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
    pub(crate) fn planned(start: StepStart, duration: f64) -> EvaluatedStep {
        let StepStart { exchange, plan, model, q_before, qd_before } = start;
        let segment_warm_starts = vec![exchange.post.q.clone()];
        EvaluatedStep {
            exchange,
            plan,
            model,
            segments: Vec::new(),
            segment_warm_starts,
            q_before,
            qd_before,
            duration,
        }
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
