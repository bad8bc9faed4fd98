//! The typed problem API: a `GaitProblem` built in code is the problem the shipped spec
//! describes (same orbit, to the last bit), the builder refuses what the algorithms cannot
//! pose with typed errors, and the typed result carries exact data the CLI used to guess or
//! difference: the CoM velocity (the ODE state), the swing-sole pose, and each joint's side
//! and role (from the task coordinates and the mirror E, not from names).

mod common;

use common::case1_robot;
use egait_gait::Side;
use egait_gait::problem::{
    Contact, DesiredZmp, GaitProblem, Inconsistency, JointTarget, Phase, PolygonDefect, ProblemError,
    ReducedModel, SearchMethod, Step, paper,
};
use egait_gait::result::GaitResult;
use egait_gait::run::generate;
use egait_gait::spec::{DEFAULT_SPEC, DEFAULT_SPEC_NAME, load_spec_str};
use std::sync::OnceLock;

/// The paper's Case I step (Tables 1-2) in code.
fn case1_step() -> Step {
    paper::case1_step()
}

/// Case I built in code and generated once.
fn case1_gait() -> &'static GaitResult {
    static GAIT: OnceLock<GaitResult> = OnceLock::new();
    GAIT.get_or_init(|| {
        let problem = GaitProblem::builder(case1_robot().clone()).step(case1_step()).build().unwrap();
        generate(&problem).unwrap_or_else(|e| panic!("Case I: {e}"))
    })
}

#[test]
fn case1_in_code_is_the_shipped_spec_to_the_last_bit() {
    // Two routes to the same problem: the shipped spec through `GaitSpec::to_problem`, and
    // the builder. Both searches are deterministic, so equal problems give bit-identical
    // orbits; any field the conversion dropped or changed would show here.
    let (spec, urdf, _) = load_spec_str(DEFAULT_SPEC, DEFAULT_SPEC_NAME).unwrap();
    let from_spec = generate(&spec.to_problem(&urdf).unwrap()).unwrap();
    let in_code = case1_gait();
    assert_eq!(from_spec.periodic.as_ref().unwrap().end_state, in_code.periodic.as_ref().unwrap().end_state);
    assert_eq!(
        from_spec.periodic.as_ref().unwrap().residual_history,
        in_code.periodic.as_ref().unwrap().residual_history
    );
    assert_eq!(from_spec.samples.len(), in_code.samples.len());
    assert_eq!(in_code.periodic.as_ref().unwrap().method, SearchMethod::MirrorThenTwoStep);
    assert_eq!((in_code.model, in_code.phase), (ReducedModel::Essential, Phase::Time));
    // The paper's x-* (section 6.1), within the 1% this URDF allows (DESIGN.md).
    for (got, want) in
        in_code.periodic.as_ref().unwrap().end_state.to_array().iter().zip(paper::CASE1_END_STATE)
    {
        assert!((got - want).abs() <= 0.01 * want, "x-* {:?}", in_code.periodic.as_ref().unwrap().end_state);
    }
}

