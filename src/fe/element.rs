//! The 2-node Euler–Bernoulli beam element with Hermite cubic shape functions.
//!
//! Local DOFs: [w₀, θ₀, w₁, θ₁] (deflection upward, rotation = dw/dx). Pure functions only.

/// Hermite shape functions and their x-derivatives at local coordinate `s = (x - x₀)/h ∈ [0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shape {
    /// N(s)
    pub n: [f64; 4],
    /// dN/dx
    pub dn: [f64; 4],
    /// d²N/dx²
    pub ddn: [f64; 4],
}

/// Evaluate N, N', N'' of an element of length `h` at local coordinate `s`.
pub fn shape(s: f64, h: f64) -> Shape {
    let s2 = s * s;
    let s3 = s2 * s;
    let n = [
        1.0 - 3.0 * s2 + 2.0 * s3,
        h * (s - 2.0 * s2 + s3),
        3.0 * s2 - 2.0 * s3,
        h * (s3 - s2),
    ];
    let dn = [
        (6.0 * s2 - 6.0 * s) / h,
        1.0 - 4.0 * s + 3.0 * s2,
        (6.0 * s - 6.0 * s2) / h,
        3.0 * s2 - 2.0 * s,
    ];
    let h2 = h * h;
    let ddn = [
        (12.0 * s - 6.0) / h2,
        (6.0 * s - 4.0) / h,
        (6.0 - 12.0 * s) / h2,
        (6.0 * s - 2.0) / h,
    ];
    Shape { n, dn, ddn }
}

/// Third derivative d³N/dx³ (constant over the element): gives the shear force V = −EI y'''.
pub fn third_derivative(h: f64) -> [f64; 4] {
    let h3 = h * h * h;
    [12.0 / h3, 6.0 / (h * h), -12.0 / h3, 6.0 / (h * h)]
}

