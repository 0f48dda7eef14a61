//! The linear model of the robot: the plate fixed, the arm on its real revolute joints held by
//! the servos (a spring and a damper on each joint coordinate), its modes under gravity, and the
//! mode a tap excites most.

use std::f64::consts::PI;

use anyhow::{Context, Result, bail, ensure};
use bushkit_modal::{Analysis, LinearModel, Modes, analyze, damped_modes};
use bushkit_model::{JointKind, JointSpring, Model};
use bushkit_urdf::Imported;

use crate::{ModeRow, TAP_N_S, Tap};

/// Position servo of a joint: `τ = −k·(θ − θ₀) − c·θ̇` about its axis, θ₀ = the file's pose.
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

/// The robot with its servos: every revolute joint of the import gets the [`servo`] of its name
/// as a joint spring (reference 0: the file's pose is the commanded pose) and joint damping. The
/// model builds them as force elements on the joint coordinate, so the simulation and the linear
/// model see the same servo.
///
/// # Errors
/// A joint that is not revolute, or one whose file already declares a coordinate spring or
/// damper (the study would silently replace it).
pub fn servo_model(imported: &Imported) -> Result<Model> {
    let mut model = imported.model.clone();
    for j in &mut model.joints {
        if !matches!(j.kind, JointKind::Revolute { .. }) {
            bail!(
                "joint `{}`: only revolute joints are servo-held by this study",
                j.name
            );
        }
        ensure!(
            j.damping == 0.0 && j.spring.is_none(),
            "joint `{}`: the file declares coordinate damping or a spring; this study puts its own servo there",
            j.name
        );
        let s = servo(&j.name);
        j.spring = Some(JointSpring {
            stiffness: s.stiffness,
            reference: 0.0,
        });
        j.damping = s.damping;
    }
    Ok(model)
}

/// The linear model's version of the robot: the plate fixed (it is held by its weight on the
/// floor), the arm on its real joints with the servos (`rigid_arm`: every joint welded instead,
/// the arm one rigid assembly).
///
/// # Errors
/// As [`servo_model`], or no body `plate`.
pub fn linear_model(imported: &Imported, rigid_arm: bool) -> Result<Model> {
    let mut model = servo_model(imported)?;
    let plate = model
        .bodies
        .iter_mut()
        .find(|b| b.name == "plate")
        .context("no body `plate`")?;
    plate.fixed = true;
    if rigid_arm {
        for j in &mut model.joints {
            j.kind = JointKind::Fixed;
            j.spring = None;
            j.damping = 0.0;
        }
    }
    Ok(model)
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
