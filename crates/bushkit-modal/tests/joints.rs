//! The linearization with joints (ADR 0005) against hand derivations written here:
//!
//! 1. a double compound pendulum on two revolute joints under gravity: equilibrium from a bent
//!    start, frequencies from det(K − ω²M) of the hand 2×2 system, damping ratios from the hand
//!    state-space eigenvalues and from φᵀCφ/(2ω);
//! 2. a four-bar linkage (three revolute joints) closed by a bushing, no gravity: M from the
//!    links' planar kinematics, K = GᵀK_bG with G the hand Jacobian of the bushing deflection;
//! 3. a revolute arm with a preloaded joint spring on a base body on a bushing, under gravity:
//!    equilibrium and the seven frequencies against Newton on a hand-written potential energy
//!    (finite-difference Hessian) and a hand kinetic energy;
//! 4. a free body on a bushing next to a jointed pendulum: the free body's frequencies equal
//!    those of the model without the pendulum, the pendulum's is √(m g l_c / I_o);
//! 5. base excitation of a pendulum hung from the ground: transmissibility (translation and
//!    rotation inputs) against the hand 1-DOF formula, through bushkit-sweep;
//! 6. a jointless model keeps the body-coordinate path (`reduction == None`);
//! 7. the joint-spring element itself (torque and force against −k(q − reference) − c·q̇), a
//!    prismatic joint spring under gravity, and the errors (spring on a ball joint, joint loop).

use std::f64::consts::PI;

use bushkit_core::rapier::glamx::DPose3;
use bushkit_core::rapier::glamx::glam::{DQuat, DVec3};
use bushkit_core::rapier::prelude::*;
use bushkit_core::{BodyState, ForceElement, World, WorldOptions};
use bushkit_modal::*;
use bushkit_model::{JOINT_SPRING_KIND, JointKind, JointSpring, Model, ModelBushing, ModelJoint, ModelPose};
use bushkit_sweep::{LinearResponse, OutputPoint};
use nalgebra::{Complex, DMatrix, DVector, UnitQuaternion, Vector3};

mod common;

use common::arm::{Arm, G, at, gen_eigen, link, log, revolute};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn diag3(d: [f64; 3]) -> [[f64; 3]; 3] {
    [[d[0], 0.0, 0.0], [0.0, d[1], 0.0], [0.0, 0.0, d[2]]]
}

fn rot_z(a: f64) -> DPose3 {
    DPose3::from_rotation(DQuat::from_rotation_z(a))
}

fn omega2(modes: &Modes) -> Vec<f64> {
    modes.modes.iter().map(|m| m.omega2).collect()
}

fn body_state(eq: &Equilibrium, built: &bushkit_model::Built, name: &str) -> BodyState {
    eq.states[&built.handles.body(name).expect("body")]
}

// ---------------------------------------------------------------------------------------------
// 1. Double pendulum under gravity
// ---------------------------------------------------------------------------------------------

struct Pendulum2 {
    m: [f64; 2],
    /// COM distance below each joint [m].
    lc: [f64; 2],
    /// Joint 1 to joint 2 [m].
    l1: f64,
    /// Inertia about the COM, about the joint axis z [kg·m²].
    i: [f64; 2],
    /// Joint dampers [N·m·s/rad].
    c: [f64; 2],
}

impl Pendulum2 {
    /// M, K, C in the relative joint angles (q1 of link 1 from the vertical, q2 of link 2
    /// relative to link 1), at the hanging equilibrium. COM1 = l1c(sin q1, −cos q1), COM2 =
    /// l1(sin q1, −cos q1) + l2c(sin(q1+q2), −cos(q1+q2)); T = ½Σ m|v|² + ½I1 q̇1² + ½I2(q̇1+q̇2)²
    /// and V = −g(m1 l1c cos q1 + m2(l1 cos q1 + l2c cos(q1+q2))), so at q = 0
    /// M = [[I1 + m1 l1c² + I2 + m2(l1+l2c)², I2 + m2 l2c(l1+l2c)], [·, I2 + m2 l2c²]],
    /// K = g[[m1 l1c + m2(l1 + l2c), m2 l2c], [m2 l2c, m2 l2c]], C = diag(c1, c2).
    fn hand(&self) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let [m1, m2] = self.m;
        let [a, b] = self.lc;
        let [i1, i2] = self.i;
        let l1 = self.l1;
        let m12 = i2 + m2 * b * (l1 + b);
        let mm = DMatrix::from_row_slice(
            2,
            2,
            &[
                i1 + m1 * a * a + i2 + m2 * (l1 + b).powi(2),
                m12,
                m12,
                i2 + m2 * b * b,
            ],
        );
        let kk = DMatrix::from_row_slice(
            2,
            2,
            &[G * (m1 * a + m2 * (l1 + b)), G * m2 * b, G * m2 * b, G * m2 * b],
        );
        let cc = DMatrix::from_row_slice(2, 2, &[self.c[0], 0.0, 0.0, self.c[1]]);
        (mm, kk, cc)
    }

    /// The model, started bent (q1 = 0.3, q2 = −0.5) so that Newton has to find the hanging pose.
    fn model(&self) -> Model {
        let mut model = Model::new("double pendulum");
        model.gravity = [0.0, -G, 0.0];
        let p1 = rot_z(0.3);
        let p2 = p1 * at(0.0, -self.l1, 0.0) * rot_z(-0.5);
        // Inertias about x and y do not enter planar motion; they are set unequal on purpose.
        model.bodies.push(link(
            "upper",
            p1,
            self.m[0],
            [0.0, -self.lc[0], 0.0],
            diag3([0.031, 0.004, self.i[0]]),
        ));
        model.bodies.push(link(
            "lower",
            p2,
            self.m[1],
            [0.0, -self.lc[1], 0.0],
            diag3([0.017, 0.002, self.i[1]]),
        ));
        let mut j1 = revolute("shoulder", "ground", "upper", DPose3::IDENTITY, [0.0, 0.0, 1.0]);
        let mut j2 = revolute("elbow", "upper", "lower", at(0.0, -self.l1, 0.0), [0.0, 0.0, 1.0]);
        j1.damping = self.c[0];
        j2.damping = self.c[1];
        model.joints.push(j1);
        model.joints.push(j2);
        model
    }
}

