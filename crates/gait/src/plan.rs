//! One step's desired motion (sections 6.1-6.3), built from the step parameters and the
//! state just after the exchange: every controlled variable starts where the exchange left
//! it, with the velocity the exchange gave it (`h(q+, qd+)`, section 6.2), and ends at the
//! step's target.

use crate::exchange::PostExchange;
use crate::problem::{DesiredZmp, Phase, Step, SwingShape};
use crate::result::Stance;
use crate::symmetry::Mirror;
use egait_essential::trajectory::{CycloidAdvance, CycloidLift, Polynomial, Profile, TrajectoryError};
use egait_essential::{Abscissa, ControlledVariable, DesiredMotion, External, StepEnd, ZmpPath};
use egait_kinematics::{
    COM_Z, FIRST_JOINT, PELVIS_PITCH, PELVIS_ROLL, PELVIS_YAW, SWING_PITCH, SWING_ROLL, SWING_X, SWING_Y,
    SWING_YAW, SWING_Z, TaskModel, wrap_angle,
};
use egait_rbd::Model;

/// A [`Step`] resolved for the foot it stands on: steps are written for a right stance
/// (swing foot at +y, the paper's convention); a left stance uses their mirror image, and
/// every target is an end value in this stance's Sigma0.
#[derive(Clone, Debug, PartialEq)]
pub struct StanceStep {
    /// The stance foot.
    pub stance: Stance,
    /// Phase variable.
    pub phase: Phase,
    /// Trajectory shape.
    pub shape: SwingShape,
    /// Duration T \[s\].
    pub duration: f64,
    /// Landing position of the swing sole in Sigma0 `(S, +-D)` \[m\].
    pub landing: [f64; 2],
    /// Landing yaw of the swing sole \[rad\].
    pub landing_yaw: f64,
    /// CoM height at the ends z0 \[m\].
    pub com_height: f64,
    /// CoM bump at mid-step \[m\].
    pub com_bump: f64,
    /// Swing height at mid-step \[m\].
    pub swing_height: f64,
    /// Landing vertical velocity \[m/s\].
    pub landing_velocity: f64,
    /// Desired ZMP, in this stance's Sigma0.
    pub zmp: DesiredZmp,
    /// Pelvis roll, pitch, yaw at the end \[rad\].
    pub pelvis_end: [f64; 3],
    /// End value of every joint (URDF order; only the non-leg ones are used) \[rad\].
    pub joint_end: Vec<f64>,
}

impl StanceStep {
    /// Resolves `step` for `stance` (mirrored through E for a left stance).
    pub fn resolve(step: &Step, stance: Stance, phase: Phase, mirror: &Mirror, model: &Model) -> StanceStep {
        let m = match stance {
            Stance::Right => 1.0,
            Stance::Left => -1.0,
        };
        let mut written = vec![0.0; model.nq()];
        for (name, target) in &step.upper_body {
            if let Ok(j) = model.joint_index(name) {
                written[j] = target.end();
            }
        }
        let joint_end = if stance == Stance::Right { written } else { mirror.mirrored(&written) };
        let zmp = if stance == Stance::Right { step.zmp } else { step.zmp.mirrored() };
        StanceStep {
            stance,
            phase,
            shape: step.swing.shape,
            duration: step.duration,
            landing: [step.length, m * step.width],
            landing_yaw: wrap_angle(m * step.foot_yaw),
            com_height: step.com_height,
            com_bump: step.com_bump,
            swing_height: step.swing.height,
            landing_velocity: step.swing.landing_velocity,
            zmp,
            pelvis_end: [
                wrap_angle(m * step.pelvis.roll),
                wrap_angle(step.pelvis.pitch),
                wrap_angle(m * step.pelvis.yaw),
            ],
            joint_end,
        }
    }

    /// The value every task coordinate (xi index >= 2) has at the end of the step.
    pub fn end_value(&self, task: &TaskModel, i: usize) -> f64 {
        match i {
            COM_Z => self.com_height,
            SWING_X => self.landing[0],
            SWING_Y => self.landing[1],
            SWING_Z | SWING_ROLL | SWING_PITCH => 0.0,
            SWING_YAW => self.landing_yaw,
            PELVIS_ROLL => self.pelvis_end[0],
            PELVIS_PITCH => self.pelvis_end[1],
            PELVIS_YAW => self.pelvis_end[2],
            _ => self.joint_end[task.other_joints()[i - FIRST_JOINT]],
        }
    }

    /// The rate every task coordinate has at the end of the step: zero but the swing sole's
    /// vertical velocity (the landing velocity, polynomial shape).
    pub fn end_rate(&self, i: usize) -> f64 {
        if i == SWING_Z && self.shape == SwingShape::Polynomial { self.landing_velocity } else { 0.0 }
    }

