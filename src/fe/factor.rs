//! Cholesky factor of a symmetric positive definite matrix over the bridge pattern: the band
//! LDLᵀ of `banded` when the pattern is narrow (a beam numbered along its length), otherwise
//! faer's sparse Cholesky (low-level API: symbolic analysis once, scratch sized once). Solves
//! allocate nothing on either path.

use crate::fe::assembly::BridgeSystem;
use crate::fe::banded::{self, BandLdlt};
pub use crate::fe::factor_error::FactorError;
use crate::model::mesh::Mesh;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, SymbolicCholesky, SymbolicCholeskyRaw,
    SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Conj, MatMut, Par, Side};

/// Right-hand sides a sparse solve takes at once unless told otherwise.
pub const BLOCK_COLUMNS: usize = 16;

/// Factorise `values` (a matrix over the bridge pattern) for up to `cols` right-hand sides;
/// a failure says `what` is not positive definite, and where and why on the mesh.
pub fn factor_bridge(
    mesh: &Mesh,
    sys: &BridgeSystem,
    values: &[f64],
    cols: usize,
    what: &str,
) -> crate::error::Result<SpdFactor> {
    SpdFactor::with_columns(sys, values, cols).map_err(|e| {
        crate::error::VbiError::Numerical(format!(
            "{what} is not positive definite {}",
            e.explain(mesh, sys)
        ))
    })
}

/// Half-bandwidths up to this use the band factor without looking further; a beam numbered
/// left to right has 3 (2 DOFs per node, elements joining neighbours).
const BAND_ALWAYS: usize = 8;
/// Wider bands still use the band factor when its storage, n (b + 1), is at most this many
/// times faer's sparse factor (nnz(L) from the symbolic analysis).
const BAND_STORAGE_RATIO: usize = 2;

/// A = L D Lᵀ (banded, `banded::BandLdlt`) or L Lᵀ (faer's sparse Cholesky), with A given by a
/// value array over `BridgeSystem`'s pattern. The band factor is chosen by the half-bandwidth
/// measured on the pattern (see `BAND_ALWAYS`); faer's serves meshes numbered otherwise.
pub struct SpdFactor {
    kind: Kind,
    n: usize,
    max_cols: usize,
}

enum Kind {
    Band(BandLdlt),
    Sparse(Box<SparseLlt>),
}

/// A copy of the factor with its own solve scratch (so runs sharing one factorisation can
/// solve in parallel).
impl Clone for SpdFactor {
    fn clone(&self) -> Self {
        let kind = match &self.kind {
            Kind::Band(b) => Kind::Band(b.clone()),
            Kind::Sparse(s) => {
                let req = s
                    .symbolic
                    .solve_in_place_scratch::<f64>(self.max_cols, Par::Seq);
                Kind::Sparse(Box::new(SparseLlt {
                    symbolic: s.symbolic.clone(),
                    l_values: s.l_values.clone(),
                    mem: MemBuffer::new(req),
                }))
            }
        };
        SpdFactor {
            kind,
            n: self.n,
            max_cols: self.max_cols,
        }
    }
}

/// faer's factor with its solve scratch.
struct SparseLlt {
    /// shared by the copies of one factor (`Clone`)
    symbolic: std::sync::Arc<SymbolicCholesky<usize>>,
    l_values: Vec<f64>,
    mem: MemBuffer,
}

impl std::fmt::Debug for SpdFactor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.kind {
            Kind::Band(b) => write!(
                f,
                "SpdFactor(n = {}, banded, half-bandwidth {})",
                self.n,
                b.half_bandwidth()
            ),
            Kind::Sparse(s) => write!(
                f,
                "SpdFactor(n = {}, sparse, nnz(L) = {})",
                self.n,
                s.l_values.len()
            ),
        }
    }
}

/// Upper triangle of `values` as a faer matrix (faer reads only the upper part with `Side::Upper`).
fn upper(sys: &BridgeSystem, values: &[f64]) -> SparseColMat<usize, f64> {
    let n = sys.size();
    let mut t = Vec::with_capacity(values.len() / 2 + n);
    for j in 0..n {
        let range = sys.col_ptr[j]..sys.col_ptr[j + 1];
        for (&i, &v) in sys.row_idx[range.clone()].iter().zip(&values[range]) {
            if i <= j {
                t.push(Triplet::new(i, j, v));
            }
        }
    }
    SparseColMat::try_new_from_triplets(n, n, &t).expect("pattern indices are in range")
}

/// The column of the first non-finite value, in pattern order.
fn first_non_finite(sys: &BridgeSystem, values: &[f64]) -> Option<usize> {
    let k = values.iter().position(|v| !v.is_finite())?;
    Some(sys.col_ptr.partition_point(|&p| p <= k) - 1)
}

impl SpdFactor {
    /// Factorise; faer's scratch is sized for solves with up to `BLOCK_COLUMNS` right-hand
    /// sides at once (the band factor needs none).
    pub fn new(sys: &BridgeSystem, values: &[f64]) -> Result<SpdFactor, FactorError> {
        Self::with_columns(sys, values, BLOCK_COLUMNS)
    }