#[test]
fn double_pendulum_under_gravity_matches_the_hand_2x2() {
    let p = Pendulum2 {
        m: [1.3, 0.8],
        lc: [0.21, 0.17],
        l1: 0.45,
        i: [0.022, 0.009],
        c: [0.05, 0.03],
    };
    let built = p.model().build().expect("build");
    let eq = equilibrium(&built.world, &EquilibriumOptions::default()).expect("equilibrium");
    // Hanging straight down: both centres of mass on the vertical through the shoulder.
    for name in ["upper", "lower"] {
        let c = body_state(&eq, &built, name).world_com();
        assert!(c.x.abs() < 1e-9, "{name} COM x = {:e}", c.x);
    }
    let lower = body_state(&eq, &built, "lower").world_com();
    assert!(rel(-lower.y, p.l1 + p.lc[1]) < 1e-9, "lower COM y = {}", lower.y);

    let lin = linearize(&built.world, &eq).expect("linearize");
    let red = lin.reduction.as_ref().expect("a jointed model is reduced");
    assert_eq!(red.n(), 2);
    assert_eq!(lin.n(), 12, "two free bodies, six tangent coordinates each");
    assert!(red.asymmetry < 1e-9, "asymmetry {:e}", red.asymmetry);
    let modes = modes(&lin).expect("modes");
    assert_eq!(modes.modes.len(), 2);

    let (mm, kk, cc) = p.hand();
    // det(K − λM) = det(M)λ² − (K11 M22 + K22 M11 − 2 K12 M12)λ + det(K) = 0.
    let a = mm.determinant();
    let b = -(kk[(0, 0)] * mm[(1, 1)] + kk[(1, 1)] * mm[(0, 0)] - 2.0 * kk[(0, 1)] * mm[(0, 1)]);
    let c = kk.determinant();
    let disc = (b * b - 4.0 * a * c).sqrt();
    let lam = [(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)];
    for (mode, l) in modes.modes.iter().zip(lam) {
        assert!(rel(mode.omega2, l) < 1e-9, "ω² {} vs hand {}", mode.omega2, l);
        assert!(!mode.rigid);
    }

    // Mass normalisation survives the expansion: φᵀMφ = φ_rᵀM_rφ_r = 1, and J·φ_r = φ.
    let phi_r = modes.coordinate_shapes.as_ref().expect("joint-coordinate shapes");
    for i in 0..2 {
        let phi = modes.shapes.column(i);
        assert!((phi.dot(&(&lin.m * phi)) - 1.0).abs() < 1e-10);
        let pr = phi_r.column(i);
        assert!((pr.dot(&(&red.m * pr)) - 1.0).abs() < 1e-10);
        let shape = modes.modes[i].coordinate_shape.as_ref().expect("per-mode φ_r");
        assert_eq!(shape.len(), 2);
        // The shoulder coordinate moves the upper COM by ẑ × (c − 0): along +x by l1c·q1.
        let upper = lin.body_index("upper").expect("upper");
        let dx = phi[lin.bodies[upper].dofs[0].expect("x")];
        assert!((dx - p.lc[0] * shape[0]).abs() < 1e-10 * p.lc[0] * shape[0].abs().max(1.0));
    }

    // Modal damping ratio φᵀCφ/(2ω) with the hand M-normalised eigenvectors.
    let (hl, hv) = gen_eigen(&kk, &mm);
    for i in 0..2 {
        let v = hv.column(i);
        let zeta = v.dot(&(&cc * v)) / (2.0 * hl[i].sqrt());
        assert!(
            rel(modes.modes[i].damping_ratio, zeta) < 1e-8,
            "ζ {} vs {}",
            modes.modes[i].damping_ratio,
            zeta
        );
    }
    // State-space eigenvalues of the hand system: ζ = −Re λ/|λ|, f = |λ|/2π.
    let minv = mm.clone().try_inverse().expect("M invertible");
    let mut s = DMatrix::zeros(4, 4);
    s[(0, 2)] = 1.0;
    s[(1, 3)] = 1.0;
    s.view_mut((2, 0), (2, 2)).copy_from(&(-(&minv * &kk)));
    s.view_mut((2, 2), (2, 2)).copy_from(&(-(&minv * &cc)));
    let mut hand: Vec<Complex<f64>> = s
        .complex_eigenvalues()
        .iter()
        .copied()
        .filter(|l| l.im > 0.0)
        .collect();
    hand.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    let damped = damped_modes(&lin).expect("damped");
    assert_eq!(damped.len(), 2);
    for (d, l) in damped.iter().zip(&hand) {
        assert!(
            rel(d.damping_ratio, -l.re / l.norm()) < 1e-8,
            "ζ {} vs {}",
            d.damping_ratio,
            -l.re / l.norm()
        );
        assert!(rel(d.freq_hz, l.norm() / (2.0 * PI)) < 1e-9);
        assert!(rel(d.damped_freq_hz, l.im / (2.0 * PI)) < 1e-9);
    }
}

