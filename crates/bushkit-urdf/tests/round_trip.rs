//! Model → URDF → model gives back every body, bushing and spring to 1e-12; the SDFormat export
//! holds the same numbers (every pose to 1e-12, every mass, inertia, stiffness, damping and
//! spring value exactly); what Drake's elements cannot hold is refused by name.

use bushkit_model::{Model, ModelBody, ModelBushing, ModelPose, ModelShape, ModelSpring};
use bushkit_urdf::{UrdfError, export_sdf, export_urdf, import_urdf_str};
use rapier3d_f64::glamx::DPose3;
use rapier3d_f64::glamx::glam::{DMat3, DQuat, DVec3};

const TOL: f64 = 1e-12;

/// A small deterministic generator (64-bit LCG), uniform in [lo, hi).
struct Rng(u64);
impl Rng {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
    fn vec3(&mut self, lo: f64, hi: f64) -> [f64; 3] {
        [self.next(lo, hi), self.next(lo, hi), self.next(lo, hi)]
    }
    /// A rotation away from the roll-pitch-yaw singularity (|pitch| < 1.2 rad).
    fn rotation(&mut self) -> DQuat {
        DQuat::from_rotation_z(self.next(-3.0, 3.0))
            * DQuat::from_rotation_y(self.next(-1.2, 1.2))
            * DQuat::from_rotation_x(self.next(-3.0, 3.0))
    }
    fn pose(&mut self) -> ModelPose {
        ModelPose::from_pose(&DPose3::from_parts(
            DVec3::from_array(self.vec3(-1.0, 1.0)),
            self.rotation(),
        ))
    }
    /// A physical inertia tensor: random principal moments (triangle inequality holds) in random axes.
    fn inertia(&mut self) -> [[f64; 3]; 3] {
        let d = DMat3::from_diagonal(DVec3::new(
            self.next(0.01, 0.02),
            self.next(0.01, 0.02),
            self.next(0.01, 0.02),
        ));
        let r = DMat3::from_quat(self.rotation());
        let m = r * d * r.transpose();
        let m = (m + m.transpose()) * 0.5;
        m.transpose().to_cols_array_2d()
    }
}

fn diag6(d: [f64; 6]) -> [[f64; 6]; 6] {
    std::array::from_fn(|i| std::array::from_fn(|j| if i == j { d[i] } else { 0.0 }))
}

fn model() -> Model {
    let mut rng = Rng(2026);
    let shapes = [
        Some((
            ModelShape::Cuboid {
                half_extents: [0.1, 0.05, 0.025],
            },
            true,
        )),
        Some((
            ModelShape::Cylinder {
                half_height: 0.04,
                radius: 0.02,
            },
            false,
        )),
        Some((ModelShape::Ball { radius: 0.03 }, true)),
        Some((
            ModelShape::Capsule {
                half_height: 0.05,
                radius: 0.01,
            },
            true,
        )),
        None,
    ];
    let bodies: Vec<ModelBody> = (0..5)
        .map(|i| ModelBody {
            name: format!("b{i}"),
            assembly_from_body: rng.pose(),
            mass: rng.next(0.1, 10.0),
            com: rng.vec3(-0.05, 0.05),
            inertia: rng.inertia(),
            lock_rotations: false,
            fixed: i == 4,
            shape: shapes[i].map(|s| s.0),
            collider: shapes[i].is_some_and(|s| s.1),
            tags: Vec::new(),
            source: String::new(),
        })
        .collect();
    let pairs = [
        ("ground", "b0"),
        ("b0", "b1"),
        ("b1", "b2"),
        ("b2", "b3"),
        ("b4", "b3"),
    ];
    let bushings = pairs
        .iter()
        .enumerate()
        .map(|(i, (a, c))| ModelBushing {
            name: format!("bush{i}"),
            body_a: (*a).into(),
            body_c: (*c).into(),
            body_a_from_frame_a: rng.pose(),
            body_c_from_frame_c: rng.pose(),
            stiffness: diag6([
                rng.next(1e4, 1e6),
                rng.next(1e4, 1e6),
                rng.next(1e4, 1e6),
                rng.next(1.0, 1e3),
                rng.next(1.0, 1e3),
                rng.next(1.0, 1e3),
            ]),
            damping: diag6([rng.next(1.0, 100.0), 0.0, rng.next(1.0, 100.0), 0.1, 0.2, 0.3]),
            preload: [0.0; 6],
            rest: [0.0; 6],
            source: String::new(),
        })
        .collect();
    let springs = vec![
        ModelSpring {
            name: "s0".into(),
            body_a: "b0".into(),
            point_a: rng.vec3(-0.1, 0.1),
            body_b: "ground".into(),
            point_b: rng.vec3(-1.0, 1.0),
            stiffness: 1.0 / 3.0 * 1e4,
            damping: 1e-20,
            free_length: 0.123_456_789_012_345_67,
            source: String::new(),
        },
        ModelSpring {
            name: "s1".into(),
            body_a: "b2".into(),
            point_a: rng.vec3(-0.1, 0.1),
            body_b: "b3".into(),
            point_b: rng.vec3(-0.1, 0.1),
            stiffness: 6.02e23,
            damping: 0.0,
            free_length: 0.05,
            source: String::new(),
        },
    ];
    Model {
        name: "round_trip".into(),
        gravity: bushkit_urdf::GRAVITY,
        parameters: Vec::new(),
        bodies,
        bushings,
        springs,
        inputs: Vec::new(),
        outputs: Vec::new(),
        joints: Vec::new(),
        axes: None,
    }
}

