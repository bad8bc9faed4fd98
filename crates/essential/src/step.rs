//! One single-support step: the 4-state essential ODE `(x, y, xdot, ydot)` integrated in time
//! from the state after the support exchange to the end of the step.

use crate::error::EssentialError;
use crate::model::{EssentialData, EssentialModel, MAX_THETA};
use crate::ode::{Direction, Event, OdeError, Options, Solution, integrate, integrate_until_event};
use crate::trajectory::Profile;

/// The external variables `phi(t)` (e.g. `phi = t`), each a profile of time with exact
/// first and second derivatives.
#[derive(Clone, Debug, PartialEq)]
pub struct External {
    /// One profile of time per external variable.
    pub profiles: Vec<Profile>,
}

impl External {
    /// No external variable: theta = q_f (CoM-based, eq. 35).
    pub fn none() -> External {
        External { profiles: Vec::new() }
    }

    /// Time itself: theta = (q_f, t) (eq. 36), `phidot = 1`, `phiddot = 0`.
    pub fn time() -> External {
        let time = crate::trajectory::Polynomial::from_conditions(&[
            crate::trajectory::Condition::value(0.0, 0.0),
            crate::trajectory::Condition::slope(0.0, 1.0),
        ])
        .expect("two independent conditions");
        External { profiles: vec![Profile::Polynomial(time)] }
    }

    /// Writes theta, thetadot and phiddot for time `t` and CoM state `s`.
    pub fn theta(
        &self,
        t: f64,
        s: &[f64; 4],
        theta: &mut [f64],
        theta_dot: &mut [f64],
        phi_ddot: &mut [f64],
    ) {
        theta[0] = s[0];
        theta[1] = s[1];
        theta_dot[0] = s[2];
        theta_dot[1] = s[3];
        for (k, p) in self.profiles.iter().enumerate() {
            let v = p.eval(t);
            theta[2 + k] = v.value;
            theta_dot[2 + k] = v.d1;
            phi_ddot[k] = v.d2;
        }
    }
}

/// Where a step ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepEnd {
    /// At a fixed time (time-based gaits: t = T).
    Time(f64),
    /// When the CoM x reaches `x_end` going forward (virtual constraints), at the latest at
    /// `t_max`.
    ComX {
        /// The end value of x.
        x_end: f64,
        /// Give up (no event) after this time.
        t_max: f64,
    },
}

/// An integrated step: the dense solution of the 4-state ODE.
#[derive(Clone, Debug)]
pub struct StepSolution {
    /// The ODE solution, evaluable anywhere in the step.
    pub solution: Solution<4>,
    /// True when the end condition was met (the event for [`StepEnd::ComX`]).
    pub reached_end: bool,
}

impl StepSolution {
    /// Time at the end of the step.
    pub fn t_end(&self) -> f64 {
        self.solution.t_final()
    }
    /// `(x, y, xdot, ydot)` at the end of the step.
    pub fn end_state(&self) -> [f64; 4] {
        self.solution.final_state()
    }
}

/// Evaluates the essential ODE right-hand side `(xdot, ydot, xddot, yddot)` at time `t`.
pub fn essential_rhs(
    model: &EssentialModel,
    data: &mut EssentialData,
    external: &External,
    t: f64,
    s: &[f64; 4],
) -> Result<[f64; 4], EssentialError> {
    let nt = model.n_theta();
    let (mut theta, mut theta_dot, mut phi_ddot) = ([0.0; MAX_THETA], [0.0; MAX_THETA], [0.0; MAX_THETA]);
    external.theta(t, s, &mut theta[..nt], &mut theta_dot[..nt], &mut phi_ddot[..nt - 2]);
    let [xdd, ydd] = model.accelerations(data, &theta[..nt], &theta_dot[..nt], &phi_ddot[..nt - 2])?;
    Ok([s[2], s[3], xdd, ydd])
}

/// Integrates one step of the essential model from `start` at `t0` (adaptive Dormand-Prince
/// with dense output; tolerances from `options`).
pub fn integrate_step(
    model: &EssentialModel,
    data: &mut EssentialData,
    external: &External,
    t0: f64,
    start: [f64; 4],
    end: StepEnd,
    options: &Options,
) -> Result<StepSolution, OdeError<EssentialError>> {
    if external.profiles.len() != model.desired.n_external {
        return Err(OdeError::Rhs {
            t: t0,
            state: start.to_vec(),
            source: EssentialError::ExternalProfileCount {
                given: external.profiles.len(),
                used: model.desired.n_external,
            },
        });
    }
    let rhs = |t: f64, s: &[f64; 4]| essential_rhs(model, data, external, t, s);
    match end {
        StepEnd::Time(t_end) => {
            let solution = integrate(rhs, t0, start, t_end, options)?;
            Ok(StepSolution { solution, reached_end: true })
        }
        StepEnd::ComX { x_end, t_max } => {
            let event = Event::new(move |_t: f64, s: &[f64; 4]| s[0] - x_end, Direction::Rising);
            let solution = integrate_until_event(rhs, t0, start, t_max, event, options)?;
            let reached_end = matches!(solution.termination(), crate::ode::Termination::Event);
            Ok(StepSolution { solution, reached_end })
        }
    }
}
