//! A whole gait from a problem: the periodic orbit (or the LIP's), the output steps sampled
//! on the complete model, the feasibility figures, and the decision whether they pass.

use crate::feasibility::FeasibilityAccumulator;
use crate::problem::{GaitProblem, ImpactModel, ReducedModel, SearchMethod};
use crate::result::{CoMState, GaitResult, PeriodicReport, Side};
use crate::robot::WalkingRobot;
use crate::sampling::{CoMSource, SamplingError, StepSampling, sample_steps};
use crate::search::{Orbit, find_orbit, lip_periodic, step_defs, with_mirrored_step};
use crate::shooting::{CycleClosure, EvaluatedStep, Infeasible, PeriodicShooting, SearchError};
use egait_essential::lip::LipParameters;
use egait_essential::ode::Options;
use std::time::Instant;

/// Why a gait could not be generated (exit code 1 in the CLI).
#[derive(Debug, thiserror::Error)]
pub enum GaitError {
    /// No periodic orbit.
    #[error(transparent)]
    Search(Box<SearchError>),
    /// A step of the orbit could not be re-evaluated for output.
    #[error("evaluating an output step: {0}")]
    Step(#[source] Box<Infeasible>),
    /// Sampling failed.
    #[error("sampling the gait: {0}")]
    Sampling(#[source] Box<SamplingError>),
    /// The gait violates constraints the problem enforces (every one found).
    #[error("the gait is infeasible: {}", list(.0))]
    Infeasible(Vec<Violation>),
}

fn list(violations: &[Violation]) -> String {
    violations.iter().map(ToString::to_string).collect::<Vec<_>>().join("; ")
}

/// A feasibility violation of an enforced kind ([`crate::problem::Enforce`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Violation {
    /// The ZMP leaves the sole polygon (less its margin).
    #[error("the ZMP leaves the sole polygon by {by:.4} m")]
    ZmpOutside {
        /// How far \[m\].
        by: f64,
    },
    /// The normal force is not positive.
    #[error("the normal force drops to {fz_min:.2} N")]
    NormalForce {
        /// Its minimum \[N\].
        fz_min: f64,
    },
    /// The tangential force leaves the friction cone.
    #[error("|F_tan|/F_z reaches {ratio:.3} > mu = {friction}")]
    Friction {
        /// Max |F_tan| / F_z.
        ratio: f64,
        /// mu.
        friction: f64,
    },
    /// An impact is unphysical.
    #[error(
        "impact {index}: normal impulse {normal_impulse:.4} N s, friction ratio {friction_ratio:.3}, take-off velocity {takeoff_velocity:.4} m/s"
    )]
    Impact {
        /// Which impact, from 0.
        index: usize,
        /// Normal impulse \[N s\].
        normal_impulse: f64,
        /// |tangential| / normal impulse.
        friction_ratio: f64,
        /// Vertical velocity of the old stance sole after the impact \[m/s\].
        takeoff_velocity: f64,
    },
    /// A joint leaves its position limits.
    #[error("joint {joint} exceeds its limits by {excess:+.4} rad")]
    JointLimit {
        /// The joint.
        joint: String,
        /// Worst excursion (signed) \[rad\].
        excess: f64,
    },
    /// A torque exceeds its effort limit.
    #[error("joint {joint} needs {torque:.2} N m > effort limit {limit}")]
    Torque {
        /// The joint.
        joint: String,
        /// Max |tau| \[N m\].
        torque: f64,
        /// The URDF effort limit \[N m\].
        limit: f64,
    },
}

impl From<SearchError> for GaitError {
    fn from(e: SearchError) -> Self {
        GaitError::Search(Box::new(e))
    }
}

impl From<Infeasible> for GaitError {
    fn from(e: Infeasible) -> Self {
        GaitError::Step(Box::new(e))
    }
}

impl From<SamplingError> for GaitError {
    fn from(e: SamplingError) -> Self {
        GaitError::Sampling(Box::new(e))
    }
}

