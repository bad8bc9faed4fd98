//! The gait spec: one declarative description of a periodic gait, or of a walk from
//! standing to standing (RON). Every field, its unit and default is documented in
//! `specs/README.md`.

use crate::optimize::{Constraints, Objective};
use crate::problem::{Enforce, JointTarget, Phase, ReducedModel, SolverOptions, SwingShape};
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
    pub model: ReducedModel,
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
    pub solver: SolverOptions,
    /// Which feasibility violations make the run fail (all are reported anyway).
    #[serde(default)]
    pub fail_on: Enforce,
    /// Extra left/right joint pairs for the mirror E, when names do not tell.
    #[serde(default)]
    pub mirror_pairs: Vec<(String, String)>,
    /// What to draw.
    #[serde(default)]
    pub draw: Draw,
    /// A walk from standing to standing along a footstep plan, `steps[0]` the template step
    /// of every footstep; `None`: the periodic gait.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub walk: Option<WalkSpec>,
    /// The step's free numbers optimized within bounds for an objective under the joint,
    /// torque and contact constraints (`egait run` writes the optimized gait); `None`: the
    /// gait as written.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimize: Option<OptimizeSpec>,
    /// A grid of one or two of the step's numbers, each point's gait solved and checked
    /// (`egait sweep`); `None`: no sweep.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepSpec>,
}

/// An optimization of the step's free numbers (`crate::optimize`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimizeSpec {
    /// The decision variables: a place of the step (`com_height`, `pelvis_end.pitch`,
    /// `zmp.x`, `upper_body.RShoulderPitch`...) and its bounds; each starts at the step's
    /// value.
    pub variables: Vec<VariableSpec>,
    /// What is minimized (the speed: maximized).
    #[serde(default)]
    pub objective: Objective,
    /// What the gait must satisfy.
    #[serde(default)]
    pub constraints: Constraints,
    /// Most evaluations (periodic searches).
    #[serde(default = "defaults::max_evaluations")]
    pub max_evaluations: usize,
    /// COBYLA's first steps, a fraction of each variable's range.
    #[serde(default = "defaults::initial_step")]
    pub initial_step: f64,
    /// COBYLA stops when its steps are this fraction of each range.
    #[serde(default = "defaults::tolerance")]
    pub tolerance: f64,
    /// COBYLA started again from the best trial at most this many times, while each round
    /// improves on it.
    #[serde(default = "defaults::restarts")]
    pub restarts: usize,
}

/// One decision variable.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariableSpec {
    /// Where it is in the step (the spec's own field names).
    pub place: String,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

/// A sweep over a grid of one or two places.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// One or two axes; with two, the first is the map's x axis.
    pub axes: Vec<AxisSpec>,
    /// What a point must satisfy to be feasible.
    #[serde(default)]
    pub constraints: Constraints,
}

/// One axis of a sweep: `count` values evenly spaced from `from` to `to`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisSpec {
    /// Where it is in the step.
    pub place: String,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values (>= 1).
    pub count: usize,
}

/// A walk from standing to standing: an initial double support at rest, each footstep's
/// single support followed by a double support, the final double support ending at rest.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WalkSpec {
    /// Where the feet land.
    pub footsteps: FootstepsSpec,
    /// What one generated step may do (generated plans only; default: the template step's
    /// length and width, [`defaults::max_turn`], the left foot first).
    #[serde(default)]
    pub limits: Option<LimitsSpec>,
    /// Duration of the double support after each footstep but the last \[s\] (0: the
    /// instantaneous exchange).
    #[serde(default = "defaults::double_support")]
    pub double_support: f64,
    /// Duration of the initial double support, at rest at its start \[s\].
    #[serde(default = "defaults::rest_double_support")]
    pub start_double_support: f64,
    /// Duration of the final double support, at rest at its end \[s\].
    #[serde(default = "defaults::rest_double_support")]
    pub end_double_support: f64,
    /// Footsteps that differ from the template step, by index (from 0).
    #[serde(default)]
    pub overrides: Vec<OverrideSpec>,
}

