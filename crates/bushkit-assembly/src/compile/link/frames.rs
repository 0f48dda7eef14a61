//! Named frames: their definitions, and a bushing side that refers to one by name.

use std::collections::HashMap;

use super::Linker;
use crate::compile::ir::{BodyRef, CAttach, CFrame, FrameSrc, Loc, Rel};
use crate::compile::load::RawRef;
use crate::compile::{f, ix, suggest};
use crate::schema::Frame;
use crate::span::Key;

impl Linker {
    pub(super) fn frames(&mut self, raw: &[RawRef]) -> Vec<CFrame> {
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

    pub(super) fn named_frame(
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
}
