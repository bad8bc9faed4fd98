//! The periodic gait placed in the world and sampled: N steps, each computed on the model
//! rooted at its own stance sole, sampled at a uniform period with both ends of every step,
//! with the complete model's ZMP, torques and contact figures.

use crate::feasibility::FeasibilityAccumulator;
use crate::result::{CoMState, FootWrenches, Footprint, GroundPose, Pose, Sample, Stance, Support, Wrench};
use crate::robot::{BodyPoint, WalkingRobot};
use crate::shooting::{EvaluatedStep, Infeasible};
use egait_essential::lip::{LipParameters, lip_closed_form};
use egait_essential::{EssentialData, EssentialError, essential_rhs, joint_accelerations_from_theta};
use egait_rbd::spatial::rotation::{from_rpy, to_quaternion, to_rpy};
use egait_rbd::{Data, FrameId, Mat3, Se3, Vec3, forward_kinematics, frame_pose, rnea, subtree_moments, zmp};
use rayon::prelude::*;

/// How the CoM motion of each sampled state is obtained.
#[derive(Clone, Copy, Debug)]
pub enum CoMSource {
    /// The essential model's accelerations (the ZMP lands on the desired point).
    Essential,
    /// The 3D LIP's closed form (periodic start state, ZMP at the stance origin, height z0).
    Lip {
        /// LIP start state, in the step's Sigma0.
        start: [f64; 4],
        /// The pendulum (height, gravity).
        lip: LipParameters,
    },
}

/// Why sampling failed.
#[derive(Debug, Clone, thiserror::Error)]
pub enum SamplingError {
    /// The essential model could not be evaluated at a sample (IK out of reach...).
    #[error("step {step}, t = {t:.4} s: {source}")]
    Sample {
        /// Output step.
        step: usize,
        /// Time in the step.
        t: f64,
        /// Why.
        source: EssentialError,
    },
    /// The URDF root link (the base pose of the samples) is not a frame of the stance model.
    #[error("step {step}: the URDF root link `{link}` is not a frame of the stance model")]
    NoRootFrame {
        /// Output step.
        step: usize,
        /// The root link's name.
        link: String,
    },
    /// The complete model's ZMP does not exist (the foot is not pressed on the ground).
    #[error("step {step}, t = {t:.4} s: {source}")]
    NoContact {
        /// Output step.
        step: usize,
        /// Time in the step.
        t: f64,
        /// Why.
        source: egait_rbd::ZmpError,
    },
    /// The total ground wrench of a double support cannot be split between the feet.
    #[error("phase {step}, t = {t:.4} s: {source}")]
    Split {
        /// Output phase.
        step: usize,
        /// Time in the phase.
        t: f64,
        /// Why.
        source: crate::double_support::SplitError,
    },
    /// The other foot of a double support cannot be loaded in the model.
    #[error("phase {step}: {source}")]
    TwoFeet {
        /// Output phase.
        step: usize,
        /// Why.
        source: std::sync::Arc<crate::double_support::TwoFeetError>,
    },
    /// Re-evaluating a step failed.
    #[error(transparent)]
    Step(#[from] Infeasible),
}

/// The sampled steps.
pub struct SampledSteps {
    /// Every sample.
    pub samples: Vec<Sample>,
    /// Stance footprints.
    pub footprints: Vec<Footprint>,
    /// Feasibility accumulator (the caller adds impacts, then finishes it).
    pub feasibility: FeasibilityAccumulator,
}

/// The sole polygon of `stance` in its Sigma0 (the problem gives the left one; the right one
/// is its mirror image, reordered to stay counter-clockwise).
#[must_use]
pub fn stance_polygon(left: &[[f64; 2]], stance: Stance) -> Vec<[f64; 2]> {
    match stance {
        Stance::Left => left.to_vec(),
        Stance::Right => left.iter().rev().map(|&[x, y]| [x, -y]).collect(),
    }
}

/// What [`sample_steps`] samples, and how.
#[derive(Clone, Copy)]
pub struct StepSampling<'a> {
    /// The evaluated steps of one cycle: output step `i` is `steps[i % steps.len()]`.
    pub steps: &'a [EvaluatedStep],
    /// How many steps to sample.
    pub output_steps: usize,
    /// Sampling period \[s\] (both ends of every step are sampled too).
    pub sample_period: f64,
    /// The left sole polygon in its Sigma0 (the right one is its mirror image).
    pub sole_polygon: &'a [[f64; 2]],
    /// How the CoM motion of each cycle step is obtained (one per step of `steps`).
    pub sources: &'a [CoMSource],
    /// The URDF root link, whose pose is the samples' base pose.
    pub root_link: &'a str,
}

