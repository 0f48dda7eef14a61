//! Include scopes: what each included file's `"ground"` is and where its frame sits.

use super::Linker;
use crate::compile::{f, ix};

impl Linker {
    pub(super) fn scope_grounds(&mut self) {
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
}
