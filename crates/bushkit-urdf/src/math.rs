//! Roll-pitch-yaw, pose and number helpers shared by import and export.

use bushkit_model::ModelPose;

pub(crate) use bushkit_model::names::suggest;
pub(crate) use bushkit_model::{mat3_from_rows, mat3_rows, pose_from_xyz_rpy};

/// `xyz` and `rpy` of a pose (pitch in [−π/2, π/2]; near ±π/2 roll and yaw are coupled and the
/// split between them is arbitrary, the rotation is not).
pub(crate) fn xyz_rpy(p: &ModelPose) -> ([f64; 3], [f64; 3]) {
    (p.translation, p.rpy())
}

/// The shortest text that parses back to exactly `x`: plain decimal for ordinary magnitudes,
/// exponent notation for very small or very large ones (Rust's `{}` never uses an exponent and
/// would write `1e300` with 301 digits). A negative zero is written `0` (rotations such as
/// `rpy="0 -0 0"` only confuse readers; the value is the same).
pub(crate) fn num(x: f64) -> String {
    let x = if x == 0.0 { 0.0 } else { x };
    let a = x.abs();
    if a == 0.0 || (1e-5..1e16).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Three numbers separated by spaces.
pub(crate) fn num3(v: [f64; 3]) -> String {
    format!("{} {} {}", num(v[0]), num(v[1]), num(v[2]))
}

/// Escapes text for an XML attribute or element.
pub(crate) fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip() {
        for x in [
            0.0,
            -0.0,
            1.0,
            0.1,
            1.0 / 3.0,
            1e-20,
            6.02e23,
            -4.5e-7,
            1e300,
            f64::MIN_POSITIVE,
        ] {
            let s = num(x);
            assert_eq!(s.parse::<f64>().ok(), Some(x), "{s}");
        }
        assert_eq!(num(-0.0), "0");
        assert_eq!(num(1e5), "100000");
        assert_eq!(num(1e-20), "1e-20");
    }
}
