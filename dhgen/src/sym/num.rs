//! Exact rational numbers: the coefficients of every symbolic expression.
//!
//! Numbers written in a robot file (`0.4318`, `1e-3`, `3/7`) are read as exact rationals, so
//! products and sums of lengths never round; conversion to `f64` happens only at the end, in
//! evaluation and in emitted code, and is correctly rounded.

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::fmt;

/// An exact rational number.
pub type Rat = BigRational;

/// The rational `n`.
pub fn int(n: i64) -> Rat {
    Rat::from_integer(BigInt::from(n))
}

/// The rational `n / d` (`d` must not be zero).
pub fn ratio(n: i64, d: i64) -> Rat {
    assert!(d != 0, "ratio with a zero denominator");
    Rat::new(BigInt::from(n), BigInt::from(d))
}

/// Parses a decimal literal (`12`, `0.4318`, `1.5e-3`, `2E+4`, `1_000.5`) exactly.
///
/// Returns `None` when the text is not such a literal, or when its exponent is so large
/// (beyond ±400) that no `f64` could hold the value anyway.
pub fn parse_decimal(text: &str) -> Option<Rat> {
    let text: String = text.chars().filter(|&c| c != '_').collect();
    let (negative, body) = match text.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, text.strip_prefix('+').unwrap_or(&text)),
    };
    let (mantissa, exponent) = match body.find(['e', 'E']) {
        Some(i) => {
            let exp: i64 = body[i + 1..].parse().ok()?;
            (&body[..i], exp)
        }
        None => (body, 0),
    };
    let (int_part, frac_part) = match mantissa.find('.') {
        Some(i) => (&mantissa[..i], &mantissa[i + 1..]),
        None => (mantissa, ""),
    };
    if int_part.is_empty() && frac_part.is_empty() {
        return None;
    }
    if !int_part.bytes().all(|b| b.is_ascii_digit()) || !frac_part.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let digits = format!("{int_part}{frac_part}");
    let mut value: BigInt = digits.parse().ok()?;
    let exp = exponent.checked_sub(i64::try_from(frac_part.len()).ok()?)?;
    if !(-400..=400).contains(&exp) {
        return None;
    }
    if negative {
        value = -value;
    }
    let ten = BigInt::from(10);
    let scale = num_traits::pow(ten, usize::try_from(exp.unsigned_abs()).ok()?);
    Some(if exp >= 0 { Rat::from_integer(value * scale) } else { Rat::new(value, scale) })
}

/// The `f64` nearest to `r` (correctly rounded), or an infinity when `r` is out of range.
pub fn to_f64(r: &Rat) -> f64 {
    let (n, d) = (r.numer(), r.denom());
    // Exact operands make the one IEEE division correctly rounded.
    const EXACT: u64 = 1 << 53;
    if let (Some(ni), Some(di)) = (n.to_i64(), d.to_i64())
        && ni.unsigned_abs() <= EXACT
        && di.unsigned_abs() <= EXACT
    {
        return ni as f64 / di as f64;
    }
    // Otherwise: 40 significant digits, then Rust's correctly rounded decimal parser.
    let negative = n.is_negative();
    let n = n.abs();
    let digits_n = n.to_string().len() as i64;
    let digits_d = d.to_string().len() as i64;
    let shift = 40 - (digits_n - digits_d);
    let ten = BigInt::from(10);
    let scaled = if shift >= 0 {
        (n * num_traits::pow(ten, shift as usize)).div_floor(d)
    } else {
        n.div_floor(&(d * num_traits::pow(ten, (-shift) as usize)))
    };
    let text = format!("{}{}e{}", if negative { "-" } else { "" }, scaled, -shift);
    text.parse().unwrap_or(if negative { f64::NEG_INFINITY } else { f64::INFINITY })
}

/// Whether `r` is an integer.
pub fn is_integer(r: &Rat) -> bool {
    r.denom().is_one()
}

/// Writes `r` as a terminating decimal when it has one (`0.4318`, `-3`), else as `n/d`.
pub struct Decimal<'a>(pub &'a Rat);

impl fmt::Display for Decimal<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let r = self.0;
        if r.is_integer() {
            return write!(f, "{}", r.numer());
        }
        // den = 2^a 5^b terminates after max(a, b) digits.
        let mut d = r.denom().clone();
        let (two, five) = (BigInt::from(2), BigInt::from(5));
        let (mut a, mut b) = (0usize, 0usize);
        while (&d % &two).is_zero() {
            d /= &two;
            a += 1;
        }
        while (&d % &five).is_zero() {
            d /= &five;
            b += 1;
        }
        if !d.is_one() || a.max(b) > 40 {
            return write!(f, "{}/{}", r.numer(), r.denom());
        }
        let places = a.max(b);
        let scaled = (r * Rat::from_integer(num_traits::pow(BigInt::from(10), places))).to_integer();
        let negative = scaled.is_negative();
        let digits = scaled.abs().to_string();
        let digits = if digits.len() <= places {
            format!("{}{}", "0".repeat(places + 1 - digits.len()), digits)
        } else {
            digits
        };
        let (ip, fp) = digits.split_at(digits.len() - places);
        write!(f, "{}{}.{}", if negative { "-" } else { "" }, ip, fp)
    }
}

/// Zero.
pub fn zero() -> Rat {
    Rat::zero()
}

/// One.
pub fn one() -> Rat {
    Rat::one()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_are_exact() {
        assert_eq!(parse_decimal("0.4318"), Some(ratio(4318, 10000)));
        assert_eq!(parse_decimal("-1.5e-3"), Some(ratio(-15, 10000)));
        assert_eq!(parse_decimal("2E+2"), Some(int(200)));
        assert_eq!(parse_decimal("1_000.5"), Some(ratio(2001, 2)));
        assert_eq!(parse_decimal(".5"), Some(ratio(1, 2)));
        assert_eq!(parse_decimal("5."), Some(int(5)));
        assert_eq!(parse_decimal("1e999"), None);
        assert_eq!(parse_decimal("abc"), None);
        assert_eq!(parse_decimal("."), None);
        assert_eq!(parse_decimal("1e"), None);
    }

    #[test]
    fn conversion_is_correctly_rounded() {
        for text in ["0.1", "0.4318", "0.15005", "1e-9", "123456789.123456789", "1e300", "-2.5e-310"] {
            let r = parse_decimal(text).unwrap();
            assert_eq!(to_f64(&r), text.parse::<f64>().unwrap(), "{text}");
        }
        assert_eq!(to_f64(&ratio(1, 3)), 1.0 / 3.0);
    }

    #[test]
    fn decimal_display() {
        let show = |r: Rat| Decimal(&r).to_string();
        assert_eq!(show(ratio(4318, 10000)), "0.4318");
        assert_eq!(show(ratio(-1, 2)), "-0.5");
        assert_eq!(show(ratio(1, 3)), "1/3");
        assert_eq!(show(int(-7)), "-7");
        assert_eq!(show(ratio(1, 1000)), "0.001");
    }
}
