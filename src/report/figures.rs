//! The seed paper's figures (Esmailzadeh & Jalili 2003, Figs. 3–19) from vbi's own runs.

use crate::error::{Result, VbiError};
use crate::model::scenario::{Method, Scenario};
use crate::model::vehicle::{QuarterCar, Vehicle};
use crate::report::plot::{LinePlot, Series, Waterfall};
use crate::results::run_result::RunResult;
use crate::studies::sweep::SweepResult;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// The three speeds of the seed's time-history figures, km/h (used when the range covers them).
pub const HISTORY_SPEEDS: [f64; 3] = [56.0, 72.0, 88.0];
/// The seed's non-critical speed for the waterfalls (Figs. 18–19), km/h.
pub const NON_CRITICAL_KMH: f64 = 64.0;
/// Curves per waterfall.
const WATERFALL_CURVES: usize = 24;

/// The speeds the figures of a sweep are drawn at, km/h.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureSpeeds {
    /// time histories (Figs. 3–8, 11–12); the first also for Fig. 13
    pub history: Vec<f64>,
    /// SQC against the half-car (Figs. 9–10)
    pub sqc: f64,
    /// the waterfalls at the critical speeds (Figs. 16–17), to 0.1 km/h
    pub critical_deflection: f64,
    pub critical_moment: f64,
    /// the waterfalls away from them (Figs. 18–19)
    pub non_critical: f64,
}

/// `--history-speeds`: each a finite speed above 0 km/h.
pub fn check_history_speeds(v: &[f64]) -> Result<()> {
    match v.iter().find(|s| !(s.is_finite() && **s > 0.0)) {
        Some(s) => Err(VbiError::Usage(format!(
            "--history-speeds: {s} is not a speed above 0 km/h"
        ))),
        None => Ok(()),
    }
}

fn tenth(v: f64) -> f64 {
    (v * 10.0).round() / 10.0
}

/// The figures' speeds: `history` if given; else the seed's 56, 72 and 88 km/h (and 64 km/h for
/// the non-critical waterfalls) when the range covers them, otherwise the range's quarter points
/// (and, for the non-critical waterfalls, the one farthest from the critical speed).
pub fn figure_speeds(sweep: &SweepResult, history: Option<&[f64]>) -> FigureSpeeds {
    let (from, to) = (sweep.from_kmh(), sweep.to_kmh());
    let inside = |v: f64| (from..=to).contains(&v);
    let crit_d = tenth(sweep.deflection.speed_kmh);
    let crit_m = tenth(sweep.moment.speed_kmh);
    let seed = history.is_none() && HISTORY_SPEEDS.iter().all(|&v| inside(v));
    let history: Vec<f64> = match history {
        Some(h) if !h.is_empty() => h.to_vec(),
        _ if seed => HISTORY_SPEEDS.to_vec(),
        _ => [0.25, 0.5, 0.75]
            .iter()
            .map(|f| tenth(from + f * (to - from)))
            .collect(),
    };
    let non_critical = if seed && inside(NON_CRITICAL_KMH) {
        NON_CRITICAL_KMH
    } else {
        history
            .iter()
            .copied()
            .max_by(|a, b| (a - crit_d).abs().total_cmp(&(b - crit_d).abs()))
            .expect("at least one history speed")
    };
    FigureSpeeds {
        sqc: history[history.len() / 2],
        history,
        critical_deflection: crit_d,
        critical_moment: crit_m,
        non_critical,
    }
}

/// A waterfall's data: x, the times of the curves, and the field at every x per time.
pub type WaterfallData = (Vec<f64>, Vec<f64>, Vec<Vec<f64>>);

fn sweep_lo(all: &[crate::studies::sweep::SweepPoint]) -> f64 {
    all.iter()
        .map(|p| p.speed_kmh)
        .fold(f64::INFINITY, f64::min)
}

