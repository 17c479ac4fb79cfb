//! Road profiles r(x) on the bridge deck: smooth, ISO 8608 random (harmonic superposition), or
//! a table from a CSV file. Off the deck the approach is smooth rigid ground (r = 0).

use crate::error::{Result, VbiError};
use std::f64::consts::PI;
use std::path::Path;

/// r, dr/dx, d²r/dx² at a point.
pub type RoadValue = [f64; 3];

#[derive(Debug, Clone, PartialEq)]
pub enum Road {
    Smooth,
    /// r(x) = Σ Aᵢ cos(kᵢ x + φᵢ) − (r₀ + s x), detrended so r(0) = r(L) = 0 and the approach
    /// slabs meet the deck without a step
    Harmonics {
        amplitude: Vec<f64>,
        wavenumber: Vec<f64>,
        phase: Vec<f64>,
        offset: f64,
        slope: f64,
        length: f64,
    },
    /// cubic Hermite through (x, r) with finite-difference slopes (C¹)
    Table {
        x: Vec<f64>,
        r: Vec<f64>,
        slope: Vec<f64>,
    },
}

/// ISO 8608 classes A–H: Gd(n₀) = 16·4^k × 10⁻⁶ m³ (geometric mean of the class) at
/// n₀ = 0.1 cycle/m, Gd(n) = Gd(n₀)(n/n₀)^(−2) (ISO 8608:2016, Table C.1; Agostinacchio 2014).
pub fn iso8608_gd0(class: char) -> Option<f64> {
    let k = "ABCDEFGH".find(class)? as i32;
    Some(16.0 * 4f64.powi(k) * 1e-6)
}

