//! Many modes (issue 27): the sliced shift-invert Lanczos of `modes::solve` against closed forms
//! (Blevins 1979, Table 8-1; `closed_form::equal_pinned_spans`), repeated frequencies of two
//! uncoupled equal spans found once each, and Sturm counts (Sylvester's law of inertia) that
//! a request for k modes returns exactly the k lowest, none twice.

use vbi::closed_form::{self, SingleSpan};
use vbi::modes::{self, sturm::Sturm, Modes};
use vbi::samples;
use vbi::BridgeSystem;
use vbi::ModeParams;
use vbi::Support::{self, *};
use vbi::{Mesh, Section};

const SEC: Section = Section {
    damping: 0.0,
    ..samples::SECTION
};

fn solve(mesh: &Mesh, count: usize) -> (BridgeSystem, Modes) {
    let sys = BridgeSystem::assemble(mesh);
    let params = ModeParams {
        count,
        ..Default::default()
    };
    let m = modes::solve(&sys, mesh, &params).unwrap();
    assert_eq!(m.omega2.len(), count);
    (sys, m)
}

/// Every gap of the returned ω² holds as many eigenvalues below it as modes were returned
/// below it (none missed, none twice), and the shapes are M-orthonormal.
fn certified(sys: &BridgeSystem, m: &Modes) {
    let mut st = Sturm::new(sys).unwrap();
    let w = &m.omega2;
    assert_eq!(
        st.count_below(0.5 * w[0]),
        Some(0),
        "a mode below the first"
    );
    for k in 1..w.len() {
        if w[k] - w[k - 1] > 1e-6 * w[k] {
            let mid = 0.5 * (w[k] + w[k - 1]);
            assert_eq!(st.count_below(mid), Some(k), "below mode {}", k + 1);
        }
    }
    let n = sys.size();
    let mut mv = vec![0.0; n];
    for (i, a) in m.shapes.iter().enumerate() {
        sys.matvec(&sys.m, a, &mut mv);
        for (j, b) in m.shapes.iter().enumerate().skip(i) {
            let p: f64 = b.iter().zip(&mv).map(|(x, y)| x * y).sum();
            let want = if i == j { 1.0 } else { 0.0 };
            assert!((p - want).abs() < 1e-8, "φ{}ᵀMφ{} = {p:e}", i + 1, j + 1);
        }
    }
}

/// The pinned span's FE error is (βh)⁴/1440 relative to leading order (consistent-mass
/// Hermite elements): 300 modes of 2,000 elements, solved in several slices, follow it, and
/// the lowest are exact to round-off (the estimate is 4e-15 for mode 1).
#[test]
fn three_hundred_modes_of_a_pinned_span_follow_the_h4_estimate() {
    let n = 2_000;
    let mesh = Mesh::uniform(&[100.0], &[Pinned, Pinned], SEC, n);
    let (sys, m) = solve(&mesh, 300);
    let exact = closed_form::frequencies_hz(&mesh, 300).unwrap();
    for k in 0..300 {
        let bh = (k + 1) as f64 * std::f64::consts::PI / n as f64;
        let predicted = bh.powi(4) / 1440.0;
        let rel = (m.frequency_hz(k) - exact[k]) / exact[k];
        if k < 10 {
            // 4e-15 … 9e-12: the estimate to round-off (ARPACK on the 10,000-element matrices is
            // 1.5 % off at mode 1, benches/README.md)
            assert!(
                (rel - predicted).abs() < 2e-13 + 0.05 * predicted,
                "mode {}: {rel:e} vs {predicted:e}",
                k + 1
            );
        } else if k < 100 {
            assert!(
                (rel / predicted - 1.0).abs() < 0.05,
                "mode {}: {rel:e} vs {predicted:e}",
                k + 1
            );
        } else {
            // higher orders of βh ≤ 0.47 lower the error below the leading term
            assert!(
                rel > 0.5 * predicted && rel < 1.05 * predicted,
                "mode {}: {rel:e}",
                k + 1
            );
        }
    }
    certified(&sys, &m);
}

