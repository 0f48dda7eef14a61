//! Joint trees (`bushkit_core::tree`): the Jacobian against finite differences of the forward
//! kinematics, its derivative against finite differences of `Jᵀ·w`, the forward kinematics against
//! the joint constraints, the jointless layout, and the structural errors.

use std::collections::HashMap;

use bushkit_core::math::perturb_pose;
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

/// `states` with the anchor `anchor` and every body of `moved` rigidly moved by the tangent
/// perturbation `(dx, dphi)` of the anchor (about its centre of mass, world axes).
fn move_rigidly(
    states: &HashMap<RigidBodyHandle, BodyState>,
    anchor: RigidBodyHandle,
    moved: &[RigidBodyHandle],
    dx: Vector,
    dphi: Vector,
) -> HashMap<RigidBodyHandle, BodyState> {
    let mut s = states.clone();
    let a = states[&anchor];
    let new_anchor = perturb_pose(&a.world_from_body, a.local_com, dx, dphi);
    let motion = new_anchor * a.world_from_body.inverse();
    s.get_mut(&anchor).expect("anchor state").world_from_body = new_anchor;
    for b in moved {
        let st = s.get_mut(b).expect("body state");
        st.world_from_body = motion * st.world_from_body;
    }
    s
}

/// The anchor Jacobian's columns equal the central differences of moving the ground (the chain's
/// anchor) and the chain rigidly; the free component does not move with it.
#[test]
fn anchor_jacobian_columns_are_finite_differences_of_a_rigid_anchor_motion() {
    let rig = chain_and_free();
    let tree = rig.tree().expect("a tree");
    assert_eq!(tree.anchors().len(), 1);
    let ground = tree.anchors()[0];
    let chain: Vec<RigidBodyHandle> = tree.bodies()[..3].to_vec();
    let ja = tree.anchor_jacobian(&Rig::state_fn(&rig.states));
    assert_eq!(ja.shape(), (36, 6));
    let h = 1e-5;
    for axis in 0..6 {
        let mut d = [0.0; 6];
        d[axis] = h;
        let dx = Vector::new(d[0], d[1], d[2]);
        let dphi = Vector::new(d[3], d[4], d[5]);
        let plus = move_rigidly(&rig.states, ground, &chain, dx, dphi);
        let minus = move_rigidly(&rig.states, ground, &chain, -dx, -dphi);
        let fd = fd_twists(&tree, &plus, &minus, h);
        let err = (&fd - ja.column(axis)).amax();
        assert!(err < 1e-7, "anchor column {axis}: |J − FD| = {err:.3e}");
        // The free component (bodies f, g, k) has zero rows.
        assert_eq!(ja.view((18, axis), (18, 1)).amax(), 0.0);
        assert!(ja.view((0, axis), (18, 1)).amax() > 1e-3);
    }
}

/// `[jacobian | anchor_jacobian]ᵀ · w` at `states`.
fn generalized_force(
    tree: &JointTree,
    states: &HashMap<RigidBodyHandle, BodyState>,
    w: &DVector<f64>,
) -> DVector<f64> {
    let f = Rig::state_fn(states);
    let j = tree.jacobian(&f);
    let ja = tree.anchor_jacobian(&f);
    let mut q = DVector::zeros(j.ncols() + ja.ncols());
    q.rows_mut(0, j.ncols()).copy_from(&(j.transpose() * w));
    q.rows_mut(j.ncols(), ja.ncols()).copy_from(&(ja.transpose() * w));
    q
}

