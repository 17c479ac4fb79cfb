//! The `vbi` command line: parses arguments, calls the library, prints. No physics here.

use clap::{Parser, Subcommand};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use vbi::case::Case;
use vbi::error::{Result, VbiError};
use vbi::model::{BridgeModel, Method, Scenario};
use vbi::modes::{self, ModeParams};
use vbi::output;
use vbi::sweep::SweepParams;

#[derive(Parser)]
#[command(
    name = "vbi",
    version,
    about = "Vehicle-bridge interaction with Hermite beam finite elements"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Natural frequencies and mode shapes of the bridge, beside closed forms where they exist
    Modes {
        /// case file (TOML); default: the embedded seed case
        case: Option<PathBuf>,
        /// number of modes
        #[arg(long, default_value_t = 10)]
        count: usize,
        /// CSV of mode,frequency_hz,closed_form_hz,relative_error
        #[arg(long)]
        out: Option<PathBuf>,
        /// CSV of mode shapes (deflection at every node, mass-normalised)
        #[arg(long)]
        shapes: Option<PathBuf>,
    },
    /// One crossing of the vehicle over the bridge: histories, envelopes and the seed's maxima
    Simulate {
        /// case file (TOML); default: the seed bridge and half-car at 72 km/h
        case: Option<PathBuf>,
        /// vehicle speed, km/h (overrides run.speed_kmh)
        #[arg(long)]
        speed: Option<f64>,
        /// output directory for history.csv, envelope.csv, summary.json
        #[arg(long, default_value = "out/simulate")]
        out: PathBuf,
        /// fe (finite elements, Newmark) or modal (the seed's Galerkin method)
        #[arg(long, default_value = "fe")]
        method: String,
        /// number of assumed modes for --method modal (the seed used 4)
        #[arg(long, default_value_t = 4)]
        modes: usize,
    },
    /// Run the validation suite: FE, modal and closed-form solutions side by side
    Validate {
        /// folder of validation cases (*.toml)
        #[arg(long, default_value = "validation/suite")]
        suite: PathBuf,
        /// Markdown report
        #[arg(long, default_value = "validation/report.md")]
        out: PathBuf,
    },
    /// The seed's critical-speed search: maxima over a speed grid, refined to 0.1 km/h, and figures
    Sweep {
        /// case file (TOML); default: the seed bridge and half-car
        case: Option<PathBuf>,
        /// lowest speed, km/h
        #[arg(long, default_value_t = 40.0)]
        from: f64,
        /// highest speed, km/h
        #[arg(long, default_value_t = 120.0)]
        to: f64,
        /// grid step, km/h
        #[arg(long, default_value_t = 1.0)]
        step: f64,
        /// fe or modal
        #[arg(long, default_value = "fe")]
        method: String,
        /// assumed modes for --method modal
        #[arg(long, default_value_t = 4)]
        modes: usize,
        /// output directory for sweep.csv, summary.json and the figures
        #[arg(long, default_value = "out/sweep")]
        out: PathBuf,
        /// skip the figures
        #[arg(long)]
        no_plots: bool,
    },
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Modes {
            case,
            count,
            out,
            shapes,
        } => cmd_modes(case, count, out, shapes),
        Command::Simulate {
            case,
            speed,
            out,
            method,
            modes,
        } => cmd_simulate(case, speed, out, parse_method(&method, modes)?),
        Command::Validate { suite, out } => cmd_validate(suite, out),
        Command::Sweep {
            case,
            from,
            to,
            step,
            method,
            modes,
            out,
            no_plots,
        } => {
            let params = SweepParams {
                from_kmh: from,
                to_kmh: to,
                step_kmh: step,
                ..Default::default()
            };
            cmd_sweep(case, params, parse_method(&method, modes)?, out, no_plots)
        }
    }
}

fn fmt_opt(v: Option<f64>, prec: usize) -> String {
    v.map_or(String::new(), |v| format!("{v:.prec$e}"))
}

