//! `bushkit export FILE --to FORMAT`: resolved JSON, RON, URDF or SDF.

use std::io::Write;

use anyhow::{Context, Result};
use bushkit_assembly::AssemblyFile;

use crate::cli::{ExportArgs, Format};
use crate::load::load;

/// Runs the command.
pub fn run(args: &ExportArgs) -> Result<()> {
    let loaded = load(&args.model)?;
    let model = &loaded.model;
    let text = match (args.to, &loaded.assembly) {
        (Format::Json, _) => model.to_json()?,
        (Format::Ron, Some(asm)) => asm.to_ron_string()?,
        // A URDF or SDFormat model has no parameters or includes: the flat, numbers-only file.
        (Format::Ron, None) => AssemblyFile::from_model(model)
            .and_then(|f| f.to_ron_string())
            .context("cannot export to RON")?,
        (Format::Urdf, _) => bushkit_urdf::export_urdf(model).context("cannot export to URDF")?,
        (Format::Sdf, _) => bushkit_urdf::export_sdf(model).context("cannot export to SDFormat")?,
    };
    match &args.out {
        Some(path) => {
            std::fs::write(path, with_newline(text))
                .with_context(|| format!("cannot write {}", path.display()))?;
            eprintln!("wrote {}", path.display());
        }
        None => {
            let mut out = std::io::stdout().lock();
            out.write_all(with_newline(text).as_bytes())
                .context("cannot write to standard output")?;
        }
    }
    Ok(())
}

fn with_newline(mut s: String) -> String {
    if !s.ends_with('\n') {
        s.push('\n');
    }
    s
}
