//! Newton-Raphson inverse kinematics `q = f^-1(xi_d)` (eq. 47), warm-started from the
//! previous sample and safeguarded by a backtracking line search and damped steps.

use crate::coordinates::{FIRST_JOINT, N_TASK, SWING_ROLL, TaskModel};
use crate::error::{IkError, IkFailure};
use crate::jacobian::evaluate;
use crate::lu::{Lu12, Mat12};
use crate::maps::{condition_estimate, factor, near_null_motion, relative_pivot};
use crate::workspace::{JacobianState, TaskData};
use std::f64::consts::PI;

/// What the solver does when the solution leaves a joint's URDF position limits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum JointLimitPolicy {
    /// Return the solution and list the excursions ([`IkReport::limit_violations`],
    /// [`TaskData::limit_violations`]): the paper's gaits exceed ROMEO's ankle limits.
    #[default]
    Report,
    /// Fail with [`IkFailure::JointLimit`] for the largest excursion.
    Error,
}

/// Settings of [`inverse_kinematics`].
///
/// ```
/// use egait_kinematics::{IkOptions, JointLimitPolicy};
/// let strict = IkOptions { joint_limits: JointLimitPolicy::Error, ..IkOptions::default() };
/// assert_eq!(strict.tolerance, 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkOptions {
    /// Convergence when `max_i |xi_i(q) - xi_d,i| <= tolerance` (m and rad, angles wrapped).
    /// It must exceed the rounding floor of xi (about 1e-15 for ROMEO).
    pub tolerance: f64,
    /// Newton iterations allowed.
    pub max_iterations: usize,
    /// Largest change of any joint in one iteration (rad or m): longer steps are shortened
    /// (same direction) before the line search.
    pub max_step: f64,
    /// Smallest line-search step, as a fraction of the (capped) step.
    pub min_step_fraction: f64,
    /// Levenberg-Marquardt damping of the fallback step, relative to the largest diagonal
    /// entry of `A^T A`.
    pub damping: f64,
    /// What a joint outside its URDF limits at the solution does.
    pub joint_limits: JointLimitPolicy,
    /// Estimate the condition number of `J_xi` at the solution (a few extra solves).
    pub estimate_condition: bool,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            tolerance: 1e-12,
            max_iterations: 50,
            max_step: 0.5,
            min_step_fraction: 1.0 / 1024.0,
            damping: 1e-3,
            joint_limits: JointLimitPolicy::Report,
            estimate_condition: true,
        }
    }
}

/// A joint outside its URDF position limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimitViolation {
    /// Index of the joint in `q` (name: [`TaskModel::joint_name`]).
    pub joint: usize,
    /// Its value.
    pub value: f64,
    /// Its lower limit.
    pub lower: f64,
    /// Its upper limit.
    pub upper: f64,
    /// Signed excursion: `value - lower < 0` below, `value - upper > 0` above.
    pub excess: f64,
}

/// How an inverse-kinematics solve went.
#[must_use]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkReport {
    /// Newton iterations (steps taken); 0 when the start already met the tolerance.
    pub iterations: usize,
    /// `max_i |xi_i(q) - xi_d,i|` at the solution (angles wrapped).
    pub residual: f64,
    /// The coordinate where it is largest.
    pub worst_coordinate: usize,
    /// Estimated 1-norm condition number `||J_xi||_1 ||J_xi^-1||_1` at the solution (NaN
    /// when not asked for; infinite when `J_xi` is singular there). `||J_xi^-1||_1` comes
    /// from Hager's estimator with Higham's refinements (LAPACK `xLACON`) through the LU
    /// factors, allocation-free: a lower bound, in practice within a factor 3. The rows mix
    /// metres and radians, so the number depends on the units.
    pub condition: f64,
    /// Iterations that fell back on a damped (Levenberg-Marquardt) step.
    pub damped_steps: usize,
    /// How many joints are outside their URDF limits (listed in
    /// [`TaskData::limit_violations`]).
    pub limit_violations: usize,
    /// The largest excursion, if any.
    pub worst_limit_violation: Option<LimitViolation>,
}

