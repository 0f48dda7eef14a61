//! Loading, include composition and name resolution: assembly files → a compiled [`Program`].
//!
//! Everything structural is checked here, once: RON syntax, include files and cycles, names
//! (unknown, duplicate, reserved), expression syntax, unknown parameters, parameter cycles, the
//! shape of matrices, and the connectivity warning. What remains for [`crate::resolve`] is
//! evaluation and the numeric checks, which must be re-run whenever a parameter changes, so the
//! program stores every value as compiled stack code with its source position.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use ron::extensions::Extensions;

use crate::error::{Diagnostic, Severity};
use crate::expr::{Code, Expr, Slot, is_identifier, is_reserved};
use crate::schema::{
    AssemblyFile, Damping, Element, Frame, Include, Inertia, Placement, Pose, Shape, Stiffness,
};
use crate::span::{Key, Pos, SourceIndex};
use crate::value::{MatrixRows, Value};

/// Includes nested deeper than this are refused (a cycle is caught earlier; this bounds a
/// runaway chain of distinct files).
const MAX_INCLUDE_DEPTH: usize = 32;

pub(crate) type FileId = usize;
pub(crate) type ScopeId = usize;

/// A position in one of the program's files.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Loc {
    pub file: FileId,
    pub pos: Pos,
}

impl Loc {
    /// `n` characters to the right (inside an expression string).
    fn shifted(self, n: usize) -> Self {
        let n = u32::try_from(n).unwrap_or(u32::MAX);
        Self {
            file: self.file,
            pos: Pos {
                line: self.pos.line,
                col: self.pos.col.saturating_add(n),
            },
        }
    }
}

/// A compiled scalar and where it was written.
#[derive(Clone, Debug)]
pub(crate) struct CValue {
    pub code: Code,
    pub loc: Loc,
}

/// A compiled pose.
#[derive(Clone, Debug)]
pub(crate) struct CPose {
    pub xyz: [CValue; 3],
    pub rpy: [CValue; 3],
}

/// What a body name resolved to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BodyRef {
    Ground,
    Body(usize),
    /// Unknown (already reported).
    Invalid,
}

/// What a pose or point is expressed in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Rel {
    /// The attached body's frame.
    Body,
    /// The assembly frame of a scope (a file's own frame: its "ground" or a `world:` pose).
    Scope(ScopeId),
}

#[derive(Clone, Debug)]
pub(crate) struct CAttach {
    pub rel: Rel,
    pub pose: CPose,
}

#[derive(Clone, Debug)]
pub(crate) enum FrameSrc {
    Attach(Box<CAttach>),
    Named(usize),
    Invalid,
}

#[derive(Clone, Debug)]
pub(crate) struct CPoint {
    pub rel: Rel,
    pub xyz: [CValue; 3],
}

/// A file's frame inside the composed assembly.
#[derive(Clone, Debug)]
pub(crate) struct Scope {
    pub prefix: String,
    pub parent: Option<ScopeId>,
    /// parent_from_scope (None for the top file).
    pub pose: Option<CPose>,
    /// What this file's `"ground"` is.
    pub ground: BodyRef,
    /// (file, include index) of the `Include` that created this scope.
    include: Option<(FileId, usize)>,
    /// The index of the top file's include this scope lies under, and that include's prefix.
    pub top_include: Option<usize>,
    top_prefix: String,
}

#[derive(Clone, Debug)]
pub(crate) struct CParam {
    /// Global (prefixed) name.
    pub name: String,
    pub code: Code,
    pub loc: Loc,
    /// Under which top-level include (None: the top file).
    pub top_include: Option<usize>,
    /// The prefix of that top-level include.
    pub top_prefix: String,
}

#[derive(Clone, Debug)]
pub(crate) enum CInertia {
    Principal {
        moments: [CValue; 3],
        rpy: [CValue; 3],
    },
    Tensor {
        /// ixx, iyy, izz, ixy, ixz, iyz
        entries: [CValue; 6],
    },
}

#[derive(Clone, Debug)]
pub(crate) enum CShape {
    Ball(CValue),
    Cuboid([CValue; 3]),
    Capsule(CValue, CValue),
    Cylinder(CValue, CValue),
}

#[derive(Clone, Debug)]
pub(crate) struct CBody {
    pub name: String,
    pub loc: Loc,
    pub scope: ScopeId,
    pub mass: CValue,
    pub com: [CValue; 3],
    pub inertia: CInertia,
    pub inertia_loc: Loc,
    pub pose: CPose,
    pub lock_rotations: bool,
    pub fixed: bool,
    pub shape: Option<CShape>,
    pub collider: bool,
}

#[derive(Clone, Debug)]
pub(crate) struct CFrame {
    pub body: BodyRef,
    pub attach: Option<CAttach>,
}

#[derive(Clone, Debug)]
pub(crate) enum CMatrix {
    Diagonal(Box<[CValue; 6]>),
    Full(Box<[[CValue; 6]; 6]>),
    /// Malformed (already reported).
    Invalid,
}

#[derive(Clone, Debug)]
pub(crate) enum CDamping {
    Matrix(CMatrix),
    EqualRatio {
        reference: usize,
        value: CValue,
        factors: Option<Box<[CValue; 6]>>,
    },
    Ratio {
        zeta: CValue,
    },
}

#[derive(Clone, Debug)]
pub(crate) struct CBushing {
    pub name: String,
    pub loc: Loc,
    pub a: BodyRef,
    pub c: BodyRef,
    pub frame_a: FrameSrc,
    pub frame_c: FrameSrc,
    pub stiffness: CMatrix,
    pub stiffness_loc: Loc,
    pub damping: CDamping,
    pub damping_loc: Loc,
    pub preload: [CValue; 6],
    pub rest: [CValue; 6],
}

#[derive(Clone, Debug)]
pub(crate) struct CSpring {
    pub name: String,
    pub loc: Loc,
    pub a: BodyRef,
    pub b: BodyRef,
    pub point_a: CPoint,
    pub point_b: CPoint,
    pub stiffness: CValue,
    pub damping: CValue,
    pub free_length: Option<CValue>,
}

#[derive(Clone, Debug)]
pub(crate) struct CInput {
    pub name: String,
    pub body: BodyRef,
}

#[derive(Clone, Debug)]
pub(crate) struct COutput {
    pub name: String,
    pub body: BodyRef,
    pub point: Option<CPoint>,
}

