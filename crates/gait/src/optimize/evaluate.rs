//! What an optimization or a sweep varies ([`Subject`]: a periodic gait or a walk) and one
//! trial of it: the problem with the places set, its gait generated (a periodic gait over
//! one cycle; from the previous trial's orbit or walk when there is one), and the gait's
//! measures.

use super::limits::JointLimitTable;
use super::measure::Measures;
use super::place::{Place, PlaceError};
use crate::problem::{Contact, Enforce, GaitProblem, Sampling, WalkProblem};
use crate::result::GaitResult;
use crate::robot::WalkingRobot;
use crate::run::{GaitError, generate_from, generate_walk_from};

/// The gait an optimization or a sweep varies.
#[derive(Clone, Debug)]
pub enum Subject {
    /// A periodic gait: the places are set in every step of its cycle.
    Periodic(GaitProblem),
    /// A walk from standing to standing: the places are set in every footstep's step
    /// (`double_support`: after every footstep but the last); the step length and width are
    /// the footstep plan's, not places.
    Walk(WalkProblem),
}

impl From<GaitProblem> for Subject {
    fn from(p: GaitProblem) -> Subject {
        Subject::Periodic(p)
    }
}

impl From<WalkProblem> for Subject {
    fn from(p: WalkProblem) -> Subject {
        Subject::Walk(p)
    }
}

impl From<&Subject> for Subject {
    /// A clone (cheap: the robot is shared).
    fn from(s: &Subject) -> Subject {
        s.clone()
    }
}

impl From<&GaitProblem> for Subject {
    /// A clone of the problem (cheap: the robot is shared).
    fn from(p: &GaitProblem) -> Subject {
        Subject::Periodic(p.clone())
    }
}

impl From<&WalkProblem> for Subject {
    /// A clone of the walk (cheap: the robot is shared).
    fn from(p: &WalkProblem) -> Subject {
        Subject::Walk(p.clone())
    }
}

/// The one value `values` (a place read in every step) all hold, or why not.
fn same_everywhere(
    place: &Place,
    values: impl Iterator<Item = Result<f64, PlaceError>>,
) -> Result<f64, PlaceError> {
    let mut first = None;
    for v in values {
        let v = v?;
        match first {
            None => first = Some(v),
            Some(f) if f != v => {
                return Err(PlaceError::Differs { place: place.to_string(), first: f, other: v });
            }
            Some(_) => {}
        }
    }
    first.ok_or_else(|| PlaceError::Unknown(place.to_string()))
}

/// A trial's gait.
pub(super) struct Trial {
    /// Its orbit's or walk's unknowns: the next trial's seed.
    pub unknowns: Vec<f64>,
    /// Its figures.
    pub measures: Measures,
}

/// The steps a periodic trial samples: one cycle (a step and its mirror image, or the two
/// distinct steps), every joint's torque on both feet.
const CYCLE_STEPS: usize = 2;

impl Subject {
    /// The periodic gait, if it is one.
    pub fn periodic(&self) -> Option<&GaitProblem> {
        match self {
            Subject::Periodic(p) => Some(p),
            Subject::Walk(_) => None,
        }
    }

    /// The walk, if it is one.
    pub fn walk(&self) -> Option<&WalkProblem> {
        match self {
            Subject::Periodic(_) => None,
            Subject::Walk(w) => Some(w),
        }
    }

    /// The robot.
    pub fn robot(&self) -> &WalkingRobot {
        match self {
            Subject::Periodic(p) => p.robot(),
            Subject::Walk(p) => p.robot(),
        }
    }

    /// The contact.
    pub fn contact(&self) -> &Contact {
        match self {
            Subject::Periodic(p) => p.contact(),
            Subject::Walk(p) => p.contact(),
        }
    }

