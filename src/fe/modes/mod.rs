//! Natural frequencies and mode shapes of `K φ = ω² M φ`: sliced shift-invert Lanczos
//! (`lanczos`) on band LDLᵀ factors of K − σM for up to about a quarter of the DOFs, a dense
//! solve beyond that; shift-invert subspace iteration (Bathe, *Finite Element Procedures*,
//! 1996, §11.6) where the band is too wide for the band factor, and to polish the dense modes.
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

mod cluster;
mod dense;
mod lanczos;
mod refined_solve;
mod shifted_factor;
pub mod sturm;
mod subspace;

use crate::error::{msg, Param, Result, VbiError};
use crate::fe::assembly::BridgeSystem;
use crate::model::mesh::Mesh;
use dense::dense;
use subspace::{subspace, subspace_fits};

/// Settings of the eigen-solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeParams {
    /// number of modes wanted
    pub count: usize,
    /// relative change of every wanted eigenvalue between iterations that counts as converged
    pub tolerance: f64,
    /// subspace iterations, or Lanczos steps of one run of a slice, at most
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
            return Err(VbiError::usage(msg![Param::Count, " must be at least 1"]));
        }
        if !(self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(VbiError::usage(format!(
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

/// The most modes of `n` DOFs the subspace iteration serves.
pub fn subspace_max(n: usize) -> usize {
    (0..=n).rev().find(|&p| subspace_fits(p, n)).unwrap_or(0)
}

/// Lowest `params.count` modes of the assembled bridge: by sliced Lanczos (subspace iteration
/// on wide bands) while a block of 2p vectors would fit in half the DOFs, else by a dense
/// solve whose lowest, least accurate modes are then polished by the subspace iteration. Any
/// count up to the number of free DOFs.
pub fn solve(sys: &BridgeSystem, mesh: &Mesh, params: &ModeParams) -> Result<Modes> {
    params.validate()?;
    let n = sys.size();
    let p = params.count;
    if p > n {
        return Err(VbiError::usage(format!(
            "{p} modes requested, but the mesh has {n} free DOFs: at most {n} modes"
        )));
    }
    if subspace_fits(p, n) {
        // Lanczos first; the subspace iteration for wide bands, and where Lanczos cannot
        // certify a slice (a cluster of hundreds of nearly equal frequencies, e.g. 200 equal
        // spans: its Krylov space finds the cluster's modes too slowly); both are certified by
        // the same Sturm counts
        // past `SHIFTED_ABOVE` the factors of K − σM are wrong on the slow modes and
        // Lanczos' refined solves cannot converge: the subspace iteration, whose solves are
        // preconditioned by the shifted factor (`refined_solve`)
        if crate::fe::conditioning::is_shifted(mesh) {
            return subspace(sys, mesh, params, None);
        }
        return match lanczos::lanczos(sys, mesh, params) {
            Some(Ok(m)) => Ok(m),
            Some(Err(_)) | None => subspace(sys, mesh, params, None),
        };
    }
    if n > DENSE_MAX_DOFS {
        return Err(VbiError::usage(format!(
            "{p} of {n} modes: more than about a quarter of the modes needs a dense eigen-solve, which vbi does up to {DENSE_MAX_DOFS} free DOFs; ask for at most {} modes, or use a coarser mesh",
            subspace_max(n)
        )));
    }
    dense(sys, mesh, params)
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

/// Every mode up to `f` Hz: the modes are solved in growing blocks until one lies above `f`
/// (or the mesh has no more). The first block is the Sturm count of the assembled matrices
/// below (2πf)², plus one to see the next mode above `f` (8 without a band factor); the count
/// is only a first guess, the solved frequencies decide. A cut-off below f1 leaves no mode
/// and is refused.
pub fn up_to_hz(
    sys: &BridgeSystem,
    f: f64,
    solve: impl Fn(usize) -> Result<Modes>,
) -> Result<(Modes, usize)> {
    if !(f.is_finite() && f > 0.0) {
        return Err(VbiError::usage(msg![
            Param::CutoffHz.is(f),
            ": expected a frequency > 0 in Hz"
        ]));
    }
    let n = sys.size();
    let w = 2.0 * std::f64::consts::PI * f;
    let mut count = sturm::Sturm::new(sys)
        .and_then(|mut s| s.count_below(w * w * (1.0 + 1e-6)))
        .map_or(8, |below| below + 1)
        .min(n);
    loop {
        let m = solve(count.max(3))?;
        let below = (0..m.omega2.len())
            .take_while(|&k| m.frequency_hz(k) <= f * (1.0 + 1e-9))
            .count();
        if below == 0 {
            return Err(VbiError::usage(msg![
                Param::CutoffHz.is(f),
                format!(
                    " Hz is below the bridge's first natural frequency f1 = {:.6} Hz: no mode to superpose; give a cut-off >= f1",
                    m.frequency_hz(0)
                )
            ]));
        }
        if below < m.omega2.len() || m.omega2.len() >= n {
            return Ok((m, below));
        }
        count = (2 * count).min(n);
    }
}
