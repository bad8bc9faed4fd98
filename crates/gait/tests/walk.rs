//! Walks from standing to standing (issue 11; DESIGN, "Walks"), each checked against truth
//! computed here and not by the walk's own code: an independent Newton-Euler pass on models
//! rooted at the soles built in this file from the URDF, the footstep plan itself (where every
//! sole stands in every phase), and the 3D LIP's equation on a robot whose essential model is
//! the LIP.
//!
//! Run with `cargo test -p egait-gait --release --test walk` (about 6 s on one core).

mod common;

use common::*;
use egait_gait::footsteps::{Footstep, FootstepPlan, StepLimits};
use egait_gait::problem::{JointTarget, Step, WalkProblem};
use egait_gait::robot::{RobotSetup, SoleFrame, WalkingRobot};
use egait_gait::run::generate_walk;
use egait_gait::{GaitResult, GroundPose, PhaseSupport, Sample, Stance, Support, Wrench};
use egait_rbd::urdf::UrdfRobot;
use egait_rbd::{
    Data, FrameId, Model, Rooting, Vec3, center_of_mass, com_acceleration, forward_kinematics,
    forward_kinematics_acceleration, frame_jacobian, rnea, zmp,
};
use egait_test_support::massless_legs_urdf;
use faer::Mat;
use proptest::prelude::*;
use std::sync::OnceLock;

// ---------------------------------------------------------------------------------------
// Tolerances (the issue's, not the code's)
// ---------------------------------------------------------------------------------------

/// The ZMP of the complete model on the desired path \[m\] (issue 11).
const ZMP_TOL: f64 = 1e-8;
/// Wrenches and torques, relative with a floor of 1 N / 1 N m ([`rel_err`]).
const DYNAMICS_REL_TOL: f64 = 1e-9;
/// Each foot's CoP inside its polygon \[m\]; its normal force at least -this \[N\].
const CONTACT_TOL: f64 = 1e-9;
/// Joint velocities at rest \[rad/s\], and q across a phase change \[rad\].
const REST_VELOCITY_TOL: f64 = 1e-7;
const CONTINUITY_TOL: f64 = 1e-7;

// ---------------------------------------------------------------------------------------
// The independent dynamics: the URDF rooted (fixed) at each sole, built here
// ---------------------------------------------------------------------------------------

/// A URDF rooted at each of its two soles, with the frames the checks need. Built from the
/// URDF with `egait_rbd` only, never from the walk's own models.
struct SoleRooted {
    models: [Model; 2],
    data: [Data; 2],
    /// In each model, the frame of the other sole (the foot that is not the root).
    other_sole: [FrameId; 2],
    jacobian: Mat<f64>,
}

fn slot(foot: Stance) -> usize {
    match foot {
        Stance::Left => 0,
        Stance::Right => 1,
    }
}

impl SoleRooted {
    fn new(urdf: &UrdfRobot, soles: [&str; 2]) -> SoleRooted {
        let models = soles.map(|s| Model::new(urdf, &Rooting::fixed(s)).expect("the URDF roots at its sole"));
        let data = [Data::new(&models[0]), Data::new(&models[1])];
        let other_sole = [models[0].frame_id(soles[1]).unwrap(), models[1].frame_id(soles[0]).unwrap()];
        let jacobian = Mat::zeros(6, models[0].nv());
        SoleRooted { models, data, other_sole, jacobian }
    }

    /// Newton-Euler on the model rooted at `stance` (no external wrench): the joint torques
    /// and the ground wrench on the root sole (its frame) that the motion needs.
    fn rnea(&mut self, stance: Stance, q: &[f64], dq: &[f64], ddq: &[f64]) -> (Vec<f64>, Wrench) {
        let i = slot(stance);
        let tau = rnea(&self.models[i], &mut self.data[i], q, dq, ddq).to_vec();
        let w = self.data[i].root_wrench;
        (tau, Wrench { force: w.linear.0, moment: w.angular.0 })
    }

    /// J^T w for the other sole's frame Jacobian (rows angular, linear; root-sole axes, at
    /// the other sole's origin) and a wrench `w` at that origin in root-sole axes: the joint
    /// torques that wrench on the other foot takes off the motors.
    fn other_sole_jt(&mut self, stance: Stance, q: &[f64], w: &Wrench) -> Vec<f64> {
        let i = slot(stance);
        let model = &self.models[i];
        forward_kinematics(model, &mut self.data[i], q);
        frame_jacobian(model, &self.data[i], self.other_sole[i], self.jacobian.as_mut());
        let w6 = [w.moment[0], w.moment[1], w.moment[2], w.force[0], w.force[1], w.force[2]];
        (0..model.nv()).map(|j| (0..6).map(|r| self.jacobian[(r, j)] * w6[r]).sum()).collect()
    }

    /// The CoM (root-sole frame) and, from q, dq, ddq alone, its acceleration.
    fn com_and_acceleration(&mut self, stance: Stance, q: &[f64], dq: &[f64], ddq: &[f64]) -> (Vec3, Vec3) {
        let i = slot(stance);
        let model = &self.models[i];
        let com = center_of_mass(model, &mut self.data[i], q);
        forward_kinematics_acceleration(model, &mut self.data[i], q, dq, ddq);
        (com, com_acceleration(model, &self.data[i]))
    }