/// A compiled assembly: every name resolved to an index, every value compiled.
#[derive(Clone, Debug)]
pub(crate) struct Program {
    pub displays: Vec<String>,
    pub name: String,
    pub gravity: [CValue; 3],
    pub scopes: Vec<Scope>,
    pub params: Vec<CParam>,
    /// Parameter evaluation order (dependencies first).
    pub order: Vec<usize>,
    pub param_index: HashMap<String, usize>,
    pub bodies: Vec<CBody>,
    pub frames: Vec<CFrame>,
    pub bushings: Vec<CBushing>,
    pub springs: Vec<CSpring>,
    pub inputs: Vec<CInput>,
    pub outputs: Vec<COutput>,
}

impl Program {
    pub(crate) fn diagnostic(&self, severity: Severity, loc: Loc, message: String) -> Diagnostic {
        Diagnostic {
            severity,
            file: self.displays.get(loc.file).cloned().unwrap_or_default(),
            line: loc.pos.line as usize,
            col: loc.pos.col as usize,
            message,
        }
    }

    pub(crate) fn loc_string(&self, loc: Loc) -> String {
        format!(
            "{}:{}:{}",
            self.displays.get(loc.file).map_or("", String::as_str),
            loc.pos.line,
            loc.pos.col
        )
    }

    pub(crate) fn body_name(&self, r: BodyRef) -> &str {
        match r {
            BodyRef::Ground => "ground",
            BodyRef::Body(i) => self.bodies.get(i).map_or("?", |b| b.name.as_str()),
            BodyRef::Invalid => "?",
        }
    }
}

/// Where the top file comes from.
pub(crate) enum Source<'a> {
    File(&'a Path),
    Text { text: &'a str, origin: &'a str },
}

struct SourceFile {
    display: String,
    dir: PathBuf,
    canonical: Option<PathBuf>,
    index: SourceIndex,
    spec: Option<AssemblyFile>,
}

struct RawParam {
    name: String,
    local: String,
    name_loc: Loc,
    value: Value,
    value_loc: Loc,
    eval_scope: ScopeId,
    top_include: Option<usize>,
    top_prefix: String,
}

#[derive(Clone, Copy)]
struct RawRef {
    file: FileId,
    scope: ScopeId,
    index: usize,
}

struct Pending {
    severity: Severity,
    loc: Loc,
    message: String,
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

#[derive(Default)]
struct Compiler {
    files: Vec<SourceFile>,
    by_canonical: HashMap<PathBuf, FileId>,
    scopes: Vec<Scope>,
    raw_params: Vec<RawParam>,
    raw_bodies: Vec<RawRef>,
    raw_frames: Vec<RawRef>,
    raw_elements: Vec<RawRef>,
    raw_inputs: Vec<RawRef>,
    raw_outputs: Vec<RawRef>,
    /// Prefixes of includes that failed to load: unknown names under them are not reported again.
    broken_prefixes: Vec<String>,
    diags: Vec<Pending>,
}

fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(Extensions::IMPLICIT_SOME)
}

fn f(name: &str) -> Key<'_> {
    Key::Field(name)
}

fn ix(i: usize) -> Key<'static> {
    Key::Index(i)
}

/// " (did you mean `x`?)" for the closest candidate, if it is close.
pub(crate) fn suggest<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> String {
    fn distance(a: &str, b: &str) -> usize {
        let b: Vec<char> = b.chars().collect();
        let mut prev: Vec<usize> = (0..=b.len()).collect();
        for (i, ca) in a.chars().enumerate() {
            let mut cur = vec![i + 1; b.len() + 1];
            for (j, cb) in b.iter().enumerate() {
                let sub = prev[j] + usize::from(ca != *cb);
                cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
            }
            prev = cur;
        }
        prev[b.len()]
    }
    let limit = (name.chars().count() / 3).max(1);
    candidates
        .map(|c| (distance(name, c), c))
        .filter(|(d, _)| *d <= limit)
        .min()
        .map(|(_, c)| format!(" (did you mean `{c}`?)"))
        .unwrap_or_default()
}

impl Compiler {
    fn add_file(&mut self, text: &str, display: String, dir: PathBuf, canonical: Option<PathBuf>) -> FileId {
        let id = self.files.len();
        let spec = match ron_options().from_str::<AssemblyFile>(text) {
            Ok(s) => Some(s),
            Err(e) => {
                self.diags.push(Pending {
                    severity: Severity::Error,
                    loc: Loc {
                        file: id,
                        pos: Pos {
                            line: u32::try_from(e.span.start.line).unwrap_or(0),
                            col: u32::try_from(e.span.start.col).unwrap_or(0),
                        },
                    },
                    message: e.code.to_string(),
                });
                None
            }
        };
        // The index is only needed for semantic errors, i.e. for files that parsed.
        let index = if spec.is_some() {
            SourceIndex::new(text)
        } else {
            SourceIndex::default()
        };
        if let Some(c) = &canonical {
            self.by_canonical.insert(c.clone(), id);
        }
        self.files.push(SourceFile {
            display,
            dir,
            canonical,
            index,
            spec,
        });
        id
    }

