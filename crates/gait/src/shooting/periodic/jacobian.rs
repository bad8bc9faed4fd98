//! The finite-difference Jacobian of the periodic cycle's residual, exploiting its
//! structure: a node unknown moves one segment; an end unknown moves the next step's exchange
//! (and, for virtual constraints, its own step's end). A column then integrates one segment
//! or one or two steps, where plain differences would integrate the whole cycle.

use super::PeriodicShooting;
use crate::problem::Phase;
use crate::shooting::budget::Budget;
use crate::shooting::error::Infeasible;
use crate::shooting::layout::STATE_DIM;
use crate::shooting::newton::{Interrupt, difference_step};
use crate::shooting::step::EvaluatedStep;
use faer::Mat;

impl PeriodicShooting<'_> {
    /// The Jacobian at `unknowns`, whose residual is `residual` and evaluated steps `base`,
    /// into `jac`, column by column (forward differences, [`difference_step`]), `budget`
    /// checked before each column.
    pub(super) fn structured_jacobian(
        &mut self,
        unknowns: &[f64],
        residual: &[f64],
        base: &[EvaluatedStep],
        budget: &Budget,
        jac: &mut Mat<f64>,
    ) -> Result<(), Interrupt<Infeasible>> {
        let mut perturbed = unknowns.to_vec();
        let mut moved = residual.to_vec();
        // One evaluated step per step of the cycle.
        for (k, base_step) in base.iter().enumerate() {
            for j in 0..self.layout.segments() {
                for c in 0..STATE_DIM {
                    if budget.is_spent() {
                        return Err(Interrupt::OutOfTime);
                    }
                    let col = self.layout.offset(k, j) + c;
                    let h = difference_step(unknowns[col]);
                    perturbed[col] = unknowns[col] + h;
                    moved.copy_from_slice(residual);
                    if j > 0 {
                        self.node_column(&perturbed, k, j, c, h, residual, base_step, &mut moved)?;
                    } else {
                        self.end_column(&perturbed, k, c, h, residual, &mut moved)?;
                    }
                    for (row, (a, b)) in moved.iter().zip(residual).enumerate() {
                        jac[(row, col)] = (a - b) / h;
                    }
                    perturbed[col] = unknowns[col];
                }
            }
        }
        Ok(())
    }

    /// The residual with component `c` of node `n_{k,j}` moved by `h` (in `perturbed`): it
    /// starts segment j (integrated again, from the base evaluation's plan and warm start)
    /// and is the target of segment j - 1 (whose continuity residual moves by `-h`).
    #[allow(clippy::too_many_arguments)]
    fn node_column(
        &self,
        perturbed: &[f64],
        k: usize,
        j: usize,
        c: usize,
        h: f64,
        residual: &[f64],
        base: &EvaluatedStep,
        moved: &mut [f64],
    ) -> Result<(), Infeasible> {
        let start = self.layout.node_state(perturbed, k, j);
        let (sol, _) =
            self.integrate_segment(k, j, &base.model, &base.plan, start, &base.segment_warm_starts[j])?;
        moved[self.layout.block(k, j)].copy_from_slice(&self.segment_residual(perturbed, k, j, &sol));
        let target = self.layout.offset(k, j - 1) + c;
        moved[target] = residual[target] - h;
        Ok(())
    }

    /// The residual with component `c` of the end state `e_k` moved by `h` (in `perturbed`):
    /// the next step starts from its exchange (evaluated again); step k's own end residual
    /// moves by `-h`, except for virtual constraints, where `e_k` also plans step k (its end
    /// abscissa), which is then evaluated again too. A one-step cycle is its own next step.
    fn end_column(
        &mut self,
        perturbed: &[f64],
        k: usize,
        c: usize,
        h: f64,
        residual: &[f64],
        moved: &mut [f64],
    ) -> Result<(), Infeasible> {
        let next = (k + 1) % self.steps.len();
        self.evaluate_step(perturbed, next, moved)?;
        if next != k {
            if self.steps[k].phase == Phase::Com {
                self.evaluate_step(perturbed, k, moved)?;
            } else {
                let last = self.layout.offset(k, self.layout.segments() - 1) + c;
                moved[last] = residual[last] - h;
            }
        }
        Ok(())
    }
}