    fn com(&mut self, stance: Stance, q: &[f64]) -> Vec3 {
        let i = slot(stance);
        center_of_mass(&self.models[i], &mut self.data[i], q)
    }
}

fn romeo_rooted() -> SoleRooted {
    SoleRooted::new(romeo(), ["l_sole", "r_sole"])
}

// ---------------------------------------------------------------------------------------
// What DESIGN says the phases are, from the footstep plan alone
// ---------------------------------------------------------------------------------------

/// One phase as DESIGN ("Walks", "Output files") defines it from the plan.
#[derive(Clone, Copy, Debug, PartialEq)]
struct ExpectedPhase {
    double: bool,
    /// The sole Sigma0 is rooted at: in single support the foot that stays; in a double
    /// support the stance of the next single support; in the final one the last stance.
    rooted: Stance,
    /// Where the soles stand during the phase, `[left, right]` (a swing foot: where it lifted).
    soles: [GroundPose; 2],
}

/// The phases of a walk on `plan`, with double supports of a positive duration between the
/// steps (`between`) or the instantaneous exchange (none); the double supports at both ends
/// always.
fn expected_phases(plan: &FootstepPlan, between: bool) -> Vec<ExpectedPhase> {
    let steps = plan.steps();
    let mut soles = plan.start();
    let mut phases = vec![ExpectedPhase { double: true, rooted: steps[0].foot.other(), soles }];
    for (k, step) in steps.iter().enumerate() {
        let stance = step.foot.other();
        phases.push(ExpectedPhase { double: false, rooted: stance, soles });
        soles[slot(step.foot)] = step.pose;
        let rooted = match steps.get(k + 1) {
            Some(_) if !between => continue,
            Some(next) => next.foot.other(),
            None => stance,
        };
        phases.push(ExpectedPhase { double: true, rooted, soles });
    }
    phases
}

// ---------------------------------------------------------------------------------------
// Planar geometry of the ground (written here, not taken from the library)
// ---------------------------------------------------------------------------------------

