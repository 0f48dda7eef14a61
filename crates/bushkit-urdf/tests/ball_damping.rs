//! A ball joint's damping as Drake reads it: in SDFormat from the ball joint's first `<axis>`
//! (`<dynamics><damping>`, Drake's `ParseJointDamping` for `sdf::JointType::BALL`), in URDF from
//! `<drake:joint type="ball">`'s `<dynamics damping>` (Drake's `ParseJointDynamics`). Both import,
//! build to a damper whose couple is `−c·ω_rel` (hand value at the file's pose, where the joint
//! frames coincide), and are written back by both exporters to the same damping.

use bushkit_core::ForceElement;
use bushkit_urdf::{JointKind, export_sdf, export_urdf, import_sdf_str, import_urdf_str};
use rapier3d_f64::glamx::glam::DVec3;

const C: f64 = 0.35;

fn sdf() -> String {
    format!(
        r#"<sdf version="1.9">
  <model name="ball_pendulum">
    <link name="post"><pose>0 0 1 0 0 0</pose>
      <inertial><mass>4</mass><inertia><ixx>0.1</ixx><iyy>0.1</iyy><izz>0.1</izz></inertia></inertial>
    </link>
    <joint name="weld" type="fixed"><parent>world</parent><child>post</child></joint>
    <link name="bob"><pose>0.1 0 0.7 0 0 0.3</pose>
      <inertial><pose>0 0 -0.3 0 0 0</pose><mass>0.8</mass>
        <inertia><ixx>0.004</ixx><iyy>0.005</iyy><izz>0.002</izz></inertia></inertial>
    </link>
    <joint name="shoulder" type="ball">
      <parent>post</parent><child>bob</child>
      <axis><xyz>0 0 1</xyz><dynamics><damping>{C}</damping></dynamics></axis>
    </joint>
  </model>
</sdf>"#
    )
}

/// The damper's couple on the bob equals −c·(ω_bob − ω_post) at the file's pose.
fn check_damper(imp: &bushkit_urdf::Imported, what: &str) {
    let j = imp.model.joint("shoulder").expect("shoulder");
    assert_eq!(j.kind, JointKind::Spherical, "{what}");
    assert_eq!(j.damping, C, "{what}");
    assert!(j.spring.is_none(), "{what}");
    let (world, handles) = imp.build().expect("a damped ball joint builds");
    assert_eq!(world.custom.len(), 1, "{what}: the damper is one element");
    let (_, e) = world.custom.iter().next().expect("one element");
    assert_eq!(e.name(), "shoulder");
    let [a, b] = e.bodies();
    let (sa, sb) = (world.state(a).expect("a"), world.state(b).expect("b"));
    let (mut sa, mut sb) = (sa, sb);
    sa.angvel = DVec3::new(0.2, -0.1, 0.05);
    sb.angvel = DVec3::new(-0.7, 1.3, 0.4);
    let w = e.wrench(&sa, &sb);
    let expected = -(sb.angvel - sa.angvel) * C;
    assert!(
        (w.on_b.torque - expected).length() < 1e-12,
        "{what}: {:?} vs {expected:?}",
        w.on_b.torque
    );
    assert!(w.on_b.force.length() < 1e-12, "{what}");
    assert!(handles.body("bob").is_some());
}

#[test]
fn sdformat_ball_damping_imports_builds_and_round_trips() {
    let imp = import_sdf_str(&sdf(), "ball.sdf").expect("Drake reads ball damping: so does bushkit");
    assert!(imp.warnings.is_empty(), "{:#?}", imp.warnings);
    check_damper(&imp, "sdf");

    let text = export_sdf(&imp.model).expect("SDFormat holds ball damping");
    assert!(text.contains(&format!("<damping>{C}</damping>")), "{text}");
    let back = import_sdf_str(&text, "back.sdf").expect("reimport");
    check_damper(&back, "sdf round trip");
}

#[test]
fn urdf_ball_damping_is_drakes_drake_joint_dynamics() {
    let imp = import_sdf_str(&sdf(), "ball.sdf").expect("import");
    let urdf = export_urdf(&imp.model).expect("URDF holds a damped ball joint as drake:joint");
    let start = urdf
        .find("<drake:joint name=\"shoulder\" type=\"ball\">")
        .expect(&urdf);
    let end = start + urdf[start..].find("</drake:joint>").expect("closed");
    assert!(
        urdf[start..end].contains(&format!("<dynamics damping=\"{C}\"/>")),
        "{}",
        &urdf[start..end]
    );
    let back = import_urdf_str(&urdf, "ball.urdf").expect("reimport");
    check_damper(&back, "urdf");
}
