//! The spine example's core in quick mode against the tolerances of issue 7: ±5 % on the 4.7,
//! 6.8 and 15.7 Hz modes, ±0.05 Hz on the 0.27, 0.34 and 0.39 Hz modes, the highest vertical TR
//! peak between 4.5 and 5.5 Hz, the vertical peak above fore-aft above lateral, and the
//! time-domain sweep finding the same vertical resonance.

use bushkit_modal::Axis;
use bushkit_spine::{SpineOptions, run};

fn report() -> bushkit_spine::SpineReport {
    let mut opts = SpineOptions::new(true);
    opts.progress = false;
    run(&opts).expect("spine run")
}

fn target(r: &bushkit_spine::SpineReport, hz: f64) -> &bushkit_calibrate::TargetResult {
    r.targets
        .iter()
        .find(|t| (t.target - hz).abs() < 1e-9)
        .expect("target")
}

#[test]
fn calibrated_spine_low_modes_peaks_and_ordering_match_the_paper() {
    let r = report();
    assert_eq!(r.counts, (33, 33, 8));
    for hz in [0.27, 0.34, 0.39] {
        let t = target(&r, hz);
        assert!(t.error.abs() <= 0.05, "{hz} Hz mode: {t:?}");
    }
    let y = r.channel(Axis::Y).expect("y");
    let z = r.channel(Axis::Z).expect("z");
    let x = r.channel(Axis::X).expect("x");
    assert!(
        (4.5..=5.5).contains(&y.highest.0),
        "highest vertical peak at {} Hz",
        y.highest.0
    );
    assert!(
        y.highest.1 > z.highest.1 && z.highest.1 > x.highest.1,
        "peaks y {:?} z {:?} x {:?}",
        y.highest,
        z.highest,
        x.highest
    );
    // The paper's method (nonlinear time domain, 1.15 m/s²) sees the same vertical resonance.
    let best = y
        .time
        .iter()
        .max_by(|a, b| a.tr.total_cmp(&b.tr))
        .expect("time points");
    assert!(
        (4.0..=6.0).contains(&best.freq_hz),
        "time-domain vertical maximum at {} Hz",
        best.freq_hz
    );
}

/// Issue 7: ±5 % on the paper's relevant vertical modes (4.7, 6.8 and 15.7 Hz).
#[test]
fn calibrated_spine_vertical_modes_within_5_percent() {
    let r = report();
    for hz in [4.7, 6.8, 15.7] {
        let t = target(&r, hz);
        assert!(t.rel_error.abs() <= 0.05, "{hz} Hz mode: {t:?}");
        assert_eq!(
            t.character_ok,
            Some(true),
            "{hz} Hz mode has the paper's character: {t:?}"
        );
    }
}
