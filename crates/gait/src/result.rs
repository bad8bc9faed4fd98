//! What a gait run produces: the sampled trajectory of every output step, placed in the
//! world, and the figures that summarise it. The CLI writes these to files
//! (`trajectory.csv`, `summary.json`, plots, animation); nothing here does I/O.

use crate::problem::{Phase, ReducedModel, SearchMethod};
pub use egait_essential::CoMState;

/// Which foot is on the ground.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "spec", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "spec", serde(rename_all = "lowercase"))]
pub enum Stance {
    /// Standing on the left sole.
    Left,
    /// Standing on the right sole.
    Right,
}

impl Stance {
    /// The other foot.
    pub fn other(self) -> Stance {
        match self {
            Stance::Left => Stance::Right,
            Stance::Right => Stance::Left,
        }
    }
    /// `"left"` or `"right"`.
    pub fn name(self) -> &'static str {
        match self {
            Stance::Left => "left",
            Stance::Right => "right",
        }
    }
}

/// Which feet carry the robot at a sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Support {
    /// One foot: the sample's `stance`.
    Single,
    /// Both feet flat and still on the ground (a walk's double support); the sample's
    /// `stance` is the sole its frame Sigma0 is rooted at.
    Double,
}

/// A side of the robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    /// On the robot's left (+y).
    Left,
    /// On the robot's right (-y).
    Right,
    /// On the sagittal plane: a joint that mirrors onto itself.
    Centre,
}

/// Where a joint is: its side, and whether it is a leg joint (a column of the 12 x 12 leg
/// block of the task Jacobian). From the task coordinates and the mirror E, not from names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct JointSide {
    /// The side.
    pub side: Side,
    /// True for a leg joint.
    pub leg: bool,
    /// Its mirror twin under E (itself for a central joint), URDF index.
    pub twin: usize,
}

/// A wrench (or, in units of N s and N m s, an impulse) on a body, in a stated frame about
/// its origin: force and moment, named so that no order of six numbers is to be remembered.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench {
    /// Force `[fx, fy, fz]` \[N\].
    pub force: [f64; 3],
    /// Moment `[mx, my, mz]` \[N m\].
    pub moment: [f64; 3],
}

impl Wrench {
    /// `[fx, fy, fz, mx, my, mz]`: the column order of `trajectory.csv`.
    #[must_use]
    pub fn to_array(&self) -> [f64; 6] {
        let (f, m) = (self.force, self.moment);
        [f[0], f[1], f[2], m[0], m[1], m[2]]
    }
    /// The normal force `fz`.
    pub fn normal(&self) -> f64 {
        self.force[2]
    }
    /// The tangential force `|(fx, fy)|`.
    pub fn tangential(&self) -> f64 {
        self.force[0].hypot(self.force[1])
    }
}

/// Each foot's ground wrench, at its own sole origin in its own sole axes (zero for a foot
/// in the air).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FootWrenches {
    /// The left foot's.
    pub left: Wrench,
    /// The right foot's.
    pub right: Wrench,
}

impl FootWrenches {
    /// Single support on `stance`: that foot carries `wrench` (given at its sole origin, in
    /// its axes: Sigma0), the other nothing.
    #[must_use]
    pub fn single(stance: Stance, wrench: Wrench) -> FootWrenches {
        match stance {
            Stance::Left => FootWrenches { left: wrench, right: Wrench::default() },
            Stance::Right => FootWrenches { left: Wrench::default(), right: wrench },
        }
    }
}

/// A pose in the world: position and unit quaternion `[w, x, y, z]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Position \[m\].
    pub position: [f64; 3],
    /// Orientation, unit quaternion `[w, x, y, z]`.
    pub quaternion: [f64; 4],
}

/// A planar pose on the ground: position and heading of a sole in the world.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GroundPose {
    /// x \[m\].
    pub x: f64,
    /// y \[m\].
    pub y: f64,
    /// Heading (rotation about z) \[rad\].
    pub yaw: f64,
}

