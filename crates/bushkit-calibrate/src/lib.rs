//! # bushkit-calibrate
//!
//! Fit named parameters of any assembly (bounded, in log space) to target modal frequencies and
//! transmissibility peak frequencies/amplitudes, by Levenberg–Marquardt on the linear model.
//!
//! * Modes are tracked by shape (MAC against the previous iterate), so a target stays attached to
//!   the same physical mode while frequencies cross.
//! * A target may also demand a mode character (motion relative to the model's axes, relevance
//!   direction), from the generic mode description of `bushkit-modal`.
//! * The fit is regularised toward the starting (literature) values by a log-normal prior of
//!   stated width, and the report gives sensitivities, the posterior covariance/correlation and
//!   which parameters the targets do not constrain.

use bushkit_assembly::{Assembly, AssemblyError};
use bushkit_modal::{Axis, ModalError, ModeDescription, Modes, Motion};
use bushkit_sweep::{LinearResponse, OutputPoint, SweepError};
use nalgebra::{DMatrix, DVector};
use thiserror::Error;

/// Errors of a calibration.
#[derive(Debug, Error)]
pub enum CalibrationError {
    /// The assembly rejected a parameter value or failed to build.
    #[error(transparent)]
    Assembly(#[from] AssemblyError),
    /// Equilibrium/linearization/modes failed.
    #[error(transparent)]
    Modal(#[from] ModalError),
    /// A frequency response failed.
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// A target cannot be evaluated.
    #[error("target '{target}': {reason}")]
    Target {
        /// Target name.
        target: String,
        /// Why.
        reason: String,
    },
    /// A bad specification (built in code: no position).
    #[error("calibration spec: {0}")]
    Spec(String),
    /// A bad specification read from a file ([`SpecFile`]), at `file:line:col` (0:0: the file
    /// as a whole).
    #[error("{}", positioned(file, *line, *col, message))]
    SpecAt {
        /// The spec file as named.
        file: String,
        /// 1-based line, 0 if unknown.
        line: usize,
        /// 1-based column (characters), 0 if unknown.
        col: usize,
        /// What is wrong, naming the parameter or target.
        message: String,
    },
}

fn positioned(file: &str, line: usize, col: usize, message: &str) -> String {
    if line == 0 {
        format!("{file}: error: {message}")
    } else {
        format!("{file}:{line}:{col}: error: {message}")
    }
}

mod spec_file;
pub use spec_file::{MAX_SPEC_DEPTH, SpecFile};

pub use bushkit_modal::Analysis;

/// Build, find the equilibrium (with gravity, or the posture as given), linearize, compute and
/// describe the modes of the assembly's current model ([`bushkit_modal::analyze`]).
///
/// # Errors
/// The model's build errors, or the modal analysis's.
pub fn analyze(asm: &Assembly, gravity: bool) -> Result<Analysis, CalibrationError> {
    bushkit_modal::analyze(asm.model(), gravity).map_err(|e| match e {
        bushkit_modal::AnalysisError::Model(m) => CalibrationError::Assembly(m.into()),
        bushkit_modal::AnalysisError::Modal(m) => CalibrationError::Modal(m),
    })
}

/// A parameter to fit.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParameterSpec {
    /// Parameter name in the assembly.
    pub name: String,
    /// Lower bound (> 0).
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// Prior width in natural-log units (0.7 ≈ "within a factor of 2"); `None`: no prior.
    pub prior_sigma_ln: Option<f64>,
    /// Centre of the prior (the literature value); default: the parameter's value at the start.
    #[serde(default)]
    pub prior_center: Option<f64>,
}

/// Which mode a modal target means.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModeSelector {
    /// Pick, at the start, the mode nearest this frequency among those that pass the filters \[Hz\].
    pub near_hz: f64,
    /// Required motion (`yaw`, `fore_aft_bending`, `axial`, … — [`Motion`], named relative to
    /// the model's declared axes), checked at the end too.
    pub kind: Option<Motion>,
    /// Required relevance (paper's rule) in this direction.
    pub relevant_in: Option<Axis>,
    /// Required effective modal mass fraction (0..1) in a direction, e.g. `(y, 0.05)`.
    #[serde(default)]
    pub min_eff_mass: Option<(Axis, f64)>,
    /// Only modes in this band \[Hz\].
    #[serde(default)]
    pub window_hz: Option<(f64, f64)>,
    /// Pick the mode with the largest effective mass in this direction (the paper's "most
    /// relevant" mode) instead of the one nearest `near_hz`; re-applied at every evaluation
    /// instead of tracking the mode by shape.
    #[serde(default)]
    pub most_relevant_in: Option<Axis>,
}

