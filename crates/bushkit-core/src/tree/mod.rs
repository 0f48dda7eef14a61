//! Joint trees: minimal (joint) coordinates for worlds whose dynamic bodies are connected by rapier
//! impulse joints.
//!
//! A [`JointTree`] reads rapier's [`ImpulseJointSet`] directly, so it works in any rapier world, not
//! only in bushkit models. It gives the coordinates of the joint tree ([`JointTree::coordinates`]),
//! the body twists per unit coordinate rate ([`JointTree::jacobian`]), the body twists per unit
//! motion of the base bodies the joints are anchored to ([`JointTree::anchor_jacobian`]), the
//! derivative of the Jacobian contracted with body wrenches ([`JointTree::jacobian_derivative`]) and
//! the exact forward kinematics for coordinate increments ([`JointTree::advance`]).
//!
//! # Conventions
//!
//! They are those of [`crate::element`]: a body's tangent coordinates are the translation of its
//! centre of mass and a small rotation about its centre of mass, both in world axes, applied as
//! [`crate::math::perturb_pose`] (`R' = exp(Δφ)·R`). A body twist is `(v_com, ω)` and a body wrench
//! is `(force at the centre of mass, torque)`, world axes. The six rows of a body are ordered
//! `x, y, z, rx, ry, rz`; the row block of body `i` of [`JointTree::bodies`] is `6i..6i+6`.
//!
//! # Joint kinds
//!
//! A joint is recognised from [`GenericJoint::locked_axes`](rapier3d_f64::dynamics::GenericJoint),
//! with the joint frame's X axis as the free axis (as `ModelJoint::to_rapier` and rapier's
//! builders make them):
//!
//! | locked axes | kind | coordinates |
//! |---|---|---|
//! | all six | fixed | none |
//! | all but `ANG_X` | revolute | 1: angle about the X axis \[rad\] |
//! | all but `LIN_X` | prismatic | 1: slide along the X axis \[m\] |
//! | `LIN_X`, `LIN_Y`, `LIN_Z` | ball | 3: small rotations about world x, y, z through the joint point \[rad\] |
//!
//! Any other combination is [`TreeError::UnsupportedAxes`]. Joint limits, motors and softness are
//! ignored (limits are inequalities, motors are forces: neither removes a coordinate). Disabled
//! joints ([`GenericJoint::is_enabled`](rapier3d_f64::dynamics::GenericJoint::is_enabled) false)
//! and joints naming a body that is not in the body set are ignored.
//!
//! # Structure
//!
//! The graph has bodies as nodes and impulse joints as edges. Fixed and kinematic bodies (the
//! world's ground among them) are *base* bodies. Every connected component of dynamic bodies must
//! be a tree ([`TreeError::Loop`] otherwise: close a loop with a stiff bushing instead of a joint),
//! attached to at most one base body by exactly one joint ([`TreeError::TwoAnchors`] otherwise: two
//! attachments close a loop through the base). A joint between two base bodies is ignored; a joint
//! from a body to itself is [`TreeError::SelfJoint`]; a dynamic body with
//! [`LockedAxes`](rapier3d_f64::dynamics::LockedAxes) that takes part in a joint is
//! [`TreeError::LockedAxesOnJointedBody`].
//!
//! A component attached to a base body (its *anchor*, listed in [`JointTree::anchors`]) has no
//! coordinates of its own beyond its joints. A *free* component gets six root coordinates: the
//! translation of its root's centre of mass and a rotation about it, world axes; its root is its
//! body with the smallest handle. A free jointless body with locked axes gets root coordinates for
//! its unlocked axes only, so a jointless world has exactly the tangent coordinates of
//! `bushkit-modal`'s linearization, in the same order.
//!
//! # Coordinate order
//!
//! Components in the order of their smallest body handle (`handle.into_raw_parts()`); within a
//! component, root coordinates first (if free), then joints in depth-first order from the root,
//! children sorted by handle. The anchoring joint of an anchored component comes first.
//!
//! # Geometry (the Jacobian's columns)
//!
//! A joint's world axis `a` and world point `p` are the X axis and origin of the joint frame on its
//! *parent*, the body nearer the root or anchor (rapier's `local_frame1` if the parent is `body1`,
//! `local_frame2` if it is `body2`). For a body `b` moved by the coordinate, with centre of mass
//! `c_b`, the column is
//!
//! | coordinate | `v_com` | `ω` |
//! |---|---|---|
//! | revolute | `a × (c_b − p)` | `a` |
//! | prismatic | `a` | `0` |
//! | ball, axis i | `e_i × (c_b − p)` | `e_i` |
//! | root translation i | `e_i` | `0` |
//! | root rotation i | `e_i × (c_b − c_root)` | `e_i` |
//!
//! and zero for every other body. A coordinate moves the subtree below its joint (the child and
//! its descendants) or, for root coordinates, the whole component. Only the ancestors' columns of a
//! body are nonzero, and [`JointTree::jacobian_into`] fills only those.
//!
//! # Derivative of the Jacobian
//!
//! [`JointTree::jacobian_derivative`] is the derivative of `Jᵀ·w` (for fixed body wrenches `w`)
//! along the motion each coordinate generates, which is exactly the motion of
//! [`JointTree::advance`] to first order. Ball, root and anchor rotations are rotations about a
//! world point with world-fixed axes; a revolute axis and a prismatic axis turn with their parent.
//!
//! With `Q = Jᵀ·w` the generalized force and `K = −∂w/∂q` the body-level stiffness (element
//! Jacobians in the tangent coordinates), the stiffness in joint coordinates is
//! `−∂Q/∂θ = Jᵀ·K·J − H`. Neither term is symmetric alone in general: `H` depends on the chart (the
//! order in which the coordinates' motions are composed) and, where torques act, carries the same
//! torque terms as the asymmetric part of `K`. For the wrenches of a potential the combination
//! differs from the potential's (symmetric) Hessian only by terms proportional to `Q`, which vanish
//! at an equilibrium; the caller symmetrises. For forces at the centres of mass without torques
//! (gravity), `H` itself is symmetric at `Q = 0` (tested).
//!
//! # Limitations
//!
//! Trees only: loops must be closed by force elements. The coordinates are incremental: the tree
//! does not track coordinate values, only increments from the states given to each call. A ball
//! joint's three rotations are a local chart (world axes at the current pose), not Euler angles.

