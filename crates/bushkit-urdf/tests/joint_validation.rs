//! Bad joints in URDF, SDFormat and the model itself: each an error naming the joint (and its
//! `file:line:col` when there is a file), never a panic or a silent repair.

use bushkit_model::{JointKind, JointSpring, Model, ModelBody, ModelJoint, ModelPose};
use bushkit_urdf::{import_sdf_str, import_urdf_str};

fn link(name: &str) -> String {
    format!(
        r#"<link name="{name}"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>"#
    )
}

fn urdf(joints: &str) -> String {
    format!(
        "<robot name=\"r\">\n{}\n{}\n{}\n{joints}\n</robot>",
        link("a"),
        link("b"),
        link("c")
    )
}

fn urdf_err(joints: &str) -> String {
    match import_urdf_str(&urdf(joints), "bad.urdf") {
        Ok(i) => panic!("accepted: {:#?}", i.model.joints),
        Err(e) => e.to_string(),
    }
}

fn rev(name: &str, parent: &str, child: &str) -> String {
    format!(
        r#"<joint name="{name}" type="continuous"><parent link="{parent}"/><child link="{child}"/><axis xyz="0 0 1"/></joint>"#
    )
}

fn sdf(body: &str) -> String {
    format!(
        r#"<sdf version="1.9">
<model name="m">
<link name="a"><inertial><mass>1</mass></inertial></link>
<link name="b"><inertial><mass>1</mass></inertial></link>
<link name="c"><inertial><mass>1</mass></inertial></link>
{body}
</model>
</sdf>"#
    )
}

fn sdf_err(body: &str) -> String {
    match import_sdf_str(&sdf(body), "bad.sdf") {
        Ok(i) => panic!("accepted: {:#?}", i.model.joints),
        Err(e) => e.to_string(),
    }
}

fn sdf_joint(name: &str, kind: &str, parent: &str, child: &str, axis: &str) -> String {
    format!(
        "<joint name=\"{name}\" type=\"{kind}\"><parent>{parent}</parent><child>{child}</child>{axis}</joint>"
    )
}

#[test]
fn a_joint_loop_names_its_joints_and_suggests_a_bushing() {
    // a → b → c → a: the third joint closes the loop (line 5 of the file).
    let e = urdf_err(&[rev("ab", "a", "b"), rev("bc", "b", "c"), rev("ca", "c", "a")].join("\n"));
    assert!(
        e.starts_with("bad.urdf:7:1: joint `ca`: joints `bc`, `ab`, `ca` form a loop:"),
        "{e}"
    );
    assert!(e.contains("bushing"), "{e}");
    // Through the ground: world → a, world → b, a → b.
    let e = urdf_err(
        &[
            rev("wa", "world", "a"),
            rev("wb", "world", "b"),
            rev("ab", "a", "b"),
        ]
        .join("\n"),
    );
    assert!(
        e.contains("joint `ab`: joints `wa`, `wb`, `ab` form a loop through the ground"),
        "{e}"
    );
    // The same in SDFormat.
    let axis = "<axis><xyz>0 0 1</xyz></axis>";
    let e = sdf_err(
        &[
            sdf_joint("wa", "revolute", "world", "a", axis),
            sdf_joint("ab", "revolute", "a", "b", axis),
            sdf_joint("wb", "revolute", "world", "b", axis),
        ]
        .join("\n"),
    );
    assert!(
        e.starts_with("bad.sdf:8:1: joint `wb`: joints `wa`, `ab`, `wb` form a loop through the ground"),
        "{e}"
    );
}

#[test]
fn a_zero_axis_is_named() {
    let e = urdf_err(
        r#"<joint name="z" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/><limit lower="0" upper="1"/></joint>"#,
    );
    assert!(
        e.contains("<joint> `z`: <axis xyz> [0.0, 0.0, 0.0] is not a direction"),
        "{e}"
    );
    let e = sdf_err(&sdf_joint(
        "z",
        "prismatic",
        "a",
        "b",
        "<axis><xyz>0 0 0</xyz></axis>",
    ));
    assert!(
        e.starts_with("bad.sdf:6:1: joint `z`: the axis [0.0, 0.0, 0.0] is not a direction"),
        "{e}"
    );
}

