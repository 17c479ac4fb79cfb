//! The vehicles of a case (`[vehicle]`, or `[[vehicles]]` with entry times and directions)
//! placed for the scenario, with their located checks and the overlap warnings.

use crate::error::Result;
use crate::input::case::Case;
use crate::model::mesh::Mesh;
use crate::model::run_params::{exit_time, RunParams};
use crate::model::traffic::{PlacedVehicle, Placement};
use crate::model::vehicle::Vehicle;

/// The case's vehicles with their placements; `vehicle` is the first (always present).
pub fn placed(case: &Case, vehicle: &Vehicle, params: &RunParams) -> Vec<PlacedVehicle> {
    if case.placed_models.is_empty() {
        let placement = Placement {
            entry_time: 0.0,
            direction: params.direction,
        };
        return vec![PlacedVehicle {
            vehicle: vehicle.clone(),
            placement,
        }];
    }
    case.placed_models
        .iter()
        .map(|p| PlacedVehicle {
            vehicle: p.vehicle.clone(),
            placement: Placement {
                entry_time: p.entry_time.unwrap_or(0.0),
                direction: p.direction.unwrap_or(params.direction),
            },
        })
        .collect()
}

/// The key prefix of vehicle `k` (0-based) in messages: `vehicle` or `vehicles[k + 1]`.
pub fn table_name(case: &Case, k: usize) -> String {
    if case.placed_models.is_empty() {
        "vehicle".into()
    } else {
        format!("vehicles[{}]", k + 1)
    }
}

/// The key path of vehicle `k` for `key_line` (0-based array index).
fn table_path(case: &Case, k: usize) -> String {
    if case.placed_models.is_empty() {
        "vehicle".into()
    } else {
        format!("vehicles[{k}]")
    }
}

/// A located error about `key` of vehicle `k`.
pub fn error(case: &Case, k: usize, key: &str, message: String) -> crate::error::VbiError {
    let line =
        crate::input::diagnostics::key_line(&case.text, &format!("{}.{key}", table_path(case, k)))
            .or_else(|| crate::input::diagnostics::key_line(&case.text, &table_path(case, k)));
    crate::error::VbiError::Input {
        file: case.source.name(),
        line,
        key: format!("{}.{key}", table_name(case, k)),
        message,
    }
}

/// Each half-car's wheelbase must fit on the deck (the seed's contact stages, eq. 21).
pub fn check(case: &Case, vehicles: &[PlacedVehicle], mesh: &Mesh, gravity: f64) -> Result<()> {
    for (k, v) in vehicles.iter().enumerate() {
        let len = v.vehicle.build(gravity).length();
        if matches!(v.vehicle, Vehicle::HalfCar(_)) && len >= mesh.length() {
            return Err(error(case, k, "b1",
                format!(
                    "the half-car's wheelbase b1 + b2 = {len} m is not shorter than the bridge ({} m): the seed's contact stages (eq. 21) assume both axles fit on the deck",
                    mesh.length()
                ),
            ));
        }
    }
    Ok(())
}

/// Warnings for vehicles in the same direction that overlap at entry: the later one's first
/// axle reaches the entry end before the earlier one's last axle has passed it.
pub fn overlaps(case: &Case, vehicles: &[PlacedVehicle], params: &RunParams) -> Vec<String> {
    let mut out = Vec::new();
    for (i, a) in vehicles.iter().enumerate() {
        let len = a.vehicle.build(params.gravity).length();
        // when a's last axle passes the entry end (the speed law of traffic.rs)
        let clear = a.placement.entry_time + exit_time(params, len).unwrap_or(f64::INFINITY);
        for (j, b) in vehicles.iter().enumerate() {
            let (ta, tb) = (a.placement.entry_time, b.placement.entry_time);
            let later = tb > ta || (tb == ta && j > i);
            if j != i && later && b.placement.direction == a.placement.direction && tb < clear {
                out.push(format!(
                    "{} enters at {tb} s, before the last axle of {} ({len} m long, entering at {ta} s) has passed the entry end at {clear:.4} s: the vehicles overlap",
                    table_name(case, j),
                    table_name(case, i)
                ));
            }
        }
    }
    out
}
