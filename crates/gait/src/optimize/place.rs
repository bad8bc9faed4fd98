//! Where a decision variable lives in a step: a [`Place`], named as the RON spec names the
//! field (`com_height`, `pelvis_end.pitch`, `zmp.x`, `upper_body.RShoulderPitch`...), so
//! that a spec, a summary and a sweep's CSV all say the same thing.

use crate::problem::{DesiredZmp, JointTarget, Step};
use std::fmt;

/// A number of a step that an optimization or a sweep varies. In a gait of two distinct
/// steps, it is set in both.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Place {
    /// Step length S \[m\] (`length`).
    Length,
    /// Step width D \[m\] (`width`).
    Width,
    /// Step duration T \[s\] (`duration`).
    Duration,
    /// CoM height z0 \[m\] (`com_height`).
    ComHeight,
    /// Mid-step CoM bump alpha_z \[m\] (`com_bump`; polynomial swing).
    ComBump,
    /// Swing height hz \[m\] (`swing_height`).
    SwingHeight,
    /// Pelvis roll at the end of the step \[rad\] (`pelvis_end.roll`).
    PelvisRoll,
    /// Pelvis pitch at the end of the step \[rad\] (`pelvis_end.pitch`).
    PelvisPitch,
    /// A fixed desired ZMP's x \[m\] (`zmp.x`).
    ZmpX,
    /// A fixed desired ZMP's y \[m\] (`zmp.y`).
    ZmpY,
    /// A ZMP path's x at the start (`zmp.x0`) or the end (`zmp.x1`) \[m\].
    ZmpPathX(usize),
    /// A ZMP path's y at the start (`zmp.y0`), mid-step (`zmp.y1`) or end (`zmp.y2`) \[m\].
    ZmpPathY(usize),
    /// The double support after every footstep but the last \[s\] (`double_support`; a
    /// walk's).
    DoubleSupport,
    /// An upper-body joint's value at the end of the step \[rad\]
    /// (`upper_body.<joint>`): a `Constant` target stays constant, a `Ramp(k0, kf)` moves
    /// its kf (an arm swing), a joint without a target gets a constant one.
    Joint(String),
}

/// Why a place cannot be read or set in a step.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlaceError {
    /// Not a place's name.
    #[error(
        "unknown place {0:?}: expected length, width, duration, com_height, com_bump, swing_height, \
         pelvis_end.roll, pelvis_end.pitch, zmp.x, zmp.y, zmp.x0, zmp.x1, zmp.y0, zmp.y1, zmp.y2, \
         double_support (a walk's) or upper_body.<joint>"
    )]
    Unknown(String),
    /// The place does not exist in this kind of gait: a walk's step length and width are
    /// its footstep plan's, a periodic gait has no double support.
    #[error("{place}: {reason}")]
    NotInThisGait {
        /// The place.
        place: String,
        /// Why.
        reason: &'static str,
    },
    /// The steps (or footsteps) hold different values: one variable sets them all alike,
    /// so it has no single start value.
    #[error(
        "{place} is {first} in the first step and {other} in another: one variable sets every step alike"
    )]
    Differs {
        /// The place.
        place: String,
        /// The first step's value.
        first: f64,
        /// Another step's.
        other: f64,
    },
    /// The step's ZMP has the other form (a fixed point for `zmp.x0`, a path for `zmp.x`).
    #[error("{place} needs a {needs} desired ZMP; the step has a {has} one")]
    ZmpForm {
        /// The place.
        place: String,
        /// What it needs.
        needs: &'static str,
        /// What the step has.
        has: &'static str,
    },
}

