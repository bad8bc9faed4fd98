//! The Newton solver's sparse path, for systems whose Jacobian has a fixed sparsity pattern
//! (a multiple-shooting walk over N footsteps: each segment's residual moves only with the
//! unknowns of its own and its neighbours' nodes, so its Jacobian is block-banded).
//!
//! The dense path costs `n` residual evaluations per forward-difference Jacobian and `n^3`
//! per LU, `O(N^2)` and `O(N^3)` over N blocks; here both are `O(N)`:
//! - the Jacobian is estimated by grouped forward differences (Curtis, Powell and Reid 1974,
//!   "On the estimation of sparse Jacobian matrices"): columns that move disjoint rows are
//!   perturbed together, one residual evaluation per group; a greedy colouring of the columns
//!   gives as many groups as the widest band needs (8 for a chain of 4-state nodes),
//!   whatever the number of blocks;
//! - the step is solved with faer's sparse LU, its symbolic factorization (fill-reducing
//!   ordering, elimination structure) computed once with the pattern and reused for every
//!   Jacobian.
//!
//! Everything is crate-private: the walk solver is its user, and the generic Newton machinery
//! ([`super::newton`]) is not part of egait's interface either.

use super::budget::Budget;
use super::newton::{
    Interrupt, NewtonFailure, NewtonOptions, NewtonSolution, Residual, StepSolver, difference_step,
    solve_with,
};
use faer::linalg::solvers::SolveCore;
use faer::prelude::ReborrowMut;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMatMut, SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, Mat};

/// Why a sparsity pattern cannot be used.
#[derive(Debug, thiserror::Error)]
pub(crate) enum PatternError {
    /// An entry lies outside the `n x n` matrix.
    #[error("entry ({row}, {col}) outside the {n} x {n} Jacobian")]
    OutOfRange {
        /// Its row.
        row: usize,
        /// Its column.
        col: usize,
        /// The matrix's size.
        n: usize,
    },
    /// faer could not compute the symbolic LU (out of memory or index overflow).
    #[error("the symbolic LU of the pattern failed: {0:?}")]
    SymbolicLu(faer::sparse::FaerError),
}

/// A square Jacobian's fixed sparsity pattern (the entries that may be non-zero), with what
/// every Jacobian of that pattern shares: its column groups for grouped differences and its
/// symbolic LU. Cloning shares the symbolic LU (reference-counted).
#[derive(Clone, Debug)]
pub(crate) struct JacobianPattern {
    structure: SymbolicSparseColMat<usize>,
    groups: Vec<Vec<usize>>,
    symbolic_lu: SymbolicLu<usize>,
}

impl JacobianPattern {
    /// The pattern of an `n x n` Jacobian with the entries `(row, col)` (in any order,
    /// repeats allowed). Every row a column's residuals move must be listed: the grouped
    /// differences read a column's derivative only on its listed rows.
    pub(crate) fn new(
        n: usize,
        entries: impl IntoIterator<Item = (usize, usize)>,
    ) -> Result<JacobianPattern, PatternError> {
        let mut by_column: Vec<(usize, usize)> = Vec::new();
        for (row, col) in entries {
            if row >= n || col >= n {
                return Err(PatternError::OutOfRange { row, col, n });
            }
            by_column.push((col, row));
        }
        by_column.sort_unstable();
        by_column.dedup();
        let mut col_ptr = vec![0; n + 1];
        for &(col, _) in &by_column {
            col_ptr[col + 1] += 1;
        }
        for col in 0..n {
            col_ptr[col + 1] += col_ptr[col];
        }
        let row_idx = by_column.iter().map(|&(_, row)| row).collect();
        let structure = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        let symbolic_lu = SymbolicLu::try_new(structure.as_ref()).map_err(PatternError::SymbolicLu)?;
        let groups = column_groups(&structure);
        Ok(JacobianPattern { structure, groups, symbolic_lu })
    }

    /// The matrix's size.
    pub(crate) fn n(&self) -> usize {
        self.structure.ncols()
    }

    /// The number of entries.
    pub(crate) fn n_entries(&self) -> usize {
        self.structure.row_idx().len()
    }

