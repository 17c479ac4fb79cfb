//! The case file (TOML): serde structs with unknown keys denied, defaults, `validate()`, and the
//! embedded seed case. Turning a case into a model lives in `model.rs`.

use crate::error::{Result, VbiError};
pub use crate::input::diagnostics::{key_line, parse_toml, plain_types, with_suggestion};
use crate::model::support::Support;
use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::Deserialize;
use std::fmt;
use std::path::{Path, PathBuf};

/// The embedded default: the seed paper's §5 bridge.
pub const SEED_CASE: &str = include_str!("seed_case.toml");

/// The largest mesh a case may ask for (a 2 million element crossing needs a few GB).
pub const MAX_ELEMENTS: usize = 2_000_000;

/// The largest case, mesh or road file vbi reads (case files are a few kB).
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// Usable flexural rigidity E·I, N m²: outside it the stiffness entries EI/h³ under- or
/// overflow beside the mass entries, and the solves fail later as numerical errors.
pub const EI_RANGE: (f64, f64) = (1e-12, 1e20);
/// Usable mass per length, kg/m.
pub const MASS_RANGE: (f64, f64) = (1e-12, 1e12);

/// Name used in messages for the embedded case.
pub const SEED_CASE_NAME: &str = "<embedded seed case>";

/// A whole case file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    pub title: Option<String>,
    pub bridge: BridgeSpec,
    /// `[vehicle]`: `model`, optional `preset`, and the model's keys (parsed by `vehicle`)
    pub vehicle: Option<toml::Table>,
    pub road: Option<RoadSpec>,
    pub run: Option<RunSpec>,
    /// The parsed vehicle (not a file key).
    #[serde(skip)]
    pub vehicle_model: Option<crate::model::vehicle::Vehicle>,
    /// `[validation]`: allowed (and read by `validation.rs`) only in a suite file.
    #[serde(default)]
    pub validation: Option<de::IgnoredAny>,
    /// Where the case came from (for messages and relative paths); not a file key.
    #[serde(skip)]
    pub source: CaseSource,
    /// The case text as read (for line numbers in later messages); not a file key.
    #[serde(skip)]
    pub text: String,
}

/// The origin of a case: a file on disk, or the embedded seed case.
#[derive(Debug, Clone, Default, PartialEq)]
pub enum CaseSource {
    #[default]
    Embedded,
    File(PathBuf),
}

impl CaseSource {
    pub fn name(&self) -> String {
        match self {
            CaseSource::Embedded => SEED_CASE_NAME.to_string(),
            CaseSource::File(p) => p.display().to_string(),
        }
    }

    /// Resolve a path named inside the case: relative to the case file's folder if it exists
    /// there, else relative to the working directory.
    pub fn resolve(&self, path: &str) -> PathBuf {
        let p = Path::new(path);
        if let CaseSource::File(f) = self {
            if let Some(dir) = f.parent() {
                let cand = dir.join(p);
                if p.is_relative() && cand.exists() {
                    return cand;
                }
            }
        }
        p.to_path_buf()
    }
}

/// `[bridge]`: either a uniform multi-span bridge from the keys below, or `mesh = "file"`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BridgeSpec {
    /// span lengths, m, left to right
    pub spans: Option<Vec<f64>>,
    /// one per support (spans + 1)
    pub supports: Option<Vec<SupportSpec>>,
    /// Young's modulus, Pa
    #[serde(rename = "E")]
    pub e: Option<f64>,
    /// second moment of area, m⁴
    #[serde(rename = "I")]
    pub i: Option<f64>,
    /// ρ, kg/m
    pub mass_per_length: Option<f64>,
    /// c, N s/m², default 0
    pub damping_per_length: Option<f64>,
    pub elements_per_span: Option<i64>,
    /// an explicit mesh file instead of the keys above
    pub mesh: Option<String>,
    /// optional Rayleigh damping added to c: coefficients, or a ratio fitted to two modes
    pub rayleigh: Option<RayleighSpec>,
}

/// `[road]`: `profile = "smooth" | "iso8608" | "file"`.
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
}

/// `[run]`: speed, time step, Newmark parameters, probes. All optional.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    pub speed_kmh: Option<f64>,
    pub acceleration: Option<f64>,
    pub dt: Option<f64>,
    pub beta: Option<f64>,
    pub gamma: Option<f64>,
    pub after_exit: Option<f64>,
    pub gravity: Option<f64>,
    pub probes: Option<Vec<f64>>,
    /// include v ∂y/∂x in the tyre's road velocity (default true)
    pub convective: Option<bool>,
    /// "left-to-right" (default) or "right-to-left"
    pub direction: Option<crate::model::direction::Direction>,
}

