//! `vbi modes --vehicle-at` (issue 30 item 2): the frequencies of bridge + parked vehicle
//! against a vanishing vehicle (the bridge's and the vehicle's own frequencies), a sprung mass
//! at midspan against the exact sine-series frequency equation and the one-mode two-DOF closed
//! form, and the reduction on the bridge's modes against a direct dense solve of the full
//! coupled FE system.

mod common;
use nalgebra::DMatrix;
use std::f64::consts::PI;
use vbi::parked_modes::{basis, parked_modes, ParkedParams};
use vbi::{Case, CaseSource, Vehicle};

/// A 25 m simply supported span (EI = 27.5e9 · 0.12 N m², 4800 kg/m: f1 = 2.084 Hz) in `n`
/// elements with the `[vehicle]` table `vehicle`.
fn case(n: usize, vehicle: &str) -> Case {
    let text = format!(
        "[bridge]\nspans = [25.0]\nsupports = [\"pinned\", \"pinned\"]\nE = 27.5e9\nI = 0.12\nmass_per_length = 4800.0\nelements_per_span = {n}\n[vehicle]\n{vehicle}"
    );
    Case::parse(&text, CaseSource::File("parked.toml".into())).unwrap()
}

const EI: f64 = 27.5e9 * 0.12;
const RHO: f64 = 4800.0;
const L: f64 = 25.0;

/// Hz at each position, and the bridge energy shares.
fn run(c: &Case, xs: &[f64], count: usize, bridge_modes: usize) -> Vec<Vec<(f64, f64)>> {
    let model = vbi::bridge_model(c).unwrap();
    let sys = vbi::assemble(&model).unwrap();
    let p = ParkedParams {
        count,
        bridge_modes,
        ..Default::default()
    };
    let b = basis(&sys, &model.mesh, &p).unwrap();
    let v: &Vehicle = c.vehicle_model.as_ref().unwrap();
    parked_modes(&model.mesh, &sys, &b, &v.build(9.81), xs, &p)
        .unwrap()
        .into_iter()
        .map(|r| {
            r.modes
                .iter()
                .map(|m| (m.frequency_hz, m.bridge_energy))
                .collect()
        })
        .collect()
}

/// A quarter-car of mass ratio 1e-6 (0.06 kg and 0.06 kg of the span's 120 t, on springs
/// giving it ordinary frequencies): the bridge's own FE frequencies and the quarter-car's on rigid ground,
/// ω² the roots of m1 m2 ω⁴ − (m1 k2 + m2 (k1 + k2)) ω² + k1 k2 = 0 (k1 the tyre under m1,
/// k2 the suspension up to m2), each to 1e-6.
#[test]
fn a_vanishing_vehicle_leaves_the_bridge_and_vehicle_frequencies() {
    let (m1, m2) = (0.06, 0.06);
    // 5 Hz tyre, 1.2 Hz suspension: coupled roots near 1.2 and 5.2 Hz, away from the
    // bridge's 2.08 and 8.34 Hz (a vehicle frequency near a bridge one mixes the two modes
    // by far more than the mass ratio)
    let (k1, k2) = (
        m1 * (2.0 * PI * 5.0f64).powi(2),
        m2 * (2.0 * PI * 1.2f64).powi(2),
    );
    let c = case(
        40,
        &format!("model = \"quarter-car\"\nM1 = {m1}\nM2 = {m2}\nK1 = {k1}\nK2 = {k2}\nC1 = 0.0\nC2 = 0.0\n"),
    );
    let (a, b, cc) = (m1 * m2, -(m1 * k2 + m2 * (k1 + k2)), k1 * k2);
    let disc = (b * b - 4.0 * a * cc).sqrt();
    let car: Vec<f64> = [(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)]
        .iter()
        .map(|w2: &f64| w2.sqrt() / (2.0 * PI))
        .collect();
    let model = vbi::bridge_model(&c).unwrap();
    let sys = vbi::assemble(&model).unwrap();
    let bridge = vbi::modes::solve(
        &sys,
        &model.mesh,
        &vbi::ModeParams {
            count: 6,
            ..Default::default()
        },
    )
    .unwrap();
    let got = run(&c, &[6.0, 12.5], 8, 0);
    for row in &got {
        let mut expected: Vec<f64> = (0..6).map(|k| bridge.frequency_hz(k)).collect();
        expected.extend(&car);
        expected.sort_by(f64::total_cmp);
        for (k, (f, share)) in row.iter().enumerate() {
            assert!(
                (f / expected[k] - 1.0).abs() < 1e-6,
                "mode {}: {f} {}",
                k + 1,
                expected[k]
            );
            // a bridge mode is all bridge, a vehicle mode all vehicle
            let bridge_mode = !car.iter().any(|c| (c / f - 1.0).abs() < 1e-6);
            assert!(
                (share - if bridge_mode { 1.0 } else { 0.0 }).abs() < 1e-4,
                "mode {}: share {share}",
                k + 1
            );
        }
    }
}

