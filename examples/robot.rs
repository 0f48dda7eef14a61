//! A small robot from URDF (`assets/urdf/isolated_arm.urdf`, imported with `bushkit-urdf`): a
//! two-link arm on revolute joints, held by position servos, on a turret that stands on elastomer
//! isolators (a bushing) on a base plate that rests on the floor by contact, with a gripper on a
//! compliant wrist (a second bushing). Every link has a box collider.
//!
//! * **Linear model** (bushkit-modal knows bushings and springs, not rapier's joints or
//!   contacts): the plate is taken as fixed (it is held by its weight on the floor), and each
//!   revolute joint is *locked* by a bushing in its place: rigid (1e8 N/m, 1e6 N·m/rad) in the five
//!   directions the joint constrains and, about its axis, the servo's stiffness and damping. With
//!   a rigid servo this is the arm as one rigid assembly; with the servo's finite gains it is the
//!   exact linearization of a servo-held revolute joint. Static equilibrium under gravity, then
//!   modes.
//! * **Simulation**: the same robot in rapier through `bushkit_core::World::step`, with the real
//!   revolute joints (rapier joint motors as the servos, `MotorModel::ForceBased`), the colliders,
//!   and the plate on the floor by contact and friction. After settling at the equilibrium, the
//!   turret is tapped (an impulse) four ways; the dominant frequency of its velocity
//!   is the peak of the DFT of the free response, compared with the linear mode that the linear
//!   model predicts to dominate that response.
//!
//! Writes CSV and SVG to `out/robot/`. Details and how to build your own: `docs/robot.md`.
//!
//! ```text
//! cargo run --release --example robot            # 2 s of free response per tap
//! cargo run --release --example robot -- --quick # CI: 0.8 s per tap
//! ```
//! `CI=true` also selects the quick mode.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, ensure};
use bushkit::assembly::{Model, ModelBushing};
use bushkit::core::World;
use bushkit::core::rapier::dynamics::{JointAxis, MotorModel, RigidBodyHandle};
use bushkit::core::rapier::math::Vector;
use bushkit::modal::{
    Axis, EquilibriumOptions, LinearModel, ModeOptions, Modes, damped_modes, equilibrium, linearize,
    modes_with,
};
use bushkit::plot::{CurvePlot, Series};
use bushkit_urdf::{Imported, JointKind, JointSpec, import_urdf_file};

/// Simulation time step \[s\] (the stiffest bushing, the wrist, is 35 Hz: ω·dt ≈ 0.02).
const DT_S: f64 = 1e-4;
/// Time at rest after the robot is placed at its equilibrium, before the tap \[s\].
const SETTLE_S: f64 = 0.3;
/// Tap impulse on the turret [N·s]: about 0.05 m/s on the 9.3 kg that the isolators carry.
const TAP_N_S: f64 = 0.5;
/// The record is decimated to this rate for the DFT \[Hz\].
const DFT_RATE_HZ: f64 = 1000.0;
/// DFT search band \[Hz\].
const DFT_BAND_HZ: (f64, f64) = (2.0, 100.0);
/// Stiffness of the locked directions of a joint in the linear model [N/m, N·m/rad].
const WELD_N_M: f64 = 1e8;
const WELD_N_M_RAD: f64 = 1e6;

/// Position servo of a joint: `τ = −k·(θ − θ₀) − c·θ̇` about its axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Servo {
    /// k [N·m/rad].
    pub stiffness: f64,
    /// c [N·m·s/rad].
    pub damping: f64,
}

/// The servos of `isolated_arm.urdf`: the stiffness of a small arm's harmonic-drive joint with
/// its position loop closed [assumption], about 0.1 of critical damping on the arm's inertia.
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

/// What to run.
#[derive(Clone, Debug)]
pub struct RobotOptions {
    /// The URDF.
    pub urdf: PathBuf,
    /// Quick mode (CI): shorter records.
    pub quick: bool,
    /// Where to write CSV and SVG (`None`: nothing).
    pub out_dir: Option<PathBuf>,
}

impl RobotOptions {
    /// The shipped robot, relative to the workspace root.
    pub fn new(quick: bool) -> Self {
        Self {
            urdf: Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/urdf/isolated_arm.urdf"),
            quick,
            out_dir: None,
        }
    }
}

