//! The Lanczos modes against the subspace iteration's (the solver they replace): frequencies
//! to 1e-10 relative; shapes, where the frequency is separated from its neighbours (inside a
//! cluster of equal frequencies a shape is any vector of the eigenspace), within the Davis–Kahan bound of the two residuals over the gap.

use super::lanczos;
use crate::fe::assembly::BridgeSystem;
use crate::fe::modes::subspace::subspace;
use crate::fe::modes::ModeParams;
use crate::model::mesh::{Beam, Mesh, Section};
use crate::model::support::Support::{self, *};

const SEC: Section = Section {
    ei: 207e9 * 0.174,
    mass: 20_000.0,
    damping: 0.0,
    beam: Beam::EulerBernoulli,
};

fn compare(mesh: &Mesh, count: usize, rigid: usize) {
    let sys = BridgeSystem::assemble(mesh);
    let params = ModeParams {
        count,
        ..Default::default()
    };
    let new = lanczos(&sys, mesh, &params).unwrap().unwrap();
    let old = subspace(&sys, mesh, &params, None).unwrap();
    assert_eq!(new.omega2.len(), count);
    // rigid-body modes are round-off around 0: measured against the first elastic one
    let scale = old.omega2[rigid];
    for k in 0..count {
        let (a, b) = (new.omega2[k], old.omega2[k]);
        let rel = (a - b).abs() / if k < rigid { scale } else { b };
        assert!(rel < 1e-10, "mode {}: {a} vs {b} ({rel:e})", k + 1);
    }
    for k in rigid..count {
        let w = old.omega2[k];
        let separated = |j: Option<usize>| {
            j.and_then(|j| old.omega2.get(j))
                .is_none_or(|&o| (o - w).abs() > 1e-3 * w)
        };
        if !(separated(k.checked_sub(1)) && separated(Some(k + 1))) {
            continue;
        }
        // the sign of a (anti)symmetric shape rests on which of two equal extremes rounds larger
        let (a, b) = (&new.shapes[k], &old.shapes[k]);
        let sign = a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>().signum();
        let big = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let diff = a
            .iter()
            .zip(b)
            .fold(0.0f64, |m, (x, y)| m.max((sign * x - y).abs()));
        // the residuals of both shapes in the M-norm, ‖K φ − ω² M φ‖ / ω²‖M φ‖
        let res = |phi: &[f64]| {
            let (mut kp, mut mp) = (vec![0.0; phi.len()], vec![0.0; phi.len()]);
            sys.matvec(&sys.k, phi, &mut kp);
            sys.matvec(&sys.m, phi, &mut mp);
            let r: f64 = kp
                .iter()
                .zip(&mp)
                .map(|(k, m)| (k - w * m).powi(2))
                .sum::<f64>()
                .sqrt();
            r / (w * mp.iter().map(|m| m * m).sum::<f64>().sqrt())
        };
        let gap = [k.checked_sub(1), Some(k + 1)]
            .iter()
            .filter_map(|j| j.and_then(|j| old.omega2.get(j)))
            .map(|o| (o - w).abs() / w)
            .fold(f64::INFINITY, f64::min);
        // Davis–Kahan: two shapes with residuals r₁, r₂ lie within (r₁ + r₂)/gap of each other
        // (measured: the subspace iteration's shapes carry residuals up to 8e-8, Lanczos' up
        // to 4e-9, so the old ones bound the agreement); 10× for the norms' difference
        let (ra, rb) = (res(a), res(b));
        assert!(
            diff / big <= 10.0 * (ra + rb) / gap,
            "mode {} shape: {diff:e} of {big:e}, residuals {ra:e} and {rb:e}, gap {gap:e}",
            k + 1
        );
    }
}

#[test]
fn equals_the_subspace_iteration_on_a_pinned_span() {
    compare(&Mesh::uniform(&[100.0], &[Pinned, Pinned], SEC, 100), 20, 0);
}

#[test]
fn equals_the_subspace_iteration_on_continuous_spans() {
    let spans = [30.0, 40.0, 30.0];
    let mesh = Mesh::uniform(&spans, &[Fixed, Pinned, Pinned, Fixed], SEC, 60);
    compare(&mesh, 50, 0);
}

#[test]
fn equals_the_subspace_iteration_on_a_free_beam_with_its_rigid_modes() {
    compare(&Mesh::uniform(&[50.0], &[Free, Free], SEC, 80), 12, 2);
}

#[test]
fn equals_the_subspace_iteration_on_a_timoshenko_span() {
    let sec = Section {
        beam: Beam::Timoshenko {
            kga: 0.5 * 79.6e9 * 2.548,
            i_over_a: 0.174 / 2.548,
        },
        ..SEC
    };
    compare(&Mesh::uniform(&[20.0], &[Pinned, Pinned], sec, 80), 30, 0);
}

#[test]
fn equals_the_subspace_iteration_on_a_cluster_of_ten_equal_spans() {
    let supports = vec![Support::Pinned; 11];
    compare(&Mesh::uniform(&[20.0; 10], &supports, SEC, 16), 35, 0);
}