/// Element stiffness ∫ EI N''ᵀN'' dx (Przemieniecki 1968, eq. 5.110).
pub fn stiffness(ei: f64, h: f64) -> [[f64; 4]; 4] {
    let k = ei / (h * h * h);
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
/// translation gives φ = 0 exactly and a rigid rotation φ of the order of the round-off of θ,
/// so the forces carry no round-off of order EI/h³·|w|, which the product Kₑu computed entry
/// by entry does.
pub fn end_forces(ei: f64, h: f64, u: &[f64; 4]) -> [f64; 4] {
    let psi = (u[2] - u[0]) / h;
    let (p0, p1) = (u[1] - psi, u[3] - psi);
    let k = ei / h;
    let m0 = k * (4.0 * p0 + 2.0 * p1);
    let m1 = k * (2.0 * p0 + 4.0 * p1);
    let v = (m0 + m1) / h;
    [v, m0, -v, m1]
}

/// Consistent matrix ∫ μ NᵀN dx for a per-length coefficient μ: mass (μ = ρ) or viscous damping
/// (μ = c, the seed's eq. 11 term ½∫c ẏ² dx). Przemieniecki 1968, eq. 11.32.
pub fn consistent(mu: f64, h: f64) -> [[f64; 4]; 4] {
    let m = mu * h / 420.0;
    let h2 = h * h;
    [
        [156.0 * m, 22.0 * h * m, 54.0 * m, -13.0 * h * m],
        [22.0 * h * m, 4.0 * h2 * m, 13.0 * h * m, -3.0 * h2 * m],
        [54.0 * m, 13.0 * h * m, 156.0 * m, -22.0 * h * m],
        [-13.0 * h * m, -3.0 * h2 * m, -22.0 * h * m, 4.0 * h2 * m],
    ]
}

/// Highest natural frequency (rad/s) of one free element, √λ_max(M_e⁻¹K_e). It bounds the
/// highest frequency of any assembled mesh from above (Irons & Treharne 1971), which is what
/// limits a conditionally stable time step. λ_max = C EI/(μ h⁴) with C from the unit element.
pub fn highest_omega(ei: f64, mu: f64, h: f64) -> f64 {
    use nalgebra::Matrix4;
    static UNIT: std::sync::OnceLock<f64> = std::sync::OnceLock::new();
    let c = *UNIT.get_or_init(|| {
        let k = Matrix4::from_fn(|i, j| stiffness(1.0, 1.0)[i][j]);
        let m = Matrix4::from_fn(|i, j| consistent(1.0, 1.0)[i][j]);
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
    (c * ei / (mu * h.powi(4))).sqrt()
}

/// Consistent nodal loads of a uniform load q (per length) on the element: ∫ q N dx.
pub fn uniform_load(q: f64, h: f64) -> [f64; 4] {
    [
        q * h / 2.0,
        q * h * h / 12.0,
        q * h / 2.0,
        -q * h * h / 12.0,
    ]
}

/// ∫ EI (w'')² dx over the element for nodal values `u` — the quadratic form uᵀKₑu evaluated
/// as a sum of squares of the (linear) curvature: h EI (κ₀² + κ₀κ₁ + κ₁²)/3. Unlike uᵀ(Kₑu) it
/// involves no cancellation between the large entries of Kₑ, which matters on fine meshes.
pub fn bending_form(ei: f64, h: f64, u: &[f64; 4]) -> f64 {
    let k = |s: f64| {
        shape(s, h)
            .ddn
            .iter()
            .zip(u)
            .map(|(a, b)| a * b)
            .sum::<f64>()
    };
    let (k0, k1) = (k(0.0), k(1.0));
    ei * h * (k0 * k0 + k0 * k1 + k1 * k1) / 3.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn end_forces_equal_the_stiffness_product() {
        let (ei, h) = (3.7e7, 0.8);
        let u = [0.013, -0.002, 0.021, 0.004];
        let k = stiffness(ei, h);
        let f = end_forces(ei, h, &u);
        for i in 0..4 {
            let ku: f64 = (0..4).map(|j| k[i][j] * u[j]).sum();
            assert!(
                (f[i] - ku).abs() <= 1e-12 * ku.abs().max(1.0),
                "{i}: {} vs {ku}",
                f[i]
            );
        }
        // a rigid translation loads nothing, exactly; a rigid rotation (w = a + b x) to the
        // round-off of b: EI/h · b · 1e-16 · |w|/(b h)
        let r = end_forces(ei, h, &[0.3, 0.0, 0.3, 0.0]);
        assert!(r.iter().all(|v| *v == 0.0), "{r:?}");
        let r = end_forces(ei, h, &[0.3, 0.01, 0.3 + 0.01 * h, 0.01]);
        let floor = ei / h * 6.0 * 1.2e-16 * 0.3 / h;
        assert!(
            r.iter().all(|v| v.abs() < 4.0 * floor),
            "{r:?} vs {floor:e}"
        );
        // the entry-by-entry product leaves far more on the same rigid rotation
        let ku: f64 = (0..4)
            .map(|j| k[0][j] * [0.3, 0.01, 0.3 + 0.01 * h, 0.01][j])
            .sum();
        assert!(ku.abs() > r[0].abs() || ku == 0.0);
    }

    /// The element bound lies above the highest frequency of an assembled mesh and within a
    /// factor 2 of it (0.55 for a uniform pinned mesh), so a dt from it is safe, not wasteful.
    #[test]
    fn element_frequency_bounds_the_mesh_spectrum() {
        use nalgebra::DMatrix;
        let (ei, mu, n, h) = (2e9, 3e3, 6, 1.5);
        let dofs = 2 * (n + 1);
        let (mut k, mut m) = (
            DMatrix::<f64>::zeros(dofs, dofs),
            DMatrix::<f64>::zeros(dofs, dofs),
        );
        for e in 0..n {
            let (ke, me) = (stiffness(ei, h), consistent(mu, h));
            for i in 0..4 {
                for j in 0..4 {
                    k[(2 * e + i, 2 * e + j)] += ke[i][j];
                    m[(2 * e + i, 2 * e + j)] += me[i][j];
                }
            }
        }
        // pinned ends: drop the end deflections
        let keep: Vec<usize> = (0..dofs).filter(|&d| d != 0 && d != 2 * n).collect();
        let k = k.select_rows(&keep).select_columns(&keep);
        let m = m.select_rows(&keep).select_columns(&keep);
        let li = m.cholesky().unwrap().l().try_inverse().unwrap();
        let top = (&li * k * li.transpose())
            .symmetric_eigen()
            .eigenvalues
            .max()
            .sqrt();
        let bound = highest_omega(ei, mu, h);
        assert!(
            top <= bound && top > 0.5 * bound,
            "mesh {top}, element bound {bound}"
        );
        // and it scales as h⁻²
        assert!((highest_omega(ei, mu, 2.0 * h) * 4.0 / bound - 1.0).abs() < 1e-12);
    }

    /// Gauss–Legendre 4-point rule on [0, 1]: exact for the degree-6 integrands here.
    fn gauss4(f: impl Fn(f64) -> f64) -> f64 {
        let x = [0.339_981_043_584_856, 0.861_136_311_594_053];
        let w = [0.652_145_154_862_546, 0.347_854_845_137_454];
        let mut sum = 0.0;
        for k in 0..2 {
            for sign in [-1.0, 1.0] {
                sum += w[k] * f(0.5 + 0.5 * sign * x[k]);
            }
        }
        0.5 * sum
    }

    #[test]
    fn matrices_match_quadrature_of_shape_functions() {
        let h = 1.7;
        let (ei, mu) = (3.0e8, 420.0);
        let k = stiffness(ei, h);
        let m = consistent(mu, h);
        for i in 0..4 {
            for j in 0..4 {
                let kq = gauss4(|s| ei * shape(s, h).ddn[i] * shape(s, h).ddn[j]) * h;
                let mq = gauss4(|s| mu * shape(s, h).n[i] * shape(s, h).n[j]) * h;
                assert!((k[i][j] - kq).abs() < 1e-9 * ei / h.powi(3), "K[{i}][{j}]");
                assert!((m[i][j] - mq).abs() < 1e-9 * mu * h, "M[{i}][{j}]");
            }
        }
    }

    #[test]
    fn shape_functions_interpolate_nodal_values_and_cubics() {
        let h = 2.5;
        let a = shape(0.0, h);
        let b = shape(1.0, h);
        assert_eq!(a.n, [1.0, 0.0, 0.0, 0.0]);
        assert_eq!(b.n, [0.0, 0.0, 1.0, 0.0]);
        assert_eq!(a.dn[1], 1.0);
        assert_eq!(b.dn[3], 1.0);
        // A cubic y = x³ on [0, h] is reproduced exactly, with its derivatives.
        let nodal = [0.0, 0.0, h * h * h, 3.0 * h * h];
        for s in [0.1, 0.37, 0.8] {
            let sh = shape(s, h);
            let x = s * h;
            let dot = |v: [f64; 4]| v.iter().zip(nodal).map(|(a, b)| a * b).sum::<f64>();
            assert!((dot(sh.n) - x * x * x).abs() < 1e-12);
            assert!((dot(sh.dn) - 3.0 * x * x).abs() < 1e-12);
            assert!((dot(sh.ddn) - 6.0 * x).abs() < 1e-12);
            assert!((dot(third_derivative(h)) - 6.0).abs() < 1e-12);
        }
    }

    #[test]
    fn uniform_load_is_integral_of_shape_functions() {
        let (q, h) = (-3.0, 1.3);
        let f = uniform_load(q, h);
        for (i, fi) in f.iter().enumerate() {
            let fq = gauss4(|s| q * shape(s, h).n[i]) * h;
            assert!((fi - fq).abs() < 1e-12);
        }
    }

    #[test]
    fn bending_form_equals_quadratic_form_of_stiffness() {
        let (ei, h) = (7.0, 0.8);
        let u = [0.3, -1.2, 0.7, 2.1];
        let k = stiffness(ei, h);
        let q: f64 = (0..4)
            .map(|i| (0..4).map(|j| u[i] * k[i][j] * u[j]).sum::<f64>())
            .sum();
        assert!((bending_form(ei, h, &u) - q).abs() < 1e-12 * q.abs());
    }
}
