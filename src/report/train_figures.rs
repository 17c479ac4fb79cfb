//! The figures of `vbi sweep --train`, as data (`figures::Figure`, kept in `figures/` so that
//! `vbi plot` redraws them): peak deck acceleration, deflection, moment and both DAFs against
//! speed (one thin line per train, the envelope over the trains in bold black, the governing
//! train's in-range resonance speeds and 1.2 × the line speed marked, the acceleration limits
//! labelled in the legend), and the deflection and acceleration against time of the governing
//! runs (`studies::train_figure_runs`).

use crate::error::Result;
use crate::report::figures::Figure;
use crate::report::plot_limits::{Marker, MarkerKind};
use crate::results::schema::Q;
use crate::studies::en1991_checks::{
    Checks, LIMIT_BALLASTED, LIMIT_DIRECT_FASTENING, SPEED_FACTOR,
};
use crate::studies::train_figure_runs::GoverningRuns;
use crate::studies::train_sweep::{TrainPoint, TrainSweepResult};

/// The figures' names (`<name>.png`, `.svg`, `figures/<name>.csv`).
pub const ACCELERATION: &str = "train_acceleration_vs_speed";
pub const DEFLECTION: &str = "train_deflection_vs_speed";
pub const MOMENT: &str = "train_moment_vs_speed";
pub const DAF_DEFLECTION: &str = "train_daf_vs_speed";
pub const DAF_MOMENT: &str = "train_daf_moment_vs_speed";
pub const ACCELERATION_HISTORY: &str = "train_acceleration_history";
pub const DEFLECTION_HISTORY: &str = "train_deflection_history";
/// The label of the envelope over the trains (drawn bold).
pub const ENVELOPE: &str = "envelope";

/// The top of a fitted axis is this multiple of the largest value shown.
const HEADROOM: f64 = 1.1;
/// A limit above this multiple of the data's peak stays off the axis (its legend entry says
/// so), so that small responses are not squashed under a far limit.
const LIMIT_REACH: f64 = 2.0;

/// The vertical range from 0 for data peaking at `peak`: up to [`HEADROOM`] × the largest of
/// the peak and the `limits` within [`LIMIT_REACH`] × it.
pub fn range_from_zero(peak: f64, limits: &[f64]) -> (f64, f64) {
    let top = HEADROOM * shown_top(peak, limits);
    (
        0.0,
        if top > 0.0 && top.is_finite() {
            top
        } else {
            1.0
        },
    )
}

fn shown_top(peak: f64, limits: &[f64]) -> f64 {
    limits
        .iter()
        .copied()
        .filter(|&l| l <= LIMIT_REACH * peak)
        .fold(peak, f64::max)
}

type Lines = Vec<(String, Vec<f64>, Vec<f64>)>;

/// The largest finite |y| of the series.
fn peak(series: &Lines) -> f64 {
    series
        .iter()
        .flat_map(|s| s.2.iter())
        .filter(|v| v.is_finite())
        .fold(0.0f64, |m, v| m.max(v.abs()))
}

/// One line per train of `value` against speed, and with several trains the envelope.
fn per_train(res: &TrainSweepResult, value: fn(&TrainPoint) -> Option<f64>) -> Lines {
    let mut series: Lines = res
        .curves
        .iter()
        .map(|c| {
            let (x, y) = c
                .points
                .iter()
                .map(|p| (p.speed_kmh, value(p).unwrap_or(f64::NAN)))
                .unzip();
            (c.name().to_string(), x, y)
        })
        .collect();
    if res.curves.len() > 1 {
        let n = res.curves[0].points.len();
        let (x, y) = (0..n)
            .map(|j| {
                let top = res
                    .curves
                    .iter()
                    .filter_map(|c| value(&c.points[j]))
                    .fold(f64::NAN, f64::max);
                (res.curves[0].points[j].speed_kmh, top)
            })
            .unzip();
        series.push((ENVELOPE.to_string(), x, y));
    }
    series
}

