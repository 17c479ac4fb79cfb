//! Shift-invert subspace iteration on (K + σM)⁻¹M (Bathe 1996, §11.6): each solve refined by
//! conjugate gradients on the exact residual, the Ritz basis M-orthonormalised, ω² the
//! Rayleigh quotient with ∫EI(w″)² summed exactly (see `fe::modes`).

use super::cluster::{block_size, plan};
use super::refined_solve::RefinedSolve;
use super::{ModeParams, Modes};
use crate::error::{Result, VbiError};
use crate::fe::assembly::BridgeSystem;
use crate::fe::factor::BLOCK_COLUMNS;
use crate::fe::residual::ShiftedOperator;
use crate::model::mesh::Mesh;
use nalgebra::DMatrix;

/// The subspace iteration serves `p` of `n` modes while its block fills at most half the
/// space; beyond that its convergence stalls and a dense solve costs no more.
pub(super) fn subspace_fits(p: usize, n: usize) -> bool {
    2 * block_size(p, n) <= n
}

/// Shift-invert subspace iteration for `params.count` modes, started from `start` (column-major
/// n × k, k ≤ the block size) and random vectors.
pub(super) fn subspace(
    sys: &BridgeSystem,
    mesh: &Mesh,
    params: &ModeParams,
    start: Option<&[f64]>,
) -> Result<Modes> {
    let n = sys.size();
    let p = params.count;
    // Shift of the order of the fundamental of a free–free beam over the whole length, or
    // just below a cluster of the lowest eigenvalues, with a block to match (`cluster`).
    let plan = plan(sys, mesh, p, params);
    let (q, sigma) = (plan.q, plan.sigma);
    let mut solver = RefinedSolve::new(sys, mesh, sigma, BLOCK_COLUMNS)?;
    let mut op = ShiftedOperator::new(sys, mesh, sigma);

    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut x: Vec<f64> = (0..n * q).map(|_| rng.next()).collect();
    if let Some(s) = start {
        let k = s.len().min(n * q);
        x[..k].copy_from_slice(&s[..k]);
    }
    let mut y = vec![0.0; n * q];
    let mut mx = vec![0.0; n * q];
    let mut my = vec![0.0; n];
    let mut strains = if solver.shifted() {
        vec![[0.0; 3]; q * op.element_count()]
    } else {
        Vec::new()
    };
    let mut prev = vec![f64::INFINITY; p];
    let mut rq = vec![0.0; p];
    // Rayleigh quotients jitter by the solves' floor ε²(L/h)⁴: no tighter test than 10 times it
    let h = mesh.shortest_element();
    let tol = params
        .tolerance
        .max(10.0 * (f64::EPSILON * (mesh.length() / h).powi(2)).powi(2));
    for it in 1..=params.max_iterations {
        // Y = M X, then X̄ = (K + σM)⁻¹ Y, each column refined to the exact operator
        for j in 0..q {
            sys.matvec(&sys.m, &x[j * n..(j + 1) * n], &mut y[j * n..(j + 1) * n]);
        }
        x.copy_from_slice(&y);
        solver.first_solve(&mut x, q);
        for j in 0..q {
            let c = j * n..(j + 1) * n;
            solver.refine(&mut op, &y[c.clone()], &mut x[c])?;
        }
        // An M-orthonormal basis of span X̄: the columns of X̄ differ in size by up to
        // (λ_q/λ_1)ⁿ, so their raw Gram matrix would not be positive definite in floating point.
        m_orthonormalize(sys, &mut x, &mut mx, q, &mut rng);
        // projections K̂ = X̄ᵀ(K + σM)X̄ (the products exact), M̂ = X̄ᵀ M X̄ (≈ I); past
        // `SHIFTED_ABOVE` K̂ from the strains (`ShiftedOperator::strain_product`)
        let kh = if solver.shifted() {
            strain_projection(&op, &x, &mx, n, sigma, &mut strains)
        } else {
            for j in 0..q {
                op.apply(&x[j * n..(j + 1) * n], &mut y[j * n..(j + 1) * n]);
            }
            project(&x, &y, n, true)
        };
        let mh = project(&x, &mx, n, false);
        let (_, vecs) = generalized_eigen(&kh, &mh)?;
        // X = X̄ Q (M-orthonormal Ritz vectors)
        rotate(&x, &vecs, n, &mut y);
        std::mem::swap(&mut x, &mut y);
        // Convergence on the Rayleigh quotients of the Ritz vectors, K φ formed exactly.
        for k in 0..p {
            let xk = &x[k * n..(k + 1) * n];
            sys.matvec(&sys.m, xk, &mut my);
            let mm = dot(xk, &my);
            rq[k] = op.stiffness_form(xk) / mm;
        }
        let converged = (0..p).all(|k| (rq[k] - prev[k]).abs() <= tol * rq[k].abs().max(sigma));
        prev.copy_from_slice(&rq);
        if converged {
            let shapes = (0..p)
                .map(|k| {
                    let mut s = x[k * n..(k + 1) * n].to_vec();
                    orient(sys, &mut s);
                    s
                })
                .collect();
            // ω² from the Rayleigh quotient φᵀKφ/φᵀMφ: second order in the vector's error, and
            // (K φ formed element by element, exactly) free of the ε·(L/h)⁴ round-off of an
            // assembled product.
            return Ok(Modes {
                omega2: rq,
                shapes,
                iterations: it,
            });
        }
    }
    let why = match plan.cluster {
        Some(c) => format!(
            ", although shifted to the cluster of {c} nearly equal frequencies at mode {p} (equal spans?) with {q} vectors; ask for fewer modes"
        ),
        None => String::new(),
    };
    Err(VbiError::Numerical(format!(
        "modal analysis: the subspace iteration for {p} modes did not converge in {} iterations{why}",
        params.max_iterations
    )))
}

