//! Joints survive URDF → Model → URDF and → SDFormat (they used to become `floating` joints
//! without a word), and what a format cannot hold is an error naming the joint.

use bushkit_model::{JointKind, JointSpring, Model, ModelJoint};
use bushkit_urdf::{UrdfError, export_sdf, export_urdf, import_urdf_file, import_urdf_str};

fn arm() -> Model {
    import_urdf_file(format!(
        "{}/../../assets/urdf/arm_on_mount.urdf",
        env!("CARGO_MANIFEST_DIR")
    ))
    .expect("import")
    .model
}

fn same_joints(a: &[ModelJoint], b: &[ModelJoint]) {
    assert_eq!(a.len(), b.len(), "{a:?} vs {b:?}");
    assert!(!a.is_empty());
    for (x, y) in a.iter().zip(b) {
        assert_eq!(
            (&x.name, &x.parent, &x.child, x.kind),
            (&y.name, &y.parent, &y.child, y.kind)
        );
        for k in 0..3 {
            let d = (x.parent_from_joint.translation[k] - y.parent_from_joint.translation[k]).abs();
            assert!(
                d < 1e-15,
                "{}: {:?} vs {:?}",
                x.name,
                x.parent_from_joint,
                y.parent_from_joint
            );
        }
        let (qa, qb) = (
            x.parent_from_joint.to_pose().rotation,
            y.parent_from_joint.to_pose().rotation,
        );
        assert!((qa.inverse() * qb).xyz().length() < 1e-12, "{}", x.name);
        assert_eq!(y.child_from_joint.translation, [0.0; 3]);
    }
}

#[test]
fn urdf_round_trip_keeps_the_joints() {
    let m = arm();
    let text = export_urdf(&m).expect("export");
    assert!(
        !text.contains("type=\"floating\">\n    <origin xyz=\"0 0 0.35\""),
        "{text}"
    );
    for j in &m.joints {
        assert!(
            text.contains(&format!("<joint name=\"{}\" type=\"revolute\">", j.name)),
            "{text}"
        );
    }
    let back = import_urdf_str(&text, "arm.urdf").expect("import");
    same_joints(&m.joints, &back.model.joints);
    // Bodies are where they were: the joint chain reproduces the poses.
    for b in &m.bodies {
        let c = back.model.body(&b.name).expect("body");
        for k in 0..3 {
            let d = (b.assembly_from_body.translation[k] - c.assembly_from_body.translation[k]).abs();
            assert!(
                d < 1e-12,
                "{}: {:?} vs {:?}",
                b.name,
                b.assembly_from_body,
                c.assembly_from_body
            );
        }
    }
    // The imported model builds with its two rapier joints.
    let (world, handles) = back.build().expect("build");
    assert_eq!(handles.joints.len(), 2);
    assert_eq!(world.physics.impulse_joints.len(), 2);
}

#[test]
fn sdf_writes_joints_with_axes_limits_damping_and_springs() {
    let mut m = arm();
    m.joints[1].damping = 0.25;
    m.joints[1].spring = Some(JointSpring {
        stiffness: 12.5,
        reference: 0.1,
    });
    let text = export_sdf(&m).expect("export");
    let doc = roxmltree::Document::parse(&text).expect("xml");
    let joints: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("joint") && n.attribute("type") == Some("revolute"))
        .collect();
    assert_eq!(joints.len(), 2, "{text}");
    let elbow = joints
        .iter()
        .find(|n| n.attribute("name") == Some("elbow"))
        .expect("elbow");
    let text_of = |tag: &str| {
        elbow
            .descendants()
            .find(|n| n.has_tag_name(tag))
            .and_then(|n| n.text())
            .map(str::to_owned)
    };
    assert_eq!(text_of("child").as_deref(), Some("link2"));
    assert_eq!(text_of("xyz").as_deref(), Some("0 1 0"));
    assert_eq!(text_of("lower").as_deref(), Some("-2"));
    assert_eq!(text_of("upper").as_deref(), Some("2"));
    assert_eq!(text_of("damping").as_deref(), Some("0.25"));
    assert_eq!(text_of("spring_stiffness").as_deref(), Some("12.5"));
    assert_eq!(text_of("spring_reference").as_deref(), Some("0.1"));
}

fn export_error(m: &Model) -> (String, String) {
    match export_urdf(m) {
        Err(UrdfError::Export { kind, name, message }) => (format!("{kind} {name}"), message),
        other => panic!("expected an export error, got {other:?}"),
    }
}

#[test]
fn what_urdf_cannot_hold_is_an_error_naming_the_joint_and_a_ball_joint_fits() {
    // A ball joint is not an error: Drake reads it in URDF as <drake:joint type="ball">.
    let mut m = arm();
    m.joints[0].kind = JointKind::Spherical;
    let text = export_urdf(&m).expect("ball joints fit URDF");
    assert!(
        text.contains("<drake:joint name=\"shoulder\" type=\"ball\">"),
        "{text}"
    );
    let back = bushkit_urdf::import_urdf_str(&text, "ball.urdf").expect("reimport");
    assert_eq!(
        back.model.joint("shoulder").expect("shoulder").kind,
        JointKind::Spherical
    );
    assert!(export_sdf(&m).is_ok());

    let mut m = arm();
    m.joints[1].spring = Some(JointSpring {
        stiffness: 1.0,
        reference: 0.0,
    });
    let (who, why) = export_error(&m);
    assert_eq!(who, "joint elbow");
    assert!(why.contains("spring"), "{why}");

    let mut m = arm();
    m.joints[1].child_from_joint.translation = [0.0, 0.0, 0.1];
    assert_eq!(export_error(&m).0, "joint elbow");

    let mut m = arm();
    m.bodies[2].assembly_from_body.translation[0] += 0.01;
    let (who, why) = export_error(&m);
    assert_eq!(
        who,
        format!(
            "joint {}",
            m.joints
                .iter()
                .find(|j| j.child == m.bodies[2].name)
                .map_or("?", |j| &j.name)
        )
    );
    assert!(why.contains("zero position"), "{why}");
}
