//! Every assembly file shipped in the workspace's `assets/` loads without errors, and the
//! directory walk finds the shipped models (a walk that finds nothing must not pass).

use std::path::{Path, PathBuf};

use bushkit_assembly::Assembly;

/// The models the workspace ships; each must be among the files found.
const EXPECTED: [&str; 4] = [
    "human-on-seat.assembly.ron",
    "seat.assembly.ron",
    "spine.assembly.ron",
    "spine/literature.assembly.ron",
];

fn assembly_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let entries = std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    for e in entries {
        let p = e.unwrap_or_else(|e| panic!("{}: {e}", dir.display())).path();
        if p.is_dir() {
            assembly_files(&p, out);
        } else if p.to_string_lossy().ends_with(".assembly.ron") {
            out.push(p);
        }
    }
}

#[test]
fn shipped_assets_load() {
    let assets = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets");
    let mut files = Vec::new();
    assembly_files(&assets, &mut files);
    files.sort();
    let found: Vec<String> = files
        .iter()
        .map(|f| {
            f.strip_prefix(&assets)
                .unwrap_or_else(|e| panic!("{}: {e}", f.display()))
                .to_string_lossy()
                .replace('\\', "/")
        })
        .collect();
    for want in EXPECTED {
        assert!(
            found.iter().any(|f| f == want),
            "{want} not found under {}; found {found:?}",
            assets.display()
        );
    }
    let mut failures = Vec::new();
    for f in &files {
        match Assembly::from_file(f) {
            Ok(a) => {
                for w in a.warnings() {
                    println!("{w}");
                }
                let m = a.model();
                println!(
                    "{}: {} bodies ({:.3} kg), {} bushings, {} springs, {} parameters",
                    f.display(),
                    m.bodies.len(),
                    m.total_mass(),
                    m.bushings.len(),
                    m.springs.len(),
                    m.parameters.len()
                );
                // A model that loads must hold something to simulate.
                assert!(!m.bodies.is_empty(), "{}: no bodies", f.display());
                assert!(
                    m.bushings.len() + m.springs.len() > 0,
                    "{}: no elements",
                    f.display()
                );
                assert!(m.total_mass() > 0.0, "{}: no mass", f.display());
            }
            Err(e) => failures.push(e.to_string()),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
