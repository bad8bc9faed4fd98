//! A whole gait from a problem: the periodic orbit (or the LIP's), the output steps sampled
//! on the complete model, the feasibility figures, and the decision whether they pass.

use crate::feasibility::FeasibilityAccumulator;
use crate::problem::{Enforce, GaitProblem, ImpactModel, Phase, ReducedModel, SearchMethod, WalkProblem};
use crate::result::{
    CoMState, Feasibility, Footprint, GaitResult, GroundPose, PeriodicReport, PhaseSupport, Side, Stance,
    WalkPhase, WalkReport,
};
use crate::robot::WalkingRobot;
use crate::sampling::{
    CoMSource, DoubleSupportSampler, LoadShare, SamplingError, StepSampling, WalkPhaseSampling,
    add_walk_phase, sample_steps, sample_walk_phase_on_model, stance_polygon,
};
use crate::search::{Orbit, find_orbit, find_orbit_from, lip_periodic, step_defs, with_mirrored_step};
use crate::shooting::{Budget, CycleClosure, EvaluatedStep, Infeasible, PeriodicShooting, SearchError};
use egait_essential::lip::LipParameters;
use egait_essential::ode::Options;
use rayon::prelude::*;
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
    /// The walk's boundary-value problem has no solution from its seed.
    #[error(transparent)]
    Walk(Box<crate::walking::WalkSolveError>),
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
    /// A foot's centre of pressure leaves its sole polygon (less its margin) in a double
    /// support.
    #[error("the {foot} foot's centre of pressure leaves its sole polygon by {by:.4} m")]
    FootCopOutside {
        /// The foot.
        foot: &'static str,
        /// How far \[m\].
        by: f64,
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
    generate_from(problem, None).map(|(result, _)| result)
}

