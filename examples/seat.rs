//! The calibrated spine on a suspended seat (`assets/human-on-seat.assembly.ron`): how the seat
//! changes what reaches the head, and what the seat is worth for a vehicle floor by ISO 2631-1.
//!
//! * Floor-to-seat-pan and floor-to-head transmissibility along x, y and z from the exact linear
//!   model (without gravity, like the spine alone), for the occupant leaning on the backrest (as
//!   the file is), sitting upright (the backrest contact off), and on a rigid seat without
//!   backrest (the seat's stiffness scales ×1e6), which is the spine's own buttocks-to-head
//!   curve; in full mode a few time-domain sine-sweep points (the nonlinear model in rapier) over
//!   the linear curves.
//! * A shaped random floor spectrum typical of an agricultural tractor (r.m.s. acceleration per
//!   one-third-octave band, 0.5–80 Hz, defined in [`floor_spectrum`]), and what the seat pan and
//!   the head receive: ISO 2631-1 weighted r.m.s. (`Wk` vertical, `Wd` horizontal), the SEAT value
//!   per axis (ISO 10326-1) and the daily exposure A(8) for 8 h (Directive 2002/44/EC).
//!
//! Writes CSV and SVG to `out/seat/`. Physics, parameters and sources: `docs/seat.md`.
//!
//! ```text
//! cargo run --release --example seat            # full: linear curves + 5 time-domain points × 3 axes
//! cargo run --release --example seat -- --quick # CI: linear only, coarser grid
//! ```
//! `CI=true` also selects the quick mode.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use bushkit::assembly::Assembly;
use bushkit::calibrate::{PeakSpec, analyze, peak};
use bushkit::iso2631::{
    AxisValues, DailyExposure, ExposureLevel, THIRD_OCTAVE_NOMINAL_HZ, TransmissibilityCurve, Weighting,
    daily_exposure_a8, seat_value, weighted_rms_from_spectrum,
};
use bushkit::modal::Axis;
use bushkit::plot::{CurvePlot, Series};
use bushkit::sweep::{LinearResponse, OutputPoint, TimePoint, TimeSweepSpec, time_sweep};

/// The floor: the base body the excitation enters through.
const FLOOR: &str = "ground";
/// Seat surface (the body under the buttocks bushing).
const SEAT_PAN: &str = "seat/seat_pan";
/// Head centre of mass.
const HEAD: &str = "human/head";
/// Parameters that make the seat rigid and take the occupant off the backrest: the composition
/// then is the spine alone on a moving floor (`tests/seat.rs` asserts it).
const RIGID_SEAT: [(&str, f64); 4] = [
    ("seat/susp_k_scale", 1e6),
    ("seat/cushion_k_scale", 1e6),
    ("seat/backrest_k_scale", 1e6),
    ("back_contact_k_scale", 0.0),
];
/// Exposure duration for A(8) \[s\].
const EXPOSURE_SECS: f64 = 8.0 * 3600.0;
/// Sine amplitude of the time-domain points [m/s²] (the paper's 1.15 m/s², the A(8) limit value).
const TIME_AMPLITUDE: f64 = 1.15;
/// Frequencies of the time-domain points (full mode) \[Hz\].
const TIME_FREQS_HZ: [f64; 5] = [1.0, 1.5, 2.0, 4.0, 8.0];

/// One basicentric axis of ISO 2631-1 (Figure 1) and the model axis it is.
#[derive(Clone, Copy, Debug)]
struct IsoAxis {
    /// `x` fore-aft, `y` lateral, `z` vertical.
    iso: &'static str,
    /// The model's axis (model x lateral, y up, z forward).
    model: Axis,
    /// `Wd` horizontal, `Wk` vertical (seat surface, health).
    weighting: Weighting,
    /// In words.
    label: &'static str,
}