impl GroundPose {
    /// A point given in this pose's frame, in the world.
    #[must_use]
    pub fn to_world(&self, p: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.yaw.sin_cos();
        [self.x + c * p[0] - s * p[1], self.y + s * p[0] + c * p[1]]
    }
    /// A vector (no translation) given in this pose's frame, in the world.
    #[must_use]
    pub fn rotate(&self, v: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.yaw.sin_cos();
        [c * v[0] - s * v[1], s * v[0] + c * v[1]]
    }
    /// A world point in this pose's frame: the inverse of [`GroundPose::to_world`].
    #[must_use]
    pub fn to_local(&self, p: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.yaw.sin_cos();
        let (dx, dy) = (p[0] - self.x, p[1] - self.y);
        [c * dx + s * dy, -s * dx + c * dy]
    }
    /// A world vector in this pose's axes: the inverse of [`GroundPose::rotate`].
    #[must_use]
    pub fn unrotate(&self, v: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.yaw.sin_cos();
        [c * v[0] + s * v[1], -s * v[0] + c * v[1]]
    }
    /// The world pose `other` seen from this pose's frame: the inverse of
    /// [`GroundPose::compose`], `self.compose(&self.relative(&other)) == other`.
    #[must_use]
    pub fn relative(&self, other: &GroundPose) -> GroundPose {
        let [x, y] = self.to_local([other.x, other.y]);
        GroundPose { x, y, yaw: other.yaw - self.yaw }
    }
    /// The pose `other`, given in this pose's frame, in the world.
    #[must_use]
    pub fn compose(&self, other: &GroundPose) -> GroundPose {
        let [x, y] = self.to_world([other.x, other.y]);
        GroundPose { x, y, yaw: self.yaw + other.yaw }
    }
}

/// One sample of the gait, every quantity in the world frame except where said.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Time since the start of the first output step \[s\].
    pub t: f64,
    /// Step number, from 0.
    pub step: usize,
    /// Stance foot: the sole Sigma0 is rooted at (in double support, the stance of the next
    /// single support; in the final one, the last stance).
    pub stance: Stance,
    /// One foot or both on the ground.
    pub support: Support,
    /// Stance sole in the world.
    pub sole: GroundPose,
    /// Pose of the URDF root link in the world: position and unit quaternion `[w, x, y, z]`.
    pub base_position: [f64; 3],
    /// Orientation of the URDF root link in the world.
    pub base_quaternion: [f64; 4],
    /// CoM \[m\].
    pub com: [f64; 3],
    /// The CoM state the reduced model integrates, in the stance-sole frame Sigma0: exact
    /// position and velocity (the ODE state, not a difference of positions).
    pub com_state: CoMState,
    /// The swing sole in the world.
    pub swing_sole: Pose,
    /// ZMP of the complete model (RNEA on q, qd, qdd) \[m\].
    pub zmp: [f64; 2],
    /// Desired ZMP \[m\].
    pub zmp_desired: [f64; 2],
    /// Total ground wrench in Sigma0 (the stance-sole frame), about its origin.
    pub wrench: Wrench,
    /// Each foot's share of it, at its own sole origin in its own axes.
    pub foot_wrenches: FootWrenches,
    /// Joint positions, URDF order \[rad, m\].
    pub q: Vec<f64>,
    /// Joint velocities.
    pub dq: Vec<f64>,
    /// Joint accelerations.
    pub ddq: Vec<f64>,
    /// Joint torques (RNEA).
    pub tau: Vec<f64>,
    /// World positions of every body frame origin (for stick-figure drawing), in the body
    /// order of [`GaitResult::body_names`] (the left stance's tree) whatever foot the sample
    /// stands on.
    pub body_positions: Vec<[f64; 3]>,
}

/// A footprint: where a sole stood during one step, and its support polygon in the world.
#[derive(Clone, Debug, PartialEq)]
pub struct Footprint {
    /// Step number.
    pub step: usize,
    /// Which foot.
    pub stance: Stance,
    /// Sole pose.
    pub sole: GroundPose,
    /// Support polygon vertices in the world (counter-clockwise).
    pub polygon: Vec<[f64; 2]>,
}