fn sweep_hi(all: &[crate::studies::sweep::SweepPoint]) -> f64 {
    all.iter()
        .map(|p| p.speed_kmh)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// A figure's data, kept beside the drawing (`figures/<name>.csv` and `figures/figures.json`)
/// so `vbi plot` can redraw it.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub name: String,
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// line figures: (label, x, y) per series
    pub series: Vec<(String, Vec<f64>, Vec<f64>)>,
    /// waterfalls: x, the times of the curves, and the field at every x per time
    pub waterfall: Option<WaterfallData>,
    /// waterfalls: the field's true peak |f| over the run (the scale bar), and the supports' x
    pub peak: Option<f64>,
    pub supports: Vec<f64>,
    /// a fixed vertical range (locations: the deck), else fitted to the data
    pub y_range: Option<(f64, f64)>,
}

impl Figure {
    fn line(
        name: &str,
        title: &str,
        x_label: &str,
        y_label: &str,
        series: Vec<(String, Vec<f64>, Vec<f64>)>,
    ) -> Figure {
        Figure {
            name: name.into(),
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series,
            waterfall: None,
            peak: None,
            supports: vec![],
            y_range: None,
        }
    }

    /// Draw `<dir>/<name>.png` and `.svg`.
    pub fn draw(&self, dir: &Path) -> Result<PathBuf> {
        let stem = dir.join(&self.name);
        let fail =
            |e: crate::report::plot::PlotError| e.into_error(&format!("figure {}", self.name));
        match &self.waterfall {
            None => {
                let p = LinePlot {
                    title: &self.title,
                    x_label: &self.x_label,
                    y_label: &self.y_label,
                    series: self
                        .series
                        .iter()
                        .map(|(l, x, y)| Series { label: l, x, y })
                        .collect(),
                    y_range: self.y_range,
                };
                p.write(&stem).map_err(fail)?;
            }
            Some((x, times, values)) => {
                let w = Waterfall {
                    title: &self.title,
                    x_label: &self.x_label,
                    t_label: "time (s)",
                    value_label: &self.y_label,
                    x,
                    times,
                    values,
                    amplitude_fraction: 2.0,
                    peak: self.peak,
                    supports: &self.supports,
                };
                w.write(&stem).map_err(fail)?;
            }
        }
        Ok(stem)
    }

    /// The data as CSV: `series,x,y` rows for lines; `t_s` then one column per x for waterfalls.
    fn csv(&self) -> Vec<u8> {
        match &self.waterfall {
            None => crate::report::output::csv_bytes(
                &["series".into(), "x".into(), "y".into()],
                self.series.iter().flat_map(|(l, x, y)| {
                    x.iter()
                        .zip(y)
                        .map(move |(a, b)| vec![l.clone(), format!("{a:.9e}"), format!("{b:.9e}")])
                }),
            ),
            Some((x, times, values)) => {
                let mut header = vec!["t_s".to_string()];
                header.extend(x.iter().map(|v| format!("x_{v}")));
                crate::report::output::csv_bytes(
                    &header,
                    times.iter().zip(values).map(|(t, row)| {
                        std::iter::once(format!("{t:.6}"))
                            .chain(row.iter().map(|v| format!("{v:.9e}")))
                            .collect()
                    }),
                )
            }
        }
    }
}

/// Files holding every figure's data and the index `figures.json`.
pub fn data_files(dir: &Path, figs: &[Figure]) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out: Vec<(PathBuf, Vec<u8>)> = figs
        .iter()
        .map(|f| (dir.join(format!("{}.csv", f.name)), f.csv()))
        .collect();
    let index: Vec<serde_json::Value> = figs
        .iter()
        .map(|f| serde_json::json!({"name": f.name, "title": f.title, "x_label": f.x_label, "y_label": f.y_label, "kind": if f.waterfall.is_some() { "waterfall" } else { "line" }, "peak": f.peak, "supports": f.supports, "y_range": f.y_range.map(|r| [r.0, r.1])}))
        .collect();
    out.push((
        dir.join("figures.json"),
        serde_json::to_vec_pretty(&index).expect("JSON value"),
    ));
    out
}

