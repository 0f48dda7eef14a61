//! Joints through the three formats: a RON robot → model → URDF or SDFormat text → import →
//! flat RON → load keeps every joint (kind, axis, limits, damping, spring, both frames to
//! 1e-12), each stage checked against the joint table written out by hand below, not against
//! another stage. What a format cannot hold (a joint spring or a ball joint in URDF) is an
//! error naming the joint.

use bushkit_assembly::{Assembly, AssemblyFile, JointKind, Model, ModelJoint};
use bushkit_model::JointSpring;

/// The arm: a turntable on the ground, a shoulder yawed 90°, an elbow about a skew axis, a
/// slide turned by a further 0.4 rad, a weld and (SDFormat only) a ball wrist. Every body is
/// posed where its joint at zero puts it (the poses below are composed by hand: the yaws add,
/// an offset (d, 0, 0) after a yaw ψ is (d·cos ψ, d·sin ψ, 0)), so each `child_from_joint` is
/// the identity, as URDF and SDFormat hold it.
const ARM: &str = r#"Assembly(
    name: "arm",
    gravity: (0, 0, -9.81),
    parameters: { "psi": "pi / 2 + 0.4" },
    bodies: [
        Body(name: "base", mass: 4, inertia: Principal(moments: (0.05, 0.05, 0.08)), pose: (xyz: (0, 0, 0.1))),
        Body(name: "upper", mass: 2, inertia: Principal(moments: (0.02, 0.02, 0.01)), pose: (xyz: (0, 0, 0.3), rpy: (0, 0, "pi / 2"))),
        Body(name: "fore", mass: 1, inertia: Principal(moments: (0.01, 0.01, 0.005)), pose: (xyz: (0, 0.3, 0.3), rpy: (0, 0, "pi / 2"))),
        Body(name: "slider", mass: 0.5, inertia: Principal(moments: (0.001, 0.001, 0.001)), pose: (xyz: (0, 0.5, 0.3), rpy: (0, 0, "psi"))),
        Body(name: "tool", mass: 0.2, inertia: Principal(moments: (0.0004, 0.0004, 0.0004)), pose: (xyz: ("0.05 * cos(psi)", "0.5 + 0.05 * sin(psi)", 0.3), rpy: (0, 0, "psi"))),
        // HAND
    ],
    joints: [
        Joint(name: "turntable", kind: Continuous(axis: (0, 0, 1)), parent: "ground", child: "base", at: (xyz: (0, 0, 0.1)), damping: 0.2),
        Joint(
            name: "shoulder", kind: Revolute(axis: (0, 1, 0), limits: (-1.2, 0.8)),
            parent: "base", child: "upper", at: (xyz: (0, 0, 0.2), rpy: (0, 0, "pi / 2")),
            damping: 0.5, // SHOULDER SPRING
        ),
        Joint(name: "elbow", kind: Revolute(axis: (0, 0.6, 0.8), limits: (-2, 2)), parent: "upper", child: "fore", at: (xyz: (0.3, 0, 0)), damping: 0.05),
        Joint(
            name: "slide", kind: Prismatic(axis: (1, 0, 0), limits: (-0.05, 0.1)),
            parent: "fore", child: "slider", at: (xyz: (0.2, 0, 0), rpy: (0, 0, 0.4)),
            damping: 3, // SLIDE SPRING
        ),
        Joint(name: "weld", kind: Fixed, parent: "slider", child: "tool", at: (xyz: (0.05, 0, 0))),
        // WRIST
    ],
)"#;

/// The arm with the ball wrist (URDF writes it as Drake's `<drake:joint type="ball">`).
fn arm_with_ball() -> String {
    ARM.replace(
        "        // HAND\n",
        "        Body(name: \"hand\", mass: 0.1, inertia: Principal(moments: (0.0001, 0.0001, 0.0001)), pose: (xyz: (\"0.07 * cos(psi)\", \"0.5 + 0.07 * sin(psi)\", 0.3), rpy: (0, 0, \"psi\"))),\n",
    )
    .replace(
        "        // WRIST\n",
        "        Joint(name: \"wrist\", kind: Ball, parent: \"tool\", child: \"hand\", at: (xyz: (0.02, 0, 0))),\n",
    )
}

