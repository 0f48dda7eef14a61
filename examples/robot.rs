//! A small robot from URDF (`assets/urdf/isolated_arm.urdf`, imported with `bushkit-urdf`): a
//! two-link arm on revolute joints, held by position servos, on a turret that stands on elastomer
//! isolators (a bushing) on a base plate that rests on the floor by contact, with a gripper on a
//! compliant wrist (a second bushing). Every link has a box collider.
//!
//! * **Linear model**: the plate is taken as fixed (it is held by its weight on the floor); the
//!   arm stays on its real revolute joints, each held by its servo (a joint spring and joint
//!   damping), linearized in joint coordinates under gravity, then modes.
//! * **Simulation**: the same robot in rapier through `bushkit_core::World::step` with the
//!   implicit integrator at dt = 5e-4 s, the real revolute joints (the servos are the same
//!   joint-coordinate force elements the linear model sees), the colliders,
//!   and the plate on the floor by contact and friction. After settling at the equilibrium, the
//!   turret is tapped (an impulse) four ways; the dominant frequency of its velocity
//!   is the peak of the DFT of the free response, compared with the linear mode that the linear
//!   model predicts to dominate that response.
//!
//! Writes CSV and SVG to `out/robot/`. The study is the `bushkit-robot` crate (`studies/robot`).
//! Details and how to build your own: `docs/robot.md`.
//!
//! ```text
//! cargo run --release --example robot            # 2 s of free response per tap
//! cargo run --release --example robot -- --quick # CI: 0.8 s per tap
//! ```
//! `CI=true` also selects the quick mode.

use std::time::Instant;

use anyhow::Result;
use bushkit_robot::{RobotOptions, render, run};

fn main() -> Result<()> {
    let start = Instant::now();
    let quick = std::env::args().any(|a| a == "--quick")
        || std::env::var("CI").is_ok_and(|v| v == "true" || v == "1");
    let mut opts = RobotOptions::new(quick);
    let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("out/robot");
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