/// Test 2: row k of `jacobian_derivative` is the central difference of the generalized force
/// `[J | J_anchor]ᵀ·w` (fixed random `w`) along extended coordinate k: joint and root coordinates
/// moved by `advance`, anchor coordinates by moving the anchor and its chain rigidly. Every entry is
/// checked, root and ball rotations included: `H` is defined as the derivative along exactly those
/// motions, so no symmetrisation or vanishing generalized force is needed for this check.
/// Separately, for centre-of-mass forces of a potential with zero generalized force, the joint
/// block of `H` is symmetric (the chart-dependent part is proportional to the generalized force).
#[test]
fn jacobian_derivative_is_the_finite_difference_of_the_generalized_force() {
    let mut rig = chain_and_free();
    let tree = rig.tree().expect("a tree");
    let n = tree.coordinates().len();
    let nb = tree.bodies().len();
    let w = DVector::from_fn(6 * nb, |_, _| rig.rng.next() * 10.0);
    let hmat = tree.jacobian_derivative(&Rig::state_fn(&rig.states), &w);
    assert_eq!(hmat.shape(), (n + 6, n + 6));
    let ground = tree.anchors()[0];
    let chain: Vec<RigidBodyHandle> = tree.bodies()[..3].to_vec();
    let h = 1e-5;
    let scale = hmat.amax();
    assert!(scale > 1.0, "a nontrivial derivative ({scale})");
    let mut worst = 0.0f64;
    for k in 0..n + 6 {
        let (plus, minus) = if k < n {
            (
                advanced(&tree, &rig.states, &unit(n, k, h)),
                advanced(&tree, &rig.states, &unit(n, k, -h)),
            )
        } else {
            let mut d = [0.0; 6];
            d[k - n] = h;
            let dx = Vector::new(d[0], d[1], d[2]);
            let dphi = Vector::new(d[3], d[4], d[5]);
            (
                move_rigidly(&rig.states, ground, &chain, dx, dphi),
                move_rigidly(&rig.states, ground, &chain, -dx, -dphi),
            )
        };
        let fd = (generalized_force(&tree, &plus, &w) - generalized_force(&tree, &minus, &w)) / (2.0 * h);
        let err = (&fd - hmat.row(k).transpose()).amax() / scale;
        worst = worst.max(err);
        assert!(
            err < 1e-6,
            "row {k}: relative |H − FD| = {err:.3e}\nH  = {:.4?}\nFD = {:.4?}",
            hmat.row(k).iter().collect::<Vec<_>>(),
            fd.iter().collect::<Vec<_>>()
        );
    }
    println!("jacobian_derivative vs finite differences: worst relative {worst:.2e}");

    // A potential check: forces at the centres of mass without torques, w0 = (f0, 0), are the
    // gradient of the potential V = −Σ f0·c_b, which is linear in the body coordinates. The
    // Hessian of V in any chart of the joint coordinates is symmetric, and it differs from H only
    // by terms proportional to the generalized force; at a force f0 projected onto the null space
    // of J_linᵀ (zero generalized force) the joint block of H must be symmetric.
    let f = Rig::state_fn(&rig.states);
    let j = tree.jacobian(&f);
    let j_lin = DMatrix::from_fn(3 * nb, n, |r, c| j[(6 * (r / 3) + r % 3, c)]);
    let svd = j_lin.clone().svd(true, false);
    let u = svd.u.expect("U");
    let mut f0 = DVector::from_fn(3 * nb, |_, _| rig.rng.next() * 10.0);
    let f_in = f0.clone();
    for (i, sv) in svd.singular_values.iter().enumerate() {
        if *sv > 1e-9 * svd.singular_values.max() {
            let ui = u.column(i);
            f0 -= ui * ui.dot(&f_in);
        }
    }
    let w0 = DVector::from_fn(
        6 * nb,
        |r, _| {
            if r % 6 < 3 { f0[3 * (r / 6) + r % 6] } else { 0.0 }
        },
    );
    assert!(f0.amax() > 1.0, "a nonzero null-space force");
    assert!((j.transpose() * &w0).amax() < 1e-10);
    let h0 = tree.jacobian_derivative(&f, &w0);
    let h0 = h0.view((0, 0), (n, n));
    let asym = (h0 - h0.transpose()).amax() / h0.amax();
    println!("relative asymmetry of H at zero generalized force: {asym:.2e}");
    assert!(h0.amax() > 1.0);
    assert!(
        asym < 1e-12,
        "relative asymmetry at zero generalized force {asym:.3e}"
    );
    // ...while at the random w it is not symmetric (the check above could fail).
    assert!((&hmat - hmat.transpose()).amax() / scale > 1e-3);
}

/// World pose of a joint's frame on each of its bodies.
fn joint_frames(
    rig: &Rig,
    states: &HashMap<RigidBodyHandle, BodyState>,
    h: ImpulseJointHandle,
) -> (Pose, Pose) {
    let j = rig.joints.get(h).expect("joint");
    (
        states[&j.body1()].world_from_body * j.data.local_frame1,
        states[&j.body2()].world_from_body * j.data.local_frame2,
    )
}