mod build;
mod kinematics;

use std::collections::HashMap;

use nalgebra::{DMatrix, DVector};
use rapier3d_f64::dynamics::{ImpulseJointHandle, ImpulseJointSet, RigidBodyHandle, RigidBodySet};
use rapier3d_f64::math::Pose;
use thiserror::Error;

use crate::element::BodyState;
use crate::world::World;

/// rapier's lock flag of each body tangent coordinate, in coordinate order (x, y, z, rx, ry, rz).
pub const AXIS_LOCKS: [rapier3d_f64::dynamics::LockedAxes; 6] = [
    rapier3d_f64::dynamics::LockedAxes::TRANSLATION_LOCKED_X,
    rapier3d_f64::dynamics::LockedAxes::TRANSLATION_LOCKED_Y,
    rapier3d_f64::dynamics::LockedAxes::TRANSLATION_LOCKED_Z,
    rapier3d_f64::dynamics::LockedAxes::ROTATION_LOCKED_X,
    rapier3d_f64::dynamics::LockedAxes::ROTATION_LOCKED_Y,
    rapier3d_f64::dynamics::LockedAxes::ROTATION_LOCKED_Z,
];

/// What a joint-tree coordinate is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CoordinateKind {
    /// Translation of a free component's root centre of mass along world axis 0, 1 or 2 \[m\].
    RootTranslation(usize),
    /// Rotation of a free component about its root's centre of mass, about world axis 0, 1 or 2
    /// \[rad\].
    RootRotation(usize),
    /// Angle of a revolute joint about its axis \[rad\].
    Revolute,
    /// Slide of a prismatic joint along its axis \[m\].
    Prismatic,
    /// Rotation of a ball joint about world axis 0, 1 or 2 through the joint point \[rad\].
    Ball(usize),
}

