//! SDFormat import: a double pendulum with joint springs keeps the values of the file (poses
//! resolved through `relative_to` by hand below), and URDF → SDFormat → import and SDFormat →
//! URDF → import keep every joint field.

use bushkit_urdf::{
    JointKind, JointSpring, ModelJoint, export_sdf, export_urdf, import_sdf_str, import_urdf_str,
};
use rapier3d_f64::glamx::DPose3;
use rapier3d_f64::glamx::glam::{DQuat, DVec3};

const PENDULUM: &str = r#"<?xml version="1.0"?>
<sdf version="1.9">
  <model name="double_pendulum">
    <pose>0 0 2 0 0 0</pose>
    <link name="upper">
      <pose>0 0 -0.5 0 0 0</pose>
      <inertial>
        <pose>0 0 -0.25 0 0 0</pose>
        <mass>2</mass>
        <inertia><ixx>0.1</ixx><iyy>0.2</iyy><izz>0.3</izz></inertia>
      </inertial>
    </link>
    <link name="lower">
      <pose relative_to="upper">0 0 -1 0 0 1.5707963267948966</pose>
      <inertial>
        <mass>1</mass>
        <inertia><ixx>0.05</ixx><iyy>0.05</iyy><izz>0.01</izz></inertia>
      </inertial>
    </link>
    <joint name="shoulder" type="revolute">
      <parent>world</parent>
      <child>upper</child>
      <pose>0 0 0.5 0 0 0</pose>
      <axis>
        <xyz>0 1 0</xyz>
        <limit><lower>-1.5</lower><upper>1.5</upper></limit>
        <dynamics>
          <damping>0.3</damping>
          <spring_stiffness>40</spring_stiffness>
          <spring_reference>0.2</spring_reference>
        </dynamics>
      </axis>
    </joint>
    <joint name="elbow" type="continuous">
      <parent>upper</parent>
      <child>lower</child>
      <pose relative_to="upper">0 0 -1 0 0 0.5</pose>
      <axis>
        <xyz expressed_in="__model__">0 1 0</xyz>
        <dynamics>
          <damping>0.1</damping>
          <spring_stiffness>15</spring_stiffness>
          <spring_reference>-0.4</spring_reference>
        </dynamics>
      </axis>
    </joint>
  </model>
</sdf>
"#;

