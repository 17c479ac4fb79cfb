//! Damage zones (`[[bridge.damage]]`, issue 30 item 1) against independent numbers: a
//! whole-span factor c scales every frequency by √c, a zone's frequencies against an exact
//! transfer-matrix solution, a static midspan deflection against the unit-load integral
//! ∫ M m / EI dx, the seed's modal method refused, and a study over the factor against
//! single runs.

mod common;
use common::{scratch, vbi};
use vbi::{modes, Case, CaseSource, ModeParams};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// A 30 m simply supported span (EI = 3e10 · 0.5 N m², 5000 kg/m) in `n` elements, with
/// `extra` appended to [bridge] (zones, beam keys).
fn case(n: usize, extra: &str) -> Case {
    let text = format!(
        "[bridge]\nspans = [30.0]\nsupports = [\"pinned\", \"pinned\"]\nE = 3e10\nI = 0.5\nmass_per_length = 5000.0\nelements_per_span = {n}\n{extra}"
    );
    Case::parse(&text, CaseSource::File("damage.toml".into())).unwrap()
}

fn zone(from: f64, to: f64, c: f64) -> String {
    format!("[[bridge.damage]]\nfrom_m = {from}\nto_m = {to}\nstiffness_factor = {c}\n")
}

fn frequencies(case: &Case, count: usize) -> Vec<f64> {
    let model = vbi::bridge_model(case).unwrap();
    let sys = vbi::assemble(&model).unwrap();
    let p = ModeParams {
        count,
        ..Default::default()
    };
    let m = modes::solve(&sys, &model.mesh, &p).unwrap();
    (0..count).map(|k| m.frequency_hz(k)).collect()
}

/// K scales by c, M is unchanged: ω ∝ √c, exactly (to round-off), for Euler–Bernoulli and
/// Timoshenko sections (EI and κGA both scaled, so φ = 12EI/(κGA h²) is unchanged).
#[test]
fn a_whole_span_factor_scales_every_frequency_by_its_root() {
    let c = 0.64;
    for beam in [
        "",
        "beam = \"timoshenko\"\nG = 1.25e10\narea = 2.0\nshear_coefficient = 0.8333\n",
    ] {
        let intact = frequencies(&case(30, beam), 8);
        let damaged = frequencies(&case(30, &format!("{beam}{}", zone(0.0, 30.0, c))), 8);
        for (k, (a, b)) in intact.iter().zip(&damaged).enumerate() {
            let rel = (b / a - c.sqrt()).abs() / c.sqrt();
            assert!(rel < 1e-10, "{beam:?} mode {}: {b} / {a}: {rel:e}", k + 1);
        }
    }
}

/// Exact Euler–Bernoulli frequencies (Hz) of a hinged–hinged beam of uniform segments
/// (EI N m², m kg/m, length m), written here independently of the FE code: on a segment
/// w = A S + B T + C U + D V of βx with the Krylov functions S = (ch + cos)/2,
/// T = (sh + sin)/2, U = (ch − cos)/2, V = (sh − sin)/2, β⁴ = m ω²/EI, so the scaled state
/// [w, w'/β, w''/β², w'''/β³] is carried by the circulant matrix of [S, T, U, V]; the state
/// passed between segments is [w, w', EI w'', EI w''']. With w = M = 0 at both ends, the
/// unknowns at x = 0 are w' and EI w''', and ω is a root of the 2 × 2 minor (rows w and M).
fn transfer_matrix_hz(segments: &[(f64, f64, f64)], count: usize) -> Vec<f64> {
    let det = |omega: f64| -> f64 {
        let mut t = [[0.0f64; 4]; 4];
        (0..4).for_each(|i| t[i][i] = 1.0);
        for &(ei, m, l) in segments {
            let b = (m * omega * omega / ei).sqrt().sqrt();
            let z = b * l;
            let k = [
                0.5 * (z.cosh() + z.cos()),
                0.5 * (z.sinh() + z.sin()),
                0.5 * (z.cosh() - z.cos()),
                0.5 * (z.sinh() - z.sin()),
            ];
            // physical state = D · scaled state, D = diag(1, β, EI β², EI β³)
            let d = [1.0, b, ei * b * b, ei * b * b * b];
            let mut f = [[0.0; 4]; 4];
            for i in 0..4 {
                for j in 0..4 {
                    // row i of the circulant: [S,T,U,V] shifted right by i
                    f[i][j] = d[i] * k[(j + 4 - i) % 4] / d[j];
                }
            }
            let mut n = [[0.0; 4]; 4];
            for i in 0..4 {
                for j in 0..4 {
                    n[i][j] = (0..4).map(|q| f[i][q] * t[q][j]).sum();
                }
            }
            t = n;
        }
        t[0][1] * t[2][3] - t[0][3] * t[2][1]
    };
    // scan ω for sign changes, then bisect each to round-off
    let mut roots = Vec::new();
    let (mut w, dw) = (0.05, 0.02);
    let mut prev = det(w);
    while roots.len() < count {
        let next = det(w + dw);
        if prev.signum() != next.signum() {
            let (mut a, mut b) = (w, w + dw);
            for _ in 0..200 {
                let mid = 0.5 * (a + b);
                if det(mid).signum() == det(a).signum() {
                    a = mid;
                } else {
                    b = mid;
                }
            }
            roots.push(0.5 * (a + b) / (2.0 * std::f64::consts::PI));
        }
        prev = next;
        w += dw;
    }
    roots
}

