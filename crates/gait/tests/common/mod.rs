//! Shared helpers of the gait tests: ROMEO, the gait specs the tests run (written here, not
//! read from `specs/`, so that editing a shipped spec cannot change what a test proves), and
//! a property runner that records and prints the worst value of every check.
#![allow(dead_code)]

use egait_gait::problem::GaitProblem;
use egait_gait::robot::{RobotSetup, WalkingRobot};
use egait_gait::spec::GaitSpec;
use std::sync::OnceLock;

// ---------------------------------------------------------------------------------------
// Robot and specs
// ---------------------------------------------------------------------------------------

/// ROMEO, parsed once (the workspace's fixture).
#[allow(unused_imports)]
pub use egait_test_support::romeo;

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
// Positioned refusals
// ---------------------------------------------------------------------------------------

/// 1-based (line, column) of the first `needle` in `text`.
pub fn position(text: &str, needle: &str) -> (usize, usize) {
    let at = text.find(needle).unwrap_or_else(|| panic!("{needle:?} not in\n{text}"));
    let before = &text[..at];
    (before.matches('\n').count() + 1, before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1)
}

/// The error of `text` loaded as `file`, which must be bad input (exit 2) naming `field` at
/// the first `needle`, say what is accepted and contain every one of `parts`; its message.
pub fn refused_in(file: &str, text: &str, field: &str, needle: &str, parts: &[&str]) -> String {
    let e = match egait_gait::spec::load_spec_str(text, file) {
        Ok(_) => panic!("expected `{field}` refused in\n{text}"),
        Err(e) => e,
    };
    let message = e.to_string();
    assert_eq!(e.exit_code(), 2);
    assert_eq!(e.field(), Some(field), "{message}");
    let (line, column) = position(text, needle);
    assert_eq!(e.position(), Some((line, column)), "{message}");
    assert!(message.starts_with(&format!("{file}:{line}:{column}: `{field}`")), "{message}");
    assert!(message.contains("; accepted: "), "{message}");
    for p in parts {
        assert!(message.contains(p), "{p:?} missing from:\n{message}");
    }
    message
}

// The property runner, [`Worst`] and the error measures are the workspace's
// (`egait-test-support`).
// Not every test file uses every helper.
#[allow(unused_imports)]
pub use egait_test_support::{Worst, abs_err, max_abs, rel_err, run_property};
