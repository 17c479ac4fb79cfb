//! The one dense LU of the small coupled systems (the contact coupling of direct FE, the
//! reduced system of fe-modal): Gaussian elimination with partial pivoting on a row-major
//! matrix with row stride `stride`, the multipliers kept below the diagonal and the row swaps
//! in `swaps` (LAPACK's getrf/getrs layout). Nothing allocates.

/// Factor the leading m × m block of `a` in place; `swaps[c]` is the row swapped with row c
/// at step c. False when a pivot is zero or not finite (the matrix is singular).
pub fn factor(a: &mut [f64], swaps: &mut [usize], m: usize, stride: usize) -> bool {
    for c in 0..m {
        let p = (c..m)
            .max_by(|&i, &j| a[i * stride + c].abs().total_cmp(&a[j * stride + c].abs()))
            .unwrap_or(c);
        let pivot = a[p * stride + c];
        if pivot == 0.0 || !pivot.is_finite() {
            return false;
        }
        swaps[c] = p;
        if p != c {
            for k in 0..m {
                a.swap(p * stride + k, c * stride + k);
            }
        }
        for r in c + 1..m {
            let f = a[r * stride + c] / a[c * stride + c];
            a[r * stride + c] = f;
            for k in c + 1..m {
                a[r * stride + k] -= f * a[c * stride + k];
            }
        }
    }
    true
}

/// Solve with a factor of `factor`: `b` becomes A⁻¹b.
pub fn solve(a: &[f64], swaps: &[usize], m: usize, stride: usize, b: &mut [f64]) {
    for c in 0..m {
        b.swap(c, swaps[c]);
    }
    for i in 0..m {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i * stride + k] * b[k];
        }
        b[i] = s;
    }
    for i in (0..m).rev() {
        let mut s = b[i];
        for k in i + 1..m {
            s -= a[i * stride + k] * b[k];
        }
        b[i] = s / a[i * stride + i];
    }
}

/// Solve `a x = b` once, both overwritten (`b` by x); false when `a` is singular.
pub fn factor_solve(
    a: &mut [f64],
    b: &mut [f64],
    swaps: &mut [usize],
    m: usize,
    stride: usize,
) -> bool {
    if !factor(a, swaps, m, stride) {
        return false;
    }
    solve(a, swaps, m, stride, b);
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The elimination of the former one-shot solver (`small_solve`, which swapped and updated
    /// b along the elimination): the factor's solve must give the same bits.
    fn one_shot(a: &mut [f64], b: &mut [f64], m: usize, stride: usize) -> bool {
        for c in 0..m {
            let p = (c..m)
                .max_by(|&i, &j| a[i * stride + c].abs().total_cmp(&a[j * stride + c].abs()))
                .unwrap_or(c);
            if a[p * stride + c] == 0.0 || !a[p * stride + c].is_finite() {
                return false;
            }
            if p != c {
                for k in 0..m {
                    a.swap(p * stride + k, c * stride + k);
                }
                b.swap(p, c);
            }
            for r in c + 1..m {
                let f = a[r * stride + c] / a[c * stride + c];
                for k in c..m {
                    a[r * stride + k] -= f * a[c * stride + k];
                }
                b[r] -= f * b[c];
            }
        }
        for c in (0..m).rev() {
            let mut s = b[c];
            for k in c + 1..m {
                s -= a[c * stride + k] * b[k];
            }
            b[c] = s / a[c * stride + c];
        }
        true
    }

    #[test]
    fn solves_as_the_one_shot_elimination_bit_for_bit_and_to_the_residual() {
        let mut seed = 0x9e3779b97f4a7c15u64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for m in 1..12 {
            for stride in [m, m + 3] {
                let a0: Vec<f64> = (0..m * stride).map(|_| rnd()).collect();
                let b0: Vec<f64> = (0..m).map(|_| rnd()).collect();
                let (mut a1, mut b1) = (a0.clone(), b0.clone());
                let (mut a2, mut b2) = (a0.clone(), b0.clone());
                let mut swaps = vec![0; m];
                assert!(one_shot(&mut a1, &mut b1, m, stride));
                assert!(factor_solve(&mut a2, &mut b2, &mut swaps, m, stride));
                assert_eq!(b1, b2, "m = {m}");
                for i in 0..m {
                    let r: f64 = (0..m).map(|k| a0[i * stride + k] * b2[k]).sum::<f64>() - b0[i];
                    assert!(r.abs() < 1e-10, "m = {m}: residual {r}");
                }
            }
        }
        let mut singular = vec![1.0, 2.0, 2.0, 4.0];
        assert!(!factor_solve(
            &mut singular,
            &mut [1.0, 1.0],
            &mut [0; 2],
            2,
            2
        ));
    }
}
