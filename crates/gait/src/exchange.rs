//! The support exchange (section 5.1): the swing foot lands, the stance foot takes off.
//!
//! The configuration does not change (eq. 3): with every rooting driven by the same URDF
//! joint vector, `q+ = q-` holds literally and only the rooting changes; the relabeling E is
//! needed only to map a step onto its mirror image. The velocities jump by the rigid impact
//! map (eq. 4) when the foot lands with a velocity, and are kept otherwise.

use crate::result::ImpactCheck;
use crate::robot::StanceModel;
use egait_kinematics::{TaskData, task_coordinates, task_jacobian, task_jacobian_matrix};
use egait_rbd::{
    Data, Motion, Se3, com_jacobian, crba, forward_kinematics, forward_kinematics_velocity, frame_pose,
    frame_velocity,
};
use faer::Mat;
use faer::linalg::solvers::Solve;

/// Why an exchange failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExchangeError {
    /// The free-flyer joint-space inertia block is not positive definite (a URDF problem).
    #[error("the joint-space inertia matrix is not positive definite at the impact configuration")]
    SingularInertia,
    /// `J_xi` is singular at the configuration after the exchange.
    #[error("J_xi is singular just after the exchange: {0}")]
    Kinematics(#[from] egait_kinematics::KinematicsError),
}

/// The rigid impact of a flat foot landing (eq. 4): impulse and post-impact joint velocities.
#[derive(Clone, Debug, PartialEq)]
pub struct Impact {
    /// Joint velocities just after the impact.
    pub qd_plus: Vec<f64>,
    /// The impulse the ground gives the landing foot, in the landing sole frame
    /// `[angular; linear]` \[N m s, N s\].
    pub impulse: [f64; 6],
}

/// The impact map of a flat-foot landing, solved with the free-flyer inertia matrix of the
/// robot rooted at the landing sole, where the landing sole's Jacobian is `[I 0]`:
/// `M (v+ - v-) = [I 0]^T L` and `v+_root = 0` give
/// `M_qq (qd+ - qd-) = M_qr v-_root` and `L = -M_rr v-_root + M_rq (qd+ - qd-)`.
/// The old stance foot is assumed to take off (no impulse there); [`ImpactCheck`] says
/// whether it does.
///
/// `landing_twist` is the landing sole's twist just before the impact, in the landing sole
/// frame `[angular; linear]`.
pub fn impact_map(
    landing: &egait_rbd::Model,
    q: &[f64],
    qd_minus: &[f64],
    landing_twist: Motion,
) -> Result<Impact, ExchangeError> {
    let n = q.len();
    let mut data = Data::new(landing);
    let m = crba(landing, &mut data, q);
    let v_root = landing_twist.to_array();
    let mut m_qq = Mat::<f64>::zeros(n, n);
    let mut rhs = Mat::<f64>::zeros(n, 1);
    for i in 0..n {
        for j in 0..n {
            m_qq[(i, j)] = m[(6 + i, 6 + j)];
        }
        rhs[(i, 0)] = (0..6).map(|r| m[(6 + i, r)] * v_root[r]).sum::<f64>();
    }
    let llt = m_qq.llt(faer::Side::Lower).map_err(|_| ExchangeError::SingularInertia)?;
    let dqd = llt.solve(&rhs);
    let qd_plus: Vec<f64> = (0..n).map(|i| qd_minus[i] + dqd[(i, 0)]).collect();
    let mut impulse = [0.0; 6];
    for (r, value) in impulse.iter_mut().enumerate() {
        *value = -(0..6).map(|c| m[(r, c)] * v_root[c]).sum::<f64>()
            + (0..n).map(|j| m[(r, 6 + j)] * dqd[(j, 0)]).sum::<f64>();
    }
    Ok(Impact { qd_plus, impulse })
}

/// The state just after an exchange, in the new stance frame Sigma0.
#[derive(Clone, Debug, PartialEq)]
pub struct PostExchange {
    /// Joint positions (unchanged by the exchange).
    pub q: Vec<f64>,
    /// Joint velocities after the exchange.
    pub qd: Vec<f64>,
    /// CoM `(x, y, xdot, ydot)` in the new Sigma0.
    pub state: [f64; 4],
    /// CoM height and vertical velocity.
    pub com_z: [f64; 2],
    /// Task coordinates `xi(q+)` of the new stance.
    pub xi: Vec<f64>,
    /// Their rates `J_xi(q+) qd+`: `h(q+, qd+)` of section 6.2, the start of the next
    /// step's trajectories.
    pub xi_dot: Vec<f64>,
}

