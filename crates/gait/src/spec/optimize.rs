//! From a spec's `optimize` and `sweep` blocks to the typed [`Optimization`] and [`Sweep`].

use super::problem::BuildError;
use super::types::{GaitSpec, OptimizeSpec, SweepSpec};
use crate::optimize::{
    Optimization, OptimizeError, OptimizerOptions, Place, Subject, Sweep, SweepAxis, Variable,
};

impl GaitSpec {
    /// The spec's optimization of `subject` (its periodic gait or walk, from
    /// [`GaitSpec::to_run`]: a [`crate::problem::GaitProblem`], a
    /// [`crate::problem::WalkProblem`] or a [`Subject`]), or `None` without an `optimize` block.
    pub fn optimization(&self, subject: impl Into<Subject>) -> Result<Option<Optimization>, BuildError> {
        let subject = subject.into();
        self.optimize.as_ref().map(|o| optimization(o, &subject)).transpose()
    }

    /// The spec's sweep of `subject`, or `None` without a `sweep` block.
    pub fn sweep_of(&self, subject: impl Into<Subject>) -> Result<Option<Sweep>, BuildError> {
        let subject = subject.into();
        self.sweep.as_ref().map(|s| sweep(s, &subject)).transpose()
    }
}

fn place(field: String, name: &str) -> Result<Place, BuildError> {
    Place::parse(name).map_err(|source| BuildError::Optimize {
        field,
        source: OptimizeError::Place { place: name.to_owned(), source },
    })
}

fn optimization(o: &OptimizeSpec, subject: &Subject) -> Result<Optimization, BuildError> {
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
        restarts: o.restarts,
    };
    Optimization::new(subject.clone(), variables, o.objective, o.constraints.clone(), options)
        .map_err(|source| BuildError::Optimize { field: "optimize".into(), source })
}

fn sweep(s: &SweepSpec, subject: &Subject) -> Result<Sweep, BuildError> {
    let axes = s
        .axes
        .iter()
        .enumerate()
        .map(|(i, a)| {
            Ok(SweepAxis::linspace(place(format!("sweep.axes[{i}].place"), &a.place)?, a.from, a.to, a.count))
        })
        .collect::<Result<Vec<_>, BuildError>>()?;
    Sweep::new(subject.clone(), axes, s.constraints.clone())
        .map_err(|source| BuildError::Optimize { field: "sweep".into(), source })
}