/// A zone from 0.3 L to 0.4 L at half the stiffness against the exact solution; the zone's
/// ends also off the element grid (0.31 L to 0.43 L: nodes placed there).
#[test]
fn a_zone_matches_the_exact_transfer_matrix_frequencies() {
    let (ei, m) = (3e10 * 0.5, 5000.0);
    // the transfer matrix reproduces the intact closed form f_n = (n²π/2L²) √(EI/m)
    let intact = transfer_matrix_hz(&[(ei, m, 30.0)], 3);
    for (n, f) in intact.iter().enumerate() {
        let exact =
            ((n + 1) as f64).powi(2) * std::f64::consts::PI / (2.0 * 900.0) * (ei / m).sqrt();
        assert!(
            (f / exact - 1.0).abs() < 1e-12,
            "mode {}: {f} {exact}",
            n + 1
        );
    }
    for (a, b) in [(9.0, 12.0), (9.35, 12.95)] {
        let exact = transfer_matrix_hz(&[(ei, m, a), (0.5 * ei, m, b - a), (ei, m, 30.0 - b)], 3);
        let rel = |n: usize| -> Vec<f64> {
            let fe = frequencies(&case(n, &zone(a, b, 0.5)), 3);
            (0..3).map(|k| (fe[k] / exact[k] - 1.0).abs()).collect()
        };
        let (coarse, fine) = (rel(100), rel(200));
        for k in 0..3 {
            // the zone moves each frequency by far more than the comparison's tolerance
            assert!(exact[k] / intact[k] < 0.995, "mode {}", k + 1);
            // Hermite elements converge as h⁴ to the exact value, 16 times closer on 200
            // elements than on 100: 6.9e-10 (mode 2) and 3.4e-9 (mode 3) on 200, the intact
            // span's own FE errors there against its closed form (measured 2026-12-23)
            assert!(fine[k] < 5e-9, "zone {a}..{b} mode {}: {fine:?}", k + 1);
            if coarse[k] > 1e-9 {
                assert!(
                    coarse[k] / fine[k] > 10.0,
                    "zone {a}..{b} mode {}: {coarse:?} {fine:?}",
                    k + 1
                );
            }
        }
    }
}

/// The midspan deflection under a midspan load P with EI/c over [a, b] in the left half,
/// by virtual work: δ = P ∫ m(x)²/EI(x) dx with the unit-load moment m = x/2 there, so
/// δ = P/EI · (L³/48 + (1/c − 1)(b³ − a³)/12). Hermite elements with nodes at the jumps and
/// at the load give the nodal deflection exactly.
#[test]
fn a_static_midspan_deflection_matches_the_unit_load_integral() {
    let (ei, l, p, c): (f64, f64, f64, f64) = (3e10 * 0.5, 30.0, 1e5, 0.4);
    for (a, b) in [(9.0f64, 12.0f64), (9.3, 12.9)] {
        let model = vbi::bridge_model(&case(40, &zone(a, b, c))).unwrap();
        let sys = vbi::assemble(&model).unwrap();
        let mut f = vec![0.0; sys.size()];
        // downward P (the load is upward positive)
        assert!(vbi::statics::add_point_load(
            &model.mesh,
            &sys,
            15.0,
            -p,
            &mut f
        ));
        let u = vbi::statics::solve(&model.mesh, &sys, &f).unwrap();
        let w = vbi::statics::deflection_at(&model.mesh, &sys, &u, 15.0).unwrap();
        let exact = p / ei * (l.powi(3) / 48.0 + (1.0 / c - 1.0) * (b.powi(3) - a.powi(3)) / 12.0);
        assert!(
            (-w / exact - 1.0).abs() < 1e-9,
            "zone {a}..{b}: FE {w} exact {exact}"
        );
        // the zone matters: 1/c − 1 = 1.5 times its share of the integral
        assert!(exact > 1.05 * p * l.powi(3) / (48.0 * ei));
    }
}

