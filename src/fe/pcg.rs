//! Preconditioned conjugate gradients on the bridge's element equations: A x = b with the
//! residual and the products A p taken element by element (the deformation form of
//! `BridgeSystem::internal_force` for statics) and the band LDLᵀ (or sparse) factor of the
//! rounded, assembled A as the preconditioner.
//!
//! The factor of a beam's K is the exact factor of K + E with E of order ε|K|: on the smooth,
//! slow modes E is a relative error of about 1e-17 (L/h)⁴ (9 % at 10,000 elements over 100 m),
//! on the rest it is negligible. Stationary refinement, u += P⁻¹(b − A u), shrinks the error by
//! that factor per correction and diverges once it passes 1; CG on P⁻¹A, whose spectrum is one
//! tight cluster at 1 plus a few outliers from those slow modes, removes an outlier an iteration
//! and converges however large E's action on them is, as long as P stays positive definite
//! (Saad 2003, §9.2; Higham 2002, §12.1 for the stationary contraction). With the products
//! element by element, the recurrence residual is that of the element equations, not of the
//! rounded, assembled K.

use crate::fe::factor::SpdFactor;

/// Why a PCG solve stopped without meeting its tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PcgFailure {
    /// pᵀAp ≤ 0 or not finite: the operator (or the preconditioner) is not positive definite
    /// to working precision
    Indefinite,
    /// the iterations spent; the last correction relative to |x|
    NoConvergence { last: f64 },
}

/// `out = b − A x`, called as (x, b, out).
pub type Residual<'o> = dyn FnMut(&[f64], &[f64], &mut [f64]) + 'o;

/// The operators of one solve: the exact residual, and a cheaper product for the inner
/// iterations with its relative accuracy.
pub struct Operators<'o> {
    /// `out = b − A x` (x, b, out) as accurately as the solution is wanted: the deformation
    /// form (`BridgeSystem::internal_force`) or double-double (`residual::ShiftedOperator`)
    pub exact: &'o mut Residual<'o>,
    /// `out = A x` in double precision, relative error at most `eta` on the slow modes
    pub fast: &'o mut dyn FnMut(&[f64], &mut [f64]),
    /// the fast product's relative accuracy (e.g. the deformation form's ε (L/h)² floor)
    pub eta: f64,
}

/// The vectors of one PCG solve, sized once: nothing is allocated per solve.
#[derive(Debug, Clone)]
pub struct Pcg {
    r: Vec<f64>,
    z: Vec<f64>,
    p: Vec<f64>,
    q: Vec<f64>,
    d: Vec<f64>,
}

/// A solve stops when a correction is below this many ulps of |x| whatever the tolerance
/// asked for: x itself is rounded to ε|x| at every update, so smaller corrections are noise.
const NOISE_ULPS: f64 = 4.0;
/// Outer passes (an exact residual each) a solve may take.
const MAX_PASSES: usize = 12;

impl Pcg {
    pub fn new(n: usize) -> Pcg {
        Pcg {
            r: vec![0.0; n],
            z: vec![0.0; n],
            p: vec![0.0; n],
            q: vec![0.0; n],
            d: vec![0.0; n],
        }
    }

    /// Refine `x` (a starting guess: a first factor solve, or the solution of a nearby load)
    /// towards A x = b until the error left is below about `tol` |x|∞. Each pass takes the
    /// exact residual r = b − A x and solves A d = r by PCG with the fast product, until a
    /// CG correction is below `tol` |x|; the fast product's error leaves d wrong by about
    /// η |d|, so the solve ends once η |d|∞ ≤ `tol` |x|∞ (one pass from a good guess; a few
    /// from a first solve the factor got badly wrong). Returns the CG iterations taken over
    /// every pass (0 for b = 0). Allocates nothing.
    pub fn solve(
        &mut self,
        ops: &mut Operators,
        factor: &mut SpdFactor,
        b: &[f64],
        x: &mut [f64],
        tol: f64,
        max_iterations: usize,
    ) -> Result<usize, PcgFailure> {
        if b.iter().all(|&v| v == 0.0) {
            x.iter_mut().for_each(|v| *v = 0.0);
            return Ok(0);
        }
        let tol = tol.max(NOISE_ULPS * f64::EPSILON);
        let mut iterations = 0;
        let mut last = f64::INFINITY;
        for _ in 0..MAX_PASSES {
            (ops.exact)(x, b, &mut self.r);
            let (k, dn) = self.inner(ops, factor, x, tol, max_iterations - iterations)?;
            iterations += k;
            for (xi, di) in x.iter_mut().zip(&self.d) {
                *xi += di;
            }
            let xn = max_abs(x);
            last = if xn > 0.0 { dn / xn } else { 0.0 };
            if ops.eta * last <= tol || dn == 0.0 {
                return Ok(iterations);
            }
            if iterations >= max_iterations {
                break;
            }
        }
        Err(PcgFailure::NoConvergence { last })
    }

    /// PCG on A d = r (r in `self.r`) from d = 0 with the fast product, until a correction is
    /// below `tol` |x + d|∞. Returns the iterations and |d|∞.
    fn inner(
        &mut self,
        ops: &mut Operators,
        factor: &mut SpdFactor,
        x: &[f64],
        tol: f64,
        max_iterations: usize,
    ) -> Result<(usize, f64), PcgFailure> {
        let Pcg { r, z, p, q, d } = self;
        d.iter_mut().for_each(|v| *v = 0.0);
        z.copy_from_slice(r);
        factor.solve_in_place(z, 1);
        p.copy_from_slice(z);
        let mut rz = dot(r, z);
        let mut last = f64::INFINITY;
        for k in 0..max_iterations {
            (ops.fast)(p, q);
            let pq = dot(p, q);
            if pq.is_nan() || pq <= 0.0 || !rz.is_finite() {
                // r = 0 exactly: nothing to correct
                if rz == 0.0 {
                    return Ok((k, 0.0));
                }
                return Err(PcgFailure::Indefinite);
            }
            let alpha = rz / pq;
            let (mut step, mut norm, mut dn) = (0.0f64, 0.0f64, 0.0f64);
            for i in 0..d.len() {
                let s = alpha * p[i];
                d[i] += s;
                r[i] -= alpha * q[i];
                step = step.max(s.abs());
                norm = norm.max((x[i] + d[i]).abs());
                dn = dn.max(d[i].abs());
            }
            last = if norm > 0.0 { step / norm } else { 0.0 };
            if last <= tol {
                return Ok((k + 1, dn));
            }
            z.copy_from_slice(r);
            factor.solve_in_place(z, 1);
            let rz_new = dot(r, z);
            let beta = rz_new / rz;
            rz = rz_new;
            for i in 0..p.len() {
                p[i] = z[i] + beta * p[i];
            }
        }
        Err(PcgFailure::NoConvergence { last })
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, x| a.max(x.abs()))
}
