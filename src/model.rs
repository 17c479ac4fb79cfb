//! From a validated case to the physical model: the bridge mesh and its damping options.

use crate::case::{Case, RayleighSpec};
use crate::error::Result;
use crate::mesh::{Mesh, Section};
use crate::mesh_file;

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
    fn from_spec(r: &RayleighSpec) -> Rayleigh {
        match r.ratio {
            Some(ratio) => Rayleigh::Ratio {
                ratio,
                modes: r.modes.unwrap_or([1, 2]),
            },
            None => Rayleigh::Coefficients {
                alpha: r.alpha.unwrap_or(0.0),
                beta: r.beta.unwrap_or(0.0),
            },
        }
    }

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
}

impl BridgeModel {
    pub fn from_case(case: &Case) -> Result<BridgeModel> {
        let b = &case.bridge;
        let mesh = match &b.mesh {
            Some(path) => mesh_file::load(&case.source.resolve(path))?,
            None => {
                // validate() has checked that every key below is present and physical
                let section = Section {
                    ei: b.e.unwrap_or_default() * b.i.unwrap_or_default(),
                    mass: b.mass_per_length.unwrap_or_default(),
                    damping: b.damping_per_length.unwrap_or(0.0),
                };
                let supports: Vec<_> = b.supports.iter().flatten().map(|s| s.0).collect();
                let spans = b.spans.clone().unwrap_or_default();
                Mesh::uniform(
                    &spans,
                    &supports,
                    section,
                    b.elements_per_span.unwrap_or(1) as usize,
                )
            }
        };
        Ok(BridgeModel {
            mesh,
            rayleigh: b.rayleigh.as_ref().map(Rayleigh::from_spec),
        })
    }
}

impl BridgeModel {
    /// Assemble M, K, C and add Rayleigh damping; a ratio is fitted to the two named modes of
    /// the undamped bridge.
    pub fn assemble(&self) -> Result<crate::assembly::BridgeSystem> {
        let mut sys = crate::assembly::BridgeSystem::assemble(&self.mesh);
        match self.rayleigh {
            None => {}
            Some(Rayleigh::Coefficients { alpha, beta }) => sys.add_rayleigh(alpha, beta),
            Some(Rayleigh::Ratio {
                ratio,
                modes: [i, j],
            }) => {
                let params = crate::modes::ModeParams {
                    count: i.max(j),
                    ..Default::default()
                };
                let m = crate::modes::solve(&sys, &self.mesh, &params)?;
                if m.omega2.len() < i.max(j) {
                    return Err(crate::error::VbiError::Input {
                        file: String::new(),
                        line: None,
                        key: "bridge.rayleigh.modes".into(),
                        message: format!(
                            "mode {} requested but the mesh has only {} DOFs",
                            i.max(j),
                            m.omega2.len()
                        ),
                    });
                }
                let (alpha, beta) = Rayleigh::fit(ratio, m.omega(i - 1), m.omega(j - 1));
                sys.add_rayleigh(alpha, beta);
            }
        }
        Ok(sys)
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

    #[test]
    fn seed_case_builds_a_100_element_simply_supported_bridge() {
        let m = BridgeModel::from_case(&Case::seed()).unwrap();
        assert_eq!(m.mesh.element_count(), 100);
        assert_eq!(m.mesh.length(), 100.0);
        assert!((m.mesh.sections[0].ei - 207e9 * 0.174).abs() < 1.0);
    }
}