/// The result of the periodic-orbit search.
#[derive(Clone, Debug, PartialEq)]
pub struct PeriodicReport {
    /// True when the residual met the tolerance.
    pub converged: bool,
    /// Final residual (max norm).
    pub residual: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// Residual after each iteration.
    pub residual_history: Vec<f64>,
    /// x+* just after the exchange, Sigma0 of the first step.
    pub start_state: CoMState,
    /// x-* just before the exchange, Sigma0 of the first step.
    pub end_state: CoMState,
    /// How periodicity was imposed.
    pub method: SearchMethod,
    /// The lambdas of the continuation's converged stages (empty when the direct search
    /// from the LIP seed converged); the last is 1.
    pub continuation: Vec<f64>,
}

impl PeriodicReport {
    /// How the orbit was found, in words: the method's name, and the continuation's stages
    /// when it needed them, e.g. `"mirror + two-step (continuation in 3 stages)"`.
    #[must_use]
    pub fn method_description(&self) -> String {
        match self.continuation.len() {
            0 => self.method.name().to_owned(),
            n => format!("{} (continuation in {n} stages)", self.method.name()),
        }
    }
}

/// Contact and actuation figures over every sample of the gait.
#[derive(Clone, Debug, PartialEq)]
pub struct Feasibility {
    /// Max |ZMP(complete model) - ZMP desired| \[m\].
    pub zmp_max_error: f64,
    /// Min signed distance of the ZMP inside the sole polygon, minus the margin \[m\] (< 0:
    /// outside).
    pub zmp_min_margin: f64,
    /// Min normal force \[N\].
    pub fz_min: f64,
    /// Max |F_tan| / F_z.
    pub friction_ratio_max: f64,
    /// Friction coefficient used.
    pub friction: f64,
    /// Min height of the swing sole before landing, over the interior of every step \[m\].
    pub swing_min_height: f64,
    /// Max |tau| per joint (URDF order) \[N m\].
    pub torque_max_abs: Vec<(String, f64)>,
    /// Joints over their URDF effort limit: name, max |tau|, limit.
    pub torque_over_limit: Vec<(String, f64, f64)>,
    /// Joints outside their URDF position limits: name, worst excursion (signed) \[rad\].
    pub joint_limit_excursions: Vec<(String, f64)>,
    /// Each foot's contact figures over the samples it is on the ground.
    pub feet: FeetFeasibility,
    /// Every impact's physical check, one per exchange with impact.
    pub impacts: Vec<ImpactCheck>,
}

/// One foot's contact figures, over the samples where it is on the ground.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootFeasibility {
    /// Samples with the foot on the ground.
    pub samples: usize,
    /// Min signed distance of its CoP inside its sole polygon, minus the margin \[m\] (< 0:
    /// outside; +inf when it never carries load).
    pub cop_min_margin: f64,
    /// Min normal force \[N\] (+inf when never on the ground).
    pub fz_min: f64,
    /// Max |F_tan| / F_z over the samples where it carries load.
    pub friction_ratio_max: f64,
}

impl Default for FootFeasibility {
    fn default() -> Self {
        FootFeasibility {
            samples: 0,
            cop_min_margin: f64::INFINITY,
            fz_min: f64::INFINITY,
            friction_ratio_max: 0.0,
        }
    }
}

/// Both feet's contact figures.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FeetFeasibility {
    /// The left foot's.
    pub left: FootFeasibility,
    /// The right foot's.
    pub right: FootFeasibility,
}

impl FeetFeasibility {
    /// The figures of `foot`.
    #[must_use]
    pub fn of(&self, foot: Stance) -> &FootFeasibility {
        match foot {
            Stance::Left => &self.left,
            Stance::Right => &self.right,
        }
    }
    /// The figures of `foot`, to update.
    pub fn of_mut(&mut self, foot: Stance) -> &mut FootFeasibility {
        match foot {
            Stance::Left => &mut self.left,
            Stance::Right => &mut self.right,
        }
    }
}

