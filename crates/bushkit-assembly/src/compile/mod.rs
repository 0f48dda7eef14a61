//! Loading, include composition and name resolution: assembly files → a compiled [`Program`].
//!
//! Everything structural is checked here, once: RON syntax, include files and cycles, names
//! (unknown, duplicate, reserved), expression syntax, unknown parameters, parameter cycles, the
//! shape of matrices, and the connectivity warning. What remains for [`crate::resolve`] is
//! evaluation and the numeric checks, which must be re-run whenever a parameter changes, so the
//! program stores every value as compiled stack code with its source position.

mod ir;
mod link;
mod load;

use std::path::Path;

use ir::Scope;
pub(crate) use ir::{
    BodyRef, CAttach, CBody, CBushing, CDamping, CInertia, CJoint, CJointKind, CMatrix, CPoint, CPose,
    CShape, CSpring, CValue, FrameSrc, Loc, Program, Rel,
};
use load::Compiler;

use crate::error::Diagnostic;
use crate::schema::AssemblyFile;
use crate::span::Key;

/// Where the top file comes from.
pub(crate) enum Source<'a> {
    File(&'a Path),
    Text { text: &'a str, origin: &'a str },
}

/// Compiles the top file and everything it includes. Returns the program, the top file and
/// every diagnostic found (errors and warnings: a program with errors is still returned, with the
/// broken parts poisoned, so that resolution can report numeric problems in the same pass).
/// `Err` only if the top file cannot be read or parsed at all.
pub(crate) fn compile(
    source: Source<'_>,
) -> Result<(Program, AssemblyFile, Vec<Diagnostic>), Vec<Diagnostic>> {
    let mut c = Compiler::default();
    let top = match source {
        Source::File(path) => {
            let display = path.display().to_string();
            match std::fs::read_to_string(path) {
                Ok(text) => c.add_file(
                    &text,
                    display,
                    path.parent().map(Path::to_path_buf).unwrap_or_default(),
                    std::fs::canonicalize(path).ok(),
                ),
                Err(e) => {
                    return Err(vec![Diagnostic::error(
                        &display,
                        0,
                        0,
                        format!("cannot read assembly file: {e}"),
                    )]);
                }
            }
        }
        Source::Text { text, origin } => {
            let p = Path::new(origin);
            c.add_file(
                text,
                origin.to_owned(),
                p.parent().map(Path::to_path_buf).unwrap_or_default(),
                std::fs::canonicalize(p).ok(),
            )
        }
    };
    let Some(top_spec) = c.files[top].spec.clone() else {
        return Err(c.finish_diagnostics());
    };
    c.scopes.push(Scope {
        prefix: String::new(),
        parent: None,
        pose: None,
        ground: BodyRef::Ground,
        include: None,
        top_include: None,
        top_prefix: String::new(),
    });
    let mut stack = c.files[top].canonical.iter().cloned().collect::<Vec<_>>();
    c.flatten(top, 0, &mut stack);
    let program = c.link(&top_spec);
    let diags = c.finish_diagnostics();
    Ok((program, top_spec, diags))
}

fn f(name: &str) -> Key<'_> {
    Key::Field(name)
}

fn ix(i: usize) -> Key<'static> {
    Key::Index(i)
}

/// " (did you mean `x`?)" for the closest candidate, if it is close.
pub(crate) use bushkit_model::names::suggest;
