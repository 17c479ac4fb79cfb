//! Natural frequencies and mode shapes of `K φ = ω² M φ` by shift-invert subspace iteration
//! (Bathe, *Finite Element Procedures*, 1996, §11.6) on the sparse Cholesky factor of K + σM.
//!
//! Inverse iteration works on (K + σM)⁻¹M, whose dominant eigenvalues are the lowest modes, so
//! they converge to relative accuracy near machine precision — a dense eigensolver on the
//! Cholesky-reduced matrix would lose digits in proportion to λ_max/λ₁ (~10⁹ for 100 elements).
//! The negative shift −σ keeps K + σM positive definite when supports leave rigid-body modes.

use crate::assembly::BridgeSystem;
use crate::error::{Result, VbiError};
use crate::factor::SpdFactor;
use crate::mesh::Mesh;
use nalgebra::DMatrix;

/// Settings of the subspace iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeParams {
    /// number of modes wanted
    pub count: usize,
    /// relative change of every wanted eigenvalue between iterations that counts as converged
    pub tolerance: f64,
    pub max_iterations: usize,
}

impl Default for ModeParams {
    fn default() -> Self {
        ModeParams {
            count: 10,
            tolerance: 1e-12,
            max_iterations: 500,
        }
    }
}

impl ModeParams {
    pub fn validate(&self) -> Result<()> {
        if self.count == 0 {
            return Err(VbiError::Usage("--count must be at least 1".into()));
        }
        if !(self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(VbiError::Usage(format!(
                "mode tolerance {} must lie in (0, 1)",
                self.tolerance
            )));
        }
        Ok(())
    }
}

/// The lowest modes: ω² ascending and M-normalised shapes over the free DOFs.
#[derive(Debug, Clone)]
pub struct Modes {
    /// ω², rad²/s² (rigid-body modes come out as round-off around 0)
    pub omega2: Vec<f64>,
    /// shapes[k] has one entry per free DOF, φᵀMφ = 1
    pub shapes: Vec<Vec<f64>>,
    pub iterations: usize,
}

impl Modes {
    pub fn frequency_hz(&self, k: usize) -> f64 {
        self.omega2[k].max(0.0).sqrt() / (2.0 * std::f64::consts::PI)
    }

    pub fn omega(&self, k: usize) -> f64 {
        self.omega2[k].max(0.0).sqrt()
    }
}

