//! Joint torques with both feet on the ground: the model rooted (fixed) at one sole, the
//! other foot's ground wrench applied as an external wrench on the body that carries its
//! sole.

use crate::result::Wrench;
use egait_rbd::{Data, Force, FrameId, Model, RbdError, RootJoint, Se3, Vec3, rnea_with_external_forces};

/// Why the other sole cannot be loaded.
#[derive(Debug, thiserror::Error)]
pub enum TwoFeetError {
    /// The model has no frame of that name.
    #[error(transparent)]
    Rbd(#[from] RbdError),
    /// The model's root is a free-flyer: its root wrench would not be the root sole's ground
    /// wrench.
    #[error("the model must be rooted (fixed) at a sole, not with a free-flyer root")]
    FreeFlyerRoot,
    /// The other sole is on the root body: it is the root sole's foot.
    #[error("sole `{sole}` is on the root body: it cannot be the other foot")]
    SoleOnRootBody {
        /// The sole.
        sole: String,
    },
}

/// A wrench at a sole's origin in its axes as the spatial force on the body carrying the
/// sole, in the body frame about its origin (`placement`: the sole in its body).
#[must_use]
pub fn sole_wrench_on_body(placement: &Se3, w: &Wrench) -> Force {
    placement.act_force(&Force::new(Vec3(w.moment), Vec3(w.force)))
}

/// The inverse dynamics of a robot standing on two feet, rooted at one sole: built once for
/// the model and the other sole (no allocation afterwards).
#[derive(Clone, Debug)]
pub struct TwoFeetDynamics {
    /// The body carrying the other sole.
    body: usize,
    /// The other sole in that body.
    placement: Se3,
    /// One external wrench per body, zero but on `body`.
    f_ext: Vec<Force>,
}

impl TwoFeetDynamics {
    /// For `model`, rooted (fixed) at one sole, and the frame `other_sole` of the other.
    pub fn new(model: &Model, other_sole: &str) -> Result<TwoFeetDynamics, TwoFeetError> {
        if matches!(model.root_joint(), RootJoint::FreeFlyer) {
            return Err(TwoFeetError::FreeFlyerRoot);
        }
        let frame: FrameId = model.frame_id(other_sole)?;
        let frame = &model.frames()[frame];
        if frame.body == 0 {
            return Err(TwoFeetError::SoleOnRootBody { sole: other_sole.to_owned() });
        }
        Ok(TwoFeetDynamics {
            body: frame.body,
            placement: frame.placement,
            f_ext: vec![Force::ZERO; model.n_bodies()],
        })
    }

    /// The joint torques (URDF order) of the motion `q, qd, qdd` when the ground applies
    /// `other_wrench` (at the other sole's origin, in its axes) to the other foot: RNEA with
    /// that wrench as the environment's wrench on the other foot's body. Afterwards
    /// `data.root_wrench` is the root sole's ground wrench (root sole frame): what the motion
    /// needs in total minus the other foot's share.
    pub fn torques<'d>(
        &mut self,
        model: &Model,
        data: &'d mut Data,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        other_wrench: &Wrench,
    ) -> &'d [f64] {
        // rnea_with_external_forces takes the wrench the environment applies to each body
        // (it subtracts them from the forces the joints must supply): the ground's wrench on
        // the foot, as it is.
        self.f_ext[self.body] = sole_wrench_on_body(&self.placement, other_wrench);
        rnea_with_external_forces(model, data, q, qd, qdd, &self.f_ext)
    }
}
