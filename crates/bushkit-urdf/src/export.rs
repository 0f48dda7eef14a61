//! A bushkit [`Model`] → URDF or SDFormat 1.9 text with Drake's bushing and spring tags.
//!
//! What Drake's elements cannot hold is an error naming the element, never a silent change:
//! non-diagonal K or C, a preload or rest offset, a body with locked rotations. Every number is
//! written so that it parses back to the same `f64`.

use std::collections::HashSet;
use std::fmt::Write as _;

use bushkit_model::{
    JointKind, Model, ModelBody, ModelBushing, ModelJoint, ModelPose, ModelShape, ModelSpring,
};

use crate::error::UrdfError;
use crate::import::GRAVITY;
use crate::math::{num, num3, xml_escape, xyz_rpy};
use crate::xml::DRAKE_NS;

/// A bushing ready to write: its frame names and diagonal coefficients.
struct Bushing<'m> {
    b: &'m ModelBushing,
    frame_a: String,
    frame_c: String,
    /// (x, y, z, rx, ry, rz).
    k: [f64; 6],
    c: [f64; 6],
}

/// What both writers need, checked once.
struct Plan<'m> {
    bushings: Vec<Bushing<'m>>,
    /// Something is attached to the ground: write a `ground` link welded to `world`.
    uses_ground: bool,
    /// The joint whose child each body is (bodies without one are free or welded to `world`).
    parent_joint: std::collections::HashMap<&'m str, &'m ModelJoint>,
}

fn export_err(kind: &'static str, name: &str, message: impl Into<String>) -> UrdfError {
    UrdfError::Export {
        kind,
        name: name.to_owned(),
        message: message.into(),
    }
}

fn diagonal(b: &ModelBushing, what: &str, m: &[[f64; 6]; 6]) -> Result<[f64; 6], UrdfError> {
    const AXES: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];
    for i in 0..6 {
        for j in 0..6 {
            if i != j && m[i][j] != 0.0 {
                return Err(export_err(
                    "bushing",
                    &b.name,
                    format!(
                        "{what} ({}, {}) = {} is off the diagonal; Drake's drake:linear_bushing_rpy holds a \
                         diagonal {what} only (keep this model as an assembly file)",
                        AXES[i], AXES[j], m[i][j]
                    ),
                ));
            }
        }
    }
    Ok(std::array::from_fn(|i| m[i][i]))
}

fn plan(model: &Model, sdf: bool) -> Result<Plan<'_>, UrdfError> {
    let mut names: HashSet<String> = HashSet::new();
    for b in &model.bodies {
        if b.name == "world" || b.name == "ground" || b.name.is_empty() {
            return Err(export_err(
                "body",
                &b.name,
                "the name is reserved (or empty) in URDF",
            ));
        }
        if b.lock_rotations {
            return Err(export_err(
                "body",
                &b.name,
                "lock_rotations has no URDF/SDFormat equivalent (a free body translating without rotating)",
            ));
        }
        names.insert(b.name.clone());
    }
    names.insert("world".into());
    names.insert("ground".into());
    let mut unique = |wanted: String| {
        let mut n = wanted.clone();
        let mut i = 2;
        while names.contains(&n) {
            n = format!("{wanted}_{i}");
            i += 1;
        }
        names.insert(n.clone());
        n
    };
    let mut bushings = Vec::with_capacity(model.bushings.len());
    for b in &model.bushings {
        let k = diagonal(b, "stiffness", &b.stiffness)?;
        let c = diagonal(b, "damping", &b.damping)?;
        if b.preload.iter().any(|x| *x != 0.0) {
            return Err(export_err(
                "bushing",
                &b.name,
                format!("preload {:?} has no Drake equivalent", b.preload),
            ));
        }
        if b.rest.iter().any(|x| *x != 0.0) {
            return Err(export_err(
                "bushing",
                &b.name,
                format!("rest offset {:?} has no Drake equivalent", b.rest),
            ));
        }
        let frame_a = unique(format!("{}_frameA", b.name));
        let frame_c = unique(format!("{}_frameC", b.name));
        bushings.push(Bushing {
            b,
            frame_a,
            frame_c,
            k,
            c,
        });
    }
    let known = |n: &str| n == "ground" || model.body(n).is_some();
    for b in &model.bushings {
        for n in [&b.body_a, &b.body_c] {
            if !known(n) {
                return Err(export_err("bushing", &b.name, format!("unknown body `{n}`")));
            }
        }
    }
    for s in &model.springs {
        for n in [&s.body_a, &s.body_b] {
            if !known(n) {
                return Err(export_err("spring", &s.name, format!("unknown body `{n}`")));
            }
        }
    }
    let parent_joint = joint_tree(model, sdf)?;
    let uses_ground = model
        .bushings
        .iter()
        .any(|b| b.body_a == "ground" || b.body_c == "ground")
        || model
            .springs
            .iter()
            .any(|s| s.body_a == "ground" || s.body_b == "ground")
        || model.joints.iter().any(|j| j.parent == "ground");
    Ok(Plan {
        bushings,
        uses_ground,
        parent_joint,
    })
}