    /// `xi` and `xi_dot` at the end of the step for the CoM end state `end`: the target of the
    /// IK that gives the configuration just before the exchange.
    pub fn end_task_state(&self, task: &TaskModel, end: [f64; 4]) -> (Vec<f64>, Vec<f64>) {
        let n = task.n();
        let mut xi = vec![0.0; n];
        let mut xi_dot = vec![0.0; n];
        xi[0] = end[0];
        xi[1] = end[1];
        xi_dot[0] = end[2];
        xi_dot[1] = end[3];
        for i in 2..n {
            xi[i] = self.end_value(task, i);
            xi_dot[i] = self.end_rate(i);
        }
        (xi, xi_dot)
    }
}

/// A step ready to integrate: desired motion, ZMP, external variables and end condition.
#[derive(Clone, Debug, PartialEq)]
pub struct StepPlan {
    /// `q_c^d(theta)`.
    pub desired: DesiredMotion,
    /// The desired ZMP.
    pub zmp: ZmpPath,
    /// External variables (time, or none).
    pub external: External,
    /// Where the step ends.
    pub end: StepEnd,
    /// CoM state at the start (after the exchange).
    pub start: [f64; 4],
}

/// Whether [`plan_step`] of `next` depends on the CoM state just before its exchange (from
/// `previous`) only through the start state it leaves: its trajectories start from the task
/// coordinates after the exchange other than the CoM's, which do not move with the CoM state
/// when every one of them ends `previous` at its target and at rest (no landing velocity) and
/// the exchange keeps the velocities (no impact); and a time phase (a CoM phase starts its
/// abscissa at the CoM state).
pub(crate) fn plan_ignores_the_com(previous: &StanceStep, next: &StanceStep, impact: bool) -> bool {
    let at_rest = previous.shape != SwingShape::Polynomial || previous.landing_velocity == 0.0;
    !impact && at_rest && next.phase == Phase::Time
}

/// Builds the step's trajectories. `end_guess` is the CoM state expected at the end of the
/// step: for virtual constraints its x is where the step ends and its xdot turns the landing
/// velocity into a slope (eq. 55).
pub fn plan_step(
    def: &StanceStep,
    task: &TaskModel,
    post: &PostExchange,
    end_guess: [f64; 4],
) -> Result<StepPlan, TrajectoryError> {
    let (s0, s1, abscissa, rate0, rate1) = match def.phase {
        Phase::Time => (0.0, def.duration, Abscissa::External(0), 1.0, 1.0),
        Phase::Com => (post.state[0], end_guess[0], Abscissa::ComX, post.state[2], end_guess[2]),
    };
    let sm = 0.5 * (s0 + s1);
    let n = task.n();
    let mut variables = Vec::with_capacity(n - 2);
    for i in 2..n {
        let (v0, d0) = (post.xi[i], post.xi_dot[i] / rate0);
        let (v1, d1) = (def.end_value(task, i), def.end_rate(i) / rate1);
        // An angle goes to the nearest equivalent of its target: from yaw 3.1 to the target
        // -3.1 (its mirror image) is 0.08 rad, not a turn through 0.
        let v1 = if task.coordinate(i).is_angle() { v0 + wrap_angle(v1 - v0) } else { v1 };
        let profile = match def.shape {
            SwingShape::Cycloid => match i {
                SWING_Z => Profile::CycloidLift(CycloidLift::new(def.swing_height, def.duration)?),
                _ => Profile::CycloidAdvance(CycloidAdvance::new(v0, v1 - v0, def.duration)?),
            },
            SwingShape::Polynomial => Profile::Polynomial(match i {
                // Eq. (54): the CoM height rises by alpha_z at mid-step.
                COM_Z => Polynomial::quintic_through_midpoint(
                    s0,
                    v0,
                    d0,
                    sm,
                    def.com_height + def.com_bump,
                    0.0,
                    s1,
                    v1,
                    d1,
                )?,
                // Eq. (55): the swing sole reaches h_z at mid-step and lands with v_z.
                SWING_Z => {
                    Polynomial::quintic_through_midpoint(s0, v0, d0, sm, def.swing_height, 0.0, s1, v1, d1)?
                }
                // Eqs. (56)-(57): cubics from the exchange to the target.
                _ => Polynomial::cubic_hermite(s0, v0, d0, s1, v1, d1)?,
            }),
        };
        variables.push(ControlledVariable { profile, abscissa });
    }
    let n_external = usize::from(def.phase == Phase::Time);
    let zmp = desired_zmp_path(&def.zmp, s0, s1, abscissa)?;
    let (external, end) = match def.phase {
        Phase::Time => (External::time(), StepEnd::Time(def.duration)),
        Phase::Com => (External::none(), StepEnd::ComX { x_end: s1, t_max: 4.0 * def.duration }),
    };
    Ok(StepPlan { desired: DesiredMotion { variables, n_external }, zmp, external, end, start: post.state })
}

