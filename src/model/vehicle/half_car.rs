//! The seed's 6-DOF half-car (Esmailzadeh & Jalili 2003, Fig. 2, eqs. 14–19): body bounce y_s
//! and pitch θ, driver y_p1 and passenger y_p2 seats, front and rear axles y_t1, y_t2.
//! A zero seat mass removes that seat's DOF (the common 4-DOF half-car).

use super::{check, Axle, ComfortPoint, Contact, ParamError, Springs, VehicleModel, VehicleSystem};
use crate::model::weighting::Weighting;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Parameters in the seed's symbols (SI units); the `[vehicle]` keys are these names.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HalfCar {
    pub ms: f64,
    #[serde(rename = "J")]
    pub j: f64,
    pub mt1: f64,
    pub mt2: f64,
    pub mp1: f64,
    pub mp2: f64,
    pub b1: f64,
    pub b2: f64,
    pub d1: f64,
    pub d2: f64,
    pub k1: f64,
    pub k2: f64,
    pub kt1: f64,
    pub kt2: f64,
    pub kp1: f64,
    pub kp2: f64,
    pub c1: f64,
    pub c2: f64,
    pub ct1: f64,
    pub ct2: f64,
    pub cp1: f64,
    pub cp2: f64,
}

impl HalfCar {
    /// The seed's §5 vehicle.
    pub fn seed() -> HalfCar {
        HalfCar {
            ms: 1794.4,
            j: 3443.05,
            mt1: 87.15,
            mt2: 140.4,
            mp1: 75.0,
            mp2: 75.0,
            b1: 1.271,
            b2: 1.716,
            d1: 0.481,
            d2: 1.313,
            k1: 66824.4,
            k2: 18615.0,
            kt1: 101115.0,
            kt2: 101115.0,
            kp1: 14000.0,
            kp2: 14000.0,
            c1: 1190.0,
            c2: 1000.0,
            ct1: 14.6,
            ct2: 14.6,
            cp1: 50.2,
            cp2: 62.1,
        }
    }

    /// Static axle loads, seed eq. (10): the lever rule for body and seats over the wheelbase.
    pub fn static_axle_loads(&self, g: f64) -> [f64; 2] {
        let l = self.b1 + self.b2;
        let f1 = self.mt1
            + self.ms * self.b2 / l
            + self.mp1 * (self.b2 + self.d1) / l
            + self.mp2 * (self.b2 - self.d2) / l;
        let f2 = self.mt2
            + self.ms * self.b1 / l
            + self.mp1 * (self.b1 - self.d1) / l
            + self.mp2 * (self.b1 + self.d2) / l;
        [f1 * g, f2 * g]
    }
}

impl VehicleModel for HalfCar {
    fn validate(&self) -> Result<(), ParamError> {
        for (k, v, unit) in [
            ("ms", self.ms, "kg"),
            ("J", self.j, "kg m^2"),
            ("mt1", self.mt1, "kg"),
            ("mt2", self.mt2, "kg"),
            ("kt1", self.kt1, "N/m"),
            ("kt2", self.kt2, "N/m"),
            ("k1", self.k1, "N/m"),
            ("k2", self.k2, "N/m"),
        ] {
            check(k, v, false, unit)?;
        }
        for (k, v, unit) in [
            ("mp1", self.mp1, "kg"),
            ("mp2", self.mp2, "kg"),
            ("b1", self.b1, "m"),
            ("b2", self.b2, "m"),
            ("d1", self.d1, "m"),
            ("d2", self.d2, "m"),
            ("c1", self.c1, "N s/m"),
            ("c2", self.c2, "N s/m"),
            ("ct1", self.ct1, "N s/m"),
            ("ct2", self.ct2, "N s/m"),
            ("cp1", self.cp1, "N s/m"),
            ("cp2", self.cp2, "N s/m"),
            ("kp1", self.kp1, "N/m"),
            ("kp2", self.kp2, "N/m"),
        ] {
            check(k, v, true, unit)?;
        }
        if self.b1 + self.b2 <= 0.0 {
            return Err(ParamError::new(
                "b1",
                "b1 + b2 must be > 0 m (the wheelbase)",
            ));
        }
        for (m, k, key) in [(self.mp1, self.kp1, "kp1"), (self.mp2, self.kp2, "kp2")] {
            if m > 0.0 && k <= 0.0 {
                return Err(ParamError::new(
                    key,
                    format!(
                        "= {}: a seat with mass needs a seat stiffness > 0 N/m",
                        crate::number_text::num(k)
                    ),
                ));
            }
        }
        Ok(())
    }

    fn presets() -> Vec<String> {
        vec!["seed-half-car".into()]
    }

    fn preset(name: &str) -> Option<HalfCar> {
        (name == "seed-half-car").then(HalfCar::seed)
    }

