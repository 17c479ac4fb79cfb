//! `vbi modes`: natural frequencies and mode shapes beside their closed forms.

use std::path::PathBuf;
use vbi::{modes, output, Case, ModeParams, Result, VbiError};

#[derive(clap::Args)]
pub struct Args {
    /// case file (TOML); default: the embedded seed case
    case: Option<PathBuf>,
    /// number of modes, up to the number of free DOFs
    #[arg(long, default_value_t = 10)]
    count: usize,
    /// CSV of mode,frequency_hz,closed_form_hz,relative_error
    #[arg(long)]
    out: Option<PathBuf>,
    /// CSV of mode shapes (deflection at every node, mass-normalised)
    #[arg(long)]
    shapes: Option<PathBuf>,
    /// park the case's vehicle, front axle at each position (m): X1,X2,… or START:STOP:STEP;
    /// prints the undamped frequencies of bridge + vehicle at each (--out: position_m, mode,
    /// frequency_hz, bridge_energy_fraction)
    #[arg(long, value_name = "POSITIONS")]
    vehicle_at: Option<String>,
    /// replace existing --out / --shapes files
    #[arg(long)]
    force: bool,
    /// run even when the estimated memory or time of the eigen-solve is beyond the limits
    #[arg(long)]
    allow_large: bool,
}

/// The most positions `--vehicle-at` takes.
const MAX_POSITIONS: usize = 100_000;

/// `X1,X2,…` or `START:STOP:STEP` (m, STOP included when a step lands on it).
fn positions(text: &str) -> Result<Vec<f64>> {
    let bad = |why: &str| {
        VbiError::usage(format!(
            "--vehicle-at {text}: {why}; expected positions in m as X1,X2,... or START:STOP:STEP (e.g. 0:100:5)"
        ))
    };
    let number = |s: &str| -> Result<f64> {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| bad(&format!("`{}` is not a finite number", s.trim())))
    };
    let xs: Vec<f64> = if text.contains(':') {
        let parts: Vec<&str> = text.split(':').collect();
        let [a, b, h] = parts[..] else {
            return Err(bad("a range has three parts"));
        };
        let (a, b, h) = (number(a)?, number(b)?, number(h)?);
        if h <= 0.0 || b < a {
            return Err(bad("a range needs STEP > 0 and STOP >= START"));
        }
        let n = ((b - a) / h * (1.0 + 1e-12) + 1e-9).floor();
        if n >= MAX_POSITIONS as f64 {
            return Err(bad(&format!("more than {MAX_POSITIONS} positions")));
        }
        (0..=n as usize).map(|k| a + k as f64 * h).collect()
    } else {
        text.split(',').map(number).collect::<Result<_>>()?
    };
    if xs.len() > MAX_POSITIONS {
        return Err(bad(&format!("more than {MAX_POSITIONS} positions")));
    }
    Ok(xs)
}

/// `--vehicle-at`: the coupled frequencies at each position, printed and in `--out`.
fn parked(
    case: &Case,
    model: &vbi::BridgeModel,
    sys: &vbi::BridgeSystem,
    positions: &[f64],
    count: usize,
    out: Option<PathBuf>,
    allow_large: bool,
) -> Result<()> {
    use vbi::parked_modes::{basis, parked_modes, ParkedParams};
    if case.placed_models.len() > 1 {
        return Err(VbiError::usage(format!(
            "--vehicle-at parks one vehicle: {} has {} [[vehicles]]; give it one [vehicle] table",
            case.source.name(),
            case.placed_models.len()
        )));
    }
    let vehicle = case.vehicle_model.as_ref().ok_or_else(|| {
        VbiError::usage(format!(
            "--vehicle-at parks the case's vehicle, but {} has no [vehicle] table",
            case.source.name()
        ))
    })?;
    let run = case.run.clone().unwrap_or_default();
    let built = vehicle.build(run.gravity.unwrap_or(9.81));
    let params = ParkedParams {
        count,
        direction: run.direction.unwrap_or_default(),
        ..Default::default()
    };
    params.validate()?;
    let b = basis(sys, &model.mesh, &params)?;
    let nb = b.modes.omega2.len();
    let est = vbi::budget::eigen(sys.size(), nb, 3, vbi::statics::is_shifted(&model.mesh));
    super::check_budget(
        est,
        &format!("{nb} modes of {} DOFs", sys.size()),
        allow_large,
    )?;
    let rows = parked_modes(&model.mesh, sys, &b, &built, positions, &params)?;
    say!(
        "{}: {} elements, {} DOFs; a {} ({} DOFs) parked, front axle at x; undamped, on {nb} bridge modes{}",
        super::case_name(case),
        model.mesh.element_count(),
        sys.size(),
        vehicle.name(),
        built.dofs(),
        if b.complete { " (all: exact)" } else { "" }
    );
    let worst = rows.iter().map(|r| r.truncation).fold(0.0, f64::max);
    if !b.complete {
        say!("the frequencies change by at most {worst:.1e} (relative) between {} and {nb} bridge modes", nb / 2);
    }
    if worst > 1e-6 {
        note!("warning: the reduction on {nb} bridge modes may be off by about {worst:.1e} (relative): the modes left out matter at the contact; use a coarser mesh or ask for fewer modes (--count)");
    }
    say!(
        "{:>12} {:>5} {:>16} {:>22}",
        "position_m",
        "mode",
        "frequency_hz",
        "bridge_energy_fraction"
    );
    let mut table = Vec::new();
    for r in &rows {
        for (k, m) in r.modes.iter().enumerate() {
            say!(
                "{:>12} {:>5} {:>16.9} {:>22.6}",
                vbi::num(r.position),
                k + 1,
                m.frequency_hz,
                m.bridge_energy
            );
            table.push(vec![
                vbi::num(r.position),
                (k + 1).to_string(),
                format!("{:.12e}", m.frequency_hz),
                format!("{:.9e}", m.bridge_energy),
            ]);
        }
    }
    if let Some(path) = out {
        let header = [
            "position_m",
            "mode",
            "frequency_hz",
            "bridge_energy_fraction",
        ]
        .map(String::from);
        output::write_csv(&path, &header, &table)?;
    }
    Ok(())
}

