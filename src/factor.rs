//! Sparse Cholesky factor of a symmetric positive definite matrix over the bridge pattern
//! (faer's low-level API: symbolic analysis once, scratch sized once, solves allocate nothing).

use crate::assembly::BridgeSystem;
use crate::mesh::Mesh;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, SymbolicCholesky, SymbolicCholeskyRaw,
    SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Conj, MatMut, Par, Side};

/// Why a factorisation failed. With the natural ordering the failing pivot is a DOF number.
#[derive(Debug, Clone, PartialEq)]
pub enum FactorError {
    /// an entry of A in this DOF's column is NaN or infinite
    NonFinite { dof: usize },
    /// the pivot of this DOF was not positive: A is singular or indefinite there
    NotPositiveDefinite { dof: Option<usize> },
    /// faer's symbolic analysis or memory failed
    Other(String),
}

impl std::fmt::Display for FactorError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FactorError::NonFinite { dof } => write!(f, "a non-finite entry in column {dof}"),
            FactorError::NotPositiveDefinite { dof: Some(d) } => {
                write!(f, "pivot {d} is not positive")
            }
            FactorError::NotPositiveDefinite { dof: None } => write!(f, "a pivot is not positive"),
            FactorError::Other(m) => f.write_str(m),
        }
    }
}

impl FactorError {
    /// What made A singular, indefinite or non-finite, in the user's terms: the node, its
    /// position and the kind of DOF, and the likely cause found on the mesh.
    pub fn explain(&self, mesh: &Mesh, sys: &BridgeSystem) -> String {
        let dof = match self {
            FactorError::NonFinite { dof } => Some(*dof),
            FactorError::NotPositiveDefinite { dof } => *dof,
            FactorError::Other(m) => return m.clone(),
        };
        let at = dof
            .and_then(|d| crate::assembly::describe_dof(mesh, sys, d))
            .unwrap_or_else(|| "an unknown DOF".into());
        let cause = if let FactorError::NonFinite { .. } = self {
            "an entry is NaN or infinite: check the section values and the time step".to_string()
        } else if let Some(mode) = mesh.rigid_body_mode() {
            format!("the supports leave a rigid-body mode free: {mode}")
        } else if let Some((e, s)) = mesh
            .sections
            .iter()
            .enumerate()
            .find(|(_, s)| !(s.ei > 0.0 && s.mass >= 0.0 && s.damping >= 0.0))
        {
            format!(
                "element {} has EI = {} N m^2, mass = {} kg/m, damping = {} N s/m^2 (expected EI > 0, the others >= 0)",
                e + 1,
                s.ei,
                s.mass,
                s.damping
            )
        } else {
            let (lo, hi) = mesh
                .sections
                .iter()
                .fold((f64::INFINITY, 0.0f64), |(lo, hi), s| {
                    (lo.min(s.ei), hi.max(s.ei))
                });
            format!(
                "no unsupported part or non-physical section found; EI ranges over {:.1e} (a contrast above ~1e12 loses positive definiteness to round-off)",
                hi / lo
            )
        };
        format!("at {at}: {cause}")
    }
}

/// L Lᵀ = A with A given by a value array over `BridgeSystem`'s pattern.
pub struct SpdFactor {
    symbolic: SymbolicCholesky<usize>,
    l_values: Vec<f64>,
    mem: MemBuffer,
    n: usize,
    max_cols: usize,
}

impl std::fmt::Debug for SpdFactor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "SpdFactor(n = {}, nnz(L) = {})",
            self.n,
            self.l_values.len()
        )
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

impl SpdFactor {
    /// Factorise; scratch is sized for solves with up to 16 right-hand sides at once.
    pub fn new(sys: &BridgeSystem, values: &[f64]) -> Result<SpdFactor, FactorError> {
        Self::with_columns(sys, values, 16)
    }

