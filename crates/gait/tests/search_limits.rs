//! The periodic search's limits: the continuation never goes past the spec (lambda <= 1,
//! the returned gait is the spec's own), a search that cannot succeed ends within its time
//! budget saying so, and every failure keeps its root cause in the error chain.

mod common;

use common::problem;
use egait_gait::plan::plan_step;
use egait_gait::run::{GaitError, generate};
use egait_gait::search::{LambdaSchedule, find_orbit_within, step_defs};
use egait_gait::shooting::{Budget, SearchError};
use egait_kinematics::IkError;
use std::error::Error;
use std::time::Instant;

/// `specs/romeo_case3.ron` with a CoM bump of 0.035 m instead of 0.03 (Case III's
/// footprints and +-10 degree yaws, moving ZMP, impacts, arm and trunk ramps): the LIP seed
/// cannot even be evaluated, and the continuation finds the gait in 4 stages.
const NEEDS_CONTINUATION: &str = r#"(
    impact: true,
    solver: (symmetry: TwoStep),
    steps: [
        (length: 0.3, width: 0.15, duration: 0.5, com_height: 0.65, swing_height: 0.05,
            foot_yaw_end: -0.17453292519943295, com_bump: 0.035, landing_velocity: -0.2,
            swing: Polynomial, zmp: Path(x: (0.02, 0.10), y: (-0.01, 0.0, -0.01)),
            upper_body: [("TrunkYaw", Ramp(-0.25, 0.25)), ("NeckYaw", Ramp(0.25, -0.25)),
                ("RShoulderPitch", Ramp(1.8, 1.6)), ("RShoulderYaw", Constant(0.2)),
                ("RElbowRoll", Constant(1.9)), ("RElbowYaw", Constant(0.3)),
                ("LShoulderPitch", Ramp(1.6, 1.8)), ("LShoulderYaw", Constant(-0.2)),
                ("LElbowRoll", Constant(-1.9)), ("LElbowYaw", Constant(-0.3))]),
        (length: 0.2653, width: 0.2436, duration: 0.5, com_height: 0.65, swing_height: 0.05,
            foot_yaw_end: 0.17453292519943295, com_bump: 0.035, landing_velocity: -0.2,
            swing: Polynomial, zmp: Path(x: (0.02, 0.10), y: (-0.01, 0.0, -0.01)),
            upper_body: [("TrunkYaw", Ramp(-0.25, 0.25)), ("NeckYaw", Ramp(0.25, -0.25)),
                ("RShoulderPitch", Ramp(1.8, 1.6)), ("RShoulderYaw", Constant(0.2)),
                ("RElbowRoll", Constant(1.9)), ("RElbowYaw", Constant(0.3)),
                ("LShoulderPitch", Ramp(1.6, 1.8)), ("LShoulderYaw", Constant(-0.2)),
                ("LElbowRoll", Constant(-1.9)), ("LElbowYaw", Constant(-0.3))]),
    ],
)"#;

/// Case III as printed in the paper (ZMP behind the ankle, CoM bump 0.05 m): no periodic
/// orbit on this URDF, and the search used to burn 30-55 s finding that out.
const NO_ORBIT: &str = r#"(
    impact: true,
    solver: (symmetry: TwoStep),
    steps: [
        (length: 0.3, width: 0.15, duration: 0.5, com_height: 0.65, swing_height: 0.05,
            foot_yaw_end: -0.17453292519943295, com_bump: 0.05, landing_velocity: -0.2,
            swing: Polynomial, zmp: Path(x: (-0.02, -0.10), y: (0.01, 0.0, 0.01))),
        (length: 0.2653, width: 0.2436, duration: 0.5, com_height: 0.65, swing_height: 0.05,
            foot_yaw_end: 0.17453292519943295, com_bump: 0.05, landing_velocity: -0.2,
            swing: Polynomial, zmp: Path(x: (-0.02, -0.10), y: (0.01, 0.0, 0.01))),
    ],
)"#;

/// Every message of an error's chain, outermost first.
fn chain(e: &dyn Error) -> Vec<String> {
    let mut out = vec![e.to_string()];
    let mut cause = e.source();
    while let Some(c) = cause {
        out.push(c.to_string());
        cause = c.source();
    }
    out
}

#[test]
fn the_lambda_schedule_never_passes_one_and_ends_only_at_one() {
    // Every pattern of converged/failed stages (all 2^14 of 14 stages): each lambda asked
    // lies in [0, 1], above the last converged one, below the one that just failed (no
    // retry of the same problem), and the schedule says "done" only after lambda = 1
    // converged. (Before the fix, a failure at 1 after 0.875 asked for 1.125 and accepted
    // that gait, at 112.5% of the spec's refinements, as the spec's.)
    let mut ended_at_one = 0;
    for pattern in 0u32..(1 << 14) {
        let mut s = LambdaSchedule::new();
        for stage in 0..14 {
            let lambda = s.current();
            assert!((0.0..=1.0).contains(&lambda), "pattern {pattern:b}: lambda {lambda}");
            assert!(lambda >= s.reached(), "pattern {pattern:b}: {lambda} < {}", s.reached());
            if pattern >> stage & 1 == 1 {
                if s.converged().is_none() {
                    assert_eq!(lambda, 1.0, "pattern {pattern:b}: done at {lambda}");
                    ended_at_one += 1;
                    break;
                }
            } else {
                match s.failed() {
                    None => break,
                    Some(next) => assert!(
                        next < lambda && next > s.reached(),
                        "pattern {pattern:b}: {next} after {lambda} failed"
                    ),
                }
            }
        }
    }
    assert!(ended_at_one > 100, "only {ended_at_one} patterns reach 1");
}

