//! Composite-rigid-body algorithm: the joint-space inertia matrix `A(q)` of eq. (6).

use crate::data::Data;
use crate::model::{Model, RootJoint};
use faer::Mat;

/// Fills `data.mass_matrix` (nv x nv, symmetric, both triangles) and returns it. Velocity
/// coordinates: the free-flyer root twist first (if any), then the joints in URDF order.
/// Also leaves the body poses in `data.li_m_i` (not `data.o_m_i`).
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d Mat<f64> {
    assert_eq!(q.len(), model.nq(), "q needs {} entries", model.nq());
    let nb = model.n_bodies();
    for i in 1..nb {
        data.li_m_i[i] = model.joint[i].placement(&model.x_tree[i], q[model.q_index[i]]);
    }
    data.ic.copy_from_slice(&model.inertia);
    for i in (1..nb).rev() {
        let to_parent = data.ic[i].transformed(&data.li_m_i[i]);
        data.ic[model.parent[i]] += to_parent;
    }
    let free = matches!(model.root, RootJoint::FreeFlyer);
    let m = &mut data.mass_matrix;
    for i in 1..nb {
        let vi = model.v_index(model.q_index[i]);
        let si = model.joint[i].motion_subspace();
        let mut f = data.ic[i].mul_motion(&si);
        m[(vi, vi)] = model.joint[i].project(&f);
        let mut j = i;
        while model.parent[j] != 0 {
            f = data.li_m_i[j].act_force(&f);
            j = model.parent[j];
            let vj = model.v_index(model.q_index[j]);
            let mij = model.joint[j].project(&f);
            m[(vj, vi)] = mij;
            m[(vi, vj)] = mij;
        }
        if free {
            let f0 = data.li_m_i[j].act_force(&f).to_array();
            for (r, value) in f0.into_iter().enumerate() {
                m[(r, vi)] = value;
                m[(vi, r)] = value;
            }
        }
    }
    if free {
        let block = data.ic[0].to_matrix();
        for (r, row) in block.iter().enumerate() {
            for (c, &value) in row.iter().enumerate() {
                m[(r, c)] = value;
            }
        }
    }
    &data.mass_matrix
}
