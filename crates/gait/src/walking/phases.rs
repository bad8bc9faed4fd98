//! The phases of a walk as the shooting sees them: each phase's frame (the sole Sigma0 is
//! rooted at), its definition ([`StanceStep`]: the footstep's single support, or a double
//! support that holds every controlled variable but the CoM where it stands), its shooting
//! segments, and its desired ZMP path: a single support's is its step's, exactly; a double
//! support's transfer path has the solver's correction.

use crate::footsteps::FootstepPlan;
use crate::plan::{StanceStep, desired_zmp_path};
use crate::problem::{DesiredZmp, MAX_SEGMENTS, Phase, PlannedPhase, SwingShape, WalkProblem};
use crate::result::{GroundPose, PhaseSupport, Stance};
use egait_essential::trajectory::{Polynomial, Profile, TrajectoryError};
use egait_essential::{Abscissa, ControlledVariable, ZmpPath};
use egait_kinematics::{
    COM_Z, FIRST_JOINT, PELVIS_PITCH, PELVIS_ROLL, PELVIS_YAW, SWING_X, SWING_Y, SWING_YAW, TaskModel,
};

/// Unknowns per ZMP correction of a double support: the shift `[dx, dy]` of its transfer
/// path's mid-phase point, in its frame.
pub(crate) const CORRECTION_DIM: usize = 2;

/// One phase, resolved.
#[derive(Clone, Debug)]
pub(crate) struct WalkPhaseDef {
    /// As planned (support, duration, soles).
    pub(crate) planned: PlannedPhase,
    /// The frame Sigma0 of the phase in the world.
    pub(crate) frame: GroundPose,
    /// The single support's resolved step (None for a double support, whose definition
    /// comes from the state it starts in: [`hold_still`]).
    pub(crate) step: Option<StanceStep>,
    /// Index among the double supports (its corrections), for a double support.
    pub(crate) double_index: Option<usize>,
    /// Shooting segments.
    pub(crate) segments: usize,
    /// CoM height of the phase \[m\] (the LIP seed's pendulum).
    pub(crate) com_height: f64,
}

impl WalkPhaseDef {
    /// The sole the phase is not rooted at (the swing foot's, or the other foot's in a double
    /// support), in the phase's frame.
    pub(crate) fn other_sole(&self) -> GroundPose {
        self.frame.relative(&self.planned.soles[slot(self.planned.stance.other())])
    }
}

/// The phases of `problem`, each with its frame, definition and segments.
pub(crate) fn resolve_phases(problem: &WalkProblem) -> Vec<WalkPhaseDef> {
    let robot = problem.robot();
    let planned = problem.phases();
    let segments = problem.solver().segments;
    // The shortest segment a single support has: double supports are cut alike (at most
    // MAX_SEGMENTS of them).
    let segment_length =
        problem.steps().iter().map(|s| s.step.duration / segments as f64).fold(f64::INFINITY, f64::min);
    let mut double = 0;
    planned
        .iter()
        .map(|p| {
            let frame = p.soles[slot(p.stance)];
            let (step, double_index, n_segments, com_height) = match p.support {
                PhaseSupport::Single(stance) => {
                    let k = p.footstep.expect("a single support belongs to a footstep");
                    let s = &problem.steps()[k].step;
                    let model = robot.stance(stance).task.model();
                    let def = StanceStep::resolve(s, stance, Phase::Time, &robot.mirror, model);
                    (Some(def), None, segments, s.com_height)
                }
                PhaseSupport::Double => {
                    let k = p.footstep.unwrap_or(0);
                    let n =
                        (p.duration / segment_length - 1e-9).ceil().clamp(1.0, MAX_SEGMENTS as f64) as usize;
                    double += 1;
                    (None, Some(double - 1), n, problem.steps()[k].step.com_height)
                }
            };
            WalkPhaseDef { planned: *p, frame, step, double_index, segments: n_segments, com_height }
        })
        .collect()
}

/// The index of `foot`'s sole in `[left, right]`.
pub(crate) fn slot(foot: Stance) -> usize {
    match foot {
        Stance::Left => 0,
        Stance::Right => 1,
    }
}

/// A double support's definition from the task state it starts in (`xi`, stance frame):
/// every controlled variable but the CoM horizontal position ends where it starts (the
/// swing sole is the other foot, flat on the ground; the CoM height, pelvis and upper body
/// stand still), over `duration`, with the ZMP `zmp`.
pub(crate) fn hold_still(
    stance: Stance,
    task: &TaskModel,
    xi: &[f64],
    duration: f64,
    zmp: DesiredZmp,
) -> StanceStep {
    let model = task.model();
    let mut joint_end = vec![0.0; model.nq()];
    for (i, &j) in task.other_joints().iter().enumerate() {
        joint_end[j] = xi[FIRST_JOINT + i];
    }
    StanceStep {
        stance,
        phase: Phase::Time,
        shape: SwingShape::Polynomial,
        duration,
        landing: [xi[SWING_X], xi[SWING_Y]],
        landing_yaw: xi[SWING_YAW],
        com_height: xi[COM_Z],
        com_bump: 0.0,
        swing_height: 0.0,
        landing_velocity: 0.0,
        zmp,
        pelvis_end: [xi[PELVIS_ROLL], xi[PELVIS_PITCH], xi[PELVIS_YAW]],
        joint_end,
    }
}

