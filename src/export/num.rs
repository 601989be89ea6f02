//! Fast number formatting for the writers, byte for byte what `{}` (`Display`) writes for a
//! float: the shortest decimal that reads back as the same value, never in exponent form.
//!
//! The shortest digits come from zmij (as in serde_json). zmij and `Display` pick the same
//! shortest digits except at an exact tie between two shortest candidates, where zmij takes
//! the even one and `Display` the one further from zero; that case is detected exactly (in
//! integers) and corrected. Anything zmij writes in exponent form, and any value the exact
//! check cannot handle, is written by `Display` itself.

use std::fmt::Write as _;

/// A float the writers format: `f32` or `f64`.
pub trait Real: Copy + std::fmt::Display + zmij::Float {
    /// (mantissa, binary exponent) with `|x| = mantissa · 2^exponent` exactly.
    fn parts(self) -> (u64, i32);
    /// Whether `self` is finite.
    fn finite(self) -> bool;
}

impl Real for f64 {
    fn parts(self) -> (u64, i32) {
        let bits = self.to_bits();
        let exp = ((bits >> 52) & 0x7ff) as i32;
        let frac = bits & ((1 << 52) - 1);
        if exp == 0 {
            (frac, -1074)
        } else {
            (frac | (1 << 52), exp - 1075)
        }
    }

    fn finite(self) -> bool {
        self.is_finite()
    }
}

impl Real for f32 {
    fn parts(self) -> (u64, i32) {
        let bits = self.to_bits();
        let exp = ((bits >> 23) & 0xff) as i32;
        let frac = u64::from(bits & ((1 << 23) - 1));
        if exp == 0 {
            (frac, -149)
        } else {
            (frac | (1 << 23), exp - 150)
        }
    }

    fn finite(self) -> bool {
        self.is_finite()
    }
}

/// Appends `x` as `Display` writes it.
pub fn push<T: Real>(out: &mut Vec<u8>, x: T) {
    if x.finite() && fast(out, x) {
        return;
    }
    let mut s = String::new();
    // Writing into a String cannot fail.
    let _ = write!(s, "{x}");
    out.extend_from_slice(s.as_bytes());
}

/// Appends `x` from zmij's digits when they are `Display`'s; false (nothing appended) when
/// `Display` has to write it.
fn fast<T: Real>(out: &mut Vec<u8>, x: T) -> bool {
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
    let (mantissa, exp) = x.parts();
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

    fn fast_f32(x: f32) -> String {
        let mut v = Vec::new();
        push(&mut v, x);
        String::from_utf8(v).expect("ascii")
    }

    fn fast_f64(x: f64) -> String {
        let mut v = Vec::new();
        push(&mut v, x);
        String::from_utf8(v).expect("ascii")
    }

    #[test]
    fn ties_and_special_values_match_display() {
        // 0.423828125 is an f32: 0.42382812 and 0.42382813 are equally near, Display takes
        // the upper one, zmij the even one.
        for x in [
            0.423_828_13_f32,
            0.0,
            -0.0,
            1.0,
            -2.5,
            100.0,
            1e-7,
            3.4e38,
            f32::MIN_POSITIVE,
            f32::NAN,
            f32::INFINITY,
            1190.5513,
        ] {
            assert_eq!(fast_f32(x), format!("{x}"), "{x:?}");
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

    #[test]
    fn a_spread_of_f32_and_f64_values_match_display() {
        // Every 4099th f32 bit pattern, and f64 patterns from a fixed LCG.
        for bits in (0..u32::MAX).step_by(4099) {
            let x = f32::from_bits(bits);
            assert_eq!(fast_f32(x), format!("{x}"), "{bits:#x}");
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
