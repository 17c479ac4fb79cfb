//! The static correction of fe-modal's recovered fields (the mode-acceleration method of
//! Williams 1945; Craig & Kurdila, Fundamentals of Structural Dynamics, 2006).
//!
//! A truncated basis Φ misses the quasi-static response of the modes it leaves out: small in
//! deflection, a mode's static share falling as ωᵢ⁻², but not in the bending moment and the
//! shear, derivatives of the deflection that weight the high modes up: 10 modes put a slow
//! force's shear 6.7 % and its moment 3.6 % off direct FE (`tests/fe_modal.rs`). The
//! correction replaces the basis's quasi-static share by the exact one from the full
//! stiffness,
//!
//!   y = Φq + r,   r = K⁻¹F − ΦΛ⁻¹ΦᵀF,
//!
//! with F the instant's contact forces through the Hermite shape functions and Λ = diag(ωᵢ²).
//! It is a recovery: the coupled steps still run on Φq. With every mode of the mesh r = 0; for
//! a quasi-static crossing q → Λ⁻¹ΦᵀF and y → K⁻¹F, the exact static field. The residual
//! modes' damping and inertia are neglected (they are the modes above the basis, whose dynamic
//! response the basis truncates by choice).
//!
//! r is linear in F = Σₐ Pₐ Nₐ, four DOFs per axle, so its deflection, moment and shear at the
//! run's points are sums of the residual fields of unit loads on those DOFs: a table of
//! n × 3 × points floats, built once per basis and points (one refined solve per DOF,
//! `StaticSolver`) and kept by the basis for every run of a sweep. Where the table would not
//! fit (`quasi_static::MAX_TABLE_FLOATS`) or would cost more solves than the run has steps,
//! each instant is one refined solve of K⁻¹F instead, with the modes' share taken off q.

use std::sync::Arc;

use crate::error::Result;
use crate::fe::assembly::BridgeSystem;
use crate::fe::modal_superposition::basis::ModalBridge;
use crate::fe::modal_superposition::residual_table::ResidualTable;
use crate::fe::probe::Probe;
use crate::fe::recovery::{PointLoad, Recovery};
use crate::fe::statics::StaticSolver;

/// One refined solve per instant (large meshes, short runs).
struct PerStep<'a> {
    solver: StaticSolver<'a>,
    /// Φ by DOF and 1/ωᵢ²
    phi: &'a [f64],
    inv_omega2: Vec<f64>,
    f: Vec<f64>,
    /// K⁻¹F padded to n + 1, and its nodal moment and shear (Kₑxₑ, no load term)
    x: Vec<f64>,
    moment: Vec<f64>,
    shear: Vec<f64>,
    /// Λ⁻¹ΦᵀF, taken off q's displacement part
    g: Vec<f64>,
}

enum Way<'a> {
    Table(Arc<ResidualTable>),
    Solve(Box<PerStep<'a>>),
}

/// The static correction of one run: (w, M, V) to add at each point, probes first.
pub struct StaticCorrection<'a> {
    sys: &'a BridgeSystem,
    way: Way<'a>,
    points: Vec<Probe>,
    /// the instant's correction, 3 per point
    pub values: Vec<f64>,
}

impl std::fmt::Debug for StaticCorrection<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let way = match self.way {
            Way::Table(_) => "table",
            Way::Solve(_) => "solve per step",
        };
        f.debug_struct("StaticCorrection")
            .field("way", &way)
            .field("points", &self.points.len())
            .finish()
    }
}

