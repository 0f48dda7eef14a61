//! Accuracy of the bilinear (pre-warped) weighting filters against the analogue weightings,
//! as a function of sample rate. The bounds asserted here are the table in docs/iso2631.md
//! ("Accuracy of the digital filter"); run with `--nocapture` to print the measured values.
//!
//! The error is the worst `| |H_digital(f)| / |W(f)| − 1 |` on a 100-points-per-decade grid
//! from 0.01 Hz up to the stated top frequency. It is a frequency response comparison; the
//! steady-state sine tests in `filter_gain.rs` confirm that the recursion realises it.

use bushkit_iso2631::{Weighting, WeightingFilter};

fn worst_error(weighting: Weighting, sample_rate_hz: f64, top_hz: f64) -> (f64, f64) {
    let filter = WeightingFilter::new(weighting, sample_rate_hz).expect("valid sample rate");
    let mut worst = (0.0_f64, 0.0_f64);
    for n in -200..=300 {
        let f = 10f64.powf(f64::from(n) / 100.0);
        if f > top_hz * (1.0 + 1e-12) {
            break;
        }
        let analog = weighting.magnitude(f).expect("valid frequency");
        let digital = filter.magnitude(f).expect("below Nyquist");
        let err = (digital / analog - 1.0).abs();
        // A NaN would never be the worst below, and so would pass unseen.
        assert!(
            err.is_finite(),
            "{weighting} fs {sample_rate_hz} Hz at {f} Hz: {digital} / {analog}"
        );
        if err > worst.0 {
            worst = (err, f);
        }
    }
    worst
}

/// (sample rate \[Hz\], top frequency \[Hz\], documented bound on the relative error).
const GENERAL: &[(f64, f64, f64)] = &[
    (1000.0, 50.0, 0.006),
    (1000.0, 80.0, 0.015),
    (1000.0, 100.0, 0.034),
    (2000.0, 50.0, 0.0015),
    (2000.0, 80.0, 0.0036),
    (2000.0, 100.0, 0.0085),
    (5000.0, 80.0, 0.0006),
    (5000.0, 100.0, 0.0014),
];

const WF: &[(f64, f64, f64)] = &[
    (10.0, 0.5, 0.011),
    (10.0, 0.63, 0.022),
    (20.0, 0.63, 0.0055),
    (50.0, 0.63, 0.0009),
    (50.0, 1.0, 0.004),
];

#[test]
fn documented_accuracy_table_holds() {
    for w in [
        Weighting::Wk,
        Weighting::Wd,
        Weighting::Wc,
        Weighting::We,
        Weighting::Wj,
    ] {
        for &(fs, top, bound) in GENERAL {
            let (err, at) = worst_error(w, fs, top);
            println!(
                "{w} fs = {fs} Hz, f <= {top} Hz: {:.3} % (at {at:.2} Hz)",
                100.0 * err
            );
            assert!(err <= bound, "{w} fs {fs} top {top}: {err} > {bound}");
        }
    }
    for &(fs, top, bound) in WF {
        let (err, at) = worst_error(Weighting::Wf, fs, top);
        println!(
            "Wf fs = {fs} Hz, f <= {top} Hz: {:.3} % (at {at:.3} Hz)",
            100.0 * err
        );
        assert!(err <= bound, "Wf fs {fs} top {top}: {err} > {bound}");
    }
}

/// The rule of thumb of the docs: 1.6 kHz (20 × 80 Hz) keeps Wk, Wd, Wc, We and Wj within
/// 1 % up to 80 Hz; Wf, steeper around its band, needs 20 Hz (≈ 32 × 0.63 Hz) up to 0.63 Hz.
#[test]
fn rule_of_thumb_sample_rates() {
    for w in Weighting::ALL {
        let (fs, top) = if w == Weighting::Wf {
            (20.0, 0.63)
        } else {
            (1600.0, 80.0)
        };
        let (err, _) = worst_error(w, fs, top);
        assert!(err < 0.01, "{w}: {err}");
    }
}
