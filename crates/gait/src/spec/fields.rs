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
    }
}