/// [`generate`] with the periodic search started from `seed` (the unknowns of an earlier
/// orbit of a nearby problem, as this function returns them): an optimization or a sweep
/// moving the problem a little at a time. When the seeded search fails, the search starts
/// over from the LIP (and its continuation), as [`generate`] does. Also returns the orbit's
/// unknowns (empty for the LIP model), the next call's seed.
pub fn generate_from(
    problem: &GaitProblem,
    seed: Option<&[f64]>,
) -> Result<(GaitResult, Vec<f64>), GaitError> {
    let started = Instant::now();
    let robot = problem.robot();
    let defs = step_defs(problem);
    let lip = lip_periodic(&defs[0], problem.gravity()).map_err(|e| SearchError::Seed(e.into()))?;
    let solver = problem.solver();
    let ode = Options::with_tolerances(solver.rtol, solver.atol);
    let mut unknowns = Vec::new();
    let (steps, periodic, sources) = match problem.model() {
        ReducedModel::Essential => {
            let orbit = match seed {
                Some(seed) => {
                    let budget = Budget::new(problem.solver().time_budget);
                    match find_orbit_from(problem, Some(seed.to_vec()), budget) {
                        Ok(orbit) => orbit,
                        Err(_) => find_orbit(problem)?,
                    }
                }
                None => find_orbit(problem)?,
            };
            unknowns = orbit.solved.unknowns.clone();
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
    let contact = problem.contact();
    let mut feasibility = feasibility_accumulator(robot, contact);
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
    let result = gait_result(
        robot,
        Found {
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
        },
    );
    check_feasibility(problem.enforce(), problem.contact().friction, &result.feasibility)?;
    Ok((result, unknowns))
}

/// The feasibility figures' accumulator for the robot's joints (their effort and position
/// limits) and the contact.
fn feasibility_accumulator(
    robot: &WalkingRobot,
    contact: &crate::problem::Contact,
) -> FeasibilityAccumulator {
    let model = robot.left.task.model();
    let names = model.joint_names().map(str::to_owned).collect();
    let effort = model.joints().iter().map(|j| j.limits.map(|l| l.effort)).collect();
    let limits = model.joints().iter().map(|j| j.limits.map(|l| (l.lower, l.upper))).collect();
    FeasibilityAccumulator::new(names, effort, limits, contact.friction, contact.zmp_margin)
}

/// What a run found, to which [`gait_result`] adds the robot's description.
struct Found {
    model: ReducedModel,
    phase: Phase,
    periodic: Option<PeriodicReport>,
    walk: Option<WalkReport>,
    lip_end_state: Option<CoMState>,
    samples: Vec<crate::result::Sample>,
    footprints: Vec<Footprint>,
    feasibility: Feasibility,
    steps: usize,
    solve_seconds: f64,
}

/// The result of a run on `robot`: its joints, bodies and sides, and what was found.
fn gait_result(robot: &WalkingRobot, found: Found) -> GaitResult {
    let model = robot.left.task.model();
    let joint_sides = robot.joint_sides().to_vec();
    let body_sides = (0..model.n_bodies())
        .map(|b| match model.body_q_indices()[b] {
            // The left stance's root body: the left foot.
            usize::MAX => Side::Left,
            j => joint_sides[j].side,
        })
        .collect();
    let Found {
        model: reduced,
        phase,
        periodic,
        walk,
        lip_end_state,
        samples,
        footprints,
        feasibility,
        steps,
        solve_seconds,
    } = found;
    GaitResult {
        robot: robot.name.clone(),
        joint_names: model.joint_names().map(str::to_owned).collect(),
        body_names: model.body_names().to_vec(),
        body_parents: model.parents().to_vec(),
        joint_sides,
        body_sides,
        mass: model.total_mass(),
        model: reduced,
        phase,
        periodic,
        walk,
        lip_end_state,
        samples,
        footprints,
        feasibility,
        steps,
        solve_seconds,
    }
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
fn check_feasibility(enforce: Enforce, mu: f64, f: &Feasibility) -> Result<(), GaitError> {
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

/// Generates the walk of `problem`: its boundary-value problem solved on the complete model
/// (rest, the footsteps, rest), every phase sampled (double supports with the total wrench
/// split between the feet and the torques of both feet's wrenches), the feasibility figures
/// over the whole walk; fails when an enforced check fails.
pub fn generate_walk(problem: &WalkProblem) -> Result<GaitResult, GaitError> {
    generate_walk_from(problem, None).map(|(result, _)| result)
}

/// [`generate_walk`] with the walk's Newton started from `seed` (the unknowns of an earlier
/// walk with the same phases, as this function returns them; see
/// [`crate::walking::solve_walk_from`]). Also returns the walk's unknowns.
pub fn generate_walk_from(
    problem: &WalkProblem,
    seed: Option<&[f64]>,
) -> Result<(GaitResult, Vec<f64>), GaitError> {
    let started = Instant::now();
    let robot = problem.robot();
    let (solved, first_correction) =
        crate::walking::solve_walk_from(problem, seed).map_err(|e| GaitError::Walk(Box::new(e)))?;
    let unknowns = solved.unknowns.clone();
    let contact = problem.contact();
    let mut feasibility = feasibility_accumulator(robot, contact);
    let sampling = StepSampling {
        steps: &[],
        output_steps: 0,
        sample_period: problem.sample_period(),
        sole_polygon: &contact.sole_polygon,
        sources: &[],
        root_link: &robot.root_link,
    };
    let n_phases = solved.phases.len();
    let mut t_starts = Vec::with_capacity(n_phases);
    let mut t = 0.0;
    for def in &solved.defs {
        t_starts.push(t);
        t += def.planned.duration;
    }
    // Each phase on its stance model, in parallel (each from its own warm start, with its
    // own split), collected in order; then placed, and its figures added, phase by phase.
    let on_model: Vec<Result<_, GaitError>> = (0..n_phases)
        .into_par_iter()
        .map(|p| {
            let (phase, def) = (&solved.phases[p], &solved.defs[p]);
            let planned = &def.planned;
            let double = match planned.support {
                PhaseSupport::Single(_) => None,
                PhaseSupport::Double => {
                    // The foot that lifts next carries half at the start (standing) or all
                    // (it was the stance foot) and nothing at lift-off; in the final double
                    // support the last stance foot hands half of the load to the foot that
                    // landed.
                    let (trailing_is_rooted, share) = if p == 0 {
                        (false, LoadShare { from: 0.5, to: 0.0 })
                    } else if p + 1 == n_phases {
                        (true, LoadShare { from: 1.0, to: 0.5 })
                    } else {
                        (false, LoadShare { from: 1.0, to: 0.0 })
                    };
                    Some(double_support_sampler(problem, phase, def, p, trailing_is_rooted, share)?)
                }
            };
            let mut phase_sampling = WalkPhaseSampling {
                index: p,
                step: &phase.step,
                stance: planned.stance,
                sole: def.frame,
                t_start: t_starts[p],
                double,
            };
            let sampled = sample_walk_phase_on_model(robot, &mut phase_sampling, &sampling)?;
            Ok((phase_sampling, sampled))
        })
        .collect();
    let mut samples = Vec::new();
    let mut phases = Vec::with_capacity(n_phases);
    for ((phase, def), sampled) in solved.phases.iter().zip(&solved.defs).zip(on_model) {
        let (phase_sampling, sampled) = sampled?;
        add_walk_phase(robot, &phase_sampling, &sampled, &sampling, &mut feasibility, &mut samples);
        if let Some(check) = phase.step.exchange.impact.clone() {
            feasibility.add_impact(check);
        }
        let planned = &def.planned;
        let t = phase_sampling.t_start;
        phases.push(WalkPhase {
            support: planned.support,
            t0: t,
            t1: t + planned.duration,
            left_sole: planned.soles[0],
            right_sole: planned.soles[1],
        });
    }
    let feasibility = feasibility.finish();
    let last = solved.phases.last().expect("a walk has phases");
    let end = last.step.segments.last().expect("a phase has segments").end_state();
    let frame = solved.defs.last().expect("a walk has phases").frame;
    let [ex, ey] = frame.to_world([end[0], end[1]]);
    let [evx, evy] = frame.rotate([end[2], end[3]]);
    let report = WalkReport {
        converged: true,
        phases,
        start_state: CoMState::from_array([solved.rest[0][0], solved.rest[0][1], 0.0, 0.0]),
        end_state: CoMState::from_array([ex, ey, evx, evy]),
        rest_residual: solved.rest_residual,
        residual: solved.residual,
        iterations: solved.iterations,
        residual_history: solved.residual_history.clone(),
        continuation: solved.continuation.clone(),
        zmp_max_shift: solved.zmp_max_shift(first_correction),
    };
    let result = gait_result(
        robot,
        Found {
            model: ReducedModel::Essential,
            phase: Phase::Time,
            periodic: None,
            walk: Some(report),
            lip_end_state: None,
            samples,
            footprints: walk_footprints(problem),
            feasibility,
            steps: problem.steps().len(),
            solve_seconds: started.elapsed().as_secs_f64(),
        },
    );
    check_feasibility(problem.enforce(), problem.contact().friction, &result.feasibility)?;
    if problem.enforce().zmp_outside {
        let mut found = Vec::new();
        for foot in [Stance::Left, Stance::Right] {
            let margin = result.feasibility.feet.of(foot).cop_min_margin;
            if margin < 0.0 {
                found.push(Violation::FootCopOutside { foot: foot.name(), by: -margin });
            }
        }
        if !found.is_empty() {
            return Err(GaitError::Infeasible(found));
        }
    }
    Ok((result, unknowns))
}

/// The split and the two-feet dynamics of double-support phase `p`.
fn double_support_sampler(
    problem: &WalkProblem,
    phase: &crate::walking::EvaluatedPhase,
    def: &crate::walking::phases::WalkPhaseDef,
    p: usize,
    trailing_is_rooted: bool,
    share: LoadShare,
) -> Result<DoubleSupportSampler, SamplingError> {
    let contact = problem.contact();
    let rooted = def.planned.stance;
    let other = rooted.other();
    let other_pose = def.other_sole();
    let (trailing, trailing_pose, leading_pose) = if trailing_is_rooted {
        (rooted, GroundPose::default(), other_pose)
    } else {
        (other, other_pose, GroundPose::default())
    };
    let feet =
        crate::double_support::DoubleSupport::from_contact(contact, trailing, trailing_pose, leading_pose);
    let splitter = crate::double_support::WrenchSplitter::new(&feet)
        .map_err(|source| SamplingError::Split { step: p, t: 0.0, source })?;
    let model = phase.step.model.model();
    let other_sole = &model.frames()[phase.step.model.task().swing_sole()].name;
    let two_feet = crate::double_support::TwoFeetDynamics::new(model, other_sole)
        .map_err(|source| SamplingError::TwoFeet { step: p, source: std::sync::Arc::new(source) })?;
    let rooted_polygon = stance_polygon(&contact.sole_polygon, rooted);
    let other_polygon = stance_polygon(&contact.sole_polygon, other);
    let mut corners = rooted_polygon.clone();
    corners.extend(other_polygon.iter().map(|&v| other_pose.to_world(v)));
    let hull = crate::polygon::convex_hull(&corners, crate::polygon::HullTolerance::EXACT);
    Ok(DoubleSupportSampler { splitter, trailing_is_rooted, share, two_feet, hull, other_polygon })
}

/// Where the soles stand during a walk: both at the start (step 0), then each footstep's
/// landing (step k + 1), with their polygons in the world.
fn walk_footprints(problem: &WalkProblem) -> Vec<Footprint> {
    let polygon = |foot: Stance, sole: GroundPose| {
        stance_polygon(&problem.contact().sole_polygon, foot).iter().map(|&p| sole.to_world(p)).collect()
    };
    let start = problem.footsteps().start();
    let mut prints: Vec<Footprint> = [Stance::Left, Stance::Right]
        .into_iter()
        .zip(start)
        .map(|(foot, sole)| Footprint { step: 0, stance: foot, sole, polygon: polygon(foot, sole) })
        .collect();
    for (k, f) in problem.footsteps().steps().iter().enumerate() {
        prints.push(Footprint {
            step: k + 1,
            stance: f.foot,
            sole: f.pose,
            polygon: polygon(f.foot, f.pose),
        });
    }
    prints
}
