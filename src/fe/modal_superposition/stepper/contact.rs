//! The contact terms of one fe-modal step and the contact forces after it: the FE loop's
//! kinematics (`fe/stepper.rs`, seed eqs. 2–4) with every shape vector projected on the modes.

use super::{ModalStepper, Row};
use crate::fe::contact::ContactPoint;
use crate::model::contact_kinematics::{
    airborne_load, compression, force, no_bridge, step_terms, AxleMotion, Field, Shape,
};
use crate::model::vehicle::Contact;

/// Each axle's contact point at t, its modal vectors φₐ (and φ'ₐ, φ''ₐ, ηₐ, κₐ when
/// coupled), its known load on the bridge and its known force on the vehicle.
pub(super) fn contact_terms(stepper: &mut ModalStepper<'_>, t: f64) {
    let (p, deck) = (stepper.params, stepper.basis.mesh.length());
    stepper.active.clear();
    for k in 0..stepper.deck_axles.len() {
        stepper.on[stepper.deck_axles[k]] = None;
    }
    stepper.deck_axles.clear();
    for i in 0..stepper.veh.active.len() {
        let v = stepper.veh.active[i];
        let (a0, a1, sorted) = stepper.vehicle_axles[v];
        let (lo, hi) = if sorted {
            // the deck and its approaches, with a margin of 1e-9 deck lengths; the deck
            // test in `axle_terms` decides exactly
            let s = stepper.traffic.placements[v].travelled(p, t);
            let (tol, ap) = (1e-9 * deck, stepper.traffic.approach);
            let axles = &stepper.vehicle.axles[a0..a1];
            (
                a0 + axles.partition_point(|ax| ax.offset < s - deck - ap - tol),
                a0 + axles.partition_point(|ax| ax.offset <= s + ap + tol),
            )
        } else {
            (a0, a1)
        };
        for a in lo..hi {
            axle_terms(stepper, a, t);
        }
    }
}

/// Axle a's terms at t (`model/contact_kinematics.rs`): on the deck its modal vectors and
/// its coupling; on the approach its tyre's road load on the vehicle.
fn axle_terms(stepper: &mut ModalStepper<'_>, a: usize, t: f64) {
    let (mesh, dofs, p, nm) = (
        stepper.basis.mesh,
        &stepper.basis.sys.dofs,
        stepper.params,
        stepper.nm,
    );
    let m = stepper.q.len();
    let ax = stepper.vehicle.axles[a];
    let mut mo = AxleMotion::at(
        stepper.traffic,
        p,
        stepper.road,
        (mesh.start(), mesh.end()),
        t,
        a,
    );
    let cp = if mo.on_deck {
        ContactPoint::at(mesh, dofs, mo.x)
    } else {
        None
    };
    mo.on_deck = cp.is_some();
    stepper.motion[a] = (t, mo);
    let Some(c) = cp else {
        let st = if stepper.veh.flight.as_ref().is_some_and(|fl| fl.airborne[a]) {
            airborne_load(&ax, &stepper.zs)
        } else {
            step_terms(&ax, &mo, (nm.a0, nm.a1), no_bridge, &stepper.zs).vehicle
        };
        if let Some((dof, q)) = st {
            stepper.rhs[m + dof] += q;
        }
        return;
    };
    stepper.on[a] = Some(c);
    stepper.deck_axles.push(a);
    stepper.modal_row(&c, &c.n, a, Row::N);
    if ax.contact != Contact::Force {
        stepper.modal_row(&c, &c.dn, a, Row::D);
    }
    if let Contact::Rigid { .. } = ax.contact {
        stepper.modal_row(&c, &c.ddn, a, Row::Dd);
    }
    if stepper.veh.flight.as_ref().is_some_and(|fl| fl.airborne[a]) {
        if let Some((dof, q)) = airborne_load(&ax, &stepper.zs) {
            stepper.rhs[m + dof] += q;
        }
        return;
    }
    let st = step_terms(
        &ax,
        &mo,
        (nm.a0, nm.a1),
        reader(
            &stepper.phi_n,
            &stepper.phi_d,
            &stepper.phi_dd,
            a,
            m,
            [&stepper.q, &stepper.qs, &stepper.qdds],
        ),
        &stepper.zs,
    );
    if st.coupled() {
        for i in 0..m {
            let k = a * m + i;
            stepper.eta[k] = st
                .coupling
                .at(stepper.phi_n[k], stepper.phi_d[k], stepper.phi_dd[k]);
        }
        stepper.kappa[a] = st.kappa;
        stepper.active.push(a);
    }
    if let Some((dof, q)) = st.vehicle {
        stepper.rhs[m + dof] += q;
    }
    for i in 0..m {
        stepper.rhs[i] -= stepper.phi_n[a * m + i] * st.load;
    }
}

/// The contact forces (compressive positive) from the new state.
pub(super) fn contact_forces(stepper: &mut ModalStepper<'_>, t: f64) {
    if !stepper.force_only {
        coupled_forces(stepper, t);
    }
    stepper.loads.clear();
    for &a in &stepper.deck_axles {
        let c = stepper.on[a]
            .as_ref()
            .expect("the deck's axles have contact points");
        stepper.loads.push(c.load(stepper.veh.forces[a]));
    }
}

/// The contact forces of every axle of the carried vehicles, from the new state (an axle not
/// visited at t, far off the deck and its approaches, rides level ground).
fn coupled_forces(stepper: &mut ModalStepper<'_>, t: f64) {
    let m = stepper.q.len();
    let (p, mesh) = (stepper.params, stepper.basis.mesh);
    for i in 0..stepper.veh.axles.len() {
        for a in stepper.veh.axles[i].clone() {
            let ax = stepper.vehicle.axles[a];
            if stepper.motion[a].0 != t {
                let mut mo = AxleMotion::at(
                    stepper.traffic,
                    p,
                    stepper.road,
                    (mesh.start(), mesh.end()),
                    t,
                    a,
                );
                mo.on_deck = false;
                stepper.motion[a] = (t, mo);
            }
            let mo = &stepper.motion[a].1;
            if stepper.veh.flight.as_ref().is_some_and(|fl| fl.airborne[a]) {
                let u = [&stepper.q[..], &stepper.qd, &stepper.qdd];
                stepper.veh.gap[a] = if stepper.on[a].is_some() {
                    let read = reader(&stepper.phi_n, &stepper.phi_d, &stepper.phi_dd, a, m, u);
                    compression(&ax, mo, read, &stepper.veh.z)
                } else {
                    compression(&ax, mo, no_bridge, &stepper.veh.z)
                };
                stepper.veh.forces[a] = 0.0;
                continue;
            }
            stepper.veh.forces[a] = if stepper.on[a].is_some() {
                let read = reader(
                    &stepper.phi_n,
                    &stepper.phi_d,
                    &stepper.phi_dd,
                    a,
                    m,
                    [&stepper.q, &stepper.qd, &stepper.qdd],
                );
                force(&ax, mo, read, &stepper.veh.z, &stepper.veh.zd)
            } else {
                force(&ax, mo, no_bridge, &stepper.veh.z, &stepper.veh.zd)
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
