//! Joints in the RON format: every kind resolves to the model joint the file describes (axes
//! normalised by hand, poses composed by hand), parameters reach joints, includes prefix and
//! place them, the model's joints are written back by `AssemblyFile::from_model`, and each bad
//! joint is an error naming it at its `line:col`.

mod common;

use std::f64::consts::FRAC_1_SQRT_2;

use bushkit_assembly::{Assembly, AssemblyFile, JointKind, Model, ModelJoint, ModelPose};
use bushkit_model::JointSpring;
use common::{at, data, expect_error, load_err, mutate};

/// A five-joint arm: every kind, parameters in limits, damping and spring, the upper arm yawed
/// 90° so that the later offsets turn with it. Bodies are posed where the joints at zero put
/// them, except the hand, whose `child_at` is given.
const ARM: &str = r#"Assembly(
    name: "arm",
    gravity: (0, 0, -9.81),
    parameters: { "lim": 1.5, "k_shoulder": 2.0, "c": 0.1, "yaw": "pi / 2" },
    bodies: [
        Body(name: "base", mass: 5, inertia: Principal(moments: (0.1, 0.1, 0.1)), pose: (xyz: (0, 0, 0.1))),
        Body(name: "upper_arm", mass: 2, inertia: Principal(moments: (0.02, 0.02, 0.01)), pose: (xyz: (0, 0, 0.3), rpy: (0, 0, "yaw"))),
        Body(name: "forearm", mass: 1, inertia: Principal(moments: (0.01, 0.01, 0.005)), pose: (xyz: (0, 0.25, 0.3), rpy: (0, 0, "yaw"))),
        Body(name: "slider", mass: 0.5, inertia: Principal(moments: (0.001, 0.001, 0.001)), pose: (xyz: (0, 0.45, 0.3), rpy: (0, 0, "yaw"))),
        Body(name: "hand", mass: 0.2, inertia: Principal(moments: (0.0005, 0.0005, 0.0005)), pose: (xyz: (0, 0.51, 0.3), rpy: (0, 0, "yaw"))),
    ],
    joints: [
        Joint(name: "mount", kind: Fixed, parent: "ground", child: "base", at: (xyz: (0, 0, 0.1))),
        Joint(
            name: "shoulder",
            kind: Revolute(axis: (0, 0, 2), limits: ("-lim", "lim")),
            parent: "base", child: "upper_arm",
            at: (xyz: (0, 0, 0.2), rpy: (0, 0, "yaw")),
            damping: "c",
            spring: (stiffness: "k_shoulder", reference: 0.3),
        ),
        Joint(name: "elbow", kind: Continuous(axis: (1, 1, 0)), parent: "upper_arm", child: "forearm", at: (xyz: (0.25, 0, 0)), damping: 0.05),
        Joint(
            name: "slide",
            kind: Prismatic(axis: (0, 1, 0), limits: (-0.1, 0.2)),
            parent: "forearm", child: "slider",
            at: (xyz: (0.2, 0, 0)),
            damping: 4,
            spring: (stiffness: 300, reference: -0.02),
        ),
        Joint(name: "wrist", kind: Ball, parent: "slider", child: "hand", at: (xyz: (0.05, 0, 0)), child_at: (xyz: (-0.01, 0, 0))),
    ],
)"#;

fn load(src: &str) -> Assembly {
    Assembly::from_str(src, "arm.ron").unwrap_or_else(|e| panic!("{e}"))
}

fn joint<'a>(m: &'a Model, name: &str) -> &'a ModelJoint {
    m.joint(name).unwrap_or_else(|| panic!("no joint `{name}`"))
}

/// `|a − b| ≤ tol` entry by entry.
fn close<const N: usize>(a: [f64; N], b: [f64; N], tol: f64) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

/// A pose equal to (translation, quaternion) within `tol` (q and −q are the same rotation).
fn assert_pose(what: &str, p: &ModelPose, t: [f64; 3], q: [f64; 4], tol: f64) {
    let minus = q.map(|x| -x);
    assert!(
        close(p.translation, t, tol) && (close(p.rotation, q, tol) || close(p.rotation, minus, tol)),
        "{what}: {p:?}, expected {t:?} {q:?}"
    );
}

