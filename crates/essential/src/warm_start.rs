//! A second-order warm start of the IK (eq. 47) from the previous evaluation.
//!
//! From the previous solution `q`, where `J_xi` is still factored, the IK's first Newton
//! step `dq = J_xi^-1 (xi_d - xi(q))` is the linear predictor; it misses the curvature of
//! xi, `dq* = dq - 1/2 J_xi^-1 d2xi[dq*, dq*] + O(|dq|^3)`, and on samples 1 ms apart that
//! error costs a third Newton iteration (a Jacobian evaluation and an LU). Consecutive
//! evaluations move along the motion, `dq ~ s qd`, and the drift `Jdot_xi qd = d2xi[qd, qd]`
//! at `(q, qd)` is already computed for eq. (49): subtracting `1/2 s^2 J_xi^-1 Jdot_xi qd`
//! leaves only the cubic term and the part of `dq` across `qd`, so the Newton iterations
//! start one quadratic step further. Only the start changes: the IK still iterates to its
//! tolerance from there.

use egait_kinematics::{N_TASK, SWING_ROLL, TaskData, TaskModel, solve_task_jacobian, wrap_angle};

/// The curvature correction is used only while it stays this small against the linear
/// step: a larger one means the step does not follow `qd` (or is not small), where the
/// quadratic model is no better than the linear one.
const LARGEST_CORRECTION: f64 = 0.1;

/// Buffers of the warm start, and whether the previous evaluation left what it needs.
#[derive(Debug)]
pub(crate) struct WarmStart {
    /// The last evaluation finished its joint motion: `J_xi` factored at its `q`, its `qd`
    /// and the drift `Jdot_xi qd` at `(q, qd)` in the data.
    ready: bool,
    residual: Vec<f64>,
    linear_step: Vec<f64>,
    curvature: Vec<f64>,
}

impl WarmStart {
    /// Buffers for `n` joints; the first evaluation starts from the given `q` as it is.
    pub(crate) fn new(n: usize) -> WarmStart {
        WarmStart { ready: false, residual: vec![0.0; n], linear_step: vec![0.0; n], curvature: vec![0.0; n] }
    }

    /// The joint motion of an evaluation is complete at `q` (`J_xi` factored there, `qd`
    /// and the drift at `(q, qd)` computed): the next evaluation may predict from it.
    pub(crate) fn motion_complete(&mut self) {
        self.ready = true;
    }

    /// Moves `q`, the previous solution, to the second-order prediction of the solution
    /// for `xi_d`; leaves it as it is when the previous evaluation did not complete its
    /// joint motion at this `q`, when a joint would move more than `max_step` (a jump the
    /// IK's line search should handle), or when the prediction is not clearly better than
    /// the IK's own first step.
    pub(crate) fn predict(
        &mut self,
        task: &TaskModel,
        task_data: &mut TaskData,
        xi_d: &[f64],
        q: &mut [f64],
        qd: &[f64],
        max_step: f64,
    ) {
        if !std::mem::take(&mut self.ready) || task_data.jacobian_configuration() != Some(&*q) {
            return;
        }
        task_residual(xi_d, task_data.xi(), &mut self.residual);
        let WarmStart { residual, linear_step, curvature, .. } = self;
        if solve_task_jacobian(task, task_data, residual, linear_step).is_err() {
            return;
        }
        residual.copy_from_slice(task_data.drift());
        if solve_task_jacobian(task, task_data, residual, curvature).is_err() {
            return;
        }
        let largest = |v: &[f64]| v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let step = largest(linear_step);
        let Some(s) = step_along(linear_step, qd).filter(|_| step <= max_step) else { return };
        let half_s2 = 0.5 * s * s;
        let correction = half_s2 * largest(curvature);
        if correction.is_nan() || correction > LARGEST_CORRECTION * step {
            return;
        }
        for ((q, dq), c) in q.iter_mut().zip(linear_step.iter()).zip(curvature.iter()) {
            *q += dq - half_s2 * c;
        }
    }
}

/// `r = xi_d - xi` with the six angles wrapped, as the IK takes it.
fn task_residual(xi_d: &[f64], xi: &[f64], r: &mut [f64]) {
    for (i, ((r, d), x)) in r.iter_mut().zip(xi_d).zip(xi).enumerate() {
        let e = d - x;
        *r = if (SWING_ROLL..N_TASK).contains(&i) { wrap_angle(e) } else { e };
    }
}

/// The least-squares `s` of `dq ~ s qd`; `None` when the joints were at rest.
fn step_along(dq: &[f64], qd: &[f64]) -> Option<f64> {
    let speed2: f64 = qd.iter().map(|v| v * v).sum();
    let s = dq.iter().zip(qd).map(|(a, b)| a * b).sum::<f64>() / speed2;
    (speed2 > 0.0 && s.is_finite()).then_some(s)
}
