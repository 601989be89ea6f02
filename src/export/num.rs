//! Fast number formatting for the writers, byte for byte what `format!` writes for a float:
//! [`push`] as `{}` (`Display`), the shortest decimal that reads back as the same value, never
//! in exponent form; [`push_fixed`] as `{:.N}`, exactly N decimals.
//!
//! The shortest digits come from zmij (as in serde_json). zmij and `Display` pick the same
//! shortest digits except at an exact tie between two shortest candidates, where zmij takes
//! the even one and `Display` the one further from zero; that case is detected exactly (in
//! integers) and corrected. Anything zmij writes in exponent form, and any value the exact
//! check cannot handle, is written by `Display` itself.

use std::fmt::Write as _;

/// (mantissa, binary exponent) with `|x| = mantissa · 2^exponent` exactly.
fn parts(x: f64) -> (u64, i32) {
    let bits = x.to_bits();
    let exp = ((bits >> 52) & 0x7ff) as i32;
    let frac = bits & ((1 << 52) - 1);
    if exp == 0 {
        (frac, -1074)
    } else {
        (frac | (1 << 52), exp - 1075)
    }
}

/// Appends `x` as `Display` writes it.
pub fn push(out: &mut Vec<u8>, x: f64) {
    if x.is_finite() && fast(out, x) {
        return;
    }
    let mut s = String::new();
    // Writing into a String cannot fail.
    let _ = write!(s, "{x}");
    out.extend_from_slice(s.as_bytes());
}

/// Appends `x` from zmij's digits when they are `Display`'s; false (nothing appended) when
/// `Display` has to write it.
fn fast(out: &mut Vec<u8>, x: f64) -> bool {
    let mut buffer = zmij::Buffer::new();
    let s = buffer.format_finite(x).as_bytes();
    if s.contains(&b'e') {
        return false;
    }
    let s = s.strip_suffix(b".0").unwrap_or(s);
    // k fraction digits: |x| ≈ D / 10^k with D the digits read as an integer.
    let k = s
        .iter()
        .position(|&b| b == b'.')
        .map_or(0, |p| s.len() - p - 1);
    let (mantissa, exp) = parts(x);
    // |x| = odd · 2^-f has exactly f fraction digits, the last a 5; a tie, (10·D + 5) /
    // 10^(k+1), needs f = k + 1. Otherwise zmij's digits are Display's.
    let f = -(exp + mantissa.trailing_zeros() as i32);
    if mantissa == 0 || f != k as i32 + 1 {
        out.extend_from_slice(s);
        return true;
    }
    let digits = s
        .iter()
        .filter(|b| b.is_ascii_digit())
        .fold(0u128, |d, &b| {
            d.saturating_mul(10).saturating_add(u128::from(b - b'0'))
        });
    match is_tie(
        mantissa >> mantissa.trailing_zeros(),
        f as u32,
        digits,
        k as u32,
    ) {
        None => false,
        Some(false) => {
            out.extend_from_slice(s);
            true
        }
        Some(true) => {
            // The tie's other candidate, one unit up in the last digit: zmij took the even
            // one, so the last digit is at most 8 and nothing carries.
            let at = out.len();
            out.extend_from_slice(s);
            match out.last_mut() {
                Some(last) if last.is_ascii_digit() && *last < b'9' => {
                    *last += 1;
                    true
                }
                _ => {
                    out.truncate(at);
                    false
                }
            }
        }
    }
}

/// The most decimals [`push_fixed`] writes itself; more go through `format!`.
const MAX_FIXED_DECIMALS: usize = 9;

/// Appends `x` with exactly `decimals` fraction digits, as `format!("{x:.decimals$}")` writes
/// it (the exact binary value rounded half to even) except that a value which rounds to zero
/// has no minus sign: `-0.004` at two decimals is `0.00`, not `-0.00`.
pub fn push_fixed(out: &mut Vec<u8>, x: f64, decimals: usize) {
    match fixed_units(x, decimals) {
        Some(units) => push_units(out, x.is_sign_negative() && units > 0, units, decimals),
        None => {
            let mut s = String::new();
            // Writing into a String cannot fail.
            let _ = write!(s, "{x:.decimals$}");
            let zero = s.bytes().all(|b| matches!(b, b'-' | b'0' | b'.'));
            out.extend_from_slice(
                s.strip_prefix('-')
                    .filter(|_| zero)
                    .unwrap_or(&s)
                    .as_bytes(),
            );
        }
    }
}

/// [`push_fixed`] into a new string.
pub fn fixed(x: f64, decimals: usize) -> String {
    let mut out = Vec::with_capacity(24);
    push_fixed(&mut out, x, decimals);
    // Digits, sign and point only.
    String::from_utf8(out).unwrap_or_default()
}

/// |x| · 10^decimals rounded half to even, computed exactly from x's binary value; `None` when
/// x is not finite, too large for a u64 result, or wants more than [`MAX_FIXED_DECIMALS`].
fn fixed_units(x: f64, decimals: usize) -> Option<u64> {
    if !x.is_finite()
        || decimals > MAX_FIXED_DECIMALS
        || x.abs() >= 1e17 / 10f64.powi(decimals as i32)
    {
        return None;
    }
    let (mantissa, exp) = parts(x);
    // |x| · 10^d = mantissa · 10^d · 2^exp with mantissa < 2^53 and 10^d < 2^30: exact in u128.
    let scaled = u128::from(mantissa) * 10u128.pow(decimals as u32);
    if exp >= 0 {
        return u64::try_from(scaled << exp).ok();
    }
    let shift = exp.unsigned_abs();
    if shift >= 127 {
        // Below 2^(83 - 127): rounds to zero.
        return Some(0);
    }
    let whole = scaled >> shift;
    let rest = scaled & ((1u128 << shift) - 1);
    let half = 1u128 << (shift - 1);
    let up = rest > half || (rest == half && whole % 2 == 1);
    u64::try_from(whole + u128::from(up)).ok()
}

