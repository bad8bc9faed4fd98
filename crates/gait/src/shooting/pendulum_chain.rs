//! A block-banded test system for the Newton solver's sparse path, with the structure of a
//! multiple-shooting walk: two coupled pendulums (state `(q1, q2, p1, p2)`) stepped by
//! symplectic Euler from node to node, their positions given at both ends of a fixed time
//! (a two-point boundary-value problem), the N node states the unknowns.
//!
//! Residuals: `q(x_0) - q_start` (2 rows), the continuities `x_k - f(x_{k-1})` for
//! k = 1 .. N-1 (4 rows each) and `q(f(x_{N-1})) - q_end` (2 rows). The solution is known:
//! the ends are those of the trajectory from [`PendulumChain::START`], whose nodes are the
//! root ([`PendulumChain::exact`]).
//!
//! Used by the sparse path's unit tests and, through a `#[path]` module, by the
//! `newton/banded` bench (so nothing here may name a module outside `shooting::{budget,
//! newton, sparse_newton}`).

use super::newton::Residual;
use super::sparse_newton::{JacobianPattern, SparseResidual};

/// States per node.
pub(crate) const STATE: usize = 4;

/// The pendulums' spring coupling (the potential `-cos q1 - cos q2 + c (q1 - q2)^2 / 2`).
const COUPLING: f64 = 0.5;
/// The time from the first node to the end: under half the fastest linear period
/// (pi / sqrt(1 + 2 c) = 2.2), so the position-to-position problem has an isolated root.
const DURATION: f64 = 1.5;

/// The point is never outside the domain; the solver's interface asks for an error type.
#[derive(Debug, thiserror::Error)]
#[error("the pendulum chain has no infeasible points")]
pub(crate) enum Never {}

/// The two-point boundary-value problem over `blocks` nodes; counts its residual
/// evaluations.
pub(crate) struct PendulumChain {
    blocks: usize,
    dt: f64,
    q_start: [f64; 2],
    q_end: [f64; 2],
    pattern: JacobianPattern,
    /// Residual evaluations so far.
    pub(crate) evaluations: usize,
}

impl PendulumChain {
    /// The state at the first node of the known solution.
    pub(crate) const START: [f64; STATE] = [0.3, -0.2, 0.5, 0.8];

    /// The problem over `blocks >= 1` nodes, its ends those of the trajectory from
    /// [`Self::START`].
    pub(crate) fn new(blocks: usize) -> PendulumChain {
        let dt = DURATION / blocks as f64;
        let mut end = Self::START;
        for _ in 0..blocks {
            end = step(&end, dt);
        }
        PendulumChain {
            blocks,
            dt,
            q_start: [Self::START[0], Self::START[1]],
            q_end: [end[0], end[1]],
            pattern: pattern(blocks),
            evaluations: 0,
        }
    }

    /// The root: the trajectory's node states.
    pub(crate) fn exact(&self) -> Vec<f64> {
        let mut x = Self::START;
        let mut nodes = Vec::with_capacity(STATE * self.blocks);
        for _ in 0..self.blocks {
            nodes.extend_from_slice(&x);
            x = step(&x, self.dt);
        }
        nodes
    }

    /// A seed off the root by up to 0.1 in every unknown.
    pub(crate) fn seed(&self) -> Vec<f64> {
        self.exact().iter().enumerate().map(|(i, x)| x + 0.1 * (1.7 * i as f64 + 0.3).sin()).collect()
    }
}

/// The force `-dV/dq` of the potential `-cos q1 - cos q2 + c (q1 - q2)^2 / 2`.
fn force(q1: f64, q2: f64) -> [f64; 2] {
    [-q1.sin() - COUPLING * (q1 - q2), -q2.sin() + COUPLING * (q1 - q2)]
}

/// One symplectic Euler step of `dt`: `p' = p + dt force(q)`, `q' = q + dt p'`.
fn step(x: &[f64; STATE], dt: f64) -> [f64; STATE] {
    let f = force(x[0], x[1]);
    let p = [x[2] + dt * f[0], x[3] + dt * f[1]];
    [x[0] + dt * p[0], x[1] + dt * p[1], p[0], p[1]]
}

/// The node `k`'s state in `unknowns`.
fn node(unknowns: &[f64], k: usize) -> [f64; STATE] {
    std::array::from_fn(|i| unknowns[STATE * k + i])
}

/// The rows each residual block moves with: the start rows with `q(x_0)`, continuity `k`
/// with `x_k` (its diagonal) and all of `x_{k-1}`, the end rows with all of `x_{N-1}`.
fn pattern(blocks: usize) -> JacobianPattern {
    let mut entries = vec![(0, 0), (1, 1)];
    for k in 1..blocks {
        let rows = 2 + STATE * (k - 1);
        for i in 0..STATE {
            entries.push((rows + i, STATE * k + i));
            entries.extend((0..STATE).map(|j| (rows + i, STATE * (k - 1) + j)));
        }
    }
    let rows = 2 + STATE * (blocks - 1);
    for i in 0..2 {
        entries.extend((0..STATE).map(|j| (rows + i, STATE * (blocks - 1) + j)));
    }
    JacobianPattern::new(STATE * blocks, entries).expect("the chain's pattern is in range")
}

impl Residual for PendulumChain {
    type Evaluation = ();
    type Error = Never;

    fn n_unknowns(&self) -> usize {
        STATE * self.blocks
    }

    fn residual(&mut self, unknowns: &[f64], out: &mut [f64]) -> Result<(), Never> {
        self.evaluations += 1;
        out[0] = unknowns[0] - self.q_start[0];
        out[1] = unknowns[1] - self.q_start[1];
        for k in 1..self.blocks {
            let reached = step(&node(unknowns, k - 1), self.dt);
            for i in 0..STATE {
                out[2 + STATE * (k - 1) + i] = unknowns[STATE * k + i] - reached[i];
            }
        }
        let end = step(&node(unknowns, self.blocks - 1), self.dt);
        let rows = 2 + STATE * (self.blocks - 1);
        out[rows] = end[0] - self.q_end[0];
        out[rows + 1] = end[1] - self.q_end[1];
        Ok(())
    }
}

impl SparseResidual for PendulumChain {
    fn jacobian_pattern(&self) -> &JacobianPattern {
        &self.pattern
    }
}
