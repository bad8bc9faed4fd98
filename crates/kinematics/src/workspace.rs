//! [`TaskData`]: every buffer the task-space algorithms need, allocated once per
//! [`TaskModel`] so that xi, `J_xi`, the drift, the velocity and acceleration maps and the
//! inverse kinematics allocate nothing afterwards.

use crate::coordinates::{N_TASK, TaskModel};
use crate::ik::LimitViolation;
use crate::lu::{Lu12, Mat12};
use egait_rbd::Data;
use faer::dyn_stack::{MemBuffer, StackReq};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::{Mat, Par};

/// How `J_xi` is factored and solved.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LinearSolver {
    /// Exploits `J_xi = [[A, B], [0, I]]` (columns legs first): a 12 x 12 LU of the leg
    /// block `A` on fixed-size arrays, `B` touching the CoM rows only. The fast path.
    #[default]
    Block,
    /// The full n x n `J_xi` and faer's LU with partial pivoting (buffers reused). Same
    /// results, slower; kept as the reference the block path is tested against.
    Dense,
}

/// Whether the Jacobian buffers describe a configuration, and whether it is factored.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum JacobianState {
    /// Nothing valid.
    Stale,
    /// `a`, `b` hold `J_xi` at `q`.
    Evaluated,
    /// ... and the chosen solver's factorisation is regular.
    Factored,
    /// ... and the factorisation found it singular.
    Singular,
}

/// faer's LU of the full `J_xi`, with its reused buffers.
pub(crate) struct DenseLu {
    pub lu: Mat<f64>,
    pub perm: Vec<usize>,
    pub perm_inv: Vec<usize>,
    pub rhs: Mat<f64>,
    pub stack: MemBuffer,
    pub relative_pivot: f64,
}

impl std::fmt::Debug for DenseLu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DenseLu").field("lu", &self.lu).field("perm", &self.perm).finish_non_exhaustive()
    }
}

impl DenseLu {
    fn new(n: usize) -> DenseLu {
        let req = StackReq::any_of(&[
            factor::lu_in_place_scratch::<usize, f64>(n, n, Par::Seq, Default::default()),
            solve::solve_in_place_scratch::<usize, f64>(n, 1, Par::Seq),
            solve::solve_transpose_in_place_scratch::<usize, f64>(n, 1, Par::Seq),
        ]);
        DenseLu {
            lu: Mat::zeros(n, n),
            perm: vec![0; n],
            perm_inv: vec![0; n],
            rhs: Mat::zeros(n, 1),
            stack: MemBuffer::new(req),
            relative_pivot: 0.0,
        }
    }
}

/// `J_xi` at one configuration, in blocks, with its factorisation.
#[derive(Debug)]
pub(crate) struct Jacobian {
    /// The configuration the blocks describe (when not `Stale`).
    pub q: Vec<f64>,
    pub state: JacobianState,
    /// `A`: rows CoM, swing sole, pelvis; columns the leg joints (`TaskModel::leg_joints`).
    pub a: Mat12,
    /// `B`: the CoM rows of the columns of the remaining joints (the other task rows are 0).
    pub b: Vec<[f64; 3]>,
    pub solver: LinearSolver,
    pub lu: Lu12,
    /// The full n x n `J_xi` (columns in `q` order), assembled on demand or by the dense solver.
    pub full: Mat<f64>,
    pub dense: Option<DenseLu>,
}

