//! The time loop's Euler–Bernoulli end forces Kₑ(u + βu̇) + Mₑü + (Cₑ + αMₑ)u̇ (the nodal
//! recovery, `recovery.rs`), with each element's constants prepared once (EI/h, the
//! h-multiples of the consistent pattern): the operations of
//! `EulerBernoulli::end_forces_inv` and `inertia_forces`, in their order, so the same bits,
//! without a division or the element dispatch per step. Two neighbouring elements whose DOFs
//! run on contiguously are evaluated side by side, lane by lane (`Pair`), which the compiler
//! turns into packed arithmetic; each lane does exactly one element's scalar operations.

use crate::fe::element::{EulerBernoulli, Inertia};

/// `x[j..j + 4]` as an array.
#[inline(always)]
pub fn four(x: &[f64], j: usize) -> [f64; 4] {
    let s = &x[j..j + 4];
    [s[0], s[1], s[2], s[3]]
}

/// One element's constants.
#[derive(Debug, Clone, Copy)]
pub struct EbForces {
    inv_h: f64,
    /// EI/h
    k: f64,
    h: f64,
    /// 22h, 13h, 4h, 3h
    h22: f64,
    h13: f64,
    h4: f64,
    h3: f64,
    /// the consistent scales of Mₑ and Cₑ + αMₑ
    s: [f64; 2],
}

impl EbForces {
    pub fn new(el: &EulerBernoulli, inertia: &Inertia) -> Self {
        let h = el.h;
        EbForces {
            inv_h: 1.0 / h,
            k: el.section.ei / h,
            h,
            h22: 22.0 * h,
            h13: 13.0 * h,
            h4: 4.0 * h,
            h3: 3.0 * h,
            s: inertia.scales,
        }
    }

    #[inline(always)]
    pub fn dynamic(&self, u: &[f64; 4], v: &[f64; 4], a: &[f64; 4], beta: f64) -> [f64; 4] {
        let lanes = Pair::of(self, self);
        let spread = |x: &[f64; 4]| [[x[0], x[0]], [x[1], x[1]], [x[2], x[2]], [x[3], x[3]]];
        let f = lanes.dynamic(&spread(u), &spread(v), &spread(a), beta);
        [f[0][0], f[1][0], f[2][0], f[3][0]]
    }
}

type L = [f64; 2];

#[inline(always)]
fn add(a: L, b: L) -> L {
    [a[0] + b[0], a[1] + b[1]]
}
#[inline(always)]
fn sub(a: L, b: L) -> L {
    [a[0] - b[0], a[1] - b[1]]
}
#[inline(always)]
fn mul(a: L, b: L) -> L {
    [a[0] * b[0], a[1] * b[1]]
}
#[inline(always)]
fn cmul(c: f64, b: L) -> L {
    [c * b[0], c * b[1]]
}

/// Two elements' constants, lane by lane.
#[derive(Debug, Clone, Copy)]
pub struct Pair {
    inv_h: L,
    k: L,
    h: L,
    h22: L,
    h13: L,
    h4: L,
    h3: L,
    s0: L,
    s1: L,
}

impl Pair {
    pub fn of(a: &EbForces, b: &EbForces) -> Pair {
        Pair {
            inv_h: [a.inv_h, b.inv_h],
            k: [a.k, b.k],
            h: [a.h, b.h],
            h22: [a.h22, b.h22],
            h13: [a.h13, b.h13],
            h4: [a.h4, b.h4],
            h3: [a.h3, b.h3],
            s0: [a.s[0], b.s[0]],
            s1: [a.s[1], b.s[1]],
        }
    }

