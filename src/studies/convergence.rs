//! `vbi converge`: mesh and time-step convergence studies with observed orders.
//!
//! The observed order from three successive refinements by a constant ratio r is
//! p = log(|Q₁ − Q₂| / |Q₂ − Q₃|) / log r (Roache, *Verification and Validation in Computational
//! Science and Engineering*, 1998, §5.4): it needs no exact answer. Where a closed form exists
//! (frequencies of classical spans) the error against it is reported as well.

use crate::error::{Result, VbiError};
use crate::fe::modes::{frequency_table, ModeParams};
use crate::input::case::Case;
use crate::model::scenario::{BridgeModel, Method, Scenario};
use crate::results::response::maxima;

/// One mesh of the study.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshRow {
    pub elements_per_span: usize,
    pub dofs: usize,
    pub frequency_hz: [f64; 3],
    pub closed_form_hz: [Option<f64>; 3],
    pub y_maxmax: f64,
    pub m_maxmax: f64,
}

/// One time step of the study.
#[derive(Debug, Clone, PartialEq)]
pub struct DtRow {
    pub dt: f64,
    pub y_maxmax: f64,
    /// first probe's deflection sampled at the coarsest step's times
    pub history: Vec<f64>,
    /// x of that probe, m
    pub probe: f64,
}

fn with_elements(case: &Case, n: usize) -> Result<Case> {
    if case.bridge.mesh.is_some() {
        return Err(VbiError::Usage("vbi converge refines `bridge.elements_per_span`: give the bridge by its keys, not by a mesh file".into()));
    }
    let mut c = case.clone();
    c.bridge.elements_per_span = Some(n as i64);
    Ok(c)
}

/// Frequencies 1–3 and, when the case has a vehicle, the crossing's maxima on each mesh.
pub fn mesh_study(case: &Case, elements: &[usize], speed_kmh: Option<f64>) -> Result<Vec<MeshRow>> {
    elements
        .iter()
        .map(|&n| {
            let c = with_elements(case, n)?;
            let model = BridgeModel::from_case(&c)?;
            let sys = model.assemble()?;
            let (_, table) = frequency_table(
                &sys,
                &model.mesh,
                &ModeParams {
                    count: 3,
                    ..Default::default()
                },
            )?;
            let f = |k: usize| table.get(k).map_or(f64::NAN, |r| r.frequency_hz);
            let cf = |k: usize| table.get(k).and_then(|r| r.closed_form_hz);
            let (y, m) = if c.vehicle_model.is_some() {
                // the maxima on the same 0.5 m grid for every mesh, not at each mesh's own nodes
                let mut sc = Scenario::from_case(&c, speed_kmh)?;
                sc.params.envelope_spacing = Some(0.5);
                let mx = maxima(&sc.run_with(Method::Fe)?);
                (mx.deflection.value, mx.moment.value)
            } else {
                (f64::NAN, f64::NAN)
            };
            Ok(MeshRow {
                elements_per_span: n,
                dofs: sys.size(),
                frequency_hz: [f(0), f(1), f(2)],
                closed_form_hz: [cf(0), cf(1), cf(2)],
                y_maxmax: y,
                m_maxmax: m,
            })
        })
        .collect()
}

/// The crossing with each time step; histories sampled on the coarsest grid.
pub fn dt_study(case: &Case, dts: &[f64], speed_kmh: Option<f64>) -> Result<Vec<DtRow>> {
    let coarse = dts.iter().cloned().fold(0.0, f64::max);
    let mut rows = Vec::new();
    for &dt in dts {
        let mut sc = Scenario::from_case(case, speed_kmh)?;
        sc.params.dt = dt;
        let r = sc.run_with(Method::Fe)?;
        let every = (coarse / dt).round() as usize;
        if ((every as f64) * dt - coarse).abs() > 1e-9 * coarse {
            return Err(VbiError::Usage(format!("--dt {dt}: every step must divide the coarsest ({coarse} s) a whole number of times")));
        }
        let history = r.probe_deflection[0]
            .iter()
            .step_by(every)
            .cloned()
            .collect();
        rows.push(DtRow {
            dt,
            y_maxmax: maxima(&r).deflection.value,
            history,
            probe: r.probes[0],
        });
    }
    Ok(rows)
}

/// Observed orders p for each triple of successive values (refinement ratio `ratio`).
pub fn observed_orders(values: &[f64], ratio: f64) -> Vec<Option<f64>> {
    (0..values.len())
        .map(|i| {
            if i < 2 {
                return None;
            }
            let (a, b, c) = (values[i - 2], values[i - 1], values[i]);
            let p = ((a - b).abs() / (b - c).abs()).ln() / ratio.ln();
            p.is_finite().then_some(p)
        })
        .collect()
}

/// Observed orders from three successive histories (norms of the differences).
pub fn observed_orders_histories(h: &[Vec<f64>], ratio: f64) -> Vec<Option<f64>> {
    // compare on the common samples (step counts are rounded up, so lengths may differ by one)
    let diff = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    (0..h.len())
        .map(|i| {
            if i < 2 {
                return None;
            }
            let p = (diff(&h[i - 2], &h[i - 1]) / diff(&h[i - 1], &h[i])).ln() / ratio.ln();
            p.is_finite().then_some(p)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orders_of_a_known_sequence() {
        // Q(h) = 1 + h⁴ with h halving: p = 4 exactly
        let q: Vec<f64> = [1.0, 0.5, 0.25, 0.125]
            .iter()
            .map(|h: &f64| 1.0 + h.powi(4))
            .collect();
        let p = observed_orders(&q, 2.0);
        assert!(p[0].is_none() && p[1].is_none());
        assert!((p[2].unwrap() - 4.0).abs() < 1e-9 && (p[3].unwrap() - 4.0).abs() < 1e-9);
    }
}
