//! The moving contact, once for every method: where an axle rides at an instant, the road
//! point's kinematics (seed eqs. 2–4), the contact force law of each `Contact` kind, and the
//! implicit terms of a Newmark step. Direct FE, fe-modal and the seed's modal method all call
//! this module; each supplies only its way of reading the bridge at the point, ⟨s, u⟩ for a
//! shape s ∈ {N, N', N''} and a field u ∈ {y, ẏ, ÿ}: the element's Hermite vectors (FE), their
//! projection Φᵀs on the modes (fe-modal), or the eigenfunctions φᵢ(x) (modal).
//!
//! Off the deck (the approach, `road.approach_m`) the bridge reads zero, so the same formulas
//! give the rigid-ground motion w = r, ẇ = v r', ẅ = v² r'' + a r'.

use crate::model::road::{Road, RoadValue};
use crate::model::run_params::RunParams;
use crate::model::traffic::Traffic;
use crate::model::vehicle::{Axle, Contact};

/// A shape vector at the contact point: N, N' or N'' (derivatives along +x).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    N,
    D,
    Dd,
}

/// A field of the bridge: displacement y, velocity ẏ, acceleration ÿ.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    Y,
    Yd,
    Ydd,
}

/// One axle at one instant: where it is, how fast it moves along +x and the road under it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxleMotion {
    /// deck coordinate, m
    pub x: f64,
    /// on the deck [start, end] (else on rigid ground or off the road)
    pub on_deck: bool,
    /// velocity and acceleration along +x, m/s and m/s²
    pub v: f64,
    pub acc: f64,
    /// the same in the convective terms (zero when `run.convective` is off)
    pub cv: f64,
    pub ca: f64,
    /// r, r', r'' under the axle (zero for a moving force, which never reads it)
    pub road: RoadValue,
}

impl AxleMotion {
    /// Axle `a` of `traffic` at t on the deck [x0, x_end].
    #[inline]
    pub fn at(
        traffic: &Traffic,
        params: &RunParams,
        road: &Road,
        (x0, x_end): (f64, f64),
        t: f64,
        a: usize,
    ) -> AxleMotion {
        let ax = &traffic.system.axles[a];
        let pl = traffic.placement(a);
        let x = pl.position(params, x0, x_end, t, ax.offset);
        let (v, acc) = (pl.velocity_x(params, t), pl.acceleration_x(params));
        let (cv, ca) = if params.convective {
            (v, acc)
        } else {
            (0.0, 0.0)
        };
        let road = match ax.contact {
            Contact::Force => [0.0; 3],
            _ => road.at(x - x0, x_end - x0),
        };
        AxleMotion {
            x,
            on_deck: (x0..=x_end).contains(&x),
            v,
            acc,
            cv,
            ca,
            road,
        }
    }

    /// w = ⟨N, y⟩ + r (seed eq. 2).
    #[inline]
    pub fn w(&self, read: impl Fn(Shape, Field) -> f64) -> f64 {
        read(Shape::N, Field::Y) + self.road[0]
    }

    /// ẇ = ⟨N, ẏ⟩ + v ⟨N', y⟩ + v r' (seed eq. 3; its eq. 18 prints y for ẏ in the first term).
    #[inline]
    pub fn wd(&self, read: impl Fn(Shape, Field) -> f64) -> f64 {
        read(Shape::N, Field::Yd) + self.cv * read(Shape::D, Field::Y) + self.v * self.road[1]
    }

    /// ẅ = ⟨N, ÿ⟩ + 2v ⟨N', ẏ⟩ + v² ⟨N'', y⟩ + a ⟨N', y⟩ + v² r'' + a r' (seed eq. 4).
    #[inline]
    pub fn wdd(&self, read: impl Fn(Shape, Field) -> f64) -> f64 {
        let [_, r1, r2] = self.road;
        read(Shape::N, Field::Ydd)
            + 2.0 * self.cv * read(Shape::D, Field::Yd)
            + self.cv * self.cv * read(Shape::Dd, Field::Y)
            + self.ca * read(Shape::D, Field::Y)
            + self.v * self.v * r2
            + self.acc * r1
    }
}

