//! Gauss-Newton with least-norm steps for the walk's underdetermined system `F(u) = 0`:
//! more unknowns than equations (two ZMP corrections per double support against four rest
//! conditions in all), so each step is the one that solves the linearized system while
//! moving least from what the walk should look like ([`Objective`]):
//! `min |u + du - r|_W^2 subject to F + J du = 0`, from its KKT system
//! `[W J^T; J 0] [du; l] = [-W (u - r); -F]`, factorized by
//! faer's sparse LU. J is block-banded (each phase's residuals move with its own unknowns,
//! its predecessor's end state and its own correction), so the factorization costs
//! linearly in the number of steps. A fixed point of the iteration is a solution of least
//! objective to first order (`W (u - r) + J^T l = 0`).

use faer::linalg::solvers::SolveCore;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Conj, Mat};

/// The weight of the state unknowns in the step's norm: a tiny regularization (the states
/// are fixed by the continuity conditions; the corrections are what the norm is about).
const STATE_WEIGHT: f64 = 1e-12;

/// The KKT matrix of the least-norm step, factorized: the Jacobian's `(row, col, value)`
/// entries (`m` rows, one column per unknown) and the [`Objective`]. Kept across
/// iterations, it gives the chord method's steps at new points.
pub(crate) struct LeastNormStep {
    lu: faer::sparse::linalg::solvers::Lu<usize, f64>,
    n: usize,
    m: usize,
    objective: Objective,
}

/// The quadratic the step minimizes, `sum_i w_i (u_i - r_i)^2 / 2`, over the unknowns:
/// weight 1 and reference 0 on the ZMP corrections, a weight on the CoM positions the walk
/// should keep near a reference, 0 (a tiny regularization) on the other states.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Objective {
    /// The weights `w_i`.
    pub(crate) weights: Vec<f64>,
    /// The references `r_i`.
    pub(crate) reference: Vec<f64>,
}

impl LeastNormStep {
    /// Factorizes; `None` when the KKT matrix is singular.
    pub(crate) fn new(entries: &[(usize, usize, f64)], m: usize, objective: &Objective) -> Option<Self> {
        let n = objective.weights.len();
        let mut triplets = Vec::with_capacity(2 * entries.len() + n);
        for &(r, c, v) in entries {
            triplets.push(Triplet::new(n + r, c, v));
            triplets.push(Triplet::new(c, n + r, v));
        }
        for (i, &w) in objective.weights.iter().enumerate() {
            triplets.push(Triplet::new(i, i, w.max(STATE_WEIGHT)));
        }
        let kkt = SparseColMat::<usize, f64>::try_new_from_triplets(n + m, n + m, &triplets).ok()?;
        let lu = kkt.sp_lu().ok()?;
        Some(LeastNormStep { lu, n, m, objective: objective.clone() })
    }

    /// The step at `unknowns` with residual `residual`; `None` if not finite.
    pub(crate) fn step(&self, residual: &[f64], unknowns: &[f64]) -> Option<Vec<f64>> {
        let (n, m) = (self.n, self.m);
        debug_assert_eq!((residual.len(), unknowns.len()), (m, n));
        let o = &self.objective;
        let mut rhs = Mat::<f64>::from_fn(n + m, 1, |i, _| {
            if i < n { -o.weights[i] * (unknowns[i] - o.reference[i]) } else { -residual[i - n] }
        });
        self.lu.solve_in_place_with_conj(Conj::No, rhs.as_mut());
        let step: Vec<f64> = (0..n).map(|i| rhs[(i, 0)]).collect();
        step.iter().all(|v| v.is_finite()).then_some(step)
    }
}

/// The max norm; infinite when an entry is not a number (so that no NaN residual passes for
/// a small one).
pub(crate) fn max_norm(r: &[f64]) -> f64 {
    r.iter().fold(0.0_f64, |m, v| if v.is_nan() { f64::INFINITY } else { m.max(v.abs()) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_step_solves_the_linear_system_with_the_least_correction() {
        // One equation x0 + c0 + 2 c1 = 3 in a state x0 (fixed by a second equation x0 = 1)
        // and two corrections: the least-norm corrections with c0 + 2 c1 = 2 are (0.4, 0.8).
        let entries = [(0, 0, 1.0), (0, 1, 1.0), (0, 2, 2.0), (1, 0, 1.0)];
        let unknowns = [0.0, 0.0, 0.0];
        let residual = [-3.0, -1.0];
        let objective = Objective { weights: vec![0.0, 1.0, 1.0], reference: vec![0.0; 3] };
        let step = LeastNormStep::new(&entries, 2, &objective).unwrap().step(&residual, &unknowns).unwrap();
        for (got, want) in step.iter().zip([1.0, 0.4, 0.8]) {
            assert!((got - want).abs() < 1e-9, "{step:?}");
        }
    }
}
