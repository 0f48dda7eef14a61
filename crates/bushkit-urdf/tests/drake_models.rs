//! Drake's own files import as Drake reads them and build: the Acrobot (an undeclared `world`,
//! a massless base welded to it, `<dynamics damping>`), the Strandbeest (141 links, 36 bushings
//! closing the loops) and the bushing model of Drake's URDF parser test (undeclared `drake:`
//! prefix, massless links). Expected counts are taken from the XML in the test.

use bushkit_urdf::{JointKind, import_urdf_file};

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data");

fn path(name: &str) -> String {
    format!("{DATA}/{name}")
}

/// Counts straight from the XML: links with a positive `<mass>`, joints by type, bushings.
struct XmlCounts {
    massive_links: usize,
    joints_by_type: std::collections::HashMap<String, usize>,
    bushings: usize,
    collisions: usize,
}

fn count(file: &str) -> XmlCounts {
    let text = std::fs::read_to_string(path(file)).expect("read");
    // Drake's files may use `drake:` undeclared; rename the prefix so any XML parser reads them.
    let text = text.replace("<drake:", "<drake_").replace("</drake:", "</drake_");
    let text = text.replace(" xmlns:drake=\"http://drake.mit.edu\"", "");
    let doc = roxmltree::Document::parse(&text).expect("xml");
    let root = doc.root_element();
    let elements = |name: &'static str| root.children().filter(move |n| n.has_tag_name(name));
    let massive_links = elements("link")
        .filter(|l| {
            l.children()
                .find(|c| c.has_tag_name("inertial"))
                .and_then(|i| i.children().find(|c| c.has_tag_name("mass")))
                .and_then(|m| m.attribute("value"))
                .and_then(|v| v.parse::<f64>().ok())
                .is_some_and(|m| m > 0.0)
        })
        .count();
    let mut joints_by_type = std::collections::HashMap::new();
    for j in elements("joint") {
        *joints_by_type
            .entry(j.attribute("type").unwrap_or("").to_owned())
            .or_insert(0) += 1;
    }
    XmlCounts {
        massive_links,
        joints_by_type,
        bushings: elements("drake_linear_bushing_rpy").count(),
        collisions: root.descendants().filter(|n| n.has_tag_name("collision")).count(),
    }
}

#[test]
fn acrobot_imports_as_drake_reads_it_and_builds() {
    let xml = count("Acrobot.urdf");
    let imp = import_urdf_file(path("Acrobot.urdf")).expect("Acrobot imports");
    let m = &imp.model;
    // base_link has no <inertial> and is welded to `world`: it is the ground.
    assert_eq!(xml.massive_links, 2);
    assert_eq!(m.bodies.len(), xml.massive_links);
    assert!(m.body("base_link").is_none());
    // The fixed base_weld merges base_link into the ground; the continuous joints remain.
    assert_eq!(xml.joints_by_type["continuous"], 2);
    assert_eq!(m.joints.len(), xml.joints_by_type["continuous"]);
    let shoulder = m.joint("shoulder").expect("shoulder");
    assert_eq!(shoulder.parent, "ground");
    assert_eq!(shoulder.child, "upper_link");
    // <dynamics damping="0.1"/>, <axis xyz="0 1 0"/>, <origin xyz="0 0.15 0"/>, no limits.
    assert_eq!(shoulder.damping, 0.1);
    assert_eq!(
        shoulder.kind,
        JointKind::Revolute {
            axis: [0.0, 1.0, 0.0],
            limits: None
        }
    );
    assert_eq!(shoulder.parent_from_joint.translation, [0.0, 0.15, 0.0]);
    let elbow = m.joint("elbow").expect("elbow");
    assert_eq!((elbow.parent.as_str(), elbow.damping), ("upper_link", 0.1));
    assert_eq!(elbow.parent_from_joint.translation, [0.0, 0.1, -1.0]);
    // Zero joint values: upper at the shoulder origin, lower 0.1 further in y and 1 m down.
    let lower = m
        .body("lower_link")
        .expect("lower")
        .assembly_from_body
        .translation;
    assert!((lower[0]).abs() < 1e-15 && (lower[1] - 0.25).abs() < 1e-15 && (lower[2] + 1.0).abs() < 1e-15);
    // The COM and mass as written: <origin xyz="0 0 -1"/>, <mass value="1"/>.
    let lb = m.body("lower_link").expect("lower");
    assert_eq!((lb.mass, lb.com), (1.0, [0.0, 0.0, -1.0]));
    // Every <collision> is kept: the base box on the ground, the two offset cylinders.
    assert_eq!(imp.colliders.len(), xml.collisions);
    assert_eq!(imp.colliders.iter().filter(|c| c.body == "ground").count(), 1);
    // The transmission is named in a warning, not dropped silently.
    assert!(
        imp.warnings.iter().any(|w| w.contains("<transmission>")),
        "{:#?}",
        imp.warnings
    );
    let (world, handles) = imp.build().expect("Acrobot builds");
    assert_eq!(world.physics.impulse_joints.len(), 2);
    assert!(handles.joint("shoulder").is_some() && handles.joint("elbow").is_some());
}