#[test]
fn a_gait_found_by_continuation_meets_the_spec_s_own_targets() {
    // The spec's direct search from the LIP seed fails, so the continuation finds it: its
    // lambdas rise to exactly 1, never beyond, and the orbit's step definitions (ZMP path,
    // CoM bump, landing velocity, turn, pelvis targets) are those of the unscaled spec; each
    // converged step was planned from exactly those definitions.
    let problem = problem(NEEDS_CONTINUATION);
    let robot = problem.robot();
    // A generous budget: the point is where the continuation ends, not how fast.
    let orbit = find_orbit_within(&problem, Budget::new(300.0))
        .unwrap_or_else(|e| panic!("{}", chain(&e).join("\n  caused by: ")));
    assert!(!orbit.continuation.is_empty(), "the direct search converged: this spec proves nothing");
    assert!(orbit.continuation.iter().all(|&l| (0.0..=1.0).contains(&l)), "{:?}", orbit.continuation);
    assert!(orbit.continuation.windows(2).all(|w| w[0] < w[1]), "{:?}", orbit.continuation);
    assert_eq!(orbit.continuation.last(), Some(&1.0));
    let defs = step_defs(&problem);
    assert_eq!(orbit.defs, defs.to_vec());
    for (k, step) in orbit.solved.steps.iter().enumerate() {
        let task = &robot.stance(defs[k].stance).task;
        let end = [
            orbit.solved.unknowns[16 * k],
            orbit.solved.unknowns[16 * k + 1],
            orbit.solved.unknowns[16 * k + 2],
            orbit.solved.unknowns[16 * k + 3],
        ];
        let plan = plan_step(&defs[k], task, &step.exchange.post, end).unwrap();
        assert_eq!(step.plan, plan, "step {k} was not planned from the spec's own step");
    }
    assert!(orbit.solved.residual <= problem.solver().tolerance);
}

#[test]
fn a_search_that_cannot_succeed_ends_within_its_budget_and_says_so() {
    // With a 2 s budget, the printed Case III (no orbit) fails as out of time, naming the
    // budget's field, the best residual and how far the continuation got, and chaining why
    // the direct search failed. Wall time is asserted with a generous bound (budget + 15 s:
    // the final evaluation and a loaded CI machine); the real figure is in the report.
    let problem = problem(NO_ORBIT);
    let started = Instant::now();
    let err = find_orbit_within(&problem, Budget::new(2.0)).unwrap_err();
    let elapsed = started.elapsed().as_secs_f64();
    assert!(elapsed < 17.0, "{elapsed} s");
    let SearchError::OutOfTime { budget, best_residual, .. } = &err else {
        panic!("not out of time: {}", chain(&err).join("\n  caused by: "))
    };
    assert_eq!(*budget, 2.0);
    let text = err.to_string();
    // NaN only when the budget ran out between two continuation stages.
    assert!(best_residual.is_nan() || *best_residual > 0.0, "{text}");
    assert!(text.contains("within the 2 s budget (solver.time_budget)"), "{text}");
    assert!(text.contains("raise solver.time_budget to search longer"), "{text}");
    assert!(text.contains("best residual") || text.contains("no residual evaluated yet"), "{text}");
    assert!(chain(&err).len() >= 2, "no cause chained: {text}");
}

#[test]
fn a_spent_budget_stops_the_search_before_the_continuation() {
    // A budget already spent stops after the seed's evaluation, with no continuation.
    match find_orbit_within(&problem(common::CASE1), Budget::new(0.0)) {
        Err(SearchError::OutOfTime { reached: None, .. }) => {}
        other => panic!("{other:?}"),
    }
}

#[test]
fn an_unreachable_com_height_fails_with_the_ik_s_reason_in_the_chain() {
    // Case I at com_height 0.70 m (below the straight-leg CoM height, so no check rejects
    // it, but out of reach with the legs spread 0.3 m apart): the failure's chain reaches
    // the IK error, which names com_z and its residual, and the near-singular knee.
    let text = common::CASE1.replace("com_height: 0.65", "com_height: 0.70");
    let err = generate(&problem(&text)).unwrap_err();
    assert!(matches!(err, GaitError::Search(_)), "{err}");
    let messages = chain(&err);
    let mut ik = None;
    let mut cause: Option<&dyn Error> = Some(&err);
    while let Some(c) = cause {
        if let Some(e) =
            c.downcast_ref::<IkError>().or_else(|| c.downcast_ref::<Box<IkError>>().map(|b| &**b))
        {
            ik = Some(e.clone());
        }
        cause = c.source();
    }
    let ik = ik.unwrap_or_else(|| panic!("no IK error in the chain:\n{}", messages.join("\n  caused by: ")));
    assert_eq!(ik.coordinate_name, "com_z", "{}", messages.join("\n  caused by: "));
    let all = messages.join("\n");
    assert!(all.contains("com_z") && all.contains("KneePitch"), "{all}");
}
