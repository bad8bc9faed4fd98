//! The paper's Case I on ROMEO, typed (section 6.1, Tables 1-2): a reference problem for
//! tests, benchmarks and comparisons (`specs/romeo_case1.ron` is the same gait as a spec).

use super::step::{JointTarget, Step};

/// Case I's upper body (Table 2, k_i): joint and its constant value \[rad\]; every other
/// non-leg joint stays at 0.
pub const CASE1_UPPER_BODY: [(&str, f64); 6] = [
    ("RShoulderPitch", 1.7),
    ("RShoulderYaw", 0.2),
    ("RElbowYaw", 0.05),
    ("LShoulderPitch", 1.7),
    ("LShoulderYaw", -0.2),
    ("LElbowYaw", -0.05),
];

/// The paper's x-* for Case I, `[x, y, xdot, ydot]` just before the exchange, right stance
/// (section 6.1.3).
pub const CASE1_END_STATE: [f64; 4] = [0.147532, 0.075440, 0.663698, 0.189616];

/// Case I's step (Table 1: S = 0.3 m, D = 0.15 m, T = 0.5 s, z0 = 0.65 m, hz = 0.05 m;
/// cycloids, the ZMP at the stance origin) with Table 2's upper body, for ROMEO's joint names.
///
/// ```
/// let step = egait_gait::problem::paper::case1_step();
/// assert_eq!((step.length, step.width, step.duration), (0.3, 0.15, 0.5));
/// assert_eq!(step.upper_body.len(), 6);
/// ```
#[must_use]
pub fn case1_step() -> Step {
    CASE1_UPPER_BODY.iter().fold(Step::new(0.3, 0.15, 0.5, 0.65, 0.05), |step, &(joint, q)| {
        step.with_joint(joint, JointTarget::Constant(q))
    })
}