/// A sprung mass (m = 3750 kg, 5 % of the span's 120 t; k for 2.5 Hz on rigid ground) at
/// midspan, where only the odd sine modes φₙ = sin(nπx/L) move (φₙ(L/2) = ±1), each with
/// generalised mass M_b = ρL/2 and ωₙ = (nπ/L)²√(EI/ρ). Exactly, the spring in series with
/// the beam's receptance α(ω) = Σ φₙ(L/2)² / (M_b (ωₙ² − ω²)) must have the mass's:
/// α(ω) + 1/k = 1/(m ω²) (α = 0: ω² = k/m). vbi matches its roots to the mesh accuracy. The
/// one-mode two-DOF closed form, the roots of det([[M_b ω₁² + k, −k], [−k, k]] − ω² diag(M_b,
/// m)) = 0, leaves out the other modes: vbi differs from it by what they add in the series.
#[test]
fn a_sprung_mass_at_midspan_matches_the_exact_frequency_equation() {
    let (m, fv) = (3750.0, 2.5);
    let k = m * (2.0 * PI * fv).powi(2);
    let c = case(
        100,
        &format!("model = \"sprung-mass\"\nmass = {m}\nstiffness = {k}\n"),
    );
    let got = run(&c, &[12.5], 3, 0);
    let mb = RHO * L / 2.0;
    let wn = |n: usize| (n as f64 * PI / L).powi(2) * (EI / RHO).sqrt();
    // the exact equation over 20,001 odd modes (the tail beyond falls as n⁻⁴: < 1e-15)
    let g = |w: f64| {
        let alpha: f64 = (0..10_001)
            .map(|j| 1.0 / (mb * (wn(2 * j + 1).powi(2) - w * w)))
            .sum();
        alpha + 1.0 / k - 1.0 / (m * w * w)
    };
    let root = |a: f64, b: f64| {
        let (mut a, mut b) = (a, b);
        assert!(g(a).signum() != g(b).signum());
        for _ in 0..200 {
            let mid = 0.5 * (a + b);
            if g(mid).signum() == g(a).signum() {
                a = mid
            } else {
                b = mid
            }
        }
        0.5 * (a + b) / (2.0 * PI)
    };
    // the two lowest coupled roots: below ω₁, and between ω₁ and ω₃ (g has poles at ωₙ)
    let w1 = wn(1);
    let exact = [
        root(0.5 * w1, w1 * (1.0 - 1e-9)),
        root(w1 * (1.0 + 1e-9), 0.999 * wn(3)),
    ];
    // the one-mode closed form
    let (a, b, cc) = (mb * m, -(mb * k + m * (mb * w1 * w1 + k)), mb * w1 * w1 * k);
    let disc = (b * b - 4.0 * a * cc).sqrt();
    let one =
        [(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)].map(|w2: f64| w2.sqrt() / (2.0 * PI));
    for i in 0..2 {
        let f = got[0][i].0;
        // 100 elements: FE frequencies to ~1e-9 here; the reduction's truncation below 1e-7
        assert!(
            (f / exact[i] - 1.0).abs() < 1e-7,
            "mode {}: vbi {f} exact {}",
            i + 1,
            exact[i]
        );
        let (d_vbi, d_series) = ((f - one[i]).abs(), (exact[i] - one[i]).abs());
        assert!(
            d_series > 1e-6 * exact[i],
            "the other modes matter: {d_series}"
        );
        assert!(
            (d_vbi / d_series - 1.0).abs() < 1e-2,
            "mode {}: {d_vbi} {d_series}",
            i + 1
        );
    }
    // the "bridge" mode is the lower one here, and it carries most of the kinetic energy
    assert!(got[0][0].1 > 0.5 && got[0][1].1 < 0.5, "{:?}", got[0]);
}