fn rotate(yaw: f64, v: [f64; 2]) -> [f64; 2] {
    let (s, c) = yaw.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

fn to_world(sole: &GroundPose, p: [f64; 2]) -> [f64; 2] {
    let r = rotate(sole.yaw, p);
    [sole.x + r[0], sole.y + r[1]]
}

fn in_frame(frame: &GroundPose, world: &GroundPose) -> GroundPose {
    let [x, y] = rotate(-frame.yaw, [world.x - frame.x, world.y - frame.y]);
    GroundPose { x, y, yaw: world.yaw - frame.yaw }
}

fn rotate3(yaw: f64, v: [f64; 3]) -> [f64; 3] {
    let [x, y] = rotate(yaw, [v[0], v[1]]);
    [x, y, v[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// A wrench at the origin of a sole at `pose` (in the reference frame), in that sole's axes,
/// moved to the reference frame's origin and axes: `F = R f`, `M = R m + p x R f`.
fn transported(pose: &GroundPose, w: &Wrench) -> Wrench {
    let force = rotate3(pose.yaw, w.force);
    let m = rotate3(pose.yaw, w.moment);
    let pxf = cross([pose.x, pose.y, 0.0], force);
    Wrench { force, moment: [m[0] + pxf[0], m[1] + pxf[1], m[2] + pxf[2]] }
}

/// The same wrench in the axes of a sole turned by `yaw` in the reference frame, still about
/// that sole's origin (what a frame Jacobian at that origin, in reference axes, takes).
fn in_reference_axes(yaw: f64, w: &Wrench) -> Wrench {
    Wrench { force: rotate3(yaw, w.force), moment: rotate3(yaw, w.moment) }
}

/// How far the CoP of `w` (at its sole origin, its axes) is outside the rectangle
/// x in [-0.04, 0.13], |y| <= 0.0337 (`Contact::default()`, ROMEO's sole; the right sole's
/// mirror image is the same rectangle), times Fz \[N m\]: the CoP constraints as the linear
/// inequalities on (Fz, Mx, My) they are, defined also at Fz = 0.
fn cop_excess_times_fz(w: &Wrench) -> f64 {
    let [mx, my, _] = w.moment;
    let fz = w.force[2];
    let (cop_x_fz, cop_y_fz) = (-my, mx);
    [cop_x_fz - 0.13 * fz, -0.04 * fz - cop_x_fz, cop_y_fz.abs() - 0.0337 * fz]
        .into_iter()
        .fold(f64::MIN, f64::max)
}

// ---------------------------------------------------------------------------------------
// The walks
// ---------------------------------------------------------------------------------------

/// The paper's Case I step (z0 = 0.65 m, T = 0.5 s, swing height 0.05 m, arms lifted) as
/// the template; its length and width are the plan's.
fn case1_template() -> Step {
    let mut step = Step::new(0.3, 0.15, 0.5, 0.65, 0.05);
    for (joint, q) in [
        ("RShoulderPitch", 1.7),
        ("RShoulderYaw", 0.2),
        ("RElbowYaw", 0.05),
        ("LShoulderPitch", 1.7),
        ("LShoulderYaw", -0.2),
        ("LElbowYaw", -0.05),
    ] {
        step = step.with_joint(joint, JointTarget::Constant(q));
    }
    step
}

fn romeo_limits(max_length: f64, first_foot: Stance) -> StepLimits {
    StepLimits { max_length, width: 0.15, max_turn: 0.3, first_foot }
}

fn romeo_walk(plan: FootstepPlan, double_support: f64) -> WalkProblem {
    WalkProblem::builder(case1_robot().clone(), plan, case1_template())
        .double_support(double_support)
        .build()
        .expect("the walk is a valid problem")
}

/// The short walk of tests 1: standing, three footsteps of 0.15 m (two steps and the closing
/// step), double supports of 0.2 s, standing; generated once for every test that reads it.
fn short_walk() -> &'static (FootstepPlan, WalkProblem, GaitResult) {
    static WALK: OnceLock<(FootstepPlan, WalkProblem, GaitResult)> = OnceLock::new();
    WALK.get_or_init(|| {
        let plan =
            FootstepPlan::straight(GroundPose::default(), 0.3, &romeo_limits(0.15, Stance::Left)).unwrap();
        assert_eq!(plan.len(), 3);
        let problem = romeo_walk(plan.clone(), 0.2);
        let started = std::time::Instant::now();
        let gait =
            generate_walk(&problem).unwrap_or_else(|e| panic!("the short walk does not converge: {e}"));
        println!(
            "short walk generated in {:.2} s: {} samples",
            started.elapsed().as_secs_f64(),
            gait.samples.len()
        );
        (plan, problem, gait)
    })
}

/// The phase a sample belongs to (its `step` is the phase index).
fn phase_of<'a>(phases: &'a [ExpectedPhase], s: &Sample) -> &'a ExpectedPhase {
    phases
        .get(s.step)
        .unwrap_or_else(|| panic!("sample at t = {} has step {} of {} phases", s.t, s.step, phases.len()))
}

// ---------------------------------------------------------------------------------------
// Shared checks
// ---------------------------------------------------------------------------------------

/// The first sample labelled otherwise than DESIGN says for `phases` (its support, the sole
/// it is rooted at, and where the plan puts that sole), if any.
fn mislabelled(phases: &[ExpectedPhase], gait: &GaitResult) -> Option<String> {
    gait.samples.iter().find_map(|s| {
        let Some(phase) = phases.get(s.step) else {
            return Some(format!("sample at t = {} is in phase {} of {}", s.t, s.step, phases.len()));
        };
        let support = if phase.double { Support::Double } else { Support::Single };
        let sole = phase.soles[slot(phase.rooted)];
        let d = (s.sole.x - sole.x).abs().max((s.sole.y - sole.y).abs()).max((s.sole.yaw - sole.yaw).abs());
        ((s.support, s.stance) != (support, phase.rooted) || d >= 1e-12).then(|| {
            format!(
                "sample at t = {} (phase {}): {:?} on {:?} at {:?}; DESIGN: {support:?} on {:?} at {sole:?}",
                s.t, s.step, s.support, s.stance, s.sole, phase.rooted
            )
        })
    })
}

/// The phase changes (each phase is sampled at both ends: two samples at the same time, maybe
/// rooted at different soles) and the largest jump of q across one. Panics on phases out of
/// order or a boundary whose two samples are not at one time.
fn q_jumps(gait: &GaitResult) -> (usize, f64) {
    let mut boundaries = 0;
    let mut worst = 0.0_f64;
    for pair in gait.samples.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        if a.step != b.step {
            boundaries += 1;
            assert_eq!(b.step, a.step + 1, "phases out of order at t = {}", a.t);
            assert!((a.t - b.t).abs() < 1e-12, "a boundary at t = {} and {}", a.t, b.t);
            worst = worst.max(abs_err(&a.q, &b.q));
        }
    }
    (boundaries, worst)
}

/// What the rest checks measured at the two ends.
struct RestErrors {
    velocity: f64,
    acceleration: f64,
    com_start: f64,
    com_end: f64,
}

/// The first and last samples at rest: dq and ddq, and the CoM (from q, by FK on our own
/// model) above the rest points (midway between the sole origins of the plan's first and
/// last standing soles).
fn rest_errors(plan: &FootstepPlan, gait: &GaitResult, rooted: &mut SoleRooted) -> RestErrors {
    let mid = |[l, r]: [GroundPose; 2]| [0.5 * (l.x + r.x), 0.5 * (l.y + r.y)];
    let com_error = |s: &Sample, target: [f64; 2], rooted: &mut SoleRooted| {
        let c = rooted.com(s.stance, &s.q);
        let w = to_world(&s.sole, [c.x(), c.y()]);
        (w[0] - target[0]).hypot(w[1] - target[1])
    };
    let (first, last) = (&gait.samples[0], gait.samples.last().unwrap());
    RestErrors {
        velocity: max_abs(&first.dq).max(max_abs(&last.dq)),
        acceleration: max_abs(&first.ddq).max(max_abs(&last.ddq)),
        com_start: com_error(first, mid(plan.start()), rooted),
        com_end: com_error(last, mid(plan.end()), rooted),
    }
}