/// `[bridge.rayleigh]`: `alpha` (1/s) and/or `beta` (s), or `ratio` with `modes = [i, j]`.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RayleighSpec {
    pub alpha: Option<f64>,
    pub beta: Option<f64>,
    pub ratio: Option<f64>,
    pub modes: Option<[usize; 2]>,
}

/// A support as written in a case or mesh file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportSpec(pub Support);

impl<'de> Deserialize<'de> for SupportSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = SupportSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                write!(
                    f,
                    "\"pinned\", \"fixed\", \"free\" or {{ vertical = N/m, rotational = N m/rad }}"
                )
            }
            fn visit_str<E: de::Error>(self, v: &str) -> std::result::Result<SupportSpec, E> {
                Support::from_word(v).map(SupportSpec).ok_or_else(|| {
                    E::custom(format!(
                        "unknown support \"{v}\": expected \"pinned\", \"fixed\", \"free\" or {{ vertical = N/m, rotational = N m/rad }}"
                    ))
                })
            }
            fn visit_map<A: MapAccess<'de>>(
                self,
                mut m: A,
            ) -> std::result::Result<SupportSpec, A::Error> {
                let (mut vertical, mut rotational) = (None, None);
                while let Some(k) = m.next_key::<String>()? {
                    match k.as_str() {
                        "vertical" => vertical = Some(m.next_value::<f64>()?),
                        "rotational" => rotational = Some(m.next_value::<f64>()?),
                        other => {
                            return Err(de::Error::custom(format!(
                                "unknown key `{other}` in an elastic support: expected `vertical` (N/m) and `rotational` (N m/rad)"
                            )))
                        }
                    }
                }
                let vertical = vertical.unwrap_or(0.0);
                let rotational = rotational.unwrap_or(0.0);
                for (key, v, unit) in [
                    ("vertical", vertical, "N/m"),
                    ("rotational", rotational, "N m/rad"),
                ] {
                    if !(v.is_finite() && v >= 0.0) {
                        return Err(de::Error::custom(format!(
                            "elastic support `{key}` = {v}: expected a finite stiffness >= 0 {unit}"
                        )));
                    }
                }
                Ok(SupportSpec(Support::Elastic {
                    vertical,
                    rotational,
                }))
            }
        }
        d.deserialize_any(V)
    }
}

impl Case {
    /// The embedded seed case.
    pub fn seed() -> Case {
        Case::parse(SEED_CASE, CaseSource::Embedded).expect("the embedded seed case is valid")
    }

    /// Read and validate a case file.
    pub fn load(path: &Path) -> Result<Case> {
        let text = read_input(path, "case file")?;
        Case::parse(&text, CaseSource::File(path.to_path_buf()))
    }

    /// The files this case reads: itself, its mesh file and its road table (for refusing an
    /// output path that would overwrite one of them).
    pub fn input_files(&self) -> Vec<PathBuf> {
        let mut v = Vec::new();
        if let CaseSource::File(p) = &self.source {
            v.push(p.clone());
        }
        if let Some(m) = &self.bridge.mesh {
            v.push(self.source.resolve(m));
        }
        if let Some(p) = self.road.as_ref().and_then(|r| r.path.as_ref()) {
            v.push(self.source.resolve(p));
        }
        v
    }

    /// The case at `path`, or the embedded seed case when none is given.
    pub fn load_or_seed(path: Option<&Path>) -> Result<Case> {
        match path {
            Some(p) => Case::load(p),
            None => Ok(Case::seed()),
        }
    }

    /// Parse and validate case text.
    pub fn parse(text: &str, source: CaseSource) -> Result<Case> {
        let case = Case::parse_suite_file(text, source)?;
        if case.validation.is_some() {
            return Err(case.error(
                "validation",
                "a [validation] table belongs in a validation-suite file (vbi validate), not in a case file",
            ));
        }
        Ok(case)
    }

    /// Parse and validate the case part of a validation-suite file (its `[validation]` table is
    /// read by `validation.rs`); line numbers refer to `text` as given.
    pub fn parse_suite_file(text: &str, source: CaseSource) -> Result<Case> {
        let name = source.name();
        let mut case: Case = parse_toml(text, &name)?;
        case.source = source;
        case.text = text.to_string();
        case.validate(text)?;
        if let Some(t) = &case.vehicle {
            case.vehicle_model = Some(crate::model::vehicle::Vehicle::from_table(t, &name, text)?);
        }
        case.validate_run(text)?;
        Ok(case)
    }