/// Test 3: after large increments (±0.7 rad / ±0.7 m on every coordinate at once) every joint is
/// still satisfied: anchor points coincide (revolute, ball), the free axis stays aligned (revolute,
/// prismatic), the prismatic offset lies along the axis and the revolute angle and the prismatic
/// slide are the increments; the free root's centre of mass moved by exactly `dx` and its rotation
/// by `exp(dphi)`.
#[test]
fn advance_keeps_every_joint_satisfied() {
    let rig = chain_and_free();
    let tree = rig.tree().expect("a tree");
    let n = tree.coordinates().len();
    let dtheta = DVector::from_fn(n, |i, _| if i % 2 == 0 { 0.7 } else { -0.7 });
    let after = advanced(&tree, &rig.states, &dtheta);
    for (i, c) in tree.coordinates().iter().enumerate() {
        let Some(jh) = c.joint else { continue };
        let (f1, f2) = joint_frames(&rig, &after, jh);
        let sign = if rig.joints.get(jh).expect("joint").body2() == c.body {
            1.0
        } else {
            -1.0 // the child is body1: body2's frame is the parent's
        };
        let rel = f1.inverse() * f2; // frame 2 seen from frame 1
        match c.kind {
            CoordinateKind::Revolute => {
                assert!((f1.translation - f2.translation).length() < 1e-12);
                let (a1, a2) = (f1.rotation * Vector::X, f2.rotation * Vector::X);
                assert!((a1 - a2).length() < 1e-12, "axis drifted: {a1} vs {a2}");
                let angle = rotation_vector(rel.rotation);
                assert!((angle - Vector::X * (sign * dtheta[i])).length() < 1e-12);
            }
            CoordinateKind::Prismatic => {
                assert!((rel.rotation.inverse() * Rotation::IDENTITY).w.abs() > 1.0 - 1e-15);
                assert!(rotation_vector(rel.rotation).length() < 1e-12);
                let offset = rel.translation;
                assert!(
                    (offset - Vector::X * (sign * dtheta[i])).length() < 1e-12,
                    "prismatic offset {offset}"
                );
            }
            CoordinateKind::Ball(_) => {
                assert!((f1.translation - f2.translation).length() < 1e-12);
            }
            _ => unreachable!("joint coordinates only"),
        }
    }
    // The free root f (first root coordinate's body).
    let r0 = tree
        .coordinates()
        .iter()
        .position(|c| c.kind == CoordinateKind::RootTranslation(0))
        .expect("a free root");
    assert_eq!(r0, 5, "after the chain's 1 + 1 + 3 joint coordinates");
    let root = tree.coordinates()[r0].body;
    let (s0, s1) = (rig.states[&root], after[&root]);
    let dx = Vector::new(dtheta[r0], dtheta[r0 + 1], dtheta[r0 + 2]);
    let dphi = Vector::new(dtheta[r0 + 3], dtheta[r0 + 4], dtheta[r0 + 5]);
    assert!((s1.world_com() - s0.world_com() - dx).length() < 1e-12);
    let r = s1.world_from_body.rotation * s0.world_from_body.rotation.inverse();
    assert!((rotation_vector(r) - dphi).length() < 1e-12);
    // Velocities untouched, and nothing but the dynamic bodies moved.
    for (h, s) in &rig.states {
        assert_eq!(after[h].linvel, s.linvel);
        if tree.body_index(*h).is_none() {
            assert_eq!(after[h], *s);
        }
    }
}

/// An initial misalignment of a revolute joint (anchor points 1 mm apart) is kept, not amplified
/// or repaired, by a large rotation: the anchor points stay 1 mm apart.
#[test]
fn advance_keeps_an_initial_misalignment() {
    let mut rig = Rig::new(3);
    let ground = rig.body("ground", RigidBodyBuilder::fixed());
    let a = rig.dynamic("a");
    let jh = rig.joint(ground, a, JointAxesMask::LOCKED_REVOLUTE_AXES);
    let gap = Vector::new(0.0, 1e-3, 0.0);
    rig.joints
        .get_mut(jh, false)
        .expect("joint")
        .data
        .local_frame2
        .translation += gap;
    let tree = rig.tree().expect("a tree");
    let after = advanced(&tree, &rig.states, &DVector::from_element(1, 0.7));
    let (f1, f2) = joint_frames(&rig, &after, jh);
    let d = (f1.translation - f2.translation).length();
    assert!((d - 1e-3).abs() < 1e-12, "gap {d}");
}