    /// The place's value (in the first step; every step must have it).
    pub fn read(&self, place: &Place) -> Result<f64, PlaceError> {
        match self {
            Subject::Periodic(p) => {
                if *place == Place::DoubleSupport {
                    return Err(PlaceError::NotInThisGait {
                        place: place.to_string(),
                        reason: "a periodic gait has no double support (a walk's place)",
                    });
                }
                same_everywhere(place, p.steps().iter().map(|s| place.read(s)))
            }
            Subject::Walk(w) => {
                if matches!(place, Place::Length | Place::Width) {
                    return Err(PlaceError::NotInThisGait {
                        place: place.to_string(),
                        reason: "a walk's step length and width are its footstep plan's",
                    });
                }
                let steps = w.steps();
                if *place == Place::DoubleSupport {
                    return match steps.len() {
                        1 => Err(PlaceError::NotInThisGait {
                            place: place.to_string(),
                            reason: "a walk of one footstep has no double support between steps",
                        }),
                        // The last footstep's is the walk's final double support.
                        n => same_everywhere(place, steps[..n - 1].iter().map(|s| Ok(s.double_support))),
                    };
                }
                same_everywhere(place, steps.iter().map(|s| place.read(&s.step)))
            }
        }
    }

    /// The subject with every `places[i]` set to `values[i]`; a trial's (`trial`: a
    /// periodic gait sampled over one cycle, nothing enforced: a trial is measured, not
    /// refused) or the output's (the problem's own sampling and checks).
    pub(super) fn at(&self, places: &[&Place], values: &[f64], trial: bool) -> Result<Subject, String> {
        let set = |step: &mut crate::problem::Step| -> Result<(), String> {
            for (place, &value) in places.iter().zip(values) {
                if place.in_step() {
                    place.set(step, value).map_err(|e| e.to_string())?;
                }
            }
            Ok(())
        };
        match self {
            Subject::Periodic(p) => {
                let mut cycle = p.steps().to_vec();
                cycle.iter_mut().try_for_each(set)?;
                // The output is measured as the trials were: over a whole cycle at least.
                let steps = if trial { CYCLE_STEPS } else { p.sampling().steps.max(CYCLE_STEPS) };
                let sampling = Sampling { steps, ..p.sampling() };
                let enforce = if trial { Enforce::default() } else { p.enforce() };
                p.with_steps(cycle, sampling, enforce).map(Subject::Periodic).map_err(|e| e.to_string())
            }
            Subject::Walk(w) => {
                let mut steps = w.steps().to_vec();
                let n = steps.len();
                for (i, s) in steps.iter_mut().enumerate() {
                    set(&mut s.step)?;
                    if let Some(k) = places.iter().position(|p| **p == Place::DoubleSupport)
                        && i + 1 < n
                    {
                        s.double_support = values[k];
                    }
                }
                let enforce = if trial { Enforce::default() } else { w.enforce() };
                w.with_steps(steps, enforce).map(Subject::Walk).map_err(|e| e.to_string())
            }
        }
    }

    /// The distance the gait's samples walk \[m\]: the sampled steps' lengths of a periodic
    /// gait; for a walk, the path of the midpoint between the soles from phase to phase.
    fn distance(&self) -> f64 {
        match self {
            Subject::Periodic(p) => {
                let steps = p.steps();
                (0..p.sampling().steps).map(|i| steps[i % steps.len()].length).sum()
            }
            // Along the path of the midpoint between the soles, phase by phase (a turn walks
            // further than the chord from rest to rest).
            Subject::Walk(w) => {
                let mid =
                    |s: &[crate::result::GroundPose; 2]| [0.5 * (s[0].x + s[1].x), 0.5 * (s[0].y + s[1].y)];
                let points: Vec<[f64; 2]> =
                    w.phases().iter().map(|p| mid(&p.soles)).chain([w.rest_point(true)]).collect();
                points.windows(2).map(|p| (p[1][0] - p[0][0]).hypot(p[1][1] - p[0][1])).sum()
            }
        }
    }

    /// Generates the gait from `seed` (an earlier trial's unknowns) and measures it against
    /// `limits`.
    pub(super) fn run(
        &self,
        seed: Option<&[f64]>,
        limits: &JointLimitTable,
    ) -> Result<(GaitResult, Trial), GaitError> {
        let (gait, unknowns) = match self {
            Subject::Periodic(p) => generate_from(p, seed)?,
            Subject::Walk(w) => generate_walk_from(w, seed)?,
        };
        let measures = Measures::of(&gait, limits, self.distance(), self.contact().zmp_margin);
        Ok((gait, Trial { unknowns, measures }))
    }
}
