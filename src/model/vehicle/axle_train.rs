//! A train of constant axle forces: from a table (`x_m,load_n`, positions behind the first
//! axle) or one of the ten HSLM-A trains of EN 1991-2:2003, Annex E (the high-speed load
//! model for dynamic checks of railway bridges above 200 km/h).

use super::moving_force::{axle_train, check_axles};
use super::{Axle, Contact, ParamError, VehicleModel, VehicleSystem};
use serde::{Deserialize, Serialize};

/// The axles of a train: names for output, forces and positions (a train is read from a table
/// or named by a preset, not given key by key).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxleTrain {
    /// "hslm-a3", or the table's file name
    pub name: String,
    /// downward axle forces, N
    pub loads: Vec<f64>,
    /// distance of each axle behind the first, m (first = 0)
    pub offsets: Vec<f64>,
}

/// HSLM-A parameters (EN 1991-2, Table E.1): intermediate coaches N, coach length D (m),
/// bogie axle spacing d (m), axle force P (kN).
pub const HSLM_A: [(usize, f64, f64, f64); 10] = [
    (18, 18.0, 2.0, 170.0),
    (17, 19.0, 3.5, 200.0),
    (16, 20.0, 2.0, 180.0),
    (15, 21.0, 3.0, 190.0),
    (14, 22.0, 2.0, 170.0),
    (13, 23.0, 2.0, 180.0),
    (13, 24.0, 2.0, 190.0),
    (12, 25.0, 2.5, 190.0),
    (11, 26.0, 2.0, 210.0),
    (11, 27.0, 2.0, 210.0),
];

/// The preset names, "hslm-a1" … "hslm-a10".
pub fn preset_names() -> Vec<String> {
    (1..=HSLM_A.len()).map(|k| format!("hslm-a{k}")).collect()
}

impl AxleTrain {
    /// HSLM-A`k` (k = 1 … 10), EN 1991-2 Figure E.2: the power car's axles at 0, 3, 14 and
    /// 17 m; the end coach's outer bogie at 20.525 and 20.525 + d; N + 1 articulated bogies
    /// centred at 18.7625 + iD (i = 1 … N + 1), each with axles at ±d/2; the rear mirrors the
    /// front. 2N + 14 axles of force P.
    pub fn hslm_a(k: usize) -> Option<AxleTrain> {
        let &(n, big_d, d, p) = HSLM_A.get(k.checked_sub(1)?)?;
        let front = [0.0, 3.0, 14.0, 17.0, 20.525, 20.525 + d];
        let centre = |i: usize| 18.7625 + i as f64 * big_d;
        // the train is symmetric about the middle of its articulated bogies
        let length = centre(1) + centre(n + 1);
        let mut x: Vec<f64> = front.to_vec();
        for i in 1..=n + 1 {
            x.push(centre(i) - d / 2.0);
            x.push(centre(i) + d / 2.0);
        }
        x.extend(front.iter().rev().map(|f| length - f));
        Some(AxleTrain {
            name: format!("hslm-a{k}"),
            loads: vec![p * 1e3; x.len()],
            offsets: x,
        })
    }

    /// A preset by name ("hslm-a1" … "hslm-a10").
    pub fn preset(name: &str) -> Option<AxleTrain> {
        let k: usize = name.strip_prefix("hslm-a")?.parse().ok()?;
        Self::hslm_a(k)
    }
}

impl VehicleModel for AxleTrain {
    fn validate(&self) -> Result<(), ParamError> {
        check_axles(&self.loads, "loads", "N", &self.offsets)
    }

    fn presets() -> Vec<String> {
        preset_names()
    }

    fn preset(name: &str) -> Option<AxleTrain> {
        AxleTrain::preset(name)
    }

    fn build(&self, g: f64) -> VehicleSystem {
        let total: f64 = self.loads.iter().sum();
        axle_train(&self.loads, &self.offsets, total / g, |p, o| Axle {
            offset: o,
            contact: Contact::Force,
            static_load: p,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hslm_trains_have_2n_plus_14_axles_and_their_length() {
        for (k, &(n, big_d, d, p)) in HSLM_A.iter().enumerate() {
            let t = AxleTrain::hslm_a(k + 1).unwrap();
            assert_eq!(t.loads.len(), 2 * n + 14, "A{}", k + 1);
            assert!(t.loads.iter().all(|&v| v == p * 1e3));
            // overall length between the first and last axles: twice the first articulated
            // bogie's distance from the front plus N coach lengths, 37.525 + (N + 2) D
            let len = *t.offsets.last().unwrap();
            assert!(
                (len - (37.525 + (n as f64 + 2.0) * big_d)).abs() < 1e-9,
                "A{}: {len}",
                k + 1
            );
            // sorted, and symmetric: the rear mirrors the front
            assert!(t.offsets.windows(2).all(|w| w[1] >= w[0]));
            for (a, b) in t.offsets.iter().zip(t.offsets.iter().rev()) {
                assert!((a + b - len).abs() < 1e-9);
            }
            // each articulated bogie's two axles are d apart
            assert!((t.offsets[7] - t.offsets[6] - d).abs() < 1e-12);
        }
        // HSLM-A1: 50 axles over 397.525 m
        let a1 = AxleTrain::preset("hslm-a1").unwrap();
        assert_eq!(a1.loads.len(), 50);
        assert!((a1.offsets[49] - 397.525).abs() < 1e-9);
        assert!(AxleTrain::preset("hslm-a11").is_none() && AxleTrain::preset("hslm-b1").is_none());
    }
}