/// One coordinate of a [`JointTree`].
#[derive(Clone, Debug, PartialEq)]
pub struct Coordinate {
    /// What the coordinate is.
    pub kind: CoordinateKind,
    /// The joint it belongs to (`None` for root coordinates).
    pub joint: Option<ImpulseJointHandle>,
    /// The body it moves: the joint's child, or the component's root.
    pub body: RigidBodyHandle,
    /// A readable label: `"<parent>-><child>"` for revolute and prismatic joints,
    /// `"<parent>-><child>.rx"` (`.ry`, `.rz`) for ball joints, `"<root>.x"` … `"<root>.rz"` for
    /// root coordinates. Bodies without a name are written `#<handle index>`.
    pub label: String,
}

/// The kind of a joint of a [`JointTree`], recognised from its locked axes (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// All six axes locked: no coordinate.
    Fixed,
    /// Free rotation about the joint frame's X axis: one coordinate.
    Revolute,
    /// Free translation along the joint frame's X axis: one coordinate.
    Prismatic,
    /// Free rotation about the joint point: three coordinates.
    Ball,
}

impl JointKind {
    /// Number of coordinates of the joint.
    pub fn dofs(self) -> usize {
        match self {
            JointKind::Fixed => 0,
            JointKind::Revolute | JointKind::Prismatic => 1,
            JointKind::Ball => 3,
        }
    }
}

/// Why a [`JointTree`] cannot be built. Every variant names the joints or bodies.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum TreeError {
    /// The joints form a closed loop.
    #[error(
        "joints {} form a closed loop; joint trees need a tree: replace one of them by a stiff \
         bushing to close the loop",
        list(joints)
    )]
    Loop {
        /// The joints around the loop, in order.
        joints: Vec<String>,
    },
    /// A joint connects a body to itself.
    #[error("{joint} connects a body to itself")]
    SelfJoint {
        /// The joint.
        joint: String,
    },
    /// The joint's free axes are not those of a fixed, revolute, prismatic or ball joint.
    #[error(
        "{joint} leaves the axes {free} free; joint trees support fixed (none), revolute (ANG_X), \
         prismatic (LIN_X) and ball (ANG_X | ANG_Y | ANG_Z) joints; use a bushing for the others"
    )]
    UnsupportedAxes {
        /// The joint.
        joint: String,
        /// Its free axes, e.g. `"LIN_X | ANG_Y"`.
        free: String,
    },
    /// A dynamic body with rapier `LockedAxes` takes part in a joint.
    #[error(
        "body '{body}' has locked axes and takes part in {joint}; joint trees do not combine locked \
         axes with joints: unlock the body or replace the locking by a joint to ground"
    )]
    LockedAxesOnJointedBody {
        /// The body.
        body: String,
        /// A joint it takes part in.
        joint: String,
    },
    /// A component of dynamic bodies is attached to base bodies by more than one joint.
    #[error(
        "bodies {} are attached to base bodies by {} joints ({}); a component may be anchored by \
         one joint only (the others close a loop through the base): replace all but one by stiff \
         bushings",
        list(bodies),
        joints.len(),
        joints.join(", ")
    )]
    TwoAnchors {
        /// The bodies of the component.
        bodies: Vec<String>,
        /// The joints attaching it to base bodies.
        joints: Vec<String>,
    },
}

fn list(v: &[String]) -> String {
    format!("[{}]", v.join(", "))
}

/// Where a joint's parent frame is: on a dynamic body (index into [`JointTree::bodies`]) or on an
/// anchor (index into [`JointTree::anchors`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Node {
    Body(usize),
    Anchor(usize),
}

/// A joint of the tree.
#[derive(Clone, Debug)]
struct TreeJoint {
    handle: ImpulseJointHandle,
    kind: JointKind,
    parent: Node,
    /// The child body (index into `bodies`).
    child: usize,
    /// The joint frame on the parent body (`parent_from_joint`).
    parent_from_joint: Pose,
    /// Index of its first coordinate (meaningless for fixed joints).
    first_coord: usize,
}