#[test]
fn the_builder_refuses_what_the_algorithms_cannot_pose() {
    let robot = case1_robot();
    let build = |step: Step| GaitProblem::builder(robot.clone()).step(step).build();
    let mut bad = case1_step();
    bad.duration = -0.5;
    assert_eq!(
        build(bad).unwrap_err(),
        ProblemError::Number {
            field: "steps[0].duration".into(),
            value: -0.5,
            rule: "must be a finite number > 0"
        }
    );
    let mut nan = case1_step();
    nan.zmp = DesiredZmp::Fixed { x: f64::NAN, y: 0.0 };
    assert!(matches!(build(nan), Err(ProblemError::Number { .. })));
    let unknown = case1_step().with_joint("LShoulderPich", JointTarget::Constant(1.0));
    match build(unknown).unwrap_err() {
        ProblemError::UnknownJoint { step: 0, name, available } => {
            assert_eq!(name, "LShoulderPich");
            assert!(available.iter().any(|j| j == "LShoulderPitch"));
        }
        other => panic!("{other}"),
    }
    let leg = case1_step().with_joint("LKneePitch", JointTarget::Constant(0.3));
    assert_eq!(build(leg).unwrap_err(), ProblemError::LegJoint { step: 0, name: "LKneePitch".into() });
    let clockwise = Contact {
        sole_polygon: vec![[-0.04, 0.03], [0.13, 0.03], [0.13, -0.03], [-0.04, -0.03]],
        ..Contact::default()
    };
    let err = GaitProblem::builder(robot.clone()).step(case1_step()).contact(clockwise).build().unwrap_err();
    assert_eq!(err, ProblemError::Polygon(PolygonDefect::Clockwise));
    let err = GaitProblem::builder(robot.clone())
        .step(case1_step())
        .model(ReducedModel::Lip)
        .phase(Phase::Com)
        .build()
        .unwrap_err();
    assert_eq!(err, ProblemError::Inconsistent(Inconsistency::LipWithComPhase));
    let err = GaitProblem::builder(robot.clone()).build().unwrap_err();
    assert_eq!(err, ProblemError::Count { field: "steps", value: 0, min: 1, max: 2 });
    // Every refusal reads as a sentence naming the field.
    assert_eq!(
        ProblemError::Number {
            field: "steps[0].duration".into(),
            value: -0.5,
            rule: "must be a finite number > 0"
        }
        .to_string(),
        "`steps[0].duration` = -0.5: must be a finite number > 0"
    );
}

#[test]
fn joint_sides_come_from_the_task_and_the_mirror() {
    // ROMEO's names happen to tell the sides, which lets us check the geometric answer: the
    // 12 leg joints are the left stance's task chain (six per side), the arms are on the
    // side where they sit at the zero pose, the trunk and neck mirror onto themselves.
    let gait = case1_gait();
    let side = |name: &str| {
        let j = gait.joint_names.iter().position(|n| n == name).unwrap_or_else(|| panic!("{name}"));
        gait.joint_sides[j]
    };
    for joint in ["LHipYaw", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll"] {
        assert_eq!((side(joint).side, side(joint).leg), (Side::Left, true), "{joint}");
    }
    for joint in ["RHipYaw", "RKneePitch", "RAnkleRoll"] {
        assert_eq!((side(joint).side, side(joint).leg), (Side::Right, true), "{joint}");
    }
    assert_eq!((side("LShoulderPitch").side, side("LShoulderPitch").leg), (Side::Left, false));
    assert_eq!((side("RWristYaw").side, side("RWristYaw").leg), (Side::Right, false));
    assert_eq!((side("TrunkYaw").side, side("NeckPitch").side), (Side::Centre, Side::Centre));
    let twin = gait.joint_names[side("LHipPitch").twin].as_str();
    assert_eq!(twin, "RHipPitch");
    assert_eq!(gait.joint_sides.iter().filter(|s| s.leg).count(), 12);
    // Each body is on the side of the joint that moves it; body 0 (the left stance's root)
    // is the left foot.
    assert_eq!(gait.body_sides[0], Side::Left);
    assert_eq!(gait.body_sides.len(), gait.body_names.len());
    // In every sample, on either foot, the body positions are in that one order: the distance
    // from each body's origin to its parent's (two points of one rigid body) never changes.
    let s = &gait.samples;
    let dist = |k: usize, b: usize| {
        let (p, q) = (s[k].body_positions[b], s[k].body_positions[gait.body_parents[b]]);
        ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
    };
    assert!(
        s.iter().any(|x| x.stance == egait_gait::Stance::Left)
            && s.iter().any(|x| x.stance == egait_gait::Stance::Right)
    );
    let mut worst: f64 = 0.0;
    for k in 0..s.len() {
        for b in 1..gait.body_names.len() {
            worst = worst.max((dist(k, b) - dist(0, b)).abs());
        }
    }
    assert!(worst < 1e-12, "a link changes length by {worst:e} m between samples");
    // Body 0 is the left sole in every sample: standing on it, it is the stance sole on the
    // ground; standing on the right foot, it is the swing sole, whose pose each sample also
    // reports from the swing-sole frame.
    for x in s {
        let p = x.body_positions[0];
        let want = match x.stance {
            egait_gait::Stance::Left => [x.sole.x, x.sole.y, 0.0],
            egait_gait::Stance::Right => x.swing_sole.position,
        };
        let e = (0..3).map(|c| (p[c] - want[c]).abs()).fold(0.0, f64::max);
        assert!(e < 1e-12, "t {}: body 0 at {p:?}, the left sole at {want:?}", x.t);
    }
    // Bodies entered through a link of one side are on that side.
    let body = |name: &str| gait.body_sides[gait.body_names.iter().position(|n| n == name).unwrap()];
    assert_eq!((body("RKneePitchLink"), body("LShoulderPitchLink")), (Side::Right, Side::Left));
    assert_eq!(body("NeckYawLink"), Side::Centre);
}