/// Read the figures written by `data_files` back (for `vbi plot DIR`).
pub fn load(dir: &Path) -> Result<Vec<Figure>> {
    let index_path = dir.join("figures.json");
    let text = std::fs::read_to_string(&index_path).map_err(|e| VbiError::io(&index_path, e))?;
    let bad = |m: String| VbiError::input(&index_path.display().to_string(), "", m);
    let index: Vec<serde_json::Value> =
        serde_json::from_str(&text).map_err(|e| bad(format!("not a figure index: {e}")))?;
    let mut figs = Vec::new();
    for item in index {
        let field = |k: &str| {
            item.get(k)
                .and_then(|v| v.as_str())
                .map(String::from)
                .ok_or_else(|| bad(format!("entry without `{k}`")))
        };
        let name = field("name")?;
        crate::report::output::plain_file_name(&name).map_err(bad)?;
        let path = dir.join(format!("{name}.csv"));
        let pname = path.display().to_string();
        let mut rd = csv::Reader::from_path(&path)
            .map_err(|e| VbiError::input(&pname, "", e.to_string()))?;
        let header: Vec<String> = rd
            .headers()
            .map_err(|e| VbiError::input(&pname, "", e.to_string()))?
            .iter()
            .map(String::from)
            .collect();
        let mut rows: Vec<Vec<String>> = Vec::new();
        for r in rd.records() {
            rows.push(
                r.map_err(|e| VbiError::input(&pname, "", e.to_string()))?
                    .iter()
                    .map(String::from)
                    .collect(),
            );
        }
        let num = |s: &str| {
            s.parse::<f64>()
                .map_err(|_| VbiError::input(&pname, "", format!("`{s}` is not a number")))
        };
        let mut fig = Figure::line(
            &name,
            &field("title")?,
            &field("x_label")?,
            &field("y_label")?,
            vec![],
        );
        // optional keys (absent in figure data written before they existed)
        fig.peak = item.get("peak").and_then(|v| v.as_f64());
        fig.supports = item
            .get("supports")
            .and_then(|v| v.as_array())
            .map_or(vec![], |a| a.iter().filter_map(|v| v.as_f64()).collect());
        fig.y_range = item
            .get("y_range")
            .and_then(|v| v.as_array())
            .and_then(|a| Some((a.first()?.as_f64()?, a.get(1)?.as_f64()?)));
        if field("kind")? == "waterfall" {
            let x = header
                .iter()
                .skip(1)
                .map(|h| num(h.trim_start_matches("x_")))
                .collect::<Result<Vec<_>>>()?;
            let times = rows
                .iter()
                .map(|r| num(&r[0]))
                .collect::<Result<Vec<_>>>()?;
            let values = rows
                .iter()
                .map(|r| r.iter().skip(1).map(|v| num(v)).collect::<Result<Vec<_>>>())
                .collect::<Result<Vec<_>>>()?;
            fig.waterfall = Some((x, times, values));
        } else {
            for r in &rows {
                if r.len() != 3 {
                    return Err(VbiError::input(&pname, "", "expected rows of series,x,y"));
                }
                let (x, y) = (num(&r[1])?, num(&r[2])?);
                match fig.series.last_mut() {
                    Some(s) if s.0 == r[0] => {
                        s.1.push(x);
                        s.2.push(y);
                    }
                    _ => fig.series.push((r[0].clone(), vec![x], vec![y])),
                }
            }
        }
        figs.push(fig);
    }
    Ok(figs)
}

fn run_at(
    sc: &Scenario,
    method: Method,
    kmh: f64,
    vehicle: Option<Vehicle>,
    snapshots: bool,
) -> Result<RunResult> {
    let mut s = sc.clone();
    s.params.speed = kmh / 3.6;
    let mid = 0.5 * (s.bridge.mesh.start() + s.bridge.mesh.end());
    s.params.probes = vec![mid];
    if snapshots {
        // about WATERFALL_CURVES curves over the crossing
        let steps = ((s.bridge.mesh.length() + 3.0) / s.params.speed / s.params.dt) as usize;
        s.params.snapshot_every = (steps / WATERFALL_CURVES).max(1);
    }
    if let Some(v) = vehicle {
        s.vehicles[0].vehicle = v;
    }
    s.run_with(method)
}

