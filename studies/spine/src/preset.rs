//! The paper's transmissibility preset.

use bushkit_modal::Axis;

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
            freqs_hz: (1..=40).map(|i| 0.5 * f64::from(i)).collect(),
            channels: vec![Axis::X, Axis::Y, Axis::Z],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forty_points_half_a_hertz_apart() {
        let p = PaperPreset::default();
        assert_eq!(p.freqs_hz.len(), 40);
        assert_eq!((p.freqs_hz[0], p.freqs_hz[39]), (0.5, 20.0));
        assert!(p.freqs_hz.windows(2).all(|w| (w[1] - w[0] - 0.5).abs() < 1e-12));
    }
}
