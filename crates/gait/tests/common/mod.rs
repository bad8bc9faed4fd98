//! Shared helpers of the gait tests: ROMEO, the gait specs the tests run (written here, not
//! read from `specs/`, so that editing a shipped spec cannot change what a test proves), and
//! a property runner that records and prints the worst value of every check.
#![allow(dead_code)]

use egait_gait::problem::GaitProblem;
use egait_gait::robot::{RobotSetup, WalkingRobot};
use egait_gait::spec::GaitSpec;
use egait_rbd::urdf::UrdfRobot;
use proptest::strategy::Strategy;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::fmt::Write;
use std::sync::OnceLock;

// ---------------------------------------------------------------------------------------
// Robot and specs
// ---------------------------------------------------------------------------------------

/// ROMEO, parsed once.
pub fn romeo() -> &'static UrdfRobot {
    static ROBOT: OnceLock<UrdfRobot> = OnceLock::new();
    ROBOT.get_or_init(|| UrdfRobot::from_str(egait_rbd::robots::ROMEO_URDF).expect("ROMEO parses"))
}

/// The paper's Case I (section 6.1, Tables 1-2): time phase, cycloids, no impact, ZMP fixed
/// at the stance origin, constant CoM height, fixed upper body.
pub const CASE1: &str = r#"(
    steps: [(length: 0.3, width: 0.15, duration: 0.5, com_height: 0.65, swing_height: 0.05,
        upper_body: [("RShoulderPitch", Constant(1.7)), ("RShoulderYaw", Constant(0.2)),
            ("RElbowYaw", Constant(0.05)), ("LShoulderPitch", Constant(1.7)),
            ("LShoulderYaw", Constant(-0.2)), ("LElbowYaw", Constant(-0.05))])],
)"#;

/// The paper's Case II (section 6.2): virtual constraints (phase = CoM x), polynomials, a
/// CoM bump, the swing foot landing at -0.2 m/s with a rigid impact; Table 2's Case II
/// upper body.
pub const CASE2: &str = r#"(
    phase: Com,
    impact: true,
    steps: [(length: 0.3, width: 0.15, duration: 0.5, com_height: 0.65, swing_height: 0.05,
        com_bump: 0.05, landing_velocity: -0.2, swing: Polynomial,
        upper_body: [("NeckPitch", Constant(0.37)), ("RShoulderPitch", Constant(-1.26)),
            ("RShoulderYaw", Constant(0.17)), ("RElbowRoll", Constant(0.38)),
            ("RElbowYaw", Constant(1.52)), ("RWristYaw", Constant(0.4)),
            ("RWristPitch", Constant(0.18)), ("LShoulderPitch", Constant(-1.26)),
            ("LShoulderYaw", Constant(-0.17)), ("LElbowRoll", Constant(-0.38)),
            ("LElbowYaw", Constant(-1.52)), ("LWristYaw", Constant(-0.4)),
            ("LWristPitch", Constant(0.18))])],
)"#;

/// A turning two-step gait after the paper's Case III (section 6.3): S1 on the right foot
/// lands the left foot yawed by -10 deg, S2 (written for a right stance, run mirrored on the
/// left foot) lands the right foot at +10 deg of its written image, a moving ZMP, impacts.
/// The CoM bump is 0.02 m (the paper's 0.05 is beyond ROMEO's reach on this URDF).
pub const TURN: &str = r#"(
    impact: true,
    output_steps: 5,
    solver: (symmetry: TwoStep),
    steps: [
        (length: 0.3, width: 0.15, duration: 0.5, com_height: 0.65, swing_height: 0.05,
            foot_yaw_end: -0.1745, com_bump: 0.02, landing_velocity: -0.2, swing: Polynomial,
            zmp: Path(x: (0.02, 0.10), y: (0.01, 0.0, 0.01))),
        (length: 0.2653, width: 0.2436, duration: 0.5, com_height: 0.65, swing_height: 0.05,
            foot_yaw_end: 0.1745, com_bump: 0.02, landing_velocity: -0.2, swing: Polynomial,
            zmp: Path(x: (0.02, 0.10), y: (0.01, 0.0, 0.01))),
    ],
)"#;

