//! The linear model of the robot: the plate fixed, each revolute joint locked by a bushing that
//! is rigid but for its servo about the joint axis, its modes under gravity, and the mode a tap
//! excites most.

use std::f64::consts::PI;

use anyhow::{Context, Result, bail, ensure};
use bushkit_modal::{Analysis, LinearModel, Modes, analyze, damped_modes};
use bushkit_model::{JointKind, Model, ModelBushing, ModelJoint};
use bushkit_urdf::Imported;

use crate::{ModeRow, TAP_N_S, Tap, WELD_N_M, WELD_N_M_RAD};

/// Position servo of a joint: `τ = −k·(θ − θ₀) − c·θ̇` about its axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Servo {
    /// k [N·m/rad].
    pub stiffness: f64,
    /// c [N·m·s/rad].
    pub damping: f64,
}

/// The servos of `isolated_arm.urdf`: the stiffness of a small arm's harmonic-drive joint with
/// its position loop closed \[assumption\], about 0.1 of critical damping on the arm's inertia.
pub fn servo(joint: &str) -> Servo {
    match joint {
        "shoulder" => Servo {
            stiffness: 2e4,
            damping: 25.0,
        },
        _ => Servo {
            stiffness: 1e4,
            damping: 8.0,
        },
    }
}

/// The linear model's version of the robot: the plate fixed, each revolute joint a bushing
/// (rigid but for the servo about its axis; `rigid_arm`: rigid about its axis too, the arm as
/// one rigid assembly).
///
/// # Errors
/// No body `plate`, a joint that is not revolute, or one with a coordinate spring or damper.
pub fn linear_model(imported: &Imported, rigid_arm: bool) -> Result<Model> {
    let mut model = imported.model.clone();
    let plate = model
        .bodies
        .iter_mut()
        .find(|b| b.name == "plate")
        .context("no body `plate`")?;
    plate.fixed = true;
    // The joints become bushings here: the linear model knows no rapier joint.
    let joints = std::mem::take(&mut model.joints);
    for j in &joints {
        let JointKind::Revolute { axis, .. } = j.kind else {
            bail!(
                "joint `{}`: only revolute joints are locked by this study",
                j.name
            );
        };
        // rapier's joints in the simulation carry no coordinate spring or damper, so the linear
        // model takes none either: a file that declares them is not this study's robot.
        ensure!(
            j.damping == 0.0 && j.spring.is_none(),
            "joint `{}`: coordinate damping or spring declared, which the simulation would ignore",
            j.name
        );
        let s = if rigid_arm {
            Servo {
                stiffness: WELD_N_M_RAD,
                damping: 0.0,
            }
        } else {
            servo(&j.name)
        };
        model.bushings.push(joint_bushing(j, axis, s));
    }
    Ok(model)
}

/// A bushing in place of a revolute joint, in the joint frame: `K = k_weld` on translations,
/// `k_weld·(I − a·aᵀ) + k_servo·a·aᵀ` on rotations, `C = c_servo·a·aᵀ`.
fn joint_bushing(j: &ModelJoint, axis: [f64; 3], s: Servo) -> ModelBushing {
    let norm = axis.iter().map(|x| x * x).sum::<f64>().sqrt();
    let a = axis.map(|x| x / norm);
    let mut k = [[0.0; 6]; 6];
    let mut c = [[0.0; 6]; 6];
    for i in 0..3 {
        k[i][i] = WELD_N_M;
        for m in 0..3 {
            let aa = a[i] * a[m];
            let identity = if i == m { 1.0 } else { 0.0 };
            k[3 + i][3 + m] = WELD_N_M_RAD * (identity - aa) + s.stiffness * aa;
            c[3 + i][3 + m] = s.damping * aa;
        }
    }
    ModelBushing {
        name: format!("{} (locked)", j.name),
        body_a: j.parent.clone(),
        body_c: j.child.clone(),
        body_a_from_frame_a: j.parent_from_joint,
        body_c_from_frame_c: j.child_from_joint,
        stiffness: k,
        damping: c,
        preload: [0.0; 6],
        rest: [0.0; 6],
        source: j.source.clone(),
    }
}

