//! The contact coupling of one Newmark step (see `stepper.rs`): Woodbury on the contact
//! terms, a Schur complement on the vehicle's constant effective matrix, and the m × m solve
//! that ties them (`dense_lu.rs`); and the consistent initial bridge acceleration.

use crate::error::{Result, VbiError};
use crate::fe::assembly::BridgeSystem;
use crate::fe::contact::ContactPoint;
use crate::fe::dense_lu;
use crate::fe::factor::factor_bridge;
use crate::fe::vehicle_side::VehicleSide;
use crate::model::mesh::Mesh;
use crate::model::vehicle::{Contact, VehicleSystem};

/// Consistent initial bridge acceleration: M ÿ₀ = F₀ with the bridge at rest and the vehicle in
/// static equilibrium. F₀ is zero unless an axle stands on a free DOF at t = 0 (e.g. a vehicle
/// entering at a cantilever tip); a rigid mass there adds m n nᵀ to M (Woodbury on M's factor).
/// Newmark's average acceleration never forgets an inconsistent ÿ₀, so this matters.
pub fn initial_acceleration(
    mesh: &Mesh,
    sys: &BridgeSystem,
    vehicle: &VehicleSystem,
    x_of: impl Fn(usize) -> f64,
    ydd: &mut [f64],
) -> Result<()> {
    let n = sys.size();
    let mut f = vec![0.0; n];
    let mut rigid: Vec<(ContactPoint, f64)> = Vec::new();
    for (a, ax) in vehicle.axles.iter().enumerate() {
        // the axle's deck coordinate at t = 0
        let x = x_of(a);
        if let Some(c) = ContactPoint::at(mesh, &sys.dofs, x) {
            for k in 0..4 {
                if c.dofs[k] < n {
                    f[c.dofs[k]] -= c.n[k] * ax.static_load;
                }
            }
            if let Contact::Rigid { mass } = ax.contact {
                rigid.push((c, mass));
            }
        }
    }
    if f.iter().all(|&v| v == 0.0) {
        return Ok(());
    }
    let mut fac = factor_bridge(mesh, sys, &sys.m, 1 + rigid.len(), "the bridge mass matrix")?;
    let m = rigid.len();
    let mut block = vec![0.0; n * (1 + m)];
    block[..n].copy_from_slice(&f);
    for (j, (c, _)) in rigid.iter().enumerate() {
        for k in 0..4 {
            if c.dofs[k] < n {
                block[(j + 1) * n + c.dofs[k]] += c.n[k];
            }
        }
    }
    fac.solve_in_place(&mut block, 1 + m);
    if m > 0 {
        // (D⁻¹ + Nᵀ M⁻¹ N) s = Nᵀ M⁻¹ f, ÿ = M⁻¹ f − M⁻¹ N s
        let mut a = vec![0.0; m * m];
        let mut b = vec![0.0; m];
        let mut padded = vec![0.0; n + 1];
        for i in 0..m {
            let c = &rigid[i].0;
            padded[..n].copy_from_slice(&block[..n]);
            b[i] = c.dot(&c.n, &padded);
            for j in 0..m {
                padded[..n].copy_from_slice(&block[(j + 1) * n..(j + 2) * n]);
                a[i * m + j] = c.dot(&c.n, &padded) + if i == j { 1.0 / rigid[i].1 } else { 0.0 };
            }
        }
        if !dense_lu::factor_solve(&mut a, &mut b, &mut vec![0; m], m, m) {
            return Err(VbiError::Numerical(
                "singular initial contact system".into(),
            ));
        }
        for j in 0..m {
            for i in 0..n {
                block[i] -= block[(j + 1) * n + i] * b[j];
            }
        }
    }
    ydd[..n].copy_from_slice(&block[..n]);
    Ok(())
}

/// Σ vₖ u[dofₖ] over the contact's free DOFs, for an unpadded column `u` of length n.
#[inline]
pub fn dot_free(c: &ContactPoint, v: &[f64; 4], u: &[f64]) -> f64 {
    (0..4)
        .filter(|&k| c.dofs[k] < u.len())
        .map(|k| v[k] * u[c.dofs[k]])
        .sum()
}

/// The contact terms of one step, per axle, with the coupling they give: the solved columns
/// Wₐ = A⁻¹nₐ (in the solve block, column `col[a]`), G and S, from which any right-hand side's
/// coupled solution follows in O(m·n). Sized once: per axle, and m × m for the most axles
/// on the road at once.
#[derive(Debug, Clone)]
pub struct ContactTerms {
    /// the leading dimension of the m × m matrices: the most axles on the road at once
    na: usize,
    /// where each axle touches the bridge (`None`: off the deck)
    pub on: Vec<Option<ContactPoint>>,
    /// column in the solve block of an on-bridge coupled axle
    pub col: Vec<usize>,
    /// hₐ: the contact force's dependence on the bridge DOFs, sₐ = hₐᵀy
    pub h: Vec<[f64; 4]>,
    /// κₐ: its dependence on the tyre DOF z_j
    pub kappa: Vec<f64>,
    /// the coupled axles (tyres and rigid masses on the bridge)
    pub active: Vec<usize>,
    pub tyre_dof: Vec<Option<usize>>,
    g: Vec<f64>,
    smat: Vec<f64>,
    small: Vec<f64>,
    svec: Vec<f64>,
    swaps: Vec<usize>,
}

