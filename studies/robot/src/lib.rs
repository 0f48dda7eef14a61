//! The robot study: a small robot from URDF (`assets/urdf/isolated_arm.urdf`, imported with `bushkit-urdf`): a
//! two-link arm on revolute joints, held by position servos, on a turret that stands on elastomer
//! isolators (a bushing) on a base plate that rests on the floor by contact, with a gripper on a
//! compliant wrist (a second bushing). Every link has a box collider.
//!
//! * **Linear model**: the plate is taken as fixed (it is held by its weight on the floor); the
//!   arm stays on its real revolute joints, each held by its servo, a spring and a damper on the
//!   joint coordinate ([`servo_model`]). bushkit-modal linearizes in the joint coordinates (the
//!   joint tree's minimal coordinates, ADR 0005). Static equilibrium under gravity, then modes;
//!   with the joints welded, the arm as one rigid assembly for comparison.
//! * **Simulation**: the same robot in rapier through `bushkit_core::World::step`, with the real
//!   revolute joints (rapier impulse joints; the servos are the same joint-coordinate force
//!   elements the linear model sees), the colliders,
//!   and the plate on the floor by contact and friction. After settling at the equilibrium, the
//!   turret is tapped (an impulse) four ways; the dominant frequency of its velocity
//!   is the peak of the DFT of the free response, compared with the linear mode that the linear
//!   model predicts to dominate that response.
//!
//! [`run`] computes a [`RobotReport`], [`render()`] prints it, [`RobotOptions::out_dir`] receives
//! CSV and SVG (`cargo run --release --example robot` writes them to `out/robot/`). Details and
//! how to build your own: `docs/robot.md`.

pub mod dft;
pub mod linear;
mod output;
mod render;
pub mod simulation;

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, ensure};
use bushkit_core::World;
use bushkit_core::rapier::math::Vector;
use bushkit_modal::{Axis, Motion};
use bushkit_urdf::import_urdf_file;

pub use linear::{Servo, linear_model, servo, servo_model};
pub use render::render;

use crate::dft::dft_peak;
use crate::linear::{linear_modes, mode_rows, predicted_mode};
use crate::simulation::{floor_force, joint_error, simulation_world};

/// Simulation time step \[s\], with the implicit integrator: the servos are stiff joint-coordinate
/// springs on light links (explicit limit ≈ 9.4e-6 s), the trapezoid's period error at the
/// highest tapped mode (28 Hz) is (ω·dt)²/12 ≈ 0.08 %.
pub const DT_S: f64 = 5e-4;
/// Time at rest after the robot is placed at its equilibrium, before the tap \[s\].
pub const SETTLE_S: f64 = 0.3;
/// Tap impulse on the turret [N·s]: about 0.05 m/s on the 9.3 kg that the isolators carry.
pub const TAP_N_S: f64 = 0.5;
/// The record is decimated to this rate for the DFT \[Hz\].
pub const DFT_RATE_HZ: f64 = 1000.0;
/// DFT search band \[Hz\].
pub const DFT_BAND_HZ: (f64, f64) = (2.0, 100.0);

/// A file of the workspace's `assets/` directory, by its path relative to it.
pub fn asset(path: &str) -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    // `studies/<study>` → the workspace root, without `..` in the paths that messages print.
    manifest
        .ancestors()
        .nth(2)
        .unwrap_or(manifest)
        .join("assets")
        .join(path)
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
    /// The shipped robot (`assets/urdf/isolated_arm.urdf`), no files written.
    pub fn new(quick: bool) -> Self {
        Self {
            urdf: asset("urdf/isolated_arm.urdf"),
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
    /// What the mode does, relative to the model's axes (z up, x forward: the import's gravity).
    pub motion: Motion,
    /// Region of the largest strain share, from the model's body tags.
    pub region: String,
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

/// Everything the study computes.
#[derive(Clone, Debug)]
pub struct RobotReport {
    /// Import warnings.
    pub warnings: Vec<String>,
    /// Bodies, bushings, joints, colliders of the simulated robot.
    pub counts: (usize, usize, usize, usize),
    /// Mass carried by the isolators \[kg\] and by the floor \[kg\].
    pub masses: (f64, f64),
    /// Number of coordinates of the linear model (joint angles and free bodies' six).
    pub linear_coordinates: usize,
    /// Lowest modes.
    pub modes: Vec<ModeRow>,
    /// The same lowest frequencies with rigid joints (the arm one rigid assembly) \[Hz\].
    pub rigid_arm_freqs_hz: Vec<f64>,
    /// Taps.
    pub taps: Vec<TapResult>,
    /// Floor contact force on the plate at the tap / total weight.
    pub contact_ratio: f64,
    /// Largest servo deflection from the commanded pose during the records \[rad\].
    pub max_joint_error_rad: f64,
}

/// Runs the study: the linear model with servo-held and with rigid joints, then each of
/// [`TAPS`] simulated in rapier and compared with the mode the linear model predicts; the files
/// when [`RobotOptions::out_dir`] is set.
///
/// # Errors
/// Importing the URDF, a missing body, the analyses', a diverging simulation, or writing the files.
pub fn run(opts: &RobotOptions) -> Result<RobotReport> {
    let imported =
        import_urdf_file(&opts.urdf).with_context(|| format!("importing {}", opts.urdf.display()))?;

    // --- linear model: plate fixed, the arm on its joints and servos, equilibrium under gravity
    let an = linear_modes(&linear_model(&imported, false)?)?;
    let rows = mode_rows(&an, 10)?;
    let (lin, modes) = (&an.lin, &an.modes);
    let rigid = linear_modes(&linear_model(&imported, true)?)?;
    let rigid_arm_freqs_hz: Vec<f64> = rigid
        .modes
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
        let i = predicted_mode(lin, modes, turret, &tap, record_s)?;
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
        linear_coordinates: an.lin.reduction.as_ref().map_or(lin.n(), |r| r.n()),
        modes: rows,
        rigid_arm_freqs_hz,
        taps,
        contact_ratio,
        max_joint_error_rad: max_joint_error,
    };
    if let Some(dir) = &opts.out_dir {
        output::write_outputs(&report, dir)?;
    }
    Ok(report)
}
