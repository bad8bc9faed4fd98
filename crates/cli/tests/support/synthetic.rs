//! A synthetic [`GaitResult`] for testing the writers without the solver: ROMEO walking
//! straight ahead, first on its right foot, with the joint motion of a simple hand-made gait
//! (pelvis at constant height and upright, swaying over the stance foot; the swing sole
//! flat, on a cycloid with a 5 cm lift; arms swinging against the legs). Everything the
//! robot does is real kinematics and dynamics of the URDF (forward kinematics for the body
//! positions, CoM and base pose, RNEA for the torques and ground forces), so the stick
//! figure and the plots look like a walking robot. The ZMP columns are made up (the desired
//! ZMP near the sole origin, the "computed" one a millimetre off it) and the ground moments
//! are set to match them; the periodic report is fake.
//!
//! [`standing_walk`] is a walk from standing to standing made of the same steps: the robot
//! stands still in double support, walks, with a double support of finite duration between
//! the steps (the pose held, the load passing linearly from one foot to the other: each
//! foot's CoP at its sole origin, so the ZMP moves on the line between them), and stands
//! still at the end. Its per-foot wrenches sum to the total; its walk report is fake.

use egait_gait::problem::{Phase, ReducedModel, SearchMethod};
use egait_gait::{
    CoMState, Feasibility, FeetFeasibility, FootFeasibility, FootWrenches, Footprint, GaitResult, GroundPose,
    ImpactCheck, JointSide, PeriodicReport, PhaseSupport, Pose, RobotSetup, Sample, Side, Stance, Support,
    WalkPhase, WalkReport, WalkingRobot, Wrench,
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

/// What one step's sampling needs: the model rooted at its stance sole and its frames.
struct StepKit<'a> {
    model: &'a Model,
    data: Data,
    frames: Vec<usize>,
    base: usize,
    swing_frame: usize,
}

