//! The shifted bridge operator `A = K + σM` applied in double-double (compensated) arithmetic,
//! with K taken element by element, so that residuals `b − A x` are accurate on fine meshes.
//!
//! On a mesh of element length h over a length L, K's entries are of order EI/h³ while a smooth
//! deflection's elastic forces are of order EI/L³: a residual formed in double precision loses
//! about (L/h)³ of its digits to cancellation, and the assembled K + σM is itself rounded
//! (its diagonal carries ε·24EI/h³, which swamps σM beyond a few thousand elements). A sparse
//! Cholesky solve of that rounded matrix returns vectors whose Rayleigh quotient is off by
//! about ε²(L/h)⁷ relative (1e-2 at 20,000 elements over a span). Products here are exact
//! (fused multiply-add splits) and sums compensated (Knuth's TwoSum), and every element's
//! stiffness acts on its own four DOFs, so a rigid-body motion produces no spurious force:
//! the result is the residual as if computed in twice the working precision.

use crate::fe::assembly::BridgeSystem;
use crate::fe::element::{Element, EnergyRows};
use crate::model::mesh::Mesh;

/// An element's stiffness matrix and its four equation numbers.
type ElementStiffness = ([[f64; 4]; 4], [Option<usize>; 4]);

/// A number and its Veltkamp split: (value, high half, low half), high + low = value exactly,
/// each with at most 26 significant bits, so products of halves are exact (Dekker 1971).
type Split = (f64, f64, f64);

/// `A = K + σ M` of one bridge, for exact residuals.
#[derive(Debug, Clone)]
pub struct ShiftedOperator<'a> {
    sys: &'a BridgeSystem,
    elements: Vec<ElementStiffness>,
    springs: Vec<(usize, f64)>,
    /// each element's stiffness entries split (`Split`), row by row
    split_k: Vec<[Split; 16]>,
    /// x split for the current product, one entry per DOF
    split_x: Vec<Split>,
    /// per element: the rows of its strain energy (end curvatures, shear strain)
    energy: Vec<EnergyRows>,
    sigma_m: Vec<Split>,
    lo: Vec<f64>,
}

/// (hi, lo) += c · v, the product exact and the sum compensated.
#[inline]
fn exact_add(hi: &mut f64, lo: &mut f64, c: f64, v: f64) {
    let p = c * v;
    let pe = c.mul_add(v, -p);
    let (s, se) = two_sum(*hi, p);
    *hi = s;
    *lo += pe + se;
}

/// `exact_add` of split factors: the product's rounding error from the halves (Dekker's
/// TwoProduct), the same exact number `mul_add` gives, without a call to a software `fma`
/// on targets built without the FMA instruction. `sign` is ±1.
#[inline]
fn exact_add_split(hi: &mut f64, lo: &mut f64, sign: f64, c: &Split, v: &Split) {
    let p = c.0 * v.0;
    let pe = ((c.1 * v.1 - p) + c.1 * v.2 + c.2 * v.1) + c.2 * v.2;
    let (s, se) = two_sum(*hi, sign * p);
    *hi = s;
    *lo += sign * pe + se;
}

/// Veltkamp's split of `a` (`Split`); exact for |a| below about 1e300.
#[inline]
fn split(a: f64) -> Split {
    let t = 134_217_729.0 * a; // 2^27 + 1
    let h = t - (t - a);
    (a, h, a - h)
}

/// s + e = a + b exactly (Knuth).
#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