/// Checks the joints against what the format holds (a tree of joints, the child posed at the
/// joint's zero; in URDF the joint frame is the child body's frame, SDFormat writes it as the
/// joint's `<pose>`) and maps each child body to its joint.
fn joint_tree(model: &Model, sdf: bool) -> Result<std::collections::HashMap<&str, &ModelJoint>, UrdfError> {
    let mut parent_joint = std::collections::HashMap::new();
    let err = |j: &ModelJoint, m: String| export_err("joint", &j.name, m);
    for j in &model.joints {
        let Some(child) = model.body(&j.child) else {
            return Err(err(j, format!("child `{}` is not a body of the model", j.child)));
        };
        if j.parent != "ground" && model.body(&j.parent).is_none() {
            return Err(err(j, format!("unknown parent body `{}`", j.parent)));
        }
        if child.fixed {
            return Err(err(
                j,
                format!("child `{}` is fixed to the world as well", j.child),
            ));
        }
        if parent_joint.insert(j.child.as_str(), j).is_some() {
            return Err(err(
                j,
                format!(
                    "body `{}` is the child of two joints (URDF and SDFormat hold a tree)",
                    j.child
                ),
            ));
        }
        let child_from_joint = j.child_from_joint.to_pose();
        if !sdf
            && (child_from_joint.translation.length() > 1e-12
                || rotation_gap(child_from_joint.rotation, ModelPose::IDENTITY.to_pose().rotation) > 1e-12)
        {
            return Err(err(
                j,
                "the joint frame is not the child body's frame (a link merged into the body, or an \
                 SDFormat joint <pose>); URDF cannot hold it: export as SDFormat"
                    .into(),
            ));
        }
        // The child must be where the joint at zero puts it.
        let world_from_parent = if j.parent == "ground" {
            ModelPose::IDENTITY.to_pose()
        } else {
            model
                .body(&j.parent)
                .map_or(ModelPose::IDENTITY.to_pose(), |p| p.assembly_from_body.to_pose())
        };
        let expected = world_from_parent * j.parent_from_joint.to_pose() * child_from_joint.inverse();
        let actual = child.assembly_from_body.to_pose();
        if (expected.translation - actual.translation).length() > 1e-9
            || rotation_gap(expected.rotation, actual.rotation) > 1e-9
        {
            return Err(err(
                j,
                format!(
                    "child `{}` is not at the joint's zero position; both formats pose it by the joint",
                    j.child
                ),
            ));
        }
    }
    // No loops: walking up from any body reaches the ground or a free body.
    for b in &model.bodies {
        let mut at = b.name.as_str();
        for _ in 0..=model.joints.len() {
            match parent_joint.get(at) {
                Some(j) => at = j.parent.as_str(),
                None => break,
            }
        }
        if let Some(j) = parent_joint.get(at) {
            return Err(err(j, format!("the joints form a loop through body `{at}`")));
        }
    }
    Ok(parent_joint)
}

/// The angle (rad) of the rotation between two unit quaternions, accurate near zero (where
/// `acos` of the dot product loses half the digits).
fn rotation_gap(a: rapier3d_f64::glamx::glam::DQuat, b: rapier3d_f64::glamx::glam::DQuat) -> f64 {
    let d = a.inverse() * b;
    2.0 * d.xyz().length().min(1.0).asin()
}

