//! The shift-invert solves of the subspace iteration, (K + σM) x = b, refined to the exact
//! element equations by conjugate gradients preconditioned with a band factor.
//!
//! Up to `conditioning::SHIFTED_ABOVE` the factor is that of K + σM itself and the products are
//! double-double on the element matrices (`residual::ShiftedOperator`); the first residual
//! usually passes. Past it (L/h > 15,000) the rounded K + σM is wrong by more than itself on
//! the slow modes (its first-solve error is about 1e-17 (L/h)⁴), so the preconditioner is the
//! factor of K + σ′M with σ′ = ε max Kᵢᵢ/Mᵢᵢ, the statics' shift, and the products are K in
//! deformation form (`BridgeSystem::internal_force`, rigid motions force-free) plus σM: as
//! exact on smooth vectors and a third of the cost (measured at 100,000 elements, 3 modes:
//! 13 s against 41 s, the same frequencies to 1e-13).
//!
//! Each pass takes the true residual and runs CG from it: the recurrence's residual drifts
//! from the true one by about ε times the largest iterate it passed through (measured at
//! 100,000 elements: recurrence 7e-15, true 1e-10 after one pass; 6.5e-12 after two).

use crate::error::{Result, VbiError};
use crate::fe::assembly::BridgeSystem;
use crate::fe::conditioning;
use crate::fe::factor::{factor_bridge, SpdFactor};
use crate::fe::residual::ShiftedOperator;
use crate::model::mesh::Mesh;

/// Relative energy error `rᵀP⁻¹r / xᵀb` at which a solve counts as exact; the Rayleigh
/// quotient of the solution is off by about as much.
const SOLVE_TOLERANCE: f64 = 1e-14;
/// The largest relative energy error accepted after a pass.
const SOLVE_ACCEPT: f64 = 1e-10;
/// A solve whose passes stop gaining (less than a halving) has met the rounding of its
/// solution to doubles. It is accepted below `STALL_FLOOR` (ε (L/h)²)²: the floor measured at
/// 100,000 elements on the seed span is 1.3e3 (ε (L/h)²)² (6.4e-9 on the column of mode 1,
/// falling as λₖ⁻² on the higher ones) and the frequencies still come out within 5e-13 of the
/// closed form, because the Ritz values are Rayleigh quotients of the whole block with K's
/// energy summed exactly (`ShiftedOperator::stiffness_form`), upper bounds converged by the
/// iteration's own test. Below 35,000 elements a span the floor is under `SOLVE_ACCEPT`.
const STALL_FLOOR: f64 = 1e4;
/// Conjugate-gradient steps per pass, and passes per solve.
const SOLVE_STEPS: usize = 60;
const SOLVE_PASSES: usize = 4;

/// One bridge's factor and the scratch of its refined solves; nothing is allocated per solve.
pub(super) struct RefinedSolve<'a> {
    sys: &'a BridgeSystem,
    mesh: &'a Mesh,
    factor: SpdFactor,
    /// σ of K + σM (the operator solved; the factor's may be larger)
    sigma: f64,
    /// past `conditioning::SHIFTED_ABOVE`: shifted factor, deformation-form products
    shifted: bool,
    r: Vec<f64>,
    z: Vec<f64>,
    p: Vec<f64>,
    ap: Vec<f64>,
    kx: Vec<f64>,
    zero: Vec<f64>,
}

