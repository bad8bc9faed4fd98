//! One step of a gait as a user asks for it (Table 1 of the paper), written for a step
//! standing on the right foot: the swing foot lands at +y, the paper's convention. A step on
//! the left foot runs its mirror image (see [`crate::plan::StanceStep::resolve`]).

/// One step's targets.
///
/// ```
/// use egait_gait::problem::{DesiredZmp, JointTarget, Step};
///
/// // The lengths of the paper's Case I step (S = 0.3 m, D = 0.15 m, T = 0.5 s, z0 = 0.65 m,
/// // hz = 0.05 m), here with the ZMP 2 cm ahead of the ankle and the arms lifted
/// // (the paper's own step: `egait_gait::problem::paper::case1_step()`).
/// let step = Step::new(0.3, 0.15, 0.5, 0.65, 0.05)
///     .with_zmp(DesiredZmp::Fixed { x: 0.02, y: 0.0 })
///     .with_joint("LShoulderPitch", JointTarget::Constant(1.5))
///     .with_joint("RShoulderPitch", JointTarget::Constant(1.5));
/// assert_eq!(step.upper_body.len(), 2);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// Step length S: the swing sole lands at x = S in the stance frame \[m\].
    pub length: f64,
    /// Step width D: the swing sole lands at |y| = D \[m\].
    pub width: f64,
    /// Step duration T \[s\].
    pub duration: f64,
    /// CoM height z0 at the start and end of the step \[m\].
    pub com_height: f64,
    /// Extra CoM height at mid-step alpha_z \[m\] (polynomial swing only).
    pub com_bump: f64,
    /// The swing foot's path.
    pub swing: Swing,
    /// Swing-sole yaw at landing, in the stance frame \[rad\] (turning).
    pub foot_yaw: f64,
    /// Desired ZMP in the stance frame.
    pub zmp: DesiredZmp,
    /// Pelvis orientation at the end of the step, in the stance frame.
    pub pelvis: PelvisTarget,
    /// Targets of the joints outside the legs (upper body), by joint name; joints not listed
    /// stay at 0.
    pub upper_body: Vec<(String, JointTarget)>,
}

impl Step {
    /// A step of length `length`, width `width`, lasting `duration`, with the CoM at
    /// `com_height` at both ends and the swing sole `swing_height` above the ground at
    /// mid-step; cycloidal trajectories, the ZMP at the stance sole's origin, the pelvis
    /// level and facing forward, the upper body at 0.
    #[must_use]
    pub fn new(length: f64, width: f64, duration: f64, com_height: f64, swing_height: f64) -> Step {
        Step {
            length,
            width,
            duration,
            com_height,
            com_bump: 0.0,
            swing: Swing { height: swing_height, shape: SwingShape::Cycloid, landing_velocity: 0.0 },
            foot_yaw: 0.0,
            zmp: DesiredZmp::default(),
            pelvis: PelvisTarget::default(),
            upper_body: Vec::new(),
        }
    }

    /// The same step with this desired ZMP.
    #[must_use]
    pub fn with_zmp(mut self, zmp: DesiredZmp) -> Step {
        self.zmp = zmp;
        self
    }

    /// The same step with this swing-trajectory shape.
    #[must_use]
    pub fn with_shape(mut self, shape: SwingShape) -> Step {
        self.swing.shape = shape;
        self
    }

    /// The same step with a target for joint `name` (replacing an earlier one).
    #[must_use]
    pub fn with_joint(mut self, name: &str, target: JointTarget) -> Step {
        self.upper_body.retain(|(n, _)| n != name);
        self.upper_body.push((name.to_owned(), target));
        self
    }

    /// The same step with the pelvis ending at this orientation.
    #[must_use]
    pub fn with_pelvis(mut self, pelvis: PelvisTarget) -> Step {
        self.pelvis = pelvis;
        self
    }

    /// The step with its refinements scaled by `lambda` in \[0, 1\]: ZMP offsets and path,
    /// CoM bump, landing velocity, landing yaw and pelvis targets. At 0 it keeps its length,
    /// width, duration, heights and posture with the ZMP at the stance origin: the problem
    /// closest to the LIP, where the LIP seed works (the continuation of the search).
    pub(crate) fn with_refinements_scaled(&self, lambda: f64) -> Step {
        let mut s = self.clone();
        s.zmp = self.zmp.scaled(lambda);
        s.com_bump *= lambda;
        s.swing.landing_velocity *= lambda;
        s.foot_yaw *= lambda;
        s.pelvis = PelvisTarget {
            roll: lambda * s.pelvis.roll,
            pitch: lambda * s.pelvis.pitch,
            yaw: lambda * s.pelvis.yaw,
        };
        s
    }
}

