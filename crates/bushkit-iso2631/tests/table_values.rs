//! The analogue weightings reproduce the weighting factors ISO 2631-1:1997 prints in Table 3
//! (principal weightings Wk, Wd, Wf) and Table 4 (additional weightings Wc, We, Wj) at the
//! nominal one-third-octave band frequencies, within 1 %.
//!
//! Provenance of the numbers: the tables list the factor ×1000 to three significant figures.
//! The values below were taken from public re-typings of those tables (one covering all six
//! weightings from 0.02/0.1 Hz to 80 Hz, a second covering Wc and Wd to 400 Hz) and agree with
//! each other where they overlap; Wk and Wd also agree with the spot values of the project's
//! reference notes on peer tools (§4.2 of `peers.md`, kept outside this repository). Two entries of
//! the re-typings disagree with the Annex A formulae and are left out, with their reason:
//!
//! * Wd at 10 Hz is printed as 212 in all three copies seen; the formula gives 201.7, and the
//!   neighbours (253 at 8 Hz, 161 at 12.5 Hz) fall by the −6 dB/octave of the velocity region,
//!   i.e. 1.25 per band, which puts 10 Hz at 202. The printed entry is a misprint of 202.
//! * Wj at 4 Hz is given as 528 in the one copy seen; the formula gives 628, and the curve
//!   rises monotonically from 524 (3.15 Hz) to 793 (5 Hz), so 528 is a typo for 628.

use bushkit_iso2631::Weighting;

/// (nominal frequency \[Hz\], factor ×1000). ISO 2631-1:1997 Table 3, Wk column.
#[rustfmt::skip]
const WK: &[(f64, f64)] = &[
    (0.1, 31.2), (0.125, 48.6), (0.16, 79.0), (0.2, 121.0), (0.25, 182.0), (0.315, 263.0),
    (0.4, 352.0), (0.5, 418.0), (0.63, 459.0), (0.8, 477.0), (1.0, 482.0), (1.25, 484.0),
    (1.6, 494.0), (2.0, 531.0), (2.5, 631.0), (3.15, 804.0), (4.0, 967.0), (5.0, 1039.0),
    (6.3, 1054.0), (8.0, 1036.0), (10.0, 988.0), (12.5, 902.0), (16.0, 768.0), (20.0, 636.0),
    (25.0, 513.0), (31.5, 405.0), (40.0, 314.0), (50.0, 246.0), (63.0, 186.0), (80.0, 132.0),
];

/// ISO 2631-1:1997 Table 3, Wd column (10 Hz left out, see the file header).
#[rustfmt::skip]
const WD: &[(f64, f64)] = &[
    (0.1, 62.4), (0.125, 97.3), (0.16, 158.0), (0.2, 243.0), (0.25, 365.0), (0.315, 530.0),
    (0.4, 713.0), (0.5, 853.0), (0.63, 944.0), (0.8, 992.0), (1.0, 1011.0), (1.25, 1008.0),
    (1.6, 968.0), (2.0, 890.0), (2.5, 776.0), (3.15, 642.0), (4.0, 512.0), (5.0, 409.0),
    (6.3, 323.0), (8.0, 253.0), (12.5, 161.0), (16.0, 125.0), (20.0, 100.0), (25.0, 80.0),
    (31.5, 63.2), (40.0, 49.4), (50.0, 38.8), (63.0, 29.5), (80.0, 21.1), (100.0, 14.1),
    (125.0, 8.63), (160.0, 4.55), (200.0, 2.43), (250.0, 1.26), (315.0, 0.64), (400.0, 0.31),
];

/// ISO 2631-1:1997 Table 3, Wf column.
#[rustfmt::skip]
const WF: &[(f64, f64)] = &[
    (0.02, 24.2), (0.025, 37.7), (0.0315, 59.7), (0.04, 97.1), (0.05, 157.0), (0.063, 267.0),
    (0.08, 461.0), (0.1, 695.0), (0.125, 895.0), (0.16, 1006.0), (0.2, 992.0), (0.25, 854.0),
    (0.315, 619.0), (0.4, 384.0), (0.5, 224.0), (0.63, 116.0), (0.8, 53.0), (1.0, 23.5),
    (1.25, 9.98), (1.6, 3.77), (2.0, 1.55), (2.5, 0.64), (3.15, 0.25), (4.0, 0.097),
];

