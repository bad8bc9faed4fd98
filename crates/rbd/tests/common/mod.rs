//! Shared helpers of the property tests: the ROMEO and random-URDF case generators, a
//! property runner that records the worst error of every check, finite-difference helpers
//! and a few independent re-implementations (SE(3) exponential, rotation log) so that tests
//! never compare the library with itself through the same code path.
#![allow(dead_code)]

use egait_rbd::{
    Data, FrameId, Model, Motion, RootState, Rooting, Se3, UrdfRobot, Vec3, forward_kinematics,
    forward_kinematics_velocity, frame_jacobian, frame_pose,
    spatial::{Mat3, rotation},
};
use faer::Mat;
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use std::f64::consts::PI;
use std::fmt::Write;

// ---------------------------------------------------------------------------------------
// Robots
// ---------------------------------------------------------------------------------------

/// The roots the ROMEO cases pick from: both soles, the URDF root link, the pelvis and the
/// hands (a wrist link and a massless gripper frame).
pub const ROMEO_ROOTS: [&str; 7] = ["l_sole", "r_sole", "base_link", "body", "l_wrist", "r_gripper", "torso"];

/// One link of a random tree: the joint that enters it (from an earlier link) and its inertia.
#[derive(Clone, Debug)]
pub struct LinkSpec {
    /// Parent = floor(parent_frac * i) among the links before link i ...
    pub parent_frac: f64,
    /// ... unless `chain`, then parent = i - 1 (makes chains, also chains of fixed joints).
    pub chain: bool,
    /// 0 revolute, 1 continuous, 2 prismatic, 3 fixed.
    pub kind: u8,
    /// Axis: a unit direction (spherical coordinates) ...
    pub axis_dir: (f64, f64),
    /// ... or, when Some(k), the signed coordinate axis k (0..6: +x, -x, +y, -y, +z, -z).
    pub coord_axis: Option<u8>,
    pub origin_xyz: [f64; 3],
    pub origin_rpy: [f64; 3],
    /// Mass [kg]; ignored (massless link) when `massless` and the joint is fixed.
    pub mass: f64,
    pub massless: bool,
    /// Rotational inertia about the CoM in the inertial frame: B B^T + 0.002 I (positive
    /// definite by construction).
    pub inertia_b: [f64; 9],
    pub com_xyz: [f64; 3],
    pub com_rpy: [f64; 3],
    /// Position of the joint in the URDF text (joints are written sorted by this key, so URDF
    /// joint order differs from link order and from the rooted tree's order).
    pub order_key: f64,
}

/// A random kinematic tree.
#[derive(Clone, Debug)]
pub struct RandomRobot {
    pub links: Vec<LinkSpec>,
}

fn joint_type_name(kind: u8) -> &'static str {
    match kind {
        0 => "revolute",
        1 => "continuous",
        2 => "prismatic",
        _ => "fixed",
    }
}

impl RandomRobot {
    /// The parent link of link `i >= 1`.
    pub fn parent(&self, i: usize) -> usize {
        let l = &self.links[i];
        if l.chain { i - 1 } else { ((l.parent_frac * i as f64) as usize).min(i - 1) }
    }

    fn axis(l: &LinkSpec) -> [f64; 3] {
        match l.coord_axis {
            Some(k) => {
                let mut a = [0.0; 3];
                a[(k / 2) as usize] = if k % 2 == 0 { 1.0 } else { -1.0 };
                a
            }
            None => {
                let (phi, z) = l.axis_dir;
                let r = (1.0 - z * z).max(0.0).sqrt();
                [r * phi.cos(), r * phi.sin(), z]
            }
        }
    }

