//! Numbers for people: fixed-point with a given number of decimals, but in exponent form when
//! the number is huge, so that a text never holds a 300-digit integer.

use std::fmt;

/// Magnitude from which [`Fixed`] writes a number in exponent form: a billion, beyond anything
/// a launch (metres, seconds, kilograms, pascals) gives in fixed point with its decimals.
pub const EXPONENT_FROM: f64 = 1e9;

/// `x` to `decimals` places (`{x:.decimals$}`), or, when |x| ≥ [`EXPONENT_FROM`], with six
/// decimals in exponent form (`1.000000e308`); NaN and infinities as Rust writes them, and a
/// number that rounds to zero without a sign. Width and alignment of the format string apply
/// to the whole number.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fixed(pub f64, pub usize);

impl fmt::Display for Fixed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Fixed(x, decimals) = *self;
        let text = if x.is_finite() && x.abs() >= EXPONENT_FROM {
            format!("{x:.6e}")
        } else {
            format!("{x:.decimals$}")
        };
        // A number that rounds to zero is written without a sign ("-0.000" reads as an error).
        let unsigned = text
            .strip_prefix('-')
            .filter(|t| t.bytes().all(|b| b == b'0' || b == b'.'));
        f.pad(unsigned.unwrap_or(&text))
    }
}

/// [`Fixed`] as a string.
pub fn fixed(x: f64, decimals: usize) -> String {
    Fixed(x, decimals).to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ordinary_numbers_keep_their_decimals() {
        assert_eq!(fixed(546.17465, 3), "546.175");
        assert_eq!(fixed(-6356.75, 3), "-6356.750");
        assert_eq!(fixed(999_999_999.4, 1), "999999999.4");
        assert_eq!(format!("{:>9}", Fixed(0.0, 3)), "    0.000");
        assert_eq!(fixed(-4e-8, 3), "0.000");
        assert_eq!(fixed(-0.0, 1), "0.0");
        assert_eq!(fixed(-0.0004, 4), "-0.0004");
    }

    #[test]
    fn huge_numbers_are_written_with_an_exponent() {
        assert_eq!(fixed(1e308, 3), "1.000000e308");
        assert_eq!(fixed(-1.5e9, 6), "-1.500000e9");
        assert_eq!(fixed(1e9, 0), "1.000000e9");
        // A 1e308 written in fixed point has 309 digits; in exponent form it reads back.
        assert_eq!(fixed(1e308, 3).parse::<f64>().unwrap(), 1e308);
        assert!(fixed(f64::MAX, 6).len() < 20);
    }

    #[test]
    fn non_finite_numbers_are_named() {
        assert_eq!(fixed(f64::NAN, 3), "NaN");
        assert_eq!(fixed(f64::INFINITY, 3), "inf");
    }
}
