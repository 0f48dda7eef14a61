//! The Jacobians, their derivative and the forward kinematics of a [`JointTree`].

use std::collections::HashMap;

use nalgebra::{DMatrix, DVector};
use rapier3d_f64::dynamics::RigidBodyHandle;
use rapier3d_f64::glamx::DMat3;
use rapier3d_f64::math::{Pose, Rotation, Vector};

use super::{JointKind, JointTree, Node, Source};
use crate::element::BodyState;
use crate::math::{perturb_pose, rotation_exp};

const E: [Vector; 3] = [Vector::X, Vector::Y, Vector::Z];

/// A column's twist field: a body point `x` moves with `ω × (x − p) + t`, the body turns with `ω`.
/// `omega_turns` / `t_turns`: the axis is carried by the parent body (revolute / prismatic) rather
/// than fixed in the world (ball, root, anchor).
#[derive(Clone, Copy, Debug)]
struct Twist {
    omega: Vector,
    t: Vector,
    p: Vector,
    omega_turns: bool,
    t_turns: bool,
}

impl Twist {
    fn translation(axis: Vector, p: Vector) -> Self {
        Self {
            omega: Vector::ZERO,
            t: axis,
            p,
            omega_turns: false,
            t_turns: false,
        }
    }
    fn rotation(axis: Vector, p: Vector) -> Self {
        Self {
            omega: axis,
            t: Vector::ZERO,
            p,
            omega_turns: false,
            t_turns: false,
        }
    }
    /// Body axis 0..6 (x, y, z, rx, ry, rz) about/through `p`.
    fn body_axis(axis: usize, p: Vector) -> Self {
        if axis < 3 {
            Self::translation(E[axis], p)
        } else {
            Self::rotation(E[axis - 3], p)
        }
    }
    #[inline]
    fn velocity(&self, x: Vector) -> Vector {
        self.omega.cross(x - self.p) + self.t
    }
}

/// The states of the bodies and anchors, read once.
struct States {
    bodies: Vec<BodyState>,
    anchors: Vec<BodyState>,
    com: Vec<Vector>,
}

impl States {
    fn read(tree: &JointTree, states: &dyn Fn(RigidBodyHandle) -> BodyState) -> Self {
        let bodies: Vec<BodyState> = tree.bodies.iter().map(|h| states(*h)).collect();
        let anchors = tree.anchors.iter().map(|h| states(*h)).collect();
        let com = bodies.iter().map(BodyState::world_com).collect();
        Self { bodies, anchors, com }
    }
    fn pose(&self, node: Node) -> Pose {
        match node {
            Node::Body(i) => self.bodies[i].world_from_body,
            Node::Anchor(a) => self.anchors[a].world_from_body,
        }
    }
}

/// The twist of coordinate `k` at `s`.
fn coordinate_twist(tree: &JointTree, k: usize, s: &States) -> Twist {
    match tree.info[k].source {
        Source::Root { comp, axis } => Twist::body_axis(axis, s.com[tree.components[comp].root]),
        Source::Joint { joint, axis } => {
            let j = &tree.joints[joint];
            let world_from_joint = s.pose(j.parent) * j.parent_from_joint;
            let a = world_from_joint.rotation * Vector::X;
            let p = world_from_joint.translation;
            match j.kind {
                JointKind::Revolute => Twist {
                    omega_turns: true,
                    ..Twist::rotation(a, p)
                },
                JointKind::Prismatic => Twist {
                    t_turns: true,
                    ..Twist::translation(a, p)
                },
                JointKind::Ball => Twist::rotation(E[axis], p),
                // Fixed joints have no coordinates.
                JointKind::Fixed => Twist::translation(Vector::ZERO, p),
            }
        }
    }
}

fn zeroed(out: &mut DMatrix<f64>, rows: usize, cols: usize) {
    if out.shape() == (rows, cols) {
        out.fill(0.0);
    } else {
        *out = DMatrix::zeros(rows, cols);
    }
}

/// Column `col` of `out` as a slice (the matrix is column-major).
#[inline]
fn column_slice(out: &mut DMatrix<f64>, col: usize) -> &mut [f64] {
    let rows = out.nrows();
    &mut out.as_mut_slice()[col * rows..(col + 1) * rows]
}

#[inline]
fn write_twist(column: &mut [f64], b: usize, lin: Vector, ang: Vector) {
    column[6 * b..6 * b + 6].copy_from_slice(&[lin.x, lin.y, lin.z, ang.x, ang.y, ang.z]);
}

pub(super) fn jacobian_into(
    tree: &JointTree,
    states: &dyn Fn(RigidBodyHandle) -> BodyState,
    out: &mut DMatrix<f64>,
) {
    zeroed(out, 6 * tree.bodies.len(), tree.coordinates.len());
    let s = States::read(tree, states);
    for (k, info) in tree.info.iter().enumerate() {
        let tw = coordinate_twist(tree, k, &s);
        let column = column_slice(out, k);
        for &b in &tree.preorder[info.range.0..info.range.1] {
            write_twist(column, b, tw.velocity(s.com[b]), tw.omega);
        }
    }
}