fn close3(what: &str, a: [f64; 3], b: [f64; 3]) {
    for k in 0..3 {
        assert!((a[k] - b[k]).abs() <= TOL, "{what}: {a:?} vs {b:?}");
    }
}

fn close_pose(what: &str, a: &ModelPose, b: &ModelPose) {
    close3(what, a.translation, b.translation);
    let dot: f64 = (0..4).map(|k| a.rotation[k] * b.rotation[k]).sum();
    let s = dot.signum();
    for k in 0..4 {
        assert!(
            (a.rotation[k] - s * b.rotation[k]).abs() <= TOL,
            "{what}: {a:?} vs {b:?}"
        );
    }
}

fn close_6x6(what: &str, a: &[[f64; 6]; 6], b: &[[f64; 6]; 6]) {
    for i in 0..6 {
        for j in 0..6 {
            let tol = TOL * a[i][j].abs().max(1.0);
            assert!(
                (a[i][j] - b[i][j]).abs() <= tol,
                "{what}[{i}][{j}]: {} vs {}",
                a[i][j],
                b[i][j]
            );
        }
    }
}

fn assert_same(original: &Model, back: &Model) {
    assert_eq!(original.bodies.len(), back.bodies.len());
    for (a, b) in original.bodies.iter().zip(&back.bodies) {
        assert_eq!(a.name, b.name);
        assert_eq!(a.mass, b.mass, "{}", a.name);
        close3(&format!("{} com", a.name), a.com, b.com);
        for r in 0..3 {
            close3(&format!("{} inertia row {r}", a.name), a.inertia[r], b.inertia[r]);
        }
        close_pose(
            &format!("{} pose", a.name),
            &a.assembly_from_body,
            &b.assembly_from_body,
        );
        assert_eq!(a.fixed, b.fixed, "{}", a.name);
        assert_eq!(a.collider, b.collider, "{}", a.name);
        match (a.shape, b.shape) {
            (None, None) => {}
            (Some(x), Some(y)) => assert_eq!(x, y, "{}", a.name),
            (x, y) => panic!("{}: shape {x:?} vs {y:?}", a.name),
        }
    }
    assert_eq!(original.bushings.len(), back.bushings.len());
    for (a, b) in original.bushings.iter().zip(&back.bushings) {
        assert_eq!(a.name, b.name);
        assert_eq!((&a.body_a, &a.body_c), (&b.body_a, &b.body_c));
        close_pose(
            &format!("{} frame A", a.name),
            &a.body_a_from_frame_a,
            &b.body_a_from_frame_a,
        );
        close_pose(
            &format!("{} frame C", a.name),
            &a.body_c_from_frame_c,
            &b.body_c_from_frame_c,
        );
        close_6x6(&format!("{} K", a.name), &a.stiffness, &b.stiffness);
        close_6x6(&format!("{} C", a.name), &a.damping, &b.damping);
    }
    assert_eq!(original.springs.len(), back.springs.len());
    for (a, b) in original.springs.iter().zip(&back.springs) {
        assert_eq!(a.name, b.name);
        assert_eq!((&a.body_a, &a.body_b), (&b.body_a, &b.body_b));
        close3(&format!("{} point a", a.name), a.point_a, b.point_a);
        close3(&format!("{} point b", a.name), a.point_b, b.point_b);
        assert_eq!(
            (a.stiffness, a.damping, a.free_length),
            (b.stiffness, b.damping, b.free_length),
            "{}",
            a.name
        );
    }
}

