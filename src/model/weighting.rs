//! The names of ISO 2631-1's principal frequency weightings (Wk, Wd, We), as the vehicles'
//! comfort points name them; the filters themselves are in `results/weighting.rs`.

use crate::error::{Result, VbiError};
use serde::Serialize;
use std::fmt;
use std::str::FromStr;

/// One of ISO 2631-1's principal frequency weightings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Weighting {
    /// vertical (z) acceleration, seated, standing or recumbent (Table 3)
    #[default]
    Wk,
    /// horizontal (x, y) acceleration (Table 3)
    Wd,
    /// rotational acceleration, e.g. the body's pitch, rad/s² (Table 4)
    We,
}

impl Weighting {
    pub const ALL: [Weighting; 3] = [Weighting::Wk, Weighting::Wd, Weighting::We];

    /// Lower-case name as on the command line: "wk", "wd", "we".
    pub fn name(self) -> &'static str {
        match self {
            Weighting::Wk => "wk",
            Weighting::Wd => "wd",
            Weighting::We => "we",
        }
    }
}

impl fmt::Display for Weighting {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            Weighting::Wk => "Wk",
            Weighting::Wd => "Wd",
            Weighting::We => "We",
        };
        write!(f, "{s}")
    }
}

impl FromStr for Weighting {
    type Err = VbiError;
    fn from_str(s: &str) -> Result<Self> {
        match s.to_ascii_lowercase().as_str() {
            "wk" => Ok(Weighting::Wk),
            "wd" => Ok(Weighting::Wd),
            "we" => Ok(Weighting::We),
            _ => Err(VbiError::usage(format!(
                "weighting `{s}`: expected wk (vertical), wd (horizontal) or we (rotational)"
            ))),
        }
    }
}