/// Test 4: a jointless world (a fixed ground, a kinematic body, dynamic bodies with and without
/// locked axes, a joint between the two base bodies) has the tangent coordinates of
/// bushkit-modal's linearization: every dynamic body in handle order, its unlocked axes x..rz,
/// and the Jacobian is the matching selection of the identity.
#[test]
fn a_jointless_world_has_the_body_tangent_coordinates() {
    let mut rig = Rig::new(11);
    let ground = rig.body("ground", RigidBodyBuilder::fixed());
    let a = rig.dynamic("a");
    let kin = rig.body("kin", RigidBodyBuilder::kinematic_position_based());
    let b = rig.body(
        "b",
        RigidBodyBuilder::dynamic()
            .locked_axes(LockedAxes::TRANSLATION_LOCKED_Y | LockedAxes::ROTATION_LOCKED_X),
    );
    let c = rig.dynamic("c");
    rig.joint(ground, kin, JointAxesMask::LOCKED_REVOLUTE_AXES);
    let tree = rig.tree().expect("a tree");
    assert!(!tree.has_joints());
    assert!(tree.anchors().is_empty());
    assert_eq!(tree.bodies(), &[a, b, c]);
    // By hand: a has 6, b has x, z, ry, rz, c has 6.
    let expected: Vec<(RigidBodyHandle, usize)> = (0..6)
        .map(|ax| (a, ax))
        .chain([0, 2, 4, 5].map(|ax| (b, ax)))
        .chain((0..6).map(|ax| (c, ax)))
        .collect();
    let coords = tree.coordinates();
    assert_eq!(coords.len(), 16);
    let mut j_expected = DMatrix::zeros(18, 16);
    for (k, (body, axis)) in expected.iter().enumerate() {
        assert_eq!(coords[k].body, *body);
        assert_eq!(coords[k].joint, None);
        let kind = if *axis < 3 {
            CoordinateKind::RootTranslation(*axis)
        } else {
            CoordinateKind::RootRotation(axis - 3)
        };
        assert_eq!(coords[k].kind, kind);
        let bi = tree.bodies().iter().position(|x| x == body).expect("body");
        j_expected[(6 * bi + axis, k)] = 1.0;
    }
    assert_eq!(coords[7].label, "b.z");
    let j = tree.jacobian(&Rig::state_fn(&rig.states));
    assert_eq!(j, j_expected);
    // jacobian_into reshapes a wrongly sized matrix and overwrites stale entries.
    let mut out = DMatrix::from_element(3, 3, 7.0);
    tree.jacobian_into(&Rig::state_fn(&rig.states), &mut out);
    assert_eq!(out, j_expected);
    tree.jacobian_into(&Rig::state_fn(&rig.states), &mut out);
    assert_eq!(out, j_expected);
}

fn message(e: &TreeError) -> String {
    e.to_string()
}

/// Test 5: the structural errors name what is wrong.
#[test]
fn a_loop_of_three_revolute_joints_is_refused_with_a_bushing_hint() {
    let mut rig = Rig::new(5);
    let a = rig.dynamic("a");
    let b = rig.dynamic("b");
    let c = rig.dynamic("c");
    rig.joint(a, b, JointAxesMask::LOCKED_REVOLUTE_AXES);
    rig.joint(b, c, JointAxesMask::LOCKED_REVOLUTE_AXES);
    rig.joint(c, a, JointAxesMask::LOCKED_REVOLUTE_AXES);
    let err = rig.tree().expect_err("a loop");
    let TreeError::Loop { joints } = &err else {
        panic!("expected a loop, got {err:?}")
    };
    assert_eq!(
        joints,
        &["joint 0 (a–b)", "joint 1 (b–c)", "joint 2 (c–a)"].map(String::from)
    );
    let m = message(&err);
    assert!(m.contains("bushing") && m.contains("joint 2 (c–a)"), "{m}");
    // The core error wraps it with the same message.
    let core: bushkit_core::CoreError = err.clone().into();
    assert_eq!(core.to_string(), m);
}

#[test]
fn a_joint_from_a_body_to_itself_is_refused() {
    let mut rig = Rig::new(5);
    let a = rig.dynamic("a");
    rig.joint(a, a, JointAxesMask::LOCKED_REVOLUTE_AXES);
    let err = rig.tree().expect_err("a self joint");
    assert_eq!(
        err,
        TreeError::SelfJoint {
            joint: "joint 0 (a–a)".into()
        }
    );
}

#[test]
fn a_component_welded_to_ground_twice_is_refused() {
    let mut rig = Rig::new(5);
    let ground = rig.body("ground", RigidBodyBuilder::fixed());
    let a = rig.dynamic("a");
    let b = rig.dynamic("b");
    rig.joint(ground, a, JointAxesMask::LOCKED_FIXED_AXES);
    rig.joint(a, b, JointAxesMask::LOCKED_REVOLUTE_AXES);
    rig.joint(b, ground, JointAxesMask::LOCKED_FIXED_AXES);
    let err = rig.tree().expect_err("a loop through ground");
    assert_eq!(
        err,
        TreeError::TwoAnchors {
            bodies: vec!["a".into(), "b".into()],
            joints: vec!["joint 0 (ground–a)".into(), "joint 2 (b–ground)".into()],
        }
    );
    assert!(message(&err).contains("bushing"));
}

