//! The dominant frequency of a sampled record: the peak of its DFT magnitude.

use std::f64::consts::PI;

use crate::DFT_BAND_HZ;

/// `|Σ v_n e^{−iωt_n}|` of a uniformly sampled record.
pub fn dft_magnitude(record: &[(f64, f64)], freq_hz: f64) -> f64 {
    let w = 2.0 * PI * freq_hz;
    let (mut re, mut im) = (0.0, 0.0);
    for (t, v) in record {
        re += v * (w * t).cos();
        im -= v * (w * t).sin();
    }
    (re * re + im * im).sqrt()
}

/// The DFT magnitude on a grid over the band and its highest peak, refined by golden-section
/// search within one grid step (Hz).
pub fn dft_peak(record: &[(f64, f64)]) -> (f64, Vec<(f64, f64)>) {
    let step = 0.05;
    let n = ((DFT_BAND_HZ.1 - DFT_BAND_HZ.0) / step).round() as usize;
    let spectrum: Vec<(f64, f64)> = (0..=n)
        .map(|i| {
            let f = DFT_BAND_HZ.0 + step * i as f64;
            (f, dft_magnitude(record, f))
        })
        .collect();
    let top = spectrum
        .iter()
        .copied()
        .fold((0.0, f64::NEG_INFINITY), |a, p| if p.1 > a.1 { p } else { a });
    let (mut lo, mut hi) = (top.0 - step, top.0 + step);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..40 {
        let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if dft_magnitude(record, x1) > dft_magnitude(record, x2) {
            hi = x2;
        } else {
            lo = x1;
        }
    }
    (0.5 * (lo + hi), spectrum)
}
