//! From a spec's `optimize` and `sweep` blocks to the typed [`Optimization`] and [`Sweep`].

use super::problem::BuildError;
use super::types::{GaitSpec, OptimizeSpec, OverrideSpec, StepSpec, SweepSpec, ZmpSpec};
use crate::optimize::PlaceError;
use crate::optimize::{
    Optimization, OptimizeError, OptimizerOptions, Place, Subject, Sweep, SweepAxis, Variable,
};
use crate::problem::JointTarget;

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

/// A place that is not of this shape: the error of [`StepSpec::set_place`] and
/// [`ZmpSpec::set_place`].
fn not_here(place: &Place, reason: &'static str) -> PlaceError {
    PlaceError::NotInThisGait { place: place.to_string(), reason }
}

impl StepSpec {
    /// Sets `place` to `value` in the spec's step, as [`Place::set`] does in the problem's
    /// (the spec's step is the problem's, field for field): what an optimized spec writes
    /// and what validation checks a bound with.
    pub fn set_place(&mut self, place: &Place, value: f64) -> Result<(), PlaceError> {
        match place {
            Place::Length => self.length = value,
            Place::Width => self.width = value,
            Place::Duration => self.duration = value,
            Place::ComHeight => self.com_height = value,
            Place::ComBump => self.com_bump = value,
            Place::SwingHeight => self.swing_height = value,
            Place::PelvisRoll => self.pelvis_end.0 = value,
            Place::PelvisPitch => self.pelvis_end.1 = value,
            Place::ZmpX | Place::ZmpY | Place::ZmpPathX(_) | Place::ZmpPathY(_) => {
                self.zmp.set_place(place, value)?;
            }
            Place::Joint(name) => set_joint_target(&mut self.upper_body, name, value),
            Place::DoubleSupport => return Err(not_here(place, "not a number of a step (a walk's)")),
        }
        Ok(())
    }
}

impl ZmpSpec {
    /// Sets a ZMP place (`zmp.x`, `zmp.y` of a fixed point; `zmp.x0` ... `zmp.y2` of a path).
    pub fn set_place(&mut self, place: &Place, value: f64) -> Result<(), PlaceError> {
        let form = |needs, has| PlaceError::ZmpForm { place: place.to_string(), needs, has };
        match (self, place) {
            (ZmpSpec::Fixed(x, _), Place::ZmpX) => *x = value,
            (ZmpSpec::Fixed(_, y), Place::ZmpY) => *y = value,
            (ZmpSpec::Path { x, .. }, Place::ZmpPathX(0)) => x.0 = value,
            (ZmpSpec::Path { x, .. }, Place::ZmpPathX(1)) => x.1 = value,
            (ZmpSpec::Path { y, .. }, Place::ZmpPathY(0)) => y.0 = value,
            (ZmpSpec::Path { y, .. }, Place::ZmpPathY(1)) => y.1 = value,
            (ZmpSpec::Path { y, .. }, Place::ZmpPathY(2)) => y.2 = value,
            (ZmpSpec::Fixed(..), Place::ZmpPathX(_) | Place::ZmpPathY(_)) => {
                return Err(form("path", "fixed"));
            }
            (ZmpSpec::Path { .. }, Place::ZmpX | Place::ZmpY) => return Err(form("fixed", "path")),
            _ => return Err(PlaceError::Unknown(place.to_string())),
        }
        Ok(())
    }
}

impl OverrideSpec {
    /// Sets `place` to `value` where the footstep override sets that field (a field it
    /// leaves out takes the template step's); a walk's step length and width are its plan's.
    pub fn set_place(&mut self, place: &Place, value: f64) {
        let field = match place {
            Place::Duration => &mut self.duration,
            Place::DoubleSupport => &mut self.double_support,
            Place::ComHeight => &mut self.com_height,
            Place::ComBump => &mut self.com_bump,
            Place::SwingHeight => &mut self.swing_height,
            Place::PelvisRoll | Place::PelvisPitch => {
                if let Some(pelvis) = &mut self.pelvis_end {
                    *(if *place == Place::PelvisRoll { &mut pelvis.0 } else { &mut pelvis.1 }) = value;
                }
                return;
            }
            Place::ZmpX | Place::ZmpY | Place::ZmpPathX(_) | Place::ZmpPathY(_) => {
                // The form was checked on the problem's steps, overrides included.
                if let Some(zmp) = &mut self.zmp {
                    let _ = zmp.set_place(place, value);
                }
                return;
            }
            Place::Joint(name) => {
                if let Some(list) = &mut self.upper_body {
                    set_joint_target(list, name, value);
                }
                return;
            }
            Place::Length | Place::Width => return,
        };
        if let Some(v) = field {
            *v = value;
        }
    }
}

/// An upper-body joint's value at the end of the step in a spec's target list: a
/// `Constant`'s value, a `Ramp`'s end; a joint without a target gets a constant one.
fn set_joint_target(list: &mut Vec<(String, JointTarget)>, name: &str, value: f64) {
    match list.iter_mut().find(|(n, _)| n == name) {
        Some((_, JointTarget::Constant(v) | JointTarget::Ramp(_, v))) => *v = value,
        None => list.push((name.to_owned(), JointTarget::Constant(value))),
    }
}
