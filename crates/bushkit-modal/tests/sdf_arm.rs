//! Issue 13's "revolute arm with SDFormat joint springs on a bushing-mounted base, with gravity":
//! the arm of tests/joints.rs test 3 read from SDFormat text (a `<joint type="revolute">` with
//! `<dynamics><damping><spring_stiffness><spring_reference>`, the base on a
//! `<drake:linear_bushing_rpy>` to a link welded to the world), its equilibrium and its seven
//! frequencies and damping ratios against the independent hand computation of
//! tests/common/arm.rs (Newton on a hand potential, finite-difference Hessian, polarised kinetic
//! energy; ζ = c·φ_q²/(2ω) with the hand M-normalised modes, the joint damper being the only
//! one).

mod common;

use bushkit_core::rapier::glamx::glam::DQuat;
use bushkit_modal::*;
use bushkit_urdf::import_sdf_str;
use common::arm::{Arm, G, gen_eigen, log};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// The joint's damper [N·m·s/rad].
const C_JOINT: f64 = 0.3;

fn v3(v: &Vector3<f64>) -> String {
    format!("{} {} {}", v.x, v.y, v.z)
}

fn inertia(i: &Matrix3<f64>) -> String {
    format!(
        "<inertia><ixx>{}</ixx><ixy>{}</ixy><ixz>{}</ixz><iyy>{}</iyy><iyz>{}</iyz><izz>{}</izz></inertia>",
        i[(0, 0)],
        i[(0, 1)],
        i[(0, 2)],
        i[(1, 1)],
        i[(1, 2)],
        i[(2, 2)]
    )
}

/// The arm as SDFormat 1.9: the anchor link welded to the world at the base's start holds
/// bushing frame A (the link frame, world axes), the base link frame is frame C; the joint frame
/// is the arm link's frame (the joint's default pose), with the base's axes.
fn sdf(arm: &Arm) -> String {
    let k = arm.k_bushing;
    format!(
        r#"<sdf version="1.9" xmlns:drake="http://drake.mit.edu">
  <model name="arm_on_a_base">
    <link name="anchor"><pose>{base0} 0 0 0</pose>
      <inertial><mass>10</mass><inertia><ixx>0.1</ixx><iyy>0.1</iyy><izz>0.1</izz></inertia></inertial>
    </link>
    <joint name="anchor_weld" type="fixed"><parent>world</parent><child>anchor</child></joint>
    <link name="base"><pose>{base0} 0 0 0</pose>
      <inertial><pose>{com_base} 0 0 0</pose><mass>{m_base}</mass>{i_base}</inertial>
    </link>
    <link name="arm"><pose>{arm0} 0 0 0</pose>
      <inertial><pose>{com_link} 0 0 0</pose><mass>{m_link}</mass>{i_link}</inertial>
    </link>
    <joint name="hinge" type="revolute">
      <parent>base</parent><child>arm</child>
      <axis>
        <xyz>{axis}</xyz>
        <dynamics>
          <damping>{c}</damping>
          <spring_stiffness>{k_joint}</spring_stiffness>
          <spring_reference>{reference}</spring_reference>
        </dynamics>
      </axis>
    </joint>
    <drake:linear_bushing_rpy name="mount">
      <drake:bushing_frameA>anchor</drake:bushing_frameA>
      <drake:bushing_frameC>base</drake:bushing_frameC>
      <drake:bushing_torque_stiffness>{k3} {k4} {k5}</drake:bushing_torque_stiffness>
      <drake:bushing_torque_damping>0 0 0</drake:bushing_torque_damping>
      <drake:bushing_force_stiffness>{k0} {k1} {k2}</drake:bushing_force_stiffness>
      <drake:bushing_force_damping>0 0 0</drake:bushing_force_damping>
    </drake:linear_bushing_rpy>
  </model>
</sdf>"#,
        base0 = v3(&arm.base0),
        com_base = v3(&arm.com_base),
        m_base = arm.m_base,
        i_base = inertia(&arm.i_base),
        arm0 = v3(&(arm.base0 + arm.joint)),
        com_link = v3(&arm.com_link),
        m_link = arm.m_link,
        i_link = inertia(&arm.i_link),
        axis = v3(&arm.axis),
        c = C_JOINT,
        k_joint = arm.k_joint,
        reference = arm.reference,
        k0 = k[0],
        k1 = k[1],
        k2 = k[2],
        k3 = k[3],
        k4 = k[4],
        k5 = k[5],
    )
}

#[test]
fn sdformat_arm_on_a_bushing_mounted_base_matches_the_hand_potential() {
    let arm = Arm::test3();
    let imp = import_sdf_str(&sdf(&arm), "arm.sdf").expect("import");
    assert!(imp.warnings.is_empty(), "{:#?}", imp.warnings);
    assert_eq!(imp.model.gravity, [0.0, 0.0, -G]);
    let hinge = imp.model.joint("hinge").expect("hinge");
    assert_eq!(hinge.damping, C_JOINT);
    let (world, handles) = imp.build().expect("build");
    assert_eq!(world.custom.len(), 1, "the joint spring is one element");
    let eq = equilibrium(&world, &EquilibriumOptions::default()).expect("equilibrium");
    let hand = arm.equilibrium();

    let state = |name: &str| eq.states[&handles.body(name).expect(name)].world_from_body;
    let (base, link_rot) = (state("base"), state("arm").rotation);
    let quat = |q: DQuat| UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z));
    let p = Vector3::new(base.translation.x, base.translation.y, base.translation.z);
    let r_base = quat(base.rotation);
    let q = log(&(r_base.inverse() * quat(link_rot))).dot(&arm.axis);
    let d_hand = hand.p - arm.base0;
    // As the Model-API arm (joints.rs test 3): the base origin to 1e-9 of its sag, its rotation
    // to 1e-8, the joint angle to 1e-9 rad.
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
    assert!(d_hand.z < -1e-4 && (hand.q - arm.reference).abs() > 0.05);

    let lin = linearize(&world, &eq).expect("linearize");
    let red = lin.reduction.as_ref().expect("reduced");
    assert_eq!(red.n(), 7, "six root coordinates of the base and the hinge");
    let modes = modes(&lin).expect("modes");
    let (hl, hv) = gen_eigen(&arm.hessian(&hand, 1e-4), &arm.mass(&hand));
    for (i, l) in hl.iter().enumerate() {
        let md = &modes.modes[i];
        assert!(
            (md.omega2 - l).abs() < 1e-8 * l,
            "mode {i}: ω² {} vs hand {l}",
            md.omega2
        );
        // The hand damping: c on the joint-angle rate only (chart coordinate 6).
        let zeta = C_JOINT * hv[(6, i)].powi(2) / (2.0 * l.sqrt());
        assert!(
            (md.damping_ratio - zeta).abs() < 1e-7 * zeta.max(1e-6),
            "mode {i}: ζ {} vs hand {zeta}",
            md.damping_ratio
        );
    }
}