/// The seed's sine modes cannot represent a zone: exit 2, naming --method fe; fe-modal runs.
#[test]
fn the_modal_method_refuses_a_zone_and_the_fe_methods_run_it() {
    let example = format!("{ROOT}/examples/damage_zone.toml");
    let dir = scratch("damage", "refusal");
    let (code, _, err) = vbi(&[
        "simulate",
        &example,
        "--method",
        "modal",
        "--out",
        dir.join("m").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--method fe") && err.contains("[[bridge.damage]]"),
        "{err}"
    );
    let (code, _, err) = vbi(&[
        "sweep",
        &example,
        "--from",
        "5",
        "--to",
        "7",
        "--step",
        "1",
        "--method",
        "modal",
        "--out",
        dir.join("s").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--method fe"), "{err}");
    for method in ["fe", "fe-modal"] {
        let (code, _, err) = vbi(&[
            "simulate",
            &example,
            "--method",
            method,
            "--modes",
            "16",
            "--no-plots",
            "--out",
            dir.join(method).to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{method}: {err}");
    }
    // a factor-1 zone changes nothing, so the modal method takes it
    let intact = dir.join("intact_zone.toml");
    let text = std::fs::read_to_string(&example).unwrap();
    std::fs::write(
        &intact,
        text.replace("stiffness_factor = 0.7", "stiffness_factor = 1.0"),
    )
    .unwrap();
    let (code, _, err) = vbi(&[
        "simulate",
        intact.to_str().unwrap(),
        "--method",
        "modal",
        "--no-plots",
        "--out",
        dir.join("mi").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
}

/// The study over the factor (examples/damage_study.toml: 1.0, 0.8, 0.6) gives, task by task,
/// the numbers of a single run of the case with that factor.
#[test]
fn a_study_over_the_factor_matches_single_runs() {
    let dir = scratch("damage", "study");
    let study = format!("{ROOT}/examples/damage_study.toml");
    let out = dir.join("s");
    let (code, _, err) = vbi(&["study", &study, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (cf, cy) = (col("bridge_damage1_stiffness_factor"), col("y_maxmax_m"));
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(rows.len(), 3);
    let text = std::fs::read_to_string(format!("{ROOT}/examples/damage_zone.toml")).unwrap();
    let mut previous = 0.0;
    for (row, factor) in rows.iter().zip(["1.0", "0.8", "0.6"]) {
        assert_eq!(
            row[cf].parse::<f64>().unwrap(),
            factor.parse::<f64>().unwrap()
        );
        let one = dir.join(format!("case_{factor}.toml"));
        std::fs::write(
            &one,
            text.replace(
                "stiffness_factor = 0.7",
                &format!("stiffness_factor = {factor}"),
            ),
        )
        .unwrap();
        let run = dir.join(format!("run_{factor}"));
        let (code, _, err) = vbi(&[
            "simulate",
            one.to_str().unwrap(),
            "--no-plots",
            "--out",
            run.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap())
                .unwrap();
        // the summary echoes the zone
        assert_eq!(summary["damage"][0]["from_m"], 7.5);
        assert_eq!(
            summary["damage"][0]["stiffness_factor"],
            factor.parse::<f64>().unwrap()
        );
        let single = summary["y_maxmax_m"].as_f64().unwrap();
        let in_study: f64 = row[cy].parse().unwrap();
        // the study's CSV keeps 10 significant digits
        assert!(
            (in_study / single - 1.0).abs() < 1e-9,
            "factor {factor}: study {in_study} single {single}"
        );
        // a softer zone deflects the span more
        assert!(in_study > previous);
        previous = in_study;
    }
}
