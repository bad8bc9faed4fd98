//! The gait spec: one declarative description of a periodic gait (RON). Every field, its
//! unit and default is documented in `specs/README.md`.

use crate::result::Stance;
use serde::{Deserialize, Serialize};

/// A whole gait.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaitSpec {
    /// Name of the gait (default: the spec file's stem).
    #[serde(default)]
    pub name: Option<String>,
    /// The robot.
    #[serde(default)]
    pub robot: RobotSource,
    /// The pelvis link, whose roll/pitch/yaw are controlled.
    #[serde(default = "defaults::pelvis")]
    pub pelvis: String,
    /// The sole frames.
    #[serde(default)]
    pub soles: Soles,
    /// The support polygon of a sole, in the LEFT sole frame (x forward, y left) \[m\],
    /// counter-clockwise; the right sole uses its mirror image.
    #[serde(default = "defaults::sole_polygon")]
    pub sole_polygon: Vec<(f64, f64)>,
    /// Margin the ZMP must keep from the polygon's edges \[m\].
    #[serde(default)]
    pub zmp_margin: f64,
    /// Reduced model that generates the CoM motion.
    #[serde(default)]
    pub model: ModelKind,
    /// What the desired trajectories are functions of.
    #[serde(default)]
    pub phase: Phase,
    /// Stance foot of the first step (the paper's cases stand on the right foot, the swing
    /// foot at +y).
    #[serde(default = "defaults::first_stance")]
    pub first_stance: Stance,
    /// One step (symmetric gait: the next step is its mirror image) or two (S1, S2: an
    /// asymmetric gait, e.g. turning), S1 on `first_stance`. Each is written as if standing
    /// on the right foot (swing foot landing at +y, the paper's convention); a step on the
    /// left foot uses its mirror image.
    pub steps: Vec<StepSpec>,
    /// Rigid impact of the landing foot (eq. 4); false: the exchange keeps the velocities
    /// (the swing foot must land with zero velocity).
    #[serde(default)]
    pub impact: bool,
    /// Friction coefficient between sole and ground.
    #[serde(default = "defaults::friction")]
    pub friction: f64,
    /// Gravity \[m/s^2\], along -z.
    #[serde(default = "defaults::gravity")]
    pub gravity: f64,
    /// Output sample period \[s\].
    #[serde(default = "defaults::sample_period")]
    pub sample_period: f64,
    /// Number of steps in the output trajectory.
    #[serde(default = "defaults::output_steps")]
    pub output_steps: usize,
    /// Periodic-orbit search and integration settings.
    #[serde(default)]
    pub solver: SolverSpec,
    /// Which feasibility violations make the run fail (all are reported anyway).
    #[serde(default)]
    pub fail_on: FailOn,
    /// Extra left/right joint pairs for the mirror E, when names do not tell.
    #[serde(default)]
    pub mirror_pairs: Vec<(String, String)>,
    /// What to draw.
    #[serde(default)]
    pub draw: Draw,
}

/// Where the robot description comes from.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum RobotSource {
    /// The embedded ROMEO.
    #[default]
    Romeo,
    /// A URDF file, relative to the spec file.
    Urdf(String),
}

/// The two sole frames.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Soles {
    /// Left sole.
    pub left: SoleFrame,
    /// Right sole.
    pub right: SoleFrame,
}

impl Default for Soles {
    fn default() -> Self {
        Soles { left: SoleFrame::Frame("l_sole".into()), right: SoleFrame::Frame("r_sole".into()) }
    }
}

/// A sole frame: a URDF link or frame, or a link plus a fixed offset (many URDFs have no
/// sole frame: the ankle link's origin sits above the ground).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum SoleFrame {
    /// A URDF link (fixed child links are frames).
    Frame(String),
    /// A link and the sole's position in it \[m\] (axes of the link).
    Offset {
        /// The link.
        link: String,
        /// Offset of the sole origin in the link frame \[m\].
        xyz: (f64, f64, f64),
    },
}

/// Which reduced model generates the CoM motion.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum ModelKind {
    /// The essential model (exact ZMP on the complete model).
    #[default]
    Essential,
    /// The 3D LIP (the CoM from eqs. 19-20), replayed on the complete model.
    Lip,
}

