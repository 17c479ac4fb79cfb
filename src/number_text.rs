//! A user's number as messages print it: plain for moderate magnitudes, in exponent form beyond
//! (`dt = 1e300`, not a 301-digit decimal). Every message that echoes a value uses [`num`].

/// `x` as shortest round-trip text: plain when `1e-4 <= |x| < 1e15` (and for 0), exponent form
/// otherwise (`1e300`, `2.5e-7`); NaN and the infinities as `NaN`, `inf`, `-inf`.
pub fn num(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::num;

    #[test]
    fn moderate_values_are_plain_and_extreme_ones_in_exponent_form() {
        for (x, s) in [
            (0.001, "0.001"),
            (72.0, "72"),
            (-0.25, "-0.25"),
            (207e9, "207000000000"),
            (0.0, "0"),
            (1e300, "1e300"),
            (-1e300, "-1e300"),
            (1e15, "1e15"),
            (2.5e-7, "2.5e-7"),
            (f64::MAX, "1.7976931348623157e308"),
            (f64::NAN, "NaN"),
            (f64::NEG_INFINITY, "-inf"),
        ] {
            assert_eq!(num(x), s);
        }
    }
}