impl Place {
    /// The place named `name`.
    ///
    /// ```
    /// use egait_gait::optimize::Place;
    /// assert_eq!(Place::parse("pelvis_end.pitch"), Ok(Place::PelvisPitch));
    /// assert_eq!(Place::parse("upper_body.LShoulderPitch"), Ok(Place::Joint("LShoulderPitch".into())));
    /// assert_eq!(Place::parse("zmp.y2").unwrap().to_string(), "zmp.y2");
    /// assert!(Place::parse("zmp.y3").is_err());
    /// ```
    pub fn parse(name: &str) -> Result<Place, PlaceError> {
        let place = match name {
            "length" => Place::Length,
            "width" => Place::Width,
            "duration" => Place::Duration,
            "com_height" => Place::ComHeight,
            "com_bump" => Place::ComBump,
            "swing_height" => Place::SwingHeight,
            "pelvis_end.roll" => Place::PelvisRoll,
            "pelvis_end.pitch" => Place::PelvisPitch,
            "zmp.x" => Place::ZmpX,
            "zmp.y" => Place::ZmpY,
            "zmp.x0" => Place::ZmpPathX(0),
            "zmp.x1" => Place::ZmpPathX(1),
            "zmp.y0" => Place::ZmpPathY(0),
            "zmp.y1" => Place::ZmpPathY(1),
            "zmp.y2" => Place::ZmpPathY(2),
            "double_support" => Place::DoubleSupport,
            _ => match name.strip_prefix("upper_body.") {
                Some(joint) if !joint.is_empty() => Place::Joint(joint.to_owned()),
                _ => return Err(PlaceError::Unknown(name.to_owned())),
            },
        };
        Ok(place)
    }

    /// Its value in `step`.
    pub fn read(&self, step: &Step) -> Result<f64, PlaceError> {
        Ok(match self {
            Place::Length => step.length,
            Place::Width => step.width,
            Place::Duration => step.duration,
            Place::ComHeight => step.com_height,
            Place::ComBump => step.com_bump,
            Place::SwingHeight => step.swing.height,
            Place::PelvisRoll => step.pelvis.roll,
            Place::PelvisPitch => step.pelvis.pitch,
            Place::ZmpX | Place::ZmpY => match step.zmp {
                DesiredZmp::Fixed { x, y } => {
                    if *self == Place::ZmpX {
                        x
                    } else {
                        y
                    }
                }
                DesiredZmp::Path { .. } => return Err(self.zmp_form("fixed", "path")),
            },
            Place::ZmpPathX(i) => match step.zmp {
                DesiredZmp::Path { x, .. } => {
                    *x.get(*i).ok_or_else(|| PlaceError::Unknown(self.to_string()))?
                }
                DesiredZmp::Fixed { .. } => return Err(self.zmp_form("path", "fixed")),
            },
            Place::ZmpPathY(i) => match step.zmp {
                DesiredZmp::Path { y, .. } => {
                    *y.get(*i).ok_or_else(|| PlaceError::Unknown(self.to_string()))?
                }
                DesiredZmp::Fixed { .. } => return Err(self.zmp_form("path", "fixed")),
            },
            Place::Joint(name) => {
                step.upper_body.iter().find(|(n, _)| n == name).map_or(0.0, |(_, target)| target.end())
            }
            Place::DoubleSupport => return Err(self.not_a_step_number()),
        })
    }

    /// Sets it to `value` in `step`.
    pub fn set(&self, step: &mut Step, value: f64) -> Result<(), PlaceError> {
        match self {
            Place::Length => step.length = value,
            Place::Width => step.width = value,
            Place::Duration => step.duration = value,
            Place::ComHeight => step.com_height = value,
            Place::ComBump => step.com_bump = value,
            Place::SwingHeight => step.swing.height = value,
            Place::PelvisRoll => step.pelvis.roll = value,
            Place::PelvisPitch => step.pelvis.pitch = value,
            Place::ZmpX | Place::ZmpY => match &mut step.zmp {
                DesiredZmp::Fixed { x, y } => *(if *self == Place::ZmpX { x } else { y }) = value,
                DesiredZmp::Path { .. } => return Err(self.zmp_form("fixed", "path")),
            },
            Place::ZmpPathX(i) => match &mut step.zmp {
                DesiredZmp::Path { x, .. } => {
                    *x.get_mut(*i).ok_or_else(|| PlaceError::Unknown(self.to_string()))? = value;
                }
                DesiredZmp::Fixed { .. } => return Err(self.zmp_form("path", "fixed")),
            },
            Place::ZmpPathY(i) => match &mut step.zmp {
                DesiredZmp::Path { y, .. } => {
                    *y.get_mut(*i).ok_or_else(|| PlaceError::Unknown(self.to_string()))? = value;
                }
                DesiredZmp::Fixed { .. } => return Err(self.zmp_form("path", "fixed")),
            },
            Place::Joint(name) => match step.upper_body.iter_mut().find(|(n, _)| n == name) {
                Some((_, JointTarget::Constant(v) | JointTarget::Ramp(_, v))) => *v = value,
                None => step.upper_body.push((name.clone(), JointTarget::Constant(value))),
            },
            Place::DoubleSupport => return Err(self.not_a_step_number()),
        }
        Ok(())
    }

