//! A whole gait from a spec: the periodic orbit (or the LIP's), the output steps sampled on
//! the complete model, the feasibility figures, and the decision whether they pass.

use crate::cycle::{Cycle, CycleKind, EvaluatedStep, Infeasible, SearchError};
use crate::feasibility::FeasibilityAccumulator;
use crate::result::{GaitResult, PeriodicReport};
use crate::robot::{RobotError, WalkingRobot};
use crate::search::{Orbit, find_orbit, lip_periodic, step_defs, with_mirrored_step};
use crate::spec::{GaitSpec, ModelKind, Phase};
use crate::walk::{CoMSource, WalkError, sample_walk};
use egait_essential::lip::LipParameters;
use egait_essential::ode::Options;
use egait_rbd::urdf::UrdfRobot;
use std::time::Instant;

/// Why a gait could not be generated (exit code 1 in the CLI, except `Robot`: 2).
#[derive(Debug, thiserror::Error)]
pub enum GaitError {
    /// The robot does not suit walking as the spec describes it.
    #[error(transparent)]
    Robot(#[from] RobotError),
    /// No periodic orbit.
    #[error(transparent)]
    Search(Box<SearchError>),
    /// A step of the orbit could not be re-evaluated for output.
    #[error("evaluating an output step: {0}")]
    Step(#[source] Box<Infeasible>),
    /// Sampling failed.
    #[error("sampling the gait: {0}")]
    Walk(#[source] Box<WalkError>),
    /// The gait violates a constraint the spec asks to enforce.
    #[error("the gait is infeasible: {0}")]
    Infeasible(String),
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

impl From<WalkError> for GaitError {
    fn from(e: WalkError) -> Self {
        GaitError::Walk(Box::new(e))
    }
}

/// Generates the gait the spec describes, on `urdf`.
pub fn generate(spec: &GaitSpec, urdf: &UrdfRobot) -> Result<GaitResult, GaitError> {
    let started = Instant::now();
    let robot = WalkingRobot::new(urdf, spec)?;
    let defs = step_defs(spec, &robot);
    let lip = lip_periodic(&defs[0], spec.gravity).map_err(|e| SearchError::Seed(e.into()))?;
    let ode = Options::with_tolerances(spec.solver.rtol, spec.solver.atol);
    let (steps, periodic, sources) = match spec.model {
        ModelKind::Essential => {
            let orbit = find_orbit(spec, &robot)?;
            let steps = real_steps(spec, &robot, &orbit, &ode)?;
            let report = PeriodicReport {
                converged: true,
                residual: orbit.solved.residual,
                iterations: orbit.iterations,
                residual_history: orbit.history.clone(),
                start_state: steps[0].plan.start,
                end_state: [orbit.solved.z[0], orbit.solved.z[1], orbit.solved.z[2], orbit.solved.z[3]],
                method: orbit.method.clone(),
            };
            let sources = vec![CoMSource::Essential; steps.len()];
            (steps, report, sources)
        }
        ModelKind::Lip => lip_steps(spec, &robot, &ode, lip)?,
    };
    let model = robot.left.task.model();
    let names: Vec<String> = model.joint_names().map(str::to_owned).collect();
    let effort = model.joints().iter().map(|j| j.limits.map(|l| l.effort)).collect();
    let limits = model.joints().iter().map(|j| j.limits.map(|l| (l.lower, l.upper))).collect();
    let mut feasibility =
        FeasibilityAccumulator::new(names.clone(), effort, limits, spec.friction, spec.zmp_margin);
    for i in 0..spec.output_steps {
        if let Some(check) = steps[i % steps.len()].exchange.impact.clone() {
            feasibility.add_impact(check);
        }
    }
    let root_link = urdf.links[urdf.root_link].name.clone();
    let walk = sample_walk(
        &robot,
        &steps,
        spec.output_steps,
        spec.sample_period,
        &spec.sole_polygon,
        &sources,
        feasibility,
        &root_link,
    )?;
    let feasibility = walk.feasibility.finish();
    let result = GaitResult {
        robot: urdf.name.clone(),
        joint_names: names,
        body_names: model.body_names().to_vec(),
        body_parents: model.parents().to_vec(),
        mass: model.total_mass(),
        model: match spec.model {
            ModelKind::Essential => "essential".into(),
            ModelKind::Lip => "lip".into(),
        },
        phase: match spec.phase {
            Phase::Time => "time".into(),
            Phase::Com => "com".into(),
        },
        periodic,
        lip_end_state: lip.1,
        samples: walk.samples,
        footprints: walk.footprints,
        feasibility,
        steps: spec.output_steps,
        solve_seconds: started.elapsed().as_secs_f64(),
    };
    check_feasibility(spec, &result)?;
    Ok(result)
}

/// The cycle's steps, each evaluated on its real stance model: the orbit's own steps for a
/// two-step cycle; for a mirror cycle, its step and the real step on the other foot that
/// follows it.
fn real_steps(
    spec: &GaitSpec,
    robot: &WalkingRobot,
    orbit: &Orbit,
    ode: &Options,
) -> Result<Vec<EvaluatedStep>, Infeasible> {
    if orbit.solved.steps.len() == 2 {
        return Ok(orbit.solved.steps.clone());
    }
    let [first, second] = step_defs(spec, robot);
    let z = with_mirrored_step(&orbit.solved.z);
    let mut cycle = Cycle::new(
        robot,
        vec![first, second],
        None,
        CycleKind::Sequence,
        spec.impact,
        spec.solver.segments,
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
    spec: &GaitSpec,
    robot: &WalkingRobot,
    ode: &Options,
    lip: ([f64; 4], [f64; 4]),
) -> Result<(Vec<EvaluatedStep>, PeriodicReport, Vec<CoMSource>), GaitError> {
    let defs = step_defs(spec, robot);
    let k = spec.solver.segments;
    let mut cycle = Cycle::new(robot, defs.to_vec(), None, CycleKind::Sequence, spec.impact, k, *ode);
    let mut z = vec![0.0; cycle.n_unknowns()];
    let mut steps = Vec::new();
    let mut sources = Vec::new();
    for (s, def) in defs.iter().enumerate() {
        let (start, end) = lip_periodic(def, spec.gravity).map_err(|e| SearchError::Seed(e.into()))?;
        z[4 * k * s..4 * k * s + 4].copy_from_slice(&end);
        let p = LipParameters::new(def.com_height, spec.gravity).map_err(|e| SearchError::Seed(e.into()))?;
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
        start_state: lip.0,
        end_state: lip.1,
        method: "lip closed form".into(),
    };
    Ok((steps, report, sources))
}

/// Fails the run when a violation the spec enforces occurred.
fn check_feasibility(spec: &GaitSpec, r: &GaitResult) -> Result<(), GaitError> {
    let f = &r.feasibility;
    let mut problems = Vec::new();
    if spec.fail_on.zmp_outside && f.zmp_min_margin < 0.0 {
        problems.push(format!("the ZMP leaves the sole polygon by {:.4} m", -f.zmp_min_margin));
    }
    if spec.fail_on.contact {
        if f.fz_min <= 0.0 {
            problems.push(format!("the normal force drops to {:.2} N", f.fz_min));
        }
        if f.friction_ratio_max > spec.friction {
            problems
                .push(format!("|F_tan|/F_z reaches {:.3} > mu = {}", f.friction_ratio_max, spec.friction));
        }
        for (i, imp) in f.impacts.iter().enumerate() {
            if imp.normal_impulse <= 0.0 || imp.friction_ratio > spec.friction || imp.takeoff_velocity < 0.0 {
                problems.push(format!(
                    "impact {i}: normal impulse {:.4} N s, friction ratio {:.3}, take-off velocity {:.4} m/s",
                    imp.normal_impulse, imp.friction_ratio, imp.takeoff_velocity
                ));
            }
        }
    }
    if spec.fail_on.joint_limits {
        for (name, excess) in &f.joint_limit_excursions {
            problems.push(format!("joint {name} exceeds its limits by {excess:+.4} rad"));
        }
    }
    if spec.fail_on.torque_limits {
        for (name, tau, limit) in &f.torque_over_limit {
            problems.push(format!("joint {name} needs {tau:.2} N m > effort limit {limit}"));
        }
    }
    if problems.is_empty() { Ok(()) } else { Err(GaitError::Infeasible(problems.join("; "))) }
}
