//! Bushing-axis tilt from a natural cubic spline through the bushing centres (paper §2).

/// dv/ds at the knots of the natural cubic spline through (s_i, v_i) (M_0 = M_n = 0).
fn natural_spline_slopes(s: &[f64], v: &[f64]) -> Vec<f64> {
    let n = s.len() - 1;
    let h: Vec<f64> = (0..n).map(|i| s[i + 1] - s[i]).collect();
    // Tridiagonal system for the second derivatives M_1..M_{n-1}.
    let mut a = vec![0.0; n + 1];
    let mut b = vec![1.0; n + 1];
    let mut c = vec![0.0; n + 1];
    let mut d = vec![0.0; n + 1];
    for i in 1..n {
        a[i] = h[i - 1];
        b[i] = 2.0 * (h[i - 1] + h[i]);
        c[i] = h[i];
        d[i] = 6.0 * ((v[i + 1] - v[i]) / h[i] - (v[i] - v[i - 1]) / h[i - 1]);
    }
    // Thomas algorithm, forward sweep over every row (the last one is the identity row).
    for i in 1..=n {
        let w = a[i] / b[i - 1];
        b[i] -= w * c[i - 1];
        d[i] -= w * d[i - 1];
    }
    let mut m = vec![0.0; n + 1];
    m[n] = d[n] / b[n];
    for i in (0..n).rev() {
        m[i] = (d[i] - c[i] * m[i + 1]) / b[i];
    }
    let mut slopes: Vec<f64> = (0..n)
        .map(|i| (v[i + 1] - v[i]) / h[i] - h[i] * (2.0 * m[i] + m[i + 1]) / 6.0)
        .collect();
    slopes.push((v[n] - v[n - 1]) / h[n - 1] + h[n - 1] * (m[n - 1] + 2.0 * m[n]) / 6.0);
    slopes
}

/// Tilt φ about x \[rad\] of the curve tangent at each point `(y, z)` \[m\], bottom to top.
///
/// The curve is a natural cubic spline through all points, parameterised by chord length;
/// φ = atan2(dz/ds, dy/ds), so the bushing y axis (0, cos φ, sin φ) is the unit tangent,
/// pointing up. Needs at least two distinct points.
pub(crate) fn tangent_tilts(points: &[[f64; 2]]) -> Vec<f64> {
    let mut s = vec![0.0];
    for i in 1..points.len() {
        let last = s[s.len() - 1];
        s.push(last + (points[i][0] - points[i - 1][0]).hypot(points[i][1] - points[i - 1][1]));
    }
    let y: Vec<f64> = points.iter().map(|p| p[0]).collect();
    let z: Vec<f64> = points.iter().map(|p| p[1]).collect();
    let dy = natural_spline_slopes(&s, &y);
    let dz = natural_spline_slopes(&s, &z);
    dz.iter().zip(&dy).map(|(dz, dy)| dz.atan2(*dy)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_straight_line_has_its_own_tilt() {
        let pts: Vec<[f64; 2]> = (0..6)
            .map(|i| [0.1 * f64::from(i), 0.05 * f64::from(i)])
            .collect();
        for phi in tangent_tilts(&pts) {
            assert!((phi - 0.5_f64.atan()).abs() < 1e-12, "{phi}");
        }
    }

    #[test]
    fn a_circle_arc_has_tangents_close_to_the_circle() {
        // Points on a circle of radius 1 about (0, -1): tangent tilt at angle t is -t.
        let pts: Vec<[f64; 2]> = (0..21)
            .map(|i| {
                let t = -0.5 + 0.05 * f64::from(i);
                [t.sin(), t.cos() - 1.0]
            })
            .collect();
        let phis = tangent_tilts(&pts);
        // Interior knots: the natural end conditions only disturb the ends.
        for i in 5..16 {
            let t = -0.5 + 0.05 * f64::from(u32::try_from(i).unwrap_or(0));
            assert!((phis[i] + t).abs() < 1e-4, "knot {i}: {} vs {}", phis[i], -t);
        }
    }
}