const ISO_AXES: [IsoAxis; 3] = [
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
struct FloorAxis {
    /// Frequency of the vehicle mode that dominates the axis \[Hz\].
    peak_hz: f64,
    /// Its damping ratio.
    zeta: f64,
    /// The axis' weighted r.m.s. the spectrum is scaled to [m/s²] (`Wd` for x and y, `Wk` for z).
    a_w_m_s2: f64,
}

/// The floor, per ISO axis x (fore-aft, pitch), y (lateral, roll), z (vertical, tyre bounce).
/// Synthetic, chosen to resemble tractor field work (docs/seat.md §4): roll of a tractor on its
/// tyres near 1.5–1.9 Hz, pitch near 2 Hz, bounce near 3 Hz, weighted levels of the order that
/// field measurements on tractors report (0.5–1.5 m/s²). Not a measurement.
const FLOOR_AXES: [FloorAxis; 3] = [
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
fn bands() -> Vec<f64> {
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
fn floor_spectrum() -> Result<[Vec<(f64, f64)>; 3]> {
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

/// Weighted values at one place of the body.
#[derive(Clone, Debug)]
struct Exposure {
    /// Where.
    name: &'static str,
    /// Band r.m.s. per ISO axis (x, y, z) [m/s²].
    bands: [Vec<(f64, f64)>; 3],
    /// Weighted r.m.s. a_wx, a_wy (`Wd`), a_wz (`Wk`) [m/s²].
    a_w: AxisValues,
    /// A(8) for [`EXPOSURE_SECS`].
    a8: DailyExposure,
}

/// What a body point receives from the floor: per band and ISO output axis j,
/// `a_j² = Σ_i |T_ji|²·a_floor,i²` (the three floor axes are uncorrelated random vibrations, so
/// their powers add), then weighted and combined into A(8).
fn exposure(
    name: &'static str,
    resp: &LinearResponse<'_>,
    output: Option<&OutputPoint>,
    floor: &[Vec<(f64, f64)>; 3],
) -> Result<Exposure> {
    let freqs = bands();
    let bands: [Vec<(f64, f64)>; 3] = match output {
        None => floor.clone(),
        Some(out) => {
            let input = resp.base_body(FLOOR)?;
            let t = resp.channel_matrix(input, out, &freqs)?;
            let mut b: [Vec<(f64, f64)>; 3] = Default::default();
            for (j, oj) in ISO_AXES.iter().enumerate() {
                b[j] = freqs
                    .iter()
                    .enumerate()
                    .map(|(n, &f)| {
                        let power: f64 = ISO_AXES
                            .iter()
                            .enumerate()
                            .map(|(i, ii)| {
                                (t[n][oj.model.index()][ii.model.index()].norm() * floor[i][n].1).powi(2)
                            })
                            .sum();
                        (f, power.sqrt())
                    })
                    .collect();
            }
            b
        }
    };
    let w = |j: usize| weighted_rms_from_spectrum(ISO_AXES[j].weighting, &bands[j]);
    let a_w = AxisValues::new(w(0)?, w(1)?, w(2)?);
    let a8 = daily_exposure_a8(a_w, EXPOSURE_SECS)?;
    Ok(Exposure { name, bands, a_w, a8 })
}

/// Linear transmissibility magnitude on a grid, per ISO axis (same axis in and out).
fn curves(resp: &LinearResponse<'_>, output: &str, grid: &[f64]) -> Result<Vec<Vec<(f64, f64)>>> {
    let input = resp.base_body(FLOOR)?;
    let out = OutputPoint {
        body: resp.free_body(output)?,
        offset: [0.0; 3],
    };
    ISO_AXES
        .iter()
        .map(|a| {
            let tr = resp.transmissibility(input, a.model, &out, a.model, grid)?;
            Ok(grid.iter().zip(tr).map(|(f, t)| (*f, t.norm())).collect())
        })
        .collect()
}

/// The highest peak of a floor-to-`output` curve in 0.3–20 Hz, refined (Hz, |TR|).
fn highest_peak(resp: &LinearResponse<'_>, output: &str, axis: Axis, grid: &[f64]) -> Result<(f64, f64)> {
    let spec = PeakSpec {
        input: FLOOR.into(),
        output: output.into(),
        channel: axis,
        window_hz: (0.3, 20.0),
    };
    Ok(peak(resp, &spec, grid)?)
}

/// One configuration of the composition.
struct Variant {
    /// In words.
    name: &'static str,
    /// Parameters changed from the file.
    set: &'static [(&'static str, f64)],
}

/// As designed (leaning on the backrest), sitting upright (the backrest contact off), and the
/// rigid seat without backrest (= the spine alone).
const VARIANTS: [Variant; 3] = [
    Variant {
        name: "leaning on the backrest",
        set: &[],
    },
    Variant {
        name: "upright, no backrest contact",
        set: &[("back_contact_k_scale", 0.0)],
    },
    Variant {
        name: "rigid seat, no backrest (= spine alone)",
        set: &RIGID_SEAT,
    },
];

fn main() -> Result<()> {
    let start = Instant::now();
    let quick = std::env::args().any(|a| a == "--quick")
        || std::env::var("CI").is_ok_and(|v| v == "true" || v == "1");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out_dir = root.join("out/seat");
    std::fs::create_dir_all(&out_dir).with_context(|| format!("creating {}", out_dir.display()))?;
    let asset = root.join("assets/human-on-seat.assembly.ron");

    // --- linear models of the three variants
    let asm = Assembly::from_file(&asset).with_context(|| format!("loading {}", asset.display()))?;
    let mut analyses = Vec::new();
    for v in &VARIANTS {
        let mut a = asm.clone();
        a.set_parameters(v.set)?;
        analyses.push(analyze(&a, false)?);
    }
    let an = &analyses[0];
    let responses: Vec<LinearResponse<'_>> = analyses.iter().map(|a| LinearResponse::new(&a.lin)).collect();
    let resp = &responses[0];

    let step: f64 = if quick { 0.1 } else { 0.025 };
    let grid: Vec<f64> = (1..=(20.0 / step).round() as usize)
        .map(|i| step * i as f64)
        .collect();
    let seat_tr = curves(resp, SEAT_PAN, &grid)?;
    let head_tr: Vec<Vec<Vec<(f64, f64)>>> = responses
        .iter()
        .map(|r| curves(r, HEAD, &grid))
        .collect::<Result<_>>()?;

    let mut report = String::new();
    let model = asm.model();
    writeln!(
        report,
        "Human on a suspended seat: {} bodies, {} bushings, {} springs, {:.3} kg free mass ({} DOF); linearized without gravity",
        model.bodies.len(),
        model.bushings.len(),
        model.springs.len(),
        an.lin.free_mass(),
        an.lin.n()
    )?;
    writeln!(
        report,
        "Seat design (docs/seat.md): suspension {:.2} Hz, ζ {:.2}; cushion {:.2} Hz, ζ {:.2}; weight-adjusted for {:.3} kg\n",
        param(&asm, "seat/f_susp")?,
        param(&asm, "seat/zeta_susp")?,
        param(&asm, "seat/f_cushion")?,
        param(&asm, "seat/zeta_cushion")?,
        param(&asm, "seat/occupant_mass")?
    )?;
    for (v, a) in VARIANTS.iter().zip(&analyses).take(2) {
        writeln!(report, "Lowest modes, {}:", v.name)?;
        writeln!(report, " #   f [Hz]   ζ [-]   eff. mass x/y/z [%]   kind, region")?;
        for m in a.modes.modes.iter().filter(|m| !m.rigid).take(6) {
            let e = m.eff_mass_fraction;
            writeln!(
                report,
                "{:>2}  {:7.3}  {:6.3}   {:5.1} {:5.1} {:5.1}      {}, {}",
                m.index,
                m.freq_hz,
                m.damping_ratio,
                100.0 * e[0],
                100.0 * e[1],
                100.0 * e[2],
                m.kind.label(),
                m.region
            )?;
        }
    }

    // --- peaks
    writeln!(
        report,
        "\nHighest transmissibility peak in 0.3–20 Hz, floor → … (Hz, |TR|)"
    )?;
    writeln!(
        report,
        "axis (ISO / model)   seat pan           head, leaning      head, upright      head, rigid seat (= spine alone)"
    )?;
    for a in &ISO_AXES {
        let s = highest_peak(resp, SEAT_PAN, a.model, &grid)?;
        write!(
            report,
            "{:<8} {} / {:<2}      {:5.2} Hz {:6.2}",
            a.label,
            a.iso,
            a.model.label(),
            s.0,
            s.1
        )?;
        for r in &responses {
            let h = highest_peak(r, HEAD, a.model, &grid)?;
            write!(report, "    {:5.2} Hz {:6.2}", h.0, h.1)?;
        }
        writeln!(report)?;
    }

    // --- time domain (full mode): the leaning configuration, floor → head
    let mut time: Vec<Vec<TimePoint>> = vec![Vec::new(); 3];
    if !quick {
        let factory = || asm.build().map(|b| b.world);
        for (k, a) in ISO_AXES.iter().enumerate() {
            let mut spec = TimeSweepSpec::new(
                FLOOR,
                a.model,
                HEAD,
                a.model,
                TIME_AMPLITUDE,
                TIME_FREQS_HZ.to_vec(),
            );
            // The trunk-pitch mode near 0.9 Hz is lightly damped (docs/seat.md §6): give the
            // transient time to die out.
            spec.max_periods = 150;
            time[k] = time_sweep(&factory, &an.lin, &an.eq, &spec)?;
        }
        writeln!(
            report,
            "\nTime domain (rapier, nonlinear model, {TIME_AMPLITUDE} m/s² sine at the floor) against the linear model, floor → head, leaning"
        )?;
        writeln!(
            report,
            "axis      f [Hz]   TR time   TR linear   difference   periods"
        )?;
        let input = resp.base_body(FLOOR)?;
        let head = OutputPoint {
            body: resp.free_body(HEAD)?,
            offset: [0.0; 3],
        };
        for (k, a) in ISO_AXES.iter().enumerate() {
            let lin = resp.transmissibility(input, a.model, &head, a.model, &TIME_FREQS_HZ)?;
            for (p, l) in time[k].iter().zip(&lin) {
                writeln!(
                    report,
                    "{:<8} {:6.2}   {:7.4}   {:9.4}   {:+7.2} %    {:>4}{}",
                    a.label,
                    p.freq_hz,
                    p.tr_harmonic,
                    l.norm(),
                    100.0 * (p.tr_harmonic / l.norm() - 1.0),
                    p.periods,
                    if p.converged { "" } else { "  (not settled)" }
                )?;
            }
        }
    }

    // --- ISO 2631-1 on the floor spectrum
    let floor = floor_spectrum()?;
    let point = |r: &LinearResponse<'_>, body: &str| -> Result<OutputPoint> {
        Ok(OutputPoint {
            body: r.free_body(body)?,
            offset: [0.0; 3],
        })
    };
    let seat_out = point(resp, SEAT_PAN)?;
    let places = [
        exposure("floor (= a rigid seat)", resp, None, &floor)?,
        exposure("seat pan", resp, Some(&seat_out), &floor)?,
        exposure("head, leaning", resp, Some(&point(resp, HEAD)?), &floor)?,
        exposure(
            "head, upright",
            &responses[1],
            Some(&point(&responses[1], HEAD)?),
            &floor,
        )?,
    ];
    // SEAT per axis, ISO 10326-1: the direct (same-axis) seat transmissibility on that axis' floor.
    let input = resp.base_body(FLOOR)?;
    let mut seat_values = [0.0; 3];
    for (k, a) in ISO_AXES.iter().enumerate() {
        let f = bands();
        let t = resp.transmissibility(input, a.model, &seat_out, a.model, &f)?;
        let curve = TransmissibilityCurve::new(f.iter().zip(&t).map(|(f, t)| (*f, t.norm())).collect())?;
        seat_values[k] = seat_value(a.weighting, &floor[k], &curve)?;
    }

    writeln!(
        report,
        "\nFloor spectrum (synthetic tractor floor, docs/seat.md §4), r.m.s. per one-third-octave band [m/s²]:"
    )?;
    writeln!(
        report,
        " band [Hz]    x fore-aft   y lateral   z vertical   |  seat pan z"
    )?;
    for (n, f) in bands().iter().enumerate() {
        writeln!(
            report,
            "{:>9}     {:9.4}   {:9.4}   {:10.4}   |  {:10.4}",
            f, floor[0][n].1, floor[1][n].1, floor[2][n].1, places[1].bands[2][n].1
        )?;
    }
    writeln!(
        report,
        "\nWeighted r.m.s. [m/s²] (ISO 2631-1: Wd for x, y; Wk for z) and A(8) for 8 h (2002/44/EC: max of 1.4·a_wx, 1.4·a_wy, a_wz);"
    )?;
    writeln!(
        report,
        "the seat pan is where ISO 2631-1 evaluates health; the head rows are for comparison only"
    )?;
    writeln!(
        report,
        "place                      a_wx      a_wy      a_wz     A(8)   axis  level"
    )?;
    for p in &places {
        writeln!(
            report,
            "{:<24} {:7.3}   {:7.3}   {:7.3}   {:6.3}    {:?}   {}",
            p.name,
            p.a_w.x,
            p.a_w.y,
            p.a_w.z,
            p.a8.value,
            p.a8.dominant_axis,
            level(p.a8.value)
        )?;
    }
    writeln!(
        report,
        "\nSEAT (ISO 10326-1, seat pan over floor, each axis on its own floor spectrum): x {:.3} (Wd), y {:.3} (Wd), z {:.3} (Wk)",
        seat_values[0], seat_values[1], seat_values[2]
    )?;
    writeln!(
        report,
        "(the a_w rows also carry the cross-axis terms, e.g. fore-aft pitching from vertical floor motion)"
    )?;

    // --- files
    write_outputs(&out_dir, &grid, &seat_tr, &head_tr, &time, &places, &seat_values)?;
    print!("{report}");
    println!("\nCSV and SVG in {}", out_dir.display());
    println!(
        "Total wall time {:.1} s{}",
        start.elapsed().as_secs_f64(),
        if quick { " (quick mode)" } else { "" }
    );
    Ok(())
}

/// A parameter's resolved value, by global name.
fn param(asm: &Assembly, name: &str) -> Result<f64> {
    asm.parameter(name)
        .with_context(|| format!("no parameter `{name}`"))
}

/// The Directive's classification in words.
fn level(a8: f64) -> &'static str {
    match ExposureLevel::of_a8(a8) {
        ExposureLevel::BelowAction => "below the action value 0.5",
        ExposureLevel::AboveAction => "above the action value 0.5",
        ExposureLevel::AboveLimit => "above the limit value 1.15",
    }
}

