//! The 2-node Euler–Bernoulli beam element with Hermite cubic shape functions.
//!
//! Local DOFs: [w₀, θ₀, w₁, θ₁] (deflection upward, rotation = dw/dx). The bending moment is
//! M = −EI w″ and the shear V = dM/dx = −EI w‴.

use super::{EnergyRows, Inertia, Shape};
use crate::model::hermite;
use crate::model::mesh::Section;

/// One Euler–Bernoulli element: its section and length h.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerBernoulli {
    pub section: Section,
    /// length, m
    pub h: f64,
}

impl EulerBernoulli {
    /// N, N′, N″ at local coordinate `s = (x - x₀)/h ∈ [0, 1]`: the Hermite cubics.
    #[inline]
    pub fn shape(&self, s: f64) -> Shape {
        let h = self.h;
        let [b, db, ddb] = hermite::cubic(s);
        let h2 = h * h;
        Shape {
            n: [b[0], h * b[1], b[2], h * b[3]],
            dn: [db[0] / h, db[1], db[2] / h, db[3]],
            ddn: [ddb[0] / h2, ddb[1] / h, ddb[2] / h2, ddb[3] / h],
        }
    }

    /// Third derivative d³N/dx³ (constant over the element).
    #[inline]
    pub fn third_derivative(&self) -> [f64; 4] {
        let h = self.h;
        let h3 = h * h * h;
        let t = hermite::THIRD;
        [t[0] / h3, t[1] / (h * h), t[2] / h3, t[3] / (h * h)]
    }

    /// The row r with M(s) = r·u: −EI N″(s).
    #[inline]
    pub fn moment_row(&self, s: f64) -> [f64; 4] {
        let ei = self.section.ei;
        self.shape(s).ddn.map(|v| -ei * v)
    }

    /// The row r with V = r·u: −EI N‴ (constant over the element).
    #[inline]
    pub fn shear_row(&self) -> [f64; 4] {
        let ei = self.section.ei;
        self.third_derivative().map(|v| -ei * v)
    }

    /// M(s) = −EI w″(s) for the nodal values `u` (the curvature summed first).
    #[inline]
    pub fn moment(&self, s: f64, u: &[f64; 4]) -> f64 {
        let curv: f64 = self.shape(s).ddn.iter().zip(u).map(|(a, b)| a * b).sum();
        -self.section.ei * curv
    }

    /// Element stiffness ∫ EI N″ᵀN″ dx (Przemieniecki 1968, eq. 5.110).
    pub fn stiffness(&self) -> [[f64; 4]; 4] {
        let h = self.h;
        let k = self.section.ei / (h * h * h);
        let h2 = h * h;
        [
            [12.0 * k, 6.0 * h * k, -12.0 * k, 6.0 * h * k],
            [6.0 * h * k, 4.0 * h2 * k, -6.0 * h * k, 2.0 * h2 * k],
            [-12.0 * k, -6.0 * h * k, 12.0 * k, -6.0 * h * k],
            [6.0 * h * k, 2.0 * h2 * k, -6.0 * h * k, 4.0 * h2 * k],
        ]
    }

    /// Kₑu evaluated in deformation form: with the chord slope ψ = (w₁ − w₀)/h and the end
    /// rotations relative to the chord φ₀ = θ₀ − ψ, φ₁ = θ₁ − ψ, the end moments are
    /// m₀ = EI/h (4φ₀ + 2φ₁), m₁ = EI/h (2φ₀ + 4φ₁) and the shear (m₀ + m₁)/h, so
    /// Kₑu = [(m₀ + m₁)/h, m₀, −(m₀ + m₁)/h, m₁] (Przemieniecki 1968, §5.5, K = GᵀDG). A rigid
    /// translation gives φ = 0 exactly and a rigid rotation φ of the order of the round-off of
    /// θ, so the forces carry no round-off of order EI/h³·|w|, which the product Kₑu computed
    /// entry by entry does.
    #[inline]
    pub fn end_forces(&self, u: &[f64; 4]) -> [f64; 4] {
        let h = self.h;
        self.deformation(u, |x| x / h)
    }

    /// `end_forces` with the divisions by h replaced by products with a stored `inv_h` = 1/h
    /// (the recovery in the time loop; it rounds differently in the last bit).
    #[inline]
    pub fn end_forces_inv(&self, u: &[f64; 4], inv_h: f64) -> [f64; 4] {
        self.deformation(u, |x| x * inv_h)
    }

    #[inline]
    fn deformation(&self, u: &[f64; 4], per_h: impl Fn(f64) -> f64) -> [f64; 4] {
        let psi = per_h(u[2] - u[0]);
        let (p0, p1) = (u[1] - psi, u[3] - psi);
        let k = self.section.ei / self.h;
        let m0 = k * (4.0 * p0 + 2.0 * p1);
        let m1 = k * (2.0 * p0 + 4.0 * p1);
        let v = per_h(m0 + m1);
        [v, m0, -v, m1]
    }

    /// ∫ EI (w″)² dx over the element for nodal values `u` — the quadratic form uᵀKₑu
    /// evaluated as a sum of squares of the (linear) curvature: h EI (κ₀² + κ₀κ₁ + κ₁²)/3.
    /// Unlike uᵀ(Kₑu) it involves no cancellation between the large entries of Kₑ, which
    /// matters on fine meshes.
    pub fn bending_form(&self, u: &[f64; 4]) -> f64 {
        let k = |s: f64| {
            self.shape(s)
                .ddn
                .iter()
                .zip(u)
                .map(|(a, b)| a * b)
                .sum::<f64>()
        };
        let (k0, k1) = (k(0.0), k(1.0));
        self.section.ei * self.h * (k0 * k0 + k0 * k1 + k1 * k1) / 3.0
    }