/// A footstep plan: explicit footsteps, or generated from a path of the midpoint between the
/// soles (which starts at the origin facing +x) within `limits`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum FootstepsSpec {
    /// Footsteps in the world, from standing at `start`.
    Explicit {
        /// The soles before the first footstep.
        #[serde(default)]
        start: StartSpec,
        /// The footsteps, the feet alternating.
        steps: Vec<FootstepSpec>,
    },
    /// Straight ahead by `distance` \[m\] (>= 0), then the trailing foot beside the leading one.
    Straight {
        /// \[m\]
        distance: f64,
    },
    /// Along a circle of `radius` \[m\] (> width / 2) through `angle` \[rad\] (positive: to
    /// the left).
    Arc {
        /// \[m\]
        radius: f64,
        /// \[rad\]
        angle: f64,
    },
    /// On the spot by `angle` \[rad\] (positive: to the left).
    TurnInPlace {
        /// \[rad\]
        angle: f64,
    },
    /// Along a polyline of (x, y) points \[m\], from standing at the first facing the first
    /// segment, turning on the spot at each corner.
    Waypoints(Vec<(f64, f64)>),
}

/// Where an explicit plan stands before its first footstep.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum StartSpec {
    /// The soles as they stand at the robot's zero pose, their midpoint at the origin facing +x.
    #[default]
    ZeroPose,
    /// The soles side by side this far apart \[m\], their midpoint at the origin facing +x.
    Width(f64),
    /// Each sole in the world.
    Soles {
        /// The left sole.
        left: PoseSpec,
        /// The right sole.
        right: PoseSpec,
    },
}

/// A sole on the ground, in the world.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseSpec {
    /// \[m\]
    pub x: f64,
    /// \[m\]
    pub y: f64,
    /// Heading \[rad\].
    #[serde(default)]
    pub yaw: f64,
}

/// One explicit footstep: `foot` lifts and lands at (x, y, yaw) in the world.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FootstepSpec {
    /// The foot that moves.
    pub foot: Stance,
    /// \[m\]
    pub x: f64,
    /// \[m\]
    pub y: f64,
    /// Heading of the landing sole \[rad\].
    #[serde(default)]
    pub yaw: f64,
}

/// The limits of a generated plan's steps, each measured in the stance sole's frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsSpec {
    /// Largest step ahead or behind \[m\] (default: the template step's `length`).
    #[serde(default)]
    pub max_length: Option<f64>,
    /// Lateral distance between the soles \[m\] (default: the template step's `width`).
    #[serde(default)]
    pub width: Option<f64>,
    /// Largest turn of a step \[rad\], in (0, pi/2] (default [`defaults::max_turn`]).
    #[serde(default)]
    pub max_turn: Option<f64>,
    /// The foot that moves first (default `left`: the paper's first stance is the right foot).
    #[serde(default)]
    pub first_foot: Option<Stance>,
}

/// A footstep whose motion differs from the template step: every field given replaces the
/// template's for footstep `footstep`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OverrideSpec {
    /// The footstep (from 0).
    pub footstep: usize,
    /// Single-support duration \[s\].
    #[serde(default)]
    pub duration: Option<f64>,
    /// Duration of the double support after this footstep \[s\] (not the last footstep's:
    /// that is `end_double_support`).
    #[serde(default)]
    pub double_support: Option<f64>,
    /// CoM height at the start and end of the step \[m\].
    #[serde(default)]
    pub com_height: Option<f64>,
    /// Extra CoM height at mid-step \[m\].
    #[serde(default)]
    pub com_bump: Option<f64>,
    /// Swing-sole height at mid-step \[m\].
    #[serde(default)]
    pub swing_height: Option<f64>,
    /// Vertical swing-sole velocity at landing \[m/s\].
    #[serde(default)]
    pub landing_velocity: Option<f64>,
    /// Shape of the desired trajectories.
    #[serde(default)]
    pub swing: Option<SwingShape>,
    /// Desired ZMP in the stance frame.
    #[serde(default)]
    pub zmp: Option<ZmpSpec>,
    /// Pelvis roll, pitch, yaw at the end of the step \[rad\].
    #[serde(default)]
    pub pelvis_end: Option<(f64, f64, f64)>,
    /// Upper-body targets (replacing the template's list as a whole).
    #[serde(default)]
    pub upper_body: Option<Vec<(String, JointTarget)>>,
}

