//! The finite-difference Jacobian of the periodic cycle's residual, exploiting its
//! structure: a node unknown moves one segment; an end unknown moves the next step's exchange
//! (and, for virtual constraints, its own step's end). A column then integrates one segment
//! or one or two steps, where plain differences would integrate the whole cycle; and when the
//! next step's plan ignores the CoM state before its exchange ([`plan_ignores_the_com`]), an
//! end unknown moves only that step's start, so its column integrates one segment too.
//!
//! The columns are independent (each from the base evaluation's warm starts), so they run in
//! parallel; each gives the same numbers whichever thread runs it and when.

use super::PeriodicShooting;
use crate::plan::plan_ignores_the_com;
use crate::problem::Phase;
use crate::shooting::budget::Budget;
use crate::shooting::error::Infeasible;
use crate::shooting::layout::STATE_DIM;
use crate::shooting::newton::{Interrupt, difference_step};
use crate::shooting::step::EvaluatedStep;
use faer::Mat;
use rayon::prelude::*;

/// One finite-difference column: which unknown moves, and what must be evaluated again.
#[derive(Clone, Copy, Debug)]
enum Column {
    /// Component `c` of the interior node `n_{k,j}`: segment j of step k.
    Node { k: usize, j: usize, c: usize },
    /// Component `c` of the end state `e_k`, when it moves only the next step's start state:
    /// that step's first segment (from the base plan).
    Start { k: usize, c: usize },
    /// Component `c` of the end state `e_k` otherwise: the next step, planned again.
    Step { k: usize, c: usize },
}

/// A computed column: its index, its difference step and the moved residual.
struct Moved {
    col: usize,
    h: f64,
    residual: Vec<f64>,
}