    /// The URDF text (f64 Display prints the shortest round-trip representation).
    pub fn to_urdf(&self) -> String {
        let v3 = |a: &[f64; 3]| format!("{} {} {}", a[0], a[1], a[2]);
        let mut s = String::from("<?xml version=\"1.0\"?>\n<robot name=\"random\">\n");
        for (i, l) in self.links.iter().enumerate() {
            if i > 0 && l.kind == 3 && l.massless {
                writeln!(s, "  <link name=\"link{i}\"/>").unwrap();
                continue;
            }
            let b = &l.inertia_b;
            // I = B B^T + 0.002 I.
            let mut m = [[0.0; 3]; 3];
            for (r, row) in m.iter_mut().enumerate() {
                for (c, e) in row.iter_mut().enumerate() {
                    *e = (0..3).map(|k| b[3 * r + k] * b[3 * c + k]).sum::<f64>();
                    if r == c {
                        *e += 0.002;
                    }
                }
            }
            writeln!(
                s,
                "  <link name=\"link{i}\"><inertial><origin xyz=\"{}\" rpy=\"{}\"/><mass value=\"{}\"/>\
                 <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/></inertial></link>",
                v3(&l.com_xyz),
                v3(&l.com_rpy),
                l.mass,
                m[0][0],
                m[0][1],
                m[0][2],
                m[1][1],
                m[1][2],
                m[2][2]
            )
            .unwrap();
        }
        let mut order: Vec<usize> = (1..self.links.len()).collect();
        order.sort_by(|&a, &b| self.links[a].order_key.total_cmp(&self.links[b].order_key));
        for i in order {
            let l = &self.links[i];
            let kind = joint_type_name(l.kind);
            writeln!(
                s,
                "  <joint name=\"joint{i}\" type=\"{kind}\"><parent link=\"link{}\"/><child link=\"link{i}\"/>\
                 <origin xyz=\"{}\" rpy=\"{}\"/><axis xyz=\"{}\"/>\
                 <limit lower=\"-3\" upper=\"3\" effort=\"100\" velocity=\"10\"/></joint>",
                self.parent(i),
                v3(&l.origin_xyz),
                v3(&l.origin_rpy),
                v3(&Self::axis(l)),
            )
            .unwrap();
        }
        s.push_str("</robot>\n");
        s
    }
}

fn arr3(lo: f64, hi: f64) -> impl Strategy<Value = [f64; 3]> {
    [lo..hi, lo..hi, lo..hi]
}

fn link_spec() -> impl Strategy<Value = LinkSpec> {
    let topology = (0.0..1.0, prop::bool::weighted(0.4), prop::sample::select(vec![0u8, 0, 1, 2, 3, 3]));
    let axis = ((0.0..2.0 * PI, -1.0..1.0), prop::option::weighted(0.3, 0u8..6));
    let origin = (arr3(-0.3, 0.3), arr3(-PI, PI));
    let mass = (0.2..5.0, prop::bool::weighted(0.5));
    let inertia = (prop::array::uniform9(-0.2..0.2), arr3(-0.2, 0.2), arr3(-PI, PI));
    (topology, axis, origin, mass, inertia, 0.0..1.0).prop_map(
        |(
            (parent_frac, chain, kind),
            (axis_dir, coord_axis),
            (origin_xyz, origin_rpy),
            (mass, massless),
            (inertia_b, com_xyz, com_rpy),
            order_key,
        )| LinkSpec {
            parent_frac,
            chain,
            kind,
            axis_dir,
            coord_axis,
            origin_xyz,
            origin_rpy,
            mass,
            massless,
            inertia_b,
            com_xyz,
            com_rpy,
            order_key,
        },
    )
}

/// Random trees of 3 to 12 links.
pub fn random_robot() -> impl Strategy<Value = RandomRobot> {
    prop::collection::vec(link_spec(), 3..=12).prop_map(|links| RandomRobot { links })
}

// ---------------------------------------------------------------------------------------
// Cases: a robot, a root, other frames and a state
// ---------------------------------------------------------------------------------------

/// Which robot a case uses.
#[derive(Clone, Debug)]
pub enum Source {
    Romeo,
    Random(String),
}

/// What the strategies generate; [`Case::build`] turns it into a parsed robot and names.
#[derive(Clone)]
pub struct CaseSpec {
    pub source: Source,
    /// Root pick (index into ROMEO_ROOTS for ROMEO, fraction of the link count otherwise).
    pub root_pick: f64,
    /// Two more link picks (fractions of the link count): another root, a frame to look at.
    pub other_pick: f64,
    pub frame_pick: f64,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
    /// Free-flyer root pose (rpy, translation), twist and twist derivative.
    pub root_rpy: [f64; 3],
    pub root_xyz: [f64; 3],
    pub root_v: [f64; 6],
    pub root_a: [f64; 6],
}

impl std::fmt::Debug for CaseSpec {
    // Compact on purpose (proptest prints the minimal failing input with `{:#?}`): the URDF as
    // text, the vectors on one line.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.source {
            Source::Romeo => writeln!(f, "ROMEO")?,
            Source::Random(urdf) => writeln!(f, "random URDF:\n{urdf}")?,
        }
        writeln!(
            f,
            "root_pick {:?}, other_pick {:?}, frame_pick {:?}",
            self.root_pick, self.other_pick, self.frame_pick
        )?;
        writeln!(f, "q (first nq used) {:?}\nqd {:?}\nqdd {:?}", self.q, self.qd, self.qdd)?;
        write!(
            f,
            "root rpy {:?} xyz {:?} v {:?} a {:?}",
            self.root_rpy, self.root_xyz, self.root_v, self.root_a
        )
    }
}

