//! From a spec's `optimize` and `sweep` blocks to the typed [`Optimization`] and [`Sweep`].

use super::problem::BuildError;
use super::types::{GaitSpec, OptimizeSpec, SweepSpec};
use crate::optimize::{Optimization, OptimizeError, OptimizerOptions, Place, Sweep, SweepAxis, Variable};
use crate::problem::GaitProblem;

impl GaitSpec {
    /// The spec's optimization of `problem` (its periodic gait, from
    /// [`GaitSpec::to_problem`]), or `None` without an `optimize` block.
    pub fn optimization(&self, problem: &GaitProblem) -> Result<Option<Optimization>, BuildError> {
        self.optimize.as_ref().map(|o| optimization(o, problem)).transpose()
    }

    /// The spec's sweep of `problem`, or `None` without a `sweep` block.
    pub fn sweep_of(&self, problem: &GaitProblem) -> Result<Option<Sweep>, BuildError> {
        self.sweep.as_ref().map(|s| sweep(s, problem)).transpose()
    }
}

fn place(field: String, name: &str) -> Result<Place, BuildError> {
    Place::parse(name).map_err(|source| BuildError::Optimize {
        field,
        source: OptimizeError::Place { place: name.to_owned(), source },
    })
}

fn optimization(o: &OptimizeSpec, problem: &GaitProblem) -> Result<Optimization, BuildError> {
    let variables = o
        .variables
        .iter()
        .enumerate()
        .map(|(i, v)| {
            Ok(Variable::new(place(format!("optimize.variables[{i}].place"), &v.place)?, v.min, v.max))
        })
        .collect::<Result<Vec<_>, BuildError>>()?;
    let options = OptimizerOptions {
        max_evaluations: o.max_evaluations,
        initial_step: o.initial_step,
        tolerance: o.tolerance,
    };
    Optimization::new(problem.clone(), variables, o.objective, o.constraints.clone(), options)
        .map_err(|source| BuildError::Optimize { field: "optimize".into(), source })
}

fn sweep(s: &SweepSpec, problem: &GaitProblem) -> Result<Sweep, BuildError> {
    let axes = s
        .axes
        .iter()
        .enumerate()
        .map(|(i, a)| {
            Ok(SweepAxis::linspace(place(format!("sweep.axes[{i}].place"), &a.place)?, a.from, a.to, a.count))
        })
        .collect::<Result<Vec<_>, BuildError>>()?;
    Sweep::new(problem.clone(), axes, s.constraints.clone())
        .map_err(|source| BuildError::Optimize { field: "sweep".into(), source })
}