impl<'a> StaticCorrection<'a> {
    /// The correction of `basis` at `points` (their coordinates `xs`) for a run of `steps`
    /// steps, by a table when it fits in `max_floats`; `None` where it does not exist:
    /// supports that leave a rigid-body mode (K singular, a zero ωᵢ²), whose fields stay the
    /// modes' own.
    pub fn new(
        basis: &'a ModalBridge<'a>,
        points: Vec<Probe>,
        xs: &[f64],
        steps: usize,
        max_floats: usize,
    ) -> Result<Option<StaticCorrection<'a>>> {
        let (mesh, sys) = (basis.mesh, basis.sys);
        if mesh.rigid_body_mode().is_some() || basis.omega2.iter().any(|&w| w <= 0.0) {
            return Ok(None);
        }
        let n = sys.size();
        let fits = n.saturating_mul(3 * points.len()) <= max_floats && n <= steps;
        let table = basis.residual.get_or_build(xs, fits, || {
            ResidualTable::new(mesh, sys, &basis.phi, &basis.omega2, &points, xs)
        })?;
        let way = match table {
            Some(t) => Way::Table(t),
            None => Way::Solve(Box::new(PerStep {
                solver: StaticSolver::new(mesh, sys)?,
                phi: &basis.phi,
                inv_omega2: basis.omega2.iter().map(|w| 1.0 / w).collect(),
                f: vec![0.0; n],
                x: vec![0.0; n + 1],
                moment: vec![0.0; mesh.nodes.len()],
                shear: vec![0.0; mesh.nodes.len()],
                g: vec![0.0; basis.count()],
            })),
        };
        Ok(Some(StaticCorrection {
            sys,
            way,
            values: vec![0.0; 3 * points.len()],
            points,
        }))
    }

    /// The correction for the instant's `loads` into `values`; the modal displacement part
    /// `q` is shifted where the correction needs it (the per-step solve). Allocates nothing.
    pub fn update(
        &mut self,
        loads: &[PointLoad],
        q: &mut [f64],
        recovery: &mut Recovery,
    ) -> Result<()> {
        self.values.iter_mut().for_each(|v| *v = 0.0);
        match &mut self.way {
            Way::Table(t) => {
                for l in loads {
                    for (k, d) in self.sys.dofs.element(l.element).iter().enumerate() {
                        if let Some(d) = *d {
                            let p = l.n[k] * l.force;
                            let row = &t.table[d * t.width..(d + 1) * t.width];
                            for (v, r) in self.values.iter_mut().zip(row) {
                                *v += p * r;
                            }
                        }
                    }
                }
            }
            Way::Solve(s) => {
                let nm = s.g.len();
                let n = s.f.len();
                s.f.iter_mut().for_each(|v| *v = 0.0);
                s.g.iter_mut().for_each(|v| *v = 0.0);
                for l in loads {
                    for (k, d) in self.sys.dofs.element(l.element).iter().enumerate() {
                        if let Some(d) = *d {
                            let p = l.n[k] * l.force;
                            s.f[d] += p;
                            let row = &s.phi[d * nm..(d + 1) * nm];
                            s.g.iter_mut().zip(row).for_each(|(g, r)| *g += r * p);
                        }
                    }
                }
                s.solver.solve(&s.f, &mut s.x[..n])?;
                s.x[n] = 0.0;
                recovery.nodal(&s.x, None, &[], &mut s.moment, &mut s.shear);
                for ((qi, g), w) in q.iter_mut().zip(&s.g).zip(&s.inv_omega2) {
                    *qi -= g * w;
                }
                for (k, p) in self.points.iter().enumerate() {
                    let (w, m, v) = p.read_with(&s.x, &s.moment, &s.shear);
                    self.values[3 * k..3 * k + 3].copy_from_slice(&[w, m, v]);
                }
            }
        }
        Ok(())
    }

    /// The correction at point `k` (probes first, then the envelope grid).
    #[inline]
    pub fn at(&self, k: usize) -> (f64, f64, f64) {
        let v = &self.values[3 * k..3 * k + 3];
        (v[0], v[1], v[2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::contact::ContactPoint;
    use crate::model::scenario::{ModalDamping, ModeSelection};

    /// The table and the per-step solve are the same correction: with q = 0 the table's
    /// residual fields equal K⁻¹F's fields plus those of the shift Φ(−Λ⁻¹ΦᵀF) the solve
    /// makes to q. Two loads, one on a node, on a two-span bridge of 12 elements, 4 modes.
    #[test]
    fn the_table_and_the_per_step_solve_agree() {
        use crate::model::support::Support;
        let mesh = crate::model::mesh::Mesh::uniform(
            &[10.0, 14.0],
            &[Support::Pinned, Support::Pinned, Support::Fixed],
            crate::samples::SECTION,
            6,
        );
        let sys = BridgeSystem::assemble(&mesh);
        let basis = ModalBridge::new(
            &mesh,
            &sys,
            ModeSelection::Count(4),
            ModalDamping::Projected,
        )
        .unwrap();
        let xs = [3.3, 10.0, 17.9, 20.0];
        let points = || -> Vec<Probe> {
            xs.iter()
                .map(|&x| Probe::new(&mesh, &sys, x).unwrap())
                .collect()
        };
        let loads: Vec<PointLoad> = [(5.1, -7e4), (10.0, -3e4)]
            .iter()
            .map(|&(x, force)| {
                let c = ContactPoint::at(&mesh, &sys.dofs, x).unwrap();
                PointLoad {
                    element: c.element,
                    n: c.n,
                    force,
                }
            })
            .collect();
        let mut recovery = Recovery::new(&mesh, &sys);
        let nm = basis.count();
        // the solve first: the table, once built, is kept by the basis for every later run
        let mut solve = StaticCorrection::new(&basis, points(), &xs, 1000, 0)
            .unwrap()
            .unwrap();
        assert!(matches!(solve.way, Way::Solve(_)));
        let mut table = StaticCorrection::new(&basis, points(), &xs, 1000, usize::MAX)
            .unwrap()
            .unwrap();
        assert!(matches!(table.way, Way::Table(_)));
        let mut q = vec![0.0; nm];
        table.update(&loads, &mut q, &mut recovery).unwrap();
        assert!(q.iter().all(|&v| v == 0.0));
        solve.update(&loads, &mut q, &mut recovery).unwrap();
        // the shift's own fields
        let n = sys.size();
        let mut y = vec![0.0; n + 1];
        for (d, yd) in y[..n].iter_mut().enumerate() {
            *yd = (0..nm).map(|i| basis.phi[d * nm + i] * q[i]).sum();
        }
        let nn = mesh.nodes.len();
        let (mut m, mut v) = (vec![0.0; nn], vec![0.0; nn]);
        recovery.nodal(&y, None, &[], &mut m, &mut v);
        let mut scale = [0.0f64; 3];
        for k in 0..xs.len() {
            let a = solve.at(k);
            for (s, x) in scale.iter_mut().zip([a.0, a.1, a.2]) {
                *s = s.max(x.abs());
            }
        }
        for (k, p) in points().iter().enumerate() {
            let (ws, ms, vs) = solve.at(k);
            let (wq, mq, vq) = p.read_with(&y, &m, &v);
            let (wt, mt, vt) = table.at(k);
            assert!((wt - (ws + wq)).abs() <= 1e-10 * scale[0], "w at {}", xs[k]);
            assert!((mt - (ms + mq)).abs() <= 1e-10 * scale[1], "M at {}", xs[k]);
            assert!((vt - (vs + vq)).abs() <= 1e-10 * scale[2], "V at {}", xs[k]);
        }
        // and the correction is not nothing: 4 modes miss a share of the moment
        assert!(table.values.iter().any(|&c| c.abs() > 1e-3 * scale[1]));
    }
}