pub(super) fn anchor_jacobian_into(
    tree: &JointTree,
    states: &dyn Fn(RigidBodyHandle) -> BodyState,
    out: &mut DMatrix<f64>,
) {
    zeroed(out, 6 * tree.bodies.len(), 6 * tree.anchors.len());
    let s = States::read(tree, states);
    for (a, comps) in tree.anchor_comps.iter().enumerate() {
        let ca = s.anchors[a].world_com();
        for axis in 0..6 {
            let tw = Twist::body_axis(axis, ca);
            let column = column_slice(out, 6 * a + axis);
            for &c in comps {
                let (lo, hi) = tree.components[c].range;
                for &b in &tree.preorder[lo..hi] {
                    write_twist(column, b, tw.velocity(s.com[b]), tw.omega);
                }
            }
        }
    }
}

/// The bodies a column of the extended Jacobian moves.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Moved {
    /// `preorder[lo..hi]`.
    Range(usize, usize),
    /// Every component attached to this anchor, and the anchor itself.
    Anchor(usize),
}

/// Columns that share a group share their moved set and reference point (a ball joint, a free
/// root, an anchor; revolute and prismatic joints are groups of one).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Group {
    Joint(usize),
    Root(usize),
    Anchor(usize),
}

#[derive(Clone, Copy, Debug)]
struct Column {
    twist: Twist,
    moved: Moved,
    group: Group,
    /// The body the column's axis and point are carried by.
    carrier: Node,
    /// The topmost node the column moves.
    node: Node,
}

/// Sums over a column's moved bodies of the wrenches `(f_b, τ_b)` and of their moments about the
/// column's point `p` (`r_b = c_b − p`).
#[derive(Clone, Copy, Debug)]
struct Sums {
    force: Vector,
    torque: Vector,
    /// `Σ r_b × f_b`.
    moment: Vector,
    /// `Σ r_b f_bᵀ`.
    outer: DMat3,
    /// `Σ r_b · f_b` (the trace of `outer`).
    trace: f64,
}

impl Sums {
    // Not `Default`: glam's `DMat3::default()` is the identity.
    const ZERO: Sums = Sums {
        force: Vector::ZERO,
        torque: Vector::ZERO,
        moment: Vector::ZERO,
        outer: DMat3::ZERO,
        trace: 0.0,
    };
}

impl JointTree {
    fn moves(&self, moved: Moved, node: Node) -> bool {
        match (moved, node) {
            (Moved::Range(lo, hi), Node::Body(i)) => (lo..hi).contains(&self.pos[i]),
            (Moved::Range(..), Node::Anchor(_)) => false,
            (Moved::Anchor(a), Node::Body(i)) => self.components[self.comp_of[i]].anchor == Some(a),
            (Moved::Anchor(a), Node::Anchor(b)) => a == b,
        }
    }

    fn for_moved(&self, moved: Moved, mut f: impl FnMut(usize)) {
        let mut range = |lo: usize, hi: usize| {
            for &b in &self.preorder[lo..hi] {
                f(b);
            }
        };
        match moved {
            Moved::Range(lo, hi) => range(lo, hi),
            Moved::Anchor(a) => {
                for &c in &self.anchor_comps[a] {
                    let (lo, hi) = self.components[c].range;
                    range(lo, hi);
                }
            }
        }
    }
}

fn wrench(w: &DVector<f64>, b: usize) -> (Vector, Vector) {
    let g = |i: usize| w.get(6 * b + i).copied().unwrap_or(0.0);
    (Vector::new(g(0), g(1), g(2)), Vector::new(g(3), g(4), g(5)))
}

