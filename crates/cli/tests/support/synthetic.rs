//! A synthetic [`GaitResult`] for testing the writers without the solver: ROMEO walking
//! straight ahead, first on its right foot, with the joint motion of a simple hand-made gait
//! (pelvis at constant height and upright, swaying over the stance foot; the swing sole
//! flat, on a cycloid with a 5 cm lift; arms swinging against the legs). Everything the
//! robot does is real kinematics and dynamics of the URDF (forward kinematics for the body
//! positions, CoM and base pose, RNEA for the torques and ground forces), so the stick
//! figure and the plots look like a walking robot. The ZMP columns are made up (the desired
//! ZMP near the sole origin, the "computed" one a millimetre off it) and the ground moments
//! are set to match them; the periodic report is fake.

use egait_gait::problem::{Phase, ReducedModel, SearchMethod};
use egait_gait::{
    CoMState, Feasibility, FeetFeasibility, FootWrenches, Footprint, GaitResult, GroundPose, ImpactCheck,
    JointSide, PeriodicReport, Pose, RobotSetup, Sample, Side, Stance, Support, WalkingRobot, Wrench,
};
use egait_rbd::spatial::rotation::{from_rpy, to_quaternion};
use egait_rbd::{Data, Model, Rooting, center_of_mass, forward_kinematics, frame_pose, rnea};

/// Step length [m].
const STEP: f64 = 0.2;
/// Lateral distance between the soles [m].
const WIDTH: f64 = 0.192;
/// Lateral sway of the pelvis toward the stance foot [m].
const SWAY: f64 = 0.04;
/// Height of the pelvis (`body` link) above the ground [m].
const PELVIS_Z: f64 = 0.80;
/// Lift of the swing sole [m].
const LIFT: f64 = 0.05;

struct Romeo {
    canonical: Model,
    right: Model,
    left: Model,
    mirror: Vec<(usize, f64)>,
    index: std::collections::HashMap<String, usize>,
    joint_sides: Vec<JointSide>,
}

/// The sides of the joints and bodies, as the solver reports them.
struct Sides {
    joints: Vec<JointSide>,
    bodies: Vec<Side>,
}

impl Romeo {
    fn load() -> Romeo {
        let robot = egait_test_support::romeo();
        let root = robot.links[robot.root_link].name.clone();
        let canonical = Model::new(robot, &Rooting::fixed(&root)).unwrap();
        let right = Model::new(robot, &Rooting::fixed("r_sole")).unwrap();
        let left = Model::new(robot, &Rooting::fixed("l_sole")).unwrap();
        let names: Vec<String> = canonical.joints().iter().map(|j| j.name.clone()).collect();
        let index: std::collections::HashMap<String, usize> =
            names.iter().enumerate().map(|(i, n)| (n.clone(), i)).collect();
        // The mirror E and the joint sides, as the solver derives them.
        let walking = WalkingRobot::new(robot, &RobotSetup::romeo()).expect("ROMEO walks");
        let mirror = walking.mirror.twin.iter().copied().zip(walking.mirror.sign.iter().copied()).collect();
        let joint_sides = walking.joint_sides().to_vec();
        Romeo { canonical, right, left, mirror, index, joint_sides }
    }

    fn set(&self, q: &mut [f64], name: &str, v: f64) {
        q[self.index[name]] = v;
    }
}

