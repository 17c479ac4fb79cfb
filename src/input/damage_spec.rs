//! `[[bridge.damage]]`: damage zones, each `from_m`, `to_m` (m, deck coordinates) and
//! `stiffness_factor` in (0, 1] (EI, and κGA of a Timoshenko section, times the factor over
//! the stretch). Zones lie on the bridge and do not overlap (they may touch). Messages name
//! the zone 1-based, `bridge.damage[2].to_m`, as a study varies it.

use crate::error::{Result, VbiError};
use crate::model::damage::DamageZone;
use crate::number_text::num;
use serde::Deserialize;

/// One `[[bridge.damage]]` table.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DamageSpec {
    /// start of the stretch, m
    pub from_m: f64,
    /// end of the stretch, m
    pub to_m: f64,
    /// EI (and κGA) times this over the stretch, in (0, 1]
    pub stiffness_factor: f64,
}

/// Where the zones were read: the file's name and its text (for the lines of messages).
#[derive(Debug, Clone, Copy)]
pub struct Source<'a> {
    pub file: &'a str,
    pub text: &'a str,
}

/// An input error at `key` of zone `k` (0-based), named `bridge.damage[k + 1].key` and
/// located at its line.
pub fn error(src: Source, k: usize, key: &str, message: String) -> VbiError {
    let path = format!("bridge.damage[{k}].{key}");
    VbiError::Input {
        file: src.file.to_string(),
        line: crate::input::diagnostics::key_line(src.text, &path),
        key: format!("bridge.damage[{}].{key}", k + 1),
        message,
    }
}

/// Check the zones (`bridge.damage`) read from `src`: finite ends, from < to, a factor in
/// (0, 1], no overlap, and on the deck from `start` to `end` (m) when the deck is known
/// (`None` before a mesh file is read).
pub fn check(zones: Option<&[DamageSpec]>, src: Source, deck: Option<(f64, f64)>) -> Result<()> {
    let Some(zones) = zones else {
        return Ok(());
    };
    for (k, z) in zones.iter().enumerate() {
        for (key, v) in [("from_m", z.from_m), ("to_m", z.to_m)] {
            if !v.is_finite() {
                return Err(error(
                    src,
                    k,
                    key,
                    format!("= {}: expected a finite position in m", num(v)),
                ));
            }
        }
        let c = z.stiffness_factor;
        if !(c.is_finite() && c > 0.0 && c <= 1.0) {
            return Err(error(
                src,
                k,
                "stiffness_factor",
                format!(
                    "= {}: expected a factor in (0, 1] on EI (1: intact; 0.7: 30 % stiffness lost)",
                    num(c)
                ),
            ));
        }
        if z.from_m >= z.to_m {
            return Err(error(
                src,
                k,
                "to_m",
                format!(
                    "= {} m: expected to_m > from_m = {} m",
                    num(z.to_m),
                    num(z.from_m)
                ),
            ));
        }
        if let Some((a, b)) = deck {
            let tol = 1e-9 * (b - a);
            for (key, v) in [("from_m", z.from_m), ("to_m", z.to_m)] {
                if v < a - tol || v > b + tol {
                    return Err(error(
                        src,
                        k,
                        key,
                        format!(
                            "= {} m is off the bridge: expected a position from {} m to {} m",
                            num(v),
                            num(a),
                            num(b)
                        ),
                    ));
                }
            }
        }
    }
    let mut order: Vec<usize> = (0..zones.len()).collect();
    order.sort_by(|&i, &j| zones[i].from_m.total_cmp(&zones[j].from_m));
    for w in order.windows(2) {
        let (p, q) = (&zones[w[0]], &zones[w[1]]);
        if q.from_m < p.to_m {
            return Err(error(
                src,
                w[1],
                "from_m",
                format!(
                    "= {} m: zone {} overlaps zone {} ({} m to {} m): expected zones that do not overlap (they may touch)",
                    num(q.from_m),
                    w[1] + 1,
                    w[0] + 1,
                    num(p.from_m),
                    num(p.to_m)
                ),
            ));
        }
    }
    Ok(())
}

/// The deck a uniform bridge's spans give, from 0 m (`None` with a mesh file).
pub fn uniform_deck(spans: Option<&[f64]>, mesh_file: bool) -> Option<(f64, f64)> {
    if mesh_file {
        return None;
    }
    spans.map(|s| (0.0, s.iter().sum::<f64>()))
}

/// The zones as model values (checked by `check`).
pub fn zones(zones: Option<&[DamageSpec]>) -> Vec<DamageZone> {
    zones
        .iter()
        .copied()
        .flatten()
        .map(|z| DamageZone {
            from: z.from_m,
            to: z.to_m,
            stiffness_factor: z.stiffness_factor,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use crate::input::case::{Case, CaseSource};

    const BRIDGE: &str = "[bridge]\nspans = [20.0]\nsupports = [\"pinned\", \"pinned\"]\nE = 3e10\nI = 0.5\nmass_per_length = 5000.0\nelements_per_span = 20\n";

    fn parse(zones: &str) -> Result<Case, String> {
        Case::parse(
            &format!("{BRIDGE}{zones}"),
            CaseSource::File("c.toml".into()),
        )
        .map_err(|e| e.to_string())
    }

    fn zone(from: &str, to: &str, c: &str) -> String {
        format!("[[bridge.damage]]\nfrom_m = {from}\nto_m = {to}\nstiffness_factor = {c}\n")
    }

    #[test]
    fn good_zones_parse_and_bad_ones_are_named() {
        let ok = parse(&(zone("6.0", "8.0", "0.5") + &zone("8.0", "9.0", "1.0"))).unwrap();
        assert_eq!(super::zones(ok.bridge.damage.as_deref()).len(), 2);
        // zone 1 starts on line 9; its factor on line 11
        for (c, _) in [("0.0", 0), ("-0.5", 0), ("1.5", 0), ("nan", 0)] {
            let e = parse(&zone("6.0", "8.0", c)).unwrap_err();
            assert!(
                e.starts_with("c.toml:11: `bridge.damage[1].stiffness_factor`")
                    && e.contains("(0, 1]"),
                "{e}"
            );
        }
        let e = parse(&zone("8.0", "6.0", "0.5")).unwrap_err();
        assert!(
            e.contains("bridge.damage[1].to_m") && e.contains("to_m > from_m"),
            "{e}"
        );
        let e = parse(&zone("6.0", "21.0", "0.5")).unwrap_err();
        assert!(
            e.contains("`bridge.damage[1].to_m`")
                && e.contains("off the bridge")
                && e.contains("20 m"),
            "{e}"
        );
        let e = parse(&(zone("6.0", "8.0", "0.5") + &zone("7.0", "9.0", "0.5"))).unwrap_err();
        assert!(
            e.starts_with("c.toml:13: `bridge.damage[2].from_m`") && e.contains("overlaps zone 1"),
            "{e}"
        );
        let e = parse(&(zone("6.0", "8.0", "0.5") + "stiffness = 2.0\n")).unwrap_err();
        assert!(
            e.contains("unknown field `stiffness`") && e.contains("c.toml:12"),
            "{e}"
        );
        let e = parse("[[bridge.damage]]\nfrom_m = 1.0\nstiffness_factor = 0.5\n").unwrap_err();
        assert!(e.contains("to_m"), "{e}");
    }
}
