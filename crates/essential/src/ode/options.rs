//! Integrator settings and their validation.

/// Settings of the adaptive Dormand-Prince integrator.
///
/// Build with struct-update syntax, e.g.
/// `Options { rtol: 1e-10, atol: 1e-12, ..Options::default() }`; every field
/// is checked when the integration starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Relative tolerance (>= 0). Default 1e-8.
    pub rtol: f64,
    /// Absolute tolerance (> 0, so the error weights never vanish).
    /// Default 1e-10.
    pub atol: f64,
    /// First trial step; `None` selects it automatically (Hairer, Nørsett &
    /// Wanner, Section II.4). Default `None`.
    pub initial_step: Option<f64>,
    /// Largest step (> 0, may be infinite). Default infinite.
    pub max_step: f64,
    /// Smallest step (>= 0) before reporting a step-size underflow; the
    /// final step onto `t_end` is exempt. Whatever its value, a step below
    /// ~10 ulp of `t` is an underflow. Default 0.
    pub min_step: f64,
    /// Largest number of attempted (accepted + rejected) steps (>= 1).
    /// Default 100 000.
    pub max_steps: usize,
    /// Safety factor of the step-size controller, in (0, 1). Default 0.9.
    pub safety: f64,
    /// Smallest step-size ratio h_new / h, in (0, 1]. Default 0.2.
    pub min_factor: f64,
    /// Largest step-size ratio h_new / h, >= 1. Default 10.
    pub max_factor: f64,
    /// Exponent of the previous error in the PI controller, in [0, 0.2];
    /// 0 is the classical controller. Default 0.04 (Hairer's DOPRI5).
    pub beta: f64,
    /// Absolute tolerance on the time of a located event (> 0). Default 1e-12.
    pub event_tolerance: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            rtol: 1e-8,
            atol: 1e-10,
            initial_step: None,
            max_step: f64::INFINITY,
            min_step: 0.0,
            max_steps: 100_000,
            safety: 0.9,
            min_factor: 0.2,
            max_factor: 10.0,
            beta: 0.04,
            event_tolerance: 1e-12,
        }
    }
}

/// An option outside its valid range: its name and value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct InvalidOption {
    pub name: &'static str,
    pub value: f64,
}

impl Options {
    /// Default options with the given tolerances.
    pub fn with_tolerances(rtol: f64, atol: f64) -> Self {
        Self { rtol, atol, ..Self::default() }
    }

    /// Checks every field; the first offending one is reported.
    pub(crate) fn validate(&self) -> Result<(), InvalidOption> {
        let check = |name: &'static str, value: f64, ok: bool| {
            if ok { Ok(()) } else { Err(InvalidOption { name, value }) }
        };
        // Written as `x >= 0.0` etc. so that NaN fails every check.
        check("rtol", self.rtol, self.rtol.is_finite() && self.rtol >= 0.0)?;
        check("atol", self.atol, self.atol.is_finite() && self.atol > 0.0)?;
        if let Some(h) = self.initial_step {
            check("initial_step", h, h.is_finite() && h > 0.0)?;
        }
        check("max_step", self.max_step, self.max_step > 0.0)?;
        check(
            "min_step",
            self.min_step,
            self.min_step.is_finite() && self.min_step >= 0.0 && self.min_step <= self.max_step,
        )?;
        check("max_steps", self.max_steps as f64, self.max_steps >= 1)?;
        check("safety", self.safety, self.safety > 0.0 && self.safety < 1.0)?;
        check("min_factor", self.min_factor, self.min_factor > 0.0 && self.min_factor <= 1.0)?;
        check("max_factor", self.max_factor, self.max_factor.is_finite() && self.max_factor >= 1.0)?;
        check("beta", self.beta, (0.0..=0.2).contains(&self.beta))?;
        check(
            "event_tolerance",
            self.event_tolerance,
            self.event_tolerance.is_finite() && self.event_tolerance > 0.0,
        )?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The defaults are valid, and each field is checked on its own: one bad
    /// value at a time is reported by name with the value.
    #[test]
    fn each_invalid_field_is_reported() {
        assert_eq!(Options::default().validate(), Ok(()));
        let bad = |o: Options| o.validate().unwrap_err();
        let d = Options::default();
        assert_eq!(bad(Options { rtol: -1.0, ..d }).name, "rtol");
        assert_eq!(bad(Options { rtol: f64::NAN, ..d }).name, "rtol");
        assert_eq!(bad(Options { atol: 0.0, ..d }), InvalidOption { name: "atol", value: 0.0 });
        assert_eq!(bad(Options { initial_step: Some(-1e-3), ..d }).name, "initial_step");
        assert_eq!(bad(Options { max_step: 0.0, ..d }).name, "max_step");
        assert_eq!(bad(Options { max_step: f64::NAN, ..d }).name, "max_step");
        assert_eq!(bad(Options { min_step: 1.0, max_step: 0.5, ..d }).name, "min_step");
        assert_eq!(bad(Options { max_steps: 0, ..d }).name, "max_steps");
        assert_eq!(bad(Options { safety: 1.0, ..d }).name, "safety");
        assert_eq!(bad(Options { min_factor: 0.0, ..d }).name, "min_factor");
        assert_eq!(bad(Options { max_factor: 0.5, ..d }).name, "max_factor");
        assert_eq!(bad(Options { beta: 0.3, ..d }).name, "beta");
        assert_eq!(bad(Options { event_tolerance: 0.0, ..d }).name, "event_tolerance");
        // An infinite max_step is the documented default, not an error.
        assert_eq!(Options { max_step: f64::INFINITY, ..d }.validate(), Ok(()));
    }
}
