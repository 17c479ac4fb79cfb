//! The `vbi` command line: parses arguments, calls the library, prints. No physics here.

use clap::{Parser, Subcommand};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use vbi::output;
use vbi::Case;
use vbi::SweepParams;
use vbi::{modes, ModeParams};
use vbi::{BridgeModel, Method, Scenario};
use vbi::{Result, VbiError};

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
        /// number of modes, up to the number of free DOFs
        #[arg(long, default_value_t = 10)]
        count: usize,
        /// CSV of mode,frequency_hz,closed_form_hz,relative_error
        #[arg(long)]
        out: Option<PathBuf>,
        /// CSV of mode shapes (deflection at every node, mass-normalised)
        #[arg(long)]
        shapes: Option<PathBuf>,
        /// replace existing --out / --shapes files
        #[arg(long)]
        force: bool,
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
        /// number of assumed modes for --method modal (default 4, as the seed)
        #[arg(long)]
        modes: Option<usize>,
        /// replace an existing output directory of vbi's files
        #[arg(long)]
        force: bool,
        /// run even when the estimated memory, output or time is beyond the limits
        #[arg(long)]
        allow_large: bool,
    },
    /// Run the validation suite: FE, modal and closed-form solutions side by side
    Validate {
        /// folder of validation cases (*.toml); default: validation/suite if it exists, else
        /// the suite built into vbi
        #[arg(long)]
        suite: Option<PathBuf>,
        /// Markdown report
        #[arg(long, default_value = "validation/report.md")]
        out: PathBuf,
        /// replace an existing report
        #[arg(long)]
        force: bool,
        /// run cases whose estimated memory or time is beyond the limits
        #[arg(long)]
        allow_large: bool,
    },
    /// Mesh (and time-step) convergence: frequencies 1-3, y_maxmax, m_maxmax and observed orders
    Converge {
        /// case file (TOML); default: the seed case
        case: Option<PathBuf>,
        /// elements per span, comma separated, each twice the last
        #[arg(long, value_delimiter = ',', default_value = "4,8,16,32,64,128")]
        elements: Vec<usize>,
        /// vehicle speed, km/h (overrides run.speed_kmh)
        #[arg(long)]
        speed: Option<f64>,
        /// time steps (s), comma separated, each half the last [default: 0.004,0.002,0.001]
        #[arg(long, value_delimiter = ',')]
        dt: Vec<f64>,
        /// output directory for mesh.csv, dt.csv and the plots
        #[arg(long, default_value = "out/converge")]
        out: PathBuf,
        /// replace an existing output directory of vbi's files
        #[arg(long)]
        force: bool,
        /// run even when the estimated memory, output or time is beyond the limits
        #[arg(long)]
        allow_large: bool,
    },
    /// Redraw the figures of a sweep from their data (DIR/figures/*.csv)
    Plot {
        /// a `vbi sweep` output directory
        dir: PathBuf,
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
        /// assumed modes for --method modal (default 4, as the seed)
        #[arg(long)]
        modes: Option<usize>,
        /// output directory for sweep.csv, summary.json and the figures
        #[arg(long, default_value = "out/sweep")]
        out: PathBuf,
        /// speeds of the time-history figures, km/h, comma separated [default: the seed's
        /// 56,72,88 when the range covers them, else the range's quarter points]
        #[arg(long, value_delimiter = ',')]
        history_speeds: Vec<f64>,
        /// skip the figures
        #[arg(long)]
        no_plots: bool,
        /// replace an existing output directory of vbi's files
        #[arg(long)]
        force: bool,
        /// run even when the estimated memory, output or time is beyond the limits
        #[arg(long)]
        allow_large: bool,
    },
    /// ISO 2631-1 ride comfort of an acceleration history: a_w, MTVV, VDV, crest factor and the
    /// comfort reactions of Annex C
    Comfort {
        /// CSV file with a header row: a time column and the acceleration column
        file: PathBuf,
        /// the acceleration column (m/s², or rad/s² with --weighting we)
        #[arg(long)]
        column: String,
        /// the time column, s
        #[arg(long, default_value = "t_s")]
        time_column: String,
        /// wk (vertical), wd (horizontal) or we (rotational)
        #[arg(long, default_value = "wk")]
        weighting: String,
        /// start of the evaluation window, s (default: the first sample)
        #[arg(long)]
        from: Option<f64>,
        /// end of the evaluation window, s (default: the last sample)
        #[arg(long)]
        to: Option<f64>,
        /// print the measures as JSON
        #[arg(long)]
        json: bool,
    },
}

