//! 100,000 Euler–Bernoulli elements on the seed's 100 m span (issue 27, "meshes accepted":
//! L/h = 1e5, 200,000 DOFs). K's own band factor is not positive definite there (its
//! first-solve error, about 1e-17 (L/h)⁴, is ~1e3), so the static solves are conjugate
//! gradients on the exact element equations preconditioned by the factor of K + σM
//! (`statics::Refinement::Shifted`), and each time step is refined until its correction is
//! below 1e-13 of |y| (`Stepper::refine_until_converged`). References: PL³/48EI and P/2 (any
//! beam text), PL/4, Frýba's series (1999, §1.3) and the same series stepped by the same
//! Newmark rule, and the same crossing on 1,000 elements.

use vbi::analytic::{self, HingedBeam};
use vbi::reactions::StaticReactions;
use vbi::samples;
use vbi::statics::{self, Refinement, StaticSolver};
use vbi::{simulate, AccelerationCutoff, BridgeSystem, MovingForce, Road, RunParams, Vehicle};

const L: f64 = samples::LENGTH;
const EI: f64 = samples::EI;
const RHO: f64 = samples::MASS_PER_LENGTH;
const C: f64 = samples::DAMPING_PER_LENGTH;
const P: f64 = 21_300.0;
const N: usize = 100_000;
/// a fast crossing, few steps: 100 m at 200 m/s with dt = 2 ms is 250 steps
const SPEED: f64 = 200.0;
const DT: f64 = 2e-3;

fn params() -> RunParams {
    RunParams {
        speed: SPEED,
        dt: DT,
        probes: vec![L / 2.0],
        acceleration_cutoff: AccelerationCutoff::None,
        ..Default::default()
    }
}

fn force() -> vbi::vehicle::VehicleSystem {
    Vehicle::MovingForce(MovingForce {
        loads: vec![P],
        offsets: vec![0.0],
    })
    .build(9.81)
}

/// The midspan deflection history of the moving-force crossing on `n` elements.
fn crossing(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mesh = samples::seed_mesh(n);
    let sys = BridgeSystem::assemble(&mesh);
    let r = simulate(&mesh, &sys, &force(), &Road::Smooth, &params()).unwrap();
    (r.timeline.times.clone(), r.probes.deflection[0].clone())
}

/// Frýba's modal series of the simply supported span (sine modes, ωₖ = (kπ/L)² √(EI/ρ),
/// modal damping c/ρ, modal force (2P/ρL) sin(kπvt/L)) with each mode stepped by the
/// average-acceleration Newmark rule at `DT` from rest: the continuous span under the
/// discrete time step, free of any mesh and any factor.
fn newmark_series(times: &[f64], modes: usize) -> Vec<f64> {
    let p = params();
    let (beta, gamma, dt) = (p.beta, p.gamma, p.dt);
    let mut w = vec![0.0; times.len()];
    for k in 1..=modes {
        let kf = k as f64;
        let om2 = (kf * std::f64::consts::PI / L).powi(4) * EI / RHO;
        let c = C / RHO;
        let load = |t: f64| {
            let x = SPEED * t;
            if x <= L {
                -2.0 * P / (RHO * L) * (kf * std::f64::consts::PI * x / L).sin()
            } else {
                0.0
            }
        };
        let (mut q, mut qd, mut qdd) = (0.0, 0.0, load(0.0));
        let mid = (kf * std::f64::consts::PI / 2.0).sin();
        let a0 = 1.0 / (beta * dt * dt);
        let a1 = gamma / (beta * dt);
        for (i, &t) in times.iter().enumerate() {
            if i > 0 {
                let qs = q + dt * qd + (0.5 - beta) * dt * dt * qdd;
                let qds = qd + (1.0 - gamma) * dt * qdd;
                // q̈ = a0 (q − qs), q̇ = q̇s + γ dt q̈ in q̈ + c q̇ + ω² q = f
                let rhs = load(t) + a0 * qs + c * (a1 * qs - qds);
                let qn = rhs / (a0 + a1 * c + om2);
                qdd = a0 * (qn - qs);
                qd = qds + gamma * dt * qdd;
                q = qn;
            }
            w[i] += q * mid;
        }
    }
    w
}

