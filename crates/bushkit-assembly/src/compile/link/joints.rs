//! Joints: names, the two bodies, the kind with its axis and limits, the joint frame, damping
//! and spring; and the checks that the joints form a tree.

use std::collections::HashMap;

use super::Linker;
use crate::compile::ir::{BodyRef, CAttach, CBody, CJoint, CJointKind, CValue, Loc, Rel};
use crate::compile::load::RawRef;
use crate::compile::{f, ix};
use crate::schema::{Joint, JointType};
use crate::span::Key;

/// A joint accepted into the tree so far: its name, where it is, and its two nodes.
struct Edge {
    name: String,
    loc: Loc,
    nodes: (usize, usize),
}

impl Linker {
    pub(super) fn joints(&mut self, raw: &[RawRef], bodies: &[CBody]) -> Vec<CJoint> {
        let mut out = Vec::with_capacity(raw.len());
        let mut first_loc: HashMap<String, Loc> = HashMap::new();
        // Node `bodies.len()` is the ground.
        let ground = bodies.len();
        let node = |r: BodyRef| match r {
            BodyRef::Ground => Some(ground),
            BodyRef::Body(i) => Some(i),
            BodyRef::Invalid => None,
        };
        let node_name = |n: usize| bodies.get(n).map_or("ground", |b| b.name.as_str()).to_owned();
        let mut edges: Vec<Edge> = Vec::new();
        // Child node -> index into `edges` of its parent joint.
        let mut parent_joint: HashMap<usize, usize> = HashMap::new();
        for r in raw {
            let Some(spec) = self.spec(r.file) else { continue };
            let j: Joint = spec.joints[r.index].clone();
            let base = [f("joints"), ix(r.index)];
            let sub = |k: &'static str| {
                let mut p = base.to_vec();
                p.push(f(k));
                p
            };
            let loc = self.loc(r.file, &sub("name"));
            let name = format!("{}{}", self.scopes[r.scope].prefix, j.name);
            if !self.check_name(&j.name, "joint", loc) {
                continue;
            }
            if !self.first_definition(&mut first_loc, "joint", &name, loc) {
                continue;
            }
            let what = format!("joint `{name}`");
            let lp = self.loc(r.file, &sub("parent"));
            let lc = self.loc(r.file, &sub("child"));
            let parent = self.body_ref(r.scope, &j.parent, lp, &format!("{what}: `parent`"));
            let child = if j.child == "ground" {
                self.error(
                    lc,
                    format!(
                        "{what}: `child` is the ground; the ground can only be a parent (swap `parent` and `child`)"
                    ),
                );
                BodyRef::Invalid
            } else {
                self.body_ref(r.scope, &j.child, lc, &format!("{what}: `child`"))
            };
            let same = parent == child && parent != BodyRef::Invalid;
            if same {
                self.error(
                    lc,
                    format!(
                        "{what}: `parent` and `child` are the same body `{}`; a joint joins two bodies",
                        self.body_label(child, r.scope, &j.child)
                    ),
                );
            }
            let kind = self.joint_kind(r, &j.kind, &sub("kind"));
            let at = CAttach {
                rel: if j.parent == "ground" {
                    Rel::Scope(r.scope)
                } else {
                    Rel::Body
                },
                pose: self.pose(&j.at, r.scope, r.file, &sub("at")),
            };
            let child_at = j
                .child_at
                .as_ref()
                .map(|p| self.pose(p, r.scope, r.file, &sub("child_at")));
            let damping = self.field_value(&j.damping, r.scope, r.file, &sub("damping"));
            let spring = j.spring.as_ref().map(|s| {
                let sp = sub("spring");
                let mut pk = sp.clone();
                pk.push(f("stiffness"));
                let mut pr = sp.clone();
                pr.push(f("reference"));
                (
                    self.field_value(&s.stiffness, r.scope, r.file, &pk),
                    self.field_value(&s.reference, r.scope, r.file, &pr),
                )
            });
            if spring.is_some() && matches!(kind, CJointKind::Fixed | CJointKind::Ball) {
                let ls = self.loc(r.file, &sub("spring"));
                let label = if matches!(kind, CJointKind::Fixed) {
                    "fixed"
                } else {
                    "ball"
                };
                self.error(
                    ls,
                    format!(
                        "{what}: a {label} joint has no coordinate for a spring (only revolute, continuous and prismatic joints have one)"
                    ),
                );
            }
            if let (Some(p), Some(c), false) = (node(parent), node(child), same) {
                self.tree_edge(&mut edges, &mut parent_joint, &name, loc, (p, c), &node_name);
            }
            out.push(CJoint {
                name,
                loc,
                kind,
                parent,
                child,
                at,
                child_at,
                damping,
                spring,
            });
        }
        out
    }

    /// Adds the joint `name` (parent node, child node) to the tree, or reports the loop it
    /// closes or the second parent it gives its child.
    fn tree_edge(
        &mut self,
        edges: &mut Vec<Edge>,
        parent_joint: &mut HashMap<usize, usize>,
        name: &str,
        loc: Loc,
        (p, c): (usize, usize),
        node_name: &dyn Fn(usize) -> String,
    ) {
        if let Some(path) = path_between(edges, p, c) {
            // `path` is the chain of joints from the parent to the child; this one closes it.
            let mut bodies = vec![node_name(p)];
            let mut at = p;
            for &e in &path {
                let (a, b) = edges[e].nodes;
                at = if a == at { b } else { a };
                bodies.push(node_name(at));
            }
            bodies.push(node_name(p));
            let joints: Vec<String> = path
                .iter()
                .map(|&e| format!("`{}` ({})", edges[e].name, self.loc_string(edges[e].loc)))
                .collect();
            self.error(
                loc,
                format!(
                    "joint `{name}` closes a loop of joints ({}) with {}; joints must form a tree: \
                     replace one joint of the loop by a stiff bushing (`Bushing` in `elements`)",
                    bodies
                        .iter()
                        .map(|b| format!("`{b}`"))
                        .collect::<Vec<_>>()
                        .join(" -> "),
                    joints.join(", ")
                ),
            );
            return;
        }
        if let Some(&first) = parent_joint.get(&c) {
            let e = &edges[first];
            let at = self.loc_string(e.loc);
            self.error(
                loc,
                format!(
                    "joint `{name}`: body `{}` is already the child of joint `{}` ({at}); a body has one parent joint (swap `parent` and `child` of one of them)",
                    node_name(c),
                    e.name
                ),
            );
            return;
        }
        parent_joint.insert(c, edges.len());
        edges.push(Edge {
            name: name.to_owned(),
            loc,
            nodes: (p, c),
        });
    }

    fn joint_kind(&mut self, r: &RawRef, kind: &JointType, path: &[Key<'_>]) -> CJointKind {
        let field = |k: &'static str| {
            let mut p = path.to_vec();
            p.push(f(k));
            p
        };
        let axis_limits =
            |axis: &[crate::value::Value; 3], limits: Option<&[crate::value::Value; 2]>, l: &mut Self| {
                let pa = field("axis");
                let axis_loc = l.loc(r.file, &pa);
                let axis: [CValue; 3] = l.values(axis, r.scope, r.file, &pa);
                let limits = limits.map(|lim| {
                    let pl = field("limits");
                    let limits_loc = l.loc(r.file, &pl);
                    (l.values(lim, r.scope, r.file, &pl), limits_loc)
                });
                (axis, axis_loc, limits)
            };
        match kind {
            JointType::Fixed => CJointKind::Fixed,
            JointType::Ball => CJointKind::Ball,
            JointType::Revolute { axis, limits } => {
                let (axis, axis_loc, limits) = axis_limits(axis, limits.as_ref(), self);
                CJointKind::Revolute {
                    axis,
                    axis_loc,
                    limits,
                }
            }
            JointType::Continuous { axis } => {
                let (axis, axis_loc, limits) = axis_limits(axis, None, self);
                CJointKind::Revolute {
                    axis,
                    axis_loc,
                    limits,
                }
            }
            JointType::Prismatic { axis, limits } => {
                let (axis, axis_loc, limits) = axis_limits(axis, limits.as_ref(), self);
                CJointKind::Prismatic {
                    axis,
                    axis_loc,
                    limits,
                }
            }
        }
    }
}

/// The joints (indices into `edges`) on the path from node `from` to node `to` in the forest
/// of accepted joints, if they are connected.
fn path_between(edges: &[Edge], from: usize, to: usize) -> Option<Vec<usize>> {
    if from == to {
        return Some(Vec::new());
    }
    // Breadth-first search over the undirected forest; `came` maps a node to the edge it was
    // reached by.
    let mut came: HashMap<usize, usize> = HashMap::new();
    let mut queue = std::collections::VecDeque::from([from]);
    while let Some(n) = queue.pop_front() {
        for (e, edge) in edges.iter().enumerate() {
            let (a, b) = edge.nodes;
            let other = if a == n {
                b
            } else if b == n {
                a
            } else {
                continue;
            };
            if other == from || came.contains_key(&other) {
                continue;
            }
            came.insert(other, e);
            if other == to {
                let mut path = Vec::new();
                let mut at = to;
                while at != from {
                    let e = came[&at];
                    path.push(e);
                    let (a, b) = edges[e].nodes;
                    at = if a == at { b } else { a };
                }
                path.reverse();
                return Some(path);
            }
            queue.push_back(other);
        }
    }
    None
}