/// A line on stdout. A closed pipe (`vbi … | head -1`) silences the rest of the printing and
/// the run goes on to write its files; any other failure (`> /dev/full`) is an I/O error.
macro_rules! say {
    ($($t:tt)*) => { stdout_line(format_args!($($t)*))? };
}

/// A line on stderr; a failure to print it is ignored (there is nowhere left to report it).
macro_rules! note {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($t)*);
    }};
}

static STDOUT_CLOSED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

fn stdout_line(args: std::fmt::Arguments) -> Result<()> {
    use std::io::Write;
    use std::sync::atomic::Ordering;
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    match out
        .write_fmt(args)
        .and_then(|()| out.write_all(b"\n"))
        .and_then(|()| out.flush())
    {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            STDOUT_CLOSED.store(true, Ordering::Relaxed);
            Ok(())
        }
        r => r.map_err(|e| VbiError::write("<standard output>", e)),
    }
}

fn main() -> ExitCode {
    // a panic is a bug in vbi: say so in one line instead of a backtrace
    std::panic::set_hook(Box::new(|info| {
        note!("internal error (a bug in vbi, please report it with the case file): {info}");
    }));
    // Ctrl-C or SIGTERM: remove this run's temporary files and directories, then stop
    let _ = ctrlc::set_handler(|| {
        output::remove_temporaries();
        note!("interrupted: no output written");
        std::process::exit(vbi::EXIT_INTERRUPTED);
    });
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
            note!("error: {e}");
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
            force,
        } => cmd_modes(case, count, out, shapes, force),
        Command::Simulate {
            case,
            speed,
            out,
            method,
            modes,
            force,
            allow_large,
        } => {
            let method = parse_method(&method, modes)?;
            cmd_simulate(case, speed, out, method, force, allow_large)
        }
        Command::Validate {
            suite,
            out,
            force,
            allow_large,
        } => cmd_validate(suite, out, force, allow_large),
        Command::Plot { dir } => {
            let figs = vbi::figures::load(&dir.join("figures"))?;
            for f in &figs {
                f.draw(&dir)?;
            }
            say!("redrew {} figures in {}", figs.len(), dir.display());
            Ok(())
        }
        Command::Converge {
            case,
            elements,
            speed,
            dt,
            out,
            force,
            allow_large,
        } => {
            // the default time steps, unless given; a bridge-only case then skips the study
            let explicit = !dt.is_empty();
            let dt = if explicit {
                dt
            } else {
                vec![0.004, 0.002, 0.001]
            };
            cmd_converge(case, elements, speed, dt, explicit, out, force, allow_large)
        }
        Command::Sweep {
            case,
            from,
            to,
            step,
            method,
            modes,
            out,
            history_speeds,
            no_plots,
            force,
            allow_large,
        } => {
            let params = SweepParams {
                from_kmh: from,
                to_kmh: to,
                step_kmh: step,
                ..Default::default()
            };
            vbi::figures::check_history_speeds(&history_speeds)?;
            let method = parse_method(&method, modes)?;
            let history = (!history_speeds.is_empty()).then_some(history_speeds);
            cmd_sweep(
                case,
                params,
                method,
                out,
                history,
                no_plots,
                force,
                allow_large,
            )
        }
        Command::Comfort {
            file,
            column,
            time_column,
            weighting,
            from,
            to,
            json,
        } => cmd_comfort(&file, &column, &time_column, &weighting, from, to, json),
    }
}