/// The largest distance between the ZMP of our own Newton-Euler pass (rooted at each
/// sample's stance sole, on its q, dq, ddq; to the world with the sample's sole pose) and
/// the desired ZMP.
fn independent_zmp_error(gait: &GaitResult, rooted: &mut SoleRooted) -> (f64, f64) {
    let mut worst = (0.0_f64, 0.0);
    for s in &gait.samples {
        let (_, w) = rooted.rnea(s.stance, &s.q, &s.dq, &s.ddq);
        let local = zmp(&egait_rbd::Force::new(Vec3(w.moment), Vec3(w.force)))
            .unwrap_or_else(|e| panic!("t = {}: {e}", s.t));
        let p = to_world(&s.sole, local);
        let e = (p[0] - s.zmp_desired[0]).hypot(p[1] - s.zmp_desired[1]);
        if e > worst.0 {
            worst = (e, s.t);
        }
    }
    worst
}

// ---------------------------------------------------------------------------------------
// 1. A short ROMEO walk
// ---------------------------------------------------------------------------------------

/// Proves the walk starts and ends at rest as DESIGN defines it: every joint velocity zero
/// (1e-7 rad/s), every joint acceleration zero, and the CoM (our own FK of q) above the point
/// midway between the standing soles at both ends.
///
/// The acceleration bound: at a rest sample only the CoM moves in the task coordinates (a
/// double support holds the others still), and its acceleration is (g / z0) times its offset
/// from the desired ZMP, which starts and ends at the rest point. At the start the offset is
/// zero by construction; at the end it is at most the solve's tolerance on the rest
/// conditions (1e-8 m), so |xddot| <= 9.81 / 0.65 * 1e-8 = 1.5e-7 m/s^2 and the joints, whose
/// levers to the CoM are tenths of a metre, accelerate by at most ten times that: 2e-6 rad/s^2.
#[test]
fn a_short_romeo_walk_starts_and_ends_at_rest() {
    let (plan, _, gait) = short_walk();
    let walk = gait.walk.as_ref().expect("a walk has its report");
    assert!(walk.converged && walk.residual <= 1e-8, "residual {:e}", walk.residual);
    assert!(walk.rest_residual <= 1e-8, "rest residual {:e}", walk.rest_residual);
    let e = rest_errors(plan, gait, &mut romeo_rooted());
    println!(
        "rest: |dq| {:.2e}, |ddq| {:.2e}, CoM off the rest point {:.2e} / {:.2e} m",
        e.velocity, e.acceleration, e.com_start, e.com_end
    );
    assert!(e.velocity <= REST_VELOCITY_TOL, "|dq| at an end: {:e}", e.velocity);
    assert!(e.acceleration <= 2e-6, "|ddq| at an end: {:e}", e.acceleration);
    assert!(
        e.com_start <= 1e-8 && e.com_end <= 1e-8,
        "CoM off the rest points: {:e}, {:e}",
        e.com_start,
        e.com_end
    );
}

/// Proves the ZMP is exact on the complete model at every sample (issue 11: 1e-8 m): our own
/// Newton-Euler on the URDF rooted at the sample's stance sole, on its q, dq, ddq, puts the
/// ZMP (in double support: of the total wrench of both feet) on the desired point.
#[test]
fn an_independent_newton_euler_puts_the_zmp_on_the_desired_path_at_every_sample() {
    let (_, _, gait) = short_walk();
    let (worst, at) = independent_zmp_error(gait, &mut romeo_rooted());
    println!(
        "independent ZMP error {worst:.2e} m (t = {at} s), reported {:.2e} m",
        gait.feasibility.zmp_max_error
    );
    assert!(worst <= ZMP_TOL, "ZMP off the desired path by {worst:e} m at t = {at} s");
    assert!(gait.feasibility.zmp_max_error <= ZMP_TOL);
}

/// Proves each double-support sample splits the total wrench between the feet as DESIGN
/// asks: the feet's wrenches, moved from their own soles (placed where the plan puts them) to
/// the rooted sole, sum to the total that our own Newton-Euler needs (1e-9 relative); each
/// foot's CoP is inside its polygon (1e-9 m, as the linear inequalities on Fz, Mx, My), its
/// Fz >= -1e-9 N and |F_tan| <= mu Fz; in single support the foot in the air carries nothing
/// and the stance foot all of it.
#[test]
fn in_double_support_the_feet_share_the_total_wrench_within_their_contacts() {
    let (plan, problem, gait) = short_walk();
    let phases = expected_phases(plan, true);
    let mu = problem.contact().friction;
    let mut rooted = romeo_rooted();
    let (mut sum_err, mut cop_excess, mut fz_min, mut friction_excess, mut air) =
        (0.0_f64, 0.0_f64, f64::MAX, 0.0_f64, 0.0_f64);
    let mut doubles = 0;
    for s in &gait.samples {
        let phase = phase_of(&phases, s);
        let (_, total) = rooted.rnea(s.stance, &s.q, &s.dq, &s.ddq);
        let feet = [s.foot_wrenches.left, s.foot_wrenches.right];
        let root = slot(s.stance);
        if s.support == Support::Single {
            air = air.max(max_abs(&feet[1 - root].to_array()));
            sum_err = sum_err.max(rel_err(&feet[root].to_array(), &total.to_array()));
            continue;
        }
        doubles += 1;
        let other = in_frame(&phase.soles[root], &phase.soles[1 - root]);
        let moved = transported(&other, &feet[1 - root]);
        let sum: Vec<f64> = feet[root].to_array().iter().zip(moved.to_array()).map(|(a, b)| a + b).collect();
        sum_err = sum_err.max(rel_err(&sum, &total.to_array()));
        for w in feet {
            let fz = w.normal();
            fz_min = fz_min.min(fz);
            // CoP excess in metres where the foot carries load, its moments where it does not.
            cop_excess = cop_excess.max(cop_excess_times_fz(&w) / fz.max(1.0));
            friction_excess = friction_excess.max((w.tangential() - mu * fz) / fz.max(1.0));
        }
    }
    println!(
        "{doubles} double-support samples: sum {sum_err:.2e}, CoP excess {cop_excess:.2e} m, Fz min {fz_min:.2e} N, friction excess {friction_excess:.2e}, foot in the air {air:.2e}"
    );
    assert!(doubles > 1000, "{doubles} double-support samples");
    assert!(sum_err <= DYNAMICS_REL_TOL, "the feet's wrenches do not sum to the total: {sum_err:e}");
    assert!(cop_excess <= CONTACT_TOL, "a foot's CoP leaves its polygon by {cop_excess:e} m");
    assert!(fz_min >= -CONTACT_TOL, "a foot pulls the ground: Fz = {fz_min:e} N");
    assert!(friction_excess <= CONTACT_TOL, "a foot slips: |F_tan| - mu Fz = {friction_excess:e} Fz");
    assert_eq!(air, 0.0, "the foot in the air carries a wrench");
}

