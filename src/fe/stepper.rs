//! One Newmark step of the coupled bridge + vehicle system (no iteration between subsystems).
//!
//! Per step the unknowns are the bridge DOFs y and the vehicle DOFs z at tₙ₊₁. With Newmark's
//! ẏ = a1 y + ẏ*, ÿ = a0 y + ÿ*, every contact term is linear in y: axle a on the bridge loads
//! it through its shape vector nₐ with pₐ = −(Pₐ + hₐᵀy + qₐ − κₐ z_j − q'ₐ). The bridge matrix
//! A = K + a0 M + a1 C never changes and is factorised once (`prepared.rs`); one solve with
//! 1 + m columns gives Y0 = A⁻¹b and Wₐ = A⁻¹nₐ, and the m scalars sₐ = hₐᵀy follow from an
//! m × m system (`coupling.rs`). A step costs one sparse triangular solve pair with 1 + m
//! columns, two sparse products and O(m²): O(DOFs), nothing factorised, nothing allocated.

use crate::error::{Result, VbiError};
use crate::fe::contact::ContactPoint;
use crate::fe::coupling::{initial_acceleration, ContactTerms};
use crate::fe::factor::SpdFactor;
use crate::fe::flight::{Flight, MAX_SWITCHES};
use crate::fe::newmark::Newmark;
use crate::fe::prepared::PreparedBridge;
use crate::fe::recovery::PointLoad;
use crate::model::road::{ground_force, ground_load, Road, RoadValue};
use crate::model::run_params::{ContactModel, RunParams};
use crate::model::traffic::Traffic;
use crate::model::vehicle::{Contact, VehicleSystem};
use nalgebra::DMatrix;

/// The state of a crossing and the scratch of its steps.
pub struct Stepper<'a> {
    prep: &'a PreparedBridge<'a>,
    traffic: &'a Traffic,
    vehicle: &'a VehicleSystem,
    road: &'a Road,
    params: &'a RunParams,
    pub nm: Newmark,
    factor: SpdFactor,
    av: DMatrix<f64>,
    av_inv: DMatrix<f64>,
    c_over_m: Option<f64>,
    n: usize,
    /// bridge state, padded with one zero slot for constrained DOFs
    pub y: Vec<f64>,
    pub yd: Vec<f64>,
    pub ydd: Vec<f64>,
    /// vehicle state
    pub z: Vec<f64>,
    pub zd: Vec<f64>,
    pub zdd: Vec<f64>,
    /// contact forces of the instant, compressive positive, N
    pub forces: Vec<f64>,
    /// the forces as point loads on the bridge (for the nodal recovery)
    pub loads: Vec<PointLoad>,
    yds: Vec<f64>,
    ydds: Vec<f64>,
    rb: Vec<f64>,
    tmp: Vec<f64>,
    block: Vec<f64>,
    zds: Vec<f64>,
    zdds: Vec<f64>,
    rv: Vec<f64>,
    z0: Vec<f64>,
    terms: ContactTerms,
    road_v: Vec<RoadValue>,
    y0: Vec<f64>,
    dy: Vec<f64>,
    kx: Vec<f64>,
    dz0: Vec<f64>,
    zres: Vec<f64>,
    dz: Vec<f64>,
    /// unilateral contact (`None`: bonded tyres)
    pub flight: Option<Flight>,
    /// per axle: an airborne tyre's compression P + k_t (w − z_j), N
    gap: Vec<f64>,
}