fn cmd_modes(
    case: Option<PathBuf>,
    count: usize,
    out: Option<PathBuf>,
    shapes: Option<PathBuf>,
) -> Result<()> {
    let params = ModeParams {
        count,
        ..Default::default()
    };
    params.validate()?;
    let case = Case::load_or_seed(case.as_deref())?;
    let model = BridgeModel::from_case(&case)?;
    let sys = model.assemble()?;
    let (modes, rows) = modes::frequency_table(&sys, &model.mesh, &params)?;
    println!(
        "{}: {} elements, {} DOFs",
        case.title.as_deref().unwrap_or(&case.source.name()),
        model.mesh.element_count(),
        sys.size()
    );
    println!(
        "{:>5} {:>16} {:>16} {:>15}",
        "mode", "frequency_hz", "closed_form_hz", "relative_error"
    );
    for r in &rows {
        let c = r
            .closed_form_hz
            .map_or(String::new(), |c| format!("{c:.9}"));
        println!(
            "{:>5} {:>16.9} {:>16} {:>15}",
            r.mode,
            r.frequency_hz,
            c,
            fmt_opt(r.relative_error, 3)
        );
    }
    if modes.omega2.len() < count {
        eprintln!(
            "note: the mesh has only {} free DOFs, so only {} modes",
            sys.size(),
            modes.omega2.len()
        );
    }
    if let Some(path) = out {
        let header = ["mode", "frequency_hz", "closed_form_hz", "relative_error"].map(String::from);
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

fn parse_method(method: &str, modes: usize) -> Result<Method> {
    match method {
        "fe" => Ok(Method::Fe),
        "modal" if modes >= 1 => Ok(Method::Modal { modes }),
        "modal" => Err(VbiError::Usage("--modes must be at least 1".into())),
        other => Err(VbiError::Usage(format!(
            "--method {other}: expected fe or modal"
        ))),
    }
}

fn cmd_simulate(
    case: Option<PathBuf>,
    speed: Option<f64>,
    out: PathBuf,
    method: Method,
) -> Result<()> {
    let case = Case::load_or_seed(case.as_deref())?;
    let sc = Scenario::from_case(&case, speed)?;
    for w in &sc.warnings {
        eprintln!("warning: {w}");
    }
    let start = std::time::Instant::now();
    let res = sc.run_with(method)?;
    let elapsed = start.elapsed();
    let speed_kmh = sc.params.speed * 3.6;
    output::write_all_atomic(&output::run_files(&out, speed_kmh, &res))?;
    let mx = vbi::response::maxima(&res);
    println!(
        "{} at {speed_kmh} km/h on {}, {}: {} elements, dt = {} s, {} steps in {:.3} s",
        sc.vehicle.name(),
        case.title.as_deref().unwrap_or(&case.source.name()),
        method.name(),
        sc.bridge.mesh.element_count(),
        sc.params.dt,
        res.times.len() - 1,
        elapsed.as_secs_f64()
    );
    println!("last axle leaves at t = {:.4} s", res.t_exit);
    let d = mx.deflection;
    let m = mx.moment;
    println!(
        "y_maxmax = {:.6e} m at x = {} m, t = {:.4} s (c.g. at {:.3} m)",
        d.value, d.x, d.t, d.x_cg
    );
    println!(
        "M_maxmax = {:.6e} N m at x = {} m, t = {:.4} s (c.g. at {:.3} m)",
        m.value, m.x, m.t, m.x_cg
    );
    if let Some(c) = res.contact_loss {
        eprintln!("warning: tyre {} would leave the road (tensile contact force) first at t = {:.4} s, x = {:.3} m", c.axle + 1, c.t, c.x);
    }
    println!("wrote {}", out.display());
    Ok(())
}

fn cmd_sweep(
    case: Option<PathBuf>,
    params: SweepParams,
    method: Method,
    out: PathBuf,
    no_plots: bool,
) -> Result<()> {
    params.validate()?;
    let case = Case::load_or_seed(case.as_deref())?;
    let sc = Scenario::from_case(&case, None)?;
    for w in &sc.warnings {
        eprintln!("warning: {w}");
    }
    let start = std::time::Instant::now();
    let n = params.speeds().len() as u64;
    let bar = if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(n)
    } else {
        indicatif::ProgressBar::hidden()
    };
    let res = vbi::sweep::sweep(&sc, method, &params, &|| bar.inc(1))?;
    bar.finish_and_clear();
    output::write_all_atomic(&output::sweep_files(&out, &method.name(), &res))?;
    let figures = if no_plots {
        vec![]
    } else {
        vbi::figures::sweep_figures(&sc, method, &res, &out)?
    };
    let (d, m) = (res.deflection, res.moment);
    println!(
        "{} over {}..{} km/h (step {}), {}: {} runs in {:.2} s",
        sc.vehicle.name(),
        params.from_kmh,
        params.to_kmh,
        params.step_kmh,
        method.name(),
        res.runs,
        start.elapsed().as_secs_f64()
    );
    println!(
        "critical speed for deflection: {:.1} km/h  y_maxmax = {:.6e} m at x = {} m, t = {:.4} s, c.g. at {:.3} m",
        d.speed_kmh, d.at.deflection.value, d.at.deflection.x, d.at.deflection.t, d.at.deflection.x_cg
    );
    println!(
        "critical speed for moment:     {:.1} km/h  M_maxmax = {:.6e} N m at x = {} m, t = {:.4} s, c.g. at {:.3} m",
        m.speed_kmh, m.at.moment.value, m.at.moment.x, m.at.moment.t, m.at.moment.x_cg
    );
    println!("wrote {} ({} figures)", out.display(), figures.len());
    Ok(())
}

fn cmd_validate(suite: PathBuf, out: PathBuf) -> Result<()> {
    use vbi::validation;
    let files = validation::suite_files(&suite)?;
    let start = std::time::Instant::now();
    let results: Vec<Result<Vec<validation::Row>>> = {
        use rayon::prelude::*;
        files
            .par_iter()
            .map(|f| {
                let (spec, case) = validation::load(f)?;
                validation::run_case(&spec, &case)
            })
            .collect()
    };
    let mut rows = Vec::new();
    for r in results {
        rows.extend(r?);
    }
    println!(
        "{:<22} {:<20} {:<16} {:<16} {:>12} {:>12} {:>10} {:>9}  result",
        "case", "quantity", "vbi", "reference", "value", "ref. value", "rel. err", "tol."
    );
    for r in &rows {
        println!(
            "{:<22} {:<20} {:<16} {:<16} {:>12.5e} {:>12.5e} {:>10.2e} {:>9.1e}  {}",
            r.case,
            r.quantity,
            r.solution,
            r.reference,
            r.value,
            r.reference_value,
            r.error,
            r.tolerance,
            if r.passed() { "PASS" } else { "FAIL" }
        );
    }
    output::write_all_atomic(&[(out.clone(), validation::report(&rows).into_bytes())])?;
    let failed = rows.iter().filter(|r| !r.passed()).count();
    println!(
        "{} checks, {} failed, {:.1} s; report: {}",
        rows.len(),
        failed,
        start.elapsed().as_secs_f64(),
        out.display()
    );
    if failed > 0 {
        return Err(VbiError::ValidationFailed(format!(
            "{failed} of {} checks out of tolerance",
            rows.len()
        )));
    }
    Ok(())
}
