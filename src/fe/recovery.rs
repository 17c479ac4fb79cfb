//! Nodal bending moments and shear forces recovered from element equilibrium.
//!
//! The curvature −EI w'' of a cubic element is exact only where the element carries no load;
//! at a node next to a moving axle it is off by the load's share, and averaging the two
//! elements' end values does not fix a pinned end (1.7 kN m at x = 0 on the seed case, where
//! the exact value is 0). Equilibrium of each element instead gives its end forces,
//! f = Kₑu + Cₑu̇ + Mₑü − fₑ(loads) (Cook et al. 2002, §2.10: "consistent" nodal forces), whose
//! rotational entries are the end moments: M(x₀) = f_θ₀, M(x₁) = −f_θ₁, and whose
//! translational ones the shears: V(x₀) = −f_w₀, V(x₁) = f_w₁ (M = −EI w'', V = dM/dx). At a
//! pinned or free end the nodal equation makes f_θ the applied moment, zero, to round-off.

use crate::fe::assembly::BridgeSystem;
use crate::model::mesh::Mesh;

/// A point force on the deck at one instant: its element, the shape functions N at the point,
/// and the force, upward positive (N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointLoad {
    pub element: usize,
    pub n: [f64; 4],
    pub force: f64,
}

#[derive(Debug, Clone)]
struct ElementData {
    dofs: [usize; 4],
    /// EI/h and 1/h (the deformation form of `element::end_forces`, without its divisions)
    ei_h: f64,
    inv_h: f64,
    h: f64,
    /// ρh/420 and (c + αρ)h/420: Mₑ and Cₑ (viscous c plus α M) share the consistent
    /// pattern of Przemieniecki's eq. 11.32, so Mₑü + Cₑu̇ = P(ρü + (c + αρ)u̇)·h/420
    mass: f64,
    damping: f64,
}

/// The consistent pattern P (h/420 factored out) applied to `g`.
#[inline]
fn consistent_pattern(h: f64, g: &[f64; 4]) -> [f64; 4] {
    [
        156.0 * g[0] + 22.0 * h * g[1] + 54.0 * g[2] - 13.0 * h * g[3],
        h * (22.0 * g[0] + 4.0 * h * g[1] + 13.0 * g[2] - 3.0 * h * g[3]),
        54.0 * g[0] + 13.0 * h * g[1] + 156.0 * g[2] - 22.0 * h * g[3],
        h * (-13.0 * g[0] - 3.0 * h * g[1] - 22.0 * g[2] + 4.0 * h * g[3]),
    ]
}

/// Per-element data for the recovery, built once per bridge.
#[derive(Debug, Clone)]
pub struct Recovery {
    elements: Vec<ElementData>,
    beta: f64,
    /// end forces of the current instant, scratch
    forces: Vec<[f64; 4]>,
}

impl Recovery {
    pub fn new(mesh: &Mesh, sys: &BridgeSystem) -> Recovery {
        let pad = sys.size();
        let elements = (0..mesh.element_count())
            .map(|e| {
                let (h, s) = (mesh.element_length(e), mesh.sections[e]);
                ElementData {
                    dofs: sys.dofs.element(e).map(|d| d.unwrap_or(pad)),
                    ei_h: s.ei / h,
                    inv_h: 1.0 / h,
                    h,
                    mass: s.mass * h / 420.0,
                    damping: (s.damping + sys.rayleigh_alpha * s.mass) * h / 420.0,
                }
            })
            .collect();
        Recovery {
            elements,
            beta: sys.rayleigh_beta,
            forces: vec![[0.0; 4]; mesh.element_count()],
        }
    }

