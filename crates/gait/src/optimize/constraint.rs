//! The constraints' margins: each one a number >= 0 when it is met, made dimensionless so
//! that COBYLA, which weighs every constraint alike, sees a 1 cm ZMP margin, a tenth of a
//! radian to a joint limit and a tenth of an effort limit as comparable.

use super::Constraints;
use super::limits::JointLimitTable;
use super::measure::Measures;

/// What a tenth of a unit of margin is, per kind of constraint.
const ANGLE_SCALE: f64 = 0.1;
/// \[m\]: a ZMP margin or a swing clearance.
const LENGTH_SCALE: f64 = 0.01;

/// One constraint's state.
#[derive(Clone, Debug, PartialEq)]
pub struct ConstraintMargin {
    /// What it holds: `effort <joint>`, `position <joint>`, `zmp_margin`, `friction`,
    /// `normal_force`, `swing_clearance`.
    pub name: String,
    /// The measured value: a torque ratio, a distance to a limit \[rad\], a depth \[m\], a
    /// friction ratio, a force \[N\], a height \[m\].
    pub value: f64,
    /// The bound it is held to (an upper bound for ratios, a lower one otherwise).
    pub bound: f64,
    /// The dimensionless margin COBYLA sees: >= 0 when met.
    pub margin: f64,
}

impl ConstraintMargin {
    /// Whether it is met.
    #[must_use]
    pub fn satisfied(&self) -> bool {
        self.margin >= 0.0
    }
}

/// The names of the constraints, in the order [`margins`] returns them.
pub(super) fn names(c: &Constraints, limits: &JointLimitTable) -> Vec<String> {
    let mut names = Vec::new();
    if c.effort_limits {
        for (j, e) in limits.effort.iter().enumerate() {
            if e.is_some() {
                names.push(format!("effort {}", limits.names[j]));
            }
        }
    }
    if c.joint_limits {
        for (j, p) in limits.position.iter().enumerate() {
            if p.is_some() {
                names.push(format!("position {}", limits.names[j]));
            }
        }
    }
    if c.zmp_margin.is_some() {
        names.push("zmp_margin".into());
    }
    if c.friction {
        names.push("friction".into());
        names.push("normal_force".into());
    }
    if c.swing_clearance.is_some() {
        names.push("swing_clearance".into());
    }
    names
}

/// Each constraint's margin on `m`, `weight` the robot's weight \[N\] (the normal force's
/// scale) and `mu` the friction coefficient.
pub(super) fn margins(
    c: &Constraints,
    limits: &JointLimitTable,
    m: &Measures,
    weight: f64,
    mu: f64,
) -> Vec<ConstraintMargin> {
    let mut out = Vec::new();
    let mut push = |name: String, value: f64, bound: f64, margin: f64| {
        out.push(ConstraintMargin { name, value, bound, margin });
    };
    if c.effort_limits {
        for (j, r) in m.effort_ratio.iter().enumerate() {
            if let Some(r) = *r {
                push(format!("effort {}", limits.names[j]), r, 1.0, 1.0 - r);
            }
        }
    }
    if c.joint_limits {
        for (j, d) in m.position_margin.iter().enumerate() {
            if let Some(d) = *d {
                push(format!("position {}", limits.names[j]), d, 0.0, d / ANGLE_SCALE);
            }
        }
    }
    if let Some(required) = c.zmp_margin {
        push("zmp_margin".into(), m.zmp_depth, required, (m.zmp_depth - required) / LENGTH_SCALE);
    }
    if c.friction {
        push("friction".into(), m.friction_ratio, mu, 1.0 - m.friction_ratio / mu);
        push("normal_force".into(), m.fz_min, 0.0, m.fz_min / weight);
    }
    if let Some(h) = c.swing_clearance {
        push("swing_clearance".into(), m.swing_min_height, h, (m.swing_min_height - h) / LENGTH_SCALE);
    }
    out
}
