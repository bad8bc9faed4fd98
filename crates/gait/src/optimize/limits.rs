//! The joint limits an optimization or a sweep holds a gait to: the URDF's, overridden per
//! joint where the user says (a tighter effort for a motor that runs hot, a narrower range
//! around a cable).

use crate::robot::WalkingRobot;

/// One joint's limits replaced (a `None` keeps the URDF's).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "spec", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "spec", serde(deny_unknown_fields))]
pub struct JointLimitOverride {
    /// The joint's URDF name.
    pub joint: String,
    /// Lower position limit \[rad\].
    #[cfg_attr(feature = "spec", serde(default))]
    pub lower: Option<f64>,
    /// Upper position limit \[rad\].
    #[cfg_attr(feature = "spec", serde(default))]
    pub upper: Option<f64>,
    /// Effort limit \[N m\].
    #[cfg_attr(feature = "spec", serde(default))]
    pub effort: Option<f64>,
}

/// Every joint's limits in URDF order: position range and effort, `None` where the URDF has
/// none (a continuous joint, an effort of 0).
#[derive(Clone, Debug, PartialEq)]
pub struct JointLimitTable {
    /// Joint names.
    pub names: Vec<String>,
    /// (lower, upper) \[rad\].
    pub position: Vec<Option<(f64, f64)>>,
    /// Effort \[N m\].
    pub effort: Vec<Option<f64>>,
}

impl JointLimitTable {
    /// The robot's URDF limits with `overrides` applied; the name of an override's joint
    /// that the robot does not have is the error.
    pub fn new(robot: &WalkingRobot, overrides: &[JointLimitOverride]) -> Result<JointLimitTable, String> {
        let model = robot.left.task.model();
        let names: Vec<String> = model.joint_names().map(str::to_owned).collect();
        let mut position: Vec<_> =
            model.joints().iter().map(|j| j.limits.map(|l| (l.lower, l.upper))).collect();
        let mut effort: Vec<_> =
            model.joints().iter().map(|j| j.limits.map(|l| l.effort).filter(|&e| e > 0.0)).collect();
        for o in overrides {
            let j = names.iter().position(|n| *n == o.joint).ok_or_else(|| o.joint.clone())?;
            if o.lower.is_some() || o.upper.is_some() {
                let (lo, hi) = position[j].unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
                position[j] = Some((o.lower.unwrap_or(lo), o.upper.unwrap_or(hi)));
            }
            if let Some(e) = o.effort {
                effort[j] = Some(e);
            }
        }
        Ok(JointLimitTable { names, position, effort })
    }
}