fn close(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

/// The angle between two rotations, rad.
fn angle(a: DQuat, b: DQuat) -> f64 {
    let d = a.inverse() * b;
    2.0 * d.xyz().length().min(1.0).asin()
}

#[test]
fn double_pendulum_with_joint_springs_keeps_the_values_of_the_file() {
    let imp = import_sdf_str(PENDULUM, "pendulum.sdf").expect("imports");
    assert!(imp.warnings.is_empty(), "{:#?}", imp.warnings);
    let m = &imp.model;
    // Links: the model at z = 2; upper 0.5 below it; lower 1 below upper, yawed 90°.
    let upper = m.body("upper").expect("upper");
    assert!(close(
        upper.assembly_from_body.translation,
        [0.0, 0.0, 1.5],
        1e-15
    ));
    assert_eq!((upper.mass, upper.com), (2.0, [0.0, 0.0, -0.25]));
    assert_eq!(upper.inertia, [[0.1, 0.0, 0.0], [0.0, 0.2, 0.0], [0.0, 0.0, 0.3]]);
    let lower = m.body("lower").expect("lower");
    assert!(close(
        lower.assembly_from_body.translation,
        [0.0, 0.0, 0.5],
        1e-15
    ));
    let yaw90 = DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2);
    assert!(angle(lower.assembly_from_body.to_pose().rotation, yaw90) < 1e-15);

    let shoulder = m.joint("shoulder").expect("shoulder");
    assert_eq!(
        (shoulder.parent.as_str(), shoulder.child.as_str()),
        ("ground", "upper")
    );
    assert_eq!(
        shoulder.kind,
        JointKind::Revolute {
            axis: [0.0, 1.0, 0.0],
            limits: Some([-1.5, 1.5])
        }
    );
    assert_eq!(shoulder.damping, 0.3);
    assert_eq!(
        shoulder.spring,
        Some(JointSpring {
            stiffness: 40.0,
            reference: 0.2
        })
    );
    // J is 0.5 above the child's origin: (0, 0, 2) in the world = the ground frame.
    assert!(close(
        shoulder.parent_from_joint.translation,
        [0.0, 0.0, 2.0],
        1e-15
    ));
    assert!(close(
        shoulder.child_from_joint.translation,
        [0.0, 0.0, 0.5],
        1e-15
    ));
    assert!(
        shoulder.source.starts_with("pendulum.sdf:20:"),
        "{}",
        shoulder.source
    );

    let elbow = m.joint("elbow").expect("elbow");
    assert_eq!((elbow.parent.as_str(), elbow.child.as_str()), ("upper", "lower"));
    // The axis is (0, 1, 0) in the model frame; J is yawed 0.5 rad: in J it is
    // Rz(−0.5)·(0, 1, 0) = (sin 0.5, cos 0.5, 0).
    let JointKind::Revolute { axis, limits: None } = elbow.kind else {
        panic!("{:?}", elbow.kind)
    };
    assert!(close(axis, [0.5f64.sin(), 0.5f64.cos(), 0.0], 1e-15), "{axis:?}");
    assert_eq!(elbow.kind.label(), "continuous");
    assert_eq!(elbow.damping, 0.1);
    assert_eq!(
        elbow.spring,
        Some(JointSpring {
            stiffness: 15.0,
            reference: -0.4
        })
    );
    // J in upper: 1 m below, yawed 0.5; in lower (yawed π/2, same origin): yaw 0.5 − π/2.
    assert!(close(
        elbow.parent_from_joint.translation,
        [0.0, 0.0, -1.0],
        1e-15
    ));
    assert!(
        angle(
            elbow.parent_from_joint.to_pose().rotation,
            DQuat::from_rotation_z(0.5)
        ) < 1e-15
    );
    assert!(close(elbow.child_from_joint.translation, [0.0; 3], 1e-15));
    let expected = DQuat::from_rotation_z(0.5 - std::f64::consts::FRAC_PI_2);
    assert!(angle(elbow.child_from_joint.to_pose().rotation, expected) < 1e-15);

    let (world, handles) = imp.build().expect("builds");
    assert_eq!(world.physics.impulse_joints.len(), 2);
    assert!(handles.joint("elbow").is_some());
}

/// Every joint field equal: kind (axis, limits) to 1e-12, damping, spring, both frames to 1e-12.
fn same_joint(a: &ModelJoint, b: &ModelJoint) {
    let tol = 1e-12;
    assert_eq!((&a.name, &a.parent, &a.child), (&b.name, &b.parent, &b.child));
    match (a.kind, b.kind) {
        (JointKind::Fixed, JointKind::Fixed) | (JointKind::Spherical, JointKind::Spherical) => {}
        (JointKind::Revolute { axis: x, limits: l }, JointKind::Revolute { axis: y, limits: k })
        | (JointKind::Prismatic { axis: x, limits: l }, JointKind::Prismatic { axis: y, limits: k }) => {
            assert!(close(x, y, tol), "{}: axis {x:?} vs {y:?}", a.name);
            assert_eq!(l, k, "{}: limits", a.name);
            assert_eq!(a.kind.label(), b.kind.label());
        }
        (x, y) => panic!("{}: kind {x:?} vs {y:?}", a.name),
    }
    assert_eq!(a.damping, b.damping, "{}: damping", a.name);
    assert_eq!(a.spring, b.spring, "{}: spring", a.name);
    for (p, q) in [
        (&a.parent_from_joint, &b.parent_from_joint),
        (&a.child_from_joint, &b.child_from_joint),
    ] {
        assert!(
            close(p.translation, q.translation, tol),
            "{}: {p:?} vs {q:?}",
            a.name
        );
        assert!(
            angle(p.to_pose().rotation, q.to_pose().rotation) < tol,
            "{}: {p:?} vs {q:?}",
            a.name
        );
    }
}

