//! FE natural frequencies against closed-form Euler–Bernoulli values (Blevins 1979, Table 8-1).

use vbi::assembly::BridgeSystem;
use vbi::closed_form::{self, SingleSpan};
use vbi::mesh::{Mesh, Section};
use vbi::modes::{self, ModeParams};
use vbi::support::Support;

// The seed bridge's section (Esmailzadeh & Jalili 2003, §5).
const SEC: Section = Section {
    ei: 207e9 * 0.174,
    mass: 20_000.0,
    damping: 0.0,
};

fn fe_hz(mesh: &Mesh, count: usize) -> Vec<f64> {
    let sys = BridgeSystem::assemble(mesh);
    let m = modes::solve(
        &sys,
        mesh,
        &ModeParams {
            count,
            ..Default::default()
        },
    )
    .unwrap();
    (0..count).map(|k| m.frequency_hz(k)).collect()
}

fn single(a: Support, b: Support, n: usize) -> Mesh {
    Mesh::uniform(&[100.0], &[a, b], SEC, n)
}

const ENDS: [(Support, Support); 4] = [
    (Support::Pinned, Support::Pinned),
    (Support::Fixed, Support::Fixed),
    (Support::Fixed, Support::Free),
    (Support::Fixed, Support::Pinned),
];

#[test]
fn first_five_frequencies_within_1e5_with_64_elements() {
    for (a, b) in ENDS {
        let mesh = single(a, b, 64);
        let exact = closed_form::frequencies_hz(&mesh, 5).unwrap();
        let fe = fe_hz(&mesh, 5);
        for k in 0..5 {
            let rel = (fe[k] - exact[k]) / exact[k];
            // consistent-mass Hermite elements converge from above
            assert!(
                rel > 0.0 && rel < 1e-5,
                "{a}-{b} mode {}: relative error {rel:e}",
                k + 1
            );
        }
    }
}

#[test]
fn pinned_pinned_error_follows_the_h4_estimate() {
    // frequency error ≈ (βh)⁴/1440 for consistent-mass Hermite elements on a hinged span
    let n = 32;
    let mesh = single(Support::Pinned, Support::Pinned, n);
    let exact = closed_form::frequencies_hz(&mesh, 3).unwrap();
    let fe = fe_hz(&mesh, 3);
    for k in 0..3 {
        let bh = (k + 1) as f64 * std::f64::consts::PI / n as f64;
        let predicted = bh.powi(4) / 1440.0;
        let rel = (fe[k] - exact[k]) / exact[k];
        assert!(
            (rel / predicted - 1.0).abs() < 0.05,
            "mode {}: {rel:e} vs {predicted:e}",
            k + 1
        );
    }
}

#[test]
fn observed_order_is_four_for_modes_one_to_three() {
    for (a, b) in ENDS {
        let e = |n: usize| {
            let mesh = single(a, b, n);
            let exact = closed_form::frequencies_hz(&mesh, 3).unwrap();
            let fe = fe_hz(&mesh, 3);
            (0..3)
                .map(|k| (fe[k] - exact[k]) / exact[k])
                .collect::<Vec<_>>()
        };
        let (coarse, fine) = (e(16), e(32));
        for k in 0..3 {
            let order = (coarse[k] / fine[k]).log2();
            assert!(
                (3.8..=4.2).contains(&order),
                "{a}-{b} mode {}: order {order}",
                k + 1
            );
        }
    }
}

#[test]
fn two_equal_spans_give_pinned_then_fixed_pinned_frequencies() {
    let two = Mesh::uniform(&[50.0, 50.0], &[Support::Pinned; 3], SEC, 32);
    let fe = fe_hz(&two, 2);
    // one 50 m span: mode 1 of the continuous beam is the hinged span, mode 2 the fixed–hinged one
    let span = |kind: SingleSpan| {
        let l = kind.lambda(1);
        l * l / (50.0 * 50.0) * (SEC.ei / SEC.mass).sqrt() / (2.0 * std::f64::consts::PI)
    };
    let pp = span(SingleSpan::PinnedPinned);
    let fp = span(SingleSpan::FixedPinned);
    assert!((fe[0] / pp - 1.0).abs() < 1e-6, "{} vs {pp}", fe[0]);
    assert!((fe[1] / fp - 1.0).abs() < 1e-6, "{} vs {fp}", fe[1]);
}

#[test]
fn three_equal_spans_match_the_multi_span_frequency_equation() {
    let mesh = Mesh::uniform(&[40.0; 3], &[Support::Pinned; 4], SEC, 40);
    let exact = closed_form::frequencies_hz(&mesh, 6).unwrap();
    let fe = fe_hz(&mesh, 6);
    for k in 0..6 {
        assert!(
            (fe[k] / exact[k] - 1.0).abs() < 1e-5,
            "mode {}: {} vs {}",
            k + 1,
            fe[k],
            exact[k]
        );
    }
}

#[test]
fn free_free_has_two_rigid_modes_then_the_elastic_ones() {
    let mesh = single(Support::Free, Support::Free, 48);
    let fe = fe_hz(&mesh, 5);
    let exact = closed_form::frequencies_hz(&mesh, 5).unwrap();
    // rigid modes: zero up to round-off, relative to the first elastic frequency
    assert!(fe[0] < 1e-5 * fe[2] && fe[1] < 1e-5 * fe[2], "{fe:?}");
    for k in 2..5 {
        assert!(
            (fe[k] / exact[k] - 1.0).abs() < 1e-5,
            "mode {}: {} vs {}",
            k + 1,
            fe[k],
            exact[k]
        );
    }
}

#[test]
fn stiffening_springs_approach_the_fixed_support() {
    let fixed = fe_hz(&single(Support::Fixed, Support::Fixed, 32), 2);
    let mut last = f64::INFINITY;
    for k in [1e8, 1e10, 1e12, 1e14] {
        let spring = Support::Elastic {
            vertical: k,
            rotational: k * 100.0,
        };
        let f = fe_hz(&single(spring, spring, 32), 2);
        let gap = (fixed[0] - f[0]) / fixed[0];
        assert!(gap >= -1e-12 && gap < last, "k = {k}: gap {gap}");
        last = gap;
    }
    assert!(last < 1e-6, "stiffest springs still {last} below fixed");
}