pub(super) fn jacobian_derivative(
    tree: &JointTree,
    states: &dyn Fn(RigidBodyHandle) -> BodyState,
    w: &DVector<f64>,
) -> DMatrix<f64> {
    let s = States::read(tree, states);
    let mut cols: Vec<Column> = Vec::with_capacity(tree.coordinates.len() + 6 * tree.anchors.len());
    for (k, info) in tree.info.iter().enumerate() {
        let twist = coordinate_twist(tree, k, &s);
        let moved = Moved::Range(info.range.0, info.range.1);
        let (group, carrier, node) = match info.source {
            Source::Root { comp, .. } => {
                let root = Node::Body(tree.components[comp].root);
                (Group::Root(comp), root, root)
            }
            Source::Joint { joint, .. } => {
                let j = &tree.joints[joint];
                (Group::Joint(joint), j.parent, Node::Body(j.child))
            }
        };
        cols.push(Column {
            twist,
            moved,
            group,
            carrier,
            node,
        });
    }
    for a in 0..tree.anchors.len() {
        let ca = s.anchors[a].world_com();
        for axis in 0..6 {
            cols.push(Column {
                twist: Twist::body_axis(axis, ca),
                moved: Moved::Anchor(a),
                group: Group::Anchor(a),
                carrier: Node::Anchor(a),
                node: Node::Anchor(a),
            });
        }
    }

    // Sums per column; columns of a group share them.
    let mut sums: Vec<Sums> = Vec::with_capacity(cols.len());
    for (k, col) in cols.iter().enumerate() {
        if k > 0 && cols[k - 1].group == col.group {
            sums.push(sums[k - 1]);
            continue;
        }
        let mut acc = Sums::ZERO;
        let p = col.twist.p;
        tree.for_moved(col.moved, |b| {
            let (f, tau) = wrench(w, b);
            let r = s.com[b] - p;
            acc.force += f;
            acc.torque += tau;
            acc.moment += r.cross(f);
            acc.outer += DMat3::from_cols(r * f.x, r * f.y, r * f.z);
            acc.trace += r.dot(f);
        });
        sums.push(acc);
    }

    let n = cols.len();
    let mut h = DMatrix::zeros(n, n);
    for (k, ck) in cols.iter().enumerate() {
        let wk = ck.twist.omega;
        for (j, cj) in cols.iter().enumerate() {
            let wj = cj.twist.omega;
            let value = if ck.group == cj.group || tree.moves(ck.moved, cj.carrier) {
                // k carries column j's whole geometry: r_b = c_b − p_j turns with ω_k, and so do
                // the axes fixed on the parent.
                let sj = &sums[j];
                let d_omega = if cj.twist.omega_turns {
                    wk.cross(wj)
                } else {
                    Vector::ZERO
                };
                let d_t = if cj.twist.t_turns {
                    wk.cross(cj.twist.t)
                } else {
                    Vector::ZERO
                };
                d_omega.dot(sj.moment + sj.torque) + d_t.dot(sj.force) + wj.dot(sj.outer * wk)
                    - wj.dot(wk) * sj.trace
            } else if tree.moves(cj.moved, ck.node) {
                // k moves part of column j's bodies, not its geometry: only those c_b move.
                let sk = &sums[k];
                wj.dot(sk.outer * wk) - wj.dot(wk) * sk.trace + wj.cross(ck.twist.t).dot(sk.force)
            } else {
                0.0
            };
            h[(k, j)] = value;
        }
    }
    h
}

/// `pose` rotated by `q` about the world point `p`.
fn rotate_about(pose: Pose, q: Rotation, p: Vector) -> Pose {
    Pose::from_parts(p + q * (pose.translation - p), (q * pose.rotation).normalize())
}

pub(super) fn advance(
    tree: &JointTree,
    states: &mut HashMap<RigidBodyHandle, BodyState>,
    dtheta: &DVector<f64>,
) {
    let d = |k: usize| dtheta.get(k).copied().unwrap_or(0.0);
    let old: Vec<BodyState> = tree
        .bodies
        .iter()
        .zip(&tree.body_states0)
        .map(|(h, s0)| states.get(h).copied().unwrap_or(*s0))
        .collect();
    let anchors: Vec<Pose> = tree
        .anchors
        .iter()
        .zip(&tree.anchor_states0)
        .map(|(h, s0)| states.get(h).copied().unwrap_or(*s0).world_from_body)
        .collect();
    let mut new: Vec<Pose> = old.iter().map(|s| s.world_from_body).collect();

    // Preorder: every parent is moved before its children.
    for (c, comp) in tree.components.iter().enumerate() {
        for &b in &tree.preorder[comp.range.0..comp.range.1] {
            let world_from_b = old[b].world_from_body;
            let Some(ji) = tree.parent_joint[b] else {
                let roots = &tree.root_coords[c];
                let v = |axis: usize| roots[axis].map(d).unwrap_or(0.0);
                let dx = Vector::new(v(0), v(1), v(2));
                let dphi = Vector::new(v(3), v(4), v(5));
                new[b] = perturb_pose(&world_from_b, old[b].local_com, dx, dphi);
                continue;
            };
            let j = &tree.joints[ji];
            let (parent_old, parent_new) = match j.parent {
                Node::Body(p) => (old[p].world_from_body, new[p]),
                Node::Anchor(a) => (anchors[a], anchors[a]),
            };
            let rigid = parent_new * parent_old.inv_mul(&world_from_b);
            let world_from_joint = parent_new * j.parent_from_joint;
            let a = world_from_joint.rotation * Vector::X;
            let p = world_from_joint.translation;
            let k = j.first_coord;
            new[b] = match j.kind {
                JointKind::Fixed => rigid,
                JointKind::Revolute => rotate_about(rigid, Rotation::from_axis_angle(a, d(k)), p),
                JointKind::Prismatic => Pose::from_parts(rigid.translation + a * d(k), rigid.rotation),
                JointKind::Ball => {
                    rotate_about(rigid, rotation_exp(Vector::new(d(k), d(k + 1), d(k + 2))), p)
                }
            };
        }
    }
    for (i, h) in tree.bodies.iter().enumerate() {
        states.entry(*h).or_insert(old[i]).world_from_body = new[i];
    }
}