/// A connected component of dynamic bodies.
#[derive(Clone, Debug)]
struct Component {
    /// Its bodies: `preorder[range.0..range.1]`.
    range: (usize, usize),
    /// Its root (free) or top body (anchored), index into `bodies`.
    root: usize,
    /// The anchor it is attached to (index into `anchors`), if any.
    anchor: Option<usize>,
}

/// What a coordinate moves and how.
#[derive(Clone, Copy, Debug)]
enum Source {
    /// Root coordinate of component `comp`, body axis 0..6 (x, y, z, rx, ry, rz).
    Root { comp: usize, axis: usize },
    /// Coordinate `axis` (0 for revolute/prismatic, 0..3 for ball) of joint `joint`.
    Joint { joint: usize, axis: usize },
}

#[derive(Clone, Copy, Debug)]
struct CoordInfo {
    source: Source,
    /// The bodies it moves: `preorder[range.0..range.1]`.
    range: (usize, usize),
}

/// The joint tree of a rapier world: coordinates, Jacobians and forward kinematics (see the module
/// docs for the conventions).
#[derive(Clone, Debug)]
pub struct JointTree {
    bodies: Vec<RigidBodyHandle>,
    anchors: Vec<RigidBodyHandle>,
    /// States at construction, used by [`JointTree::advance`] for bodies missing from its map.
    body_states0: Vec<BodyState>,
    anchor_states0: Vec<BodyState>,
    coordinates: Vec<Coordinate>,
    info: Vec<CoordInfo>,
    joints: Vec<TreeJoint>,
    components: Vec<Component>,
    /// Body indices, each component in depth-first preorder, components in order.
    preorder: Vec<usize>,
    /// Position of each body in `preorder`.
    pos: Vec<usize>,
    /// Component of each body.
    comp_of: Vec<usize>,
    /// The joint above each body (index into `joints`), `None` for a free root.
    parent_joint: Vec<Option<usize>>,
    /// Root-coordinate index of each free root's axes (`None` for locked axes).
    root_coords: Vec<[Option<usize>; 6]>,
    /// Components attached to each anchor.
    anchor_comps: Vec<Vec<usize>>,
}

impl JointTree {
    /// The joint tree of rapier sets. `name` gives body names for messages and labels (it may
    /// return `None`; such bodies are written `#<handle index>`).
    pub fn new(
        bodies: &RigidBodySet,
        joints: &ImpulseJointSet,
        name: &dyn Fn(RigidBodyHandle) -> Option<String>,
    ) -> Result<JointTree, TreeError> {
        build::build(bodies, joints, name)
    }

    /// The joint tree of a [`World`], with its body names.
    pub fn from_world(world: &World) -> Result<JointTree, TreeError> {
        Self::new(&world.physics.bodies, &world.physics.impulse_joints, &|h| {
            world.body_name(h).map(str::to_string)
        })
    }

    /// True when at least one joint touches a dynamic body. When false, the coordinates are the
    /// bodies' tangent coordinates (unlocked axes) and the Jacobian is a selection of the identity.
    pub fn has_joints(&self) -> bool {
        !self.joints.is_empty()
    }

    /// The dynamic bodies in row order (sorted by handle raw parts); the row block of body `i` is
    /// `6i..6i+6`.
    pub fn bodies(&self) -> &[RigidBodyHandle] {
        &self.bodies
    }

    /// The base bodies that anchor at least one joint, in handle order; the column block of anchor
    /// `k` in [`JointTree::anchor_jacobian`] is `6k..6k+6` (translation of that body's centre of
    /// mass and rotation about it, world axes).
    pub fn anchors(&self) -> &[RigidBodyHandle] {
        &self.anchors
    }

    /// The coordinates, in column order.
    pub fn coordinates(&self) -> &[Coordinate] {
        &self.coordinates
    }

    /// Number of coordinates.
    pub fn n_coordinates(&self) -> usize {
        self.coordinates.len()
    }

    /// The index of a dynamic body in [`JointTree::bodies`].
    pub fn body_index(&self, h: RigidBodyHandle) -> Option<usize> {
        self.bodies
            .binary_search_by_key(&h.into_raw_parts(), |b| b.into_raw_parts())
            .ok()
    }