    /// N″ at both ends and EI h: the bending form is EI h (κ₀² + κ₀κ₁ + κ₁²)/3, κ = N″·u;
    /// no shear energy.
    pub fn energy_rows(&self) -> EnergyRows {
        EnergyRows {
            curvature: [self.shape(0.0).ddn, self.shape(1.0).ddn],
            ei_h: self.section.ei * self.h,
            shear: [0.0; 4],
            kga_h: 0.0,
        }
    }

    /// Consistent mass ρ ∫ NᵀN dx.
    pub fn mass(&self) -> [[f64; 4]; 4] {
        self.consistent(self.section.mass)
    }

    /// Consistent viscous damping c ∫ NᵀN dx.
    pub fn damping(&self) -> [[f64; 4]; 4] {
        self.consistent(self.section.damping)
    }

    /// Mₑ and Cₑ + αMₑ share the pattern P: the scales ρh/420 and (c + αρ)h/420.
    pub fn inertia(&self, viscous: f64, alpha: f64) -> Inertia {
        let m = self.section.mass;
        Inertia {
            scales: [
                self.consistent_scale(m),
                self.consistent_scale(viscous + alpha * m),
            ],
            matrices: None,
        }
    }

    /// Mₑa + Cₑv = P(s₀a + s₁v) in one product.
    #[inline]
    pub fn inertia_forces(&self, i: &Inertia, a: &[f64; 4], v: &[f64; 4]) -> [f64; 4] {
        let sc = i.scales;
        let g = [0, 1, 2, 3].map(|k| sc[0] * a[k] + sc[1] * v[k]);
        self.consistent_pattern(&g)
    }

    /// Consistent matrix ∫ μ NᵀN dx for a per-length coefficient μ: mass (μ = ρ) or viscous
    /// damping (μ = c, the seed's eq. 11 term ½∫c ẏ² dx). Przemieniecki 1968, eq. 11.32.
    pub fn consistent(&self, mu: f64) -> [[f64; 4]; 4] {
        let h = self.h;
        let m = mu * h / 420.0;
        let h2 = h * h;
        [
            [156.0 * m, 22.0 * h * m, 54.0 * m, -13.0 * h * m],
            [22.0 * h * m, 4.0 * h2 * m, 13.0 * h * m, -3.0 * h2 * m],
            [54.0 * m, 13.0 * h * m, 156.0 * m, -22.0 * h * m],
            [-13.0 * h * m, -3.0 * h2 * m, -22.0 * h * m, 4.0 * h2 * m],
        ]
    }

    /// The factor μh/420 of the consistent matrix, which `consistent_pattern` leaves out.
    #[inline]
    pub fn consistent_scale(&self, mu: f64) -> f64 {
        mu * self.h / 420.0
    }

    /// The consistent pattern P (`consistent(μ)` = μh/420 · P) applied to `g`.
    #[inline]
    pub fn consistent_pattern(&self, g: &[f64; 4]) -> [f64; 4] {
        let h = self.h;
        [
            156.0 * g[0] + 22.0 * h * g[1] + 54.0 * g[2] - 13.0 * h * g[3],
            h * (22.0 * g[0] + 4.0 * h * g[1] + 13.0 * g[2] - 3.0 * h * g[3]),
            54.0 * g[0] + 13.0 * h * g[1] + 156.0 * g[2] - 22.0 * h * g[3],
            h * (-13.0 * g[0] - 3.0 * h * g[1] - 22.0 * g[2] + 4.0 * h * g[3]),
        ]
    }

    /// Consistent nodal loads of a uniform load q (per length) on the element: ∫ q N dx.
    pub fn uniform_load(&self, q: f64) -> [f64; 4] {
        let h = self.h;
        [
            q * h / 2.0,
            q * h * h / 12.0,
            q * h / 2.0,
            -q * h * h / 12.0,
        ]
    }

    /// Highest natural frequency (rad/s) of the free element, √λ_max(M_e⁻¹K_e). It bounds the
    /// highest frequency of any assembled mesh from above (Irons & Treharne 1971), which is
    /// what limits a conditionally stable time step. λ_max = C EI/(ρ h⁴) with C from the unit
    /// element.
    pub fn highest_omega(&self) -> f64 {
        use nalgebra::Matrix4;
        static UNIT: std::sync::OnceLock<f64> = std::sync::OnceLock::new();
        let c = *UNIT.get_or_init(|| {
            let unit = EulerBernoulli {
                section: Section {
                    ei: 1.0,
                    ..self.section
                },
                h: 1.0,
            };
            let k = Matrix4::from_fn(|i, j| unit.stiffness()[i][j]);
            let m = Matrix4::from_fn(|i, j| unit.consistent(1.0)[i][j]);
            match m.cholesky() {
                Some(ch) => {
                    let li = ch.l().try_inverse().unwrap_or_else(Matrix4::zeros);
                    (li * k * li.transpose())
                        .symmetric_eigen()
                        .eigenvalues
                        .max()
                }
                None => f64::INFINITY,
            }
        });
        let s = self.section;
        (c * s.ei / (s.mass * self.h.powi(4))).sqrt()
    }
}
