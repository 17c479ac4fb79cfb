//! Banded LDLᵀ factor of a symmetric positive definite matrix of small half-bandwidth b
//! (Golub & Van Loan, Matrix Computations, 4th ed., §4.3.5–4.3.6: band LDLᵀ and band
//! triangular solves; no fill outside the band).
//!
//! LDLᵀ rather than LLᵀ: both need the same pivots to be positive (dᵢ = lᵢᵢ², so the verdict
//! on positive definiteness is faer's), but with a unit L each row of a substitution waits on
//! one multiply and one subtract after its neighbour instead of that plus a division (or a
//! multiply by 1/lᵢᵢ); the D⁻¹ scaling in the backward pass is off that chain. A
//! substitution is a dependency chain, its latency is its cost; no square roots either.
//!
//! Storage: n rows of b + 1, row-major, then b zero rows. Row i holds L[i, i−b], …, L[i, i−1]
//! (zero before column 0) and then 1/dᵢ, so the forward pass reads one contiguous strip per
//! row and the backward pass reads column i of L at stride b.

use crate::fe::factor_error::FactorError;

/// L D Lᵀ = A, A symmetric positive definite with half-bandwidth `b`.
#[derive(Debug, Clone)]
pub struct BandLdlt {
    n: usize,
    b: usize,
    /// n × (b + 1), row-major: strictly lower band of L, then 1/dᵢ
    rows: Vec<f64>,
}

/// max |i − j| over the stored entries of a compressed-column pattern.
pub fn half_bandwidth(col_ptr: &[usize], row_idx: &[usize]) -> usize {
    col_ptr
        .windows(2)
        .enumerate()
        .flat_map(|(j, w)| row_idx[w[0]..w[1]].iter().map(move |&i| i.abs_diff(j)))
        .max()
        .unwrap_or(0)
}

impl BandLdlt {
    /// Factorise the symmetric matrix stored over a compressed-column pattern (`values` over
    /// `row_idx`; only the lower triangle is read, i ≥ j). `b` must bound its half-bandwidth
    /// (`half_bandwidth`). Errors name the DOF: the column of the first non-finite entry, or
    /// the first pivot that is not positive.
    pub fn from_csc(
        col_ptr: &[usize],
        row_idx: &[usize],
        values: &[f64],
        b: usize,
    ) -> Result<BandLdlt, FactorError> {
        let n = col_ptr.len().saturating_sub(1);
        if row_idx.len() != values.len() || col_ptr.last() != Some(&values.len()) {
            return Err(FactorError::Other(
                "band factor: pattern and values disagree in length".into(),
            ));
        }
        let w = b + 1;
        // b zero rows after the last, read by the backward substitution's last rows
        let mut rows = vec![0.0; (n + b) * w];
        for j in 0..n {
            for p in col_ptr[j]..col_ptr[j + 1] {
                let (i, v) = (row_idx[p], values[p]);
                if !v.is_finite() {
                    return Err(FactorError::NonFinite { dof: j });
                }
                if i < j {
                    continue;
                }
                if i >= n || i - j > b {
                    return Err(FactorError::Other(format!(
                        "band factor: entry ({i}, {j}) outside the band of half-width {b}"
                    )));
                }
                // A[i, j] goes to slot b − (i − j) of row i (the diagonal to slot b)
                rows[i * w + b - (i - j)] += v;
            }
        }
        factorize(&mut rows, n, b)?;
        Ok(BandLdlt { n, b, rows })
    }

    pub fn half_bandwidth(&self) -> usize {
        self.b
    }

    /// Overwrite the column-major n × `cols` block `rhs` with A⁻¹ rhs. Allocates nothing.
    /// Columns are solved up to three at a time, interleaved, so their independent
    /// substitution chains overlap (three cost about what one does: the chain's latency,
    /// not the arithmetic, bounds a substitution); b ≤ 5 has loops of fixed length.
    pub fn solve_in_place(&self, rhs: &mut [f64], cols: usize) {
        let n = self.n;
        if n == 0 {
            return;
        }
        let cols = cols.min(rhs.len() / n);
        let mut rest = &mut rhs[..cols * n];
        while !rest.is_empty() {
            // up to three at once (four run out of registers): four as two and two
            let c = match rest.len() / n {
                4 => 2,
                c => c.min(3),
            };
            let (block, tail) = rest.split_at_mut(c * n);
            match c {
                1 => self.solve_group::<1>(block),
                2 => self.solve_group::<2>(block),
                _ => self.solve_group::<3>(block),
            }
            rest = tail;
        }
    }