    /// The rows column `col` moves, increasing.
    pub(crate) fn rows_of(&self, col: usize) -> &[usize] {
        &self.structure.row_idx()[self.structure.col_range(col)]
    }

    /// The column groups of grouped differences: each column in one group, no two columns of
    /// a group moving a common row.
    pub(crate) fn column_groups(&self) -> &[Vec<usize>] {
        &self.groups
    }

    /// A zeroed Jacobian's entries, in the pattern's (column-major) order.
    fn zero_values(&self) -> Vec<f64> {
        vec![0.0; self.n_entries()]
    }
}

/// The Curtis-Powell-Reid column groups: columns taken in order, each into the first group
/// holding no column that shares one of its rows (a greedy colouring of the column
/// intersection graph; optimal for banded patterns, the columns of `w` consecutive blocks
/// of a band `w` blocks wide each needing their own group). Cost: the sum over rows of the
/// squared row counts, `O(N)` for a band.
fn column_groups(structure: &SymbolicSparseColMat<usize>) -> Vec<Vec<usize>> {
    let n = structure.ncols();
    let mut columns_of_row: Vec<Vec<usize>> = vec![Vec::new(); structure.nrows()];
    for col in 0..n {
        for &row in &structure.row_idx()[structure.col_range(col)] {
            columns_of_row[row].push(col);
        }
    }
    let mut group_of = vec![usize::MAX; n];
    // `taken_by[g] == col` marks group `g` as holding a neighbour of `col`.
    let mut taken_by: Vec<usize> = Vec::new();
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for col in 0..n {
        for &row in &structure.row_idx()[structure.col_range(col)] {
            for &other in &columns_of_row[row] {
                if group_of[other] != usize::MAX {
                    taken_by[group_of[other]] = col;
                }
            }
        }
        let group = (0..groups.len()).find(|&g| taken_by[g] != col).unwrap_or_else(|| {
            groups.push(Vec::new());
            taken_by.push(usize::MAX);
            groups.len() - 1
        });
        group_of[col] = group;
        groups[group].push(col);
    }
    groups
}

/// A square system `F(u) = 0` whose Jacobian has a fixed sparsity pattern, for
/// [`solve_sparse`].
pub(crate) trait SparseResidual: Residual {
    /// The Jacobian's pattern (the same at every point), built once by the problem: the
    /// solver clones it per solve, sharing its symbolic LU.
    fn jacobian_pattern(&self) -> &JacobianPattern;

    /// The Jacobian `dF/du` at `unknowns` (where the residual is `residual` and the
    /// evaluation `evaluation`) into `jac` (zeroed, `pattern`'s entries), with `budget` checked
    /// between residual evaluations. The default is [`grouped_difference_jacobian`]; a
    /// problem overrides it with an analytic Jacobian or one that uses more of its
    /// structure.
    fn sparse_jacobian(
        &mut self,
        unknowns: &[f64],
        residual: &[f64],
        _evaluation: &Self::Evaluation,
        pattern: &JacobianPattern,
        budget: &Budget,
        jac: SparseColMatMut<'_, usize, f64>,
    ) -> Result<(), Interrupt<Self::Error>> {
        grouped_difference_jacobian(self, pattern, unknowns, residual, budget, jac)
    }
}

/// The grouped forward-difference Jacobian: per column group of `pattern`, one residual with
/// every column of the group moved by its [`difference_step`]; each column's derivative is
/// read on its own rows, which no other column of the group moves. One residual evaluation
/// per group, whatever the size; the entries are those of one-column-at-a-time differences.
pub(crate) fn grouped_difference_jacobian<R: Residual + ?Sized>(
    problem: &mut R,
    pattern: &JacobianPattern,
    unknowns: &[f64],
    residual: &[f64],
    budget: &Budget,
    mut jac: SparseColMatMut<'_, usize, f64>,
) -> Result<(), Interrupt<R::Error>> {
    let mut perturbed = unknowns.to_vec();
    let mut moved = vec![0.0; residual.len()];
    for group in pattern.column_groups() {
        if budget.is_spent() {
            return Err(Interrupt::OutOfTime);
        }
        for &col in group {
            perturbed[col] = unknowns[col] + difference_step(unknowns[col]);
        }
        moved.fill(0.0);
        problem.residual(&perturbed, &mut moved)?;
        for &col in group {
            let h = difference_step(unknowns[col]);
            let (rows, values) = jac.rb_mut().idx_val_of_col_mut(col);
            for (row, value) in rows.zip(values) {
                *value = (moved[row] - residual[row]) / h;
            }
            perturbed[col] = unknowns[col];
        }
    }
    Ok(())
}

