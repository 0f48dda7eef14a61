//! Fixed, prismatic and merged (massless) links: a slider on a prismatic joint with limits
//! falls onto its lower limit and stays on its axis; a weight welded to it by a fixed joint
//! moves with it; a massless tool link becomes a frame of the slider.

use bushkit_urdf::{JointKind, import_urdf_str};
use rapier3d_f64::glamx::glam::DVec3;

const ROBOT: &str = r#"<robot name="slider" xmlns:drake="http://drake.mit.edu">
  <link name="world"/>
  <link name="rail"><inertial><mass value="3"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="rail_weld" type="fixed"><origin xyz="0 0 1"/><parent link="world"/><child link="rail"/></joint>
  <link name="slider"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="slide" type="prismatic">
    <origin xyz="0.2 0 0"/><parent link="rail"/><child link="slider"/>
    <axis xyz="0 0 2"/><limit lower="-0.1" upper="0.1" effort="0" velocity="0"/>
  </joint>
  <link name="weight"><inertial><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <joint name="weld" type="fixed"><origin xyz="0.05 0 0"/><parent link="slider"/><child link="weight"/></joint>
  <link name="tool0"/>
  <joint name="tool" type="fixed"><origin xyz="0 0 -0.02" rpy="0 0 1.5707963267948966"/><parent link="slider"/><child link="tool0"/></joint>
  <drake:linear_spring_damper name="s">
    <drake:linear_spring_damper_body_A name="tool0"/>
    <drake:linear_spring_damper_p_AP value="0.01 0 0"/>
    <drake:linear_spring_damper_body_B name="world"/>
    <drake:linear_spring_damper_p_BQ value="0 0 0"/>
    <drake:linear_spring_damper_free_length value="1"/>
    <drake:linear_spring_damper_stiffness value="0"/>
    <drake:linear_spring_damper_damping value="0"/>
  </drake:linear_spring_damper>
</robot>"#;

#[test]
fn massless_links_are_frames_and_fixed_bodies_are_fixed() {
    let imp = import_urdf_str(ROBOT, "slider.urdf").expect("import");
    assert!(imp.warnings.is_empty(), "{:?}", imp.warnings);
    let names: Vec<_> = imp
        .model
        .bodies
        .iter()
        .map(|b| (b.name.as_str(), b.fixed))
        .collect();
    assert_eq!(names, [("rail", true), ("slider", false), ("weight", false)]);
    let s = imp.model.spring("s").expect("spring");
    assert_eq!(s.body_a, "slider");
    // tool0 is yawed 90°: its x axis is the slider's y axis.
    let p = s.point_a;
    assert!(
        (p[0]).abs() < 1e-15 && (p[1] - 0.01).abs() < 1e-15 && (p[2] + 0.02).abs() < 1e-15,
        "{p:?}"
    );
    assert_eq!(s.body_b, "ground");
    let kinds: Vec<_> = imp
        .model
        .joints
        .iter()
        .map(|j| (j.name.as_str(), j.kind))
        .collect();
    assert_eq!(
        kinds,
        [
            (
                "slide",
                JointKind::Prismatic {
                    axis: [0.0, 0.0, 1.0],
                    limits: Some([-0.1, 0.1])
                }
            ),
            ("weld", JointKind::Fixed),
        ]
    );
}

#[test]
fn the_slider_falls_onto_its_limit_and_stays_on_its_axis() {
    let imp = import_urdf_str(ROBOT, "slider.urdf").expect("import");
    let (mut world, handles) = imp.build().expect("build");
    assert_eq!(world.physics.impulse_joints.len(), 2);
    let slider = handles.body("slider").expect("slider");
    let weight = handles.body("weight").expect("weight");
    for _ in 0..4000 {
        world.step().expect("step");
    }
    let ps = world.body(slider).expect("slider").position().translation;
    let pw = world.body(weight).expect("weight").position().translation;
    assert!((ps - DVec3::new(0.2, 0.0, 0.9)).length() < 1e-3, "slider at {ps}");
    assert!(
        (pw - ps - DVec3::new(0.05, 0.0, 0.0)).length() < 1e-3,
        "weight at {pw}"
    );
}