/// One tap of the turret.
#[derive(Clone, Copy, Debug)]
pub struct Tap {
    /// Name.
    pub name: &'static str,
    /// Impulse direction (unit, world axes).
    pub direction: [f64; 3],
    /// Point of application, relative to the turret's centre of mass at rest \[m\].
    pub offset: [f64; 3],
    /// The measured channel of the turret: its velocity along this axis.
    pub channel: Axis,
}

/// Fore-aft and lateral at the turret's top edge (translation and rocking), vertical at a top
/// corner (bounce and rocking), tangential at a side (yaw).
pub const TAPS: [Tap; 4] = [
    Tap {
        name: "fore-aft",
        direction: [1.0, 0.0, 0.0],
        offset: [0.0, 0.0, 0.06],
        channel: Axis::X,
    },
    Tap {
        name: "lateral",
        direction: [0.0, 1.0, 0.0],
        offset: [0.0, 0.0, 0.06],
        channel: Axis::Y,
    },
    Tap {
        name: "vertical",
        direction: [0.0, 0.0, -1.0],
        offset: [0.1, 0.1, 0.06],
        channel: Axis::Z,
    },
    Tap {
        name: "twist",
        direction: [0.0, 1.0, 0.0],
        offset: [0.125, 0.0, 0.0],
        channel: Axis::Rz,
    },
];

/// A mode of the linear model, summarised.
#[derive(Clone, Debug)]
pub struct ModeRow {
    /// 1-based.
    pub index: usize,
    /// Undamped natural frequency \[Hz\].
    pub freq_hz: f64,
    /// Damped natural frequency of the state-space eigenvalue nearest to it \[Hz\].
    pub damped_freq_hz: f64,
    /// Modal damping ratio.
    pub damping_ratio: f64,
    /// Effective mass in x, y, z [% of the free mass].
    pub eff_mass_pct: [f64; 3],
    /// The body with the most kinetic energy and its share.
    pub body: (String, f64),
    /// Kind of motion (bushkit-modal's classification, z up and x forward).
    pub kind: &'static str,
}

/// One tap, simulated and predicted.
#[derive(Clone, Debug)]
pub struct TapResult {
    /// The tap.
    pub tap: Tap,
    /// DFT peak of the simulated free response \[Hz\].
    pub sim_freq_hz: f64,
    /// The linear mode predicted to dominate that response (1-based) and its frequency \[Hz\].
    pub mode: usize,
    /// Its undamped natural frequency \[Hz\] (the velocity DFT of one damped mode peaks there).
    pub linear_freq_hz: f64,
    /// `sim / linear − 1`.
    pub rel_error: f64,
    /// DFT magnitude (Hz, |V|) of the simulated velocity.
    pub spectrum: Vec<(f64, f64)>,
    /// The decimated record (s, m/s or rad/s).
    pub record: Vec<(f64, f64)>,
}

/// Everything the example computes.
#[derive(Clone, Debug)]
pub struct RobotReport {
    /// Import warnings.
    pub warnings: Vec<String>,
    /// Bodies, bushings, joints, colliders of the simulated robot.
    pub counts: (usize, usize, usize, usize),
    /// Mass carried by the isolators \[kg\] and by the floor \[kg\].
    pub masses: (f64, f64),
    /// Lowest modes (the locked-joint weld modes in the kHz are left out).
    pub modes: Vec<ModeRow>,
    /// The same lowest frequencies with rigid joints (the arm one rigid assembly) \[Hz\].
    pub rigid_arm_freqs_hz: Vec<f64>,
    /// Taps.
    pub taps: Vec<TapResult>,
    /// Floor contact force on the plate at the tap / total weight.
    pub contact_ratio: f64,
    /// Largest servo deflection from the commanded pose during the records [rad].
    pub max_joint_error_rad: f64,
}

