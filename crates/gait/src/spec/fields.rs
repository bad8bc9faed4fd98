//! What each field of a spec accepts, in words (the same words as `specs/README.md`), for
//! the "accepted: ..." part of the messages.

/// (field pattern, what it accepts). A pattern is a field path with list indices written
/// `[]` and `*` for any one component.
const FIELDS: &[(&str, &str)] = &[
    ("", "a gait spec `GaitSpec(steps: [...], ...)` or `(steps: [...], ...)`; see specs/README.md"),
    ("name", "a non-empty string without `/`, `\\` or control characters (default: the file's stem)"),
    ("robot", "`Romeo` (the embedded ROMEO) or `Urdf(\"robot.urdf\")` (relative to the spec's folder)"),
    ("robot.0", "a string: the URDF path, relative to the spec's folder"),
    ("pelvis", "the name of a URDF link, in double quotes (default \"body\")"),
    (
        "soles",
        "`(left: SOLE, right: SOLE)`, SOLE = `Frame(\"link\")` or `Offset(link: \"link\", xyz: (x, y, z))`",
    ),
    ("soles.*", "`Frame(\"link\")` or `Offset(link: \"link\", xyz: (x, y, z))` [m]"),
    ("soles.*.0", "the name of a URDF link, in double quotes"),
    ("soles.*.link", "the name of a URDF link, in double quotes"),
    ("soles.*.xyz", "three finite numbers (x, y, z) [m], in the link's axes"),
    (
        "sole_polygon",
        "a list of at least 3 (x, y) vertices [m] in the left sole frame, counter-clockwise, convex, around the origin",
    ),
    ("sole_polygon[]", "a pair of finite numbers (x, y) [m]"),
    ("zmp_margin", "a finite number >= 0 [m] (default 0)"),
    ("model", "`Essential` | `Lip` (default `Essential`)"),
    ("phase", "`Time` | `Com` (default `Time`)"),
    ("first_stance", "`left` | `right` (lower case; default `right`)"),
    ("steps", "a list of 1 step (a symmetric gait) or 2 steps (S1, S2: an asymmetric gait)"),
    ("steps[]", "a step `(length: S, width: D, duration: T, com_height: z0, swing_height: hz, ...)`"),
    ("steps[].length", "a finite number >= 0 [m]"),
    ("steps[].width", "a finite number >= 0 [m]"),
    ("steps[].duration", "a finite number > 0 [s]"),
    ("steps[].com_height", "a finite number > 0 [m]"),
    ("steps[].swing_height", "a finite number >= 0 [m]"),
    ("steps[].foot_yaw_end", "a finite angle [rad] (default 0)"),
    ("steps[].foot_yaw_start", "`None` (default) or a finite angle [rad]: the previous step's foot_yaw_end"),
    ("steps[].com_bump", "a finite number [m] with com_height + com_bump > 0 (default 0)"),
    ("steps[].landing_velocity", "a finite number <= 0 [m/s] (default 0)"),
    ("steps[].swing", "`Cycloid` | `Polynomial` (default `Cycloid`)"),
    ("steps[].zmp", "`Fixed(x, y)` or `Path(x: (x0, x1), y: (y0, ym, y1))` [m] (default `Fixed(0.0, 0.0)`)"),
    ("steps[].zmp.*", "a finite number [m]"),
    ("steps[].zmp.x", "two finite numbers (x0, x1) [m]"),
    ("steps[].zmp.y", "three finite numbers (y0, ym, y1) [m]"),
    ("steps[].pelvis_end", "three finite angles (roll, pitch, yaw) [rad] (default (0, 0, 0))"),
    (
        "steps[].upper_body",
        "a list of (\"Joint\", Constant(q)) or (\"Joint\", Ramp(q0, q1)) [rad], each non-leg joint at most once",
    ),
    ("steps[].upper_body[]", "a pair (\"Joint\", Constant(q) | Ramp(q0, q1)) [rad]"),
    ("steps[].upper_body[].0", "the name of a moving, non-leg URDF joint, in double quotes"),
    ("steps[].upper_body[].1", "`Constant(q)` or `Ramp(q0, q1)` with finite angles [rad]"),
    ("impact", "`true` | `false` (default `false`)"),
    ("friction", "a finite number > 0 (default 0.7)"),
    ("gravity", "a finite number > 0 [m/s^2] (default 9.81)"),
    ("sample_period", "a finite number in (0, shortest step duration] [s] (default 0.001)"),
    ("output_steps", "a whole number >= 1 (default 4)"),
    (
        "solver",
        "`(rtol: .., atol: .., tolerance: .., max_iterations: .., segments: .., symmetry: .., time_budget: ..)`, every field optional",
    ),
    ("solver.rtol", "a finite number > 0 (default 1e-11)"),
    ("solver.atol", "a finite number > 0 (default 1e-12)"),
    ("solver.tolerance", "a finite number > 0 (default 1e-10)"),
    ("solver.max_iterations", "a whole number >= 1 (default 30)"),
    ("solver.segments", "a whole number from 1 to 1000 (default 4)"),
    ("solver.symmetry", "`Mirror` | `MirrorThenTwoStep` | `TwoStep` (default `MirrorThenTwoStep`)"),
    ("solver.time_budget", "a finite number > 0 [s]: the periodic search's wall-clock budget (default 10)"),
    (
        "fail_on",
        "`(zmp_outside: bool, contact: bool, joint_limits: bool, torque_limits: bool)`, every field optional",
    ),
    ("fail_on.*", "`true` | `false` (default `false`)"),
    ("mirror_pairs", "a list of (\"LeftJoint\", \"RightJoint\") pairs of URDF joint names"),
    ("mirror_pairs[]", "a pair of URDF joint names (\"LeftJoint\", \"RightJoint\")"),
    ("mirror_pairs[].*", "a URDF joint name, in double quotes"),
    (
        "draw",
        "`(top_view: bool, com_velocity: bool, ground_forces: bool, torques: bool, animation: bool)`, every field optional",
    ),
    ("draw.*", "`true` | `false` (default `true`)"),
    (
        "walk",
        "`(footsteps: PLAN, limits: (...), double_support: s, start_double_support: s, end_double_support: s, overrides: [...])`, every field but `footsteps` optional; leave `walk` out for a periodic gait",
    ),
    (
        "walk.footsteps",
        "`Explicit(start: .., steps: [(foot: left, x: .., y: .., yaw: ..), ...])`, `Straight(distance: m)`, `Arc(radius: m, angle: rad)`, `TurnInPlace(angle: rad)` or `Waypoints([(x, y), ...])`",
    ),
    ("walk.footsteps.distance", "a finite distance > 0 [m]"),
    ("walk.footsteps.radius", "a finite radius > limits.width / 2 [m]"),
    ("walk.footsteps.angle", "a finite, non-zero angle [rad] (positive: to the left)"),
    ("walk.footsteps.0", "a list of at least 2 (x, y) points [m], consecutive ones distinct"),
    ("walk.footsteps.0[]", "a pair of finite numbers (x, y) [m]"),
    ("walk.footsteps.0[].*", "a finite number [m]"),
    (
        "walk.footsteps.start",
        "`ZeroPose` (default: the soles as at the robot's zero pose), `Width(m)` or `Soles(left: (x: .., y: .., yaw: ..), right: (...))`",
    ),
    ("walk.footsteps.start.0", "a finite width > 0 [m]"),
    ("walk.footsteps.start.*", "a sole `(x: m, y: m, yaw: rad)`, the left one at +y of the right one"),
    ("walk.footsteps.start.*.*", "a finite number [m, or rad for yaw]"),
    (
        "walk.footsteps.steps",
        "a list of at least one footstep `(foot: left | right, x: m, y: m, yaw: rad)`, the feet alternating",
    ),
    (
        "walk.footsteps.steps[]",
        "a footstep `(foot: left | right, x: m, y: m, yaw: rad)` in the world, on its own side of the other sole",
    ),
    ("walk.footsteps.steps[].foot", "`left` | `right`, the feet alternating"),
    ("walk.footsteps.steps[].*", "a finite number [m, or rad for yaw; yaw default 0]"),
    (
        "walk.limits",
        "`(max_length: m, width: m, max_turn: rad, first_foot: left | right)`, every field optional (generated plans only)",
    ),
    ("walk.limits.max_length", "a finite number > 0 [m] (default: the template step's length)"),
    ("walk.limits.width", "a finite number > 0 [m] (default: the template step's width)"),
    ("walk.limits.max_turn", "a finite angle in (0, pi/2] [rad] (default 0.3)"),
    ("walk.limits.first_foot", "`left` | `right` (default `left`)"),
    ("walk.double_support", "a finite number >= 0 [s] (default 0.2; 0: the instantaneous exchange)"),
    ("walk.start_double_support", "a finite number > 0 [s] (default 1.0)"),
    ("walk.end_double_support", "a finite number > 0 [s] (default 1.0)"),
    (
        "walk.overrides",
        "a list of `(footstep: k, duration: .., double_support: .., com_height: .., ...)`, each footstep at most once",
    ),
    (
        "walk.overrides[]",
        "`(footstep: k, ...)` with any of duration, double_support, com_height, com_bump, swing_height, landing_velocity, swing, zmp, pelvis_end, upper_body",
    ),
    ("walk.overrides[].footstep", "a footstep index from 0 (a whole number)"),
    ("walk.overrides[].duration", "a finite number > 0 [s]"),
    ("walk.overrides[].double_support", "a finite number >= 0 [s] (not on the last footstep)"),
    ("walk.overrides[].com_height", "a finite number > 0 [m]"),
    ("walk.overrides[].com_bump", "a finite number [m] with com_height + com_bump > 0"),
    ("walk.overrides[].swing_height", "a finite number >= 0 [m]"),
    ("walk.overrides[].landing_velocity", "a finite number <= 0 [m/s]"),
    ("walk.overrides[].swing", "`Cycloid` | `Polynomial`"),
    ("walk.overrides[].zmp", "`Fixed(x, y)` or `Path(x: (x0, x1), y: (y0, ym, y1))` [m]"),
    ("walk.overrides[].zmp.*", "a finite number [m]"),
    ("walk.overrides[].pelvis_end", "three finite angles (roll, pitch, yaw) [rad]"),
    (
        "walk.overrides[].upper_body",
        "a list of (\"Joint\", Constant(q)) or (\"Joint\", Ramp(q0, q1)) [rad], each non-leg joint at most once",
    ),
    ("walk.overrides[].upper_body[]", "a pair (\"Joint\", Constant(q) | Ramp(q0, q1)) [rad]"),
    ("walk.overrides[].upper_body[].0", "the name of a moving, non-leg URDF joint, in double quotes"),
    ("walk.overrides[].upper_body[].1", "`Constant(q)` or `Ramp(q0, q1)` with finite angles [rad]"),
    (
        "optimize",
        "`(variables: [(place: \"name\", min: .., max: ..), ...], objective: .., constraints: (...), max_evaluations: n, initial_step: f, tolerance: f, restarts: n)`, every field but `variables` optional; not with `model: Lip`",
    ),
    (
        "optimize.variables",
        "a list of at least one `(place: \"name\", min: .., max: ..)`, each place at most once",
    ),
    ("optimize.variables[]", "a variable `(place: \"name\", min: .., max: ..)`"),
    (
        "optimize.variables[].place",
        "a place of the step in double quotes: \"length\", \"width\", \"duration\", \"com_height\", \"com_bump\", \"swing_height\", \"pelvis_end.roll\", \"pelvis_end.pitch\", \"zmp.x\", \"zmp.y\" (a Fixed ZMP), \"zmp.x0\", \"zmp.x1\", \"zmp.y0\", \"zmp.y1\", \"zmp.y2\" (a Path ZMP) or \"upper_body.<joint>\" (a moving joint off the legs), each at most once",
    ),
    (
        "optimize.variables[].min",
        "a finite number below `max`, at most the step's value, within the step field's own range",
    ),
    (
        "optimize.variables[].max",
        "a finite number above `min`, at least the step's value, within the step field's own range",
    ),
    ("optimize.objective", "`MaxTorqueRatio` | `RmsTorque` | `Energy` | `Speed` (default `MaxTorqueRatio`)"),
    ("optimize.max_evaluations", "a whole number from 1 to 10000 (default 150)"),
    ("optimize.initial_step", "a fraction of each variable's range in (0, 1] (default 0.2)"),
    ("optimize.tolerance", "a fraction of each variable's range in (0, initial_step) (default 0.001)"),
    ("optimize.restarts", "a whole number from 0 to 100 (default 3)"),
    (
        "sweep",
        "`(axes: [(place: \"name\", from: .., to: .., count: n), ...], constraints: (...))` with one or two axes; not with `walk` or `model: Lip`",
    ),
    (
        "sweep.axes",
        "one or two axes `(place: \"name\", from: .., to: .., count: n)` on different places, at most 10000 points in all",
    ),
    ("sweep.axes[]", "an axis `(place: \"name\", from: .., to: .., count: n)`"),
    (
        "sweep.axes[].place",
        "a place of the step in double quotes: \"length\", \"width\", \"duration\", \"com_height\", \"com_bump\", \"swing_height\", \"pelvis_end.roll\", \"pelvis_end.pitch\", \"zmp.x\", \"zmp.y\" (a Fixed ZMP), \"zmp.x0\", \"zmp.x1\", \"zmp.y0\", \"zmp.y1\", \"zmp.y2\" (a Path ZMP) or \"upper_body.<joint>\" (a moving joint off the legs), each at most once",
    ),
    ("sweep.axes[].from", "a finite number within the step field's own range"),
    ("sweep.axes[].to", "a finite number within the step field's own range"),
    ("sweep.axes[].count", "a whole number from 1 to 10000, the axes' counts multiplying to at most 10000"),
    (
        "*.constraints",
        "`(joint_limits: bool, effort_limits: bool, zmp_margin: m, friction: bool, swing_clearance: m, joints: [...])`, every field optional",
    ),
    ("*.constraints.*", "`true` | `false` (default `true`)"),
    ("*.constraints.zmp_margin", "`None` or a depth inside the sole in [-0.5, 0.5] [m] (default 0.02)"),
    ("*.constraints.swing_clearance", "`None` (default) or a height in [0, 1] [m]"),
    (
        "*.constraints.joints",
        "a list of `(joint: \"Name\", lower: rad, upper: rad, effort: N m)`, every field but `joint` optional, each joint at most once",
    ),
    (
        "*.constraints.joints[]",
        "`(joint: \"Name\", lower: rad, upper: rad, effort: N m)`, every field but `joint` optional",
    ),
    ("*.constraints.joints[].joint", "the name of a moving URDF joint, in double quotes"),
    (
        "*.constraints.joints[].lower",
        "a finite angle [rad] below the upper limit (the override's, or the URDF's)",
    ),
    (
        "*.constraints.joints[].upper",
        "a finite angle [rad] above the lower limit (the override's, or the URDF's)",
    ),
    ("*.constraints.joints[].effort", "a finite effort > 0 [N m]"),
];

