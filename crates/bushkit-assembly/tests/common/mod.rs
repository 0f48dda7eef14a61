//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

use bushkit_assembly::{Assembly, AssemblyError, Diagnostic};

/// A path under `tests/data/`.
pub fn data(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(rel)
}

/// 1-based (line, column in characters) of the `n`-th (0-based) occurrence of `needle`.
pub fn at_nth(src: &str, needle: &str, n: usize) -> (usize, usize) {
    let (offset, _) = src
        .match_indices(needle)
        .nth(n)
        .unwrap_or_else(|| panic!("`{needle}` occurs fewer than {} times", n + 1));
    let before = &src[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// Position of the first occurrence of `needle`.
pub fn at(src: &str, needle: &str) -> (usize, usize) {
    at_nth(src, needle, 0)
}

/// `src` with `from` replaced (exactly once) by `to`.
pub fn mutate(src: &str, from: &str, to: &str) -> String {
    assert_eq!(src.matches(from).count(), 1, "`{from}` must occur exactly once");
    src.replacen(from, to, 1)
}

/// The error of loading `src`; panics if it loads.
pub fn load_err(src: &str) -> AssemblyError {
    match Assembly::from_str(src, "rule.ron") {
        Ok(_) => panic!("expected an error, the assembly loaded:\n{src}"),
        Err(e) => e,
    }
}

/// Asserts that `err` has an error at `file:line:col` whose message contains every part, and
/// returns it.
pub fn expect_error<'a>(
    err: &'a AssemblyError,
    file: &str,
    (line, col): (usize, usize),
    parts: &[&str],
) -> &'a Diagnostic {
    let found = err.diagnostics.iter().find(|d| {
        d.is_error()
            && d.file == file
            && d.line == line
            && d.col == col
            && parts.iter().all(|p| d.message.contains(p))
    });
    match found {
        Some(d) => d,
        None => panic!("no error at {file}:{line}:{col} containing {parts:?}; got:\n{err}"),
    }
}

/// The model without its `source` positions (which change when a file is rewritten).
pub fn without_sources(m: &bushkit_assembly::Model) -> bushkit_assembly::Model {
    let mut m = m.clone();
    m.bodies.iter_mut().for_each(|b| b.source.clear());
    m.bushings.iter_mut().for_each(|b| b.source.clear());
    m.springs.iter_mut().for_each(|b| b.source.clear());
    m.joints.iter_mut().for_each(|j| j.source.clear());
    m
}