impl PeriodicShooting<'_> {
    /// The Jacobian at `unknowns`, whose residual is `residual` and evaluated steps `base`,
    /// into `jac`, column by column (forward differences, [`difference_step`]) in parallel,
    /// `budget` checked before each column. The first column (in order) that cannot be
    /// evaluated is the error, so that the failure reported does not depend on the threads.
    pub(super) fn structured_jacobian(
        &self,
        unknowns: &[f64],
        residual: &[f64],
        base: &[EvaluatedStep],
        budget: &Budget,
        jac: &mut Mat<f64>,
    ) -> Result<(), Interrupt<Infeasible>> {
        let columns = self.columns();
        let moved: Vec<Result<Moved, Interrupt<Infeasible>>> = columns
            .par_iter()
            .map(|&column| {
                if budget.is_spent() {
                    return Err(Interrupt::OutOfTime);
                }
                Ok(self.column(unknowns, residual, base, column)?)
            })
            .collect();
        for m in moved {
            let Moved { col, h, residual: moved } = m?;
            for (row, (a, b)) in moved.iter().zip(residual).enumerate() {
                jac[(row, col)] = (a - b) / h;
            }
        }
        Ok(())
    }

    /// Every column of the Jacobian, in the unknowns' order.
    fn columns(&self) -> Vec<Column> {
        let n_steps = self.steps.len();
        let mut columns = Vec::with_capacity(self.layout.len());
        for k in 0..n_steps {
            let next = (k + 1) % n_steps;
            let start_only = plan_ignores_the_com(self.previous_def(next), &self.steps[next], self.impact);
            columns.extend(
                (0..STATE_DIM)
                    .map(|c| if start_only { Column::Start { k, c } } else { Column::Step { k, c } }),
            );
            for j in 1..self.layout.segments() {
                columns.extend((0..STATE_DIM).map(|c| Column::Node { k, j, c }));
            }
        }
        columns
    }

    /// One column by a forward difference.
    fn column(
        &self,
        unknowns: &[f64],
        residual: &[f64],
        base: &[EvaluatedStep],
        column: Column,
    ) -> Result<Moved, Infeasible> {
        let (k, j, c) = match column {
            Column::Node { k, j, c } => (k, j, c),
            Column::Start { k, c } | Column::Step { k, c } => (k, 0, c),
        };
        let col = self.layout.offset(k, j) + c;
        let h = difference_step(unknowns[col]);
        let mut perturbed = unknowns.to_vec();
        perturbed[col] = unknowns[col] + h;
        let mut moved = residual.to_vec();
        match column {
            Column::Node { .. } => {
                self.node_column(&perturbed, k, j, c, h, residual, &base[k], &mut moved)?
            }
            Column::Start { .. } => self.start_column(&perturbed, k, c, h, residual, base, &mut moved)?,
            Column::Step { .. } => self.step_column(&perturbed, k, c, h, residual, base, &mut moved)?,
        }
        Ok(Moved { col, h, residual: moved })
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

    /// The residual with component `c` of the end state `e_k` moved by `h` (in `perturbed`)
    /// when the next step's plan ignores it: the next step's exchange (its IK from the base
    /// evaluation's solution) gives a new start state, from which its first segment is
    /// integrated again on the base plan; step k's own end residual moves too
    /// ([`PeriodicShooting::own_end`]), unless it is the segment just integrated (a one-step,
    /// one-segment cycle).
    #[allow(clippy::too_many_arguments)]
    fn start_column(
        &self,
        perturbed: &[f64],
        k: usize,
        c: usize,
        h: f64,
        residual: &[f64],
        base: &[EvaluatedStep],
        moved: &mut [f64],
    ) -> Result<(), Infeasible> {
        let next = (k + 1) % self.steps.len();
        let step = &base[next];
        let mut end_warm = step.q_before.clone();
        let start = self.start_step_from(perturbed, next, &mut end_warm)?;
        let (sol, _) = self.integrate_segment(
            next,
            0,
            &step.model,
            &step.plan,
            start.plan.start,
            &step.segment_warm_starts[0],
        )?;
        moved[self.layout.block(next, 0)].copy_from_slice(&self.segment_residual(perturbed, next, 0, &sol));
        if next != k || self.layout.segments() > 1 {
            self.own_end(perturbed, k, c, h, residual, base, moved)?;
        }
        Ok(())
    }

    /// The residual with component `c` of the end state `e_k` moved by `h` (in `perturbed`):
    /// the next step starts from its exchange (evaluated again, its IK from the base
    /// evaluation's solution), and step k's own end residual moves
    /// ([`PeriodicShooting::own_end`]). A one-step cycle is its own next step.
    #[allow(clippy::too_many_arguments)]
    fn step_column(
        &self,
        perturbed: &[f64],
        k: usize,
        c: usize,
        h: f64,
        residual: &[f64],
        base: &[EvaluatedStep],
        moved: &mut [f64],
    ) -> Result<(), Infeasible> {
        let next = (k + 1) % self.steps.len();
        let mut end_warm = base[next].q_before.clone();
        self.evaluate_step_from(perturbed, next, &mut end_warm, moved)?;
        if next != k {
            self.own_end(perturbed, k, c, h, residual, base, moved)?;
        }
        Ok(())
    }

    /// Step k's own residual with component `c` of its end state `e_k` moved by `h`: its last
    /// segment's target moves by `-h`, except for virtual constraints, where `e_k` also plans
    /// step k (its end abscissa), which is then evaluated again.
    #[allow(clippy::too_many_arguments)]
    fn own_end(
        &self,
        perturbed: &[f64],
        k: usize,
        c: usize,
        h: f64,
        residual: &[f64],
        base: &[EvaluatedStep],
        moved: &mut [f64],
    ) -> Result<(), Infeasible> {
        if self.steps[k].phase == Phase::Com {
            let mut end_warm = base[k].q_before.clone();
            self.evaluate_step_from(perturbed, k, &mut end_warm, moved)?;
        } else {
            let last = self.layout.offset(k, self.layout.segments() - 1) + c;
            moved[last] = residual[last] - h;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::{GaitProblem, paper};
    use crate::robot::{RobotSetup, WalkingRobot};
    use crate::search::{lip_orbit, step_defs};
    use crate::shooting::CycleClosure;
    use crate::shooting::newton::{Residual, forward_difference_jacobian};
    use egait_essential::ode::Options;
    use egait_rbd::urdf::UrdfRobot;

    /// The structured Jacobian (its one-segment end columns included: Case I's cycloids land
    /// at rest and there is no impact) is the plain forward-difference Jacobian of the whole
    /// residual, to the noise of the differences: at the LIP seed of Case I's mirror cycle.
    #[test]
    fn the_structured_jacobian_is_the_plain_one() {
        let urdf = UrdfRobot::from_str(egait_rbd::robots::ROMEO_URDF).expect("ROMEO");
        let robot = WalkingRobot::new(&urdf, &RobotSetup::romeo()).expect("ROMEO walks");
        let problem = GaitProblem::builder(robot).step(paper::case1_step()).build().expect("Case I");
        let [first, second] = step_defs(&problem);
        let solver = problem.solver();
        let ode = Options::with_tolerances(solver.rtol, solver.atol);
        let lip = lip_orbit(&first, problem.gravity(), &ode).expect("the LIP seed");
        let mut cycle = PeriodicShooting::new(
            problem.robot(),
            vec![first],
            CycleClosure::Mirror(second),
            false,
            solver.segments,
            ode,
        );
        let seed = cycle.lip_seed(|_, t| lip.state_at(t).unwrap_or_else(|_| lip.final_state()));
        let n = cycle.n_unknowns();
        let mut residual = vec![0.0; n];
        let base = cycle.residual(&seed, &mut residual).expect("the seed evaluates");
        cycle.accept(&base);
        assert!(
            cycle.columns().iter().all(|c| !matches!(c, Column::Step { .. })),
            "Case I's end columns are one segment"
        );
        let budget = Budget::unlimited();
        let mut structured = Mat::<f64>::zeros(n, n);
        cycle
            .jacobian(&seed, &residual, &base, &budget, &mut structured)
            .ok()
            .expect("the structured Jacobian");
        let mut plain = Mat::<f64>::zeros(n, n);
        forward_difference_jacobian(&mut cycle, &seed, &residual, &budget, &mut plain)
            .ok()
            .expect("the plain one");
        let (mut largest, mut worst) = (0.0_f64, 0.0_f64);
        for row in 0..n {
            for col in 0..n {
                largest = largest.max(plain[(row, col)].abs());
                worst = worst.max((structured[(row, col)] - plain[(row, col)]).abs());
            }
        }
        println!("largest entry {largest:.3e}, worst difference {worst:.3e}");
        assert!(worst <= 1e-5 * largest, "worst difference {worst:e}, largest entry {largest:e}");
    }
}