/// The arm with the ball wrist and what only SDFormat holds: joint springs.
fn arm_sdf() -> String {
    with_springs(&arm_with_ball())
}

fn with_springs(src: &str) -> String {
    src.replace("// SHOULDER SPRING", "spring: (stiffness: 3, reference: 0.2),")
        .replace("// SLIDE SPRING", "spring: (stiffness: 400, reference: 0.01),")
}

/// One joint as the file says it, by hand: kind, damping, spring, the parent, and J in the
/// parent's frame as (translation, yaw) (every joint frame here is a pure yaw).
struct Expected {
    name: &'static str,
    parent: &'static str,
    child: &'static str,
    kind: JointKind,
    damping: f64,
    spring: Option<JointSpring>,
    translation: [f64; 3],
    yaw: f64,
}

fn expected(ball: bool, springs: bool) -> Vec<Expected> {
    let half_pi = std::f64::consts::FRAC_PI_2;
    let spring = |stiffness, reference| springs.then_some(JointSpring { stiffness, reference });
    let mut v = vec![
        Expected {
            name: "turntable",
            parent: "ground",
            child: "base",
            kind: JointKind::Revolute {
                axis: [0.0, 0.0, 1.0],
                limits: None,
            },
            damping: 0.2,
            spring: None,
            translation: [0.0, 0.0, 0.1],
            yaw: 0.0,
        },
        Expected {
            name: "shoulder",
            parent: "base",
            child: "upper",
            kind: JointKind::Revolute {
                axis: [0.0, 1.0, 0.0],
                limits: Some([-1.2, 0.8]),
            },
            damping: 0.5,
            spring: spring(3.0, 0.2),
            translation: [0.0, 0.0, 0.2],
            yaw: half_pi,
        },
        Expected {
            name: "elbow",
            parent: "upper",
            child: "fore",
            kind: JointKind::Revolute {
                axis: [0.0, 0.6, 0.8],
                limits: Some([-2.0, 2.0]),
            },
            damping: 0.05,
            spring: None,
            translation: [0.3, 0.0, 0.0],
            yaw: 0.0,
        },
        Expected {
            name: "slide",
            parent: "fore",
            child: "slider",
            kind: JointKind::Prismatic {
                axis: [1.0, 0.0, 0.0],
                limits: Some([-0.05, 0.1]),
            },
            damping: 3.0,
            spring: spring(400.0, 0.01),
            translation: [0.2, 0.0, 0.0],
            yaw: 0.4,
        },
        Expected {
            name: "weld",
            parent: "slider",
            child: "tool",
            kind: JointKind::Fixed,
            damping: 0.0,
            spring: None,
            translation: [0.05, 0.0, 0.0],
            yaw: 0.0,
        },
    ];
    if ball {
        v.push(Expected {
            name: "wrist",
            parent: "tool",
            child: "hand",
            kind: JointKind::Spherical,
            damping: 0.0,
            spring: None,
            translation: [0.02, 0.0, 0.0],
            yaw: 0.0,
        });
    }
    v
}

const TOL: f64 = 1e-12;

fn close(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= TOL)
}

/// The same kind, axes and limits to 1e-12.
fn same_kind(a: JointKind, b: JointKind) -> bool {
    let limits = |x: Option<[f64; 2]>, y: Option<[f64; 2]>| match (x, y) {
        (None, None) => true,
        (Some(x), Some(y)) => close(&x, &y),
        _ => false,
    };
    match (a, b) {
        (JointKind::Fixed, JointKind::Fixed) | (JointKind::Spherical, JointKind::Spherical) => true,
        (JointKind::Revolute { axis: a, limits: la }, JointKind::Revolute { axis: b, limits: lb })
        | (JointKind::Prismatic { axis: a, limits: la }, JointKind::Prismatic { axis: b, limits: lb }) => {
            close(&a, &b) && limits(la, lb)
        }
        _ => false,
    }
}