    fn build(&self, g: f64) -> VehicleSystem {
        // DOF order: y_s, θ, [y_p1], [y_p2], y_t1, y_t2 (seats only where their mass is > 0)
        let mut names = vec!["body_bounce_m".to_string(), "body_pitch_rad".to_string()];
        let mut masses = vec![self.ms, self.j];
        let p1 = (self.mp1 > 0.0).then(|| {
            names.push("driver_bounce_m".into());
            masses.push(self.mp1);
            names.len() - 1
        });
        let p2 = (self.mp2 > 0.0).then(|| {
            names.push("passenger_bounce_m".into());
            masses.push(self.mp2);
            names.len() - 1
        });
        names.push("front_axle_bounce_m".into());
        masses.push(self.mt1);
        let t1 = names.len() - 1;
        names.push("rear_axle_bounce_m".into());
        masses.push(self.mt2);
        let t2 = names.len() - 1;
        let n = names.len();
        let mut s = Springs::new(n);
        // eq. (6) and (11): seat, suspension and tyre elements
        if let Some(p) = p1 {
            s.add(&[(0, 1.0), (1, self.d1), (p, -1.0)], self.kp1, self.cp1); // k_p1[y_s + d1 θ − y_p1]²
        }
        if let Some(p) = p2 {
            s.add(&[(0, 1.0), (1, -self.d2), (p, -1.0)], self.kp2, self.cp2); // k_p2[y_s − d2 θ − y_p2]²
        }
        s.add(&[(0, 1.0), (1, self.b1), (t1, -1.0)], self.k1, self.c1); // k1[y_s + b1 θ − y_t1]²
        s.add(&[(0, 1.0), (1, -self.b2), (t2, -1.0)], self.k2, self.c2); // k2[y_s − b2 θ − y_t2]²
        s.add(&[(t1, 1.0)], self.kt1, self.ct1); // k_t1[y_t1 − w₁]²: the road part w₁ is the contact's
        s.add(&[(t2, 1.0)], self.kt2, self.ct2);
        let [f1, f2] = self.static_axle_loads(g);
        // the seats (vertical, seated: Wk) and the body at its c.g., bounce and pitch (We)
        let mut comfort = Vec::new();
        if let Some(p) = p1 {
            comfort.push(ComfortPoint::new("driver", p, Weighting::Wk));
        }
        if let Some(p) = p2 {
            comfort.push(ComfortPoint::new("passenger", p, Weighting::Wk));
        }
        comfort.push(ComfortPoint::new("body", 0, Weighting::Wk));
        comfort.push(ComfortPoint::new("body_pitch", 1, Weighting::We));
        VehicleSystem {
            dof_names: names,
            mass: DMatrix::from_diagonal(&nalgebra::DVector::from_vec(masses)),
            damping: s.c,
            stiffness: s.k,
            axles: vec![
                Axle {
                    offset: 0.0,
                    contact: Contact::Tyre {
                        dof: t1,
                        stiffness: self.kt1,
                        damping: self.ct1,
                    },
                    static_load: f1,
                },
                Axle {
                    offset: self.b1 + self.b2,
                    contact: Contact::Tyre {
                        dof: t2,
                        stiffness: self.kt2,
                        damping: self.ct2,
                    },
                    static_load: f2,
                },
            ],
            cg_offset: self.b1,
            total_mass: self.ms + self.mt1 + self.mt2 + self.mp1 + self.mp2,
            comfort_points: comfort,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_seat_masses_give_the_four_dof_half_car() {
        let mut h = HalfCar::seed();
        h.mp1 = 0.0;
        h.mp2 = 0.0;
        let s = h.build(9.81);
        assert_eq!(s.dofs(), 4);
        assert_eq!(s.dof_names[2], "front_axle_bounce_m");
        assert_eq!(s.axles[1].offset, 1.271 + 1.716);
    }

    #[test]
    fn body_equations_match_seed_eqs_14_and_15() {
        // K row of y_s: k1 + k2 + kp1 + kp2 on y_s; k1 b1 − k2 b2 + kp1 d1 − kp2 d2 on θ (eq. 14)
        let h = HalfCar::seed();
        let s = h.build(9.81);
        let k = &s.stiffness;
        assert!((k[(0, 0)] - (h.k1 + h.k2 + h.kp1 + h.kp2)).abs() < 1e-9);
        let k01 = h.k1 * h.b1 - h.k2 * h.b2 + h.kp1 * h.d1 - h.kp2 * h.d2;
        assert!((k[(0, 1)] - k01).abs() < 1e-9);
        // θ row (eq. 15): k1 b1² + k2 b2² + kp1 d1² + kp2 d2²
        let k11 =
            h.k1 * h.b1 * h.b1 + h.k2 * h.b2 * h.b2 + h.kp1 * h.d1 * h.d1 + h.kp2 * h.d2 * h.d2;
        assert!((k[(1, 1)] - k11).abs() < 1e-9);
        // front axle (eq. 18): k1 + kt1 on y_t1, −k1 b1 coupling to θ
        assert!((k[(4, 4)] - (h.k1 + h.kt1)).abs() < 1e-9);
        assert!((k[(4, 1)] + h.k1 * h.b1).abs() < 1e-9);
        // driver (eq. 16): −c_p1 d1 couples driver to pitch
        assert!((s.damping[(2, 1)] + h.cp1 * h.d1).abs() < 1e-12);
    }
}
