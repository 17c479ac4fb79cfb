//! The step of unilateral contact, taken again when a tyre leaves or meets the road
//! (`flight.rs` locates the events and keeps the contact states), written once for every
//! stepper that implements `Switching` (direct FE, fe-modal).

use crate::error::Result;
use crate::fe::flight::MAX_SWITCHES;
use crate::fe::vehicle_side::VehicleSide;

/// A stepper whose steps may be taken again for a change of contact set (direct FE, fe-modal).
pub trait Switching {
    /// One trial step with the current contact set.
    fn advance(&mut self, step: usize) -> Result<()>;
    /// The bridge state (y, ẏ, ÿ, or q, q̇, q̈) and the vehicle side.
    fn sides(&mut self) -> ([&mut [f64]; 3], &mut VehicleSide);
}

/// The whole state: bridge, then vehicle z, ż, z̈.
fn state(s: &mut impl Switching) -> [&mut [f64]; 6] {
    let ([y, yd, ydd], v) = s.sides();
    [y, yd, ydd, &mut v.z, &mut v.zd, &mut v.zdd]
}

/// Advance `s` from step − 1 to `step` at t = step dt: with unilateral contact a step in which
/// a tyre leaves or meets the road is taken again with the new contact set.
pub fn step_switching(s: &mut impl Switching, step: usize, dt: f64) -> Result<()> {
    let Some(mut fl) = s.sides().1.flight.take() else {
        return s.advance(step);
    };
    let t = step as f64 * dt;
    fl.save(state(s).map(|v| &*v));
    let mut out = Ok(());
    for _ in 0..=MAX_SWITCHES {
        s.sides().1.flight = Some(fl);
        out = s.advance(step);
        let v = s.sides().1;
        fl = v.flight.take().expect("put back above");
        if out.is_err() || !fl.check(t, dt, &v.forces, &v.gap) {
            break;
        }
        fl.restore(state(s));
        let v = s.sides().1;
        fl.matrices(&mut v.av, &mut v.av_inv);
    }
    let v = s.sides().1;
    fl.accept(&v.forces, &v.gap);
    v.flight = Some(fl);
    out
}