#[test]
fn lower_above_upper_is_named() {
    let e = urdf_err(
        r#"<joint name="lim" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="1 0 0"/><limit lower="0.3" upper="0.1"/></joint>"#,
    );
    assert!(
        e.contains("<joint> `lim`: prismatic limits: lower 0.3 > upper 0.1"),
        "{e}"
    );
    let axis = "<axis><xyz>1 0 0</xyz><limit><lower>2</lower><upper>-2</upper></limit></axis>";
    let e = sdf_err(&sdf_joint("lim", "revolute", "a", "b", axis));
    assert!(e.contains("joint `lim`: limits: lower 2 > upper -2"), "{e}");
}

#[test]
fn a_spring_on_a_fixed_or_ball_joint_is_named() {
    let dynamics = "<axis><xyz>0 0 1</xyz><dynamics><spring_stiffness>5</spring_stiffness></dynamics></axis>";
    for kind in ["fixed", "ball"] {
        let e = sdf_err(&sdf_joint("s", kind, "a", "b", dynamics));
        assert!(
            e.starts_with(&format!(
                "bad.sdf:6:1: joint `s`: a {kind} joint has no single coordinate for a spring"
            )),
            "{e}"
        );
    }
}

#[test]
fn a_joint_between_a_body_and_itself_is_named() {
    let e = urdf_err(&rev("self", "a", "a"));
    assert!(
        e.contains("<joint> `self`: parent and child are the same link"),
        "{e}"
    );
    let e = sdf_err(&sdf_joint(
        "self",
        "revolute",
        "b",
        "b",
        "<axis><xyz>0 0 1</xyz></axis>",
    ));
    assert!(
        e.contains("joint `self`: parent and child are the same link `b`"),
        "{e}"
    );
}

/// A model of three free bodies for the model-level checks.
fn model(joints: Vec<ModelJoint>) -> Model {
    let mut m = Model::new("m");
    for n in ["a", "b", "c"] {
        m.bodies.push(ModelBody::new(
            n,
            1.0,
            [[0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]],
        ));
    }
    m.joints = joints;
    m
}

fn joint(name: &str, kind: JointKind, parent: &str, child: &str) -> ModelJoint {
    ModelJoint {
        name: name.into(),
        kind,
        parent: parent.into(),
        child: child.into(),
        parent_from_joint: ModelPose::IDENTITY,
        child_from_joint: ModelPose::IDENTITY,
        damping: 0.0,
        spring: None,
        source: format!("m.ron:{}:3", name.len()),
    }
}

fn hinge(axis: [f64; 3], limits: Option<[f64; 2]>) -> JointKind {
    JointKind::Revolute { axis, limits }
}

fn model_err(joints: Vec<ModelJoint>) -> String {
    let m = model(joints);
    let e = m.validate_joints().expect_err("rejected");
    // Model::build runs the same checks.
    assert_eq!(m.build().err().map(|b| b.to_string()), Some(e.to_string()));
    e.to_string()
}

