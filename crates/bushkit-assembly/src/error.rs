//! Positioned diagnostics and the crate's error type.

use std::fmt;

use serde::{Deserialize, Serialize};

/// How bad a diagnostic is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Severity {
    /// The model is built anyway.
    Warning,
    /// The model cannot be built.
    Error,
}

impl fmt::Display for Severity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Warning => "warning",
            Self::Error => "error",
        })
    }
}

/// One problem found in an assembly, with where it is.
///
/// `line` and `col` are 1-based; 0 means "not known" (a file that could not be read at all, an
/// object built in code rather than read from a file).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// The file as it was named (include paths joined to their parent's directory).
    pub file: String,
    /// 1-based line, 0 if unknown.
    pub line: usize,
    /// 1-based column (in characters), 0 if unknown.
    pub col: usize,
    /// What is wrong, naming the items involved.
    pub message: String,
}

impl Diagnostic {
    /// An error diagnostic.
    #[must_use]
    pub fn error(file: &str, line: usize, col: usize, message: impl Into<String>) -> Self {
        Self {
            severity: Severity::Error,
            file: file.to_owned(),
            line,
            col,
            message: message.into(),
        }
    }

    /// A warning diagnostic.
    #[must_use]
    pub fn warning(file: &str, line: usize, col: usize, message: impl Into<String>) -> Self {
        Self {
            severity: Severity::Warning,
            ..Self::error(file, line, col, message)
        }
    }

    /// Whether this is an error.
    #[must_use]
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            write!(f, "{}: {}: {}", self.file, self.severity, self.message)
        } else {
            write!(
                f,
                "{}:{}:{}: {}: {}",
                self.file, self.line, self.col, self.severity, self.message
            )
        }
    }
}

/// Everything wrong with an assembly, found in one pass (errors first in file order, then
/// warnings). Display prints one line per diagnostic, like a compiler.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub struct AssemblyError {
    /// The diagnostics; at least one is an error.
    pub diagnostics: Vec<Diagnostic>,
}

impl AssemblyError {
    /// An error with a single diagnostic.
    #[must_use]
    pub fn single(d: Diagnostic) -> Self {
        Self { diagnostics: vec![d] }
    }

    /// An error that has no position (e.g. about an object built in code).
    #[must_use]
    pub fn message(origin: &str, message: impl Into<String>) -> Self {
        Self::single(Diagnostic::error(origin, 0, 0, message))
    }

    /// The error diagnostics only.
    pub fn errors(&self) -> impl Iterator<Item = &Diagnostic> {
        self.diagnostics.iter().filter(|d| d.is_error())
    }
}

impl fmt::Display for AssemblyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut first = true;
        for d in &self.diagnostics {
            if !first {
                writeln!(f)?;
            }
            first = false;
            write!(f, "{d}")?;
        }
        let n = self.errors().count();
        if n > 1 {
            write!(f, "\n{n} errors")?;
        }
        Ok(())
    }
}

/// Why a full 6×6 bushing matrix (stiffness or damping) is refused. Indices are 0-based, in the
/// order x, y, z, rx, ry, rz; the resolver prefixes the element and matrix it is about.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub(crate) enum MatrixDefect {
    /// An entry is NaN or infinite.
    #[error("matrix has a non-finite entry")]
    NonFinite {
        /// 0-based row of the first such entry.
        row: usize,
        /// 0-based column of the first such entry.
        col: usize,
    },
    /// `m[row][col]` and `m[col][row]` differ by more than the tolerance (`row < col`).
    #[error(
        "matrix is not symmetric: [{row}][{col}] = {upper} but [{col}][{row}] = {lower} (0-based [row][column], order x, y, z, rx, ry, rz)"
    )]
    NotSymmetric {
        /// 0-based row of the upper-triangle entry.
        row: usize,
        /// 0-based column of the upper-triangle entry.
        col: usize,
        /// `m[row][col]`.
        upper: f64,
        /// `m[col][row]`.
        lower: f64,
    },
    /// Symmetric, but with an eigenvalue below the (negative) tolerance.
    #[error("matrix is not positive semi-definite (smallest eigenvalue {min_eigenvalue:.6e})")]
    NotPositiveSemidefinite {
        /// The smallest eigenvalue, in the matrix's units (N/m, N·m/rad, N·s/m, …).
        min_eigenvalue: f64,
    },
}

/// Why a compiled program did not resolve into a model.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum ResolveError {
    /// Numeric problems found by the resolver, sorted by position.
    Numeric(Vec<Diagnostic>),
    /// No new problem: a value is missing only because a compile error (already reported)
    /// poisoned it.
    Poisoned,
}

impl ResolveError {
    /// The diagnostics to show on their own, without the compile diagnostics: a poisoned value
    /// becomes one unpositioned error about `origin` (the top file).
    pub(crate) fn into_diagnostics(self, origin: &str) -> Vec<Diagnostic> {
        match self {
            Self::Numeric(diagnostics) => diagnostics,
            Self::Poisoned => vec![Diagnostic::error(origin, 0, 0, "the assembly has errors")],
        }
    }
}
