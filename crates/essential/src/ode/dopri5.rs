//! The Dormand-Prince 5(4) method: one trial step, its embedded error
//! estimate and its 4th-order continuous extension.
//!
//! Coefficients from Dormand & Prince (1980) and, for the dense output,
//! Hairer, Nørsett & Wanner, "Solving ODEs I", Section II.6 (the `d`
//! coefficients of their code DOPRI5). The 7th stage is evaluated at the new
//! point, so it is the first stage of the next step (FSAL): 6 right-hand
//! side evaluations per step.

// Nodes.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;

// Runge-Kutta matrix.
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// 5th-order weights (also row 7 of the matrix: FSAL).
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;

// Difference between the 5th- and 4th-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

// Dense-output coefficients.
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// A right-hand side failure with the stage time and state where it
/// happened (wrapped into `OdeError::Rhs` by the driver).
pub(crate) struct StageFailure<E, const N: usize> {
    pub t: f64,
    pub state: [f64; N],
    pub source: E,
}

/// Outcome of one trial step of size `h` from `(t, y)`.
pub(crate) struct Trial<const N: usize> {
    /// 5th-order solution at `t_new`.
    pub y_new: [f64; N],
    /// `f(t_new, y_new)`: stage 7, the next step's stage 1.
    pub f_new: [f64; N],
    /// Embedded error estimate `y5 - y4`.
    pub error: [f64; N],
    /// Stages 1..7 (stage 2 is unused by the weights but kept for clarity).
    stages: [[f64; N]; 7],
}

/// `y + h * sum_j a_j k_j` over the given stages.
fn stage_state<const N: usize>(y: &[f64; N], h: f64, terms: &[(f64, &[f64; N])]) -> [f64; N] {
    let mut out = *y;
    for (i, o) in out.iter_mut().enumerate() {
        let incr: f64 = terms.iter().map(|(a, k)| a * k[i]).sum();
        *o += h * incr;
    }
    out
}

/// One Dormand-Prince step. `f` is `f(t, y)` (from the previous step's
/// stage 7); `t_new` is `t + h`, passed separately so that the last step
/// lands exactly on the end time. `evaluations` counts RHS calls.
pub(crate) fn trial_step<const N: usize, E, F>(
    rhs: &mut F,
    t: f64,
    y: &[f64; N],
    f: &[f64; N],
    h: f64,
    t_new: f64,
    evaluations: &mut usize,
) -> Result<Trial<N>, StageFailure<E, N>>
where
    F: FnMut(f64, &[f64; N]) -> Result<[f64; N], E>,
{
    let mut eval = |ts: f64, ys: [f64; N]| {
        *evaluations += 1;
        rhs(ts, &ys).map_err(|source| StageFailure { t: ts, state: ys, source })
    };
    let k1 = *f;
    let k2 = eval(t + C2 * h, stage_state(y, h, &[(A21, &k1)]))?;
    let k3 = eval(t + C3 * h, stage_state(y, h, &[(A31, &k1), (A32, &k2)]))?;
    let k4 = eval(t + C4 * h, stage_state(y, h, &[(A41, &k1), (A42, &k2), (A43, &k3)]))?;
    let k5 = eval(t + C5 * h, stage_state(y, h, &[(A51, &k1), (A52, &k2), (A53, &k3), (A54, &k4)]))?;
    let k6 = eval(t_new, stage_state(y, h, &[(A61, &k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)]))?;
    let y_new = stage_state(y, h, &[(B1, &k1), (B3, &k3), (B4, &k4), (B5, &k5), (B6, &k6)]);
    let k7 = eval(t_new, y_new)?;
    let mut error = [0.0; N];
    for (i, e) in error.iter_mut().enumerate() {
        *e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
    }
    Ok(Trial { y_new, f_new: k7, error, stages: [k1, k2, k3, k4, k5, k6, k7] })
}

/// The continuous extension of one accepted step on `[t0, t0 + h]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct DenseStep<const N: usize> {
    pub t0: f64,
    pub h: f64,
    /// Hairer's `rcont1..rcont5`.
    coefficients: [[f64; N]; 5],
}