/// The reduction on half the FE modes against a dense solve of the whole coupled system
/// (K, M of the 40-element mesh, 80 DOFs, with a heavy quarter-car's tyre coupled through the
/// cubic Hermite functions written here) at a node and between nodes.
#[test]
fn the_modal_reduction_matches_the_full_coupled_system() {
    let (m1, m2, k1, k2) = (1000.0, 9000.0, 3.5e6, 4.0e5);
    let c = case(40, &format!("model = \"quarter-car\"\nM1 = {m1}\nM2 = {m2}\nK1 = {k1}\nK2 = {k2}\nC1 = 0.0\nC2 = 0.0\n"));
    let model = vbi::bridge_model(&c).unwrap();
    let sys = vbi::assemble(&model).unwrap();
    let n = sys.size();
    let mut kf = DMatrix::<f64>::zeros(n + 2, n + 2);
    let mut mf = DMatrix::<f64>::zeros(n + 2, n + 2);
    for j in 0..n {
        for p in sys.col_ptr[j]..sys.col_ptr[j + 1] {
            let i = sys.row_idx[p];
            kf[(i, j)] = sys.k[p];
            mf[(i, j)] = sys.m[p];
        }
    }
    // vehicle: DOF n the unsprung mass on the tyre k1, DOF n + 1 the body on k2
    mf[(n, n)] = m1;
    mf[(n + 1, n + 1)] = m2;
    kf[(n, n)] += k1 + k2;
    kf[(n + 1, n + 1)] += k2;
    kf[(n, n + 1)] -= k2;
    kf[(n + 1, n)] -= k2;
    let full = |x: f64| -> Vec<f64> {
        let (mut kk, h) = (kf.clone(), L / 40.0);
        let e = ((x / h).floor() as usize).min(39);
        let s = x / h - e as f64;
        // the cubic Hermite functions of w on element e: nodes e, e + 1, DOFs [w, θ]
        let nv = [
            1.0 - 3.0 * s * s + 2.0 * s.powi(3),
            h * (s - 2.0 * s * s + s.powi(3)),
            3.0 * s * s - 2.0 * s.powi(3),
            h * (s.powi(3) - s * s),
        ];
        let d = [
            sys.dofs.node_dofs[e][0],
            sys.dofs.node_dofs[e][1],
            sys.dofs.node_dofs[e + 1][0],
            sys.dofs.node_dofs[e + 1][1],
        ];
        for a in 0..4 {
            let Some(i) = d[a] else { continue };
            for b in 0..4 {
                if let Some(j) = d[b] {
                    kk[(i, j)] += k1 * nv[a] * nv[b];
                }
            }
            kk[(i, n)] -= k1 * nv[a];
            kk[(n, i)] -= k1 * nv[a];
        }
        let l = mf.clone().cholesky().unwrap().l();
        let li = l.try_inverse().unwrap();
        let a = &li * kk * li.transpose();
        let mut w2: Vec<f64> = (0.5 * (&a + a.transpose()))
            .symmetric_eigen()
            .eigenvalues
            .iter()
            .copied()
            .collect();
        w2.sort_by(f64::total_cmp);
        w2.iter().map(|w| w.sqrt() / (2.0 * PI)).collect()
    };
    for x in [12.5, 7.3] {
        let exact = full(x);
        // 40 of the 80 bridge modes
        let got = run(&c, &[x], 6, 40);
        let estimate = {
            let p = ParkedParams {
                count: 6,
                bridge_modes: 40,
                ..Default::default()
            };
            let b = basis(&sys, &model.mesh, &p).unwrap();
            let v = c.vehicle_model.as_ref().unwrap().build(9.81);
            parked_modes(&model.mesh, &sys, &b, &v, &[x], &p).unwrap()[0].truncation
        };
        for k in 0..6 {
            let rel = (got[0][k].0 / exact[k] - 1.0).abs();
            // measured up to 1.9e-7 (mode 4 at midspan, 9.98 Hz, the unsprung mass's mode:
            // the modes left out stiffen the contact point a little)
            assert!(
                rel < 5e-7,
                "x = {x} mode {}: {} {}: {rel:e}",
                k + 1,
                got[0][k].0,
                exact[k]
            );
            // the estimate vbi reports (20 against 40 modes) bounds the real error
            assert!(
                rel <= estimate,
                "x = {x} mode {}: {rel:e} > estimate {estimate:e}",
                k + 1
            );
        }
        // and on all 80 modes the reduction is the full system, to the round-off of the two
        // dense solves (their matrices span λ_max/λ₁ ~ 1e9; measured up to 1.3e-9)
        let all = run(&c, &[x], 6, 80);
        for k in 0..6 {
            assert!(
                (all[0][k].0 / exact[k] - 1.0).abs() < 1e-8,
                "x = {x} mode {}: {:e}",
                k + 1,
                all[0][k].0 / exact[k] - 1.0
            );
        }
    }
}

/// The CLI: the range form, the CSV's columns, bad positions refused with exit 2.
#[test]
fn the_cli_writes_the_parked_frequencies() {
    let dir = common::scratch("parked", "cli");
    let example = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/damage_intact.toml");
    let out = dir.join("p.csv");
    let (code, stdout, err) = common::vbi(&[
        "modes",
        example,
        "--vehicle-at",
        "0:25:12.5",
        "--count",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("undamped"), "{stdout}");
    let csv = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "position_m,mode,frequency_hz,bridge_energy_fraction"
    );
    assert_eq!(lines.len(), 1 + 3 * 2);
    assert!(lines[3].starts_with("12.5,1,"));
    for bad in ["0:25:0", "5:1:1", "1,x", "0:25"] {
        let (code, _, err) = common::vbi(&["modes", example, "--vehicle-at", bad]);
        assert_eq!(code, 2, "{bad}: {err}");
        assert!(err.contains("--vehicle-at"), "{err}");
    }
}