const ARM: &str = r#"<robot name="arm">
  <link name="base"><inertial><mass value="5"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="l1"><inertial><origin xyz="0 0 0.2"/><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.02"/></inertial></link>
  <link name="l2"><inertial><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l3"><inertial><mass value="0.3"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="tool"><inertial><mass value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <joint name="mount" type="revolute">
    <parent link="world"/><child link="base"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.1 0.2 0.3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2.5" effort="0" velocity="0"/>
    <dynamics damping="0.7"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.4" rpy="0 -0.4 0"/>
    <axis xyz="1 2 2"/>
    <limit lower="-0.05" upper="0.25" effort="0" velocity="0"/>
    <dynamics damping="12"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0 0.1 0.5" rpy="1.2 0 -0.7"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="weld" type="fixed">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0.05 0 0" rpy="0 0 0.25"/>
  </joint>
  <joint name="wrist" type="revolute">
    <parent link="l3"/><child link="tool"/>
    <origin xyz="0 0 0.1"/>
    <axis xyz="0 0.6 0.8"/>
    <limit upper="0.5"/>
  </joint>
</robot>"#;

#[test]
fn urdf_to_sdformat_and_back_keeps_every_joint() {
    let urdf = import_urdf_str(ARM, "arm.urdf").expect("urdf");
    assert_eq!(urdf.model.joints.len(), 5);
    // The file's values, checked by hand before the round trip.
    let slide = urdf.model.joint("slide").expect("slide");
    let n = 3.0; // |(1, 2, 2)|
    assert_eq!(
        slide.kind,
        JointKind::Prismatic {
            axis: [1.0 / n, 2.0 / n, 2.0 / n],
            limits: Some([-0.05, 0.25])
        }
    );
    assert_eq!(slide.damping, 12.0);
    // A one-sided limit (no `lower`, as Drake allows) stays one-sided.
    assert_eq!(
        urdf.model.joint("wrist").expect("wrist").kind,
        JointKind::Revolute {
            axis: [0.0, 0.6, 0.8],
            limits: Some([f64::NEG_INFINITY, 0.5])
        }
    );
    let sdf = export_sdf(&urdf.model).expect("export sdf");
    let back = import_sdf_str(&sdf, "arm.sdf").expect("import sdf");
    assert!(back.warnings.is_empty(), "{:#?}", back.warnings);
    assert_eq!(back.model.joints.len(), urdf.model.joints.len());
    for j in &urdf.model.joints {
        same_joint(j, back.model.joint(&j.name).expect("joint kept"));
    }
    // And back to URDF: every joint again.
    let again =
        import_urdf_str(&export_urdf(&back.model).expect("export urdf"), "again.urdf").expect("import");
    for j in &urdf.model.joints {
        same_joint(j, again.model.joint(&j.name).expect("joint kept"));
    }
    for b in &urdf.model.bodies {
        let c = back.model.body(&b.name).expect("body kept");
        assert!(close(
            b.assembly_from_body.translation,
            c.assembly_from_body.translation,
            1e-12
        ));
        assert_eq!((b.mass, b.com), (c.mass, c.com));
    }
}

/// The pendulum with its joint frames at the child links (URDF's convention), with or without
/// its joint springs.
fn urdf_shaped_pendulum(springs: bool) -> String {
    let mut text = PENDULUM.replace("<pose>0 0 0.5 0 0 0</pose>\n", "").replace(
        "<pose relative_to=\"upper\">0 0 -1 0 0 0.5</pose>",
        "<pose relative_to=\"lower\">0 0 0 0 0 0</pose>",
    );
    if !springs {
        text = text
            .replace("<spring_stiffness>40</spring_stiffness>", "")
            .replace("<spring_stiffness>15</spring_stiffness>", "");
    }
    text
}