fn peak(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

fn gap(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

/// The moving force on 100,000 elements: its midspan history is Frýba's series stepped by
/// the same Newmark rule to 1e-6 of the peak, the crossing on 1,000 elements to 1e-7, and
/// Frýba's continuous series within the time step's own error, which the mesh does not
/// change (Newmark's: 1.6e-4 of the peak at 200 m/s and dt = 1 ms; at 1,000 elements 1e-6
/// needs dt = 0.25 ms at 20 m/s, 20,000 steps). Measured values: benches/README.md.
#[test]
fn a_moving_force_on_100000_elements_is_fryba_and_the_converged_mesh() {
    let (times, fine) = crossing(N);
    let (times_c, coarse) = crossing(1_000);
    assert_eq!(times, times_c);
    let pk = peak(&fine);
    let stepped = newmark_series(&times, 400);
    let e_stepped = gap(&fine, &stepped) / pk;
    assert!(
        e_stepped < 1e-6,
        "vs the Newmark-stepped series: {e_stepped:e}"
    );
    let e_mesh = gap(&fine, &coarse) / pk;
    assert!(e_mesh < 1e-7, "vs 1,000 elements: {e_mesh:e}");
    let beam = HingedBeam {
        length: L,
        ei: EI,
        mass: RHO,
        damping: C,
    };
    let fryba: Vec<f64> = times
        .iter()
        .map(|&t| analytic::moving_forces_deflection(&beam, &[P], &[0.0], SPEED, 400, L / 2.0, t))
        .collect();
    let (g_fine, g_coarse) = (gap(&fine, &fryba) / pk, gap(&coarse, &fryba) / pk);
    assert!(
        (g_fine - g_coarse).abs() < 1e-7,
        "{g_fine:e} vs {g_coarse:e}"
    );
    // the time step's error is Frýba's minus the stepped series, whatever the mesh
    let g_time = gap(&stepped, &fryba) / pk;
    eprintln!(
        "vs stepped {e_stepped:e}, vs 1,000 {e_mesh:e}, Frýba gap {g_fine:e} (1,000: {g_coarse:e}, stepped: {g_time:e})"
    );
    assert!((g_fine - g_time).abs() < 1e-6, "{g_fine:e} vs {g_time:e}");
}

/// A static midspan point load on 100,000 elements: PL³/48EI to 1e-8 (the Hermite element's
/// nodal values are exact for a point load; measured 1.3e-13), by the shifted preconditioner;
/// each support carries P/2 (the reactions' influence lines ρ = K⁻¹a, `fe/reactions.rs`)
/// within the rounding of the support's stiffness row a: its entries 12EI/h³ rounded to ε
/// move ρ by about 12 ε (L/h)² (2.7e-5 here; 3.5e-6 measured, 2.7e-9 at 10,000 elements).
#[test]
fn a_static_point_load_on_100000_elements_is_pl3_over_48ei_and_p_over_2() {
    let mesh = samples::seed_mesh(N);
    let sys = BridgeSystem::assemble(&mesh);
    let s = StaticSolver::new(&mesh, &sys).unwrap();
    assert_eq!(s.refinement, Refinement::Shifted);
    assert!(s.shift > 0.0);
    let mut f = vec![0.0; sys.size()];
    statics::add_point_load(&mesh, &sys, L / 2.0, -P, &mut f);
    let u = statics::solve(&mesh, &sys, &f).unwrap();
    let w = statics::deflection_at(&mesh, &sys, &u, L / 2.0).unwrap();
    let exact = -P * L.powi(3) / (48.0 * EI);
    assert!(((w - exact) / exact).abs() < 1e-8, "{w} vs {exact}");
    let r = StaticReactions::new(&mesh, &sys).unwrap();
    assert_eq!(r.nodes.len(), 2);
    let floor = 12.0 * f64::EPSILON * (N as f64).powi(2);
    for rho in &r.lines {
        let reaction: f64 = rho.iter().zip(&f).map(|(a, b)| a * b).sum();
        let e = (reaction.abs() - P / 2.0).abs() / (P / 2.0);
        assert!(e < floor, "{reaction} vs {}: {e:e}", P / 2.0);
    }
}

/// The quasi-static pass of a crossing (the DAFs' denominators) on 100,000 elements: a solve
/// an instant (about 0.35 s each here: conjugate gradients from the cubic through the last
/// four instants), so 50 instants, dt = 10 ms; the force reaches midspan at step 25, so the
/// largest deflection is PL³/48EI (to 1e-9; measured 6e-13) and the largest moment PL/4
/// within the moment's recovery from nodal displacements, whose round-off is about ε (L/h)²
/// of the curvature (2.2e-6 here; measured 7e-8 to 2.8e-7; 1e-7 holds at 10,000 elements).
#[test]
fn the_quasi_static_maxima_on_100000_elements_are_the_closed_form() {
    let mesh = samples::seed_mesh(N);
    let sys = BridgeSystem::assemble(&mesh);
    let p = RunParams {
        dt: 1e-2,
        ..params()
    };
    let (y, m) = vbi::quasi_static::crossing_maxima(&mesh, &sys, &force(), &p).unwrap();
    let (wy, wm) = (P * L.powi(3) / (48.0 * EI), P * L / 4.0);
    assert!(((y - wy) / wy).abs() < 1e-9, "{y} vs {wy}");
    let floor = f64::EPSILON * (N as f64).powi(2);
    assert!(((m - wm) / wm).abs() < floor, "{m} vs {wm}");
}

/// A time step too large for the mesh: the factor's round-off per correction grows as dt²
/// (ρ ≈ δ/a0, measured 1e-3 at dt = 1 ms on 100,000 elements), so at dt = 50 ms the step's
/// corrections do not converge and the run is refused, naming `run.dt`, not run wrong.
#[test]
fn a_time_step_too_large_for_100000_elements_is_refused_naming_dt() {
    let mesh = samples::seed_mesh(N);
    let sys = BridgeSystem::assemble(&mesh);
    // 10 m/s: 200 steps over the deck, the fewest vbi accepts for the peak
    let p = RunParams {
        speed: 10.0,
        dt: 5e-2,
        ..params()
    };
    let e = simulate(&mesh, &sys, &force(), &Road::Smooth, &p)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("does not converge") && e.contains("run.dt") && e.contains("dt = 0.05 s"),
        "{e}"
    );
}

/// The lowest three modes on 100,000 elements: the frequencies are the closed form
/// (kπ/L)² √(EI/ρ)/2π (the FE's own error, (kπh/L)⁴/1440, is below 1e-20 there: what is
/// left is round-off), and the M-normalised shapes are √(2/ρL) sin(kπx/L). The solves are
/// preconditioned by the factor of K + σM (`fe/modes/refined_solve.rs`); before, they
/// stalled at 2.2e-10 in energy and the modal analysis refused the mesh.
#[test]
fn the_lowest_modes_on_100000_elements_are_the_closed_form() {
    let mesh = samples::seed_mesh(N);
    let sys = BridgeSystem::assemble(&mesh);
    let params = vbi::ModeParams {
        count: 3,
        ..Default::default()
    };
    let modes = vbi::modes::solve(&sys, &mesh, &params).unwrap();
    let amplitude = (2.0 / (RHO * L)).sqrt();
    for k in 0..3 {
        let wave = (k + 1) as f64 * std::f64::consts::PI / L;
        let closed = wave * wave * (EI / RHO).sqrt() / (2.0 * std::f64::consts::PI);
        let f = modes.frequency_hz(k);
        eprintln!(
            "mode {}: {f} Hz, closed form {closed}, {:e}",
            k + 1,
            f / closed - 1.0
        );
        assert!(
            (f / closed - 1.0).abs() < 1e-11,
            "mode {}: {f} vs {closed}",
            k + 1
        );
        let w = vbi::modes::nodal_deflections(&sys, &modes.shapes[k]);
        let off = mesh
            .nodes
            .iter()
            .zip(&w)
            .map(|(x, v)| (v - amplitude * (wave * x).sin()).abs())
            .fold(0.0f64, f64::max);
        eprintln!("  shape off by {:e} of its amplitude", off / amplitude);
        assert!(
            off < 1e-8 * amplitude,
            "mode {}: shape off by {off:e}",
            k + 1
        );
    }
}

/// The deck-acceleration cut-off's modes on 100,000 elements (`modes::up_to_hz`, as `vbi
/// simulate` asks for them): every mode up to 2 Hz and no more, f₁–f₃ = 0.21, 0.84, 1.90 Hz
/// (f₄ = 3.37 Hz), each at the closed form.
#[test]
fn the_cutoff_modes_on_100000_elements_are_those_below_it() {
    let mesh = samples::seed_mesh(N);
    let sys = BridgeSystem::assemble(&mesh);
    let solve = |count| {
        let p = vbi::ModeParams {
            count,
            ..Default::default()
        };
        vbi::modes::solve(&sys, &mesh, &p)
    };
    let (modes, below) = vbi::modes::up_to_hz(&sys, 2.0, solve).unwrap();
    eprintln!("{} modes solved, {below} below 2 Hz", modes.omega2.len());
    assert_eq!(below, 3);
    for k in 0..below {
        let wave = (k + 1) as f64 * std::f64::consts::PI / L;
        let closed = wave * wave * (EI / RHO).sqrt() / (2.0 * std::f64::consts::PI);
        let f = modes.frequency_hz(k);
        assert!(
            (f / closed - 1.0).abs() < 1e-11,
            "mode {}: {f} vs {closed}",
            k + 1
        );
    }
    assert!(modes.frequency_hz(below) > 2.0);
}
