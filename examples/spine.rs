//! Reproduces Valentini & Pennestrì (2016), "An improved three-dimensional multibody model of
//! the human spine for vibrational investigations": the calibrated spine's modes (with
//! participation, relevance and classification) and its buttocks-to-head transmissibility along
//! x, y and z by time-domain sine sweeps (the paper's method) over the exact linear curve, side by
//! side with the paper's numbers. Writes CSV, JSON and SVG figures to `out/spine/`.
//!
//! ```text
//! cargo run --release --example spine            # full: 40 frequencies × 3 channels
//! cargo run --release --example spine -- --quick # CI: 10 frequencies, shorter runs
//! ```
//! `CI=true` also selects the quick mode.

use std::time::Instant;

use anyhow::Result;
use bushkit_spine::{SpineOptions, render, run, workspace_root};

fn main() -> Result<()> {
    let start = Instant::now();
    let quick = std::env::args().any(|a| a == "--quick")
        || std::env::var("CI").is_ok_and(|v| v == "true" || v == "1");
    let mut opts = SpineOptions::new(quick);
    let out = workspace_root().join("out/spine");
    opts.out_dir = Some(out.clone());
    let report = run(&opts)?;
    print!("{}", render(&report, if quick { 12 } else { 30 }));
    println!("\nOutputs (CSV, JSON, SVG figures 2–7) in {}", out.display());
    println!(
        "Total wall time {:.1} s{}",
        start.elapsed().as_secs_f64(),
        if quick { " (quick mode)" } else { "" }
    );
    Ok(())
}