const ID_Q: [f64; 4] = [0.0, 0.0, 0.0, 1.0];

#[test]
fn every_kind_resolves_to_the_files_values() {
    let a = load(ARM);
    assert!(a.warnings().is_empty(), "{:?}", a.warnings());
    let m = a.model();
    let names: Vec<_> = m.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["mount", "shoulder", "elbow", "slide", "wrist"]);
    // A yaw of π/2 is the quaternion (0, 0, sin π/4, cos π/4).
    let yaw_q = [0.0, 0.0, FRAC_1_SQRT_2, FRAC_1_SQRT_2];

    let mount = joint(m, "mount");
    assert_eq!(mount.kind, JointKind::Fixed);
    assert_eq!((mount.parent.as_str(), mount.child.as_str()), ("ground", "base"));
    assert_pose(
        "mount J in ground",
        &mount.parent_from_joint,
        [0.0, 0.0, 0.1],
        ID_Q,
        0.0,
    );
    assert_pose("mount J in base", &mount.child_from_joint, [0.0; 3], ID_Q, 1e-15);
    assert_eq!((mount.damping, mount.spring), (0.0, None));
    assert_eq!(mount.source, "arm.ron:13:21");

    let shoulder = joint(m, "shoulder");
    // Axis (0, 0, 2) normalised; limits ±lim; damping c; spring (k_shoulder, 0.3).
    assert_eq!(
        shoulder.kind,
        JointKind::Revolute {
            axis: [0.0, 0.0, 1.0],
            limits: Some([-1.5, 1.5])
        }
    );
    assert_eq!(shoulder.damping, 0.1);
    assert_eq!(
        shoulder.spring,
        Some(JointSpring {
            stiffness: 2.0,
            reference: 0.3
        })
    );
    assert_pose(
        "shoulder J in base",
        &shoulder.parent_from_joint,
        [0.0, 0.0, 0.2],
        yaw_q,
        1e-15,
    );
    // The upper arm is where the shoulder at zero puts it: J is its frame.
    assert_pose(
        "shoulder J in upper_arm",
        &shoulder.child_from_joint,
        [0.0; 3],
        ID_Q,
        1e-15,
    );

    let elbow = joint(m, "elbow");
    // (1, 1, 0)/√2; continuous = revolute without limits.
    match elbow.kind {
        JointKind::Revolute { axis, limits: None } => assert!(
            close(axis, [FRAC_1_SQRT_2, FRAC_1_SQRT_2, 0.0], 1e-16 * 2.0),
            "{axis:?}"
        ),
        k => panic!("elbow: {k:?}"),
    }
    assert_eq!(elbow.kind.label(), "continuous");
    assert_eq!((elbow.damping, elbow.spring), (0.05, None));
    assert_pose(
        "elbow J in upper_arm",
        &elbow.parent_from_joint,
        [0.25, 0.0, 0.0],
        ID_Q,
        0.0,
    );
    // The forearm sits at upper_arm · (0.25, 0, 0) = (0, 0.3, 0) + Rz(π/2)(0.25, 0, 0).
    assert_pose(
        "elbow J in forearm",
        &elbow.child_from_joint,
        [0.0; 3],
        ID_Q,
        1e-15,
    );

    let slide = joint(m, "slide");
    assert_eq!(
        slide.kind,
        JointKind::Prismatic {
            axis: [0.0, 1.0, 0.0],
            limits: Some([-0.1, 0.2])
        }
    );
    assert_eq!(slide.damping, 4.0);
    assert_eq!(
        slide.spring,
        Some(JointSpring {
            stiffness: 300.0,
            reference: -0.02
        })
    );
    assert_pose(
        "slide J in slider",
        &slide.child_from_joint,
        [0.0; 3],
        ID_Q,
        1e-15,
    );

    let wrist = joint(m, "wrist");
    assert_eq!(wrist.kind, JointKind::Spherical);
    assert_pose(
        "wrist J in slider",
        &wrist.parent_from_joint,
        [0.05, 0.0, 0.0],
        ID_Q,
        0.0,
    );
    assert_pose(
        "wrist J in hand",
        &wrist.child_from_joint,
        [-0.01, 0.0, 0.0],
        ID_Q,
        0.0,
    );

    // Model::build makes one rapier impulse joint per model joint, between the named bodies.
    let built = a.build().unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(built.world.physics.impulse_joints.len(), 5);
    let h = built
        .handles
        .joint("elbow")
        .unwrap_or_else(|| panic!("no elbow handle"));
    let j = built
        .world
        .physics
        .impulse_joints
        .get(h)
        .unwrap_or_else(|| panic!("no elbow joint"));
    assert_eq!(Some(j.body1()), built.handles.body("upper_arm"));
    assert_eq!(Some(j.body2()), built.handles.body("forearm"));
}

