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
use egait_rbd::{Data, FrameId, Mat3, Se3, forward_kinematics, frame_pose, rnea, subtree_moments, zmp};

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
pub fn sample_steps(
    robot: &WalkingRobot,
    sampling: &StepSampling,
    mut feasibility: FeasibilityAccumulator,
) -> Result<SampledSteps, SamplingError> {
    let mut samples = Vec::new();
    let mut footprints = Vec::new();
    let mut sole = GroundPose::default();
    let mut t_start = 0.0;
    for index in 0..sampling.output_steps {
        let k = index % sampling.steps.len();
        let step = &sampling.steps[k];
        let stance = robot.stance(step_stance(robot, step)).stance;
        let polygon = stance_polygon(sampling.sole_polygon, stance);
        footprints.push(Footprint {
            step: index,
            stance,
            sole,
            polygon: polygon.iter().map(|&p| sole.to_world(p)).collect(),
        });
        let canonical_bodies = &robot.stance(stance).canonical_bodies;
        let placed = PlacedStep {
            index,
            step,
            source: &sampling.sources[k],
            stance,
            sole,
            polygon,
            t_start,
            canonical_bodies,
        };
        sole = sample_step(&placed, sampling, &mut feasibility, &mut samples)?;
        t_start += step.duration;
    }
    Ok(SampledSteps { samples, footprints, feasibility })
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
/// `feasibility`.
pub fn sample_walk_phase(
    robot: &WalkingRobot,
    phase: &mut WalkPhaseSampling,
    sampling: &StepSampling,
    feasibility: &mut FeasibilityAccumulator,
    samples: &mut Vec<Sample>,
) -> Result<(), SamplingError> {
    let polygon = stance_polygon(sampling.sole_polygon, phase.stance);
    let canonical_bodies = &robot.stance(phase.stance).canonical_bodies;
    let placed = PlacedStep {
        index: phase.index,
        step: phase.step,
        source: &CoMSource::Essential,
        stance: phase.stance,
        sole: phase.sole,
        polygon,
        t_start: phase.t_start,
        canonical_bodies,
    };
    let step = placed.step;
    let model = &step.model;
    let rbd_model = model.model();
    let root_frame = rbd_model.frame_id(sampling.root_link).map_err(|_| SamplingError::NoRootFrame {
        step: placed.index,
        link: sampling.root_link.to_owned(),
    })?;
    let frames = SampledFrames { root: root_frame, swing: model.task().swing_sole() };
    let m = (step.duration / sampling.sample_period).round().max(1.0) as usize;
    let mut data = model.data(&step.segment_warm_starts[0]);
    let mut rbd = Data::new(rbd_model);
    let world_rot = from_rpy(0.0, 0.0, placed.sole.yaw);
    for s in 0..=m {
        let t = if s == m { step.duration } else { s as f64 * sampling.sample_period };
        let com_state = step_motion_at(&placed, &mut data, t)?;
        let motion = Motion { data: &data, com_state, t };
        let (sample, _) = complete_model_sample(
            &placed,
            &motion,
            &mut rbd,
            frames,
            &world_rot,
            feasibility,
            phase.double.as_mut(),
        )?;
        samples.push(sample);
    }
    Ok(())
}

/// One output step where it stands in the world.
struct PlacedStep<'a> {
    /// Output step.
    index: usize,
    /// The cycle step it repeats.
    step: &'a EvaluatedStep,
    /// Its CoM motion.
    source: &'a CoMSource,
    stance: Stance,
    /// The stance sole on the ground.
    sole: GroundPose,
    /// The stance sole polygon in the step's Sigma0.
    polygon: Vec<[f64; 2]>,
    /// Time of its start in the walk \[s\].
    t_start: f64,
    /// The canonical body order in this step's model.
    canonical_bodies: &'a [BodyPoint],
}

