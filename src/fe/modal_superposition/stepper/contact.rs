//! The contact terms of one fe-modal step and the contact forces after it: the FE loop's
//! kinematics (`fe/stepper.rs`, seed eqs. 2–4) with every shape vector projected on the modes.

use super::{ModalStepper, Row};
use crate::fe::contact::ContactPoint;
use crate::model::contact_kinematics::{
    airborne_load, compression, force, no_bridge, step_terms, AxleMotion, Field, Shape,
};
use crate::model::vehicle::Contact;

impl ModalStepper<'_> {
    /// Each axle's contact point at t, its modal vectors φₐ (and φ'ₐ, φ''ₐ, ηₐ, κₐ when
    /// coupled), its known load on the bridge and its known force on the vehicle.
    pub(super) fn contact_terms(&mut self, t: f64) {
        let (p, deck) = (self.params, self.basis.mesh.length());
        self.active.clear();
        for k in 0..self.deck_axles.len() {
            self.on[self.deck_axles[k]] = None;
        }
        self.deck_axles.clear();
        for v in 0..self.vehicle_axles.len() {
            let (a0, a1, sorted) = self.vehicle_axles[v];
            let (lo, hi) = if sorted {
                // the deck and its approaches, with a margin of 1e-9 deck lengths; the deck
                // test in `axle_terms` decides exactly
                let s = self.traffic.placements[v].travelled(p, t);
                let (tol, ap) = (1e-9 * deck, self.traffic.approach);
                let axles = &self.vehicle.axles[a0..a1];
                (
                    a0 + axles.partition_point(|ax| ax.offset < s - deck - ap - tol),
                    a0 + axles.partition_point(|ax| ax.offset <= s + ap + tol),
                )
            } else {
                (a0, a1)
            };
            for a in lo..hi {
                self.axle_terms(a, t);
            }
        }
    }

    /// Axle a's terms at t (`model/contact_kinematics.rs`): on the deck its modal vectors and
    /// its coupling; on the approach its tyre's road load on the vehicle.
    fn axle_terms(&mut self, a: usize, t: f64) {
        let (mesh, dofs, p, nm) = (self.basis.mesh, &self.basis.sys.dofs, self.params, self.nm);
        let m = self.q.len();
        let ax = self.vehicle.axles[a];
        let mut mo = AxleMotion::at(self.traffic, p, self.road, (mesh.start(), mesh.end()), t, a);
        let cp = if mo.on_deck {
            ContactPoint::at(mesh, dofs, mo.x)
        } else {
            None
        };
        mo.on_deck = cp.is_some();
        self.motion[a] = (t, mo);
        let Some(c) = cp else {
            let st = if self.veh.flight.as_ref().is_some_and(|fl| fl.airborne[a]) {
                airborne_load(&ax, &self.zs)
            } else {
                step_terms(&ax, &mo, (nm.a0, nm.a1), no_bridge, &self.zs).vehicle
            };
            if let Some((dof, q)) = st {
                self.rhs[m + dof] += q;
            }
            return;
        };
        self.on[a] = Some(c);
        self.deck_axles.push(a);
        self.modal_row(&c, &c.n, a, Row::N);
        if ax.contact != Contact::Force {
            self.modal_row(&c, &c.dn, a, Row::D);
        }
        if let Contact::Rigid { .. } = ax.contact {
            self.modal_row(&c, &c.ddn, a, Row::Dd);
        }
        if self.veh.flight.as_ref().is_some_and(|fl| fl.airborne[a]) {
            if let Some((dof, q)) = airborne_load(&ax, &self.zs) {
                self.rhs[m + dof] += q;
            }
            return;
        }
        let st = step_terms(
            &ax,
            &mo,
            (nm.a0, nm.a1),
            reader(
                &self.phi_n,
                &self.phi_d,
                &self.phi_dd,
                a,
                m,
                [&self.q, &self.qs, &self.qdds],
            ),
            &self.zs,
        );
        if st.coupled() {
            for i in 0..m {
                let k = a * m + i;
                self.eta[k] = st.coupling.at(self.phi_n[k], self.phi_d[k], self.phi_dd[k]);
            }
            self.kappa[a] = st.kappa;
            self.active.push(a);
        }
        if let Some((dof, q)) = st.vehicle {
            self.rhs[m + dof] += q;
        }
        for i in 0..m {
            self.rhs[i] -= self.phi_n[a * m + i] * st.load;
        }
    }

    /// The contact forces (compressive positive) from the new state.
    pub(super) fn contact_forces(&mut self, t: f64) {
        if !self.force_only {
            self.coupled_forces(t);
        }
        self.loads.clear();
        for &a in &self.deck_axles {
            let c = self.on[a]
                .as_ref()
                .expect("the deck's axles have contact points");
            self.loads.push(c.load(self.veh.forces[a]));
        }
    }

    /// The contact forces of every axle, from the new state (an axle not visited at t, far
    /// off the deck and its approaches, rides level ground).
    fn coupled_forces(&mut self, t: f64) {
        let m = self.q.len();
        let (p, mesh) = (self.params, self.basis.mesh);
        for a in 0..self.vehicle.axles.len() {
            let ax = self.vehicle.axles[a];
            if self.motion[a].0 != t {
                let mut mo =
                    AxleMotion::at(self.traffic, p, self.road, (mesh.start(), mesh.end()), t, a);
                mo.on_deck = false;
                self.motion[a] = (t, mo);
            }
            let mo = &self.motion[a].1;
            if self.veh.flight.as_ref().is_some_and(|fl| fl.airborne[a]) {
                let u = [&self.q[..], &self.qd, &self.qdd];
                self.veh.gap[a] = if self.on[a].is_some() {
                    let read = reader(&self.phi_n, &self.phi_d, &self.phi_dd, a, m, u);
                    compression(&ax, mo, read, &self.veh.z)
                } else {
                    compression(&ax, mo, no_bridge, &self.veh.z)
                };
                self.veh.forces[a] = 0.0;
                continue;
            }
            self.veh.forces[a] = if self.on[a].is_some() {
                let read = reader(
                    &self.phi_n,
                    &self.phi_d,
                    &self.phi_dd,
                    a,
                    m,
                    [&self.q, &self.qd, &self.qdd],
                );
                force(&ax, mo, read, &self.veh.z, &self.veh.zd)
            } else {
                force(&ax, mo, no_bridge, &self.veh.z, &self.veh.zd)
            };
        }
    }
}

/// ⟨s, u⟩ of axle `a`'s modal rows φₐ, φ'ₐ, φ''ₐ with the modal fields `u` = [y, ẏ, ÿ] (or
/// their predictors).
#[inline]
fn reader<'r>(
    phi_n: &'r [f64],
    phi_d: &'r [f64],
    phi_dd: &'r [f64],
    a: usize,
    m: usize,
    u: [&'r [f64]; 3],
) -> impl Fn(Shape, Field) -> f64 + 'r {
    move |s, f| {
        let row = match s {
            Shape::N => phi_n,
            Shape::D => phi_d,
            Shape::Dd => phi_dd,
        };
        let x = match f {
            Field::Y => u[0],
            Field::Yd => u[1],
            Field::Ydd => u[2],
        };
        row[a * m..(a + 1) * m]
            .iter()
            .zip(x)
            .map(|(a, b)| a * b)
            .sum()
    }
}
