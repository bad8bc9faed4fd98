//! Optimization and sweeps of a periodic gait within the robot's limits (issue 12), each
//! result checked against truth computed here: the URDF's limits read from the parsed URDF,
//! the torques and positions of the returned samples, the step's own numbers, and the same
//! gait generated without the optimizer.
//!
//! Run with `cargo test -p egait-gait --release --test optimize` (about 20 s on one core).

mod common;

use common::*;
use egait_gait::GaitResult;
use egait_gait::footsteps::{FootstepPlan, StepLimits};
use egait_gait::optimize::{
    Constraints, JointLimitOverride, Objective, Optimization, OptimizeError, OptimizerOptions, Place, Sweep,
    SweepAxis, Variable, optimize, sweep,
};
use egait_gait::problem::{DesiredZmp, GaitProblem, WalkProblem};
use egait_gait::run::{generate, generate_from};
use egait_gait::{GroundPose, Stance};
use proptest::prelude::*;
use std::sync::OnceLock;

/// Case I sampled over one cycle (two steps): what a trial measures.
fn case1() -> GaitProblem {
    problem(&CASE1.replace("steps: [", "output_steps: 2, sample_period: 0.002, steps: ["))
}

/// Every URDF limit of ROMEO, from the parsed URDF (not from the optimizer's table):
/// (name, lower, upper, effort).
fn urdf_limits() -> Vec<(String, f64, f64, f64)> {
    romeo()
        .joints
        .iter()
        .filter_map(|j| j.limits.map(|l| (j.name.clone(), l.lower, l.upper, l.effort)))
        .collect()
}

/// Max |tau_j| / effort_j and min distance to the position limits of joint `name`, from
/// the samples.
fn joint_figures(gait: &GaitResult, name: &str, lower: f64, upper: f64, effort: f64) -> (f64, f64) {
    let j = gait.joint_names.iter().position(|n| n == name).expect("a joint of the gait");
    let peak = gait.samples.iter().map(|s| s.tau[j].abs()).fold(0.0, f64::max);
    let closest =
        gait.samples.iter().map(|s| (s.q[j] - lower).min(upper - s.q[j])).fold(f64::INFINITY, f64::min);
    (peak / effort, closest)
}

/// A small torque optimization of Case I: two variables, eight evaluations.
fn small_optimization() -> Optimization {
    let variables = vec![
        Variable::new(Place::ComHeight, 0.60, 0.68),
        Variable::new(Place::Joint("RShoulderPitch".into()), 0.5, 2.0),
    ];
    let constraints = Constraints { effort_limits: false, joint_limits: false, ..Constraints::default() };
    let options = OptimizerOptions { max_evaluations: 8, ..OptimizerOptions::default() };
    Optimization::new(case1(), variables, Objective::MaxTorqueRatio, constraints, options)
        .expect("a valid optimization")
}

fn small_result() -> &'static egait_gait::optimize::Optimized {
    static RESULT: OnceLock<egait_gait::optimize::Optimized> = OnceLock::new();
    RESULT.get_or_init(|| optimize(&small_optimization()).expect("the optimization runs"))
}

/// The optimizer improves on its start, its reported objective is the worst torque ratio of
/// the gait it returns (recomputed from the samples and the URDF), and the returned problem
/// holds the reported values.
#[test]
fn the_optimum_improves_on_the_start_and_is_what_it_reports() {
    let r = small_result();
    let report = &r.report;
    assert!(report.objective_value <= report.start_objective, "{report:?}");
    // The best trial is kept, whatever COBYLA ends on: the output's objective is the
    // smallest of the feasible trials' (the output is sampled as the trials are here).
    let best = report
        .history
        .iter()
        .filter(|h| h.feasible())
        .filter_map(|h| h.objective)
        .fold(f64::INFINITY, f64::min);
    assert!((report.objective_value - best).abs() < 1e-9, "{} vs {best}", report.objective_value);
    assert_eq!(report.history.len(), report.iterations);
    assert!(report.iterations <= 8 && report.evaluations == report.iterations + 1);
    // The objective, recomputed from the returned samples against the URDF's efforts.
    let worst = urdf_limits()
        .iter()
        .filter(|l| l.3 > 0.0)
        .map(|(name, lo, hi, effort)| joint_figures(&r.gait, name, *lo, *hi, *effort).0)
        .fold(0.0, f64::max);
    assert!((worst - report.objective_value).abs() < 1e-12, "{worst} vs {}", report.objective_value);
    // A trial that does not solve is recorded (why, and -1 as its margins) and the search
    // goes on past it.
    let failed: Vec<_> = report.history.iter().filter(|h| h.objective.is_none()).collect();
    assert_eq!(failed.len(), report.failed_evaluations);
    assert!(failed.iter().all(|h| h.worst_margin == -1.0 && h.error.is_some() && !h.feasible()));
    // The start is the problem's own values, the first trial.
    assert_eq!(report.variables[0].start, 0.65);
    assert_eq!(report.variables[1].start, 1.7);
    assert_eq!(report.history[0].values, vec![0.65, 1.7]);
    // The returned problem holds the optimized values, within the bounds.
    let step = &r.problem.periodic().expect("a periodic gait").steps()[0];
    for v in &report.variables {
        assert_eq!(v.place.read(step), Ok(v.value));
        assert!((v.min..=v.max).contains(&v.value));
    }
    // The output gait is sampled as the problem says (two steps), not as a trial.
    assert_eq!(r.gait.steps, 2);
}

