//! The ISO 2631-1 axes in the model's frame and the synthetic tractor floor spectrum
//! (docs/seat.md §4).

use anyhow::Result;
use bushkit_iso2631::{THIRD_OCTAVE_NOMINAL_HZ, Weighting, weighted_rms_from_spectrum};
use bushkit_modal::Axis;

/// One basicentric axis of ISO 2631-1 (Figure 1) and the model axis it is.
#[derive(Clone, Copy, Debug)]
pub struct IsoAxis {
    /// `x` fore-aft, `y` lateral, `z` vertical.
    pub iso: &'static str,
    /// The model's axis (model x lateral, y up, z forward).
    pub model: Axis,
    /// `Wd` horizontal, `Wk` vertical (seat surface, health).
    pub weighting: Weighting,
    /// In words.
    pub label: &'static str,
}

/// ISO x (fore-aft), y (lateral), z (vertical), in this order everywhere in the study.
pub const ISO_AXES: [IsoAxis; 3] = [
    IsoAxis {
        iso: "x",
        model: Axis::Z,
        weighting: Weighting::Wd,
        label: "fore-aft",
    },
    IsoAxis {
        iso: "y",
        model: Axis::X,
        weighting: Weighting::Wd,
        label: "lateral",
    },
    IsoAxis {
        iso: "z",
        model: Axis::Y,
        weighting: Weighting::Wk,
        label: "vertical",
    },
];

/// The floor spectrum of one axis: a band-limited random vibration shaped by one vehicle mode.
#[derive(Clone, Copy, Debug)]
pub struct FloorAxis {
    /// Frequency of the vehicle mode that dominates the axis \[Hz\].
    pub peak_hz: f64,
    /// Its damping ratio.
    pub zeta: f64,
    /// The axis' weighted r.m.s. the spectrum is scaled to [m/s²] (`Wd` for x and y, `Wk` for z).
    pub a_w_m_s2: f64,
}

/// The floor, per ISO axis x (fore-aft, pitch), y (lateral, roll), z (vertical, tyre bounce).
/// Synthetic, chosen to resemble tractor field work (docs/seat.md §4): roll of a tractor on its
/// tyres near 1.5–1.9 Hz, pitch near 2 Hz, bounce near 3 Hz, weighted levels of the order that
/// field measurements on tractors report (0.5–1.5 m/s²). Not a measurement.
pub const FLOOR_AXES: [FloorAxis; 3] = [
    FloorAxis {
        peak_hz: 2.0,
        zeta: 0.3,
        a_w_m_s2: 0.55,
    },
    FloorAxis {
        peak_hz: 1.7,
        zeta: 0.3,
        a_w_m_s2: 0.65,
    },
    FloorAxis {
        peak_hz: 3.0,
        zeta: 0.3,
        a_w_m_s2: 1.0,
    },
];

/// Bands of the floor spectrum: ISO 2631-1's nominal one-third-octave centres, 0.5–80 Hz.
pub fn bands() -> Vec<f64> {
    THIRD_OCTAVE_NOMINAL_HZ
        .iter()
        .copied()
        .filter(|f| (0.5..=80.0).contains(f))
        .collect()
}

/// Unscaled acceleration PSD of the floor [(m/s²)²/Hz, up to a factor]: white noise through the
/// vehicle mode (the base-excitation transmissibility of a damped oscillator, squared),
/// band-limited by second-order Butterworth filters at 0.5 Hz (high-pass: the vehicle does not
/// drift) and 20 Hz (low-pass: tyres and cab mounts filter the engine and the track).
fn floor_psd_shape(f: f64, axis: &FloorAxis) -> f64 {
    let r = f / axis.peak_hz;
    let two_zr = 2.0 * axis.zeta * r;
    let mode = (1.0 + two_zr * two_zr) / ((1.0 - r * r).powi(2) + two_zr * two_zr);
    let (f_hp, f_lp) = (0.5, 20.0);
    let high_pass = (f / f_hp).powi(4) / (1.0 + (f / f_hp).powi(4));
    let low_pass = 1.0 / (1.0 + (f / f_lp).powi(4));
    mode * high_pass * low_pass
}

/// The floor spectrum per ISO axis (x, y, z): r.m.s. acceleration per one-third-octave band
/// `(centre Hz, m/s²)`, the PSD shape integrated over each band (`a² ≈ G(f_c)·Δf`, Δf = 0.2316·f_c)
/// and scaled so that each axis has its target weighted r.m.s.
///
/// # Errors
/// The weighting's, for a band outside its range.
pub fn floor_spectrum() -> Result<[Vec<(f64, f64)>; 3]> {
    let band_width = 2f64.powf(1.0 / 6.0) - 2f64.powf(-1.0 / 6.0);
    let mut out: [Vec<(f64, f64)>; 3] = Default::default();
    for (k, (iso, floor)) in ISO_AXES.iter().zip(&FLOOR_AXES).enumerate() {
        let raw: Vec<(f64, f64)> = bands()
            .iter()
            .map(|&f| (f, (floor_psd_shape(f, floor) * band_width * f).sqrt()))
            .collect();
        let scale = floor.a_w_m_s2 / weighted_rms_from_spectrum(iso.weighting, &raw)?;
        out[k] = raw.into_iter().map(|(f, a)| (f, a * scale)).collect();
    }
    Ok(out)
}
