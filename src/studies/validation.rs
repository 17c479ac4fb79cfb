//! `vbi validate`: each file in the suite is a case plus a `[validation]` table naming the
//! quantities to compare, the two solutions, the tolerance and the source of the reference.
//!
//! Solutions: `fe`; `modal:N` (the seed's Galerkin method, N modes); `closed-form:N` (Frýba's
//! series with N modes, moving forces on a hinged uniform span); `static` (the quasi-static
//! response: an FE static solve for the axle loads at each instant). Quantities:
//! `deflection_history` and `moment_history` (first probe), `body_history` (vehicle DOF 1),
//! `contact_history` (axle 1) — compared by relative L2 over the record — and `y_maxmax`,
//! `m_maxmax` (relative difference), and `frequency:K` (mode K, FE against the closed form).
//! A solution or reference ending in `@euler-bernoulli` is the same case with every section an
//! Euler–Bernoulli beam (a Timoshenko case against its shear-rigid twin).

use crate::error::{Result, VbiError};
use crate::input::case::{Case, CaseSource};
use crate::input::diagnostics::{key_line, parse_toml};
use crate::model::scenario::{Method, Scenario};
use crate::model::vehicle::Vehicle;
use crate::reference::analytic::{self, HingedBeam};
use crate::results::run_result::RunResult;
use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ValidationSpec {
    pub name: String,
    pub source: String,
    pub check: Vec<Check>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Check {
    pub quantity: String,
    pub solution: String,
    pub reference: String,
    pub tolerance: f64,
}

/// The shipped suite, built into the binary: used when `--suite` is not given and
/// `validation/suite` does not exist (vbi run outside its checkout).
pub const EMBEDDED_SUITE: &[(&str, &str)] = &[
    (
        "01-moving-force-fryba.toml",
        include_str!("../../validation/suite/01-moving-force-fryba.toml"),
    ),
    (
        "02-seed-half-car-fe-vs-modal.toml",
        include_str!("../../validation/suite/02-seed-half-car-fe-vs-modal.toml"),
    ),
    (
        "03-seed-quarter-car.toml",
        include_str!("../../validation/suite/03-seed-quarter-car.toml"),
    ),
    (
        "04-fixed-fixed.toml",
        include_str!("../../validation/suite/04-fixed-fixed.toml"),
    ),
    (
        "04-fixed-free.toml",
        include_str!("../../validation/suite/04-fixed-free.toml"),
    ),
    (
        "04-free-fixed.toml",
        include_str!("../../validation/suite/04-free-fixed.toml"),
    ),
    (
        "05-two-span.toml",
        include_str!("../../validation/suite/05-two-span.toml"),
    ),
    (
        "06-rough-road.toml",
        include_str!("../../validation/suite/06-rough-road.toml"),
    ),
    (
        "07-right-to-left.toml",
        include_str!("../../validation/suite/07-right-to-left.toml"),
    ),
    (
        "08-timoshenko-deep-frequencies.toml",
        include_str!("../../validation/suite/08-timoshenko-deep-frequencies.toml"),
    ),
    (
        "09-timoshenko-slender.toml",
        include_str!("../../validation/suite/09-timoshenko-slender.toml"),
    ),
    (
        "10-timoshenko-deep-moving-force.toml",
        include_str!("../../validation/suite/10-timoshenko-deep-moving-force.toml"),
    ),
];

pub use crate::studies::theory::EULER_BERNOULLI;
use crate::studies::theory::{euler_bernoulli, frequency_pair};

/// Where `validate` without `--suite` reads its cases.
pub const DEFAULT_SUITE: &str = "validation/suite";

/// The quantities a check may compare (and `frequency:K`).
pub const QUANTITIES: [&str; 7] = [
    "deflection_history",
    "moment_history",
    "body_history",
    "contact_history",
    "y_maxmax",
    "m_maxmax",
    "frequency:K",
];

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
    /// the case could not be run: why (the row's numbers are NaN)
    pub failure: Option<String>,
}

impl Row {
    pub fn passed(&self) -> bool {
        self.failure.is_none() && self.error.is_finite() && self.error <= self.tolerance
    }

