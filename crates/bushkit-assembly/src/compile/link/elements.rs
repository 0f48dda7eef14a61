//! Elements: bushings (placement, stiffness and damping matrices) and point springs.

use std::collections::HashMap;

use super::Linker;
use crate::compile::ir::{
    BodyRef, CAttach, CBushing, CDamping, CMatrix, CPoint, CSpring, CValue, FileId, FrameSrc, Loc, Rel,
    ScopeId,
};
use crate::compile::load::RawRef;
use crate::compile::{f, ix};
use crate::schema::{Damping, Element, Placement, Stiffness};
use crate::span::Key;
use crate::value::MatrixRows;

impl Linker {
    pub(super) fn matrix(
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

    pub(super) fn elements(&mut self, raw: &[RawRef]) -> (Vec<CBushing>, Vec<CSpring>) {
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
                    let (frame_a, frame_c) = self.bushing_placement(r, &placement, (&a, ra), (&c, rc), &what);
                    let (stiffness, stiffness_loc) = self.bushing_stiffness(r, &stiffness, &what);
                    let (damping, damping_loc) = self.bushing_damping(r, &damping, &what);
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

    /// Frames A and C of a bushing from its `placement`; `a` and `c` are the bodies as written
    /// and as resolved.
    fn bushing_placement(
        &mut self,
        r: &RawRef,
        placement: &Placement,
        (a, ra): (&str, BodyRef),
        (c, rc): (&str, BodyRef),
        what: &str,
    ) -> (FrameSrc, FrameSrc) {
        let pp = vec![f("elements"), ix(r.index), f("placement")];
        match placement {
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
                        rel: rel(a),
                        pose: self.pose(pa, r.scope, r.file, &path_a),
                    })),
                    FrameSrc::Attach(Box::new(CAttach {
                        rel: rel(c),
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
                    self.named_frame(r, fa, ra, a, &path_a, what, "a"),
                    self.named_frame(r, fc, rc, c, &path_c, what, "c"),
                )
            }
        }
    }

    /// A bushing's stiffness matrix and where it is written.
    fn bushing_stiffness(&mut self, r: &RawRef, stiffness: &Stiffness, what: &str) -> (CMatrix, Loc) {
        let ps = vec![f("elements"), ix(r.index), f("stiffness")];
        let stiffness_loc = self.loc(r.file, &ps);
        let stiffness = match stiffness {
            Stiffness::Diagonal(d) => {
                let mut p = ps.clone();
                p.push(ix(0));
                CMatrix::Diagonal(Box::new(self.values(d, r.scope, r.file, &p)))
            }
            Stiffness::Full(rows) => self.matrix(rows, r.scope, r.file, &ps, &format!("{what}: stiffness")),
        };
        (stiffness, stiffness_loc)
    }

    /// A bushing's damping (a matrix or a rule deriving it) and where it is written.
    fn bushing_damping(&mut self, r: &RawRef, damping: &Damping, what: &str) -> (CDamping, Loc) {
        let pd = vec![f("elements"), ix(r.index), f("damping")];
        let damping_loc = self.loc(r.file, &pd);
        let damping = match damping {
            Damping::Diagonal(d) => {
                let mut p = pd.clone();
                p.push(ix(0));
                CDamping::Matrix(CMatrix::Diagonal(Box::new(self.values(d, r.scope, r.file, &p))))
            }
            Damping::Full(rows) => {
                CDamping::Matrix(self.matrix(rows, r.scope, r.file, &pd, &format!("{what}: damping")))
            }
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
        (damping, damping_loc)
    }
}