/// Every joint of `m` is the table's, in the table's order (names, bodies, kind, damping and
/// spring to 1e-12; J in the parent = translation and yaw q = (0, 0, sin ψ/2, cos ψ/2);
/// J in the child = the identity).
fn assert_joints(stage: &str, m: &Model, table: &[Expected]) {
    let names: Vec<&str> = m.joints.iter().map(|j| j.name.as_str()).collect();
    let want: Vec<&str> = table.iter().map(|e| e.name).collect();
    assert_eq!(names, want, "{stage}");
    for (j, e) in m.joints.iter().zip(table) {
        let ModelJoint {
            parent,
            child,
            kind,
            damping,
            spring,
            parent_from_joint: pj,
            child_from_joint: cj,
            ..
        } = j;
        let what = format!("{stage}: joint `{}`", e.name);
        assert_eq!((parent.as_str(), child.as_str()), (e.parent, e.child), "{what}");
        assert!(
            same_kind(*kind, e.kind),
            "{what}: {kind:?}, expected {:?}",
            e.kind
        );
        assert!((damping - e.damping).abs() <= TOL, "{what}: damping {damping}");
        match (spring, e.spring) {
            (None, None) => {}
            (Some(s), Some(t)) => assert!(
                close(&[s.stiffness, s.reference], &[t.stiffness, t.reference]),
                "{what}: spring {s:?}, expected {t:?}"
            ),
            (s, t) => panic!("{what}: spring {s:?}, expected {t:?}"),
        }
        let q = [0.0, 0.0, (e.yaw / 2.0).sin(), (e.yaw / 2.0).cos()];
        let same_rotation = |r: [f64; 4], q: [f64; 4]| close(&r, &q) || close(&r, &q.map(|x| -x));
        assert!(
            close(&pj.translation, &e.translation) && same_rotation(pj.rotation, q),
            "{what}: parent_from_joint {pj:?}, expected {:?} yaw {}",
            e.translation,
            e.yaw
        );
        assert!(
            close(&cj.translation, &[0.0; 3]) && same_rotation(cj.rotation, [0.0, 0.0, 0.0, 1.0]),
            "{what}: child_from_joint {cj:?}"
        );
    }
}

fn load(text: &str, origin: &str) -> Model {
    Assembly::from_str(text, origin)
        .unwrap_or_else(|e| panic!("{e}\n{text}"))
        .into_model()
}

/// The model as a flat RON file, loaded again.
fn through_ron(m: &Model) -> Model {
    let text = AssemblyFile::from_model(m)
        .and_then(|f| f.to_ron_string())
        .unwrap_or_else(|e| panic!("{e}"));
    load(&text, "flat.ron")
}

#[test]
fn ron_urdf_sdf_ron_keeps_every_joint() {
    let table = expected(true, false);
    let m = load(&arm_with_ball(), "arm.ron");
    assert_joints("RON", &m, &table);
    let urdf = bushkit_urdf::export_urdf(&m).unwrap_or_else(|e| panic!("{e}"));
    let imported = bushkit_urdf::import_urdf_str(&urdf, "arm.urdf")
        .unwrap_or_else(|e| panic!("{e}\n{urdf}"))
        .model;
    assert_joints("RON -> URDF", &imported, &table);
    assert_joints("RON -> URDF -> RON", &through_ron(&imported), &table);
    // URDF on to SDFormat and back to RON: the three formats in one chain.
    let sdf = bushkit_urdf::export_sdf(&imported).unwrap_or_else(|e| panic!("{e}"));
    let via_sdf = bushkit_urdf::import_sdf_str(&sdf, "arm.sdf")
        .unwrap_or_else(|e| panic!("{e}\n{sdf}"))
        .model;
    assert_joints("RON -> URDF -> SDFormat", &via_sdf, &table);
    assert_joints("RON -> URDF -> SDFormat -> RON", &through_ron(&via_sdf), &table);
    // The bodies come back where the joints put them.
    for b in &m.bodies {
        let i = imported
            .body(&b.name)
            .unwrap_or_else(|| panic!("no body `{}`", b.name));
        assert!(
            close(
                &i.assembly_from_body.translation,
                &b.assembly_from_body.translation
            ),
            "{}: {:?}",
            b.name,
            i.assembly_from_body
        );
    }
}