/// The projection X̄ᵀY of the q columns (length n) of `x` and `y`: P̂ᵢⱼ = xᵢ·yⱼ, averaged with
/// xⱼ·yᵢ when `symmetrise` (Y = A X̄ with A symmetric, the two differing by round-off).
fn project(x: &[f64], y: &[f64], n: usize, symmetrise: bool) -> DMatrix<f64> {
    let q = x.len() / n;
    let mut p = DMatrix::<f64>::zeros(q, q);
    for j in 0..q {
        for i in 0..=j {
            let xi = &x[i * n..(i + 1) * n];
            let pij = if symmetrise {
                0.5 * (dot(xi, &y[j * n..(j + 1) * n])
                    + dot(&x[j * n..(j + 1) * n], &y[i * n..(i + 1) * n]))
            } else {
                dot(xi, &y[j * n..(j + 1) * n])
            };
            p[(i, j)] = pij;
            p[(j, i)] = pij;
        }
    }
    p
}

/// X̄ᵀ(K + σM)X̄ with xᵢᵀKxⱼ from the columns' strains, summed exactly, and M X̄ in `mx`;
/// `strains` holds one record of the elements per column.
fn strain_projection(
    op: &ShiftedOperator,
    x: &[f64],
    mx: &[f64],
    n: usize,
    sigma: f64,
    strains: &mut [[f64; 3]],
) -> DMatrix<f64> {
    let ne = op.element_count();
    let q = x.len() / n;
    for (col, s) in x.chunks_exact(n).zip(strains.chunks_exact_mut(ne)) {
        op.strains(col, s);
    }
    let mut p = DMatrix::<f64>::zeros(q, q);
    for i in 0..q {
        let (xi, si) = (&x[i * n..(i + 1) * n], &strains[i * ne..(i + 1) * ne]);
        for j in 0..=i {
            let (xj, sj) = (&x[j * n..(j + 1) * n], &strains[j * ne..(j + 1) * ne]);
            let mass = 0.5 * (dot(xi, &mx[j * n..(j + 1) * n]) + dot(xj, &mx[i * n..(i + 1) * n]));
            let pij = op.strain_product(xi, si, xj, sj) + sigma * mass;
            p[(i, j)] = pij;
            p[(j, i)] = pij;
        }
    }
    p
}