// ---------------------------------------------------------------------------------------------
// 2. Four-bar linkage closed by a bushing
// ---------------------------------------------------------------------------------------------

#[test]
fn four_bar_closed_by_a_bushing_matches_hand_kinematics() {
    // Plane xy, joint axes z. Ground pivot O_A, crank to A, coupler to B, rocker to its tip at
    // the ground pivot O_B, where a bushing ties it to the ground.
    let o_a = [0.0, 0.0];
    let a = [0.11, 0.17];
    let b = [0.52, 0.26];
    let o_b = [0.45, -0.02];
    let links = [
        // (name, proximal joint, mass, COM world, I_zz, body frame angle)
        ("crank", o_a, 0.7, [0.06, 0.07], 0.0031, 0.4),
        ("coupler", a, 1.1, [0.30, 0.23], 0.0170, -0.3),
        ("rocker", b, 0.9, [0.50, 0.10], 0.0090, 1.1),
    ];
    let (k_t, k_r) = (5.0e4, 200.0);
    let mut model = Model::new("four-bar");
    let mut poses = Vec::new();
    for (name, p, m, c, izz, ang) in links {
        let pose = at(p[0], p[1], 0.0) * rot_z(ang);
        let com = pose.inverse() * DVec3::new(c[0], c[1], 0.0);
        model
            .bodies
            .push(link(name, pose, m, com.to_array(), diag3([0.002, 0.003, izz])));
        poses.push(pose);
    }
    for (i, (parent, child)) in [("ground", "crank"), ("crank", "coupler"), ("coupler", "rocker")]
        .into_iter()
        .enumerate()
    {
        let parent_pose = if i == 0 { DPose3::IDENTITY } else { poses[i - 1] };
        model.joints.push(revolute(
            &format!("j{i}"),
            parent,
            child,
            parent_pose.inverse() * poses[i],
            [0.0, 0.0, 1.0],
        ));
    }
    let mut tie = ModelBushing::diagonal(
        "tie",
        "ground",
        "rocker",
        [k_t, k_t, k_t, k_r, k_r, k_r],
        [0.0; 6],
    );
    tie.body_a_from_frame_a = ModelPose::from_pose(&at(o_b[0], o_b[1], 0.0));
    tie.body_c_from_frame_c = ModelPose::from_pose(&(poses[2].inverse() * at(o_b[0], o_b[1], 0.0)));
    model.bushings.push(tie);
    let built = model.build().expect("build");
    let eq = Equilibrium::current(&built.world, false);
    let lin = linearize(&built.world, &eq).expect("linearize");
    let red = lin.reduction.as_ref().expect("reduced");
    assert_eq!(red.n(), 3);
    let modes = modes(&lin).expect("modes");

    // Hand: joint k at p_k turns everything after it about z; a point r moves by ẑ × (r − p_k).
    let pivots = [o_a, a, b];
    let zx = |r: [f64; 2], p: [f64; 2]| [-(r[1] - p[1]), r[0] - p[0]];
    let mut mm = DMatrix::zeros(3, 3);
    for (i, (_, _, m, c, izz, _)) in links.iter().enumerate() {
        let mut jv = DMatrix::zeros(2, 3);
        let mut jw = DMatrix::zeros(1, 3);
        for k in 0..=i {
            let v = zx(*c, pivots[k]);
            jv[(0, k)] = v[0];
            jv[(1, k)] = v[1];
            jw[(0, k)] = 1.0;
        }
        mm += jv.transpose() * &jv * *m + jw.transpose() * &jw * *izz;
    }
    // Bushing deflection: tip translation (x, y) and the rocker's rotation about z.
    let mut g = DMatrix::zeros(3, 3);
    for k in 0..3 {
        let v = zx(o_b, pivots[k]);
        g[(0, k)] = v[0];
        g[(1, k)] = v[1];
        g[(2, k)] = 1.0;
    }
    let kb = DMatrix::from_diagonal(&DVector::from_vec(vec![k_t, k_t, k_r]));
    let kk = g.transpose() * kb * &g;
    let (hl, hv) = gen_eigen(&kk, &mm);
    for (i, l) in hl.iter().enumerate() {
        assert!(
            rel(modes.modes[i].omega2, *l) < 1e-9,
            "mode {i}: ω² {} vs hand {}",
            modes.modes[i].omega2,
            l
        );
    }
    assert!(
        rel(red.m.norm(), mm.norm()) < 1e-12,
        "M_r {} vs hand {}",
        red.m,
        mm
    );
    // Shapes in joint coordinates are the hand eigenvectors up to sign.
    let phi_r = modes.coordinate_shapes.as_ref().expect("φ_r");
    for i in 0..3 {
        let (x, y) = (phi_r.column(i), hv.column(i));
        let s = x.dot(&(&mm * y)).signum();
        assert!((x - y * s).amax() < 1e-7 * y.amax(), "mode {i}: {x} vs {y}");
    }
}