#[test]
fn each_sample_carries_the_exact_com_velocity_and_the_swing_sole() {
    // The ODE state in each sample against the sampled positions: its position is the CoM
    // (world, brought into the stance frame) to round-off, and its velocity agrees with a
    // central difference of those positions to the difference's own O(dt^2) error. Both
    // come from different code paths: the integrator's state, and FK of q.
    let gait = case1_gait();
    let s = &gait.samples;
    let in_stance = |k: usize| {
        let (sn, cs) = s[k].sole.yaw.sin_cos();
        let (dx, dy) = (s[k].com[0] - s[k].sole.x, s[k].com[1] - s[k].sole.y);
        [cs * dx + sn * dy, -sn * dx + cs * dy]
    };
    let mut worst_position: f64 = 0.0;
    let mut worst_velocity: f64 = 0.0;
    for k in 1..s.len() - 1 {
        let p = in_stance(k);
        let x = s[k].com_state;
        worst_position = worst_position.max((p[0] - x.position[0]).abs().max((p[1] - x.position[1]).abs()));
        if s[k - 1].step == s[k].step && s[k + 1].step == s[k].step {
            let (a, b) = (in_stance(k - 1), in_stance(k + 1));
            let h = s[k + 1].t - s[k - 1].t;
            for c in 0..2 {
                worst_velocity = worst_velocity.max(((b[c] - a[c]) / h - x.velocity[c]).abs());
            }
        }
    }
    println!("CoM state vs positions: position {worst_position:.2e} m, velocity {worst_velocity:.2e} m/s");
    assert!(worst_position < 1e-9, "{worst_position:e}");
    assert!(worst_velocity < 3e-5, "{worst_velocity:e}");
    // The swing sole lands where the next step's stance sole is (the footprints), flat.
    for (k, sample) in s.iter().enumerate().skip(1) {
        if sample.step != s[k - 1].step {
            let landed = s[k - 1].swing_sole;
            let next = sample.sole;
            assert!((landed.position[0] - next.x).abs() < 1e-9 && (landed.position[1] - next.y).abs() < 1e-9);
            assert!(landed.position[2].abs() < 1e-9, "lands at z = {}", landed.position[2]);
        }
    }
}

#[test]
fn a_robot_analysis_proposes_a_set_up_that_walks() {
    // G1 has no sole frame: the analysis finds its soles under the ankle roll links' contact
    // spheres (35 mm down), and its proposed set-up builds the walking robot directly, with
    // the generated offset soles as frames of both stance models.
    let path = egait_test_support::files::test_robot("g1/g1_29dof_rev_1_0.urdf");
    let urdf = egait_rbd::urdf::UrdfRobot::from_file(&path).unwrap();
    let setup = egait_gait::setup::analyse(&urdf).unwrap().robot_setup();
    assert_eq!(setup.pelvis, "pelvis");
    match &setup.left_sole {
        egait_gait::SoleFrame::Offset { link, xyz } => {
            assert_eq!(link, "left_ankle_roll_link");
            assert!(
                xyz[0].abs() < 1e-12 && xyz[1].abs() < 1e-12 && (xyz[2] + 0.035).abs() < 1e-12,
                "{xyz:?}"
            );
        }
        other => panic!("{other:?}"),
    }
    let robot = egait_gait::WalkingRobot::new(&urdf, &setup).unwrap();
    assert_eq!(robot.sole_names, ["egait_left_sole", "egait_right_sole"]);
    assert_eq!(robot.joint_sides().iter().filter(|s| s.leg).count(), 12);
}

