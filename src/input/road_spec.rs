//! `[road]`: the profile (smooth, ISO 8608, a file, a table) and the approach, the keys (serde)
//! and their checks that need no model; a key the profile does not read is refused. The road
//! table and file are read by `road_table.rs`.

use crate::error::{Result, VbiError};
use crate::number_text::num;
use serde::Deserialize;

/// An input error about `key`, located in the case.
type At<'a> = &'a dyn Fn(&str, String) -> VbiError;

/// `[road]`: `profile = "smooth" | "iso8608" | "file" | "table"`.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RoadSpec {
    pub profile: String,
    /// ISO 8608 class "A".."H"
    pub class: Option<String>,
    /// seed of the random phases
    pub seed: Option<u64>,
    /// CSV of x_m,r_m
    pub path: Option<String>,
    /// `profile = "table"`: the points (x from the deck's left end, m) and heights (m) inline
    pub x_m: Option<Vec<f64>>,
    pub r_m: Option<Vec<f64>>,
    /// m of rigid ground ridden on the same profile before and after the deck (default 0)
    pub approach_m: Option<f64>,
}

/// The largest `road.seed`: every whole number up to 2⁵³ − 1 is exact as a double, and a
/// study's `[vary]` values pass through doubles, so two seeds above it could run as one.
pub const MAX_SEED: u64 = (1 << 53) - 1;

/// The `[road]` keys each profile reads (`approach_m` is read by all): any other is refused.
const PROFILE_KEYS: [(&str, &[&str]); 4] = [
    ("smooth", &[]),
    ("iso8608", &["class", "seed"]),
    ("file", &["path"]),
    ("table", &["x_m", "r_m"]),
];

/// A `[road]` key the chosen profile does not read is an error, not silently ignored.
fn unused_road_keys(r: &RoadSpec, err: At) -> Result<()> {
    let Some((_, used)) = PROFILE_KEYS.iter().find(|(p, _)| *p == r.profile) else {
        return Ok(());
    };
    for (key, given) in [
        ("class", r.class.is_some()),
        ("seed", r.seed.is_some()),
        ("path", r.path.is_some()),
        ("x_m", r.x_m.is_some()),
        ("r_m", r.r_m.is_some()),
    ] {
        if given && !used.contains(&key) {
            let owner = PROFILE_KEYS
                .iter()
                .find(|(_, k)| k.contains(&key))
                .map_or("", |(p, _)| p);
            let reads = if used.is_empty() {
                "only approach_m".to_string()
            } else {
                format!("{} and approach_m", used.join(", "))
            };
            return Err(err(&format!("road.{key}"),
                format!(
                    "is not used by profile = \"{}\" (it reads {reads}): remove `{key}`, or choose profile = \"{owner}\"",
                    r.profile
                ),
            ));
        }
    }
    Ok(())
}

impl RoadSpec {
    /// Check the keys of the chosen profile; `err` locates an error at its key.
    pub fn check(&self, err: At) -> Result<()> {
        if let Some(a) = self.approach_m {
            if !(a.is_finite() && a >= 0.0) {
                return Err(err(
                    "road.approach_m",
                    format!("= {}: expected a finite length >= 0 in m", num(a)),
                ));
            }
        }
        unused_road_keys(self, err)?;
        match self.profile.as_str() {
            "smooth" => {}
            "iso8608" => {
                let c = self.class.as_deref().unwrap_or("");
                if c.len() != 1
                    || crate::model::road::iso8608_gd0(c.chars().next().unwrap_or(' ')).is_none()
                {
                    return Err(err(
                        "road.class",
                        format!("= \"{c}\": expected an ISO 8608 class \"A\" to \"H\""),
                    ));
                }
                if let Some(seed) = self.seed.filter(|&s| s > MAX_SEED) {
                    return Err(err("road.seed",
                        format!("= {seed}: expected a whole number from 0 to {MAX_SEED} (2^53 - 1: a study's [vary] values pass through doubles, exact for whole numbers only up to there)"),
                    ));
                }
            }
            "file" => {
                if self.path.is_none() {
                    return Err(err(
                        "road.path",
                        "missing: profile = \"file\" needs path = \"road.csv\" (columns x_m,r_m)"
                            .into(),
                    ));
                }
            }
            "table" => {
                if self.x_m.is_none() || self.r_m.is_none() {
                    let key = if self.x_m.is_none() { "x_m" } else { "r_m" };
                    return Err(err(
                        &format!("road.{key}"),
                        "missing: profile = \"table\" needs x_m = [...] (m) and r_m = [...] (m)"
                            .into(),
                    ));
                }
            }
            other => {
                return Err(err(
                    "road.profile",
                    format!(
                        "= \"{other}\": expected \"smooth\", \"iso8608\", \"file\" or \"table\""
                    ),
                ))
            }
        }
        Ok(())
    }
}