/// A transmissibility peak.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PeakSpec {
    /// Base body.
    pub input: String,
    /// Output body (centre of mass).
    pub output: String,
    /// Channel (input and output).
    pub channel: Axis,
    /// Search window \[Hz\].
    pub window_hz: (f64, f64),
}

/// What a target measures.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum TargetKind {
    /// Natural frequency of a tracked mode \[Hz\].
    ModeFrequency(ModeSelector),
    /// Frequency of the highest transmissibility peak in a window \[Hz\].
    PeakFrequency(PeakSpec),
    /// Amplitude of that peak [-].
    PeakAmplitude(PeakSpec),
    /// Ratio of the highest peak amplitude of channel `a` to that of channel `b` (both in their
    /// windows) [-].
    PeakRatio(PeakSpec, PeakSpec),
}

/// A calibration target.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Target {
    /// Name for reports.
    pub name: String,
    /// What is measured.
    pub kind: TargetKind,
    /// Target value.
    pub value: f64,
    /// Tolerance (the residual is (achieved − value)/sigma).
    pub sigma: f64,
}

/// A calibration problem.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationSpec {
    /// Parameters to fit.
    pub parameters: Vec<ParameterSpec>,
    /// Targets.
    pub targets: Vec<Target>,
    /// Linearize under gravity (true) or at the posture as given (false).
    pub gravity: bool,
    /// Levenberg–Marquardt iteration limit.
    pub max_iterations: usize,
    /// Frequency grid for peak search \[Hz\] (peaks are then refined by golden-section search).
    pub freq_grid_hz: Vec<f64>,
}

/// One target after the fit.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TargetResult {
    /// Name.
    pub name: String,
    /// Target value.
    pub target: f64,
    /// Achieved value.
    pub achieved: f64,
    /// achieved − target.
    pub error: f64,
    /// Relative error.
    pub rel_error: f64,
    /// For mode targets with a required character: whether the tracked mode has it.
    pub character_ok: Option<bool>,
    /// For mode targets: the tracked mode's 1-based index and kind label.
    pub mode: Option<(usize, String)>,
}

/// One parameter after the fit.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ParameterResult {
    /// Name.
    pub name: String,
    /// Starting (literature) value.
    pub initial: f64,
    /// Fitted value.
    pub fitted: f64,
    /// At a bound.
    pub at_bound: bool,
    /// Posterior standard deviation of ln(p).
    pub posterior_sigma_ln: f64,
    /// √(data information) in ln(p): how strongly the targets alone pin the parameter.
    pub data_information: f64,
    /// The targets constrain it more than its prior does (or, without a prior, at all).
    pub constrained: bool,
}

/// Result of [`calibrate`].
#[derive(Clone, Debug, serde::Serialize)]
pub struct CalibrationReport {
    /// Targets.
    pub targets: Vec<TargetResult>,
    /// Parameters.
    pub parameters: Vec<ParameterResult>,
    /// Sensitivities ∂achieved_i/∂ln(p_j) at the solution (targets × parameters).
    pub sensitivities: Vec<Vec<f64>>,
    /// Posterior correlation of ln(p).
    pub correlation: Vec<Vec<f64>>,
    /// Cost ½‖r‖² per accepted iteration.
    pub cost_history: Vec<f64>,
    /// Iterations.
    pub iterations: usize,
    /// Converged (small step or gradient).
    pub converged: bool,
}

/// Mode tracking state: a reference shape per mode target.
#[derive(Clone, Default)]
struct Tracking {
    shapes: Vec<Option<DVector<f64>>>,
}

struct Evaluation {
    achieved: Vec<f64>,
    shapes: Vec<Option<DVector<f64>>>,
    modes_info: Vec<Option<(usize, Motion, bool)>>,
}