impl ContactTerms {
    pub fn new(vehicle: &VehicleSystem, most: usize) -> ContactTerms {
        let (all, na) = (vehicle.axles.len(), most);
        ContactTerms {
            na,
            on: vec![None; all],
            col: vec![0; all],
            h: vec![[0.0f64; 4]; all],
            kappa: vec![0.0; all],
            active: Vec::with_capacity(na),
            tyre_dof: vehicle
                .axles
                .iter()
                .map(|ax| match ax.contact {
                    Contact::Tyre { dof, .. } => Some(dof),
                    _ => None,
                })
                .collect(),
            g: vec![0.0; na * na],
            smat: vec![0.0; na * na],
            small: vec![0.0; na * na],
            svec: vec![0.0; na],
            swaps: vec![0; na],
        }
    }

    /// Put [n_a] of the coupled axles into `block` after its first column (the bridge's
    /// right-hand side) and remember their columns; returns the number of columns, 1 + m.
    pub fn fill_columns(&mut self, n: usize, block: &mut [f64]) -> usize {
        for (ci, &a) in self.active.iter().enumerate() {
            let c = self.on[a].as_ref().expect("active axles are on the bridge");
            let colv = &mut block[(ci + 1) * n..(ci + 2) * n];
            colv.iter_mut().for_each(|v| *v = 0.0);
            for k in 0..4 {
                if c.dofs[k] < n {
                    colv[c.dofs[k]] += c.n[k];
                }
            }
            self.col[a] = ci + 1;
        }
        1 + self.active.len()
    }

    /// G_ab = h_aᵀ W_b, S = I + G − G diag(κ) F with F_bc = (A_v⁻¹)_{j_b j_c}, from the solved
    /// block (F is zero between two vehicles).
    pub fn assemble(&mut self, n: usize, veh: &VehicleSide, block: &[f64]) {
        let na = self.na;
        let (active, on, h, col) = (&self.active, &self.on, &self.h, &self.col);
        if active.is_empty() {
            return;
        }
        for (i, &a) in active.iter().enumerate() {
            let ca = on[a].as_ref().expect("active axles are on the bridge");
            for (j, &b) in active.iter().enumerate() {
                self.g[i * na + j] = dot_free(ca, &h[a], &block[col[b] * n..(col[b] + 1) * n]);
            }
        }
        for (i, _) in active.iter().enumerate() {
            for (l, &c) in active.iter().enumerate() {
                let mut s = if i == l { 1.0 } else { 0.0 } + self.g[i * na + l];
                if let Some(jc) = self.tyre_dof[c] {
                    for (j, &b) in active.iter().enumerate() {
                        if let Some(jb) = self.tyre_dof[b] {
                            if veh.vehicle_of[jb] == veh.vehicle_of[jc] {
                                s -= self.g[i * na + j] * self.kappa[b] * veh.inv(jb, jc);
                            }
                        }
                    }
                }
                self.smat[i * na + l] = s;
            }
        }
    }

    /// From Y0 = A⁻¹b (padded, `y0[n] = 0`) and Z0 = A_v⁻¹r_v: sₐ = hₐᵀy from S s = hᵀY0 +
    /// G κ Z0, then z = Z0 + Σ_c A_v⁻¹ e_{j_c} s_c and y = Y0 − Σ_b W_b (s_b − κ_b z_{j_b}),
    /// z over the carried vehicles' DOFs (`VehicleSide::dofs`). False when S is singular.
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        n: usize,
        veh: &VehicleSide,
        block: &[f64],
        y0: &[f64],
        z0: &[f64],
        y: &mut [f64],
        z: &mut [f64],
    ) -> bool {
        let (na, m) = (self.na, self.active.len());
        for r in &veh.dofs {
            z[r.clone()].copy_from_slice(&z0[r.clone()]);
        }
        y[..n].copy_from_slice(&y0[..n]);
        if m == 0 {
            return true;
        }
        for (i, &a) in self.active.iter().enumerate() {
            let ca = self.on[a].as_ref().expect("active axles are on the bridge");
            let mut rhs = ca.dot(&self.h[a], y0);
            for (j, &b) in self.active.iter().enumerate() {
                if let Some(jb) = self.tyre_dof[b] {
                    rhs += self.g[i * na + j] * self.kappa[b] * z0[jb];
                }
            }
            self.svec[i] = rhs;
        }
        self.small[..na * na].copy_from_slice(&self.smat[..na * na]);
        if !dense_lu::factor_solve(&mut self.small, &mut self.svec, &mut self.swaps, m, na) {
            return false;
        }
        for (l, &c) in self.active.iter().enumerate() {
            if let Some(jc) = self.tyre_dof[c] {
                // A_v⁻¹ e_{j_c} is zero outside j_c's vehicle
                let k = veh.vehicle_of[jc];
                let (s, inv) = (veh.start[k], &veh.av_inv[k]);
                for i in 0..inv.nrows() {
                    z[s + i] += inv[(i, jc - s)] * self.svec[l];
                }
            }
        }
        for (j, &b) in self.active.iter().enumerate() {
            let coef = self.svec[j] - self.tyre_dof[b].map_or(0.0, |jb| self.kappa[b] * z[jb]);
            let w = &block[self.col[b] * n..(self.col[b] + 1) * n];
            for i in 0..n {
                y[i] -= w[i] * coef;
            }
        }
        true
    }
}