/// ISO 2631-1:1997 Table 4, Wc column.
#[rustfmt::skip]
const WC: &[(f64, f64)] = &[
    (0.1, 62.4), (0.125, 97.2), (0.16, 158.0), (0.2, 243.0), (0.25, 364.0), (0.315, 527.0),
    (0.4, 708.0), (0.5, 843.0), (0.63, 929.0), (0.8, 972.0), (1.0, 991.0), (1.25, 1000.0),
    (1.6, 1007.0), (2.0, 1012.0), (2.5, 1017.0), (3.15, 1022.0), (4.0, 1024.0), (5.0, 1013.0),
    (6.3, 974.0), (8.0, 891.0), (10.0, 776.0), (12.5, 647.0), (16.0, 512.0), (20.0, 409.0),
    (25.0, 325.0), (31.5, 256.0), (40.0, 199.0), (50.0, 156.0), (63.0, 118.0), (80.0, 84.4),
    (100.0, 56.7), (125.0, 34.5), (160.0, 18.2), (200.0, 9.71), (250.0, 5.06), (315.0, 2.55),
    (400.0, 1.25),
];

/// ISO 2631-1:1997 Table 4, We column.
#[rustfmt::skip]
const WE: &[(f64, f64)] = &[
    (0.1, 62.5), (0.125, 97.5), (0.16, 159.0), (0.2, 245.0), (0.25, 368.0), (0.315, 536.0),
    (0.4, 723.0), (0.5, 862.0), (0.63, 939.0), (0.8, 941.0), (1.0, 880.0), (1.25, 772.0),
    (1.6, 632.0), (2.0, 512.0), (2.5, 409.0), (3.15, 323.0), (4.0, 253.0), (5.0, 202.0),
    (6.3, 160.0), (8.0, 125.0), (10.0, 100.0), (12.5, 80.1), (16.0, 62.5), (20.0, 50.0),
    (25.0, 39.9), (31.5, 31.6), (40.0, 24.7), (50.0, 19.4), (63.0, 14.8), (80.0, 10.5),
];

/// ISO 2631-1:1997 Table 4, Wj column (4 Hz left out, see the file header).
#[rustfmt::skip]
const WJ: &[(f64, f64)] = &[
    (0.1, 31.0), (0.125, 48.3), (0.16, 78.5), (0.2, 120.0), (0.25, 181.0), (0.315, 262.0),
    (0.4, 351.0), (0.5, 417.0), (0.63, 458.0), (0.8, 478.0), (1.0, 484.0), (1.25, 485.0),
    (1.6, 483.0), (2.0, 482.0), (2.5, 489.0), (3.15, 524.0), (5.0, 793.0), (6.3, 946.0),
    (8.0, 1017.0), (10.0, 1030.0), (12.5, 1026.0), (16.0, 1018.0), (20.0, 1012.0), (25.0, 1007.0),
    (31.5, 1001.0), (40.0, 991.0), (50.0, 972.0), (63.0, 931.0), (80.0, 843.0),
];

/// Asserts every tabulated factor within `tol` (relative) and returns the worst error.
fn worst_relative_error(weighting: Weighting, table: &[(f64, f64)], tol: f64) -> f64 {
    let mut worst: (f64, f64) = (0.0, 0.0);
    for &(freq_hz, times_1000) in table {
        let expected = times_1000 / 1000.0;
        let got = weighting.magnitude(freq_hz).expect("valid frequency");
        let err = got / expected - 1.0;
        assert!(
            err.abs() <= tol,
            "{weighting} at {freq_hz} Hz: |W| = {got:.5}, table {expected:.5} ({:+.3} %)",
            100.0 * err
        );
        if err.abs() > worst.0.abs() {
            worst = (err, freq_hz);
        }
    }
    println!(
        "{weighting}: {} table points, worst {:+.3} % at {} Hz",
        table.len(),
        100.0 * worst.0,
        worst.1
    );
    worst.0.abs()
}

#[test]
fn wk_matches_table_3() {
    assert!(worst_relative_error(Weighting::Wk, WK, 0.01) < 0.01);
}

#[test]
fn wd_matches_table_3() {
    assert!(worst_relative_error(Weighting::Wd, WD, 0.01) < 0.01);
}

