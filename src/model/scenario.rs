//! The physical model of a crossing: the bridge mesh and its damping options, the vehicles,
//! road and run settings (built from a case in `input/build.rs`).

use crate::model::mesh::Mesh;
use crate::model::traffic::{PlacedVehicle, Traffic};

/// Rayleigh damping added to the viscous c: C += α M + β K.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rayleigh {
    Coefficients {
        alpha: f64,
        beta: f64,
    },
    /// damping ratio ζ at modes i and j (1-based), α and β fitted after the modal analysis
    Ratio {
        ratio: f64,
        modes: [usize; 2],
    },
}

impl Rayleigh {
    /// α, β giving damping ratio ζ at circular frequencies ωᵢ, ωⱼ:
    /// ζ(ω) = α/(2ω) + βω/2 (Chopra, *Dynamics of Structures*, eq. 11.4.8).
    pub fn fit(ratio: f64, wi: f64, wj: f64) -> (f64, f64) {
        let beta = 2.0 * ratio / (wi + wj);
        let alpha = beta * wi * wj;
        (alpha, beta)
    }
}

/// The bridge as built from a case.
#[derive(Debug, Clone)]
pub struct BridgeModel {
    pub mesh: Mesh,
    pub rayleigh: Option<Rayleigh>,
    /// a damping ratio (`bridge.damping_ratio`): Rayleigh damping for direct FE, ζ on every
    /// mode for the modal methods
    pub damping_ratio: Option<crate::model::damping_ratio::DampingRatio>,
    /// damage zones (`[[bridge.damage]]`), already applied to `mesh`; kept for the echo and
    /// for the seed's modal method, which refuses them
    pub damage: Vec<crate::model::damage::DamageZone>,
}

/// The vehicle's highest natural frequency (Hz) and its period (s), tyres on rigid ground.
pub fn fastest_mode(v: &crate::model::vehicle::VehicleSystem) -> Option<(f64, f64)> {
    if v.dofs() == 0 {
        return None;
    }
    let l = v.mass.clone().cholesky()?.l();
    let li = l.try_inverse()?;
    let a = &li * &v.stiffness * li.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let w2 = a
        .symmetric_eigen()
        .eigenvalues
        .iter()
        .cloned()
        .fold(0.0, f64::max);
    let f = w2.sqrt() / (2.0 * std::f64::consts::PI);
    (f > 0.0).then(|| (f, 1.0 / f))
}

/// How a crossing is solved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Hermite finite elements and Newmark-β
    Fe,
    /// the seed's assumed-modes Galerkin method with `modes` modes, Dormand–Prince 5(4)
    Modal { modes: usize },
    /// superposition of the FE bridge's lowest modes (any supports, spans, sections), the
    /// vehicles coupled as in the FE loop, Newmark-β on the reduced system
    /// (`fe/modal_superposition`)
    FeModal {
        modes: ModeSelection,
        damping: ModalDamping,
    },
}

/// Which FE modes `Method::FeModal` superposes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ModeSelection {
    /// the lowest N modes (`--modes N`)
    Count(usize),
    /// every mode up to this frequency, Hz (`--cutoff HZ`)
    UpToHz(f64),
}

/// The modal damping of `Method::FeModal`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub enum ModalDamping {
    /// the bridge's C projected on the modes, ΦᵀCΦ (the full small matrix)
    #[default]
    Projected,
    /// one damping ratio ζ for every mode: ΦᵀCΦ replaced by diag(2ζωᵢ) (`--modal-damping`)
    Ratio(f64),
}

impl Method {
    pub fn name(&self) -> String {
        match self {
            Method::Fe => "fe".into(),
            Method::Modal { modes } => format!("modal ({modes} modes)"),
            Method::FeModal { modes, damping } => {
                let m = match modes {
                    ModeSelection::Count(n) => format!("{n} FE modes"),
                    ModeSelection::UpToHz(f) => format!("FE modes up to {f} Hz"),
                };
                match damping {
                    ModalDamping::Projected => format!("fe-modal ({m})"),
                    ModalDamping::Ratio(z) => format!("fe-modal ({m}, damping ratio {z})"),
                }
            }
        }
    }
}

/// Everything one crossing needs, built from a case: bridge, vehicle, road and run settings.
#[derive(Debug, Clone)]
pub struct Scenario {
    pub bridge: BridgeModel,
    /// the vehicles of the crossing, each with its entry time and direction (the case file
    /// gives one, entering at t = 0 from `run.direction`'s end)
    pub vehicles: Vec<PlacedVehicle>,
    pub road: crate::model::road::Road,
    /// `road.approach_m`: rigid ground ridden on the road profile before and after the deck, m
    pub approach: f64,
    pub params: crate::model::run_params::RunParams,
    /// non-fatal remarks for the user (e.g. Newmark parameters outside unconditional stability)
    pub warnings: Vec<String>,
}

impl Scenario {
    /// The first vehicle (the only one a case file gives today).
    pub fn vehicle(&self) -> &crate::model::vehicle::Vehicle {
        &self.vehicles[0].vehicle
    }

    /// The vehicle's name, or with several "2 vehicles (half-car, moving-force)".
    pub fn vehicles_name(&self) -> String {
        match self.vehicles.as_slice() {
            [one] => one.vehicle.name().to_string(),
            all => {
                let names: Vec<_> = all.iter().map(|v| v.vehicle.name().to_string()).collect();
                format!("{} vehicles ({})", all.len(), names.join(", "))
            }
        }
    }

    /// All vehicles built at the run's gravity and stacked into one system, riding the
    /// approach (`Traffic::with_approach`) when there is one.
    pub fn traffic(&self) -> Traffic {
        let built: Vec<_> = self
            .vehicles
            .iter()
            .map(|v| (v.vehicle.build(self.params.gravity), v.placement))
            .collect();
        Traffic::new(&built).with_approach(self.approach, &self.params)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rayleigh_fit_gives_the_ratio_at_both_frequencies() {
        let (a, b) = Rayleigh::fit(0.02, 3.0, 11.0);
        for w in [3.0, 11.0] {
            assert!((a / (2.0 * w) + b * w / 2.0 - 0.02).abs() < 1e-15);
        }
    }
}
