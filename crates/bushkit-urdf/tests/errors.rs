//! Bad input gives a typed error naming the element, its name and (when known) its line;
//! never a panic.

use bushkit_urdf::{UrdfError, import_urdf_file, import_urdf_str};

/// A valid two-link robot with `EXTRA` spliced in before `</robot>`.
fn robot(extra: &str) -> String {
    format!(
        r#"<robot name="r" xmlns:drake="http://drake.mit.edu">
  <link name="world"/>
  <link name="a"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="b"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <frame name="fa" link="a" xyz="0 0 0.1"/>
{extra}
</robot>"#
    )
}

fn bushing(frame_a: &str, frame_c: &str) -> String {
    format!(
        r#"  <drake:linear_bushing_rpy name="bb">
    <drake:bushing_frameA name="{frame_a}"/>
    <drake:bushing_frameC name="{frame_c}"/>
    <drake:bushing_torque_stiffness value="1 2 3"/>
    <drake:bushing_torque_damping value="1 2 3"/>
    <drake:bushing_force_stiffness value="1 2 3"/>
    <drake:bushing_force_damping value="1 2 3"/>
  </drake:linear_bushing_rpy>"#
    )
}

fn err(text: &str) -> UrdfError {
    match import_urdf_str(text, "bad.urdf") {
        Ok(i) => panic!("accepted: {:#?}", i.model),
        Err(e) => e,
    }
}

#[test]
fn the_valid_base_imports() {
    let imp = import_urdf_str(&robot(&bushing("fa", "b")), "ok.urdf").expect("import");
    assert_eq!(
        imp.model.bushings[0].body_a_from_frame_a.translation,
        [0.0, 0.0, 0.1]
    );
}

#[test]
fn malformed_xml_gives_its_line_and_column() {
    let e = err("<robot name=\"r\">\n  <link name=\"a\">\n</robot>");
    match &e {
        UrdfError::Xml { origin, line, .. } => assert_eq!((origin.as_str(), *line), ("bad.urdf", 3)),
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().starts_with("bad.urdf:3:"), "{e}");
}

#[test]
fn undeclared_prefix_other_than_drake_is_an_xml_error() {
    // `drake:` undeclared is read as Drake's namespace (a warning, see drake_models.rs); any
    // other undeclared prefix is malformed XML at its line.
    let e = err("<robot name=\"r\">\n  <link name=\"a\"/>\n  <gz:plugin/>\n</robot>");
    assert!(matches!(e, UrdfError::Xml { line: 3, .. }), "{e:?}");
    assert!(e.to_string().contains("gz"), "{e}");
}

#[test]
fn undeclared_drake_prefix_still_reports_drakes_missing_children() {
    // Read as Drake's namespace, the bushing's missing frame is an error at its own line.
    let e = err("<robot name=\"r\">\n  <link name=\"a\"/>\n  <drake:linear_bushing_rpy/>\n</robot>");
    assert!(e.to_string().starts_with("bad.urdf:3:"), "{e}");
    assert!(e.to_string().contains("missing <drake:bushing_frameA>"), "{e}");
}