#[test]
fn sdformat_to_urdf_and_back_keeps_every_joint_urdf_can_hold() {
    // Without springs and with joint frames at the child links, URDF holds the pendulum.
    let sdf = import_sdf_str(&urdf_shaped_pendulum(false), "p.sdf").expect("sdf");
    let urdf_text = export_urdf(&sdf.model).expect("export urdf");
    let back = import_urdf_str(&urdf_text, "p.urdf").expect("import urdf");
    assert_eq!(back.model.joints.len(), 2);
    for j in &sdf.model.joints {
        same_joint(j, back.model.joint(&j.name).expect("joint kept"));
    }
    // The elbow's axis in its frame (the lower link, yawed π/2): Rz(−π/2)·(0, 1, 0) = (1, 0, 0).
    let JointKind::Revolute { axis, .. } = back.model.joint("elbow").expect("elbow").kind else {
        panic!()
    };
    assert!(close(axis, [1.0, 0.0, 0.0], 1e-15), "{axis:?}");
}

#[test]
fn sdformat_round_trip_keeps_springs_and_joint_poses() {
    let first = import_sdf_str(PENDULUM, "pendulum.sdf").expect("import");
    let text = export_sdf(&first.model).expect("export");
    let back = import_sdf_str(&text, "again.sdf").expect("import again");
    for j in &first.model.joints {
        same_joint(j, back.model.joint(&j.name).expect("joint kept"));
    }
    // URDF cannot hold a joint frame away from the child link, nor a joint spring: errors naming
    // the joint.
    let e = export_urdf(&first.model).expect_err("joint poses do not fit URDF");
    assert!(
        e.to_string().contains("`shoulder`") && e.to_string().contains("joint frame"),
        "{e}"
    );
    let sprung = import_sdf_str(&urdf_shaped_pendulum(true), "p.sdf").expect("sdf");
    let e = export_urdf(&sprung.model).expect_err("springs do not fit URDF");
    assert!(
        e.to_string().contains("`shoulder`") && e.to_string().contains("spring"),
        "{e}"
    );
}

#[test]
fn frames_bushings_and_static_models() {
    let text = r#"<sdf version="1.10" xmlns:drake="http://drake.mit.edu">
  <model name="m">
    <link name="a"><pose>1 0 0 0 0 0</pose><inertial><mass>3</mass></inertial></link>
    <link name="b"><pose>1 0 1 0 0 0</pose><inertial><mass>1</mass></inertial>
      <collision name="c"><pose>0 0 0.2 0 0 0</pose><geometry><sphere><radius>0.1</radius></sphere></geometry></collision>
    </link>
    <frame name="fa" attached_to="a"><pose>0 0 0.5 0 0 0</pose></frame>
    <frame name="fb" attached_to="b"><pose relative_to="fa">0 0 0 0 0 0</pose></frame>
    <drake:linear_bushing_rpy>
      <drake:bushing_frameA>fa</drake:bushing_frameA>
      <drake:bushing_frameC>fb</drake:bushing_frameC>
      <drake:bushing_torque_stiffness>1 2 3</drake:bushing_torque_stiffness>
      <drake:bushing_torque_damping>4 5 6</drake:bushing_torque_damping>
      <drake:bushing_force_stiffness>7 8 9</drake:bushing_force_stiffness>
      <drake:bushing_force_damping>10 11 12</drake:bushing_force_damping>
    </drake:linear_bushing_rpy>
    <plugin name="p" filename="x.so"/>
  </model>
</sdf>"#;
    let imp = import_sdf_str(text, "f.sdf").expect("imports");
    let b = &imp.model.bushings[0];
    assert_eq!((b.body_a.as_str(), b.body_c.as_str()), ("a", "b"));
    // fa is 0.5 above a (z = 0.5 in the world); fb coincides with it, i.e. 0.5 below b.
    assert!(close(b.body_a_from_frame_a.translation, [0.0, 0.0, 0.5], 1e-15));
    assert!(close(b.body_c_from_frame_c.translation, [0.0, 0.0, -0.5], 1e-15));
    assert_eq!(b.stiffness[2][2], 9.0);
    assert_eq!(b.damping[3][3], 4.0);
    // No <inertia>: SDFormat's default unit diagonal. The collision sphere is offset: a collider.
    assert_eq!(imp.model.body("a").expect("a").inertia[1][1], 1.0);
    assert_eq!(imp.colliders.len(), 1);
    assert!(close(
        imp.colliders[0].body_from_shape.translation,
        [0.0, 0.0, 0.2],
        1e-15
    ));
    assert!(
        imp.warnings
            .iter()
            .any(|w| w.contains("<plugin>") && w.starts_with("f.sdf:17:")),
        "{:#?}",
        imp.warnings
    );

    let fixed = text.replace(
        "<model name=\"m\">",
        "<model name=\"m\">\n    <static>true</static>",
    );
    let imp = import_sdf_str(&fixed, "s.sdf").expect("static imports");
    assert!(imp.model.bodies.iter().all(|b| b.fixed));
    let _ = (DPose3::IDENTITY, DVec3::ZERO);
}

