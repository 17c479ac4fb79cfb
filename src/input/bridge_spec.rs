//! `[bridge]`: a uniform multi-span bridge from its keys or a mesh file (not both), and its
//! Rayleigh damping `[bridge.rayleigh]`: the keys (serde) and their checks that need no model
//! (the damping-ratio keys are checked by `damping_spec.rs`).
//! Errors name the key, the value and the unit expected; the beam-theory keys are read by
//! `beam_spec.rs`, the supports by `support_spec.rs`, a mesh file by `mesh_file.rs`.

use crate::error::{Result, VbiError};
use crate::input::support_spec::SupportSpec;
use crate::number_text::num;
use serde::de;
use serde::Deserialize;

/// An input error about `key`, located in the case.
type At<'a> = &'a dyn Fn(&str, String) -> VbiError;

/// The largest mesh a case may ask for (a 2 million element crossing needs a few GB).
pub const MAX_ELEMENTS: usize = 2_000_000;

/// Usable flexural rigidity E·I, N m²: outside it the stiffness entries EI/h³ under- or
/// overflow beside the mass entries, and the solves fail later as numerical errors.
pub const EI_RANGE: (f64, f64) = (1e-12, 1e20);
/// Usable mass per length, kg/m.
pub const MASS_RANGE: (f64, f64) = (1e-12, 1e12);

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
    /// "euler-bernoulli" (default) or "timoshenko" (`beam_spec.rs`)
    pub beam: Option<String>,
    /// shear modulus, Pa (Timoshenko)
    #[serde(rename = "G")]
    pub g: Option<f64>,
    /// section area, m² (Timoshenko: ρI = mass_per_length · I / area)
    pub area: Option<f64>,
    /// shear coefficient κ ∈ (0, 1.5] (Timoshenko)
    pub shear_coefficient: Option<f64>,
    /// ζ, fraction of critical, or "en1991-2" (Table 6.6 with `kind`; `damping_spec.rs`)
    pub damping_ratio: Option<toml::Value>,
    /// EN 1991-2 Table 6.6's bridge type ("steel", "prestressed-concrete", …)
    pub kind: Option<String>,
    /// "en1991-2": add Δζ of EN 1991-2 eq. (6.13)
    pub additional_damping: Option<toml::Value>,
    /// the second frequency of direct FE's Rayleigh fit to the ratio, Hz
    pub damping_fit_hz: Option<f64>,
    /// `[[bridge.damage]]`: stretches with a fraction of the stiffness (`damage_spec.rs`)
    pub damage: Option<Vec<crate::input::damage_spec::DamageSpec>>,
}

impl BridgeSpec {
    /// Check every key for physical sense (a uniform bridge's keys, or a mesh file without
    /// them; the Rayleigh damping); `err` locates an error at its key.
    pub fn check(&self, err: At) -> Result<()> {
        if self.mesh.is_some() {
            mesh_excludes_keys(self, err)?;
        } else {
            uniform_bridge(self, err)?;
        }
        if let Some(r) = &self.rayleigh {
            rayleigh(r, err)?;
        }
        self.damping_keys().check(err)?;
        Ok(())
    }

    /// The damping-ratio keys as written.
    pub fn damping_keys(&self) -> crate::input::damping_spec::DampingKeys<'_> {
        crate::input::damping_spec::DampingKeys {
            damping_ratio: self.damping_ratio.as_ref(),
            kind: self.kind.as_deref(),
            additional_damping: self.additional_damping.as_ref(),
            damping_fit_hz: self.damping_fit_hz,
            rayleigh: self.rayleigh.is_some(),
            damping_per_length: self.damping_per_length,
        }
    }

    /// The beam-theory keys as written.
    pub fn beam_keys(&self) -> crate::input::beam_spec::BeamKeys<'_> {
        crate::input::beam_spec::BeamKeys {
            beam: self.beam.as_deref(),
            g: self.g,
            area: self.area,
            shear_coefficient: self.shear_coefficient,
        }
    }
}

/// `[bridge.rayleigh]`: `alpha` (1/s) and/or `beta` (s), or `ratio` with `modes = [i, j]`.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RayleighSpec {
    pub alpha: Option<f64>,
    pub beta: Option<f64>,
    pub ratio: Option<f64>,
    #[serde(default, deserialize_with = "two_modes")]
    pub modes: Option<[usize; 2]>,
}

/// `modes = [i, j]`: exactly two mode numbers (a fixed-size array would drop a third).
fn two_modes<'de, D: de::Deserializer<'de>>(
    d: D,
) -> std::result::Result<Option<[usize; 2]>, D::Error> {
    let v: Vec<usize> = Deserialize::deserialize(d)?;
    match v[..] {
        [i, j] => Ok(Some([i, j])),
        _ => Err(de::Error::custom(format!(
            "= {v:?}: {} entries, expected two mode numbers [i, j] (the modes the ratio is fitted to)",
            v.len()
        ))),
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