// ---------------------------------------------------------------------------------------------
// 3. A revolute arm with a joint spring on a base body on a bushing, under gravity
// ---------------------------------------------------------------------------------------------
// The hand computation is tests/common/arm.rs (shared with tests/sdf_arm.rs).

#[test]
fn arm_with_joint_spring_on_a_compliant_base_matches_a_hand_potential() {
    let arm = Arm::test3();
    let built = arm.model().build().expect("build");
    assert_eq!(built.world.custom.len(), 1, "the joint spring is one element");
    let eq = equilibrium(&built.world, &EquilibriumOptions::default()).expect("equilibrium");
    let hand = arm.equilibrium();

    let base = body_state(&eq, &built, "base").world_from_body;
    let link_rot = body_state(&eq, &built, "arm").world_from_body.rotation;
    let p = Vector3::new(base.translation.x, base.translation.y, base.translation.z);
    let quat = |q: DQuat| UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z));
    let r_base = quat(base.rotation);
    let q = log(&(r_base.inverse() * quat(link_rot))).dot(&arm.axis);
    let d_hand = hand.p - arm.base0;
    assert!(
        (p - hand.p).amax() < 1e-9 * d_hand.amax(),
        "base {p} vs hand {}",
        hand.p
    );
    let (th, th_hand) = (log(&r_base), log(&hand.r));
    assert!(
        (th - th_hand).amax() < 1e-8 * th_hand.amax(),
        "base rotation {th} vs hand {th_hand}"
    );
    assert!((q - hand.q).abs() < 1e-9, "joint angle {q} vs hand {}", hand.q);
    // The weight really loads both the mount and the joint spring.
    assert!(d_hand.z < -1e-4 && (hand.q - arm.reference).abs() > 0.05);

    let lin = linearize(&built.world, &eq).expect("linearize");
    let red = lin.reduction.as_ref().expect("reduced");
    assert_eq!(red.n(), 7, "six root coordinates of the base and the hinge");
    let modes = modes(&lin).expect("modes");
    let (hl, _) = gen_eigen(&arm.hessian(&hand, 1e-4), &arm.mass(&hand));
    for (i, l) in hl.iter().enumerate() {
        // The hand Hessian is a finite difference (h = 1e-4): measured agreement 2e-10.
        assert!(
            rel(modes.modes[i].omega2, *l) < 1e-8,
            "mode {i}: ω² {} vs hand {}",
            modes.modes[i].omega2,
            l
        );
    }
    // K_r is −∂Q/∂θ: central differences of the generalized force along each joint coordinate,
    // moved by exact forward kinematics (`perturbed_coordinates`), give its columns (measured
    // 6e-10 of each column at h = 1e-6).
    let h = 1e-6;
    for k in 0..red.n() {
        let mut d = DVector::zeros(red.n());
        d[k] = h;
        let plus = generalized_residual(&built.world, &lin.perturbed_coordinates(&eq, &d)).expect("Q+");
        let minus = generalized_residual(&built.world, &lin.perturbed_coordinates(&eq, &(-&d))).expect("Q-");
        let column = -(plus - minus) / (2.0 * h);
        let err = (&column - red.k.column(k)).amax();
        assert!(
            err < 1e-8 * red.k.column(k).amax(),
            "column {k}: {column} vs {}",
            red.k.column(k)
        );
    }
}

// ---------------------------------------------------------------------------------------------
// 4. Free bodies and joints mixed
// ---------------------------------------------------------------------------------------------

/// A body on a bushing with offset frames; optionally a compound pendulum elsewhere.
fn mixed(with_pendulum: bool) -> Model {
    let mut model = Model::new("mixed");
    model.gravity = [0.0, -G, 0.0];
    let pose = at(1.0, 0.5, 0.2) * rot_z(0.3);
    model.bodies.push(link(
        "free",
        pose,
        3.0,
        [0.02, 0.01, -0.03],
        diag3([0.04, 0.05, 0.06]),
    ));
    let mut mount = ModelBushing::diagonal(
        "mount",
        "ground",
        "free",
        [3e4, 5e4, 4e4, 300.0, 500.0, 400.0],
        [0.0; 6],
    );
    mount.body_a_from_frame_a = ModelPose::from_pose(&at(1.1, 0.4, 0.2));
    mount.body_c_from_frame_c = ModelPose::from_pose(&(pose.inverse() * at(1.1, 0.4, 0.2)));
    model.bushings.push(mount);
    if with_pendulum {
        model.bodies.push(link(
            "bob",
            at(-1.0, 1.0, 0.0),
            0.6,
            [0.0, -0.25, 0.0],
            diag3([0.01, 0.002, 0.008]),
        ));
        model.joints.push(revolute(
            "pivot",
            "ground",
            "bob",
            at(-1.0, 1.0, 0.0),
            [0.0, 0.0, 1.0],
        ));
    }
    model
}