/// Clamped ends: the closed form's λ from cos λ cosh λ = 1; the FE converges from above, by
/// no more than the pinned span's error at the same λh.
#[test]
fn a_fixed_span_and_a_pinned_free_one_match_their_closed_forms() {
    for (a, b, rigid) in [(Fixed, Fixed, 0), (Pinned, Free, 1)] {
        let n = 1_000;
        let mesh = Mesh::uniform(&[100.0], &[a, b], SEC, n);
        let (sys, m) = solve(&mesh, 120);
        let exact = closed_form::frequencies_hz(&mesh, 120).unwrap();
        let kind = SingleSpan::from_ends(a, b).unwrap();
        for k in rigid..120 {
            let lh = kind.lambda(k + 1 - rigid) / n as f64;
            let rel = (m.frequency_hz(k) - exact[k]) / exact[k];
            assert!(
                rel > -1e-12 && rel < 1.5 * lh.powi(4) / 1440.0 + 1e-12,
                "{a}-{b} mode {}: {rel:e}",
                k + 1
            );
        }
        assert!(m.frequency_hz(0) < 1e-6 || rigid == 0);
        if rigid == 0 {
            certified(&sys, &m);
        }
    }
}

/// Three equal pinned spans: frequencies in clusters of three (one half-wave a span, then
/// the inner supports' slopes), against the closed form of equal spans.
#[test]
fn equal_continuous_spans_match_the_closed_form_cluster_by_cluster() {
    let (l, per_span) = (30.0, 200);
    let mesh = Mesh::uniform(&[l; 3], &[Pinned; 4], SEC, per_span);
    let (sys, m) = solve(&mesh, 90);
    let lambdas = closed_form::equal_pinned_spans(3, 90);
    let exact = closed_form::frequencies_hz(&mesh, 90).unwrap();
    for k in 0..90 {
        let lh = lambdas[k] / per_span as f64;
        let rel = (m.frequency_hz(k) - exact[k]) / exact[k];
        assert!(
            rel > -1e-12 && rel < 1.5 * lh.powi(4) / 1440.0 + 1e-12,
            "mode {}: {rel:e}",
            k + 1
        );
    }
    certified(&sys, &m);
}

/// A fixed inner support uncouples two equal spans: every frequency is that of the
/// pinned–fixed span twice, exactly. Each pair is returned once, as two M-orthogonal shapes
/// (one on each span, or two mixtures), never as one shape twice.
#[test]
fn two_uncoupled_equal_spans_give_every_frequency_twice() {
    let (l, per_span) = (25.0, 100);
    let mesh = Mesh::uniform(&[l, l], &[Pinned, Fixed, Pinned], SEC, per_span);
    let (sys, m) = solve(&mesh, 60);
    let one = Mesh::uniform(&[l], &[Fixed, Pinned], SEC, per_span);
    let single = closed_form::frequencies_hz(&one, 30).unwrap();
    for k in 0..30 {
        let (a, b) = (m.omega2[2 * k], m.omega2[2 * k + 1]);
        assert!((a - b).abs() < 1e-10 * a, "pair {}: {a} vs {b}", k + 1);
        let lh = SingleSpan::FixedPinned.lambda(k + 1) / per_span as f64;
        let rel = (m.frequency_hz(2 * k) - single[k]) / single[k];
        assert!(
            rel > -1e-12 && rel < 1.5 * lh.powi(4) / 1440.0 + 1e-12,
            "pair {}: {rel:e}",
            k + 1
        );
    }
    certified(&sys, &m);
}

/// 200 equal spans: the 200 lowest frequencies crowd between the pinned–pinned and the
/// fixed–fixed span's; the three lowest are the closed form's.
#[test]
fn the_lowest_of_a_crowded_cluster_are_found_in_order() {
    let supports = vec![Support::Pinned; 201];
    let mesh = Mesh::uniform(&[20.0; 200], &supports, SEC, 8);
    let (sys, m) = solve(&mesh, 12);
    let lambdas = closed_form::equal_pinned_spans(200, 12);
    let exact = closed_form::frequencies_hz(&mesh, 12).unwrap();
    for k in 0..12 {
        let lh = lambdas[k] / 8.0;
        let rel = (m.frequency_hz(k) - exact[k]) / exact[k];
        assert!(
            rel > -1e-12 && rel < 1.5 * lh.powi(4) / 1440.0 + 1e-12,
            "mode {}: {rel:e}",
            k + 1
        );
    }
    certified(&sys, &m);
}
