//! `assets/urdf/arm_on_mount.urdf` builds a world with colliders, a compliant mount and two
//! revolute joints that hold: after 0.5 s swinging under gravity each child's joint anchor is
//! within 1e-3 m of its parent's and the child has turned about the joint axis only.

use bushkit_urdf::{Imported, JointKind, import_urdf_file};
use rapier3d_f64::glamx::glam::DVec3;

fn asset() -> Imported {
    import_urdf_file(format!(
        "{}/../../assets/urdf/arm_on_mount.urdf",
        env!("CARGO_MANIFEST_DIR")
    ))
    .expect("import")
}

#[test]
fn imports_joints_with_axes_and_limits() {
    let imp = asset();
    let names: Vec<_> = imp.model.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["shoulder", "elbow"]);
    let shoulder = &imp.model.joints[0];
    assert_eq!(
        (shoulder.parent.as_str(), shoulder.child.as_str()),
        ("base", "link1")
    );
    assert_eq!(
        shoulder.kind,
        JointKind::Revolute {
            axis: [0.0, 1.0, 0.0],
            limits: Some([-1.2, 1.2])
        }
    );
    assert_eq!(shoulder.parent_from_joint.translation, [0.0, 0.0, 0.05]);
    assert_eq!(shoulder.child_from_joint.translation, [0.0; 3]);
    assert_eq!(
        imp.model.joints[1].kind,
        JointKind::Revolute {
            axis: [0.0, 1.0, 0.0],
            limits: Some([-2.0, 2.0])
        }
    );
    // The link1 pose is the shoulder origin: 0.05 above the base, tilted 0.3 rad about y.
    let link1 = imp.model.body("link1").expect("link1");
    let t = link1.assembly_from_body.translation;
    assert!((t[2] - 0.35).abs() < 1e-15 && t[0].abs() < 1e-15);
    assert!((link1.assembly_from_body.rpy()[1] - 0.3).abs() < 1e-15);
    // Offset collision boxes are extra colliders; the base's centred box is its shape.
    assert!(imp.model.body("base").is_some_and(|b| b.collider));
    assert_eq!(imp.colliders.len(), 2);
    let mount = imp.model.bushing("mount").expect("mount");
    assert_eq!((mount.body_a.as_str(), mount.body_c.as_str()), ("ground", "base"));
    assert_eq!(mount.body_a_from_frame_a.translation, [0.0, 0.0, 0.25]);
    // Only the aggregated effort/velocity note.
    assert_eq!(imp.warnings.len(), 1, "{:?}", imp.warnings);
    assert!(
        imp.warnings[0].contains("`shoulder`, `elbow`"),
        "{}",
        imp.warnings[0]
    );
}

#[test]
fn revolute_joints_hold_while_the_arm_swings() {
    let imp = asset();
    let (mut world, handles) = imp.build().expect("build");
    assert_eq!(world.physics.colliders.len(), 3);
    assert_eq!(world.physics.impulse_joints.len(), 2);
    world.set_dt(1e-4);
    let body = |n: &str| handles.body(n).expect("body");
    let mut swing: f64 = 0.0;
    let mut worst_gap: f64 = 0.0;
    let mut worst_off_axis: f64 = 0.0;
    for step in 0..5000 {
        world.step().expect("step");
        if step % 50 != 49 {
            continue;
        }
        for j in &imp.model.joints {
            let JointKind::Revolute { axis, .. } = j.kind else {
                panic!("{}", j.name);
            };
            let p = *world.body(body(&j.parent)).expect("parent").position();
            let c = *world.body(body(&j.child)).expect("child").position();
            let fp = p * j.parent_from_joint.to_pose();
            let fc = c * j.child_from_joint.to_pose();
            worst_gap = worst_gap.max((fp.translation - fc.translation).length());
            // Rotation of the child's joint frame relative to the parent's, in the joint frame.
            let rel = (fp.rotation.inverse() * fc.rotation).to_scaled_axis();
            let a = DVec3::from_array(axis);
            worst_off_axis = worst_off_axis.max((rel - a * rel.dot(a)).length());
            if j.name == "shoulder" {
                swing = swing.max(rel.dot(a).abs());
            }
        }
    }
    assert!(
        swing > 0.5,
        "the arm should swing under gravity (max shoulder angle {swing} rad)"
    );
    assert!(swing < 1.2 + 0.05, "the shoulder limit holds ({swing} rad)");
    assert!(worst_gap < 1e-3, "joint anchors drift apart by {worst_gap} m");
    assert!(worst_off_axis < 1e-3, "off-axis rotation {worst_off_axis} rad");
    println!(
        "max shoulder angle {swing:.3} rad, worst anchor gap {worst_gap:.2e} m, off-axis {worst_off_axis:.2e} rad"
    );
}