/// Reproducible: the same optimization twice gives the same values, objective and history,
/// bit for bit.
#[test]
fn the_optimization_is_reproducible() {
    let again = optimize(&small_optimization()).expect("the optimization runs");
    let first = &small_result().report;
    assert_eq!(again.report.variables, first.variables);
    assert_eq!(again.report.objective_value, first.objective_value);
    assert_eq!(again.report.history, first.history);
}

/// The optimized gait is the gait of its values: generated again from the LIP, without the
/// optimizer's warm start, it has the same torques (the warm start changes the path to the
/// orbit, not the orbit).
#[test]
fn the_optimized_gait_is_the_gait_of_its_values() {
    let r = small_result();
    let cold = generate(r.problem.periodic().unwrap()).expect("the optimized problem solves");
    let torque = |g: &GaitResult| g.feasibility.torque_max_abs.iter().map(|t| t.1).collect::<Vec<_>>();
    let err = rel_err(&torque(&cold), &torque(&r.gait));
    assert!(err < 1e-6, "torque peaks differ by {err:e}");
}

/// Every constraint the report says is met holds on the returned samples, recomputed here
/// from the URDF's limits; one it says is violated is violated. A speed optimization with
/// every limit, started from a gait that meets them (S 0.1 m, T 0.5 s, z0 0.675 m:
/// issue 12's measurement).
#[test]
fn reported_constraints_hold_on_the_samples() {
    let base = problem(
        &CASE1
            .replace("length: 0.3", "length: 0.1")
            .replace("com_height: 0.65", "com_height: 0.675")
            .replace("steps: [", "output_steps: 2, sample_period: 0.002, steps: ["),
    );
    let variables = vec![Variable::new(Place::Length, 0.05, 0.2), Variable::new(Place::Duration, 0.4, 0.7)];
    let options = OptimizerOptions { max_evaluations: 8, ..OptimizerOptions::default() };
    let o = Optimization::new(base, variables, Objective::Speed, Constraints::default(), options).unwrap();
    let r = optimize(&o).expect("the optimization runs");
    assert!(r.report.start_feasible, "the start meets every limit: {:?}", r.report.history[0]);
    assert!(r.report.feasible, "the best trial is feasible when the start is");
    assert!(r.report.objective_value >= r.report.start_objective, "the speed does not drop");
    // The speed is S/T of the returned step: exactly what a periodic gait walks.
    let step = &r.problem.periodic().expect("a periodic gait").steps()[0];
    assert!((r.report.objective_value - step.length / step.duration).abs() < 1e-9);
    for (name, lo, hi, effort) in urdf_limits() {
        let (ratio, closest) = joint_figures(&r.gait, &name, lo, hi, effort);
        let find = |kind: &str| r.report.constraints.iter().find(|c| c.name == format!("{kind} {name}"));
        if effort > 0.0 {
            let c = find("effort").expect("every effort limit is a constraint");
            assert!((c.value - ratio).abs() < 1e-12 && c.satisfied() == (ratio <= 1.0), "{c:?} vs {ratio}");
        }
        let c = find("position").expect("every position limit is a constraint");
        assert!((c.value - closest).abs() < 1e-12 && c.satisfied() == (closest >= 0.0), "{c:?} vs {closest}");
    }
    let zmp = r.report.constraints.iter().find(|c| c.name == "zmp_margin").unwrap();
    assert!(zmp.satisfied() && zmp.value >= 0.02, "{zmp:?}");
}

