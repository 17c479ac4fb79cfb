//! `vbi sweep --train`: HSLM-A trains at every speed, their envelope and resonance speeds,
//! end to end through the binary on a short, coarse span.

mod common;
use common::{scratch, vbi};
use std::path::Path;

/// A 20 m simply supported span, ten elements: EI = 1e10 · 1.536 N m², ρ = 15,000 kg/m, so
/// f1 = π/(2L²) √(EI/ρ) = 3.9738 Hz (a soft span, so that the i = 1 resonances of all ten
/// trains fall inside 40–420 km/h); c = 7540 N s/m² is 1 % damping at f1 (c = 2ζω₁ρ).
const SPAN: &str = r#"
[bridge]
spans = [20.0]
supports = ["pinned", "pinned"]
E = 1.0e10
I = 1.536
mass_per_length = 15000.0
damping_per_length = 7540.0
elements_per_span = 10
[run]
dt = 0.002
"#;

/// The closed-form first frequency of the span above, Hz.
fn f1_closed_form() -> f64 {
    let (l, ei, rho): (f64, f64, f64) = (20.0, 1.0e10 * 1.536, 15000.0);
    std::f64::consts::PI / (2.0 * l * l) * (ei / rho).sqrt()
}

/// EN 1991-2 Table E.1: the coach length D of HSLM-A1 … A10, m.
const COACH_LENGTHS: [f64; 10] = [18.0, 19.0, 20.0, 21.0, 22.0, 23.0, 24.0, 25.0, 26.0, 27.0];

fn write_case(dir: &Path, vehicles: &str) -> String {
    let p = dir.join("case.toml");
    std::fs::write(&p, format!("{SPAN}{vehicles}")).unwrap();
    p.to_string_lossy().into_owned()
}

/// A CSV file as its header and rows of cells.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

fn col(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

fn num(s: &str) -> f64 {
    s.parse().unwrap_or_else(|_| panic!("not a number: {s:?}"))
}

/// The first row with the largest value in column `c`.
fn first_max<'a>(rows: &[&'a Vec<String>], c: usize) -> &'a Vec<String> {
    let mut best = rows[0];
    for r in rows {
        if num(&r[c]) > num(&best[c]) {
            best = r;
        }
    }
    best
}

