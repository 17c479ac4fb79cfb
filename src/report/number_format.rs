//! Fixed-precision float formatting into a byte buffer without a `String` per value:
//! `fixed6` prints digit for digit what `format!("{v:.6}")` prints; `sci9` prints C's `%.9e`
//! (`1.551278627e-02`, `3.627898218e+00`: a signed exponent of at least two digits, the form
//! spreadsheets, numpy and MATLAB write), with the digits of `format!("{v:.9e}")`.
//!
//! The fast path scales |v| by a power of ten that is exact in binary (10ᵏ, k ≤ 22), so the
//! scaled value carries one rounding (relative error ≤ 2⁻⁵³), and rounds it to an integer. That
//! integer is the correctly rounded one whenever the scaled value is farther from a half-way
//! point than its error bound; otherwise (and for non-finite, huge or tiny values) the digits
//! come from the standard library's exact formatter, so every value prints as `format!` does.

use std::io::Write;

/// 10⁰ … 10²², all exact in binary64.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// The digits of integer `m` into `out`, `width` of them with leading zeros.
fn digits(out: &mut Vec<u8>, mut m: u64, width: usize) {
    let mut buf = [b'0'; 20];
    let mut i = buf.len();
    while m > 0 {
        i -= 1;
        buf[i] = b'0' + (m % 10) as u8;
        m /= 10;
    }
    // the leading zeros are already in `buf`
    i = i.min(buf.len() - width);
    out.extend_from_slice(&buf[i..]);
}

/// `round(x)` when x (≥ 0, with absolute error ≤ `err`) is surely on one side of a half.
fn sure_round(x: f64, err: f64) -> Option<u64> {
    let r = x.round();
    ((x - x.floor() - 0.5).abs() > err).then_some(r as u64)
}

/// `{v}`: Rust's shortest round-trip form.
pub fn plain(out: &mut Vec<u8>, v: f64) {
    let _ = write!(out, "{v}");
}

/// CSV records appended to `out` (the header the csv crate wrote): `rows` records of `cols`
/// cells, `cell(row, column, out)` writing each; no number needs quoting, and a record of one
/// empty field is written `""`, as the csv crate writes it.
pub fn csv_records(
    mut out: Vec<u8>,
    rows: usize,
    cols: usize,
    cell: impl Fn(usize, usize, &mut Vec<u8>),
) -> Vec<u8> {
    out.reserve(rows * cols * 16);
    for i in 0..rows {
        let start = out.len();
        for k in 0..cols {
            if k > 0 {
                out.push(b',');
            }
            cell(i, k, &mut out);
        }
        if out.len() == start {
            out.extend_from_slice(b"\"\"");
        }
        out.push(b'\n');
    }
    out
}

/// `{v:.6}`: six decimals.
pub fn fixed6(out: &mut Vec<u8>, v: f64) {
    let a = v.abs();
    // |v| < 1e9: the scaled value x is below 1e15, its error below x 2⁻⁵³
    if a < 1e9 {
        let x = a * 1e6;
        if let Some(m) = sure_round(x, x * 2.5e-16) {
            if v.is_sign_negative() {
                out.push(b'-');
            }
            digits(out, m / 1_000_000, 1);
            out.push(b'.');
            digits(out, m % 1_000_000, 6);
            return;
        }
    }
    let _ = write!(out, "{v:.6}");
}

/// `%.9e`: ten significant digits, `d.ddddddddde±XX`.
pub fn sci9(out: &mut Vec<u8>, v: f64) {
    let a = v.abs();
    if v.is_sign_negative() && !v.is_nan() {
        out.push(b'-');
    }
    let (m, e) = if a == 0.0 {
        (0, 0)
    } else if let Some(me) = sci9_digits(a) {
        me
    } else if a.is_finite() {
        // the standard library's exact digits, `d.ddddddddde<exponent>`
        let s = format!("{a:.9e}");
        let (mant, exp) = s.split_once('e').unwrap_or((&s, "0"));
        let m = mant.replace('.', "").parse().unwrap_or(0);
        (m, exp.parse().unwrap_or(0))
    } else {
        let _ = write!(out, "{a}");
        return;
    };
    digits(out, m / 1_000_000_000, 1);
    out.push(b'.');
    digits(out, m % 1_000_000_000, 9);
    out.push(b'e');
    out.push(if e < 0 { b'-' } else { b'+' });
    digits(out, e.unsigned_abs() as u64, 2);
}