/// A per-joint override replaces the URDF's limit in the constraints (a knee held to 30 N m
/// is violated by Case I, whose knee needs 64.5 N m), and the others keep the URDF's.
#[test]
fn a_joint_override_replaces_the_urdf_limit() {
    let constraints = Constraints {
        joints: vec![JointLimitOverride {
            joint: "LKneePitch".into(),
            lower: None,
            upper: None,
            effort: Some(30.0),
        }],
        ..Constraints::default()
    };
    let o = Optimization::new(
        case1(),
        vec![Variable::new(Place::ComHeight, 0.6, 0.68)],
        Objective::MaxTorqueRatio,
        constraints,
        OptimizerOptions::default(),
    )
    .unwrap();
    let j = o.limits().names.iter().position(|n| n == "LKneePitch").unwrap();
    assert_eq!(o.limits().effort[j], Some(30.0));
    let r = o.limits().names.iter().position(|n| n == "RKneePitch").unwrap();
    let urdf = urdf_limits().into_iter().find(|l| l.0 == "RKneePitch").unwrap();
    assert_eq!(o.limits().effort[r], Some(urdf.3));
}

/// A sweep point is the gait generated at its values: its worst ratio is the largest of the
/// effort ratios and position ratios recomputed from that gait's samples.
#[test]
fn a_sweep_point_is_the_gait_at_its_values() {
    let axes = vec![
        SweepAxis::linspace(Place::Length, 0.1, 0.2, 2),
        SweepAxis::linspace(Place::Duration, 0.5, 0.6, 2),
    ];
    let s = Sweep::new(case1(), axes, Constraints::default()).unwrap();
    let report = sweep(&s);
    assert_eq!(report.points.len(), 4);
    assert_eq!(
        report.points.iter().map(|p| p.values.clone()).collect::<Vec<_>>(),
        vec![vec![0.1, 0.5], vec![0.1, 0.6], vec![0.2, 0.5], vec![0.2, 0.6]],
        "the first axis outer"
    );
    let point = &report.points[3];
    let mut problem = case1().steps()[0].clone();
    problem.length = 0.2;
    problem.duration = 0.6;
    let gait = generate(
        &GaitProblem::builder(case1_robot().clone())
            .step(problem)
            .solver(case1().solver().clone())
            .sampling(case1().sampling())
            .build()
            .unwrap(),
    )
    .unwrap();
    let worst = urdf_limits()
        .iter()
        .flat_map(|(name, lo, hi, effort)| {
            let (ratio, closest) = joint_figures(&gait, name, *lo, *hi, *effort);
            [if *effort > 0.0 { ratio } else { 0.0 }, 1.0 - closest / (0.5 * (hi - lo))]
        })
        .fold(f64::NEG_INFINITY, f64::max);
    let reported = point.worst_ratio.expect("the point solves");
    assert!((reported - worst).abs() < 1e-9, "{reported} vs {worst}");
    assert_eq!(point.feasible, point.margins.iter().all(|m| m.margin >= 0.0));
    assert!((point.speed - 0.2 / 0.6).abs() < 1e-9);
}