fn mac(m: &DMatrix<f64>, a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    let ma = m * a;
    let ab = ma.dot(b);
    let aa = ma.dot(a);
    let bb = (m * b).dot(b);
    ab * ab / (aa * bb)
}

fn matches(m: &bushkit_modal::Mode, d: &ModeDescription, sel: &ModeSelector) -> bool {
    !m.rigid
        && sel.kind.is_none_or(|k| d.motion == k)
        && sel.relevant_in.is_none_or(|a| m.relevant_in[a.index()])
        && sel
            .min_eff_mass
            .is_none_or(|(a, f)| m.eff_mass_fraction[a.index()] >= f)
        && sel
            .window_hz
            .is_none_or(|(lo, hi)| m.freq_hz >= lo && m.freq_hz <= hi)
}

fn select_mode(modes: &Modes, descriptions: &[ModeDescription], sel: &ModeSelector) -> Option<usize> {
    let candidates = modes
        .modes
        .iter()
        .zip(descriptions)
        .enumerate()
        .filter(|(_, (m, d))| matches(m, d, sel))
        .map(|(i, (m, _))| (i, m));
    match sel.most_relevant_in {
        Some(a) => candidates
            .max_by(|(_, x), (_, y)| {
                x.eff_mass_fraction[a.index()].total_cmp(&y.eff_mass_fraction[a.index()])
            })
            .map(|(i, _)| i),
        None => candidates
            .min_by(|(_, a), (_, b)| {
                (a.freq_hz - sel.near_hz)
                    .abs()
                    .total_cmp(&(b.freq_hz - sel.near_hz).abs())
            })
            .map(|(i, _)| i),
    }
}

/// The highest local maximum of |T| in a window, refined by golden-section search.
pub fn peak(
    resp: &LinearResponse<'_>,
    spec: &PeakSpec,
    grid: &[f64],
) -> Result<(f64, f64), CalibrationError> {
    let input = resp.base_body(&spec.input)?;
    let out = OutputPoint {
        body: resp.free_body(&spec.output)?,
        offset: [0.0; 3],
    };
    let freqs: Vec<f64> = grid
        .iter()
        .copied()
        .filter(|f| *f >= spec.window_hz.0 && *f <= spec.window_hz.1)
        .collect();
    if freqs.len() < 3 {
        return Err(CalibrationError::Spec(format!(
            "fewer than 3 grid points in window {:?}",
            spec.window_hz
        )));
    }
    let tr: Vec<f64> = resp
        .transmissibility(input, spec.channel, &out, spec.channel, &freqs)?
        .iter()
        .map(|c| c.norm())
        .collect();
    let mut best: Option<usize> = None;
    for i in 1..freqs.len() - 1 {
        if tr[i] > tr[i - 1] && tr[i] >= tr[i + 1] && best.is_none_or(|b| tr[i] > tr[b]) {
            best = Some(i);
        }
    }
    let Some(i) = best else {
        // Monotone in the window: report the end with the larger value (not a true peak).
        let j = if tr[0] >= tr[freqs.len() - 1] {
            0
        } else {
            freqs.len() - 1
        };
        return Ok((freqs[j], tr[j]));
    };
    let eval = |f: f64| -> Result<f64, CalibrationError> {
        Ok(resp.transmissibility(input, spec.channel, &out, spec.channel, &[f])?[0].norm())
    };
    let (mut a, mut b) = (freqs[i - 1], freqs[i + 1]);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (eval(c)?, eval(d)?);
    for _ in 0..40 {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = eval(c)?;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = eval(d)?;
        }
        if (b - a) < 1e-9 * b {
            break;
        }
    }
    let f = 0.5 * (a + b);
    Ok((f, eval(f)?))
}

