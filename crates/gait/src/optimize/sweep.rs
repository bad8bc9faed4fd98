//! A map of where the robot can walk: the gait solved at every point of a grid of one or
//! two places (step length x duration, say), each point's worst limit ratio and whether it
//! meets every constraint; the points in parallel over the cores.

use super::Constraints;
use super::constraint::{self, ConstraintMargin};
use super::error::{OptimizeError, start_value};
use super::evaluate::Subject;
use super::limits::JointLimitTable;
use super::measure::Measures;
use super::place::Place;
use rayon::prelude::*;
use std::time::Instant;

/// One axis of a sweep: a place and its values.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepAxis {
    /// Where it is.
    pub place: Place,
    /// The values, in order.
    pub values: Vec<f64>,
}

impl SweepAxis {
    /// `count` values evenly spaced from `from` to `to` (both included; `from` alone when
    /// `count` is 1), rounded to 12 decimals.
    ///
    /// ```
    /// use egait_gait::optimize::{Place, SweepAxis};
    /// let axis = SweepAxis::linspace(Place::Length, 0.05, 0.30, 6);
    /// assert_eq!(axis.values.len(), 6);
    /// assert_eq!(axis.values, [0.05, 0.1, 0.15, 0.2, 0.25, 0.3]);
    /// // Huge values stay finite (a spec's check refuses them or their gait does not solve).
    /// assert!(SweepAxis::linspace(Place::Length, 1e300, 1e301, 3).values.iter().all(|v| v.is_finite()));
    /// ```
    #[must_use]
    pub fn linspace(place: Place, from: f64, to: f64, count: usize) -> SweepAxis {
        let values = match count {
            0 => Vec::new(),
            1 => vec![from],
            // Rounded to 12 decimals: 0.4 to 0.9 in 6 gives 0.6, not 0.6000000000000001 (the
            // values a user reads in the CSV and the map are the ones that run).
            _ => (0..count)
                .map(|i| {
                    let v = from + (to - from) * i as f64 / (count - 1) as f64;
                    let rounded = (v * 1e12).round() / 1e12;
                    // Beyond 1e296 the scaled value overflows: such a value keeps its digits.
                    if i + 1 == count {
                        to
                    } else if rounded.is_finite() {
                        rounded
                    } else {
                        v
                    }
                })
                .collect(),
        };
        SweepAxis { place, values }
    }
}

/// A sweep to run: checked by [`Sweep::new`].
#[derive(Clone, Debug)]
pub struct Sweep {
    subject: Subject,
    axes: Vec<SweepAxis>,
    constraints: Constraints,
    limits: JointLimitTable,
}

/// Most points a sweep solves.
pub const MAX_SWEEP_POINTS: usize = 10_000;

impl Sweep {
    /// The sweep of `subject` (a periodic gait or a walk) over one or two `axes` (distinct places that exist in every
    /// step, each with 1 to 10000 finite values, at most [`MAX_SWEEP_POINTS`] in all),
    /// each point held to `constraints`.
    pub fn new(
        subject: impl Into<Subject>,
        axes: Vec<SweepAxis>,
        constraints: Constraints,
    ) -> Result<Sweep, OptimizeError> {
        let subject = subject.into();
        if axes.is_empty() || axes.len() > 2 {
            return Err(OptimizeError::Number {
                field: "axes",
                value: axes.len() as f64,
                rule: "one or two axes",
            });
        }
        if axes.len() == 2 && axes[0].place == axes[1].place {
            return Err(OptimizeError::Duplicate(axes[0].place.to_string()));
        }
        let mut points = 1usize;
        for axis in &axes {
            start_value(&subject, &axis.place)?;
            if axis.values.is_empty() || axis.values.iter().any(|v| !v.is_finite()) {
                return Err(OptimizeError::Number {
                    field: "values",
                    value: axis.values.iter().copied().find(|v| !v.is_finite()).unwrap_or(0.0),
                    rule: "at least one value, every one finite",
                });
            }
            points = points.saturating_mul(axis.values.len());
        }
        if points > MAX_SWEEP_POINTS {
            return Err(OptimizeError::Number {
                field: "points",
                value: points as f64,
                rule: "at most 10000 grid points",
            });
        }
        let limits = JointLimitTable::new(subject.robot(), &constraints.joints)
            .map_err(OptimizeError::UnknownJoint)?;
        super::error::check_constraints(&constraints, &limits)?;
        Ok(Sweep { subject, axes, constraints, limits })
    }

    /// The axes.
    pub fn axes(&self) -> &[SweepAxis] {
        &self.axes
    }
    /// The gait every point varies.
    pub fn subject(&self) -> &Subject {
        &self.subject
    }
    /// The constraints.
    pub fn constraints(&self) -> &Constraints {
        &self.constraints
    }
    /// The joint limits the points are held to.
    pub fn limits(&self) -> &JointLimitTable {
        &self.limits
    }