#[test]
fn a_joint_with_free_lin_x_and_ang_y_is_unsupported() {
    let mut rig = Rig::new(5);
    let ground = rig.body("ground", RigidBodyBuilder::fixed());
    let a = rig.dynamic("a");
    let locked = JointAxesMask::all() - JointAxesMask::LIN_X - JointAxesMask::ANG_Y;
    rig.joint(ground, a, locked);
    let err = rig.tree().expect_err("unsupported");
    assert_eq!(
        err,
        TreeError::UnsupportedAxes {
            joint: "joint 0 (ground–a)".into(),
            free: "LIN_X | ANG_Y".into(),
        }
    );
}

#[test]
fn locked_axes_on_a_jointed_body_are_refused() {
    let mut rig = Rig::new(5);
    let ground = rig.body("ground", RigidBodyBuilder::fixed());
    let a = rig.body(
        "a",
        RigidBodyBuilder::dynamic().locked_axes(LockedAxes::ROTATION_LOCKED_Z),
    );
    rig.joint(ground, a, JointAxesMask::LOCKED_REVOLUTE_AXES);
    let err = rig.tree().expect_err("locked axes");
    assert!(matches!(&err, TreeError::LockedAxesOnJointedBody { body, .. } if body == "a"));
}

/// `from_world` labels coordinates with the world's body names, and the coordinate order is
/// components by smallest handle, root coordinates first, joints depth first with children by
/// handle.
#[test]
fn from_world_orders_and_labels_the_coordinates() {
    use bushkit_core::{World, WorldOptions};
    let mut world = World::new(WorldOptions::default());
    let ground = world.ground();
    let ins = |w: &mut World, n: &str| w.insert_body(n, RigidBodyBuilder::dynamic()).expect("insert");
    let arm = ins(&mut world, "arm");
    let free = ins(&mut world, "free");
    let hand = ins(&mut world, "hand");
    let finger = ins(&mut world, "finger");
    let thumb = ins(&mut world, "thumb");
    let joint = |locked| GenericJoint::new(locked);
    let j = &mut world.physics.impulse_joints;
    j.insert(ground, arm, joint(JointAxesMask::LOCKED_REVOLUTE_AXES), true);
    j.insert(thumb, hand, joint(JointAxesMask::LOCKED_PRISMATIC_AXES), true);
    j.insert(hand, finger, joint(JointAxesMask::LOCKED_FIXED_AXES), true);
    j.insert(arm, hand, joint(JointAxesMask::LOCKED_SPHERICAL_AXES), true);
    let tree = JointTree::from_world(&world).expect("a tree");
    assert!(tree.has_joints());
    assert_eq!(tree.anchors(), &[ground]);
    let labels: Vec<&str> = tree.coordinates().iter().map(|c| c.label.as_str()).collect();
    assert_eq!(
        labels,
        [
            "ground->arm",
            "arm->hand.rx",
            "arm->hand.ry",
            "arm->hand.rz",
            "hand->thumb",
            "free.x",
            "free.y",
            "free.z",
            "free.rx",
            "free.ry",
            "free.rz",
        ]
    );
    assert_eq!(tree.coordinates()[4].body, thumb);
    assert_eq!(tree.coordinates()[1].body, hand);
    assert_eq!(tree.coordinates()[5].body, free);
    let _ = finger;
}