/// Samples `sampling.output_steps` steps, each evaluated on its real stance model and placed
/// after the previous one's landing pose.
///
/// Output step `i` repeats cycle step `i % steps.len()`, and a step's motion on its stance
/// model does not depend on where it stands: each cycle step is sampled once (the cycle's
/// steps in parallel, each from its own warm start, so the numbers are those of sampling
/// them one after the other), then placed in the world, and its figures added, once per
/// output step, in order.
pub fn sample_steps(
    robot: &WalkingRobot,
    sampling: &StepSampling,
    mut feasibility: FeasibilityAccumulator,
) -> Result<SampledSteps, SamplingError> {
    let cycle: Vec<StepOnModel> = (0..sampling.output_steps.min(sampling.steps.len()))
        .map(|k| {
            let step = &sampling.steps[k];
            let stance = robot.stance(step_stance(robot, step)).stance;
            StepOnModel {
                index: k,
                step,
                source: &sampling.sources[k],
                stance,
                polygon: stance_polygon(sampling.sole_polygon, stance),
                canonical_bodies: &robot.stance(stance).canonical_bodies,
            }
        })
        .collect();
    // Collected in order, then the first error (the earliest output step's) is returned.
    let sampled: Vec<Result<Vec<ModelSample>, SamplingError>> =
        cycle.par_iter().map(|on| sample_on_model(on, sampling, None)).collect();
    let sampled = sampled.into_iter().collect::<Result<Vec<_>, _>>()?;
    let mut samples =
        Vec::with_capacity((0..sampling.output_steps).map(|i| sampled[i % cycle.len()].len()).sum());
    let mut footprints = Vec::with_capacity(sampling.output_steps);
    let mut sole = GroundPose::default();
    let mut t_start = 0.0;
    for index in 0..sampling.output_steps {
        let k = index % cycle.len();
        let (on, step_samples) = (&cycle[k], &sampled[k]);
        footprints.push(Footprint {
            step: index,
            stance: on.stance,
            sole,
            polygon: on.polygon.iter().map(|&p| sole.to_world(p)).collect(),
        });
        let placement = Placement::new(index, sole, t_start);
        for sample in step_samples {
            add_feasibility(on, sample, None, &mut feasibility);
            samples.push(placement.place(on, sample));
        }
        let last = step_samples.last().expect("a step has both ends sampled");
        sole = landing(sole, &last.swing);
        t_start += on.step.duration;
    }
    Ok(SampledSteps { samples, footprints, feasibility })
}

/// Where the swing sole lands, in the world, from its pose at the end of the step (in the
/// step's Sigma0) and the stance sole `sole`: the next step's stance sole.
fn landing(sole: GroundPose, swing: &Se3) -> GroundPose {
    let yaw = to_rpy(&swing.rot).z();
    sole.compose(&GroundPose { x: swing.trans.x(), y: swing.trans.y(), yaw })
}

/// How the trailing foot's share of the vertical load goes over a double support, as a
/// function of the phase's fraction `s` in [0, 1], along the smooth step `3 s^2 - 2 s^3`
/// (no jump at either end).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadShare {
    /// At the start.
    pub from: f64,
    /// At the end.
    pub to: f64,
}

impl LoadShare {
    /// The share at fraction `s`.
    #[must_use]
    pub fn at(&self, s: f64) -> f64 {
        let s = s.clamp(0.0, 1.0);
        let h = s * s * (3.0 - 2.0 * s);
        (self.from + (self.to - self.from) * h).clamp(0.0, 1.0)
    }
}

/// What sampling a double support needs: the split of the total wrench, the two-feet
/// inverse dynamics, the support hull (Sigma0) and the other foot's polygon (its own frame).
pub struct DoubleSupportSampler {
    /// The split, set up for the two soles (reference frame: the phase's Sigma0).
    pub splitter: crate::double_support::WrenchSplitter,
    /// Whether the trailing foot (the one whose share goes from `share.from`) is the rooted
    /// one.
    pub trailing_is_rooted: bool,
    /// The trailing foot's share.
    pub share: LoadShare,
    /// Torques with the other foot loaded.
    pub two_feet: crate::double_support::TwoFeetDynamics,
    /// The convex hull of both sole polygons in Sigma0.
    pub hull: Vec<[f64; 2]>,
    /// The other foot's sole polygon in its own frame.
    pub other_polygon: Vec<[f64; 2]>,
}