#[test]
fn inertial_poses_and_rotation_formats() {
    // The inertial frame yawed 90°: its x is the link's y, so Ixx' = 2 → Iyy, Iyy' = 1 → Ixx;
    // the same pose three ways (radians, degrees, quaternion) gives the same link pose.
    let link = |pose: &str| {
        format!(
            r#"<sdf version="1.9"><model name="m"><link name="l">{pose}
  <inertial><pose>0.1 0 0 0 0 1.5707963267948966</pose><mass>3</mass>
    <inertia><ixx>1</ixx><iyy>2</iyy><izz>3</izz><ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia></inertial>
</link></model></sdf>"#
        )
    };
    let rad = import_sdf_str(&link("<pose>1 2 3 0.3 0 0</pose>"), "r.sdf").expect("rad");
    let deg = import_sdf_str(
        &link(&format!(
            "<pose degrees=\"true\">1 2 3 {} 0 0</pose>",
            0.3f64.to_degrees()
        )),
        "d.sdf",
    )
    .expect("deg");
    let (s, c) = (0.15f64.sin(), 0.15f64.cos()); // the quaternion of Rx(0.3)
    let quat = import_sdf_str(
        &link(&format!(
            "<pose rotation_format=\"quat_xyzw\">1 2 3 {s} 0 0 {c}</pose>"
        )),
        "q.sdf",
    )
    .expect("quat");
    let b = rad.model.body("l").expect("l");
    assert!(close(b.com, [0.1, 0.0, 0.0], 1e-15));
    let i = b.inertia;
    assert!(
        (i[0][0] - 2.0).abs() < 1e-12 && (i[1][1] - 1.0).abs() < 1e-12 && (i[2][2] - 3.0).abs() < 1e-12,
        "{i:?}"
    );
    assert!(i[0][1].abs() < 1e-12, "{i:?}");
    for other in [&deg, &quat] {
        let o = other.model.body("l").expect("l");
        assert!(close(o.assembly_from_body.translation, [1.0, 2.0, 3.0], 1e-15));
        let a = angle(
            o.assembly_from_body.to_pose().rotation,
            b.assembly_from_body.to_pose().rotation,
        );
        assert!(a < 1e-12, "{a}");
    }
    assert!(
        angle(
            b.assembly_from_body.to_pose().rotation,
            DQuat::from_rotation_x(0.3)
        ) < 1e-15
    );
}