#[test]
fn every_train_at_every_speed_its_envelope_and_resonances() {
    let dir = scratch("train-sweep", "all");
    let case = write_case(&dir, "");
    let out = dir.join("out");
    let (code, stdout, stderr) = vbi(&[
        "sweep",
        &case,
        "--train",
        "hslm-a",
        "--from",
        "200",
        "--to",
        "220",
        "--step",
        "10",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    // the case gives no vehicle: nothing is replaced, nothing to say about it
    assert!(!stderr.contains("replaces"), "{stderr}");

    // sweep.csv: one row per train and speed, trains in order, speeds ascending
    let (h, rows) = read_csv(&out.join("sweep.csv"));
    assert_eq!(rows.len(), 10 * 3);
    let (train, speed) = (col(&h, "train"), col(&h, "speed_kmh"));
    let (acc, defl, mom) = (
        col(&h, "max_abs_acceleration_m_s2"),
        col(&h, "y_maxmax_m"),
        col(&h, "m_maxmax_n_m"),
    );
    let (daf, _) = (col(&h, "daf_deflection"), col(&h, "daf_moment"));
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r[train], format!("hslm-a{}", k / 3 + 1));
        assert_eq!(num(&r[speed]), [200.0, 210.0, 220.0][k % 3]);
        assert!(num(&r[acc]) > 0.0 && num(&r[defl]) > 0.0 && num(&r[daf]) > 0.5);
    }

    // envelope.csv: per speed, the largest value over the trains and the train giving it
    let (eh, env) = read_csv(&out.join("envelope.csv"));
    assert_eq!(env.len(), 3);
    for (j, e) in env.iter().enumerate() {
        let at: Vec<&Vec<String>> = rows.iter().skip(j).step_by(3).collect();
        assert!(at.iter().all(|r| r[speed] == e[col(&eh, "speed_kmh")]));
        for (c, ec, tc) in [
            (acc, "max_abs_acceleration_m_s2", "train_acceleration"),
            (defl, "y_maxmax_m", "train_deflection"),
            (mom, "m_maxmax_n_m", "train_moment"),
        ] {
            // the first train wins a tie (A9 and A10 share P = 210 kN and their front)
            let best = first_max(&at, c);
            assert_eq!(e[col(&eh, ec)], best[c], "{ec} at {}", e[0]);
            assert_eq!(e[col(&eh, tc)], best[train], "{tc} at {}", e[0]);
        }
    }

    // summary.json: the governing train and speed over every row
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let all: Vec<&Vec<String>> = rows.iter().collect();
    let top = |c: usize| first_max(&all, c);
    let a = top(acc);
    assert_eq!(s["governing_train_acceleration"], a[train].as_str());
    assert_eq!(
        s["governing_speed_acceleration_kmh"].as_f64(),
        Some(num(&a[speed]))
    );
    let rel = (s["max_abs_acceleration_m_s2"].as_f64().unwrap() - num(&a[acc])) / num(&a[acc]);
    assert!(rel.abs() < 1e-9, "{rel}");
    let d = top(defl);
    assert_eq!(s["governing_train_deflection"], d[train].as_str());
    assert_eq!(
        s["governing_speed_deflection_kmh"].as_f64(),
        Some(num(&d[speed]))
    );
    assert_eq!(s["complete"], true);
    // which cut-off the acceleration went through, named as vbi simulate names it
    let filter = s["acceleration_filter"].as_str().unwrap();
    assert!(
        ["none", "modal truncation", "zero-phase low-pass"].contains(&filter),
        "{filter}"
    );
    assert_eq!(filter == "none", s["acceleration_cutoff_hz"].is_null());
    // the speeds whose envelope acceleration is above EN 1990's 3.5 and 5 m/s² limits
    let above = |limit: f64| -> Vec<f64> {
        env.iter()
            .filter(|e| num(&e[col(&eh, "max_abs_acceleration_m_s2")]) > limit)
            .map(|e| num(&e[0]))
            .collect()
    };
    for (key, limit) in [("ballasted", 3.5), ("direct_fastening", 5.0)] {
        let listed: Vec<f64> = s["speeds_above_limit"][key]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert_eq!(listed, above(limit), "{key}");
    }
    // the EN check (ballasted by default, over the whole sweep without --line-speed): the
    // same speeds, the first of them, the verdict; no line speed, no Figure 6.9 answer
    let c = &s["checks"]["deck_acceleration"];
    let exceeding: Vec<f64> = c["exceeding_speeds_kmh"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(exceeding, above(3.5));
    assert_eq!(
        c["first_exceedance_kmh"].as_f64(),
        exceeding.first().copied()
    );
    assert_eq!(
        c["verdict"],
        if exceeding.is_empty() { "pass" } else { "fail" }
    );
    assert_eq!(c["limit_m_s2"], 3.5);
    assert!(s["checks"]["dynamic_analysis"].is_null());
    // the governing DAFs over every row of sweep.csv
    for q in ["daf_deflection", "daf_moment"] {
        let best = top(col(&h, q));
        let g = &s["governing_daf"][q];
        let rel = g["value"].as_f64().unwrap() / num(&best[col(&h, q)]) - 1.0;
        assert!(rel.abs() < 1e-9, "{q}: {rel}");
        assert_eq!(g["train"], best[train].as_str(), "{q}");
    }

    // resonances.csv against the hand formula v = f1 D / i with the closed-form f1
    let (rh, res) = read_csv(&out.join("resonances.csv"));
    assert_eq!(res.len(), 30);
    let f1 = f1_closed_form();
    for (k, r) in res.iter().enumerate() {
        let (t, i) = (k / 3, k % 3 + 1);
        assert_eq!(r[col(&rh, "train")], format!("hslm-a{}", t + 1));
        assert_eq!(r[col(&rh, "i")], i.to_string());
        assert_eq!(num(&r[col(&rh, "coach_length_m")]), COACH_LENGTHS[t]);
        // ten Hermite elements give f1 to about 1e-5 (the FE modes, not the closed form)
        let f = num(&r[col(&rh, "f1_hz")]);
        assert!(((f - f1) / f1).abs() < 1e-4, "f1 {f} vs {f1}");
        let v = num(&r[col(&rh, "speed_m_s")]);
        let hand = f1 * COACH_LENGTHS[t] / i as f64;
        assert!(((v - hand) / hand).abs() < 1e-4, "{v} vs {hand}");
        let kmh = num(&r[col(&rh, "speed_kmh")]);
        assert!((kmh - 3.6 * v).abs() < 1e-6, "{kmh} vs {v} m/s");
        let inside = (200.0..=220.0).contains(&kmh);
        assert_eq!(r[col(&rh, "in_range")], inside.to_string(), "{kmh}");
    }
    // A5 (D = 22 m), i = 1: 3.9738 · 22 · 3.6 = 314.7 km/h is outside 200–220 km/h
    assert!(res.iter().any(|r| r[col(&rh, "in_range")] == "false"));

    // the figure, PNG and SVG, with the track's limit labelled (the figures' own test:
    // train_figures_fit_the_data_mark_the_speeds_and_vbi_plot_redraws_them)
    let svg = std::fs::read_to_string(out.join("train_acceleration_vs_speed.svg")).unwrap();
    assert!(svg.contains("limit 3.5 m/s², ballasted track"));
    assert!(svg.contains("hslm-a10") && svg.contains("envelope"));
    assert!(out.join("train_acceleration_vs_speed.png").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_acceleration_peaks_at_the_resonance_speed_f1_d() {
    // HSLM-A2 (D = 19 m, d = 3.5 m): its coaches excite the first mode at v = f1 D (EN
    // 1991-2 eq. 6.9, i = 1) = 3.9738 Hz · 19 m = 75.50 m/s = 271.81 km/h. (A2 rather than
    // A1: A1's bogie axles, d = 2 m, pass at v/d = 9 f1 = f3 at that speed and add a second
    // peak one step away.)
    let dir = scratch("train-sweep", "resonance");
    let case = write_case(&dir, "");
    let out = dir.join("out");
    let (code, stdout, stderr) = vbi(&[
        "sweep",
        &case,
        "--train",
        "hslm-a2",
        "--from",
        "252",
        "--to",
        "292",
        "--step",
        "2",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    let (h, rows) = read_csv(&out.join("sweep.csv"));
    assert_eq!(rows.len(), 21);
    let curve: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| {
            (
                num(&r[col(&h, "speed_kmh")]),
                num(&r[col(&h, "max_abs_acceleration_m_s2")]),
            )
        })
        .collect();
    let v_res = f1_closed_form() * 19.0 * 3.6;
    let (v_peak, a_peak) = curve
        .iter()
        .copied()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    println!("resonance at {v_res:.3} km/h; grid maximum {a_peak:.4} m/s2 at {v_peak} km/h");
    assert!((v_peak - v_res).abs() <= 2.0, "{v_peak} vs {v_res}");
    // a resonance peak, not the end of a rising curve: both ends of the window are far lower
    let (first, last) = (curve[0].1, curve[curve.len() - 1].1);
    assert!(a_peak > 2.0 * first.max(last), "{curve:?}");
    // resonances.csv marks A2's i = 1 speed as inside the range, i = 2 and 3 outside
    let (rh, res) = read_csv(&out.join("resonances.csv"));
    let inside: Vec<&str> = res
        .iter()
        .map(|r| r[col(&rh, "in_range")].as_str())
        .collect();
    assert_eq!(inside, ["true", "false", "false"]);
    // --no-plots: no figure, no figure data
    assert!(!out.join("figures").exists());
    let drawn: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".png") || n.ends_with(".svg"))
        .collect();
    assert!(drawn.is_empty(), "{drawn:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_bad_train_name_is_refused_with_what_is_accepted() {
    let dir = scratch("train-sweep", "bad");
    let case = write_case(&dir, "");
    let out = dir.join("out");
    for bad in ["hslm-b", "hslm-a11", "hslm-a0", "ice"] {
        let (code, _, stderr) = vbi(&[
            "sweep",
            &case,
            "--train",
            bad,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{bad}: {stderr}");
        assert!(stderr.contains(bad), "{stderr}");
        assert!(
            stderr.contains("hslm-a (all ten") && stderr.contains("hslm-a1 … hslm-a10"),
            "{stderr}"
        );
        assert!(!out.exists());
    }
    // --history-speeds draws the seed's histories, which a train sweep does not
    let (code, _, stderr) = vbi(&[
        "sweep",
        &case,
        "--train",
        "hslm-a1",
        "--history-speeds",
        "200",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("--history-speeds"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_trains_replace_the_case_vehicles_and_enter_as_the_first() {
    // two vehicles: the trains replace both, with a note, and enter when the first would
    let dir = scratch("train-sweep", "replace");
    let case = write_case(
        &dir,
        r#"
[[vehicles]]
model = "moving-force"
loads = [100000.0]
offsets = [0.0]
entry_time = 0.5
[[vehicles]]
model = "half-car"
preset = "seed-half-car"
direction = "right-to-left"
"#,
    );
    let out = dir.join("out");
    let (code, stdout, stderr) = vbi(&[
        "sweep",
        &case,
        "--train",
        "hslm-a1",
        "--from",
        "200",
        "--to",
        "210",
        "--step",
        "10",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    assert!(
        stderr.contains("replaces the case's 2 vehicles (moving-force, half-car)")
            && stderr.contains("entry_time = 0.5 s, left-to-right"),
        "{stderr}"
    );
    let (h, rows) = read_csv(&out.join("sweep.csv"));
    assert_eq!(rows.len(), 2);
    assert!(rows.iter().all(|r| r[col(&h, "train")] == "hslm-a1"));
    // entering 0.5 s late, the peak comes 0.5 s later than the same train entering at t = 0
    let late: Vec<f64> = rows
        .iter()
        .map(|r| num(&r[col(&h, "t_maxmax_s")]))
        .collect();
    let case0 = write_case(&dir, "");
    let out0 = dir.join("out0");
    let (code, _, stderr) = vbi(&[
        "sweep",
        &case0,
        "--train",
        "hslm-a1",
        "--from",
        "200",
        "--to",
        "210",
        "--step",
        "10",
        "--no-plots",
        "--out",
        out0.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let (h0, rows0) = read_csv(&out0.join("sweep.csv"));
    let on_time: Vec<f64> = rows0
        .iter()
        .map(|r| num(&r[col(&h0, "t_maxmax_s")]))
        .collect();
    for (a, b) in late.iter().zip(&on_time) {
        assert!((a - b - 0.5).abs() < 1e-9, "{a} vs {b}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The DAF columns divide by the train's quasi-static maximum, computed once per train at the
/// lowest speed's sampling (`summary.json` `quasi_static`); checked against the static
/// moment by hand: the influence line of a simply supported span, at the same nodes and the
/// same positions of the train.
#[test]
fn daf_divides_by_the_quasi_static_maximum() {
    let dir = scratch("train-sweep", "daf");
    let case = write_case(&dir, "");
    let out = dir.join("out");
    let (code, _, stderr) = vbi(&[
        "sweep",
        &case,
        "--train",
        "hslm-a1",
        "--from",
        "100",
        "--to",
        "110",
        "--step",
        "10",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let q = &s["quasi_static"][0];
    assert_eq!(q["train"], "hslm-a1");
    // the train's front at v t, t = k dt, v = 100 km/h, dt = 0.002 s (the case's)
    let m_hand = max_static_moment(&hslm_a1_axles(), 170e3, 20.0, 100.0 / 3.6 * 0.002);
    let m = q["m_n_m"].as_f64().unwrap();
    println!("quasi-static M: vbi {m:.6e} N m, by hand {m_hand:.6e} N m");
    assert!(((m - m_hand) / m_hand).abs() < 1e-9, "{m} vs {m_hand}");
    let (h, rows) = read_csv(&out.join("sweep.csv"));
    for r in &rows {
        let ratio = num(&r[col(&h, "m_maxmax_n_m")]) / num(&r[col(&h, "daf_moment")]);
        assert!(((ratio - m) / m).abs() < 1e-8, "{ratio} vs {m}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// HSLM-A1's axle positions behind the first, m (EN 1991-2 Figure E.2 with N = 18, D = 18,
/// d = 2), built here from the figure's dimensions, not from vbi.
fn hslm_a1_axles() -> Vec<f64> {
    let (n, big_d, d) = (18usize, 18.0, 2.0);
    let front = [0.0, 3.0, 14.0, 17.0, 20.525, 20.525 + d];
    let length = 2.0 * 18.7625 + (n as f64 + 2.0) * big_d;
    let mut x = front.to_vec();
    for i in 1..=n + 1 {
        let c = 18.7625 + i as f64 * big_d;
        x.extend([c - d / 2.0, c + d / 2.0]);
    }
    x.extend(front.iter().rev().map(|f| length - f));
    x
}

/// The largest static bending moment at the ten-element mesh's nodes (every 2 m) of a simply
/// supported span `l` under equal loads `p` at `axles` (behind the first), the front at
/// k · `ds` until the last axle has left: M(xs) = Σ P x (l − xs)/l (x ≤ xs) + Σ P xs (l − x)/l.
fn max_static_moment(axles: &[f64], p: f64, l: f64, ds: f64) -> f64 {
    let mut best: f64 = 0.0;
    let total = axles.last().unwrap() + l;
    for k in 0..=(total / ds).ceil() as usize {
        let front = k as f64 * ds;
        for node in 1..10 {
            let xs = node as f64 * 2.0;
            let m: f64 = axles
                .iter()
                .map(|a| front - a)
                .filter(|x| *x > 0.0 && *x < l)
                .map(|x| {
                    if x <= xs {
                        p * x * (l - xs) / l
                    } else {
                        p * xs * (l - x) / l
                    }
                })
                .sum();
            best = best.max(m);
        }
    }
    best
}

/// One factorisation serves every train and speed (the other tests of this binary run vbi in
/// a child process, so the process-wide counter sees only this sweep), and each point equals
/// the same train's crossing run on its own.
#[test]
fn a_train_sweep_factorises_once_and_each_point_is_a_run_of_its_own() {
    use vbi::train_sweep::{train_scenario, train_sweep, trains_named, AccelerationPeak};
    let dir = scratch("train-sweep", "once");
    let case = vbi::Case::load(Path::new(&write_case(&dir, ""))).unwrap();
    let trains = trains_named("hslm-a").unwrap();
    let (sc, replaced) = vbi::train_sweep::base_scenario(&case, &trains[0]).unwrap();
    assert!(replaced.is_empty());
    let params = vbi::SweepParams {
        from_kmh: 150.0,
        to_kmh: 250.0,
        step_kmh: 50.0,
        ..Default::default()
    };
    let before = vbi::factorisations();
    let ticks = std::sync::atomic::AtomicUsize::new(0);
    let r = train_sweep(&sc, vbi::Method::Fe, &trains, &params, &|| {
        ticks.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    })
    .unwrap();
    assert_eq!(vbi::factorisations() - before, 1);
    assert_eq!((r.runs, ticks.into_inner()), (30, 30));
    // A7 (the train with 40 axles) at 200 km/h, run alone with its own prepared bridge
    let p = &r.curves[6].points[1];
    let mut own = train_scenario(&sc, &trains[6]);
    own.params.speed = 200.0 / 3.6;
    let run = vbi::run(&own, vbi::Method::Fe).unwrap();
    assert_eq!(vbi::response::maxima(&run), p.maxima);
    assert_eq!(AccelerationPeak::of(&run), p.acceleration);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The whole train sweep is estimated before it starts: at dt = 1e-5 s the ten trains over
/// 40–420 km/h take about 1e9 steps, refused without --allow-large and nothing written.
#[test]
fn a_train_sweep_beyond_the_limits_is_refused_before_it_starts() {
    let dir = scratch("train-sweep", "large");
    let p = dir.join("case.toml");
    std::fs::write(&p, SPAN.replace("dt = 0.002", "dt = 0.00001")).unwrap();
    let out = dir.join("out");
    let (code, _, stderr) = vbi(&[
        "sweep",
        p.to_str().unwrap(),
        "--train",
        "hslm-a",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("this train sweep needs an estimated") && stderr.contains("--allow-large"),
        "{stderr}"
    );
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_line_speed_sets_the_range_and_the_en_checks_and_real_trains_join_the_list() {
    let dir = scratch("train-sweep", "line-speed");
    let case = write_case(&dir, "");
    let out = dir.join("out");
    // a train file without a stated coach length beside a shipped real train
    let file = dir.join("pairs.csv");
    let rows: String = (0..16)
        .map(|i| format!("{},1.5e5\n", i as f64 * 16.5))
        .collect();
    std::fs::write(&file, format!("x_m,load_n\n{rows}")).unwrap();
    let trains = format!("ice2,{}", file.display());
    let (code, stdout, stderr) = vbi(&[
        "sweep",
        &case,
        "--train",
        &trains,
        "--line-speed",
        "160",
        "--track",
        "direct-fastening",
        "--from",
        "150",
        "--step",
        "16",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    let (h, rows) = read_csv(&out.join("sweep.csv"));
    // 150, 166, 182 and 1.2 × 160 = 192 km/h: the grid ends at the checked speed
    let speeds: Vec<f64> = rows.iter().map(|r| num(&r[col(&h, "speed_kmh")])).collect();
    assert_eq!(
        speeds,
        [150.0, 166.0, 182.0, 192.0, 150.0, 166.0, 182.0, 192.0]
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["trains"][0], "ice2");
    assert_eq!(s["trains"][1], "pairs.csv");
    let c = &s["checks"];
    assert_eq!(
        (c["line_speed_kmh"].as_f64(), c["track"].as_str()),
        (Some(160.0), Some("direct-fastening"))
    );
    assert_eq!(c["deck_acceleration"]["limit_m_s2"], 5.0);
    assert_eq!(c["checked_up_to_kmh"], 192.0);
    // Figure 6.9 at 160 km/h: the answer follows Figure 6.10's limits for the span
    let d = &c["dynamic_analysis"];
    let (f0, lo, hi) = (
        d["f0_hz"].as_f64().unwrap(),
        d["f0_lower_hz"].as_f64().unwrap(),
        d["f0_upper_hz"].as_f64().unwrap(),
    );
    let inside = (lo..=hi).contains(&f0);
    assert_eq!(
        d["verdict"],
        if inside { "not required" } else { "required" },
        "{d}"
    );
    // the resonance speeds: ICE 2's stated 26.4 m, the file's repeat distance 16.5 m
    let (rh, res) = read_csv(&out.join("resonances.csv"));
    let d_of = |t: &str| {
        res.iter()
            .find(|r| r[col(&rh, "train")] == t)
            .map(|r| num(&r[col(&rh, "coach_length_m")]))
            .unwrap()
    };
    assert_eq!(d_of("ice2"), 26.4);
    assert!((d_of("pairs.csv") - 16.5).abs() < 1e-9);
    assert!(s["trains_detail"][0]["source"]
        .as_str()
        .unwrap()
        .contains("IAPF"));
    // --to below 1.2 × the line speed is refused
    let (code, _, stderr) = vbi(&[
        "sweep",
        &case,
        "--train",
        "ice2",
        "--line-speed",
        "160",
        "--to",
        "180",
        "--out",
        dir.join("o2").to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("--to 180") && stderr.contains("--line-speed 160"),
        "{stderr}"
    );
}

/// The figures of a train sweep (issue 28 item 6), their data in `figures/`.
const TRAIN_FIGURES: [&str; 7] = [
    "train_acceleration_vs_speed",
    "train_deflection_vs_speed",
    "train_moment_vs_speed",
    "train_daf_vs_speed",
    "train_daf_moment_vs_speed",
    "train_acceleration_history",
    "train_deflection_history",
];

/// A figure's series from its data file `figures/<name>.csv` (`series,x,y` rows).
fn figure_series(out: &Path, name: &str) -> Vec<(String, Vec<(f64, f64)>)> {
    let (_, rows) = read_csv(&out.join("figures").join(format!("{name}.csv")));
    let mut series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for r in rows {
        let p = (num(&r[1]), num(&r[2]));
        match series.last_mut() {
            Some(s) if s.0 == r[0] => s.1.push(p),
            _ => series.push((r[0].clone(), vec![p])),
        }
    }
    series
}

#[test]
fn train_figures_fit_the_data_mark_the_speeds_and_vbi_plot_redraws_them() {
    let dir = scratch("train-sweep", "figures");
    let case = write_case(&dir, "");
    let out = dir.join("out");
    // 1.2 × 250 = 300 km/h; HSLM-A4 (D = 21 m) resonates at f1 D = 3.9738 · 21 · 3.6 = 300.4
    let (code, stdout, stderr) = vbi(&[
        "sweep",
        &case,
        "--train",
        "hslm-a",
        "--from",
        "200",
        "--to",
        "320",
        "--step",
        "10",
        "--line-speed",
        "250",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    assert!(stdout.contains("figures: 7"), "{stdout}");
    let index: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("figures/figures.json")).unwrap())
            .unwrap();
    let names: Vec<&str> = index
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, TRAIN_FIGURES);
    let entry = |name: &str| {
        index
            .as_array()
            .unwrap()
            .iter()
            .find(|f| f["name"] == name)
            .unwrap()
            .clone()
    };
    let svg = |name: &str| std::fs::read_to_string(out.join(format!("{name}.svg"))).unwrap();
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let governing = s["governing_train_acceleration"].as_str().unwrap();

    // against speed: a line per train in the legend, the envelope (bold), the governing
    // train's in-range resonance speeds (resonances.csv) and 1.2 × the line speed
    let (rh, res) = read_csv(&out.join("resonances.csv"));
    let inside: Vec<f64> = res
        .iter()
        .filter(|r| r[col(&rh, "train")] == governing && r[col(&rh, "in_range")] == "true")
        .map(|r| num(&r[col(&rh, "speed_kmh")]))
        .collect();
    assert!(!inside.is_empty(), "{governing}");
    for name in &TRAIN_FIGURES[..5] {
        let text = svg(name);
        for k in 1..=10 {
            // a text element on its own lines, so hslm-a1 does not match hslm-a10
            assert!(
                text.contains(&format!("\nhslm-a{k}\n")),
                "{name}: hslm-a{k}"
            );
        }
        assert!(text.contains("\nenvelope\n"), "{name}");
        assert!(text.contains("1.2 V") && text.contains("1.2 × line speed = 300 km/h"));
        assert!(
            text.contains("i = 1") && text.contains("f1 D/i of"),
            "{name}"
        );
        let series = figure_series(&out, name);
        assert_eq!(series.len(), 11, "{name}");
        assert_eq!(series[10].0, "envelope");
        // the envelope is the largest train at every speed
        for (j, &(v, top)) in series[10].1.iter().enumerate() {
            let max = series[..10]
                .iter()
                .map(|s| s.1[j].1)
                .fold(f64::NEG_INFINITY, f64::max);
            assert!(
                (top - max).abs() <= 1e-9 * max.abs(),
                "{name} at {v}: {top} vs {max}"
            );
        }
    }
    let acc = entry("train_acceleration_vs_speed");
    assert_eq!(acc["bold"], "envelope");
    let markers = acc["markers"].as_array().unwrap();
    let resonance: Vec<f64> = markers
        .iter()
        .filter(|m| m["kind"] == "resonance")
        .map(|m| m["x"].as_f64().unwrap())
        .collect();
    assert_eq!(resonance.len(), inside.len());
    for (a, b) in resonance.iter().zip(&inside) {
        assert!((a - b).abs() < 1e-6, "{a} vs {b}");
    }
    assert!(markers
        .iter()
        .any(|m| m["kind"] == "design" && m["x"].as_f64() == Some(300.0)));

    // the acceleration axis: from 0 to at most 1.3 × max(the data, the limit), and above both
    // (the peak here is about 36 m/s2 against 3.5: the limit still shows)
    let text = svg("train_acceleration_vs_speed");
    assert!(text.contains("limit 3.5 m/s², ballasted track"));
    let peak = s["max_abs_acceleration_m_s2"].as_f64().unwrap();
    let y = acc["y_range"].as_array().unwrap();
    let (lo, hi) = (y[0].as_f64().unwrap(), y[1].as_f64().unwrap());
    println!("acceleration peak {peak:.3} m/s2, axis {lo}..{hi:.3}");
    assert_eq!(lo, 0.0);
    assert!(
        hi >= peak.max(3.5) && hi <= 1.3 * peak.max(3.5),
        "{hi} vs {peak}"
    );
    // the tick labels stop below the axis' top
    let ticks: Vec<f64> = text
        .split("</text>")
        .filter_map(|t| t.rsplit('>').next()?.trim().parse::<f64>().ok())
        .collect();
    assert!(ticks.iter().any(|&t| t > 0.5 * peak));
    let limits = acc["limits"].as_array().unwrap();
    assert_eq!(limits[0][0], 3.5);
    // 5 m/s2 is inside the data, so drawn too
    assert!(limits.iter().any(|l| l[0] == 5.0) && text.contains("5 m/s², direct fastening"));
    // deflection and moment axes from 0, fitted, drawn in mm and kN·m (issue 29 item 5)
    for (name, key, scale, unit) in [
        ("train_deflection_vs_speed", "y_maxmax_m", 1e3, "(mm)"),
        ("train_moment_vs_speed", "m_maxmax_n_m", 1e-3, "(kN·m)"),
    ] {
        let e = entry(name);
        assert_eq!(e["y_scale"].as_f64().unwrap(), scale, "{name}");
        assert!(e["y_label"].as_str().unwrap().ends_with(unit), "{name}");
        let y = e["y_range"].clone();
        let (lo, hi) = (y[0].as_f64().unwrap(), y[1].as_f64().unwrap());
        let top = scale * s[key].as_f64().unwrap();
        assert!(
            lo == 0.0 && hi >= top && hi <= 1.3 * top,
            "{name}: {hi} vs {top}"
        );
    }

    // the histories of the governing runs (here the acceleration is HSLM-A5's at 310 km/h,
    // the deflection HSLM-A4's at 300 km/h: two runs, each in both figures, acceleration's
    // first), probed where the peaks are: each governing run's peak is the sweep's
    let run_of = |what: &str| {
        format!(
            "{} at {} km/h",
            s[format!("governing_train_{what}")].as_str().unwrap(),
            s[format!("governing_speed_{what}_kmh")].as_f64().unwrap()
        )
    };
    let (run_a, run_d) = (run_of("acceleration"), run_of("deflection"));
    assert!(run_a.starts_with(&format!("{governing} at ")));
    let names: Vec<String> = if run_a == run_d {
        vec![run_a.clone()]
    } else {
        vec![run_a.clone(), run_d.clone()]
    };
    for (name, key, governing_run) in [
        (
            "train_acceleration_history",
            "max_abs_acceleration_m_s2",
            &run_a,
        ),
        ("train_deflection_history", "y_maxmax_m", &run_d),
    ] {
        let series = figure_series(&out, name);
        let got: Vec<String> = series.iter().map(|s| s.0.clone()).collect();
        assert_eq!(got, names, "{name}");
        let k = names.iter().position(|n| n == governing_run).unwrap();
        let top = series[k].1.iter().fold(0.0f64, |m, p| m.max(p.1.abs()));
        let want = s[key].as_f64().unwrap();
        println!("{name}: peak {top:.9e}, sweep {want:.9e}");
        assert!(
            ((top - want) / want).abs() < 1e-6,
            "{name}: {top} vs {want}"
        );
    }
    assert!(svg("train_acceleration_history").contains("limit ±3.5 m/s², ballasted track"));

    // vbi plot redraws every figure from figures/, byte for byte
    let before: Vec<String> = TRAIN_FIGURES.iter().map(|n| svg(n)).collect();
    for n in TRAIN_FIGURES {
        for ext in ["png", "svg"] {
            std::fs::remove_file(out.join(format!("{n}.{ext}"))).unwrap();
        }
    }
    let (code, stdout, stderr) = vbi(&["plot", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("redrew 7 figures"), "{stdout}");
    for (n, b) in TRAIN_FIGURES.iter().zip(&before) {
        assert_eq!(&svg(n), b, "{n}");
        assert!(
            std::fs::metadata(out.join(format!("{n}.png")))
                .unwrap()
                .len()
                > 10_000
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The plain sweep of a case whose vehicle is an axle train draws no seed half-car figures
/// (histories at 56/72/88 km/h, the SQC, the locations), the midspan deflection at the
/// critical speed instead, and waterfalls of a legible number of curves over the whole
/// crossing (they drew one per few steps of a train's long crossing, a dark rectangle).
#[test]
fn a_plain_sweep_of_an_axle_train_draws_no_half_car_figures() {
    let dir = scratch("train-sweep", "plain");
    let case = write_case(
        &dir,
        "[vehicle]\nmodel = \"axle-train\"\npreset = \"hslm-a1\"\n",
    );
    let out = dir.join("out");
    let (code, stdout, stderr) = vbi(&[
        "sweep",
        &case,
        "--from",
        "60",
        "--to",
        "90",
        "--step",
        "15",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    assert!(stdout.contains("no seed half-car histories"), "{stdout}");
    let names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".svg"))
        .collect();
    for seed in [
        "fig03", "fig04", "fig09", "fig11", "fig12", "fig13", "fig21",
    ] {
        assert!(
            !names.iter().any(|n| n.starts_with(seed)),
            "{seed}: {names:?}"
        );
    }
    for kept in [
        "midspan_deflection_at_critical_speed",
        "fig14a",
        "fig16_waterfall",
    ] {
        assert!(
            names.iter().any(|n| n.starts_with(kept)),
            "{kept}: {names:?}"
        );
    }
    // about 24 curves over the whole crossing of the 400 m train, not 600
    let fall = std::fs::read_dir(out.join("figures"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.to_string_lossy().contains("fig16_waterfall"))
        .unwrap();
    let (_, rows) = read_csv(&fall);
    assert!((20..=40).contains(&rows.len()), "{} curves", rows.len());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_run_refused_for_its_output_directory_prints_no_estimate() {
    // the ten trains at 191 speeds are "large" (an estimate is printed before the run); an
    // occupied --out is refused first, without it (issue 29, item 7)
    let dir = scratch("train-sweep", "occupied");
    let case = dir.join("case.toml");
    std::fs::write(&case, SPAN.replace("dt = 0.002", "dt = 0.0005")).unwrap();
    let case = case.to_string_lossy().into_owned();
    let out = dir.join("occupied");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let (code, _, stderr) = vbi(&[
        "sweep",
        &case,
        "--train",
        "hslm-a",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("exists and is not empty"), "{stderr}");
    assert!(!stderr.contains("estimated"), "{stderr}");
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
}