/// A spec from RON text.
pub fn spec(text: &str) -> GaitSpec {
    ron::from_str(text).unwrap_or_else(|e| panic!("test spec does not parse: {e}"))
}

/// ROMEO set up for walking as every test spec here describes it (soles `l_sole`/`r_sole`,
/// pelvis `body`), shared.
pub fn case1_robot() -> &'static std::sync::Arc<WalkingRobot> {
    static ROBOT: OnceLock<std::sync::Arc<WalkingRobot>> = OnceLock::new();
    ROBOT.get_or_init(|| WalkingRobot::new(romeo(), &RobotSetup::romeo()).expect("ROMEO walks").into())
}

/// The problem of a spec on the shared ROMEO ([`case1_robot`]; the spec must keep ROMEO's
/// default set-up).
pub fn problem_of(spec: &GaitSpec) -> GaitProblem {
    assert_eq!(spec.robot_setup(), RobotSetup::romeo(), "problem_of shares the default ROMEO set-up");
    spec.problem_on(case1_robot().clone()).unwrap_or_else(|e| panic!("test spec is not a problem: {e}"))
}

/// The problem of RON text on the shared ROMEO.
pub fn problem(text: &str) -> GaitProblem {
    problem_of(&spec(text))
}

// ---------------------------------------------------------------------------------------
// Property runner
// ---------------------------------------------------------------------------------------

/// Worst value of every named check of one property: (worst, bound, true for a lower bound).
#[derive(Default)]
pub struct Worst(RefCell<BTreeMap<&'static str, (f64, f64, bool)>>);

impl Worst {
    /// Records `err` for check `what`; fails the case when it exceeds `tol` (or is NaN).
    pub fn check(&self, what: &'static str, err: f64, tol: f64, context: &str) -> Result<(), TestCaseError> {
        {
            let mut map = self.0.borrow_mut();
            let entry = map.entry(what).or_insert((0.0, tol, false));
            if err > entry.0 || err.is_nan() {
                entry.0 = err;
            }
        }
        if err <= tol {
            Ok(())
        } else {
            Err(TestCaseError::fail(format!("{what}: {err:e} > tolerance {tol:e} ({context})")))
        }
    }

    /// Records `value` for check `what` (a report only, no bound).
    pub fn record(&self, what: &'static str, value: f64) {
        let mut map = self.0.borrow_mut();
        let entry = map.entry(what).or_insert((0.0, f64::NAN, false));
        if value > entry.0 || value.is_nan() {
            entry.0 = value;
        }
    }
}

/// Runs `body` on `cases` values of `strategy`, then prints the worst value of every check
/// (visible with `--nocapture`) and fails with the first failing case, shrunk.
pub fn run_property<S: Strategy>(
    name: &str,
    cases: u32,
    strategy: S,
    body: impl Fn(S::Value, &Worst) -> Result<(), TestCaseError>,
) {
    let mut runner = TestRunner::new(Config { cases, failure_persistence: None, ..Config::default() });
    let worst = Worst::default();
    let result = runner.run(&strategy, |value| body(value, &worst));
    let mut report = format!("[{name}] {cases} cases");
    for (what, (value, bound, _)) in worst.0.borrow().iter() {
        if bound.is_nan() {
            write!(report, "\n    {what:<58} max {value:.3e}").unwrap();
        } else {
            write!(report, "\n    {what:<58} worst {value:.3e}  (tolerance {bound:.1e})").unwrap();
        }
    }
    println!("{report}");
    if let Err(e) = result {
        panic!("{name}: {e}");
    }
}

// ---------------------------------------------------------------------------------------
// Numerics
// ---------------------------------------------------------------------------------------

/// max |a - b| / max(1, max |a|, max |b|): relative, with an absolute floor of one unit.
pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = a.iter().chain(b).fold(1.0_f64, |s, x| s.max(x.abs()));
    abs_err(a, b) / scale
}

/// max |a - b|.
pub fn abs_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).fold(0.0_f64, |e, (x, y)| e.max((x - y).abs()))
}

/// max |a|.
pub fn max_abs(a: &[f64]) -> f64 {
    a.iter().fold(0.0_f64, |s, x| s.max(x.abs()))
}
