//! The seed's simple quarter-car (SQC, Fig. 1, eq. 1): unsprung M1 on the tyre K1/C1, sprung M2
//! on the suspension K2/C2.

use super::VehicleSystem;
use super::{check, Axle, ComfortPoint, Contact, HalfCar, ParamError, Springs, VehicleModel};
use crate::model::weighting::Weighting;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Masses (kg), stiffnesses (N/m) and dampers (N s/m); the `[vehicle]` keys are M1 … C2.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuarterCar {
    #[serde(rename = "M1")]
    pub m1: f64,
    #[serde(rename = "M2")]
    pub m2: f64,
    #[serde(rename = "K1")]
    pub k1: f64,
    #[serde(rename = "K2")]
    pub k2: f64,
    #[serde(rename = "C1")]
    pub c1: f64,
    #[serde(rename = "C2")]
    pub c2: f64,
}

impl QuarterCar {
    /// The SQC equivalent of the seed half-car (§5): M2 = ms + mp1 + mp2, M1 = mt1 + mt2,
    /// K2 = k1 + k2, K1 = kt1 + kt2, C2 = c1 + c2, C1 = ct1 + ct2.
    pub fn seed() -> QuarterCar {
        QuarterCar::equivalent(&HalfCar::seed())
    }

    /// The SQC equivalent of a half-car, by the sums above.
    pub fn equivalent(h: &HalfCar) -> QuarterCar {
        QuarterCar {
            m1: h.mt1 + h.mt2,
            m2: h.ms + h.mp1 + h.mp2,
            k1: h.kt1 + h.kt2,
            k2: h.k1 + h.k2,
            c1: h.ct1 + h.ct2,
            c2: h.c1 + h.c2,
        }
    }
}

impl VehicleModel for QuarterCar {
    fn validate(&self) -> Result<(), ParamError> {
        check("M1", self.m1, false, "kg")?;
        check("M2", self.m2, false, "kg")?;
        check("K1", self.k1, false, "N/m")?;
        check("K2", self.k2, false, "N/m")?;
        check("C1", self.c1, true, "N s/m")?;
        check("C2", self.c2, true, "N s/m")
    }

    fn presets() -> Vec<String> {
        vec!["seed-quarter-car".into()]
    }

    fn preset(name: &str) -> Option<QuarterCar> {
        (name == "seed-quarter-car").then(QuarterCar::seed)
    }

    fn build(&self, g: f64) -> VehicleSystem {
        // DOFs: y1 (unsprung), y2 (sprung); eq. (1)
        let mut s = Springs::new(2);
        s.add(&[(1, 1.0), (0, -1.0)], self.k2, self.c2); // K2[y2 − y1]
        s.add(&[(0, 1.0)], self.k1, self.c1); // K1[y1 − y(t)]: road part in the contact
        VehicleSystem {
            dof_names: vec!["unsprung_bounce_m".into(), "sprung_bounce_m".into()],
            mass: DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![self.m1, self.m2])),
            damping: s.c,
            stiffness: s.k,
            axles: vec![Axle {
                offset: 0.0,
                contact: Contact::Tyre {
                    dof: 0,
                    stiffness: self.k1,
                    damping: self.c1,
                },
                static_load: (self.m1 + self.m2) * g,
            }],
            cg_offset: 0.0,
            total_mass: self.m1 + self.m2,
            // the sprung mass carries the people (seed §5: SQC)
            comfort_points: vec![ComfortPoint::new("body", 1, Weighting::Wk)],
        }
    }
}