    /// The kind of every joint of the tree (joints touching a dynamic body), in coordinate order.
    pub fn joints(&self) -> impl Iterator<Item = (ImpulseJointHandle, JointKind)> + '_ {
        self.joints.iter().map(|j| (j.handle, j.kind))
    }

    /// Body twists per unit coordinate rate at `states` (`6·n_bodies × n_coordinates`).
    pub fn jacobian(&self, states: &dyn Fn(RigidBodyHandle) -> BodyState) -> DMatrix<f64> {
        let mut j = DMatrix::zeros(6 * self.bodies.len(), self.coordinates.len());
        self.jacobian_into(states, &mut j);
        j
    }

    /// [`JointTree::jacobian`] into a preallocated matrix (resized if its shape is wrong). Only
    /// the nonzero entries (ancestors' columns of each body) are computed.
    pub fn jacobian_into(&self, states: &dyn Fn(RigidBodyHandle) -> BodyState, out: &mut DMatrix<f64>) {
        kinematics::jacobian_into(self, states, out);
    }

    /// Body twists per unit anchor motion (`6·n_bodies × 6·n_anchors`): a body in a component
    /// attached to anchor `a` moves rigidly with it; other bodies do not move.
    pub fn anchor_jacobian(&self, states: &dyn Fn(RigidBodyHandle) -> BodyState) -> DMatrix<f64> {
        let mut j = DMatrix::zeros(6 * self.bodies.len(), 6 * self.anchors.len());
        self.anchor_jacobian_into(states, &mut j);
        j
    }

    /// [`JointTree::anchor_jacobian`] into a preallocated matrix (resized if its shape is wrong).
    pub fn anchor_jacobian_into(
        &self,
        states: &dyn Fn(RigidBodyHandle) -> BodyState,
        out: &mut DMatrix<f64>,
    ) {
        kinematics::anchor_jacobian_into(self, states, out);
    }

    /// Contraction of the Jacobian's derivative with body wrenches `w` (`6·n_bodies`), over the
    /// extended coordinates `z = [θ; u_anchor]` (size `n + 6·n_anchors`):
    /// `H[(k, j)] = Σ_b (∂J_{b,j}/∂z_k) · w_b`, with `J = [jacobian | anchor_jacobian]`.
    ///
    /// `∂/∂z_k` is the derivative along the motion coordinate `k` generates (that of
    /// [`JointTree::advance`]); root, anchor and ball rotations are rotations about a world point
    /// with world-fixed axes. The chart differs from any other only by terms proportional to the
    /// generalized force, which vanish at an equilibrium; the caller symmetrises (see the module
    /// docs for how `H` enters the stiffness). Cost: the sums
    /// over each column's subtree (as for the Jacobian) plus `O((n + 6·n_anchors)²)`.
    ///
    /// A `w` of the wrong length is read as zero past its end.
    pub fn jacobian_derivative(
        &self,
        states: &dyn Fn(RigidBodyHandle) -> BodyState,
        w: &DVector<f64>,
    ) -> DMatrix<f64> {
        kinematics::jacobian_derivative(self, states, w)
    }

    /// Exact update of the poses of the dynamic bodies for coordinate increments `dtheta`
    /// (forward kinematics): the root by [`crate::math::perturb_pose`], then each joint in
    /// depth-first order, its subtree rotated about / translated along the joint axis taken on the
    /// already moved parent (ball: `exp(Δφ)` in world axes about the joint point). Every body keeps
    /// its pose relative to its parent's joint frame apart from the joint's own motion, so an
    /// initial joint misalignment is kept and no constraint drift is introduced. Velocities are
    /// left unchanged.
    ///
    /// Bodies missing from `states` (dynamic bodies and anchors) are taken at their states at
    /// construction; missing dynamic bodies are inserted. Entries of `dtheta` past its length are
    /// read as zero.
    pub fn advance(&self, states: &mut HashMap<RigidBodyHandle, BodyState>, dtheta: &DVector<f64>) {
        kinematics::advance(self, states, dtheta);
    }
}