/// The joint's type attribute (the same in URDF, where a ball joint is a `<drake:joint>`, and
/// SDFormat).
fn joint_type(j: &ModelJoint) -> &'static str {
    match j.kind {
        JointKind::Fixed => "fixed",
        JointKind::Revolute { limits: Some(_), .. } => "revolute",
        JointKind::Revolute { limits: None, .. } => "continuous",
        JointKind::Prismatic { .. } => "prismatic",
        JointKind::Spherical => "ball",
    }
}

fn joint_axis_limits(j: &ModelJoint) -> (Option<[f64; 3]>, Option<[f64; 2]>) {
    match j.kind {
        JointKind::Revolute { axis, limits } | JointKind::Prismatic { axis, limits } => (Some(axis), limits),
        JointKind::Fixed | JointKind::Spherical => (None, None),
    }
}

fn urdf_joint(out: &mut String, j: &ModelJoint) -> Result<(), UrdfError> {
    let kind = joint_type(j);
    if j.spring.is_some() {
        return Err(export_err(
            "joint",
            &j.name,
            "URDF has no joint spring; export as SDFormat (<spring_stiffness>)",
        ));
    }
    // Drake reads a ball joint in URDF as its custom <drake:joint type="ball">.
    let element = if j.kind == JointKind::Spherical {
        "drake:joint"
    } else {
        "joint"
    };
    let _ = writeln!(
        out,
        "  <{element} name=\"{}\" type=\"{kind}\">\n    {}\n    <parent link=\"{}\"/>\n    <child link=\"{}\"/>",
        xml_escape(&j.name),
        origin(&j.parent_from_joint),
        xml_escape(&j.parent),
        xml_escape(&j.child)
    );
    let (axis, limits) = joint_axis_limits(j);
    if let Some(a) = axis {
        let _ = writeln!(out, "    <axis xyz=\"{}\"/>", num3(a));
    }
    if let Some(l) = limits {
        // An infinite side is left out: Drake (and bushkit) read a missing side as no limit.
        let side = |name: &str, x: f64| {
            if x.is_finite() {
                format!(" {name}=\"{}\"", num(x))
            } else {
                String::new()
            }
        };
        let _ = writeln!(
            out,
            "    <limit{}{} effort=\"0\" velocity=\"0\"/>",
            side("lower", l[0]),
            side("upper", l[1])
        );
    }
    if j.damping != 0.0 {
        let _ = writeln!(out, "    <dynamics damping=\"{}\"/>", num(j.damping));
    }
    let _ = writeln!(out, "  </{element}>");
    Ok(())
}

fn sdf_joint(out: &mut String, j: &ModelJoint) -> Result<(), UrdfError> {
    let kind = joint_type(j);
    let _ = writeln!(
        out,
        "    <joint name=\"{}\" type=\"{kind}\">\n      <parent>{}</parent>\n      <child>{}</child>",
        xml_escape(&j.name),
        xml_escape(&j.parent),
        xml_escape(&j.child)
    );
    let c = j.child_from_joint.to_pose();
    if c.translation.length() > 0.0 || c.rotation != rapier3d_f64::glamx::glam::DQuat::IDENTITY {
        // The joint frame relative to the child link (SDFormat's default for a joint pose).
        let _ = writeln!(out, "      {}", sdf_pose(&j.child_from_joint));
    }
    let (axis, limits) = joint_axis_limits(j);
    if let Some(a) = axis {
        let _ = writeln!(out, "      <axis>\n        <xyz>{}</xyz>", num3(a));
        if let Some(l) = limits {
            // An infinite side is left out (SDFormat's default is no limit).
            let _ = writeln!(out, "        <limit>");
            for (name, x) in [("lower", l[0]), ("upper", l[1])] {
                if x.is_finite() {
                    let _ = writeln!(out, "          <{name}>{}</{name}>", num(x));
                }
            }
            let _ = writeln!(out, "        </limit>");
        }
        if j.damping != 0.0 || j.spring.is_some() {
            let _ = writeln!(out, "        <dynamics>");
            if j.damping != 0.0 {
                let _ = writeln!(out, "          <damping>{}</damping>", num(j.damping));
            }
            if let Some(s) = j.spring {
                let _ = writeln!(
                    out,
                    "          <spring_stiffness>{}</spring_stiffness>\n          <spring_reference>{}</spring_reference>",
                    num(s.stiffness),
                    num(s.reference)
                );
            }
            let _ = writeln!(out, "        </dynamics>");
        }
        let _ = writeln!(out, "      </axis>");
    } else if j.kind == JointKind::Spherical && j.damping != 0.0 && j.spring.is_none() {
        // SDFormat gives a ball joint no axis, but Drake reads the damping of a ball joint from
        // its first <axis> (the direction is unused: the damper acts on all three rotations).
        let _ = writeln!(
            out,
            "      <axis>\n        <xyz>0 0 1</xyz>\n        <dynamics>\n          <damping>{}</damping>\n        </dynamics>\n      </axis>",
            num(j.damping)
        );
    } else if j.damping != 0.0 || j.spring.is_some() {
        return Err(export_err(
            "joint",
            &j.name,
            format!(
                "a {} joint has no coordinate for a damper or spring",
                j.kind.label()
            ),
        ));
    }
    out.push_str("    </joint>\n");
    Ok(())
}