/// Checks the Jacobian, the anchor Jacobian and the derivative (random `w`) of `rig` against
/// central differences of `advance` and of rigid anchor motions, as the tests above do for the
/// small rig; `anchored` lists each anchor (in handle order) with the bodies it carries. Returns the
/// worst errors (Jacobian, relative derivative).
fn check_against_finite_differences(
    rig: &mut Rig,
    tree: &JointTree,
    anchored: &[(RigidBodyHandle, Vec<RigidBodyHandle>)],
) -> (f64, f64) {
    let n = tree.coordinates().len();
    let na = tree.anchors().len();
    assert_eq!(na, anchored.len());
    let nb = tree.bodies().len();
    let h = 1e-5;
    let f = Rig::state_fn(&rig.states);
    let j = tree.jacobian(&f);
    let ja = tree.anchor_jacobian(&f);
    let w = DVector::from_fn(6 * nb, |_, _| rig.rng.next() * 10.0);
    let hmat = tree.jacobian_derivative(&f, &w);
    let scale = hmat.amax();
    let (mut worst_j, mut worst_h) = (0.0f64, 0.0f64);
    for k in 0..n + 6 * na {
        let (plus, minus) = if k < n {
            (
                advanced(tree, &rig.states, &unit(n, k, h)),
                advanced(tree, &rig.states, &unit(n, k, -h)),
            )
        } else {
            let (anchor, moved) = &anchored[(k - n) / 6];
            assert_eq!(tree.anchors()[(k - n) / 6], *anchor);
            let mut d = [0.0; 6];
            d[(k - n) % 6] = h;
            let dx = Vector::new(d[0], d[1], d[2]);
            let dphi = Vector::new(d[3], d[4], d[5]);
            (
                move_rigidly(&rig.states, *anchor, moved, dx, dphi),
                move_rigidly(&rig.states, *anchor, moved, -dx, -dphi),
            )
        };
        let column = if k < n {
            j.column(k).into_owned()
        } else {
            ja.column(k - n).into_owned()
        };
        let ej = (fd_twists(tree, &plus, &minus, h) - column).amax();
        assert!(ej < 1e-7, "column {k}: |J − FD| = {ej:.3e}");
        worst_j = worst_j.max(ej);
        let fd = (generalized_force(tree, &plus, &w) - generalized_force(tree, &minus, &w)) / (2.0 * h);
        let eh = (&fd - hmat.row(k).transpose()).amax() / scale;
        assert!(eh < 1e-6, "row {k}: relative |H − FD| = {eh:.3e}");
        worst_h = worst_h.max(eh);
    }
    (worst_j, worst_h)
}

/// A random branching tree of 24 bodies: a subtree of 10 on the fixed ground, one of 8 on a
/// kinematic body, a free component of 6; joint kinds cycle through revolute, prismatic, ball and
/// fixed; joints are inserted in random orientation; parents are random earlier bodies (siblings
/// with deep subtrees). The coordinate count is derived by hand, and the Jacobians and the
/// derivative match finite differences as for the small rig.
#[test]
fn a_random_branching_tree_matches_finite_differences() {
    let mut rig = Rig::new(2024);
    let ground = rig.body("ground", RigidBodyBuilder::fixed());
    let kin = rig.body("kin", RigidBodyBuilder::kinematic_position_based());
    let b: Vec<RigidBodyHandle> = (0..24).map(|i| rig.dynamic(&format!("b{i}"))).collect();
    let masks = [
        JointAxesMask::LOCKED_REVOLUTE_AXES,
        JointAxesMask::LOCKED_PRISMATIC_AXES,
        JointAxesMask::LOCKED_SPHERICAL_AXES,
        JointAxesMask::LOCKED_FIXED_AXES,
    ];
    let dofs = [1, 1, 3, 0];
    let mut expected = 6; // the free root
    let mut children: HashMap<RigidBodyHandle, usize> = HashMap::new();
    for i in 0..24 {
        let (lo, base) = match i {
            0..10 => (0, Some(ground)),
            10..18 => (10, Some(kin)),
            _ => (18, None),
        };
        let parent = if i == lo {
            match base {
                Some(base) => base,
                None => continue,
            }
        } else {
            let u = 0.5 * (rig.rng.next() + 1.0);
            b[lo + ((u * (i - lo) as f64) as usize).min(i - lo - 1)]
        };
        *children.entry(parent).or_insert(0) += 1;
        let kind = i % 4;
        expected += dofs[kind];
        if rig.rng.next() > 0.0 {
            rig.joint(parent, b[i], masks[kind]);
        } else {
            rig.joint(b[i], parent, masks[kind]);
        }
    }
    assert!(
        children.values().filter(|c| **c >= 2).count() >= 3,
        "the tree branches"
    );
    let tree = rig.tree().expect("a tree");
    assert_eq!(tree.coordinates().len(), expected);
    assert_eq!(tree.anchors(), &[ground, kin]);
    let anchored = [(ground, b[..10].to_vec()), (kin, b[10..18].to_vec())];
    let (ej, eh) = check_against_finite_differences(&mut rig, &tree, &anchored);
    println!(
        "random tree ({expected} coordinates): jacobian worst {ej:.2e}, derivative worst relative {eh:.2e}"
    );
}