#[test]
fn ball_and_sprung_prismatic_joints_survive_the_sdformat_round_trip() {
    let text = PENDULUM.replace(
        "  </model>",
        r#"    <link name="bob"><pose>0 0 0 0 0 0</pose><inertial><mass>0.5</mass></inertial></link>
    <link name="slider"><pose>0 0 -0.2 0 0 0</pose><inertial><mass>0.2</mass></inertial></link>
    <joint name="ball" type="ball"><parent>lower</parent><child>bob</child></joint>
    <joint name="slide" type="prismatic"><parent>bob</parent><child>slider</child>
      <axis><xyz>0 0 1</xyz><limit><lower>-0.1</lower><upper>0.3</upper></limit>
        <dynamics><damping>4</damping><spring_stiffness>250</spring_stiffness><spring_reference>0.05</spring_reference></dynamics></axis>
    </joint>
  </model>"#,
    );
    let first = import_sdf_str(&text, "more.sdf").expect("import");
    // Drake reads joint springs on revolute joints only: said, not silent.
    assert!(
        first
            .warnings
            .iter()
            .any(|w| w.contains("prismatic joint `slide`")),
        "{:#?}",
        first.warnings
    );
    let slide = first.model.joint("slide").expect("slide");
    assert_eq!(
        slide.kind,
        JointKind::Prismatic {
            axis: [0.0, 0.0, 1.0],
            limits: Some([-0.1, 0.3])
        }
    );
    assert_eq!(
        (slide.damping, slide.spring),
        (
            4.0,
            Some(JointSpring {
                stiffness: 250.0,
                reference: 0.05
            })
        )
    );
    assert_eq!(
        first.model.joint("ball").expect("ball").kind,
        JointKind::Spherical
    );
    let back = import_sdf_str(&export_sdf(&first.model).expect("export"), "back.sdf").expect("again");
    assert_eq!(back.model.joints.len(), 4);
    for j in &first.model.joints {
        same_joint(j, back.model.joint(&j.name).expect("kept"));
    }
    // URDF holds the ball as Drake's <drake:joint type="ball"> (the rest of this model fits URDF).
    let ball = urdf_shaped_pendulum(false).replace(
        "  </model>",
        r#"    <link name="bob"><inertial><mass>0.5</mass></inertial></link>
    <joint name="ball" type="ball"><parent>lower</parent><child>bob</child></joint>
  </model>"#,
    );
    let m = import_sdf_str(&ball, "ball.sdf").expect("import").model;
    let urdf = export_urdf(&m).expect("a ball joint fits URDF as drake:joint");
    assert!(
        urdf.contains("<drake:joint name=\"ball\" type=\"ball\">"),
        "{urdf}"
    );
    let back = import_urdf_str(&urdf, "ball.urdf").expect("reimport");
    for j in &m.joints {
        same_joint(j, back.model.joint(&j.name).expect("kept"));
    }
}

#[test]
fn what_bushkit_cannot_import_is_an_error_naming_it() {
    let model = |body: &str| {
        format!("<sdf version=\"1.9\">\n<model name=\"m\">\n<link name=\"a\"/>\n{body}\n</model>\n</sdf>")
    };
    let err = |text: &str| import_sdf_str(text, "x.sdf").expect_err("rejected").to_string();
    let e = err(&model("<include><uri>model://other</uri></include>"));
    assert!(
        e.starts_with("x.sdf:4: <include>") && e.contains("not supported"),
        "{e}"
    );
    let e = err(&model("<model name=\"inner\"><link name=\"b\"/></model>"));
    assert!(
        e.contains("<model> `inner`") && e.contains("not supported"),
        "{e}"
    );
    let e = err(&model(
        "<link name=\"b\"/><joint name=\"u\" type=\"universal\"><parent>a</parent><child>b</child></joint>",
    ));
    assert!(
        e.starts_with("x.sdf:4: <joint> `u`: joint type `universal` is not supported"),
        "{e}"
    );
    let e = err(&model(
        "<link name=\"b\"/><joint name=\"r\" type=\"revolute\"><parent>a</parent><child>b</child></joint>",
    ));
    assert!(e.contains("<joint> `r`: a revolute joint needs an <axis>"), "{e}");
    let e = err(&model(
        "<link name=\"b\"/><joint name=\"r\" type=\"revolute\"><parent>a</parent><child>bb</child><axis/></joint>",
    ));
    assert!(e.contains("unknown frame `bb` (did you mean `b`?)"), "{e}");
    let e = err("<sdf version=\"1.9\"><world name=\"w\"/></sdf>");
    assert!(e.contains("<world> `w`"), "{e}");
    let e = err(&model(
        "<link name=\"b\"><pose relative_to=\"c\">0 0 0 0 0 0</pose></link><link name=\"c\"><pose relative_to=\"b\">0 0 0 0 0 0</pose></link>",
    ));
    assert!(e.contains("cycle"), "{e}");
}