fn header(model: &Model, out: &mut String, format: &str) {
    let _ = writeln!(out, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        out,
        "<!-- {format} written by bushkit-urdf from the bushkit model `{}`. SI units. -->",
        xml_escape(&model.name).replace("--", "- -")
    );
    if model.gravity != GRAVITY {
        let _ = writeln!(
            out,
            "<!-- The model's gravity is ({}) m/s^2; {format} cannot hold it and Drake (and bushkit's importer) \
             use (0, 0, -9.81). -->",
            num3(model.gravity).replace(' ', ", ")
        );
    }
}

/// URDF `<origin>` of a pose.
fn origin(p: &ModelPose) -> String {
    let (xyz, rpy) = xyz_rpy(p);
    format!("<origin xyz=\"{}\" rpy=\"{}\"/>", num3(xyz), num3(rpy))
}

/// SDFormat `<pose>` of a pose.
fn sdf_pose(p: &ModelPose) -> String {
    let (xyz, rpy) = xyz_rpy(p);
    format!("<pose>{} {}</pose>", num3(xyz), num3(rpy))
}

/// The rotation that takes URDF's z axis (cylinders, capsules) to bushkit's y axis.
const Z_TO_Y_RPY: &str = "1.5707963267948966 0 0";

/// URDF `<origin>` and `<geometry>` of a shape.
fn urdf_geometry(s: &ModelShape) -> (String, String) {
    let centred = "<origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>".to_owned();
    let along_y = format!("<origin xyz=\"0 0 0\" rpy=\"{Z_TO_Y_RPY}\"/>");
    match *s {
        ModelShape::Ball { radius } => (centred, format!("<sphere radius=\"{}\"/>", num(radius))),
        ModelShape::Cuboid { half_extents: e } => (
            centred,
            format!("<box size=\"{}\"/>", num3([2.0 * e[0], 2.0 * e[1], 2.0 * e[2]])),
        ),
        ModelShape::Cylinder { half_height, radius } => (
            along_y,
            format!(
                "<cylinder radius=\"{}\" length=\"{}\"/>",
                num(radius),
                num(2.0 * half_height)
            ),
        ),
        ModelShape::Capsule { half_height, radius } => (
            along_y,
            format!(
                "<capsule radius=\"{}\" length=\"{}\"/>",
                num(radius),
                num(2.0 * half_height)
            ),
        ),
    }
}