    /// The two elements' end forces from their nodal values lane by lane (`u[k][lane]`).
    #[inline(always)]
    pub fn dynamic(&self, u: &[L; 4], v: &[L; 4], a: &[L; 4], beta: f64) -> [L; 4] {
        // written out: `[_; 4]::map` is not always inlined
        let ub = [
            add(u[0], cmul(beta, v[0])),
            add(u[1], cmul(beta, v[1])),
            add(u[2], cmul(beta, v[2])),
            add(u[3], cmul(beta, v[3])),
        ];
        // deformation form (euler_bernoulli.rs `deformation`)
        let psi = mul(sub(ub[2], ub[0]), self.inv_h);
        let (p0, p1) = (sub(ub[1], psi), sub(ub[3], psi));
        let m0 = mul(self.k, add(cmul(4.0, p0), cmul(2.0, p1)));
        let m1 = mul(self.k, add(cmul(2.0, p0), cmul(4.0, p1)));
        let sv = mul(add(m0, m1), self.inv_h);
        // the consistent pattern applied to s₀a + s₁v (`consistent_pattern`)
        let gk = |k: usize| add(mul(self.s0, a[k]), mul(self.s1, v[k]));
        let g = [gk(0), gk(1), gk(2), gk(3)];
        let (h, h22, h13, h4, h3) = (self.h, self.h22, self.h13, self.h4, self.h3);
        let i0 = sub(
            add(add(cmul(156.0, g[0]), mul(h22, g[1])), cmul(54.0, g[2])),
            mul(h13, g[3]),
        );
        let i1 = mul(
            h,
            sub(
                add(add(cmul(22.0, g[0]), mul(h4, g[1])), cmul(13.0, g[2])),
                mul(h3, g[3]),
            ),
        );
        let i2 = sub(
            add(add(cmul(54.0, g[0]), mul(h13, g[1])), cmul(156.0, g[2])),
            mul(h22, g[3]),
        );
        let i3 = mul(
            h,
            add(
                sub(sub(cmul(-13.0, g[0]), mul(h3, g[1])), cmul(22.0, g[2])),
                mul(h4, g[3]),
            ),
        );
        let neg = [-sv[0], -sv[1]];
        [add(sv, i0), add(m0, i1), add(neg, i2), add(m1, i3)]
    }

    /// Elements e and e + 1 on the DOFs j … j + 5 of the padded state: their end forces.
    #[inline(always)]
    pub fn at(&self, y: &[f64], yd: &[f64], ydd: &[f64], j: usize, beta: f64) -> [[f64; 4]; 2] {
        let lanes = |x: &[f64]| {
            let s = &x[j..j + 6];
            [[s[0], s[2]], [s[1], s[3]], [s[2], s[4]], [s[3], s[5]]]
        };
        let f = self.dynamic(&lanes(y), &lanes(yd), &lanes(ydd), beta);
        [
            [f[0][0], f[1][0], f[2][0], f[3][0]],
            [f[0][1], f[1][1], f[2][1], f[3][1]],
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::element::Element;
    use crate::fe::factor::tests::uniform;
    use crate::model::mesh::Section;

    /// Nodal values of the order of a deck's (1e-2).
    fn values(n: usize, seed: u64) -> Vec<f64> {
        let mut state = seed + 1;
        (0..n).map(|_| 1e-2 * uniform(&mut state)).collect()
    }

    /// Both the single and the paired kernels give the generic element path's end forces,
    /// `end_forces_inv(u + βu̇) + inertia_forces(ü, u̇)`, to the bit, for two different elements.
    #[test]
    fn the_kernels_are_the_element_path_to_the_bit() {
        let el = |h: f64, ei: f64| {
            let section = Section {
                ei,
                mass: 20_000.0,
                damping: 1750.0,
                beam: Default::default(),
            };
            match Element::new(section, h) {
                Element::EulerBernoulli(e) => e,
                Element::Timoshenko(_) => unreachable!("an Euler–Bernoulli section"),
            }
        };
        let (a, b) = (el(1.0, 3.6e10), el(0.37, 1.1e9));
        let (alpha, beta) = (0.03, 2e-4);
        let ia = Element::EulerBernoulli(a).inertia(1750.0, alpha);
        let ib = Element::EulerBernoulli(b).inertia(1750.0, alpha);
        let generic = |e: &EulerBernoulli, inert: &Inertia, u: &[f64], v: &[f64], w: &[f64]| {
            let (u, v, w): ([f64; 4], [f64; 4], [f64; 4]) = (four(u, 0), four(v, 0), four(w, 0));
            let ub = [0, 1, 2, 3].map(|k| u[k] + beta * v[k]);
            let k = e.end_forces_inv(&ub, 1.0 / e.h);
            let i = e.inertia_forces(inert, &w, &v);
            [0, 1, 2, 3].map(|j| k[j] + i[j])
        };
        let bits = |f: [f64; 4]| f.map(f64::to_bits);
        for seed in 0..50 {
            let (y, yd, ydd) = (
                values(6, seed),
                values(6, seed + 100),
                values(6, seed + 200),
            );
            let (fa, fb) = (
                generic(&a, &ia, &y[..4], &yd[..4], &ydd[..4]),
                generic(&b, &ib, &y[2..], &yd[2..], &ydd[2..]),
            );
            let pair = Pair::of(&EbForces::new(&a, &ia), &EbForces::new(&b, &ib));
            let [pa, pb] = pair.at(&y, &yd, &ydd, 0, beta);
            assert_eq!((bits(pa), bits(pb)), (bits(fa), bits(fb)), "seed {seed}");
            let one =
                EbForces::new(&b, &ib).dynamic(&four(&y, 2), &four(&yd, 2), &four(&ydd, 2), beta);
            assert_eq!(bits(one), bits(fb), "seed {seed}");
        }
    }
}
