//! Body tags (on a body, and in a file's `tags` map, through includes) and the declared `axes`
//! reach the model; bad ones are positioned errors; both survive the flat-file round trip.

mod common;

use bushkit_assembly::{Assembly, AssemblyFile};
use bushkit_model::{JointKind, ModelJoint, ModelPose};
use common::data;

fn top() -> Assembly {
    Assembly::from_file(data("tags/top.assembly.ron")).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn tags_come_from_bodies_and_maps_through_includes() {
    let a = top();
    let m = a.model();
    let tags = |name: &str| m.body(name).map(|b| b.tags.clone()).unwrap_or_default();
    // Body tag first, then the part's map, then the top file's map; a repeated tag kept once.
    assert_eq!(tags("left/mass"), ["moving", "part", "left side"]);
    assert_eq!(tags("right/mass"), ["moving", "part"]);
    let moving: Vec<&str> = m.tagged("moving").map(|b| b.name.as_str()).collect();
    assert_eq!(moving, ["left/mass", "right/mass"]);
}

#[test]
fn axes_are_normalised_and_only_the_top_files_apply() {
    let m = top().into_model();
    let axes = m.axes.expect("declared");
    assert_eq!(axes.up, [0.0, 0.0, 1.0]);
    assert_eq!(axes.forward, [1.0, 0.0, 0.0]);
    let part = Assembly::from_file(data("tags/part.assembly.ron")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(part.model().axes, None);
}

fn error_of(text: &str) -> String {
    match Assembly::from_str(text, "bad.ron") {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

const BODY: &str = r#"bodies: [Body(name: "mass", mass: 1.0, inertia: Principal(moments: (1, 1, 1)))],"#;

#[test]
fn unknown_tagged_body_is_a_positioned_error_with_a_hint() {
    let text = format!(
        "Assembly(\n  name: \"t\",\n  gravity: (0, 0, 0),\n  {BODY}\n  tags: {{ \"x\": [\"mas\"] }},\n)"
    );
    let e = error_of(&text);
    assert!(e.starts_with("bad.ron:5:"), "{e}");
    assert!(
        e.contains("tag `x`: unknown body `mas` (did you mean `mass`?)"),
        "{e}"
    );
}

#[test]
fn bad_axes_are_positioned_errors() {
    for (axes, what) in [
        ("Axes(up: (0, 0, 1), forward: (0, 1, 1))", "not perpendicular"),
        (
            "Axes(up: (0, 0, 0), forward: (1, 0, 0))",
            "`up` [0.0, 0.0, 0.0] is not a direction",
        ),
    ] {
        let text =
            format!("Assembly(\n  name: \"t\",\n  gravity: (0, 0, 0),\n  {BODY}\n  axes: Some({axes}),\n)");
        let e = error_of(&text);
        assert!(e.starts_with("bad.ron:5:"), "{e}");
        assert!(e.contains(what), "{e}");
    }
}

#[test]
fn tags_and_axes_survive_the_flat_file() {
    let m = top().into_model();
    let flat = AssemblyFile::from_model(&m).unwrap_or_else(|e| panic!("{e}"));
    let text = flat.to_ron_string().unwrap_or_else(|e| panic!("{e}"));
    let back = Assembly::from_str(&text, "flat.ron").unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(back.model().axes, m.axes);
    for b in &m.bodies {
        assert_eq!(
            back.model().body(&b.name).map(|x| &x.tags),
            Some(&b.tags),
            "{}",
            b.name
        );
    }
}

#[test]
fn a_models_joint_survives_the_flat_file_with_both_frames() {
    let mut m = top().into_model();
    // Both frames at the body origins although the bodies are 0.5 m apart: the joint frame is
    // not where the child rests, so `child_at` must be written for the frames to come back.
    let hinge = ModelJoint {
        name: "hinge".into(),
        kind: JointKind::Revolute {
            axis: [0.0, 1.0, 0.0],
            limits: None,
        },
        parent: "left/mass".into(),
        child: "right/mass".into(),
        parent_from_joint: ModelPose::IDENTITY,
        child_from_joint: ModelPose::IDENTITY,
        damping: 0.0,
        spring: None,
        source: "arm.urdf:12:3".into(),
    };
    m.joints.push(hinge.clone());
    let text = AssemblyFile::from_model(&m)
        .and_then(|f| f.to_ron_string())
        .unwrap_or_else(|e| panic!("{e}"));
    let back = Assembly::from_str(&text, "flat.ron").unwrap_or_else(|e| panic!("{e}\n{text}"));
    let j = back
        .model()
        .joint("hinge")
        .unwrap_or_else(|| panic!("no hinge in\n{text}"));
    assert_eq!(
        ModelJoint {
            source: hinge.source.clone(),
            ..j.clone()
        },
        hinge
    );
}
