//! What the seat pan and the head receive from the floor spectrum: ISO 2631-1 weighted r.m.s.,
//! the SEAT value (ISO 10326-1) and the daily exposure A(8) (Directive 2002/44/EC).

use anyhow::Result;
use bushkit_iso2631::{
    AxisValues, DailyExposure, ExposureLevel, TransmissibilityCurve, daily_exposure_a8, seat_value,
    weighted_rms_from_spectrum,
};
use bushkit_sweep::{LinearResponse, OutputPoint};

use crate::FLOOR;
use crate::floor::{ISO_AXES, bands};

/// Exposure duration for A(8) \[s\].
pub const EXPOSURE_SECS: f64 = 8.0 * 3600.0;

/// Weighted values at one place of the body.
#[derive(Clone, Debug)]
pub struct Exposure {
    /// Where.
    pub name: &'static str,
    /// Band r.m.s. per ISO axis (x, y, z) [m/s²].
    pub bands: [Vec<(f64, f64)>; 3],
    /// Weighted r.m.s. a_wx, a_wy (`Wd`), a_wz (`Wk`) [m/s²].
    pub a_w: AxisValues,
    /// A(8) for [`EXPOSURE_SECS`].
    pub a8: DailyExposure,
}

/// What a body point receives from the floor: per band and ISO output axis j,
/// `a_j² = Σ_i |T_ji|²·a_floor,i²` (the three floor axes are uncorrelated random vibrations, so
/// their powers add), then weighted and combined into A(8). `output: None` is the floor itself.
///
/// # Errors
/// No floor in the linear model, or the weighting's.
pub fn exposure(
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

/// SEAT per ISO axis (ISO 10326-1): the direct (same-axis) floor-to-`seat` transmissibility on
/// that axis' floor spectrum.
///
/// # Errors
/// No floor in the linear model, or the weighting's.
pub fn seat_values(
    resp: &LinearResponse<'_>,
    seat: &OutputPoint,
    floor: &[Vec<(f64, f64)>; 3],
) -> Result<[f64; 3]> {
    let input = resp.base_body(FLOOR)?;
    let f = bands();
    let mut values = [0.0; 3];
    for (k, a) in ISO_AXES.iter().enumerate() {
        let t = resp.transmissibility(input, a.model, seat, a.model, &f)?;
        let curve = TransmissibilityCurve::new(f.iter().zip(&t).map(|(f, t)| (*f, t.norm())).collect())?;
        values[k] = seat_value(a.weighting, &floor[k], &curve)?;
    }
    Ok(values)
}

/// The Directive's classification in words.
pub fn level(a8: f64) -> &'static str {
    match ExposureLevel::of_a8(a8) {
        ExposureLevel::BelowAction => "below the action value 0.5",
        ExposureLevel::AboveAction => "above the action value 0.5",
        ExposureLevel::AboveLimit => "above the limit value 1.15",
    }
}
