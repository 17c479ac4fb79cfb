//! Explicit mesh files (`meshes/*.toml`): node positions, named sections assigned to x-ranges,
//! supports at nodes. The format is documented in `meshes/README.md`.

use crate::error::{Result, VbiError};
use crate::input::bridge_spec::{ei_out_of_range, mass_out_of_range, MAX_ELEMENTS};
use crate::input::diagnostics::{key_line, parse_toml};
use crate::input::read::read_input;
use crate::input::support_spec::SupportSpec;
use crate::model::mesh::{Mesh, Section};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MeshFile {
    #[allow(dead_code)]
    title: Option<String>,
    /// node positions, m, strictly increasing
    nodes: Vec<f64>,
    sections: BTreeMap<String, SectionSpec>,
    segments: Vec<Segment>,
    supports: Vec<SupportAt>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SectionSpec {
    #[serde(rename = "E")]
    e: f64,
    #[serde(rename = "I")]
    i: f64,
    mass_per_length: f64,
    #[serde(default)]
    damping_per_length: f64,
    /// "euler-bernoulli" (default) or "timoshenko", with `G`, `area`, `shear_coefficient`
    beam: Option<String>,
    #[serde(rename = "G")]
    g: Option<f64>,
    area: Option<f64>,
    shear_coefficient: Option<f64>,
}

/// Elements whose midpoints lie in [from, to] (m) get `section`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Segment {
    from: f64,
    to: f64,
    section: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SupportAt {
    /// position, m; must be a node
    x: f64,
    condition: SupportSpec,
}

/// Read a mesh file.
pub fn load(path: &Path) -> Result<Mesh> {
    let text = read_input(path, "mesh file")?;
    parse(&text, &path.display().to_string())
}

/// Parse mesh-file text; `file` names it in messages.
pub fn parse(text: &str, file: &str) -> Result<Mesh> {
    let f: MeshFile = parse_toml(text, file)?;
    let err = |key: &str, msg: String| VbiError::Input {
        file: file.to_string(),
        line: key_line(text, key),
        key: key.to_string(),
        message: msg,
    };
    check_nodes(&f.nodes, &err)?;
    let named = named_sections(&f.sections, &err)?;
    let sections = assign_sections(&f.nodes, &f.segments, &named, &err)?;
    let supports = supports_at_nodes(&f.nodes, &f.supports, &err)?;
    Ok(Mesh {
        nodes: f.nodes,
        sections,
        supports,
    })
}

/// An input error about `key`, located in the mesh file.
type At<'a> = &'a dyn Fn(&str, String) -> VbiError;

/// At least two nodes, finite and strictly increasing, and not too many elements.
fn check_nodes(nodes: &[f64], err: At) -> Result<()> {
    if nodes.len() < 2 {
        return Err(err(
            "nodes",
            "expected at least two node positions in m".into(),
        ));
    }
    for (k, w) in nodes.windows(2).enumerate() {
        if !(w[0].is_finite() && w[1].is_finite() && w[1] > w[0]) {
            return Err(err(
                &format!("nodes[{}]", k + 1),
                format!(
                    "nodes {k} and {} at {} m and {} m: positions must be finite and strictly increasing (no zero-length or overlapping elements)",
                    k + 1,
                    w[0],
                    w[1]
                ),
            ));
        }
    }
    if nodes.len() - 1 > MAX_ELEMENTS {
        return Err(err(
            "nodes",
            format!(
                "{} elements: more than {} in all",
                nodes.len() - 1,
                MAX_ELEMENTS
            ),
        ));
    }
    Ok(())
}

/// The `[sections]` table, each checked for physical sense.
fn named_sections(
    defined: &BTreeMap<String, SectionSpec>,
    err: At,
) -> Result<BTreeMap<String, Section>> {
    let mut sections = BTreeMap::new();
    for (name, s) in defined {
        let key = format!("sections.{name}");
        for (k, v, unit) in [
            ("E", s.e, "Pa"),
            ("I", s.i, "m^4"),
            ("mass_per_length", s.mass_per_length, "kg/m"),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(err(
                    &format!("{key}.{k}"),
                    format!(
                        "= {}: expected a positive finite number in {unit}",
                        crate::number_text::num(v)
                    ),
                ));
            }
        }
        if let Some(msg) = ei_out_of_range(s.e * s.i) {
            let k = if (s.e / 2e11).log10().abs() >= (s.i / 0.1).log10().abs() {
                "E"
            } else {
                "I"
            };
            return Err(err(
                &format!("{key}.{k}"),
                format!("E = {:e} Pa, I = {:e} m^4: {msg}", s.e, s.i),
            ));
        }
        if let Some(msg) = mass_out_of_range(s.mass_per_length) {
            return Err(err(&format!("{key}.mass_per_length"), msg));
        }
        if !(s.damping_per_length.is_finite() && s.damping_per_length >= 0.0) {
            return Err(err(
                &format!("{key}.damping_per_length"),
                format!(
                    "= {}: expected a finite number >= 0 in N s/m^2",
                    crate::number_text::num(s.damping_per_length)
                ),
            ));
        }
        let beam = crate::input::beam_spec::BeamKeys {
            beam: s.beam.as_deref(),
            g: s.g,
            area: s.area,
            shear_coefficient: s.shear_coefficient,
        }
        .beam(s.i, &key, err)?;
        sections.insert(
            name.clone(),
            Section {
                ei: s.e * s.i,
                mass: s.mass_per_length,
                damping: s.damping_per_length,
                beam,
            },
        );
    }
    Ok(sections)
}