/// One phase of a walk to sample: its evaluated step, where it stands, and, for a double
/// support, how its wrench is split.
pub struct WalkPhaseSampling<'a> {
    /// The phase's number (the samples' `step`).
    pub index: usize,
    /// The evaluated phase.
    pub step: &'a EvaluatedStep,
    /// The rooted sole.
    pub stance: Stance,
    /// Its pose in the world.
    pub sole: GroundPose,
    /// Start time in the walk \[s\].
    pub t_start: f64,
    /// For a double support.
    pub double: Option<DoubleSupportSampler>,
}

/// Samples one phase of a walk into `samples` (both ends included), its figures added to
/// `feasibility`: [`sample_walk_phase_on_model`], then [`add_walk_phase`].
pub fn sample_walk_phase(
    robot: &WalkingRobot,
    phase: &mut WalkPhaseSampling,
    sampling: &StepSampling,
    feasibility: &mut FeasibilityAccumulator,
    samples: &mut Vec<Sample>,
) -> Result<(), SamplingError> {
    let sampled = sample_walk_phase_on_model(robot, phase, sampling)?;
    add_walk_phase(robot, phase, &sampled, sampling, feasibility, samples);
    Ok(())
}

/// A walk phase sampled on its stance model, not yet placed in the world.
pub struct SampledPhase {
    samples: Vec<ModelSample>,
}

/// Samples one phase of a walk on its stance model (both ends included), in time order: it
/// depends on no other phase, so phases can be sampled in parallel.
pub fn sample_walk_phase_on_model(
    robot: &WalkingRobot,
    phase: &mut WalkPhaseSampling,
    sampling: &StepSampling,
) -> Result<SampledPhase, SamplingError> {
    let on = phase_on_model(robot, phase, sampling);
    Ok(SampledPhase { samples: sample_on_model(&on, sampling, phase.double.as_mut())? })
}

/// Adds the samples of a phase (placed where it stands) to `samples`, and their figures to
/// `feasibility`.
pub fn add_walk_phase(
    robot: &WalkingRobot,
    phase: &WalkPhaseSampling,
    sampled: &SampledPhase,
    sampling: &StepSampling,
    feasibility: &mut FeasibilityAccumulator,
    samples: &mut Vec<Sample>,
) {
    let on = phase_on_model(robot, phase, sampling);
    let placement = Placement::new(phase.index, phase.sole, phase.t_start);
    samples.reserve(sampled.samples.len());
    for sample in &sampled.samples {
        add_feasibility(&on, sample, phase.double.as_ref(), feasibility);
        samples.push(placement.place(&on, sample));
    }
}

fn phase_on_model<'a>(
    robot: &'a WalkingRobot,
    phase: &WalkPhaseSampling<'a>,
    sampling: &StepSampling,
) -> StepOnModel<'a> {
    StepOnModel {
        index: phase.index,
        step: phase.step,
        source: &CoMSource::Essential,
        stance: phase.stance,
        polygon: stance_polygon(sampling.sole_polygon, phase.stance),
        canonical_bodies: &robot.stance(phase.stance).canonical_bodies,
    }
}

/// A step (or a walk's phase) on its stance model, before it is placed in the world.
struct StepOnModel<'a> {
    /// The first output step (or the phase) it is: the one its errors name.
    index: usize,
    /// The evaluated step.
    step: &'a EvaluatedStep,
    /// Its CoM motion.
    source: &'a CoMSource,
    stance: Stance,
    /// The stance sole polygon in the step's Sigma0.
    polygon: Vec<[f64; 2]>,
    /// The canonical body order in this step's model.
    canonical_bodies: &'a [BodyPoint],
}

/// Where one output step stands in the world.
struct Placement {
    /// Output step.
    index: usize,
    /// The stance sole on the ground.
    sole: GroundPose,
    /// Its yaw as a rotation.
    world_rot: Mat3,
    /// Time of its start in the walk \[s\].
    t_start: f64,
}

/// One sample of the complete model in its step's Sigma0 (poses, wrenches and ZMP there).
struct ModelSample {
    /// Time in the step \[s\].
    t: f64,
    com_state: CoMState,
    /// The complete model's ZMP.
    zmp: [f64; 2],
    zmp_desired: [f64; 2],
    /// The total ground wrench, about the origin of Sigma0.
    wrench: Wrench,
    /// In double support: the rooted foot's and the other foot's share.
    feet: Option<(Wrench, Wrench)>,
    com: Vec3,
    base: Se3,
    swing: Se3,
    q: Vec<f64>,
    dq: Vec<f64>,
    ddq: Vec<f64>,
    tau: Vec<f64>,
    /// The canonical bodies' positions.
    bodies: Vec<Vec3>,
}

