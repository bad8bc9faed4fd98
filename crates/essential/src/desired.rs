//! The desired motion `xi_d = f_d(theta)` of eq. (39) and its derivatives (eqs. 42-43).
//!
//! `theta = [x, y, phi_1 .. phi_m]`: the CoM horizontal position (not controlled) and the
//! external variables. Every controlled variable (xi components 2..n: CoM height, swing-sole
//! pose, pelvis orientation, remaining joints) follows a [`Profile`] of one component of
//! theta, its *abscissa*: time for time-based gaits, the CoM x for virtual constraints.
//! `J_d` then has one non-zero per controlled row, which keeps it cheap.

use crate::trajectory::Profile;

/// Which component of theta a controlled variable is a function of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Abscissa {
    /// The CoM x (virtual constraint, eq. 35).
    ComX,
    /// The CoM y.
    ComY,
    /// External variable `phi_k` (k from 0), e.g. time (eq. 36).
    External(usize),
}

impl Abscissa {
    /// Index of this abscissa in theta.
    pub fn theta_index(self) -> usize {
        match self {
            Abscissa::ComX => 0,
            Abscissa::ComY => 1,
            Abscissa::External(k) => 2 + k,
        }
    }
}

/// One controlled variable's desired trajectory.
#[derive(Clone, Debug, PartialEq)]
pub struct ControlledVariable {
    /// The shape.
    pub profile: Profile,
    /// What it is a function of.
    pub abscissa: Abscissa,
}

/// `q_c^d(theta)`: the desired trajectories of the n-2 controlled variables, in xi order
/// (xi components 2..n).
#[derive(Clone, Debug, PartialEq)]
pub struct DesiredMotion {
    /// Controlled variables, xi components 2, 3, .., n-1.
    pub variables: Vec<ControlledVariable>,
    /// Number of external variables m.
    pub n_external: usize,
}

/// `xi_d`, `xi_d'` and the pieces of eqs. (42)-(43) at one theta.
#[derive(Clone, Debug, PartialEq)]
pub struct DesiredSample {
    /// `xi_d = f_d(theta)` (eq. 39).
    pub xi: Vec<f64>,
    /// `xidot_d = J_d thetadot` (eq. 42).
    pub xi_dot: Vec<f64>,
    /// `Jdot_d thetadot` (the velocity part of eq. 43).
    pub jd_dot_theta_dot: Vec<f64>,
    /// Columns of `J_d` (n x (m+2)), one per theta component.
    pub jd: Vec<Vec<f64>>,
}

impl DesiredSample {
    /// Buffers for `n` task coordinates and `n_theta` theta components.
    pub fn new(n: usize, n_theta: usize) -> DesiredSample {
        DesiredSample {
            xi: vec![0.0; n],
            xi_dot: vec![0.0; n],
            jd_dot_theta_dot: vec![0.0; n],
            jd: vec![vec![0.0; n]; n_theta],
        }
    }
}

impl DesiredMotion {
    /// Number of theta components, m + 2.
    pub fn n_theta(&self) -> usize {
        2 + self.n_external
    }

    /// Number of task coordinates n (2 + controlled variables).
    pub fn n_task(&self) -> usize {
        2 + self.variables.len()
    }

    /// Evaluates eqs. (39), (42) and (43) at `theta`, `theta_dot` into `out`.
    pub fn evaluate(&self, theta: &[f64], theta_dot: &[f64], out: &mut DesiredSample) {
        debug_assert_eq!(theta.len(), self.n_theta());
        for column in &mut out.jd {
            column.fill(0.0);
        }
        // The CoM horizontal position is theta itself: identity rows of J_d.
        for c in 0..2 {
            out.xi[c] = theta[c];
            out.xi_dot[c] = theta_dot[c];
            out.jd_dot_theta_dot[c] = 0.0;
            out.jd[c][c] = 1.0;
        }
        for (i, var) in self.variables.iter().enumerate() {
            let row = i + 2;
            let k = var.abscissa.theta_index();
            let s = var.profile.eval(theta[k]);
            out.xi[row] = s.value;
            out.xi_dot[row] = s.d1 * theta_dot[k];
            out.jd_dot_theta_dot[row] = s.d2 * theta_dot[k] * theta_dot[k];
            out.jd[k][row] = s.d1;
        }
    }
}
