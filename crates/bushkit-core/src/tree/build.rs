//! Building a [`JointTree`] from rapier sets: joint kinds, components, loops, anchors, the
//! depth-first order and the coordinates.

use std::collections::HashMap;

use rapier3d_f64::dynamics::{
    ImpulseJointHandle, ImpulseJointSet, JointAxesMask, LockedAxes, RigidBodyHandle, RigidBodySet,
};
use rapier3d_f64::math::Pose;

use super::{
    Component, CoordInfo, Coordinate, CoordinateKind, JointKind, JointTree, Node, Source, TreeError,
    TreeJoint,
};
use crate::element::BodyState;

/// A joint that touches at least one dynamic body.
struct Edge {
    handle: ImpulseJointHandle,
    kind: JointKind,
    body1: RigidBodyHandle,
    body2: RigidBodyHandle,
    frame1: Pose,
    frame2: Pose,
}

const AXES: [(JointAxesMask, &str); 6] = [
    (JointAxesMask::LIN_X, "LIN_X"),
    (JointAxesMask::LIN_Y, "LIN_Y"),
    (JointAxesMask::LIN_Z, "LIN_Z"),
    (JointAxesMask::ANG_X, "ANG_X"),
    (JointAxesMask::ANG_Y, "ANG_Y"),
    (JointAxesMask::ANG_Z, "ANG_Z"),
];

fn kind_of(locked: JointAxesMask) -> Option<JointKind> {
    if locked == JointAxesMask::LOCKED_FIXED_AXES {
        Some(JointKind::Fixed)
    } else if locked == JointAxesMask::LOCKED_REVOLUTE_AXES {
        Some(JointKind::Revolute)
    } else if locked == JointAxesMask::LOCKED_PRISMATIC_AXES {
        Some(JointKind::Prismatic)
    } else if locked == JointAxesMask::LOCKED_SPHERICAL_AXES {
        Some(JointKind::Ball)
    } else {
        None
    }
}

fn free_axes(locked: JointAxesMask) -> String {
    AXES.iter()
        .filter(|(m, _)| !locked.contains(*m))
        .map(|(_, n)| *n)
        .collect::<Vec<_>>()
        .join(" | ")
}

/// Minimal union-find over body indices.
struct Sets(Vec<usize>);

impl Sets {
    fn find(&mut self, mut i: usize) -> usize {
        while self.0[i] != i {
            self.0[i] = self.0[self.0[i]];
            i = self.0[i];
        }
        i
    }
}

/// The tree edges between `from` and `to` in a forest (breadth-first), as edge indices in order.
fn forest_path(adj: &[Vec<(usize, usize)>], from: usize, to: usize) -> Vec<usize> {
    let mut came: HashMap<usize, (usize, usize)> = HashMap::new();
    let mut queue = std::collections::VecDeque::from([from]);
    came.insert(from, (usize::MAX, usize::MAX));
    while let Some(u) = queue.pop_front() {
        if u == to {
            break;
        }
        for &(e, v) in &adj[u] {
            if let std::collections::hash_map::Entry::Vacant(slot) = came.entry(v) {
                slot.insert((u, e));
                queue.push_back(v);
            }
        }
    }
    let mut path = Vec::new();
    let mut at = to;
    while let Some(&(prev, e)) = came.get(&at) {
        if prev == usize::MAX {
            break;
        }
        path.push(e);
        at = prev;
    }
    path.reverse();
    path
}