#[test]
fn default_child_frame_is_where_the_child_rests() {
    // J is 0.3 m along x from the ground origin, rotated 90° about z; the child is 0.5 m along x,
    // unrotated, so J in the child's frame is (−0.2, 0, 0) with the same 90° rotation.
    let src = r#"Assembly(
    name: "offset",
    gravity: (0, 0, 0),
    bodies: [Body(name: "b", mass: 1, inertia: Principal(moments: (0.01, 0.01, 0.01)), pose: (xyz: (0.5, 0, 0)))],
    joints: [Joint(name: "hinge", kind: Continuous(axis: (0, 1, 0)), parent: "ground", child: "b", at: (xyz: (0.3, 0, 0), rpy: (0, 0, "pi / 2")))],
)"#;
    let a = load(src);
    let j = joint(a.model(), "hinge");
    let q = [0.0, 0.0, FRAC_1_SQRT_2, FRAC_1_SQRT_2];
    assert_pose("J in ground", &j.parent_from_joint, [0.3, 0.0, 0.0], q, 1e-15);
    assert_pose("J in b", &j.child_from_joint, [-0.2, 0.0, 0.0], q, 1e-15);
}

#[test]
fn parameters_reach_joints_and_bad_values_change_nothing() {
    let mut a = load(ARM);
    a.set_parameter("lim", 0.5).unwrap_or_else(|e| panic!("{e}"));
    a.set_parameter("k_shoulder", 7.5)
        .unwrap_or_else(|e| panic!("{e}"));
    let s = joint(a.model(), "shoulder");
    assert_eq!(
        s.kind,
        JointKind::Revolute {
            axis: [0.0, 0.0, 1.0],
            limits: Some([-0.5, 0.5])
        }
    );
    assert_eq!(s.spring.map(|s| s.stiffness), Some(7.5));
    // lim = −1 makes lower 1 > upper −1: refused at the limits, the model keeps ±0.5.
    let e = a.set_parameter("lim", -1.0).expect_err("lower > upper");
    expect_error(
        &e,
        "arm.ron",
        at(ARM, r#"("-lim", "lim")"#),
        &["joint `shoulder`", "limits: lower 1 rad > upper -1 rad"],
    );
    assert_eq!(
        joint(a.model(), "shoulder").kind,
        JointKind::Revolute {
            axis: [0.0, 0.0, 1.0],
            limits: Some([-0.5, 0.5])
        }
    );
    let e = a.set_parameter("c", -0.2).expect_err("negative damping");
    let (line, col) = at(ARM, r#"damping: "c""#);
    expect_error(
        &e,
        "arm.ron",
        (line, col + "damping: ".len()),
        &["joint `shoulder`", "damping must be ≥ 0 N·m·s/rad, got -0.2"],
    );
}

#[test]
fn included_joints_are_prefixed_and_placed() {
    // arm.assembly.ron: a link hinged to its file's ground at (0, 0.2, 0). Included with prefix
    // `left/` at (1, 0, 0) on the torso at (0, 0, 1): J is at (1, 0.2, 0) in the assembly frame,
    // (1, 0.2, −1) in the torso's frame; the link (at (0, 0.5, 0) in the arm file, so at
    // (1, 0.5, 0)) holds J at (0, −0.3, 0).
    let top = r#"Assembly(
    name: "two arms",
    gravity: (0, 0, -9.81),
    includes: [
        Include(file: "arm.assembly.ron", prefix: "left/", pose: (xyz: (1, 0, 0)), ground: "torso", overrides: { "k": 5 }),
        Include(file: "arm.assembly.ron", prefix: "right/", pose: (xyz: (-1, 0, 0))),
    ],
    bodies: [Body(name: "torso", mass: 10, inertia: Principal(moments: (1, 1, 1)), pose: (xyz: (0, 0, 1)), fixed: true)],
    joints: [Joint(name: "neck", kind: Fixed, parent: "torso", child: "left/link", at: (xyz: (1, 0.5, -1)))],
)"#;
    let path = data("joints/top.assembly.ron");
    let origin = path.display().to_string();
    let err = Assembly::from_str(top, &origin).expect_err("a loop through the torso");
    expect_error(
        &err,
        &origin,
        at(top, r#""neck""#),
        &["joint `neck` closes a loop of joints (`torso` -> `left/link` -> `torso`) with `left/hinge` ("],
    );
    let top = top.replace(
        r#"    joints: [Joint(name: "neck", kind: Fixed, parent: "torso", child: "left/link", at: (xyz: (1, 0.5, -1)))],
"#,
        "",
    );
    let a = Assembly::from_str(&top, &path.display().to_string()).unwrap_or_else(|e| panic!("{e}"));
    let m = a.model();
    let names: Vec<_> = m.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["left/hinge", "right/hinge"]);
    let left = joint(m, "left/hinge");
    assert_eq!(
        (left.parent.as_str(), left.child.as_str()),
        ("torso", "left/link")
    );
    assert_pose(
        "left J in torso",
        &left.parent_from_joint,
        [1.0, 0.2, -1.0],
        ID_Q,
        1e-15,
    );
    assert_pose(
        "left J in link",
        &left.child_from_joint,
        [0.0, -0.3, 0.0],
        ID_Q,
        1e-15,
    );
    // The override k = 5 reaches the included joint's spring; the right arm keeps k = 2.
    assert_eq!(left.spring.map(|s| s.stiffness), Some(5.0));
    let right = joint(m, "right/hinge");
    assert_eq!(
        (right.parent.as_str(), right.child.as_str()),
        ("ground", "right/link")
    );
    assert_pose(
        "right J in ground",
        &right.parent_from_joint,
        [-1.0, 0.2, 0.0],
        ID_Q,
        1e-15,
    );
    assert_eq!(right.spring.map(|s| s.stiffness), Some(2.0));
    assert!(
        right.source.ends_with("arm.assembly.ron:8:21"),
        "{}",
        right.source
    );
}

#[test]
fn model_joints_are_written_back() {
    let a = load(ARM);
    let flat = AssemblyFile::from_model(a.model()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(flat.joints.len(), 5);
    let text = flat.to_ron_string().unwrap_or_else(|e| panic!("{e}"));
    assert!(text.contains("kind: Continuous("), "{text}");
    let back = Assembly::from_str(&text, "flat.ron").unwrap_or_else(|e| panic!("{e}\n{text}"));
    for (j, k) in a.model().joints.iter().zip(&back.model().joints) {
        assert_eq!((&j.name, &j.parent, &j.child), (&k.name, &k.parent, &k.child));
        assert_eq!(
            (j.kind, j.damping, j.spring),
            (k.kind, k.damping, k.spring),
            "{}",
            j.name
        );
        for (p, q) in [
            (&j.parent_from_joint, &k.parent_from_joint),
            (&j.child_from_joint, &k.child_from_joint),
        ] {
            assert_pose(&j.name, q, p.translation, p.rotation, 1e-15);
        }
    }
    // A one-sided limit (URDF may give one) has no RON form: refused, naming the joint.
    let mut m = a.model().clone();
    if let Some(j) = m.joints.iter_mut().find(|j| j.name == "slide") {
        j.kind = JointKind::Prismatic {
            axis: [0.0, 1.0, 0.0],
            limits: Some([-0.1, f64::INFINITY]),
        };
        j.source = "arm.urdf:9:3".into();
    }
    let e = AssemblyFile::from_model(&m).expect_err("one-sided").to_string();
    assert_eq!(
        e,
        "arm.urdf:9:3: error: joint `slide` (prismatic): limits [-0.1, inf] are one-sided; \
         the assembly format holds two finite limits or none"
    );
}

/// Three bodies on a chain of three joints; the bad inputs below change one thing each.
const CHAIN: &str = r#"Assembly(
    name: "chain",
    gravity: (0, 0, -9.81),
    bodies: [
        Body(name: "a", mass: 1, inertia: Principal(moments: (0.01, 0.01, 0.01))),
        Body(name: "b", mass: 1, inertia: Principal(moments: (0.01, 0.01, 0.01))),
        Body(name: "c", mass: 1, inertia: Principal(moments: (0.01, 0.01, 0.01))),
    ],
    joints: [
        Joint(name: "j1", kind: Revolute(axis: (0, 0, 1), limits: (-1, 1)), parent: "ground", child: "a"),
        Joint(name: "j2", kind: Prismatic(axis: (1, 0, 0)), parent: "a", child: "b"),
        Joint(name: "j3", kind: Ball, parent: "b", child: "c"),
    ],
)"#;

#[test]
fn the_chain_loads() {
    let a = Assembly::from_str(CHAIN, "rule.ron").unwrap_or_else(|e| panic!("{e}"));
    assert!(a.warnings().is_empty(), "{:?}", a.warnings());
    assert_eq!(a.model().joints.len(), 3);
}

#[test]
fn a_loop_of_joints_is_refused_with_a_bushing_suggested() {
    let src = mutate(
        CHAIN,
        "    ],\n)",
        "        Joint(name: \"j4\", kind: Fixed, parent: \"c\", child: \"a\"),\n    ],\n)",
    );
    let e = load_err(&src);
    let d = expect_error(
        &e,
        "rule.ron",
        at(&src, "\"j4\""),
        &[
            "joint `j4` closes a loop of joints (`c` -> `b` -> `a` -> `c`) with `j3` (rule.ron:12:21), `j2` (rule.ron:11:21)",
            "replace one joint of the loop by a stiff bushing",
        ],
    );
    assert_eq!(e.errors().count(), 1, "{e}");
    assert_eq!(d.line, 13);
    // Through the ground: ground -> a -> b -> c, closed by a second joint from the ground.
    let src = mutate(
        CHAIN,
        "    ],\n)",
        "        Joint(name: \"j4\", kind: Fixed, parent: \"ground\", child: \"c\"),\n    ],\n)",
    );
    let e = load_err(&src);
    expect_error(
        &e,
        "rule.ron",
        at(&src, "\"j4\""),
        &["closes a loop of joints (`ground` -> `a` -> `b` -> `c` -> `ground`) with `j1`"],
    );
}

#[test]
fn bad_joints_are_errors_at_their_positions() {
    let cases: [(&str, &str, &str, &[&str]); 10] = [
        (
            "axis: (1, 0, 0)",
            "axis: (0, 0, 0)",
            "(0, 0, 0)",
            &["joint `j2`: axis (0, 0, 0) is not a direction (its length is zero)"],
        ),
        (
            "limits: (-1, 1)",
            "limits: (1, -1)",
            "(1, -1)",
            &["joint `j1`: limits: lower 1 rad > upper -1 rad"],
        ),
        (
            "kind: Ball,",
            "kind: Fixed, spring: (stiffness: 10),",
            "(stiffness: 10)",
            &["joint `j3`: a fixed joint has no coordinate for a spring"],
        ),
        (
            "kind: Ball,",
            "kind: Fixed, damping: 0.5,",
            "0.5",
            &["joint `j3`: a fixed joint has nothing to damp, damping must be 0, got 0.5"],
        ),
        (
            r#"parent: "b", child: "c""#,
            r#"parent: "c", child: "c""#,
            r#""c"),"#,
            &["joint `j3`: `parent` and `child` are the same body `c`; a joint joins two bodies"],
        ),
        (
            r#"parent: "a", child: "b""#,
            r#"parent: "a", child: "bb""#,
            r#""bb""#,
            &["joint `j2`: `child`: unknown body `bb` (did you mean `b`?)"],
        ),
        (
            r#"parent: "ground", child: "a""#,
            r#"parent: "a", child: "ground""#,
            r#""ground""#,
            &["joint `j1`: `child` is the ground; the ground can only be a parent"],
        ),
        (
            r#"name: "j3""#,
            r#"name: "j2""#,
            r#""j2", kind: Ball"#,
            &["duplicate joint `j2` (first defined at rule.ron:11:21)"],
        ),
        (
            r#"parent: "b", child: "c""#,
            r#"parent: "b", child: "a""#,
            r#""j3""#,
            &["joint `j3` closes a loop of joints (`b` -> `a` -> `b`) with `j2`"],
        ),
        (
            "kind: Prismatic(axis: (1, 0, 0))",
            "kind: Prismatic(axis: (1, 0, 0)), spring: (stiffness: -3)",
            "-3",
            &["joint `j2`: spring stiffness must be ≥ 0 N/m, got -3"],
        ),
    ];
    for (from, to, needle, parts) in cases {
        let src = mutate(CHAIN, from, to);
        let e = load_err(&src);
        expect_error(&e, "rule.ron", at(&src, needle), parts);
    }
}

#[test]
fn a_second_parent_is_refused() {
    // e is the child of d (which no joint holds) and then of the ground: no loop (d and the
    // ground were not connected), but e would have two parent joints.
    let src = mutate(
        CHAIN,
        "    ],\n    joints",
        "        Body(name: \"d\", mass: 1, inertia: Principal(moments: (0.01, 0.01, 0.01))),\n        Body(name: \"e\", mass: 1, inertia: Principal(moments: (0.01, 0.01, 0.01))),\n    ],\n    joints",
    );
    let src = mutate(
        &src,
        "    ],\n)",
        "        Joint(name: \"j4\", kind: Fixed, parent: \"d\", child: \"e\"),\n        Joint(name: \"j5\", kind: Fixed, parent: \"ground\", child: \"e\"),\n    ],\n)",
    );
    let e = load_err(&src);
    expect_error(
        &e,
        "rule.ron",
        at(&src, "\"j5\""),
        &[
            "joint `j5`: body `e` is already the child of joint `j4` (rule.ron:15:21); a body has one parent joint",
        ],
    );
}

/// A bob 0.5 m below a pivot on the ground, hinged about y and released at θ₀ = 0.1 rad with
/// `child_at: None`: J on the bob is where the pivot is, 0.5 m from its centre of mass.
fn pendulum(limits: &str) -> String {
    format!(
        r#"Assembly(
    name: "pendulum",
    gravity: (0, 0, -9.81),
    parameters: {{ "theta0": 0.1, "d": 0.5 }},
    bodies: [Body(name: "bob", mass: 1, inertia: Principal(moments: (0.01, 0.01, 0.01)),
                  pose: (xyz: ("-d * sin(theta0)", 0, "-d * cos(theta0)"), rpy: (0, "theta0", 0)))],
    joints: [Joint(name: "pivot", kind: {limits}, parent: "ground", child: "bob")],
)"#
    )
}