#[test]
fn the_builder_refuses_what_would_not_fit_in_memory_and_joints_given_twice() {
    // 10 000 steps of 0.5 s at 1 ms are 5 010 000 samples, some 11 GB: refused before any
    // search, as the spec refuses them, with the cap for this robot (200 000 on ROMEO).
    let robot = case1_robot();
    let sampling = egait_gait::problem::Sampling { period: 1e-3, steps: 10_000 };
    let err = GaitProblem::builder(robot.clone()).step(case1_step()).sampling(sampling).build().unwrap_err();
    assert_eq!(
        err,
        ProblemError::TooManySamples { samples: 5_010_000, steps: 10_000, period: 1e-3, max: 200_000 }
    );
    // A period of 1 ns on one step is refused the same way.
    let tiny = egait_gait::problem::Sampling { period: 1e-9, steps: 1 };
    assert!(matches!(
        GaitProblem::builder(robot.clone()).step(case1_step()).sampling(tiny).build(),
        Err(ProblemError::TooManySamples { .. })
    ));
    let twice = case1_step().with_joint("TrunkYaw", JointTarget::Constant(0.1));
    let mut twice = twice;
    twice.upper_body.push(("TrunkYaw".into(), JointTarget::Constant(0.2)));
    assert_eq!(
        GaitProblem::builder(robot.clone()).step(twice).build().unwrap_err(),
        ProblemError::DuplicateJoint { step: 0, name: "TrunkYaw".into() }
    );
}

#[test]
fn a_robot_set_up_in_code_is_checked_like_a_spec() {
    // What the spec refuses with a position, the set-up in code refuses with a typed error.
    let urdf = egait_rbd::urdf::UrdfRobot::from_str(egait_rbd::robots::ROMEO_URDF).unwrap();
    let mut setup = egait_gait::RobotSetup::romeo();
    setup.gravity = f64::NAN;
    assert!(
        matches!(egait_gait::WalkingRobot::new(&urdf, &setup), Err(egait_gait::robot::RobotError::Gravity(g)) if g.is_nan())
    );
    setup.gravity = 9.81;
    setup.right_sole = setup.left_sole.clone();
    let err = egait_gait::WalkingRobot::new(&urdf, &setup).expect_err("same soles refused");
    assert_eq!(err.to_string(), "the left and right soles are the same frame `l_sole`");
}