#[test]
fn ron_sdf_ron_keeps_every_joint_with_springs_and_the_ball() {
    let table = expected(true, true);
    let m = load(&arm_sdf(), "arm.ron");
    assert_joints("RON", &m, &table);
    let sdf = bushkit_urdf::export_sdf(&m).unwrap_or_else(|e| panic!("{e}"));
    let imported = bushkit_urdf::import_sdf_str(&sdf, "arm.sdf")
        .unwrap_or_else(|e| panic!("{e}\n{sdf}"))
        .model;
    assert_joints("RON -> SDFormat", &imported, &table);
    let back = through_ron(&imported);
    assert_joints("RON -> SDFormat -> RON", &back, &table);
    // Once more through SDFormat: the re-read model exports and imports the same.
    let again = bushkit_urdf::export_sdf(&back)
        .and_then(|t| bushkit_urdf::import_sdf_str(&t, "again.sdf"))
        .unwrap_or_else(|e| panic!("{e}"))
        .model;
    assert_joints("RON -> SDFormat -> RON -> SDFormat", &again, &table);
}

#[test]
fn what_urdf_cannot_hold_is_an_error_naming_the_joint() {
    // A spring on the shoulder: URDF has none.
    let m = load(&with_springs(ARM), "arm.ron");
    let e = bushkit_urdf::export_urdf(&m)
        .expect_err("URDF has no joint spring")
        .to_string();
    assert!(
        e.contains("joint `shoulder`") && e.contains("URDF has no joint spring"),
        "{e}"
    );
}

#[test]
fn a_shipped_urdf_robot_becomes_ron_with_its_joints() {
    // assets/urdf/isolated_arm.urdf: shoulder (turret → link1) at (0, 0, 0.06) pitched 0.5 rad,
    // elbow (link1 → link2) at (0, 0, 0.35) pitched 1.0 rad, both about y within ±2.5 rad; a
    // pitch θ is the quaternion (0, sin θ/2, 0, cos θ/2).
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/urdf/isolated_arm.urdf");
    let imported = bushkit_urdf::import_urdf_file(path)
        .unwrap_or_else(|e| panic!("{e}"))
        .model;
    let m = through_ron(&imported);
    assert_eq!(m.bodies.len(), imported.bodies.len());
    let names: Vec<&str> = m.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["shoulder", "elbow"]);
    for (name, parent, child, z, pitch) in [
        ("shoulder", "turret", "link1", 0.06, 0.5_f64),
        ("elbow", "link1", "link2", 0.35, 1.0),
    ] {
        let j = m.joint(name).unwrap_or_else(|| panic!("no `{name}`"));
        assert_eq!((j.parent.as_str(), j.child.as_str()), (parent, child));
        assert!(
            same_kind(
                j.kind,
                JointKind::Revolute {
                    axis: [0.0, 1.0, 0.0],
                    limits: Some([-2.5, 2.5])
                }
            ),
            "{name}: {:?}",
            j.kind
        );
        let q = [0.0, (pitch / 2.0).sin(), 0.0, (pitch / 2.0).cos()];
        assert!(
            close(&j.parent_from_joint.translation, &[0.0, 0.0, z])
                && close(&j.parent_from_joint.rotation, &q),
            "{name}: {:?}",
            j.parent_from_joint
        );
        assert!(close(&j.child_from_joint.translation, &[0.0; 3]), "{name}");
        assert_eq!((j.damping, j.spring), (0.0, None));
    }
}