fn fmt_opt(v: Option<f64>, prec: usize) -> String {
    v.map_or(String::new(), |v| format!("{v:.prec$e}"))
}

impl Args {
    pub fn run(self) -> Result<()> {
        let Args {
            case,
            count,
            out,
            shapes,
            vehicle_at,
            force,
            allow_large,
        } = self;
        let params = ModeParams {
            count,
            ..Default::default()
        };
        params.validate()?;
        let case = Case::load_or_seed(case.as_deref())?;
        let inputs = case.input_files();
        for p in out.iter().chain(&shapes) {
            output::check_output_file(p, force, &inputs)?;
        }
        if let (Some(a), Some(b)) = (&out, &shapes) {
            if a == b {
                return Err(VbiError::usage(format!(
                    "--out and --shapes are both {}: give two files",
                    a.display()
                )));
            }
        }
        let model = vbi::bridge_model(&case)?;
        let sys = vbi::assemble(&model)?;
        if let Some(text) = vehicle_at {
            if shapes.is_some() {
                return Err(VbiError::usage(
                    "--shapes writes the bridge's own mode shapes: give it without --vehicle-at",
                ));
            }
            let positions = positions(&text)?;
            return parked(&case, &model, &sys, &positions, count, out, allow_large);
        }
        // Hermite beam elements (two DOFs a node) couple a DOF to the next three
        let refined = vbi::statics::is_shifted(&model.mesh);
        let est = vbi::budget::eigen(sys.size(), count.min(sys.size()), 3, refined);
        let what = format!("{count} modes of {} DOFs", sys.size());
        super::check_budget(est, &what, allow_large)?;
        let (modes, rows) = modes::frequency_table(&sys, &model.mesh, &params)?;
        say!(
            "{}: {} elements, {} DOFs",
            super::case_name(&case),
            model.mesh.element_count(),
            sys.size()
        );
        say!(
            "{:>5} {:>16} {:>16} {:>15}",
            "mode",
            "frequency_hz",
            "closed_form_hz",
            "relative_error"
        );
        for r in &rows {
            let c = r
                .closed_form_hz
                .map_or(String::new(), |c| format!("{c:.9}"));
            say!(
                "{:>5} {:>16.9} {:>16} {:>15}",
                r.mode,
                r.frequency_hz,
                c,
                fmt_opt(r.relative_error, 3)
            );
        }
        if let Some(path) = out {
            let header =
                ["mode", "frequency_hz", "closed_form_hz", "relative_error"].map(String::from);
            let table: Vec<Vec<String>> = rows
                .iter()
                .map(|r| {
                    vec![
                        r.mode.to_string(),
                        format!("{:.12e}", r.frequency_hz),
                        fmt_opt(r.closed_form_hz, 12),
                        fmt_opt(r.relative_error, 6),
                    ]
                })
                .collect();
            output::write_csv(&path, &header, &table)?;
        }
        if let Some(path) = shapes {
            let mut header = vec!["x_m".to_string()];
            header.extend((1..=rows.len()).map(|k| format!("mode_{k}")));
            let cols: Vec<Vec<f64>> = modes
                .shapes
                .iter()
                .map(|s| modes::nodal_deflections(&sys, s))
                .collect();
            let table: Vec<Vec<String>> = model
                .mesh
                .nodes
                .iter()
                .enumerate()
                .map(|(i, x)| {
                    let mut r = vec![format!("{x}")];
                    r.extend(cols.iter().map(|c| format!("{:.9e}", c[i])));
                    r
                })
                .collect();
            output::write_csv(&path, &header, &table)?;
        }
        Ok(())
    }
}
