//! What the split minimizes: each foot's distance to its proportional share of the total.
//!
//! The target of the foot with share `s` is `s` times the total wrench, taken at that foot's
//! sole (`(1 - s)` for the other foot): the two targets sum to the total, each target's CoP is
//! the total ZMP, and a share of 0 targets exactly zero. The split minimizes, over the
//! feasible splits,
//!
//! `sum over both feet of sum_k WEIGHTS[k] (w_k - target_k)^2`
//!
//! on `[fx, fy, fz, mx, my, mz]` in each sole frame, with the total's Fz scaled to 1: least
//! squares on the vertical loads (weight 1), and a small pull of the other components
//! towards the same proportional split. The pull is what makes the minimizer unique (the
//! cost is strictly convex), hence continuous in the share: with the feasible set fixed, the
//! split is the projection of the target in this metric, which moves at most as far as the
//! target does ([`share_lipschitz_bound`]).

use crate::result::Wrench;

/// Weights of `[fx, fy, fz, mx, my, mz]` in the cost (the total's Fz scaled to 1 N).
pub const WEIGHTS: [f64; 6] = [1e-3, 1e-3, 1.0, 1e-3, 1e-3, 1e-3];

/// The cost's norm of a wrench difference: `sqrt(sum_k WEIGHTS[k] w_k^2)`.
#[must_use]
pub fn weighted_norm(w: &Wrench) -> f64 {
    w.to_array().iter().zip(WEIGHTS).map(|(x, k)| k * x * x).sum::<f64>().sqrt()
}

/// The bound on how far a change of the share moves the split, both feet together in the
/// cost's norm: `sqrt(|dw_trailing|^2 + |dw_leading|^2) <= |ds| sqrt(|W_trailing|^2 +
/// |W_leading|^2)`, with `W_foot` the total wrench at that foot's sole (unscaled: the bound is
/// homogeneous). Exact for the split of one feasible set; the solver's working margins add
/// about 1e-8 of the load.
#[must_use]
pub fn share_lipschitz_bound(
    total_at_trailing: &Wrench,
    total_at_leading: &Wrench,
    share_change: f64,
) -> f64 {
    share_change.abs() * weighted_norm(total_at_trailing).hypot(weighted_norm(total_at_leading))
}

/// The 6 x 6 metric of the cost on the trailing foot's wrench once the leading foot's is
/// eliminated (`w_leading = c - G w_trailing`): `Q + G^T Q G`, `Q = diag(WEIGHTS)`.
#[must_use]
pub(crate) fn metric(g: &[[f64; 6]; 6]) -> [[f64; 6]; 6] {
    let mut m = [[0.0; 6]; 6];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            let gqg: f64 = (0..6).map(|r| g[r][i] * WEIGHTS[r] * g[r][j]).sum();
            *entry = gqg + if i == j { WEIGHTS[i] } else { 0.0 };
        }
    }
    m
}