/// The linear model's version of the robot: the plate fixed, each revolute joint a bushing
/// (rigid but for the servo about its axis; `rigid_arm`: rigid about its axis too, the arm as
/// one rigid assembly).
pub fn linear_model(imported: &Imported, rigid_arm: bool) -> Result<Model> {
    let mut model = imported.model.clone();
    let plate = model
        .bodies
        .iter_mut()
        .find(|b| b.name == "plate")
        .context("no body `plate`")?;
    plate.fixed = true;
    for j in &imported.joints {
        let JointKind::Revolute { axis, .. } = j.kind else {
            anyhow::bail!(
                "joint `{}`: only revolute joints are locked by this example",
                j.name
            );
        };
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
fn joint_bushing(j: &JointSpec, axis: [f64; 3], s: Servo) -> ModelBushing {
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

/// The simulated robot: the import's world with the servos on its joints.
fn simulation_world(imported: &Imported) -> Result<(World, bushkit_urdf::Handles)> {
    let (mut world, handles) = imported.build()?;
    for (name, h) in &handles.joints {
        let s = servo(name);
        let joint = world
            .physics
            .impulse_joints
            .get_mut(*h, true)
            .with_context(|| format!("joint `{name}`"))?;
        joint
            .data
            .set_motor_model(JointAxis::AngX, MotorModel::ForceBased);
        joint
            .data
            .set_motor_position(JointAxis::AngX, 0.0, s.stiffness, s.damping);
    }
    world.set_dt(DT_S);
    Ok((world, handles))
}

/// Equilibrium under gravity, linearization and modes (classified with z up, x forward).
fn linear_modes(model: &Model) -> Result<(LinearModel, Modes)> {
    let built = model.build()?;
    let eq = equilibrium(&built.world, &EquilibriumOptions::default())?;
    let lin = linearize(&built.world, &eq)?;
    let modes = modes_with(
        &lin,
        &ModeOptions {
            axes: Some([2, 0, 1]),
            ..ModeOptions::default()
        },
    )?;
    Ok((lin, modes))
}

/// Summaries of the lowest modes.
fn mode_rows(lin: &LinearModel, modes: &Modes, count: usize) -> Result<Vec<ModeRow>> {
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
            kind: m.kind.label(),
        });
    }
    Ok(rows)
}

