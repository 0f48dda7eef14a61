//! CSV tables and SVG figures of a [`RobotReport`].

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use bushkit_plot::{CurvePlot, Series};

use crate::RobotReport;

/// Writes `modes.csv`, `taps.csv`, `tap_<name>_record.csv` and `tap_<name>.svg` into `dir`
/// (created if missing).
pub(crate) fn write_outputs(r: &RobotReport, dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let mut csv = String::from(
        "index,freq_hz,damped_freq_hz,damping_ratio,eff_x_pct,eff_y_pct,eff_z_pct,motion,region,body\n",
    );
    for m in &r.modes {
        writeln!(
            csv,
            "{},{:.6},{:.6},{:.6},{:.3},{:.3},{:.3},{},{},{}",
            m.index,
            m.freq_hz,
            m.damped_freq_hz,
            m.damping_ratio,
            m.eff_mass_pct[0],
            m.eff_mass_pct[1],
            m.eff_mass_pct[2],
            m.motion.label(),
            m.region,
            m.body.0
        )?;
    }
    std::fs::write(dir.join("modes.csv"), csv)?;
    let mut csv = String::from("tap,channel,sim_freq_hz,mode,linear_freq_hz,rel_error\n");
    for t in &r.taps {
        writeln!(
            csv,
            "{},{},{:.6},{},{:.6},{:.6}",
            t.tap.name,
            t.tap.channel.label(),
            t.sim_freq_hz,
            t.mode,
            t.linear_freq_hz,
            t.rel_error
        )?;
    }
    std::fs::write(dir.join("taps.csv"), csv)?;
    for t in &r.taps {
        let mut csv = String::from("time_s,velocity\n");
        for (time, v) in &t.record {
            writeln!(csv, "{time:.4},{v:.6e}")?;
        }
        std::fs::write(dir.join(format!("tap_{}_record.csv", t.tap.name)), csv)?;
        let mut plot = CurvePlot::new(
            format!(
                "Tap {}: DFT of the turret's {} velocity (rapier)",
                t.tap.name,
                t.tap.channel.label()
            ),
            "frequency [Hz]",
            "|V(f)| [-]",
        )
        .with_log_y(true)
        .with_series(Series::line("simulation", t.spectrum.clone()));
        for m in &r.modes {
            plot = plot.with_vertical_line(
                m.freq_hz,
                if m.index == t.mode {
                    format!("mode {} (predicted)", m.index)
                } else {
                    String::new()
                },
            );
        }
        plot.write_svg(&dir.join(format!("tap_{}.svg", t.tap.name)), (900, 560))?;
    }
    Ok(())
}