/// Generates the gait of `problem`: its periodic orbit, the output steps sampled on the
/// complete model, and the feasibility figures; fails when an enforced check fails.
pub fn generate(problem: &GaitProblem) -> Result<GaitResult, GaitError> {
    let started = Instant::now();
    let robot = problem.robot();
    let defs = step_defs(problem);
    let lip = lip_periodic(&defs[0], problem.gravity()).map_err(|e| SearchError::Seed(e.into()))?;
    let solver = problem.solver();
    let ode = Options::with_tolerances(solver.rtol, solver.atol);
    let (steps, periodic, sources) = match problem.model() {
        ReducedModel::Essential => {
            let orbit = find_orbit(problem)?;
            let steps = real_steps(problem, &orbit, &ode)?;
            let report = PeriodicReport {
                converged: true,
                residual: orbit.solved.residual,
                iterations: orbit.iterations,
                residual_history: orbit.history.clone(),
                start_state: CoMState::from_array(steps[0].plan.start),
                end_state: CoMState::from_array(std::array::from_fn(|i| orbit.solved.unknowns[i])),
                method: orbit.method,
                continuation: orbit.continuation.clone(),
            };
            let sources = vec![CoMSource::Essential; steps.len()];
            (steps, report, sources)
        }
        ReducedModel::Lip => lip_steps(problem, &ode, lip)?,
    };
    let model = robot.left.task.model();
    let names: Vec<String> = model.joint_names().map(str::to_owned).collect();
    let effort = model.joints().iter().map(|j| j.limits.map(|l| l.effort)).collect();
    let limits = model.joints().iter().map(|j| j.limits.map(|l| (l.lower, l.upper))).collect();
    let contact = problem.contact();
    let mut feasibility =
        FeasibilityAccumulator::new(names.clone(), effort, limits, contact.friction, contact.zmp_margin);
    let sampling = problem.sampling();
    for i in 0..sampling.steps {
        if let Some(check) = steps[i % steps.len()].exchange.impact.clone() {
            feasibility.add_impact(check);
        }
    }
    let walk_sampling = StepSampling {
        steps: &steps,
        output_steps: sampling.steps,
        sample_period: sampling.period,
        sole_polygon: &contact.sole_polygon,
        sources: &sources,
        root_link: &robot.root_link,
    };
    let walk = sample_steps(robot, &walk_sampling, feasibility)?;
    let feasibility = walk.feasibility.finish();
    let joint_sides = robot.joint_sides().to_vec();
    let body_sides = (0..model.n_bodies())
        .map(|b| match model.body_q_indices()[b] {
            // The left stance's root body: the left foot.
            usize::MAX => Side::Left,
            j => joint_sides[j].side,
        })
        .collect();
    let result = GaitResult {
        robot: robot.name.clone(),
        joint_names: names,
        body_names: model.body_names().to_vec(),
        body_parents: model.parents().to_vec(),
        joint_sides,
        body_sides,
        mass: model.total_mass(),
        model: problem.model(),
        phase: problem.phase(),
        periodic: Some(periodic),
        walk: None,
        lip_end_state: Some(CoMState::from_array(lip.1)),
        samples: walk.samples,
        footprints: walk.footprints,
        feasibility,
        steps: sampling.steps,
        solve_seconds: started.elapsed().as_secs_f64(),
    };
    check_feasibility(problem, &result)?;
    Ok(result)
}

/// The cycle's steps, each evaluated on its real stance model: the orbit's own steps for a
/// two-step cycle; for a mirror cycle, its step and the real step on the other foot that
/// follows it.
fn real_steps(problem: &GaitProblem, orbit: &Orbit, ode: &Options) -> Result<Vec<EvaluatedStep>, Infeasible> {
    if orbit.solved.steps.len() == 2 {
        return Ok(orbit.solved.steps.clone());
    }
    let robot: &WalkingRobot = problem.robot();
    let [first, second] = step_defs(problem);
    let z = with_mirrored_step(&orbit.solved.unknowns);
    let mut cycle = PeriodicShooting::new(
        robot,
        vec![first, second],
        CycleClosure::Sequence,
        problem.impact() == ImpactModel::Rigid,
        problem.solver().segments,
        *ode,
    );
    let mut r = vec![0.0; cycle.n_unknowns()];
    let other = cycle.evaluate_step(&z, 1, &mut r)?;
    Ok(vec![orbit.solved.steps[0].clone(), other])
}

