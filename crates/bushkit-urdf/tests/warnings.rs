//! Everything bushkit does not read is a warning with the tag and its line, never silence.

use bushkit_urdf::import_urdf_str;

const ROBOT: &str = r#"<?xml version="1.0"?>
<robot name="w" xmlns:drake="http://drake.mit.edu">
  <link name="world"/>
  <link name="a">
    <inertial>
      <mass value="1"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
    <collision>
      <geometry><mesh filename="package://a.stl"/></geometry>
    </collision>
    <sensor name="imu"/>
  </link>
  <link name="b">
    <inertial>
      <mass value="1"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="slide" type="planar">
    <parent link="world"/>
    <child link="a"/>
  </joint>
  <joint name="hinge" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="0.5" friction="0.2"/>
    <mimic joint="slide"/>
  </joint>
  <gazebo reference="a"><material>Gazebo/Red</material></gazebo>
  <transmission name="t1"><type>SimpleTransmission</type></transmission>
  <drake:collision_filter_group name="g"><drake:member link="a"/></drake:collision_filter_group>
  <linear_bushing_rpy/>
</robot>
"#;

fn find<'a>(warnings: &'a [String], needle: &str) -> &'a str {
    warnings
        .iter()
        .find(|w| w.contains(needle))
        .unwrap_or_else(|| panic!("no warning with `{needle}` in {warnings:#?}"))
}

#[test]
fn unsupported_tags_are_warned_about_with_their_line() {
    let imp = import_urdf_str(ROBOT, "w.urdf").expect("import");
    let w = &imp.warnings;
    assert!(find(w, "<gazebo>").starts_with("w.urdf:31:"), "{w:?}");
    assert!(find(w, "<transmission>").starts_with("w.urdf:32:"));
    assert!(find(w, "<drake:collision_filter_group>").starts_with("w.urdf:33:"));
    assert!(
        find(w, "<linear_bushing_rpy>").contains("xmlns:drake"),
        "namespace hint"
    );
    assert!(find(w, "<sensor>").starts_with("w.urdf:12:"));
    assert!(find(w, "mesh `package://a.stl`").starts_with("w.urdf:4:"));
    assert!(find(w, "planar joint `slide`").starts_with("w.urdf:20:"));
    assert!(find(w, "<dynamics friction> of joint `hinge` is not modelled").starts_with("w.urdf:28:"));
    assert!(find(w, "<mimic>").starts_with("w.urdf:29:"));
    assert!(find(w, "joint `hinge` has no <limit>").contains("unlimited"));
    assert_eq!(w.len(), 10, "{w:#?}");
    // The planar joint is dropped: `a` is a free body; the revolute joint is kept, unlimited.
    assert_eq!(imp.model.joints.len(), 1);
    // The damping is read (as Drake reads it), the friction only warned about.
    assert_eq!(imp.model.joints[0].damping, 0.5);
    assert_eq!(imp.model.bodies.len(), 2);
}

#[test]
fn zero_mass_and_zero_inertia_are_noted() {
    let text = r#"<robot name="z">
  <link name="world"/>
  <link name="dummy"><inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <link name="point"><inertial><mass value="1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="j0" type="fixed"><parent link="point"/><child link="dummy"/></joint>
</robot>"#;
    let imp = import_urdf_str(text, "z.urdf").expect("import");
    find(&imp.warnings, "`dummy` has mass 0");
    find(&imp.warnings, "principal moment of inertia is 0");
    assert_eq!(imp.model.bodies.len(), 1, "dummy is a frame of `point`");
}
