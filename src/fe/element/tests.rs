//! The element's matrices against quadrature of its shape functions, its deformation-form
//! forces against the product, and its frequency bound against an assembled mesh.

use super::*;
use crate::model::mesh::Beam;

fn el(ei: f64, mu: f64, h: f64) -> Element {
    Element::new(
        Section {
            ei,
            mass: mu,
            damping: 0.0,
            beam: Beam::EulerBernoulli,
        },
        h,
    )
}
fn shape(s: f64, h: f64) -> Shape {
    el(1.0, 1.0, h).shape(s)
}
fn third_derivative(h: f64) -> [f64; 4] {
    match el(1.0, 1.0, h) {
        Element::EulerBernoulli(e) => e.third_derivative(),
        Element::Timoshenko(_) => unreachable!("an Euler–Bernoulli section"),
    }
}
fn stiffness(ei: f64, h: f64) -> [[f64; 4]; 4] {
    el(ei, 1.0, h).stiffness()
}
fn consistent(mu: f64, h: f64) -> [[f64; 4]; 4] {
    el(1.0, mu, h).mass()
}
fn end_forces(ei: f64, h: f64, u: &[f64; 4]) -> [f64; 4] {
    el(ei, 1.0, h).end_forces(u)
}
fn highest_omega(ei: f64, mu: f64, h: f64) -> f64 {
    el(ei, mu, h).highest_omega()
}
fn uniform_load(q: f64, h: f64) -> [f64; 4] {
    el(1.0, 1.0, h).uniform_load(q)
}
fn bending_form(ei: f64, h: f64, u: &[f64; 4]) -> f64 {
    el(ei, 1.0, h).bending_form(u)
}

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

#[test]
fn moment_and_shear_rows_are_minus_ei_times_the_derivatives() {
    let e = el(3.0, 1.0, 0.9);
    let u = [0.1, -0.4, 0.3, 0.2];
    let s = 0.3;
    let row: f64 = e.moment_row(s).iter().zip(&u).map(|(a, b)| a * b).sum();
    assert!((row - e.moment(s, &u)).abs() < 1e-12);
    let curv: f64 = e.shape(s).ddn.iter().zip(&u).map(|(a, b)| a * b).sum();
    assert!((e.moment(s, &u) + 3.0 * curv).abs() < 1e-12);
    let v: f64 = e.shear_row(s).iter().zip(&u).map(|(a, b)| a * b).sum();
    let third: f64 = third_derivative(0.9)
        .iter()
        .zip(&u)
        .map(|(a, b)| a * b)
        .sum();
    assert!((v + 3.0 * third).abs() < 1e-12);
}
