//! Where each unknown of the multiple shooting lives in the unknowns vector.

/// Length of one state block: the CoM state `(x, y, xdot, ydot)`.
pub(crate) const STATE_DIM: usize = 4;

/// The unknowns, step after step, `segments` blocks of [`STATE_DIM`] per step `k`: block
/// `(k, 0)` is the step's end state `e_k` (just before the exchange, in its own Sigma0) and
/// blocks `(k, j)`, `j = 1..segments`, the CoM states `n_{k,j}` at its interior nodes. The
/// residual uses the same blocks: `(k, j)` closes segment `j` of step `k`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct UnknownsLayout {
    steps: usize,
    segments: usize,
}

impl UnknownsLayout {
    /// `steps` steps of `segments` segments each (at least one).
    pub(crate) fn new(steps: usize, segments: usize) -> UnknownsLayout {
        UnknownsLayout { steps, segments: segments.max(1) }
    }
    /// Shooting segments per step.
    pub(crate) fn segments(&self) -> usize {
        self.segments
    }
    /// Number of unknowns (and of residuals).
    pub(crate) fn len(&self) -> usize {
        STATE_DIM * self.segments * self.steps
    }
    /// Offset of block `(k, j)`.
    pub(crate) fn offset(&self, k: usize, j: usize) -> usize {
        STATE_DIM * (self.segments * k + j)
    }
    /// The entries of block `(k, j)`.
    pub(crate) fn block(&self, k: usize, j: usize) -> std::ops::Range<usize> {
        let o = self.offset(k, j);
        o..o + STATE_DIM
    }
    /// End state `e_k` of step `k`.
    pub(crate) fn end_state(&self, unknowns: &[f64], k: usize) -> [f64; STATE_DIM] {
        self.state(unknowns, k, 0)
    }
    /// Node state `n_{k,j}` (`j >= 1`).
    pub(crate) fn node_state(&self, unknowns: &[f64], k: usize, j: usize) -> [f64; STATE_DIM] {
        debug_assert!(j >= 1, "block (k, 0) is the end state");
        self.state(unknowns, k, j)
    }
    fn state(&self, unknowns: &[f64], k: usize, j: usize) -> [f64; STATE_DIM] {
        unknowns[self.block(k, j)].try_into().expect("a block has STATE_DIM entries")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_run_step_after_step_end_state_first() {
        let layout = UnknownsLayout::new(2, 3);
        assert_eq!(layout.len(), 24);
        let unknowns: Vec<f64> = (0..24).map(f64::from).collect();
        assert_eq!(layout.end_state(&unknowns, 1), [12.0, 13.0, 14.0, 15.0]);
        assert_eq!(layout.node_state(&unknowns, 0, 2), [8.0, 9.0, 10.0, 11.0]);
        assert_eq!(layout.block(1, 2), 20..24);
        assert_eq!(UnknownsLayout::new(1, 0).segments(), 1);
    }
}
