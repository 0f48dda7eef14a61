//! Frequency lists and peak picking.

use crate::error::SweepError;

/// Parse `start:stop:step` (inclusive) or `f1,f2,...` \[Hz\].
pub fn parse_freqs(s: &str) -> Result<Vec<f64>, SweepError> {
    let bad = || SweepError::BadFrequencyList(s.to_string());
    let parts: Vec<&str> = s.split(':').collect();
    let out: Vec<f64> = if parts.len() == 3 {
        let n: Vec<f64> = parts
            .iter()
            .map(|p| p.trim().parse::<f64>().map_err(|_| bad()))
            .collect::<Result<_, _>>()?;
        let (a, b, step) = (n[0], n[1], n[2]);
        if !(step > 0.0 && b >= a && a > 0.0) {
            return Err(bad());
        }
        let count = ((b - a) / step + 1e-9).floor() as usize + 1;
        (0..count).map(|i| a + step * i as f64).collect()
    } else {
        s.split(',')
            .map(|p| p.trim().parse::<f64>().map_err(|_| bad()))
            .collect::<Result<_, _>>()?
    };
    if out.is_empty() || out.iter().any(|f| !(f.is_finite() && *f > 0.0)) {
        return Err(bad());
    }
    Ok(out)
}

/// Local maxima of a sampled curve `(x, y)`: interior points higher than both neighbours
/// (plateaus count once), sorted by x.
pub fn peaks(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for i in 1..points.len().saturating_sub(1) {
        let (l, c, r) = (points[i - 1].1, points[i].1, points[i + 1].1);
        if c > l && c >= r {
            out.push(points[i]);
        }
    }
    out
}