    /// Nodal moments and shears (one per node; at interior nodes the mean of the two elements'
    /// end values) from the padded state `y`, `yd`, `ydd` (`None`: static) and the point loads
    /// of the instant. Allocates nothing.
    pub fn nodal(
        &mut self,
        y: &[f64],
        rates: Option<(&[f64], &[f64])>,
        loads: &[PointLoad],
        moment: &mut [f64],
        shear: &mut [f64],
    ) {
        for (el, f) in self.elements.iter().zip(self.forces.iter_mut()) {
            let d = el.dofs;
            let mut u = [y[d[0]], y[d[1]], y[d[2]], y[d[3]]];
            let mut inertia = [0.0; 4];
            if let Some((yd, ydd)) = rates {
                let v = [yd[d[0]], yd[d[1]], yd[d[2]], yd[d[3]]];
                let a = [ydd[d[0]], ydd[d[1]], ydd[d[2]], ydd[d[3]]];
                // Kₑu + β Kₑu̇ in one deformation-form evaluation
                for k in 0..4 {
                    u[k] += self.beta * v[k];
                }
                let g = [0, 1, 2, 3].map(|k| el.mass * a[k] + el.damping * v[k]);
                inertia = consistent_pattern(el.h, &g);
            }
            // element::end_forces with EI/h and 1/h precomputed
            let psi = (u[2] - u[0]) * el.inv_h;
            let (p0, p1) = (u[1] - psi, u[3] - psi);
            let m0 = el.ei_h * (4.0 * p0 + 2.0 * p1);
            let m1 = el.ei_h * (2.0 * p0 + 4.0 * p1);
            let v = (m0 + m1) * el.inv_h;
            *f = [
                v + inertia[0],
                m0 + inertia[1],
                -v + inertia[2],
                m1 + inertia[3],
            ];
        }
        for l in loads {
            for k in 0..4 {
                self.forces[l.element][k] -= l.n[k] * l.force;
            }
        }
        let ne = self.forces.len();
        moment.iter_mut().for_each(|v| *v = 0.0);
        shear.iter_mut().for_each(|v| *v = 0.0);
        for (e, f) in self.forces.iter().enumerate() {
            let wl = if e == 0 { 1.0 } else { 0.5 };
            let wr = if e == ne - 1 { 1.0 } else { 0.5 };
            moment[e] += wl * f[1];
            moment[e + 1] -= wr * f[3];
            shear[e] -= wl * f[0];
            shear[e + 1] += wr * f[2];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::element;
    use crate::model::mesh::Section;
    use crate::model::support::Support;

    /// A point load P at a on a simply supported span: M(x) = −P b x / L for x ≤ a (sagging
    /// negative, M = −EI w''), V = −P b / L left of the load (Timoshenko & Young 1968, §5).
    #[test]
    fn the_consistent_pattern_is_the_element_mass_matrix() {
        let (h, mu) = (0.7, 3.0);
        let m = element::consistent(mu, h);
        let g = [0.3, -1.2, 0.8, 2.1];
        let p = consistent_pattern(h, &g.map(|v| v * mu * h / 420.0));
        for i in 0..4 {
            let mg: f64 = (0..4).map(|j| m[i][j] * g[j]).sum();
            assert!(
                (p[i] - mg).abs() < 1e-12 * mg.abs().max(1.0),
                "{i}: {} vs {mg}",
                p[i]
            );
        }
    }

    #[test]
    fn static_point_load_gives_the_exact_moments_and_zero_at_pinned_ends() {
        let (l, p) = (10.0, 1000.0);
        let sec = Section {
            ei: 2.0e8,
            mass: 100.0,
            damping: 0.0,
        };
        let mesh = Mesh::uniform(&[l], &[Support::Pinned, Support::Pinned], sec, 10);
        let sys = BridgeSystem::assemble(&mesh);
        let a = 3.3; // inside element 3, not on a node
        let mut f = vec![0.0; sys.size()];
        crate::fe::statics::add_point_load(&mesh, &sys, a, -p, &mut f);
        let mut u = crate::fe::statics::solve(&mesh, &sys, &f).unwrap();
        u.push(0.0);
        let loc = mesh.locate(a).unwrap();
        let load = PointLoad {
            element: loc.element,
            n: element::shape(loc.s, loc.h).n,
            force: -p,
        };
        let mut rec = Recovery::new(&mesh, &sys);
        let (mut m, mut v) = (vec![0.0; 11], vec![0.0; 11]);
        rec.nodal(&u, None, &[load], &mut m, &mut v);
        let b = l - a;
        for (i, &x) in mesh.nodes.iter().enumerate() {
            let exact = if x <= a {
                -p * b * x / l
            } else {
                -p * a * (l - x) / l
            };
            assert!(
                (m[i] - exact).abs() < 1e-9 * p * l,
                "x = {x}: {} vs {exact}",
                m[i]
            );
        }
        assert!(m[0].abs() < 1e-9 * p * l && m[10].abs() < 1e-9 * p * l);
        // shear left of the load −P b/L, right of it P a/L (interior nodes away from the load)
        assert!((v[1] + p * b / l).abs() < 1e-9 * p);
        assert!((v[8] - p * a / l).abs() < 1e-9 * p);
    }
}
