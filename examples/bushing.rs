//! One rigid body on one bushing to ground, in free vibration along each of its six axes.
//!
//! The bushing's stiffness and damping are chosen from target natural frequencies and a damping
//! ratio with the recipe of `docs/bushing.md` (`k = m·(2πf)²`, `c = 2ζ·√(k·m)`, with the principal
//! moment of inertia in place of `m` for the rotational axes). For each axis the body is given an
//! initial velocity along that axis only; the example then prints, as a table,
//!
//! * the simulated natural frequency of an undamped run against the analytic `√(k/m)/2π`, and
//! * the damping ratio recovered from the logarithmic decrement of a damped run (ζ = 0.05) against
//!   the target, with the damped frequency against `f·√(1 − ζ²)`;
//! * the same damping ratio with the dampers fed rapier's raw, half-step-old velocity
//!   (`DampingVelocity::Raw`) instead of the default `HalfStep` estimate, to show what the default
//!   buys (a first-order error `ζωh/2` becomes a second-order one).
//!
//! The deflection is read through the bushing's own measure (`Bushing::generalized_force`), so the
//! rotational rows see the rotation vector θ = log R_AC.
//!
//! Run: `cargo run --release --example bushing`
//! Quick (fewer cycles, what CI runs): `cargo run --release --example bushing -- --quick`, or set
//! `CI=true`.

use std::f64::consts::PI;
use std::time::Instant;

use anyhow::{Context, Result, bail, ensure};
use bushkit::core::rapier::prelude::*;
use bushkit::core::{BushingBuilder, BushingHandle, DampingVelocity, World, WorldOptions};

const MASS_KG: f64 = 2.0;
/// Principal moments of inertia about the centre of mass, which is at the bushing's frame C [kg·m²].
const INERTIA_KG_M2: [f64; 3] = [0.02, 0.03, 0.05];
/// Target undamped natural frequency of each axis (x, y, z, rx, ry, rz) \[Hz\].
const FREQ_HZ: [f64; 6] = [6.0, 8.0, 10.0, 3.0, 4.0, 5.0];
/// Damping ratio of the damped runs.
const ZETA: f64 = 0.05;
const DT_S: f64 = 1e-4;
/// Initial amplitude: 1 mm for translations, 0.01 rad for rotations.
const AMPLITUDE: [f64; 2] = [1e-3, 1e-2];
const AXES: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

/// Mass or moment of inertia seen by one axis [kg or kg·m²].
fn axis_inertia(axis: usize) -> f64 {
    if axis < 3 {
        MASS_KG
    } else {
        INERTIA_KG_M2[axis - 3]
    }
}

/// `k = m·(2πf)²` [N/m or N·m/rad].
fn stiffness(axis: usize) -> f64 {
    axis_inertia(axis) * (2.0 * PI * FREQ_HZ[axis]).powi(2)
}

/// `c = 2ζ·√(k·m)` [N·s/m or N·m·s/rad].
fn damping(axis: usize, zeta: f64) -> f64 {
    2.0 * zeta * (stiffness(axis) * axis_inertia(axis)).sqrt()
}

fn model(zeta: f64, damping_velocity: DampingVelocity) -> Result<(World, RigidBodyHandle, BushingHandle)> {
    let mut world = World::new(WorldOptions {
        dt: DT_S,
        damping_velocity,
        ..Default::default()
    });
    let [ix, iy, iz] = INERTIA_KG_M2;
    let body = world.insert_body(
        "body",
        RigidBodyBuilder::dynamic().additional_mass_properties(MassProperties::new(
            Vector::ZERO,
            MASS_KG,
            Vector::new(ix, iy, iz),
        )),
    )?;
    let bushing = BushingBuilder::new(Some(world.ground()), Some(body))
        .name("mount")
        .stiffness_diagonal(std::array::from_fn(stiffness))
        .damping_diagonal(std::array::from_fn(|axis| damping(axis, zeta)))
        .build()?;
    let handle = world.bushings.insert(bushing);
    Ok((world, body, handle))
}

/// Free vibration along `axis`, started by an initial velocity; the bushing deflection δ[axis]
/// after every step.
fn simulate(axis: usize, zeta: f64, damping_velocity: DampingVelocity, cycles: f64) -> Result<Vec<f64>> {
    let (mut world, body, mount) = model(zeta, damping_velocity)?;
    let omega_rad_s = 2.0 * PI * FREQ_HZ[axis];
    let mut velocity = Vector::ZERO;
    velocity[axis % 3] = AMPLITUDE[axis / 3] * omega_rad_s;
    let rb = world.body_mut(body).context("body")?;
    if axis < 3 {
        rb.set_linvel(velocity, true);
    } else {
        rb.set_angvel(velocity, true);
    }
    let steps = (cycles / FREQ_HZ[axis] / DT_S).ceil() as usize;
    let mut history = Vec::with_capacity(steps);
    for _ in 0..steps {
        world.step()?;
        let ground = world.state(Some(world.ground())).context("ground state")?;
        let state = world.state(Some(body)).context("body state")?;
        let (_, deflection) = world
            .bushings
            .get(mount)
            .context("bushing")?
            .generalized_force(&ground, &state);
        history.push(deflection.value[axis]);
    }
    Ok(history)
}

/// Frequency from upward zero crossings (linearly interpolated) \[Hz\].
fn frequency_hz(history: &[f64]) -> Result<f64> {
    let mut times = Vec::new();
    for i in 1..history.len() {
        let (x0, x1) = (history[i - 1], history[i]);
        if x0 < 0.0 && x1 >= 0.0 {
            times.push((i as f64 + x0 / (x0 - x1)) * DT_S);
        }
    }
    ensure!(
        times.len() >= 2,
        "fewer than two zero crossings: simulate more cycles"
    );
    let first = times[0];
    let last = times[times.len() - 1];
    Ok((times.len() - 1) as f64 / (last - first))
}