/// The LIP gait: its periodic state (closed form, ZMP at the stance origin) and the same
/// swing foot and posture, replayed on the complete model.
#[allow(clippy::type_complexity)]
fn lip_steps(
    problem: &GaitProblem,
    ode: &Options,
    lip: ([f64; 4], [f64; 4]),
) -> Result<(Vec<EvaluatedStep>, PeriodicReport, Vec<CoMSource>), GaitError> {
    let robot = problem.robot();
    let defs = step_defs(problem);
    let k = problem.solver().segments;
    let impact = problem.impact() == ImpactModel::Rigid;
    let g = problem.gravity();
    let mut cycle = PeriodicShooting::new(robot, defs.to_vec(), CycleClosure::Sequence, impact, k, *ode);
    let mut z = vec![0.0; cycle.n_unknowns()];
    let mut steps = Vec::new();
    let mut sources = Vec::new();
    for (s, def) in defs.iter().enumerate() {
        let (start, end) = lip_periodic(def, g).map_err(|e| SearchError::Seed(e.into()))?;
        z[4 * k * s..4 * k * s + 4].copy_from_slice(&end);
        let p = LipParameters::new(def.com_height, g).map_err(|e| SearchError::Seed(e.into()))?;
        sources.push(CoMSource::Lip { start, lip: p });
    }
    for (s, def) in defs.iter().enumerate() {
        steps.push(EvaluatedStep::planned(cycle.start_step(&z, s)?, def.duration));
    }
    let report = PeriodicReport {
        converged: true,
        residual: 0.0,
        iterations: 0,
        residual_history: Vec::new(),
        start_state: CoMState::from_array(lip.0),
        end_state: CoMState::from_array(lip.1),
        method: SearchMethod::LipClosedForm,
        continuation: Vec::new(),
    };
    Ok((steps, report, sources))
}

/// Fails the run when a violation the problem enforces occurred.
fn check_feasibility(problem: &GaitProblem, r: &GaitResult) -> Result<(), GaitError> {
    let f = &r.feasibility;
    let enforce = problem.enforce();
    let mu = problem.contact().friction;
    let mut found = Vec::new();
    if enforce.zmp_outside && f.zmp_min_margin < 0.0 {
        found.push(Violation::ZmpOutside { by: -f.zmp_min_margin });
    }
    if enforce.contact {
        if f.fz_min <= 0.0 {
            found.push(Violation::NormalForce { fz_min: f.fz_min });
        }
        if f.friction_ratio_max > mu {
            found.push(Violation::Friction { ratio: f.friction_ratio_max, friction: mu });
        }
        for (index, imp) in f.impacts.iter().enumerate() {
            if imp.normal_impulse <= 0.0 || imp.friction_ratio > mu || imp.takeoff_velocity < 0.0 {
                found.push(Violation::Impact {
                    index,
                    normal_impulse: imp.normal_impulse,
                    friction_ratio: imp.friction_ratio,
                    takeoff_velocity: imp.takeoff_velocity,
                });
            }
        }
    }
    if enforce.joint_limits {
        for (joint, excess) in &f.joint_limit_excursions {
            found.push(Violation::JointLimit { joint: joint.clone(), excess: *excess });
        }
    }
    if enforce.torque_limits {
        for (joint, torque, limit) in &f.torque_over_limit {
            found.push(Violation::Torque { joint: joint.clone(), torque: *torque, limit: *limit });
        }
    }
    if found.is_empty() { Ok(()) } else { Err(GaitError::Infeasible(found)) }
}
