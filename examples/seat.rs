//! The calibrated spine on a suspended seat (`assets/human-on-seat.assembly.ron`): how the seat
//! changes what reaches the head, and what the seat is worth for a vehicle floor by ISO 2631-1.
//!
//! * Floor-to-seat-pan and floor-to-head transmissibility along x, y and z from the exact linear
//!   model (without gravity, like the spine alone), for the occupant leaning on the backrest (as
//!   the file is), sitting upright (the backrest contact off), and on a rigid seat without
//!   backrest (the seat's stiffness scales ×1e6), which is the spine's own buttocks-to-head
//!   curve; in full mode a few time-domain sine-sweep points (the nonlinear model in rapier) over
//!   the linear curves.
//! * A shaped random floor spectrum typical of an agricultural tractor (r.m.s. acceleration per
//!   one-third-octave band, 0.5–80 Hz, defined in `bushkit_seat::floor`), and what the seat pan and
//!   the head receive: ISO 2631-1 weighted r.m.s. (`Wk` vertical, `Wd` horizontal), the SEAT value
//!   per axis (ISO 10326-1) and the daily exposure A(8) for 8 h (Directive 2002/44/EC).
//!
//! Writes CSV and SVG to `out/seat/`. The study is the `bushkit-seat` crate (`studies/seat`).
//! Physics, parameters and sources: `docs/seat.md`.
//!
//! ```text
//! cargo run --release --example seat            # full: linear curves + 5 time-domain points × 3 axes
//! cargo run --release --example seat -- --quick # CI: linear only, coarser grid
//! ```
//! `CI=true` also selects the quick mode.

use std::time::Instant;

use anyhow::Result;
use bushkit_seat::{RunOptions, render, run};

fn main() -> Result<()> {
    let start = Instant::now();
    let quick = std::env::args().any(|a| a == "--quick")
        || std::env::var("CI").is_ok_and(|v| v == "true" || v == "1");
    let out_dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("out/seat");
    let report = run(&RunOptions {
        quick,
        out_dir: Some(out_dir.clone()),
    })?;
    print!("{}", render(&report));
    println!("\nCSV and SVG in {}", out_dir.display());
    println!(
        "Total wall time {:.1} s{}",
        start.elapsed().as_secs_f64(),
        if quick { " (quick mode)" } else { "" }
    );
    Ok(())
}
