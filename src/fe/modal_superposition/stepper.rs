//! One Newmark step of the reduced system: nm modal coordinates q (y = Φq, ΦᵀMΦ = I,
//! ΦᵀKΦ = Λ) and the vehicle DOFs z, coupled through the same contact terms as the FE loop
//! (`fe/stepper.rs`): axle a loads the bridge through φₐ = Φᵀnₐ with
//! pₐ = Pₐ + extraₐ + ηₐᵀq − κₐ z_j, ηₐ = Φᵀhₐ. Per step
//!   (Λ + a0 I + a1 C_q + Σ φₐηₐᵀ) q − Σ φₐκₐ z_j = −(q̈* + C_q q̇*) − Σ φₐ(Pₐ + extraₐ)
//!   A_v z − Σ e_j ηₐᵀ q = r_v,
//! with C_q = ΦᵀCΦ (or diag 2ζω). Without a coupled axle on the deck (moving forces, or the
//! vehicles off it) the two blocks are apart and each is solved by its factor, prepared once;
//! otherwise the (nm + nv) system is assembled and eliminated densely, nv the DOFs of the
//! vehicles the step carries (those in their windows, `VehicleSide::carry`). Nothing
//! allocates.

use crate::error::{Result, VbiError};
use crate::fe::contact::ContactPoint;
use crate::fe::dense_lu;
use crate::fe::modal_superposition::basis::ModalBridge;
use crate::fe::newmark::Newmark;
use crate::fe::recovery::PointLoad;
use crate::fe::stepper::vehicle_rhs;
use crate::fe::switching::{step_switching, Switching};
use crate::fe::vehicle_side::VehicleSide;
use crate::model::contact_kinematics::AxleMotion;
use crate::model::road::Road;
use crate::model::run_params::RunParams;
use crate::model::traffic::Traffic;
use crate::model::vehicle::{Contact, VehicleSystem};

/// The state of an fe-modal crossing and the scratch of its steps.
pub struct ModalStepper<'a> {
    basis: &'a ModalBridge<'a>,
    traffic: &'a Traffic,
    vehicle: &'a VehicleSystem,
    road: &'a Road,
    params: &'a RunParams,
    pub nm: Newmark,
    /// Λ + a0 I + a1 C_q, row-major, and its factor
    ab: Vec<f64>,
    ab_lu: Vec<f64>,
    ab_swaps: Vec<usize>,
    /// modal state
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
    /// the forces as point loads on the bridge (for the nodal recovery)
    pub loads: Vec<PointLoad>,
    qs: Vec<f64>,
    qdds: Vec<f64>,
    zs: Vec<f64>,
    zdds: Vec<f64>,
    /// right-hand sides [bridge; vehicle], and the solve's copy
    rhs: Vec<f64>,
    sol: Vec<f64>,
    /// the coupled (nm + nv)² matrix of the carried vehicles, row-major, and its row swaps
    big: Vec<f64>,
    swaps: Vec<usize>,
    /// per vehicle: its first DOF in the coupled system's numbering (while carried)
    local: Vec<usize>,
    on: Vec<Option<ContactPoint>>,
    /// each axle's motion and the instant it was taken at
    motion: Vec<(f64, AxleMotion)>,
    /// per axle φₐ, φ'ₐ, φ''ₐ (nm each; the last two for coupled contacts only)
    phi_n: Vec<f64>,
    phi_d: Vec<f64>,
    phi_dd: Vec<f64>,
    /// per axle ηₐ, κₐ; the coupled axles of the step
    eta: Vec<f64>,
    kappa: Vec<f64>,
    active: Vec<usize>,
    /// the axles on the deck at the step, in order
    deck_axles: Vec<usize>,
    /// per vehicle: its axles `a0..a1`, and whether their offsets ascend (then the axles on
    /// the deck are those with offsets in [s − L, s], found by bisection, s the distance
    /// travelled: a long train's axles off the deck cost nothing)
    vehicle_axles: Vec<(usize, usize, bool)>,
    /// every axle a constant force: the contact forces never change
    force_only: bool,
    /// the vehicle DOFs, tyre forces, A_v and contact states
    pub veh: VehicleSide,
}