/// The abscissa of the desired trajectories.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    /// Time: theta = (x, y, t), eq. (36); each step lasts `duration`.
    #[default]
    Time,
    /// The CoM x (virtual constraints): theta = (x, y), eq. (35); the periodic search fixes
    /// the step duration to `duration`.
    Com,
}

/// One step's parameters (Table 1 of the paper), written for a step standing on the right
/// foot (the swing foot lands at +y); a left-stance step runs its mirror image.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepSpec {
    /// Step length S: the swing sole lands at x = S in the stance frame \[m\].
    pub length: f64,
    /// Step width D: the swing sole lands at |y| = D \[m\].
    pub width: f64,
    /// Step duration T \[s\].
    pub duration: f64,
    /// CoM height z0 at the start and end of the step \[m\].
    pub com_height: f64,
    /// Swing-sole height at mid-step hz \[m\].
    pub swing_height: f64,
    /// Swing-sole yaw at landing, in the stance frame \[rad\].
    #[serde(default)]
    pub foot_yaw_end: f64,
    /// Swing-sole yaw expected at lift-off \[rad\]: a consistency check only (the start of
    /// every controlled variable comes from the exchange).
    #[serde(default)]
    pub foot_yaw_start: Option<f64>,
    /// Extra CoM height at mid-step alpha_z \[m\] (polynomial swing only).
    #[serde(default)]
    pub com_bump: f64,
    /// Vertical velocity of the swing sole at landing v_z \[m/s\] (<= 0; polynomial swing).
    #[serde(default)]
    pub landing_velocity: f64,
    /// Shape of the desired trajectories.
    #[serde(default)]
    pub swing: SwingShape,
    /// Desired ZMP in the stance frame.
    #[serde(default)]
    pub zmp: ZmpSpec,
    /// Pelvis roll, pitch, yaw at the end of the step, in the stance frame \[rad\].
    #[serde(default)]
    pub pelvis_end: (f64, f64, f64),
    /// Upper-body (and every other non-leg) joint targets by joint name; joints not listed
    /// stay at 0.
    #[serde(default)]
    pub upper_body: Vec<(String, JointTarget)>,
}

/// Shape of a step's desired trajectories.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum SwingShape {
    /// Section 6.1.1: cycloids (zero velocity at both ends, no impact); every other
    /// variable blends from its start value to its end value on the same cycloidal law.
    #[default]
    Cycloid,
    /// Sections 6.2-6.3: polynomials from boundary conditions (start value and velocity from
    /// the exchange, end value, mid-step values for the CoM bump and the swing height).
    Polynomial,
}

/// The desired ZMP of a step, in the stance frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ZmpSpec {
    /// A fixed point (x, y) \[m\].
    Fixed(f64, f64),
    /// Section 6.3.2: p_x a cubic from x.0 to x.1, p_y a quartic through y.0, y.1 (mid-step),
    /// y.2, with zero slopes at both ends \[m\].
    Path {
        /// Start and end of p_x.
        x: (f64, f64),
        /// Start, middle and end of p_y.
        y: (f64, f64, f64),
    },
}

impl Default for ZmpSpec {
    fn default() -> Self {
        ZmpSpec::Fixed(0.0, 0.0)
    }
}

/// A joint's desired value over a step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum JointTarget {
    /// The same value at the end of every step \[rad\].
    Constant(f64),
    /// From a start value to an end value over the step \[rad\] (Case III's k0, kf).
    Ramp(f64, f64),
}

/// Settings of the periodic search and the integration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    /// Relative tolerance of the ODE integrator.
    #[serde(default = "defaults::rtol")]
    pub rtol: f64,
    /// Absolute tolerance of the ODE integrator.
    #[serde(default = "defaults::atol")]
    pub atol: f64,
    /// Periodicity residual to reach (max norm).
    #[serde(default = "defaults::tolerance")]
    pub tolerance: f64,
    /// Newton iterations allowed.
    #[serde(default = "defaults::max_iterations")]
    pub max_iterations: usize,
    /// Shooting segments per step.
    #[serde(default = "defaults::segments")]
    pub segments: usize,
    /// How periodicity is imposed.
    #[serde(default)]
    pub symmetry: SymmetryMethod,
    /// Wall-clock budget of the periodic search, continuation included \[s\]: a search
    /// that has not converged by then fails, saying so.
    #[serde(default = "defaults::time_budget")]
    pub time_budget: f64,
}