/// A built case.
pub struct Case {
    pub label: String,
    pub robot: UrdfRobot,
    pub root: String,
    pub other: String,
    pub frame: String,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
    /// A random free-flyer root state.
    pub root_state: RootState,
}

const MAX_JOINTS: usize = 40;

/// Root pose (rpy, xyz), twist and twist derivative.
type RootParts = ([f64; 3], [f64; 3], [f64; 6], [f64; 6]);
/// q, qd, qdd and the root parts.
type StateParts = (Vec<f64>, Vec<f64>, Vec<f64>, RootParts);

fn state_parts(qr: f64) -> impl Strategy<Value = StateParts> {
    let v = |r: f64| prop::collection::vec(-r..r, MAX_JOINTS);
    (
        v(qr),
        v(2.0),
        v(5.0),
        (arr3(-PI, PI), arr3(-1.0, 1.0), prop::array::uniform6(-1.0..1.0), prop::array::uniform6(-3.0..3.0)),
    )
}

fn spec(source: impl Strategy<Value = Source>, qr: f64) -> impl Strategy<Value = CaseSpec> {
    (source, 0.0..1.0, 0.0..1.0, 0.0..1.0, state_parts(qr)).prop_map(
        |(source, root_pick, other_pick, frame_pick, (q, qd, qdd, (root_rpy, root_xyz, root_v, root_a)))| {
            CaseSpec {
                source,
                root_pick,
                other_pick,
                frame_pick,
                q,
                qd,
                qdd,
                root_rpy,
                root_xyz,
                root_v,
                root_a,
            }
        },
    )
}

/// ROMEO with a random root among [`ROMEO_ROOTS`] and joint angles in [-1, 1] rad, rates in
/// [-2, 2] rad/s, accelerations in [-5, 5] rad/s^2.
pub fn romeo_case() -> impl Strategy<Value = CaseSpec> {
    spec(Just(Source::Romeo), 1.0)
}

/// A random tree with a random root link; joint values in [-1.2, 1.2] (rad or m).
pub fn random_case() -> impl Strategy<Value = CaseSpec> {
    spec(random_robot().prop_map(|r| Source::Random(r.to_urdf())), 1.2)
}

fn pick(frac: f64, n: usize) -> usize {
    ((frac * n as f64) as usize).min(n - 1)
}

impl Case {
    pub fn build(spec: &CaseSpec) -> Result<Case, TestCaseError> {
        let robot = match &spec.source {
            Source::Romeo => romeo().clone(),
            Source::Random(urdf) => UrdfRobot::from_str(urdf)
                .map_err(|e| TestCaseError::fail(format!("generated URDF rejected: {e}\n{urdf}")))?,
        };
        let names: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
        let root = match spec.source {
            Source::Romeo => ROMEO_ROOTS[pick(spec.root_pick, ROMEO_ROOTS.len())].to_owned(),
            Source::Random(_) => names[pick(spec.root_pick, names.len())].to_owned(),
        };
        let other = names[pick(spec.other_pick, names.len())].to_owned();
        let frame = names[pick(spec.frame_pick, names.len())].to_owned();
        let nq = robot.joints.iter().filter(|j| j.kind != egait_rbd::urdf::JointType::Fixed).count();
        let label = match spec.source {
            Source::Romeo => format!("ROMEO rooted at {root}"),
            Source::Random(_) => format!("random tree ({} links, {nq} joints) rooted at {root}", names.len()),
        };
        let [r, p, y] = spec.root_rpy;
        let m6 = |a: &[f64; 6]| Motion::new(Vec3::new(a[0], a[1], a[2]), Vec3::new(a[3], a[4], a[5]));
        let root_state = RootState {
            pose: Se3::new(rotation::from_rpy(r, p, y), Vec3(spec.root_xyz)),
            velocity: m6(&spec.root_v),
            acceleration: m6(&spec.root_a),
        };
        Ok(Case {
            label,
            root,
            other,
            frame,
            q: spec.q[..nq].to_vec(),
            qd: spec.qd[..nq].to_vec(),
            qdd: spec.qdd[..nq].to_vec(),
            robot,
            root_state,
        })
    }

    /// The model rooted at `frame` (fixed or free-flyer).
    pub fn model(&self, frame: &str, free_flyer: bool) -> Result<Model, TestCaseError> {
        let rooting = if free_flyer { Rooting::free_flyer(frame) } else { Rooting::fixed(frame) };
        Model::new(&self.robot, &rooting).map_err(|e| TestCaseError::fail(format!("rooting at {frame}: {e}")))
    }

    /// The model rooted at the case's root (fixed or free-flyer) and its workspace, a
    /// free-flyer's root moving as the case's root state.
    pub fn model_and_data(&self, free_flyer: bool) -> Result<(Model, Data), TestCaseError> {
        let model = self.model(&self.root, free_flyer)?;
        let mut data = Data::new(&model);
        if free_flyer {
            data.root = self.root_state;
        }
        Ok((model, data))
    }
}