impl<'a> StepKit<'a> {
    fn new(r: &'a Romeo, body_names: &[String], stance: Stance) -> StepKit<'a> {
        let model = if stance == Stance::Right { &r.right } else { &r.left };
        let data = Data::new(model);
        let frames: Vec<usize> = body_names.iter().map(|b| model.frame_id(b).unwrap()).collect();
        let base = model.frame_id(&body_names[0]).unwrap();
        let swing_frame = model.frame_id(if stance == Stance::Right { "l_sole" } else { "r_sole" }).unwrap();
        StepKit { model, data, frames, base, swing_frame }
    }
}

/// The robot at phase `s` of a step on `stance` standing at `sole`: moving through the
/// step of `duration` seconds, or (`None`) held still in that pose.
struct Posed {
    q: Vec<f64>,
    dq: Vec<f64>,
    ddq: Vec<f64>,
    tau: Vec<f64>,
    /// The ground wrench on the stance sole (Sigma0), RNEA's: force, and moment about z.
    force: [f64; 3],
    moment_z: f64,
    /// CoM in Sigma0 and in the world, CoM velocity in Sigma0.
    com_local: [f64; 2],
    com: [f64; 3],
    com_velocity: [f64; 2],
    body_positions: Vec<[f64; 3]>,
    base_position: [f64; 3],
    base_quaternion: [f64; 4],
    /// The other sole: in the world, and in Sigma0 (x, y, yaw).
    swing_sole: Pose,
    swing_local: [f64; 3],
}

fn pose(
    r: &Romeo,
    kit: &mut StepKit,
    stance: Stance,
    sole: GroundPose,
    s: f64,
    duration: Option<f64>,
) -> Posed {
    let h = 1e-4;
    let model = kit.model;
    let data = &mut kit.data;
    let nj = model.nq();
    let q = stance_q(r, stance, s);
    let (dq, ddq, qp, qm) = match duration {
        Some(duration) => {
            let (qp, qm) = (stance_q(r, stance, s + h / duration), stance_q(r, stance, s - h / duration));
            let dq: Vec<f64> = (0..nj).map(|j| (qp[j] - qm[j]) / (2.0 * h)).collect();
            let ddq: Vec<f64> = (0..nj).map(|j| (qp[j] - 2.0 * q[j] + qm[j]) / (h * h)).collect();
            (dq, ddq, Some(qp), Some(qm))
        }
        None => (vec![0.0; nj], vec![0.0; nj], None, None),
    };
    let tau = rnea(model, data, &q, &dq, &ddq).to_vec();
    let ground = data.root_wrench;
    // The CoM velocity by central differences of the synthetic motion.
    let com_velocity = match (qp, qm) {
        (Some(qp), Some(qm)) => {
            let (com_p, com_m) = (center_of_mass(model, data, &qp), center_of_mass(model, data, &qm));
            [(com_p.x() - com_m.x()) / (2.0 * h), (com_p.y() - com_m.y()) / (2.0 * h)]
        }
        _ => [0.0, 0.0],
    };
    forward_kinematics(model, data, &q);
    let com = center_of_mass(model, data, &q);
    let to_world = |p: egait_rbd::Vec3| {
        let [x, y] = sole.to_world([p.x(), p.y()]);
        [x, y, p.z()]
    };
    let body_positions = kit.frames.iter().map(|&f| to_world(frame_pose(model, data, f).trans)).collect();
    let base_pose = frame_pose(model, data, kit.base);
    let base_rot = from_rpy(0.0, 0.0, sole.yaw) * base_pose.rot;
    let swing_pose = frame_pose(model, data, kit.swing_frame);
    let swing_rot = from_rpy(0.0, 0.0, sole.yaw) * swing_pose.rot;
    let m = &swing_pose.rot.0;
    Posed {
        q,
        dq,
        ddq,
        tau,
        force: [ground.linear.x(), ground.linear.y(), ground.linear.z()],
        moment_z: ground.angular.z(),
        com_local: [com.x(), com.y()],
        com: to_world(com),
        com_velocity,
        body_positions,
        base_position: to_world(base_pose.trans),
        base_quaternion: to_quaternion(&base_rot),
        swing_sole: Pose { position: to_world(swing_pose.trans), quaternion: to_quaternion(&swing_rot) },
        swing_local: [swing_pose.trans.x(), swing_pose.trans.y(), m[1][0].atan2(m[0][0])],
    }
}

/// Where step `k` stands: its stance foot and sole.
fn step_sole(k: usize) -> (Stance, GroundPose) {
    let even = k.is_multiple_of(2);
    let stance = if even { Stance::Right } else { Stance::Left };
    (stance, GroundPose { x: k as f64 * STEP, y: if even { 0.0 } else { WIDTH }, yaw: 0.0 })
}

/// A single-support sample of step `k` at phase `s`, with the made-up ZMP of the module.
fn single_support_sample(r: &Romeo, kit: &mut StepKit, k: usize, s: f64, t: f64, duration: f64) -> Sample {
    let (stance, sole) = step_sole(k);
    let side = if stance == Stance::Right { 1.0 } else { -1.0 };
    let p = pose(r, kit, stance, sole, s, Some(duration));
    // Desired ZMP: a little forward drift over the sole origin; "computed": 1 mm off.
    let zmp_local = [0.01 * (s - 0.5), 0.0];
    let err = [1e-3 * (7.0 * s).sin(), side * 5e-4 * (5.0 * s).cos()];
    let zmp_desired = sole.to_world(zmp_local);
    let zmp = sole.to_world([zmp_local[0] + err[0], zmp_local[1] + err[1]]);
    let fz = p.force[2];
    let (zx, zy) = (zmp_local[0] + err[0], zmp_local[1] + err[1]);
    let wrench = Wrench { force: p.force, moment: [zy * fz, -zx * fz, p.moment_z] };
    Sample {
        t,
        step: k,
        stance,
        support: Support::Single,
        sole,
        base_position: p.base_position,
        base_quaternion: p.base_quaternion,
        com: p.com,
        com_state: CoMState { position: p.com_local, velocity: p.com_velocity },
        swing_sole: p.swing_sole,
        zmp,
        zmp_desired,
        wrench,
        foot_wrenches: FootWrenches::single(stance, wrench),
        q: p.q,
        dq: p.dq,
        ddq: p.ddq,
        tau: p.tau,
        body_positions: p.body_positions,
    }
}

/// A double-support sample: the pose of step `k` at phase `s` held still, Sigma0 on step
/// `k`'s stance sole, which carries the fraction `load` of the weight (the other foot the
/// rest). Each foot's CoP is at its sole origin; the total is their sum at Sigma0's origin.
fn double_support_sample(r: &Romeo, kit: &mut StepKit, k: usize, s: f64, t: f64, load: f64) -> Sample {
    let (stance, sole) = step_sole(k);
    let p = pose(r, kit, stance, sole, s, None);
    let [rx, ry, yaw] = p.swing_local;
    let f = p.force;
    let other = f.map(|c| (1.0 - load) * c);
    // The other foot's force in its own sole axes (rotated by minus its heading in Sigma0).
    let (sy, cy) = yaw.sin_cos();
    let other_local = [cy * other[0] + sy * other[1], -sy * other[0] + cy * other[1], other[2]];
    let own = Wrench { force: f.map(|c| load * c), moment: [0.0, 0.0, load * p.moment_z] };
    let theirs = Wrench { force: other_local, moment: [0.0, 0.0, (1.0 - load) * p.moment_z] };
    // r x f of the other foot's force at its origin (rx, ry, 0), plus both moments about z.
    let moment = [ry * other[2], -rx * other[2], rx * other[1] - ry * other[0] + p.moment_z];
    let wrench = Wrench { force: f, moment };
    let zmp_local = [-moment[1] / f[2], moment[0] / f[2]];
    let zmp = sole.to_world(zmp_local);
    let foot_wrenches = match stance {
        Stance::Left => FootWrenches { left: own, right: theirs },
        Stance::Right => FootWrenches { left: theirs, right: own },
    };
    Sample {
        t,
        step: k,
        stance,
        support: Support::Double,
        sole,
        base_position: p.base_position,
        base_quaternion: p.base_quaternion,
        com: p.com,
        com_state: CoMState { position: p.com_local, velocity: [0.0, 0.0] },
        swing_sole: p.swing_sole,
        zmp,
        zmp_desired: zmp,
        wrench,
        foot_wrenches,
        q: p.q,
        dq: p.dq,
        ddq: p.ddq,
        tau: p.tau,
        body_positions: p.body_positions,
    }
}

/// The joint and body sides, as the solver reports them.
fn sides(r: &Romeo) -> Sides {
    Sides {
        joints: r.joint_sides.clone(),
        bodies: (0..r.canonical.n_bodies())
            .map(|b| match r.canonical.body_q_indices()[b] {
                usize::MAX => Side::Left,
                j => r.joint_sides[j].side,
            })
            .collect(),
    }
}

/// `steps` steps of `duration` seconds, sampled every `dt` (rounded to divide the step),
/// both ends of every step included.
pub fn walk(steps: usize, duration: f64, dt: f64) -> GaitResult {
    let r = Romeo::load();
    let n = (duration / dt).round().max(1.0) as usize;
    let body_names = r.canonical.body_names().to_vec();
    let mut samples = Vec::with_capacity(steps * (n + 1));
    let mut footprints = Vec::new();
    for k in 0..steps {
        let (stance, sole) = step_sole(k);
        let polygon = sole_polygon(stance).iter().map(|&p| sole.to_world(p)).collect();
        footprints.push(Footprint { step: k, stance, sole, polygon });
        let mut kit = StepKit::new(&r, &body_names, stance);
        for i in 0..=n {
            let s = i as f64 / n as f64;
            let t = k as f64 * duration + duration * s;
            samples.push(single_support_sample(&r, &mut kit, k, s, t, duration));
        }
    }
    let joint_names: Vec<String> = r.canonical.joints().iter().map(|j| j.name.clone()).collect();
    let sides = sides(&r);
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

/// Duration of the double support at either end of [`standing_walk`], standing [s].
pub const STANDING: f64 = 0.3;
/// Duration of each double support between its steps [s].
pub const DOUBLE_SUPPORT: f64 = 0.2;
/// Duration of each of its steps (single support) [s].
pub const SINGLE_SUPPORT: f64 = 0.5;

/// A walk from standing to standing: standing ([`STANDING`] s, the load passing from both
/// feet to the first stance), `steps` steps of [`SINGLE_SUPPORT`] s with a double support of
/// [`DOUBLE_SUPPORT`] s between them (the load passing from the old stance to the new), and
/// standing at the end (from the last stance back to both feet). Sampled every `dt`
/// (rounded to divide each phase), both ends of every phase included. Each sample's step is
/// the step whose stance sole Sigma0 is rooted at: a double support belongs to the step
/// after it, the final one to the last step.
pub fn standing_walk(steps: usize, dt: f64) -> GaitResult {
    assert!(steps >= 1);
    let r = Romeo::load();
    let body_names = r.canonical.body_names().to_vec();
    let mut samples = Vec::new();
    let mut footprints = Vec::new();
    let mut phases = Vec::new();
    // Where the feet stand: the left one starts a step behind the right (step 0's pose).
    let (mut left, mut right) = (GroundPose { x: -STEP, y: WIDTH, yaw: 0.0 }, step_sole(0).1);
    let mut t = 0.0;
    let mut phase = |samples: &mut Vec<Sample>,
                     phases: &mut Vec<WalkPhase>,
                     support,
                     duration: f64,
                     left: GroundPose,
                     right: GroundPose,
                     sample: &mut dyn FnMut(f64, f64) -> Sample| {
        let n = (duration / dt).round().max(1.0) as usize;
        for i in 0..=n {
            let u = i as f64 / n as f64;
            samples.push(sample(u, t + duration * u));
        }
        phases.push(WalkPhase { support, t0: t, t1: t + duration, left_sole: left, right_sole: right });
        t += duration;
    };
    for k in 0..steps {
        let (stance, sole) = step_sole(k);
        let polygon = sole_polygon(stance).iter().map(|&p| sole.to_world(p)).collect();
        footprints.push(Footprint { step: k, stance, sole, polygon });
        let mut kit = StepKit::new(&r, &body_names, stance);
        // The double support before step k: standing at the start (half the weight on each
        // foot, passing to the stance), else the load passing from the old stance (lifting
        // with none) to the new one (landed with none).
        let (duration, start_load) = if k == 0 { (STANDING, 0.5) } else { (DOUBLE_SUPPORT, 0.0) };
        phase(&mut samples, &mut phases, PhaseSupport::Double, duration, left, right, &mut |u, t| {
            double_support_sample(&r, &mut kit, k, 0.0, t, start_load + (1.0 - start_load) * u)
        });
        let (l, rr) = (left, right);
        phase(&mut samples, &mut phases, PhaseSupport::Single(stance), SINGLE_SUPPORT, l, rr, &mut |u, t| {
            single_support_sample(&r, &mut kit, k, u, t, SINGLE_SUPPORT)
        });
        // The swing foot lands where step k + 1 stands.
        let landing = step_sole(k + 1).1;
        match stance {
            Stance::Right => left = landing,
            Stance::Left => right = landing,
        }
        if k + 1 == steps {
            // Standing at the end: from the last stance back to half the weight on each foot.
            phase(&mut samples, &mut phases, PhaseSupport::Double, STANDING, left, right, &mut |u, t| {
                double_support_sample(&r, &mut kit, k, 1.0, t, 1.0 - 0.5 * u)
            });
        }
    }
    let joint_names: Vec<String> = r.canonical.joints().iter().map(|j| j.name.clone()).collect();
    let sides = sides(&r);
    let mut feasibility = feasibility(&r.canonical, &samples, 0);
    feasibility.feet = feet_feasibility(&samples);
    let at_rest = |s: &Sample| CoMState { position: [s.com[0], s.com[1]], velocity: [0.0, 0.0] };
    let (first, last) = (at_rest(&samples[0]), at_rest(samples.last().unwrap()));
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
        periodic: None,
        walk: Some(WalkReport {
            converged: true,
            phases,
            start_state: first,
            end_state: last,
            rest_residual: 2.5e-13,
            residual: 4.1e-12,
            iterations: 5,
            residual_history: vec![3.0e-2, 1.1e-3, 2.0e-6, 7.7e-10, 4.1e-12],
            continuation: Vec::new(),
            zmp_max_shift: 0.0042,
        }),
        lip_end_state: None,
        samples,
        footprints,
        feasibility,
        steps,
        solve_seconds: 0.37,
    }
}

/// The margin of the sole polygon the feet figures are measured against [m].
pub const SOLE_MARGIN: f64 = 0.005;

/// Each foot's figures over the samples it is on the ground: its CoP's least distance
/// inside its (rectangular) sole polygon less [`SOLE_MARGIN`] where it carries load, its
/// least normal force, its largest friction ratio where it carries load.
fn feet_feasibility(samples: &[Sample]) -> FeetFeasibility {
    let mut feet = FeetFeasibility::default();
    for s in samples {
        for foot in [Stance::Left, Stance::Right] {
            if s.support == Support::Single && s.stance != foot {
                continue;
            }
            let w = match foot {
                Stance::Left => s.foot_wrenches.left,
                Stance::Right => s.foot_wrenches.right,
            };
            let f: &mut FootFeasibility = feet.of_mut(foot);
            f.samples += 1;
            let fz = w.normal();
            f.fz_min = f.fz_min.min(fz);
            if fz > 1e-9 {
                let cop = [-w.moment[1] / fz, w.moment[0] / fz];
                let poly = sole_polygon(foot);
                let (x0, x1) = (
                    poly.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min),
                    poly.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max),
                );
                let (y0, y1) = (
                    poly.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min),
                    poly.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max),
                );
                let inside = (cop[0] - x0).min(x1 - cop[0]).min(cop[1] - y0).min(y1 - cop[1]);
                f.cop_min_margin = f.cop_min_margin.min(inside - SOLE_MARGIN);
                f.friction_ratio_max = f.friction_ratio_max.max(w.tangential() / fz);
            }
        }
    }
    feet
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