/// The seed's figures for a finished sweep at `speeds` (runs the extra crossings they need).
pub fn sweep_figures(
    sc: &Scenario,
    method: Method,
    sweep: &SweepResult,
    speeds: &FigureSpeeds,
) -> Result<Vec<Figure>> {
    let mut out = Vec::new();
    let label = |v: f64| format!("V = {v} km/h");
    let mesh = &sc.bridge.mesh;
    let deck = Some((mesh.start(), mesh.end()));
    let supports: Vec<f64> = mesh
        .supports
        .iter()
        .filter(|(_, s)| s.constrains().iter().any(|c| *c) || s.springs().iter().any(|k| *k > 0.0))
        .map(|&(n, _)| mesh.nodes[n])
        .collect();
    let sqc = match sc.vehicle() {
        Vehicle::HalfCar(h) => Some(Vehicle::QuarterCar(QuarterCar {
            m1: h.mt1 + h.mt2,
            m2: h.ms + h.mp1 + h.mp2,
            k1: h.kt1 + h.kt2,
            k2: h.k1 + h.k2,
            c1: h.ct1 + h.ct2,
            c2: h.c1 + h.c2,
        })),
        _ => None,
    };
    // runs: the history speeds, the SQC, then the waterfalls: the deflection's critical speed,
    // the moment's (when it differs) and a non-critical speed
    let nh = speeds.history.len();
    let (crit_d, crit_m) = (speeds.critical_deflection, speeds.critical_moment);
    let moment_apart = (crit_m - crit_d).abs() > 0.05;
    let mut jobs: Vec<(f64, Option<Vehicle>, bool)> =
        speeds.history.iter().map(|&v| (v, None, false)).collect();
    jobs.push((speeds.sqc, sqc.clone(), false));
    jobs.push((crit_d, None, true));
    if moment_apart {
        jobs.push((crit_m, None, true));
    }
    jobs.push((speeds.non_critical, None, true));
    let runs: Vec<RunResult> = jobs
        .par_iter()
        .map(|(v, veh, snap)| run_at(sc, method, *v, veh.clone(), *snap))
        .collect::<Result<_>>()?;
    let hist = &runs[..nh];
    let sqc_half = speeds
        .history
        .iter()
        .position(|&v| v == speeds.sqc)
        .map(|k| &runs[k]);
    let wf_d = &runs[nh + 1];
    let wf_m = if moment_apart { &runs[nh + 2] } else { wf_d };
    let wf_non = runs.last().expect("the non-critical run");

    // Fig. 3: midspan deflection histories
    let series = |f: &dyn Fn(&RunResult) -> &[f64]| -> Vec<(String, Vec<f64>, Vec<f64>)> {
        hist.iter()
            .zip(&speeds.history)
            .map(|(r, &v)| (label(v), r.times.clone(), f(r).to_vec()))
            .collect()
    };
    let mut plot_series = |name: &str,
                           title: &str,
                           xl: &str,
                           yl: &str,
                           data: Vec<(String, Vec<f64>, Vec<f64>)>,
                           y_range: Option<(f64, f64)>| {
        let mut f = Figure::line(name, title, xl, yl, data);
        f.y_range = y_range;
        out.push(f);
    };
    plot_series(
        "fig03_midspan_deflection",
        "Midspan deflection (seed Fig. 3)",
        "time (s)",
        "deflection (m)",
        series(&|r| &r.probe_deflection[0]),
        None,
    );
    // Figs. 4–8: vehicle DOFs
    let dofs = [
        (
            "body_bounce_m",
            "fig04_body_bounce",
            "Body bounce (seed Fig. 4)",
            "bounce (m)",
        ),
        (
            "driver_bounce_m",
            "fig05_driver_bounce",
            "Driver bounce (seed Fig. 5)",
            "bounce (m)",
        ),
        (
            "passenger_bounce_m",
            "fig06_passenger_bounce",
            "Passenger bounce (seed Fig. 6)",
            "bounce (m)",
        ),
        (
            "front_axle_bounce_m",
            "fig07_front_axle_bounce",
            "Front axle bounce (seed Fig. 7)",
            "bounce (m)",
        ),
        (
            "rear_axle_bounce_m",
            "fig08_rear_axle_bounce",
            "Rear axle bounce (seed Fig. 8)",
            "bounce (m)",
        ),
    ];
    for (dof, name, title, yl) in dofs {
        if let Some(k) = hist[0].vehicle_dof(0, dof) {
            plot_series(
                name,
                title,
                "time (s)",
                yl,
                series(&|r| &r.vehicle[k]),
                None,
            );
        }
    }
    // Figs. 21–22: the seats' vertical accelerations (what ISO 2631-1 weights), seed style
    for (seat, name, title) in [
        (
            "driver",
            "fig21_driver_acceleration",
            "Driver seat vertical acceleration",
        ),
        (
            "passenger",
            "fig22_passenger_acceleration",
            "Passenger seat vertical acceleration",
        ),
    ] {
        if let Some(c) = hist[0].comfort_points.iter().find(|c| c.name == seat) {
            let k = c.dof;
            plot_series(
                name,
                title,
                "time (s)",
                "acceleration (m/s2)",
                series(&|r| &r.vehicle_acceleration[k]),
                None,
            );
        }
    }
    // Figs. 9–10: SQC against the half-car
    if let (Some(_), Some(h)) = (&sqc, sqc_half) {
        let q = &runs[nh];
        let v = speeds.sqc;
        plot_series(
            "fig09_sqc_vs_half_car_deflection",
            &format!("Midspan deflection at {v} km/h: SQC and half-car (seed Fig. 9)"),
            "time (s)",
            "deflection (m)",
            vec![
                ("SQC".into(), q.times.clone(), q.probe_deflection[0].clone()),
                (
                    "half-car".into(),
                    h.times.clone(),
                    h.probe_deflection[0].clone(),
                ),
            ],
            None,
        );
        plot_series(
            "fig10_sqc_vs_half_car_body",
            &format!("Body bounce at {v} km/h: SQC sprung mass and half-car body (seed Fig. 10)"),
            "time (s)",
            "bounce (m)",
            vec![
                ("SQC".into(), q.times.clone(), q.vehicle[1].clone()),
                ("half-car".into(), h.times.clone(), h.vehicle[0].clone()),
            ],
            None,
        );
    }
    // Figs. 11–13: maximum over x at each time, and where
    let over_x = |f: &dyn Fn(&RunResult) -> Vec<f64>| -> Vec<(String, Vec<f64>, Vec<f64>)> {
        hist.iter()
            .zip(&speeds.history)
            .map(|(r, &v)| (label(v), r.times.clone(), f(r)))
            .collect()
    };
    plot_series(
        "fig11a_max_deflection_over_x",
        "Maximum deflection over the bridge at each instant (seed Fig. 11a)",
        "time (s)",
        "max |y| (m)",
        over_x(&|r| r.deflection_max_x.iter().map(|p| p.0).collect()),
        None,
    );
    plot_series(
        "fig11b_max_deflection_location",
        "Location of the maximum deflection (seed Fig. 11b)",
        "time (s)",
        "x (m)",
        over_x(&|r| r.deflection_max_x.iter().map(|p| p.1).collect()),
        deck,
    );
    plot_series(
        "fig12a_max_moment_over_x",
        "Maximum bending moment over the bridge at each instant (seed Fig. 12a)",
        "time (s)",
        "max |M| (N m)",
        over_x(&|r| r.moment_max_x.iter().map(|p| p.0).collect()),
        None,
    );
    plot_series(
        "fig12b_max_moment_location",
        "Location of the maximum bending moment (seed Fig. 12b)",
        "time (s)",
        "x (m)",
        over_x(&|r| r.moment_max_x.iter().map(|p| p.1).collect()),
        deck,
    );
    let (r13, v13) = (&hist[0], speeds.history[0]);
    plot_series(
        &format!("fig13_locations_{v13}kmh"),
        &format!("Locations of the maximum deflection and moment at {v13} km/h (seed Fig. 13)"),
        "time (s)",
        "x (m)",
        vec![
            (
                "deflection".into(),
                r13.times.clone(),
                r13.deflection_max_x.iter().map(|p| p.1).collect(),
            ),
            (
                "bending moment".into(),
                r13.times.clone(),
                r13.moment_max_x.iter().map(|p| p.1).collect(),
            ),
        ],
        deck,
    );
    // Figs. 14–15: maxima against speed (grid and refinement runs) and their locations, with
    // the critical speed marked by a vertical line up to its maximum
    let all = sweep.all_points();
    let v: Vec<f64> = all.iter().map(|p| p.speed_kmh).collect();
    let col = |f: &dyn Fn(&crate::results::response::Maxima) -> f64| {
        all.iter().map(|p| f(&p.maxima)).collect::<Vec<f64>>()
    };
    let mark = |c: &crate::studies::sweep::Critical, lo: f64, hi: f64| {
        let end = if c.at_range_end.is_some() {
            ", at the range end"
        } else {
            ""
        };
        (
            format!("critical speed {:.1} km/h{end}", c.speed_kmh),
            vec![c.speed_kmh, c.speed_kmh],
            vec![lo, hi],
        )
    };
    let low = |y: &[f64]| y.iter().copied().fold(f64::INFINITY, f64::min);
    let (yd, ym) = (col(&|m| m.deflection.value), col(&|m| m.moment.value));
    let (d, m) = (&sweep.deflection, &sweep.moment);
    plot_series(
        "fig14a_y_maxmax_vs_speed",
        "Maximum dynamic deflection against speed (seed Fig. 14a)",
        "speed (km/h)",
        "y_maxmax (m)",
        vec![
            ("y_maxmax".into(), v.clone(), yd.clone()),
            mark(d, low(&yd), d.at.deflection.value),
        ],
        None,
    );
    plot_series(
        "fig14b_deflection_location_vs_speed",
        "Where the maximum deflection occurs (seed Fig. 14b)",
        "speed (km/h)",
        "x (m)",
        vec![
            ("x_maxmax".into(), v.clone(), col(&|m| m.deflection.x)),
            (
                "vehicle c.g. then".into(),
                v.clone(),
                col(&|m| m.deflection.x_cg),
            ),
            mark(d, mesh.start(), mesh.end()),
        ],
        deck,
    );
    plot_series(
        "fig15a_m_maxmax_vs_speed",
        "Maximum bending moment against speed (seed Fig. 15a)",
        "speed (km/h)",
        "M_maxmax (N m)",
        vec![
            ("M_maxmax".into(), v.clone(), ym.clone()),
            mark(m, low(&ym), m.at.moment.value),
        ],
        None,
    );
    plot_series(
        "fig15b_moment_location_vs_speed",
        "Where the maximum bending moment occurs (seed Fig. 15b)",
        "speed (km/h)",
        "x (m)",
        vec![
            ("x of M_maxmax".into(), v.clone(), col(&|m| m.moment.x)),
            ("vehicle c.g. then".into(), v, col(&|m| m.moment.x_cg)),
            mark(m, mesh.start(), mesh.end()),
        ],
        deck,
    );
    // ride comfort against speed: the seats' ISO 2631-1 a_w on the bridge, with the bounds of
    // the comfort bands of Annex C as horizontal lines
    let seats: Vec<(&str, Vec<f64>, Vec<f64>)> = [
        (
            "driver",
            all.iter().map(|p| p.a_w_driver).collect::<Vec<_>>(),
        ),
        ("passenger", all.iter().map(|p| p.a_w_passenger).collect()),
    ]
    .into_iter()
    .filter_map(|(name, a)| {
        let (x, y): (Vec<f64>, Vec<f64>) = all
            .iter()
            .zip(&a)
            .filter_map(|(p, a)| a.map(|a| (p.speed_kmh, a)))
            .unzip();
        (!x.is_empty()).then_some((name, x, y))
    })
    .collect();
    if !seats.is_empty() {
        let (lo, hi) = (sweep_lo(&all), sweep_hi(&all));
        let top = seats
            .iter()
            .flat_map(|s| s.2.iter().copied())
            .fold(0.0f64, f64::max);
        let mut series: Vec<(String, Vec<f64>, Vec<f64>)> = seats
            .into_iter()
            .map(|(n, x, y)| (format!("a_w {n}"), x, y))
            .collect();
        for b in [0.315, 0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5] {
            if b <= 1.5 * top.max(0.315) {
                series.push((format!("band limit {b} m/s2"), vec![lo, hi], vec![b, b]));
            }
        }
        plot_series(
            "fig20_comfort_vs_speed",
            "Seat weighted r.m.s. acceleration on the bridge (ISO 2631-1, Wk)",
            "speed (km/h)",
            "a_w (m/s2)",
            series,
            None,
        );
    }
    // Figs. 16–19: waterfalls of the deflection at its critical speed and of the moment at its
    // own, then both at a non-critical speed; the scale bar is the run's true peak
    let peak = |env: &[f64]| env.iter().copied().fold(0.0f64, f64::max);
    let falls = [
        (wf_d, crit_d, 16, ", critical for y"),
        (wf_m, crit_m, 17, ", critical for M"),
        (wf_non, speeds.non_critical, 18, ""),
        (wf_non, speeds.non_critical, 19, ""),
    ];
    for (r, kmh, fig, which) in falls {
        if r.snapshot_times.is_empty() {
            continue;
        }
        let (what, unit, values, top) = if fig % 2 == 0 {
            let top = peak(&r.max_abs_deflection);
            ("deflection", "y (m)", r.snapshot_deflection.clone(), top)
        } else {
            let top = peak(&r.max_abs_moment);
            ("bending moment", "M (N m)", r.snapshot_moment.clone(), top)
        };
        let sym = if fig % 2 == 0 { "y" } else { "M" };
        let title = format!("Waterfall of {sym} at {kmh} km/h{which} (seed Fig. {fig})");
        let name = format!("fig{fig}_waterfall_{}_{kmh}kmh", what.replace(' ', "_"));
        let mut f = Figure::line(&name, &title, "x (m)", unit, vec![]);
        f.waterfall = Some((r.nodes.clone(), r.snapshot_times.clone(), values));
        f.peak = Some(top);
        f.supports = supports.clone();
        out.push(f);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::results::response::{Maxima, Peak};
    use crate::studies::sweep::{Critical, SweepPoint};

    fn sweep_over(from: f64, to: f64, crit: f64) -> SweepResult {
        let zero = Peak {
            value: 0.0,
            x: 0.0,
            t: 0.0,
            x_cg: 0.0,
        };
        let m = Maxima {
            deflection: zero,
            moment: zero,
            sagging: zero,
            hogging: zero,
        };
        let point = |v: f64| SweepPoint {
            speed_kmh: v,
            maxima: m,
            contact_loss: None,
            refined: false,
            a_w_driver: None,
            a_w_passenger: None,
        };
        let c = Critical {
            speed_kmh: crit,
            at: m,
            at_range_end: None,
        };
        SweepResult {
            points: vec![point(from), point(to)],
            refinements: vec![],
            deflection: c,
            moment: c,
            runs: 2,
        }
    }

    #[test]
    fn history_speeds_come_from_the_range() {
        // the seed's range: the seed's speeds
        let s = figure_speeds(&sweep_over(40.0, 120.0, 92.7), None);
        assert_eq!(s.history, vec![56.0, 72.0, 88.0]);
        assert_eq!((s.sqc, s.non_critical), (72.0, 64.0));
        // a range without them (they drew 56/72/88 and 64 km/h outside it): its quarter points,
        // the non-critical waterfall at the one farthest from the critical speed
        let s = figure_speeds(&sweep_over(100.0, 350.0, 100.0), None);
        assert_eq!(s.history, vec![162.5, 225.0, 287.5]);
        assert_eq!((s.sqc, s.non_critical), (225.0, 287.5));
        assert_eq!(s.critical_deflection, 100.0);
        // given speeds win
        let s = figure_speeds(&sweep_over(40.0, 120.0, 92.7), Some(&[60.0, 100.0]));
        assert_eq!(s.history, vec![60.0, 100.0]);
        assert_eq!((s.sqc, s.non_critical), (100.0, 60.0));
        assert!(check_history_speeds(&[10.0, 0.0]).is_err());
        assert!(check_history_speeds(&[f64::NAN]).is_err());
    }
}