/// What cannot be posed is refused, each with its reason.
#[test]
fn refusals() {
    let refuse = |variables: Vec<Variable>, constraints: Constraints, options: OptimizerOptions| {
        Optimization::new(case1(), variables, Objective::MaxTorqueRatio, constraints, options).unwrap_err()
    };
    let ok = || vec![Variable::new(Place::ComHeight, 0.6, 0.68)];
    let d = OptimizerOptions::default;
    assert!(matches!(refuse(vec![], Constraints::default(), d()), OptimizeError::NoVariable));
    // The start (z0 = 0.65) outside the bounds; inverted bounds; a NaN bound.
    for (min, max) in [(0.66, 0.7), (0.7, 0.6), (f64::NAN, 0.7)] {
        let e = refuse(vec![Variable::new(Place::ComHeight, min, max)], Constraints::default(), d());
        assert!(matches!(e, OptimizeError::Bounds { .. }), "{e}");
    }
    let twice = vec![Variable::new(Place::ComHeight, 0.6, 0.68), Variable::new(Place::ComHeight, 0.6, 0.7)];
    assert!(matches!(refuse(twice, Constraints::default(), d()), OptimizeError::Duplicate(_)));
    // A path's place on Case I's fixed ZMP.
    let e = refuse(vec![Variable::new(Place::ZmpPathX(0), -0.1, 0.1)], Constraints::default(), d());
    assert!(matches!(e, OptimizeError::Place { .. }), "{e}");
    let unknown = Constraints {
        joints: vec![JointLimitOverride {
            joint: "Tail".into(),
            lower: None,
            upper: None,
            effort: Some(1.0),
        }],
        ..Constraints::default()
    };
    assert!(matches!(refuse(ok(), unknown, d()), OptimizeError::UnknownJoint(j) if j == "Tail"));
    for options in [
        OptimizerOptions { max_evaluations: 0, ..d() },
        OptimizerOptions { initial_step: 0.0, ..d() },
        OptimizerOptions { tolerance: 0.5, ..d() },
    ] {
        assert!(matches!(refuse(ok(), Constraints::default(), options), OptimizeError::Number { .. }));
    }
    let e = refuse(ok(), Constraints { zmp_margin: Some(f64::INFINITY), ..Constraints::default() }, d());
    assert!(matches!(e, OptimizeError::Number { field: "zmp_margin", .. }), "{e}");
    // Sweeps: no axis, three, the same place twice.
    let axis = || SweepAxis::linspace(Place::Length, 0.1, 0.2, 2);
    for axes in [
        vec![],
        vec![axis(), axis()],
        vec![axis(), SweepAxis::linspace(Place::Duration, 0.4, 0.5, 2), axis()],
    ] {
        assert!(Sweep::new(case1(), axes, Constraints::default()).is_err());
    }
}

/// Restarts continue from the best trial: the first round is the optimization without
/// restarts, trial for trial, and later rounds can only improve on it.
#[test]
fn restarts_continue_from_the_best_trial() {
    let run = |restarts| {
        let o = small_optimization();
        let options = OptimizerOptions { max_evaluations: 40, tolerance: 0.02, restarts, ..o.options() };
        let o = Optimization::new(
            o.subject().clone(),
            o.variables().to_vec(),
            o.objective(),
            o.constraints().clone(),
            options,
        )
        .unwrap();
        optimize(&o).expect("the optimization runs").report
    };
    let (once, again) = (run(0), run(3));
    assert!(once.iterations < 40, "the first round stops by its tolerance: {}", once.status);
    assert_eq!(again.history[..once.history.len()], once.history[..], "the first round is the same");
    assert!(again.objective_value <= once.objective_value);
    assert!(again.iterations > once.iterations && again.iterations <= 40, "{}", again.status);
    // A restart begins at the best trial: it is not evaluated twice.
    let best = &again.history[..once.history.len()]
        .iter()
        .filter(|h| h.feasible())
        .min_by(|a, b| a.objective.unwrap().total_cmp(&b.objective.unwrap()))
        .unwrap()
        .values;
    assert_eq!(again.history.iter().filter(|h| &h.values == best).count(), 1);
}

/// A search seeded with an orbit's own unknowns finds that orbit again (the warm start of
/// every trial after the first).
#[test]
fn generate_from_a_seed_finds_the_same_orbit() {
    let p = case1();
    let (cold, unknowns) = generate_from(&p, None).unwrap();
    let (warm, again) = generate_from(&p, Some(&unknowns)).unwrap();
    assert!(rel_err(&unknowns, &again) < 1e-9);
    let v = |g: &GaitResult| g.periodic.as_ref().unwrap().end_state.velocity;
    assert!(rel_err(&v(&cold), &v(&warm)) < 1e-9);
}

