//! CSV tables and SVG figures of a [`SeatReport`].

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use bushkit_iso2631::Weighting;
use bushkit_plot::{CurvePlot, Series};

use crate::floor::{ISO_AXES, bands};
use crate::{SeatReport, TIME_AMPLITUDE, VARIANTS};

/// Writes `tr_linear.csv`, `tr_time.csv`, `spectra.csv`, `summary.csv`, `tr_{x,y,z}.svg` and
/// `spectrum_{x,y,z}.svg` into `dir` (created if missing).
pub(crate) fn write_outputs(dir: &Path, r: &SeatReport) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let path = |name: &str| -> PathBuf { dir.join(name) };
    let mut csv = String::from("freq_hz");
    for who in ["seat", "head_leaning", "head_upright", "head_rigid_seat"] {
        for a in &ISO_AXES {
            write!(csv, ",{who}_{}", a.model.label())?;
        }
    }
    csv.push('\n');
    for (n, f) in r.grid.iter().enumerate() {
        write!(csv, "{f:.4}")?;
        for curves in std::iter::once(r.seat_tr.as_slice()).chain(r.head_tr.iter().map(Vec::as_slice)) {
            for c in curves {
                write!(csv, ",{:.6}", c[n].1)?;
            }
        }
        csv.push('\n');
    }
    std::fs::write(path("tr_linear.csv"), csv)?;

    let mut csv = String::from("axis,freq_hz,tr,tr_harmonic,phase_deg,periods,converged,dt\n");
    for (a, rows) in ISO_AXES.iter().zip(&r.time) {
        for t in rows {
            let p = &t.point;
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
    for p in &r.places {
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
        for p in &r.places {
            for b in &p.bands {
                write!(csv, ",{:.6}", b[n].1)?;
            }
        }
        csv.push('\n');
    }
    std::fs::write(path("spectra.csv"), csv)?;

    let mut csv = String::from("place,a_wx_m_s2,a_wy_m_s2,a_wz_m_s2,a8_m_s2,a8_axis,seat_x,seat_y,seat_z\n");
    for (i, p) in r.places.iter().enumerate() {
        let seat = if i == 1 {
            r.seat_values.map(|s| format!("{s:.4}")).join(",")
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
        .with_series(Series::line("floor → seat pan", r.seat_tr[k].clone()));
        for (v, c) in VARIANTS.iter().zip(&r.head_tr) {
            plot = plot.with_series(Series::line(format!("floor → head, {}", v.name), c[k].clone()));
        }
        plot = plot.with_series(Series::markers(
            format!("floor → head, leaning, time domain ({TIME_AMPLITUDE} m/s²)"),
            r.time[k]
                .iter()
                .map(|t| (t.point.freq_hz, t.point.tr_harmonic))
                .collect(),
        ));
        plot.write_svg(&path(&format!("tr_{}.svg", a.model.label())), (900, 560))?;

        let mut plot = CurvePlot::new(
            format!("One-third-octave spectra, {} (ISO {})", a.label, a.iso),
            "frequency [Hz]",
            "r.m.s. acceleration per band [m/s²]",
        )
        .with_log_x(true)
        .with_log_y(true);
        for p in &r.places {
            plot = plot.with_series(Series::line_markers(p.name, p.bands[k].clone()));
        }
        plot.write_svg(&path(&format!("spectrum_{}.svg", a.iso)), (900, 560))?;
    }
    Ok(())
}