/// The contact force of `ax` (compressive positive, N) from the bridge read at its point (zero
/// reads off the deck) and the vehicle state: P for a moving force, P + m ẅ for a rigid mass,
/// P + k_t (w − z_j) + c_t (ẇ − ż_j) for a tyre (seed eqs. 6, 11 through 2–4).
#[inline]
pub fn force(
    ax: &Axle,
    m: &AxleMotion,
    read: impl Fn(Shape, Field) -> f64,
    z: &[f64],
    zd: &[f64],
) -> f64 {
    ax.static_load
        + match ax.contact {
            Contact::Force => 0.0,
            Contact::Rigid { mass } => mass * m.wdd(read),
            Contact::Tyre {
                dof,
                stiffness,
                damping,
            } => stiffness * (m.w(&read) - z[dof]) + damping * (m.wd(&read) - zd[dof]),
        }
}

/// The part of a tyre's force that the road point puts on its DOF (its −k_t z_j − c_t ż_j
/// are in the vehicle's grounded matrices): k_t w + c_t ẇ on the deck; on rigid ground
/// k_t r + c_t v r', and nothing on level ground, so a run without an approach adds nothing.
#[inline]
pub fn tyre_load(
    ax: &Axle,
    m: &AxleMotion,
    read: impl Fn(Shape, Field) -> f64,
) -> Option<(usize, f64)> {
    let Contact::Tyre {
        dof,
        stiffness: kt,
        damping: ct,
    } = ax.contact
    else {
        return None;
    };
    let [r, r1, _] = m.road;
    if m.on_deck {
        Some((dof, kt * m.w(&read) + ct * m.wd(&read)))
    } else if r != 0.0 || r1 != 0.0 {
        Some((dof, kt * r + ct * m.v * r1))
    } else {
        None
    }
}

/// An airborne tyre (`run.contact = "unilateral"`, `fe/flight.rs`) exerts no force: on its DOF
/// the static load P it carried is gone and its dashpot no longer acts, so −c_t ż* leaves the
/// vehicle's −C_v ż* (its k_t, c_t leave the effective matrix in `Flight::matrices`).
#[inline]
pub fn airborne_load(ax: &Axle, zds: &[f64]) -> Option<(usize, f64)> {
    match ax.contact {
        Contact::Tyre { dof, damping, .. } => Some((dof, damping * zds[dof] - ax.static_load)),
        _ => None,
    }
}

/// An airborne tyre's compression δ = P + k_t (w − z_j): it lands when δ turns positive.
#[inline]
pub fn compression(
    ax: &Axle,
    m: &AxleMotion,
    read: impl Fn(Shape, Field) -> f64,
    z: &[f64],
) -> f64 {
    match ax.contact {
        Contact::Tyre { dof, stiffness, .. } => ax.static_load + stiffness * (m.w(read) - z[dof]),
        _ => ax.static_load,
    }
}

/// The bridge read nowhere: the point of an axle off the deck.
#[inline]
pub fn no_bridge(_: Shape, _: Field) -> f64 {
    0.0
}

/// How a contact force depends on the bridge's y in a Newmark step: hₐ·y = Σₛ hₛ ⟨s, y⟩.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Coupling {
    /// a moving force or an axle off the deck
    #[default]
    None,
    /// m ẅ: hₐ = m (a0 N + 2 v a1 N' + (v² N'' + a N'))
    Rigid {
        mass: f64,
        a0: f64,
        /// 2 v a1
        k1: f64,
        /// v²
        k2: f64,
        ca: f64,
    },
    /// k_t w + c_t ẇ: hₐ = k_t N + c_t (a1 N + v N')
    Tyre { kt: f64, ct: f64, a1: f64, cv: f64 },
}

impl Coupling {
    /// hₐ's component from the shape values n, n', n'' (of one DOF, one mode, or the reads
    /// ⟨s, y⟩ themselves, which gives hₐ·y).
    #[inline]
    pub fn at(&self, n: f64, dn: f64, ddn: f64) -> f64 {
        match *self {
            Coupling::None => 0.0,
            Coupling::Rigid {
                mass,
                a0,
                k1,
                k2,
                ca,
            } => mass * (a0 * n + k1 * dn + (k2 * ddn + ca * dn)),
            Coupling::Tyre { kt, ct, a1, cv } => kt * n + ct * (a1 * n + cv * dn),
        }
    }
}