#[test]
fn strandbeest_imports_with_its_bushings_and_builds() {
    let xml = count("StrandbeestBushings.urdf");
    let imp = import_urdf_file(path("StrandbeestBushings.urdf")).expect("Strandbeest imports");
    let m = &imp.model;
    assert_eq!(xml.massive_links, 141);
    assert_eq!(m.bodies.len(), xml.massive_links);
    assert_eq!(xml.bushings, 36);
    assert_eq!(m.bushings.len(), xml.bushings);
    // floor_weld (world → floor) makes the floor a fixed body; every other joint is kept.
    let all: usize = xml.joints_by_type.values().sum();
    assert_eq!(all, 140);
    assert_eq!(m.joints.len(), all - 1);
    assert!(m.body("floor").expect("floor").fixed);
    assert_eq!(m.bodies.iter().filter(|b| b.fixed).count(), 1);
    let moving = xml.joints_by_type["revolute"] + xml.joints_by_type["continuous"];
    assert_eq!(
        m.joints.iter().filter(|j| j.kind != JointKind::Fixed).count(),
        moving
    );
    // A bushing as written: torque stiffness "20000 20000 0", force damping "2000 2000 2000".
    let b = &m.bushings[0];
    assert_eq!(b.stiffness[3][3], 20000.0);
    assert_eq!(b.stiffness[5][5], 0.0);
    assert_eq!(b.damping[0][0], 2000.0);
    let (world, _) = imp.build().expect("Strandbeest builds");
    assert_eq!(world.bushings.len(), 36);
    assert_eq!(world.physics.impulse_joints.len(), all - 1);
}

#[test]
fn drakes_bushing_test_model_imports_with_drakes_expectations() {
    let imp = import_urdf_file(path("bushing_test.urdf")).expect("Drake's bushing test model imports");
    let m = &imp.model;
    // The undeclared prefix is a warning, read as Drake's namespace.
    assert!(
        imp.warnings
            .iter()
            .any(|w| w.contains("without declaring") && w.contains(":7:")),
        "{:#?}",
        imp.warnings
    );
    // Links A and C have no <inertial> and no parent joint: fixed bases, each with a warning.
    for l in ["A", "C"] {
        let b = m.body(l).expect("body");
        assert!(b.fixed && b.mass == 0.0, "{b:?}");
        assert!(
            imp.warnings
                .iter()
                .any(|w| w.contains(&format!("link `{l}` has no mass")))
        );
    }
    // Drake's test: frames frameA on A and frameC on C, torque stiffness (1, 2, 3), torque damping
    // (4, 5, 6), force stiffness (7, 8, 9), force damping (10, 11, 12).
    assert_eq!(m.bushings.len(), 1);
    let b = &m.bushings[0];
    assert_eq!((b.body_a.as_str(), b.body_c.as_str()), ("A", "C"));
    let diag = |k: &[[f64; 6]; 6]| -> [f64; 6] { std::array::from_fn(|i| k[i][i]) };
    assert_eq!(diag(&b.stiffness), [7.0, 8.0, 9.0, 1.0, 2.0, 3.0]);
    assert_eq!(diag(&b.damping), [10.0, 11.0, 12.0, 4.0, 5.0, 6.0]);
    let (world, _) = imp.build().expect("builds");
    assert_eq!(world.bushings.len(), 1);
}

#[test]
fn drakes_cart_pole_sdf_imports_with_its_joint_frames() {
    let imp = bushkit_urdf::import_sdf_file(path("cart_pole.sdf")).expect("cart-pole imports");
    let m = &imp.model;
    assert_eq!(m.bodies.len(), 2);
    assert_eq!(
        (
            m.body("Cart").expect("cart").mass,
            m.body("Pole").expect("pole").mass
        ),
        (10.0, 1.0)
    );
    assert_eq!(
        m.body("Pole").expect("pole").assembly_from_body.translation,
        [0.0, 0.0, -0.5]
    );
    let slider = m.joint("CartSlider").expect("slider");
    assert_eq!(
        (slider.parent.as_str(), slider.kind),
        (
            "ground",
            JointKind::Prismatic {
                axis: [1.0, 0.0, 0.0],
                limits: None
            }
        )
    );
    // The pin's frame is 0.5 m above the pole's origin, i.e. at the cart's origin.
    let pin = m.joint("PolePin").expect("pin");
    assert_eq!(
        pin.kind,
        JointKind::Revolute {
            axis: [0.0, -1.0, 0.0],
            limits: None
        }
    );
    assert_eq!(pin.parent_from_joint.translation, [0.0, 0.0, 0.0]);
    assert_eq!(pin.child_from_joint.translation, [0.0, 0.0, 0.5]);
    // The cart's first visual is its shape: the box of size (0.24, 0.12, 0.12).
    assert_eq!(
        m.body("Cart").expect("cart").shape,
        Some(bushkit_model::ModelShape::Cuboid {
            half_extents: [0.12, 0.06, 0.06]
        })
    );
    let (world, _) = imp.build().expect("builds");
    assert_eq!(world.physics.impulse_joints.len(), 2);
}