// ---------------------------------------------------------------------------------------
// Running properties and recording their worst errors
// ---------------------------------------------------------------------------------------

// The runner, [`Worst`] and the error measures are the workspace's (`egait-test-support`).
// Not every test file uses every helper.
#[allow(unused_imports)]
pub use egait_test_support::{Worst, abs_err, max_abs, rel_err, romeo, run_property};

// ---------------------------------------------------------------------------------------
// Numerics
// ---------------------------------------------------------------------------------------

pub fn v3(v: Vec3) -> [f64; 3] {
    v.0
}

pub fn m6(m: &Motion) -> [f64; 6] {
    m.to_array()
}

/// y = A x.
pub fn mat_vec(a: &Mat<f64>, x: &[f64]) -> Vec<f64> {
    assert_eq!(a.ncols(), x.len());
    (0..a.nrows()).map(|i| (0..a.ncols()).map(|j| a[(i, j)] * x[j]).sum()).collect()
}

/// `[root twist; qd]` (free-flyer) or `qd` (fixed): the velocity-space vector.
pub fn velocity_vector(model: &Model, root: &Motion, qd: &[f64]) -> Vec<f64> {
    let mut v = Vec::with_capacity(model.nv());
    if model.root_dofs() == 6 {
        v.extend_from_slice(&root.to_array());
    }
    v.extend_from_slice(qd);
    v
}

/// q + a t + b t^2 / 2, componentwise.
pub fn along(q: &[f64], a: &[f64], b: &[f64], t: f64) -> Vec<f64> {
    q.iter().zip(a).zip(b).map(|((q, a), b)| q + a * t + 0.5 * b * t * t).collect()
}

/// The rotation vector of `r` (matrix logarithm), written independently of the library.
pub fn rot_log(r: &Mat3) -> Vec3 {
    let m = &r.0;
    let v = Vec3::new(m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1]) * 0.5; // sin(angle) axis
    let s = v.norm();
    let c = (r.trace() - 1.0) / 2.0;
    let angle = s.atan2(c);
    if s < 1e-12 { v } else { v * (angle / s) }
}

/// The SE(3) exponential of a body twist `xi` (the pose reached in unit time with constant
/// body twist), written independently of the library.
pub fn se3_exp(xi: &Motion) -> Se3 {
    let w = xi.angular;
    let theta = w.norm();
    let wx = Mat3::skew(w);
    let wx2 = wx * wx;
    let (a, b, c) = if theta < 1e-5 {
        let t2 = theta * theta;
        (1.0 - t2 / 6.0, 0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0)
    } else {
        let t2 = theta * theta;
        (theta.sin() / theta, (1.0 - theta.cos()) / t2, (theta - theta.sin()) / (t2 * theta))
    };
    let rot = Mat3::IDENTITY + wx.scale(a) + wx2.scale(b);
    let vmat = Mat3::IDENTITY + wx.scale(b) + wx2.scale(c);
    Se3::new(rot, vmat * xi.linear)
}

/// The root pose at time t for the root motion `pose0 * exp(xi t + a t^2 / 2)`: its body twist
/// at t = 0 is `xi` and its twist derivative `a`, exact to O(t^3), which is all a central
/// difference at t = 0 needs (the O(t^3) error changes the O(h^2) error term only).
pub fn root_pose_at(state: &RootState, t: f64) -> Se3 {
    let xi = state.velocity * t + state.acceleration * (0.5 * t * t);
    state.pose * se3_exp(&xi)
}

/// Sets the root state of `data` at time t along the case's root motion (free-flyer only:
/// twist xi + a t).
pub fn set_root_at(data: &mut Data, state: &RootState, t: f64) {
    data.root.pose = root_pose_at(state, t);
    data.root.velocity = state.velocity + state.acceleration * t;
    data.root.acceleration = state.acceleration;
}

/// The 6 x nv frame Jacobian in a new matrix (after forward kinematics).
pub fn jacobian(model: &Model, data: &Data, fid: FrameId) -> Mat<f64> {
    let mut j = Mat::zeros(6, model.nv());
    frame_jacobian(model, data, fid, j.as_mut());
    j
}

/// The world pose of `fid` for joint values q (and the root state already in `data`).
pub fn pose_at(model: &Model, data: &mut Data, fid: FrameId, q: &[f64]) -> Se3 {
    forward_kinematics(model, data, q);
    frame_pose(model, data, fid)
}

/// Runs forward kinematics with velocities (helper for closures).
pub fn fk_vel(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) {
    forward_kinematics_velocity(model, data, q, qd);
}
