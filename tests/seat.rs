//! The spine on the suspended seat (`assets/human-on-seat.assembly.ron`): a rigid seat without
//! backrest gives back the spine's own buttocks-to-head transmissibility, and the soft suspension
//! moves the dominant floor-to-head vertical peak below 2 Hz.

use anyhow::{Context, Result};
use bushkit::assembly::Assembly;
use bushkit::calibrate::{Analysis, PeakSpec, analyze, peak};
use bushkit::modal::Axis;
use bushkit::sweep::{LinearResponse, OutputPoint};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The seat's stiffness scales ×1e6 and the backrest contact off: the spine alone on the floor.
const RIGID_SEAT: [(&str, f64); 4] = [
    ("seat/susp_k_scale", 1e6),
    ("seat/cushion_k_scale", 1e6),
    ("seat/backrest_k_scale", 1e6),
    ("back_contact_k_scale", 0.0),
];

fn load(file: &str) -> Result<Assembly> {
    Assembly::from_file(format!("{ROOT}/assets/{file}")).with_context(|| format!("loading {file}"))
}

/// |TR| from the ground (the floor, or the spine's buttocks support) to `output` on one axis.
fn tr(an: &Analysis, output: &str, axis: Axis, freqs: &[f64]) -> Result<Vec<f64>> {
    let resp = LinearResponse::new(&an.lin);
    let out = OutputPoint {
        body: resp.free_body(output)?,
        offset: [0.0; 3],
    };
    let t = resp.transmissibility(resp.base_body("ground")?, axis, &out, axis, freqs)?;
    Ok(t.iter().map(|c| c.norm()).collect())
}

/// The highest peak of the floor-to-`output` curve in 0.3–20 Hz (Hz, |TR|).
fn dominant_peak(an: &Analysis, output: &str, axis: Axis) -> Result<(f64, f64)> {
    let grid: Vec<f64> = (1..=400).map(|i| 0.05 * f64::from(i)).collect();
    let spec = PeakSpec {
        input: "ground".into(),
        output: output.into(),
        channel: axis,
        window_hz: (0.3, 20.0),
    };
    Ok(peak(&LinearResponse::new(&an.lin), &spec, &grid)?)
}

/// Tolerance: with every seat stiffness ×1e6 (damping ×1e3, the design ratios kept) the seat's
/// lowest mode moves from 1.4 Hz to about 1.4 kHz, so the seat departs from a rigid support by
/// O((f / 1.4 kHz)²) ≤ 2e-4 at 20 Hz; the human's own resonances (|TR| ≤ 5.3) amplify that by a
/// few at most, so 1e-3 bounds it. Observed: 5e-5 (y), 2e-5 (z), 4e-6 (x).
#[test]
fn rigid_seat_without_backrest_is_the_spine_alone() -> Result<()> {
    let mut seated = load("human-on-seat.assembly.ron")?;
    seated.set_parameters(&RIGID_SEAT)?;
    let seated = analyze(&seated, false)?;
    let spine = analyze(&load("spine.assembly.ron")?, false)?;
    let freqs: Vec<f64> = (5..=200).map(|i| 0.1 * f64::from(i)).collect();
    for axis in [Axis::Y, Axis::X, Axis::Z] {
        let on_seat = tr(&seated, "human/head", axis, &freqs)?;
        let alone = tr(&spine, "head", axis, &freqs)?;
        assert_eq!((on_seat.len(), alone.len()), (freqs.len(), freqs.len()));
        // A NaN ratio would never win the fold below: every |TR| must be a positive number.
        assert!(
            on_seat.iter().chain(&alone).all(|t| t.is_finite() && *t > 0.0),
            "{} |TR| not positive and finite",
            axis.label()
        );
        let (worst, at) = on_seat
            .iter()
            .zip(&alone)
            .zip(&freqs)
            .map(|((a, b), f)| ((a / b - 1.0).abs(), *f))
            .fold((0.0, 0.0), |m, x| if x.0 > m.0 { x } else { m });
        assert!(
            worst < 1e-3,
            "floor→head {} on a rigid seat differs from the spine's buttocks→head by {:.2e} at {at} Hz",
            axis.label(),
            worst
        );
    }
    Ok(())
}

#[test]
fn soft_suspension_moves_the_dominant_vertical_peak_below_2_hz() -> Result<()> {
    let asm = load("human-on-seat.assembly.ron")?;
    let seated = analyze(&asm, false)?;
    let mut rigid = asm.clone();
    rigid.set_parameters(&RIGID_SEAT)?;
    let rigid = analyze(&rigid, false)?;
    let mut upright = asm.clone();
    upright.set_parameter("back_contact_k_scale", 0.0)?;
    let upright = analyze(&upright, false)?;

    let (f_rigid, _) = dominant_peak(&rigid, "human/head", Axis::Y)?;
    let (f_seat, tr_seat) = dominant_peak(&seated, "human/head", Axis::Y)?;
    let (f_upright, _) = dominant_peak(&upright, "human/head", Axis::Y)?;
    let (f_pan, tr_pan) = dominant_peak(&seated, "seat/seat_pan", Axis::Y)?;
    assert!(
        f_rigid > 2.0,
        "rigid seat: dominant floor→head vertical peak at {f_rigid:.2} Hz"
    );
    assert!(
        f_seat < 2.0,
        "suspended seat: dominant floor→head vertical peak at {f_seat:.2} Hz (|TR| {tr_seat:.2})"
    );
    assert!(
        f_upright < 2.0,
        "suspended seat, no backrest: dominant peak at {f_upright:.2} Hz"
    );
    // The seat pan rides on the suspension mode: 1.5 Hz designed for the occupant as a rigid
    // mass, a little lower with the occupant's own compliance in series.
    assert!(
        (1.2..1.6).contains(&f_pan),
        "floor→seat pan vertical peak at {f_pan:.2} Hz (|TR| {tr_pan:.2})"
    );
    Ok(())
}