/// Proves the load passes continuously between the feet (DESIGN, "Walks"): the foot about to
/// lift carries nothing at lift-off (the last sample of the double support before each
/// footstep) and the foot that has just landed, without impact, starts from nothing (the first
/// sample of the double support after each footstep), to 1e-9 of the robot's weight; which
/// foot that is comes from the plan.
#[test]
fn the_load_passes_continuously_from_foot_to_foot() {
    let (plan, problem, gait) = short_walk();
    let weight = gait.mass * problem.gravity();
    let foot_wrench = |s: &Sample, foot: Stance| [s.foot_wrenches.left, s.foot_wrenches.right][slot(foot)];
    let (mut lift_off, mut landing) = (0.0_f64, 0.0_f64);
    let (mut lifts, mut landings) = (0, 0);
    for (k, step) in plan.steps().iter().enumerate() {
        // Phases: 0 the initial double support, 2k + 1 footstep k's single support, 2k + 2
        // the double support after it.
        let before: Vec<&Sample> = gait.samples.iter().filter(|s| s.step == 2 * k).collect();
        let after: Vec<&Sample> = gait.samples.iter().filter(|s| s.step == 2 * k + 2).collect();
        let last = before.last().expect("a double support before every footstep");
        let first = after.first().expect("a double support after every footstep");
        assert_eq!((last.support, first.support), (Support::Double, Support::Double));
        lift_off = lift_off.max(max_abs(&foot_wrench(last, step.foot).to_array()) / weight);
        landing = landing.max(max_abs(&foot_wrench(first, step.foot).to_array()) / weight);
        lifts += 1;
        landings += 1;
    }
    println!(
        "{lifts} lift-offs, {landings} landings: wrench of the moving foot at most {lift_off:.2e} / {landing:.2e} of the weight"
    );
    assert!(lift_off <= 1e-9, "a foot lifts carrying {lift_off:e} of the weight");
    assert!(landing <= 1e-9, "a foot lands carrying {landing:e} of the weight at once");
}

/// Proves the torques are Newton-Euler's with both feet's wrenches: in double support, our
/// own RNEA (rooted at the stance sole) minus J_other^T w_other, the other sole's frame
/// Jacobian times its foot's wrench (in the rooted sole's axes), equals the sampled torques
/// (1e-9 relative); in single support the sampled torques are the RNEA's.
#[test]
fn the_torques_are_newton_euler_with_both_feet_wrenches() {
    let (plan, _, gait) = short_walk();
    let phases = expected_phases(plan, true);
    let mut rooted = romeo_rooted();
    let (mut single, mut double) = (0.0_f64, 0.0_f64);
    for s in &gait.samples {
        let (tau, _) = rooted.rnea(s.stance, &s.q, &s.dq, &s.ddq);
        if s.support == Support::Single {
            single = single.max(rel_err(&tau, &s.tau));
            continue;
        }
        let root = slot(s.stance);
        let phase = phase_of(&phases, s);
        let other = in_frame(&phase.soles[root], &phase.soles[1 - root]);
        let w_other = [s.foot_wrenches.left, s.foot_wrenches.right][1 - root];
        let jt = rooted.other_sole_jt(s.stance, &s.q, &in_reference_axes(other.yaw, &w_other));
        let expected: Vec<f64> = tau.iter().zip(&jt).map(|(t, j)| t - j).collect();
        double = double.max(rel_err(&expected, &s.tau));
    }
    println!("torques against Newton-Euler: single support {single:.2e}, double support {double:.2e}");
    assert!(single <= DYNAMICS_REL_TOL, "single-support torques off the RNEA by {single:e}");
    assert!(double <= DYNAMICS_REL_TOL, "double-support torques off RNEA - J^T w by {double:e}");
}

/// Proves q is continuous across every phase change: each phase is sampled at both ends, and
/// the two samples at a boundary (same time; maybe rooted at different soles) hold the same
/// joint vector to 1e-7 rad.
#[test]
fn q_is_continuous_across_every_phase_change() {
    let (plan, _, gait) = short_walk();
    let (boundaries, worst) = q_jumps(gait);
    println!("{boundaries} phase changes, q jumps by at most {worst:.2e} rad");
    assert_eq!(boundaries, expected_phases(plan, true).len() - 1);
    assert!(worst <= CONTINUITY_TOL, "q jumps by {worst:e} rad at a phase change");
}

