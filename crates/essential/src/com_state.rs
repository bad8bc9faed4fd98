//! The state of the reduced models: the CoM's horizontal position and velocity.

/// The CoM state `x = (x, y, xdot, ydot)` the essential model and the 3D LIP integrate,
/// in the stance-sole frame Sigma0 \[m, m/s\].
///
/// The integrators work on `[f64; 4]` ([`CoMState::to_array`], [`CoMState::from_array`]);
/// this names the four numbers wherever a state is handed to a user.
///
/// ```
/// use egait_essential::CoMState;
/// let x = CoMState::from_array([0.147532, 0.075440, 0.663698, 0.189616]);
/// assert_eq!(x.velocity, [0.663698, 0.189616]);
/// assert_eq!(x.to_array()[1], 0.075440);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CoMState {
    /// `(x, y)` \[m\].
    pub position: [f64; 2],
    /// `(xdot, ydot)` \[m/s\].
    pub velocity: [f64; 2],
}

impl CoMState {
    /// From `[x, y, xdot, ydot]`.
    #[must_use]
    pub fn from_array(s: [f64; 4]) -> CoMState {
        CoMState { position: [s[0], s[1]], velocity: [s[2], s[3]] }
    }
    /// `[x, y, xdot, ydot]`.
    #[must_use]
    pub fn to_array(self) -> [f64; 4] {
        [self.position[0], self.position[1], self.velocity[0], self.velocity[1]]
    }
}

impl From<[f64; 4]> for CoMState {
    fn from(s: [f64; 4]) -> Self {
        CoMState::from_array(s)
    }
}
