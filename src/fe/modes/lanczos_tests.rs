//! The Lanczos modes against the subspace iteration's (the solver they replace): frequencies
//! to 1e-10 relative, shapes to 1e-8 of their largest entry where the frequency is separated
//! from its neighbours (inside a cluster of equal frequencies a shape is any vector of the
//! eigenspace).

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
        assert!(
            diff < 1e-8 * big,
            "mode {} shape: {diff:e} of {big:e}",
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
