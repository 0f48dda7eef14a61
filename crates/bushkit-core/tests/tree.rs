//! Joint trees (`bushkit_core::tree`): the Jacobian against finite differences of the forward
//! kinematics, its derivative against finite differences of `Jᵀ·w`, the forward kinematics against
//! the joint constraints, the jointless layout, and the structural errors.

use std::collections::HashMap;

use bushkit_core::rapier::dynamics::{
    GenericJoint, ImpulseJointHandle, ImpulseJointSet, JointAxesMask, LockedAxes, RigidBodyBuilder,
    RigidBodyHandle, RigidBodySet,
};
use bushkit_core::rapier::math::{Pose, Rotation, Vector};
use bushkit_core::{BodyState, CoordinateKind, JointTree, TreeError};
use nalgebra::{DMatrix, DVector};

/// A small deterministic generator (no dependency): uniform in [-1, 1).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
    fn vec(&mut self, scale: f64) -> Vector {
        Vector::new(self.next(), self.next(), self.next()) * scale
    }
    fn rotation(&mut self) -> Rotation {
        let v = self.vec(1.0);
        Rotation::from_scaled_axis(v * 1.5)
    }
    fn pose(&mut self) -> Pose {
        Pose::from_parts(self.vec(0.5), self.rotation())
    }
}

/// A rapier world built by hand: bodies with explicit states (generic poses, centres of mass off
/// the frame origin) and joints whose frames are consistent with those states.
struct Rig {
    bodies: RigidBodySet,
    joints: ImpulseJointSet,
    states: HashMap<RigidBodyHandle, BodyState>,
    names: HashMap<RigidBodyHandle, String>,
    rng: Lcg,
}

impl Rig {
    fn new(seed: u64) -> Self {
        Self {
            bodies: RigidBodySet::new(),
            joints: ImpulseJointSet::new(),
            states: HashMap::new(),
            names: HashMap::new(),
            rng: Lcg(seed),
        }
    }

    fn body(&mut self, name: &str, builder: RigidBodyBuilder) -> RigidBodyHandle {
        let pose = self.rng.pose();
        let com = self.rng.vec(0.2);
        let h = self.bodies.insert(builder.pose(pose));
        self.states.insert(h, BodyState::at_rest(pose, com));
        self.names.insert(h, name.to_string());
        h
    }

    fn dynamic(&mut self, name: &str) -> RigidBodyHandle {
        self.body(name, RigidBodyBuilder::dynamic())
    }

    /// A joint with `locked` axes whose frame (X = free axis) sits at a generic world pose, the
    /// same pose on both bodies (the joint is satisfied).
    fn joint(
        &mut self,
        body1: RigidBodyHandle,
        body2: RigidBodyHandle,
        locked: JointAxesMask,
    ) -> ImpulseJointHandle {
        let world_from_joint = self.rng.pose();
        let mut j = GenericJoint::new(locked);
        j.local_frame1 = self.states[&body1].world_from_body.inverse() * world_from_joint;
        j.local_frame2 = self.states[&body2].world_from_body.inverse() * world_from_joint;
        self.joints.insert(body1, body2, j, true)
    }

    fn tree(&self) -> Result<JointTree, TreeError> {
        JointTree::new(&self.bodies, &self.joints, &|h| self.names.get(&h).cloned())
    }

    fn state_fn(states: &HashMap<RigidBodyHandle, BodyState>) -> impl Fn(RigidBodyHandle) -> BodyState + '_ {
        move |h| states[&h]
    }
}