#[test]
fn unknown_frame_is_named_with_a_hint() {
    let e = err(&robot(&bushing("fb", "b")));
    match &e {
        UrdfError::UnknownName(u) => {
            assert_eq!(
                (
                    u.element.as_str(),
                    u.name.as_str(),
                    u.kind,
                    u.target.as_str(),
                    u.line
                ),
                ("drake:linear_bushing_rpy", "bb", "frame", "fb", 7)
            );
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("did you mean `fa`?"), "{e}");
}

#[test]
fn missing_bushing_child_is_named() {
    let text = robot(&bushing("fa", "b").replace("<drake:bushing_force_damping value=\"1 2 3\"/>", ""));
    let e = err(&text);
    assert!(
        e.to_string().contains("missing <drake:bushing_force_damping>"),
        "{e}"
    );
    assert!(e.to_string().contains("`bb`"), "{e}");
}

#[test]
fn bad_numbers_are_named() {
    let e = err(&robot(&bushing("fa", "b").replace(
        "value=\"1 2 3\"/>\n    <drake:bushing_force_damping",
        "value=\"1 nan 3\"/>\n    <drake:bushing_force_damping",
    )));
    assert!(
        e.to_string()
            .contains("bushing_force_stiffness value=\"1 nan 3\""),
        "{e}"
    );
    let e = err(&robot(&bushing("fa", "b").replace(
        "<drake:bushing_torque_damping value=\"1 2 3\"/>",
        "<drake:bushing_torque_damping value=\"1 -2 3\"/>",
    )));
    assert!(e.to_string().contains("torque damping must be ≥ 0"), "{e}");
    let e = err(&robot(r#"<frame name="fz" link="a" xyz="0 0"/>"#));
    assert!(
        e.to_string().contains("<frame> `fz`") && e.to_string().contains("xyz"),
        "{e}"
    );
}

#[test]
fn unknown_links_are_named() {
    let e = err(&robot(r#"<frame name="fx" link="c"/>"#));
    assert!(
        matches!(&e, UrdfError::UnknownName(u) if u.kind == "link" && u.target == "c"),
        "{e:?}"
    );
    let e = err(&robot(
        r#"<joint name="j" type="fixed"><parent link="a"/><child link="bb"/></joint>"#,
    ));
    assert!(
        e.to_string()
            .contains("unknown link `bb` (did you mean `b`?) (child)"),
        "{e}"
    );
    let spring = r#"<drake:linear_spring_damper>
    <drake:linear_spring_damper_body_A name="a"/>
    <drake:linear_spring_damper_p_AP value="0 0 0"/>
    <drake:linear_spring_damper_body_B name="q"/>
    <drake:linear_spring_damper_p_BQ value="0 0 0"/>
    <drake:linear_spring_damper_free_length value="0.1"/>
    <drake:linear_spring_damper_stiffness value="1"/>
    <drake:linear_spring_damper_damping value="1"/>
  </drake:linear_spring_damper>"#;
    let e = err(&robot(spring));
    assert!(
        e.to_string()
            .contains("<drake:linear_spring_damper> `a-q`: unknown link `q`"),
        "{e}"
    );
}

#[test]
fn structural_errors_are_named() {
    let dup = r#"<link name="a"/>"#;
    assert!(err(&robot(dup)).to_string().contains("duplicate link name"));
    let lo = r#"<joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
<joint name="j2" type="fixed"><parent link="b"/><child link="a"/></joint>"#;
    let e = err(&robot(lo));
    assert!(
        e.to_string().contains("loop") || e.to_string().contains("already has the parent joint"),
        "{e}"
    );
    let two = r#"<joint name="j1" type="floating"><parent link="world"/><child link="b"/></joint>
<joint name="j2" type="floating"><parent link="a"/><child link="b"/></joint>"#;
    assert!(
        err(&robot(two))
            .to_string()
            .contains("already has the parent joint `j1`")
    );
    let massless = r#"<link name="m"/><joint name="j" type="revolute"><parent link="a"/><child link="m"/><limit lower="0" upper="1" velocity="1"/></joint>"#;
    let e = err(&robot(massless));
    assert!(e.to_string().contains("<link> `m`: the link has no mass"), "{e}");
    let neg = r#"<link name="n"><inertial><mass value="-1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>"#;
    assert!(err(&robot(neg)).to_string().contains("negative mass"));
    let npd = r#"<link name="n"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="-1" iyz="0" izz="1"/></inertial></link>"#;
    assert!(
        err(&robot(npd))
            .to_string()
            .contains("not positive semi-definite")
    );
    let axis =
        r#"<joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/></joint>"#;
    assert!(err(&robot(axis)).to_string().contains("<joint> `j`: <axis xyz>"));
    let nan =
        r#"<joint name="j" type="fixed"><origin xyz="0 NaN 0"/><parent link="a"/><child link="b"/></joint>"#;
    assert!(
        err(&robot(nan))
            .to_string()
            .contains("<joint> `j`: <origin> must be finite")
    );
    let limits = r#"<joint name="j" type="revolute"><parent link="a"/><child link="b"/><limit lower="1" upper="0" velocity="1"/></joint>"#;
    assert!(err(&robot(limits)).to_string().contains("lower 1 > upper 0"));
    let same = bushing("fa", "a");
    assert!(err(&robot(&same)).to_string().contains("both on body `a`"));
    let ground = r#"<link name="ground"/><joint name="g" type="floating"><parent link="world"/><child link="ground"/></joint>"#;
    assert!(
        err(&robot(ground))
            .to_string()
            .contains("`ground` is bushkit's fixed ground")
    );
}

#[test]
fn not_a_robot_and_urdf_rs_errors() {
    assert!(
        err("<sdf version=\"1.9\"/>")
            .to_string()
            .contains("root element must be <robot>")
    );
    let e = err(&robot(
        r#"<joint name="j" type="sideways"><parent link="a"/><child link="b"/></joint>"#,
    ));
    assert!(matches!(e, UrdfError::Urdf { .. }), "{e:?}");
    let deep = format!(
        "<robot name=\"r\">{}{}</robot>",
        "<a>".repeat(100),
        "</a>".repeat(100)
    );
    assert!(err(&deep).to_string().contains("nested deeper"));
    assert!(err("").to_string().contains("bad.urdf:1:1"));
}

#[test]
fn missing_file_is_an_io_error() {
    let e = import_urdf_file("/nonexistent/robot.urdf").expect_err("missing");
    assert!(
        matches!(&e, UrdfError::Io { origin, .. } if origin == "/nonexistent/robot.urdf"),
        "{e:?}"
    );
}