/// Samples one step into `samples` (feasibility figures added); returns where the swing sole
/// lands, the next step's stance sole.
fn sample_step(
    placed: &PlacedStep,
    sampling: &StepSampling,
    feasibility: &mut FeasibilityAccumulator,
    samples: &mut Vec<Sample>,
) -> Result<GroundPose, SamplingError> {
    let step = placed.step;
    let model = &step.model;
    let rbd_model = model.model();
    let root_link = sampling.root_link;
    let root_frame = rbd_model
        .frame_id(root_link)
        .map_err(|_| SamplingError::NoRootFrame { step: placed.index, link: root_link.to_owned() })?;
    let frames = SampledFrames { root: root_frame, swing: model.task().swing_sole() };
    let duration = step.duration;
    let m = (duration / sampling.sample_period).round().max(1.0) as usize;
    let mut data = model.data(&step.segment_warm_starts[0]);
    let mut rbd = Data::new(rbd_model);
    let world_rot = from_rpy(0.0, 0.0, placed.sole.yaw);
    let mut landing = placed.sole;
    for s in 0..=m {
        let t = if s == m { duration } else { s as f64 * sampling.sample_period };
        let com_state = step_motion_at(placed, &mut data, t)?;
        let motion = Motion { data: &data, com_state, t };
        let (sample, swing) =
            complete_model_sample(placed, &motion, &mut rbd, frames, &world_rot, feasibility, None)?;
        if s == m {
            let yaw = to_rpy(&swing.rot).z();
            landing = placed.sole.compose(&GroundPose { x: swing.trans.x(), y: swing.trans.y(), yaw });
        }
        samples.push(sample);
    }
    Ok(landing)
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
fn step_motion_at(placed: &PlacedStep, data: &mut EssentialData, t: f64) -> Result<CoMState, SamplingError> {
    let step = placed.step;
    let state = step.state_at(t);
    let (state, lip_acc) = match placed.source {
        CoMSource::Essential => (state, None),
        CoMSource::Lip { start, lip } => {
            let s = lip_closed_form(lip, start, [0.0, 0.0], t);
            (s.state, Some(s.acceleration))
        }
    };
    essential_rhs(&step.model, data, &step.plan.external, t, &state)
        .map_err(|source| SamplingError::Sample { step: placed.index, t, source })?;
    if let Some(acc) = lip_acc {
        // Replay the LIP's own accelerations on the complete model.
        let EssentialData { qdd, j_theta_dot_theta_dot, j_theta, .. } = data;
        let com_columns = j_theta.iter().map(Vec::as_slice).zip(acc);
        joint_accelerations_from_theta(qdd, j_theta_dot_theta_dot, com_columns);
    }
    Ok(CoMState::from_array(state))
}

/// The complete model at `motion`: torques, ground wrench and ZMP, CoM, base, swing sole
/// and body positions in the world; its figures added to `feasibility`. Returns the sample and the swing sole's pose in the step's Sigma0.
fn complete_model_sample(
    placed: &PlacedStep,
    motion: &Motion,
    rbd: &mut Data,
    frames: SampledFrames,
    world_rot: &Mat3,
    feasibility: &mut FeasibilityAccumulator,
    double: Option<&mut DoubleSupportSampler>,
) -> Result<(Sample, Se3), SamplingError> {
    let Motion { data, com_state, t } = *motion;
    let rbd_model = placed.step.model.model();
    let (sole, duration) = (placed.sole, placed.step.duration);
    let mut tau = rnea(rbd_model, rbd, &data.q, &data.qd, &data.qdd).to_vec();
    let w = rbd.root_wrench;
    let wrench = Wrench {
        force: [w.linear.x(), w.linear.y(), w.linear.z()],
        moment: [w.angular.x(), w.angular.y(), w.angular.z()],
    };
    let p = zmp(&w).map_err(|source| SamplingError::NoContact { step: placed.index, t, source })?;
    // In double support the total is split between the feet, and the torques are those with
    // the other foot carrying its share.
    let feet = match double {
        None => None,
        Some(d) => {
            let split = d
                .splitter
                .split(&wrench, d.share.at(t / duration))
                .map_err(|source| SamplingError::Split { step: placed.index, t, source })?;
            let (rooted, other) = if d.trailing_is_rooted {
                (split.trailing, split.leading)
            } else {
                (split.leading, split.trailing)
            };
            tau.copy_from_slice(d.two_feet.torques(rbd_model, rbd, &data.q, &data.qd, &data.qdd, &other));
            Some((rooted, other, &d.hull, &d.other_polygon))
        }
    };
    forward_kinematics(rbd_model, rbd, &data.q);
    let com = subtree_moments(rbd_model, rbd);
    let base = frame_pose(rbd_model, rbd, frames.root);
    let swing = frame_pose(rbd_model, rbd, frames.swing);
    let interior = t > 0.1 * duration && t < 0.9 * duration;
    let (support, foot_wrenches) = match &feet {
        None => {
            feasibility.add(
                p,
                data.zmp_desired,
                &placed.polygon,
                &wrench.to_array(),
                &data.q,
                &tau,
                interior.then_some(swing.trans.z()),
            );
            feasibility.add_foot(placed.stance, &placed.polygon, &wrench);
            (Support::Single, FootWrenches::single(placed.stance, wrench))
        }
        Some((rooted, other, hull, other_polygon)) => {
            feasibility.add(p, data.zmp_desired, hull, &wrench.to_array(), &data.q, &tau, None);
            feasibility.add_foot(placed.stance, &placed.polygon, rooted);
            feasibility.add_foot(placed.stance.other(), other_polygon, other);
            let mut both = FootWrenches::single(placed.stance, *rooted);
            match placed.stance.other() {
                Stance::Left => both.left = *other,
                Stance::Right => both.right = *other,
            }
            (Support::Double, both)
        }
    };
    let to_world = |v: egait_rbd::Vec3| {
        let [x, y] = sole.to_world([v.x(), v.y()]);
        [x, y, v.z()]
    };
    let base_rot: Mat3 = *world_rot * base.rot;
    let swing_rot: Mat3 = *world_rot * swing.rot;
    let sample = Sample {
        t: placed.t_start + t,
        step: placed.index,
        stance: placed.stance,
        support,
        sole,
        base_position: to_world(base.trans),
        base_quaternion: to_quaternion(&base_rot),
        com: to_world(com),
        com_state,
        swing_sole: Pose { position: to_world(swing.trans), quaternion: to_quaternion(&swing_rot) },
        zmp: sole.to_world(p),
        zmp_desired: sole.to_world(data.zmp_desired),
        wrench,
        foot_wrenches,
        q: data.q.clone(),
        dq: data.qd.clone(),
        ddq: data.qdd.clone(),
        tau,
        body_positions: placed
            .canonical_bodies
            .iter()
            .map(|point| match *point {
                BodyPoint::Body(b) => to_world(rbd.o_m_i[b].trans),
                BodyPoint::Frame(f) => to_world(frame_pose(rbd_model, rbd, f).trans),
            })
            .collect(),
    };
    Ok((sample, swing))
}

/// Which stance an evaluated step stands on.
fn step_stance(robot: &WalkingRobot, step: &EvaluatedStep) -> Stance {
    let root = step.model.model().root_frame();
    let name = &step.model.model().frames()[root].name;
    if *name == robot.sole_names[0] { Stance::Left } else { Stance::Right }
}