/// C's `%.<prec>e` as a `String` (`1.234568e-03`), for the small tables written cell by cell.
pub fn c_sci(v: f64, prec: usize) -> String {
    let s = format!("{v:.prec$e}");
    match s.split_once('e') {
        Some((mant, exp)) => {
            let e: i32 = exp.parse().unwrap_or(0);
            let sign = if e < 0 { '-' } else { '+' };
            format!("{mant}e{sign}{:02}", e.unsigned_abs())
        }
        None => s,
    }
}

/// The ten digits m ∈ [10⁹, 10¹⁰) and the exponent of finite a > 0, when sure.
fn sci9_digits(a: f64) -> Option<(u64, i32)> {
    if !a.is_normal() {
        return None;
    }
    // floor(log10 a) from the binary exponent: e₂ log₁₀2 is at most 0.302 below log₁₀ a, so the
    // estimate is exact or one low (the loop below corrects it)
    let e2 = ((a.to_bits() >> 52) & 0x7ff) as i32 - 1023;
    let mut e = (f64::from(e2) * std::f64::consts::LOG10_2).floor() as i32;
    for _ in 0..2 {
        // scaled = a 10^(9 − e) by exact powers of ten: one rounding, two beyond 10²²
        let k = 9 - e;
        let scaled = match k {
            0..=22 => a * POW10[k as usize],
            23..=44 => a * 1e22 * POW10[(k - 22) as usize],
            -22..=-1 => a / POW10[(-k) as usize],
            -44..=-23 => a / 1e22 / POW10[(-k - 22) as usize],
            _ => return None,
        };
        if scaled < 1e9 {
            e -= 1;
            continue;
        }
        if scaled >= 1e10 {
            e += 1;
            continue;
        }
        // error ≤ 2 · 1e10 · 2⁻⁵³ ≈ 2.2e-6
        let m = sure_round(scaled, 1e-5)?;
        return Some(if m >= 10_000_000_000 {
            (m / 10, e + 1)
        } else {
            (m, e)
        });
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_what_c_writes() {
        for (v, c) in [
            (3.627898218, "3.627898218e+00"),
            (0.01551278627, "1.551278627e-02"),
            (-631249.4175, "-6.312494175e+05"),
            (0.0, "0.000000000e+00"),
            (1e-300, "1.000000000e-300"),
        ] {
            let mut b = Vec::new();
            sci9(&mut b, v);
            assert_eq!(String::from_utf8(b).unwrap(), c);
        }
    }

    fn check(v: f64) {
        let (mut a, mut b) = (Vec::new(), Vec::new());
        fixed6(&mut a, v);
        sci9(&mut b, v);
        assert_eq!(String::from_utf8(a).unwrap(), format!("{v:.6}"), "{v:e}");
        assert_eq!(String::from_utf8(b).unwrap(), c_sci(v, 9), "{v:e}");
    }

    /// The standard library's digits for edge cases and a million values spread over the
    /// exponents responses take, including exact decimal ties of the sixth decimal.
    #[test]
    fn prints_what_format_prints() {
        for v in [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            1e-7,
            -1e-7,
            0.0000005,
            0.0000015,
            0.0000025,
            2.5e-6,
            9.9999999995,
            9.99999999949,
            999999.9999995,
            1e9,
            1e15,
            1e300,
            1e-300,
            5e-324,
            f64::NAN,
            f64::INFINITY,
            -f64::INFINITY,
            f64::MAX,
            f64::MIN_POSITIVE,
            0.012307981961110253,
            518262.3782051932,
            1.0 / 3.0,
        ] {
            check(v);
        }
        // a fixed pseudo-random sequence (xorshift), mantissas and exponents
        let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
        for i in 0..1_000_000u64 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let mant = 1.0 + (s >> 11) as f64 / (1u64 << 53) as f64;
            let e = (s % 50) as i32 - 30;
            let v = mant * 10f64.powi(e) * if s & 1 == 0 { 1.0 } else { -1.0 };
            check(v);
            // times on a millisecond grid, and values at the sixth decimal's half-way points
            check(i as f64 * 0.001);
            check((i as f64 + 0.5) * 1e-6);
        }
    }
}