/// The legs' hip-to-ankle IK (ROMEO's axes meet at the hip and at the ankle): joint values
/// `[hip roll, hip pitch, knee, ankle pitch, ankle roll]` that put the ankle at `d` from
/// the hip, pelvis upright, sole flat.
fn leg_ik(d: [f64; 3]) -> [f64; 5] {
    let (l1, l2) = (0.32, 0.29);
    let roll = d[1].atan2(-d[2]);
    let (u, w) = (d[0], (d[1] * d[1] + d[2] * d[2]).sqrt());
    let dd = u * u + w * w;
    let knee = ((dd - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).clamp(-1.0, 1.0).acos();
    let hip = (-u).atan2(w) - (l2 * knee.sin()).atan2(l1 + l2 * knee.cos());
    [roll, hip, knee, -(hip + knee), -roll]
}

/// The joint vector at phase `s` (0 to 1) of a step on the right foot, in its Sigma0.
fn right_stance_q(r: &Romeo, s: f64) -> Vec<f64> {
    use std::f64::consts::PI;
    let mut q = vec![0.0; r.canonical.nq()];
    let pelvis = [-STEP / 2.0 + STEP * s, WIDTH / 2.0 - SWAY * (PI * s).sin(), PELVIS_Z];
    let ankle_z = 0.0684;
    let hip_z = pelvis[2] - 0.20004;
    // Stance (right) leg: ankle over the sole origin.
    let d = [0.0 - pelvis[0], 0.0 - (pelvis[1] - 0.096), ankle_z - hip_z];
    let [hr, hp, k, ap, ar] = leg_ik(d);
    for (n, v) in
        [("RHipRoll", hr), ("RHipPitch", hp), ("RKneePitch", k), ("RAnklePitch", ap), ("RAnkleRoll", ar)]
    {
        r.set(&mut q, n, v);
    }
    // Swing (left) leg: sole from (-S, D) to (S, D) on a cycloid, lifted.
    let xf = -STEP + 2.0 * STEP * (s - (2.0 * PI * s).sin() / (2.0 * PI));
    let zf = LIFT * (1.0 - (2.0 * PI * s).cos()) / 2.0;
    let d = [xf - pelvis[0], WIDTH - (pelvis[1] + 0.096), zf + ankle_z - hip_z];
    let [hr, hp, k, ap, ar] = leg_ik(d);
    for (n, v) in
        [("LHipRoll", hr), ("LHipPitch", hp), ("LKneePitch", k), ("LAnklePitch", ap), ("LAnkleRoll", ar)]
    {
        r.set(&mut q, n, v);
    }
    // Arms down, elbows bent, swinging against the legs.
    let forward = -(PI * s).cos();
    r.set(&mut q, "RShoulderPitch", 1.75 - 0.3 * forward);
    r.set(&mut q, "LShoulderPitch", 1.75 + 0.3 * forward);
    r.set(&mut q, "LElbowRoll", -0.5);
    r.set(&mut q, "RElbowRoll", 0.5);
    r.set(&mut q, "LShoulderYaw", 0.2);
    r.set(&mut q, "RShoulderYaw", -0.2);
    q
}

fn stance_q(r: &Romeo, stance: Stance, s: f64) -> Vec<f64> {
    let q = right_stance_q(r, s);
    match stance {
        Stance::Right => q,
        Stance::Left => {
            let mut m = vec![0.0; q.len()];
            for (j, &(twin, sign)) in r.mirror.iter().enumerate() {
                m[twin] = sign * q[j];
            }
            m
        }
    }
}

/// ROMEO's sole polygon in the left sole frame (the spec's default), counter-clockwise.
fn sole_polygon(stance: Stance) -> Vec<[f64; 2]> {
    let left = [[-0.04, -0.0337], [0.13, -0.0337], [0.13, 0.0337], [-0.04, 0.0337]];
    match stance {
        Stance::Left => left.to_vec(),
        // Mirror image, reversed to stay counter-clockwise.
        Stance::Right => left.iter().rev().map(|p| [p[0], -p[1]]).collect(),
    }
}

/// `steps` steps of `duration` seconds, sampled every `dt` (rounded to divide the step),
/// both ends of every step included.
pub fn walk(steps: usize, duration: f64, dt: f64) -> GaitResult {
    let r = Romeo::load();
    let n = (duration / dt).round().max(1.0) as usize;
    let body_names = r.canonical.body_names().to_vec();
    let nj = r.canonical.nq();
    let mut samples = Vec::with_capacity(steps * (n + 1));
    let mut footprints = Vec::new();
    let h = 1e-4;
    for k in 0..steps {
        let stance = if k % 2 == 0 { Stance::Right } else { Stance::Left };
        let sole = GroundPose { x: k as f64 * STEP, y: if k % 2 == 0 { 0.0 } else { WIDTH }, yaw: 0.0 };
        let side = if stance == Stance::Right { 1.0 } else { -1.0 };
        let polygon = sole_polygon(stance).iter().map(|&p| sole.to_world(p)).collect();
        footprints.push(Footprint { step: k, stance, sole, polygon });
        let model = if stance == Stance::Right { &r.right } else { &r.left };
        let mut data = Data::new(model);
        let frames: Vec<usize> = body_names.iter().map(|b| model.frame_id(b).unwrap()).collect();
        let base = model.frame_id(&body_names[0]).unwrap();
        let swing_frame = model.frame_id(if stance == Stance::Right { "l_sole" } else { "r_sole" }).unwrap();
        for i in 0..=n {
            let s = i as f64 / n as f64;
            let t = k as f64 * duration + duration * s;
            let q = stance_q(&r, stance, s);
            let (qp, qm) = (stance_q(&r, stance, s + h / duration), stance_q(&r, stance, s - h / duration));
            let dq: Vec<f64> = (0..nj).map(|j| (qp[j] - qm[j]) / (2.0 * h)).collect();
            let ddq: Vec<f64> = (0..nj).map(|j| (qp[j] - 2.0 * q[j] + qm[j]) / (h * h)).collect();
            let tau = rnea(model, &mut data, &q, &dq, &ddq).to_vec();
            let ground = data.root_wrench;
            // The CoM velocity by central differences of the synthetic motion.
            let (com_p, com_m) =
                (center_of_mass(model, &mut data, &qp), center_of_mass(model, &mut data, &qm));
            let com_velocity = [(com_p.x() - com_m.x()) / (2.0 * h), (com_p.y() - com_m.y()) / (2.0 * h)];
            forward_kinematics(model, &mut data, &q);
            let com = center_of_mass(model, &mut data, &q);
            let to_world = |p: egait_rbd::Vec3| {
                let [x, y] = sole.to_world([p.x(), p.y()]);
                [x, y, p.z()]
            };
            let body_positions =
                frames.iter().map(|&f| to_world(frame_pose(model, &data, f).trans)).collect();
            let base_pose = frame_pose(model, &data, base);
            let base_rot = from_rpy(0.0, 0.0, sole.yaw) * base_pose.rot;
            let swing_pose = frame_pose(model, &data, swing_frame);
            let swing_rot = from_rpy(0.0, 0.0, sole.yaw) * swing_pose.rot;
            // Desired ZMP: a little forward drift over the sole origin; "computed": 1 mm off.
            let zmp_local = [0.01 * (s - 0.5), 0.0];
            let err = [1e-3 * (7.0 * s).sin(), side * 5e-4 * (5.0 * s).cos()];
            let zmp_desired = sole.to_world(zmp_local);
            let zmp = sole.to_world([zmp_local[0] + err[0], zmp_local[1] + err[1]]);
            let fz = ground.linear.z();
            let (zx, zy) = (zmp_local[0] + err[0], zmp_local[1] + err[1]);
            let wrench = Wrench {
                force: [ground.linear.x(), ground.linear.y(), fz],
                moment: [zy * fz, -zx * fz, ground.angular.z()],
            };
            samples.push(Sample {
                t,
                step: k,
                stance,
                support: Support::Single,
                sole,
                base_position: to_world(base_pose.trans),
                base_quaternion: to_quaternion(&base_rot),
                com: to_world(com),
                com_state: CoMState { position: [com.x(), com.y()], velocity: com_velocity },
                swing_sole: Pose {
                    position: to_world(swing_pose.trans),
                    quaternion: to_quaternion(&swing_rot),
                },
                zmp,
                zmp_desired,
                wrench,
                foot_wrenches: FootWrenches::single(stance, wrench),
                q,
                dq,
                ddq,
                tau,
                body_positions,
            });
        }
    }
    let joint_names: Vec<String> = r.canonical.joints().iter().map(|j| j.name.clone()).collect();
    let sides = Sides {
        joints: r.joint_sides.clone(),
        bodies: (0..r.canonical.n_bodies())
            .map(|b| match r.canonical.body_q_indices()[b] {
                usize::MAX => Side::Left,
                j => r.joint_sides[j].side,
            })
            .collect(),
    };
    let feasibility = feasibility(&r.canonical, &samples, steps);
    let first = &samples[0];
    let last = &samples[n.min(samples.len() - 1)];
    GaitResult {
        robot: r.canonical.name().to_owned(),
        joint_names,
        body_names,
        body_parents: r.canonical.parents().to_vec(),
        mass: r.canonical.total_mass(),
        joint_sides: sides.joints,
        body_sides: sides.bodies,
        model: ReducedModel::Essential,
        phase: Phase::Time,
        periodic: Some(PeriodicReport {
            converged: true,
            residual: 3.2e-12,
            iterations: 4,
            residual_history: vec![2.1e-2, 3.5e-5, 8.8e-9, 3.2e-12],
            start_state: first.com_state,
            end_state: last.com_state,
            method: SearchMethod::Mirror,
            continuation: Vec::new(),
        }),
        walk: None,
        lip_end_state: Some(CoMState::from_array([0.15, 0.075, 0.777764, 0.218303])),
        samples,
        footprints,
        feasibility,
        steps,
        solve_seconds: 0.42,
    }
}

fn feasibility(model: &Model, samples: &[Sample], steps: usize) -> Feasibility {
    let nj = model.nq();
    let mut zmp_max_error: f64 = 0.0;
    let mut fz_min = f64::INFINITY;
    let mut friction_ratio_max: f64 = 0.0;
    let mut torque = vec![0.0f64; nj];
    let mut excursion = vec![0.0f64; nj];
    for s in samples {
        let e = ((s.zmp[0] - s.zmp_desired[0]).powi(2) + (s.zmp[1] - s.zmp_desired[1]).powi(2)).sqrt();
        zmp_max_error = zmp_max_error.max(e);
        fz_min = fz_min.min(s.wrench.normal());
        friction_ratio_max = friction_ratio_max.max(s.wrench.tangential() / s.wrench.normal());
        for j in 0..nj {
            torque[j] = torque[j].max(s.tau[j].abs());
            if let Some(l) = model.joints()[j].limits {
                let ex = if s.q[j] < l.lower {
                    s.q[j] - l.lower
                } else if s.q[j] > l.upper {
                    s.q[j] - l.upper
                } else {
                    0.0
                };
                if ex.abs() > excursion[j].abs() {
                    excursion[j] = ex;
                }
            }
        }
    }
    let names = |j: usize| model.joints()[j].name.clone();
    Feasibility {
        zmp_max_error,
        zmp_min_margin: 0.028,
        fz_min,
        friction_ratio_max,
        friction: 0.7,
        swing_min_height: 0.0012,
        torque_max_abs: (0..nj).map(|j| (names(j), torque[j])).collect(),
        torque_over_limit: (0..nj)
            .filter_map(|j| {
                model.joints()[j]
                    .limits
                    .filter(|l| torque[j] > l.effort)
                    .map(|l| (names(j), torque[j], l.effort))
            })
            .collect(),
        joint_limit_excursions: (0..nj)
            .filter(|&j| excursion[j] != 0.0)
            .map(|j| (names(j), excursion[j]))
            .collect(),
        feet: FeetFeasibility::default(),
        impacts: (1..steps)
            .map(|_| ImpactCheck { normal_impulse: 6.3, friction_ratio: 0.12, takeoff_velocity: 0.05 })
            .collect(),
    }
}
