//! Natural frequencies and mode shapes of `K φ = ω² M φ`: shift-invert subspace iteration
//! (Bathe, *Finite Element Procedures*, 1996, §11.6) on the sparse Cholesky factor of K + σM for
//! up to about a quarter of the DOFs, a dense solve beyond that.
//!
//! Inverse iteration works on (K + σM)⁻¹M, whose dominant eigenvalues are the lowest modes, so
//! they converge to relative accuracy near machine precision — a dense eigensolver on the
//! Cholesky-reduced matrix loses digits in proportion to λ_max/λ₁ (~10⁹ for 100 elements), so
//! the dense path hands its lowest modes back to the subspace iteration to polish.
//! The negative shift −σ keeps K + σM positive definite when supports leave rigid-body modes.
//!
//! On fine meshes the rounded K + σM is itself wrong beyond ε(L/h)³ of its digits: every solve
//! is refined by conjugate gradients on the exact residual (`residual::ShiftedOperator`), the
//! Ritz basis is M-orthonormalised (the block's columns differ in size by (λ_q/λ₁)ᵏ after k
//! solves, which made the projected mass matrix indefinite from 41 modes of 200 DOFs on), and
//! ω² is the Rayleigh quotient with ∫EI(w'')² summed exactly.

use crate::error::{Result, VbiError};
use crate::fe::assembly::BridgeSystem;
use crate::fe::factor::SpdFactor;
use crate::fe::residual::ShiftedOperator;
use crate::model::mesh::Mesh;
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

/// Largest number of free DOFs for the dense eigen-solve (a few n × n matrices; about 20 s at
/// the limit).
pub const DENSE_MAX_DOFS: usize = 2000;

/// Columns of the subspace iteration for `p` modes of `n`.
fn block_size(p: usize, n: usize) -> usize {
    (2 * p).max(p + 8).min(n)
}

/// The subspace iteration serves `p` of `n` modes while its block fills at most half the
/// space; beyond that its convergence stalls and a dense solve costs no more.
fn subspace_fits(p: usize, n: usize) -> bool {
    2 * block_size(p, n) <= n
}

/// The most modes of `n` DOFs the subspace iteration serves.
pub fn subspace_max(n: usize) -> usize {
    (0..=n).rev().find(|&p| subspace_fits(p, n)).unwrap_or(0)
}

/// Lowest `params.count` modes of the assembled bridge: by subspace iteration while the block
/// fits in half the DOFs, else by a dense solve whose lowest, least accurate modes are then
/// polished by the subspace iteration. Any count up to the number of free DOFs.
pub fn solve(sys: &BridgeSystem, mesh: &Mesh, params: &ModeParams) -> Result<Modes> {
    params.validate()?;
    let n = sys.size();
    let p = params.count;
    if p > n {
        return Err(VbiError::Usage(format!(
            "{p} modes requested, but the mesh has {n} free DOFs: at most {n} modes"
        )));
    }
    if subspace_fits(p, n) {
        return subspace(sys, mesh, params, None);
    }
    if n > DENSE_MAX_DOFS {
        return Err(VbiError::Usage(format!(
            "{p} of {n} modes: more than about a quarter of the modes needs a dense eigen-solve, which vbi does up to {DENSE_MAX_DOFS} free DOFs; ask for at most {} modes, or use a coarser mesh",
            subspace_max(n)
        )));
    }
    dense(sys, mesh, params)
}

/// Relative energy error `rᵀA⁻¹r / xᵀAx` at which a shift-invert solve counts as exact; the
/// Rayleigh quotient of the solution is off by about as much.
const SOLVE_TOLERANCE: f64 = 1e-14;
/// The largest relative energy error accepted when the refinement stalls (it cannot go below
/// the rounding of the solution to doubles, about ε²(L/h)⁴: 1e-13 at 50,000 elements a span).
const SOLVE_ACCEPT: f64 = 1e-10;
/// Conjugate-gradient steps allowed per solve.
const SOLVE_STEPS: usize = 60;