/// The desired ZMP as a path over `[s0, s1]` of `abscissa` (section 6.3.2): a fixed point,
/// or p_x a cubic and p_y a quartic through its mid-step value, with zero slopes at both
/// ends.
pub fn desired_zmp_path(
    zmp: &DesiredZmp,
    s0: f64,
    s1: f64,
    abscissa: Abscissa,
) -> Result<ZmpPath, TrajectoryError> {
    Ok(match *zmp {
        DesiredZmp::Fixed { x, y } => ZmpPath::fixed(x, y),
        DesiredZmp::Path { x, y } => ZmpPath {
            x: ControlledVariable {
                profile: Profile::Polynomial(Polynomial::cubic_hermite(s0, x[0], 0.0, s1, x[1], 0.0)?),
                abscissa,
            },
            y: ControlledVariable {
                profile: Profile::Polynomial(Polynomial::quartic_through_midpoint(
                    s0,
                    y[0],
                    0.0,
                    0.5 * (s0 + s1),
                    y[1],
                    s1,
                    y[2],
                    0.0,
                )?),
                abscissa,
            },
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use egait_kinematics::{PELVIS_YAW, TaskData, task_coordinates};
    use egait_rbd::{Rooting, robots::ROMEO_URDF};

    /// ROMEO on its right sole, a step whose pelvis yaw target is `yaw`, and the state
    /// after an exchange whose pelvis yaw reads `start`.
    fn pelvis_yaw_plan(start: f64, yaw: f64) -> StepPlan {
        let model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("r_sole")).unwrap();
        let task = TaskModel::new(&model, "body", "l_sole").unwrap();
        let q = vec![0.0; task.n()];
        let mut xi = task_coordinates(&task, &mut TaskData::new(&task), &q).to_vec();
        xi[PELVIS_YAW] = start;
        let post = PostExchange {
            q: q.clone(),
            qd: q.clone(),
            state: [0.0; 4],
            com_z: [0.65, 0.0],
            xi,
            xi_dot: vec![0.0; task.n()],
        };
        let def = StanceStep {
            stance: Stance::Right,
            phase: Phase::Time,
            shape: SwingShape::Cycloid,
            duration: 0.5,
            landing: [0.3, 0.15],
            landing_yaw: 0.0,
            com_height: 0.65,
            com_bump: 0.0,
            swing_height: 0.05,
            landing_velocity: 0.0,
            zmp: DesiredZmp::default(),
            pelvis_end: [0.0, 0.0, yaw],
            joint_end: q,
        };
        plan_step(&def, &task, &post, [0.0; 4]).unwrap()
    }

    #[test]
    fn angles_go_to_the_nearest_equivalent_of_their_target() {
        // From pelvis yaw 3.1 to the target -3.1 (e.g. the mirror image of 3.1): the desired
        // yaw moves 0.083 rad across pi, never through 0; the same for 3.1 -> 3.1 + 2 pi.
        for target in [-3.1, 3.1 + 2.0 * std::f64::consts::PI] {
            let plan = pelvis_yaw_plan(3.1, target);
            let yaw = &plan.desired.variables[PELVIS_YAW - 2].profile;
            for k in 0..=50 {
                let v = yaw.eval(0.5 * k as f64 / 50.0).value;
                assert!((3.1..=3.1 + 0.0832).contains(&v), "target {target}: yaw {v} at sample {k}");
            }
            let end = yaw.eval(0.5).value;
            assert!((wrap_angle(end) - wrap_angle(target)).abs() < 1e-12, "ends at {end}");
        }
    }

    #[test]
    fn mirrored_targets_are_wrapped() {
        // A left-stance step mirrors the pelvis yaw target pi - 0.01 to -(pi - 0.01), and a
        // target written as 2 pi + 0.2 resolves to 0.2: targets live in (-pi, pi].
        let model = Model::from_urdf_str(ROMEO_URDF, &Rooting::fixed("r_sole")).unwrap();
        let urdf = egait_rbd::UrdfRobot::from_str(ROMEO_URDF).unwrap();
        let mirror = Mirror::from_urdf(&urdf, &[]).unwrap();
        let mut spec = Step::new(0.3, 0.15, 0.5, 0.65, 0.05);
        spec.pelvis.yaw = std::f64::consts::PI - 0.01;
        spec.foot_yaw = 2.0 * std::f64::consts::PI + 0.2;
        let left = StanceStep::resolve(&spec, Stance::Left, Phase::Time, &mirror, &model);
        assert!((left.pelvis_end[2] + std::f64::consts::PI - 0.01).abs() < 1e-12, "{:?}", left.pelvis_end);
        assert!((left.landing_yaw + 0.2).abs() < 1e-12, "{}", left.landing_yaw);
        let right = StanceStep::resolve(&spec, Stance::Right, Phase::Time, &mirror, &model);
        assert!((right.landing_yaw - 0.2).abs() < 1e-12, "{}", right.landing_yaw);
    }
}