/// Wraps an angle to (-pi, pi].
#[inline]
#[must_use]
pub fn wrap_angle(a: f64) -> f64 {
    let w = a - 2.0 * PI * (a / (2.0 * PI)).round();
    if w <= -PI { w + 2.0 * PI } else { w }
}

/// `r = xi_d - xi` with the six angles wrapped; returns (index of the largest |r_i|, ||r||_2).
fn residual(xi_d: &[f64], xi: &[f64], r: &mut [f64]) -> (usize, f64) {
    let (mut worst, mut worst_abs, mut sum) = (0, -1.0_f64, 0.0);
    for (i, ((r, d), x)) in r.iter_mut().zip(xi_d).zip(xi).enumerate() {
        let mut e = d - x;
        if (SWING_ROLL..N_TASK).contains(&i) {
            e = wrap_angle(e);
        }
        *r = e;
        sum += e * e;
        if e.abs() > worst_abs || e.is_nan() {
            worst = i;
            worst_abs = if e.is_nan() { f64::INFINITY } else { e.abs() };
        }
    }
    (worst, sum.sqrt())
}

/// The damped step `dq_other = r_other`, `(A^T A + mu I) dq_legs = A^T (r_task - B r_other)`
/// into `data.step`.
fn damped_direction(task: &TaskModel, data: &mut TaskData, damping: f64) {
    let jac = &data.jac;
    let r = &data.residual;
    let mut rhs = [0.0; N_TASK];
    rhs.copy_from_slice(&r[..N_TASK]);
    for (k, &j) in task.other_joints.iter().enumerate() {
        let x = r[FIRST_JOINT + k];
        data.step[j] = x;
        for (row, b) in rhs.iter_mut().zip(&jac.b[k]) {
            *row -= b * x;
        }
    }
    let a = &jac.a;
    let mut m: Mat12 = [[0.0; N_TASK]; N_TASK];
    let mut g = [0.0; N_TASK];
    for i in 0..N_TASK {
        for j in i..N_TASK {
            let s: f64 = (0..N_TASK).map(|k| a[k][i] * a[k][j]).sum();
            m[i][j] = s;
            m[j][i] = s;
        }
        g[i] = (0..N_TASK).map(|k| a[k][i] * rhs[k]).sum();
    }
    let mu = damping * (0..N_TASK).map(|i| m[i][i]).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
    for (i, row) in m.iter_mut().enumerate() {
        row[i] += mu;
    }
    let mut lu = Lu12::default();
    lu.factor(&m);
    lu.solve(&mut g);
    for (k, &j) in task.leg_joints.iter().enumerate() {
        data.step[j] = g[k];
    }
}

/// Backtracking along `data.step` from `q`: the first fraction `alpha` (from the capped
/// step, halving) whose residual norm is below `(1 - 1e-4 alpha) norm` is accepted; `q`,
/// `data.residual`, `data.xi` and the Jacobian blocks then describe the new point.
/// Returns the new (worst index, norm), or `None` when no step down to the smallest
/// fraction lowers the residual.
fn line_search(
    task: &TaskModel,
    data: &mut TaskData,
    xi_d: &[f64],
    q: &mut [f64],
    norm: f64,
    options: &IkOptions,
) -> Option<(usize, f64)> {
    let longest = data.step.iter().fold(0.0_f64, |m, s| m.max(s.abs()));
    if !longest.is_finite() {
        return None;
    }
    let cap = if longest > options.max_step { options.max_step / longest } else { 1.0 };
    let mut alpha = 1.0;
    while alpha >= options.min_step_fraction {
        let mut q_trial = std::mem::take(&mut data.q_trial);
        for ((t, q), s) in q_trial.iter_mut().zip(q.iter()).zip(&data.step) {
            *t = q + alpha * cap * s;
        }
        evaluate(task, data, &q_trial, true);
        let (worst, trial) = residual(xi_d, &data.xi, &mut data.residual_trial);
        if trial.is_finite() && trial <= (1.0 - 1e-4 * alpha * cap) * norm {
            std::mem::swap(&mut data.residual, &mut data.residual_trial);
            q.copy_from_slice(&q_trial);
            data.q_trial = q_trial;
            return Some((worst, trial));
        }
        data.q_trial = q_trial;
        alpha *= 0.5;
    }
    None
}

