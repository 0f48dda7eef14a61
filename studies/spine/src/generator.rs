//! The literature spine model's generator: `assets/spine/levels.csv` (one row of literature
//! data per vertebral level, each value with its source) → `assets/spine/literature.assembly.ron`
//! plus the derived tables `derived-bodies.csv` and `derived-elements.csv`.
//!
//! Run `cargo run --release -p bushkit-spine --bin generate-spine` to rewrite the files (`--check`
//! compares instead). The output depends only on `levels.csv` and the constants in
//! [`constants`], so two runs give identical bytes; every constant carries its source and the
//! full discussion is in `docs/spine-model.md`.
//!
//! Assembly frame (the paper's): x lateral (to the subject's left), y up, z forward \[m\]; origin
//! on the seat surface (K&G heights are measured from the ischial tuberosities) below the L5/S1
//! disc (z = 0 there). The model lies in the plane x = 0.
//!
//! Expressions in the written file (scale factors, derived stiffness and damping) are evaluated
//! for the derived tables by [`bushkit_assembly::expr`], the evaluator of the format itself.

pub mod constants;
mod error;
mod model;
mod params;
mod pyfmt;
mod spline;
mod write;

use std::path::{Path, PathBuf};

pub use error::GeneratorError;
pub use model::{
    Body, Bushing, Damping, Derived, Element, GeneratorOptions, Parameter, Quantity, SpineModel, Spring,
    build_model,
};
pub use params::ParamValues;
pub use write::{REGENERATE, markdown_tables, write_derived_bodies, write_derived_elements, write_ron};

/// The input table, relative to the repository root.
pub const LEVELS_CSV: &str = "assets/spine/levels.csv";
/// The directory of the generated files, relative to the repository root.
pub const OUT_DIR: &str = "assets/spine";
/// The literature assembly's file name.
pub const LITERATURE_RON: &str = "literature.assembly.ron";
/// The derived per-body table's file name.
pub const DERIVED_BODIES: &str = "derived-bodies.csv";
/// The derived per-element table's file name.
pub const DERIVED_ELEMENTS: &str = "derived-elements.csv";

/// The repository root (this crate lives in `studies/spine`).
#[must_use]
pub fn repo_root() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join("..");
    // Canonical only for nicer messages; the joined path works as well.
    std::fs::canonicalize(&root).unwrap_or(root)
}

/// The generated files: (file name, contents), in writing order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GeneratedFiles {
    /// `literature.assembly.ron`, `derived-bodies.csv`, `derived-elements.csv`.
    pub files: Vec<(&'static str, String)>,
}

impl GeneratedFiles {
    /// A file's contents by name.
    #[must_use]
    pub fn get(&self, name: &str) -> Option<&str> {
        self.files
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, s)| s.as_str())
    }
}

/// Builds the model from the text of `levels.csv` and writes the three files in memory.
///
/// # Errors
/// See [`build_model`] and [`write_ron`].
pub fn generate(levels_csv: &str, opts: &GeneratorOptions) -> Result<GeneratedFiles, GeneratorError> {
    let model = build_model(levels_csv, opts)?;
    Ok(GeneratedFiles {
        files: vec![
            (LITERATURE_RON, write_ron(&model)?),
            (DERIVED_BODIES, write_derived_bodies(&model)),
            (DERIVED_ELEMENTS, write_derived_elements(&model)?),
        ],
    })
}

/// The first line where `expected` and `actual` differ: (1-based line number, expected line,
/// actual line); `None` when they are equal. A missing line reads as `<end of file>`.
#[must_use]
pub fn first_difference(expected: &str, actual: &str) -> Option<(usize, String, String)> {
    if expected == actual {
        return None;
    }
    let mut e = expected.split_inclusive('\n');
    let mut a = actual.split_inclusive('\n');
    let mut line = 1;
    loop {
        match (e.next(), a.next()) {
            (Some(x), Some(y)) if x == y => line += 1,
            (x, y) => {
                let show =
                    |s: Option<&str>| s.map_or_else(|| "<end of file>".to_owned(), |s| format!("{s:?}"));
                return Some((line, show(x), show(y)));
            }
        }
    }
}