/// The bob's angle from the downward vertical about +y (Ry(θ)·(0, 0, −d) = (−d sin θ, 0,
/// −d cos θ)) every `dt` for `steps` steps.
fn swing(src: &str, dt: f64, steps: usize) -> Vec<f64> {
    let a = load(src);
    let mut built = a.build().unwrap_or_else(|e| panic!("{e}"));
    let h = built.handles.body("bob").unwrap_or_else(|| panic!("no bob"));
    built.world.set_dt(dt);
    let mut out = Vec::with_capacity(steps);
    for _ in 0..steps {
        built.world.step().unwrap_or_else(|e| panic!("{e}"));
        let p = built
            .world
            .body(h)
            .unwrap_or_else(|| panic!("no bob body"))
            .position()
            .translation;
        out.push((-p.x).atan2(-p.z));
    }
    out
}

#[test]
fn a_hinged_pendulum_swings_about_the_joint_with_the_compound_period() {
    // Compound pendulum: T₀ = 2π·√(I_pivot / (m·g·d)), I_pivot = I_c + m·d² = 0.01 + 0.25, with
    // the finite-amplitude series T = T₀·(1 + θ₀²/16 + 11·θ₀⁴/3072). A pivot elsewhere (J at
    // the centre of mass, say) would not swing at all.
    let (m, g, d, theta0) = (1.0_f64, 9.81_f64, 0.5_f64, 0.1_f64);
    let t0 = 2.0 * std::f64::consts::PI * ((0.01 + m * d * d) / (m * g * d)).sqrt();
    let period = t0 * (1.0 + theta0.powi(2) / 16.0 + 11.0 * theta0.powi(4) / 3072.0);
    let dt = 1e-4;
    let theta = swing(&pendulum("Continuous(axis: (0, 1, 0))"), dt, 40_000);
    // Downward zero crossings (θ from + to −), interpolated linearly between steps.
    let crossings: Vec<f64> = theta
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0] > 0.0 && w[1] <= 0.0)
        .map(|(i, w)| (i as f64 + 1.0 + w[0] / (w[0] - w[1])) * dt)
        .collect();
    assert!(crossings.len() >= 2, "{crossings:?}");
    let measured = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    println!(
        "pendulum period: measured {measured:.7} s, compound-pendulum {period:.7} s (relative {:.1e}); amplitude {:.7} rad",
        measured / period - 1.0,
        theta.iter().copied().fold(f64::MIN, f64::max)
    );
    assert!(
        // The series' next term is O(θ₀⁶) ~ 1e-7; linear interpolation of the crossings at
        // dt = 1e-4 s errs far less than 1e-5 of the period.
        (measured / period - 1.0).abs() < 1e-5,
        "period {measured} s, expected {period} s"
    );
    // The amplitude stays θ₀ (the joint holds the bob on its circle without losing energy).
    let max = theta.iter().copied().fold(f64::MIN, f64::max);
    assert!((max - theta0).abs() < 1e-5, "amplitude {max}");
}

