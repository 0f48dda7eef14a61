//! Inputs (where a load is applied) and outputs (where a response is read).

use std::collections::HashMap;

use super::Linker;
use crate::compile::ir::{CInput, COutput, CPoint, Loc, Rel};
use crate::compile::load::RawRef;
use crate::compile::{f, ix};

impl Linker {
    pub(super) fn inputs(&mut self, raw: &[RawRef]) -> Vec<CInput> {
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

    pub(super) fn outputs(&mut self, raw: &[RawRef]) -> Vec<COutput> {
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
}
