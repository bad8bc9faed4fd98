//! The essential model of walking (De-León-Gómez et al., Robotics and Autonomous Systems,
//! 2018): a 4-state model `(x, y, xdot, ydot)` of the CoM, as small as the 3D LIP, that keeps
//! the ZMP of the complete multibody model exactly at the desired point.
//!
//! One step of the paper's Case I on ROMEO standing on its right sole: constant CoM height,
//! the swing sole on cycloids from (-S, D) to (S, D), everything else held; integrated in
//! time from the paper's state after the exchange, then checked by Newton-Euler on the
//! complete model.
//!
//! ```
//! use egait_essential::ode::Options;
//! use egait_essential::trajectory::{Constant, CycloidAdvance, CycloidLift, Profile};
//! use egait_essential::*;
//! use egait_kinematics::{COM_Z, SWING_X, SWING_Y, SWING_Z, TaskModel};
//! use egait_rbd::{Data, Model, Rooting, rnea, robots::ROMEO_URDF, zmp};
//!
//! let robot = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("r_sole"))?;
//! let task = TaskModel::new(&robot, "body", "l_sole")?;
//! let (s, d, t) = (0.3, 0.15, 0.5);
//! let mut variables = Vec::new();
//! for i in 2..task.n() {
//!     let profile = match i {
//!         COM_Z => Profile::Constant(Constant(0.65)),
//!         SWING_X => Profile::CycloidAdvance(CycloidAdvance::swing_foot(s, t)?),
//!         SWING_Y => Profile::Constant(Constant(d)),
//!         SWING_Z => Profile::CycloidLift(CycloidLift::new(0.05, t)?),
//!         _ => Profile::Constant(Constant(0.0)),
//!     };
//!     variables.push(ControlledVariable { profile, abscissa: Abscissa::External(0) });
//! }
//! let desired = DesiredMotion { variables, n_external: 1 };
//! let model = EssentialModel::new(task, desired, ZmpPath::fixed(0.0, 0.0))?;
//!
//! // IK warm start: knees bent.
//! let mut q = vec![0.0; robot.nq()];
//! for (joint, v) in [("HipPitch", -0.4), ("KneePitch", 0.8), ("AnklePitch", -0.4)] {
//!     for side in ["L", "R"] {
//!         q[robot.joint_index(&format!("{side}{joint}"))?] = v;
//!     }
//! }
//! let mut data = model.data(&q);
//! let start = [-0.152468, 0.07456, 0.663698, -0.189616];
//! let options = Options::with_tolerances(1e-10, 1e-11);
//! let step = integrate_step(&model, &mut data, &External::time(), 0.0, start, StepEnd::Time(t), &options)?;
//! assert!((step.end_state()[0] - 0.15).abs() < 0.01); // the CoM ends near S/2
//!
//! // Anywhere in the step, RNEA on (q, qd, qdd) puts the ZMP on the desired point.
//! let s_mid = step.solution.state_at(0.3)?;
//! essential_rhs(&model, &mut data, &External::time(), 0.3, &s_mid)?;
//! let mut rbd = Data::new(model.model());
//! rnea(model.model(), &mut rbd, &data.q, &data.qd, &data.qdd);
//! let p = zmp(&rbd.root_wrench)?;
//! assert!(p[0].abs() < 1e-12 && p[1].abs() < 1e-12);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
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
//! The 3D LIP's periodic step of the paper's Case I, checked by integrating one step from its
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

#![warn(missing_docs)]

mod com_state;
pub mod desired;
pub mod error;
pub mod ground_wrench;
pub mod lip;
pub mod model;
pub mod ode;
pub mod step;
pub mod trajectory;
mod warm_start;
pub mod zmp_path;

pub use com_state::CoMState;
pub use desired::{Abscissa, ControlledVariable, DesiredMotion, DesiredSample};
pub use error::EssentialError;
pub use model::{EssentialData, EssentialModel, WrenchMethod, joint_accelerations_from_theta};
pub use step::{External, StepEnd, StepSolution, essential_rhs, integrate_step};
pub use zmp_path::ZmpPath;