impl<'a> ShiftedOperator<'a> {
    pub fn new(sys: &'a BridgeSystem, mesh: &Mesh, sigma: f64) -> ShiftedOperator<'a> {
        let elements: Vec<ElementStiffness> = (0..mesh.element_count())
            .map(|e| (Element::of(mesh, e).stiffness(), sys.dofs.element(e)))
            .collect();
        let split_k = elements
            .iter()
            .map(|(ke, _)| std::array::from_fn(|k| split(ke[k / 4][k % 4])))
            .collect();
        let mut springs = Vec::new();
        for &(node, s) in &mesh.supports {
            for (k, spring) in s.springs().iter().enumerate() {
                if let Some(d) = sys.dofs.node_dofs[node][k] {
                    if *spring != 0.0 {
                        springs.push((d, *spring));
                    }
                }
            }
        }
        let energy = (0..mesh.element_count())
            .map(|e| Element::of(mesh, e).energy_rows())
            .collect();
        ShiftedOperator {
            sys,
            elements,
            energy,
            springs,
            split_k,
            split_x: vec![(0.0, 0.0, 0.0); sys.size()],
            sigma_m: sys.m.iter().map(|m| split(sigma * m)).collect(),
            lo: vec![0.0; sys.size()],
        }
    }

    /// `out = b − A x`.
    pub fn residual(&mut self, x: &[f64], b: &[f64], out: &mut [f64]) {
        self.accumulate(x, Some(b), out);
    }

    /// `out = A x`.
    pub fn apply(&mut self, x: &[f64], out: &mut [f64]) {
        self.accumulate(x, None, out);
    }

    /// `xᵀ K x` as ∫ EI κ² dx (+ ∫ κGA γ² dx for a shear-deformable element) plus the support
    /// springs, each element's end curvatures κ = N''·u (and shear strain γ) summed exactly
    /// (the four terms cancel to a part in (L/h)² for a smooth x).
    /// Not `x · (K x)`: that is first-order sensitive to the rounding of Kₑ's entries 12EI/h³ …
    /// (1.7e-8 relative at 20,000 elements), the curvatures only to that of N'' (ε L/h).
    pub fn stiffness_form(&self, x: &[f64]) -> f64 {
        let mut sum = 0.0;
        for (e, rows) in self.energy.iter().enumerate() {
            let [k0, k1, g] = self.element_strains(e, x);
            sum += rows.ei_h * (k0 * k0 + k0 * k1 + k1 * k1) / 3.0;
            if rows.kga_h != 0.0 {
                sum += rows.kga_h * g * g;
            }
        }
        for &(d, s) in &self.springs {
            sum += s * x[d] * x[d];
        }
        sum
    }

    /// Element `e`'s end curvatures and shear strain of `x` (κ₀, κ₁, γ), each summed exactly.
    fn element_strains(&self, e: usize, x: &[f64]) -> [f64; 3] {
        let (rows, map) = (&self.energy[e], &self.elements[e].1);
        let [b0, b1] = rows.curvature;
        let (mut k0, mut l0, mut k1, mut l1) = (0.0, 0.0, 0.0, 0.0);
        let (mut g, mut lg) = (0.0, 0.0);
        for (k, d) in map.iter().enumerate() {
            if let Some(j) = *d {
                exact_add(&mut k0, &mut l0, b0[k], x[j]);
                exact_add(&mut k1, &mut l1, b1[k], x[j]);
                exact_add(&mut g, &mut lg, rows.shear[k], x[j]);
            }
        }
        [k0 + l0, k1 + l1, g + lg]
    }

    /// Each element's end curvatures and shear strain of `x` (κ₀, κ₁, γ), each summed exactly
    /// as in `stiffness_form`, into `out` (one entry per element).
    pub fn strains(&self, x: &[f64], out: &mut [[f64; 3]]) {
        for (e, o) in out.iter_mut().enumerate().take(self.elements.len()) {
            *o = self.element_strains(e, x);
        }
    }

    /// xᵀ K y from the `strains` of x and y (the bilinear `stiffness_form`): ∫ EI κₓκᵧ dx
    /// (+ ∫ κGA γₓγᵧ dx) plus the support springs. The product K y of the element matrices,
    /// even summed exactly, is off by about ε (L/h)² on smooth y (their entries are rounded):
    /// 2e-6 at 100,000 elements on 100 m, which mixed the Ritz vectors of neighbouring modes
    /// by 1.5e-7 in the subspace iteration's projection.
    pub fn strain_product(&self, x: &[f64], sx: &[[f64; 3]], y: &[f64], sy: &[[f64; 3]]) -> f64 {
        let mut sum = 0.0;
        for ((a, b), rows) in sx.iter().zip(sy).zip(&self.energy) {
            sum +=
                rows.ei_h * (a[0] * b[0] + 0.5 * (a[0] * b[1] + a[1] * b[0]) + a[1] * b[1]) / 3.0;
            if rows.kga_h != 0.0 {
                sum += rows.kga_h * a[2] * b[2];
            }
        }
        for &(d, s) in &self.springs {
            sum += s * x[d] * y[d];
        }
        sum
    }

    /// The number of elements (the length of a `strains` record).
    pub fn element_count(&self) -> usize {
        self.elements.len()
    }

    fn accumulate(&mut self, x: &[f64], b: Option<&[f64]>, out: &mut [f64]) {
        let sign = if b.is_some() { -1.0 } else { 1.0 };
        match b {
            Some(b) => out.copy_from_slice(b),
            None => out.iter_mut().for_each(|v| *v = 0.0),
        }
        let lo = &mut self.lo;
        lo.iter_mut().for_each(|v| *v = 0.0);
        for (s, &v) in self.split_x.iter_mut().zip(x) {
            *s = split(v);
        }
        let xs = &self.split_x;
        const ZERO: Split = (0.0, 0.0, 0.0);
        for ((_, map), ks) in self.elements.iter().zip(&self.split_k) {
            // the element's four forces in double-double, four independent sums side by side
            let xe = map.map(|d| d.map_or(ZERO, |j| xs[j]));
            let (mut h, mut l) = ([0.0; 4], [0.0; 4]);
            for c in 0..4 {
                for a in 0..4 {
                    exact_add_split(&mut h[a], &mut l[a], sign, &ks[4 * a + c], &xe[c]);
                }
            }
            for (a, ra) in map.iter().enumerate() {
                if let Some(i) = *ra {
                    let (s, se) = two_sum(out[i], h[a]);
                    out[i] = s;
                    lo[i] += l[a] + se;
                }
            }
        }
        for &(d, s) in &self.springs {
            exact_add(&mut out[d], &mut lo[d], sign * s, x[d]);
        }
        let sys = self.sys;
        // σ = 0 (a static solve): no mass term to add
        let rows = if self.sigma_m.iter().any(|s| s.0 != 0.0) {
            sys.size()
        } else {
            0
        };
        for i in 0..rows {
            for p in sys.col_ptr[i]..sys.col_ptr[i + 1] {
                let j = sys.row_idx[p];
                exact_add_split(&mut out[i], &mut lo[i], sign, &self.sigma_m[p], &xs[j]);
            }
        }
        for (o, l) in out.iter_mut().zip(lo.iter()) {
            *o += *l;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::mesh::Section;
    use crate::model::support::Support;

    /// A rigid-body translation of a free beam: K x = 0 exactly (the assembled, rounded K gives
    /// a residue of order ε·EI/h³ per node), and σ M x equals σ ρ h per interior deflection.
    #[test]
    fn a_rigid_motion_has_no_elastic_residual() {
        let sec = Section {
            ei: 207e9 * 0.174,
            mass: 20_000.0,
            damping: 0.0,
            beam: Default::default(),
        };
        let mesh = Mesh::uniform(&[100.0], &[Support::Free, Support::Free], sec, 3000);
        let sys = BridgeSystem::assemble(&mesh);
        let n = sys.size();
        let x: Vec<f64> = (0..n).map(|i| if i % 2 == 0 { 1.0 } else { 0.0 }).collect();
        let mut op = ShiftedOperator::new(&sys, &mesh, 0.0);
        let mut out = vec![0.0; n];
        op.apply(&x, &mut out);
        assert!(out.iter().all(|v| *v == 0.0), "{:?}", &out[..4]);
        let mut plain = vec![0.0; n];
        sys.matvec(&sys.k, &x, &mut plain);
        assert!(
            plain.iter().any(|v| *v != 0.0),
            "the assembled K is exact too: the test shows nothing"
        );
        let sigma = 1e-3;
        let mut op = ShiftedOperator::new(&sys, &mesh, sigma);
        op.apply(&x, &mut out);
        let h = 100.0 / 3000.0;
        let want = sigma * sec.mass * h;
        assert!((out[2] / want - 1.0).abs() < 1e-12, "{} vs {want}", out[2]);
    }

    /// On a Timoshenko mesh the form carries the shear energy: it is xᵀ(Kx) of the assembled K,
    /// and the operator's product is that K's.
    #[test]
    fn the_stiffness_form_includes_the_shear_energy() {
        let sec = Section {
            ei: 3.0e9,
            mass: 5000.0,
            damping: 0.0,
            beam: crate::model::mesh::Beam::Timoshenko {
                kga: 2.0e9,
                i_over_a: 0.3,
            },
        };
        let mesh = Mesh::uniform(&[10.0], &[Support::Pinned, Support::Fixed], sec, 7);
        let sys = BridgeSystem::assemble(&mesh);
        let n = sys.size();
        let x: Vec<f64> = (0..n).map(|i| (0.7 * i as f64).sin() + 0.1).collect();
        let mut kx = vec![0.0; n];
        sys.matvec(&sys.k, &x, &mut kx);
        let want: f64 = x.iter().zip(&kx).map(|(a, b)| a * b).sum();
        let mut op = ShiftedOperator::new(&sys, &mesh, 0.0);
        assert!((op.stiffness_form(&x) / want - 1.0).abs() < 1e-12);
        assert!((sys.stiffness_form(&mesh, &x) / want - 1.0).abs() < 1e-12);
        let mut out = vec![0.0; n];
        op.apply(&x, &mut out);
        let big = kx.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(out
            .iter()
            .zip(&kx)
            .all(|(a, b)| (a - b).abs() < 1e-12 * big));
        // the bilinear form: the quadratic one on the diagonal, xᵀKy of the assembled K off it
        let ne = mesh.element_count();
        let (mut sx, mut sy) = (vec![[0.0; 3]; ne], vec![[0.0; 3]; ne]);
        let y: Vec<f64> = (0..n).map(|i| (1.3 * i as f64).cos()).collect();
        op.strains(&x, &mut sx);
        op.strains(&y, &mut sy);
        assert_eq!(op.strain_product(&x, &sx, &x, &sx), op.stiffness_form(&x));
        sys.matvec(&sys.k, &y, &mut kx);
        let want_xy: f64 = x.iter().zip(&kx).map(|(a, b)| a * b).sum();
        let xy = op.strain_product(&x, &sx, &y, &sy);
        assert!((xy / want_xy - 1.0).abs() < 1e-12, "{xy} vs {want_xy}");
        assert!((op.strain_product(&y, &sy, &x, &sx) / xy - 1.0).abs() < 1e-15);
        // without the shear term the form would be smaller by ∫κGA γ² dx
        let eb_part: f64 = (0..mesh.element_count())
            .map(|e| {
                let r = Element::of(&mesh, e).energy_rows();
                let u = sys.dofs.gather(e, &x);
                let dot = |a: &[f64; 4]| a.iter().zip(&u).map(|(p, q)| p * q).sum::<f64>();
                let (k0, k1) = (dot(&r.curvature[0]), dot(&r.curvature[1]));
                r.ei_h * (k0 * k0 + k0 * k1 + k1 * k1) / 3.0
            })
            .sum();
        assert!(eb_part < 0.999 * want, "{eb_part} vs {want}");
    }
}