/// The in-range resonance speeds of train `train` (tagged "i = 1", …, one legend entry) and
/// 1.2 × the line speed when there is one.
fn markers(res: &TrainSweepResult, checks: &Checks, train: usize) -> Vec<Marker> {
    let inside: Vec<_> = res
        .resonances
        .iter()
        .filter(|r| r.train == train && r.in_range)
        .collect();
    let list: Vec<String> = inside.iter().map(|r| r.i.to_string()).collect();
    let mut out: Vec<Marker> = inside
        .iter()
        .enumerate()
        .map(|(j, r)| Marker {
            x: r.speed_kmh(),
            tag: format!("i = {}", r.i),
            label: if j == 0 {
                format!(
                    "f1 D/i of {} (i = {})",
                    res.curves[train].name(),
                    list.join(", ")
                )
            } else {
                String::new()
            },
            kind: MarkerKind::Resonance,
        })
        .collect();
    if let Some(v) = checks.params.line_speed_kmh {
        let x = SPEED_FACTOR * v;
        out.push(Marker {
            x,
            tag: "1.2 V".into(),
            label: format!("1.2 × line speed = {} km/h", (x * 10.0).round() / 10.0),
            kind: MarkerKind::Design,
        });
    }
    out
}

fn limit_name(l: f64) -> &'static str {
    if l == LIMIT_BALLASTED {
        "ballasted track"
    } else {
        "direct fastening"
    }
}

/// The acceleration limits for data peaking at `peak` and their axis: the track's limit
/// first, always (drawn when within reach, else its legend entry says it is above the axis),
/// the other one when it falls inside the axis.
fn acceleration_limits(peak: f64, checks: &Checks) -> ((f64, f64), Vec<(f64, String)>) {
    let chosen = checks.acceleration.limit_m_s2;
    let y = range_from_zero(peak, &[chosen]);
    // the track's limit first (drawn black), the other after it (grey)
    let mut limits = Vec::new();
    let mut both = [LIMIT_BALLASTED, LIMIT_DIRECT_FASTENING];
    both.sort_by_key(|&l| l != chosen);
    for l in both {
        let name = limit_name(l);
        if l == chosen && l >= y.1 {
            limits.push((l, format!("limit {l} m/s², {name}: above the axis")));
        } else if l == chosen {
            limits.push((l, format!("limit {l} m/s², {name}")));
        } else if l < y.1 {
            limits.push((l, format!("{l} m/s², {name}")));
        }
    }
    (y, limits)
}

/// The train index named `name`, if any.
fn train_named(res: &TrainSweepResult, name: &str) -> Option<usize> {
    res.curves.iter().position(|c| c.name() == name)
}

/// A speed figure of one quantity.
struct Spec {
    name: &'static str,
    title: &'static str,
    y_label: &'static str,
    /// the drawn multiple of the SI value (m → mm, N m → kN·m; `Figure::y_scale`)
    scale: f64,
    value: fn(&TrainPoint) -> Option<f64>,
}

/// m → mm and N m → kN·m on the drawings; the data stay SI.
const MM: f64 = 1e3;
const KN_M: f64 = 1e-3;

const SPECS: [Spec; 5] = [
    Spec {
        name: ACCELERATION,
        title: "Peak deck acceleration against speed",
        y_label: "peak deck acceleration (m/s²)",
        scale: 1.0,
        value: |p| Some(p.acceleration.value),
    },
    Spec {
        name: DEFLECTION,
        title: "Peak deflection against speed",
        y_label: "peak deflection (mm)",
        scale: MM,
        value: |p| Some(p.maxima.deflection.value),
    },
    Spec {
        name: MOMENT,
        title: "Peak bending moment against speed",
        y_label: "peak bending moment (kN·m)",
        scale: KN_M,
        value: |p| Some(p.maxima.moment.value),
    },
    Spec {
        name: DAF_DEFLECTION,
        title: "Dynamic amplification of deflection against speed",
        y_label: "DAF of deflection (dynamic / quasi-static)",
        scale: 1.0,
        value: |p| p.values.get(Q::DafDeflection),
    },
    Spec {
        name: DAF_MOMENT,
        title: "Dynamic amplification of bending moment against speed",
        y_label: "DAF of moment (dynamic / quasi-static)",
        scale: 1.0,
        value: |p| p.values.get(Q::DafMoment),
    },
];