    /// An input error about `key` (a path such as `run.probes`) with this case's file and the
    /// key's line.
    pub fn error(&self, key: &str, message: impl Into<String>) -> VbiError {
        VbiError::Input {
            file: self.source.name(),
            line: key_line(&self.text, key),
            key: key.to_string(),
            message: message.into(),
        }
    }

    /// Check every value for physical sense; errors name the file, line, key, value and unit.
    pub fn validate(&self, text: &str) -> Result<()> {
        let file = self.source.name();
        let err = |key: &str, msg: String| VbiError::Input {
            file: file.clone(),
            line: key_line(text, key),
            key: key.to_string(),
            message: msg,
        };
        let b = &self.bridge;
        if b.mesh.is_some() {
            for (key, given) in [
                ("bridge.spans", b.spans.is_some()),
                ("bridge.supports", b.supports.is_some()),
                ("bridge.E", b.e.is_some()),
                ("bridge.I", b.i.is_some()),
                ("bridge.mass_per_length", b.mass_per_length.is_some()),
                ("bridge.damping_per_length", b.damping_per_length.is_some()),
                ("bridge.elements_per_span", b.elements_per_span.is_some()),
            ] {
                if given {
                    return Err(err(
                        key,
                        "given together with `bridge.mesh`: the mesh file holds the geometry and sections; remove one".into(),
                    ));
                }
            }
        } else {
            let need = |key: &str, v: Option<f64>, unit: &str| -> Result<f64> {
                let v = v.ok_or_else(|| {
                    err(
                        key,
                        format!(
                            "missing: expected a positive number in {unit} (or give `bridge.mesh`)"
                        ),
                    )
                })?;
                positive(v).ok_or_else(|| {
                    err(
                        key,
                        format!("= {v}: expected a positive finite number in {unit}"),
                    )
                })
            };
            let e = need("bridge.E", b.e, "Pa")?;
            let i = need("bridge.I", b.i, "m^4")?;
            let m = need("bridge.mass_per_length", b.mass_per_length, "kg/m")?;
            if let Some(msg) = ei_out_of_range(e * i) {
                // name the factor farther (in decades) from a typical steel or concrete deck
                let key = if (e / 2e11).log10().abs() >= (i / 0.1).log10().abs() {
                    "bridge.E"
                } else {
                    "bridge.I"
                };
                return Err(err(key, format!("E = {e:e} Pa, I = {i:e} m^4: {msg}")));
            }
            if let Some(msg) = mass_out_of_range(m) {
                return Err(err("bridge.mass_per_length", msg));
            }
            if let Some(c) = b.damping_per_length {
                if !(c.is_finite() && c >= 0.0) {
                    return Err(err(
                        "bridge.damping_per_length",
                        format!("= {c}: expected a finite number >= 0 in N s/m^2"),
                    ));
                }
            }
            let spans = b.spans.as_ref().ok_or_else(|| {
                err(
                    "bridge.spans",
                    "missing: expected a list of span lengths in m, e.g. [100.0]".into(),
                )
            })?;
            if spans.is_empty() {
                return Err(err(
                    "bridge.spans",
                    "is empty: expected at least one span length in m".into(),
                ));
            }
            for (k, &l) in spans.iter().enumerate() {
                if positive(l).is_none() {
                    return Err(err(
                        "bridge.spans",
                        format!("span {} = {l}: expected a positive length in m", k + 1),
                    ));
                }
            }
            let supports = b.supports.as_ref().ok_or_else(|| {
                err(
                    "bridge.supports",
                    format!("missing: expected {} supports (spans + 1)", spans.len() + 1),
                )
            })?;
            if supports.len() != spans.len() + 1 {
                return Err(err(
                    "bridge.supports",
                    format!(
                        "has {} entries for {} span(s): expected spans + 1 = {}",
                        supports.len(),
                        spans.len(),
                        spans.len() + 1
                    ),
                ));
            }
            match b.elements_per_span {
                None => {
                    return Err(err(
                        "bridge.elements_per_span",
                        "missing: expected a whole number >= 1".into(),
                    ))
                }
                Some(n) if !(1..=1_000_000).contains(&n) => {
                    return Err(err(
                        "bridge.elements_per_span",
                        format!("= {n}: expected a whole number from 1 to 1000000"),
                    ))
                }
                Some(n) if n as u128 * spans.len() as u128 > MAX_ELEMENTS as u128 => {
                    return Err(err(
                        "bridge.elements_per_span",
                        format!(
                            "= {n} on {} spans: more than {MAX_ELEMENTS} elements in all",
                            spans.len()
                        ),
                    ))
                }
                _ => {}
            }
        }
        if let Some(r) = &b.rayleigh {
            let err = |key: &str, msg: String| VbiError::Input {
                file: file.clone(),
                line: key_line(text, key),
                key: key.to_string(),
                message: msg,
            };
            let coeffs = r.alpha.is_some() || r.beta.is_some();
            if coeffs && (r.ratio.is_some() || r.modes.is_some()) {
                return Err(err(
                    "bridge.rayleigh",
                    "give either `alpha`/`beta` or `ratio` (with `modes`), not both".into(),
                ));
            }
            if !coeffs && r.ratio.is_none() {
                return Err(err(
                    "bridge.rayleigh",
                    "expected `alpha` (1/s) and/or `beta` (s), or `ratio` with `modes = [i, j]`"
                        .into(),
                ));
            }
            for (key, v, unit) in [
                ("bridge.rayleigh.alpha", r.alpha, "1/s"),
                ("bridge.rayleigh.beta", r.beta, "s"),
                ("bridge.rayleigh.ratio", r.ratio, "(fraction of critical)"),
            ] {
                if let Some(v) = v {
                    if !(v.is_finite() && v >= 0.0) {
                        return Err(err(
                            key,
                            format!("= {v}: expected a finite number >= 0 {unit}"),
                        ));
                    }
                }
            }
            if let Some([i, j]) = r.modes {
                if i == 0 || j == 0 || i == j {
                    return Err(err(
                        "bridge.rayleigh.modes",
                        format!("= [{i}, {j}]: expected two different mode numbers >= 1"),
                    ));
                }
            }
        }
        Ok(())
    }
}