#[test]
fn urdf_round_trip_keeps_everything() {
    let m = model();
    let text = export_urdf(&m).expect("export");
    let back = import_urdf_str(&text, "round_trip.urdf").expect("import");
    assert!(back.model.joints.is_empty(), "{:?}", back.model.joints);
    assert!(back.colliders.is_empty(), "{:?}", back.colliders);
    assert!(back.warnings.is_empty(), "{:?}", back.warnings);
    assert_same(&m, &back.model);
    // The imported model builds.
    let (world, handles) = back.build().expect("build");
    assert_eq!(handles.bodies.len(), 5);
    assert_eq!(world.bushings.len(), 5);
    assert_eq!(world.springs.len(), 2);
}

/// The numbers of an SDFormat `<pose>` as a pose.
fn sdf_pose(text: &str) -> ModelPose {
    let v: Vec<f64> = text
        .split_whitespace()
        .map(|s| s.parse().expect("number"))
        .collect();
    let q = DQuat::from_rotation_z(v[5]) * DQuat::from_rotation_y(v[4]) * DQuat::from_rotation_x(v[3]);
    ModelPose::from_pose(&DPose3::from_parts(DVec3::new(v[0], v[1], v[2]), q))
}

#[test]
fn sdf_export_holds_the_poses_and_elements() {
    let m = model();
    let text = export_sdf(&m).expect("export");
    let doc = roxmltree::Document::parse(&text).expect("well-formed");
    let sdf = doc.root_element();
    assert_eq!(sdf.attribute("version"), Some("1.9"));
    let model_el = sdf.children().find(|n| n.has_tag_name("model")).expect("<model>");
    let child_text = |n: roxmltree::Node<'_, '_>, tag: &str| {
        n.children()
            .find(|c| c.tag_name().name() == tag)
            .and_then(|c| c.text())
            .unwrap_or("")
            .to_owned()
    };
    let numbers = |text: &str| -> Vec<f64> {
        text.split_whitespace()
            .map(|s| s.parse().expect("number"))
            .collect()
    };
    let links: Vec<_> = model_el.children().filter(|n| n.has_tag_name("link")).collect();
    // Every body plus the ground link that the ground-attached elements use.
    assert_eq!(links.len(), m.bodies.len() + 1);
    for b in &m.bodies {
        let link = links
            .iter()
            .find(|n| n.attribute("name") == Some(b.name.as_str()))
            .expect("link");
        close_pose(
            &b.name,
            &b.assembly_from_body,
            &sdf_pose(&child_text(*link, "pose")),
        );
        let inertial = link
            .children()
            .find(|n| n.has_tag_name("inertial"))
            .expect("inertial");
        assert_eq!(child_text(inertial, "mass").parse::<f64>().ok(), Some(b.mass));
        assert_eq!(
            numbers(&child_text(inertial, "pose")),
            [b.com[0], b.com[1], b.com[2], 0.0, 0.0, 0.0],
            "{} COM",
            b.name
        );
        let tensor = inertial
            .children()
            .find(|n| n.has_tag_name("inertia"))
            .expect("inertia");
        let i = &b.inertia;
        for (tag, want) in [
            ("ixx", i[0][0]),
            ("ixy", i[0][1]),
            ("ixz", i[0][2]),
            ("iyy", i[1][1]),
            ("iyz", i[1][2]),
            ("izz", i[2][2]),
        ] {
            assert_eq!(
                child_text(tensor, tag).parse::<f64>().ok(),
                Some(want),
                "{} {tag}",
                b.name
            );
        }
    }
    let welds: Vec<_> = model_el
        .children()
        .filter(|n| n.has_tag_name("joint") && n.attribute("type") == Some("fixed"))
        .map(|n| child_text(n, "child"))
        .collect();
    assert_eq!(welds, ["ground", "b4"]);
    let frames: Vec<_> = model_el.children().filter(|n| n.has_tag_name("frame")).collect();
    assert_eq!(frames.len(), 2 * m.bushings.len());
    let f = frames
        .iter()
        .find(|f| f.attribute("name") == Some("bush1_frameC"))
        .expect("frame");
    assert_eq!(f.attribute("attached_to"), Some("b1"));
    fn drake(name: &str) -> (&str, &str) {
        (bushkit_urdf::DRAKE_NS, name)
    }
    let drake_text = |n: roxmltree::Node<'_, '_>, tag: &str| {
        n.children()
            .find(|c| c.has_tag_name(drake(tag)))
            .and_then(|c| c.text())
            .unwrap_or_else(|| panic!("no drake:{tag}"))
            .to_owned()
    };
    let bushings: Vec<_> = model_el
        .children()
        .filter(|n| n.has_tag_name(drake("linear_bushing_rpy")))
        .collect();
    assert_eq!(bushings.len(), m.bushings.len());
    for (el, b) in bushings.iter().zip(&m.bushings) {
        assert_eq!(el.attribute("name"), Some(b.name.as_str()));
        // Both frames are attached to the bushing's bodies at the bushing's frame poses.
        for (tag, body, pose) in [
            ("bushing_frameA", &b.body_a, &b.body_a_from_frame_a),
            ("bushing_frameC", &b.body_c, &b.body_c_from_frame_c),
        ] {
            let name = drake_text(*el, tag);
            let f = frames
                .iter()
                .find(|f| f.attribute("name") == Some(name.as_str()))
                .unwrap_or_else(|| panic!("{}: no frame {name}", b.name));
            assert_eq!(f.attribute("attached_to"), Some(body.as_str()), "{name}");
            close_pose(&name, pose, &sdf_pose(&child_text(*f, "pose")));
        }
        let (k, c) = (&b.stiffness, &b.damping);
        for (tag, want) in [
            ("bushing_torque_stiffness", [k[3][3], k[4][4], k[5][5]]),
            ("bushing_torque_damping", [c[3][3], c[4][4], c[5][5]]),
            ("bushing_force_stiffness", [k[0][0], k[1][1], k[2][2]]),
            ("bushing_force_damping", [c[0][0], c[1][1], c[2][2]]),
        ] {
            assert_eq!(numbers(&drake_text(*el, tag)), want, "{} {tag}", b.name);
        }
    }
    let springs: Vec<_> = model_el
        .children()
        .filter(|n| n.has_tag_name(drake("linear_spring_damper")))
        .collect();
    assert_eq!(springs.len(), m.springs.len());
    for (el, s) in springs.iter().zip(&m.springs) {
        assert_eq!(el.attribute("name"), Some(s.name.as_str()));
        assert_eq!(drake_text(*el, "linear_spring_damper_body_A"), s.body_a);
        assert_eq!(drake_text(*el, "linear_spring_damper_body_B"), s.body_b);
        assert_eq!(numbers(&drake_text(*el, "linear_spring_damper_p_AP")), s.point_a);
        assert_eq!(numbers(&drake_text(*el, "linear_spring_damper_p_BQ")), s.point_b);
        for (tag, want) in [
            ("linear_spring_damper_free_length", s.free_length),
            ("linear_spring_damper_stiffness", s.stiffness),
            ("linear_spring_damper_damping", s.damping),
        ] {
            assert_eq!(numbers(&drake_text(*el, tag)), [want], "{} {tag}", s.name);
        }
    }
}

