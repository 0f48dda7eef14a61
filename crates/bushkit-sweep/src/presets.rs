//! Presets and small helpers: the paper's sweep, frequency lists, peak picking.

use bushkit_modal::Axis;

use crate::error::SweepError;

/// The paper's transmissibility preset (Valentini & Pennestrì 2016, §5): 40 frequencies equally
/// spaced over 0–20 Hz (0.5 Hz spacing, 0.5 … 20 Hz), input acceleration amplitude 1.15 m/s²
/// (the A(8) exposure limit value of Directive 2002/44/EC) at the ground under the buttocks,
/// output at the head centre of mass, channels x, y, z (input and output on the same channel).
#[derive(Clone, Debug, PartialEq)]
pub struct PaperPreset {
    /// Input body.
    pub input: String,
    /// Output body.
    pub output: String,
    /// Amplitude [m/s²].
    pub amplitude: f64,
    /// Frequencies \[Hz\].
    pub freqs_hz: Vec<f64>,
    /// Channels swept.
    pub channels: Vec<Axis>,
}

impl Default for PaperPreset {
    fn default() -> Self {
        Self {
            input: "ground".into(),
            output: "head".into(),
            amplitude: 1.15,
            freqs_hz: (1..=40).map(|i| 0.5 * i as f64).collect(),
            channels: vec![Axis::X, Axis::Y, Axis::Z],
        }
    }
}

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