    /// `block` holds exactly C columns.
    fn solve_group<const C: usize>(&self, block: &mut [f64]) {
        let n = self.n;
        let mut it = block.chunks_exact_mut(n);
        let mut x: [&mut [f64]; C] = std::array::from_fn(|_| it.next().unwrap_or_default());
        let f = &self.rows;
        match self.b {
            1 => substitute::<1, C>(f, n, &mut x),
            2 => substitute::<2, C>(f, n, &mut x),
            3 => substitute::<3, C>(f, n, &mut x),
            4 => substitute::<4, C>(f, n, &mut x),
            5 => substitute::<5, C>(f, n, &mut x),
            b => {
                for xc in x.iter_mut() {
                    substitute_any(f, n, b, xc);
                }
            }
        }
    }
}

/// Row i of a band LDLᵀ (`factorize`), rows 0 … i − 1 done with their pivots in `d`: L[i, j]
/// into `rows` (column j of row i at slot b − (i − j)) and the pivot dᵢ returned, not
/// stored; `v` is scratch of length b. Also the Sturm count's factor (`fe/modes/sturm.rs`).
#[inline]
pub(crate) fn ldlt_row(rows: &mut [f64], d: &[f64], v: &mut [f64], i: usize, b: usize) -> f64 {
    let w = b + 1;
    let lo = i.saturating_sub(b);
    let at = |r: usize, j: usize| r * w + b + j - r;
    for j in lo..i {
        let mut s = rows[at(i, j)];
        for k in lo..j {
            s -= v[k - lo] * rows[at(j, k)];
        }
        v[j - lo] = s;
        rows[at(i, j)] = s / d[j];
    }
    let mut di = rows[at(i, i)];
    for j in lo..i {
        di -= v[j - lo] * rows[at(i, j)];
    }
    di
}

/// Band LDLᵀ in place, row by row (GVL Alg. 4.1.2, row-oriented, restricted to the band):
/// with vⱼ = L[i, j] dⱼ,  vⱼ = A[i, j] − Σₖ<ⱼ vₖ L[j, k],  L[i, j] = vⱼ / dⱼ,
/// dᵢ = A[i, i] − Σⱼ vⱼ L[i, j]. Costs n b² multiply-adds.
fn factorize(rows: &mut [f64], n: usize, b: usize) -> Result<(), FactorError> {
    let w = b + 1;
    let mut d = vec![0.0; n];
    let mut v = vec![0.0; b];
    let at = |r: usize, j: usize| r * w + b + j - r;
    for i in 0..n {
        let di = ldlt_row(rows, &d, &mut v, i, b);
        if di.is_infinite() {
            return Err(FactorError::NonFinite { dof: i });
        }
        let inv = 1.0 / di;
        // NaN fails here too; a pivot so small that 1/dᵢ overflows is a singular matrix
        if !(di > 0.0 && inv.is_finite()) {
            return Err(FactorError::NotPositiveDefinite { dof: Some(i) });
        }
        d[i] = di;
        rows[at(i, i)] = inv;
    }
    Ok(())
}

/// Forward (L y = b), diagonal (D z = y) and backward (Lᵀ x = z) substitution of C columns at
/// once, for half-bandwidth B. The B neighbours a row needs are carried in registers (a
/// rolling window), so the chain from row to row does not go through memory and is one
/// multiply and one subtract: the nearest neighbour is subtracted last. The zero padding of
/// `rows` (before column 0, and B rows after row n − 1) spares the ends a special case.
///
/// Not inlined: inside the caller's match the windows of three columns spill to the stack
/// (1.7 µs instead of 1.1 µs for three columns of 200 DOFs, `single_solve` bench).
#[inline(never)]
fn substitute<const B: usize, const C: usize>(f: &[f64], n: usize, x: &mut [&mut [f64]; C]) {
    let w = B + 1;
    let x: [&mut [f64]; C] = x.each_mut().map(|c| &mut c[..n]);
    // L y = b; win[c][k] = y[i − B + k]
    let mut win = [[0.0f64; B]; C];
    for i in 0..n {
        let row = &f[i * w..i * w + B];
        for c in 0..C {
            let mut s = x[c][i];
            for k in 0..B {
                s -= row[k] * win[c][k];
            }
            x[c][i] = s;
            // a whole new window (not a shift in place) keeps it in registers
            win[c] = std::array::from_fn(|k| if k + 1 < B { win[c][k + 1] } else { s });
        }
    }
    // Lᵀ x = D⁻¹ y; win[c][k] = x[i + 1 + k], col[k B] = L[i + k, i], col[0] = 1/dᵢ
    let mut win = [[0.0f64; B]; C];
    for i in (0..n).rev() {
        let col = &f[i * w + B..(i + B) * w + 1];
        for c in 0..C {
            let mut s = x[c][i] * col[0];
            for k in (1..=B).rev() {
                s -= col[k * B] * win[c][k - 1];
            }
            x[c][i] = s;
            win[c] = std::array::from_fn(|k| if k == 0 { s } else { win[c][k - 1] });
        }
    }
}