impl<'a> RefinedSolve<'a> {
    /// Factor K + σM (or the shifted preconditioner) for blocks of up to `cols` columns.
    pub fn new(
        sys: &'a BridgeSystem,
        mesh: &'a Mesh,
        sigma: f64,
        cols: usize,
    ) -> Result<RefinedSolve<'a>> {
        let shifted = conditioning::is_shifted(mesh);
        let factor_sigma = if shifted {
            sigma.max(conditioning::preconditioner_shift(sys))
        } else {
            sigma
        };
        let a = sys.combine(&[(1.0, &sys.k), (factor_sigma, &sys.m)]);
        let factor =
            factor_bridge(mesh, sys, &a, cols, "modal analysis: K + σM").map_err(|e| match mesh
                .shear_limited()
                .or_else(|| mesh.too_fine())
            {
                Some(m) => VbiError::Numerical(format!("modal analysis: {m}")),
                None => e,
            })?;
        let n = sys.size();
        Ok(RefinedSolve {
            sys,
            mesh,
            factor,
            sigma,
            shifted,
            r: vec![0.0; n],
            z: vec![0.0; n],
            p: vec![0.0; n],
            ap: vec![0.0; n],
            kx: vec![0.0; n],
            zero: vec![0.0; n],
        })
    }

    /// Past `conditioning::SHIFTED_ABOVE` (the shifted factor, deformation-form products).
    pub fn shifted(&self) -> bool {
        self.shifted
    }

    /// `x` = P⁻¹`x` for `cols` columns: the unrefined first solves of a block.
    pub fn first_solve(&mut self, x: &mut [f64], cols: usize) {
        self.factor.solve_in_place(x, cols);
    }

    /// `r` = b − (K + σM) x.
    fn residual(&mut self, op: &mut ShiftedOperator, x: &[f64], b: &[f64]) {
        if self.shifted {
            let s = self.sys;
            s.effective_residual(self.mesh, self.sigma, 0.0, x, b, &mut self.kx, &mut self.r);
        } else {
            op.residual(x, b, &mut self.r);
        }
    }

    /// `ap` = (K + σM) p.
    fn apply(&mut self, op: &mut ShiftedOperator) {
        if self.shifted {
            let s = self.sys;
            s.effective_residual(
                self.mesh,
                self.sigma,
                0.0,
                &self.p,
                &self.zero,
                &mut self.kx,
                &mut self.ap,
            );
            self.ap.iter_mut().for_each(|v| *v = -*v);
        } else {
            op.apply(&self.p, &mut self.ap);
        }
    }

    /// Make `x` (a first solve of (K + σM) x = b) the solution of the exact equations:
    /// passes of CG from the true residual until the energy error is below
    /// `SOLVE_TOLERANCE`, or below `SOLVE_ACCEPT` after a pass, or stalled under the
    /// rounding floor (`STALL_FLOOR`). `op` is the double-double operator of K + σM.
    pub fn refine(&mut self, op: &mut ShiftedOperator, b: &[f64], x: &mut [f64]) -> Result<()> {
        let energy = dot(x, b);
        if energy == 0.0 {
            return Ok(());
        }
        let mut last = f64::INFINITY;
        let mut err = f64::INFINITY;
        for pass in 0..=SOLVE_PASSES {
            self.residual(op, x, b);
            self.z.copy_from_slice(&self.r);
            self.factor.solve_in_place(&mut self.z, 1);
            let mut rz = dot(&self.r, &self.z);
            err = rz / energy;
            if err <= SOLVE_TOLERANCE || (pass > 0 && err <= SOLVE_ACCEPT) {
                return Ok(());
            }
            if pass == SOLVE_PASSES || err > 0.5 * last {
                break;
            }
            last = err;
            self.p.copy_from_slice(&self.z);
            for _ in 0..SOLVE_STEPS {
                self.apply(op);
                let pap = dot(&self.p, &self.ap);
                if pap.is_nan() || pap <= 0.0 {
                    break;
                }
                let alpha = rz / pap;
                for i in 0..x.len() {
                    x[i] += alpha * self.p[i];
                    self.r[i] -= alpha * self.ap[i];
                }
                self.z.copy_from_slice(&self.r);
                self.factor.solve_in_place(&mut self.z, 1);
                let next = dot(&self.r, &self.z);
                if next <= SOLVE_TOLERANCE * energy {
                    break;
                }
                let beta = next / rz;
                rz = next;
                for i in 0..x.len() {
                    self.p[i] = self.z[i] + beta * self.p[i];
                }
            }
        }
        let slender = self.mesh.span_over_element();
        let floor = STALL_FLOOR * (f64::EPSILON * slender * slender).powi(2);
        if err <= floor {
            return Ok(());
        }
        if let Some(m) = self.mesh.shear_limited() {
            return Err(VbiError::Numerical(format!("modal analysis: {m}")));
        }
        let (h, l) = (self.mesh.shortest_element(), self.mesh.length());
        Err(VbiError::Numerical(format!(
            "modal analysis: the mesh is too fine for double precision: K's entries grow as EI/h³ (h = {h:.3e} m over L = {l} m, conditioning ~(L/h)⁴ = {:.1e}), and the shift-invert solves stay {err:.1e} off in energy after {SOLVE_PASSES} passes of {SOLVE_STEPS} refinement steps; use fewer elements (the frequencies converge as h⁴, so a few thousand per span are exact to 1e-12)",
            (l / h).powi(4)
        )))
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
