//! From a validated case to the physical model: the bridge mesh and its damping options.

use crate::error::Result;
use crate::input::case::{Case, RayleighSpec};
use crate::input::mesh_file;
use crate::model::mesh::{Mesh, Section};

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
                let i = b.i.unwrap_or_default();
                let beam = b
                    .beam_keys()
                    .beam(i, "bridge", &|key, msg| case.error(key, msg))?;
                let section = Section {
                    ei: b.e.unwrap_or_default() * i,
                    mass: b.mass_per_length.unwrap_or_default(),
                    damping: b.damping_per_length.unwrap_or(0.0),
                    beam,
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
        let rayleigh = b.rayleigh.as_ref().map(Rayleigh::from_spec);
        if let Some(Rayleigh::Ratio { modes: [i, j], .. }) = rayleigh {
            let dofs = crate::fe::assembly::DofMap::new(&mesh).count;
            if i.max(j) > dofs {
                return Err(case.error(
                    "bridge.rayleigh.modes",
                    format!(
                        "= [{i}, {j}]: mode {} requested but the mesh has only {dofs} free DOFs",
                        i.max(j)
                    ),
                ));
            }
        }
        Ok(BridgeModel { mesh, rayleigh })
    }
}

impl BridgeModel {
    /// Assemble M, K, C and add Rayleigh damping; a ratio is fitted to the two named modes of
    /// the undamped bridge.
    pub fn assemble(&self) -> Result<crate::fe::assembly::BridgeSystem> {
        let mut sys = crate::fe::assembly::BridgeSystem::assemble(&self.mesh);
        match self.rayleigh {
            None => {}
            Some(Rayleigh::Coefficients { alpha, beta }) => sys.add_rayleigh(alpha, beta),
            Some(Rayleigh::Ratio {
                ratio,
                modes: [i, j],
            }) => {
                let params = crate::fe::modes::ModeParams {
                    count: i.max(j),
                    ..Default::default()
                };
                let m = crate::fe::modes::solve(&sys, &self.mesh, &params)?;
                if m.omega2.len() < i.max(j) {
                    return Err(crate::error::VbiError::input(
                        "",
                        "bridge.rayleigh.modes",
                        format!(
                            "mode {} requested but the mesh has only {} DOFs",
                            i.max(j),
                            m.omega2.len()
                        ),
                    ));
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

/// An upper bound (rad/s) on the highest natural frequency of the bridge mesh (its stiffest
/// element, `Element::highest_omega`) and of the vehicle on rigid ground.
pub fn highest_omega(mesh: &Mesh, vehicle: &crate::model::vehicle::VehicleSystem) -> f64 {
    let bridge = (0..mesh.element_count())
        .map(|e| crate::fe::element::Element::of(mesh, e).highest_omega())
        .fold(0.0, f64::max);
    let car = fastest_mode(vehicle).map_or(0.0, |(f, _)| 2.0 * std::f64::consts::PI * f);
    bridge.max(car)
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
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Hermite finite elements and Newmark-β
    Fe,
    /// the seed's assumed-modes Galerkin method with `modes` modes, Dormand–Prince 5(4)
    Modal { modes: usize },
}

impl Method {
    pub fn name(&self) -> String {
        match self {
            Method::Fe => "fe".into(),
            Method::Modal { modes } => format!("modal ({modes} modes)"),
        }
    }
}

/// Everything one crossing needs, built from a case: bridge, vehicle, road and run settings.
#[derive(Debug, Clone)]
pub struct Scenario {
    pub bridge: BridgeModel,
    pub vehicle: crate::model::vehicle::Vehicle,
    pub road: crate::model::road::Road,
    pub params: crate::fe::coupled::RunParams,
    /// non-fatal remarks for the user (e.g. Newmark parameters outside unconditional stability)
    pub warnings: Vec<String>,
}

impl Scenario {
    /// Build from a validated case; `speed_kmh` overrides `run.speed_kmh`.
    pub fn from_case(case: &Case, speed_kmh: Option<f64>) -> Result<Scenario> {
        use crate::error::VbiError;
        let bridge = BridgeModel::from_case(case)?;
        let vehicle = case.vehicle_model.clone().ok_or_else(|| {
            case.error( "vehicle", "missing: a crossing needs a [vehicle] table, e.g. model = \"half-car\" with preset = \"seed-half-car\"")
        })?;
        let run = case.run.clone().unwrap_or_default();
        let speed = speed_kmh.or(run.speed_kmh).unwrap_or(72.0);
        if !(speed.is_finite() && speed > 0.0) {
            return Err(case.error(
                "run.speed_kmh",
                format!("= {speed}: expected a speed > 0 km/h"),
            ));
        }
        let mesh = &bridge.mesh;
        if let Some(mode) = mesh.rigid_body_mode() {
            return Err(case.error(
                "bridge.supports",
                format!("leave a rigid-body mode free: {mode}"),
            ));
        }
        let built = vehicle.build(run.gravity.unwrap_or(9.81));
        if matches!(vehicle, crate::model::vehicle::Vehicle::HalfCar(_))
            && built.length() >= mesh.length()
        {
            return Err(case.error("vehicle.b1",
                format!(
                    "the half-car's wheelbase b1 + b2 = {} m is not shorter than the bridge ({} m): the seed's contact stages (eq. 21) assume both axles fit on the deck",
                    built.length(),
                    mesh.length()
                ),
            ));
        }
        let deck = mesh.length();
        let road = match &case.road {
            None => crate::model::road::Road::Smooth,
            Some(r) => match r.profile.as_str() {
                "iso8608" => {
                    let class = r
                        .class
                        .as_deref()
                        .and_then(|c| c.chars().next())
                        .unwrap_or('A');
                    crate::model::road::Road::iso8608(class, r.seed.unwrap_or(1), deck)
                        .ok_or_else(|| case.error("road.class", "expected \"A\" to \"H\""))?
                }
                "file" => crate::input::road_table::load(
                    &case.source.resolve(r.path.as_deref().unwrap_or("")),
                    deck,
                )?,
                _ => crate::model::road::Road::Smooth,
            },
        };
        let probes = run.probes.clone().unwrap_or_else(|| mesh.span_midpoints());
        for &x in &probes {
            if mesh.locate(x).is_none() {
                return Err(case.error(
                    "run.probes",
                    format!(
                        "probe at {x} m is off the bridge ({} m to {} m)",
                        mesh.start(),
                        mesh.end()
                    ),
                ));
            }
        }
        let params = crate::fe::coupled::RunParams {
            speed: speed / 3.6,
            acceleration: run.acceleration.unwrap_or(0.0),
            dt: run.dt.unwrap_or(1e-3),
            beta: run.beta.unwrap_or(0.25),
            gamma: run.gamma.unwrap_or(0.5),
            after_exit: run.after_exit.unwrap_or(0.0),
            gravity: run.gravity.unwrap_or(9.81),
            probes,
            convective: run.convective.unwrap_or(true),
            record_energy: false,
            snapshot_every: 0,
            histories: true,
            envelope_spacing: None,
            direction: run.direction.unwrap_or_default(),
            refine: None,
        };
        params.validate().map_err(|e| match e {
            VbiError::Input { key, message, .. } => case.error(&key, message),
            other => other,
        })?;
        // a decelerating vehicle must still leave the bridge
        crate::fe::coupled::exit_time(&params, mesh.length() + built.length()).map_err(
            |e| match e {
                VbiError::Input { key, message, .. } => case.error(&key, message),
                other => other,
            },
        )?;
        let steps_on_deck = crate::model::run_params::check_resolution(&params, mesh.length())
            .map_err(|e| match e {
                VbiError::Input { key, message, .. } => case.error(&key, message),
                other => other,
            })?;
        let mut warnings = Vec::new();
        if steps_on_deck < crate::model::run_params::WARN_STEPS_ON_DECK {
            warnings.push(format!(
                "run.dt = {} s gives only {steps_on_deck:.0} steps while an axle crosses the deck: peaks between samples are missed by up to {:.1e} (relative); dt <= {:.3e} s keeps that below 1.2e-4",
                params.dt,
                1.0 - (std::f64::consts::PI / steps_on_deck).cos(),
                params.dt * steps_on_deck / crate::model::run_params::WARN_STEPS_ON_DECK
            ));
        }
        let nm = crate::fe::newmark::Newmark::new(params.beta, params.gamma, params.dt)?;
        match nm.critical_omega_dt() {
            Some(0.0) => warnings.push(format!(
                "Newmark gamma = {} < 0.5 adds negative damping: every mode grows, whatever dt; use gamma = 0.5, beta = 0.25",
                params.gamma
            )),
            Some(omega_dt) => {
                let w = highest_omega(mesh, &built);
                let dt_max = omega_dt / w;
                let over = if params.dt >= dt_max {
                    format!(", and run.dt = {} s is above that, so the run may blow up", params.dt)
                } else {
                    String::new()
                };
                warnings.push(format!(
                    "Newmark beta = {}, gamma = {} is only conditionally stable (unconditional needs gamma >= 0.5 and beta >= (gamma + 0.5)^2/4): it needs omega dt < {omega_dt:.3}; the stiffest element's mode (omega <= {w:.4e} rad/s) needs dt < {dt_max:.3e} s{over}",
                    params.beta, params.gamma
                ));
            }
            None if !nm.unconditionally_stable() => warnings.push(format!(
                "Newmark beta = {}, gamma = {} lies outside the unconditionally stable range (gamma >= 0.5 and beta >= (gamma + 0.5)^2/4)",
                params.beta, params.gamma
            )),
            None => {}
        }
        if let Some((f, t)) = fastest_mode(&built) {
            if params.dt > t / 10.0 {
                let w = 2.0 * std::f64::consts::PI * f;
                warnings.push(format!(
                    "run.dt = {} s is coarse for the vehicle's fastest mode ({f:.3} Hz, period {t:.4} s): Newmark's average acceleration stays stable but lengthens that period by about {:.1} %; dt = {:.2e} s (period/20) resolves it",
                    params.dt,
                    100.0 * (w * params.dt).powi(2) / 12.0,
                    t / 20.0
                ));
            }
        }
        Ok(Scenario {
            bridge,
            vehicle,
            road,
            params,
            warnings,
        })
    }

    /// Run the crossing with the chosen method.
    pub fn run_with(&self, method: Method) -> Result<crate::fe::coupled::RunResult> {
        match method {
            Method::Fe => self.run(),
            Method::Modal { modes } => {
                let basis =
                    crate::modal::integrator::ModalBasis::for_mesh(&self.bridge.mesh, modes)?;
                let veh = self.vehicle.build(self.params.gravity);
                crate::modal::integrator::simulate_modal(
                    &self.bridge.mesh,
                    &basis,
                    &veh,
                    &self.road,
                    &self.params,
                    Default::default(),
                )
            }
        }
    }

    /// Assemble and run the crossing with finite elements.
    pub fn run(&self) -> Result<crate::fe::coupled::RunResult> {
        let sys = self.bridge.assemble()?;
        let veh = self.vehicle.build(self.params.gravity);
        crate::fe::coupled::simulate(&self.bridge.mesh, &sys, &veh, &self.road, &self.params)
    }
}