/// What an exchange gives: the post-exchange state in the new stance, the landing sole's
/// pose in the old Sigma0, its speed just before landing, and the impact checks.
#[derive(Clone, Debug, PartialEq)]
pub struct Exchange {
    /// The state just after.
    pub post: PostExchange,
    /// Pose of the new stance sole in the old stance frame.
    pub landing_pose: Se3,
    /// Linear speed of the landing sole just before it lands \[m/s\].
    pub landing_speed: f64,
    /// Impact checks (None without impact).
    pub impact: Option<ImpactCheck>,
}

/// The exchange from `old` stance (whose swing sole lands) to `new` stance, at joint state
/// `(q, qd)` just before; `impact` selects the rigid impact map (else velocities are kept).
pub fn exchange(
    old: &StanceModel,
    new: &StanceModel,
    q: &[f64],
    qd: &[f64],
    impact: bool,
) -> Result<Exchange, ExchangeError> {
    let old_model = old.task.model();
    let mut data = Data::new(old_model);
    forward_kinematics_velocity(old_model, &mut data, q, qd);
    let landing_frame = old.task.swing_sole();
    let landing_pose = frame_pose(old_model, &data, landing_frame);
    let v_world = frame_velocity(old_model, &data, landing_frame);
    let landing_speed = v_world.linear.norm();
    let (qd_plus, check) = if impact {
        // The landing sole's twist in its own frame.
        let r = &landing_pose.rot;
        let twist = Motion::new(r.transpose_mul(v_world.angular), r.transpose_mul(v_world.linear));
        let imp = impact_map(&new.landing, q, qd, twist)?;
        let normal = imp.impulse[5];
        let tangential = imp.impulse[3].hypot(imp.impulse[4]);
        let check = ImpactCheck {
            normal_impulse: normal,
            friction_ratio: if normal > 0.0 { tangential / normal } else { f64::INFINITY },
            takeoff_velocity: 0.0,
        };
        (imp.qd_plus, Some(check))
    } else {
        (qd.to_vec(), None)
    };
    let post = post_exchange_state(new, q, &qd_plus)?;
    let mut check = check;
    if let Some(c) = check.as_mut() {
        // The old stance sole must leave the ground: its vertical velocity in the new frame.
        let model = new.task.model();
        let mut d = Data::new(model);
        forward_kinematics_velocity(model, &mut d, q, &qd_plus);
        c.takeoff_velocity = frame_velocity(model, &d, new.task.swing_sole()).linear.z();
    }
    Ok(Exchange { post, landing_pose, landing_speed, impact: check })
}

/// CoM state, task coordinates and their rates of joint state `(q, qd)` in the stance
/// `stance` (rooted at its sole).
pub fn post_exchange_state(
    stance: &StanceModel,
    q: &[f64],
    qd: &[f64],
) -> Result<PostExchange, ExchangeError> {
    let task = &stance.task;
    let model = task.model();
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q);
    let jc = com_jacobian(model, &mut data, q);
    let mut com_v = [0.0; 3];
    for (r, v) in com_v.iter_mut().enumerate() {
        *v = (0..q.len()).map(|j| jc[(r, j)] * qd[j]).sum();
    }
    let com = data.com;
    let mut tdata = TaskData::new(task);
    let xi = task_coordinates(task, &mut tdata, q).to_vec();
    task_jacobian(task, &mut tdata, q)?;
    let j = task_jacobian_matrix(task, &mut tdata)?;
    let n = q.len();
    let xi_dot: Vec<f64> = (0..n).map(|r| (0..n).map(|c| j[(r, c)] * qd[c]).sum()).collect();
    Ok(PostExchange {
        q: q.to_vec(),
        qd: qd.to_vec(),
        state: [com.x(), com.y(), com_v[0], com_v[1]],
        com_z: [com.z(), com_v[2]],
        xi,
        xi_dot,
    })
}
