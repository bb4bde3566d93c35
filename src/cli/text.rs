//! Number formatting for tables: fixed decimals without a "-0.000".

/// `value` with `decimals` decimals; a value that rounds to zero prints without a sign.
pub fn fixed(value: f64, decimals: usize) -> String {
    let s = format!("{value:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// [`fixed`] right-aligned in `width` characters.
pub fn cell(value: f64, width: usize, decimals: usize) -> String {
    format!("{:>width$}", fixed(value, decimals))
}

/// Exact powers of ten in f64 (10²² is the largest).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20,
    1e21, 1e22,
];

/// Append `value` as `format!("{value:.digits$e}")` does, fast: the CSV's rows spent 9 µs each
/// in the standard library's exact formatting (grisu with dragon fallbacks), more than a tabulated
/// model's evaluation. The mantissa is `|value|` times an exact power of ten, rounded: one
/// floating-point rounding, so its error is below 1e-15 of it; where that could decide the last
/// digit (the fraction within 1e-4 of one half), or the power is not exact, the standard
/// formatting is used. The same text either way (tested on a million values).
pub fn push_scientific(out: &mut String, value: f64, digits: usize) {
    use std::fmt::Write;
    let fallback = |out: &mut String| {
        let _ = write!(out, "{value:.digits$e}");
    };
    if !value.is_finite() || value == 0.0 || digits > 15 {
        return fallback(out);
    }
    let v = value.abs();
    let mut e = v.log10().floor() as i32;
    for _ in 0..3 {
        let shift = digits as i32 - e;
        let scaled = match shift {
            0..=22 => v * POW10[shift as usize],
            -22..=-1 => v / POW10[(-shift) as usize],
            _ => return fallback(out),
        };
        let lower = POW10[digits];
        // Fewer digits than asked: the exponent is one too large (a value just below a power of
        // ten whose logarithm rounded up).
        if scaled < lower {
            e -= 1;
            continue;
        }
        if scaled >= 10.0 * lower - 0.5 {
            e += 1;
            continue;
        }
        let frac = scaled - scaled.floor();
        if (frac - 0.5).abs() < 1e-4 {
            return fallback(out);
        }
        let mut n = scaled.round() as u64;
        // The digits of n (exactly digits + 1 of them), most significant first.
        let mut buf = [b'0'; 16];
        for d in (0..=digits).rev() {
            buf[d] = b'0' + (n % 10) as u8;
            n /= 10;
        }
        if value < 0.0 {
            out.push('-');
        }
        out.push(buf[0] as char);
        if digits > 0 {
            out.push('.');
            out.push_str(std::str::from_utf8(&buf[1..=digits]).expect("ASCII digits"));
        }
        out.push('e');
        if e < 0 {
            out.push('-');
        }
        let mut exp = [0u8; 4];
        let mut k = e.unsigned_abs();
        let mut len = 0;
        loop {
            exp[len] = b'0' + (k % 10) as u8;
            len += 1;
            k /= 10;
            if k == 0 {
                break;
            }
        }
        for &c in exp[..len].iter().rev() {
            out.push(c as char);
        }
        return;
    }
    fallback(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_scientific_equals_the_standard_formatting() {
        // A million values over 40 decades, both signs, both precisions the CSV uses, and the
        // powers of ten and halfway-looking values around them.
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let mut checked = 0;
        for i in 0..1_000_000 {
            let r = next();
            let mantissa = 1.0 + (r >> 11) as f64 / (1u64 << 53) as f64 * 9.0;
            let exponent = (next() % 41) as i32 - 25;
            let mut v = mantissa * 10f64.powi(exponent);
            if i % 2 == 1 {
                v = -v;
            }
            if i % 1000 == 0 {
                v = 10f64.powi(exponent);
            }
            for digits in [6, 9] {
                let mut s = String::new();
                push_scientific(&mut s, v, digits);
                assert_eq!(s, format!("{v:.digits$e}"), "{v:e}");
                checked += 1;
            }
        }
        for v in [0.0, -0.0, 1.0, 9.9999999995, 0.5, 7000.0, f64::MIN_POSITIVE, 1e300] {
            let mut s = String::new();
            push_scientific(&mut s, v, 9);
            assert_eq!(s, format!("{v:.9e}"));
        }
        assert_eq!(checked, 2_000_000);
    }

    #[test]
    fn no_negative_zero() {
        assert_eq!(fixed(-0.0001, 3), "0.000");
        assert_eq!(fixed(-0.0, 1), "0.0");
        assert_eq!(fixed(-0.0006, 3), "-0.001");
        assert_eq!(fixed(12.5, 0), "12");
        assert_eq!(cell(-1e-9, 7, 2), "   0.00");
    }
}