/// CSV tables and SVG figures.
fn write_outputs(
    dir: &Path,
    grid: &[f64],
    seat_tr: &[Vec<(f64, f64)>],
    head_tr: &[Vec<Vec<(f64, f64)>>],
    time: &[Vec<TimePoint>],
    places: &[Exposure],
    seat_values: &[f64; 3],
) -> Result<()> {
    let path = |name: &str| -> PathBuf { dir.join(name) };
    let mut csv = String::from("freq_hz");
    for who in ["seat", "head_leaning", "head_upright", "head_rigid_seat"] {
        for a in &ISO_AXES {
            write!(csv, ",{who}_{}", a.model.label())?;
        }
    }
    csv.push('\n');
    for (n, f) in grid.iter().enumerate() {
        write!(csv, "{f:.4}")?;
        for curves in std::iter::once(seat_tr).chain(head_tr.iter().map(Vec::as_slice)) {
            for c in curves {
                write!(csv, ",{:.6}", c[n].1)?;
            }
        }
        csv.push('\n');
    }
    std::fs::write(path("tr_linear.csv"), csv)?;

    let mut csv = String::from("axis,freq_hz,tr,tr_harmonic,phase_deg,periods,converged,dt\n");
    for (a, pts) in ISO_AXES.iter().zip(time) {
        for p in pts {
            writeln!(
                csv,
                "{},{:.4},{:.6},{:.6},{:.3},{},{},{:.3e}",
                a.model.label(),
                p.freq_hz,
                p.tr,
                p.tr_harmonic,
                p.phase_deg,
                p.periods,
                p.converged,
                p.dt
            )?;
        }
    }
    std::fs::write(path("tr_time.csv"), csv)?;

    let mut csv = String::from("band_hz,wd,wk");
    for p in places {
        for a in &ISO_AXES {
            write!(csv, ",{} {} (ISO)", p.name, a.iso)?;
        }
    }
    csv.push('\n');
    for (n, f) in bands().iter().enumerate() {
        write!(
            csv,
            "{f},{:.5},{:.5}",
            Weighting::Wd.magnitude(*f)?,
            Weighting::Wk.magnitude(*f)?
        )?;
        for p in places {
            for b in &p.bands {
                write!(csv, ",{:.6}", b[n].1)?;
            }
        }
        csv.push('\n');
    }
    std::fs::write(path("spectra.csv"), csv)?;

    let mut csv = String::from("place,a_wx_m_s2,a_wy_m_s2,a_wz_m_s2,a8_m_s2,a8_axis,seat_x,seat_y,seat_z\n");
    for (i, p) in places.iter().enumerate() {
        let seat = if i == 1 {
            seat_values.map(|s| format!("{s:.4}")).join(",")
        } else {
            ",,".into()
        };
        writeln!(
            csv,
            "{},{:.5},{:.5},{:.5},{:.5},{:?},{seat}",
            p.name, p.a_w.x, p.a_w.y, p.a_w.z, p.a8.value, p.a8.dominant_axis
        )?;
    }
    std::fs::write(path("summary.csv"), csv)?;

    for (k, a) in ISO_AXES.iter().enumerate() {
        let mut plot = CurvePlot::new(
            format!(
                "Floor transmissibility, {} (ISO {} = model {})",
                a.label,
                a.iso,
                a.model.label()
            ),
            "frequency [Hz]",
            "TR [-]",
        )
        .with_x_range(0.0, 20.0)
        .with_log_y(true)
        .with_series(Series::line("floor → seat pan", seat_tr[k].clone()));
        for (v, c) in VARIANTS.iter().zip(head_tr) {
            plot = plot.with_series(Series::line(format!("floor → head, {}", v.name), c[k].clone()));
        }
        plot = plot.with_series(Series::markers(
            format!("floor → head, leaning, time domain ({TIME_AMPLITUDE} m/s²)"),
            time[k].iter().map(|p| (p.freq_hz, p.tr_harmonic)).collect(),
        ));
        plot.write_svg(&path(&format!("tr_{}.svg", a.model.label())), (900, 560))?;

        let mut plot = CurvePlot::new(
            format!("One-third-octave spectra, {} (ISO {})", a.label, a.iso),
            "frequency [Hz]",
            "r.m.s. acceleration per band [m/s²]",
        )
        .with_log_x(true)
        .with_log_y(true);
        for p in places {
            plot = plot.with_series(Series::line_markers(p.name, p.bands[k].clone()));
        }
        plot.write_svg(&path(&format!("spectrum_{}.svg", a.iso)), (900, 560))?;
    }
    Ok(())
}