    /// The row of a case that could not be read or run.
    pub fn failed(case: &str, message: String) -> Row {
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

/// One case of a suite: its name for messages, and its text.
#[derive(Debug, Clone)]
pub struct SuiteCase {
    pub source: CaseSource,
    pub text: std::result::Result<String, String>,
}

/// The cases of `dir`; without one, of `validation/suite` if it exists, else the built-in suite.
pub fn suite(dir: Option<&Path>) -> Result<Vec<SuiteCase>> {
    let dir = match dir {
        Some(d) => d.to_path_buf(),
        None if Path::new(DEFAULT_SUITE).is_dir() => PathBuf::from(DEFAULT_SUITE),
        None => {
            return Ok(EMBEDDED_SUITE
                .iter()
                .map(|(name, text)| SuiteCase {
                    source: CaseSource::File(PathBuf::from(format!("<built-in suite>/{name}"))),
                    text: Ok(text.to_string()),
                })
                .collect())
        }
    };
    let files = suite_files(&dir).map_err(|e| match e {
        VbiError::Io { path, source } => VbiError::Usage(format!(
            "validation suite {}: {source} (give the folder of cases with --suite)",
            path.display()
        )),
        other => other,
    })?;
    Ok(files
        .into_iter()
        .map(|f| SuiteCase {
            text: crate::input::case::read_input(&f, "validation case").map_err(|e| e.to_string()),
            source: CaseSource::File(f),
        })
        .collect())
}

/// A validation file: its spec and the case it wraps.
pub fn load(path: &Path) -> Result<(ValidationSpec, Case)> {
    let text = crate::input::case::read_input(path, "validation case")?;
    parse(&text, CaseSource::File(path.to_path_buf()))
}

/// Parse a validation file's text; every error names the line in `text`.
pub fn parse(text: &str, source: CaseSource) -> Result<(ValidationSpec, Case)> {
    #[derive(Deserialize)]
    struct SuiteFile {
        validation: Option<ValidationSpec>,
    }
    let name = source.name();
    let f: SuiteFile = parse_toml(text, &name)?;
    let spec = f.validation.ok_or_else(|| {
        VbiError::input(
            &name,
            "validation",
            "missing: a suite file needs a [validation] table",
        )
    })?;
    spec.check(text, &name)?;
    let case = Case::parse_suite_file(text, source)?;
    Ok((spec, case))
}

impl ValidationSpec {
    /// Quantities, solutions and tolerances, before anything runs.
    fn check(&self, text: &str, file: &str) -> Result<()> {
        for (k, c) in self.check.iter().enumerate() {
            let err = |key: &str, message: String| {
                let key = format!("validation.check[{k}].{key}");
                VbiError::Input {
                    file: file.to_string(),
                    line: key_line(text, &key),
                    key,
                    message,
                }
            };
            let frequency = c.quantity.strip_prefix("frequency:");
            match frequency {
                Some(n) if n.parse::<usize>().is_ok_and(|n| n >= 1) => {}
                None if QUANTITIES[..6].contains(&c.quantity.as_str()) => {}
                _ => {
                    return Err(err(
                        "quantity",
                        format!(
                            "unknown quantity `{}`: expected one of {} (K a mode number >= 1)",
                            c.quantity,
                            QUANTITIES.join(", ")
                        ),
                    ))
                }
            }
            for (key, spec) in [("solution", &c.solution), ("reference", &c.reference)] {
                let ok = match spec.strip_suffix(EULER_BERNOULLI).unwrap_or(spec) {
                    "fe" | "static" => true,
                    "closed-form" => frequency.is_some(),
                    s => s
                        .strip_prefix("modal:")
                        .or_else(|| s.strip_prefix("closed-form:"))
                        .is_some_and(|n| n.parse::<usize>().is_ok_and(|n| n >= 1)),
                };
                if !ok {
                    return Err(err(
                        key,
                        format!("`{spec}`: expected fe, static, modal:N or closed-form:N (N modes >= 1; a frequency check takes fe or closed-form), optionally ending in {EULER_BERNOULLI}"),
                    ));
                }
            }
            if !(c.tolerance.is_finite() && c.tolerance >= 0.0) {
                return Err(err(
                    "tolerance",
                    format!(
                        "= {}: expected a finite relative error >= 0, e.g. 1e-4",
                        c.tolerance
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// The quantities of one solution.
struct Solved {
    times: Vec<f64>,
    deflection: Vec<f64>,
    moment: Vec<f64>,
    body: Vec<f64>,
    contact: Vec<f64>,
    y_maxmax: f64,
    m_maxmax: f64,
}

impl Solved {
    fn from_run(r: &RunResult) -> Solved {
        let mx = crate::results::response::maxima(r);
        Solved {
            times: r.times.clone(),
            deflection: r.probe_deflection.first().cloned().unwrap_or_default(),
            moment: r.probe_moment.first().cloned().unwrap_or_default(),
            body: r.vehicle.first().cloned().unwrap_or_default(),
            contact: r.contact_force.first().cloned().unwrap_or_default(),
            y_maxmax: mx.deflection.value,
            m_maxmax: mx.moment.value,
        }
    }
}

fn modes_of(spec: &str, what: &str) -> Result<usize> {
    spec.split_once(':')
        .and_then(|(_, n)| n.parse().ok())
        .filter(|&n| n > 0)
        .ok_or_else(|| {
            VbiError::Usage(format!(
                "{what} `{spec}`: expected e.g. modal:40 or closed-form:60"
            ))
        })
}

/// Frýba's series for the scenario (moving forces on a uniform hinged single span).
fn closed_form(sc: &Scenario, modes: usize) -> Result<Solved> {
    let mesh = &sc.bridge.mesh;
    let (loads, offsets) = match sc.vehicle() {
        Vehicle::MovingForce(mf) => (&mf.loads, &mf.offsets),
        Vehicle::AxleTrain(t) => (&t.loads, &t.offsets),
        _ => {
            return Err(VbiError::Usage(
                "closed-form reference: only for model = \"moving-force\" or \"axle-train\"".into(),
            ))
        }
    };
    if mesh.sections.iter().any(|s| s.beam != Default::default()) {
        return Err(VbiError::Usage(
            "closed-form reference: Frýba's series is for an Euler–Bernoulli beam".into(),
        ));
    }
    let b = crate::modal::integrator::ModalBasis::for_mesh(mesh, 1)?;
    if crate::reference::closed_form::SingleSpan::from_ends(mesh.supports[0].1, mesh.supports[1].1)
        != Some(crate::reference::closed_form::SingleSpan::PinnedPinned)
    {
        return Err(VbiError::Usage(
            "closed-form reference: only for a hinged–hinged span".into(),
        ));
    }
    let beam = HingedBeam {
        length: b.length,
        ei: b.ei,
        mass: b.rho,
        damping: b.c,
    };
    let p = &sc.params;
    let t_exit = crate::model::run_params::exit_time(
        p,
        b.length + offsets.iter().cloned().fold(0.0, f64::max),
    )?;
    let steps = p.steps(t_exit + p.after_exit);
    let times: Vec<f64> = (0..=steps).map(|k| k as f64 * p.dt).collect();
    // Frýba's series runs left to right; the hinged uniform beam is symmetric, so a crossing
    // from the right is the same series at the mirrored probe
    let x = match p.direction {
        crate::model::direction::Direction::LeftToRight => p.probes[0] - mesh.start(),
        crate::model::direction::Direction::RightToLeft => mesh.end() - p.probes[0],
    };
    let defl = |x: f64, t: f64| {
        analytic::moving_forces_deflection(&beam, loads, offsets, p.speed, modes, x, t)
    };
    let mom = |x: f64, t: f64| {
        analytic::moving_forces_moment(&beam, loads, offsets, p.speed, modes, x, t)
    };
    let (mut ym, mut mm) = (0.0f64, 0.0f64);
    for &t in times.iter().step_by(5) {
        for &xn in &mesh.nodes {
            ym = ym.max(defl(xn - mesh.start(), t).abs());
            mm = mm.max(mom(xn - mesh.start(), t).abs());
        }
    }
    Ok(Solved {
        deflection: times.iter().map(|&t| defl(x, t)).collect(),
        moment: times.iter().map(|&t| mom(x, t)).collect(),
        body: vec![],
        contact: vec![],
        y_maxmax: ym,
        m_maxmax: mm,
        times,
    })
}

/// The quasi-static response: K y = f(axle loads at each instant), one factorisation.
fn quasi_static(sc: &Scenario) -> Result<Solved> {
    let mesh = &sc.bridge.mesh;
    let sys = sc.bridge.assemble()?;
    let veh = sc.vehicle().build(sc.params.gravity);
    // refined static solves (statics::StaticSolver), each instant starting from the last
    let mut solver = crate::fe::statics::StaticSolver::new(mesh, &sys)
        .map_err(|e| VbiError::Numerical(format!("static reference: {e}")))?;
    let mut recovery = crate::fe::recovery::Recovery::new(mesh, &sys);
    let p = &sc.params;
    let t_exit = crate::model::run_params::exit_time(p, mesh.length() + veh.length())?;
    let steps = p.steps(t_exit + p.after_exit);
    let mut out = Solved {
        times: vec![],
        deflection: vec![],
        moment: vec![],
        body: vec![],
        contact: vec![],
        y_maxmax: 0.0,
        m_maxmax: 0.0,
    };
    let n = sys.size();
    let mut f = vec![0.0; n];
    let mut u = vec![0.0; n + 1];
    let nn = mesh.nodes.len();
    let (mut moment, mut shear) = (vec![0.0; nn], vec![0.0; nn]);
    let probe_node = mesh
        .nodes
        .iter()
        .position(|&x| (x - p.probes[0]).abs() <= 1e-12 * mesh.length().max(1.0));
    let mut loads = Vec::new();
    for k in 0..=steps {
        let t = k as f64 * p.dt;
        f.iter_mut().for_each(|v| *v = 0.0);
        loads.clear();
        for ax in &veh.axles {
            let x = p.axle_x(mesh, t, ax.offset);
            if let Some(loc) = mesh.locate(x) {
                crate::fe::statics::add_point_load(mesh, &sys, x, -ax.static_load, &mut f);
                loads.push(crate::fe::recovery::PointLoad {
                    element: loc.element,
                    n: crate::fe::element::Element::at(mesh, &loc).shape(loc.s).n,
                    force: -ax.static_load,
                });
            }
        }
        solver.refine(&f, &mut u[..n], 1e-13)?;
        // moments from element equilibrium, as the FE crossing reports them
        recovery.nodal(&u, None, &loads, &mut moment, &mut shear);
        out.times.push(t);
        out.deflection
            .push(crate::fe::statics::deflection_at(mesh, &sys, &u, p.probes[0]).unwrap_or(0.0));
        out.moment.push(match probe_node {
            Some(i) => moment[i],
            None => crate::fe::statics::moment_at(mesh, &sys, &u, p.probes[0]).unwrap_or(0.0),
        });
        for d in &sys.dofs.node_dofs {
            out.y_maxmax = out.y_maxmax.max(d[0].map_or(0.0, |i| u[i].abs()));
        }
        out.m_maxmax = moment.iter().fold(out.m_maxmax, |a, v| a.max(v.abs()));
    }
    Ok(out)
}

fn solve(sc: &Scenario, spec: &str) -> Result<Solved> {
    if let Some(spec) = spec.strip_suffix(EULER_BERNOULLI) {
        let mut eb = sc.clone();
        eb.bridge.mesh = euler_bernoulli(&sc.bridge.mesh);
        return solve(&eb, spec);
    }
    match spec {
        "fe" => Ok(Solved::from_run(&sc.run_with(Method::Fe)?)),
        "static" => quasi_static(sc),
        s if s.starts_with("modal:") => Ok(Solved::from_run(&sc.run_with(Method::Modal {
            modes: modes_of(s, "solution")?,
        })?)),
        s if s.starts_with("closed-form:") => closed_form(sc, modes_of(s, "solution")?),
        other => Err(VbiError::Usage(format!(
            "solution `{other}`: expected fe, static, modal:N or closed-form:N"
        ))),
    }
}

fn rel_l2(a: &[f64], b: &[f64]) -> f64 {
    if a.len() != b.len() || b.is_empty() {
        return f64::NAN;
    }
    let num: f64 = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum();
    let den: f64 = b.iter().map(|y| y * y).sum();
    (num / den).sqrt()
}

fn peak(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// The estimated cost of one solution, refused beyond the limits unless `allow_large`.
fn check_budget(sc: &Scenario, spec: &str, allow_large: bool) -> Result<()> {
    use crate::studies::budget;
    let modes = |s: &str| modes_of(s, "solution");
    let est = match spec.strip_suffix(EULER_BERNOULLI).unwrap_or(spec) {
        "fe" => budget::crossing(sc, Method::Fe, false)?,
        "static" => budget::quasi_static(sc)?,
        s if s.starts_with("modal:") => {
            budget::crossing(sc, Method::Modal { modes: modes(s)? }, false)?
        }
        s if s.starts_with("closed-form:") => budget::closed_form(sc, modes(s)?)?,
        _ => return Ok(()),
    };
    est.check(&format!("solution `{spec}`"), allow_large)
        .map(|_| ())
}

/// Run every case of a suite in parallel; a case that cannot be read or run becomes one error
/// row and the others still run. Rows per case, in the suite's order.
pub fn run_suite(cases: &[SuiteCase], allow_large: bool) -> Vec<Vec<Row>> {
    use rayon::prelude::*;
    cases
        .par_iter()
        .map(|c| {
            let name = c.source.name();
            let rows = c.text.clone().and_then(|text| {
                let (spec, case) = parse(&text, c.source.clone()).map_err(|e| e.to_string())?;
                run_case(&spec, &case, allow_large).map_err(|e| format!("{}: {e}", spec.name))
            });
            rows.unwrap_or_else(|e| vec![Row::failed(&name, e)])
        })
        .collect()
}

/// Run every check of one validation file; each solution's cost is estimated first and refused
/// beyond the limits unless `allow_large`.
pub fn run_case(spec: &ValidationSpec, case: &Case, allow_large: bool) -> Result<Vec<Row>> {
    let mut rows = Vec::new();
    let mut cache: Vec<(String, Solved)> = Vec::new();
    let sc = if case.vehicle_model.is_some() {
        Some(Scenario::from_case(case, None)?)
    } else {
        None
    };
    let get = |cache: &mut Vec<(String, Solved)>, s: &str| -> Result<usize> {
        if let Some(i) = cache.iter().position(|(k, _)| k == s) {
            return Ok(i);
        }
        let sc = sc.as_ref().ok_or_else(|| {
            VbiError::Usage(format!(
                "{}: a time-history check needs a [vehicle]",
                spec.name
            ))
        })?;
        check_budget(sc, s, allow_large)?;
        cache.push((s.to_string(), solve(sc, s)?));
        Ok(cache.len() - 1)
    };
    for c in &spec.check {
        let row = |value: f64, reference_value: f64, error: f64| Row {
            case: spec.name.clone(),
            quantity: c.quantity.clone(),
            solution: c.solution.clone(),
            reference: c.reference.clone(),
            value,
            reference_value,
            error,
            tolerance: c.tolerance,
            source: spec.source.clone(),
            failure: None,
        };
        if let Some(k) = c.quantity.strip_prefix("frequency:") {
            let k: usize = k.parse().map_err(|_| {
                VbiError::Usage(format!("quantity `{}`: expected frequency:K", c.quantity))
            })?;
            let (f, cf) = frequency_pair(case, &spec.name, k, &c.solution, &c.reference)?;
            rows.push(row(f, cf, (f - cf).abs() / cf));
            continue;
        }
        let (a, b) = (
            get(&mut cache, &c.solution)?,
            get(&mut cache, &c.reference)?,
        );
        let (s, r) = (&cache[a].1, &cache[b].1);
        let pick = |x: &Solved| -> Result<Vec<f64>> {
            Ok(match c.quantity.as_str() {
                "deflection_history" => x.deflection.clone(),
                "moment_history" => x.moment.clone(),
                "body_history" => x.body.clone(),
                "contact_history" => x.contact.clone(),
                _ => vec![],
            })
        };
        match c.quantity.as_str() {
            "y_maxmax" => rows.push(row(
                s.y_maxmax,
                r.y_maxmax,
                (s.y_maxmax - r.y_maxmax).abs() / r.y_maxmax,
            )),
            "m_maxmax" => rows.push(row(
                s.m_maxmax,
                r.m_maxmax,
                (s.m_maxmax - r.m_maxmax).abs() / r.m_maxmax,
            )),
            "deflection_history" | "moment_history" | "body_history" | "contact_history" => {
                let (va, vb) = (pick(s)?, pick(r)?);
                if s.times.len() != r.times.len() {
                    return Err(VbiError::Numerical(format!(
                        "{}: the two solutions have different time grids",
                        spec.name
                    )));
                }
                rows.push(row(peak(&va), peak(&vb), rel_l2(&va, &vb)));
            }
            other => {
                return Err(VbiError::Usage(format!(
                    "{}: unknown quantity `{other}`",
                    spec.name
                )))
            }
        }
    }
    Ok(rows)
}

/// All `*.toml` files of a suite folder, sorted.
pub fn suite_files(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| VbiError::io(dir, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(VbiError::Usage(format!(
            "{}: no validation cases (*.toml)",
            dir.display()
        )));
    }
    Ok(files)
}

/// The Markdown report.
pub fn report(rows: &[Row]) -> String {
    let mut s = String::from("# vbi validation report\n\nGenerated by `vbi validate`. History quantities compare the whole record by relative L2 error (the value columns give the peak |.|); maxima and frequencies by relative difference.\n\n| case | quantity | vbi | reference | value | reference value | relative error | tolerance | result |\n|---|---|---|---|---|---|---|---|---|\n");
    for r in rows {
        if let Some(f) = &r.failure {
            s.push_str(&format!(
                "| {} | - | - | - | - | - | - | - | ERROR: {} |\n",
                r.case,
                f.replace('|', "\\|")
            ));
            continue;
        }
        s.push_str(&format!(
            "| {} | {} | {} | {} | {:.6e} | {:.6e} | {:.3e} | {:.1e} | {} |\n",
            r.case,
            r.quantity,
            r.solution,
            r.reference,
            r.value,
            r.reference_value,
            r.error,
            r.tolerance,
            r.verdict()
        ));
    }
    s.push_str("\n## Sources\n\n");
    let mut seen: Vec<&str> = Vec::new();
    for r in rows.iter().filter(|r| r.failure.is_none()) {
        if !seen.contains(&r.case.as_str()) {
            seen.push(&r.case);
            s.push_str(&format!("- **{}**: {}\n", r.case, r.source));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The built-in suite is the shipped folder, file for file.
    #[test]
    fn the_embedded_suite_is_the_suite_folder() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(DEFAULT_SUITE);
        let files = suite_files(&dir).unwrap();
        let names: Vec<String> = files
            .iter()
            .map(|f| f.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        let embedded: Vec<&str> = EMBEDDED_SUITE.iter().map(|(n, _)| *n).collect();
        assert_eq!(names, embedded, "add the new suite file to EMBEDDED_SUITE");
        for (f, (_, text)) in files.iter().zip(EMBEDDED_SUITE) {
            assert_eq!(&std::fs::read_to_string(f).unwrap(), text);
        }
    }

    #[test]
    fn spec_errors_name_the_line_and_the_valid_choices() {
        let good = EMBEDDED_SUITE[0].1;
        let src = || CaseSource::File("v.toml".into());
        assert!(parse(good, src()).is_ok());
        let e = parse(
            &good.replacen("tolerance = 1e-4", "tolerance = inf", 1),
            src(),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("v.toml:9: `validation.check[0].tolerance`"),
            "{e}"
        );
        let e = parse(&good.replacen("\"fe\"", "\"fem\"", 1), src())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("validation.check[0].solution") && e.contains("modal:N"),
            "{e}"
        );
    }
}