/// Proves the samples are labelled as DESIGN says, against the plan: the phase order (initial
/// double support, then each footstep's single and double support); a double-support sample's
/// stance is the next single support's sole (the final one's: the last stance), a single
/// support's the foot that stays; `sole` is where the plan puts that foot.
#[test]
fn every_sample_is_rooted_where_design_says() {
    let (plan, problem, gait) = short_walk();
    let phases = expected_phases(plan, true);
    assert_eq!(problem.phases().len(), phases.len());
    assert_eq!(gait.samples.last().unwrap().step, phases.len() - 1);
    if let Some(wrong) = mislabelled(&phases, gait) {
        panic!("{wrong}");
    }
    for (p, (planned, expected)) in problem.phases().iter().zip(&phases).enumerate() {
        let double = planned.support == PhaseSupport::Double;
        assert_eq!((double, planned.stance), (expected.double, expected.rooted), "phase {p}");
    }
    assert_eq!(gait.samples.last().unwrap().stance, plan.steps().last().unwrap().foot.other());
}

// ---------------------------------------------------------------------------------------
// 2. Random footstep plans within reach
// ---------------------------------------------------------------------------------------

/// A straight plan within ROMEO's reach: 0.2 to 0.5 m, steps of at most 0.12 to 0.16 m,
/// either foot first.
fn straight_plan_within_reach() -> impl Strategy<Value = (FootstepPlan, String)> {
    (0.2..0.5f64, 0.12..0.16f64, any::<bool>()).prop_map(|(distance, max_length, left_first)| {
        let first = if left_first { Stance::Left } else { Stance::Right };
        let plan = FootstepPlan::straight(GroundPose::default(), distance, &romeo_limits(max_length, first))
            .expect("a plan within the limits");
        let what = format!(
            "straight {distance:.4} m, max step {max_length:.4} m, {first:?} first, {} footsteps",
            plan.len()
        );
        (plan, what)
    })
}

/// A gentle arc within ROMEO's reach: 0.2 to 0.5 m of path on a radius of 1 to 2 m, turning
/// either way, steps of at most 0.12 to 0.16 m, either foot first.
fn arc_plan_within_reach() -> impl Strategy<Value = (FootstepPlan, String)> {
    (0.2..0.5f64, 0.12..0.16f64, any::<bool>(), 1.0..2.0f64, any::<bool>()).prop_map(
        |(distance, max_length, left_first, radius, leftward)| {
            let first = if left_first { Stance::Left } else { Stance::Right };
            let angle = if leftward { distance / radius } else { -distance / radius };
            let plan = FootstepPlan::arc(GroundPose::default(), radius, angle, &romeo_limits(max_length, first))
                .expect("a plan within the limits");
            let what = format!(
                "arc of radius {radius:.4} m and angle {angle:.4} rad, max step {max_length:.4} m, {first:?} first, {} footsteps",
                plan.len()
            );
            (plan, what)
        },
    )
}

/// The checks of one walk on `plan` with double supports of `double_support` between the
/// steps: it builds and converges, ends at rest (rest residual < 1e-8, the first and last
/// samples still with the CoM above the rest points), keeps the ZMP on the path to 1e-8 m at
/// every sample, by the walk's own figure and by our own Newton-Euler, labels every sample
/// as DESIGN says and keeps q continuous across every phase change.
fn walks_from_rest_to_rest(
    plan: FootstepPlan,
    double_support: f64,
    what: &str,
    worst: &Worst,
    rooted: &mut SoleRooted,
) -> Result<(), TestCaseError> {
    let problem = WalkProblem::builder(case1_robot().clone(), plan.clone(), case1_template())
        .double_support(double_support)
        .build()
        .map_err(|e| TestCaseError::fail(format!("{what}: not a walk problem: {e}")))?;
    let gait = generate_walk(&problem).map_err(|e| TestCaseError::fail(format!("{what}: {e}")))?;
    let walk = gait.walk.as_ref().expect("a walk has its report");
    let rest = rest_errors(&plan, &gait, rooted);
    worst.check("rest residual [m, m/s]", walk.rest_residual, 1e-8, what)?;
    worst.check("|dq| at the ends [rad/s]", rest.velocity, REST_VELOCITY_TOL, what)?;
    worst.check("CoM off the rest points [m]", rest.com_start.max(rest.com_end), 1e-8, what)?;
    worst.check("zmp_max_error [m]", gait.feasibility.zmp_max_error, ZMP_TOL, what)?;
    worst.check("independent ZMP error [m]", independent_zmp_error(&gait, rooted).0, ZMP_TOL, what)?;
    let phases = expected_phases(&plan, double_support > 0.0);
    if let Some(wrong) = mislabelled(&phases, &gait) {
        return Err(TestCaseError::fail(format!("{what}: {wrong}")));
    }
    let (boundaries, jump) = q_jumps(&gait);
    prop_assert_eq!(boundaries, phases.len() - 1, "{}: phase changes", what);
    worst.check("q jump at a phase change [rad]", jump, CONTINUITY_TOL, what)?;
    worst.record("iterations", walk.iterations as f64);
    Ok(())
}