/// What carries the robot during one phase of a walk.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PhaseSupport {
    /// Single support on this foot.
    Single(Stance),
    /// Both feet.
    Double,
}

/// One phase of a walk, where it is in time and where the soles stand.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WalkPhase {
    /// Single or double support.
    pub support: PhaseSupport,
    /// Start time \[s\].
    pub t0: f64,
    /// End time \[s\].
    pub t1: f64,
    /// The left sole on the ground (in single support on the right foot: where it lifted
    /// from) in the world.
    pub left_sole: GroundPose,
    /// The right sole, likewise.
    pub right_sole: GroundPose,
}

/// The result of a walk's boundary-value problem (rest, the footsteps, rest).
#[derive(Clone, Debug, PartialEq)]
pub struct WalkReport {
    /// True when the residual met the tolerance.
    pub converged: bool,
    /// The phases in order.
    pub phases: Vec<WalkPhase>,
    /// The CoM state at the first sample, in the world (at rest).
    pub start_state: CoMState,
    /// The CoM state at the last sample, in the world (at rest).
    pub end_state: CoMState,
    /// Max norm of the final rest conditions (CoM position above the rest point, velocity
    /// zero) \[m, m/s\].
    pub rest_residual: f64,
    /// Max norm of the whole shooting residual (continuity at every node and rest).
    pub residual: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// Residual after each iteration (the first is the seed's).
    pub residual_history: Vec<f64>,
    /// The step-length scales of a continuation's converged stages (empty when the walk was
    /// solved directly from the LIP's); the last is 1.
    pub continuation: Vec<f64>,
    /// The largest distance the solver moved a point of the desired ZMP path away from the
    /// plan's nominal path \[m\].
    pub zmp_max_shift: f64,
}

/// The physical checks of one impact.
#[derive(Clone, Debug, PartialEq)]
pub struct ImpactCheck {
    /// Normal impulse \[N s\] (must be > 0).
    pub normal_impulse: f64,
    /// |tangential impulse| / normal impulse (must be <= mu).
    pub friction_ratio: f64,
    /// Vertical velocity of the old stance sole just after the impact \[m/s\] (must be >= 0:
    /// it leaves the ground).
    pub takeoff_velocity: f64,
}

/// Everything a run produces.
#[derive(Clone, Debug, PartialEq)]
pub struct GaitResult {
    /// Robot name.
    pub robot: String,
    /// Joint names, URDF order.
    pub joint_names: Vec<String>,
    /// Body names (for the stick figure), body order of `Sample::body_positions`.
    pub body_names: Vec<String>,
    /// Parent of each body (`usize::MAX` for the root), for drawing links.
    pub body_parents: Vec<usize>,
    /// Side and role of each joint, URDF order.
    pub joint_sides: Vec<JointSide>,
    /// Side of each body (the side of the joint that moves it; body 0, the left stance's root,
    /// is the left foot).
    pub body_sides: Vec<Side>,
    /// Robot mass \[kg\].
    pub mass: f64,
    /// The reduced model.
    pub model: ReducedModel,
    /// The phase variable.
    pub phase: Phase,
    /// The periodic orbit (`None` for a walk).
    pub periodic: Option<PeriodicReport>,
    /// The walk from standing to standing (`None` for a periodic gait).
    pub walk: Option<WalkReport>,
    /// The 3D LIP periodic state for the same (first) step (`None` for a walk).
    pub lip_end_state: Option<CoMState>,
    /// Every sample, uniform dt, both ends of every step included.
    pub samples: Vec<Sample>,
    /// Footprints of the stance soles.
    pub footprints: Vec<Footprint>,
    /// Feasibility figures.
    pub feasibility: Feasibility,
    /// Number of output steps.
    pub steps: usize,
    /// Wall time of the solve \[s\].
    pub solve_seconds: f64,
}
