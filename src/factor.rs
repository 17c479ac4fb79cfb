//! Sparse Cholesky factor of a symmetric positive definite matrix over the bridge pattern
//! (faer's low-level API: symbolic analysis once, scratch sized once, solves allocate nothing).

use crate::assembly::BridgeSystem;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Conj, MatMut, Par, Side};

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
    pub fn new(sys: &BridgeSystem, values: &[f64]) -> Result<SpdFactor, String> {
        Self::with_columns(sys, values, 16)
    }

    pub fn with_columns(
        sys: &BridgeSystem,
        values: &[f64],
        max_cols: usize,
    ) -> Result<SpdFactor, String> {
        let a = upper(sys, values);
        let par = Par::Seq;
        let symbolic = factorize_symbolic_cholesky(
            a.symbolic(),
            Side::Upper,
            SymmetricOrdering::Identity,
            CholeskySymbolicParams::default(),
        )
        .map_err(|e| format!("symbolic Cholesky failed: {e:?}"))?;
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
            .map_err(|e| format!("{e:?}"))?;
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
        assert!(SpdFactor::new(&sys, &sys.k).is_err());
    }
}