fn evaluate(
    asm: &Assembly,
    spec: &CalibrationSpec,
    track: &Tracking,
) -> Result<Evaluation, CalibrationError> {
    let an = analyze(asm, spec.gravity)?;
    let resp = LinearResponse::new(&an.lin);
    let mut achieved = Vec::with_capacity(spec.targets.len());
    let mut shapes = Vec::with_capacity(spec.targets.len());
    let mut modes_info = Vec::with_capacity(spec.targets.len());
    for (ti, t) in spec.targets.iter().enumerate() {
        match &t.kind {
            TargetKind::ModeFrequency(sel) => {
                // A selector by character ("the mode with the largest effective mass in x") is
                // re-applied at every evaluation; others follow their mode by shape (MAC).
                let tracked = if sel.most_relevant_in.is_some() {
                    None
                } else {
                    track.shapes.get(ti).and_then(|s| s.as_ref())
                };
                let idx = match tracked {
                    Some(reference) => (0..an.modes.modes.len())
                        .filter(|&i| !an.modes.modes[i].rigid)
                        .max_by(|&i, &j| {
                            let a = mac(&an.lin.m, reference, &an.modes.shapes.column(i).into_owned());
                            let b = mac(&an.lin.m, reference, &an.modes.shapes.column(j).into_owned());
                            a.total_cmp(&b)
                        }),
                    // No mode has the character asked for: report the nearest one in
                    // frequency (its `character_ok` is then false) rather than fail.
                    None => select_mode(&an.modes, &an.descriptions, sel).or_else(|| {
                        (0..an.modes.modes.len())
                            .filter(|&i| !an.modes.modes[i].rigid)
                            .min_by(|&i, &j| {
                                let d = |k: usize| (an.modes.modes[k].freq_hz - sel.near_hz).abs();
                                d(i).total_cmp(&d(j))
                            })
                    }),
                };
                let Some(i) = idx else {
                    return Err(CalibrationError::Target {
                        target: t.name.clone(),
                        reason: format!("no mode matches {sel:?}"),
                    });
                };
                let m = &an.modes.modes[i];
                achieved.push(m.freq_hz);
                shapes.push(Some(an.modes.shapes.column(i).into_owned()));
                let d = &an.descriptions[i];
                let ok = matches(m, d, sel)
                    && sel
                        .most_relevant_in
                        .is_none_or(|_| select_mode(&an.modes, &an.descriptions, sel) == Some(i));
                modes_info.push(Some((m.index, d.motion, ok)));
            }
            TargetKind::PeakFrequency(p) => {
                achieved.push(peak(&resp, p, &spec.freq_grid_hz)?.0);
                shapes.push(None);
                modes_info.push(None);
            }
            TargetKind::PeakAmplitude(p) => {
                achieved.push(peak(&resp, p, &spec.freq_grid_hz)?.1);
                shapes.push(None);
                modes_info.push(None);
            }
            TargetKind::PeakRatio(a, b) => {
                let pa = peak(&resp, a, &spec.freq_grid_hz)?.1;
                let pb = peak(&resp, b, &spec.freq_grid_hz)?.1;
                achieved.push(pa / pb);
                shapes.push(None);
                modes_info.push(None);
            }
        }
    }
    Ok(Evaluation {
        achieved,
        shapes,
        modes_info,
    })
}

fn residuals(spec: &CalibrationSpec, x: &[f64], x0: &[f64], achieved: &[f64]) -> DVector<f64> {
    let mut r = Vec::new();
    for (t, a) in spec.targets.iter().zip(achieved) {
        r.push((a - t.value) / t.sigma);
    }
    for (j, p) in spec.parameters.iter().enumerate() {
        if let Some(s) = p.prior_sigma_ln {
            r.push((x[j] - x0[j]) / s);
        }
    }
    DVector::from_vec(r)
}

fn set(asm: &mut Assembly, spec: &CalibrationSpec, x: &[f64]) -> Result<(), CalibrationError> {
    let values: Vec<(&str, f64)> = spec
        .parameters
        .iter()
        .zip(x)
        .map(|(p, v)| (p.name.as_str(), v.exp()))
        .collect();
    asm.set_parameters(&values)?;
    Ok(())
}

fn check_spec(asm: &Assembly, spec: &CalibrationSpec) -> Result<(), CalibrationError> {
    spec_file::check(asm, spec, None)
}

/// Forward differences of the residuals in ln(p).
struct FiniteDifference<'a> {
    spec: &'a CalibrationSpec,
    /// Prior centres (ln).
    x0: &'a [f64],
    /// Upper bounds (ln): a step that would cross one is taken backwards.
    hi: &'a [f64],
    /// Step in ln(p).
    step: f64,
}