/// The figures against speed, in the order of `figures.json`.
pub fn speed_figures(res: &TrainSweepResult, checks: &Checks) -> Vec<Figure> {
    let daf_train = |q: Q, fallback: usize| {
        checks
            .dafs
            .iter()
            .find(|d| d.quantity == q)
            .and_then(|d| train_named(res, &d.train))
            .unwrap_or(fallback)
    };
    SPECS
        .iter()
        .map(|s| {
            let series = per_train(res, s.value);
            let top = peak(&series);
            let (train, y, limits) = match s.name {
                ACCELERATION => {
                    let (y, limits) = acceleration_limits(top, checks);
                    (res.acceleration.train, Some(y), limits)
                }
                // the range in the drawn unit
                DEFLECTION => (
                    res.deflection.train,
                    Some(range_from_zero(s.scale * top, &[])),
                    vec![],
                ),
                MOMENT => (
                    res.moment.train,
                    Some(range_from_zero(s.scale * top, &[])),
                    vec![],
                ),
                // a DAF's axis is fitted to its values, which lie about 1
                DAF_DEFLECTION => (
                    daf_train(Q::DafDeflection, res.deflection.train),
                    None,
                    vec![],
                ),
                _ => (daf_train(Q::DafMoment, res.moment.train), None, vec![]),
            };
            let mut f = Figure::line(s.name, s.title, "speed (km/h)", s.y_label, series);
            f.y_range = y;
            f.y_scale = s.scale;
            f.limits = limits;
            f.markers = markers(res, checks, train);
            f.bold = (res.curves.len() > 1).then(|| ENVELOPE.to_string());
            f
        })
        .collect()
}

/// The deflection and the acceleration against time of the governing runs, each at the x of
/// its governing peak; the acceleration with the track's limit ± when within reach.
pub fn history_figures(
    res: &TrainSweepResult,
    checks: &Checks,
    runs: &GoverningRuns,
) -> Result<Vec<Figure>> {
    let label = |k: usize| {
        let g = &runs.runs[k];
        format!("{} at {} km/h", res.curves[g.train].name(), g.speed_kmh)
    };
    let times = |k: usize| runs.runs[k].run.timeline.times.clone();
    let deflection: Lines = (0..runs.runs.len())
        .map(|k| (label(k), times(k), runs.deflection(&runs.runs[k]).to_vec()))
        .collect();
    let acceleration: Lines = (0..runs.runs.len())
        .map(|k| Ok((label(k), times(k), runs.acceleration(&runs.runs[k])?)))
        .collect::<Result<_>>()?;
    let mut d = Figure::line(
        DEFLECTION_HISTORY,
        &format!(
            "Deflection at x = {} m at the governing speeds",
            runs.x_deflection
        ),
        "time (s)",
        "deflection (mm), upward positive",
        deflection,
    );
    d.y_scale = MM;
    let top = peak(&acceleration);
    let limit = checks.acceleration.limit_m_s2;
    let reach = HEADROOM * shown_top(top, &[limit]);
    let reach = if reach > 0.0 && reach.is_finite() {
        reach
    } else {
        1.0
    };
    let mut a = Figure::line(
        ACCELERATION_HISTORY,
        &format!(
            "Deck acceleration at x = {} m at the governing speed",
            runs.x_acceleration
        ),
        "time (s)",
        "acceleration (m/s²)",
        acceleration,
    );
    a.y_range = Some((-reach, reach));
    let name = limit_name(limit);
    a.limits = if limit < reach {
        vec![
            (limit, format!("limit ±{limit} m/s², {name}")),
            (-limit, String::new()),
        ]
    } else {
        vec![(limit, format!("limit ±{limit} m/s², {name}: off the axis"))]
    };
    Ok(vec![a, d])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_axis_fits_the_data_and_a_limit_within_reach() {
        // the complaint's case: a peak of 21.6 m/s2 against 3.5 drew to 40
        let (lo, hi) = range_from_zero(21.6, &[3.5]);
        assert_eq!(lo, 0.0);
        assert!((hi - 1.1 * 21.6).abs() < 1e-12 && hi <= 1.3 * 21.6);
        // a limit within twice the peak is on the axis
        let (_, hi) = range_from_zero(2.0, &[3.5]);
        assert!((hi - 1.1 * 3.5).abs() < 1e-12);
        // a far limit is not: the data fill the axis
        let (_, hi) = range_from_zero(0.4, &[3.5]);
        assert!((hi - 0.44).abs() < 1e-12);
        // nothing to show: a unit axis
        assert_eq!(range_from_zero(0.0, &[]), (0.0, 1.0));
    }
}
