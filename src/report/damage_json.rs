//! The damage zones a run's bridge had (`[[bridge.damage]]`), as its `summary.json` echoes
//! them: `"damage": [{ "from_m", "to_m", "stiffness_factor" }, …]`, only when there are any.

use crate::model::damage::DamageZone;
use std::path::PathBuf;

/// The zones as JSON.
pub fn damage_json(zones: &[DamageZone]) -> serde_json::Value {
    zones
        .iter()
        .map(|z| {
            serde_json::json!({
                "from_m": z.from,
                "to_m": z.to,
                "stiffness_factor": z.stiffness_factor,
            })
        })
        .collect()
}

/// Add the zones to the `summary.json` among `files` (a run's, `run_files`); nothing without
/// zones, so an intact bridge's summary is unchanged.
pub fn echo_damage(files: &mut [(PathBuf, Vec<u8>)], zones: &[DamageZone]) {
    if zones.is_empty() {
        return;
    }
    for (path, bytes) in files.iter_mut() {
        if path.file_name().is_some_and(|n| n == "summary.json") {
            if let Ok(mut v) = serde_json::from_slice::<serde_json::Value>(bytes) {
                v["damage"] = damage_json(zones);
                *bytes = serde_json::to_vec_pretty(&v).expect("serialising a JSON value");
            }
        }
    }
}