/// Drake's four-bar with the bushing its example adds in code, written as Drake's SDFormat tag.
fn four_bar_with(extra: &str) -> String {
    let text = std::fs::read_to_string(path("four_bar.sdf")).expect("read");
    text.replace("  </model>", &format!("{extra}\n  </model>"))
}

#[test]
fn drakes_four_bar_sdf_imports_and_its_loop_closes_with_a_bushing() {
    let bushing = r#"    <drake:linear_bushing_rpy>
      <drake:bushing_frameA>Bc_bushing</drake:bushing_frameA>
      <drake:bushing_frameC>Cb_bushing</drake:bushing_frameC>
      <drake:bushing_torque_stiffness>100 100 0</drake:bushing_torque_stiffness>
      <drake:bushing_torque_damping>0 0 0</drake:bushing_torque_damping>
      <drake:bushing_force_stiffness>30000 30000 30000</drake:bushing_force_stiffness>
      <drake:bushing_force_damping>1500 1500 1500</drake:bushing_force_damping>
    </drake:linear_bushing_rpy>"#;
    let imp = bushkit_urdf::import_sdf_str(&four_bar_with(bushing), "four_bar.sdf").expect("imports");
    let m = &imp.model;
    // Poses: A at the origin, B 4 m along A's x and 0.1 in y, C at (−2, 0.2, 0).
    assert_eq!(
        m.body("A").expect("A").assembly_from_body.translation,
        [0.0, 0.0, 0.0]
    );
    assert_eq!(
        m.body("B").expect("B").assembly_from_body.translation,
        [4.0, 0.1, 0.0]
    );
    assert_eq!(
        m.body("C").expect("C").assembly_from_body.translation,
        [-2.0, 0.2, 0.0]
    );
    // Three revolute joints about y (use_parent_model_frame: the model's y, which is J's y).
    assert_eq!(m.joints.len(), 3);
    for j in &m.joints {
        assert_eq!(
            j.kind,
            JointKind::Revolute {
                axis: [0.0, 1.0, 0.0],
                limits: None
            },
            "{}",
            j.name
        );
    }
    // The bushing's frames: 4 m along x of B and of C, rotated −1.57079632679 rad about x.
    let b = &m.bushings[0];
    assert_eq!((b.body_a.as_str(), b.body_c.as_str()), ("B", "C"));
    // The file's rounded value, not π/2: the pose must be the file's to 1e-12.
    #[allow(clippy::approx_constant)]
    let written = -1.57079632679;
    let expected = rapier3d_f64::glamx::glam::DQuat::from_rotation_x(written);
    for p in [&b.body_a_from_frame_a, &b.body_c_from_frame_c] {
        assert_eq!(p.translation, [4.0, 0.0, 0.0]);
        assert!(p.to_pose().rotation.angle_between(expected) < 1e-12, "{p:?}");
    }
    assert_eq!(b.stiffness[0][0], 30000.0);
    assert_eq!(b.stiffness[3][3], 100.0);
    // Drake's <initial_position> is named in a warning (bushkit poses bodies at zero).
    assert_eq!(
        imp.warnings
            .iter()
            .filter(|w| w.contains("<initial_position>"))
            .count(),
        3,
        "{:#?}",
        imp.warnings
    );
    let (world, _) = imp.build().expect("builds");
    assert_eq!((world.physics.impulse_joints.len(), world.bushings.len()), (3, 1));

    // A fourth revolute joint instead of the bushing is a loop: an error naming the joints.
    let joint = r#"    <joint name="joint_BC" type="revolute">
      <parent>B</parent><child>C</child>
      <axis><xyz>0 1 0</xyz></axis>
    </joint>"#;
    let e = bushkit_urdf::import_sdf_str(&four_bar_with(joint), "four_bar.sdf").expect_err("a loop");
    let e = e.to_string();
    assert!(
        e.contains("joint `joint_BC`: joints `joint_AB`, `joint_WA`, `joint_WC`, `joint_BC` form a loop through the ground"),
        "{e}"
    );
    assert!(e.contains("bushing"), "{e}");
}
