//! From a validated case to the physical model: the bridge (mesh, damping options) and the
//! scenario of a crossing (vehicles, road, run settings), with the case's located errors and
//! the warnings a user should see.

use crate::error::Result;
use crate::fe::element::Element;
use crate::input::bridge_spec::RayleighSpec;
use crate::input::case::Case;
use crate::input::mesh_file;
use crate::model::mesh::{Mesh, Section};
use crate::model::run_params::{AccelerationCutoff, RunParams};
use crate::model::scenario::{fastest_mode, BridgeModel, Rayleigh, Scenario};
use crate::model::vehicle::VehicleSystem;
use crate::number_text::num;

/// The Rayleigh damping a `[bridge.rayleigh]` table gives.
fn rayleigh_of(r: &RayleighSpec) -> Rayleigh {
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

/// The bridge of a validated case: its mesh and damping options.
pub fn bridge_model(case: &Case) -> Result<BridgeModel> {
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
    // damage zones on the deck (a mesh file's is known only now), nodes at their ends
    let zones = case.bridge.damage.as_deref();
    let src = crate::input::damage_spec::Source {
        file: &case.source.name(),
        text: &case.text,
    };
    crate::input::damage_spec::check(zones, src, Some((mesh.start(), mesh.end())))?;
    let damage = crate::input::damage_spec::zones(zones);
    let mesh = crate::model::damage::damaged(&mesh, &damage);
    let rayleigh = b.rayleigh.as_ref().map(rayleigh_of);
    if let Some(Rayleigh::Ratio { modes: [i, j], .. }) = rayleigh {
        let dofs = crate::model::dof_map::DofMap::new(&mesh).count;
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
    let damping_ratio = match b.damping_keys().check(&|key, msg| case.error(key, msg))? {
        None => None,
        Some(req) => {
            if b.mesh.is_some() && mesh.sections.iter().any(|s| s.damping != 0.0) {
                return Err(case.error(
                    "bridge.damping_ratio",
                    "and the mesh file's damping per length both set the damping: give one"
                        .to_string(),
                ));
            }
            crate::input::damping_spec::resolve(&req, &mesh)
        }
    };
    Ok(BridgeModel {
        mesh,
        rayleigh,
        damping_ratio,
        damage,
    })
}

/// The scenario of a validated case; `speed_kmh` overrides `run.speed_kmh`.
pub fn scenario(case: &Case, speed_kmh: Option<f64>) -> Result<Scenario> {
    use crate::error::VbiError;
    let bridge = bridge_model(case)?;
    // a crossing's static solves need it: refused before any factorisation, naming the key
    if let Some(m) = bridge.mesh.too_fine() {
        let key = if case.bridge.mesh.is_some() {
            "bridge.mesh"
        } else {
            "bridge.elements_per_span"
        };
        return Err(case.error(key, m));
    }
    let vehicle = case.vehicle_model.clone().ok_or_else(|| {
        case.error( "vehicle", "missing: a crossing needs a [vehicle] table (or [[vehicles]] tables), e.g. model = \"half-car\" with preset = \"seed-half-car\"")
    })?;
    let run = case.run.clone().unwrap_or_default();
    let speed = speed_kmh.or(run.speed_kmh).unwrap_or(72.0);
    if !(speed.is_finite() && speed > 0.0) {
        return Err(case.error(
            "run.speed_kmh",
            format!(
                "= {}: expected a speed > 0 km/h",
                crate::number_text::num(speed)
            ),
        ));
    }
    let mesh = &bridge.mesh;
    if let Some(mode) = mesh.rigid_body_mode() {
        return Err(case.error(
            "bridge.supports",
            format!("leave a rigid-body mode free: {mode}"),
        ));
    }
    let deck = mesh.length();
    let approach = case.road.as_ref().and_then(|r| r.approach_m).unwrap_or(0.0);
    let road = road(case, deck, approach)?;
    let probes = run.probes.clone().unwrap_or_else(|| mesh.span_midpoints());
    for &x in &probes {
        if mesh.locate(x).is_none() {
            return Err(case.error(
                "run.probes",
                format!(
                    "probe at {} m is off the bridge ({} m to {} m)",
                    num(x),
                    mesh.start(),
                    mesh.end()
                ),
            ));
        }
    }
    let mut params = crate::model::run_params::RunParams {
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
        contact: run.contact.unwrap_or_default(),
        acceleration_cutoff: acceleration_cutoff(case, run.acceleration_cutoff_hz.as_ref())?,
    };
    params.validate().map_err(|e| match e {
        VbiError::Input { key, message, .. } => case.error(&key, message),
        other => other,
    })?;
    let mut vehicles = crate::input::traffic_build::placed(case, &vehicle, &params);
    // EN 1991-2 6.4.6.4 (4): each axle replaced by its distribution through the track
    if let Some(d) = case.track.as_ref().and_then(|t| t.distribution()) {
        for v in &mut vehicles {
            v.vehicle = d
                .vehicle(&v.vehicle)
                .map_err(|e| case.error(&format!("track.{}", e.key), e.message))?;
        }
    }
    crate::input::traffic_build::check(case, &vehicles, mesh, params.gravity)?;
    let built: Vec<_> = vehicles
        .iter()
        .map(|v| (v.vehicle.build(params.gravity), v.placement))
        .collect();
    let traffic = crate::model::traffic::Traffic::new(&built).with_approach(approach, &params);
    // a decelerating vehicle must still leave the bridge (and ride the approach after it)
    traffic
        .end_time(&params, mesh.length())
        .map_err(|e| match e {
            VbiError::Input { key, message, .. } => case.error(&key, message),
            other => other,
        })?;
    let steps_on_deck = crate::model::run_params::check_resolution(&params, mesh.length())
        .map_err(|e| match e {
            VbiError::Input { key, message, .. } => case.error(&key, message),
            other => other,
        })?;
    // the stacked system's fastest mode is its fastest vehicle's (the blocks are apart)
    let hz = |v: &VehicleSystem| fastest_mode(v).map_or(0.0, |m| m.0);
    let fastest = traffic
        .blocks
        .iter()
        .max_by(|a, b| hz(a).total_cmp(&hz(b)))
        .unwrap_or(&traffic.system);
    let mut warnings = warnings(&params, mesh, fastest, steps_on_deck);
    let explicit = run.acceleration_cutoff_hz.is_some();
    warnings.extend(cutoff_check(case, &bridge, &mut params, explicit)?);
    warnings.extend(crate::input::traffic_build::overlaps(
        case, &vehicles, &params,
    ));
    Ok(Scenario {
        bridge,
        vehicles,
        road,
        approach,
        params,
        warnings,
    })
}

/// The case's road profile over the deck (`deck` m) and `approach` m before and after it.
fn road(case: &Case, deck: f64, approach: f64) -> Result<crate::model::road::Road> {
    Ok(match &case.road {
        None => crate::model::road::Road::Smooth,
        Some(r) => match r.profile.as_str() {
            "iso8608" => {
                let class = r
                    .class
                    .as_deref()
                    .and_then(|c| c.chars().next())
                    .unwrap_or('A');
                crate::model::road::Road::iso8608_with_approach(
                    class,
                    r.seed.unwrap_or(1),
                    deck,
                    approach,
                )
                .ok_or_else(|| case.error("road.class", "expected \"A\" to \"H\""))?
            }
            "file" => crate::input::road_table::load(
                &case.source.resolve(r.path.as_deref().unwrap_or("")),
                deck,
                approach,
            )?,
            "table" => crate::input::road_table::inline(
                r.x_m.as_deref().unwrap_or(&[]),
                r.r_m.as_deref().unwrap_or(&[]),
                deck,
                approach,
            )
            .map_err(|(key, m)| case.error(&format!("road.{key}"), m))?,
            _ => crate::model::road::Road::Smooth,
        },
    })
}

/// `run.acceleration_cutoff_hz = number | "en1991-2" | "none"` (default "en1991-2").
fn acceleration_cutoff(case: &Case, v: Option<&toml::Value>) -> Result<AccelerationCutoff> {
    let key = crate::fe::cutoff::KEY;
    let expected = "expected a cut-off frequency > 0 in Hz (e.g. 30), \"en1991-2\" (the greater of 30 Hz, 1.5 f1 and f3) or \"none\"";
    let hz = match v {
        None => return Ok(AccelerationCutoff::En1991_2),
        Some(toml::Value::String(s)) if s == "en1991-2" => return Ok(AccelerationCutoff::En1991_2),
        Some(toml::Value::String(s)) if s == "none" => return Ok(AccelerationCutoff::None),
        Some(toml::Value::Float(x)) => *x,
        Some(toml::Value::Integer(i)) => *i as f64,
        Some(other) => return Err(case.error(key, format!("= {other}: {expected}"))),
    };
    if !(hz.is_finite() && hz > 0.0) {
        return Err(case.error(
            key,
            format!("= {}: {expected}", crate::number_text::num(hz)),
        ));
    }
    Ok(AccelerationCutoff::Hz(hz))
}

/// The cut-off resolved on the bridge (a number below f1 is refused, located in the case)
/// and checked against the time step: when the step cannot resolve it, an error if the case
/// gave the cut-off, else (the default "en1991-2") the acceleration is left unfiltered, with
/// a warning, and the summary says so (`acceleration_filter = "none"`); a warning when the
/// step resolves it coarsely.
fn cutoff_check(
    case: &Case,
    bridge: &BridgeModel,
    params: &mut RunParams,
    explicit: bool,
) -> Result<Option<String>> {
    use crate::error::VbiError;
    if params.acceleration_cutoff == AccelerationCutoff::None {
        return Ok(None);
    }
    let locate = |e: VbiError| match e {
        VbiError::Input { key, message, .. } => case.error(&key, message),
        other => other,
    };
    let sys = crate::fe::prepared::assemble(bridge)?;
    let hz = crate::fe::cutoff::resolve(params.acceleration_cutoff, &bridge.mesh, &sys)
        .map_err(locate)?;
    let Some(fc) = hz else { return Ok(None) };
    match crate::fe::cutoff::check_step(fc, params.dt) {
        Err(e) if !explicit => {
            params.acceleration_cutoff = AccelerationCutoff::None;
            Ok(Some(format!(
                "the deck acceleration is reported unfiltered (acceleration_filter = \"none\"): {}",
                match e {
                    VbiError::Input { message, .. } => message,
                    other => other.to_string(),
                }
            )))
        }
        other => other.map_err(locate),
    }
}

/// An upper bound (rad/s) on the highest natural frequency of the bridge mesh (its stiffest
/// element, `Element::highest_omega`) and of the vehicle on rigid ground.
fn highest_omega(mesh: &Mesh, vehicle: &crate::model::vehicle::VehicleSystem) -> f64 {
    let bridge = (0..mesh.element_count())
        .map(|e| Element::of(mesh, e).highest_omega())
        .fold(0.0, f64::max);
    let car = fastest_mode(vehicle).map_or(0.0, |(f, _)| 2.0 * std::f64::consts::PI * f);
    bridge.max(car)
}

/// The remarks a user should see about the run's time step and Newmark parameters.
fn warnings(
    params: &RunParams,
    mesh: &Mesh,
    built: &VehicleSystem,
    steps_on_deck: f64,
) -> Vec<String> {
    let mut warnings = Vec::new();
    if steps_on_deck < crate::model::run_params::WARN_STEPS_ON_DECK {
        warnings.push(format!(
            "run.dt = {} s gives only {steps_on_deck:.0} steps while an axle crosses the deck: peaks between samples are missed by up to {:.1e} (relative); dt <= {:.3e} s keeps that below 1.2e-4",
            params.dt,
            1.0 - (std::f64::consts::PI / steps_on_deck).cos(),
            params.dt * steps_on_deck / crate::model::run_params::WARN_STEPS_ON_DECK
        ));
    }
    let nm = params.newmark();
    match nm.critical_omega_dt() {
        Some(0.0) => warnings.push(format!(
            "Newmark gamma = {} < 0.5 adds negative damping: every mode grows, whatever dt; use gamma = 0.5, beta = 0.25",
            params.gamma
        )),
        Some(omega_dt) => {
            let w = highest_omega(mesh, built);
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
    if let Some((f, t)) = fastest_mode(built) {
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
    warnings
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_case_builds_a_100_element_simply_supported_bridge() {
        let m = bridge_model(&Case::seed()).unwrap();
        assert_eq!(m.mesh.element_count(), 100);
        assert_eq!(m.mesh.length(), 100.0);
        assert!((m.mesh.sections[0].ei - 207e9 * 0.174).abs() < 1.0);
    }
}