#[test]
fn wf_matches_table_3() {
    assert!(worst_relative_error(Weighting::Wf, WF, 0.01) < 0.01);
}

#[test]
fn wc_matches_table_4() {
    assert!(worst_relative_error(Weighting::Wc, WC, 0.01) < 0.01);
}

#[test]
fn we_matches_table_4() {
    assert!(worst_relative_error(Weighting::We, WE, 0.01) < 0.01);
}

#[test]
fn wj_matches_table_4() {
    assert!(worst_relative_error(Weighting::Wj, WJ, 0.01) < 0.01);
}

/// The spot values named in the task brief (from ISO 2631-1:1997 Table 3, as quoted there).
#[test]
fn headline_values() {
    let cases = [
        (Weighting::Wk, 1.0, 0.482),
        (Weighting::Wk, 5.0, 1.039),
        (Weighting::Wk, 6.3, 1.054),
        (Weighting::Wk, 12.5, 0.902),
        (Weighting::Wd, 1.0, 1.011),
        (Weighting::Wd, 4.0, 0.512),
    ];
    for (w, f, expected) in cases {
        let got = w.magnitude(f).expect("valid frequency");
        approx::assert_relative_eq!(got, expected, max_relative = 0.01);
    }
}

/// The Wd 10 Hz entry excluded above: the formula sits on the smooth −6 dB/octave line through
/// its neighbours, not on the printed 0.212.
#[test]
fn wd_10_hz_follows_its_neighbours() {
    let w10 = Weighting::Wd.magnitude(10.0).expect("valid frequency");
    let geometric_mean = (0.253_f64 * 0.161).sqrt();
    approx::assert_relative_eq!(w10, geometric_mean, max_relative = 0.01);
    assert!((w10 / 0.212 - 1.0).abs() > 0.04);
}

/// Magnitude of a normalised second-order factor `1 + j·u/Q − u²` at `u = f/f0`.
fn quadratic(u: f64, q: f64) -> f64 {
    ((1.0 - u * u).powi(2) + (u / q).powi(2)).sqrt()
}

/// Wk at 5 Hz derived by hand, stage by stage in real arithmetic, against the composed
/// complex response: catches a mis-ordered coefficient or a wrong stage in the product.
#[test]
fn wk_stages_by_hand() {
    let f: f64 = 5.0;
    let q = std::f64::consts::FRAC_1_SQRT_2;
    // High-pass: |s²/(s² + sω1/Q + ω1²)| = 1/|1 + (ω1/s)/Q + (ω1/s)²|, with v = f1/f.
    let v = 0.4 / f;
    let h_h = 1.0 / quadratic(v, q);
    let h_l = 1.0 / quadratic(f / 100.0, q);
    let h_t = (1.0 + (f / 12.5).powi(2)).sqrt() / quadratic(f / 12.5, 0.63);
    let h_s = (2.37_f64 / 3.35).powi(2) * quadratic(f / 2.37, 0.91) / quadratic(f / 3.35, 0.91);
    let by_hand = h_h * h_l * h_t * h_s;
    let got = Weighting::Wk.magnitude(f).expect("valid frequency");
    approx::assert_relative_eq!(got, by_hand, max_relative = 1e-12);
}

/// Structural checks of Annex A: the upward step's asymptotes and the band limits' −3 dB points.
#[test]
fn stage_asymptotes() {
    // Wj has only band limits and the step: its gain tends to (f5/f6)² well below f5 (but
    // above f1) and to 1 well above f6 (but below f2); the band limits and the step's own
    // roll-over keep the mid-band values within 3 % of those asymptotes.
    let low = Weighting::Wj.magnitude(1.25).expect("valid frequency");
    approx::assert_relative_eq!(low, (3.75_f64 / 5.32).powi(2), max_relative = 0.03);
    let high = Weighting::Wj.magnitude(20.0).expect("valid frequency");
    approx::assert_relative_eq!(high, 1.0, max_relative = 0.03);
    // Wd at its upper band limit: Butterworth −3 dB times the velocity region, ≈ f4/f = 2/100.
    let at_f2 = Weighting::Wd.magnitude(100.0).expect("valid frequency");
    approx::assert_relative_eq!(
        at_f2,
        std::f64::consts::FRAC_1_SQRT_2 * 2.0 / 100.0,
        max_relative = 0.01
    );
}