    pub fn with_columns(
        sys: &BridgeSystem,
        values: &[f64],
        max_cols: usize,
    ) -> Result<SpdFactor, FactorError> {
        Self::with_threshold(sys, values, max_cols, SupernodalThreshold::AUTO)
    }

    /// `threshold` picks faer's simplicial or supernodal factor (AUTO outside tests).
    fn with_threshold(
        sys: &BridgeSystem,
        values: &[f64],
        max_cols: usize,
        threshold: SupernodalThreshold,
    ) -> Result<SpdFactor, FactorError> {
        if let Some(k) = values.iter().position(|v| !v.is_finite()) {
            let dof = sys.col_ptr.partition_point(|&p| p <= k) - 1;
            return Err(FactorError::NonFinite { dof });
        }
        let a = upper(sys, values);
        let par = Par::Seq;
        let symbolic = factorize_symbolic_cholesky(
            a.symbolic(),
            Side::Upper,
            SymmetricOrdering::Identity,
            CholeskySymbolicParams {
                supernodal_flop_ratio_threshold: threshold,
                ..Default::default()
            },
        )
        .map_err(|e| FactorError::Other(format!("symbolic Cholesky failed: {e:?}")))?;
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
            symbolic,
            l_values,
            mem,
            n: sys.size(),
            max_cols,
        })
    }

    pub fn size(&self) -> usize {
        self.n
    }

    /// Overwrite the column-major n × `cols` block `rhs` with A⁻¹ rhs. Allocates nothing.
    pub fn solve_in_place(&mut self, rhs: &mut [f64], cols: usize) {
        debug_assert_eq!(rhs.len(), self.n * cols);
        for start in (0..cols).step_by(self.max_cols) {
            let c = self.max_cols.min(cols - start);
            let block = &mut rhs[start * self.n..(start + c) * self.n];
            let x = MatMut::from_column_major_slice_mut(block, self.n, c);
            let llt = faer::sparse::linalg::cholesky::LltRef::<'_, usize, f64>::new(
                &self.symbolic,
                &self.l_values,
            );
            llt.solve_in_place_with_conj(Conj::No, x, Par::Seq, MemStack::new(&mut self.mem));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{Mesh, Section};
    use crate::support::Support;

    #[test]
    fn solves_with_small_residual() {
        let mesh = Mesh::uniform(
            &[10.0, 15.0],
            &[Support::Fixed, Support::Pinned, Support::Free],
            Section {
                ei: 3e8,
                mass: 100.0,
                damping: 0.0,
            },
            9,
        );
        let sys = BridgeSystem::assemble(&mesh);
        let n = sys.size();
        let mut f = SpdFactor::new(&sys, &sys.k).unwrap();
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

    #[test]
    fn reports_an_unsupported_beam() {
        let mesh = Mesh::uniform(
            &[10.0],
            &[Support::Free, Support::Free],
            Section {
                ei: 1.0,
                mass: 1.0,
                damping: 0.0,
            },
            4,
        );
        let sys = BridgeSystem::assemble(&mesh);
        let e = SpdFactor::new(&sys, &sys.k).unwrap_err();
        assert!(
            matches!(e, FactorError::NotPositiveDefinite { dof: Some(_) }),
            "{e:?}"
        );
        let msg = e.explain(&mesh, &sys);
        assert!(msg.contains("rigid-body mode"), "{msg}");
        assert!(msg.contains("of node"), "{msg}");
    }

    /// A broken diagonal is reported at its own DOF with the node and position; a NaN too.
    #[test]
    fn names_the_failing_dof() {
        let mesh = Mesh::uniform(
            &[10.0],
            &[Support::Pinned, Support::Pinned],
            Section {
                ei: 1e6,
                mass: 10.0,
                damping: 0.0,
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
        a[diag] = f64::NAN;
        let e = SpdFactor::new(&sys, &a).unwrap_err();
        assert_eq!(e, FactorError::NonFinite { dof: d });
        assert!(e.explain(&mesh, &sys).contains("NaN"));
    }
}