/// Solves `xi(q) = xi_d` for `q` by Newton-Raphson (eq. 47; the paper: "computed by finding
/// the numerical solution of xi_d - xi by means of the Newton-Raphson method"), starting
/// from the `q` passed in (the previous sample's solution: 1-3 iterations for a sample 1 ms
/// further along a walk) and leaving the solution there.
///
/// Each iteration solves `J_xi dq = xi_d - xi(q)` (angles wrapped to (-pi, pi]) through the
/// block LU of `J_xi`, shortens `dq` to at most [`IkOptions::max_step`] per joint, and
/// backtracks (halving) until the residual norm drops (Armijo, `1 - 1e-4 alpha`). Where
/// `J_xi` is singular, or the Newton step does not descend, a Levenberg-Marquardt step
/// `(A^T A + mu I)^-1 A^T r` is tried instead. Converged when `max |xi - xi_d| <=
/// tolerance`. At the solution `J_xi` is left evaluated and factored in `data` for
/// [`crate::joint_velocities`] (eq. 48) and [`crate::joint_accelerations`] (eq. 49), and the
/// joints outside their URDF limits are listed.
///
/// On failure `q` holds the last accepted iterate and the error says which coordinate has
/// the largest residual, its value, the iteration count and why. A
/// [`JointLimitPolicy::Error`] failure still leaves the solution in `q` and `J_xi` factored.
///
/// # Panics
/// When `xi_d` or `q` does not have one entry per joint, or the options are not usable
/// (tolerance not positive, `max_step` not positive, `min_step_fraction` outside (0, 1],
/// negative damping).
///
/// Convergence radius (ROMEO, walking postures with knees bent 0.3-0.8 rad; property test
/// `ik_converges_from_random_starts_within_the_radius`): from any start with every joint
/// within 0.3 rad of the solution, the solve converges to that same solution.
///
/// ```
/// use egait_kinematics::{COM_X, IkOptions, TaskData, TaskModel, inverse_kinematics, task_coordinates};
/// use egait_rbd::{Model, Rooting, robots::ROMEO_URDF};
///
/// let model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("l_sole"))?;
/// let task = TaskModel::new(&model, "body", "r_sole")?;
/// let mut data = TaskData::new(&task);
/// let mut q = vec![0.0; task.n()];
/// for leg in ["L", "R"] {
///     q[model.joint_index(&format!("{leg}HipPitch"))?] = -0.3;
///     q[model.joint_index(&format!("{leg}KneePitch"))?] = 0.6;
///     q[model.joint_index(&format!("{leg}AnklePitch"))?] = -0.3;
/// }
/// let mut xi_d = task_coordinates(&task, &mut data, &q).to_vec();
/// xi_d[COM_X] += 0.02; // lean 2 cm forward
/// let report = inverse_kinematics(&task, &mut data, &xi_d, &mut q, &IkOptions::default())?;
/// assert!(report.residual <= 1e-12 && report.iterations <= 6);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn inverse_kinematics(
    task: &TaskModel,
    data: &mut TaskData,
    xi_d: &[f64],
    q: &mut [f64],
    options: &IkOptions,
) -> Result<IkReport, IkError> {
    check_arguments(task, xi_d, q, options);
    // Warm start from the previous solution: when `q` is exactly where J_xi was last
    // factored, that factorisation is J_xi at q and the first Newton step reuses it.
    let mut factored_at_q = data.jac.state == JacobianState::Factored && data.jac.q == q;
    data.limit_violations.clear();
    let (mut worst, mut norm) = start_residual(task, data, xi_d, q, !factored_at_q)?;
    let (mut iterations, mut damped_steps) = (0, 0);
    loop {
        if !factored_at_q {
            factor(task, data);
        }
        factored_at_q = false;
        if data.residual[worst].abs() <= options.tolerance {
            break;
        }
        let step = if iterations == options.max_iterations {
            Err(max_iterations_failure(task, data, options))
        } else {
            newton_iteration(task, data, xi_d, q, norm, options, &mut damped_steps)
        };
        match step {
            Ok(next) => (worst, norm) = next,
            Err(reason) => return Err(ik_error(task, data, reason, worst, norm, iterations)),
        }
        iterations += 1;
    }
    data.jac.q.copy_from_slice(q);
    let condition = if options.estimate_condition { condition_estimate(task, data) } else { f64::NAN };
    let worst_violation = list_limit_violations(task, data, q);
    if let (JointLimitPolicy::Error, Some(v)) = (options.joint_limits, worst_violation) {
        let reason = IkFailure::JointLimit {
            joint: task.joint_name(v.joint).to_owned(),
            value: v.value,
            lower: v.lower,
            upper: v.upper,
            excess: v.excess,
        };
        return Err(ik_error(task, data, reason, worst, norm, iterations));
    }
    Ok(IkReport {
        iterations,
        residual: data.residual[worst].abs(),
        worst_coordinate: worst,
        condition,
        damped_steps,
        limit_violations: data.limit_violations.len(),
        worst_limit_violation: worst_violation,
    })
}