/// SDFormat `<pose>` and `<geometry>` content of a shape.
fn sdf_geometry(s: &ModelShape) -> (String, String) {
    let centred = "<pose>0 0 0 0 0 0</pose>".to_owned();
    let along_y = format!("<pose>0 0 0 {Z_TO_Y_RPY}</pose>");
    match *s {
        ModelShape::Ball { radius } => (
            centred,
            format!("<sphere><radius>{}</radius></sphere>", num(radius)),
        ),
        ModelShape::Cuboid { half_extents: e } => (
            centred,
            format!(
                "<box><size>{}</size></box>",
                num3([2.0 * e[0], 2.0 * e[1], 2.0 * e[2]])
            ),
        ),
        ModelShape::Cylinder { half_height, radius } => (
            along_y,
            format!(
                "<cylinder><radius>{}</radius><length>{}</length></cylinder>",
                num(radius),
                num(2.0 * half_height)
            ),
        ),
        ModelShape::Capsule { half_height, radius } => (
            along_y,
            format!(
                "<capsule><radius>{}</radius><length>{}</length></capsule>",
                num(radius),
                num(2.0 * half_height)
            ),
        ),
    }
}

fn inertia_attrs(b: &ModelBody) -> String {
    let i = &b.inertia;
    format!(
        "ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"",
        num(i[0][0]),
        num(i[0][1]),
        num(i[0][2]),
        num(i[1][1]),
        num(i[1][2]),
        num(i[2][2])
    )
}

/// How a Drake element's children are written: URDF as `<drake:tag attribute="value"/>`,
/// SDFormat as `<drake:tag>value</drake:tag>`.
#[derive(Clone, Copy)]
enum Dialect {
    Urdf,
    Sdf,
}

/// A child of a Drake element: tag (without `drake:`), its URDF attribute, and the value as
/// written (already escaped).
type DrakeTag = (&'static str, &'static str, String);

/// `<drake:{tag} name="…">` with its children, at `indent`.
fn write_drake(
    out: &mut String,
    dialect: Dialect,
    indent: &str,
    tag: &str,
    name: &str,
    children: &[DrakeTag],
) {
    let _ = writeln!(out, "{indent}<drake:{tag} name=\"{}\">", xml_escape(name));
    for (child, attribute, value) in children {
        let _ = match dialect {
            Dialect::Urdf => writeln!(out, "{indent}  <drake:{child} {attribute}=\"{value}\"/>"),
            Dialect::Sdf => writeln!(out, "{indent}  <drake:{child}>{value}</drake:{child}>"),
        };
    }
    let _ = writeln!(out, "{indent}</drake:{tag}>");
}

/// The children of `drake:linear_bushing_rpy` (Drake orders torque before force).
fn bushing_tags(p: &Bushing<'_>) -> Vec<DrakeTag> {
    let (k, c) = (p.k, p.c);
    vec![
        ("bushing_frameA", "name", xml_escape(&p.frame_a)),
        ("bushing_frameC", "name", xml_escape(&p.frame_c)),
        ("bushing_torque_stiffness", "value", num3([k[3], k[4], k[5]])),
        ("bushing_torque_damping", "value", num3([c[3], c[4], c[5]])),
        ("bushing_force_stiffness", "value", num3([k[0], k[1], k[2]])),
        ("bushing_force_damping", "value", num3([c[0], c[1], c[2]])),
    ]
}

/// The children of `drake:linear_spring_damper`.
fn spring_tags(s: &ModelSpring) -> Vec<DrakeTag> {
    vec![
        ("linear_spring_damper_body_A", "name", xml_escape(&s.body_a)),
        ("linear_spring_damper_p_AP", "value", num3(s.point_a)),
        ("linear_spring_damper_body_B", "name", xml_escape(&s.body_b)),
        ("linear_spring_damper_p_BQ", "value", num3(s.point_b)),
        ("linear_spring_damper_free_length", "value", num(s.free_length)),
        ("linear_spring_damper_stiffness", "value", num(s.stiffness)),
        ("linear_spring_damper_damping", "value", num(s.damping)),
    ]
}

