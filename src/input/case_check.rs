//! The checks of a parsed case that need no model: the bridge keys (a uniform bridge or a mesh
//! file, not both), Rayleigh damping, the road and the run. Errors name the file, the key's
//! line, the value and the unit expected.

use crate::error::{Result, VbiError};
use crate::input::case::{
    BridgeSpec, Case, RayleighSpec, RoadSpec, EI_RANGE, MASS_RANGE, MAX_ELEMENTS,
};
use crate::input::diagnostics::key_line;
use crate::number_text::num;

/// An input error about `key`, located in the case.
type At<'a> = &'a dyn Fn(&str, String) -> VbiError;

impl Case {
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
            mesh_excludes_keys(b, &err)?;
        } else {
            uniform_bridge(b, &err)?;
        }
        if let Some(r) = &b.rayleigh {
            rayleigh(r, &err)?;
        }
        Ok(())
    }
}

/// `bridge.mesh` holds the geometry and sections: no uniform-bridge key may come with it.
fn mesh_excludes_keys(b: &BridgeSpec, err: At) -> Result<()> {
    for (key, given) in [
        ("bridge.spans", b.spans.is_some()),
        ("bridge.supports", b.supports.is_some()),
        ("bridge.E", b.e.is_some()),
        ("bridge.I", b.i.is_some()),
        ("bridge.mass_per_length", b.mass_per_length.is_some()),
        ("bridge.damping_per_length", b.damping_per_length.is_some()),
        ("bridge.elements_per_span", b.elements_per_span.is_some()),
        ("bridge.beam", b.beam.is_some()),
        ("bridge.G", b.g.is_some()),
        ("bridge.area", b.area.is_some()),
        ("bridge.shear_coefficient", b.shear_coefficient.is_some()),
    ] {
        if given {
            return Err(err(
                key,
                "given together with `bridge.mesh`: the mesh file holds the geometry and sections; remove one".into(),
            ));
        }
    }
    Ok(())
}

/// The keys of a uniform multi-span bridge: all present, positive and in the usable range.
fn uniform_bridge(b: &BridgeSpec, err: At) -> Result<()> {
    let need = |key: &str, v: Option<f64>, unit: &str| -> Result<f64> {
        let v = v.ok_or_else(|| {
            err(
                key,
                format!("missing: expected a positive number in {unit} (or give `bridge.mesh`)"),
            )
        })?;
        positive(v).ok_or_else(|| {
            err(
                key,
                format!("= {}: expected a positive finite number in {unit}", num(v)),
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
    b.beam_keys().beam(i, "bridge", err)?;
    if let Some(c) = b.damping_per_length {
        if !(c.is_finite() && c >= 0.0) {
            return Err(err(
                "bridge.damping_per_length",
                format!("= {}: expected a finite number >= 0 in N s/m^2", num(c)),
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
                format!(
                    "span {} = {}: expected a positive length in m",
                    k + 1,
                    num(l)
                ),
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
    Ok(())
}

/// `[bridge.rayleigh]`: coefficients or a ratio with two modes, not both.
fn rayleigh(r: &RayleighSpec, err: At) -> Result<()> {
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
            "expected `alpha` (1/s) and/or `beta` (s), or `ratio` with `modes = [i, j]`".into(),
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
                    format!("= {}: expected a finite number >= 0 {unit}", num(v)),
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
    Ok(())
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
fn unused_road_keys(r: &RoadSpec, err: &dyn Fn(&str, &str, String) -> VbiError) -> Result<()> {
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
            return Err(err(
                "road",
                key,
                format!(
                    "is not used by profile = \"{}\" (it reads {reads}): remove `{key}`, or choose profile = \"{owner}\"",
                    r.profile
                ),
            ));
        }
    }
    Ok(())
}

impl Case {
    /// Checks of `[road]` and `[run]` that need no model.
    pub(crate) fn validate_run(&self, text: &str) -> Result<()> {
        let file = self.source.name();
        let err = |section: &str, key: &str, msg: String| VbiError::Input {
            file: file.clone(),
            line: key_line(text, &format!("{section}.{key}")),
            key: format!("{section}.{key}"),
            message: msg,
        };
        if let Some(r) = &self.road {
            if let Some(a) = r.approach_m {
                if !(a.is_finite() && a >= 0.0) {
                    return Err(err(
                        "road",
                        "approach_m",
                        format!("= {}: expected a finite length >= 0 in m", num(a)),
                    ));
                }
            }
            unused_road_keys(r, &err)?;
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
                    if let Some(seed) = r.seed.filter(|&s| s > MAX_SEED) {
                        return Err(err(
                            "road",
                            "seed",
                            format!("= {seed}: expected a whole number from 0 to {MAX_SEED} (2^53 - 1: a study's [vary] values pass through doubles, exact for whole numbers only up to there)"),
                        ));
                    }
                }
                "file" => {
                    if r.path.is_none() {
                        return Err(err("road", "path", "missing: profile = \"file\" needs path = \"road.csv\" (columns x_m,r_m)".into()));
                    }
                }
                "table" => {
                    if r.x_m.is_none() || r.r_m.is_none() {
                        let key = if r.x_m.is_none() { "x_m" } else { "r_m" };
                        return Err(err("road", key, "missing: profile = \"table\" needs x_m = [...] (m) and r_m = [...] (m)".into()));
                    }
                }
                other => {
                    return Err(err(
                        "road",
                        "profile",
                        format!(
                        "= \"{other}\": expected \"smooth\", \"iso8608\", \"file\" or \"table\""
                    ),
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
                    format!("= {}: expected a finite number > 0 in {unit}", num(x)),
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
                        format!("= {}: expected a finite number >= 0 in {unit}", num(x)),
                    ));
                }
            }
        }
        if let Some(a) = run.acceleration {
            if !a.is_finite() {
                return Err(err(
                    "run",
                    "acceleration",
                    format!("= {}: expected a finite number in m/s^2", num(a)),
                ));
            }
        }
        if let Some(p) = &run.probes {
            if let Some(x) = p.iter().find(|x| !x.is_finite()) {
                return Err(err(
                    "run",
                    "probes",
                    format!("contains {}: expected positions in m", num(*x)),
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

fn positive(v: f64) -> Option<f64> {
    (v.is_finite() && v > 0.0).then_some(v)
}