impl<'a> Stepper<'a> {
    /// The crossing at t = 0: bridge at rest, vehicle in static equilibrium (each tyre
    /// carries its static load), the consistent initial bridge acceleration.
    pub fn new(
        prep: &'a PreparedBridge<'a>,
        traffic: &'a Traffic,
        road: &'a Road,
        params: &'a RunParams,
    ) -> Result<Stepper<'a>> {
        let (mesh, sys, vehicle) = (prep.mesh, prep.sys, &traffic.system);
        let factor = prep.factor_for(params)?;
        let nm = prep.nm;
        let (n, nv, na) = (sys.size(), vehicle.dofs(), vehicle.axles.len());
        // vehicle: A_v = K_v + a0 M_v + a1 C_v (tyres grounded), inverted once
        let av = &vehicle.stiffness + &vehicle.mass * nm.a0 + &vehicle.damping * nm.a1;
        let av_inv = if nv > 0 {
            av.clone().try_inverse().ok_or_else(|| {
                VbiError::Numerical("the vehicle's effective matrix is singular".into())
            })?
        } else {
            DMatrix::zeros(0, 0)
        };
        let mut s = Stepper {
            prep,
            traffic,
            vehicle,
            road,
            params,
            nm,
            factor,
            av,
            av_inv,
            c_over_m: sys.mass_proportional_damping(),
            n,
            y: vec![0.0; n + 1],
            yd: vec![0.0; n + 1],
            ydd: vec![0.0; n + 1],
            z: vec![0.0; nv],
            zd: vec![0.0; nv],
            zdd: vec![0.0; nv],
            forces: vehicle.axles.iter().map(|ax| ax.static_load).collect(),
            loads: Vec::with_capacity(na),
            yds: vec![0.0; n + 1],
            ydds: vec![0.0; n + 1],
            rb: vec![0.0; n],
            tmp: vec![0.0; n],
            block: vec![0.0; n * (1 + na)],
            zds: vec![0.0; nv],
            zdds: vec![0.0; nv],
            rv: vec![0.0; nv],
            z0: vec![0.0; nv],
            terms: ContactTerms::new(vehicle),
            road_v: vec![[0.0; 3]; na],
            y0: vec![0.0; n + 1],
            dy: vec![0.0; n + 1],
            kx: vec![0.0; n],
            dz0: vec![0.0; nv],
            zres: vec![0.0; nv],
            dz: vec![0.0; nv],
            flight: None,
            gap: vec![0.0; na],
        };
        if params.contact == ContactModel::Unilateral {
            s.flight = Some(Flight::new(vehicle, &s.av, &s.av_inv, nm.a1, n));
        }
        let x_start: Vec<f64> = (0..na).map(|a| s.axle_x(0.0, a)).collect();
        initial_acceleration(mesh, sys, vehicle, |a| x_start[a], &mut s.ydd)?;
        for (a, &x) in x_start.iter().enumerate() {
            if let Some(c) = ContactPoint::at(mesh, &sys.dofs, x) {
                s.loads.push(PointLoad {
                    element: c.element,
                    n: c.n,
                    force: -s.forces[a],
                });
            }
        }
        Ok(s)
    }

    /// Deck coordinate of axle `a` at time t.
    #[inline]
    pub fn axle_x(&self, t: f64, a: usize) -> f64 {
        self.traffic.axle_x(self.params, self.prep.mesh, t, a)
    }

    /// Deck coordinate of the first vehicle's front axle at time t.
    #[inline]
    pub fn front_x(&self, t: f64) -> f64 {
        self.traffic.front_x(self.params, self.prep.mesh, t)
    }

    /// Advance from step − 1 to `step` (t = step dt). Allocates nothing. With unilateral
    /// contact a step in which a tyre leaves or meets the road is taken again with the new
    /// contact set (`flight.rs`).
    pub fn step(&mut self, step: usize) -> Result<()> {
        let Some(mut fl) = self.flight.take() else {
            return self.advance(step);
        };
        let t = step as f64 * self.params.dt;
        fl.save([&self.y, &self.yd, &self.ydd, &self.z, &self.zd, &self.zdd]);
        let mut out = Ok(());
        for _ in 0..=MAX_SWITCHES {
            self.flight = Some(fl);
            out = self.advance(step);
            fl = self.flight.take().expect("put back above");
            if out.is_err() || !fl.check(t, self.params.dt, &self.forces, &self.gap) {
                break;
            }
            fl.restore([
                &mut self.y,
                &mut self.yd,
                &mut self.ydd,
                &mut self.z,
                &mut self.zd,
                &mut self.zdd,
            ]);
            fl.matrices(&mut self.av, &mut self.av_inv);
        }
        fl.accept(&self.forces, &self.gap);
        self.flight = Some(fl);
        out
    }

    /// One Newmark step with the current contact set.
    fn advance(&mut self, step: usize) -> Result<()> {
        let t = step as f64 * self.params.dt;
        let singular = || {
            VbiError::Numerical(format!(
                "singular contact system at step {step} (t = {t:.6} s)"
            ))
        };
        self.right_hand_sides();
        self.contact_terms(t);
        // Z0 = A_v⁻¹ r_v
        let nv = self.z.len();
        for i in 0..nv {
            self.z0[i] = (0..nv).map(|j| self.av_inv[(i, j)] * self.rv[j]).sum();
        }
        // one solve: [b | n_a for coupled axles]
        let n = self.n;
        self.block[..n].copy_from_slice(&self.rb);
        let cols = self.terms.fill_columns(n, &mut self.block);
        self.factor
            .solve_in_place(&mut self.block[..n * cols], cols);
        self.terms.assemble(n, &self.av_inv, &self.block);
        self.y0[..n].copy_from_slice(&self.block[..n]);
        let (av_inv, block) = (&self.av_inv, &self.block);
        if !self.terms.solve(
            n,
            av_inv,
            block,
            &self.y0,
            &self.z0,
            &mut self.y,
            &mut self.z,
        ) {
            return Err(singular());
        }
        if self.prep.refine && !self.refine() {
            return Err(singular());
        }
        let nm = self.nm;
        nm.correct(
            &self.y[..n],
            &self.yds[..n],
            &self.ydds[..n],
            &mut self.yd[..n],
            &mut self.ydd[..n],
        );
        nm.correct(&self.z, &self.zds, &self.zdds, &mut self.zd, &mut self.zdd);
        self.contact_forces(t);
        Ok(())
    }

    /// The predictors and the right-hand sides without the contact terms: the bridge's
    /// −(M ÿ* + C ẏ*), the vehicle's −(M_v z̈* + C_v ż*).
    fn right_hand_sides(&mut self) {
        let (sys, n, nm) = (self.prep.sys, self.n, self.nm);
        nm.predict(
            &self.y[..n],
            &self.yd[..n],
            &self.ydd[..n],
            &mut self.yds[..n],
            &mut self.ydds[..n],
        );
        nm.predict(&self.z, &self.zd, &self.zdd, &mut self.zds, &mut self.zdds);
        match self.c_over_m {
            Some(r) => {
                for i in 0..n {
                    self.tmp[i] = self.ydds[i] + r * self.yds[i];
                }
                self.prep.rows.matvec(sys, &sys.m, &self.tmp, &mut self.rb);
            }
            None => self.prep.rows.matvec2(
                sys,
                (&sys.m, &self.ydds[..n]),
                (&sys.c, &self.yds[..n]),
                &mut self.rb,
            ),
        }
        self.rb.iter_mut().for_each(|v| *v = -*v);
        let (veh, nv) = (self.vehicle, self.z.len());
        for i in 0..nv {
            let mut s = 0.0;
            for j in 0..nv {
                s += veh.mass[(i, j)] * self.zdds[j] + veh.damping[(i, j)] * self.zds[j];
            }
            self.rv[i] = -s;
        }
    }

    /// Each axle's contact point and terms at t: hₐ, κₐ, its known load on the bridge and its
    /// known force on the vehicle.
    fn contact_terms(&mut self, t: f64) {
        let (mesh, sys, p, nm, n) = (self.prep.mesh, self.prep.sys, self.params, self.nm, self.n);
        let (x0, deck, x_end) = (mesh.start(), mesh.length(), mesh.end());
        let tm = &mut self.terms;
        tm.active.clear();
        for (a, ax) in self.vehicle.axles.iter().enumerate() {
            let pl = self.traffic.placement(a);
            let x = pl.position(p, x0, x_end, t, ax.offset);
            // velocity and acceleration along +x (eqs. 3–4 differentiate along the deck)
            let (v, acc) = (pl.velocity_x(p, t), pl.acceleration_x(p));
            let conv = if p.convective { v } else { 0.0 };
            let cp = ContactPoint::at(mesh, &sys.dofs, x);
            tm.on[a] = cp;
            self.road_v[a] = self.road.at(x - x0, deck);
            tm.kappa[a] = 0.0;
            if let (Some(fl), Contact::Tyre { dof, damping, .. }) = (&self.flight, ax.contact) {
                if fl.airborne[a] {
                    // no tyre force: take its dashpot out of −C_v ż* and its static load off
                    self.rv[dof] += damping * self.zds[dof] - ax.static_load;
                    continue;
                }
            }
            let Some(c) = cp else {
                if let Some((dof, q)) = ground_load(&ax.contact, &self.road_v[a], v) {
                    self.rv[dof] += q;
                }
                continue;
            };
            let [r, r1, r2] = self.road_v[a];
            // load on the bridge = −nₐ (Pₐ + extra); extra collects the known part of eqs. 2–4
            let extra = match ax.contact {
                Contact::Force => {
                    tm.h[a] = [0.0; 4];
                    0.0
                }
                Contact::Rigid { mass } => {
                    // ẅ = nᵀÿ + 2v n'ᵀẏ + (v² n'' + a n')ᵀ y + v² r'' + a r'   (seed eq. 4)
                    let (cv, ca) = (conv, if p.convective { acc } else { 0.0 });
                    for k in 0..4 {
                        tm.h[a][k] = mass
                            * (nm.a0 * c.n[k]
                                + 2.0 * cv * nm.a1 * c.dn[k]
                                + (cv * cv * c.ddn[k] + ca * c.dn[k]));
                    }
                    tm.active.push(a);
                    mass * (c.dot(&c.n, &self.ydds)
                        + 2.0 * cv * c.dot(&c.dn, &self.yds)
                        + v * v * r2
                        + acc * r1)
                }
                Contact::Tyre {
                    dof,
                    stiffness: kt,
                    damping: ct,
                } => {
                    // tyre force kt (w − z_j) + ct (ẇ − ż_j), w = nᵀy + r (eq. 2),
                    // ẇ = nᵀẏ + v n'ᵀy + v r' (eq. 3; the seed's eq. 18 prints y for ẏ here)
                    for k in 0..4 {
                        tm.h[a][k] = kt * c.n[k] + ct * (nm.a1 * c.n[k] + conv * c.dn[k]);
                    }
                    tm.kappa[a] = kt + ct * nm.a1;
                    let q = kt * r + ct * (c.dot(&c.n, &self.yds) + v * r1);
                    self.rv[dof] += q;
                    tm.active.push(a);
                    q - ct * self.zds[dof]
                }
            };
            let pa = ax.static_load + extra;
            for k in 0..4 {
                if c.dofs[k] < n {
                    self.rb[c.dofs[k]] -= c.n[k] * pa;
                }
            }
        }
    }

    /// One step of iterative refinement on the coupled equations: their residual at (y, z),
    /// the bridge's with K y in deformation form, solved with the same factor. False when the
    /// contact system is singular.
    fn refine(&mut self) -> bool {
        let (mesh, sys, nm, n, nv) = (self.prep.mesh, self.prep.sys, self.nm, self.n, self.z.len());
        sys.effective_residual(
            mesh,
            nm.a0,
            nm.a1,
            &self.y[..n],
            &self.rb,
            &mut self.kx,
            &mut self.y0[..n],
        );
        let tm = &self.terms;
        for &b in &tm.active {
            let cb = tm.on[b].as_ref().expect("active axles are on the bridge");
            let coef = cb.dot(&tm.h[b], &self.y)
                - tm.tyre_dof[b].map_or(0.0, |jb| tm.kappa[b] * self.z[jb]);
            for k in 0..4 {
                if cb.dofs[k] < n {
                    self.y0[cb.dofs[k]] -= cb.n[k] * coef;
                }
            }
        }
        for i in 0..nv {
            let s: f64 = (0..nv).map(|j| self.av[(i, j)] * self.z[j]).sum();
            self.dz0[i] = self.rv[i] - s;
        }
        for &c in &tm.active {
            if let Some(jc) = tm.tyre_dof[c] {
                self.dz0[jc] += tm.on[c]
                    .as_ref()
                    .expect("on the bridge")
                    .dot(&tm.h[c], &self.y);
            }
        }
        for i in 0..nv {
            self.zres[i] = (0..nv).map(|j| self.av_inv[(i, j)] * self.dz0[j]).sum();
        }
        self.factor.solve_in_place(&mut self.y0[..n], 1);
        let (av_inv, block) = (&self.av_inv, &self.block);
        if !self.terms.solve(
            n,
            av_inv,
            block,
            &self.y0,
            &self.zres,
            &mut self.dy,
            &mut self.dz,
        ) {
            return false;
        }
        for i in 0..n {
            self.y[i] += self.dy[i];
        }
        for i in 0..nv {
            self.z[i] += self.dz[i];
        }
        true
    }

    /// The contact forces (compressive positive) and their point loads from the new state.
    fn contact_forces(&mut self, t: f64) {
        let p = self.params;
        let (y, yd, ydd, z, zd) = (&self.y, &self.yd, &self.ydd, &self.z, &self.zd);
        for (a, ax) in self.vehicle.axles.iter().enumerate() {
            let pl = self.traffic.placement(a);
            let (v, acc) = (pl.velocity_x(p, t), pl.acceleration_x(p));
            let conv = if p.convective { v } else { 0.0 };
            let [r, r1, r2] = self.road_v[a];
            if let (Some(fl), Contact::Tyre { dof, stiffness, .. }) = (&self.flight, ax.contact) {
                if fl.airborne[a] {
                    let w = self.terms.on[a].map_or(r, |c| c.dot(&c.n, y) + r);
                    self.gap[a] = ax.static_load + stiffness * (w - z[dof]);
                    self.forces[a] = 0.0;
                    continue;
                }
            }
            self.forces[a] = ax.static_load
                + match (ax.contact, self.terms.on[a]) {
                    (Contact::Force, _) => 0.0,
                    (Contact::Rigid { mass }, Some(c)) => {
                        let ca = if p.convective { acc } else { 0.0 };
                        let wdd = c.dot(&c.n, ydd)
                            + 2.0 * conv * c.dot(&c.dn, yd)
                            + conv * conv * c.dot(&c.ddn, y)
                            + ca * c.dot(&c.dn, y)
                            + v * v * r2
                            + acc * r1;
                        mass * wdd
                    }
                    (_, None) => ground_force(&ax.contact, &self.road_v[a], v, acc, z, zd),
                    (
                        Contact::Tyre {
                            dof,
                            stiffness,
                            damping,
                        },
                        Some(c),
                    ) => {
                        let w = c.dot(&c.n, y) + r;
                        let wd = c.dot(&c.n, yd) + conv * c.dot(&c.dn, y) + v * r1;
                        stiffness * (w - z[dof]) + damping * (wd - zd[dof])
                    }
                };
        }
        self.loads.clear();
        for (a, c) in self.terms.on.iter().enumerate() {
            if let Some(c) = c {
                self.loads.push(PointLoad {
                    element: c.element,
                    n: c.n,
                    force: -self.forces[a],
                });
            }
        }
    }

    /// The bridge's mechanical energy ½ẏᵀMẏ + ½yᵀKy.
    pub fn energy(&mut self) -> f64 {
        let (mesh, sys, n) = (self.prep.mesh, self.prep.sys, self.n);
        sys.matvec(&sys.m, &self.yd[..n], &mut self.tmp);
        let kin: f64 = self.tmp.iter().zip(&self.yd[..n]).map(|(a, b)| a * b).sum();
        0.5 * kin + 0.5 * sys.stiffness_form(mesh, &self.y[..n])
    }
}