/// The model as URDF with Drake's extensions.
///
/// Every body is a link with an `<inertial>` (COM and tensor in the body axes) hanging on a
/// `floating` joint from `world` whose `<origin>` is the body's pose (a `fixed` joint for fixed
/// bodies). Elements attached to the ground use a `ground` link welded to `world`. Bushings
/// become two `<frame>`s and a `<drake:linear_bushing_rpy name=...>`, springs a
/// `<drake:linear_spring_damper name=...>`.
///
/// **Drake's URDF parser discards the `<origin>` of floating joints** and puts those bodies at
/// the identity; bushkit's importer keeps it. To load the posed model in Drake use
/// [`export_sdf`].
///
/// # Errors
/// [`UrdfError::Export`] naming the element for a non-diagonal K or C, a preload, a rest offset,
/// `lock_rotations`, or a body named `world`/`ground`; for a joint URDF cannot hold (a joint
/// spring, a joint frame that is not the child's frame, a loop, a child away from the joint's
/// zero). Ball joints are written as Drake's `<drake:joint type="ball">`; a one-sided limit
/// omits the infinite side (Drake reads a missing `lower`/`upper` as no limit).
pub fn export_urdf(model: &Model) -> Result<String, UrdfError> {
    let plan = plan(model, false)?;
    let mut out = String::new();
    header(model, &mut out, "URDF");
    let _ = writeln!(
        out,
        "<!-- Drake ignores the <origin> of floating joints (bodies start at the identity): use the SDFormat export to keep the poses. -->"
    );
    let _ = writeln!(
        out,
        "<robot name=\"{}\" xmlns:drake=\"{DRAKE_NS}\">",
        xml_escape(&model.name)
    );
    let _ = writeln!(out, "  <link name=\"world\"/>");
    if plan.uses_ground {
        let _ = writeln!(out, "  <link name=\"ground\"/>");
        let _ = writeln!(
            out,
            "  <joint name=\"ground_weld\" type=\"fixed\">\n    <parent link=\"world\"/>\n    <child link=\"ground\"/>\n  </joint>"
        );
    }
    for b in &model.bodies {
        let name = xml_escape(&b.name);
        let _ = writeln!(out, "  <link name=\"{name}\">");
        let _ = writeln!(out, "    <inertial>");
        let _ = writeln!(out, "      <origin xyz=\"{}\" rpy=\"0 0 0\"/>", num3(b.com));
        let _ = writeln!(out, "      <mass value=\"{}\"/>", num(b.mass));
        let _ = writeln!(out, "      <inertia {}/>", inertia_attrs(b));
        let _ = writeln!(out, "    </inertial>");
        if let Some(s) = &b.shape {
            let (o, g) = urdf_geometry(s);
            let _ = writeln!(
                out,
                "    <visual>\n      {o}\n      <geometry>{g}</geometry>\n    </visual>"
            );
            if b.collider {
                let _ = writeln!(
                    out,
                    "    <collision>\n      {o}\n      <geometry>{g}</geometry>\n    </collision>"
                );
            }
        }
        let _ = writeln!(out, "  </link>");
        if let Some(j) = plan.parent_joint.get(b.name.as_str()) {
            urdf_joint(&mut out, j)?;
            continue;
        }
        let (suffix, kind) = if b.fixed {
            ("weld", "fixed")
        } else {
            ("floating", "floating")
        };
        let _ = writeln!(
            out,
            "  <joint name=\"{name}_{suffix}\" type=\"{kind}\">\n    {}\n    <parent link=\"world\"/>\n    <child link=\"{name}\"/>\n  </joint>",
            origin(&b.assembly_from_body)
        );
    }
    for p in &plan.bushings {
        for (frame, link, pose) in [
            (&p.frame_a, &p.b.body_a, &p.b.body_a_from_frame_a),
            (&p.frame_c, &p.b.body_c, &p.b.body_c_from_frame_c),
        ] {
            let (xyz, rpy) = xyz_rpy(pose);
            let _ = writeln!(
                out,
                "  <frame name=\"{}\" link=\"{}\" xyz=\"{}\" rpy=\"{}\"/>",
                xml_escape(frame),
                xml_escape(link),
                num3(xyz),
                num3(rpy)
            );
        }
        write_drake(
            &mut out,
            Dialect::Urdf,
            "  ",
            "linear_bushing_rpy",
            &p.b.name,
            &bushing_tags(p),
        );
    }
    for s in &model.springs {
        write_drake(
            &mut out,
            Dialect::Urdf,
            "  ",
            "linear_spring_damper",
            &s.name,
            &spring_tags(s),
        );
    }
    out.push_str("</robot>\n");
    Ok(out)
}