/// A walk is optimized as a periodic gait is: its places set in every footstep (the double
/// support after every footstep but the last), the optimized walk the walk of its values.
/// Three footsteps of 0.15 m, three evaluations.
#[test]
fn a_walk_is_optimized_in_every_footstep() {
    let limits = StepLimits { max_length: 0.15, width: 0.15, max_turn: 0.3, first_foot: Stance::Left };
    let plan = FootstepPlan::straight(GroundPose::default(), 0.3, &limits).unwrap();
    let template = case1().steps()[0].clone();
    let walk =
        WalkProblem::builder(case1_robot().clone(), plan, template).double_support(0.2).build().unwrap();
    let variables =
        vec![Variable::new(Place::DoubleSupport, 0.1, 0.3), Variable::new(Place::ComHeight, 0.62, 0.66)];
    let options = OptimizerOptions { max_evaluations: 3, ..OptimizerOptions::default() };
    let o = Optimization::new(walk.clone(), variables, Objective::RmsTorque, Constraints::default(), options)
        .unwrap();
    let r = optimize(&o).expect("the walk optimization runs");
    assert_eq!(r.report.history[0].values, vec![0.2, 0.65]);
    assert!(r.report.objective_value <= r.report.start_objective);
    let optimized = r.problem.walk().expect("a walk");
    let (ds, z0) = (r.report.variables[0].value, r.report.variables[1].value);
    let n = optimized.steps().len();
    for (i, s) in optimized.steps().iter().enumerate() {
        assert_eq!(s.step.com_height, z0);
        // The last footstep's double support is the walk's final one, not a place.
        let expected = if i + 1 < n { ds } else { walk.steps()[i].double_support };
        assert_eq!(s.double_support, expected, "footstep {i}");
    }
    assert!(r.gait.walk.is_some());
    // Where a place is not: a walk's step length is its plan's; a periodic gait has no
    // double support.
    let e = Optimization::new(
        walk,
        vec![Variable::new(Place::Length, 0.1, 0.2)],
        Objective::Speed,
        Constraints::default(),
        OptimizerOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, OptimizeError::Place { .. }), "{e}");
    let e = Optimization::new(
        case1(),
        vec![Variable::new(Place::DoubleSupport, 0.0, 0.2)],
        Objective::Speed,
        Constraints::default(),
        OptimizerOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, OptimizeError::Place { .. }), "{e}");
}

/// One variable sets every step alike, so steps that hold different values have no single
/// start: refused (two steps of different CoM heights; a walk whose first footstep lasts
/// longer), not silently flattened.
#[test]
fn a_place_that_differs_between_steps_is_refused() {
    let mut second = case1().steps()[0].clone();
    second.com_height = 0.64;
    let two = GaitProblem::builder(case1_robot().clone())
        .steps(case1().steps()[0].clone(), second)
        .build()
        .unwrap();
    let variables = || vec![Variable::new(Place::ComHeight, 0.6, 0.68)];
    let e = Optimization::new(
        two.clone(),
        variables(),
        Objective::Speed,
        Constraints::default(),
        OptimizerOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("0.65 in the first step and 0.64"), "{e}");
    // Another place, the same in both steps, is fine.
    let ok = vec![Variable::new(Place::SwingHeight, 0.03, 0.06)];
    assert!(
        Optimization::new(two, ok, Objective::Speed, Constraints::default(), OptimizerOptions::default())
            .is_ok()
    );
    let limits = StepLimits { max_length: 0.15, width: 0.15, max_turn: 0.3, first_foot: Stance::Left };
    let plan = FootstepPlan::straight(GroundPose::default(), 0.3, &limits).unwrap();
    let template = case1().steps()[0].clone();
    let mut longer = template.clone();
    longer.duration = 0.6;
    let walk =
        WalkProblem::builder(case1_robot().clone(), plan, template).footstep(0, longer, 0.2).build().unwrap();
    let e = Sweep::new(walk, vec![SweepAxis::linspace(Place::Duration, 0.5, 0.6, 2)], Constraints::default())
        .unwrap_err();
    assert!(matches!(e, OptimizeError::Place { .. }), "{e}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Setting a place sets that number and no other: read back it is the value, and every
    /// other place reads as before.
    #[test]
    fn a_place_sets_one_number(value in -1.0f64..1.0, which in 0usize..11) {
        let places = [
            Place::Length, Place::Width, Place::Duration, Place::ComHeight, Place::ComBump,
            Place::SwingHeight, Place::PelvisRoll, Place::PelvisPitch, Place::ZmpX, Place::ZmpY,
            Place::Joint("LShoulderPitch".into()),
        ];
        let mut step = case1().steps()[0].clone();
        step.zmp = DesiredZmp::Fixed { x: 0.01, y: -0.01 };
        let before: Vec<f64> = places.iter().map(|p| p.read(&step).unwrap()).collect();
        places[which].set(&mut step, value).unwrap();
        for (k, p) in places.iter().enumerate() {
            let expected = if k == which { value } else { before[k] };
            prop_assert_eq!(p.read(&step).unwrap(), expected, "{}", p);
        }
    }
}
