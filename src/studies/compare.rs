//! Differences between two records of the same quantity.

/// Relative L2 difference ‖a − b‖₂ / ‖b‖₂ of `a` from the reference `b`: the numerator over the
/// samples the two share (a record may be a sample longer when step counts round up), the
/// denominator over all of `b`. NaN when `b` is empty or zero.
pub fn rel_l2(a: &[f64], b: &[f64]) -> f64 {
    let num: f64 = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum();
    let den: f64 = b.iter().map(|y| y * y).sum();
    (num / den).sqrt()
}

/// The largest |v|, 0 for an empty record.
pub fn peak_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_l2_of_simple_records() {
        // ‖(1, 2) − (1, 1)‖ / ‖(1, 1)‖ = 1/√2
        assert!((rel_l2(&[1.0, 2.0], &[1.0, 1.0]) - 0.5f64.sqrt()).abs() < 1e-15);
        assert!(rel_l2(&[], &[]).is_nan());
        assert_eq!(peak_abs(&[1.0, -3.0, 2.0]), 3.0);
    }
}