/// The sparse path's Newton step: the Jacobian into the pattern's entries, then faer's sparse
/// LU on the pattern's symbolic factorization.
struct SparseStep {
    pattern: JacobianPattern,
    values: Vec<f64>,
}

impl<R: SparseResidual> StepSolver<R> for SparseStep {
    fn step(
        &mut self,
        problem: &mut R,
        unknowns: &[f64],
        residual: &[f64],
        evaluation: &R::Evaluation,
        budget: &Budget,
    ) -> Result<Option<Vec<f64>>, Interrupt<R::Error>> {
        self.values.fill(0.0);
        let jac = SparseColMatMut::new(self.pattern.structure.as_ref(), &mut self.values);
        problem.sparse_jacobian(unknowns, residual, evaluation, &self.pattern, budget, jac)?;
        let jac = SparseColMatRef::new(self.pattern.structure.as_ref(), &self.values);
        // A column whose rows hold no pivot left (structurally singular) has no step; a zero
        // pivot gives a non-finite one, which no trial accepts (as on the dense path).
        let Ok(lu) = Lu::try_new_with_symbolic(self.pattern.symbolic_lu.clone(), jac) else {
            return Ok(None);
        };
        let mut delta = Mat::<f64>::from_fn(residual.len(), 1, |i, _| -residual[i]);
        lu.solve_in_place_with_conj(Conj::No, delta.as_mut());
        Ok(Some((0..residual.len()).map(|i| delta[(i, 0)]).collect()))
    }
}

/// Newton's method from `seed` as [`super::newton::solve`] (same damping, stall test,
/// budget and failures), the Jacobian sparse ([`SparseResidual::sparse_jacobian`] on
/// [`SparseResidual::jacobian_pattern`]) and the step a sparse LU whose symbolic
/// factorization every iteration shares. A structurally singular Jacobian ends the search
/// as [`NewtonFailure::NoConvergence`].
pub(crate) fn solve_sparse<R: SparseResidual>(
    problem: &mut R,
    seed: Vec<f64>,
    options: &NewtonOptions,
) -> Result<NewtonSolution<R::Evaluation>, NewtonFailure<R::Error>> {
    let pattern = problem.jacobian_pattern().clone();
    assert_eq!(pattern.n(), problem.n_unknowns(), "the Jacobian pattern's size is the number of unknowns");
    let values = pattern.zero_values();
    solve_with(problem, seed, options, &mut SparseStep { pattern, values })
}

#[cfg(test)]
mod tests {
    use super::super::newton::{forward_difference_jacobian, solve};
    use super::super::pendulum_chain::{PendulumChain, STATE};
    use super::*;

    fn options(tolerance: f64) -> NewtonOptions {
        NewtonOptions { tolerance, max_iterations: 30, budget: Budget::unlimited(), chord: false }
    }

    /// Whether `groups` partition the columns `0..n` and no two columns of a group share a
    /// row of `pattern`.
    fn is_a_valid_grouping(pattern: &JacobianPattern, groups: &[Vec<usize>]) -> bool {
        let mut seen = vec![false; pattern.n()];
        for group in groups {
            let mut rows_taken = vec![false; pattern.n()];
            for &col in group {
                if std::mem::replace(&mut seen[col], true) {
                    return false;
                }
                for &row in pattern.rows_of(col) {
                    if std::mem::replace(&mut rows_taken[row], true) {
                        return false;
                    }
                }
            }
        }
        seen.iter().all(|&s| s)
    }

    /// The block-tridiagonal pattern of `blocks` full `size x size` blocks.
    fn block_tridiagonal(blocks: usize, size: usize) -> JacobianPattern {
        let entries = (0..blocks).flat_map(|k| {
            let neighbours = k.saturating_sub(1)..(k + 2).min(blocks);
            neighbours.flat_map(move |l| {
                (0..size).flat_map(move |i| (0..size).map(move |j| (size * k + i, size * l + j)))
            })
        });
        JacobianPattern::new(blocks * size, entries).unwrap()
    }

