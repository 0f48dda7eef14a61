//! Number formatting with Python's `format()` semantics, so that the files written here are
//! byte-identical to the ones the original Python generator wrote (and stay diff-friendly).
//!
//! Rust's `{:.N}` and `{:.Ne}` are correctly rounded like Python's `f` and `e`, so only the `g`
//! rules (choice of notation, trailing zeros, two-digit signed exponent) need writing out.

/// `format(v, ".{p}f")`.
pub(crate) fn fixed(v: f64, decimals: usize) -> String {
    format!("{v:.decimals$}")
}

/// `format(v, ".{p}g")` (and `format(v, "g")` with `precision = 6`).
pub(crate) fn general(v: f64, precision: usize) -> String {
    let p = precision.max(1);
    if v == 0.0 {
        return if v.is_sign_negative() { "-0" } else { "0" }.to_owned();
    }
    if !v.is_finite() {
        return if v.is_nan() {
            "nan".to_owned()
        } else if v > 0.0 {
            "inf".to_owned()
        } else {
            "-inf".to_owned()
        };
    }
    // The exponent after rounding to p significant digits decides the notation.
    let sci = format!("{v:.prec$e}", prec = p - 1);
    let (mantissa, exp) = sci.split_once('e').unwrap_or((&sci, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let p = i32::try_from(p).unwrap_or(i32::MAX);
    if -4 <= exp && exp < p {
        let decimals = usize::try_from(p - 1 - exp).unwrap_or(0);
        strip_zeros(&format!("{v:.decimals$}")).to_owned()
    } else {
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{}e{sign}{:02}", strip_zeros(mantissa), exp.abs())
    }
}

/// Python's `repr(float)` for the short constants quoted in source strings (`0.34`, `5.0`).
pub(crate) fn repr(v: f64) -> String {
    format!("{v:?}")
}

fn strip_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// A RON float literal: 12 significant digits (flat-plate inertias, Iyy = Ixx + Izz, stay
/// within 1e-12), always with a `.` so that it never parses as an integer; rounding noise
/// below 1e-12 (a moment that cancels by construction) is written as `0.0`.
pub(crate) fn ron_float(v: f64) -> String {
    if v.abs() < 1e-12 {
        return "0.0".to_owned();
    }
    let s = general(v, 12);
    if let Some((mant, ex)) = s.split_once('e') {
        let mant = if mant.contains('.') {
            mant.to_owned()
        } else {
            format!("{mant}.0")
        };
        let ex: i32 = ex.parse().unwrap_or(0);
        return format!("{mant}e{ex}");
    }
    if s.contains('.') { s } else { s + ".0" }
}

/// One CSV row as Python's `csv.writer` (minimal quoting, `\n` line ends) writes it.
pub(crate) fn csv_row(out: &mut String, fields: &[String]) {
    for (i, f) in fields.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        let quote = f.contains([',', '"', '\n', '\r']) || (fields.len() == 1 && f.is_empty());
        if quote {
            out.push('"');
            out.push_str(&f.replace('"', "\"\""));
            out.push('"');
        } else {
            out.push_str(f);
        }
    }
    out.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn general_matches_python() {
        // Expected strings are Python 3.11's format(v, ".6g") / format(v, ".12g").
        assert_eq!(general(1_014_000.0, 6), "1.014e+06");
        assert_eq!(general(104_800.0, 6), "104800");
        assert_eq!(general(0.16547, 6), "0.16547");
        assert_eq!(general(1.0e-5, 6), "1e-05");
        assert_eq!(general(0.000_123_456_7, 6), "0.000123457");
        assert_eq!(general(1200.0, 6), "1200");
        assert_eq!(general(123_456.5, 6), "123456");
        assert_eq!(general(999_999.5, 6), "1e+06");
        assert_eq!(general(-2.5, 6), "-2.5");
    }

    #[test]
    fn ron_float_is_a_float_literal() {
        assert_eq!(ron_float(1.0), "1.0");
        assert_eq!(ron_float(-9.81), "-9.81");
        assert_eq!(ron_float(1.0e6), "1000000.0");
        assert_eq!(ron_float(1.0e12), "1.0e12");
        assert_eq!(ron_float(2.5e-7), "2.5e-7");
        assert_eq!(ron_float(3e-13), "0.0");
        assert_eq!(ron_float(0.1 + 0.2), "0.3");
    }

    #[test]
    fn csv_quoting_is_minimal() {
        let mut s = String::new();
        csv_row(
            &mut s,
            &["a".into(), "b,c".into(), "say \"x\"".into(), String::new()],
        );
        assert_eq!(s, "a,\"b,c\",\"say \"\"x\"\"\",\n");
    }
}
