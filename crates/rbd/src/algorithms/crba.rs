//! Composite-rigid-body algorithm: the joint-space inertia matrix `A(q)` of eq. (6).
//!
//! For a body `k` in the subtree of body `i`, `A_ik = S_i . (Ic_k S_k)`: the wrench that a unit
//! acceleration of joint `k` needs (`Ic_k` the composite inertia of `k`'s subtree), projected
//! on joint `i`; `A_ik = 0` when neither body is an ancestor of the other. Both factors are
//! taken in the root body's frame, `J_i = X_i S_i` and `F_k = X_k* Ic_k S_k` (`X_i` the pose of
//! body `i` in the root frame), so every entry is one dot product of 6-vectors. Carrying each
//! `F_k` up through its ancestors' frames instead (Featherstone's loop, or Pinocchio's block
//! form of it) costs a spatial transform per entry.

use crate::data::Data;
use crate::model::{Model, RootJoint};
use crate::spatial::Se3;
use faer::Mat;

/// Fills `data.mass_matrix` (nv x nv, symmetric, both triangles) and returns it. Velocity
/// coordinates: the free-flyer root twist first (if any), then the joints in URDF order.
/// Also leaves the body poses in `data.li_m_i` (not `data.o_m_i`) and the composite inertias
/// (body frames) in `data.ic`.
///
/// The entries of two bodies neither of which is an ancestor of the other are zero: they are
/// zero in `Data::new`'s matrix and never written. Work on a copy (or call `fill(0.0)`
/// first) if something overwrites `data.mass_matrix` in place, a factorization say.
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d Mat<f64> {
    assert_eq!(q.len(), model.nq(), "q needs {} entries", model.nq());
    // Only the poses in parent and root frames change; o_m_i, v, a keep another q's values.
    data.start_pass(q, None);
    let nb = model.n_bodies();
    // Forward: each body's pose in its parent and in the root frame.
    let root_m_i = &mut data.root_m_i;
    root_m_i[0] = Se3::IDENTITY;
    for i in 1..nb {
        let (frame, root_m_parent) = (model.joint_frame[i], &root_m_i[model.parent[i]]);
        let (li_m_i, root_m) =
            model.joint[i].poses(&model.x_tree[i], frame, q[model.q_index[i]], root_m_parent);
        data.li_m_i[i] = li_m_i;
        root_m_i[i] = root_m;
    }
    // Backward, children before parents: when body i is reached its composite inertia is
    // complete, and so is the column F_k of every body k in its subtree, hence row i of A.
    // Taking the bodies by depth, deepest first, puts independent composite updates side by
    // side, which the CPU overlaps, rather than one chain of dependent transforms after another.
    data.ic.copy_from_slice(&model.inertia);
    let (mut a, f_root) = (SymmetricEntries::new(&mut data.mass_matrix, model.nv()), &mut data.ic_s_root);
    let root_dofs = model.root_dofs();
    for &i in &model.deepest_first {
        let (joint, x) = (&model.joint[i], &root_m_i[i]);
        let j_root = joint.motion_subspace_in(x);
        f_root[i] = x.act_force(&joint.momentum_per_rate(&data.ic[i]));
        let vi = root_dofs + model.q_index[i];
        let subtree = i..model.subtree_end[i];
        for (f, &qk) in f_root[subtree.clone()].iter().zip(&model.q_index[subtree]) {
            a.set(vi, root_dofs + qk, j_root.dot(f));
        }
        let to_parent = joint.inertia_in_parent(&data.ic[i], &data.li_m_i[i], model.joint_frame[i]);
        data.ic[model.parent[i]] += to_parent;
    }
    if matches!(model.root, RootJoint::FreeFlyer) {
        // The root twist's own coordinates are the root frame's, S_root = 1: A_0k = F_k.
        for (f, &qk) in f_root[1..].iter().zip(&model.q_index[1..]) {
            let vk = root_dofs + qk;
            for (r, value) in f.to_array().into_iter().enumerate() {
                a.set(r, vk, value);
            }
        }
        let block = data.ic[0].to_matrix();
        for (r, row) in block.iter().enumerate() {
            for (c, &value) in row.iter().enumerate().skip(r) {
                a.set(r, c, value);
            }
        }
    }
    &data.mass_matrix
}

/// Writes the symmetric pairs `A_ik = A_ki` of an `nv x nv` matrix without a bounds check per
/// entry: the size is checked once, and every index CRBA writes is below `nv` by the model's
/// construction (`root_dofs + q_index < nv`). faer's checked `a[(i, k)]` costs about ten
/// instructions per entry, a tenth of CRBA's on ROMEO.
struct SymmetricEntries<'a> {
    a: &'a mut Mat<f64>,
    nv: usize,
}

impl<'a> SymmetricEntries<'a> {
    fn new(a: &'a mut Mat<f64>, nv: usize) -> Self {
        assert!(a.nrows() == nv && a.ncols() == nv, "the mass matrix must be {nv} x {nv} (Data::new(model))");
        SymmetricEntries { a, nv }
    }

    /// `A_ik = A_ki = value`.
    #[inline(always)]
    fn set(&mut self, i: usize, k: usize, value: f64) {
        debug_assert!(i < self.nv && k < self.nv);
        // SAFETY: `i, k < nv` (debug-checked above): CRBA's indices are the root's coordinates
        // (below `root_dofs`) and `root_dofs + q_index[b]` for moving bodies `b`, whose
        // `q_index` `Model::new` sets below `nq` (a `Model`'s fields are crate-private, so no
        // one else sets them), and `nv = root_dofs + nq`. The matrix is `nv x nv` (checked in
        // `new`), so both entries are in bounds.
        unsafe {
            *self.a.ptr_inbounds_at_mut(i, k) = value;
            *self.a.ptr_inbounds_at_mut(k, i) = value;
        }
    }
}