/// The swing foot's path over a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Swing {
    /// Swing-sole height at mid-step hz \[m\].
    pub height: f64,
    /// Shape of every desired trajectory of the step.
    pub shape: SwingShape,
    /// Vertical velocity of the swing sole at landing v_z \[m/s\] (<= 0; polynomial shape).
    pub landing_velocity: f64,
}

/// Shape of a step's desired trajectories.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "spec", derive(serde::Serialize, serde::Deserialize))]
pub enum SwingShape {
    /// Section 6.1.1: cycloids (zero velocity at both ends, no impact); every other
    /// variable blends from its start value to its end value on the same cycloidal law.
    #[default]
    Cycloid,
    /// Sections 6.2-6.3: polynomials from boundary conditions (start value and velocity from
    /// the exchange, end value, mid-step values for the CoM bump and the swing height).
    Polynomial,
}

/// The desired ZMP of a step, in the stance frame Sigma0 \[m\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DesiredZmp {
    /// A fixed point.
    Fixed {
        /// Forward.
        x: f64,
        /// Left.
        y: f64,
    },
    /// Section 6.3.2: p_x a cubic from `x[0]` to `x[1]`, p_y a quartic through `y[0]`,
    /// `y[1]` (mid-step) and `y[2]`, with zero slopes at both ends.
    Path {
        /// Start and end of p_x.
        x: [f64; 2],
        /// Start, middle and end of p_y.
        y: [f64; 3],
    },
}

impl Default for DesiredZmp {
    fn default() -> Self {
        DesiredZmp::Fixed { x: 0.0, y: 0.0 }
    }
}

impl DesiredZmp {
    /// Its mirror image through the sagittal plane (y -> -y), for a step on the left foot.
    #[must_use]
    pub fn mirrored(self) -> DesiredZmp {
        match self {
            DesiredZmp::Fixed { x, y } => DesiredZmp::Fixed { x, y: -y },
            DesiredZmp::Path { x, y } => DesiredZmp::Path { x, y: [-y[0], -y[1], -y[2]] },
        }
    }

    /// Every offset times `lambda`.
    #[must_use]
    pub fn scaled(self, lambda: f64) -> DesiredZmp {
        match self {
            DesiredZmp::Fixed { x, y } => DesiredZmp::Fixed { x: lambda * x, y: lambda * y },
            DesiredZmp::Path { x, y } => DesiredZmp::Path {
                x: [lambda * x[0], lambda * x[1]],
                y: [lambda * y[0], lambda * y[1], lambda * y[2]],
            },
        }
    }

    /// The points the path goes through (one for a fixed ZMP; start, end and the middle
    /// of p_y for a path): what a check of the path against the sole polygon looks at (the
    /// spec's checks do; a run reports the ZMP's margin in the sole either way).
    #[must_use]
    pub fn key_points(self) -> Vec<[f64; 2]> {
        match self {
            DesiredZmp::Fixed { x, y } => vec![[x, y]],
            DesiredZmp::Path { x, y } => vec![[x[0], y[0]], [0.5 * (x[0] + x[1]), y[1]], [x[1], y[2]]],
        }
    }
}

/// The pelvis orientation at the end of a step, in the stance frame \[rad\], measured from
/// its orientation at the zero pose (DESIGN.md).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PelvisTarget {
    /// About x.
    pub roll: f64,
    /// About y.
    pub pitch: f64,
    /// About z.
    pub yaw: f64,
}

/// A joint's desired value over a step.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "spec", derive(serde::Serialize, serde::Deserialize))]
pub enum JointTarget {
    /// The same value at the end of every step \[rad\].
    Constant(f64),
    /// Case III's (k0, kf) \[rad\]: the joint ends the step at kf; its start is where the
    /// exchange leaves it (in a periodic gait, the previous step's kf mirrored), so k0 is
    /// the value the gait is written for, not imposed.
    Ramp(f64, f64),
}

impl JointTarget {
    /// The value at the end of the step.
    #[must_use]
    pub fn end(self) -> f64 {
        match self {
            JointTarget::Constant(v) | JointTarget::Ramp(_, v) => v,
        }
    }
}