/// The same for any half-bandwidth, one column.
fn substitute_any(f: &[f64], n: usize, b: usize, x: &mut [f64]) {
    let w = b + 1;
    for i in 0..n {
        let lo = i.saturating_sub(b);
        let row = &f[i * w + b - (i - lo)..i * w + b];
        let mut s = x[i];
        for (l, y) in row.iter().zip(&x[lo..i]) {
            s -= l * y;
        }
        x[i] = s;
    }
    for i in (0..n).rev() {
        let hi = (i + b).min(n - 1);
        let mut s = x[i] * f[i * w + b];
        for k in (1..=hi - i).rev() {
            s -= f[i * w + b + k * b] * x[i + k];
        }
        x[i] = s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both triangles of the n × n matrix `a` (dense, row-major) over its nonzero pattern.
    fn csc(n: usize, a: &[f64]) -> (Vec<usize>, Vec<usize>, Vec<f64>) {
        let (mut col_ptr, mut row_idx, mut v) = (vec![0], vec![], vec![]);
        for j in 0..n {
            for i in 0..n {
                if a[i * n + j] != 0.0 || i == j {
                    row_idx.push(i);
                    v.push(a[i * n + j]);
                }
            }
            col_ptr.push(row_idx.len());
        }
        (col_ptr, row_idx, v)
    }

    /// The second-difference matrix tridiag(−1, 2, −1): x = A⁻¹ 1 is i (n + 1 − i) / 2.
    #[test]
    fn solves_the_second_difference_matrix_exactly() {
        let n = 9;
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            a[i * n + i] = 2.0;
            if i > 0 {
                a[i * n + i - 1] = -1.0;
                a[(i - 1) * n + i] = -1.0;
            }
        }
        let (cp, ri, v) = csc(n, &a);
        assert_eq!(half_bandwidth(&cp, &ri), 1);
        for b in [1, 2, 7] {
            // a declared band wider than the pattern is fine (zeros inside the band)
            let f = BandLdlt::from_csc(&cp, &ri, &v, b).unwrap();
            let mut x = vec![1.0; 2 * n];
            f.solve_in_place(&mut x, 2);
            for (i, xi) in x.iter().enumerate() {
                let k = (i % n + 1) as f64;
                assert!(
                    (xi - k * (n as f64 + 1.0 - k) / 2.0).abs() < 1e-13,
                    "{i}: {xi}"
                );
            }
        }
    }

    #[test]
    fn names_the_first_pivot_that_is_not_positive() {
        // [[4, 2, 0], [2, 1, 1], [0, 1, 3]]: d₀ = 4, d₁ = 1 − 2²/4 = 0
        let a = [4.0, 2.0, 0.0, 2.0, 1.0, 1.0, 0.0, 1.0, 3.0];
        let (cp, ri, v) = csc(3, &a);
        let e = BandLdlt::from_csc(&cp, &ri, &v, 1).unwrap_err();
        assert_eq!(e, FactorError::NotPositiveDefinite { dof: Some(1) });
        // an indefinite one: d₁ = 1.5 − 2²/4 = 0.5, d₂ = 1 − 1²/0.5 < 0
        let a = [4.0, 2.0, 0.0, 2.0, 1.5, 1.0, 0.0, 1.0, 1.0];
        let (cp, ri, v) = csc(3, &a);
        let e = BandLdlt::from_csc(&cp, &ri, &v, 3).unwrap_err();
        assert_eq!(e, FactorError::NotPositiveDefinite { dof: Some(2) });
        let mut v = v;
        v[4] = f64::INFINITY; // column 1's diagonal
        let e = BandLdlt::from_csc(&cp, &ri, &v, 1).unwrap_err();
        assert_eq!(e, FactorError::NonFinite { dof: 1 });
    }

    #[test]
    fn refuses_entries_outside_the_band_and_mismatched_lengths() {
        let a = [2.0, 0.0, 1.0, 0.0, 2.0, 0.0, 1.0, 0.0, 2.0];
        let (cp, ri, v) = csc(3, &a);
        assert_eq!(half_bandwidth(&cp, &ri), 2);
        assert!(matches!(
            BandLdlt::from_csc(&cp, &ri, &v, 1),
            Err(FactorError::Other(_))
        ));
        assert!(matches!(
            BandLdlt::from_csc(&cp, &ri, &v[1..], 2),
            Err(FactorError::Other(_))
        ));
    }

    #[test]
    fn an_empty_matrix_factorises_and_solves_nothing() {
        let f = BandLdlt::from_csc(&[0], &[], &[], 0).unwrap();
        assert_eq!(f.n, 0);
        let mut x: [f64; 0] = [];
        f.solve_in_place(&mut x, 3);
    }
}
