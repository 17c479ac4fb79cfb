//! Many runs: speed sweeps, convergence studies, the validation suite and resource budgets.

pub mod budget;
pub mod convergence;
pub mod run;
pub mod sweep;
pub mod theory;
pub mod validation;