/// Static equilibrium under gravity, linearization, modes and their description (the import's
/// gravity −z: z up, x forward).
///
/// # Errors
/// As [`bushkit_modal::analyze`].
pub fn linear_modes(model: &Model) -> Result<Analysis> {
    Ok(analyze(model, true)?)
}

/// Summaries of the `count` lowest elastic modes.
///
/// # Errors
/// The state-space eigen solve's.
pub fn mode_rows(an: &Analysis, count: usize) -> Result<Vec<ModeRow>> {
    let (lin, modes) = (&an.lin, &an.modes);
    let damped = damped_modes(lin)?;
    let mut rows = Vec::new();
    for (i, m) in modes
        .modes
        .iter()
        .enumerate()
        .filter(|(_, m)| !m.rigid)
        .take(count)
    {
        let phi = modes.shapes.column(i);
        let mut best = (String::new(), 0.0);
        let mut total = 0.0;
        for b in lin.bodies.iter().filter(|b| b.base.is_none()) {
            let mut e = 0.0;
            for (a, d) in b.dofs.iter().enumerate() {
                let Some(d) = d else { continue };
                let inertia = if a < 3 { b.mass } else { b.inertia[a - 3][a - 3] };
                e += inertia * phi[*d] * phi[*d];
            }
            total += e;
            if e > best.1 {
                best = (b.name.clone(), e);
            }
        }
        let nearest = damped
            .iter()
            .min_by(|x, y| {
                (x.freq_hz - m.freq_hz)
                    .abs()
                    .total_cmp(&(y.freq_hz - m.freq_hz).abs())
            })
            .map_or(f64::NAN, |d| d.damped_freq_hz);
        rows.push(ModeRow {
            index: m.index,
            freq_hz: m.freq_hz,
            damped_freq_hz: nearest,
            damping_ratio: m.damping_ratio,
            eff_mass_pct: [0, 1, 2].map(|k| 100.0 * m.eff_mass_fraction[k]),
            body: (best.0, best.1 / total.max(f64::MIN_POSITIVE)),
            motion: an.descriptions[i].motion,
            region: an.descriptions[i].region_label().to_string(),
        });
    }
    Ok(rows)
}

/// The linear model's prediction for a tap: the mode whose free velocity response in the
/// measured channel has the highest DFT peak over a record of `record_s`. Mode r contributes
/// `v_r(t) = a_r·e^{−σ_r t}·cos(ω_r t)` with `a_r = φ_r(ch)·φ_rᵀ·Q` for the generalized impulse Q
/// of the tap (mass-normalised modes, light damping, σ_r = ζ_r·ω_r), whose DFT peaks at
/// `|a_r|·(1 − e^{−σ_r T})/(2σ_r)`.
///
/// # Errors
/// The measured channel is locked.
pub fn predicted_mode(
    lin: &LinearModel,
    modes: &Modes,
    turret: usize,
    tap: &Tap,
    record_s: f64,
) -> Result<usize> {
    let b = &lin.bodies[turret];
    let d = tap.direction;
    let r = tap.offset;
    let moment = [
        r[1] * d[2] - r[2] * d[1],
        r[2] * d[0] - r[0] * d[2],
        r[0] * d[1] - r[1] * d[0],
    ];
    let q: Vec<(usize, f64)> = (0..6)
        .filter_map(|a| b.dofs[a].map(|dof| (dof, TAP_N_S * if a < 3 { d[a] } else { moment[a - 3] })))
        .collect();
    let ch = b.dofs[tap.channel.index()].context("the measured channel is locked")?;
    let mut best = (0, 0.0);
    for (i, m) in modes.modes.iter().enumerate().filter(|(_, m)| !m.rigid) {
        let phi = modes.shapes.column(i);
        let modal_impulse: f64 = q.iter().map(|(dof, qi)| phi[*dof] * qi).sum();
        let sigma = (m.damping_ratio * 2.0 * PI * m.freq_hz).max(1e-9);
        let height = (phi[ch] * modal_impulse).abs() * (1.0 - (-sigma * record_s).exp()) / (2.0 * sigma);
        if height > best.1 {
            best = (i, height);
        }
    }
    Ok(best.0)
}