    fn loc(&self, file: FileId, path: &[Key<'_>]) -> Loc {
        Loc {
            file,
            pos: self.files[file].index.locate(path),
        }
    }

    fn key_loc(&self, file: FileId, path: &[Key<'_>]) -> Loc {
        Loc {
            file,
            pos: self.files[file].index.locate_key(path),
        }
    }

    fn error(&mut self, loc: Loc, message: String) {
        self.diags.push(Pending {
            severity: Severity::Error,
            loc,
            message,
        });
    }

    fn finish_diagnostics(&mut self) -> Vec<Diagnostic> {
        let mut out: Vec<(Severity, FileId, Diagnostic)> = self
            .diags
            .drain(..)
            .map(|p| {
                let file = self
                    .files
                    .get(p.loc.file)
                    .map(|f| f.display.clone())
                    .unwrap_or_default();
                (
                    p.severity,
                    p.loc.file,
                    Diagnostic {
                        severity: p.severity,
                        file,
                        line: p.loc.pos.line as usize,
                        col: p.loc.pos.col as usize,
                        message: p.message,
                    },
                )
            })
            .collect();
        // Errors first, then by file and position; stable, so equal positions keep their order.
        out.sort_by(|a, b| {
            b.0.cmp(&a.0)
                .then(a.1.cmp(&b.1))
                .then(a.2.line.cmp(&b.2.line))
                .then(a.2.col.cmp(&b.2.col))
        });
        out.into_iter().map(|(_, _, d)| d).collect()
    }

    // ----------------------------------------------------------------------------------------
    // Phase 1: load includes and collect every item with its scope.

    fn flatten(&mut self, file: FileId, scope: ScopeId, stack: &mut Vec<PathBuf>) {
        let Some(spec) = self.files[file].spec.as_ref() else {
            return;
        };
        let prefix = self.scopes[scope].prefix.clone();
        let top_include = self.scopes[scope].top_include;
        let top_prefix = self.scopes[scope].top_prefix.clone();
        let params: Vec<(String, Value)> = spec.parameters.0.clone();
        let includes: Vec<Include> = spec.includes.clone();
        let counts = (
            spec.bodies.len(),
            spec.frames.len(),
            spec.elements.len(),
            spec.inputs.len(),
            spec.outputs.len(),
        );
        for (j, (name, value)) in params.into_iter().enumerate() {
            let path = [f("parameters"), ix(j)];
            self.raw_params.push(RawParam {
                name: format!("{prefix}{name}"),
                local: name,
                name_loc: self.key_loc(file, &path),
                value,
                value_loc: self.loc(file, &path),
                eval_scope: scope,
                top_include,
                top_prefix: top_prefix.clone(),
            });
        }
        for (j, inc) in includes.iter().enumerate() {
            self.include(file, scope, j, inc, stack);
        }
        let push = |v: &mut Vec<RawRef>, n: usize| {
            v.extend((0..n).map(|index| RawRef { file, scope, index }));
        };
        push(&mut self.raw_bodies, counts.0);
        push(&mut self.raw_frames, counts.1);
        push(&mut self.raw_elements, counts.2);
        push(&mut self.raw_inputs, counts.3);
        push(&mut self.raw_outputs, counts.4);
    }

    fn include(&mut self, file: FileId, scope: ScopeId, j: usize, inc: &Include, stack: &mut Vec<PathBuf>) {
        let file_loc = self.loc(file, &[f("includes"), ix(j), f("file")]);
        let child_prefix = format!("{}{}", self.scopes[scope].prefix, inc.prefix);
        let path = self.files[file].dir.join(&inc.file);
        let display = path.display().to_string();
        let child_scope = self.scopes.len();
        self.scopes.push(Scope {
            prefix: child_prefix.clone(),
            parent: Some(scope),
            pose: None,
            ground: BodyRef::Invalid,
            include: Some((file, j)),
            top_include: if scope == 0 {
                Some(j)
            } else {
                self.scopes[scope].top_include
            },
            top_prefix: if scope == 0 {
                child_prefix.clone()
            } else {
                self.scopes[scope].top_prefix.clone()
            },
        });
        let canonical = match std::fs::canonicalize(&path) {
            Ok(c) => c,
            Err(e) => {
                self.error(
                    file_loc,
                    format!("cannot read include file `{}` ({display}): {e}", inc.file),
                );
                self.broken_prefixes.push(child_prefix);
                return;
            }
        };
        if let Some(k) = stack.iter().position(|p| *p == canonical) {
            let chain: Vec<String> = stack[k..]
                .iter()
                .map(|p| self.display_of(p))
                .chain(std::iter::once(display.clone()))
                .collect();
            self.error(file_loc, format!("include cycle: {}", chain.join(" -> ")));
            self.broken_prefixes.push(child_prefix);
            return;
        }
        if stack.len() >= MAX_INCLUDE_DEPTH {
            self.error(
                file_loc,
                format!("includes nested deeper than {MAX_INCLUDE_DEPTH} files at `{display}`"),
            );
            self.broken_prefixes.push(child_prefix);
            return;
        }
        let child = match self.by_canonical.get(&canonical) {
            Some(&id) => id,
            None => match std::fs::read_to_string(&path) {
                Ok(text) => self.add_file(
                    &text,
                    display.clone(),
                    path.parent().map(Path::to_path_buf).unwrap_or_default(),
                    Some(canonical.clone()),
                ),
                Err(e) => {
                    self.error(
                        file_loc,
                        format!("cannot read include file `{}` ({display}): {e}", inc.file),
                    );
                    self.broken_prefixes.push(child_prefix);
                    return;
                }
            },
        };
        if self.files[child].spec.is_none() {
            self.broken_prefixes.push(child_prefix.clone());
        }
        let p0 = self.raw_params.len();
        stack.push(canonical);
        self.flatten(child, child_scope, stack);
        stack.pop();
        let p1 = self.raw_params.len();
        // Overrides: evaluated in this (the including) scope; later (outer) ones win.
        for (k, (name, value)) in inc.overrides.0.iter().enumerate() {
            let path = [f("includes"), ix(j), f("overrides"), ix(k)];
            let target = format!("{child_prefix}{name}");
            let found = (p0..p1).rev().find(|&i| self.raw_params[i].name == target);
            match found {
                Some(i) => {
                    let value_loc = self.loc(file, &path);
                    let p = &mut self.raw_params[i];
                    p.value = value.clone();
                    p.value_loc = value_loc;
                    p.eval_scope = scope;
                }
                None if self.files[child].spec.is_none() => {}
                None => {
                    let hint = suggest(
                        name,
                        self.raw_params[p0..p1]
                            .iter()
                            .map(|p| &p.name[child_prefix.len().min(p.name.len())..]),
                    );
                    let loc = self.key_loc(file, &path);
                    self.error(
                        loc,
                        format!(
                            "include `{}`: override `{name}` is not a parameter of the included file{hint}",
                            inc.file
                        ),
                    );
                }
            }
        }
    }

    fn display_of(&self, canonical: &Path) -> String {
        self.by_canonical
            .get(canonical)
            .and_then(|&id| self.files.get(id))
            .map_or_else(|| canonical.display().to_string(), |f| f.display.clone())
    }

    // ----------------------------------------------------------------------------------------
    // Phase 2: names → indices, values → code.

    fn link(&mut self, top: &AssemblyFile) -> Program {
        let mut l = Linker {
            files: std::mem::take(&mut self.files),
            scopes: std::mem::take(&mut self.scopes),
            broken_prefixes: std::mem::take(&mut self.broken_prefixes),
            param_index: HashMap::new(),
            body_index: HashMap::new(),
            frame_index: HashMap::new(),
            frame_body: Vec::new(),
            diags: std::mem::take(&mut self.diags),
        };
        let raw_params = std::mem::take(&mut self.raw_params);
        let (params, order) = l.params(raw_params);
        let gravity = std::array::from_fn(|k| {
            let v = &top.gravity[k];
            let loc = l.loc(0, &[f("gravity"), ix(k)]);
            l.value(v, 0, loc)
        });
        let bodies = l.bodies(&self.raw_bodies);
        l.scope_grounds();
        let frames = l.frames(&self.raw_frames);
        let (bushings, springs) = l.elements(&self.raw_elements);
        let inputs = l.inputs(&self.raw_inputs);
        let outputs = l.outputs(&self.raw_outputs);
        l.connectivity(&bodies, &bushings, &springs);
        let displays = l.files.iter().map(|f| f.display.clone()).collect();
        self.files = std::mem::take(&mut l.files);
        self.diags = std::mem::take(&mut l.diags);
        Program {
            displays,
            name: top.name.clone(),
            gravity,
            scopes: l.scopes,
            params,
            order,
            param_index: l.param_index,
            bodies,
            frames,
            bushings,
            springs,
            inputs,
            outputs,
        }
    }
}

struct Linker {
    files: Vec<SourceFile>,
    scopes: Vec<Scope>,
    broken_prefixes: Vec<String>,
    param_index: HashMap<String, usize>,
    body_index: HashMap<String, usize>,
    frame_index: HashMap<String, usize>,
    frame_body: Vec<BodyRef>,
    diags: Vec<Pending>,
}

impl Linker {
    fn loc(&self, file: FileId, path: &[Key<'_>]) -> Loc {
        Loc {
            file,
            pos: self.files[file].index.locate(path),
        }
    }

    fn error(&mut self, loc: Loc, message: String) {
        self.diags.push(Pending {
            severity: Severity::Error,
            loc,
            message,
        });
    }

    fn spec(&self, file: FileId) -> Option<&AssemblyFile> {
        self.files.get(file).and_then(|f| f.spec.as_ref())
    }

    fn loc_string(&self, loc: Loc) -> String {
        format!(
            "{}:{}:{}",
            self.files.get(loc.file).map_or("", |f| f.display.as_str()),
            loc.pos.line,
            loc.pos.col
        )
    }

    fn is_broken(&self, global: &str) -> bool {
        self.broken_prefixes
            .iter()
            .any(|p| !p.is_empty() && global.starts_with(p.as_str()))
    }

    /// Compiles a value written in `scope`.
    fn value(&mut self, v: &Value, scope: ScopeId, loc: Loc) -> CValue {
        let code = match v {
            Value::Number(x) => Code::constant(*x),
            Value::Expr(text) => match Expr::parse(text) {
                Err(e) => {
                    self.error(
                        loc.shifted(1 + e.offset),
                        format!("syntax error in expression \"{text}\": {}", e.message),
                    );
                    Code::poison()
                }
                Ok(expr) => {
                    let prefix = self.scopes[scope].prefix.clone();
                    let mut unknown = Vec::new();
                    let code = expr.compile(&mut |name| {
                        let global = format!("{prefix}{name}");
                        match self.param_index.get(&global) {
                            Some(&i) => Some(Slot::Index(i)),
                            None => {
                                unknown.push(global);
                                None
                            }
                        }
                    });
                    for (name, offset) in expr.names() {
                        let global = format!("{prefix}{name}");
                        if unknown.contains(&global) && !self.is_broken(&global) {
                            let hint = suggest(
                                name,
                                self.param_index
                                    .keys()
                                    .filter_map(|k| k.strip_prefix(prefix.as_str())),
                            );
                            self.error(
                                loc.shifted(1 + offset),
                                format!("unknown parameter `{global}` in expression \"{text}\"{hint}"),
                            );
                        }
                    }
                    code
                }
            },
        };
        CValue { code, loc }
    }

    fn values<const N: usize>(
        &mut self,
        vs: &[Value; N],
        scope: ScopeId,
        file: FileId,
        path: &[Key<'_>],
    ) -> [CValue; N] {
        std::array::from_fn(|k| {
            let mut p = path.to_vec();
            p.push(ix(k));
            let loc = self.loc(file, &p);
            self.value(&vs[k], scope, loc)
        })
    }

    fn field_value(&mut self, v: &Value, scope: ScopeId, file: FileId, path: &[Key<'_>]) -> CValue {
        let loc = self.loc(file, path);
        self.value(v, scope, loc)
    }

    fn pose(&mut self, p: &Pose, scope: ScopeId, file: FileId, path: &[Key<'_>]) -> CPose {
        let mut px = path.to_vec();
        px.push(f("xyz"));
        let mut pr = path.to_vec();
        pr.push(f("rpy"));
        CPose {
            xyz: self.values(&p.xyz, scope, file, &px),
            rpy: self.values(&p.rpy, scope, file, &pr),
        }
    }

    // --- parameters --------------------------------------------------------------------------

    fn params(&mut self, raw: Vec<RawParam>) -> (Vec<CParam>, Vec<usize>) {
        let mut keep = vec![true; raw.len()];
        for (i, p) in raw.iter().enumerate() {
            if !is_identifier(&p.local) {
                self.error(
                    p.name_loc,
                    format!(
                        "parameter name `{}` is not a valid name (letters, digits and `_`, not starting with a digit)",
                        p.name
                    ),
                );
            } else if is_reserved(&p.local) {
                self.error(
                    p.name_loc,
                    format!(
                        "parameter name `{}` is reserved (a function or constant of the expression language)",
                        p.name
                    ),
                );
            }
            if let Some(&first) = self.param_index.get(&p.name) {
                let at = self.loc_string(raw[first].name_loc);
                self.error(
                    p.name_loc,
                    format!("duplicate parameter `{}` (first defined at {at})", p.name),
                );
                keep[i] = false;
            } else {
                self.param_index.insert(p.name.clone(), i);
            }
        }
        let mut params: Vec<CParam> = Vec::with_capacity(raw.len());
        for p in &raw {
            let code = self.value(&p.value, p.eval_scope, p.value_loc).code;
            params.push(CParam {
                name: p.name.clone(),
                code,
                loc: p.value_loc,
                top_include: p.top_include,
                top_prefix: p.top_prefix.clone(),
            });
        }
        for (i, k) in keep.iter().enumerate() {
            if !k {
                params[i].code = Code::poison();
            }
        }
        let order = self.param_order(&mut params, &raw);
        (params, order)
    }

    /// Topological order of the parameters; cycles are reported and their members poisoned.
    fn param_order(&mut self, params: &mut [CParam], raw: &[RawParam]) -> Vec<usize> {
        #[derive(Clone, Copy, PartialEq)]
        enum Mark {
            New,
            Active,
            Done,
        }
        let n = params.len();
        let deps: Vec<Vec<usize>> = params.iter().map(|p| p.code.slots().collect()).collect();
        let mut mark = vec![Mark::New; n];
        let mut order = Vec::with_capacity(n);
        let mut in_cycle = vec![false; n];
        for start in 0..n {
            if mark[start] != Mark::New {
                continue;
            }
            // Iterative DFS: (node, next dependency to visit).
            let mut stack: Vec<(usize, usize)> = vec![(start, 0)];
            mark[start] = Mark::Active;
            while let Some(&mut (node, ref mut next)) = stack.last_mut() {
                if let Some(&d) = deps[node].get(*next) {
                    *next += 1;
                    match mark[d] {
                        Mark::New => {
                            mark[d] = Mark::Active;
                            stack.push((d, 0));
                        }
                        Mark::Active => {
                            let k = stack.iter().position(|(x, _)| *x == d).unwrap_or(0);
                            let members: Vec<usize> = stack[k..].iter().map(|(x, _)| *x).collect();
                            if members.iter().all(|&m| !in_cycle[m]) {
                                let mut names: Vec<&str> =
                                    members.iter().map(|&m| raw[m].name.as_str()).collect();
                                names.push(raw[d].name.as_str());
                                let msg = format!(
                                    "parameter cycle: {}",
                                    names
                                        .iter()
                                        .map(|s| format!("`{s}`"))
                                        .collect::<Vec<_>>()
                                        .join(" -> ")
                                );
                                self.error(raw[d].value_loc, msg);
                            }
                            for m in members {
                                in_cycle[m] = true;
                            }
                        }
                        Mark::Done => {}
                    }
                } else {
                    mark[node] = Mark::Done;
                    order.push(node);
                    stack.pop();
                }
            }
        }
        for (i, c) in in_cycle.iter().enumerate() {
            if *c {
                params[i].code = Code::poison();
            }
        }
        order
    }

    // --- bodies ------------------------------------------------------------------------------

    fn check_name(&mut self, name: &str, kind: &str, loc: Loc) -> bool {
        if name.is_empty() {
            self.error(loc, format!("{kind} name is empty"));
            return false;
        }
        true
    }

    fn bodies(&mut self, raw: &[RawRef]) -> Vec<CBody> {
        let mut out = Vec::with_capacity(raw.len());
        let mut first_loc: HashMap<String, Loc> = HashMap::new();
        for r in raw {
            let Some(spec) = self.spec(r.file) else { continue };
            let b = spec.bodies[r.index].clone();
            let base = [f("bodies"), ix(r.index)];
            let item = [f("bodies"), ix(r.index), f("name")];
            let loc = self.loc(r.file, &item);
            let name = format!("{}{}", self.scopes[r.scope].prefix, b.name);
            if !self.check_name(&b.name, "body", loc) {
                continue;
            }
            if b.name == "ground" {
                self.error(
                    loc,
                    format!(
                        "body name `{name}` is reserved: `ground` is the fixed world body, always defined"
                    ),
                );
                continue;
            }
            if !self.first_definition(&mut first_loc, "body", &name, loc) {
                continue;
            }
            let sub = |k: &'static str| {
                let mut p = base.to_vec();
                p.push(f(k));
                p
            };
            let mass = self.field_value(&b.mass, r.scope, r.file, &sub("mass"));
            let com = self.values(&b.com, r.scope, r.file, &sub("com"));
            let inertia_path = sub("inertia");
            let inertia_loc = self.loc(r.file, &inertia_path);
            let inertia = match &b.inertia {
                Inertia::Principal { moments, rpy } => {
                    let mut pm = inertia_path.clone();
                    pm.push(f("moments"));
                    let mut pr = inertia_path.clone();
                    pr.push(f("rpy"));
                    CInertia::Principal {
                        moments: self.values(moments, r.scope, r.file, &pm),
                        rpy: self.values(rpy, r.scope, r.file, &pr),
                    }
                }
                Inertia::Tensor {
                    ixx,
                    iyy,
                    izz,
                    ixy,
                    ixz,
                    iyz,
                } => {
                    let entries = [ixx, iyy, izz, ixy, ixz, iyz];
                    let names = ["ixx", "iyy", "izz", "ixy", "ixz", "iyz"];
                    CInertia::Tensor {
                        entries: std::array::from_fn(|k| {
                            let mut p = inertia_path.clone();
                            p.push(f(names[k]));
                            self.field_value(entries[k], r.scope, r.file, &p)
                        }),
                    }
                }
            };
            let pose = self.pose(&b.pose, r.scope, r.file, &sub("pose"));
            let shape_path = sub("shape");
            let shape = b.shape.as_ref().map(|s| {
                let p = |k: &'static str| {
                    let mut p = shape_path.clone();
                    p.push(f(k));
                    p
                };
                match s {
                    Shape::Ball { radius } => {
                        CShape::Ball(self.field_value(radius, r.scope, r.file, &p("radius")))
                    }
                    Shape::Cuboid { half_extents } => {
                        CShape::Cuboid(self.values(half_extents, r.scope, r.file, &p("half_extents")))
                    }
                    Shape::Capsule { half_height, radius } => CShape::Capsule(
                        self.field_value(half_height, r.scope, r.file, &p("half_height")),
                        self.field_value(radius, r.scope, r.file, &p("radius")),
                    ),
                    Shape::Cylinder { half_height, radius } => CShape::Cylinder(
                        self.field_value(half_height, r.scope, r.file, &p("half_height")),
                        self.field_value(radius, r.scope, r.file, &p("radius")),
                    ),
                }
            });
            self.body_index.insert(name.clone(), out.len());
            out.push(CBody {
                name,
                loc,
                scope: r.scope,
                mass,
                com,
                inertia,
                inertia_loc,
                pose,
                lock_rotations: b.lock_rotations,
                fixed: b.fixed,
                shape,
                collider: b.collider,
            });
        }
        out
    }

    /// Resolves a body name written in `scope`.
    fn body_ref(&mut self, scope: ScopeId, name: &str, loc: Loc, what: &str) -> BodyRef {
        if name == "ground" {
            return self.scopes[scope].ground;
        }
        let global = format!("{}{name}", self.scopes[scope].prefix);
        if let Some(&i) = self.body_index.get(&global) {
            return BodyRef::Body(i);
        }
        if !self.is_broken(&global) {
            let prefix = self.scopes[scope].prefix.clone();
            let hint = suggest(
                name,
                self.body_index
                    .keys()
                    .filter_map(|k| k.strip_prefix(prefix.as_str()))
                    .chain(std::iter::once("ground")),
            );
            self.error(loc, format!("{what}: unknown body `{global}`{hint}"));
        }
        BodyRef::Invalid
    }

    fn scope_grounds(&mut self) {
        for s in 1..self.scopes.len() {
            let Some(parent) = self.scopes[s].parent else {
                continue;
            };
            let Some((file, j)) = self.scopes[s].include else {
                continue;
            };
            let Some(inc) = self.spec(file).and_then(|sp| sp.includes.get(j)).cloned() else {
                continue;
            };
            let ground = match &inc.ground {
                Some(g) => {
                    let loc = self.loc(file, &[f("includes"), ix(j), f("ground")]);
                    let what = format!("include `{}`: ground", inc.file);
                    self.body_ref(parent, g, loc, &what)
                }
                None => self.scopes[parent].ground,
            };
            let pose = self.pose(&inc.pose, parent, file, &[f("includes"), ix(j), f("pose")]);
            self.scopes[s].ground = ground;
            self.scopes[s].pose = Some(pose);
        }
    }

    // --- frames ------------------------------------------------------------------------------

    fn frames(&mut self, raw: &[RawRef]) -> Vec<CFrame> {
        let mut out = Vec::with_capacity(raw.len());
        let mut first_loc: HashMap<String, Loc> = HashMap::new();
        for r in raw {
            let Some(spec) = self.spec(r.file) else { continue };
            let fr: Frame = spec.frames[r.index].clone();
            let loc = self.loc(r.file, &[f("frames"), ix(r.index), f("name")]);
            let name = format!("{}{}", self.scopes[r.scope].prefix, fr.name);
            if !self.check_name(&fr.name, "frame", loc) {
                continue;
            }
            if !self.first_definition(&mut first_loc, "frame", &name, loc) {
                continue;
            }
            let body_loc = self.loc(r.file, &[f("frames"), ix(r.index), f("body")]);
            let body = self.body_ref(r.scope, &fr.body, body_loc, &format!("frame `{name}`"));
            let on_ground = fr.body == "ground";
            let attach = match (&fr.pose, &fr.world) {
                (Some(p), None) => Some(CAttach {
                    rel: if on_ground { Rel::Scope(r.scope) } else { Rel::Body },
                    pose: self.pose(p, r.scope, r.file, &[f("frames"), ix(r.index), f("pose")]),
                }),
                (None, Some(p)) => Some(CAttach {
                    rel: Rel::Scope(r.scope),
                    pose: self.pose(p, r.scope, r.file, &[f("frames"), ix(r.index), f("world")]),
                }),
                (Some(_), Some(_)) => {
                    let l = self.loc(r.file, &[f("frames"), ix(r.index), f("world")]);
                    self.error(l, format!("frame `{name}`: give `pose` (in the body frame) or `world` (in the assembly frame), not both"));
                    None
                }
                (None, None) => {
                    let l = self.loc(r.file, &[f("frames"), ix(r.index)]);
                    self.error(l, format!("frame `{name}`: missing `pose` (in the body frame) or `world` (in the assembly frame)"));
                    None
                }
            };
            self.frame_index.insert(name, out.len());
            self.frame_body.push(body);
            out.push(CFrame { body, attach });
        }
        out
    }

    // --- elements ----------------------------------------------------------------------------

    fn matrix(
        &mut self,
        rows: &MatrixRows,
        scope: ScopeId,
        file: FileId,
        path: &[Key<'_>],
        what: &str,
    ) -> CMatrix {
        let mut p = path.to_vec();
        p.push(ix(0));
        if rows.0.len() != 6 {
            let loc = self.loc(file, &p);
            self.error(
                loc,
                format!("{what} must have 6 rows of 6, found {} rows", rows.0.len()),
            );
            return CMatrix::Invalid;
        }
        let mut bad = false;
        for (i, row) in rows.0.iter().enumerate() {
            if row.len() != 6 {
                let mut pr = p.clone();
                pr.push(ix(i));
                let loc = self.loc(file, &pr);
                self.error(
                    loc,
                    format!("{what}: row {} has {} entries, expected 6", i + 1, row.len()),
                );
                bad = true;
            }
        }
        if bad {
            return CMatrix::Invalid;
        }
        let m: [[CValue; 6]; 6] = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let mut pe = p.clone();
                pe.push(ix(i));
                pe.push(ix(j));
                let loc = self.loc(file, &pe);
                self.value(&rows.0[i][j], scope, loc)
            })
        });
        CMatrix::Full(Box::new(m))
    }

    fn elements(&mut self, raw: &[RawRef]) -> (Vec<CBushing>, Vec<CSpring>) {
        let mut bushings = Vec::new();
        let mut springs = Vec::new();
        let mut first_loc: HashMap<String, Loc> = HashMap::new();
        for r in raw {
            let Some(spec) = self.spec(r.file) else { continue };
            let el = spec.elements[r.index].clone();
            let base = [f("elements"), ix(r.index)];
            let sub = |k: &'static str| {
                let mut p = base.to_vec();
                p.push(f(k));
                p
            };
            let loc = self.loc(r.file, &sub("name"));
            let name = format!("{}{}", self.scopes[r.scope].prefix, el.name());
            if !self.check_name(el.name(), "element", loc) {
                continue;
            }
            if !self.first_definition(&mut first_loc, "element", &name, loc) {
                continue;
            }
            match el {
                Element::Bushing {
                    a,
                    c,
                    placement,
                    stiffness,
                    damping,
                    preload,
                    rest,
                    ..
                } => {
                    let what = format!("bushing `{name}`");
                    let la = self.loc(r.file, &sub("a"));
                    let lc = self.loc(r.file, &sub("c"));
                    let ra = self.body_ref(r.scope, &a, la, &format!("{what}: `a`"));
                    let rc = self.body_ref(r.scope, &c, lc, &format!("{what}: `c`"));
                    if ra == rc && ra != BodyRef::Invalid {
                        self.error(
                            lc,
                            format!(
                                "{what}: `a` and `c` are the same body `{}`",
                                self.body_label(ra, r.scope, &a)
                            ),
                        );
                    }
                    let pp = sub("placement");
                    let (frame_a, frame_c) = match &placement {
                        Placement::World(p) => {
                            let mut path = pp.clone();
                            path.push(ix(0));
                            let pose = self.pose(p, r.scope, r.file, &path);
                            let at = CAttach {
                                rel: Rel::Scope(r.scope),
                                pose,
                            };
                            (
                                FrameSrc::Attach(Box::new(at.clone())),
                                FrameSrc::Attach(Box::new(at)),
                            )
                        }
                        Placement::Local { a: pa, c: pc } => {
                            let mut path_a = pp.clone();
                            path_a.push(f("a"));
                            let mut path_c = pp.clone();
                            path_c.push(f("c"));
                            let rel = |n: &str| {
                                if n == "ground" {
                                    Rel::Scope(r.scope)
                                } else {
                                    Rel::Body
                                }
                            };
                            (
                                FrameSrc::Attach(Box::new(CAttach {
                                    rel: rel(&a),
                                    pose: self.pose(pa, r.scope, r.file, &path_a),
                                })),
                                FrameSrc::Attach(Box::new(CAttach {
                                    rel: rel(&c),
                                    pose: self.pose(pc, r.scope, r.file, &path_c),
                                })),
                            )
                        }
                        Placement::Frames { a: fa, c: fc } => {
                            let mut path_a = pp.clone();
                            path_a.push(f("a"));
                            let mut path_c = pp.clone();
                            path_c.push(f("c"));
                            (
                                self.named_frame(r, fa, ra, &a, &path_a, &what, "a"),
                                self.named_frame(r, fc, rc, &c, &path_c, &what, "c"),
                            )
                        }
                    };
                    let ps = sub("stiffness");
                    let stiffness_loc = self.loc(r.file, &ps);
                    let stiffness = match &stiffness {
                        Stiffness::Diagonal(d) => {
                            let mut p = ps.clone();
                            p.push(ix(0));
                            CMatrix::Diagonal(Box::new(self.values(d, r.scope, r.file, &p)))
                        }
                        Stiffness::Full(rows) => {
                            self.matrix(rows, r.scope, r.file, &ps, &format!("{what}: stiffness"))
                        }
                    };
                    let pd = sub("damping");
                    let damping_loc = self.loc(r.file, &pd);
                    let damping = match &damping {
                        Damping::Diagonal(d) => {
                            let mut p = pd.clone();
                            p.push(ix(0));
                            CDamping::Matrix(CMatrix::Diagonal(Box::new(self.values(d, r.scope, r.file, &p))))
                        }
                        Damping::Full(rows) => CDamping::Matrix(self.matrix(
                            rows,
                            r.scope,
                            r.file,
                            &pd,
                            &format!("{what}: damping"),
                        )),
                        Damping::EqualRatio {
                            reference,
                            value,
                            factors,
                        } => {
                            let mut p = pd.clone();
                            p.push(f("value"));
                            let value = self.field_value(value, r.scope, r.file, &p);
                            let factors = factors.as_ref().map(|fs| {
                                let mut p = pd.clone();
                                p.push(f("factors"));
                                Box::new(self.values(fs, r.scope, r.file, &p))
                            });
                            CDamping::EqualRatio {
                                reference: reference.index(),
                                value,
                                factors,
                            }
                        }
                        Damping::Ratio { zeta } => {
                            let mut p = pd.clone();
                            p.push(f("zeta"));
                            CDamping::Ratio {
                                zeta: self.field_value(zeta, r.scope, r.file, &p),
                            }
                        }
                    };
                    let preload = self.values(&preload, r.scope, r.file, &sub("preload"));
                    let rest = self.values(&rest, r.scope, r.file, &sub("rest"));
                    bushings.push(CBushing {
                        name,
                        loc,
                        a: ra,
                        c: rc,
                        frame_a,
                        frame_c,
                        stiffness,
                        stiffness_loc,
                        damping,
                        damping_loc,
                        preload,
                        rest,
                    });
                }
                Element::Spring {
                    a,
                    point_a,
                    b,
                    point_b,
                    stiffness,
                    damping,
                    free_length,
                    ..
                } => {
                    let what = format!("spring `{name}`");
                    let la = self.loc(r.file, &sub("a"));
                    let lb = self.loc(r.file, &sub("b"));
                    let ra = self.body_ref(r.scope, &a, la, &format!("{what}: `a`"));
                    let rb = self.body_ref(r.scope, &b, lb, &format!("{what}: `b`"));
                    if ra == rb && ra != BodyRef::Invalid {
                        self.error(
                            lb,
                            format!(
                                "{what}: `a` and `b` are the same body `{}`",
                                self.body_label(ra, r.scope, &a)
                            ),
                        );
                    }
                    let rel = |n: &str| {
                        if n == "ground" {
                            Rel::Scope(r.scope)
                        } else {
                            Rel::Body
                        }
                    };
                    let point_a = CPoint {
                        rel: rel(&a),
                        xyz: self.values(&point_a, r.scope, r.file, &sub("point_a")),
                    };
                    let point_b = CPoint {
                        rel: rel(&b),
                        xyz: self.values(&point_b, r.scope, r.file, &sub("point_b")),
                    };
                    let stiffness = self.field_value(&stiffness, r.scope, r.file, &sub("stiffness"));
                    let damping = self.field_value(&damping, r.scope, r.file, &sub("damping"));
                    let free_length = free_length
                        .as_ref()
                        .map(|v| self.field_value(v, r.scope, r.file, &sub("free_length")));
                    springs.push(CSpring {
                        name,
                        loc,
                        a: ra,
                        b: rb,
                        point_a,
                        point_b,
                        stiffness,
                        damping,
                        free_length,
                    });
                }
            }
        }
        (bushings, springs)
    }