impl OverrideSpec {
    /// The template step with this override's fields in place.
    pub fn applied_to(&self, template: &StepSpec) -> StepSpec {
        let mut s = template.clone();
        let set = |slot: &mut f64, v: Option<f64>| {
            if let Some(v) = v {
                *slot = v;
            }
        };
        set(&mut s.duration, self.duration);
        set(&mut s.com_height, self.com_height);
        set(&mut s.com_bump, self.com_bump);
        set(&mut s.swing_height, self.swing_height);
        set(&mut s.landing_velocity, self.landing_velocity);
        if let Some(swing) = self.swing {
            s.swing = swing;
        }
        if let Some(zmp) = &self.zmp {
            s.zmp = zmp.clone();
        }
        if let Some(pelvis) = self.pelvis_end {
            s.pelvis_end = pelvis;
        }
        if let Some(upper) = &self.upper_body {
            s.upper_body = upper.clone();
        }
        s
    }

    /// Whether this override sets the step field `field` (a [`StepSpec`] field name).
    pub fn sets(&self, field: &str) -> bool {
        match field {
            "duration" => self.duration.is_some(),
            "com_height" => self.com_height.is_some(),
            "com_bump" => self.com_bump.is_some(),
            "swing_height" => self.swing_height.is_some(),
            "landing_velocity" => self.landing_velocity.is_some(),
            "swing" => self.swing.is_some(),
            "zmp" => self.zmp.is_some(),
            "pelvis_end" => self.pelvis_end.is_some(),
            "upper_body" => self.upper_body.is_some(),
            _ => false,
        }
    }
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

/// Default values of the spec's fields: the defaults of the problem API
/// ([`crate::robot::RobotSetup::romeo`], [`crate::problem::Contact`],
/// [`crate::problem::Sampling`]), in the spec's shapes.
pub mod defaults {
    use crate::problem::{Contact, Sampling};
    use crate::result::Stance;
    use crate::robot::RobotSetup;

    /// ROMEO's pelvis link.
    pub fn pelvis() -> String {
        RobotSetup::romeo().pelvis
    }
    /// ROMEO's sole: from its force-sensor frames (x from -0.04 to 0.13 m, y +-0.0337 m
    /// around the sole origin, wider on the outer side).
    pub fn sole_polygon() -> Vec<(f64, f64)> {
        Contact::default().sole_polygon.iter().map(|&[x, y]| (x, y)).collect()
    }
    /// The paper's first stance.
    pub fn first_stance() -> Stance {
        Stance::Right
    }
    /// The paper's mu.
    pub fn friction() -> f64 {
        Contact::default().friction
    }
    /// Standard gravity.
    pub fn gravity() -> f64 {
        egait_rbd::STANDARD_GRAVITY
    }
    /// 1 ms.
    pub fn sample_period() -> f64 {
        Sampling::default().period
    }
    /// Four steps.
    pub fn output_steps() -> usize {
        Sampling::default().steps
    }
    /// The optimizer's default evaluations.
    pub fn max_evaluations() -> usize {
        crate::optimize::OptimizerOptions::default().max_evaluations
    }
    /// The optimizer's default first steps.
    pub fn initial_step() -> f64 {
        crate::optimize::OptimizerOptions::default().initial_step
    }
    /// The optimizer's default stopping steps.
    pub fn tolerance() -> f64 {
        crate::optimize::OptimizerOptions::default().tolerance
    }
    /// The optimizer's default restarts.
    pub fn restarts() -> usize {
        crate::optimize::OptimizerOptions::default().restarts
    }
    /// `true`.
    pub fn yes() -> bool {
        true
    }
    /// 0.2 s between two steps of a walk.
    pub fn double_support() -> f64 {
        crate::problem::DEFAULT_DOUBLE_SUPPORT
    }
    /// 1 s at rest at both ends of a walk.
    pub fn rest_double_support() -> f64 {
        crate::problem::DEFAULT_REST_DOUBLE_SUPPORT
    }
    /// The largest turn of a generated step: 0.3 rad (17 degrees).
    pub fn max_turn() -> f64 {
        0.3
    }
}
