//! Writes the literature spine model and its derived tables from `assets/spine/levels.csv`.
//!
//! ```text
//! cargo run --release -p bushkit-spine --bin generate-spine              # rewrite assets/spine/
//! cargo run --release -p bushkit-spine --bin generate-spine -- --check   # compare, exit 1 if stale
//! cargo run --release -p bushkit-spine --bin generate-spine -- --out DIR # write elsewhere
//! cargo run --release -p bushkit-spine --bin generate-spine -- --gravity-preload --out DIR
//! cargo run --release -p bushkit-spine --bin generate-spine -- --markdown  # docs/spine-model.md tables
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use bushkit_spine::generator::{
    GeneratorOptions, LEVELS_CSV, OUT_DIR, build_model, first_difference, generate, markdown_tables,
    repo_root,
};
use clap::Parser;

/// Generate assets/spine/literature.assembly.ron, derived-bodies.csv and derived-elements.csv.
#[derive(Parser, Debug)]
#[command(version)]
struct Args {
    /// Directory to write (or, with --check, to compare with) [default: assets/spine].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Compare with the files on disk instead of writing; exit 1 with a summary if they differ.
    #[arg(long)]
    check: bool,
    /// Write each bushing's static gravity load as its preload, so that the posture is an
    /// equilibrium under gravity (the shipped asset has none: it is analysed without gravity,
    /// see docs/adr/0003).
    #[arg(long)]
    gravity_preload: bool,
    /// +1: the preload is the wrench on body C; -1 if it is read as the wrench on A.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    preload_sign: f64,
    /// Print the docs/spine-model.md tables instead of writing files.
    #[arg(long)]
    markdown: bool,
    /// Input table [default: assets/spine/levels.csv].
    #[arg(long, value_name = "CSV")]
    levels: Option<PathBuf>,
}

fn main() -> Result<ExitCode> {
    let args = Args::parse();
    if args.preload_sign != 1.0 && args.preload_sign != -1.0 {
        anyhow::bail!("--preload-sign must be 1 or -1, not {}", args.preload_sign);
    }
    let root = repo_root();
    let levels = args.levels.unwrap_or_else(|| root.join(LEVELS_CSV));
    let text = std::fs::read_to_string(&levels).with_context(|| format!("reading {}", levels.display()))?;
    let opts = GeneratorOptions {
        gravity_preload: args.gravity_preload,
        preload_sign: args.preload_sign,
    };
    if args.markdown {
        println!("{}", markdown_tables(&build_model(&text, &opts)?)?);
        return Ok(ExitCode::SUCCESS);
    }
    let generated = generate(&text, &opts)?;
    let dir = args.out.unwrap_or_else(|| root.join(OUT_DIR));
    if args.check {
        let mut stale = 0;
        for (name, contents) in &generated.files {
            let path = dir.join(name);
            let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
            if let Some((line, expected, actual)) = first_difference(&on_disk, contents) {
                stale += 1;
                eprintln!(
                    "{} differs from the generator's output at line {line}:\n  on disk:   {expected}\n  generated: {actual}",
                    path.display()
                );
            }
        }
        if stale > 0 {
            eprintln!(
                "{stale} of {} files are stale; regenerate with `cargo run --release -p bushkit-spine --bin generate-spine`",
                generated.files.len()
            );
            return Ok(ExitCode::FAILURE);
        }
        println!("{} files up to date in {}", generated.files.len(), dir.display());
        return Ok(ExitCode::SUCCESS);
    }
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    for (name, contents) in &generated.files {
        let path = dir.join(name);
        std::fs::write(&path, contents).with_context(|| format!("writing {}", path.display()))?;
        println!("wrote {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}
