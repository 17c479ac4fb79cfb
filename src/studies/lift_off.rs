//! The speeds of a sweep at which a tyre would leave the road, as ranges of neighbouring grid
//! speeds (the warning of `vbi sweep`).

use crate::studies::sweep::SweepPoint;

/// Speeds with a tensile contact force: how many, and as (first, last) ranges, km/h.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LiftOff {
    pub count: usize,
    pub ranges: Vec<(f64, f64)>,
}

/// The lift-off speeds of the grid `points` (ascending in speed).
pub fn lift_off(points: &[SweepPoint]) -> LiftOff {
    let mut out = LiftOff::default();
    for (k, p) in points.iter().enumerate() {
        if p.contact_loss.is_none() {
            continue;
        }
        out.count += 1;
        match out.ranges.last_mut() {
            Some(r) if k > 0 && points[k - 1].speed_kmh == r.1 => r.1 = p.speed_kmh,
            _ => out.ranges.push((p.speed_kmh, p.speed_kmh)),
        }
    }
    out
}
