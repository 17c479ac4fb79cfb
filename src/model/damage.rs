//! Damage scenarios (`[[bridge.damage]]`): stretches of the deck whose stiffness is a fraction
//! of the intact one, EI (and κGA of a Timoshenko section) times `stiffness_factor`, the mass
//! unchanged. The mesh gets a node at each zone end, so every element lies wholly inside or
//! outside a zone.

use crate::model::mesh::{Beam, Mesh, Section};

/// One damaged stretch, in deck coordinates (m, as the mesh's nodes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DamageZone {
    pub from: f64,
    pub to: f64,
    /// EI (and κGA) over the stretch as a fraction of the intact one, in (0, 1]
    pub stiffness_factor: f64,
}

impl DamageZone {
    /// Whether element midpoint `x` lies in the zone.
    pub fn holds(&self, x: f64) -> bool {
        self.from <= x && x <= self.to
    }

    /// The section `s` with this zone's stiffness: EI and κGA times the factor; the mass,
    /// damping and rotary inertia (ρ I/A) unchanged.
    pub fn scaled(&self, s: Section) -> Section {
        let c = self.stiffness_factor;
        Section {
            ei: s.ei * c,
            beam: match s.beam {
                Beam::EulerBernoulli => Beam::EulerBernoulli,
                Beam::Timoshenko { kga, i_over_a } => Beam::Timoshenko {
                    kga: kga * c,
                    i_over_a,
                },
            },
            ..s
        }
    }
}

/// `mesh` with nodes at every zone end and each zone's stiffness on the elements inside it.
pub fn damaged(mesh: &Mesh, zones: &[DamageZone]) -> Mesh {
    if zones.is_empty() {
        return mesh.clone();
    }
    let ends: Vec<f64> = zones.iter().flat_map(|z| [z.from, z.to]).collect();
    let mut m = mesh.with_nodes_at(&ends);
    for e in 0..m.element_count() {
        let mid = 0.5 * (m.nodes[e] + m.nodes[e + 1]);
        if let Some(z) = zones.iter().find(|z| z.holds(mid)) {
            m.sections[e] = z.scaled(m.sections[e]);
        }
    }
    m
}

/// Whether any zone changes the stiffness (a factor below 1).
pub fn any_effective(zones: &[DamageZone]) -> bool {
    zones.iter().any(|z| z.stiffness_factor < 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::support::Support;

    #[test]
    fn a_zone_scales_the_elements_inside_it() {
        let sec = Section {
            ei: 2.0,
            mass: 3.0,
            damping: 0.5,
            beam: Beam::Timoshenko {
                kga: 10.0,
                i_over_a: 0.1,
            },
        };
        let mesh = Mesh::uniform(&[10.0], &[Support::Pinned; 2], sec, 10);
        let z = DamageZone {
            from: 3.0,
            to: 4.5,
            stiffness_factor: 0.5,
        };
        let m = damaged(&mesh, &[z]);
        assert_eq!(m.element_count(), 11);
        for e in 0..m.element_count() {
            let mid = 0.5 * (m.nodes[e] + m.nodes[e + 1]);
            let s = m.sections[e];
            let inside = (3.0..=4.5).contains(&mid);
            assert_eq!(s.ei, if inside { 1.0 } else { 2.0 }, "element {e}");
            assert_eq!((s.mass, s.damping), (3.0, 0.5));
            let kga = if inside { 5.0 } else { 10.0 };
            assert_eq!(s.beam, Beam::Timoshenko { kga, i_over_a: 0.1 });
        }
        assert!(any_effective(&[z]));
        assert!(!any_effective(&[DamageZone {
            stiffness_factor: 1.0,
            ..z
        }]));
    }
}