    #[test]
    fn the_sparse_path_finds_the_dense_paths_root() {
        for blocks in [1, 10, 40] {
            let mut dense = PendulumChain::new(blocks);
            let seed = dense.seed();
            let by_dense = solve(&mut dense, seed.clone(), &options(1e-12)).unwrap();
            let mut sparse = PendulumChain::new(blocks);
            let by_sparse = solve_sparse(&mut sparse, seed, &options(1e-12)).unwrap();
            let exact = sparse.exact();
            for ((s, d), x) in by_sparse.unknowns.iter().zip(&by_dense.unknowns).zip(&exact) {
                assert!((s - d).abs() <= 1e-12 && (s - x).abs() <= 1e-12, "{blocks} blocks: {s} {d} {x}");
            }
            assert!(by_sparse.residual <= 1e-12, "{}", by_sparse.residual);
            // The same Jacobians (see below), so the same iterations.
            assert_eq!(by_sparse.iterations, by_dense.iterations, "{blocks} blocks");
        }
    }

    #[test]
    fn grouped_differences_cost_one_residual_per_group_whatever_the_size() {
        for blocks in [3, 10, 40] {
            let mut chain = PendulumChain::new(blocks);
            let n = chain.n_unknowns();
            let pattern = chain.jacobian_pattern().clone();
            // Continuity k moves with nodes k-1 and k: nodes two apart share no row, so two
            // nodes' columns make the groups, whatever the number of nodes.
            assert_eq!(pattern.column_groups().len(), 2 * STATE, "{blocks} blocks");
            assert!(is_a_valid_grouping(&pattern, pattern.column_groups()));
            let u = chain.seed();
            let mut r = vec![0.0; n];
            chain.residual(&u, &mut r).unwrap();
            let mut values = pattern.zero_values();
            chain.evaluations = 0;
            let jac = SparseColMatMut::new(pattern.structure.as_ref(), &mut values);
            assert!(
                grouped_difference_jacobian(&mut chain, &pattern, &u, &r, &Budget::unlimited(), jac).is_ok()
            );
            assert_eq!(chain.evaluations, pattern.column_groups().len());
            // One column at a time costs n residuals and gives the same entries, bit for
            // bit (a row sees only one moved unknown either way), and zeros off the pattern.
            let mut dense = Mat::<f64>::zeros(n, n);
            chain.evaluations = 0;
            assert!(
                forward_difference_jacobian(&mut chain, &u, &r, &Budget::unlimited(), &mut dense).is_ok()
            );
            assert_eq!(chain.evaluations, n);
            let grouped = SparseColMatRef::new(pattern.structure.as_ref(), &values).to_dense();
            assert!(grouped == dense, "{blocks} blocks");
        }
    }

    #[test]
    fn a_sparse_iteration_costs_the_groups_and_the_trials() {
        for blocks in [10, 40] {
            let mut chain = PendulumChain::new(blocks);
            let seed = chain.seed();
            let s = solve_sparse(&mut chain, seed, &options(1e-12)).unwrap();
            // The seed, then per iteration a Jacobian of 8 residuals and one trial (every
            // full step is accepted from this seed): 28 residuals in all, whatever the size.
            assert_eq!(s.iterations, 3, "{blocks} blocks");
            assert_eq!(chain.evaluations, 1 + (2 * STATE + 1) * s.iterations, "{blocks} blocks");
        }
    }

    #[test]
    fn a_block_tridiagonal_pattern_needs_three_blocks_of_groups() {
        for blocks in [3, 10, 40] {
            let pattern = block_tridiagonal(blocks, 4);
            // Blocks k and k+2 both move the rows of block k+1; k and k+3 share none.
            assert_eq!(pattern.column_groups().len(), 3 * 4, "{blocks} blocks");
            assert!(is_a_valid_grouping(&pattern, pattern.column_groups()));
        }
        // A dense pattern needs one group per column, a diagonal one a single group.
        let dense = JacobianPattern::new(5, (0..5).flat_map(|i| (0..5).map(move |j| (i, j)))).unwrap();
        assert_eq!(dense.column_groups().len(), 5);
        let diagonal = JacobianPattern::new(5, (0..5).map(|i| (i, i))).unwrap();
        assert_eq!(diagonal.column_groups(), &[vec![0, 1, 2, 3, 4]]);
    }