impl<'a> ModalStepper<'a> {
    /// The crossing at t = 0: bridge at rest, vehicles in static equilibrium, the consistent
    /// initial modal acceleration.
    pub fn new(
        basis: &'a ModalBridge<'a>,
        traffic: &'a Traffic,
        road: &'a Road,
        params: &'a RunParams,
    ) -> Result<ModalStepper<'a>> {
        let nm_ = Newmark::new(params.beta, params.gamma, params.dt)?;
        let vehicle = &traffic.system;
        let (m, nv, na) = (basis.count(), vehicle.dofs(), vehicle.axles.len());
        let mut ab = vec![0.0; m * m];
        for i in 0..m {
            for j in 0..m {
                ab[i * m + j] = nm_.a1 * basis.damping[i * m + j];
            }
            ab[i * m + i] += basis.omega2[i] + nm_.a0;
        }
        let (mut ab_lu, mut ab_swaps) = (ab.clone(), vec![0; m]);
        if !dense_lu::factor(&mut ab_lu, &mut ab_swaps, m, m) {
            return Err(VbiError::Numerical(
                "the modal effective matrix is singular".into(),
            ));
        }
        let (_, windows) = traffic.run_windows(params, basis.mesh.length())?;
        let most = crate::fe::vehicle_side::most_dofs(traffic, &windows);
        let veh = VehicleSide::new(traffic, &nm_, params.contact, m, windows)?;
        let mut s = ModalStepper {
            basis,
            traffic,
            vehicle,
            road,
            params,
            nm: nm_,
            ab,
            ab_lu,
            ab_swaps,
            q: vec![0.0; m],
            qd: vec![0.0; m],
            qdd: vec![0.0; m],
            loads: Vec::with_capacity(na),
            qs: vec![0.0; m],
            qdds: vec![0.0; m],
            zs: vec![0.0; nv],
            zdds: vec![0.0; nv],
            rhs: vec![0.0; m + nv],
            sol: vec![0.0; m + most],
            big: vec![0.0; (m + most) * (m + most)],
            swaps: vec![0; m + most],
            local: vec![0; traffic.blocks.len()],
            on: vec![None; na],
            motion: vec![(f64::NAN, AxleMotion::default()); na],
            phi_n: vec![0.0; na * m],
            phi_d: vec![0.0; na * m],
            phi_dd: vec![0.0; na * m],
            eta: vec![0.0; na * m],
            kappa: vec![0.0; na],
            active: Vec::with_capacity(na),
            deck_axles: Vec::with_capacity(na),
            vehicle_axles: vehicle_axles(traffic),
            force_only: vehicle.axles.iter().all(|ax| ax.contact == Contact::Force),
            veh,
        };
        s.initial_acceleration()?;
        for a in 0..na {
            let x = s.axle_x(0.0, a);
            if let Some(c) = ContactPoint::at(basis.mesh, &basis.sys.dofs, x) {
                s.loads.push(c.load(s.veh.forces[a]));
            }
        }
        Ok(s)
    }

    /// Deck coordinate of axle `a` at time t.
    #[inline]
    pub fn axle_x(&self, t: f64, a: usize) -> f64 {
        self.traffic.axle_x(self.params, self.basis.mesh, t, a)
    }

    /// Deck coordinate of the first vehicle's front axle at time t.
    #[inline]
    pub fn front_x(&self, t: f64) -> f64 {
        self.traffic.front_x(self.params, self.basis.mesh, t)
    }

    /// q̈₀ from ΦᵀMΦ q̈₀ = ΦᵀF₀ with the static axle loads on the deck at t = 0; a rigid mass
    /// there adds m φφᵀ (as `fe::coupling::initial_acceleration` does for M).
    fn initial_acceleration(&mut self) -> Result<()> {
        let m = self.q.len();
        let mut a = vec![0.0; m * m];
        for i in 0..m {
            a[i * m + i] = 1.0;
        }
        let mut any = false;
        for ax in 0..self.vehicle.axles.len() {
            let x = self.axle_x(0.0, ax);
            let Some(c) = ContactPoint::at(self.basis.mesh, &self.basis.sys.dofs, x) else {
                continue;
            };
            self.modal_row(&c, &c.n, ax, Row::N);
            let axle = &self.vehicle.axles[ax];
            let phi = &self.phi_n[ax * m..(ax + 1) * m];
            for i in 0..m {
                self.qdd[i] -= phi[i] * axle.static_load;
                any |= phi[i] != 0.0;
            }
            if let Contact::Rigid { mass } = axle.contact {
                for i in 0..m {
                    for j in 0..m {
                        a[i * m + j] += mass * phi[i] * phi[j];
                    }
                }
            }
        }
        if any && !dense_lu::factor_solve(&mut a, &mut self.qdd, &mut vec![0; m], m, m) {
            return Err(VbiError::Numerical(
                "singular initial contact system".into(),
            ));
        }
        Ok(())
    }

    /// Φᵀv for a contact point's shape vector `v` (n, n' or n'') into axle `a`'s row.
    #[inline]
    fn modal_row(&mut self, c: &ContactPoint, v: &[f64; 4], a: usize, row: Row) {
        let m = self.q.len();
        let phi = &self.basis.phi;
        let out = match row {
            Row::N => &mut self.phi_n[a * m..(a + 1) * m],
            Row::D => &mut self.phi_d[a * m..(a + 1) * m],
            Row::Dd => &mut self.phi_dd[a * m..(a + 1) * m],
        };
        let (r0, r1, r2, r3) = (
            &phi[c.dofs[0] * m..(c.dofs[0] + 1) * m],
            &phi[c.dofs[1] * m..(c.dofs[1] + 1) * m],
            &phi[c.dofs[2] * m..(c.dofs[2] + 1) * m],
            &phi[c.dofs[3] * m..(c.dofs[3] + 1) * m],
        );
        for i in 0..m {
            out[i] = v[0] * r0[i] + v[1] * r1[i] + v[2] * r2[i] + v[3] * r3[i];
        }
    }

    /// Advance from step − 1 to `step` (t = step dt). Allocates nothing. With unilateral
    /// contact a step in which a tyre leaves or meets the road is taken again (`fe/flight.rs`).
    pub fn step(&mut self, step: usize) -> Result<()> {
        self.veh.carry(step);
        step_switching(self, step, self.params.dt)
    }

    /// One Newmark step with the current contact set.
    fn trial(&mut self, step: usize) -> Result<()> {
        let t = step as f64 * self.params.dt;
        let (m, nm) = (self.q.len(), self.nm);
        nm.predict(&self.q, &self.qd, &self.qdd, &mut self.qs, &mut self.qdds);
        for r in &self.veh.dofs {
            nm.predict(
                &self.veh.z[r.clone()],
                &self.veh.zd[r.clone()],
                &self.veh.zdd[r.clone()],
                &mut self.zs[r.clone()],
                &mut self.zdds[r.clone()],
            );
        }
        let c = &self.basis.damping;
        for i in 0..m {
            let cq: f64 = (0..m).map(|j| c[i * m + j] * self.qs[j]).sum();
            self.rhs[i] = -(self.qdds[i] + cq);
        }
        for (&k, r) in self.veh.active.iter().zip(&self.veh.dofs) {
            vehicle_rhs(
                &self.traffic.blocks[k],
                r,
                &self.zs,
                &self.zdds,
                &mut self.rhs[m..],
            );
        }
        contact::contact_terms(self, t);
        if self.active.is_empty() {
            self.q.copy_from_slice(&self.rhs[..m]);
            dense_lu::solve(&self.ab_lu, &self.ab_swaps, m, m, &mut self.q);
            let mut z = std::mem::take(&mut self.veh.z);
            self.veh.solve_into(&self.rhs[m..], &mut z);
            self.veh.z = z;
        } else if !self.coupled_solve() {
            return Err(VbiError::Numerical(format!(
                "singular contact system at step {step} (t = {t:.6} s)"
            )));
        }
        nm.correct(&self.q, &self.qs, &self.qdds, &mut self.qd, &mut self.qdd);
        let veh = &mut self.veh;
        for r in &veh.dofs {
            nm.correct(
                &veh.z[r.clone()],
                &self.zs[r.clone()],
                &self.zdds[r.clone()],
                &mut veh.zd[r.clone()],
                &mut veh.zdd[r.clone()],
            );
        }
        contact::contact_forces(self, t);
        Ok(())
    }

    /// The bridge's mechanical energy ½q̇ᵀq̇ + ½qᵀΛq (ΦᵀMΦ = I, ΦᵀKΦ = Λ).
    pub fn energy(&self) -> f64 {
        let w2 = &self.basis.omega2;
        let e: f64 = (0..self.q.len())
            .map(|i| self.qd[i] * self.qd[i] + w2[i] * self.q[i] * self.q[i])
            .sum();
        0.5 * e
    }

    /// Assemble the coupled system of the step's active axles and the carried vehicles (their
    /// DOFs numbered in the order carried) and solve it.
    fn coupled_solve(&mut self) -> bool {
        let m = self.q.len();
        let mut nv = 0;
        for (&k, r) in self.veh.active.iter().zip(&self.veh.dofs) {
            self.local[k] = nv;
            nv += r.len();
        }
        let s = m + nv;
        for i in 0..m {
            self.big[i * s..i * s + m].copy_from_slice(&self.ab[i * m..(i + 1) * m]);
            self.big[i * s + m..(i + 1) * s]
                .iter_mut()
                .for_each(|v| *v = 0.0);
        }
        for i in 0..nv {
            self.big[(m + i) * s..(m + i + 1) * s]
                .iter_mut()
                .for_each(|v| *v = 0.0);
        }
        for (&k, r) in self.veh.active.iter().zip(&self.veh.dofs) {
            let (l, av) = (self.local[k], &self.veh.av[k]);
            for i in 0..r.len() {
                for j in 0..r.len() {
                    self.big[(m + l + i) * s + m + l + j] = av[(i, j)];
                }
            }
        }
        for &a in &self.active {
            let (phi, eta) = (
                &self.phi_n[a * m..(a + 1) * m],
                &self.eta[a * m..(a + 1) * m],
            );
            for i in 0..m {
                for j in 0..m {
                    self.big[i * s + j] += phi[i] * eta[j];
                }
            }
            if let Contact::Tyre { dof, .. } = self.vehicle.axles[a].contact {
                let k = self.veh.vehicle_of[dof];
                let dof = self.local[k] + dof - self.veh.start[k];
                for i in 0..m {
                    self.big[i * s + m + dof] -= phi[i] * self.kappa[a];
                }
                for j in 0..m {
                    self.big[(m + dof) * s + j] -= eta[j];
                }
            }
        }
        self.sol[..m].copy_from_slice(&self.rhs[..m]);
        for (&k, r) in self.veh.active.iter().zip(&self.veh.dofs) {
            let l = m + self.local[k];
            self.sol[l..l + r.len()].copy_from_slice(&self.rhs[m + r.start..m + r.end]);
        }
        if !dense_lu::factor_solve(
            &mut self.big[..s * s],
            &mut self.sol[..s],
            &mut self.swaps,
            s,
            s,
        ) {
            return false;
        }
        self.q.copy_from_slice(&self.sol[..m]);
        for (&k, r) in self.veh.active.iter().zip(&self.veh.dofs) {
            let l = m + self.local[k];
            self.veh.z[r.clone()].copy_from_slice(&self.sol[l..l + r.len()]);
        }
        true
    }
}

impl Switching for ModalStepper<'_> {
    fn advance(&mut self, step: usize) -> Result<()> {
        self.trial(step)
    }

    fn sides(&mut self) -> ([&mut [f64]; 3], &mut VehicleSide) {
        ([&mut self.q, &mut self.qd, &mut self.qdd], &mut self.veh)
    }
}

/// Each vehicle's axle range in the stacked system and whether its offsets ascend.
fn vehicle_axles(traffic: &Traffic) -> Vec<(usize, usize, bool)> {
    let axles = &traffic.system.axles;
    (0..traffic.placements.len())
        .map(|v| {
            let a0 = traffic.axle_vehicle.partition_point(|&k| k < v);
            let a1 = traffic.axle_vehicle.partition_point(|&k| k <= v);
            let sorted = axles[a0..a1].windows(2).all(|w| w[0].offset <= w[1].offset);
            (a0, a1, sorted)
        })
        .collect()
}

/// Which shape vector `modal_row` projects.
#[derive(Clone, Copy)]
enum Row {
    N,
    D,
    Dd,
}

mod contact;
