//! The seed's §5 quantities of one run: y_maxmax (max |y| over x and t) with x_maxmax,
//! t_maxmax and the c.g. position then, x_max_cg; the same four for the bending moment.

use crate::coupled::RunResult;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    pub value: f64,
    pub x: f64,
    pub t: f64,
    /// position of the vehicle's centre of gravity at t, m
    pub x_cg: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Maxima {
    pub deflection: Peak,
    pub moment: Peak,
}

fn peak(res: &RunResult, env: &[f64], times: &[f64]) -> Peak {
    let (i, &value) = env
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .unwrap_or((0, &0.0));
    let t = times.get(i).copied().unwrap_or(0.0);
    let step = ((t / res.dt).round() as usize).min(res.x_front.len().saturating_sub(1));
    let x_cg = res.x_front.get(step).copied().unwrap_or(0.0) - res.cg_offset;
    Peak {
        value,
        x: res.nodes.get(i).copied().unwrap_or(0.0),
        t,
        x_cg,
    }
}

/// y_maxmax and M_maxmax with where and when (seed §5 steps 1–3).
pub fn maxima(res: &RunResult) -> Maxima {
    Maxima {
        deflection: peak(res, &res.max_abs_deflection, &res.t_deflection),
        moment: peak(res, &res.max_abs_moment, &res.t_moment),
    }
}

/// Per probe: (most negative deflection, its time, max |moment|).
pub fn probe_summary(res: &RunResult) -> Vec<(f64, f64, f64)> {
    (0..res.probes.len())
        .map(|k| {
            let (i, &ymin) = res.probe_deflection[k]
                .iter()
                .enumerate()
                .min_by(|a, b| a.1.total_cmp(b.1))
                .unwrap_or((0, &0.0));
            let mmax = res.probe_moment[k]
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()));
            (ymin, res.times[i], mmax)
        })
        .collect()
}