#[test]
fn free_body_frequencies_are_unchanged_by_a_pendulum_elsewhere() {
    let solve = |m: &Model| {
        let built = m.build().expect("build");
        let eq = equilibrium(&built.world, &EquilibriumOptions::default()).expect("equilibrium");
        let lin = linearize(&built.world, &eq).expect("linearize");
        let modes = modes(&lin).expect("modes");
        (lin, modes)
    };
    let (lin0, modes0) = solve(&mixed(false));
    assert!(lin0.reduction.is_none() && modes0.coordinate_shapes.is_none());
    assert!(modes0.modes.iter().all(|m| m.coordinate_shape.is_none()));
    let (lin, modes) = solve(&mixed(true));
    let red = lin.reduction.as_ref().expect("reduced");
    assert_eq!(red.n(), 7);
    // Hand: compound pendulum ω² = m g l_c / (I_c + m l_c²).
    let (m, lc, ic) = (0.6, 0.25, 0.008);
    let pendulum = m * G * lc / (ic + m * lc * lc);
    let mut free = omega2(&modes);
    let k = free
        .iter()
        .position(|&l| rel(l, pendulum) < 1e-9)
        .unwrap_or_else(|| panic!("no pendulum mode at ω² = {pendulum} in {free:?}"));
    free.remove(k);
    for (a, b) in free.iter().zip(omega2(&modes0)) {
        assert!(rel(*a, b) < 1e-9, "free-body ω² {a} vs jointless {b}");
    }
    // The pendulum mode does not move the free body, the others do not move the bob.
    let fi = lin.body_index("free").expect("free");
    let bi = lin.body_index("bob").expect("bob");
    for (c, mode) in modes.modes.iter().enumerate() {
        let part = |b: usize| {
            lin.bodies[b]
                .dofs
                .iter()
                .flatten()
                .map(|&d| modes.shapes[(d, c)].abs())
                .fold(0.0, f64::max)
        };
        let (on_free, on_bob) = (part(fi), part(bi));
        if c == k {
            assert!(
                on_free < 1e-9 * on_bob,
                "pendulum mode {} moves the free body",
                mode.index
            );
        } else {
            assert!(
                on_bob < 1e-9 * on_free,
                "free-body mode {} moves the bob",
                mode.index
            );
        }
    }
    // The jointless part reduces exactly: its block of M_r and K_r is the jointless model's.
    let f0: Vec<usize> = lin0.bodies[lin0.body_index("free").expect("free")]
        .dofs
        .iter()
        .flatten()
        .copied()
        .collect();
    let f: Vec<usize> = lin.bodies[fi].dofs.iter().flatten().copied().collect();
    let cols: Vec<usize> = (0..red.n())
        .filter(|&c| f.iter().any(|&d| red.basis[(d, c)] != 0.0))
        .collect();
    assert_eq!(cols.len(), 6);
    for (i, (&ci, &di)) in cols.iter().zip(&f0).enumerate() {
        for (&cj, &dj) in cols.iter().zip(&f0) {
            assert!((red.m[(ci, cj)] - lin0.m[(di, dj)]).abs() <= 1e-12 * lin0.m[(di, di)].abs().max(1e-3));
            assert!(
                (red.k[(ci, cj)] - lin0.k[(di, dj)]).abs() <= 1e-9 * lin0.k.amax(),
                "K block ({i}): {} vs {}",
                red.k[(ci, cj)],
                lin0.k[(di, dj)]
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 5. Base excitation of a pendulum hung from the ground
// ---------------------------------------------------------------------------------------------

#[test]
fn pendulum_transmissibility_from_a_moving_base_matches_the_hand_formula() {
    // Pivot p0 (not at the ground's centre of mass, the origin), link hanging along −y, axis z.
    let (m, lc, ic, c) = (0.9, 0.3, 0.012, 0.04);
    let p0 = [0.2, 1.0];
    let mut model = Model::new("hung pendulum");
    model.gravity = [0.0, -G, 0.0];
    model.bodies.push(link(
        "bob",
        at(p0[0], p0[1], 0.0),
        m,
        [0.0, -lc, 0.0],
        diag3([0.02, 0.003, ic]),
    ));
    let mut j = revolute("pivot", "ground", "bob", at(p0[0], p0[1], 0.0), [0.0, 0.0, 1.0]);
    j.damping = c;
    model.joints.push(j);
    let built = model.build().expect("build");
    let eq = equilibrium(&built.world, &EquilibriumOptions::default()).expect("equilibrium");
    let lin = linearize(&built.world, &eq).expect("linearize");
    let red = lin.reduction.as_ref().expect("reduced");
    assert_eq!(red.n(), 1);
    let resp = LinearResponse::new(&lin);
    let ground = resp.base_body("ground").expect("ground");
    let bob = resp.free_body("bob").expect("bob");
    let com = OutputPoint {
        body: bob,
        offset: [0.0; 3],
    };
    // Hand, absolute angle φ = u_rz + θ, pivot x_p: I_o φ̈ + m l_c ẍ_p + m g l_c φ + c θ̇ = 0
    // (I_o = I_c + m l_c²). For a base motion e^{iωt}, D = m g l_c − ω² I_o + iωc and
    //   x input:  ẍ_p = −ω²,                 θ = m l_c ω² / D,                  x_com = 1 + l_c θ;
    //   rz input: x_p = −p0_y (rotation about the origin), φ = 1 + θ,
    //             θ = (I_o ω² − m l_c ω² p0_y − m g l_c) / D,  x_com = −p0_y + l_c (1 + θ).
    let io = ic + m * lc * lc;
    let freqs = [0.2, 0.6, 0.81, 1.3, 3.0];
    let tx = resp
        .transmissibility(ground, Axis::X, &com, Axis::X, &freqs)
        .expect("x to x");
    let trz = resp
        .transmissibility_channels(ground, Axis::Rz, &com, &[Axis::Rz, Axis::X], &freqs)
        .expect("rz to rz, x");
    let am = resp
        .apparent_mass(ground, Axis::X, &freqs)
        .expect("apparent mass");
    for (i, f) in freqs.iter().enumerate() {
        let w = 2.0 * PI * f;
        let d = Complex::new(m * G * lc - w * w * io, w * c);
        let theta_x = Complex::new(m * lc * w * w, 0.0) / d;
        let x_x = Complex::new(1.0, 0.0) + theta_x * lc;
        assert!(
            (tx[i] - x_x).norm() < 1e-9 * x_x.norm(),
            "{f} Hz x→x {} vs {}",
            tx[i],
            x_x
        );
        // Apparent mass: the force the base exerts over its acceleration is m·T of the COM.
        assert!((am[i] - x_x * m).norm() < 1e-9 * (x_x * m).norm());
        let theta_r = Complex::new(io * w * w - m * lc * w * w * p0[1] - m * G * lc, 0.0) / d;
        let phi = Complex::new(1.0, 0.0) + theta_r;
        assert!(
            (trz[0][i] - phi).norm() < 1e-9 * phi.norm(),
            "{f} Hz rz→rz {} vs {}",
            trz[0][i],
            phi
        );
        let x_r = Complex::new(-p0[1], 0.0) + phi * lc;
        assert!(
            (trz[1][i] - x_r).norm() < 1e-9 * x_r.norm(),
            "{f} Hz rz→x {} vs {}",
            trz[1][i],
            x_r
        );
    }
}

// ---------------------------------------------------------------------------------------------
// 6. Jointless worlds keep the body-coordinate path
// ---------------------------------------------------------------------------------------------

#[test]
fn a_jointless_world_is_not_reduced_and_its_modes_are_the_body_coordinate_ones() {
    let built = mixed(false).build().expect("build");
    let eq = Equilibrium::current(&built.world, false);
    let lin = linearize(&built.world, &eq).expect("linearize");
    assert!(lin.reduction.is_none());
    assert_eq!(lin.n_coordinates(), lin.n());
    let modes = modes(&lin).expect("modes");
    // Body-coordinate eigenproblem solved independently here: same ω² to round-off.
    let (hl, _) = gen_eigen(&lin.k, &lin.m);
    for (mode, l) in modes.modes.iter().zip(hl) {
        assert!(rel(mode.omega2, l) < 1e-12);
    }
    assert_eq!(
        generalized_residual(&built.world, &eq).expect("residual"),
        residual(&built.world, &eq).expect("residual")
    );
}

// ---------------------------------------------------------------------------------------------
// 7. The joint-spring element, a prismatic joint spring, errors
// ---------------------------------------------------------------------------------------------

#[test]
fn joint_spring_element_is_minus_k_times_the_angle_from_reference() {
    // A revolute joint about a skewed axis with spring (k, reference) and damper c; the child
    // turned by q about the axis and spinning at q̇ about it.
    let (k, reference, c) = (40.0, 0.3, 0.7);
    let axis = DVec3::new(0.3, -0.4, 0.866).normalize();
    let parent_pose = at(0.2, 0.1, -0.3) * rot_z(0.2);
    let pj = at(0.05, 0.0, 0.1);
    let mut model = Model::new("spring");
    model
        .bodies
        .push(link("p", parent_pose, 1.0, [0.0; 3], diag3([0.01; 3])));
    model.bodies.push(link(
        "c",
        parent_pose * pj,
        1.0,
        [0.1, 0.0, 0.0],
        diag3([0.01; 3]),
    ));
    model.bodies[0].fixed = true;
    let mut j = revolute("hinge", "p", "c", pj, axis.to_array());
    j.spring = Some(JointSpring {
        stiffness: k,
        reference,
    });
    j.damping = c;
    model.joints.push(j);
    let built = model.build().expect("build");
    let (_, e) = built.world.custom.iter().next().expect("one element");
    assert_eq!(e.kind(), JOINT_SPRING_KIND);
    assert_eq!(e.name(), "hinge");
    assert_eq!(built.handles.joint_springs.len(), 1);
    // Not read back as a bushing.
    let back = Model::from_world(&built.world, &built.handles).expect("from world");
    assert!(back.bushings.is_empty());
    // The explicit stability estimate counts it (the only element).
    let s = built.world.stability();
    assert_eq!(s.element, "hinge");
    assert!(s.critical_dt.is_finite());

    let sp = built
        .world
        .state(Some(built.handles.body("p").expect("p")))
        .expect("p state");
    let c0 = built
        .world
        .state(Some(built.handles.body("c").expect("c")))
        .expect("c state");
    let a_world = (parent_pose.rotation * axis).normalize();
    let pivot = parent_pose * pj.translation;
    for (q, qdot) in [(0.7, 0.0), (-2.5, 0.0), (0.3, 1.7), (1.1, -0.4)] {
        let turn = DPose3::from_translation(pivot)
            * DPose3::from_rotation(DQuat::from_axis_angle(a_world, q))
            * DPose3::from_translation(-pivot);
        let mut sc = c0;
        sc.world_from_body = turn * c0.world_from_body;
        sc.angvel = a_world * qdot;
        sc.linvel = sc.angvel.cross(sc.world_com() - pivot);
        let w = e.wrench(&sp, &sc);
        // Torque about the pivot on the child: −k(q − reference) − c q̇ along the axis, nothing
        // else; the force is zero (K and C act on the angle only).
        let expected = -k * (q - reference) - c * qdot;
        let torque_about_pivot = w.on_b.torque + (sc.world_com() - pivot).cross(w.on_b.force);
        assert!(w.on_b.force.length() < 1e-12, "force {:?}", w.on_b.force);
        assert!(
            (torque_about_pivot - a_world * expected).length() < 1e-12 * expected.abs().max(1.0),
            "q = {q}: {torque_about_pivot:?} vs {expected}"
        );
        assert!((w.on_a.torque + w.on_b.torque).length() < 1e-12);
    }
}

#[test]
fn prismatic_joint_spring_under_gravity_sags_by_weight_over_stiffness() {
    // A slider along y with a spring (k, reference) and damper c: equilibrium at
    // q = reference − m g / k, ω² = k/m, ζ = c / (2√(k m)).
    let (m, k, reference, c) = (2.5, 400.0, 0.05, 3.0);
    let mut model = Model::new("slider");
    model.gravity = [0.0, -G, 0.0];
    let start = at(0.3, 1.0, 0.0);
    model.bodies.push(link(
        "slider",
        start,
        m,
        [0.01, 0.02, 0.0],
        diag3([0.01, 0.02, 0.03]),
    ));
    model.joints.push(ModelJoint {
        name: "rail".into(),
        kind: JointKind::Prismatic {
            axis: [0.0, 1.0, 0.0],
            limits: None,
        },
        parent: "ground".into(),
        child: "slider".into(),
        parent_from_joint: ModelPose::from_pose(&start),
        child_from_joint: ModelPose::IDENTITY,
        damping: c,
        spring: Some(JointSpring {
            stiffness: k,
            reference,
        }),
        source: "joints.rs:rail".into(),
    });
    let built = model.build().expect("build");
    let eq = equilibrium(&built.world, &EquilibriumOptions::default()).expect("equilibrium");
    let y = body_state(&eq, &built, "slider").world_from_body.translation.y;
    let q = reference - m * G / k;
    assert!((y - (1.0 + q)).abs() < 1e-12, "slider at {y}, hand {}", 1.0 + q);
    let lin = linearize(&built.world, &eq).expect("linearize");
    let modes = modes(&lin).expect("modes");
    assert_eq!(modes.modes.len(), 1);
    assert!(rel(modes.modes[0].omega2, k / m) < 1e-12);
    let zeta = c / (2.0 * (k * m).sqrt());
    assert!(rel(modes.modes[0].damping_ratio, zeta) < 1e-12);
    let damped = damped_modes(&lin).expect("damped");
    assert!(rel(damped[0].damping_ratio, zeta) < 1e-10);
}

#[test]
fn springs_on_ball_joints_and_joint_loops_are_errors_naming_the_joints() {
    let mut model = Model::new("ball");
    model
        .bodies
        .push(link("b", DPose3::IDENTITY, 1.0, [0.0; 3], diag3([0.01; 3])));
    model.joints.push(ModelJoint {
        name: "socket".into(),
        kind: JointKind::Spherical,
        parent: "ground".into(),
        child: "b".into(),
        parent_from_joint: ModelPose::IDENTITY,
        child_from_joint: ModelPose::IDENTITY,
        damping: 0.0,
        spring: Some(JointSpring {
            stiffness: 3.0,
            reference: 0.0,
        }),
        source: "file.ron:3:5".into(),
    });
    let err = model
        .build()
        .err()
        .expect("a spring on a ball joint is refused")
        .to_string();
    assert!(
        err.contains("socket") && err.contains("file.ron:3:5") && err.contains("ball"),
        "{err}"
    );

    // Three bodies in a ring of revolute joints (built in rapier directly: model validation
    // refuses loops before the linearization would see them).
    let mut w = World::new(WorldOptions::default());
    let hs: Vec<RigidBodyHandle> = (0..3)
        .map(|i| {
            w.insert_body(
                &format!("ring{i}"),
                RigidBodyBuilder::dynamic()
                    .translation(Vector::new(i as f64, 0.0, 0.0))
                    .additional_mass_properties(MassProperties::new(Vector::ZERO, 1.0, Vector::splat(0.01))),
            )
            .expect("body")
        })
        .collect();
    for i in 0..3 {
        let j = RevoluteJointBuilder::new(Vector::X).build();
        w.physics.impulse_joints.insert(hs[i], hs[(i + 1) % 3], j, true);
    }
    let eq = Equilibrium::current(&w, false);
    let err = linearize(&w, &eq).expect_err("a loop of joints");
    assert!(matches!(err, ModalError::Tree(_)), "{err:?}");
    assert!(err.to_string().contains("bushing"), "{err}");
}

/// Two coaxial discs on a revolute joint, floating free: centres of mass on the axis (z through
/// the origin), a joint spring with a reference away from the start.
fn floating_pair(gravity: bool) -> Model {
    let mut model = Model::new("floating pair");
    if gravity {
        model.gravity = [0.0, -G, 0.0];
    }
    model.bodies.push(link(
        "hub",
        at(0.0, 0.0, 0.0),
        2.0,
        [0.0, 0.0, -0.05],
        diag3([0.02, 0.03, 0.011]),
    ));
    model.bodies.push(link(
        "rim",
        at(0.0, 0.0, 0.1),
        1.2,
        [0.0, 0.0, 0.04],
        diag3([0.015, 0.01, 0.007]),
    ));
    let mut j = revolute("axle", "hub", "rim", at(0.0, 0.0, 0.1), [0.0, 0.0, 1.0]);
    j.spring = Some(JointSpring {
        stiffness: 25.0,
        reference: 0.6,
    });
    model.joints.push(j);
    model
}

#[test]
fn a_floating_jointed_pair_relaxes_its_spring_and_has_six_rigid_modes() {
    // The tangent stiffness is singular (six rigid-body modes) but the spring's load is internal:
    // Newton's pseudo-inverse step relaxes it to the reference, q = 0.6 rad, with no rigid motion
    // of the pair's axis. Hand: the relative rotation of two discs about their common axis,
    // ω² = k (1/I_hub + 1/I_rim) (axial inertias; centres of mass on the axis).
    let built = floating_pair(false).build().expect("build");
    let opts = EquilibriumOptions {
        gravity: false,
        ..EquilibriumOptions::default()
    };
    let eq = equilibrium(&built.world, &opts).expect("equilibrium");
    let quat = |q: DQuat| UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z));
    let hub = quat(body_state(&eq, &built, "hub").world_from_body.rotation);
    let rim = quat(body_state(&eq, &built, "rim").world_from_body.rotation);
    let q = log(&(hub.inverse() * rim));
    assert!(
        (q - Vector3::new(0.0, 0.0, 0.6)).amax() < 1e-9,
        "relative rotation {q}"
    );
    // Angular momentum is not a static quantity, but the axis stays the z axis: no tilt.
    assert!(log(&hub).xy().amax() < 1e-9 && log(&rim).xy().amax() < 1e-9);
    let lin = linearize(&built.world, &eq).expect("linearize");
    assert_eq!(lin.n_coordinates(), 7);
    let modes = modes(&lin).expect("modes");
    assert_eq!(modes.modes.iter().filter(|m| m.rigid).count(), 6);
    let hand = 25.0 * (1.0 / 0.011 + 1.0 / 0.007);
    assert!(
        rel(modes.modes[6].omega2, hand) < 1e-9,
        "ω² {} vs hand {hand}",
        modes.modes[6].omega2
    );

    // Under gravity nothing holds the pair: the error names a root translation.
    let built = floating_pair(true).build().expect("build");
    let err = equilibrium(&built.world, &EquilibriumOptions::default()).expect_err("free fall");
    let ModalError::Unconstrained { what } = &err else {
        panic!("{err:?}")
    };
    assert!(what.contains("hub.y"), "{what}");
}

#[test]
fn a_joint_spring_swings_in_the_time_domain_at_the_linear_frequency() {
    // One link on a revolute joint to ground with a joint spring, no gravity, released 0.05 rad
    // from the spring's reference: rapier's joint and bushkit's joint-spring element together
    // swing at the linear model's ω = √(k / I_o) (hand: I_o = I_c + m l_c²).
    let (m, lc, ic, k) = (0.8, 0.2, 0.004, 3.0);
    let mut model = Model::new("sprung link");
    model.bodies.push(link(
        "arm",
        DPose3::IDENTITY,
        m,
        [lc, 0.0, 0.0],
        diag3([0.001, 0.003, ic]),
    ));
    let mut j = revolute("hinge", "ground", "arm", DPose3::IDENTITY, [0.0, 0.0, 1.0]);
    j.spring = Some(JointSpring {
        stiffness: k,
        reference: -0.05,
    });
    model.joints.push(j);
    let mut built = model.build().expect("build");
    let io = ic + m * lc * lc;
    let omega = (k / io).sqrt();

    // The linear model at the spring's reference (the equilibrium).
    let eq = equilibrium(
        &built.world,
        &EquilibriumOptions {
            gravity: false,
            ..EquilibriumOptions::default()
        },
    )
    .expect("equilibrium");
    let lin = linearize(&built.world, &eq).expect("linearize");
    let modes = modes(&lin).expect("modes");
    assert!(rel(modes.modes[0].omega2, omega * omega) < 1e-12);

    let h = built.handles.body("arm").expect("arm");
    let dt = 1e-4;
    built.world.set_dt(dt);
    let mut crossings = Vec::new();
    let mut prev = 0.0;
    for step in 1..=(3.5 * 2.0 * PI / omega / dt) as usize {
        built.world.step().expect("step");
        let w = built.world.body(h).expect("arm").angvel().z;
        if step > 1 && prev < 0.0 && w >= 0.0 {
            // Linear interpolation of the upward zero crossing of the angular velocity.
            crossings.push(dt * (step as f64 - 1.0 + prev / (prev - w)));
        }
        prev = w;
    }
    assert!(crossings.len() >= 3, "{crossings:?}");
    let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    // Measured 3.5e-8 (symplectic Euler, (ω·dt)²/24 ≈ 3e-8).
    assert!(
        rel(period, 2.0 * PI / omega) < 1e-6,
        "period {period} vs {}",
        2.0 * PI / omega
    );
}