impl Case {
    /// Checks of `[road]` and `[run]` that need no model.
    fn validate_run(&self, text: &str) -> Result<()> {
        let file = self.source.name();
        let err = |section: &str, key: &str, msg: String| VbiError::Input {
            file: file.clone(),
            line: key_line(text, &format!("{section}.{key}")),
            key: format!("{section}.{key}"),
            message: msg,
        };
        if let Some(r) = &self.road {
            match r.profile.as_str() {
                "smooth" => {}
                "iso8608" => {
                    let c = r.class.as_deref().unwrap_or("");
                    if c.len() != 1
                        || crate::model::road::iso8608_gd0(c.chars().next().unwrap_or(' '))
                            .is_none()
                    {
                        return Err(err(
                            "road",
                            "class",
                            format!("= \"{c}\": expected an ISO 8608 class \"A\" to \"H\""),
                        ));
                    }
                }
                "file" => {
                    if r.path.is_none() {
                        return Err(err("road", "path", "missing: profile = \"file\" needs path = \"road.csv\" (columns x_m,r_m)".into()));
                    }
                }
                other => {
                    return Err(err(
                        "road",
                        "profile",
                        format!("= \"{other}\": expected \"smooth\", \"iso8608\" or \"file\""),
                    ))
                }
            }
        }
        let run = self.run.clone().unwrap_or_default();
        let pos = |key: &str, v: Option<f64>, unit: &str| -> Result<()> {
            match v {
                Some(x) if !(x.is_finite() && x > 0.0) => Err(err(
                    "run",
                    key,
                    format!("= {x}: expected a finite number > 0 in {unit}"),
                )),
                _ => Ok(()),
            }
        };
        pos("speed_kmh", run.speed_kmh, "km/h")?;
        pos("dt", run.dt, "s")?;
        pos("beta", run.beta, "(Newmark beta)")?;
        pos("gamma", run.gamma, "(Newmark gamma)")?;
        for (key, v, unit) in [
            ("after_exit", run.after_exit, "s"),
            ("gravity", run.gravity, "m/s^2"),
        ] {
            if let Some(x) = v {
                if !(x.is_finite() && x >= 0.0) {
                    return Err(err(
                        "run",
                        key,
                        format!("= {x}: expected a finite number >= 0 in {unit}"),
                    ));
                }
            }
        }
        if let Some(a) = run.acceleration {
            if !a.is_finite() {
                return Err(err(
                    "run",
                    "acceleration",
                    format!("= {a}: expected a finite number in m/s^2"),
                ));
            }
        }
        if let Some(p) = &run.probes {
            if let Some(x) = p.iter().find(|x| !x.is_finite()) {
                return Err(err(
                    "run",
                    "probes",
                    format!("contains {x}: expected positions in m"),
                ));
            }
        }
        Ok(())
    }
}

