//! A starter gait for a robot just analysed: modest numbers scaled by the robot's own size,
//! chosen so that the periodic search converges without edits on robots from 1 m (iCub) to
//! 1.7 m (Talos) tall. Each figure says why it is what it is.

use super::{RobotAnalysis, SetupError};

/// The CoM height of the starter gait, as a fraction of the straight-leg CoM height: the
/// knees stay bent (a straight knee is a singular IK), with room for the stance leg to reach
/// the CoM at both ends of the step.
pub const COM_HEIGHT_RATIO: f64 = 0.93;

/// Step length per metre of leg (hip height above the sole): a short step, well inside what
/// the bent legs reach.
pub const LENGTH_PER_LEG: f64 = 0.2;

/// Step duration in time constants of the inverted pendulum sqrt(z0 / g): an unhurried step
/// (ROMEO's Case I takes 1.9; longer steps make the step map more unstable).
pub const DURATION_PER_TIME_CONSTANT: f64 = 2.5;

/// Swing-sole height at mid-step per metre of leg: clear of the ground, not a march.
pub const SWING_PER_LEG: f64 = 0.06;

/// The gait figures of a starter spec.
#[derive(Clone, Debug, PartialEq)]
pub struct StarterGait {
    /// CoM height z0 \[m\]: [`COM_HEIGHT_RATIO`] of the straight-leg height, to the mm below.
    pub com_height: f64,
    /// Step width D \[m\]: the foot separation at the zero pose (legs parallel).
    pub width: f64,
    /// Step length S \[m\].
    pub length: f64,
    /// Step duration T \[s\].
    pub duration: f64,
    /// Swing height hz \[m\].
    pub swing_height: f64,
}

fn round_to(v: f64, step: f64) -> f64 {
    (v / step).round() * step
}

/// The starter gait of `setup` for gravity `g` \[m/s^2\]; refused when the straight-leg
/// CoM height is not a positive finite number (a robot upside down or below its soles at
/// the zero pose): no CoM height can be scaled from it.
pub fn starter_gait(setup: &RobotAnalysis, g: f64) -> Result<StarterGait, SetupError> {
    let straight = setup.straight_leg_com_height;
    if !(straight.is_finite() && straight > 0.0) {
        return Err(SetupError::ComNotAboveSoles { height: straight });
    }
    let com_height = (COM_HEIGHT_RATIO * setup.straight_leg_com_height * 1000.0).floor() / 1000.0;
    let leg = setup.leg_length.max(0.1);
    let time_constant = (com_height / g).sqrt();
    Ok(StarterGait {
        com_height,
        width: round_to(setup.foot_separation, 0.001),
        length: round_to(LENGTH_PER_LEG * leg, 0.01).max(0.02),
        duration: round_to(DURATION_PER_TIME_CONSTANT * time_constant, 0.05).max(0.2),
        swing_height: round_to(SWING_PER_LEG * leg, 0.005).max(0.01),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::setup::analyse;
    use egait_rbd::{robots::ROMEO_URDF, urdf::UrdfRobot};

    #[test]
    fn romeo_starter_gait_is_below_straight_legs_and_close_to_the_papers_case() {
        // Proves the scaling gives a gait of the paper's order on ROMEO (Case I: z0 0.65 m,
        // S 0.3 m, T 0.5 s, hz 0.05 m), with the CoM below the straight-leg height.
        let s = analyse(&UrdfRobot::from_str(ROMEO_URDF).unwrap()).unwrap();
        let g = starter_gait(&s, 9.81).unwrap();
        assert!(g.com_height < s.straight_leg_com_height && g.com_height > 0.6, "{g:?}");
        assert!(g.length > 0.05 && g.length <= 0.3, "{g:?}");
        assert!(g.duration >= 0.4 && g.duration <= 1.0, "{g:?}");
        assert!(g.swing_height >= 0.01 && g.swing_height <= 0.06, "{g:?}");
        assert!((g.width - s.foot_separation).abs() <= 5e-4);
    }

    #[test]
    fn a_com_not_above_the_soles_is_a_setup_error() {
        // Proves a straight-leg CoM height that is zero, negative or not finite (a robot
        // whose zero pose stands it on its head) is a SetupError, not a spec that fails its
        // own load-back.
        let mut s = analyse(&UrdfRobot::from_str(ROMEO_URDF).unwrap()).unwrap();
        for h in [0.0, -0.7, f64::NAN, f64::INFINITY] {
            s.straight_leg_com_height = h;
            let e = starter_gait(&s, 9.81).unwrap_err();
            assert!(matches!(e, SetupError::ComNotAboveSoles { .. }), "{e}");
            assert!(e.to_string().contains("not a positive height"), "{e}");
        }
    }
}
