//! The time loop's products with the assembled matrices (the Newmark right-hand side
//! M ÿ* + C ẏ*, issue 17), with each row's layout found once per bridge: a beam row couples
//! the DOFs of three consecutive nodes, six contiguous columns, and consecutive such rows
//! have their values one after another. Runs of those rows are read as chunks of six (no
//! index loads, one bounds check a row); the other rows (ends, supports, springs) take the
//! general sparse product. The same terms in the same order as `BridgeSystem::matvec` and
//! `matvec2`, so the same bits.

use crate::fe::assembly::BridgeSystem;

const BAND_ROW: usize = 6;

/// Rows [start, end) of six contiguous columns whose values follow one another from `at`.
#[derive(Debug, Clone)]
struct Run {
    start: usize,
    end: usize,
    at: usize,
}

#[derive(Debug, Clone)]
pub struct BandRows {
    runs: Vec<Run>,
    /// the first column of each band row (unused for the others)
    first: Vec<usize>,
    /// the rows outside the runs
    general: Vec<usize>,
}

impl BandRows {
    pub fn new(sys: &BridgeSystem) -> BandRows {
        let n = sys.size();
        let (cp, ri) = (&sys.col_ptr, &sys.row_idx);
        let band = |i: usize| {
            let (s, e) = (cp[i], cp[i + 1]);
            e - s == BAND_ROW && ri[e - 1] == ri[s] + BAND_ROW - 1
        };
        let (mut runs, mut general, mut first): (Vec<Run>, _, _) =
            (Vec::new(), Vec::new(), vec![0; n]);
        for i in 0..n {
            if !band(i) {
                general.push(i);
                continue;
            }
            first[i] = ri[cp[i]];
            match runs.last_mut() {
                Some(r) if r.end == i => r.end = i + 1,
                _ => runs.push(Run {
                    start: i,
                    end: i + 1,
                    at: cp[i],
                }),
            }
        }
        BandRows {
            runs,
            first,
            general,
        }
    }

    /// out = A x for a value array `a` over `sys`'s pattern.
    pub fn matvec(&self, sys: &BridgeSystem, a: &[f64], x: &[f64], out: &mut [f64]) {
        for r in &self.runs {
            let vals = &a[r.at..r.at + BAND_ROW * (r.end - r.start)];
            let rows = out[r.start..r.end]
                .iter_mut()
                .zip(vals.chunks_exact(BAND_ROW))
                .zip(&self.first[r.start..r.end]);
            for ((o, av), &j) in rows {
                let xv = &x[j..j + BAND_ROW];
                *o = av.iter().zip(xv).map(|(v, x)| v * x).sum();
            }
        }
        for &i in &self.general {
            let r = sys.col_ptr[i]..sys.col_ptr[i + 1];
            out[i] = sys.row_idx[r.clone()]
                .iter()
                .zip(&a[r])
                .map(|(&j, &v)| v * x[j])
                .sum();
        }
    }

    /// out = A x + B y over `sys`'s pattern.
    pub fn matvec2(
        &self,
        sys: &BridgeSystem,
        (a, x): (&[f64], &[f64]),
        (b, y): (&[f64], &[f64]),
        out: &mut [f64],
    ) {
        for r in &self.runs {
            let len = BAND_ROW * (r.end - r.start);
            let (av, bv) = (&a[r.at..r.at + len], &b[r.at..r.at + len]);
            let rows = out[r.start..r.end]
                .iter_mut()
                .zip(av.chunks_exact(BAND_ROW).zip(bv.chunks_exact(BAND_ROW)))
                .zip(&self.first[r.start..r.end]);
            for ((o, (ar, br)), &j) in rows {
                let (xv, yv) = (&x[j..j + BAND_ROW], &y[j..j + BAND_ROW]);
                let mut s = 0.0;
                for k in 0..BAND_ROW {
                    s += ar[k] * xv[k] + br[k] * yv[k];
                }
                *o = s;
            }
        }
        for &i in &self.general {
            let r = sys.col_ptr[i]..sys.col_ptr[i + 1];
            let mut s = 0.0;
            for ((&j, &av), &bv) in sys.row_idx[r.clone()].iter().zip(&a[r.clone()]).zip(&b[r]) {
                s += av * x[j] + bv * y[j];
            }
            out[i] = s;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::factor::tests::uniform;
    use crate::model::mesh::{Mesh, Section};
    use crate::model::support::Support;

    fn values(n: usize, seed: u64) -> Vec<f64> {
        let mut state = seed;
        (0..n).map(|_| uniform(&mut state)).collect()
    }

    /// Bit for bit the products of `BridgeSystem::matvec` and `matvec2`, on meshes whose
    /// patterns have band rows, end rows, supports inside and springs.
    #[test]
    fn the_band_products_are_the_sparse_ones_to_the_bit() {
        let sec = Section {
            ei: 2.0e8,
            mass: 100.0,
            damping: 3.0,
            beam: Default::default(),
        };
        let spring = Support::Elastic {
            vertical: 1.0e7,
            rotational: 0.0,
        };
        for (spans, supports, n) in [
            (vec![10.0], vec![Support::Pinned, Support::Pinned], 7),
            (vec![10.0], vec![Support::Fixed, Support::Free], 1),
            (vec![10.0, 12.0], vec![Support::Pinned; 3], 5),
            (
                vec![10.0, 12.0],
                vec![Support::Free, spring, Support::Fixed],
                4,
            ),
        ] {
            let mesh = Mesh::uniform(&spans, &supports, sec, n);
            let sys = BridgeSystem::assemble(&mesh);
            let rows = BandRows::new(&sys);
            let size = sys.size();
            // both kinds of row are exercised (one element: end rows only)
            assert!(!rows.general.is_empty());
            assert_eq!(rows.runs.is_empty(), n == 1, "{spans:?}");
            let (x, y) = (values(size, 1), values(size, 2));
            let (mut want, mut got) = (vec![0.0; size], vec![0.0; size]);
            sys.matvec(&sys.m, &x, &mut want);
            rows.matvec(&sys, &sys.m, &x, &mut got);
            assert_eq!(bits(&want), bits(&got), "{spans:?} {supports:?}");
            sys.matvec2(&sys.m, &x, &sys.c, &y, &mut want);
            rows.matvec2(&sys, (&sys.m, &x), (&sys.c, &y), &mut got);
            assert_eq!(bits(&want), bits(&got), "{spans:?} {supports:?}");
        }
    }

    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }
}