    fn body_label(&self, r: BodyRef, scope: ScopeId, written: &str) -> String {
        match r {
            BodyRef::Ground => "ground".to_owned(),
            _ => format!("{}{written}", self.scopes[scope].prefix),
        }
    }

    fn named_frame(
        &mut self,
        r: &RawRef,
        frame: &str,
        body: BodyRef,
        body_written: &str,
        path: &[Key<'_>],
        what: &str,
        side: &str,
    ) -> FrameSrc {
        let global = format!("{}{frame}", self.scopes[r.scope].prefix);
        let loc = self.loc(r.file, path);
        let Some(&i) = self.frame_index.get(&global) else {
            if !self.is_broken(&global) {
                let prefix = self.scopes[r.scope].prefix.clone();
                let hint = suggest(
                    frame,
                    self.frame_index
                        .keys()
                        .filter_map(|k| k.strip_prefix(prefix.as_str())),
                );
                self.error(loc, format!("{what}: unknown frame `{global}`{hint}"));
            }
            return FrameSrc::Invalid;
        };
        let on = self.frame_body[i];
        if on != body && on != BodyRef::Invalid && body != BodyRef::Invalid {
            let on_name = match on {
                BodyRef::Body(b) => self
                    .body_index
                    .iter()
                    .find(|(_, v)| **v == b)
                    .map_or("?".to_owned(), |(k, _)| k.clone()),
                _ => "ground".to_owned(),
            };
            let label = self.body_label(body, r.scope, body_written);
            self.error(
                loc,
                format!("{what}: frame `{global}` is on body `{on_name}`, but `{side}` is `{label}`"),
            );
            return FrameSrc::Invalid;
        }
        FrameSrc::Named(i)
    }

    /// Record the first definition of `name` (a `kind`), or report a duplicate and return false.
    fn first_definition(
        &mut self,
        seen: &mut HashMap<String, Loc>,
        kind: &str,
        name: &str,
        loc: Loc,
    ) -> bool {
        if let Some(first) = seen.get(name) {
            let at = self.loc_string(*first);
            self.error(loc, format!("duplicate {kind} `{name}` (first defined at {at})"));
            return false;
        }
        seen.insert(name.to_string(), loc);
        true
    }

    // --- inputs and outputs ------------------------------------------------------------------

    fn inputs(&mut self, raw: &[RawRef]) -> Vec<CInput> {
        let mut out = Vec::new();
        let mut first_loc: HashMap<String, Loc> = HashMap::new();
        for r in raw {
            let Some(spec) = self.spec(r.file) else { continue };
            let inp = spec.inputs[r.index].clone();
            let loc = self.loc(r.file, &[f("inputs"), ix(r.index), f("name")]);
            let name = format!("{}{}", self.scopes[r.scope].prefix, inp.name);
            if !self.check_name(&inp.name, "input", loc) {
                continue;
            }
            if !self.first_definition(&mut first_loc, "input", &name, loc) {
                continue;
            }
            let bl = self.loc(r.file, &[f("inputs"), ix(r.index), f("body")]);
            let body = self.body_ref(r.scope, &inp.body, bl, &format!("input `{name}`"));
            out.push(CInput { name, body });
        }
        out
    }

    fn outputs(&mut self, raw: &[RawRef]) -> Vec<COutput> {
        let mut out = Vec::new();
        let mut first_loc: HashMap<String, Loc> = HashMap::new();
        for r in raw {
            let Some(spec) = self.spec(r.file) else { continue };
            let o = spec.outputs[r.index].clone();
            let loc = self.loc(r.file, &[f("outputs"), ix(r.index), f("name")]);
            let name = format!("{}{}", self.scopes[r.scope].prefix, o.name);
            if !self.check_name(&o.name, "output", loc) {
                continue;
            }
            if !self.first_definition(&mut first_loc, "output", &name, loc) {
                continue;
            }
            let bl = self.loc(r.file, &[f("outputs"), ix(r.index), f("body")]);
            let body = self.body_ref(r.scope, &o.body, bl, &format!("output `{name}`"));
            let point = o.point.as_ref().map(|p| CPoint {
                rel: if o.body == "ground" {
                    Rel::Scope(r.scope)
                } else {
                    Rel::Body
                },
                xyz: self.values(p, r.scope, r.file, &[f("outputs"), ix(r.index), f("point")]),
            });
            out.push(COutput { name, body, point });
        }
        out
    }

    // --- connectivity ------------------------------------------------------------------------

    /// Warns about groups of free bodies that no chain of elements ties to the ground or to a
    /// fixed body (they fall freely under gravity).
    fn connectivity(&mut self, bodies: &[CBody], bushings: &[CBushing], springs: &[CSpring]) {
        let n = bodies.len();
        // Node n is the ground.
        let mut parent: Vec<usize> = (0..=n).collect();
        fn root(p: &mut [usize], mut x: usize) -> usize {
            while p[x] != x {
                p[x] = p[p[x]];
                x = p[x];
            }
            x
        }
        let node = |r: BodyRef| match r {
            BodyRef::Ground => Some(n),
            BodyRef::Body(i) => Some(if bodies[i].fixed { n } else { i }),
            BodyRef::Invalid => None,
        };
        let pairs = bushings
            .iter()
            .map(|b| (b.a, b.c))
            .chain(springs.iter().map(|s| (s.a, s.b)));
        for (a, b) in pairs {
            if let (Some(x), Some(y)) = (node(a), node(b)) {
                let (rx, ry) = (root(&mut parent, x), root(&mut parent, y));
                parent[rx] = ry;
            }
        }
        for (i, b) in bodies.iter().enumerate() {
            if b.fixed {
                parent[i] = n;
            }
        }
        let ground = root(&mut parent, n);
        let mut groups: Vec<(usize, Vec<usize>)> = Vec::new();
        for i in 0..n {
            let r = root(&mut parent, i);
            if r == ground {
                continue;
            }
            match groups.iter_mut().find(|(g, _)| *g == r) {
                Some((_, members)) => members.push(i),
                None => groups.push((r, vec![i])),
            }
        }
        for (_, members) in groups {
            let names: Vec<String> = members.iter().map(|&i| format!("`{}`", bodies[i].name)).collect();
            let first = &bodies[members[0]];
            let msg = if members.len() == 1 {
                format!(
                    "body {} is held by no element: no bushing or spring connects it, directly or through other bodies, to the ground or a fixed body",
                    names[0]
                )
            } else {
                format!(
                    "bodies {} are held by no element: no bushing or spring connects them, directly or through other bodies, to the ground or a fixed body",
                    names.join(", ")
                )
            };
            self.diags.push(Pending {
                severity: Severity::Warning,
                loc: first.loc,
                message: msg,
            });
        }
    }
}