/// The panics of [`inverse_kinematics`]: one entry per joint in `xi_d` and `q`, usable
/// options.
fn check_arguments(task: &TaskModel, xi_d: &[f64], q: &[f64], options: &IkOptions) {
    let n = task.n();
    assert_eq!(xi_d.len(), n, "xi_d has {} entries; the task has {n} coordinates", xi_d.len());
    assert_eq!(q.len(), n, "q has {} entries; the model has {n} joints", q.len());
    assert!(
        options.tolerance > 0.0
            && options.max_step > 0.0
            && options.min_step_fraction > 0.0
            && options.min_step_fraction <= 1.0
            && options.damping >= 0.0,
        "unusable IK options {options:?}: tolerance and max_step must be positive, min_step_fraction in (0, 1], damping >= 0"
    );
}

/// The error of a failed solve: `reason`, and the residual of `coordinate` as it stands in
/// `data`.
fn ik_error(
    task: &TaskModel,
    data: &TaskData,
    reason: IkFailure,
    coordinate: usize,
    norm: f64,
    iterations: usize,
) -> IkError {
    IkError {
        reason,
        coordinate,
        coordinate_name: task.coordinate_name(coordinate).to_owned(),
        residual: data.residual[coordinate],
        residual_norm: norm,
        iterations,
    }
}

/// The residual at the start, `xi(q)` evaluated (with its Jacobian blocks when
/// `with_jacobian`): (worst index, norm). A non-finite `xi_d`, `q` or `xi(q)` is an error.
fn start_residual(
    task: &TaskModel,
    data: &mut TaskData,
    xi_d: &[f64],
    q: &[f64],
    with_jacobian: bool,
) -> Result<(usize, f64), IkError> {
    if let Some(i) = xi_d.iter().position(|v| !v.is_finite()) {
        data.jac.state = JacobianState::Stale;
        data.residual[i] = xi_d[i];
        return Err(ik_error(task, data, IkFailure::NonFinite { what: "xi_d" }, i, f64::NAN, 0));
    }
    if q.iter().any(|v| !v.is_finite()) {
        data.jac.state = JacobianState::Stale;
        data.residual.fill(f64::NAN);
        return Err(ik_error(task, data, IkFailure::NonFinite { what: "the initial q" }, 0, f64::NAN, 0));
    }
    // A warm start from the last solution finds xi(q) already evaluated there.
    if with_jacobian || data.xi_at != q {
        evaluate(task, data, q, with_jacobian);
    }
    let (worst, norm) = residual(xi_d, &data.xi, &mut data.residual);
    if !norm.is_finite() {
        data.jac.state = JacobianState::Stale;
        let reason = IkFailure::NonFinite { what: "xi(q) at the start" };
        return Err(ik_error(task, data, reason, worst, norm, 0));
    }
    Ok((worst, norm))
}