    /// Every point's values: the first axis outer, the second inner.
    fn grid(&self) -> Vec<Vec<f64>> {
        match self.axes.as_slice() {
            [a] => a.values.iter().map(|&v| vec![v]).collect(),
            [a, b] => a.values.iter().flat_map(|&u| b.values.iter().map(move |&v| vec![u, v])).collect(),
            _ => unreachable!("checked by Sweep::new"),
        }
    }
}

/// One point of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepPoint {
    /// The axes' values.
    pub values: Vec<f64>,
    /// Why the gait did not solve there (None: it did).
    pub error: Option<String>,
    /// The worst limit ratio: the largest of every joint's max |tau| / effort and
    /// |q - middle of its range| / half its range (<= 1: within every limit).
    pub worst_ratio: Option<f64>,
    /// What reaches it: `effort <joint>` or `position <joint>`.
    pub worst_limit: String,
    /// The constraints' margins.
    pub margins: Vec<ConstraintMargin>,
    /// Solved and every constraint met.
    pub feasible: bool,
    /// Its mean forward speed \[m/s\].
    pub speed: f64,
    /// The figures (None: not solved).
    pub measures: Option<Measures>,
}

impl SweepPoint {
    /// A point at `values` whose gait did not solve, and why.
    #[must_use]
    pub fn failed(values: Vec<f64>, error: String) -> SweepPoint {
        SweepPoint {
            values,
            error: Some(error),
            worst_ratio: None,
            worst_limit: String::new(),
            margins: Vec::new(),
            feasible: false,
            speed: 0.0,
            measures: None,
        }
    }
}

/// What a sweep found.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepReport {
    /// The axes.
    pub axes: Vec<SweepAxis>,
    /// Every point, the first axis outer, the second inner.
    pub points: Vec<SweepPoint>,
    /// Wall time \[s\].
    pub seconds: f64,
}

/// Solves every point of `sweep`, in parallel: each point's search starts from the LIP, so
/// the map does not depend on the order the points run in.
#[must_use]
pub fn sweep(sweep: &Sweep) -> SweepReport {
    sweep_observed(sweep, &|_| {})
}

/// [`sweep()`], calling `on_point` with each point as soon as it is solved (from the
/// threads that solve them, in no particular order): a command's progress line.
#[must_use]
pub fn sweep_observed(sweep: &Sweep, on_point: &(dyn Fn(&SweepPoint) + Sync)) -> SweepReport {
    let started = Instant::now();
    let places: Vec<&Place> = sweep.axes.iter().map(|a| &a.place).collect();
    let robot = sweep.subject.robot();
    let weight = robot.left.task.model().total_mass() * robot.gravity();
    let mu = sweep.subject.contact().friction;
    let points = sweep
        .grid()
        .into_par_iter()
        .map(|values| {
            let trial = sweep.subject.at(&places, &values, true).and_then(|subject| {
                subject.run(None, &sweep.limits).map(|(_, t)| t).map_err(|e| e.to_string())
            });
            let point = match trial {
                Ok(trial) => {
                    let m = trial.measures;
                    let margins = constraint::margins(&sweep.constraints, &sweep.limits, &m, weight, mu);
                    let (worst_ratio, worst_limit) = worst_ratio(&m, &sweep.limits);
                    SweepPoint {
                        values,
                        error: None,
                        worst_ratio: Some(worst_ratio),
                        worst_limit,
                        feasible: margins.iter().all(ConstraintMargin::satisfied),
                        margins,
                        speed: m.speed,
                        measures: Some(m),
                    }
                }
                Err(error) => SweepPoint::failed(values, error),
            };
            on_point(&point);
            point
        })
        .collect();
    SweepReport { axes: sweep.axes.clone(), points, seconds: started.elapsed().as_secs_f64() }
}

/// The largest limit ratio of `m` (effort and position) and what it is.
fn worst_ratio(m: &Measures, limits: &JointLimitTable) -> (f64, String) {
    let effort = m
        .effort_ratio
        .iter()
        .enumerate()
        .filter_map(|(j, r)| r.map(|r| (r, format!("effort {}", limits.names[j]))));
    let position = m.position_margin.iter().enumerate().filter_map(|(j, d)| {
        let (lo, hi) = limits.position[j]?;
        let half = 0.5 * (hi - lo);
        // A range open on one side (an override of one bound on a continuous joint) has no
        // middle: its distance to the limit is in the constraints, not in the ratio.
        if !(half.is_finite() && half > 0.0) {
            return None;
        }
        d.map(|d| (1.0 - d / half, format!("position {}", limits.names[j])))
    });
    effort.chain(position).max_by(|a, b| a.0.total_cmp(&b.0)).unwrap_or((0.0, String::new()))
}
