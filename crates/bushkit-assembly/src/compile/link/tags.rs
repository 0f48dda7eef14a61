//! Body tags written in a file's `tags` map, and the top file's declared `axes`.

use bushkit_model::ModelAxes;
use rapier3d_f64::glamx::glam::DVec3;

use super::Linker;
use crate::compile::f;
use crate::compile::ir::{BodyRef, CBody};
use crate::compile::load::RawRef;
use crate::schema::Axes;

impl Linker {
    /// Adds each file's `tags` map to the bodies it names (unknown names are errors with a
    /// hint; a tag given twice to a body is kept once).
    pub(super) fn tags(&mut self, raw: &[RawRef], bodies: &mut [CBody]) {
        for r in raw {
            let Some(spec) = self.spec(r.file) else { continue };
            let map = spec.tags.clone();
            let loc = self.loc(r.file, &[f("tags")]);
            for (tag, names) in map {
                if tag.trim().is_empty() {
                    self.error(loc, "tags: a tag name must not be empty".to_owned());
                    continue;
                }
                for name in names {
                    if let BodyRef::Body(i) = self.body_ref(r.scope, &name, loc, &format!("tag `{tag}`")) {
                        let tags = &mut bodies[i].tags;
                        if !tags.contains(&tag) {
                            tags.push(tag.clone());
                        }
                    } else if name == "ground" {
                        self.error(loc, format!("tag `{tag}`: the ground cannot carry a tag"));
                    }
                }
            }
        }
    }

    /// The top file's axes, normalised; an error when a vector is zero or not finite, or when
    /// they are not perpendicular (within 1e-6 rad).
    pub(super) fn axes(&mut self, a: Axes) -> Option<ModelAxes> {
        let loc = self.loc(0, &[f("axes")]);
        let (up, forward) = (DVec3::from_array(a.up), DVec3::from_array(a.forward));
        for (what, v) in [("up", up), ("forward", forward)] {
            if !v.is_finite() || v.length() == 0.0 {
                self.error(
                    loc,
                    format!("axes: `{what}` {:?} is not a direction", v.to_array()),
                );
                return None;
            }
        }
        let (up, forward) = (up.normalize(), forward.normalize());
        if up.dot(forward).abs() > 1e-6 {
            self.error(
                loc,
                format!(
                    "axes: `forward` {:?} is not perpendicular to `up` {:?} (cos = {:.3e})",
                    a.forward,
                    a.up,
                    up.dot(forward)
                ),
            );
            return None;
        }
        Some(ModelAxes {
            up: up.to_array(),
            forward: forward.to_array(),
        })
    }
}
