//! The preallocated workspace of every algorithm: built once from a [`Model`], then reused so
//! that no algorithm allocates.

use crate::model::{Model, RootJoint};
#[cfg(debug_assertions)]
use crate::passes::PassTracker;
use crate::passes::Passes;
use crate::spatial::{Force, Inertia, Motion, Se3, Vec3};
use faer::Mat;

/// The motion of a free-flyer root (ignored for a fixed root, whose pose is the model's
/// placement and which does not move).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RootState {
    /// Pose of the root frame in the world.
    pub pose: Se3,
    /// Twist of the root body in the root frame `[angular; linear]`.
    pub velocity: Motion,
    /// Its time derivative (body-frame components): the root's generalized acceleration.
    pub acceleration: Motion,
}

impl Default for RootState {
    fn default() -> Self {
        RootState { pose: Se3::IDENTITY, velocity: Motion::ZERO, acceleration: Motion::ZERO }
    }
}

/// Buffers and results of the algorithms (Pinocchio's `Data`). Every field is sized by
/// [`Data::new`]; algorithms only overwrite them.
///
/// Some algorithms read what an earlier pass left here ("Needs [`crate::forward_kinematics`]
/// first"). Debug builds check it: `Data` records which passes ran for which `q` and `qd`,
/// and such an algorithm panics, naming the pass to run, when its pass did not run for the
/// joint state of the last pass. Release builds record nothing.
#[derive(Clone, Debug)]
pub struct Data {
    /// Free-flyer root state, set by the caller before calling an algorithm.
    pub root: RootState,
    /// Pose of each body in its parent.
    pub li_m_i: Vec<Se3>,
    /// Pose of each body in the world.
    pub o_m_i: Vec<Se3>,
    /// Twist of each body, body frame.
    pub v: Vec<Motion>,
    /// Spatial acceleration of each body, body frame, without gravity.
    pub a: Vec<Motion>,
    /// Spatial acceleration of each body, body frame, with gravity as a fictitious upward
    /// acceleration of the root (RNEA's working variable).
    pub a_gf: Vec<Motion>,
    /// RNEA body forces; after the backward pass, the wrench each body receives from its
    /// parent through its joint, body frame.
    pub f: Vec<Force>,
    /// Joint torques (forces), URDF joint order.
    pub tau: Vec<f64>,
    /// The wrench the world applies to the root body, in the root frame, about its origin.
    /// Rooted at the stance sole this is the ground wrench (F0, M0) of the paper's eq. (7).
    pub root_wrench: Force,
    /// Composite inertias (CRBA), body frame.
    pub ic: Vec<Inertia>,
    /// Joint-space inertia matrix (nv x nv), filled by [`crate::crba`].
    pub mass_matrix: Mat<f64>,
    /// Centre of mass in the world.
    pub com: Vec3,
    /// CoM Jacobian (3 x nv) in the world.
    pub com_jacobian: Mat<f64>,
    /// Mass of each body's subtree.
    pub subtree_mass: Vec<f64>,
    /// First moment of each body's subtree, in the world.
    pub subtree_first_moment: Vec<Vec3>,
    /// Momentum matrix `A_h` (6 x nv), filled by [`crate::momentum_matrix`].
    pub momentum_matrix: Mat<f64>,
    /// A zero joint vector (accelerations for bias forces and drifts).
    pub(crate) zeros: Vec<f64>,
    /// Pose of each body in the root body's frame (CRBA's working frame).
    pub(crate) root_m_i: Vec<Se3>,
    /// CRBA's force columns `F_i = Ic_i S_i`, the wrench a unit acceleration of the joint of
    /// body `i` needs, in the root body's frame.
    pub(crate) ic_s_root: Vec<Force>,
    /// Composite inertia of each body's subtree in the world frame, about the world origin
    /// ([`crate::momentum_matrix`]'s working variable).
    pub(crate) world_composite: Vec<Inertia>,
    /// Which passes filled the buffers, for which joint state (debug builds only).
    #[cfg(debug_assertions)]
    passes: PassTracker,
}

impl Data {
    /// Allocates every buffer for `model`.
    #[must_use]
    pub fn new(model: &Model) -> Data {
        let nb = model.n_bodies();
        let (nq, nv) = (model.nq(), model.nv());
        let root_pose = match model.root {
            RootJoint::Fixed { placement } => placement,
            RootJoint::FreeFlyer => Se3::IDENTITY,
        };
        Data {
            root: RootState { pose: root_pose, ..RootState::default() },
            li_m_i: vec![Se3::IDENTITY; nb],
            o_m_i: vec![Se3::IDENTITY; nb],
            v: vec![Motion::ZERO; nb],
            a: vec![Motion::ZERO; nb],
            a_gf: vec![Motion::ZERO; nb],
            f: vec![Force::ZERO; nb],
            tau: vec![0.0; nq],
            root_wrench: Force::ZERO,
            ic: vec![Inertia::ZERO; nb],
            mass_matrix: Mat::zeros(nv, nv),
            com: Vec3::ZERO,
            com_jacobian: Mat::zeros(3, nv),
            subtree_mass: vec![0.0; nb],
            subtree_first_moment: vec![Vec3::ZERO; nb],
            momentum_matrix: Mat::zeros(6, nv),
            zeros: vec![0.0; nq],
            root_m_i: vec![Se3::IDENTITY; nb],
            ic_s_root: vec![Force::ZERO; nb],
            world_composite: vec![Inertia::ZERO; nb],
            #[cfg(debug_assertions)]
            passes: PassTracker::new(nq),
        }
    }

    /// A pass starts at joint positions `q` (and rates `qd` when it computes twists): in debug
    /// builds, the results of passes for another joint state are forgotten.
    #[inline]
    pub(crate) fn start_pass(&mut self, q: &[f64], qd: Option<&[f64]>) {
        #[cfg(debug_assertions)]
        self.passes.start(q, qd);
        #[cfg(not(debug_assertions))]
        let _ = (q, qd);
    }

    /// A pass of rates `qd` starts at the poses already in the buffers (debug builds: the
    /// twists and accelerations of other rates are forgotten, the poses kept).
    #[inline]
    pub(crate) fn start_rate_pass(&mut self, qd: &[f64]) {
        #[cfg(debug_assertions)]
        self.passes.start_rates(qd);
        #[cfg(not(debug_assertions))]
        let _ = qd;
    }

    /// The pass that started last has left `computed` in the buffers (debug builds).
    #[inline]
    pub(crate) fn finish_pass(&mut self, computed: Passes) {
        #[cfg(debug_assertions)]
        self.passes.finish(computed);
        #[cfg(not(debug_assertions))]
        let _ = computed;
    }

    /// Debug builds: panics, naming the pass to run first, unless the buffers hold `needed`
    /// for the joint state of the last pass. `reader` names the algorithm asking.
    #[inline]
    pub(crate) fn require_passes(&self, needed: Passes, reader: &str) {
        #[cfg(debug_assertions)]
        self.passes.require(needed, reader);
        #[cfg(not(debug_assertions))]
        let _ = (needed, reader);
    }

    /// The world pose of the root frame used by the algorithms.
    pub(crate) fn root_pose(&self, model: &Model) -> Se3 {
        match model.root {
            RootJoint::Fixed { placement } => placement,
            RootJoint::FreeFlyer => self.root.pose,
        }
    }
}
