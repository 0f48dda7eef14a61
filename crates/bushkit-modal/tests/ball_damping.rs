//! A ball joint's damping (Drake's `BallRpyJoint` damping, `τ = −c·ω_rel`) as the joint's force
//! element, against hand values written here:
//!
//! 1. the element's wrench: with the joint at its zero rotation, the couple on the child is
//!    `−c·(ω_c − ω_p)` for any two angular velocities, no force; at a finite rotation θ, the
//!    bushing law `−c·J_l⁻ᵀ(θ)·J_l⁻¹(θ)·w` with the closed-form left Jacobian of SO(3), which is
//!    exactly `−c·w` for w along θ;
//! 2. a ball pendulum hung from the ground under gravity: its two swinging modes have
//!    ω² = m g l / I_o and ζ = c / (2√(m g l I_o)) about each horizontal principal axis
//!    (I_o = I_c + m l²), the spin about the vertical is a rigid mode;
//! 3. a spring on a ball joint is still an error naming the joint.

use bushkit_core::ForceElement;
use bushkit_core::rapier::glamx::DPose3;
use bushkit_core::rapier::glamx::glam::{DQuat, DVec3};
use bushkit_modal::*;
use bushkit_model::{JOINT_SPRING_KIND, JointKind, JointSpring, Model, ModelBody, ModelJoint, ModelPose};
use nalgebra::{Matrix3, Vector3};

const G: f64 = 9.81;

fn at(x: f64, y: f64, z: f64) -> DPose3 {
    DPose3::from_translation(DVec3::new(x, y, z))
}

fn link(name: &str, pose: DPose3, mass: f64, com: [f64; 3], inertia: [[f64; 3]; 3]) -> ModelBody {
    let mut b = ModelBody::new(name, mass, inertia);
    b.assembly_from_body = ModelPose::from_pose(&pose);
    b.com = com;
    b
}

fn ball(
    name: &str,
    parent: &str,
    child: &str,
    parent_from_joint: DPose3,
    child_from_joint: DPose3,
) -> ModelJoint {
    ModelJoint {
        name: name.into(),
        kind: JointKind::Spherical,
        parent: parent.into(),
        child: child.into(),
        parent_from_joint: ModelPose::from_pose(&parent_from_joint),
        child_from_joint: ModelPose::from_pose(&child_from_joint),
        damping: 0.0,
        spring: None,
        source: format!("ball_damping.rs:{name}"),
    }
}

fn v(a: DVec3) -> Vector3<f64> {
    Vector3::new(a.x, a.y, a.z)
}

fn skew(t: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -t.z, t.y, t.z, 0.0, -t.x, -t.y, t.x, 0.0)
}

/// The closed-form inverse left Jacobian of SO(3): I − ½[θ]× + β[θ]×²,
/// β = 1/θ² − (1 + cos θ)/(2θ sin θ) (θ here well away from 0 and π).
fn jl_inv(t: &Vector3<f64>) -> Matrix3<f64> {
    let th = t.norm();
    let beta = 1.0 / (th * th) - (1.0 + th.cos()) / (2.0 * th * th.sin());
    let s = skew(t);
    Matrix3::identity() - s * 0.5 + s * s * beta
}