/// Print the estimate's warning, or refuse the run.
fn check_budget(est: vbi::budget::Estimate, what: &str, allow_large: bool) -> Result<()> {
    if let Some(w) = est.check(what, allow_large)? {
        note!("warning: {w}");
    }
    Ok(())
}

/// A progress bar of `len` steps on a terminal, hidden otherwise.
fn progress_bar(len: f64) -> indicatif::ProgressBar {
    if std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(len.clamp(1.0, u64::MAX as f64) as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{bar:40} {percent:>3}% {human_pos}/{human_len} steps, {elapsed} (eta {eta})",
        ) {
            bar.set_style(style);
        }
        bar
    } else {
        indicatif::ProgressBar::hidden()
    }
}

/// The title or file name of a case, control characters escaped for the terminal.
fn case_name(case: &Case) -> String {
    vbi::diagnostics::printable(case.title.as_deref().unwrap_or(&case.source.name()))
}

fn fmt_opt(v: Option<f64>, prec: usize) -> String {
    v.map_or(String::new(), |v| format!("{v:.prec$e}"))
}

fn cmd_modes(
    case: Option<PathBuf>,
    count: usize,
    out: Option<PathBuf>,
    shapes: Option<PathBuf>,
    force: bool,
) -> Result<()> {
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
            return Err(VbiError::Usage(format!(
                "--out and --shapes are both {}: give two files",
                a.display()
            )));
        }
    }
    let model = BridgeModel::from_case(&case)?;
    let sys = model.assemble()?;
    let (modes, rows) = modes::frequency_table(&sys, &model.mesh, &params)?;
    say!(
        "{}: {} elements, {} DOFs",
        case_name(&case),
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

fn parse_method(method: &str, modes: Option<usize>) -> Result<Method> {
    match method {
        "fe" => {
            if let Some(n) = modes {
                eprintln!("warning: --modes {n} is ignored with --method fe (it sets the assumed modes of --method modal)");
            }
            Ok(Method::Fe)
        }
        "modal" => match modes.unwrap_or(4) {
            0 => Err(VbiError::Usage("--modes must be at least 1".into())),
            modes => Ok(Method::Modal { modes }),
        },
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
    force: bool,
    allow_large: bool,
) -> Result<()> {
    let case = Case::load_or_seed(case.as_deref())?;
    let sc = Scenario::from_case(&case, speed)?;
    for w in &sc.warnings {
        note!("warning: {w}");
    }
    let est = vbi::budget::crossing(&sc, method, true)?;
    check_budget(est, "this crossing", allow_large)?;
    let dir = output::OutputDir::create(&out, force, &case.input_files())?;
    let start = std::time::Instant::now();
    let bar = progress_bar(est.steps);
    let tick = bar.clone();
    let res = vbi::with_hook(move |n| tick.inc(n), || sc.run_with(method));
    bar.finish_and_clear();
    let res = res?;
    let elapsed = start.elapsed();
    let speed_kmh = sc.params.speed * 3.6;
    let sys = sc.bridge.assemble()?;
    let statics = vbi::statics::crossing_maxima(
        &sc.bridge.mesh,
        &sys,
        &sc.vehicle().build(sc.params.gravity),
        &sc.params,
    )?;
    output::write_all_atomic(&output::run_files(
        dir.path(),
        speed_kmh,
        &res,
        Some(statics),
    ))?;
    dir.commit()?;
    let mx = vbi::response::maxima(&res);
    say!(
        "{} at {speed_kmh} km/h on {}, {}: {} elements, dt = {} s, {} steps in {:.3} s",
        sc.vehicle().name(),
        case_name(&case),
        method.name(),
        sc.bridge.mesh.element_count(),
        sc.params.dt,
        res.times.len() - 1,
        elapsed.as_secs_f64()
    );
    say!("last axle leaves at t = {:.4} s", res.t_exit);
    let d = mx.deflection;
    let m = mx.moment;
    say!(
        "y_maxmax = {:.6e} m at x = {} m, t = {:.4} s (c.g. at {:.3} m)",
        d.value,
        d.x,
        d.t,
        d.x_cg
    );
    say!(
        "M_maxmax = {:.6e} N m at x = {} m, t = {:.4} s (c.g. at {:.3} m)",
        m.value,
        m.x,
        m.t,
        m.x_cg
    );
    say!(
        "DAF (dynamic / quasi-static maxima): deflection {:.4}, moment {:.4}",
        d.value / statics.0,
        m.value / statics.1
    );
    if let Some(c) = res.contact_loss {
        note!("warning: tyre {} would leave the road (tensile contact force) first at t = {:.4} s, x = {:.3} m", c.axle + 1, c.t, c.x);
    }
    say!("wrote {}", out.display());
    Ok(())
}

// the subcommand's flags, passed through as clap parsed them
#[allow(clippy::too_many_arguments)]
fn cmd_sweep(
    case: Option<PathBuf>,
    params: SweepParams,
    method: Method,
    out: PathBuf,
    history: Option<Vec<f64>>,
    no_plots: bool,
    force: bool,
    allow_large: bool,
) -> Result<()> {
    params.validate()?;
    let case = Case::load_or_seed(case.as_deref())?;
    let sc = Scenario::from_case(&case, None)?;
    for w in &sc.warnings {
        note!("warning: {w}");
    }
    let speeds = params.speeds();
    let threads = rayon::current_num_threads();
    let est = vbi::budget::sweep(&sc, method, &speeds, threads, !no_plots)?;
    check_budget(est, "this sweep", allow_large)?;
    let dir = output::OutputDir::create(&out, force, &case.input_files())?;
    let start = std::time::Instant::now();
    let n = speeds.len() as u64;
    let bar = if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(n)
    } else {
        indicatif::ProgressBar::hidden()
    };
    let res = vbi::sweep(&sc, method, &params, &|| bar.inc(1))?;
    bar.finish_and_clear();
    output::write_all_atomic(&output::sweep_files(dir.path(), &method.name(), &res))?;
    let speeds = vbi::figures::figure_speeds(&res, history.as_deref());
    let figures = if no_plots {
        vec![]
    } else {
        let figs = vbi::figures::sweep_figures(&sc, method, &res, &speeds)?;
        output::write_all_atomic(&vbi::figures::data_files(
            &dir.path().join("figures"),
            &figs,
        ))?;
        use rayon::prelude::*;
        figs.par_iter()
            .map(|f| f.draw(dir.path()))
            .collect::<Result<Vec<_>>>()?
    };
    dir.commit()?;
    let (d, m) = (res.deflection, res.moment);
    let end_note = |c: &vbi::Critical| {
        c.at_range_end.map_or(String::new(), |e| {
            format!(" (at the {} end of the range)", e.name())
        })
    };
    say!(
        "{} over {}..{} km/h (step {}), {}: {} runs in {:.2} s",
        sc.vehicle().name(),
        params.from_kmh,
        params.to_kmh,
        params.step_kmh,
        method.name(),
        res.runs,
        start.elapsed().as_secs_f64()
    );
    say!(
        "critical speed for deflection: {:.1} km/h{}  y_maxmax = {:.6e} m at x = {} m, t = {:.4} s, c.g. at {:.3} m",
        d.speed_kmh, end_note(&d), d.at.deflection.value, d.at.deflection.x, d.at.deflection.t, d.at.deflection.x_cg
    );
    say!(
        "critical speed for moment:     {:.1} km/h{}  M_maxmax = {:.6e} N m at x = {} m, t = {:.4} s, c.g. at {:.3} m",
        m.speed_kmh, end_note(&m), m.at.moment.value, m.at.moment.x, m.at.moment.t, m.at.moment.x_cg
    );
    for (what, c) in [("deflection", &d), ("moment", &m)] {
        if let Some(e) = c.at_range_end {
            let flag = match e {
                vbi::RangeEnd::Lower => "--from",
                vbi::RangeEnd::Upper => "--to",
            };
            eprintln!(
                "warning: the largest {what} is at the {} end of the range ({:.1} km/h): it bounds the critical speed rather than locating it; widen the range ({flag})",
                e.name(),
                c.speed_kmh
            );
        }
    }
    if !no_plots {
        let list = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        println!(
            "figures: histories at {} km/h, waterfalls at {} km/h (deflection), {} km/h (moment) and {} km/h",
            list(&speeds.history),
            speeds.critical_deflection,
            speeds.critical_moment,
            speeds.non_critical
        );
    }
    // speeds where a tyre would lift off, as ranges of neighbouring grid speeds
    let mut ranges: Vec<(f64, f64)> = Vec::new();
    let mut count = 0;
    for (k, p) in res.points.iter().enumerate() {
        if p.contact_loss.is_none() {
            continue;
        }
        count += 1;
        match ranges.last_mut() {
            Some(r) if k > 0 && res.points[k - 1].speed_kmh == r.1 => r.1 = p.speed_kmh,
            _ => ranges.push((p.speed_kmh, p.speed_kmh)),
        }
    }
    if count > 0 {
        let list: Vec<String> = ranges
            .iter()
            .map(|&(a, b)| {
                if a == b {
                    format!("{a}")
                } else {
                    format!("{a}-{b}")
                }
            })
            .collect();
        note!(
            "warning: a tyre would leave the road (tensile contact force) at {count} of {} speeds ({} km/h); the model keeps it in contact, so those maxima are suspect (tyre_lift_off_t_s in sweep.csv)",
            res.points.len(),
            list.join(", ")
        );
    }
    say!("wrote {} ({} figures)", out.display(), figures.len());
    Ok(())
}

fn cmd_validate(
    suite: Option<PathBuf>,
    out: PathBuf,
    force: bool,
    allow_large: bool,
) -> Result<()> {
    use vbi::validation;
    let cases = validation::suite(suite.as_deref())?;
    let inputs: Vec<PathBuf> = cases
        .iter()
        .filter_map(|c| match &c.source {
            vbi::CaseSource::File(p) => Some(p.clone()),
            _ => None,
        })
        .collect();
    output::check_output_file(&out, force, &inputs)?;
    let start = std::time::Instant::now();
    // a case that cannot be read or run becomes an error row; the others still run
    let results = validation::run_suite(&cases, allow_large);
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
            say!("{:<22} ERROR: {}", r.case, vbi::diagnostics::printable(f));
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
    output::write_atomic(&out, |w| w.write_all(validation::report(&rows).as_bytes()))?;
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

// the subcommand's flags, passed through as clap parsed them
#[allow(clippy::too_many_arguments)]
fn cmd_converge(
    case: Option<PathBuf>,
    elements: Vec<usize>,
    speed: Option<f64>,
    dts: Vec<f64>,
    dt_given: bool,
    out: PathBuf,
    force: bool,
    allow_large: bool,
) -> Result<()> {
    use vbi::convergence as cv;
    if elements.len() < 2 || elements.contains(&0) || elements.windows(2).any(|w| w[1] != 2 * w[0])
    {
        return Err(VbiError::Usage(format!("--elements {elements:?}: expected at least two meshes, each with twice the elements of the last")));
    }
    if !dts.is_empty()
        && (dts.len() < 2
            || dts
                .iter()
                .any(|&d| !(d.is_finite() && d > 0.0) || d.is_nan())
            || dts
                .windows(2)
                .any(|w| (w[1] * 2.0 - w[0]).abs() > 1e-12 * w[0]))
    {
        return Err(VbiError::Usage(format!(
            "--dt {dts:?}: expected at least two positive steps, each half the last (s)"
        )));
    }
    let case = Case::load_or_seed(case.as_deref())?;
    let dts = if case.vehicle_model.is_none() && !dt_given {
        say!("the case has no vehicle: no time-step study (give --dt and a [vehicle] for one)");
        vec![]
    } else {
        dts
    };
    // the element cap of the case file holds for the refined meshes too
    let spans = case.bridge.spans.as_ref().map_or(1, Vec::len);
    let finest = elements.iter().copied().max().unwrap_or(0);
    if finest.saturating_mul(spans) > vbi::MAX_ELEMENTS {
        return Err(VbiError::Usage(format!(
            "--elements {finest} on {spans} span(s): more than {} elements in all",
            vbi::MAX_ELEMENTS
        )));
    }
    let est = if case.vehicle_model.is_some() {
        let sc = Scenario::from_case(&case, speed)?;
        let base = case.bridge.elements_per_span.unwrap_or(1).max(1) as usize;
        let mut est = vbi::budget::Estimate::default();
        for &n in &elements {
            est = est.then(vbi::budget::refined_crossing(&sc, n, spans, sc.params.dt)?);
        }
        for &dt in &dts {
            est = est.then(vbi::budget::refined_crossing(&sc, base, spans, dt)?);
        }
        est
    } else {
        vbi::budget::Estimate {
            memory: 2000.0 * (finest * spans) as f64,
            ..Default::default()
        }
    };
    check_budget(est, "this convergence study", allow_large)?;
    let dir = output::OutputDir::create(&out, force, &case.input_files())?;
    let bar = progress_bar(est.steps);
    let tick = bar.clone();
    let studies = vbi::with_hook(
        move |n| tick.inc(n),
        || -> Result<_> {
            let rows = cv::mesh_study(&case, &elements, speed)?;
            let d = if dts.is_empty() {
                vec![]
            } else {
                cv::dt_study(&case, &dts, speed)?
            };
            Ok((rows, d))
        },
    );
    bar.finish_and_clear();
    let (rows, dt_rows) = studies?;
    let col = |f: &dyn Fn(&cv::MeshRow) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    let quantities: Vec<(String, Vec<f64>, Option<Vec<f64>>)> = vec![
        (
            "frequency_1_hz".into(),
            col(&|r| r.frequency_hz[0]),
            rows[0].closed_form_hz[0].map(|_| col(&|r| r.closed_form_hz[0].unwrap_or(f64::NAN))),
        ),
        (
            "frequency_2_hz".into(),
            col(&|r| r.frequency_hz[1]),
            rows[0].closed_form_hz[1].map(|_| col(&|r| r.closed_form_hz[1].unwrap_or(f64::NAN))),
        ),
        (
            "frequency_3_hz".into(),
            col(&|r| r.frequency_hz[2]),
            rows[0].closed_form_hz[2].map(|_| col(&|r| r.closed_form_hz[2].unwrap_or(f64::NAN))),
        ),
        ("y_maxmax_m".into(), col(&|r| r.y_maxmax), None),
        ("m_maxmax_n_m".into(), col(&|r| r.m_maxmax), None),
    ];
    let mut header = vec!["elements_per_span".to_string(), "dofs".to_string()];
    let mut table: Vec<Vec<String>> = rows
        .iter()
        .map(|r| vec![r.elements_per_span.to_string(), r.dofs.to_string()])
        .collect();
    let mut curves: Vec<(String, Vec<f64>, Vec<f64>)> = Vec::new();
    let n_last = rows.len() - 1;
    for (name, v, exact) in &quantities {
        if v.iter().all(|x| x.is_nan()) {
            continue;
        }
        let stem = name.rsplit_once('_').map_or(name.as_str(), |(a, _)| a);
        let (err, what): (Vec<f64>, &str) = match exact {
            Some(e) => (
                v.iter().zip(e).map(|(a, b)| (a - b).abs() / b).collect(),
                "closed form",
            ),
            None => (
                v.iter()
                    .map(|a| (a - v[n_last]).abs() / v[n_last].abs())
                    .collect(),
                "finest mesh",
            ),
        };
        let orders = cv::observed_orders(v, 2.0);
        header.push(name.clone());
        header.push(format!("{stem}_relative_error"));
        header.push(format!("{stem}_observed_order"));
        for (i, row) in table.iter_mut().enumerate() {
            row.push(format!("{:.12e}", v[i]));
            row.push(format!("{:.6e}", err[i]));
            row.push(orders[i].map_or(String::new(), |p| format!("{p:.3}")));
        }
        say!("{name} (error against the {what}; order from three successive meshes)");
        say!(
            "  {:>10} {:>20} {:>14} {:>8}",
            "elements",
            "value",
            "rel. error",
            "order"
        );
        for i in 0..rows.len() {
            say!(
                "  {:>10} {:>20.12e} {:>14.3e} {:>8}",
                rows[i].elements_per_span,
                v[i],
                err[i],
                orders[i].map_or("-".into(), |p| format!("{p:.2}"))
            );
        }
        let pts: Vec<(f64, f64)> = rows
            .iter()
            .zip(&err)
            .filter(|(_, e)| **e > 0.0)
            .map(|(r, e)| ((r.elements_per_span as f64).log10(), e.log10()))
            .collect();
        curves.push((
            stem.to_string(),
            pts.iter().map(|p| p.0).collect(),
            pts.iter().map(|p| p.1).collect(),
        ));
    }
    let mut files = vec![(
        dir.path().join("mesh.csv"),
        output::csv_bytes(&header, table.into_iter()),
    )];
    let mut dt_curves: Vec<(String, Vec<f64>, Vec<f64>)> = Vec::new();
    if !dt_rows.is_empty() {
        let d = dt_rows;
        let y: Vec<f64> = d.iter().map(|r| r.y_maxmax).collect();
        let hist: Vec<Vec<f64>> = d.iter().map(|r| r.history.clone()).collect();
        let py = cv::observed_orders(&y, 2.0);
        let ph = cv::observed_orders_histories(&hist, 2.0);
        let last = d.len() - 1;
        let diff = |a: &[f64], b: &[f64]| {
            let n: f64 = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum();
            (n / b.iter().map(|y| y * y).sum::<f64>()).sqrt()
        };
        let probe = format!(
            "deflection history at x = {} m (the first probe)",
            d[0].probe
        );
        say!("time step ({probe}, on the coarsest grid; errors against the finest step)");
        say!(
            "  {:>10} {:>20} {:>8} {:>14} {:>8}",
            "dt_s",
            "y_maxmax_m",
            "order",
            "history err",
            "order"
        );
        let mut t = Vec::new();
        for i in 0..d.len() {
            let e = diff(&hist[i], &hist[last]);
            say!(
                "  {:>10} {:>20.12e} {:>8} {:>14.3e} {:>8}",
                d[i].dt,
                y[i],
                py[i].map_or("-".into(), |p| format!("{p:.2}")),
                e,
                ph[i].map_or("-".into(), |p| format!("{p:.2}"))
            );
            t.push(vec![
                format!("{}", d[i].dt),
                format!("{:.12e}", y[i]),
                py[i].map_or(String::new(), |p| format!("{p:.3}")),
                format!("{e:.6e}"),
                ph[i].map_or(String::new(), |p| format!("{p:.3}")),
            ]);
            if i < last && e > 0.0 {
                dt_curves.push(("history".into(), vec![d[i].dt.log10()], vec![e.log10()]));
            }
        }
        let header = [
            "dt_s",
            "y_maxmax_m",
            "y_maxmax_observed_order",
            "history_relative_error",
            "history_observed_order",
        ]
        .map(String::from);
        files.push((
            dir.path().join("dt.csv"),
            output::csv_bytes(&header, t.into_iter()),
        ));
        let xs: Vec<f64> = dt_curves.iter().map(|c| c.1[0]).collect();
        let ys: Vec<f64> = dt_curves.iter().map(|c| c.2[0]).collect();
        dt_curves = vec![(probe, xs, ys)];
    }
    output::write_all_atomic(&files)?;
    let plot =
        |name: &str, title: &str, xl: &str, data: &[(String, Vec<f64>, Vec<f64>)]| -> Result<()> {
            let p = vbi::plot::LinePlot {
                title,
                x_label: xl,
                y_label: "log10 relative error",
                series: data
                    .iter()
                    .map(|(l, x, y)| vbi::plot::Series { label: l, x, y })
                    .collect(),
                y_range: None,
            };
            p.write(&dir.path().join(name))
                .map_err(|e| e.into_error(&format!("plot {name}")))
        };
    if !curves.is_empty() {
        plot(
            "mesh_convergence",
            "Mesh convergence",
            "log10 elements per span",
            &curves,
        )?;
    }
    if !dt_curves.is_empty() && !dt_curves[0].1.is_empty() {
        plot(
            "dt_convergence",
            "Time-step convergence (Newmark average acceleration)",
            "log10 dt (s)",
            &dt_curves,
        )?;
    }
    dir.commit()?;
    say!("wrote {}", out.display());
    Ok(())
}

/// `vbi comfort`: read one column of a CSV history, weight it, print the ISO 2631-1 measures.
fn cmd_comfort(
    file: &std::path::Path,
    column: &str,
    time_column: &str,
    weighting: &str,
    from: Option<f64>,
    to: Option<f64>,
    json: bool,
) -> Result<()> {
    use vbi::{comfort, ComfortParams};
    let weighting: vbi::Weighting = weighting.parse()?;
    let h = comfort::read_history(file, column, time_column)?;
    if let Some(r) = &h.resampled {
        eprintln!(
            "warning: {}: the steps of `{time_column}` are not uniform ({} … {} s); \
             resampled by linear interpolation at the median step {} s ({} → {} samples)",
            file.display(),
            vbi::weighting::round_sig(r.min_step_s),
            vbi::weighting::round_sig(r.max_step_s),
            vbi::weighting::round_sig(r.step_s),
            r.samples_in,
            r.samples_out
        );
    }
    let params = ComfortParams {
        weighting,
        t0_s: h.t0_s,
        from_s: from,
        to_s: to,
        ..Default::default()
    };
    let m = comfort::evaluate(&h.values, h.dt_s, &params)?;
    if json {
        let doc = serde_json::json!({
            "file": file.display().to_string(),
            "column": column,
            "samples": h.values.len(),
            "resampled": h.resampled,
            "comfort": m,
        });
        println!(
            "{}",
            serde_json::to_string_pretty(&doc).expect("JSON of plain data")
        );
        return Ok(());
    }
    let unit = if weighting == vbi::Weighting::We {
        "rad/s"
    } else {
        "m/s"
    };
    println!(
        "{}: `{column}`, weighting {weighting} (ISO 2631-1), {} samples at {} Hz",
        file.display(),
        h.values.len(),
        vbi::weighting::round_sig(m.sample_rate_hz)
    );
    println!(
        "window        {:.6} … {:.6} s ({:.6} s)",
        m.from_s,
        m.to_s,
        m.duration_s()
    );
    println!(
        "a_w           {:.6} {unit}²  (whole record {:.6} {unit}²)",
        m.a_w_m_s2, m.a_w_whole_m_s2
    );
    match m.mtvv_m_s2 {
        Some(v) => println!(
            "MTVV          {v:.6} {unit}²  (largest {} s running r.m.s., linear integration)",
            m.mtvv_tau_s
        ),
        None => println!(
            "MTVV          n/a (window shorter than the {} s running r.m.s.)",
            m.mtvv_tau_s
        ),
    }
    println!("VDV           {:.6} {unit}^1.75", m.vdv_m_s1_75);
    match m.crest_factor {
        Some(c) => println!("crest factor  {c:.3}  (peak {:.6} {unit}²)", m.peak_m_s2),
        None => println!("crest factor  n/a (a_w = 0)"),
    }
    match &m.reaction {
        Some(r) => println!(
            "reaction      {}  (ISO 2631-1 Annex C)",
            r.iter().map(|b| b.label()).collect::<Vec<_>>().join(", ")
        ),
        None => println!("reaction      n/a (Annex C is for translational acceleration)"),
    }
    for n in m.notes() {
        println!("note: {n}");
    }
    Ok(())
}