impl FiniteDifference<'_> {
    /// The Jacobian of the residuals `r` at `x` (`asm` set to `x`), one column per parameter,
    /// evaluated in parallel (each evaluation builds its own world).
    fn jacobian(
        &self,
        asm: &Assembly,
        x: &[f64],
        r: &DVector<f64>,
        track: &Tracking,
    ) -> Result<DMatrix<f64>, CalibrationError> {
        use rayon::prelude::*;
        let columns: Vec<Result<DVector<f64>, CalibrationError>> = (0..x.len())
            .into_par_iter()
            .map(|j| {
                let mut xa = x.to_vec();
                let step = if xa[j] + self.step > self.hi[j] {
                    -self.step
                } else {
                    self.step
                };
                xa[j] += step;
                let mut a = asm.clone();
                set(&mut a, self.spec, &xa)?;
                let e = evaluate(&a, self.spec, track)?;
                Ok((residuals(self.spec, &xa, self.x0, &e.achieved) - r) / step)
            })
            .collect();
        let mut jac = DMatrix::zeros(r.len(), x.len());
        for (j, c) in columns.into_iter().enumerate() {
            jac.set_column(j, &c?);
        }
        Ok(jac)
    }
}

/// Calibrate `asm` in place (its parameters end at the fitted values).
pub fn calibrate(asm: &mut Assembly, spec: &CalibrationSpec) -> Result<CalibrationReport, CalibrationError> {
    check_spec(asm, spec)?;
    let np = spec.parameters.len();
    let lo: Vec<f64> = spec.parameters.iter().map(|p| p.lower.ln()).collect();
    let hi: Vec<f64> = spec.parameters.iter().map(|p| p.upper.ln()).collect();
    let mut x: Vec<f64> = spec
        .parameters
        .iter()
        .enumerate()
        .map(|(j, p)| {
            asm.parameter(&p.name)
                .unwrap_or(1.0)
                .max(f64::MIN_POSITIVE)
                .ln()
                .clamp(lo[j], hi[j])
        })
        .collect();
    let x_start = x.clone();
    // The prior is centred on the literature values when given, so a warm start does not move it.
    let x0: Vec<f64> = spec
        .parameters
        .iter()
        .zip(&x_start)
        .map(|(p, &xs)| p.prior_center.map_or(xs, |c| c.max(f64::MIN_POSITIVE).ln()))
        .collect();
    set(asm, spec, &x)?;
    let mut track = Tracking::default();
    let mut ev = evaluate(asm, spec, &track)?;
    track.shapes = ev.shapes.clone();
    let mut r = residuals(spec, &x, &x0, &ev.achieved);
    let mut cost = 0.5 * r.norm_squared();
    let mut history = vec![cost];
    let mut lambda = 1e-3;
    let mut converged = false;
    let mut iterations = 0;
    let mut jac = DMatrix::zeros(r.len(), np);
    // The point `jac` was computed at (the report's uncertainty must be that of the result).
    let mut jac_at: Option<Vec<f64>> = None;
    let fd = FiniteDifference {
        spec,
        x0: &x0,
        hi: &hi,
        step: 1e-5,
    };
    while iterations < spec.max_iterations {
        iterations += 1;
        jac = fd.jacobian(asm, &x, &r, &track)?;
        jac_at = Some(x.clone());
        let jtj = jac.transpose() * &jac;
        let g = jac.transpose() * &r;
        if g.amax() < 1e-12 {
            converged = true;
            break;
        }
        let mut accepted = false;
        for _ in 0..12 {
            let mut a = jtj.clone();
            for k in 0..np {
                a[(k, k)] += lambda * jtj[(k, k)].max(1e-12);
            }
            let Some(step) = a.lu().solve(&(-&g)) else {
                lambda *= 10.0;
                continue;
            };
            let xn: Vec<f64> = (0..np).map(|k| (x[k] + step[k]).clamp(lo[k], hi[k])).collect();
            let mut trial = asm.clone();
            if set(&mut trial, spec, &xn).is_err() {
                lambda *= 4.0;
                continue;
            }
            let Ok(en) = evaluate(&trial, spec, &track) else {
                lambda *= 4.0;
                continue;
            };
            let rn = residuals(spec, &xn, &x0, &en.achieved);
            let cn = 0.5 * rn.norm_squared();
            if cn < cost {
                let dx: f64 = (0..np).map(|k| (xn[k] - x[k]).abs()).fold(0.0, f64::max);
                *asm = trial;
                x = xn;
                r = rn;
                cost = cn;
                ev = en;
                track.shapes = ev.shapes.clone();
                history.push(cost);
                lambda = (lambda / 3.0).max(1e-12);
                accepted = true;
                if dx < 1e-12 {
                    converged = true;
                }
                break;
            }
            lambda *= 4.0;
        }
        if !accepted || converged {
            converged = true;
            break;
        }
    }
    // Sensitivities (unscaled) and uncertainty at the solution: the last Jacobian is that of the
    // point the last iteration started from, so it is evaluated again when a step was accepted
    // at the iteration limit, or when no iteration ran (`max_iterations = 0`: a report of the
    // start point).
    if jac_at.as_deref() != Some(x.as_slice()) {
        jac = fd.jacobian(asm, &x, &r, &track)?;
    }
    let nt = spec.targets.len();
    let mut sens = vec![vec![0.0; np]; nt];
    for i in 0..nt {
        for j in 0..np {
            sens[i][j] = jac[(i, j)] * spec.targets[i].sigma;
        }
    }
    let jtj = jac.transpose() * &jac;
    let cov = jtj
        .clone()
        .pseudo_inverse(1e-12)
        .unwrap_or_else(|_| DMatrix::zeros(np, np));
    let data = jac.rows(0, nt).into_owned();
    let info = data.transpose() * &data;
    let mut corr = vec![vec![0.0; np]; np];
    for a in 0..np {
        for b in 0..np {
            let d = (cov[(a, a)] * cov[(b, b)]).sqrt();
            corr[a][b] = if d > 0.0 { cov[(a, b)] / d } else { 0.0 };
        }
    }
    let max_info = (0..np).map(|j| info[(j, j)]).fold(0.0, f64::max);
    let parameters = spec
        .parameters
        .iter()
        .enumerate()
        .map(|(j, p)| {
            let di = info[(j, j)].sqrt();
            let constrained = match p.prior_sigma_ln {
                Some(s) => di * s > 1.0,
                None => info[(j, j)] > 1e-9 * max_info,
            };
            ParameterResult {
                name: p.name.clone(),
                initial: x_start[j].exp(),
                fitted: x[j].exp(),
                at_bound: (x[j] - lo[j]).abs() < 1e-9 || (x[j] - hi[j]).abs() < 1e-9,
                posterior_sigma_ln: cov[(j, j)].max(0.0).sqrt(),
                data_information: di,
                constrained,
            }
        })
        .collect();
    let targets = target_results(spec, &ev);
    Ok(CalibrationReport {
        targets,
        parameters,
        sensitivities: sens,
        correlation: corr,
        cost_history: history,
        iterations,
        converged,
    })
}