/// One axle's terms in a Newmark step, with ẏ = a1 y + ẏ*, ÿ = a0 y + ÿ* (and likewise ż):
/// the force is `load + hₐ·y − κ z_j`, and the known part of the tyre force that acts on the
/// vehicle (its −k_t z_j − c_t ż_j are in the vehicle's grounded matrices).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepTerms {
    /// the force's dependence on y
    pub coupling: Coupling,
    /// its coefficient on −z_j (tyres)
    pub kappa: f64,
    /// its known part, N (the static load included)
    pub load: f64,
    /// the tyre DOF and the known force on it, N
    pub vehicle: Option<(usize, f64)>,
}

impl StepTerms {
    /// The force depends on the coupled state (a tyre or a rigid mass on the deck).
    #[inline]
    pub fn coupled(&self) -> bool {
        self.coupling != Coupling::None
    }
}

/// The step terms of `ax`; `read` reads the predictors ẏ*, ÿ* (its `Field::Y` is never
/// asked), `zds` is the vehicle's ż*. Off the deck only a tyre's road load remains (none on
/// level ground, so a run without an approach adds nothing).
#[inline]
pub fn step_terms(
    ax: &Axle,
    m: &AxleMotion,
    (a0, a1): (f64, f64),
    read: impl Fn(Shape, Field) -> f64,
    zds: &[f64],
) -> StepTerms {
    // the known parts of w, ẇ, ẅ: the same formulas with ⟨s, y⟩ = 0 and the predictors read
    let known = |s: Shape, f: Field| if f == Field::Y { 0.0 } else { read(s, f) };
    if !m.on_deck {
        return StepTerms {
            vehicle: tyre_load(ax, m, no_bridge),
            ..StepTerms::default()
        };
    }
    match ax.contact {
        Contact::Force => StepTerms {
            load: ax.static_load,
            ..StepTerms::default()
        },
        // m ẅ: ẅ = a0 ⟨N, y⟩ + (2 v a1 + a) ⟨N', y⟩ + v² ⟨N'', y⟩ + ẅ*
        Contact::Rigid { mass } => StepTerms {
            coupling: Coupling::Rigid {
                mass,
                a0,
                k1: 2.0 * m.cv * a1,
                k2: m.cv * m.cv,
                ca: m.ca,
            },
            kappa: 0.0,
            load: ax.static_load + mass * m.wdd(known),
            vehicle: None,
        },
        // k_t (w − z) + c_t (ẇ − ż): w = ⟨N, y⟩ + w*, ẇ = a1 ⟨N, y⟩ + v ⟨N', y⟩ + ẇ*
        Contact::Tyre {
            dof,
            stiffness: kt,
            damping: ct,
        } => {
            let q = kt * m.w(known) + ct * m.wd(known);
            StepTerms {
                coupling: Coupling::Tyre {
                    kt,
                    ct,
                    a1,
                    cv: m.cv,
                },
                kappa: kt + ct * a1,
                load: ax.static_load + (q - ct * zds[dof]),
                vehicle: Some((dof, q)),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn motion(on_deck: bool) -> AxleMotion {
        AxleMotion {
            x: 3.0,
            on_deck,
            v: 20.0,
            acc: 1.5,
            cv: 20.0,
            ca: 1.5,
            road: [0.003, -0.02, 0.4],
        }
    }

    const AXLES: [Axle; 3] = [
        Axle {
            offset: 0.0,
            contact: Contact::Force,
            static_load: 1e4,
        },
        Axle {
            offset: 0.0,
            contact: Contact::Rigid { mass: 300.0 },
            static_load: 2e4,
        },
        Axle {
            offset: 0.0,
            contact: Contact::Tyre {
                dof: 1,
                stiffness: 2e5,
                damping: 3e3,
            },
            static_load: 3e4,
        },
    ];

    /// Off the deck the axle rides rigid ground, w = r, ẇ = v r', ẅ = v² r'' + a r': a tyre's
    /// force P + k_t (r − z) + c_t (v r' − ż) of which k_t r + c_t v r' acts on its DOF, a rigid
    /// mass's P + m (v² r'' + a r'), a force's P; nothing is coupled to the bridge.
    #[test]
    fn off_the_deck_the_axle_rides_rigid_ground() {
        let m = motion(false);
        let [r, r1, r2] = m.road;
        let (z, zd) = ([0.1, 0.002], [0.3, -0.05]);
        let expected = [
            (1e4, None),
            (2e4 + 300.0 * (m.v * m.v * r2 + m.acc * r1), None),
            (
                3e4 + 2e5 * (r - z[1]) + 3e3 * (m.v * r1 - zd[1]),
                Some((1, 2e5 * r + 3e3 * m.v * r1)),
            ),
        ];
        for (ax, (f, load)) in AXLES.iter().zip(expected) {
            let got = force(ax, &m, no_bridge, &z, &zd);
            assert!((got - f).abs() <= 1e-12 * f.abs(), "{got} vs {f}");
            let st = step_terms(ax, &m, (4e6, 2e3), |_, _| 7.0, &zd);
            assert_eq!(st.vehicle, load);
            assert_eq!(tyre_load(ax, &m, no_bridge), load);
            assert!(!st.coupled() && st.load == 0.0);
        }
        // level ground (no approach) loads nothing
        let level = AxleMotion {
            road: [0.0; 3],
            ..m
        };
        assert_eq!(tyre_load(&AXLES[2], &level, no_bridge), None);
    }

    /// The step terms are the force law with Newmark's ẏ = a1 y + ẏ*, ÿ = a0 y + ÿ*,
    /// ż = a1 z + ż*: for any y and z, load + h·⟨s, y⟩ − κ z_j is the force at that state.
    #[test]
    fn the_step_terms_are_the_law_linearised_by_newmark() {
        let (a0, a1) = (4.0 / 1e-6, 2.0 / 1e-3);
        let m = motion(true);
        // ⟨s, y⟩, ⟨s, ẏ*⟩, ⟨s, ÿ*⟩ per shape
        let y = [1.3e-3, -2.1e-4, 5.5e-5];
        let yds = [0.02, 1e-3, -3e-4];
        let ydds = [-0.4, 0.03, 2e-3];
        let (z, zds) = ([0.0, 2.2e-3], [0.0, -0.07]);
        let idx = |s: Shape| s as usize;
        for ax in &AXLES {
            let st = step_terms(
                ax,
                &m,
                (a0, a1),
                |s, f| match f {
                    Field::Y => panic!("the unknown is not read"),
                    Field::Yd => yds[idx(s)],
                    Field::Ydd => ydds[idx(s)],
                },
                &zds,
            );
            let zd = [0.0, a1 * z[1] + zds[1]];
            let state = |s: Shape, f: Field| match f {
                Field::Y => y[idx(s)],
                Field::Yd => a1 * y[idx(s)] + yds[idx(s)],
                Field::Ydd => a0 * y[idx(s)] + ydds[idx(s)],
            };
            let exact = force(ax, &m, state, &z, &zd);
            let zj = st.vehicle.map_or(0.0, |(j, _)| z[j]);
            let lin = st.load + st.coupling.at(y[0], y[1], y[2]) - st.kappa * zj;
            assert!(
                (lin - exact).abs() <= 1e-9 * exact.abs(),
                "{lin} vs {exact}"
            );
            // the vehicle's share: the force less its −k z − c ż, which the vehicle carries
            if let (
                Some((j, q)),
                Contact::Tyre {
                    stiffness, damping, ..
                },
            ) = (st.vehicle, ax.contact)
            {
                let bridge_part = exact - ax.static_load + stiffness * z[j] + damping * zd[j];
                let h_y = st.coupling.at(y[0], y[1], y[2]);
                assert!((q + h_y - bridge_part).abs() <= 1e-9 * bridge_part.abs());
            }
        }
    }
}
