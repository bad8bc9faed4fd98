//! One trial of an optimization or a sweep: the problem with the places set, its periodic
//! gait generated over one cycle (from the previous trial's orbit when there is one), and
//! the gait's measures.

use super::limits::JointLimitTable;
use super::measure::Measures;
use super::place::Place;
use crate::problem::{Enforce, GaitProblem, Sampling};
use crate::run::generate_from;

/// A trial's gait.
pub(super) struct Trial {
    /// Its orbit's unknowns: the next trial's seed.
    pub unknowns: Vec<f64>,
    /// Its figures.
    pub measures: Measures,
}

/// `base` with every `places[i]` set to `values[i]` in every step; sampled over `steps`
/// output steps (the problem's own when `None`), with nothing enforced when `relaxed` (a
/// trial is measured, not refused).
pub(super) fn problem_at(
    base: &GaitProblem,
    places: &[&Place],
    values: &[f64],
    steps: Option<usize>,
    relaxed: bool,
) -> Result<GaitProblem, String> {
    let mut cycle = base.steps().to_vec();
    for (place, &value) in places.iter().zip(values) {
        for step in &mut cycle {
            place.set(step, value).map_err(|e| e.to_string())?;
        }
    }
    let sampling = Sampling { steps: steps.unwrap_or(base.sampling().steps), ..base.sampling() };
    let enforce = if relaxed { Enforce::default() } else { base.enforce() };
    base.with_steps(cycle, sampling, enforce).map_err(|e| e.to_string())
}

/// The steps of one cycle: two (a step and its mirror image, or the two distinct steps),
/// every joint's torque on both feet.
pub(super) const CYCLE_STEPS: usize = 2;

/// The distance `problem`'s sampled steps walk \[m\].
pub(super) fn distance(problem: &GaitProblem) -> f64 {
    let steps = problem.steps();
    (0..problem.sampling().steps).map(|i| steps[i % steps.len()].length).sum()
}

/// Generates `problem`'s gait from `seed` and measures it against `limits`.
pub(super) fn run_trial(
    problem: &GaitProblem,
    seed: Option<&[f64]>,
    limits: &JointLimitTable,
) -> Result<Trial, crate::run::GaitError> {
    let (gait, unknowns) = generate_from(problem, seed)?;
    let measures = Measures::of(&gait, limits, distance(problem), problem.contact().zmp_margin);
    Ok(Trial { unknowns, measures })
}
