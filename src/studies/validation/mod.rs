//! `vbi validate`: each file in the suite is a case plus a `[validation]` table naming the
//! quantities to compare, the two solutions, the tolerance and the source of the reference.
//!
//! Solutions: `fe`; `modal:N` (the seed's Galerkin method, N modes); `closed-form:N` (Frýba's
//! series with N modes, moving forces on a hinged uniform span); `static` (the quasi-static
//! response: an FE static solve for the axle loads at each instant); `free-fall` (a sprung
//! mass's free flight off a downward step, `solve.rs`). Quantities:
//! `deflection_history` and `moment_history` (first probe), `body_history` (vehicle DOF 1),
//! `contact_history` (axle 1) — compared by relative L2 over the record — and `y_maxmax`,
//! `m_maxmax`, `flight_time` and `landing_peak_force` (the first tyre's first flight with
//! unilateral contact; relative difference), and `frequency:K` (mode K, FE against the
//! closed form).
//! A solution or reference ending in `@euler-bernoulli` is the same case with every section an
//! Euler–Bernoulli beam (a Timoshenko case against its shear-rigid twin).

use crate::error::Message;
mod report;
mod run;
mod solve;
mod suite;
mod theory;

pub use report::report;
pub use run::{run_case, run_suite};
pub use suite::{
    load, parse, suite, suite_files, Check, SuiteCase, ValidationSpec, DEFAULT_SUITE,
    EMBEDDED_SUITE, QUANTITIES,
};
pub use theory::EULER_BERNOULLI;

/// One row of the report.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub case: String,
    pub quantity: String,
    pub solution: String,
    pub reference: String,
    /// the solution's value (peak |.| for histories)
    pub value: f64,
    pub reference_value: f64,
    pub error: f64,
    pub tolerance: f64,
    pub source: String,
    /// the case could not be run: why (the row's numbers are NaN), its parameters for the
    /// front end to spell
    pub failure: Option<Message>,
}

impl Row {
    pub fn passed(&self) -> bool {
        self.failure.is_none() && self.error.is_finite() && self.error <= self.tolerance
    }

    /// The row of a case that could not be read or run.
    pub fn failed(case: &str, message: Message) -> Row {
        Row {
            case: case.to_string(),
            quantity: "-".into(),
            solution: "-".into(),
            reference: "-".into(),
            value: f64::NAN,
            reference_value: f64::NAN,
            error: f64::NAN,
            tolerance: f64::NAN,
            source: String::new(),
            failure: Some(message),
        }
    }

    /// PASS, FAIL or ERROR.
    pub fn verdict(&self) -> &'static str {
        match (&self.failure, self.passed()) {
            (Some(_), _) => "ERROR",
            (None, true) => "PASS",
            (None, false) => "FAIL",
        }
    }
}

#[cfg(test)]
#[path = "tests.rs"]
mod tests;