#[test]
fn non_diagonal_stiffness_is_refused_by_name() {
    let mut m = model();
    m.bushings[3].stiffness[0][4] = 12.5;
    m.bushings[3].stiffness[4][0] = 12.5;
    for result in [export_urdf(&m), export_sdf(&m)] {
        match result {
            Err(UrdfError::Export { kind, name, message }) => {
                assert_eq!((kind, name.as_str()), ("bushing", "bush3"));
                assert!(message.contains("(x, ry) = 12.5"), "{message}");
            }
            other => panic!("{other:?}"),
        }
    }
    let mut m = model();
    m.bushings[1].damping[2][1] = -1.0;
    let e = export_urdf(&m).expect_err("non-diagonal C");
    assert!(
        e.to_string().contains("bushing `bush1`") && e.to_string().contains("damping"),
        "{e}"
    );
}

#[test]
fn what_drake_cannot_hold_is_refused_by_name() {
    let mut m = model();
    m.bushings[0].preload[2] = 10.0;
    assert!(
        export_urdf(&m)
            .expect_err("preload")
            .to_string()
            .contains("bush0")
    );
    let mut m = model();
    m.bushings[4].rest[3] = 0.1;
    assert!(export_sdf(&m).expect_err("rest").to_string().contains("bush4"));
    let mut m = model();
    m.bodies[2].lock_rotations = true;
    assert!(
        export_urdf(&m)
            .expect_err("locked")
            .to_string()
            .contains("body `b2`")
    );
}

#[test]
fn other_gravity_is_noted_in_the_file() {
    let mut m = model();
    m.gravity = [0.0, -9.81, 0.0];
    let text = export_urdf(&m).expect("export");
    assert!(text.contains("gravity is (0, -9.81, 0)"), "{text}");
}