/// Splits a rendered path into pattern components: `steps[1].zmp.x` -> `steps`, `[]`,
/// `zmp`, `x`.
fn components(path: &str) -> Vec<String> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let mut rest = part;
        while !rest.is_empty() {
            if let Some(after) = rest.strip_prefix('[') {
                out.push("[]".to_owned());
                rest = after.find(']').and_then(|i| after.get(i + 1..)).unwrap_or("");
            } else {
                let end = rest.find('[').unwrap_or(rest.len());
                out.push(rest.get(..end).unwrap_or("").to_owned());
                rest = rest.get(end..).unwrap_or("");
            }
        }
    }
    out
}

fn matches(pattern: &[String], path: &[String]) -> bool {
    pattern.len() == path.len() && pattern.iter().zip(path).all(|(p, c)| p == "*" || p == c)
}

/// What the field at `path` (or its nearest described parent) accepts.
pub(crate) fn accepted(path: &str) -> &'static str {
    let mut comps = components(path);
    comps.retain(|c| !c.is_empty());
    loop {
        // The most specific match: fewest wildcards.
        let found = FIELDS
            .iter()
            .filter(|(pattern, _)| {
                let mut p = components(pattern);
                p.retain(|c| !c.is_empty());
                matches(&p, &comps)
            })
            .min_by_key(|(pattern, _)| pattern.matches('*').count());
        if let Some((_, text)) = found {
            return text;
        }
        if comps.pop().is_none() {
            return "see specs/README.md";
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn describes_fields_and_parents() {
        assert_eq!(accepted("steps[1].duration"), "a finite number > 0 [s]");
        assert_eq!(accepted("steps[0].zmp.x.1"), "two finite numbers (x0, x1) [m]");
        assert_eq!(accepted("fail_on.contact"), "`true` | `false` (default `false`)");
        assert!(accepted("soles.left.xyz").contains("three finite numbers"));
        assert!(accepted("steps[0].bogus").starts_with("a step"));
        assert!(accepted("").starts_with("a gait spec"));
        assert!(accepted("[[[.").starts_with("a gait spec"));
        assert_eq!(accepted("sweep.constraints.friction"), "`true` | `false` (default `true`)");
        assert!(accepted("optimize.constraints.zmp_margin").contains("[-0.5, 0.5]"));
        assert!(accepted("optimize.constraints.joints[2].effort").starts_with("a finite effort"));
    }
}
