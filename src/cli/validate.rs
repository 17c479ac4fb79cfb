//! `vbi validate`: the validation suite, its table and its Markdown report.

use std::path::PathBuf;
use vbi::{output, validation, Result, VbiError};

#[derive(clap::Args)]
pub struct Args {
    /// folder of validation cases (*.toml); default: validation/suite if it exists, else
    /// the suite built into vbi
    #[arg(long)]
    suite: Option<PathBuf>,
    /// Markdown report (the recorded one is validation/report.md: regenerate it with
    /// `--out validation/report.md --force`)
    #[arg(long, default_value = "out/validate/report.md")]
    out: PathBuf,
    /// replace an existing report
    #[arg(long)]
    force: bool,
    /// run cases whose estimated memory or time is beyond the limits
    #[arg(long)]
    allow_large: bool,
}

impl Args {
    pub fn run(self) -> Result<()> {
        let out = self.out;
        let cases = validation::suite(self.suite.as_deref())?;
        let inputs: Vec<PathBuf> = cases
            .iter()
            .filter_map(|c| match &c.source {
                vbi::CaseSource::File(p) => Some(p.clone()),
                _ => None,
            })
            .collect();
        output::check_output_file(&out, self.force, &inputs)?;
        let start = std::time::Instant::now();
        // a case that cannot be read or run becomes an error row; the others still run
        let results = validation::run_suite(&cases, self.allow_large);
        let rows: Vec<validation::Row> = results.into_iter().flatten().collect();
        say!(
            "{:<22} {:<20} {:<16} {:<16} {:>12} {:>12} {:>10} {:>9}  result",
            "case",
            "quantity",
            "vbi",
            "reference",
            "value",
            "ref. value",
            "rel. err",
            "tol."
        );
        for r in &rows {
            if let Some(f) = &r.failure {
                say!(
                    "{:<22} ERROR: {}",
                    r.case,
                    vbi::diagnostics::printable(&f.worded(&super::Flags))
                );
                continue;
            }
            say!(
                "{:<22} {:<20} {:<16} {:<16} {:>12.5e} {:>12.5e} {:>10.2e} {:>9.1e}  {}",
                vbi::diagnostics::printable(&r.case),
                r.quantity,
                r.solution,
                r.reference,
                r.value,
                r.reference_value,
                r.error,
                r.tolerance,
                r.verdict()
            );
        }
        output::write_atomic(&out, |w| {
            w.write_all(validation::report(&rows, &super::Flags).as_bytes())
        })?;
        let errors = rows.iter().filter(|r| r.failure.is_some()).count();
        let failed = rows.iter().filter(|r| !r.passed()).count() - errors;
        let checks = rows.len() - errors;
        say!(
            "{checks} checks, {failed} failed, {errors} cases could not run, {:.1} s; report: {}",
            start.elapsed().as_secs_f64(),
            out.display()
        );
        if failed > 0 || errors > 0 {
            return Err(VbiError::ValidationFailed(format!(
                "{failed} of {checks} checks out of tolerance, {errors} cases in error"
            )));
        }
        Ok(())
    }
}