/// Every sample of one step on its stance model, both ends included, in time order (each
/// inverse kinematics warm-started from the previous sample's).
fn sample_on_model(
    on: &StepOnModel,
    sampling: &StepSampling,
    mut double: Option<&mut DoubleSupportSampler>,
) -> Result<Vec<ModelSample>, SamplingError> {
    let step = on.step;
    let model = &step.model;
    let rbd_model = model.model();
    let root_link = sampling.root_link;
    let root_frame = rbd_model
        .frame_id(root_link)
        .map_err(|_| SamplingError::NoRootFrame { step: on.index, link: root_link.to_owned() })?;
    let frames = SampledFrames { root: root_frame, swing: model.task().swing_sole() };
    let duration = step.duration;
    let m = (duration / sampling.sample_period).round().max(1.0) as usize;
    let mut data = model.data(&step.segment_warm_starts[0]);
    let mut rbd = Data::new(rbd_model);
    let mut samples = Vec::with_capacity(m + 1);
    for s in 0..=m {
        let t = if s == m { duration } else { s as f64 * sampling.sample_period };
        let com_state = step_motion_at(on, &mut data, t)?;
        let motion = Motion { data: &data, com_state, t };
        samples.push(complete_model_sample(on, &motion, &mut rbd, frames, double.as_deref_mut())?);
    }
    Ok(samples)
}

/// The step's motion at one instant: the joint motion (in the essential model's data) and
/// the CoM state it was computed at.
struct Motion<'a> {
    data: &'a EssentialData,
    com_state: CoMState,
    /// Time in the step \[s\].
    t: f64,
}

/// The frames every sample reads the pose of.
#[derive(Clone, Copy)]
struct SampledFrames {
    /// The URDF root link (the base pose).
    root: FrameId,
    /// The swing sole (its height, and the landing pose).
    swing: FrameId,
}

/// The joint motion `q, qd, qdd` of the step at time `t` into `data`: the essential model's,
/// or its joint motion with the LIP's CoM accelerations. Returns the CoM state it is at.
fn step_motion_at(on: &StepOnModel, data: &mut EssentialData, t: f64) -> Result<CoMState, SamplingError> {
    let step = on.step;
    let state = step.state_at(t);
    let (state, lip_acc) = match on.source {
        CoMSource::Essential => (state, None),
        CoMSource::Lip { start, lip } => {
            let s = lip_closed_form(lip, start, [0.0, 0.0], t);
            (s.state, Some(s.acceleration))
        }
    };
    essential_rhs(&step.model, data, &step.plan.external, t, &state)
        .map_err(|source| SamplingError::Sample { step: on.index, t, source })?;
    if let Some(acc) = lip_acc {
        // Replay the LIP's own accelerations on the complete model.
        let EssentialData { qdd, j_theta_dot_theta_dot, j_theta, .. } = data;
        let com_columns = j_theta.iter().map(Vec::as_slice).zip(acc);
        joint_accelerations_from_theta(qdd, j_theta_dot_theta_dot, com_columns);
    }
    Ok(CoMState::from_array(state))
}

/// The complete model at `motion`, in the step's Sigma0: torques, ground wrench (split
/// between the feet in double support) and ZMP, CoM, base, swing sole and body positions.
fn complete_model_sample(
    on: &StepOnModel,
    motion: &Motion,
    rbd: &mut Data,
    frames: SampledFrames,
    double: Option<&mut DoubleSupportSampler>,
) -> Result<ModelSample, SamplingError> {
    let Motion { data, com_state, t } = *motion;
    let rbd_model = on.step.model.model();
    let duration = on.step.duration;
    let mut tau = rnea(rbd_model, rbd, &data.q, &data.qd, &data.qdd).to_vec();
    let w = rbd.root_wrench;
    let wrench = Wrench {
        force: [w.linear.x(), w.linear.y(), w.linear.z()],
        moment: [w.angular.x(), w.angular.y(), w.angular.z()],
    };
    let zmp = zmp(&w).map_err(|source| SamplingError::NoContact { step: on.index, t, source })?;
    // In double support the total is split between the feet, and the torques are those with
    // the other foot carrying its share.
    let feet = match double {
        None => None,
        Some(d) => {
            let split = d
                .splitter
                .split(&wrench, d.share.at(t / duration))
                .map_err(|source| SamplingError::Split { step: on.index, t, source })?;
            let (rooted, other) = if d.trailing_is_rooted {
                (split.trailing, split.leading)
            } else {
                (split.leading, split.trailing)
            };
            tau.copy_from_slice(d.two_feet.torques(rbd_model, rbd, &data.q, &data.qd, &data.qdd, &other));
            Some((rooted, other))
        }
    };
    forward_kinematics(rbd_model, rbd, &data.q);
    let com = subtree_moments(rbd_model, rbd);
    let bodies = on
        .canonical_bodies
        .iter()
        .map(|point| match *point {
            BodyPoint::Body(b) => rbd.o_m_i[b].trans,
            BodyPoint::Frame(f) => frame_pose(rbd_model, rbd, f).trans,
        })
        .collect();
    Ok(ModelSample {
        t,
        com_state,
        zmp,
        zmp_desired: data.zmp_desired,
        wrench,
        feet,
        com,
        base: frame_pose(rbd_model, rbd, frames.root),
        swing: frame_pose(rbd_model, rbd, frames.swing),
        q: data.q.clone(),
        dq: data.qd.clone(),
        ddq: data.qdd.clone(),
        tau,
        bodies,
    })
}