/// Damping ratio from the logarithmic decrement of the positive peaks (each refined by a parabola
/// through three samples): `Λ = ln(x₀/xₙ)/n`, `ζ = Λ/√(4π² + Λ²)`.
fn zeta_from_log_decrement(history: &[f64]) -> Result<f64> {
    let mut peaks = Vec::new();
    for i in 1..history.len() - 1 {
        let (a, b, c) = (history[i - 1], history[i], history[i + 1]);
        if b > a && b >= c && b > 0.0 {
            let offset = 0.5 * (a - c) / (a - 2.0 * b + c);
            peaks.push(b - 0.25 * (a - c) * offset);
        }
    }
    ensure!(peaks.len() >= 2, "fewer than two peaks: simulate more cycles");
    let n = (peaks.len() - 1) as f64;
    let decrement = (peaks[0] / peaks[peaks.len() - 1]).ln() / n;
    Ok(decrement / (4.0 * PI * PI + decrement * decrement).sqrt())
}

fn quick_mode() -> Result<bool> {
    let mut quick = std::env::var("CI").is_ok_and(|v| v == "true" || v == "1");
    for arg in std::env::args().skip(1) {
        match arg.as_str() {
            "--quick" => quick = true,
            "--help" | "-h" => {
                println!(
                    "usage: cargo run --release --example bushing [-- --quick]  (CI=true implies --quick)"
                );
                std::process::exit(0);
            }
            other => bail!("unknown argument '{other}' (expected --quick or --help)"),
        }
    }
    Ok(quick)
}

fn main() -> Result<()> {
    let started = Instant::now();
    let quick = quick_mode()?;
    let (undamped_cycles, damped_cycles) = if quick { (5.5, 4.0) } else { (40.5, 12.0) };

    let (mut world, _, _) = model(ZETA, DampingVelocity::default())?;
    let stability = world.stability();
    println!(
        "one body ({MASS_KG} kg, I = {INERTIA_KG_M2:?} kg·m²) on one bushing to ground, dt = {DT_S:e} s, {} mode",
        if quick { "quick" } else { "full" }
    );
    println!(
        "stability estimate: ω_max ≈ {:.1} rad/s, critical dt ≈ {:.3e} s (set by '{}' on '{}'); {} substep(s)",
        stability.omega_max,
        stability.critical_dt,
        stability.element,
        stability.body,
        world.substeps()?
    );
    println!("undamped: {undamped_cycles} cycles; damped (ζ = {ZETA}): {damped_cycles} cycles\n");

    println!(
        "{:<4} {:>22} {:>10} {:>11} {:>9} | {:>22} {:>10} {:>11} {:>9} {:>9} {:>9} | {:>9} {:>9}",
        "axis",
        "k",
        "f [Hz]",
        "f sim [Hz]",
        "rel err",
        "c",
        "f_d [Hz]",
        "f_d sim",
        "rel err",
        "ζ sim",
        "rel err",
        "ζ Raw",
        "rel err"
    );
    let mut worst_f: f64 = 0.0;
    let mut worst_zeta: f64 = 0.0;
    for axis in 0..6 {
        let (k_unit, c_unit) = if axis < 3 {
            ("N/m", "N·s/m")
        } else {
            ("N·m/rad", "N·m·s/rad")
        };
        let f_exact = FREQ_HZ[axis];
        let f_sim = frequency_hz(&simulate(axis, 0.0, DampingVelocity::default(), undamped_cycles)?)?;
        let f_err = f_sim / f_exact - 1.0;

        let damped = simulate(axis, ZETA, DampingVelocity::HalfStep, damped_cycles)?;
        let fd_exact = f_exact * (1.0 - ZETA * ZETA).sqrt();
        let fd_sim = frequency_hz(&damped)?;
        let fd_err = fd_sim / fd_exact - 1.0;
        let zeta_sim = zeta_from_log_decrement(&damped)?;
        let zeta_err = zeta_sim / ZETA - 1.0;
        let zeta_raw = zeta_from_log_decrement(&simulate(axis, ZETA, DampingVelocity::Raw, damped_cycles)?)?;
        let zeta_raw_err = zeta_raw / ZETA - 1.0;

        worst_f = worst_f.max(f_err.abs()).max(fd_err.abs());
        worst_zeta = worst_zeta.max(zeta_err.abs());
        println!(
            "{:<4} {:>22} {:>10.4} {:>11.6} {:>9.1e} | {:>22} {:>10.4} {:>11.6} {:>9.1e} {:>9.5} {:>9.1e} | {:>9.5} {:>9.1e}",
            AXES[axis],
            format!("{:.4e} {k_unit}", stiffness(axis)),
            f_exact,
            f_sim,
            f_err,
            format!("{:.4e} {c_unit}", damping(axis, ZETA)),
            fd_exact,
            fd_sim,
            fd_err,
            zeta_sim,
            zeta_err,
            zeta_raw,
            zeta_raw_err
        );
    }
    println!(
        "\nworst relative error (HalfStep): frequency {worst_f:.1e}, damping ratio {worst_zeta:.1e}; wall time {:.2} s",
        started.elapsed().as_secs_f64()
    );
    // Loose bounds, so that CI notices a broken element rather than a refined measurement.
    ensure!(worst_f < 1e-3, "simulated frequency off by {worst_f:.1e}");
    ensure!(worst_zeta < 0.02, "damping ratio off by {worst_zeta:.1e}");
    Ok(())
}
