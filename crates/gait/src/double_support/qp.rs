//! The split as a conic program for clarabel, set up once per pair of sole poses.
//!
//! The unknown is the trailing foot's wrench `v` (6 numbers, the total's Fz scaled to 1). The
//! leading foot's is eliminated, `w_leading = c - G v` with `c` the total at the leading
//! sole and `G` the wrench transform from the trailing sole to the leading one, so the two
//! always sum to the total exactly, and the program is
//!
//! `min 1/2 v^T M v - (M t)^T v` (`M` the cost's metric, `t` the trailing target)
//! `s.t. g(v) >= 0, g(c - G v) >= 0` (Fz and the CoP edges of each foot),
//! `(mu Fz, Fx, Fy)` of each foot in the second-order cone.
//!
//! `M` and the constraint matrix depend only on the poses, polygons, margin and mu: the
//! solver is built once and each split only rewrites `q` (the target) and `b` (the total at
//! the leading sole).

use super::cost;
use super::error::SplitError;
use super::foot::FootCone;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Why the solver gave no solution.
#[derive(Clone, Debug)]
pub(crate) enum Unsolved {
    /// It stopped with this status after these iterations.
    Stopped(SolverStatus, u32),
    /// It refused the new data (a bug: the data keep the set-up's shape).
    Update(String),
}

/// The program and its solver.
pub(crate) struct SplitQp {
    solver: DefaultSolver<f64>,
    metric: [[f64; 6]; 6],
    /// The leading foot's rows: their index in `b` and their functional (`b = g . c`).
    leading_rows: Vec<(usize, [f64; 6])>,
    q: Vec<f64>,
    b: Vec<f64>,
}

/// A dense column-major matrix as clarabel's CSC, every entry stored (zeros included) so the
/// pattern never depends on the numbers.
fn dense_csc(rows: &[[f64; 6]]) -> CscMatrix<f64> {
    let m = rows.len();
    let colptr = (0..=6).map(|j| j * m).collect();
    let rowval = (0..6).flat_map(|_| 0..m).collect();
    let nzval = (0..6).flat_map(|j| rows.iter().map(move |r| r[j])).collect();
    CscMatrix::new(m, 6, colptr, rowval, nzval)
}

/// The upper triangle of a symmetric 6 x 6 matrix as CSC (clarabel reads only that).
fn upper_csc(m: &[[f64; 6]; 6]) -> CscMatrix<f64> {
    let mut colptr = vec![0];
    let (mut rowval, mut nzval) = (Vec::new(), Vec::new());
    for j in 0..6 {
        for (i, row) in m.iter().enumerate().take(j + 1) {
            rowval.push(i);
            nzval.push(row[j]);
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(6, 6, colptr, rowval, nzval)
}

fn dot(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl SplitQp {
    /// The program for two feet and the transform `g` (trailing sole to leading sole).
    pub(crate) fn new(
        trailing: &FootCone,
        leading: &FootCone,
        g: &[[f64; 6]; 6],
    ) -> Result<SplitQp, SplitError> {
        // The trailing foot's rows read v directly: s = g . v = 0 - (-g) . v. The leading
        // foot's read c - G v: s = g . c - (g^T G) . v.
        let own = |row: &[f64; 6]| row.map(|x| -x);
        let through_g =
            |row: &[f64; 6]| -> [f64; 6] { std::array::from_fn(|k| (0..6).map(|r| row[r] * g[r][k]).sum()) };
        let (t_nonneg, l_nonneg) = (trailing.nonnegative_rows(), leading.nonnegative_rows());
        let (t_cone, l_cone) = (trailing.friction_cone_rows(), leading.friction_cone_rows());
        let mut a_rows = Vec::new();
        let mut leading_rows = Vec::new();
        a_rows.extend(t_nonneg.iter().map(own));
        for row in &l_nonneg {
            leading_rows.push((a_rows.len(), *row));
            a_rows.push(through_g(row));
        }
        a_rows.extend(t_cone.iter().map(own));
        for row in &l_cone {
            leading_rows.push((a_rows.len(), *row));
            a_rows.push(through_g(row));
        }
        let cones = [
            SupportedConeT::NonnegativeConeT(t_nonneg.len() + l_nonneg.len()),
            SupportedConeT::SecondOrderConeT(3),
            SupportedConeT::SecondOrderConeT(3),
        ];
        let metric = cost::metric(g);
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            // Data updates need the problem as given.
            .presolve_enable(false)
            .tol_feas(1e-11)
            .tol_gap_abs(1e-11)
            .tol_gap_rel(1e-11)
            .max_iter(60)
            .build()
            .map_err(|e| SplitError::Setup(e.to_string()))?;
        let (q, b) = (vec![0.0; 6], vec![0.0; a_rows.len()]);
        // Its dimension checks are assertions: the data are built here to the cones' sizes.
        let solver = DefaultSolver::new(&upper_csc(&metric), &q, &dense_csc(&a_rows), &b, &cones, settings);
        Ok(SplitQp { solver, metric, leading_rows, q, b })
    }

    /// The trailing foot's wrench (scaled) for the trailing target `target` and the total at
    /// the leading sole `c` (both scaled to the total's Fz = 1).
    pub(crate) fn solve(&mut self, target: &[f64; 6], c: &[f64; 6]) -> Result<[f64; 6], Unsolved> {
        for (qi, row) in self.q.iter_mut().zip(&self.metric) {
            *qi = -dot(row, target);
        }
        for (index, row) in &self.leading_rows {
            self.b[*index] = dot(row, c);
        }
        self.solver.update_q(&self.q).map_err(|e| Unsolved::Update(e.to_string()))?;
        self.solver.update_b(&self.b).map_err(|e| Unsolved::Update(e.to_string()))?;
        self.solver.solve();
        let solution = &self.solver.solution;
        match solution.status {
            // A reduced-accuracy solution is taken too: the caller makes it exact and checks
            // every constraint, and refuses it if that fails.
            SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(std::array::from_fn(|k| solution.x[k])),
            status => Err(Unsolved::Stopped(status, solution.iterations)),
        }
    }
}