/// Proves random straight plans within reach converge from standing to standing, at rest at
/// both ends, with the ZMP exact (see [`walks_from_rest_to_rest`]).
#[test]
fn random_straight_plans_within_reach_walk_from_rest_to_rest() {
    let rooted = std::cell::RefCell::new(romeo_rooted());
    run_property("straight walks within reach", 4, straight_plan_within_reach(), |(plan, what), worst| {
        walks_from_rest_to_rest(plan, 0.2, &what, worst, &mut rooted.borrow_mut())
    });
}

/// Proves random gentle arcs within reach converge from standing to standing, at rest at both
/// ends, with the ZMP exact (see [`walks_from_rest_to_rest`]).
#[test]
fn random_arc_plans_within_reach_walk_from_rest_to_rest() {
    let rooted = std::cell::RefCell::new(romeo_rooted());
    run_property("arc walks within reach", 3, arc_plan_within_reach(), |(plan, what), worst| {
        walks_from_rest_to_rest(plan, 0.2, &what, worst, &mut rooted.borrow_mut())
    });
}

/// Proves a walk with the paper's instantaneous exchange between its steps (double supports
/// of 0 s; DESIGN: no phase) walks from rest to rest as one with double supports does: one
/// single support after the other on the plan's soles, only the double supports at both
/// ends, the ZMP exact, q continuous (see [`walks_from_rest_to_rest`]).
#[test]
fn a_walk_with_instantaneous_exchanges_walks_from_rest_to_rest() {
    let plan =
        FootstepPlan::straight(GroundPose::default(), 0.45, &romeo_limits(0.15, Stance::Right)).unwrap();
    assert_eq!(expected_phases(&plan, false).len(), 1 + plan.len() + 1);
    let worst = Worst::default();
    walks_from_rest_to_rest(plan, 0.0, "instantaneous exchanges", &worst, &mut romeo_rooted()).unwrap();
}

/// Proves the plans the generators make with steps going back or of length zero are walks:
/// a turn on the spot (whose feet step 1.9 cm backward in the stance sole's frame) builds and
/// walks from rest to rest with the ZMP exact (see [`walks_from_rest_to_rest`]), and an arc
/// whose closing step lands beside the leading foot (relative length 0, which rounding makes
/// -2e-17 here) builds.
#[test]
fn generated_plans_with_backward_and_zero_steps_are_walks() {
    let limits = StepLimits { max_length: 0.12, width: 0.15, max_turn: 0.3, first_foot: Stance::Left };
    let turn = FootstepPlan::turn_in_place(GroundPose::default(), 0.5, &limits).unwrap();
    let back = turn.relative_steps().iter().map(|s| s.length).fold(f64::INFINITY, f64::min);
    assert!(back < -0.01, "the turn's feet do not step back ({back} m): not the case this test is about");
    let worst = Worst::default();
    walks_from_rest_to_rest(turn, 0.2, "turn in place by 0.5 rad", &worst, &mut romeo_rooted()).unwrap();
    let arc = FootstepPlan::arc(GroundPose::default(), 1.0, 0.3, &limits).unwrap();
    let lengths: Vec<f64> = arc.relative_steps().iter().map(|s| s.length).collect();
    let built = WalkProblem::builder(case1_robot().clone(), arc, case1_template()).build();
    assert!(built.is_ok(), "arc (relative lengths {lengths:?}): {}", built.unwrap_err());
}

// ---------------------------------------------------------------------------------------
// 3. The massless-leg biped: the essential model is the LIP
// ---------------------------------------------------------------------------------------

