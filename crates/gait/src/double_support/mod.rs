//! Double support: the split of the total ground wrench between the two feet, and the joint
//! torques with both feet on the ground.
//!
//! In double support the essential model holds on the total ground wrench (its ZMP follows a
//! path inside the convex hull of both soles' polygons); what each foot carries is a choice.
//! [`WrenchSplitter`] makes it, per sample, with a small conic program (clarabel): each
//! foot's CoP in its polygon less the margin, Fz >= 0 and the friction cone on each foot, the
//! two wrenches summing to the total exactly, and, among such splits, the one closest to a
//! load share that goes from 1 (all on the trailing foot) to 0 (lift-off) so that the load
//! transfer is continuous. [`TwoFeetDynamics`] gives the joint torques of a model rooted at
//! one sole when the other foot carries its share.
//!
//! Accuracy: the sum is exact to rounding (the leading foot's wrench is the total minus the
//! trailing foot's), and so are the constraints (the solver works with [`WORKING_MARGIN`]
//! and [`WORKING_FRICTION_FACTOR`] to spare, then the lighter foot's wrench is projected
//! exactly onto its constraints). Optimality is the solver's: clarabel's tolerances are 1e-11
//! of the scaled cost, which puts each foot's load within a few 1e-6 of the total of the
//! least-squares optimum (the worst case is a nearly unloaded foot, at the apex of its
//! friction cone); a share of exactly 0 or 1 is exact. One split takes about 60 us
//! (`cargo bench -p egait-gait --bench double_support`).
//!
//! ```
//! use egait_gait::double_support::{DoubleSupport, WrenchSplitter, wrench_to_reference};
//! use egait_gait::problem::Contact;
//! use egait_gait::{GroundPose, Stance, Wrench};
//!
//! // ROMEO's soles: the right foot (trailing) 0.3 m behind and 0.15 m to the right of the
//! // left one, whose sole frame is the reference.
//! let feet = DoubleSupport::from_contact(
//!     &Contact::default(),
//!     Stance::Right,
//!     GroundPose { x: -0.3, y: -0.15, yaw: 0.0 },
//!     GroundPose::default(),
//! );
//! let mut splitter = WrenchSplitter::new(&feet)?;
//! // 400 N with the total ZMP midway between the ankles; the trailing foot asked for 30%.
//! let (fz, zmp) = (400.0, [-0.15, -0.075]);
//! let total = Wrench { force: [5.0, 0.0, fz], moment: [zmp[1] * fz, -zmp[0] * fz, 0.0] };
//! let split = splitter.split(&total, 0.3)?;
//! // The two feet carry the total ...
//! let sum = [&(feet.trailing.pose, split.trailing), &(feet.leading.pose, split.leading)]
//!     .map(|(pose, w)| wrench_to_reference(pose, w).to_array());
//! for k in 0..6 {
//!     assert!((sum[0][k] + sum[1][k] - total.to_array()[k]).abs() < 1e-9 * fz);
//! }
//! // ... each pressing on the ground, the trailing foot as close to 30% as the polygons allow
//! // (at least 11/30 here: the trailing CoP at its heel, the leading one at its heel too).
//! let trailing_share = split.trailing.normal() / fz;
//! assert!(split.leading.normal() > 0.0 && (trailing_share - 11.0 / 30.0).abs() < 0.01);
//! // At lift-off the trailing foot carries nothing, if the ZMP is inside the leading sole.
//! let over_the_left_ankle = Wrench { force: [0.0, 0.0, fz], moment: [0.0, -0.02 * fz, 0.0] };
//! assert_eq!(splitter.split(&over_the_left_ankle, 0.0)?.trailing, Wrench::default());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod cost;
mod error;
mod foot;
mod planar;
mod qp;
mod split;
mod torques;

pub use crate::polygon::PolygonError;
pub use error::{FootRole, SplitError};
pub use foot::{SupportFoot, WORKING_FRICTION_FACTOR, WORKING_MARGIN};
pub use planar::{wrench_from_reference, wrench_to_reference, zmp_of};
pub use split::{DoubleSupport, SplitWrenches, WrenchSplitter, distance_to_share};
pub use torques::{TwoFeetDynamics, TwoFeetError, sole_wrench_on_body};