/// The preallocated workspace of the task-space algorithms for one [`TaskModel`].
///
/// ```
/// use egait_kinematics::{LinearSolver, TaskData, TaskModel};
/// use egait_rbd::{Model, Rooting, robots::ROMEO_URDF};
///
/// let model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("r_sole"))?;
/// let task = TaskModel::new(&model, "body", "l_sole")?;
/// let fast = TaskData::new(&task);
/// let reference = TaskData::with_solver(&task, LinearSolver::Dense);
/// assert_eq!(fast.solver(), LinearSolver::Block);
/// assert_eq!(reference.solver(), LinearSolver::Dense);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct TaskData {
    /// The rbd workspace (poses, twists, accelerations of the last evaluation).
    pub(crate) rbd: Data,
    pub(crate) xi: Vec<f64>,
    /// The configuration `xi` was evaluated at (NaN before the first evaluation: it
    /// matches no configuration). A solve starting there reads xi instead of evaluating it.
    pub(crate) xi_at: Vec<f64>,
    /// The configuration of the body poses in `rbd` (NaN when unknown, e.g. after
    /// [`TaskData::rbd_mut`]): the drift at that configuration reuses them.
    pub(crate) poses_at: Vec<f64>,
    pub(crate) drift: Vec<f64>,
    pub(crate) jac: Jacobian,
    /// Two n-vectors for the condition estimate and the maps.
    pub(crate) work_xi: Vec<f64>,
    pub(crate) work_q: Vec<f64>,
    /// Newton-Raphson buffers.
    pub(crate) q_trial: Vec<f64>,
    pub(crate) step: Vec<f64>,
    pub(crate) residual: Vec<f64>,
    pub(crate) residual_trial: Vec<f64>,
    pub(crate) limit_violations: Vec<LimitViolation>,
}

impl TaskData {
    /// Allocates every buffer for `task`, with the [`LinearSolver::Block`] solver.
    #[must_use]
    pub fn new(task: &TaskModel) -> TaskData {
        TaskData::with_solver(task, LinearSolver::Block)
    }

    /// Allocates every buffer for `task`, with the given solver.
    #[must_use]
    pub fn with_solver(task: &TaskModel, solver: LinearSolver) -> TaskData {
        let n = task.n();
        let zeros = vec![0.0; n];
        TaskData {
            rbd: Data::new(task.model()),
            xi: zeros.clone(),
            xi_at: vec![f64::NAN; n],
            poses_at: vec![f64::NAN; n],
            drift: zeros.clone(),
            jac: Jacobian {
                q: zeros.clone(),
                state: JacobianState::Stale,
                a: [[0.0; N_TASK]; N_TASK],
                b: vec![[0.0; 3]; n - N_TASK],
                solver,
                lu: Lu12::default(),
                full: Mat::zeros(n, n),
                dense: (solver == LinearSolver::Dense).then(|| DenseLu::new(n)),
            },
            work_xi: zeros.clone(),
            work_q: zeros.clone(),
            q_trial: zeros.clone(),
            step: zeros.clone(),
            residual: zeros.clone(),
            residual_trial: zeros,
            limit_violations: Vec::with_capacity(n),
        }
    }

    /// The solver used for every `J_xi^-1`.
    #[must_use]
    pub fn solver(&self) -> LinearSolver {
        self.jac.solver
    }
    /// The rbd workspace, as left by the last evaluation (body poses, and after
    /// [`crate::task_drift`] or [`crate::joint_accelerations`] the twists and drift
    /// accelerations).
    #[must_use]
    pub fn rbd(&self) -> &Data {
        &self.rbd
    }
    /// The rbd workspace, to run further passes on what the last evaluation left there
    /// (e.g. [`egait_rbd::body_twists`] for other rates at the poses of the solution of
    /// [`crate::inverse_kinematics`]). The task algorithms then no longer count on the poses
    /// being theirs: the next one that needs them recomputes them.
    pub fn rbd_mut(&mut self) -> &mut Data {
        self.poses_at.fill(f64::NAN);
        &mut self.rbd
    }
    /// xi from the last evaluation.
    #[must_use]
    pub fn xi(&self) -> &[f64] {
        &self.xi
    }
    /// The drift `Jdot_xi qd` (eq. 41) of the last [`crate::task_drift`] or
    /// [`crate::joint_accelerations`]: `d^2 xi(q) [qd, qd]`, the curvature of xi along the
    /// joint motion (a warm start of the next solve corrects for it).
    #[must_use]
    pub fn drift(&self) -> &[f64] {
        &self.drift
    }
    /// The configuration at which `J_xi` was last evaluated and factored (by
    /// [`crate::task_jacobian`] or a successful [`crate::inverse_kinematics`]), if any.
    #[must_use]
    pub fn jacobian_configuration(&self) -> Option<&[f64]> {
        (self.jac.state != JacobianState::Stale).then_some(&self.jac.q[..])
    }
    /// The joints outside their URDF limits at the last inverse-kinematics solution.
    #[must_use]
    pub fn limit_violations(&self) -> &[LimitViolation] {
        &self.limit_violations
    }
}