/// Proves the walk reduces to the LIP when the LIP's assumptions hold exactly (all the mass
/// in the pelvis, held level at constant CoM height; massless legs): at every sample the CoM
/// acceleration, taken from the joint motion alone (our own forward kinematics of q, dq, ddq),
/// is the LIP's g / z0 (c - p_desired), and the CoM stays at z0. And the walk's Newton needs
/// almost no correction of its seed, which is the LIP's own solution of the same walk: the
/// seed's residual is the LIP integration's error (RK4 at 2 ms) and the IK's, far below the
/// 1e-6 m it is held to (a ROMEO seed is off by centimetres).
///
/// The acceleration bound, 1e-9 m/s^2: the essential model solves the ZMP equations exactly
/// for (xddot, yddot) given the IK's q, which meets its task coordinates to about 1e-12 m, so
/// the LIP's right-hand side (at most g / z0 times 0.2 m, 3 m/s^2) is met to g / z0 times
/// that plus rounding, about 1e-11 m/s^2. Any real difference between the essential model
/// and the LIP (legs with mass, a turning pelvis) is millimetres of ZMP: 1e-2 m/s^2 and more.
#[test]
fn on_the_massless_leg_biped_the_walk_is_the_lip() {
    let urdf = UrdfRobot::from_str(&massless_legs_urdf()).unwrap();
    let setup = RobotSetup::new("pelvis", SoleFrame::frame("l_sole"), SoleFrame::frame("r_sole"));
    let robot = WalkingRobot::new(&urdf, &setup).expect("the biped walks");
    let z0 = 0.62;
    let limits = StepLimits { max_length: 0.12, width: 0.18, max_turn: 0.3, first_foot: Stance::Right };
    let plan = FootstepPlan::straight(GroundPose::default(), 0.36, &limits).unwrap();
    let problem = WalkProblem::builder(robot, plan, Step::new(0.12, 0.18, 0.5, z0, 0.04))
        .double_support(0.2)
        .build()
        .unwrap();
    let gait = generate_walk(&problem).unwrap_or_else(|e| panic!("the biped's walk does not converge: {e}"));
    let walk = gait.walk.as_ref().unwrap();
    let mut rooted = SoleRooted::new(&urdf, ["l_sole", "r_sole"]);
    let g = 9.81;
    let (mut lip_err, mut height_err, mut zmp_err) = (0.0_f64, 0.0_f64, 0.0_f64);
    for s in &gait.samples {
        let (c, a) = rooted.com_and_acceleration(s.stance, &s.q, &s.dq, &s.ddq);
        let com = to_world(&s.sole, [c.x(), c.y()]);
        let acc = rotate(s.sole.yaw, [a.x(), a.y()]);
        for i in 0..2 {
            lip_err = lip_err.max((acc[i] - g / z0 * (com[i] - s.zmp_desired[i])).abs());
        }
        height_err = height_err.max((c.z() - z0).abs()).max(a.z().abs());
        zmp_err = zmp_err.max((s.zmp[0] - s.zmp_desired[0]).hypot(s.zmp[1] - s.zmp_desired[1]));
    }
    println!(
        "massless-leg biped: {} samples, LIP equation off by {lip_err:.2e} m/s^2, CoM height {height_err:.2e}, ZMP {zmp_err:.2e} m; residuals {:?}",
        gait.samples.len(),
        walk.residual_history
    );
    assert!(height_err <= 1e-9, "the CoM leaves z0 (or accelerates vertically) by {height_err:e}");
    assert!(lip_err <= 1e-9, "the CoM acceleration is off the LIP's by {lip_err:e} m/s^2");
    assert!(zmp_err <= ZMP_TOL);
    assert!(walk.residual_history[0] < 1e-6, "the LIP seed needs correcting: {:?}", walk.residual_history);
}

// ---------------------------------------------------------------------------------------
// 4. Refusals
// ---------------------------------------------------------------------------------------

/// Proves a footstep beyond the legs' reach is an error, not a panic, and that the error
/// names the phase that cannot be walked (phase 1: the first footstep's single support).
#[test]
fn a_footstep_beyond_reach_is_an_error_naming_its_phase() {
    let start = egait_gait::footsteps::standing_soles(&GroundPose::default(), 0.15);
    let far = Footstep { foot: Stance::Left, pose: GroundPose { x: 0.9, y: 0.075, yaw: 0.0 } };
    let plan = FootstepPlan::new(start, vec![far]).unwrap();
    let problem = romeo_walk(plan, 0.2);
    let result = std::panic::catch_unwind(|| generate_walk(&problem));
    let result = result.expect("an unreachable footstep must not panic");
    let message = match result {
        Ok(_) => panic!("a footstep 0.9 m ahead was walked"),
        Err(e) => {
            let mut m = e.to_string();
            let mut source = std::error::Error::source(&e);
            while let Some(s) = source {
                m += &format!("\ncaused by: {s}");
                source = s.source();
            }
            m
        }
    };
    println!("{message}");
    // The walk's errors call a phase by its index, as "step" (finding F2).
    assert!(
        message.contains("step 1") || message.contains("phase 1"),
        "the error does not name phase 1: {message}"
    );
}

/// Proves `build()` refuses a double support that is not a positive number where DESIGN asks
/// for one (the rest phases at both ends must last, or the walk cannot start and end at rest),
/// and a negative or NaN one between steps (0 there is the paper's instantaneous exchange),
/// naming the field.
#[test]
fn a_double_support_that_is_not_a_duration_is_refused_naming_its_field() {
    let plan =
        || FootstepPlan::straight(GroundPose::default(), 0.3, &romeo_limits(0.15, Stance::Left)).unwrap();
    let builder = || WalkProblem::builder(case1_robot().clone(), plan(), case1_template());
    for bad in [0.0, -0.2, f64::NAN, f64::INFINITY] {
        for (field, result) in [
            ("start_double_support", builder().start_double_support(bad).build()),
            ("end_double_support", builder().end_double_support(bad).build()),
        ] {
            let e = result.expect_err(&format!("{field} = {bad} was accepted"));
            assert!(e.to_string().contains(field), "{field} = {bad}: {e}");
        }
    }
    for bad in [-0.2, f64::NAN, f64::INFINITY] {
        let e =
            builder().double_support(bad).build().expect_err(&format!("double_support = {bad} was accepted"));
        assert!(e.to_string().contains("steps[0].double_support"), "double_support = {bad}: {e}");
        let e = builder()
            .footstep(1, case1_template(), bad)
            .build()
            .expect_err(&format!("footstep 1's double support = {bad} was accepted"));
        assert!(
            e.to_string().contains("steps[1].double_support"),
            "footstep 1's double support = {bad}: {e}"
        );
    }
    // Between steps 0 keeps the paper's instantaneous exchange: no phase, no refusal.
    let instant = builder().double_support(0.0).build().expect("a double support of 0 between steps");
    assert_eq!(instant.phases().len(), 1 + 3 + 1);
}
