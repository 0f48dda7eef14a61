//! Floor-to-body transmissibility of the linear model: curves per ISO axis and their highest peak.

use anyhow::Result;
use bushkit_calibrate::{PeakSpec, peak};
use bushkit_modal::Axis;
use bushkit_sweep::{LinearResponse, OutputPoint};

use crate::FLOOR;
use crate::floor::ISO_AXES;

/// Linear floor-to-`output` transmissibility magnitude on a grid \[Hz\], per ISO axis (same axis
/// in and out), as `(Hz, |TR|)`.
///
/// # Errors
/// No floor or no body `output` in the linear model, or the sweep's.
pub fn curves(resp: &LinearResponse<'_>, output: &str, grid: &[f64]) -> Result<Vec<Vec<(f64, f64)>>> {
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

/// The highest peak of the floor-to-`output` curve on `axis` in 0.3–20 Hz, found on `grid` \[Hz\]
/// and refined: (Hz, |TR|).
///
/// # Errors
/// As [`bushkit_calibrate::peak`].
pub fn highest_peak(resp: &LinearResponse<'_>, output: &str, axis: Axis, grid: &[f64]) -> Result<(f64, f64)> {
    let spec = PeakSpec {
        input: FLOOR.into(),
        output: output.into(),
        channel: axis,
        window_hz: (0.3, 20.0),
    };
    Ok(peak(resp, &spec, grid)?)
}