impl<const N: usize> DenseStep<N> {
    /// Builds the interpolant from the step start `y` and the accepted trial.
    pub fn new(t0: f64, h: f64, y: &[f64; N], trial: &Trial<N>) -> Self {
        let [k1, _, k3, k4, k5, k6, k7] = &trial.stages;
        let mut r = [[0.0; N]; 5];
        for i in 0..N {
            let ydiff = trial.y_new[i] - y[i];
            let bspl = h * k1[i] - ydiff;
            r[0][i] = y[i];
            r[1][i] = ydiff;
            r[2][i] = bspl;
            r[3][i] = ydiff - h * k7[i] - bspl;
            r[4][i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        }
        Self { t0, h, coefficients: r }
    }

    /// Interpolated state at `t` (4th order; exact at both ends up to
    /// rounding).
    pub fn state(&self, t: f64) -> [f64; N] {
        let theta = (t - self.t0) / self.h;
        let theta1 = 1.0 - theta;
        let [r1, r2, r3, r4, r5] = &self.coefficients;
        let mut out = [0.0; N];
        for (i, o) in out.iter_mut().enumerate() {
            *o = r1[i] + theta * (r2[i] + theta1 * (r3[i] + theta * (r4[i] + theta1 * r5[i])));
        }
        out
    }

    /// Time derivative of the interpolant at `t`. It equals the stored
    /// right-hand side at both ends of the step, so it is continuous across
    /// steps.
    pub fn derivative(&self, t: f64) -> [f64; N] {
        let theta = (t - self.t0) / self.h;
        let theta1 = 1.0 - theta;
        let [_, r2, r3, r4, r5] = &self.coefficients;
        let mut out = [0.0; N];
        for (i, o) in out.iter_mut().enumerate() {
            // P = r1 + θ R, R = r2 + θ1 Q, Q = r3 + θ (r4 + θ1 r5).
            let q = r3[i] + theta * (r4[i] + theta1 * r5[i]);
            let dq = r4[i] + (1.0 - 2.0 * theta) * r5[i];
            let r = r2[i] + theta1 * q;
            let dr = -q + theta1 * dq;
            *o = (r + theta * dr) / self.h;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::convert::Infallible;

    /// Consistency of the tableau (what makes it a Runge-Kutta method of
    /// order 5 with an order-4 companion): rows sum to the nodes, both
    /// weight sets sum to 1, the error weights to 0, and the 5th-order
    /// weights integrate t, t², t³, t⁴ exactly (sum b_i c_i^k = 1/(k+1)).
    #[test]
    fn tableau_satisfies_order_conditions() {
        let rows = [
            (C2, A21),
            (C3, A31 + A32),
            (C4, A41 + A42 + A43),
            (C5, A51 + A52 + A53 + A54),
            (1.0, A61 + A62 + A63 + A64 + A65),
            (1.0, B1 + B3 + B4 + B5 + B6),
        ];
        for (c, sum) in rows {
            assert!((c - sum).abs() < 1e-14, "{c} vs {sum}");
        }
        assert!((E1 + E3 + E4 + E5 + E6 + E7).abs() < 1e-16);
        let b = [B1, 0.0, B3, B4, B5, B6, 0.0];
        let c = [0.0, C2, C3, C4, C5, 1.0, 1.0];
        for k in 0..5 {
            let q: f64 = b.iter().zip(c).map(|(b, c)| b * c.powi(k)).sum();
            assert!((q - 1.0 / f64::from(k + 1)).abs() < 1e-14, "k = {k}: {q}");
        }
        // The dense-output weights vanish at θ = 1 in Hairer's form, so they
        // sum to 0 against a constant slope: the interpolant of y' = 1 is t.
        assert!((D1 + D3 + D4 + D5 + D6 + D7).abs() < 1e-14);
    }

    /// On y' = 5 t^4 (solution t^5) one step from 0 with h = 1 is exact,
    /// since the method has order 5 and the stages only see t; the
    /// interpolant (order 4) is exact for y' = 4 t^3 at every θ.
    #[test]
    fn step_and_interpolant_are_exact_on_low_degree_polynomials() {
        let mut n = 0;
        let mut quintic = |t: f64, _: &[f64; 1]| Ok::<_, Infallible>([5.0 * t.powi(4)]);
        let trial = trial_step(&mut quintic, 0.0, &[0.0], &[0.0], 1.0, 1.0, &mut n).ok().unwrap();
        assert!((trial.y_new[0] - 1.0).abs() < 1e-15);
        assert_eq!(n, 6, "six new evaluations per step (FSAL)");

        let mut quartic = |t: f64, _: &[f64; 1]| Ok::<_, Infallible>([4.0 * t.powi(3)]);
        let (t0, h): (f64, f64) = (0.5, 0.8);
        let y0 = [t0.powi(4)];
        let f0 = [4.0 * t0.powi(3)];
        let trial = trial_step(&mut quartic, t0, &y0, &f0, h, t0 + h, &mut n).ok().unwrap();
        let dense = DenseStep::new(t0, h, &y0, &trial);
        for i in 0..=10 {
            let t = t0 + h * f64::from(i) / 10.0;
            assert!((dense.state(t)[0] - t.powi(4)).abs() < 1e-14, "t = {t}");
            assert!((dense.derivative(t)[0] - 4.0 * t.powi(3)).abs() < 1e-13, "t = {t}");
        }
    }
}