#[test]
fn joint_limits_count_from_the_files_pose() {
    // The file poses the bob at θ₀ = 0.1 rad: that is q = 0, so limits (−0.05, 0.3) stop the
    // swing at θ = 0.1 − 0.05 = 0.05 rad (limits counted from the hanging pose would let it
    // reach −0.05, the free swing −0.1).
    let theta = swing(
        &pendulum("Revolute(axis: (0, 1, 0), limits: (-0.05, 0.3))"),
        1e-4,
        10_000,
    );
    let min = theta.iter().copied().fold(f64::MAX, f64::min);
    println!("limited pendulum: smallest angle {min:.6} rad");
    // rapier's limit is a stiff constraint that lets the bob overshoot a little on impact
    // (measured: 3e-5 rad).
    assert!(
        (min - 0.05).abs() < 5e-4,
        "smallest angle {min} rad, expected 0.05"
    );
}

#[test]
fn a_world_with_joints_is_not_flattened_without_them() {
    let a = load(ARM);
    let built = a.build().unwrap_or_else(|e| panic!("{e}"));
    let e = Assembly::from_world(&built.world, &built.handles)
        .expect_err("joints would be lost")
        .to_string();
    assert!(
        e.starts_with("world: error: joint `mount`: a world does not give its joints back (5 joints)"),
        "{e}"
    );
    // The template route keeps them: the world's state with the model's joints.
    let m = a
        .model()
        .updated_from_world(&built.world, &built.handles)
        .unwrap_or_else(|e| panic!("{e}"));
    let flat = AssemblyFile::from_model(&m).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(flat.joints.len(), 5);
}

#[test]
fn a_file_with_joints_is_written_back_equal() {
    let a = load(ARM);
    let text = a.to_ron_string().unwrap_or_else(|e| panic!("{e}"));
    let again = AssemblyFile::from_ron_str(&text, "again.ron").unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(&again, a.file());
    assert_eq!(again.joints.len(), 5);
}