#[test]
fn every_spec_field_reaches_the_problem() {
    // A spec with every field away from its default, converted: each field of the problem
    // (and of the robot set-up) is the spec's value, so no field is dropped or swapped by
    // `GaitSpec::to_problem` (Case I's spec leaves most at their defaults).
    let text = r#"(
        pelvis: "base_link",
        soles: (left: Offset(link: "l_ankle", xyz: (0.01, 0.02, -0.03)), right: Frame("r_sole")),
        sole_polygon: [(-0.05, -0.03), (0.12, -0.03), (0.12, 0.04), (-0.05, 0.04)],
        zmp_margin: 0.004,
        phase: Com,
        first_stance: left,
        impact: true,
        friction: 0.55,
        gravity: 9.5,
        sample_period: 0.002,
        output_steps: 3,
        solver: (rtol: 1e-9, atol: 1e-10, tolerance: 1e-8, max_iterations: 12, segments: 3,
                 symmetry: TwoStep, time_budget: 7.5),
        fail_on: (zmp_outside: true, contact: true, joint_limits: true, torque_limits: true),
        mirror_pairs: [("LHipYaw", "RHipYaw")],
        steps: [
            (length: 0.25, width: 0.16, duration: 0.6, com_height: 0.64, swing_height: 0.04,
             foot_yaw_end: -0.1, com_bump: 0.01, landing_velocity: -0.15, swing: Polynomial,
             zmp: Path(x: (0.01, 0.05), y: (0.002, 0.0, -0.003)), pelvis_end: (0.01, -0.02, 0.03),
             upper_body: [("TrunkYaw", Ramp(-0.1, 0.1)), ("LShoulderPitch", Constant(1.2))]),
            (length: 0.2, width: 0.17, duration: 0.55, com_height: 0.63, swing_height: 0.045,
             swing: Polynomial, zmp: Fixed(0.02, -0.01)),
        ],
    )"#;
    let spec = common::spec(text);
    let setup = spec.robot_setup();
    assert_eq!(setup.pelvis, "base_link");
    assert_eq!(
        setup.left_sole,
        egait_gait::SoleFrame::Offset { link: "l_ankle".into(), xyz: [0.01, 0.02, -0.03] }
    );
    assert_eq!(setup.right_sole, egait_gait::SoleFrame::Frame("r_sole".into()));
    assert_eq!(setup.gravity, 9.5);
    assert_eq!(setup.mirror_pairs, [("LHipYaw".to_owned(), "RHipYaw".to_owned())]);
    let p = spec.problem_on(case1_robot().clone()).unwrap();
    assert_eq!(p.first_stance(), egait_gait::Stance::Left);
    assert_eq!((p.phase(), p.model()), (Phase::Com, ReducedModel::Essential));
    assert_eq!(p.impact(), egait_gait::problem::ImpactModel::Rigid);
    let c = p.contact();
    assert_eq!((c.zmp_margin, c.friction), (0.004, 0.55));
    assert_eq!(c.sole_polygon, [[-0.05, -0.03], [0.12, -0.03], [0.12, 0.04], [-0.05, 0.04]]);
    assert_eq!((p.sampling().period, p.sampling().steps), (0.002, 3));
    let o = p.solver();
    assert_eq!((o.rtol, o.atol, o.tolerance, o.max_iterations, o.segments), (1e-9, 1e-10, 1e-8, 12, 3));
    assert_eq!((o.symmetry, o.time_budget), (egait_gait::problem::SymmetryMethod::TwoStep, 7.5));
    let e = p.enforce();
    assert!(e.zmp_outside && e.contact && e.joint_limits && e.torque_limits);
    let [a, b] = p.steps() else { panic!("two steps") };
    assert_eq!((a.length, a.width, a.duration, a.com_height, a.com_bump), (0.25, 0.16, 0.6, 0.64, 0.01));
    assert_eq!((a.swing.height, a.swing.landing_velocity, a.foot_yaw), (0.04, -0.15, -0.1));
    assert_eq!(a.swing.shape, egait_gait::problem::SwingShape::Polynomial);
    assert_eq!(a.zmp, DesiredZmp::Path { x: [0.01, 0.05], y: [0.002, 0.0, -0.003] });
    assert_eq!((a.pelvis.roll, a.pelvis.pitch, a.pelvis.yaw), (0.01, -0.02, 0.03));
    assert_eq!(
        a.upper_body,
        [
            ("TrunkYaw".to_owned(), JointTarget::Ramp(-0.1, 0.1)),
            ("LShoulderPitch".to_owned(), JointTarget::Constant(1.2))
        ]
    );
    assert_eq!((b.length, b.width, b.duration, b.com_height, b.swing.height), (0.2, 0.17, 0.55, 0.63, 0.045));
    assert_eq!(b.zmp, DesiredZmp::Fixed { x: 0.02, y: -0.01 });
    // The one field Case I's spec and this one cannot both set: the model.
    let lip = common::spec(&common::CASE1.replace("steps: [", "model: Lip,\n    steps: ["));
    assert_eq!(lip.problem_on(case1_robot().clone()).unwrap().model(), ReducedModel::Lip);
}