    /// Its unit, for reports.
    #[must_use]
    pub fn unit(&self) -> &'static str {
        match self {
            Place::Duration | Place::DoubleSupport => "s",
            Place::PelvisRoll | Place::PelvisPitch | Place::Joint(_) => "rad",
            _ => "m",
        }
    }

    /// Whether it is a number of a step ([`Place::read`] and [`Place::set`] take it).
    #[must_use]
    pub fn in_step(&self) -> bool {
        *self != Place::DoubleSupport
    }

    fn not_a_step_number(&self) -> PlaceError {
        PlaceError::NotInThisGait { place: self.to_string(), reason: "not a number of a step (a walk's)" }
    }

    fn zmp_form(&self, needs: &'static str, has: &'static str) -> PlaceError {
        PlaceError::ZmpForm { place: self.to_string(), needs, has }
    }
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Place::Length => f.write_str("length"),
            Place::Width => f.write_str("width"),
            Place::Duration => f.write_str("duration"),
            Place::ComHeight => f.write_str("com_height"),
            Place::ComBump => f.write_str("com_bump"),
            Place::SwingHeight => f.write_str("swing_height"),
            Place::PelvisRoll => f.write_str("pelvis_end.roll"),
            Place::PelvisPitch => f.write_str("pelvis_end.pitch"),
            Place::ZmpX => f.write_str("zmp.x"),
            Place::ZmpY => f.write_str("zmp.y"),
            Place::ZmpPathX(i) => write!(f, "zmp.x{i}"),
            Place::ZmpPathY(i) => write!(f, "zmp.y{i}"),
            Place::Joint(name) => write!(f, "upper_body.{name}"),
            Place::DoubleSupport => f.write_str("double_support"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every place's name parses back to it, and setting a value reads it back.
    #[test]
    fn names_round_trip_and_values_read_back() {
        let places = [
            Place::Length,
            Place::Width,
            Place::Duration,
            Place::ComHeight,
            Place::ComBump,
            Place::SwingHeight,
            Place::PelvisRoll,
            Place::PelvisPitch,
            Place::ZmpX,
            Place::ZmpY,
            Place::Joint("RShoulderPitch".into()),
        ];
        let mut step = Step::new(0.3, 0.15, 0.5, 0.65, 0.05);
        for (k, place) in places.iter().enumerate() {
            assert_eq!(Place::parse(&place.to_string()).as_ref(), Ok(place));
            let value = 0.01 * (k as f64 + 1.0);
            place.set(&mut step, value).unwrap();
            assert_eq!(place.read(&step), Ok(value), "{place}");
        }
        // A path's places refuse a fixed ZMP, and the other way round.
        assert!(Place::ZmpPathX(0).read(&step).is_err());
        step.zmp = DesiredZmp::Path { x: [0.0, 0.1], y: [0.0, 0.01, 0.0] };
        assert!(Place::ZmpX.set(&mut step, 0.0).is_err());
        Place::ZmpPathY(1).set(&mut step, 0.02).unwrap();
        assert_eq!(Place::ZmpPathY(1).read(&step), Ok(0.02));
    }

    /// A ramp's end moves and its start stays: an arm swing.
    #[test]
    fn a_ramp_keeps_its_start() {
        let mut step =
            Step::new(0.3, 0.15, 0.5, 0.65, 0.05).with_joint("RShoulderPitch", JointTarget::Ramp(1.8, 1.6));
        Place::Joint("RShoulderPitch".into()).set(&mut step, 1.5).unwrap();
        assert_eq!(step.upper_body, vec![("RShoulderPitch".to_owned(), JointTarget::Ramp(1.8, 1.5))]);
    }
}