/// The iteration budget is spent: the failure, with the condition of `J_xi` at the last
/// iterate.
fn max_iterations_failure(task: &TaskModel, data: &mut TaskData, options: &IkOptions) -> IkFailure {
    let condition = condition_estimate(task, data);
    data.jac.state = JacobianState::Stale;
    IkFailure::MaxIterations {
        max_iterations: options.max_iterations,
        tolerance: options.tolerance,
        condition,
    }
}

/// One iteration from `q` (where `J_xi` is evaluated and factored, or found singular): the
/// Newton step with backtracking, else the damped step (counted in `damped_steps`). Returns
/// the new (worst index, norm), `q` moved; or why neither step lowers the residual.
fn newton_iteration(
    task: &TaskModel,
    data: &mut TaskData,
    xi_d: &[f64],
    q: &mut [f64],
    norm: f64,
    options: &IkOptions,
    damped_steps: &mut usize,
) -> Result<(usize, f64), IkFailure> {
    if data.jac.state == JacobianState::Factored {
        let TaskData { jac, residual, step, .. } = data;
        jac.solve(task, residual, step);
        if let Some(accepted) = line_search(task, data, xi_d, q, norm, options) {
            return Ok(accepted);
        }
        // Back to the blocks at q for the damped step.
        evaluate(task, data, q, true);
        factor(task, data);
    }
    *damped_steps += 1;
    damped_direction(task, data, options.damping);
    line_search(task, data, xi_d, q, norm, options).ok_or_else(|| stuck_failure(task, data, q))
}

/// Neither step lowers the residual at `q`: a singular `J_xi`, or a target out of reach,
/// with the joint motion closest to the null space of `J_xi`.
fn stuck_failure(task: &TaskModel, data: &mut TaskData, q: &[f64]) -> IkFailure {
    evaluate(task, data, q, true);
    factor(task, data);
    let near_null = near_null_motion(task, &data.jac);
    let reason = if data.jac.state == JacobianState::Singular {
        IkFailure::SingularJacobian { relative_pivot: relative_pivot(&data.jac), near_null }
    } else {
        IkFailure::Unreachable { condition: condition_estimate(task, data), near_null }
    };
    data.jac.state = JacobianState::Stale;
    reason
}

/// Lists the joints of `q` outside their URDF limits in `data.limit_violations` (continuous
/// joints have none); returns the largest excursion.
fn list_limit_violations(task: &TaskModel, data: &mut TaskData, q: &[f64]) -> Option<LimitViolation> {
    let mut worst_violation: Option<LimitViolation> = None;
    for (j, joint) in task.model.joints().iter().enumerate() {
        let Some(limits) = joint.limits.filter(|_| !joint.continuous) else { continue };
        let excess = limits.position_excess(q[j]);
        if excess == 0.0 {
            continue;
        }
        let v = LimitViolation { joint: j, value: q[j], lower: limits.lower, upper: limits.upper, excess };
        data.limit_violations.push(v);
        if worst_violation.is_none_or(|w| excess.abs() > w.excess.abs()) {
            worst_violation = Some(v);
        }
    }
    worst_violation
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_wrap_into_the_half_open_interval() {
        // (-pi, pi]: pi stays, -pi becomes pi, 3 pi/2 becomes -pi/2.
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
        assert!((wrap_angle(1.5 * PI) + 0.5 * PI).abs() < 1e-15);
        assert!((wrap_angle(-7.0) - (-7.0 + 2.0 * PI)).abs() < 1e-15);
        assert_eq!(wrap_angle(0.25), 0.25);
    }
}