pub(super) fn build(
    set: &RigidBodySet,
    joint_set: &ImpulseJointSet,
    name: &dyn Fn(RigidBodyHandle) -> Option<String>,
) -> Result<JointTree, TreeError> {
    let body_name = |h: RigidBodyHandle| name(h).unwrap_or_else(|| format!("#{}", h.into_raw_parts().0));
    let joint_name = |j: ImpulseJointHandle, b1: RigidBodyHandle, b2: RigidBodyHandle| {
        format!(
            "joint {} ({}–{})",
            j.into_raw_parts().0,
            body_name(b1),
            body_name(b2)
        )
    };

    let mut bodies: Vec<RigidBodyHandle> = set
        .iter()
        .filter(|(_, rb)| rb.is_dynamic())
        .map(|(h, _)| h)
        .collect();
    bodies.sort_by_key(|h| h.into_raw_parts());
    let index: HashMap<RigidBodyHandle, usize> = bodies.iter().enumerate().map(|(i, h)| (*h, i)).collect();
    let n = bodies.len();

    // Joints touching a dynamic body, in handle order; per-joint errors first.
    let mut raw: Vec<_> = joint_set.iter().collect();
    raw.sort_by_key(|(h, _)| h.into_raw_parts());
    let mut edges: Vec<Edge> = Vec::new();
    for (handle, j) in raw {
        let (b1, b2) = (j.body1(), j.body2());
        if !j.data.is_enabled() || !set.contains(b1) || !set.contains(b2) {
            continue;
        }
        if b1 == b2 {
            return Err(TreeError::SelfJoint {
                joint: joint_name(handle, b1, b2),
            });
        }
        if !index.contains_key(&b1) && !index.contains_key(&b2) {
            continue;
        }
        let locked = j.data.locked_axes;
        let Some(kind) = kind_of(locked) else {
            return Err(TreeError::UnsupportedAxes {
                joint: joint_name(handle, b1, b2),
                free: free_axes(locked),
            });
        };
        for b in [b1, b2] {
            if let Some(rb) = set.get(b).filter(|rb| rb.is_dynamic())
                && rb.locked_axes() != LockedAxes::empty()
            {
                return Err(TreeError::LockedAxesOnJointedBody {
                    body: body_name(b),
                    joint: joint_name(handle, b1, b2),
                });
            }
        }
        edges.push(Edge {
            handle,
            kind,
            body1: b1,
            body2: b2,
            frame1: j.data.local_frame1,
            frame2: j.data.local_frame2,
        });
    }

    // Loops among dynamic bodies: union-find in handle order; the first joint that closes a cycle
    // is reported with the tree path it closes.
    let mut sets = Sets((0..n).collect());
    let mut adj: Vec<Vec<(usize, usize)>> = vec![Vec::new(); n];
    let mut base_edges: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (e, edge) in edges.iter().enumerate() {
        match (index.get(&edge.body1), index.get(&edge.body2)) {
            (Some(&u), Some(&v)) => {
                let (ru, rv) = (sets.find(u), sets.find(v));
                if ru == rv {
                    let mut joints: Vec<String> = forest_path(&adj, v, u)
                        .into_iter()
                        .map(|p| {
                            let p = &edges[p];
                            joint_name(p.handle, p.body1, p.body2)
                        })
                        .collect();
                    joints.push(joint_name(edge.handle, edge.body1, edge.body2));
                    return Err(TreeError::Loop { joints });
                }
                sets.0[ru] = rv;
                adj[u].push((e, v));
                adj[v].push((e, u));
            }
            (Some(&u), None) | (None, Some(&u)) => base_edges[u].push(e),
            (None, None) => {}
        }
    }
    for a in &mut adj {
        a.sort_by_key(|&(_, v)| v);
    }

    // Components in order of their smallest body, with at most one base attachment.
    let mut members: Vec<Vec<usize>> = Vec::new();
    let mut comp_of_root: HashMap<usize, usize> = HashMap::new();
    for i in 0..n {
        let r = sets.find(i);
        let c = *comp_of_root.entry(r).or_insert_with(|| {
            members.push(Vec::new());
            members.len() - 1
        });
        members[c].push(i);
    }
    let mut anchor_edge: Vec<Option<usize>> = Vec::with_capacity(members.len());
    for m in &members {
        let attached: Vec<usize> = m.iter().flat_map(|&b| base_edges[b].iter().copied()).collect();
        if attached.len() > 1 {
            let mut attached = attached;
            attached.sort_by_key(|&e| edges[e].handle.into_raw_parts());
            return Err(TreeError::TwoAnchors {
                bodies: m.iter().map(|&b| body_name(bodies[b])).collect(),
                joints: attached
                    .iter()
                    .map(|&e| joint_name(edges[e].handle, edges[e].body1, edges[e].body2))
                    .collect(),
            });
        }
        anchor_edge.push(attached.first().copied());
    }

    let mut anchors: Vec<RigidBodyHandle> = anchor_edge
        .iter()
        .flatten()
        .map(|&e| {
            let edge = &edges[e];
            if index.contains_key(&edge.body1) {
                edge.body2
            } else {
                edge.body1
            }
        })
        .collect();
    anchors.sort_by_key(|h| h.into_raw_parts());
    anchors.dedup();
    let anchor_index: HashMap<RigidBodyHandle, usize> =
        anchors.iter().enumerate().map(|(i, h)| (*h, i)).collect();

    let mut tree = JointTree {
        body_states0: bodies
            .iter()
            .map(|h| set.get(*h).map(BodyState::of).unwrap_or(BodyState::WORLD))
            .collect(),
        anchor_states0: anchors
            .iter()
            .map(|h| set.get(*h).map(BodyState::of).unwrap_or(BodyState::WORLD))
            .collect(),
        bodies,
        anchors,
        coordinates: Vec::new(),
        info: Vec::new(),
        joints: Vec::new(),
        components: Vec::new(),
        preorder: Vec::with_capacity(n),
        pos: vec![0; n],
        comp_of: vec![0; n],
        parent_joint: vec![None; n],
        root_coords: Vec::new(),
        anchor_comps: Vec::new(),
    };
    tree.anchor_comps = vec![Vec::new(); tree.anchors.len()];
    let label_of = |h: RigidBodyHandle| body_name(h);

    for (c, m) in members.iter().enumerate() {
        let start = tree.preorder.len();
        // Root, and the joint above it (anchored components).
        let (root, above) = match anchor_edge[c] {
            Some(e) => {
                let edge = &edges[e];
                let (top, base) = match index.get(&edge.body1) {
                    Some(&t) => (t, edge.body2),
                    None => (index[&edge.body2], edge.body1),
                };
                (top, Some((e, anchor_index[&base], base)))
            }
            None => (m[0], None),
        };
        // Depth-first preorder, children by handle; `via` is the edge each body was reached by.
        let mut via: Vec<(usize, Option<usize>, usize)> = Vec::with_capacity(m.len()); // (body, edge, parent)
        let mut stack = vec![(root, None::<usize>, usize::MAX)];
        while let Some((b, e, parent)) = stack.pop() {
            tree.pos[b] = tree.preorder.len();
            tree.preorder.push(b);
            tree.comp_of[b] = c;
            via.push((b, e, parent));
            for &(ce, child) in adj[b].iter().rev() {
                if child != parent {
                    stack.push((child, Some(ce), b));
                }
            }
        }
        let end = tree.preorder.len();
        let mut size = HashMap::with_capacity(m.len());
        for &(b, _, parent) in via.iter().rev() {
            let s = 1 + size.get(&b).copied().unwrap_or(0);
            size.insert(b, s);
            if parent != usize::MAX {
                *size.entry(parent).or_insert(0) += s;
            }
        }
        let anchor = above.map(|(_, a, _)| a);
        if let Some(a) = anchor {
            tree.anchor_comps[a].push(c);
        }
        tree.components.push(Component {
            range: (start, end),
            root,
            anchor,
        });

        // Root coordinates (free components).
        let mut roots = [None; 6];
        if anchor.is_none() {
            let locked = if m.len() == 1 && base_edges[root].is_empty() {
                tree.body_locked(set, root)
            } else {
                LockedAxes::empty()
            };
            let flags = super::AXIS_LOCKS;
            const SUFFIX: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];
            for (axis, f) in flags.iter().enumerate() {
                if locked.contains(*f) {
                    continue;
                }
                roots[axis] = Some(tree.coordinates.len());
                tree.coordinates.push(Coordinate {
                    kind: if axis < 3 {
                        CoordinateKind::RootTranslation(axis)
                    } else {
                        CoordinateKind::RootRotation(axis - 3)
                    },
                    joint: None,
                    body: tree.bodies[root],
                    label: format!("{}.{}", label_of(tree.bodies[root]), SUFFIX[axis]),
                });
                tree.info.push(CoordInfo {
                    source: Source::Root { comp: c, axis },
                    range: (start, end),
                });
            }
        }
        tree.root_coords.push(roots);

        // Joints in preorder.
        for &(b, e, parent) in &via {
            let (e, parent_node, parent_handle) = match (e, above) {
                (Some(e), _) => (e, Node::Body(parent), tree.bodies[parent]),
                (None, Some((e, a, base))) => (e, Node::Anchor(a), base),
                (None, None) => continue,
            };
            let edge = &edges[e];
            let parent_from_joint = if edge.body1 == parent_handle {
                edge.frame1
            } else {
                edge.frame2
            };
            let ji = tree.joints.len();
            tree.parent_joint[b] = Some(ji);
            tree.joints.push(TreeJoint {
                handle: edge.handle,
                kind: edge.kind,
                parent: parent_node,
                child: b,
                parent_from_joint,
                first_coord: tree.coordinates.len(),
            });
            let range = (tree.pos[b], tree.pos[b] + size[&b]);
            let base_label = format!("{}->{}", label_of(parent_handle), label_of(tree.bodies[b]));
            for axis in 0..edge.kind.dofs() {
                let (kind, label) = match edge.kind {
                    JointKind::Revolute => (CoordinateKind::Revolute, base_label.clone()),
                    JointKind::Prismatic => (CoordinateKind::Prismatic, base_label.clone()),
                    _ => (
                        CoordinateKind::Ball(axis),
                        format!("{base_label}.{}", ["rx", "ry", "rz"][axis]),
                    ),
                };
                tree.coordinates.push(Coordinate {
                    kind,
                    joint: Some(edge.handle),
                    body: tree.bodies[b],
                    label,
                });
                tree.info.push(CoordInfo {
                    source: Source::Joint { joint: ji, axis },
                    range,
                });
            }
        }
    }
    Ok(tree)
}

impl JointTree {
    fn body_locked(&self, set: &RigidBodySet, b: usize) -> LockedAxes {
        set.get(self.bodies[b])
            .map(|rb| rb.locked_axes())
            .unwrap_or(LockedAxes::empty())
    }
}