/// Evaluate targets for the assembly as it is (no fitting), e.g. to report a calibrated asset.
pub fn evaluate_targets(
    asm: &Assembly,
    spec: &CalibrationSpec,
) -> Result<Vec<TargetResult>, CalibrationError> {
    let ev = evaluate(asm, spec, &Tracking::default())?;
    Ok(target_results(spec, &ev))
}

/// Targets against what an evaluation achieved; `character_ok` only for mode targets that
/// demand a character.
fn target_results(spec: &CalibrationSpec, ev: &Evaluation) -> Vec<TargetResult> {
    spec.targets
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let a = ev.achieved[i];
            TargetResult {
                name: t.name.clone(),
                target: t.value,
                achieved: a,
                error: a - t.value,
                rel_error: (a - t.value) / t.value.abs().max(f64::MIN_POSITIVE),
                character_ok: ev.modes_info[i].and_then(|(_, _, ok)| match &t.kind {
                    TargetKind::ModeFrequency(s)
                        if s.kind.is_some()
                            || s.relevant_in.is_some()
                            || s.min_eff_mass.is_some()
                            || s.most_relevant_in.is_some() =>
                    {
                        Some(ok)
                    }
                    _ => None,
                }),
                mode: ev.modes_info[i].map(|(idx, k, _)| (idx, k.label().to_string())),
            }
        })
        .collect()
}