/// The start and end points of a single support's desired ZMP (its stance frame).
fn path_ends(zmp: &DesiredZmp) -> ([f64; 2], [f64; 2]) {
    match *zmp {
        DesiredZmp::Fixed { x, y } => ([x, y], [x, y]),
        DesiredZmp::Path { x, y } => ([x[0], y[0]], [x[1], y[2]]),
    }
}

/// The desired ZMP of one phase, in its frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum PhaseZmp {
    /// A single support's: the step's own desired ZMP, exactly.
    Step(DesiredZmp),
    /// A double support's transfer: from `from` to `to`, through `mid` at mid-phase, each
    /// coordinate the quartic with zero slopes at both ends (the straight line from `from`
    /// to `to` when `mid` is its midpoint).
    Transfer {
        /// At the start \[m\].
        from: [f64; 2],
        /// At mid-phase \[m\].
        mid: [f64; 2],
        /// At the end \[m\].
        to: [f64; 2],
    },
}

impl PhaseZmp {
    /// As a path over `[0, duration]` of time.
    pub(crate) fn path(&self, duration: f64) -> Result<ZmpPath, TrajectoryError> {
        match *self {
            PhaseZmp::Step(zmp) => desired_zmp_path(&zmp, 0.0, duration, Abscissa::External(0)),
            PhaseZmp::Transfer { from, mid, to } => {
                let quartic = |i: usize| -> Result<ControlledVariable, TrajectoryError> {
                    let profile = Polynomial::quartic_through_midpoint(
                        0.0,
                        from[i],
                        0.0,
                        0.5 * duration,
                        mid[i],
                        duration,
                        to[i],
                        0.0,
                    )?;
                    Ok(ControlledVariable {
                        profile: Profile::Polynomial(profile),
                        abscissa: Abscissa::External(0),
                    })
                };
                Ok(ZmpPath { x: quartic(0)?, y: quartic(1)? })
            }
        }
    }

    /// The point at the start.
    pub(crate) fn start(&self) -> [f64; 2] {
        match self {
            PhaseZmp::Step(zmp) => path_ends(zmp).0,
            PhaseZmp::Transfer { from, .. } => *from,
        }
    }
}

/// The desired ZMP of every phase, each in its phase's frame: the single supports' as their
/// steps give them; each double support's from where the phase before ended (the start rest
/// point for the first) to where the phase after starts (the end rest point for the last),
/// its mid-phase point the midpoint shifted by its correction (one block of
/// [`CORRECTION_DIM`] per double support, in its frame).
pub(crate) fn zmp_paths(phases: &[WalkPhaseDef], corrections: &[f64], rest: [[f64; 2]; 2]) -> Vec<PhaseZmp> {
    let world_ends = |p: usize| -> Option<([f64; 2], [f64; 2])> {
        let step = phases.get(p)?.step.as_ref()?;
        let (s, e) = path_ends(&step.zmp);
        Some((phases[p].frame.to_world(s), phases[p].frame.to_world(e)))
    };
    phases
        .iter()
        .enumerate()
        .map(|(p, phase)| match (&phase.step, phase.double_index) {
            (Some(step), _) => PhaseZmp::Step(step.zmp),
            (None, Some(k)) => {
                let from = if p == 0 { rest[0] } else { world_ends(p - 1).map_or(rest[0], |e| e.1) };
                let to = world_ends(p + 1).map_or(rest[1], |e| e.0);
                let (a, b) = (phase.frame.to_local(from), phase.frame.to_local(to));
                let c = &corrections[CORRECTION_DIM * k..CORRECTION_DIM * (k + 1)];
                let mid = [0.5 * (a[0] + b[0]) + c[0], 0.5 * (a[1] + b[1]) + c[1]];
                PhaseZmp::Transfer { from: a, mid, to: b }
            }
            (None, None) => unreachable!("a double support has a correction block"),
        })
        .collect()
}

/// The unknowns (indices into the corrections) that phase `p`'s ZMP path moves with: its
/// own block for a double support, none for a single support.
pub(crate) fn corrections_of(phases: &[WalkPhaseDef], p: usize) -> std::ops::Range<usize> {
    match phases[p].double_index {
        Some(k) => CORRECTION_DIM * k..CORRECTION_DIM * (k + 1),
        None => 0..0,
    }
}

/// The weight of the CoM's distance at the end of a single support from the midpoint
/// between the soles, against the ZMP corrections' (both in m).
pub(crate) const LANDING_COM_WEIGHT: f64 = 10.0;

/// For every single support: its phase index and the midpoint between its stance sole and
/// the sole that lands at its end (world).
pub(crate) fn landing_midpoints(phases: &[WalkPhaseDef]) -> Vec<(usize, [f64; 2])> {
    phases
        .iter()
        .enumerate()
        .filter_map(|(p, phase)| {
            let PhaseSupport::Single(stance) = phase.planned.support else { return None };
            let landed = phases.get(p + 1)?.planned.soles[slot(stance.other())];
            Some((p, [0.5 * (phase.frame.x + landed.x), 0.5 * (phase.frame.y + landed.y)]))
        })
        .collect()
}

/// The soles of the plan's standing ends, for [`zmp_paths`]'s rest points.
pub(crate) fn rest_points(plan: &FootstepPlan) -> [[f64; 2]; 2] {
    let mid = |[l, r]: [GroundPose; 2]| [0.5 * (l.x + r.x), 0.5 * (l.y + r.y)];
    [mid(plan.start()), mid(plan.end())]
}
