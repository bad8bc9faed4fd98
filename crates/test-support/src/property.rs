//! Running properties and recording their worst errors.
//!
//! The case count is the caller's: every property states how many cases it runs (the
//! `PROPTEST_CASES` environment variable does not change it), and no failure is persisted to
//! a regressions file; the other proptest settings are proptest's defaults.

use proptest::strategy::Strategy;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::fmt::Write;

/// What a recorded value of a check is held to.
#[derive(Clone, Copy, Debug)]
enum Bound {
    /// At most this (the worst value is the largest).
    Upper(f64),
    /// At least this (the worst value is the smallest).
    Lower(f64),
    /// Nothing: the value is only reported (the largest).
    Report,
}

/// Worst value of every named check of one property.
#[derive(Default)]
pub struct Worst(RefCell<BTreeMap<&'static str, (f64, Bound)>>);

impl Worst {
    /// Records `err` for check `what` and fails the case when it exceeds `tol` (or is NaN).
    pub fn check(&self, what: &'static str, err: f64, tol: f64, context: &str) -> Result<(), TestCaseError> {
        self.keep_largest(what, err, Bound::Upper(tol));
        if err <= tol {
            Ok(())
        } else {
            Err(TestCaseError::fail(format!("{what}: error {err:e} > tolerance {tol:e} ({context})")))
        }
    }

    /// Records `value` for check `what` and fails the case when it is below `min` (or NaN).
    pub fn check_min(
        &self,
        what: &'static str,
        value: f64,
        min: f64,
        context: &str,
    ) -> Result<(), TestCaseError> {
        {
            let mut map = self.0.borrow_mut();
            let entry = map.entry(what).or_insert((f64::INFINITY, Bound::Lower(min)));
            if value < entry.0 || value.is_nan() {
                entry.0 = value;
            }
        }
        if value >= min {
            Ok(())
        } else {
            Err(TestCaseError::fail(format!("{what}: {value:e} < lower bound {min:e} ({context})")))
        }
    }

    /// Records `value` for check `what` (a report only, no bound).
    pub fn record(&self, what: &'static str, value: f64) {
        self.keep_largest(what, value, Bound::Report);
    }

    fn keep_largest(&self, what: &'static str, value: f64, bound: Bound) {
        let mut map = self.0.borrow_mut();
        let entry = map.entry(what).or_insert((0.0, bound));
        if value > entry.0 || value.is_nan() {
            entry.0 = value;
        }
    }

    /// One line per check: its worst value and its bound.
    fn report(&self) -> String {
        let mut report = String::new();
        for (what, (value, bound)) in self.0.borrow().iter() {
            match bound {
                Bound::Upper(tol) => {
                    write!(report, "\n    {what:<58} worst {value:.3e}  (tolerance {tol:.1e})")
                }
                Bound::Lower(min) => {
                    write!(report, "\n    {what:<58} smallest {value:.3e}  (lower bound {min:.1e})")
                }
                Bound::Report => write!(report, "\n    {what:<58} max {value:.3e}"),
            }
            .unwrap();
        }
        report
    }
}

/// The proptest configuration of these tests: `cases` cases, no failure persistence.
fn config(cases: u32) -> Config {
    Config { cases, failure_persistence: None, ..Config::default() }
}

/// A runner of `cases` cases (random seed).
pub fn runner(cases: u32) -> TestRunner {
    TestRunner::new(config(cases))
}

/// A runner of `cases` cases with a fixed seed: the same cases on every run.
pub fn deterministic_runner(cases: u32) -> TestRunner {
    TestRunner::new_with_rng(config(cases), TestRng::deterministic_rng(RngAlgorithm::ChaCha))
}

/// Runs `body` on `cases` values of `strategy`, then prints the worst value of every check
/// (see them with `cargo test --release -- --nocapture`) and panics with the first failing
/// case, shrunk.
pub fn run_property<S: Strategy>(
    name: &str,
    cases: u32,
    strategy: S,
    body: impl Fn(S::Value, &Worst) -> Result<(), TestCaseError>,
) {
    let worst = Worst::default();
    let result = runner(cases).run(&strategy, |value| body(value, &worst));
    println!("[{name}] {cases} cases{}", worst.report());
    if let Err(e) = result {
        panic!("{name}: {e}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_check_over_its_tolerance_fails_the_property() {
        let failed = std::panic::catch_unwind(|| {
            run_property("over", 4, 0.0..1.0, |x: f64, w| w.check("x", x + 1.0, 0.5, "always over"))
        });
        assert!(failed.is_err());
        run_property("under", 4, 0.0..1.0, |x: f64, w| {
            w.record("x", x);
            w.check_min("x + 1", x + 1.0, 1.0, "never under")?;
            w.check("x", x, 1.0, "never over")
        });
    }

    #[test]
    fn the_report_keeps_the_worst_value() {
        let w = Worst::default();
        for v in [0.1, 0.3, 0.2] {
            w.check("e", v, 1.0, "").unwrap();
            w.check_min("m", v, 0.0, "").unwrap();
        }
        let report = w.report();
        assert!(report.contains("e") && report.contains("worst 3.000e-1"), "{report}");
        assert!(report.contains("smallest 1.000e-1"), "{report}");
    }

    #[test]
    fn the_deterministic_runner_draws_the_same_cases() {
        let draw = || {
            let seen = RefCell::new(Vec::new());
            let mut r = deterministic_runner(5);
            r.run(&(0u32..1000), |x| {
                seen.borrow_mut().push(x);
                Ok(())
            })
            .unwrap();
            seen.into_inner()
        };
        assert_eq!(draw(), draw());
    }
}