#[test]
fn ball_damper_couple_is_minus_c_times_the_relative_angular_velocity() {
    let c = 0.8;
    // Parent p turned and moved; the joint frame turned on both bodies (differently, so the
    // bodies' axes are not the joint's); the child posed so the two joint frames coincide.
    let parent_pose = at(0.2, -0.1, 0.4) * DPose3::from_rotation(DQuat::from_rotation_y(0.3));
    let pj = at(0.05, 0.02, -0.1) * DPose3::from_rotation(DQuat::from_rotation_x(0.7));
    let cj = at(0.0, 0.0, 0.25) * DPose3::from_rotation(DQuat::from_rotation_z(-0.4));
    let child_pose = parent_pose * pj * cj.inverse();
    let mut model = Model::new("ball damper");
    model.bodies.push(link(
        "p",
        parent_pose,
        2.0,
        [0.0; 3],
        [[0.02, 0.0, 0.0], [0.0, 0.03, 0.0], [0.0, 0.0, 0.04]],
    ));
    model.bodies.push(link(
        "c",
        child_pose,
        1.0,
        [0.03, -0.01, 0.1],
        [[0.01, 0.0, 0.0], [0.0, 0.012, 0.0], [0.0, 0.0, 0.014]],
    ));
    let mut j = ball("wrist", "p", "c", pj, cj);
    j.damping = c;
    model.joints.push(j);
    let built = model.build().expect("a damped ball joint builds");
    assert_eq!(built.world.custom.len(), 1, "the damper is one element");
    let (_, e) = built.world.custom.iter().next().expect("one element");
    assert_eq!(e.kind(), JOINT_SPRING_KIND);
    assert_eq!(e.name(), "wrist");

    let hp = built.handles.body("p").expect("p");
    let hc = built.handles.body("c").expect("c");
    let p0 = built.world.state(Some(hp)).expect("p state");
    let c0 = built.world.state(Some(hc)).expect("c state");
    let joint_world = parent_pose * pj;
    assert!(
        ((child_pose * cj).translation - joint_world.translation).length() < 1e-14,
        "the joint frames coincide"
    );

    // 1a. At the zero rotation, any angular velocities (the linear velocities are those of
    // bodies turning about the common joint point plus a drift, which a ball damper ignores).
    let pivot = joint_world.translation;
    for (wp, wc) in [
        (DVec3::new(0.0, 0.0, 0.0), DVec3::new(0.3, -1.2, 0.7)),
        (DVec3::new(0.5, 0.1, -0.2), DVec3::new(-0.4, 0.9, 1.1)),
        (DVec3::new(-2.0, 0.3, 0.6), DVec3::new(-2.0, 0.3, 0.6)),
    ] {
        let (mut sp, mut sc) = (p0, c0);
        sp.angvel = wp;
        sp.linvel = DVec3::new(0.1, 0.0, -0.2) + wp.cross(sp.world_com() - pivot);
        sc.angvel = wc;
        sc.linvel = DVec3::new(0.1, 0.0, -0.2) + wc.cross(sc.world_com() - pivot);
        let w = e.wrench(&sp, &sc);
        let expected = -(wc - wp) * c;
        assert!(w.on_b.force.length() < 1e-12, "force {:?}", w.on_b.force);
        assert!(w.on_a.force.length() < 1e-12, "force {:?}", w.on_a.force);
        assert!(
            (w.on_b.torque - expected).length() < 1e-12,
            "ω_rel {:?}: couple {:?} vs {:?}",
            wc - wp,
            w.on_b.torque,
            expected
        );
        assert!((w.on_a.torque + w.on_b.torque).length() < 1e-12);
        // The power it takes out is c|ω_rel|².
        let power = e.dissipated_power(&sp, &sc);
        assert!((power - c * (wc - wp).length_squared()).abs() < 1e-12);
        // No spring: no potential.
        assert_eq!(e.potential_energy(&sp, &sc), 0.0);
    }

    // 1b. The child turned by θ (world rotation vector) about the joint point: the bushing's
    // couple −R_WA·J_l⁻ᵀ(θ_A)·c·J_l⁻¹(θ_A)·R_WAᵀ·w, and −c·w when w ∥ θ.
    let theta_world = DVec3::new(0.4, -0.7, 0.5);
    let turn = DPose3::from_translation(pivot)
        * DPose3::from_rotation(DQuat::from_scaled_axis(theta_world))
        * DPose3::from_translation(-pivot);
    let r_wa = {
        let m = bushkit_core::rapier::glamx::glam::DMat3::from_quat(joint_world.rotation);
        Matrix3::from_fn(|i, k| m.col(k)[i])
    };
    let theta_a = r_wa.transpose() * v(theta_world);
    let jinv = jl_inv(&theta_a);
    for wc in [
        theta_world * 1.7,
        DVec3::new(0.3, 0.8, -0.6),
        DVec3::new(-1.0, 0.2, 0.1),
    ] {
        let mut sc = c0;
        sc.world_from_body = turn * c0.world_from_body;
        sc.angvel = wc;
        sc.linvel = wc.cross(sc.world_com() - pivot);
        let w = e.wrench(&p0, &sc);
        let wa = r_wa.transpose() * v(wc);
        let expected = r_wa * (jinv.transpose() * (jinv * wa * -c));
        let got = v(w.on_b.torque);
        assert!(w.on_b.force.length() < 1e-12, "force {:?}", w.on_b.force);
        assert!(
            (got - expected).norm() < 1e-12 * expected.norm().max(1.0),
            "w {wc:?}: couple {got} vs hand {expected}"
        );
        if wc.cross(theta_world).length() < 1e-15 {
            assert!((got - v(wc) * -c).norm() < 1e-12 * (c * wc.length()));
        }
    }
}