/// Why a flexural rigidity E·I (N m²) is unusable, if it is.
pub fn ei_out_of_range(ei: f64) -> Option<String> {
    let (lo, hi) = EI_RANGE;
    (!(lo..=hi).contains(&ei)).then(|| {
        format!("flexural rigidity E·I = {ei:e} N m^2 is outside the usable range {lo:e} to {hi:e} N m^2")
    })
}

/// Why a mass per length (kg/m) is unusable, if it is.
pub fn mass_out_of_range(m: f64) -> Option<String> {
    let (lo, hi) = MASS_RANGE;
    (!(lo..=hi).contains(&m))
        .then(|| format!("= {m:e}: outside the usable range {lo:e} to {hi:e} kg/m"))
}

/// Read an input file of at most [`MAX_INPUT_BYTES`] (read through `take`, so a device such as
/// /dev/zero or an endless pipe is refused, not read without end); `what` names it in messages.
pub fn read_input(path: &Path, what: &str) -> Result<String> {
    use std::io::Read;
    let name = path.display().to_string();
    let too_big = || {
        VbiError::input(
            &name,
            "",
            format!(
                "{what} larger than {} MiB: refusing to read it (is it the right file?)",
                MAX_INPUT_BYTES >> 20
            ),
        )
    };
    let f = std::fs::File::open(path).map_err(|e| VbiError::io(path, e))?;
    if f.metadata()
        .is_ok_and(|m| m.is_file() && m.len() > MAX_INPUT_BYTES)
    {
        return Err(too_big());
    }
    let mut bytes = Vec::new();
    f.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| VbiError::io(path, e))?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(too_big());
    }
    String::from_utf8(bytes)
        .map_err(|e| VbiError::input(&name, "", format!("{what} is not UTF-8 text: {e}")))
}

fn positive(v: f64) -> Option<f64> {
    (v.is_finite() && v > 0.0).then_some(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Case> {
        Case::parse(text, CaseSource::File("case.toml".into()))
    }

    const GOOD: &str = "[bridge]\nspans = [10.0]\nsupports = [\"pinned\", { vertical = 1e9, rotational = 0.0 }]\nE = 1e9\nI = 1.0\nmass_per_length = 10.0\nelements_per_span = 4\n";

    #[test]
    fn seed_case_parses() {
        let c = Case::seed();
        assert_eq!(c.bridge.spans, Some(vec![100.0]));
        assert_eq!(c.bridge.e, Some(207e9));
        assert_eq!(c.bridge.damping_per_length, Some(1750.0));
    }

    #[test]
    fn elastic_support_parses() {
        let c = parse(GOOD).unwrap();
        let s = c.bridge.supports.unwrap();
        assert_eq!(
            s[1].0,
            Support::Elastic {
                vertical: 1e9,
                rotational: 0.0
            }
        );
    }

    #[test]
    fn bad_inputs_name_the_key() {
        let cases = [
            (GOOD.replace("E = 1e9", "E = -1e9"), "bridge.E", Some(4)),
            // a missing key points at its table's header
            (GOOD.replace("E = 1e9\n", ""), "bridge.E", Some(1)),
            (
                GOOD.replace("elements_per_span = 4", "elements_per_span = 0"),
                "bridge.elements_per_span",
                Some(7),
            ),
            (GOOD.replace("\"pinned\", ", ""), "bridge.supports", Some(3)),
        ];
        for (text, key, line) in cases {
            match parse(&text) {
                Err(VbiError::Input {
                    key: k, line: l, ..
                }) => {
                    assert_eq!(k, key);
                    assert_eq!(l, line, "{key}");
                }
                other => panic!("{key}: expected an input error, got {other:?}"),
            }
        }
        let e = parse(&GOOD.replace("I = 1.0", "I = 1.0\nEe = 3.0")).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("Ee") && msg.contains("case.toml:6"), "{msg}");
        let huge = GOOD
            .replace("spans = [10.0]", "spans = [10.0, 10.0, 10.0]")
            .replace("\"pinned\", {", "\"pinned\", \"pinned\", \"pinned\", {")
            .replace("elements_per_span = 4", "elements_per_span = 1000000");
        let e = parse(&huge).unwrap_err();
        assert!(e.to_string().contains("elements in all"), "{e}");
        let e = parse(&GOOD.replace("mass_per_length", "mass_per_lenght")).unwrap_err();
        assert!(
            e.to_string().contains("did you mean `mass_per_length`?"),
            "{e}"
        );
        let e = parse(&GOOD.replace("\"pinned\"", "\"hinged\"")).unwrap_err();
        assert!(e.to_string().contains("hinged"), "{e}");
    }
}