impl Default for SolverSpec {
    fn default() -> Self {
        SolverSpec {
            rtol: defaults::rtol(),
            atol: defaults::atol(),
            tolerance: defaults::tolerance(),
            max_iterations: defaults::max_iterations(),
            segments: defaults::segments(),
            symmetry: SymmetryMethod::default(),
            time_budget: defaults::time_budget(),
        }
    }
}

/// How a periodic orbit is defined.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum SymmetryMethod {
    /// One step and its mirror image (approximate when the URDF is not exactly symmetric).
    Mirror,
    /// The mirror search, then a two-step search on the real left and right models from it:
    /// the exact periodic gait.
    #[default]
    MirrorThenTwoStep,
    /// Two steps on the real left and right models (required for two different steps).
    TwoStep,
}

/// Feasibility violations that make the run fail.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FailOn {
    /// ZMP outside the sole polygon (with its margin).
    #[serde(default)]
    pub zmp_outside: bool,
    /// Fz <= 0 or |F_tan| > mu Fz, or an unphysical impulse.
    #[serde(default)]
    pub contact: bool,
    /// Joint outside its URDF position limits.
    #[serde(default)]
    pub joint_limits: bool,
    /// Torque above its URDF effort limit.
    #[serde(default)]
    pub torque_limits: bool,
}

/// Which plots and pages to write.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Draw {
    /// Top view: footprints, sole polygons, CoM and ZMP paths.
    #[serde(default = "defaults::yes")]
    pub top_view: bool,
    /// CoM velocity against time.
    #[serde(default = "defaults::yes")]
    pub com_velocity: bool,
    /// Normal and tangential ground force with the friction limit.
    #[serde(default = "defaults::yes")]
    pub ground_forces: bool,
    /// Joint torques.
    #[serde(default = "defaults::yes")]
    pub torques: bool,
    /// The self-contained animation page.
    #[serde(default = "defaults::yes")]
    pub animation: bool,
}

impl Default for Draw {
    fn default() -> Self {
        Draw { top_view: true, com_velocity: true, ground_forces: true, torques: true, animation: true }
    }
}

/// Default values of the spec's fields.
pub mod defaults {
    use crate::result::Stance;

    /// ROMEO's pelvis link.
    pub fn pelvis() -> String {
        "body".into()
    }
    /// ROMEO's sole: from its force-sensor frames (x from -0.04 to 0.13 m, y +-0.0337 m
    /// around the sole origin, wider on the outer side).
    pub fn sole_polygon() -> Vec<(f64, f64)> {
        vec![(-0.04, -0.0337), (0.13, -0.0337), (0.13, 0.0337), (-0.04, 0.0337)]
    }
    /// The paper's first stance.
    pub fn first_stance() -> Stance {
        Stance::Right
    }
    /// The paper's mu.
    pub fn friction() -> f64 {
        0.7
    }
    /// Standard gravity.
    pub fn gravity() -> f64 {
        9.81
    }
    /// 1 ms.
    pub fn sample_period() -> f64 {
        1e-3
    }
    /// Four steps.
    pub fn output_steps() -> usize {
        4
    }
    /// Integrator relative tolerance.
    pub fn rtol() -> f64 {
        1e-11
    }
    /// Integrator absolute tolerance.
    pub fn atol() -> f64 {
        1e-12
    }
    /// Periodicity residual.
    pub fn tolerance() -> f64 {
        1e-10
    }
    /// Newton iterations.
    pub fn max_iterations() -> usize {
        30
    }
    /// Shooting segments per step.
    pub fn segments() -> usize {
        4
    }
    /// Search budget: 10 s.
    pub fn time_budget() -> f64 {
        10.0
    }
    /// `true`.
    pub fn yes() -> bool {
        true
    }
}