/// ground –revolute– a –prismatic– b –ball– c (the prismatic joint inserted child first), and a
/// free root f with two revolute children g, k.
fn chain_and_free() -> Rig {
    let mut rig = Rig::new(7);
    let ground = rig.body("ground", RigidBodyBuilder::fixed());
    let a = rig.dynamic("a");
    let b = rig.dynamic("b");
    let c = rig.dynamic("c");
    let f = rig.dynamic("f");
    let g = rig.dynamic("g");
    let k = rig.dynamic("k");
    rig.joint(ground, a, JointAxesMask::LOCKED_REVOLUTE_AXES);
    rig.joint(b, a, JointAxesMask::LOCKED_PRISMATIC_AXES);
    rig.joint(b, c, JointAxesMask::LOCKED_SPHERICAL_AXES);
    rig.joint(f, g, JointAxesMask::LOCKED_REVOLUTE_AXES);
    rig.joint(k, f, JointAxesMask::LOCKED_REVOLUTE_AXES);
    rig
}

fn advanced(
    tree: &JointTree,
    states: &HashMap<RigidBodyHandle, BodyState>,
    dtheta: &DVector<f64>,
) -> HashMap<RigidBodyHandle, BodyState> {
    let mut s = states.clone();
    tree.advance(&mut s, dtheta);
    s
}

/// The rotation vector of `q` (the shorter way round).
fn rotation_vector(q: Rotation) -> Vector {
    let q = if q.w < 0.0 { -q } else { q };
    let v = Vector::new(q.x, q.y, q.z);
    let s = v.length();
    if s < 1e-300 {
        Vector::ZERO
    } else {
        v * (2.0 * s.atan2(q.w) / s)
    }
}

/// The body twists of the finite-difference motion of every body between two sets of states
/// (centre-of-mass translation and the rotation vector of `R₊·R₋ᵀ`, over `2h`).
fn fd_twists(
    tree: &JointTree,
    plus: &HashMap<RigidBodyHandle, BodyState>,
    minus: &HashMap<RigidBodyHandle, BodyState>,
    h: f64,
) -> DVector<f64> {
    let mut out = DVector::zeros(6 * tree.bodies().len());
    for (i, b) in tree.bodies().iter().enumerate() {
        let (p, m) = (plus[b], minus[b]);
        let dc = (p.world_com() - m.world_com()) / (2.0 * h);
        let dr =
            rotation_vector(p.world_from_body.rotation * m.world_from_body.rotation.inverse()) / (2.0 * h);
        for r in 0..3 {
            out[6 * i + r] = dc[r];
            out[6 * i + 3 + r] = dr[r];
        }
    }
    out
}

fn unit(n: usize, k: usize, h: f64) -> DVector<f64> {
    let mut d = DVector::zeros(n);
    d[k] = h;
    d
}

/// Test 1: every Jacobian column equals the central difference of `advance` along that coordinate
/// (`h = 1e-5`: truncation ~h² and round-off ~1e-16/h, both far below 1e-7).
#[test]
fn jacobian_columns_are_finite_differences_of_advance() {
    let rig = chain_and_free();
    let tree = rig.tree().expect("a tree");
    // 6 root + 1 revolute + 1 prismatic + 3 ball + 2 revolute.
    assert_eq!(tree.coordinates().len(), 13);
    assert_eq!(tree.bodies().len(), 6);
    let j = tree.jacobian(&Rig::state_fn(&rig.states));
    let n = tree.coordinates().len();
    let h = 1e-5;
    let mut worst = 0.0f64;
    for k in 0..n {
        let plus = advanced(&tree, &rig.states, &unit(n, k, h));
        let minus = advanced(&tree, &rig.states, &unit(n, k, -h));
        let fd = fd_twists(&tree, &plus, &minus, h);
        let err = (&fd - j.column(k)).amax();
        worst = worst.max(err);
        assert!(
            err < 1e-7,
            "column {k} ({}): |J − FD| = {err:.3e}\nJ  = {}\nFD = {}",
            tree.coordinates()[k].label,
            j.column(k).transpose(),
            fd.transpose()
        );
        // The column is not trivially zero where the coordinate moves its body.
        let b = tree
            .bodies()
            .iter()
            .position(|x| *x == tree.coordinates()[k].body)
            .expect("the coordinate's body is dynamic");
        assert!(j.view((6 * b, k), (6, 1)).amax() > 1e-3);
    }
    println!("jacobian vs finite differences: worst {worst:.2e}");
}