/// The linear model's prediction for a tap: the mode whose free velocity response in the
/// measured channel has the highest DFT peak over a record of `record_s`. Mode r contributes
/// `v_r(t) = a_r·e^{−σ_r t}·cos(ω_r t)` with `a_r = φ_r(ch)·φ_rᵀ·Q` for the generalized impulse Q
/// of the tap (mass-normalised modes, light damping, σ_r = ζ_r·ω_r), whose DFT peaks at
/// `|a_r|·(1 − e^{−σ_r T})/(2σ_r)`.
fn predicted_mode(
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

/// `|Σ v_n e^{−iωt_n}|` of a uniformly sampled record.
fn dft_magnitude(record: &[(f64, f64)], freq_hz: f64) -> f64 {
    let w = 2.0 * PI * freq_hz;
    let (mut re, mut im) = (0.0, 0.0);
    for (t, v) in record {
        re += v * (w * t).cos();
        im -= v * (w * t).sin();
    }
    (re * re + im * im).sqrt()
}

/// The DFT magnitude on a grid over the band and its highest peak, refined by golden-section
/// search within one grid step (Hz).
fn dft_peak(record: &[(f64, f64)]) -> (f64, Vec<(f64, f64)>) {
    let step = 0.05;
    let n = ((DFT_BAND_HZ.1 - DFT_BAND_HZ.0) / step).round() as usize;
    let spectrum: Vec<(f64, f64)> = (0..=n)
        .map(|i| {
            let f = DFT_BAND_HZ.0 + step * i as f64;
            (f, dft_magnitude(record, f))
        })
        .collect();
    let top = spectrum
        .iter()
        .copied()
        .fold((0.0, f64::NEG_INFINITY), |a, p| if p.1 > a.1 { p } else { a });
    let (mut lo, mut hi) = (top.0 - step, top.0 + step);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..40 {
        let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if dft_magnitude(record, x1) > dft_magnitude(record, x2) {
            hi = x2;
        } else {
            lo = x1;
        }
    }
    (0.5 * (lo + hi), spectrum)
}

/// Normal force of the floor on the plate \[N\], from the last step's contact impulses.
fn floor_force(world: &World, plate: RigidBodyHandle) -> f64 {
    let ground = world.ground();
    let parent = |c| world.physics.colliders.get(c).and_then(|c| c.parent());
    world
        .physics
        .narrow_phase
        .contact_pairs()
        .filter(|p| {
            let (a, b) = (parent(p.collider1), parent(p.collider2));
            (a == Some(plate) && b == Some(ground)) || (a == Some(ground) && b == Some(plate))
        })
        .map(|p| p.total_impulse().z.abs() / world.options().dt)
        .sum()
}

/// Largest deviation of a revolute joint from its commanded angle (zero at the file's pose).
fn joint_error(world: &World, imported: &Imported, handles: &bushkit_urdf::Handles) -> f64 {
    let mut worst: f64 = 0.0;
    for j in &imported.joints {
        let (Some(p), Some(c)) = (handles.body(&j.parent), handles.body(&j.child)) else {
            continue;
        };
        let (Some(p), Some(c)) = (world.body(p), world.body(c)) else {
            continue;
        };
        let fp = *p.position() * j.parent_from_joint.to_pose();
        let fc = *c.position() * j.child_from_joint.to_pose();
        worst = worst.max((fp.rotation.inverse() * fc.rotation).to_scaled_axis().length());
    }
    worst
}

/// Run the example.
pub fn run(opts: &RobotOptions) -> Result<RobotReport> {
    let imported =
        import_urdf_file(&opts.urdf).with_context(|| format!("importing {}", opts.urdf.display()))?;

    // --- linear model: plate fixed, joints locked, equilibrium under gravity
    let (lin, modes) = linear_modes(&linear_model(&imported, false)?)?;
    let rows = mode_rows(&lin, &modes, 10)?;
    let (_, rigid) = linear_modes(&linear_model(&imported, true)?)?;
    let rigid_arm_freqs_hz: Vec<f64> = rigid
        .modes
        .iter()
        .filter(|m| !m.rigid)
        .take(10)
        .map(|m| m.freq_hz)
        .collect();
    let turret = lin.body_index("turret").context("no body `turret`")?;

    // --- simulation
    let record_s = if opts.quick { 0.8 } else { 2.0 };
    let every = (1.0 / (DFT_RATE_HZ * DT_S)).round() as usize;
    let mut taps = Vec::new();
    let mut contact_ratio = f64::NAN;
    let mut max_joint_error: f64 = 0.0;
    let mut counts = (0, 0, 0, 0);
    for tap in TAPS {
        let (mut world, handles) = simulation_world(&imported)?;
        counts = (
            world.physics.bodies.len() - 1,
            world.bushings.len(),
            world.physics.impulse_joints.len(),
            world.physics.colliders.len(),
        );
        // Start at the linear model's equilibrium (the arm sags onto its servos, the turret onto
        // its isolators); the plate settles into its contact during SETTLE_S.
        for b in lin.bodies.iter().filter(|b| b.base.is_none()) {
            let h = handles
                .body(&b.name)
                .with_context(|| format!("no body `{}` in the simulation", b.name))?;
            let rb = world.body_mut(h).context("body")?;
            rb.set_position(b.state.world_from_body, true);
            rb.set_linvel(Vector::ZERO, true);
            rb.set_angvel(Vector::ZERO, true);
        }
        let settle_steps = (SETTLE_S / DT_S).round() as usize;
        for _ in 0..settle_steps {
            world.step()?;
        }
        let plate = handles.body("plate").context("no body `plate`")?;
        let turret_h = handles.body("turret").context("no body `turret`")?;
        let weight: f64 = imported.model.bodies.iter().map(|b| b.mass).sum::<f64>() * 9.81;
        contact_ratio = floor_force(&world, plate) / weight;
        let rb = world.body_mut(turret_h).context("turret")?;
        let com = rb.center_of_mass();
        let point = com + Vector::from_array(tap.offset);
        rb.apply_impulse_at_point(Vector::from_array(tap.direction) * TAP_N_S, point, true);
        world.reset_velocity_history();
        let read = |w: &World| -> f64 {
            w.body(turret_h).map_or(f64::NAN, |rb| {
                let c = tap.channel.index();
                if c < 3 { rb.linvel()[c] } else { rb.angvel()[c - 3] }
            })
        };
        let steps = (record_s / DT_S).round() as usize;
        let mut record = Vec::with_capacity(steps / every + 1);
        for n in 0..steps {
            world.step()?;
            if n % every == 0 {
                record.push((n as f64 * DT_S, read(&world)));
            }
            if n % 100 == 0 {
                max_joint_error = max_joint_error.max(joint_error(&world, &imported, &handles));
            }
        }
        ensure!(
            record.iter().all(|(_, v)| v.is_finite()),
            "tap {}: the simulation diverged",
            tap.name
        );
        let (sim_freq_hz, spectrum) = dft_peak(&record);
        let i = predicted_mode(&lin, &modes, turret, &tap, record_s)?;
        let linear_freq_hz = modes.modes[i].freq_hz;
        taps.push(TapResult {
            tap,
            sim_freq_hz,
            mode: modes.modes[i].index,
            linear_freq_hz,
            rel_error: sim_freq_hz / linear_freq_hz - 1.0,
            spectrum,
            record,
        });
    }

    let carried: f64 = imported
        .model
        .bodies
        .iter()
        .filter(|b| b.name != "plate")
        .map(|b| b.mass)
        .sum();
    let report = RobotReport {
        warnings: imported.warnings.clone(),
        counts,
        masses: (carried, imported.model.bodies.iter().map(|b| b.mass).sum()),
        modes: rows,
        rigid_arm_freqs_hz,
        taps,
        contact_ratio,
        max_joint_error_rad: max_joint_error,
    };
    if let Some(dir) = &opts.out_dir {
        write_outputs(&report, dir)?;
    }
    Ok(report)
}

/// The report as text.
pub fn render(r: &RobotReport) -> String {
    let mut s = String::new();
    let (b, k, j, c) = r.counts;
    let _ = writeln!(
        s,
        "Robot (assets/urdf/isolated_arm.urdf): {b} bodies, {k} bushings (isolators, wrist), {j} revolute joints held by servos, {c} colliders"
    );
    let _ = writeln!(
        s,
        "The isolators carry {:.2} kg; the floor carries {:.2} kg by contact (contact force / weight at the tap: {:.4})",
        r.masses.0, r.masses.1, r.contact_ratio
    );
    let _ = writeln!(
        s,
        "Import warnings: {}",
        if r.warnings.is_empty() {
            "none".to_string()
        } else {
            r.warnings.join("; ")
        }
    );
    let _ = writeln!(
        s,
        "\nLinear model (plate fixed, joints locked with their servo stiffness, equilibrium under gravity):"
    );
    let _ = writeln!(
        s,
        " #   f [Hz]  f_d [Hz]   ζ [-]   eff. mass x/y/z [%]   kind                   most kinetic energy"
    );
    for m in &r.modes {
        let _ = writeln!(
            s,
            "{:>2}  {:7.3}  {:7.3}  {:6.4}   {:5.1} {:5.1} {:5.1}      {:<22} {} ({:.0} %)",
            m.index,
            m.freq_hz,
            m.damped_freq_hz,
            m.damping_ratio,
            m.eff_mass_pct[0],
            m.eff_mass_pct[1],
            m.eff_mass_pct[2],
            m.kind,
            m.body.0,
            100.0 * m.body.1
        );
    }
    let rigid: Vec<String> = r.rigid_arm_freqs_hz.iter().map(|f| format!("{f:.2}")).collect();
    let _ = writeln!(
        s,
        "With rigid joints instead of servos (the arm one rigid assembly): {} Hz",
        rigid.join(", ")
    );
    let _ = writeln!(
        s,
        "\nTaps of {TAP_N_S} N·s on the turret, rapier simulation (joints, contacts) against the linear model:"
    );
    let _ = writeln!(
        s,
        "tap        channel   simulated DFT peak   linear mode   linear f   difference"
    );
    for t in &r.taps {
        let _ = writeln!(
            s,
            "{:<10} {:<7}   {:10.3} Hz        #{:<3}        {:7.3} Hz   {:+6.2} %",
            t.tap.name,
            t.tap.channel.label(),
            t.sim_freq_hz,
            t.mode,
            t.linear_freq_hz,
            100.0 * t.rel_error
        );
    }
    let _ = writeln!(
        s,
        "Largest servo deflection from the commanded pose: {:.2e} rad",
        r.max_joint_error_rad
    );
    s
}

/// CSV and SVG.
fn write_outputs(r: &RobotReport, dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let mut csv =
        String::from("index,freq_hz,damped_freq_hz,damping_ratio,eff_x_pct,eff_y_pct,eff_z_pct,kind,body\n");
    for m in &r.modes {
        writeln!(
            csv,
            "{},{:.6},{:.6},{:.6},{:.3},{:.3},{:.3},{},{}",
            m.index,
            m.freq_hz,
            m.damped_freq_hz,
            m.damping_ratio,
            m.eff_mass_pct[0],
            m.eff_mass_pct[1],
            m.eff_mass_pct[2],
            m.kind,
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

fn main() -> Result<()> {
    let start = Instant::now();
    let quick = std::env::args().any(|a| a == "--quick")
        || std::env::var("CI").is_ok_and(|v| v == "true" || v == "1");
    let mut opts = RobotOptions::new(quick);
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("out/robot");
    opts.out_dir = Some(out.clone());
    let report = run(&opts)?;
    print!("{}", render(&report));
    println!("\nCSV and SVG in {}", out.display());
    println!(
        "Total wall time {:.1} s{}",
        start.elapsed().as_secs_f64(),
        if quick { " (quick mode)" } else { "" }
    );
    Ok(())
}