#[test]
fn the_model_checks_every_joint_whatever_the_front_end() {
    let z = [0.0, 0.0, 1.0];
    let e = model_err(vec![
        joint("ab", hinge(z, None), "a", "b"),
        joint("bc", hinge(z, None), "b", "c"),
        joint("ca", hinge(z, None), "c", "a"),
    ]);
    assert!(
        e.starts_with("m.ron:2:3: joint `ca`: joints `bc`, `ab`, `ca` form a loop"),
        "{e}"
    );
    let e = model_err(vec![joint("zero", hinge([0.0; 3], None), "a", "b")]);
    assert!(
        e.contains("joint `zero`: the axis [0.0, 0.0, 0.0] is not a direction"),
        "{e}"
    );
    let e = model_err(vec![joint("nan", hinge([f64::NAN, 0.0, 1.0], None), "a", "b")]);
    assert!(e.contains("joint `nan`: the axis"), "{e}");
    let e = model_err(vec![joint("long", hinge([0.0, 0.0, 2.0], None), "a", "b")]);
    assert!(
        e.contains("joint `long`: the axis [0.0, 0.0, 2.0] has length 2, not 1"),
        "{e}"
    );
    let e = model_err(vec![joint("lim", hinge(z, Some([1.0, -1.0])), "a", "b")]);
    assert!(e.contains("joint `lim`: limits: lower 1 > upper -1"), "{e}");
    for kind in [JointKind::Fixed, JointKind::Spherical] {
        let mut j = joint("spr", kind, "a", "b");
        j.spring = Some(JointSpring {
            stiffness: 3.0,
            reference: 0.0,
        });
        let e = model_err(vec![j]);
        assert!(
            e.contains(&format!(
                "joint `spr`: a {} joint has no single coordinate for a spring",
                kind.label()
            )),
            "{e}"
        );
    }
    let mut j = joint("neg", hinge(z, None), "a", "b");
    j.spring = Some(JointSpring {
        stiffness: -3.0,
        reference: 0.0,
    });
    assert!(model_err(vec![j]).contains("joint `neg`: spring stiffness -3 must be finite and ≥ 0"));
    let mut j = joint("damp", JointKind::Fixed, "a", "b");
    j.damping = 0.5;
    assert!(model_err(vec![j]).contains("joint `damp`: a fixed joint has no single coordinate for a damper"));
    let e = model_err(vec![joint("self", hinge(z, None), "b", "b")]);
    assert!(
        e.contains("joint `self`: parent and child are the same body `b`"),
        "{e}"
    );
    let e = model_err(vec![joint("u", hinge(z, None), "a", "bb")]);
    assert!(
        e.contains("joint `u`: unknown body `bb` (did you mean `b`?)"),
        "{e}"
    );
    let e = model_err(vec![joint("g", hinge(z, None), "a", "ground")]);
    assert!(
        e.contains("joint `g`: the ground cannot be a joint's child"),
        "{e}"
    );
    let e = model_err(vec![
        joint("d", hinge(z, None), "a", "b"),
        joint("d", hinge(z, None), "a", "c"),
    ]);
    assert!(e.contains("joint `d`: duplicate joint name"), "{e}");
    // Two parents without a loop: a → c and b → c with a and b free.
    let e = model_err(vec![
        joint("ac", hinge(z, None), "a", "c"),
        joint("bc", hinge(z, None), "b", "c"),
    ]);
    assert!(
        e.contains("joint `bc`: body `c` is already the child of joint `ac` (m.ron:2:3)"),
        "{e}"
    );
    // And a valid tree passes.
    let ok = model(vec![
        joint("ab", hinge(z, Some([-1.0, 1.0])), "ground", "a"),
        joint("bc", hinge(z, None), "a", "b"),
    ]);
    assert_eq!(ok.validate_joints(), Ok(()));
}

#[test]
fn drakes_urdf_ball_joint_is_read_and_its_other_custom_joints_are_named() {
    // Drake's URDF ball joint is <drake:joint type="ball"> (its `<joint type="ball">` is refused).
    let ball = r#"<drake:joint name="shoulder" type="ball"><origin xyz="0 0 0.2"/><parent link="a"/><child link="b"/></drake:joint>"#;
    let imp = import_urdf_str(&urdf(ball), "ball.urdf").expect("imports");
    let j = imp.model.joint("shoulder").expect("shoulder");
    assert_eq!(
        (j.kind, j.parent.as_str(), j.child.as_str()),
        (JointKind::Spherical, "a", "b")
    );
    assert_eq!(j.parent_from_joint.translation, [0.0, 0.0, 0.2]);
    assert!(j.source.starts_with("ball.urdf:5:"), "{}", j.source);
    // The child is posed by the joint: 0.2 m above a (at the origin, a root).
    assert_eq!(
        imp.model.body("b").expect("b").assembly_from_body.translation,
        [0.0, 0.0, 0.2]
    );
    let planar = r#"<drake:joint name="p" type="planar"><parent link="a"/><child link="b"/></drake:joint>"#;
    let e = urdf_err(planar);
    assert!(
        e.starts_with("bad.urdf:5: <drake:joint> `p`: joint type `planar` is not supported"),
        "{e}"
    );
}