/// The model as SDFormat 1.9 with Drake's extensions, which Drake loads with every body where
/// the model has it.
///
/// One `<model>`: every body a `<link>` with its `<pose>` (relative to the model frame, which
/// is the world) and `<inertial>`; free bodies need no joint, fixed bodies get a `fixed` joint
/// to `world`; bushing frames are `<frame attached_to=...>` with their `<pose>` relative to the
/// link; elements on the ground use a `ground` link welded to `world`. Bushings and springs use
/// Drake's SDFormat syntax (values as element text). Joints are `<joint>`s with their axis
/// (in the joint frame), limits, damping and spring; the joint frame is the joint's `<pose>`
/// relative to the child link when it is not the child's frame.
///
/// # Errors
/// As [`export_urdf`], except that joint springs and joint frames away from the child body's
/// frame are written.
pub fn export_sdf(model: &Model) -> Result<String, UrdfError> {
    let plan = plan(model, true)?;
    let mut out = String::new();
    header(model, &mut out, "SDFormat");
    let _ = writeln!(out, "<sdf version=\"1.9\" xmlns:drake=\"{DRAKE_NS}\">");
    let _ = writeln!(out, "  <model name=\"{}\">", xml_escape(&model.name));
    if plan.uses_ground {
        let _ = writeln!(out, "    <link name=\"ground\"/>");
        let _ = writeln!(
            out,
            "    <joint name=\"ground_weld\" type=\"fixed\">\n      <parent>world</parent>\n      <child>ground</child>\n    </joint>"
        );
    }
    for b in &model.bodies {
        let name = xml_escape(&b.name);
        let i = &b.inertia;
        let _ = writeln!(out, "    <link name=\"{name}\">");
        let _ = writeln!(out, "      {}", sdf_pose(&b.assembly_from_body));
        let _ = writeln!(
            out,
            "      <inertial>\n        <pose>{} 0 0 0</pose>\n        <mass>{}</mass>\n        <inertia>\n          <ixx>{}</ixx>\n          <ixy>{}</ixy>\n          <ixz>{}</ixz>\n          <iyy>{}</iyy>\n          <iyz>{}</iyz>\n          <izz>{}</izz>\n        </inertia>\n      </inertial>",
            num3(b.com),
            num(b.mass),
            num(i[0][0]),
            num(i[0][1]),
            num(i[0][2]),
            num(i[1][1]),
            num(i[1][2]),
            num(i[2][2])
        );
        if let Some(s) = &b.shape {
            let (p, g) = sdf_geometry(s);
            let _ = writeln!(
                out,
                "      <visual name=\"visual\">\n        {p}\n        <geometry>{g}</geometry>\n      </visual>"
            );
            if b.collider {
                let _ = writeln!(
                    out,
                    "      <collision name=\"collision\">\n        {p}\n        <geometry>{g}</geometry>\n      </collision>"
                );
            }
        }
        let _ = writeln!(out, "    </link>");
        if let Some(j) = plan.parent_joint.get(b.name.as_str()) {
            sdf_joint(&mut out, j)?;
        }
        if b.fixed {
            let _ = writeln!(
                out,
                "    <joint name=\"{name}_weld\" type=\"fixed\">\n      <parent>world</parent>\n      <child>{name}</child>\n    </joint>"
            );
        }
    }
    for p in &plan.bushings {
        for (frame, link, pose) in [
            (&p.frame_a, &p.b.body_a, &p.b.body_a_from_frame_a),
            (&p.frame_c, &p.b.body_c, &p.b.body_c_from_frame_c),
        ] {
            let _ = writeln!(
                out,
                "    <frame name=\"{}\" attached_to=\"{}\">\n      {}\n    </frame>",
                xml_escape(frame),
                xml_escape(link),
                sdf_pose(pose)
            );
        }
        write_drake(
            &mut out,
            Dialect::Sdf,
            "    ",
            "linear_bushing_rpy",
            &p.b.name,
            &bushing_tags(p),
        );
    }
    for s in &model.springs {
        write_drake(
            &mut out,
            Dialect::Sdf,
            "    ",
            "linear_spring_damper",
            &s.name,
            &spring_tags(s),
        );
    }
    out.push_str("  </model>\n</sdf>\n");
    Ok(out)
}
