//! Tests of `fe::factor`.

use super::*;
use crate::model::mesh::{Mesh, Section};
use crate::model::support::Support;

#[test]
fn solves_with_small_residual() {
    let mesh = Mesh::uniform(
        &[10.0, 15.0],
        &[Support::Fixed, Support::Pinned, Support::Free],
        Section {
            ei: 3e8,
            mass: 100.0,
            damping: 0.0,
            beam: Default::default(),
        },
        9,
    );
    let sys = BridgeSystem::assemble(&mesh);
    let n = sys.size();
    for mut f in [
        SpdFactor::new(&sys, &sys.k).unwrap(),
        SpdFactor::sparse(&sys, &sys.k, 1).unwrap(),
    ] {
        let b: Vec<f64> = (0..2 * n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut x = b.clone();
        f.solve_in_place(&mut x, 2);
        let mut r = vec![0.0; n];
        for c in 0..2 {
            sys.matvec(&sys.k, &x[c * n..(c + 1) * n], &mut r);
            let err: f64 = r
                .iter()
                .zip(&b[c * n..])
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            let scale: f64 = b.iter().map(|v| v.abs()).fold(0.0, f64::max);
            assert!(err < 1e-9 * scale, "residual {err}");
        }
    }
}

#[test]
fn reports_an_unsupported_beam() {
    let mesh = Mesh::uniform(
        &[10.0],
        &[Support::Free, Support::Free],
        Section {
            ei: 1.0,
            mass: 1.0,
            damping: 0.0,
            beam: Default::default(),
        },
        4,
    );
    let sys = BridgeSystem::assemble(&mesh);
    for e in [
        SpdFactor::new(&sys, &sys.k).unwrap_err(),
        SpdFactor::sparse(&sys, &sys.k, 1).unwrap_err(),
    ] {
        assert!(
            matches!(e, FactorError::NotPositiveDefinite { dof: Some(_) }),
            "{e:?}"
        );
        let msg = e.explain(&mesh, &sys);
        assert!(msg.contains("rigid-body mode"), "{msg}");
        assert!(msg.contains("of node"), "{msg}");
    }
}

const SEED: Section = Section {
    ei: 207e9 * 0.174,
    mass: 20_000.0,
    damping: 1750.0,
    beam: crate::model::mesh::Beam::EulerBernoulli,
};

/// The seed bridge, a two-span bridge on an elastic middle support, a cantilever.
fn bridges() -> Vec<(&'static str, Mesh)> {
    let spring = Support::Elastic {
        vertical: 5e7,
        rotational: 0.0,
    };
    vec![
        (
            "seed",
            Mesh::uniform(&[100.0], &[Support::Pinned, Support::Pinned], SEED, 100),
        ),
        (
            "two spans, elastic middle support",
            Mesh::uniform(
                &[40.0, 60.0],
                &[Support::Pinned, spring, Support::Pinned],
                SEED,
                50,
            ),
        ),
        (
            "cantilever",
            Mesh::uniform(&[30.0], &[Support::Fixed, Support::Free], SEED, 60),
        ),
    ]
}

fn max_rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().map(|v| v.abs()).fold(0.0, f64::max);
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

/// Three right-hand sides: a point load at each DOF's pattern, a smooth one, a rough one.
fn rhs_block(n: usize) -> Vec<f64> {
    (0..3 * n)
        .map(|k| match k / n {
            0 => ((k % n) as f64 * 0.37).sin(),
            1 => 1.0,
            _ => ((k * 7919) % 101) as f64 - 50.0,
        })
        .collect()
}

fn band_and_sparse(sys: &BridgeSystem, a: &[f64], b: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let (n, cols) = (sys.size(), b.len() / sys.size());
    let mut band = SpdFactor::new(sys, a).unwrap();
    assert!(band.half_bandwidth().is_some(), "{band:?}");
    let mut sparse = SpdFactor::sparse(sys, a, cols).unwrap();
    assert_eq!(sparse.half_bandwidth(), None);
    let (mut xb, mut xs) = (b.to_vec(), b.to_vec());
    band.solve_in_place(&mut xb, cols);
    sparse.solve_in_place(&mut xs, cols);
    // one column at a time gives the same bits as the interleaved block
    for c in 0..cols {
        let mut x1 = b[c * n..(c + 1) * n].to_vec();
        band.solve_in_place(&mut x1, 1);
        assert_eq!(x1, xb[c * n..(c + 1) * n]);
    }
    (xb, xs)
}

fn max_col_diff(a: &[f64], b: &[f64], n: usize) -> f64 {
    (0..a.len() / n)
        .map(|c| max_rel_diff(&a[c * n..(c + 1) * n], &b[c * n..(c + 1) * n]))
        .fold(0.0, f64::max)
}

/// K u = f refined with the deformation-form residual until the correction is below
/// 1e-16 of |u| (what `statics::StaticSolver` does), on the given factor.
fn refined(mesh: &Mesh, sys: &BridgeSystem, fac: &mut SpdFactor, f: &[f64]) -> Vec<f64> {
    let n = sys.size();
    let mut u = f.to_vec();
    fac.solve_in_place(&mut u, 1);
    let (mut kx, mut r) = (vec![0.0; n], vec![0.0; n]);
    for _ in 0..30 {
        sys.internal_force(mesh, &u, &mut kx);
        for i in 0..n {
            r[i] = f[i] - kx[i];
        }
        fac.solve_in_place(&mut r, 1);
        for i in 0..n {
            u[i] += r[i];
        }
        let norm = u.iter().fold(0.0, |a: f64, v| a.max(v.abs()));
        if r.iter().all(|v| v.abs() <= 1e-16 * norm) {
            break;
        }
    }
    u
}

/// The effective Newmark matrix agrees to 1e-12 from one solve. K (condition number about
/// 0.4 (L/h)⁴) agrees to 1e-12 once refined as the static solver refines it; one plain
/// solve of either path is within the round-off `statics::estimated_contraction` predicts.
#[test]
fn band_and_sparse_paths_agree_on_bridges() {
    let dt = 1e-3;
    let (a0, a1) = (4.0 / (dt * dt), 2.0 / dt);
    for (name, mesh) in bridges() {
        let sys = BridgeSystem::assemble(&mesh);
        let n = sys.size();
        let b = rhs_block(n);
        let eff = sys.combine(&[(1.0, &sys.k), (a0, &sys.m), (a1, &sys.c)]);
        let (xb, xs) = band_and_sparse(&sys, &eff, &b);
        let d = max_col_diff(&xb, &xs, n);
        assert!(d < 1e-12, "{name}, K + a0 M + a1 C: {d:e}");

        let (xb, xs) = band_and_sparse(&sys, &sys.k, &b);
        let bound = crate::fe::statics::estimated_contraction(&mesh);
        let mut band = SpdFactor::new(&sys, &sys.k).unwrap();
        let mut sparse = SpdFactor::sparse(&sys, &sys.k, 1).unwrap();
        for c in 0..3 {
            let f = &b[c * n..(c + 1) * n];
            let ub = refined(&mesh, &sys, &mut band, f);
            let us = refined(&mesh, &sys, &mut sparse, f);
            let d = max_rel_diff(&ub, &us);
            assert!(d < 1e-12, "{name}, K refined, column {c}: {d:e}");
            for (path, x) in [("band", &xb), ("sparse", &xs)] {
                let e = max_rel_diff(&x[c * n..(c + 1) * n], &us);
                assert!(
                    e < 4.0 * bound,
                    "{name}, K, {path}, column {c}: {e:e} vs {bound:e}"
                );
            }
        }
    }
}

/// A symmetric matrix over a full band of half-width `b` (both triangles stored), as a
/// system whose every value array is `a`.
fn banded_system(n: usize, b: usize, entry: impl Fn(usize, usize) -> f64) -> BridgeSystem {
    let (mut col_ptr, mut row_idx, mut a) = (vec![0], vec![], vec![]);
    for j in 0..n {
        for i in j.saturating_sub(b)..(j + b + 1).min(n) {
            row_idx.push(i);
            a.push(entry(i.max(j), i.min(j)));
        }
        col_ptr.push(row_idx.len());
    }
    BridgeSystem {
        dofs: crate::fe::assembly::DofMap {
            node_dofs: vec![],
            count: n,
        },
        col_ptr,
        row_idx,
        m: a.clone(),
        k: a.clone(),
        c: a.clone(),
        rayleigh_beta: 0.0,
        rayleigh_alpha: 0.0,
        c_base: a,
    }
}

/// Uniform in [−1, 1) from a fixed-seed xorshift (a nonzero state), so the values repeat
/// exactly (also the random inputs of other fe tests).
pub(crate) fn uniform(state: &mut u64) -> f64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    (*state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// Random SPD band matrices G Gᵀ (G lower band, diagonal in [2, 3)), every specialised
/// half-bandwidth and the general one, one to five columns.
#[test]
fn band_and_sparse_paths_agree_on_random_spd_band_matrices() {
    let mut state = 0x2545_F491_4F6C_DD1D_u64;
    for b in [0, 1, 2, 3, 4, 5, 6, 8, 13] {
        for n in [1, 2, b + 1, 3 * b + 7, 200] {
            let g: Vec<f64> = (0..n * (b + 1))
                .map(|k| {
                    let u = uniform(&mut state);
                    if k % (b + 1) == b {
                        2.5 + 0.5 * u
                    } else {
                        u
                    }
                })
                .collect();
            // G[i, i − t] = g[i (b + 1) + b − t]; zero above the band's start
            let gij = |i: usize, j: usize| {
                if j > i || i - j > b {
                    0.0
                } else {
                    g[i * (b + 1) + b - (i - j)]
                }
            };
            let sys = banded_system(n, b, |i, j| {
                (i.saturating_sub(b)..=j)
                    .map(|k| gij(i, k) * gij(j, k))
                    .sum()
            });
            let cols = 1 + n % 5;
            let rhs: Vec<f64> = (0..n * cols).map(|_| uniform(&mut state)).collect();
            let (xb, xs) = band_and_sparse(&sys, &sys.k, &rhs);
            let d = max_col_diff(&xb, &xs, n);
            assert!(d < 1e-12, "b = {b}, n = {n}: {d:e}");
            let fac = SpdFactor::new(&sys, &sys.k).unwrap();
            assert_eq!(fac.half_bandwidth(), Some(b.min(n.saturating_sub(1))));
        }
    }
}

/// An arrow matrix (dense last row and column) has half-bandwidth n − 1 but a sparse
/// factor of 2n − 1 entries: faer's path is chosen, and a wide but full band keeps the band.
#[test]
fn the_bandwidth_rule_picks_the_sparse_path_for_an_arrow() {
    let n = 50;
    let mut col_ptr = vec![0];
    let (mut row_idx, mut a) = (vec![], vec![]);
    for j in 0..n {
        let rows: Vec<usize> = if j + 1 < n {
            vec![j, n - 1]
        } else {
            (0..n).collect()
        };
        for i in rows {
            row_idx.push(i);
            a.push(if i == j { 4.0 * n as f64 } else { 1.0 });
        }
        col_ptr.push(row_idx.len());
    }
    let mut sys = banded_system(0, 0, |_, _| 0.0);
    sys.dofs.count = n;
    sys.col_ptr = col_ptr;
    sys.row_idx = row_idx;
    let mut f = SpdFactor::new(&sys, &a).unwrap();
    assert_eq!(f.half_bandwidth(), None, "{f:?}");
    let mut x = vec![1.0; n];
    f.solve_in_place(&mut x, 1);
    let mut r = vec![0.0; n];
    sys.matvec(&a, &x, &mut r);
    assert!(r.iter().all(|v| (v - 1.0).abs() < 1e-14), "{r:?}");

    let wide = banded_system(60, 20, |i, j| if i == j { 100.0 } else { 1.0 });
    let f = SpdFactor::new(&wide, &wide.k).unwrap();
    assert_eq!(f.half_bandwidth(), Some(20));
}

/// A broken diagonal is reported at its own DOF with the node and position, by the band
/// factor and both of faer's; a NaN too.
#[test]
fn names_the_failing_dof() {
    let mesh = Mesh::uniform(
        &[10.0],
        &[Support::Pinned, Support::Pinned],
        Section {
            ei: 1e6,
            mass: 10.0,
            damping: 0.0,
            beam: Default::default(),
        },
        5,
    );
    let sys = BridgeSystem::assemble(&mesh);
    // node 3 (x = 4 m): its deflection is equation 3 (node 1 keeps only its rotation)
    let d = sys.dofs.node_dofs[2][0].unwrap();
    assert_eq!(d, 3);
    let diag = (sys.col_ptr[d]..sys.col_ptr[d + 1])
        .find(|&k| sys.row_idx[k] == d)
        .unwrap();
    let mut a = sys.k.clone();
    a[diag] = -a[diag];
    for threshold in [
        SupernodalThreshold::FORCE_SIMPLICIAL,
        SupernodalThreshold::FORCE_SUPERNODAL,
    ] {
        let e = SpdFactor::with_threshold(&sys, &a, 1, threshold).unwrap_err();
        assert_eq!(e, FactorError::NotPositiveDefinite { dof: Some(d) });
        let msg = e.explain(&mesh, &sys);
        assert!(msg.contains("the deflection of node 3 (x = 4 m)"), "{msg}");
    }
    let e = SpdFactor::new(&sys, &a).unwrap_err();
    assert_eq!(e, FactorError::NotPositiveDefinite { dof: Some(d) });
    assert!(e
        .explain(&mesh, &sys)
        .contains("the deflection of node 3 (x = 4 m)"));
    a[diag] = f64::NAN;
    for e in [
        SpdFactor::new(&sys, &a).unwrap_err(),
        SpdFactor::sparse(&sys, &a, 1).unwrap_err(),
    ] {
        assert_eq!(e, FactorError::NonFinite { dof: d });
        assert!(e.explain(&mesh, &sys).contains("NaN"));
    }
}