    #[test]
    fn a_pattern_entry_outside_the_matrix_is_an_error() {
        assert!(matches!(
            JacobianPattern::new(3, [(0, 0), (1, 3)]),
            Err(PatternError::OutOfRange { row: 1, col: 3, n: 3 })
        ));
        // Repeats count once.
        assert_eq!(JacobianPattern::new(2, [(0, 0), (0, 0), (1, 1)]).unwrap().n_entries(), 2);
    }

    /// `F = (x0 + x1 - 2, x0^2 - 1)` with a fixed pattern: root (1, 1) from (2, 0.5).
    struct TwoByTwo {
        pattern: JacobianPattern,
        evaluations: usize,
        analytic: bool,
    }

    impl Residual for TwoByTwo {
        type Evaluation = ();
        type Error = super::super::pendulum_chain::Never;
        fn n_unknowns(&self) -> usize {
            2
        }
        fn residual(&mut self, u: &[f64], out: &mut [f64]) -> Result<(), Self::Error> {
            self.evaluations += 1;
            out[0] = u[0] + u[1] - 2.0;
            out[1] = u[0] * u[0] - 1.0;
            Ok(())
        }
    }

    impl SparseResidual for TwoByTwo {
        fn jacobian_pattern(&self) -> &JacobianPattern {
            &self.pattern
        }
        fn sparse_jacobian(
            &mut self,
            unknowns: &[f64],
            residual: &[f64],
            _: &(),
            pattern: &JacobianPattern,
            budget: &Budget,
            mut jac: SparseColMatMut<'_, usize, f64>,
        ) -> Result<(), Interrupt<Self::Error>> {
            if !self.analytic {
                return grouped_difference_jacobian(self, pattern, unknowns, residual, budget, jac);
            }
            *jac.rb_mut().get_mut(0, 0).unwrap() = 1.0;
            *jac.rb_mut().get_mut(1, 0).unwrap() = 2.0 * unknowns[0];
            *jac.rb_mut().get_mut(0, 1).unwrap() = 1.0;
            Ok(())
        }
    }

    #[test]
    fn an_analytic_sparse_jacobian_costs_no_residual() {
        let pattern = JacobianPattern::new(2, [(0, 0), (1, 0), (0, 1)]).unwrap();
        let mut exact = TwoByTwo { pattern: pattern.clone(), evaluations: 0, analytic: true };
        let s = solve_sparse(&mut exact, vec![2.0, 0.5], &options(1e-14)).unwrap();
        assert!(
            (s.unknowns[0] - 1.0).abs() < 1e-14 && (s.unknowns[1] - 1.0).abs() < 1e-14,
            "{:?}",
            s.unknowns
        );
        assert_eq!(exact.evaluations, 1 + s.iterations);
        // By differences the two columns share row 0: two groups per Jacobian.
        let mut fd = TwoByTwo { pattern, evaluations: 0, analytic: false };
        let s = solve_sparse(&mut fd, vec![2.0, 0.5], &options(1e-12)).unwrap();
        assert_eq!(fd.evaluations, 1 + 3 * s.iterations);
    }

    #[test]
    fn a_structurally_singular_jacobian_ends_the_search() {
        // Column 1 moves no residual: no pivot for it, no step.
        let pattern = JacobianPattern::new(2, [(0, 0), (1, 0)]).unwrap();
        let mut p = TwoByTwo { pattern, evaluations: 0, analytic: false };
        match solve_sparse(&mut p, vec![2.0, 0.5], &options(1e-12)) {
            Err(NewtonFailure::NoConvergence {
                iterations: 0, residual_history, last_failure: None, ..
            }) => {
                assert_eq!(residual_history, vec![3.0]);
            }
            other => panic!("expected NoConvergence without a step, got {other:?}"),
        }
    }
}
