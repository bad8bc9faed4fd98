//! The essential model of walking (De-León-Gómez et al., Robotics and Autonomous Systems,
//! 2018): a 4-state model `(x, y, xdot, ydot)` of the CoM, as small as the 3D LIP, that keeps
//! the ZMP of the complete multibody model exactly at the desired point.
//!
//! * [`trajectory`]: desired-trajectory primitives with exact derivatives (polynomials from
//!   boundary conditions, the swing-foot cycloids, constants);
//! * [`desired`]: the desired motion `q_c^d(theta)` of the controlled variables (eq. 39);
//! * [`zmp_path`]: the desired ZMP, fixed or moving;
//! * [`ground_wrench`]: the ground wrench affine in the state accelerations (eq. 27, appendix);
//! * [`model`]: the essential model itself (eqs. 30-36);
//! * [`step`]: one step integrated in time;
//! * [`lip`]: the 3D Linear Inverted Pendulum (eqs. 19-20) and its periodic step;
//! * [`ode`]: an adaptive Dormand-Prince 5(4) integrator with dense output and events.
//!
//! The periodic LIP step of the paper's Case I, checked by integrating one step from its
//! start state:
//!
//! ```
//! use egait_essential::lip::{LipParameters, lip_periodic_step, lip_rhs};
//! use egait_essential::ode::{Options, integrate};
//! use std::convert::Infallible;
//!
//! let lip = LipParameters::new(0.65, 9.81)?;
//! let step = lip_periodic_step(&lip, 0.3, 0.15, 0.5)?;
//! // The paper prints x-* = [0.15, 0.075, 0.777764, 0.218303].
//! assert!((step.end[2] - 0.777764).abs() < 5e-7);
//! assert!((step.end[3] - 0.218303).abs() < 5e-7);
//!
//! let zmp = [0.0, 0.0];
//! let rhs = |_t: f64, x: &[f64; 4]| Ok::<_, Infallible>(lip_rhs(x, zmp, &lip));
//! let solution = integrate(rhs, 0.0, step.start, 0.5, &Options::with_tolerances(1e-12, 1e-12))?;
//! for (got, want) in solution.final_state().iter().zip(step.end) {
//!     assert!((got - want).abs() < 1e-10);
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod desired;
pub mod error;
pub mod ground_wrench;
pub mod lip;
pub mod model;
pub mod ode;
pub mod step;
pub mod trajectory;
pub mod zmp_path;

pub use desired::{Abscissa, ControlledVariable, DesiredMotion, DesiredSample};
pub use error::EssentialError;
pub use model::{EssentialData, EssentialModel, WrenchMethod};
pub use step::{External, StepEnd, StepSolution, essential_rhs, integrate_step};
pub use zmp_path::ZmpPath;