/// Adds one sample's figures to `feasibility`: the ZMP in the stance polygon (in double
/// support, in the hull of both soles), the contact, the joints, and each foot on the ground.
fn add_feasibility(
    on: &StepOnModel,
    sample: &ModelSample,
    double: Option<&DoubleSupportSampler>,
    feasibility: &mut FeasibilityAccumulator,
) {
    let (zmp, wrench) = (sample.zmp, &sample.wrench);
    let (q, tau) = (&sample.q, &sample.tau);
    match (&sample.feet, double) {
        (Some((rooted, other)), Some(d)) => {
            feasibility.add(zmp, sample.zmp_desired, &d.hull, &wrench.to_array(), q, tau, None);
            feasibility.add_foot(on.stance, &on.polygon, rooted);
            feasibility.add_foot(on.stance.other(), &d.other_polygon, other);
        }
        _ => {
            let duration = on.step.duration;
            let interior = sample.t > 0.1 * duration && sample.t < 0.9 * duration;
            let swing_height = interior.then_some(sample.swing.trans.z());
            feasibility.add(zmp, sample.zmp_desired, &on.polygon, &wrench.to_array(), q, tau, swing_height);
            feasibility.add_foot(on.stance, &on.polygon, wrench);
        }
    }
}

impl Placement {
    fn new(index: usize, sole: GroundPose, t_start: f64) -> Placement {
        Placement { index, sole, world_rot: from_rpy(0.0, 0.0, sole.yaw), t_start }
    }

    /// `sample` of step `on` placed in the world.
    fn place(&self, on: &StepOnModel, sample: &ModelSample) -> Sample {
        let sole = self.sole;
        let to_world = |v: Vec3| {
            let [x, y] = sole.to_world([v.x(), v.y()]);
            [x, y, v.z()]
        };
        let (support, foot_wrenches) = match sample.feet {
            None => (Support::Single, FootWrenches::single(on.stance, sample.wrench)),
            Some((rooted, other)) => {
                let mut both = FootWrenches::single(on.stance, rooted);
                match on.stance.other() {
                    Stance::Left => both.left = other,
                    Stance::Right => both.right = other,
                }
                (Support::Double, both)
            }
        };
        let base_rot: Mat3 = self.world_rot * sample.base.rot;
        let swing_rot: Mat3 = self.world_rot * sample.swing.rot;
        Sample {
            t: self.t_start + sample.t,
            step: self.index,
            stance: on.stance,
            support,
            sole,
            base_position: to_world(sample.base.trans),
            base_quaternion: to_quaternion(&base_rot),
            com: to_world(sample.com),
            com_state: sample.com_state,
            swing_sole: Pose {
                position: to_world(sample.swing.trans),
                quaternion: to_quaternion(&swing_rot),
            },
            zmp: sole.to_world(sample.zmp),
            zmp_desired: sole.to_world(sample.zmp_desired),
            wrench: sample.wrench,
            foot_wrenches,
            q: sample.q.clone(),
            dq: sample.dq.clone(),
            ddq: sample.ddq.clone(),
            tau: sample.tau.clone(),
            body_positions: sample.bodies.iter().map(|&v| to_world(v)).collect(),
        }
    }
}

/// Which stance an evaluated step stands on.
fn step_stance(robot: &WalkingRobot, step: &EvaluatedStep) -> Stance {
    let root = step.model.model().root_frame();
    let name = &step.model.model().frames()[root].name;
    if *name == robot.sole_names[0] { Stance::Left } else { Stance::Right }
}
