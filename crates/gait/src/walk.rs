//! The periodic gait placed in the world and sampled: N steps, each computed on the model
//! rooted at its own stance sole, sampled at a uniform period with both ends of every step,
//! with the complete model's ZMP, torques and contact figures.

use crate::cycle::{EvaluatedStep, Infeasible};
use crate::feasibility::FeasibilityAccumulator;
use crate::result::{Footprint, GroundPose, Sample, Stance};
use crate::robot::WalkingRobot;
use egait_essential::lip::{LipParameters, lip_closed_form};
use egait_essential::{EssentialError, essential_rhs};
use egait_rbd::spatial::rotation::{from_rpy, to_quaternion, to_rpy};
use egait_rbd::{Data, Mat3, forward_kinematics, frame_pose, rnea, subtree_moments, zmp};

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
pub enum WalkError {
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
    /// Re-evaluating a step failed.
    #[error(transparent)]
    Step(#[from] Infeasible),
}

/// The sampled walk.
pub struct Walk {
    /// Every sample.
    pub samples: Vec<Sample>,
    /// Stance footprints.
    pub footprints: Vec<Footprint>,
    /// Feasibility accumulator (the caller adds impacts, then finishes it).
    pub feasibility: FeasibilityAccumulator,
}

/// The sole polygon of `stance` in its Sigma0 (the spec gives the left one; the right one is
/// its mirror image, reordered to stay counter-clockwise).
pub fn stance_polygon(left: &[(f64, f64)], stance: Stance) -> Vec<[f64; 2]> {
    match stance {
        Stance::Left => left.iter().map(|&(x, y)| [x, y]).collect(),
        Stance::Right => left.iter().rev().map(|&(x, y)| [x, -y]).collect(),
    }
}

/// Samples `n_steps` steps; step `i` is `cycle_steps[i % len]` (each evaluated on its real
/// stance model), placed after the previous one's landing pose.
#[allow(clippy::too_many_arguments)]
pub fn sample_walk(
    robot: &WalkingRobot,
    cycle_steps: &[EvaluatedStep],
    n_steps: usize,
    dt: f64,
    sole_polygon: &[(f64, f64)],
    com_source: &[CoMSource],
    mut feasibility: FeasibilityAccumulator,
    root_link: &str,
) -> Result<Walk, WalkError> {
    let mut samples = Vec::new();
    let mut footprints = Vec::new();
    let mut sole = GroundPose::default();
    let mut t_global = 0.0;
    for i in 0..n_steps {
        let k = i % cycle_steps.len();
        let step = &cycle_steps[k];
        let stance_model = robot.stance(step_stance(robot, step));
        let stance = stance_model.stance;
        let model = &step.model;
        let rbd_model = model.model();
        let polygon = stance_polygon(sole_polygon, stance);
        footprints.push(Footprint {
            step: i,
            stance,
            sole,
            polygon: polygon.iter().map(|&p| sole.to_world(p)).collect(),
        });
        let root_frame = rbd_model.frame_id(root_link).map_err(|_| WalkError::Sample {
            step: i,
            t: 0.0,
            source: EssentialError::Setup(format!("no frame {root_link}")),
        })?;
        let swing_frame = model.task().swing_sole();
        let duration = step.duration;
        let m = (duration / dt).round().max(1.0) as usize;
        let mut data = model.data(&step.warm[0]);
        let mut rbd = Data::new(rbd_model);
        let world_rot = from_rpy(0.0, 0.0, sole.yaw);
        let mut landing = sole;
        for s in 0..=m {
            let t = if s == m { duration } else { s as f64 * dt };
            let state = step.state_at(t);
            let (state, lip_acc) = match &com_source[k] {
                CoMSource::Essential => (state, None),
                CoMSource::Lip { start, lip } => {
                    let s = lip_closed_form(lip, start, [0.0, 0.0], t);
                    (s.state, Some(s.acceleration))
                }
            };
            essential_rhs(model, &mut data, &step.plan.external, t, &state)
                .map_err(|source| WalkError::Sample { step: i, t, source })?;
            if let Some(acc) = lip_acc {
                // Replay the LIP's own accelerations on the complete model.
                data.qdd.copy_from_slice(&data.j_theta_dot_theta_dot);
                for (c, a) in acc.iter().enumerate() {
                    for (v, j) in data.qdd.iter_mut().zip(&data.j_theta[c]) {
                        *v += j * a;
                    }
                }
            }
            let tau = rnea(rbd_model, &mut rbd, &data.q, &data.qd, &data.qdd).to_vec();
            let w = rbd.root_wrench;
            let wrench =
                [w.linear.x(), w.linear.y(), w.linear.z(), w.angular.x(), w.angular.y(), w.angular.z()];
            let p = zmp(&w).map_err(|source| WalkError::NoContact { step: i, t, source })?;
            forward_kinematics(rbd_model, &mut rbd, &data.q);
            let com = subtree_moments(rbd_model, &mut rbd);
            let base = frame_pose(rbd_model, &rbd, root_frame);
            let swing = frame_pose(rbd_model, &rbd, swing_frame);
            let interior = t > 0.1 * duration && t < 0.9 * duration;
            feasibility.add(
                p,
                data.zmp_desired,
                &polygon,
                &wrench,
                &data.q,
                &tau,
                interior.then_some(swing.trans.z()),
            );
            if s == m {
                let yaw = to_rpy(&swing.rot).z();
                landing = sole.compose(&GroundPose { x: swing.trans.x(), y: swing.trans.y(), yaw });
            }
            let to_world = |v: egait_rbd::Vec3| {
                let [x, y] = sole.to_world([v.x(), v.y()]);
                [x, y, v.z()]
            };
            let base_rot: Mat3 = world_rot * base.rot;
            samples.push(Sample {
                t: t_global + t,
                step: i,
                stance,
                sole,
                base_position: to_world(base.trans),
                base_quaternion: to_quaternion(&base_rot),
                com: to_world(com),
                zmp: sole.to_world(p),
                zmp_desired: sole.to_world(data.zmp_desired),
                wrench,
                q: data.q.clone(),
                dq: data.qd.clone(),
                ddq: data.qdd.clone(),
                tau,
                body_positions: rbd.o_m_i.iter().map(|x| to_world(x.trans)).collect(),
            });
        }
        t_global += duration;
        sole = landing;
    }
    Ok(Walk { samples, footprints, feasibility })
}

/// Which stance an evaluated step stands on.
fn step_stance(robot: &WalkingRobot, step: &EvaluatedStep) -> Stance {
    let root = step.model.model().root_frame();
    let name = &step.model.model().frames()[root].name;
    if *name == robot.sole_names[0] { Stance::Left } else { Stance::Right }
}