/// `out` = X̄ Q for the q columns (length n) of `x`.
fn rotate(x: &[f64], vecs: &DMatrix<f64>, n: usize, out: &mut [f64]) {
    let q = vecs.ncols();
    out.iter_mut().for_each(|v| *v = 0.0);
    for j in 0..q {
        for k in 0..q {
            let c = vecs[(k, j)];
            if c != 0.0 {
                let (src, dst) = (k * n, j * n);
                for r in 0..n {
                    out[dst + r] += c * x[src + r];
                }
            }
        }
    }
}

/// M-orthonormalise the `q` columns of `x` in place (classical Gram–Schmidt, twice), leaving
/// M x in `mx`; a column that falls into the span of the earlier ones is redrawn at random.
fn m_orthonormalize(sys: &BridgeSystem, x: &mut [f64], mx: &mut [f64], q: usize, rng: &mut Rng) {
    let n = sys.size();
    for j in 0..q {
        let (xs, xt) = x.split_at_mut(j * n);
        let (ms, mt) = mx.split_at_mut(j * n);
        let (xj, mj) = (&mut xt[..n], &mut mt[..n]);
        for _attempt in 0..4 {
            sys.matvec(&sys.m, xj, mj);
            let before = dot(xj, mj).sqrt();
            for _pass in 0..2 {
                for i in 0..j {
                    let c = dot(&ms[i * n..(i + 1) * n], xj);
                    for (v, u) in xj.iter_mut().zip(&xs[i * n..(i + 1) * n]) {
                        *v -= c * u;
                    }
                }
            }
            sys.matvec(&sys.m, xj, mj);
            let norm = dot(xj, mj).sqrt();
            if norm.is_finite() && norm > 1e-13 * before {
                xj.iter_mut().for_each(|v| *v /= norm);
                mj.iter_mut().for_each(|v| *v /= norm);
                break;
            }
            xj.iter_mut().for_each(|v| *v = rng.next());
        }
    }
}

/// Fixed-seed xorshift generator, so results repeat exactly.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        let r = &mut self.0;
        *r ^= *r << 13;
        *r ^= *r >> 7;
        *r ^= *r << 17;
        (*r >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

/// Sign of a shape: its largest deflection entry positive.
pub(super) fn orient(sys: &BridgeSystem, s: &mut [f64]) {
    // which DOFs are deflections, once (asking per DOF made this O(n²))
    let mut deflection = vec![false; s.len()];
    for d in sys.dofs.node_dofs.iter().filter_map(|d| d[0]) {
        deflection[d] = true;
    }
    let big = s
        .iter()
        .enumerate()
        .filter(|(i, _)| deflection[*i])
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        .map_or(1.0, |(_, v)| v.signum());
    s.iter_mut().for_each(|v| *v *= big);
}

pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Solve K̂ q = λ M̂ q (small, dense, symmetric) by Cholesky reduction; ascending λ,
/// M̂-orthonormal vectors.
fn generalized_eigen(k: &DMatrix<f64>, m: &DMatrix<f64>) -> Result<(Vec<f64>, DMatrix<f64>)> {
    let q = k.nrows();
    let chol = m.clone().cholesky().ok_or_else(|| {
        VbiError::Numerical("modal analysis: projected mass matrix is not positive definite".into())
    })?;
    let l = chol.l();
    let linv = l
        .clone()
        .try_inverse()
        .ok_or_else(|| VbiError::Numerical("modal analysis: singular projected mass".into()))?;
    let c = &linv * k * linv.transpose();
    let c = (&c + c.transpose()) * 0.5;
    let eig = c.symmetric_eigen();
    let mut order: Vec<usize> = (0..q).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let vals = order.iter().map(|&i| eig.eigenvalues[i]).collect();
    let z = linv.transpose() * &eig.eigenvectors;
    let mut v = DMatrix::<f64>::zeros(q, q);
    for (j, &i) in order.iter().enumerate() {
        v.set_column(j, &z.column(i));
    }
    Ok((vals, v))
}