/// Lowest `params.count` modes of the assembled bridge.
pub fn solve(sys: &BridgeSystem, mesh: &Mesh, params: &ModeParams) -> Result<Modes> {
    params.validate()?;
    let n = sys.size();
    let p = params.count.min(n);
    let q = (2 * p).max(p + 8).min(n);
    // Shift of the order of the fundamental of a free–free beam over the whole length.
    let sigma = shift(mesh);
    let a = sys.combine(&[(1.0, &sys.k), (sigma, &sys.m)]);
    let mut factor = SpdFactor::new(sys, &a).map_err(|e| {
        VbiError::Numerical(format!(
            "modal analysis: K + σM is not positive definite {}",
            e.explain(mesh, sys)
        ))
    })?;

    // Starting vectors from a fixed-seed generator, so results repeat exactly.
    let mut rng = 0x9E37_79B9_7F4A_7C15_u64;
    let mut x = vec![0.0; n * q];
    for v in x.iter_mut() {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        *v = (rng >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
    }
    let mut y = vec![0.0; n * q];
    let mut my = vec![0.0; n];
    let mut prev = vec![f64::INFINITY; p];
    let mut rq = vec![0.0; p];
    for it in 1..=params.max_iterations {
        // Y = M X, then X̄ = (K + σM)⁻¹ Y
        for j in 0..q {
            sys.matvec(&sys.m, &x[j * n..(j + 1) * n], &mut y[j * n..(j + 1) * n]);
        }
        x.copy_from_slice(&y);
        factor.solve_in_place(&mut x, q);
        // projections K̂ = X̄ᵀ(K + σM)X̄ = X̄ᵀY, M̂ = X̄ᵀ M X̄
        let mut kh = DMatrix::<f64>::zeros(q, q);
        let mut mh = DMatrix::<f64>::zeros(q, q);
        for j in 0..q {
            sys.matvec(&sys.m, &x[j * n..(j + 1) * n], &mut my);
            for i in 0..=j {
                let xi = &x[i * n..(i + 1) * n];
                let kij = dot(xi, &y[j * n..(j + 1) * n]);
                let mij = dot(xi, &my);
                kh[(i, j)] = kij;
                kh[(j, i)] = kij;
                mh[(i, j)] = mij;
                mh[(j, i)] = mij;
            }
        }
        let (_, vecs) = generalized_eigen(&kh, &mh)?;
        // X = X̄ Q (M-orthonormal Ritz vectors)
        y.iter_mut().for_each(|v| *v = 0.0);
        for j in 0..q {
            for k in 0..q {
                let c = vecs[(k, j)];
                if c != 0.0 {
                    let (src, dst) = (k * n, j * n);
                    for r in 0..n {
                        y[dst + r] += c * x[src + r];
                    }
                }
            }
        }
        std::mem::swap(&mut x, &mut y);
        // Convergence on the Rayleigh quotients of the Ritz vectors, formed element by element.
        for k in 0..p {
            let xk = &x[k * n..(k + 1) * n];
            sys.matvec(&sys.m, xk, &mut my);
            rq[k] = sys.stiffness_form(mesh, xk) / dot(xk, &my);
        }
        let converged =
            (0..p).all(|k| (rq[k] - prev[k]).abs() <= params.tolerance * rq[k].abs().max(sigma));
        prev.copy_from_slice(&rq);
        if converged || q == n && it > 3 {
            let mut shapes = Vec::with_capacity(p);
            for k in 0..p {
                let mut s = x[k * n..(k + 1) * n].to_vec();
                // sign: the largest deflection entry positive
                let big = s
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| is_deflection(sys, *i))
                    .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
                    .map_or(1.0, |(_, v)| v.signum());
                s.iter_mut().for_each(|v| *v *= big);
                shapes.push(s);
            }
            // ω² from the Rayleigh quotient φᵀKφ/φᵀMφ: second order in the vector's error, and
            // (formed element-wise) free of the ε·(L/h)⁴ round-off of K φ or of (K + σM)⁻¹.
            let omega2 = rq.clone();
            return Ok(Modes {
                omega2,
                shapes,
                iterations: it,
            });
        }
    }
    Err(VbiError::Numerical(format!(
        "modal analysis: subspace iteration did not converge in {} iterations",
        params.max_iterations
    )))
}

/// σ = EI/(ρ L⁴) from the stiffest-per-mass section and the total length: the shifted spectrum
/// starts at σ, far below the first elastic eigenvalue (≥ 22.4² σ for free–free, π⁴ σ pinned).
fn shift(mesh: &Mesh) -> f64 {
    let l = mesh.length();
    let r = mesh
        .sections
        .iter()
        .map(|s| s.ei / s.mass)
        .fold(f64::INFINITY, f64::min);
    r / (l * l * l * l)
}

fn is_deflection(sys: &BridgeSystem, dof: usize) -> bool {
    sys.dofs.node_dofs.iter().any(|d| d[0] == Some(dof))
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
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

/// One row of the `vbi modes` table.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeRow {
    pub mode: usize,
    pub frequency_hz: f64,
    pub closed_form_hz: Option<f64>,
    /// (FE − closed form)/closed form; `None` where there is no closed form or it is 0 Hz
    pub relative_error: Option<f64>,
}

/// FE frequencies beside the closed form where one exists.
pub fn frequency_table(
    sys: &BridgeSystem,
    mesh: &Mesh,
    params: &ModeParams,
) -> Result<(Modes, Vec<ModeRow>)> {
    let modes = solve(sys, mesh, params)?;
    let closed = crate::closed_form::frequencies_hz(mesh, modes.omega2.len());
    let rows = (0..modes.omega2.len())
        .map(|k| {
            let f = modes.frequency_hz(k);
            let c = closed.as_ref().map(|c| c[k]);
            ModeRow {
                mode: k + 1,
                frequency_hz: f,
                closed_form_hz: c,
                relative_error: c.filter(|&c| c > 0.0).map(|c| (f - c) / c),
            }
        })
        .collect();
    Ok((modes, rows))
}

/// Mode-shape deflections at every node (zero on constrained DOFs).
pub fn nodal_deflections(sys: &BridgeSystem, shape: &[f64]) -> Vec<f64> {
    sys.dofs
        .node_dofs
        .iter()
        .map(|d| d[0].map_or(0.0, |i| shape[i]))
        .collect()
}