/// Appends `units` / 10^decimals with exactly `decimals` fraction digits, `-` first when
/// `negative`.
fn push_units(out: &mut Vec<u8>, negative: bool, units: u64, decimals: usize) {
    if negative {
        out.push(b'-');
    }
    let scale = 10u64.pow(decimals as u32);
    out.extend_from_slice(itoa::Buffer::new().format(units / scale).as_bytes());
    if decimals > 0 {
        out.push(b'.');
        let mut buffer = itoa::Buffer::new();
        let digits = buffer.format(units % scale).as_bytes();
        out.resize(out.len() + decimals - digits.len(), b'0');
        out.extend_from_slice(digits);
    }
}

/// Whether |x| = odd / 2^f equals (10·D + 5) / 10^(k+1), halfway between D / 10^k and
/// (D + 1) / 10^k; `None` when the integers would overflow.
fn is_tie(odd: u64, f: u32, digits: u128, k: u32) -> Option<bool> {
    let half = digits.checked_mul(10)?.checked_add(5)?;
    let left = half.checked_mul(1u128.checked_shl(f).filter(|_| f < 127)?)?;
    let right = u128::from(odd).checked_mul(10u128.checked_pow(k + 1)?)?;
    Some(left == right)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fast_f64(x: f64) -> String {
        let mut v = Vec::new();
        push(&mut v, x);
        String::from_utf8(v).expect("ascii")
    }

    #[test]
    fn ties_and_special_values_match_display() {
        // 2^50 + 1/4 lies halfway between the two shortest decimals that read back as it,
        // …624.2 and …624.3 (its neighbours are 1/4 away): Display takes the upper one, zmij
        // the even one.
        let two_50 = (1u64 << 50) as f64;
        for x in [two_50 + 0.25, two_50 + 0.75, -(two_50 + 1.25)] {
            assert_eq!(fast_f64(x), format!("{x}"), "{x:?}");
        }
        for x in [
            0.0_f64,
            -0.0,
            0.1,
            1.0 / 3.0,
            5e-324,
            1e16,
            123_456_789.125,
            -9_007_199_254_740_993.0,
            f64::MAX,
            f64::NEG_INFINITY,
        ] {
            assert_eq!(fast_f64(x), format!("{x}"), "{x:?}");
        }
    }

    /// `format!("{x:.d$}")` without the minus sign of a zero result.
    fn format_fixed(x: f64, d: usize) -> String {
        let s = format!("{x:.d$}");
        match s.strip_prefix('-') {
            Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_string(),
            _ => s,
        }
    }

    #[test]
    fn fixed_decimals_match_format_at_ties_and_edges() {
        // 0.125 and 2.5 are exact ties (to even: 0.12, 2); 0.15 is just below its tie and 0.35
        // just below, 1.005 just below; -0.004 rounds to an unsigned zero.
        let cases: [(f64, usize, &str); 12] = [
            (0.125, 2, "0.12"),
            (0.375, 2, "0.38"),
            (2.5, 0, "2"),
            (3.5, 0, "4"),
            (0.15, 1, "0.1"),
            (0.35, 1, "0.3"),
            (1.005, 2, "1.00"),
            (-0.004, 2, "0.00"),
            (-0.0, 3, "0.000"),
            (-12.3456, 3, "-12.346"),
            (99.96, 1, "100.0"),
            (5e-324, 4, "0.0000"),
        ];
        for (x, d, want) in cases {
            assert_eq!(fixed(x, d), want, "{x:?} at {d}");
            assert_eq!(fixed(x, d), format_fixed(x, d), "{x:?} at {d}");
        }
        for (x, d) in [
            (f64::NAN, 2),
            (f64::INFINITY, 1),
            (1e300, 2),
            (1.5, 12),
            (-7e16, 1),
        ] {
            assert_eq!(fixed(x, d), format_fixed(x, d), "{x:?} at {d}");
        }
    }

    #[test]
    fn fixed_decimals_match_format_over_a_spread() {
        // Values of the writers' sizes, their thousandths and halves (many exact ties), and raw
        // bit patterns, at every supported precision.
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        for _ in 0..100_000 {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let y = (state >> 11) as f64 / (1u64 << 53) as f64 * 20_000.0 - 10_000.0;
            let raw = f64::from_bits(state);
            let d = (state % 8) as usize;
            for v in [
                y,
                (y * 1000.0).round() / 1000.0,
                (y * 2.0).round() / 8.0,
                raw,
            ] {
                assert_eq!(fixed(v, d), format_fixed(v, d), "{v:?} at {d}");
            }
        }
    }

    #[test]
    fn a_spread_of_f64_values_match_display() {
        // Quarters between 2^50 and 2^51, where every odd quarter is a tie, and f64 patterns
        // from a fixed LCG.
        for k in (0..4_000_000_u64).step_by(97) {
            let x = (1u64 << 50) as f64 + k as f64 * 0.25;
            assert_eq!(fast_f64(x), format!("{x}"), "{x:?}");
        }
        let mut state = 0x853c_49e6_748f_ea9b_u64;
        for _ in 0..200_000 {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            // Mostly values of the size the writers see: a few mm to tens of metres.
            let x = f64::from_bits(state);
            let y = (state >> 11) as f64 / (1u64 << 53) as f64 * 20_000.0 - 10_000.0;
            let z = (y * 1000.0).round() / 1000.0;
            for v in [x, y, z] {
                assert_eq!(fast_f64(v), format!("{v}"), "{v:?}");
            }
        }
    }
}