/// Each element's section: that of the one segment covering its midpoint.
fn assign_sections(
    nodes: &[f64],
    segments: &[Segment],
    sections: &BTreeMap<String, Section>,
    err: At,
) -> Result<Vec<Section>> {
    let n_el = nodes.len() - 1;
    let mut assigned: Vec<Option<Section>> = vec![None; n_el];
    for (k, seg) in segments.iter().enumerate() {
        let sec = *sections.get(&seg.section).ok_or_else(|| {
            err(
                "segments",
                format!(
                    "segment {} names section \"{}\", which is not defined under [sections]",
                    k + 1,
                    seg.section
                ),
            )
        })?;
        for (e, slot) in assigned.iter_mut().enumerate() {
            let mid = 0.5 * (nodes[e] + nodes[e + 1]);
            if mid >= seg.from && mid <= seg.to {
                if slot.is_some() {
                    return Err(err(
                        "segments",
                        format!(
                            "element {e} (midpoint {mid} m) is covered by more than one segment"
                        ),
                    ));
                }
                *slot = Some(sec);
            }
        }
    }
    assigned
        .iter()
        .enumerate()
        .map(|(e, s)| {
            s.ok_or_else(|| {
                err(
                    "segments",
                    format!(
                        "element {e} ({} m to {} m) is covered by no segment",
                        nodes[e],
                        nodes[e + 1]
                    ),
                )
            })
        })
        .collect()
}

/// The supports, each at a node, at most one per node, sorted by node.
fn supports_at_nodes(
    nodes: &[f64],
    at: &[SupportAt],
    err: At,
) -> Result<Vec<(usize, crate::model::support::Support)>> {
    let length = nodes[nodes.len() - 1] - nodes[0];
    let mut supports = Vec::new();
    for s in at {
        let node = nodes
            .iter()
            .position(|&x| (x - s.x).abs() <= 1e-9 * length)
            .ok_or_else(|| {
                err(
                    "supports",
                    format!(
                        "support at x = {} m is not at a node: add a node there",
                        s.x
                    ),
                )
            })?;
        if supports.iter().any(|&(n, _)| n == node) {
            return Err(err("supports", format!("two supports at x = {} m", s.x)));
        }
        supports.push((node, s.condition.0));
    }
    supports.sort_by_key(|&(n, _)| n);
    if supports.is_empty() {
        return Err(err("supports", "expected at least one support".into()));
    }
    Ok(supports)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::support::Support;

    const TEXT: &str = r#"
nodes = [0.0, 1.0, 2.0, 3.0]
[sections.a]
E = 2.0
I = 3.0
mass_per_length = 4.0
[sections.b]
E = 1.0
I = 1.0
mass_per_length = 1.0
damping_per_length = 0.5
[[segments]]
from = 0.0
to = 1.0
section = "a"
[[segments]]
from = 1.0
to = 3.0
section = "b"
[[supports]]
x = 0.0
condition = "fixed"
[[supports]]
x = 3.0
condition = { vertical = 5.0, rotational = 0.0 }
"#;

    #[test]
    fn reads_sections_and_supports() {
        let m = parse(TEXT, "m.toml").unwrap();
        assert_eq!(m.sections[0].ei, 6.0);
        assert_eq!(m.sections[1].damping, 0.5);
        assert_eq!(m.supports[0], (0, Support::Fixed));
        assert_eq!(m.supports[1].0, 3);
    }

    #[test]
    fn rejects_bad_meshes() {
        let bad = [
            TEXT.replace("[0.0, 1.0, 2.0, 3.0]", "[0.0, 1.0, 1.0, 3.0]"),
            TEXT.replace("to = 1.0", "to = 0.2"),
            TEXT.replace("x = 3.0", "x = 2.5"),
            TEXT.replace("section = \"b\"", "section = \"c\""),
            TEXT.replace("E = 1.0", "E = -1.0"),
        ];
        for t in bad {
            let e = parse(&t, "m.toml").unwrap_err();
            assert_eq!(e.exit_code(), 2, "{e}");
        }
    }

    /// A section may be Timoshenko; its keys are checked and located like the others.
    #[test]
    fn a_section_may_be_timoshenko() {
        let t = TEXT.replace(
            "damping_per_length = 0.5",
            "damping_per_length = 0.5\nbeam = \"timoshenko\"\nG = 0.4\narea = 0.5\nshear_coefficient = 0.75",
        );
        let m = parse(&t, "m.toml").unwrap();
        assert_eq!(m.sections[0].beam, crate::model::mesh::Beam::EulerBernoulli);
        assert_eq!(
            m.sections[1].beam,
            crate::model::mesh::Beam::Timoshenko {
                kga: 0.75 * 0.4 * 0.5,
                i_over_a: 2.0
            }
        );
        let e = parse(&t.replace("area = 0.5\n", ""), "m.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("`sections.b.area`") && e.contains("m^2"), "{e}");
        let e = parse(&t.replace("= 0.75", "= 1.51"), "m.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("m.toml:15: `sections.b.shear_coefficient`"),
            "{e}"
        );
    }
}