#[test]
fn ball_pendulum_damping_ratios_are_the_hand_values() {
    // Bob on a ball joint at p0 (the joint frame has the world's axes), COM l below, principal
    // axes along the world's; gravity −z.
    let (m, l, c) = (1.3, 0.4, 0.05);
    let ic = [0.011, 0.017, 0.006];
    let p0 = at(0.1, -0.2, 1.5);
    let mut model = Model::new("ball pendulum");
    model.gravity = [0.0, 0.0, -G];
    model.bodies.push(link(
        "bob",
        p0,
        m,
        [0.0, 0.0, -l],
        [[ic[0], 0.0, 0.0], [0.0, ic[1], 0.0], [0.0, 0.0, ic[2]]],
    ));
    let mut j = ball("shoulder", "ground", "bob", p0, DPose3::IDENTITY);
    j.damping = c;
    model.joints.push(j);
    let built = model.build().expect("build");
    let eq = equilibrium(&built.world, &EquilibriumOptions::default()).expect("equilibrium");
    let lin = linearize(&built.world, &eq).expect("linearize");
    let red = lin.reduction.as_ref().expect("reduced");
    assert_eq!(red.n(), 3, "three rotations of the ball joint");
    let modes = modes(&lin).expect("modes");
    assert_eq!(modes.modes.len(), 3);
    // Hand: about x and y, I_o = I_c + m l², K = m g l; about z, K = 0 (spin is free).
    let hand: Vec<(f64, f64)> = {
        let mut h: Vec<(f64, f64)> = [ic[0], ic[1]]
            .iter()
            .map(|i| {
                let io = i + m * l * l;
                (m * G * l / io, c / (2.0 * (m * G * l * io).sqrt()))
            })
            .collect();
        h.sort_by(|a, b| a.0.total_cmp(&b.0));
        h
    };
    let swinging: Vec<&Mode> = modes.modes.iter().filter(|md| !md.rigid).collect();
    assert_eq!(swinging.len(), 2, "two swinging modes and the spin");
    assert_eq!(modes.modes.iter().filter(|md| md.rigid).count(), 1);
    for (md, (w2, zeta)) in swinging.iter().zip(&hand) {
        assert!(
            (md.omega2 - w2).abs() < 1e-9 * w2,
            "ω² {} vs hand {w2}",
            md.omega2
        );
        assert!(
            (md.damping_ratio - zeta).abs() < 1e-9 * zeta,
            "ζ {} vs hand {zeta}",
            md.damping_ratio
        );
    }
    // The reduced damping is c·I₃ (the relative angular velocity is the bob's).
    let cr = &red.c;
    for i in 0..3 {
        for k in 0..3 {
            let want = if i == k { c } else { 0.0 };
            assert!((cr[(i, k)] - want).abs() < 1e-12, "C_r[{i},{k}] = {}", cr[(i, k)]);
        }
    }
}

#[test]
fn a_spring_on_a_ball_joint_is_still_an_error_naming_it() {
    let mut model = Model::new("sprung ball");
    model.bodies.push(link(
        "bob",
        at(0.0, 0.0, 1.0),
        1.0,
        [0.0, 0.0, -0.3],
        [[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.01]],
    ));
    let mut j = ball("neck", "ground", "bob", at(0.0, 0.0, 1.0), DPose3::IDENTITY);
    j.damping = 0.2;
    j.spring = Some(JointSpring {
        stiffness: 5.0,
        reference: 0.0,
    });
    model.joints.push(j);
    let Err(err) = model.build() else {
        panic!("a spring on a ball joint builds");
    };
    let err = err.to_string();
    assert!(err.contains("neck") && err.contains("spring"), "{err}");
    let err = model
        .validate_joints()
        .expect_err("validation refuses it too")
        .to_string();
    assert!(err.contains("neck") && err.contains("ball"), "{err}");
}
