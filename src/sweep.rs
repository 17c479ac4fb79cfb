//! The seed's critical-speed search (§4, §5 steps 1–4): the paper's maxima over a speed grid,
//! then a golden-section refinement around the grid maxima of y_maxmax and M_maxmax.

use crate::error::{Result, VbiError};
use crate::model::{Method, Scenario};
use crate::response::{maxima, Maxima};
use rayon::prelude::*;

/// Speed range and search settings (km/h at this edge, as in the seed's figures).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepParams {
    pub from_kmh: f64,
    pub to_kmh: f64,
    pub step_kmh: f64,
    /// width of the final bracket of the refinement, km/h
    pub tolerance_kmh: f64,
}

impl Default for SweepParams {
    fn default() -> Self {
        SweepParams {
            from_kmh: 40.0,
            to_kmh: 120.0,
            step_kmh: 1.0,
            tolerance_kmh: 0.1,
        }
    }
}

impl SweepParams {
    pub fn validate(&self) -> Result<()> {
        let ok = |v: f64| v.is_finite() && v > 0.0;
        if !(ok(self.from_kmh)
            && ok(self.to_kmh)
            && ok(self.step_kmh)
            && self.to_kmh > self.from_kmh)
        {
            return Err(VbiError::Usage(format!(
                "speed range --from {} --to {} --step {}: expected 0 < from < to and step > 0 (km/h)",
                self.from_kmh, self.to_kmh, self.step_kmh
            )));
        }
        if (self.to_kmh - self.from_kmh) / self.step_kmh > 100_000.0 {
            return Err(VbiError::Usage(
                "more than 100000 speeds: use a larger --step".into(),
            ));
        }
        Ok(())
    }

    pub fn speeds(&self) -> Vec<f64> {
        let n = ((self.to_kmh - self.from_kmh) / self.step_kmh + 1e-9).floor() as usize;
        (0..=n)
            .map(|k| self.from_kmh + k as f64 * self.step_kmh)
            .collect()
    }
}

/// One speed of the sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepPoint {
    pub speed_kmh: f64,
    pub maxima: Maxima,
}

/// The refined maximum of one quantity over speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Critical {
    pub speed_kmh: f64,
    pub at: Maxima,
}

#[derive(Debug, Clone)]
pub struct SweepResult {
    pub points: Vec<SweepPoint>,
    pub deflection: Critical,
    pub moment: Critical,
    pub runs: usize,
}

/// Maxima of one crossing at `kmh`.
pub fn evaluate(sc: &Scenario, method: Method, kmh: f64) -> Result<Maxima> {
    let mut s = sc.clone();
    s.params.speed = kmh / 3.6;
    s.params.histories = false;
    Ok(maxima(&s.run_with(method)?))
}

/// Golden-section search for the maximum of `f` on [a, b] to a bracket narrower than `tol`.
fn golden_max(
    mut f: impl FnMut(f64) -> Result<(f64, Maxima)>,
    mut a: f64,
    mut b: f64,
    tol: f64,
) -> Result<(f64, Maxima, usize)> {
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut fc, mut mc) = f(c)?;
    let (mut fd, mut md) = f(d)?;
    let mut runs = 2;
    while b - a > tol {
        if fc >= fd {
            b = d;
            d = c;
            fd = fc;
            md = mc;
            c = b - r * (b - a);
            (fc, mc) = f(c)?;
        } else {
            a = c;
            c = d;
            fc = fd;
            mc = md;
            d = a + r * (b - a);
            (fd, md) = f(d)?;
        }
        runs += 1;
    }
    Ok(if fc >= fd {
        (c, mc, runs)
    } else {
        (d, md, runs)
    })
}

/// Run the sweep in parallel over speeds, then refine both critical speeds (in parallel).
pub fn sweep(
    sc: &Scenario,
    method: Method,
    params: &SweepParams,
    progress: &(dyn Fn() + Sync),
) -> Result<SweepResult> {
    params.validate()?;
    let speeds = params.speeds();
    let points: Vec<SweepPoint> = speeds
        .par_iter()
        .map(|&v| {
            let m = evaluate(sc, method, v);
            progress();
            m.map(|maxima| SweepPoint {
                speed_kmh: v,
                maxima,
            })
        })
        .collect::<Result<_>>()?;
    let refine = |value: fn(&Maxima) -> f64| -> Result<(Critical, usize)> {
        let (k, _) = points
            .iter()
            .enumerate()
            .max_by(|a, b| value(&a.1.maxima).total_cmp(&value(&b.1.maxima)))
            .expect("at least one speed");
        let lo = points[k.saturating_sub(1)].speed_kmh;
        let hi = points[(k + 1).min(points.len() - 1)].speed_kmh;
        if hi - lo <= params.tolerance_kmh {
            return Ok((
                Critical {
                    speed_kmh: points[k].speed_kmh,
                    at: points[k].maxima,
                },
                0,
            ));
        }
        let (v, at, runs) = golden_max(
            |v| evaluate(sc, method, v).map(|m| (value(&m), m)),
            lo,
            hi,
            params.tolerance_kmh,
        )?;
        // the refinement must not lose to the grid point it started from
        Ok(if value(&at) >= value(&points[k].maxima) {
            (Critical { speed_kmh: v, at }, runs)
        } else {
            (
                Critical {
                    speed_kmh: points[k].speed_kmh,
                    at: points[k].maxima,
                },
                runs,
            )
        })
    };
    let (d, m) = rayon::join(
        || refine(|m| m.deflection.value),
        || refine(|m| m.moment.value),
    );
    let ((deflection, rd), (moment, rm)) = (d?, m?);
    Ok(SweepResult {
        runs: points.len() + rd + rm,
        points,
        deflection,
        moment,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_section_finds_a_parabola_peak() {
        let dummy = Maxima {
            deflection: crate::response::Peak {
                value: 0.0,
                x: 0.0,
                t: 0.0,
                x_cg: 0.0,
            },
            moment: crate::response::Peak {
                value: 0.0,
                x: 0.0,
                t: 0.0,
                x_cg: 0.0,
            },
        };
        let (v, _, runs) =
            golden_max(|v| Ok((-(v - 91.23f64).powi(2), dummy)), 90.0, 92.0, 0.01).unwrap();
        assert!((v - 91.23).abs() < 0.01, "{v}");
        assert!(runs < 20);
    }

    #[test]
    fn speed_grid_includes_both_ends() {
        let s = SweepParams::default().speeds();
        assert_eq!(s.len(), 81);
        assert_eq!((s[0], s[80]), (40.0, 120.0));
    }
}