    pub fn with_columns(
        sys: &BridgeSystem,
        values: &[f64],
        max_cols: usize,
    ) -> Result<SpdFactor, FactorError> {
        if let Some(dof) = first_non_finite(sys, values) {
            return Err(FactorError::NonFinite { dof });
        }
        let b = banded::half_bandwidth(&sys.col_ptr, &sys.row_idx);
        let n = sys.size();
        if b > BAND_ALWAYS {
            let symbolic = symbolic(&upper(sys, values), SupernodalThreshold::AUTO)?;
            if n * (b + 1) > BAND_STORAGE_RATIO * symbolic.len_val() {
                return Self::sparse_with(sys, values, max_cols, symbolic);
            }
        }
        let band = BandLdlt::from_csc(&sys.col_ptr, &sys.row_idx, values, b)?;
        Ok(SpdFactor {
            kind: Kind::Band(band),
            n,
            max_cols: max_cols.max(1),
        })
    }

    /// faer's general sparse Cholesky whatever the bandwidth: for comparisons and benchmarks.
    pub fn sparse(
        sys: &BridgeSystem,
        values: &[f64],
        max_cols: usize,
    ) -> Result<SpdFactor, FactorError> {
        Self::with_threshold(sys, values, max_cols, SupernodalThreshold::AUTO)
    }

    /// faer's sparse path; `threshold` picks its simplicial or supernodal factor (AUTO
    /// outside tests).
    fn with_threshold(
        sys: &BridgeSystem,
        values: &[f64],
        max_cols: usize,
        threshold: SupernodalThreshold,
    ) -> Result<SpdFactor, FactorError> {
        if let Some(dof) = first_non_finite(sys, values) {
            return Err(FactorError::NonFinite { dof });
        }
        let symbolic = symbolic(&upper(sys, values), threshold)?;
        Self::sparse_with(sys, values, max_cols, symbolic)
    }

    fn sparse_with(
        sys: &BridgeSystem,
        values: &[f64],
        max_cols: usize,
        symbolic: SymbolicCholesky<usize>,
    ) -> Result<SpdFactor, FactorError> {
        let max_cols = max_cols.max(1);
        let a = upper(sys, values);
        let par = Par::Seq;
        let req = StackReq::any_of(&[
            symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default()),
            symbolic.solve_in_place_scratch::<f64>(max_cols, par),
        ]);
        let mut mem = MemBuffer::new(req);
        let mut l_values = vec![0.0; symbolic.len_val()];
        symbolic
            .factorize_numeric_llt(
                &mut l_values,
                a.as_ref(),
                Side::Upper,
                Default::default(),
                par,
                MemStack::new(&mut mem),
                Default::default(),
            )
            .map_err(|e| match e {
                // faer 0.24 counts the failing pivot from 1 in its simplicial factor and from
                // 0 in its supernodal one (both checked in `names_the_failing_dof`)
                faer::linalg::solvers::LltError::NonPositivePivot { index } => {
                    let dof = match symbolic.raw() {
                        SymbolicCholeskyRaw::Simplicial(_) => index.checked_sub(1),
                        SymbolicCholeskyRaw::Supernodal(_) => Some(index),
                    };
                    FactorError::NotPositiveDefinite { dof }
                }
            })?;
        Ok(SpdFactor {
            kind: Kind::Sparse(Box::new(SparseLlt {
                symbolic: std::sync::Arc::new(symbolic),
                l_values,
                mem,
            })),
            n: sys.size(),
            max_cols,
        })
    }

    pub fn size(&self) -> usize {
        self.n
    }

    /// The half-bandwidth when the band factor is in use, `None` for faer's sparse one.
    pub fn half_bandwidth(&self) -> Option<usize> {
        match &self.kind {
            Kind::Band(b) => Some(b.half_bandwidth()),
            Kind::Sparse(_) => None,
        }
    }

    /// Overwrite the column-major n × `cols` block `rhs` with A⁻¹ rhs. Allocates nothing.
    pub fn solve_in_place(&mut self, rhs: &mut [f64], cols: usize) {
        debug_assert_eq!(rhs.len(), self.n * cols);
        let n = self.n;
        let cols = rhs.len().checked_div(n).map_or(0, |c| cols.min(c));
        match &mut self.kind {
            Kind::Band(b) => b.solve_in_place(rhs, cols),
            Kind::Sparse(s) => {
                let SparseLlt {
                    symbolic,
                    l_values,
                    mem,
                } = &mut **s;
                for start in (0..cols).step_by(self.max_cols) {
                    let c = self.max_cols.min(cols - start);
                    let block = &mut rhs[start * n..(start + c) * n];
                    let x = MatMut::from_column_major_slice_mut(block, n, c);
                    let llt = faer::sparse::linalg::cholesky::LltRef::<'_, usize, f64>::new(
                        symbolic, l_values,
                    );
                    llt.solve_in_place_with_conj(Conj::No, x, Par::Seq, MemStack::new(mem));
                }
            }
        }
    }
}

/// faer's symbolic Cholesky of the upper triangle in the natural ordering.
fn symbolic(
    a: &SparseColMat<usize, f64>,
    threshold: SupernodalThreshold,
) -> Result<SymbolicCholesky<usize>, FactorError> {
    factorize_symbolic_cholesky(
        a.symbolic(),
        Side::Upper,
        SymmetricOrdering::Identity,
        CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: threshold,
            ..Default::default()
        },
    )
    .map_err(|e| FactorError::Other(format!("symbolic Cholesky failed: {e:?}")))
}

#[cfg(test)]
#[path = "factor_tests.rs"]
pub(crate) mod tests;