impl Road {
    /// ISO 8608 profile over [0, length] from `count` harmonics uniformly spaced in
    /// 0.011–2.83 cycle/m with amplitudes √(2 Gd(nᵢ) Δn) and phases from a seeded generator.
    pub fn iso8608(class: char, seed: u64, length: f64) -> Option<Road> {
        let gd0 = iso8608_gd0(class)?;
        let (n_lo, n_hi, count) = (0.011, 2.83, 1000);
        let dn = (n_hi - n_lo) / count as f64;
        let mut state = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407)
            | 1;
        let mut amplitude = Vec::with_capacity(count);
        let mut wavenumber = Vec::with_capacity(count);
        let mut phase = Vec::with_capacity(count);
        for i in 0..count {
            let n = n_lo + (i as f64 + 0.5) * dn;
            let gd = gd0 * (n / 0.1).powi(-2);
            amplitude.push((2.0 * gd * dn).sqrt());
            wavenumber.push(2.0 * PI * n);
            // xorshift64*: repeatable phases for a given seed
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            let u = (state.wrapping_mul(2685821657736338717) >> 11) as f64 / (1u64 << 53) as f64;
            phase.push(2.0 * PI * u);
        }
        let mut road = Road::Harmonics {
            amplitude,
            wavenumber,
            phase,
            offset: 0.0,
            slope: 0.0,
            length,
        };
        let r0 = road.raw(0.0)[0];
        let rl = road.raw(length)[0];
        if let Road::Harmonics { offset, slope, .. } = &mut road {
            *offset = r0;
            *slope = (rl - r0) / length;
        }
        Some(road)
    }

    /// Read `x_m,r_m` rows; the table must be sorted, finite, without gaps and cover [0, length].
    pub fn from_csv(path: &Path, length: f64) -> Result<Road> {
        let name = path.display().to_string();
        let err = |m: String| VbiError::input(&name, "road.path", m);
        // a row's line in the file: the header is line 1 and fields hold no line breaks
        let at = |line: usize, m: String| VbiError::Input {
            file: name.clone(),
            line: Some(line),
            key: "road.path".into(),
            message: m,
        };
        let text = crate::input::case::read_input(path, "road table").map_err(|e| match e {
            VbiError::Io { source, .. } => err(format!("cannot read: {source}")),
            other => other,
        })?;
        let mut rd = csv::Reader::from_reader(text.as_bytes());
        let headers = rd.headers().map_err(|e| err(format!("{e}")))?.clone();
        if headers.len() != 2 || &headers[0] != "x_m" || &headers[1] != "r_m" {
            return Err(err(format!(
                "header {:?}: expected x_m,r_m",
                headers.iter().collect::<Vec<_>>()
            )));
        }
        let (mut x, mut r) = (Vec::new(), Vec::new());
        for (i, rec) in rd.records().enumerate() {
            let rec = rec.map_err(|e| at(i + 2, format!("row {}: {e}", i + 2)))?;
            let parse = |k: usize| -> Result<f64> {
                let v: f64 = rec[k].trim().parse().map_err(|_| {
                    at(
                        i + 2,
                        format!("row {}: `{}` is not a number", i + 2, &rec[k]),
                    )
                })?;
                if v.is_finite() {
                    Ok(v)
                } else {
                    Err(at(i + 2, format!("row {}: non-finite value {v}", i + 2)))
                }
            };
            x.push(parse(0)?);
            r.push(parse(1)?);
        }
        if x.len() < 2 {
            return Err(err("expected at least two rows".into()));
        }
        for (i, w) in x.windows(2).enumerate() {
            if w[1] <= w[0] {
                return Err(at(
                    i + 3,
                    format!(
                        "row {}: x_m = {} after {}: rows must be sorted by strictly increasing x_m",
                        i + 3,
                        w[1],
                        w[0]
                    ),
                ));
            }
        }
        let mut steps: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        steps.sort_by(f64::total_cmp);
        let spacing = steps[steps.len() / 2];
        for (i, w) in x.windows(2).enumerate() {
            if w[1] - w[0] > 10.0 * spacing && x.len() > 2 {
                return Err(at(i + 3, format!("rows {} and {}: gap from {} m to {} m, over 10 times the median spacing {spacing} m", i + 2, i + 3, w[0], w[1])));
            }
        }
        if x[0] > 0.0 || x[x.len() - 1] < length {
            return Err(err(format!(
                "covers {} m to {} m: it must cover the deck, 0 m to {length} m",
                x[0],
                x[x.len() - 1]
            )));
        }
        let n = x.len();
        let slope = (0..n)
            .map(|i| {
                let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
                (r[b] - r[a]) / (x[b] - x[a])
            })
            .collect();
        Ok(Road::Table { x, r, slope })
    }

    fn raw(&self, x: f64) -> RoadValue {
        match self {
            Road::Smooth => [0.0; 3],
            Road::Harmonics {
                amplitude,
                wavenumber,
                phase,
                offset,
                slope,
                ..
            } => {
                let mut v = [-(offset + slope * x), -slope, 0.0];
                for i in 0..amplitude.len() {
                    let (s, c) = (wavenumber[i] * x + phase[i]).sin_cos();
                    let (a, k) = (amplitude[i], wavenumber[i]);
                    v[0] += a * c;
                    v[1] -= a * k * s;
                    v[2] -= a * k * k * c;
                }
                v
            }
            Road::Table { x: xs, r, slope } => {
                let i = xs.partition_point(|&p| p <= x).clamp(1, xs.len() - 1) - 1;
                let h = xs[i + 1] - xs[i];
                let t = ((x - xs[i]) / h).clamp(0.0, 1.0);
                let nodal = [r[i], slope[i] * h, r[i + 1], slope[i + 1] * h];
                let [v, d1, d2] = crate::model::hermite::cubic(t)
                    .map(|b| b.iter().zip(&nodal).map(|(b, f)| b * f).sum::<f64>());
                [v, d1 / h, d2 / (h * h)]
            }
        }
    }

    /// Profile at x; zero off the deck [0, length].
    pub fn at(&self, x: f64, length: f64) -> RoadValue {
        if matches!(self, Road::Smooth) || !(0.0..=length).contains(&x) {
            return [0.0; 3];
        }
        self.raw(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iso_profile_is_repeatable_detrended_and_has_the_class_variance() {
        let a = Road::iso8608('C', 7, 100.0).unwrap();
        let b = Road::iso8608('C', 7, 100.0).unwrap();
        assert_eq!(a, b);
        assert!(a.at(0.0, 100.0)[0].abs() < 1e-12 && a.at(100.0, 100.0)[0].abs() < 1e-12);
        // variance of the raw harmonics = Σ Aᵢ²/2 = ∫ Gd dn over the band (Parseval)
        if let Road::Harmonics { amplitude, .. } = &a {
            let var: f64 = amplitude.iter().map(|x| x * x / 2.0).sum();
            let gd0 = iso8608_gd0('C').unwrap();
            let exact = gd0 * 0.01 * (1.0 / 0.011 - 1.0 / 2.83);
            // the midpoint sum of the steep n⁻² spectrum is within 1 % of the integral for 1000 bands
            assert!((var / exact - 1.0).abs() < 1e-2, "{var} vs {exact}");
        }
        // derivatives are consistent with finite differences
        let h = 1e-4;
        let x = 37.3;
        let fd = (a.at(x + h, 100.0)[0] - a.at(x - h, 100.0)[0]) / (2.0 * h);
        assert!((fd - a.at(x, 100.0)[1]).abs() < 1e-6);
        assert!(iso8608_gd0('I').is_none());
    }

    #[test]
    fn table_interpolates_and_rejects_bad_files() {
        let dir = std::env::temp_dir().join(format!("vbi-road-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let good = dir.join("good.csv");
        std::fs::write(&good, "x_m,r_m\n0,0\n5,0.01\n10,0\n").unwrap();
        let r = Road::from_csv(&good, 10.0).unwrap();
        assert!((r.at(5.0, 10.0)[0] - 0.01).abs() < 1e-15);
        for (name, text) in [
            ("unsorted", "x_m,r_m\n0,0\n6,0\n5,0\n10,0\n"),
            ("nan", "x_m,r_m\n0,0\n5,NaN\n10,0\n"),
            ("short", "x_m,r_m\n0,0\n5,0\n"),
            ("gap", "x_m,r_m\n0,0\n0.1,0\n0.2,0\n10,0\n"),
        ] {
            let p = dir.join(format!("{name}.csv"));
            std::fs::write(&p, text).unwrap();
            assert!(Road::from_csv(&p, 10.0).is_err(), "{name}");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