/// Scratch of `refine`.
struct Refine {
    r: Vec<f64>,
    z: Vec<f64>,
    p: Vec<f64>,
    ap: Vec<f64>,
}

/// Make `x` (the plain Cholesky solution of A x = b) the solution of the exact A x = b: conjugate
/// gradients preconditioned by the Cholesky factor of the rounded A, with the products A p
/// formed exactly (`ShiftedOperator`). On coarse meshes the first residual already passes; on
/// fine ones (the rounded A is wrong in its digits beyond ε(L/h)³) a few steps are needed.
fn refine(
    factor: &mut SpdFactor,
    op: &mut ShiftedOperator,
    b: &[f64],
    x: &mut [f64],
    w: &mut Refine,
    mesh: &Mesh,
) -> Result<()> {
    let energy = dot(x, b);
    if energy == 0.0 {
        return Ok(());
    }
    op.residual(x, b, &mut w.r);
    w.z.copy_from_slice(&w.r);
    factor.solve_in_place(&mut w.z, 1);
    let mut rz = dot(&w.r, &w.z);
    if rz <= SOLVE_TOLERANCE * energy {
        return Ok(());
    }
    w.p.copy_from_slice(&w.z);
    for _ in 0..SOLVE_STEPS {
        op.apply(&w.p, &mut w.ap);
        let pap = dot(&w.p, &w.ap);
        if pap.is_nan() || pap <= 0.0 {
            break;
        }
        let alpha = rz / pap;
        for i in 0..x.len() {
            x[i] += alpha * w.p[i];
            w.r[i] -= alpha * w.ap[i];
        }
        w.z.copy_from_slice(&w.r);
        factor.solve_in_place(&mut w.z, 1);
        let next = dot(&w.r, &w.z);
        if next <= SOLVE_TOLERANCE * energy {
            break;
        }
        let beta = next / rz;
        rz = next;
        for i in 0..x.len() {
            w.p[i] = w.z[i] + beta * w.p[i];
        }
    }
    // the recurrence's residual drifts: judge the result by the true one
    op.residual(x, b, &mut w.r);
    w.z.copy_from_slice(&w.r);
    factor.solve_in_place(&mut w.z, 1);
    let err = dot(&w.r, &w.z) / energy;
    if err <= SOLVE_ACCEPT {
        return Ok(());
    }
    let (h, l) = (
        (0..mesh.element_count())
            .map(|e| mesh.element_length(e))
            .fold(f64::INFINITY, f64::min),
        mesh.length(),
    );
    Err(VbiError::Numerical(format!(
        "modal analysis: the mesh is too fine for double precision: K's entries grow as EI/h³ (h = {h:.3e} m over L = {l} m, conditioning ~(L/h)⁴ = {:.1e}), and the shift-invert solves stay {err:.1e} off in energy after {SOLVE_STEPS} refinement steps; use fewer elements (the frequencies converge as h⁴, so a few thousand per span are exact to 1e-12)",
        (l / h).powi(4)
    )))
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
fn orient(sys: &BridgeSystem, s: &mut [f64]) {
    let big = s
        .iter()
        .enumerate()
        .filter(|(i, _)| is_deflection(sys, *i))
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        .map_or(1.0, |(_, v)| v.signum());
    s.iter_mut().for_each(|v| *v *= big);
}

/// Shift-invert subspace iteration for `params.count` modes, started from `start` (column-major
/// n × k, k ≤ the block size) and random vectors.
fn subspace(
    sys: &BridgeSystem,
    mesh: &Mesh,
    params: &ModeParams,
    start: Option<&[f64]>,
) -> Result<Modes> {
    let n = sys.size();
    let p = params.count;
    let q = block_size(p, n);
    // Shift of the order of the fundamental of a free–free beam over the whole length.
    let sigma = shift(mesh);
    let a = sys.combine(&[(1.0, &sys.k), (sigma, &sys.m)]);
    let mut factor = SpdFactor::new(sys, &a).map_err(|e| {
        VbiError::Numerical(format!(
            "modal analysis: K + σM is not positive definite {}",
            e.explain(mesh, sys)
        ))
    })?;
    let mut op = ShiftedOperator::new(sys, mesh, sigma);

    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut x = vec![0.0; n * q];
    for v in x.iter_mut() {
        *v = rng.next();
    }
    if let Some(s) = start {
        let k = s.len().min(n * q);
        x[..k].copy_from_slice(&s[..k]);
    }
    let mut y = vec![0.0; n * q];
    let mut mx = vec![0.0; n * q];
    let mut my = vec![0.0; n];
    let mut w = Refine {
        r: vec![0.0; n],
        z: vec![0.0; n],
        p: vec![0.0; n],
        ap: vec![0.0; n],
    };
    let mut prev = vec![f64::INFINITY; p];
    let mut rq = vec![0.0; p];
    // Rayleigh quotients jitter by the solves' floor ε²(L/h)⁴: no tighter test than 10 times it
    let h = (0..mesh.element_count())
        .map(|e| mesh.element_length(e))
        .fold(f64::INFINITY, f64::min);
    let tol = params
        .tolerance
        .max(10.0 * (f64::EPSILON * (mesh.length() / h).powi(2)).powi(2));
    for it in 1..=params.max_iterations {
        // Y = M X, then X̄ = (K + σM)⁻¹ Y, each column refined to the exact operator
        for j in 0..q {
            sys.matvec(&sys.m, &x[j * n..(j + 1) * n], &mut y[j * n..(j + 1) * n]);
        }
        x.copy_from_slice(&y);
        factor.solve_in_place(&mut x, q);
        for j in 0..q {
            let c = j * n..(j + 1) * n;
            refine(&mut factor, &mut op, &y[c.clone()], &mut x[c], &mut w, mesh)?;
        }
        // An M-orthonormal basis of span X̄: the columns of X̄ differ in size by up to
        // (λ_q/λ_1)ⁿ, so their raw Gram matrix would not be positive definite in floating point.
        m_orthonormalize(sys, &mut x, &mut mx, q, &mut rng);
        // projections K̂ = X̄ᵀ(K + σM)X̄ (the products exact), M̂ = X̄ᵀ M X̄ (≈ I)
        for j in 0..q {
            op.apply(&x[j * n..(j + 1) * n], &mut y[j * n..(j + 1) * n]);
        }
        let mut kh = DMatrix::<f64>::zeros(q, q);
        let mut mh = DMatrix::<f64>::zeros(q, q);
        for j in 0..q {
            for i in 0..=j {
                let xi = &x[i * n..(i + 1) * n];
                let kij = 0.5
                    * (dot(xi, &y[j * n..(j + 1) * n])
                        + dot(&x[j * n..(j + 1) * n], &y[i * n..(i + 1) * n]));
                let mij = dot(xi, &mx[j * n..(j + 1) * n]);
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
    Err(VbiError::Numerical(format!(
        "modal analysis: subspace iteration did not converge in {} iterations",
        params.max_iterations
    )))
}

/// Below this fraction of the largest eigenvalue a dense solve's mode is polished: its error
/// is about (ε λ_max/λ)² relative, so it stays under 1e-14 above the threshold.
const POLISH_BELOW: f64 = 1e7 * f64::EPSILON;

/// All modes at once: K φ = λ M φ reduced with M's Cholesky factor L to the dense symmetric
/// L⁻¹ K L⁻ᵀ z = λ z, φ = L⁻ᵀ z. The reduced matrix spans λ₁…λ_max, so its lowest modes come out
/// with relative errors near ε λ_max/λ; those below `POLISH_BELOW` λ_max are recomputed by the
/// subspace iteration, started from the dense vectors.
fn dense(sys: &BridgeSystem, mesh: &Mesh, params: &ModeParams) -> Result<Modes> {
    let n = sys.size();
    let p = params.count;
    let mut kd = DMatrix::<f64>::zeros(n, n);
    let mut md = DMatrix::<f64>::zeros(n, n);
    for j in 0..n {
        for q in sys.col_ptr[j]..sys.col_ptr[j + 1] {
            let i = sys.row_idx[q];
            kd[(i, j)] = sys.k[q];
            md[(i, j)] = sys.m[q];
        }
    }
    let chol = md.cholesky().ok_or_else(|| {
        VbiError::Numerical(format!(
            "modal analysis: the mass matrix is not positive definite (a massless part of the deck?), which the dense eigen-solve for more than a quarter of the modes needs; ask for at most {} modes",
            subspace_max(n)
        ))
    })?;
    let l = chol.l();
    drop(chol);
    // C = L⁻¹ K L⁻ᵀ by two triangular solves
    if !l.solve_lower_triangular_mut(&mut kd) {
        return Err(VbiError::Numerical(
            "modal analysis: singular mass factor".into(),
        ));
    }
    kd.transpose_mut();
    l.solve_lower_triangular_mut(&mut kd);
    let c = (&kd + kd.transpose()) * 0.5;
    drop(kd);
    // nalgebra's implicit symmetric QR (faer 0.24's eigenvectors path returned eigenvalues off
    // by ~1e-6 relative on these matrices, its eigenvalue-only path did not)
    let eig = c.symmetric_eigen();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let lambda: Vec<f64> = order.iter().map(|&i| eig.eigenvalues[i]).collect();
    let mut z = DMatrix::<f64>::zeros(n, p);
    for (j, &i) in order.iter().take(p).enumerate() {
        z.set_column(j, &eig.eigenvectors.column(i));
    }
    drop(eig);
    // Φ = L⁻ᵀ Z
    l.transpose().solve_upper_triangular_mut(&mut z);
    let phi = z;
    let op = ShiftedOperator::new(sys, mesh, 0.0);
    let mut mv = vec![0.0; n];
    let mut omega2 = Vec::with_capacity(p);
    let mut shapes = Vec::with_capacity(p);
    for k in 0..p {
        let mut s: Vec<f64> = phi.column(k).iter().copied().collect();
        sys.matvec(&sys.m, &s, &mut mv);
        let norm = dot(&s, &mv).sqrt();
        s.iter_mut().for_each(|v| *v /= norm);
        orient(sys, &mut s);
        omega2.push(op.stiffness_form(&s));
        shapes.push(s);
    }
    let top = lambda[n - 1].max(f64::MIN_POSITIVE);
    let sigma = shift(mesh);
    let mut polish = (0..p)
        .take_while(|&k| lambda[k].max(0.0) + sigma < POLISH_BELOW * top)
        .count();
    // keep a (nearly) repeated eigenvalue on one side of the seam
    while polish > 0 && polish < p && omega2[polish] - omega2[polish - 1] <= 1e-6 * omega2[polish] {
        polish += 1;
    }
    if polish > 0 && subspace_fits(polish, n) {
        let q = block_size(polish, n);
        let start: Vec<f64> = shapes[..q.min(p)].concat();
        let fine = subspace(
            sys,
            mesh,
            &ModeParams {
                count: polish,
                ..*params
            },
            Some(&start),
        )?;
        omega2[..polish].copy_from_slice(&fine.omega2);
        for (s, f) in shapes.iter_mut().zip(fine.shapes) {
            *s = f;
        }
    }
    Ok(Modes {
        omega2,
        shapes,
        iterations: 1,
    })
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
    let closed = crate::reference::closed_form::frequencies_hz(mesh, modes.omega2.len());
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
