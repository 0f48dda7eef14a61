//! SDFormat (1.6–1.10, as Drake reads it) → a bushkit [`Model`].
//!
//! One `<model>`: links with their poses (resolved through `relative_to`, frames and joints),
//! inertials and collision shapes; joints (`fixed`, `revolute`, `continuous`, `prismatic`,
//! `ball`) with their frames, axes, limits, damping and springs; Drake's
//! `<drake:linear_bushing_rpy>` (and `<drake:linear_spring_damper>`, which bushkit's writer
//! emits although Drake's SDFormat parser does not read it). Massless links follow the URDF
//! importer's rules; SDFormat's defaults apply (a link without `<inertial>` has 1 kg and a unit
//! inertia, as in libsdformat and Drake). Everything not read is a warning naming the element;
//! nested models and `<include>` are errors.

use std::collections::{HashMap, HashSet};
use std::path::Path;

use bushkit_model::{
    JointKind, JointSpring, Model, ModelBody, ModelBushing, ModelError, ModelJoint, ModelPose, ModelShape,
    ModelSpring,
};
use nalgebra::{Matrix3, SymmetricEigen};
use rapier3d_f64::glamx::DPose3;
use rapier3d_f64::glamx::glam::{DQuat, DVec3};
use roxmltree::Node;

use crate::drake;
use crate::error::UrdfError;
use crate::import::{GRAVITY, Imported, model_shape};
use crate::joint::{ColliderSpec, Geometry};
use crate::math::{mat3_from_rows, mat3_rows, pose_from_xyz_rpy, suggest};
use crate::xml::{self, Ctx, floats, is_drake, scalar, tag, vec3};

/// SDFormat's "no limit" (older libsdformat writes ±1e16 for an absent limit).
const SDF_NO_LIMIT: f64 = 1e16;

/// Reads an SDFormat file ([`import_sdf_str`]).
///
/// # Errors
/// The file cannot be read, or as [`import_sdf_str`].
pub fn import_sdf_file(path: impl AsRef<Path>) -> Result<Imported, UrdfError> {
    let (text, origin) = xml::read_file(path.as_ref())?;
    import_sdf_str(&text, &origin)
}

/// Imports SDFormat text; `source_name` names it in messages (`file:line:col`).
///
/// * Links become bodies at their resolved pose (`<pose relative_to>` through links, joints
///   and `<frame>`s; the model's `<pose>` places the model frame in the world), with the
///   `<inertial>` (mass, COM at the inertial pose, tensor rotated into the link axes).
///   A link with mass 0 and zero inertia is massless: merged into what it is welded to, the
///   fixed base if it is a root (with a warning), an error otherwise (as the URDF importer).
/// * Joints: `fixed`, `revolute`, `continuous`, `prismatic`, `ball`; parent and child may be
///   `world`, links or frames; the joint frame is the `<pose>` (relative to the child by
///   default); `<axis><xyz expressed_in>` (joint frame by default; SDFormat 1.6's
///   `use_parent_model_frame`), `<limit><lower><upper>`, `<dynamics><damping><spring_stiffness>
///   <spring_reference>`; a ball joint's `<axis><dynamics><damping>` is its isotropic
///   rotational damper (Drake's reading; the axis direction is unused). A fixed joint from `world` to a link with mass makes it a fixed body.
///   `<static>true</static>` welds every link (only fixed joints are allowed, as in Drake).
/// * Drake's `<drake:linear_bushing_rpy>` (frames by name: `<frame>`s, links, joints) and
///   `<drake:linear_spring_damper>`.
///
/// # Errors
/// Malformed XML; no `<model>`, several, a nested `<model>` or an `<include>`; a bad number or
/// pose; an unknown name; an unsupported joint type; joint defects
/// ([`Model::validate_joints`]): each naming the element and its line.
pub fn import_sdf_str(text: &str, source_name: &str) -> Result<Imported, UrdfError> {
    let patched = xml::declare_drake(text, source_name);
    let text = patched.as_ref().map_or(text, |(t, _)| t.as_str());
    let doc = xml::parse(text, source_name)?;
    let mut cx = Ctx::new(source_name, &doc);
    if let Some((_, w)) = &patched {
        cx.warnings.push(w.clone());
    }
    let root = doc.root_element();
    if root.tag_name().name() != "sdf" {
        return Err(cx.invalid(Some(root), &tag(root), "", "the root element must be <sdf>"));
    }
    check_version(&mut cx, root);
    let model_node = the_model(&mut cx, root)?;
    let sdf = Sdf::read(&mut cx, model_node)?;
    sdf.into_imported(cx)
}

fn check_version(cx: &mut Ctx<'_, '_>, root: Node<'_, '_>) {
    let v = root.attribute("version").unwrap_or("");
    let parsed = v
        .split_once('.')
        .and_then(|(a, b)| Some((a.parse::<u32>().ok()?, b.parse::<u32>().ok()?)));
    match parsed {
        Some((1, minor)) if (6..=10).contains(&minor) => {}
        _ => cx.warn(
            root,
            format!(
                "<sdf version=\"{v}\">: bushkit reads SDFormat 1.6–1.10 as Drake does; other versions \
                 are read the same way"
            ),
        ),
    }
}

/// The single `<model>` of the file.
fn the_model<'a, 'i>(cx: &mut Ctx<'_, '_>, root: Node<'a, 'i>) -> Result<Node<'a, 'i>, UrdfError> {
    let mut model = None;
    for n in root.children().filter(Node::is_element) {
        match n.tag_name().name() {
            "model" if model.is_none() => model = Some(n),
            "model" => {
                return Err(cx.invalid(
                    Some(n),
                    "model",
                    n.attribute("name").unwrap_or(""),
                    "a second <model>: bushkit imports one model per file",
                ));
            }
            "world" => {
                return Err(cx.invalid(
                    Some(n),
                    "world",
                    n.attribute("name").unwrap_or(""),
                    "a <world> is not supported: give bushkit the file of the <model>",
                ));
            }
            _ => {
                let t = tag(n);
                cx.warn(n, format!("<{t}> in <sdf> is not supported and is ignored"));
            }
        }
    }
    model.ok_or_else(|| cx.invalid(Some(root), "sdf", "", "no <model>"))
}

/// A pose as written: in the frame `relative_to` (the element's default when `None`).
#[derive(Clone)]
struct RelPose {
    relative_to: Option<String>,
    pose: DPose3,
}

impl RelPose {
    const IDENTITY: Self = Self {
        relative_to: None,
        pose: DPose3::IDENTITY,
    };
}

struct Inertial {
    mass: f64,
    com: [f64; 3],
    inertia: [[f64; 3]; 3],
}

struct Link<'a, 'i> {
    name: String,
    node: Node<'a, 'i>,
    pose: RelPose,
    /// `None`: massless (mass 0 and zero inertia).
    inertial: Option<Inertial>,
    /// `(element, pose in the link, geometry)`.
    collisions: Vec<(Node<'a, 'i>, RelPose, Geometry)>,
    visual: Option<(RelPose, Geometry)>,
}

struct Axis<'a, 'i> {
    node: Node<'a, 'i>,
    xyz: [f64; 3],
    expressed_in: Option<String>,
    lower: Option<f64>,
    upper: Option<f64>,
    damping: f64,
    friction: f64,
    spring_stiffness: f64,
    spring_reference: f64,
    actuated: bool,
}

struct Joint<'a, 'i> {
    name: String,
    node: Node<'a, 'i>,
    kind: String,
    parent: String,
    child: String,
    pose: RelPose,
    axis: Option<Axis<'a, 'i>>,
}

struct FrameEl<'a, 'i> {
    node: Node<'a, 'i>,
    attached_to: Option<String>,
    pose: RelPose,
}

/// What a frame name refers to.
#[derive(Clone, Copy)]
enum Frame {
    World,
    Model,
    Link(usize),
    Joint(usize),
    Explicit(usize),
}

struct Sdf<'a, 'i> {
    name: String,
    node: Node<'a, 'i>,
    world_from_model: DPose3,
    is_static: bool,
    canonical: Option<String>,
    links: Vec<Link<'a, 'i>>,
    joints: Vec<Joint<'a, 'i>>,
    frames: Vec<(String, FrameEl<'a, 'i>)>,
    names: HashMap<String, Frame>,
    bushings: Vec<Node<'a, 'i>>,
    springs: Vec<Node<'a, 'i>>,
}

fn text_of<'a>(n: Node<'a, '_>) -> &'a str {
    n.text().unwrap_or("").trim()
}

fn child<'a, 'i>(n: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    n.children()
        .find(|c| c.is_element() && c.tag_name().name() == name && c.tag_name().namespace().is_none())
}

fn warn_unknown(cx: &mut Ctx<'_, '_>, n: Node<'_, '_>, known: &[&str], what: &str) {
    for c in n.children().filter(Node::is_element) {
        let plain = c.tag_name().namespace().is_none();
        if !(plain && known.contains(&c.tag_name().name())) {
            let t = tag(c);
            cx.warn(c, format!("<{t}> in {what} is not supported and is ignored"));
        }
    }
}

/// `<pose relative_to rotation_format degrees>x y z r p y</pose>` (or `x y z qx qy qz qw`).
fn pose_of(cx: &Ctx<'_, '_>, n: Node<'_, '_>, element: &str, name: &str) -> Result<RelPose, UrdfError> {
    let Some(p) = child(n, "pose") else {
        return Ok(RelPose::IDENTITY);
    };
    let bad = |m: String| cx.invalid(Some(p), element, name, m);
    let v =
        floats(text_of(p)).ok_or_else(|| bad(format!("<pose> `{}` must be finite numbers", text_of(p))))?;
    let format = p.attribute("rotation_format").unwrap_or("euler_rpy");
    let degrees = match p.attribute("degrees") {
        None | Some("false" | "0") => false,
        Some("true" | "1") => true,
        Some(o) => return Err(bad(format!("<pose degrees=\"{o}\"> must be true or false"))),
    };
    let pose = match (format, v.len()) {
        (_, 0) => DPose3::IDENTITY,
        ("euler_rpy", 6) => {
            let k = if degrees {
                std::f64::consts::PI / 180.0
            } else {
                1.0
            };
            pose_from_xyz_rpy([v[0], v[1], v[2]], [v[3] * k, v[4] * k, v[5] * k])
        }
        ("quat_xyzw", 7) => {
            let q = DQuat::from_xyzw(v[3], v[4], v[5], v[6]);
            if q.length() < 1e-12 {
                return Err(bad("<pose> quaternion is zero".into()));
            }
            DPose3::from_parts(DVec3::new(v[0], v[1], v[2]), q.normalize())
        }
        (f, k) => {
            return Err(bad(format!(
                "<pose rotation_format=\"{f}\"> needs {} numbers, got {k}",
                if f == "quat_xyzw" { 7 } else { 6 }
            )));
        }
    };
    let relative_to = p
        .attribute("relative_to")
        .filter(|s| !s.is_empty())
        .map(str::to_owned);
    Ok(RelPose { relative_to, pose })
}

fn scalar_child(
    cx: &Ctx<'_, '_>,
    n: Node<'_, '_>,
    name: &str,
    element: &str,
    id: &str,
) -> Result<Option<f64>, UrdfError> {
    let Some(c) = child(n, name) else {
        return Ok(None);
    };
    let t = text_of(c);
    // ±inf are allowed for limits (libsdformat 13 writes them).
    let x = match t {
        "inf" | "+inf" | "INF" | "Inf" => f64::INFINITY,
        "-inf" | "-INF" | "-Inf" => f64::NEG_INFINITY,
        _ => scalar(t).ok_or_else(|| {
            cx.invalid(
                Some(c),
                element,
                id,
                format!("<{name}> `{t}` must be one finite number"),
            )
        })?,
    };
    Ok(Some(x))
}

fn geometry_of(cx: &mut Ctx<'_, '_>, n: Node<'_, '_>, link: &str) -> Result<Option<Geometry>, UrdfError> {
    let Some(g) = child(n, "geometry") else {
        cx.warn(
            n,
            format!(
                "<{}> of link `{link}` has no <geometry>; ignored",
                n.tag_name().name()
            ),
        );
        return Ok(None);
    };
    let Some(shape) = g.children().find(Node::is_element) else {
        return Ok(None);
    };
    let num = |cx: &Ctx<'_, '_>, name: &str| -> Result<f64, UrdfError> {
        let v = scalar_child(cx, shape, name, "link", link)?;
        match v {
            Some(x) if x.is_finite() && x > 0.0 => Ok(x),
            Some(x) => Err(cx.invalid(Some(shape), "link", link, format!("<{name}> {x} must be > 0 m"))),
            None => Err(cx.invalid(
                Some(shape),
                "link",
                link,
                format!("<{}> needs <{name}>", shape.tag_name().name()),
            )),
        }
    };
    let geometry = match shape.tag_name().name() {
        "box" => {
            let s = child(shape, "size").map(text_of).unwrap_or("1 1 1");
            let e = vec3(s).filter(|e| e.iter().all(|x| *x > 0.0)).ok_or_else(|| {
                cx.invalid(
                    Some(shape),
                    "link",
                    link,
                    format!("<box><size> `{s}` must be three numbers > 0 m"),
                )
            })?;
            Geometry::Box {
                half_extents: [e[0] / 2.0, e[1] / 2.0, e[2] / 2.0],
            }
        }
        "sphere" => Geometry::Sphere {
            radius: num(cx, "radius")?,
        },
        "cylinder" => Geometry::Cylinder {
            radius: num(cx, "radius")?,
            half_length: num(cx, "length")? / 2.0,
        },
        "capsule" => Geometry::Capsule {
            radius: num(cx, "radius")?,
            half_length: num(cx, "length")? / 2.0,
        },
        "empty" => return Ok(None),
        other => {
            let what = n.tag_name().name();
            cx.warn(
                shape,
                format!(
                    "<{other}> in a <{what}> of link `{link}` is not supported as a shape and is ignored \
                     (mass comes from <inertial> only)"
                ),
            );
            return Ok(None);
        }
    };
    Ok(Some(geometry))
}

fn inertial_of(cx: &mut Ctx<'_, '_>, link: Node<'_, '_>, name: &str) -> Result<Option<Inertial>, UrdfError> {
    let Some(i) = child(link, "inertial") else {
        // Warned about in `into_imported` unless the link is bushkit's `ground`.
        return Ok(Some(Inertial {
            mass: 1.0,
            com: [0.0; 3],
            inertia: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        }));
    };
    warn_unknown(
        cx,
        i,
        &["mass", "pose", "inertia"],
        &format!("the <inertial> of link `{name}`"),
    );
    let mass = scalar_child(cx, i, "mass", "link", name)?.unwrap_or(1.0);
    let mut m = [[0.0; 3]; 3];
    let tensor = child(i, "inertia");
    if let Some(t) = tensor {
        warn_unknown(
            cx,
            t,
            &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"],
            &format!("the <inertia> of link `{name}`"),
        );
    }
    for (k, (r, c, default)) in [
        ("ixx", (0, 0, 1.0)),
        ("iyy", (1, 1, 1.0)),
        ("izz", (2, 2, 1.0)),
        ("ixy", (0, 1, 0.0)),
        ("ixz", (0, 2, 0.0)),
        ("iyz", (1, 2, 0.0)),
    ] {
        let v = match tensor {
            Some(t) => scalar_child(cx, t, k, "link", name)?.unwrap_or(default),
            None => default,
        };
        m[r][c] = v;
        m[c][r] = v;
    }
    let all_finite = mass.is_finite() && m.iter().flatten().all(|x| x.is_finite());
    if !all_finite || mass < 0.0 {
        return Err(cx.invalid(
            Some(i),
            "link",
            name,
            format!("mass {mass} kg must be finite and ≥ 0"),
        ));
    }
    let zero_tensor = m.iter().flatten().all(|x| *x == 0.0);
    if mass == 0.0 {
        if !zero_tensor {
            return Err(cx.invalid(
                Some(i),
                "link",
                name,
                "mass 0 with a nonzero inertia (Drake rejects it too: 'mass > 0')",
            ));
        }
        return Ok(None);
    }
    let pose = pose_of(cx, i, "link", name)?;
    if let Some(r) = &pose.relative_to
        && r != name
    {
        return Err(cx.invalid(
            child(i, "pose"),
            "link",
            name,
            format!("<inertial><pose relative_to=\"{r}\">: only the link's own frame is supported"),
        ));
    }
    let eig = SymmetricEigen::new(Matrix3::from_fn(|r, c| m[r][c])).eigenvalues;
    let scale = eig.abs().max().max(f64::MIN_POSITIVE);
    if eig.min() < -1e-12 * scale {
        return Err(cx.invalid(
            Some(i),
            "link",
            name,
            format!(
                "inertia is not positive semi-definite (principal moments {:?} kg·m²)",
                eig.as_slice()
            ),
        ));
    }
    let r = DPose3::from_rotation(pose.pose.rotation);
    let rot = mat3_from_rows(&[
        (r.rotation * DVec3::X).to_array(),
        (r.rotation * DVec3::Y).to_array(),
        (r.rotation * DVec3::Z).to_array(),
    ])
    .transpose();
    let inertia = rot * mat3_from_rows(&m) * rot.transpose();
    Ok(Some(Inertial {
        mass,
        com: pose.pose.translation.to_array(),
        inertia: mat3_rows(&inertia),
    }))
}

fn axis_of<'a, 'i>(
    cx: &mut Ctx<'_, '_>,
    j: Node<'a, 'i>,
    name: &str,
) -> Result<Option<Axis<'a, 'i>>, UrdfError> {
    let Some(a) = child(j, "axis") else {
        return Ok(None);
    };
    let what = format!("the <axis> of joint `{name}`");
    warn_unknown(
        cx,
        a,
        &["xyz", "limit", "dynamics", "use_parent_model_frame"],
        &what,
    );
    let (xyz, expressed_in) = match child(a, "xyz") {
        None => ([0.0, 0.0, 1.0], None),
        Some(x) => {
            let t = text_of(x);
            let v = vec3(t).ok_or_else(|| {
                cx.invalid(
                    Some(x),
                    "joint",
                    name,
                    format!("<axis><xyz> `{t}` must be three finite numbers"),
                )
            })?;
            (
                v,
                x.attribute("expressed_in")
                    .filter(|s| !s.is_empty())
                    .map(str::to_owned),
            )
        }
    };
    let expressed_in = match child(a, "use_parent_model_frame").map(text_of) {
        Some("true" | "1") if expressed_in.is_none() => Some("__model__".to_owned()),
        _ => expressed_in,
    };
    let (mut lower, mut upper, mut actuated) = (None, None, false);
    if let Some(l) = child(a, "limit") {
        warn_unknown(
            cx,
            l,
            &["lower", "upper", "effort", "velocity", "stiffness", "dissipation"],
            &format!("the <limit> of joint `{name}`"),
        );
        lower = scalar_child(cx, l, "lower", "joint", name)?;
        upper = scalar_child(cx, l, "upper", "joint", name)?;
        for k in ["effort", "velocity"] {
            if scalar_child(cx, l, k, "joint", name)?.is_some_and(|x| x != 0.0 && x != -1.0) {
                actuated = true;
            }
        }
        for k in ["stiffness", "dissipation"] {
            if let Some(c) = child(l, k) {
                cx.warn(
                    c,
                    format!("<limit><{k}> of joint `{name}` is ignored (bushkit's limits are rapier's)"),
                );
            }
        }
    }
    let (mut damping, mut friction, mut spring_stiffness, mut spring_reference) = (0.0, 0.0, 0.0, 0.0);
    if let Some(d) = child(a, "dynamics") {
        warn_unknown(
            cx,
            d,
            &["damping", "friction", "spring_stiffness", "spring_reference"],
            &format!("the <dynamics> of joint `{name}`"),
        );
        let get = |cx: &Ctx<'_, '_>, k: &str| -> Result<f64, UrdfError> {
            match scalar_child(cx, d, k, "joint", name)? {
                Some(x) if x.is_finite() => Ok(x),
                Some(x) => Err(cx.invalid(Some(d), "joint", name, format!("<{k}> {x} must be finite"))),
                None => Ok(0.0),
            }
        };
        damping = get(cx, "damping")?;
        friction = get(cx, "friction")?;
        spring_stiffness = get(cx, "spring_stiffness")?;
        spring_reference = get(cx, "spring_reference")?;
    }
    Ok(Some(Axis {
        node: a,
        xyz,
        expressed_in,
        lower,
        upper,
        damping,
        friction,
        spring_stiffness,
        spring_reference,
        actuated,
    }))
}

impl<'a, 'i> Sdf<'a, 'i> {
    fn read(cx: &mut Ctx<'_, '_>, m: Node<'a, 'i>) -> Result<Self, UrdfError> {
        let name = m.attribute("name").unwrap_or("").to_owned();
        let mp = pose_of(cx, m, "model", &name)?;
        if let Some(r) = &mp.relative_to
            && r != "world"
        {
            return Err(cx.invalid(
                child(m, "pose"),
                "model",
                &name,
                format!("<pose relative_to=\"{r}\">: a top-level model is posed in the world"),
            ));
        }
        if let Some(p) = m.attribute("placement_frame") {
            return Err(cx.invalid(
                Some(m),
                "model",
                &name,
                format!("placement_frame=\"{p}\" is not supported"),
            ));
        }
        let is_static = match child(m, "static").map(text_of) {
            None | Some("false" | "0") => false,
            Some("true" | "1") => true,
            Some(o) => {
                return Err(cx.invalid(
                    child(m, "static"),
                    "model",
                    &name,
                    format!("<static> `{o}` must be true or false"),
                ));
            }
        };
        let mut sdf = Self {
            name: name.clone(),
            node: m,
            world_from_model: mp.pose,
            is_static,
            canonical: m.attribute("canonical_link").map(str::to_owned),
            links: Vec::new(),
            joints: Vec::new(),
            frames: Vec::new(),
            names: HashMap::new(),
            bushings: Vec::new(),
            springs: Vec::new(),
        };
        let mut actuated = Vec::new();
        for n in m.children().filter(Node::is_element) {
            if is_drake(n, "linear_bushing_rpy") {
                sdf.bushings.push(n);
                continue;
            }
            if is_drake(n, "linear_spring_damper") {
                sdf.springs.push(n);
                continue;
            }
            let plain = n.tag_name().namespace().is_none();
            let id = n.attribute("name").unwrap_or("").to_owned();
            match (plain, n.tag_name().name()) {
                (true, "pose" | "static") => {}
                (true, "link") => {
                    let l = sdf.read_link(cx, n, id)?;
                    sdf.links.push(l);
                }
                (true, "joint") => {
                    let j = read_joint(cx, n, id)?;
                    if j.axis.as_ref().is_some_and(|a| a.actuated) {
                        actuated.push(j.name.clone());
                    }
                    sdf.joints.push(j);
                }
                (true, "frame") => {
                    let pose = pose_of(cx, n, "frame", &id)?;
                    warn_unknown(cx, n, &["pose"], &format!("<frame> `{id}`"));
                    let attached_to = n
                        .attribute("attached_to")
                        .filter(|s| !s.is_empty())
                        .map(str::to_owned);
                    sdf.frames.push((
                        id,
                        FrameEl {
                            node: n,
                            attached_to,
                            pose,
                        },
                    ));
                }
                (true, t @ ("model" | "include")) => {
                    return Err(cx.invalid(Some(n), t, &id, format!("a <{t}> inside <model> `{name}` is not supported (bushkit imports one flat model)")));
                }
                _ => {
                    let t = tag(n);
                    let free = if is_drake(n, "joint") {
                        " (its child link is left free)"
                    } else {
                        ""
                    };
                    cx.warn(
                        n,
                        format!("<{t}> in <model> `{name}` is not supported and is ignored{free}"),
                    );
                }
            }
        }
        if !actuated.is_empty() {
            cx.warn(
                m,
                format!(
                    "effort and velocity limits are ignored (bushkit has no actuators): joints {}",
                    actuated
                        .iter()
                        .map(|n| format!("`{n}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            );
        }
        sdf.index_names(cx)?;
        Ok(sdf)
    }

    fn read_link(
        &self,
        cx: &mut Ctx<'_, '_>,
        n: Node<'a, 'i>,
        name: String,
    ) -> Result<Link<'a, 'i>, UrdfError> {
        if name.is_empty() {
            return Err(cx.invalid(Some(n), "link", "", "missing attribute `name`"));
        }
        if name == "world" || name == "__model__" {
            return Err(cx.invalid(Some(n), "link", &name, "the name is reserved in SDFormat"));
        }
        warn_unknown(
            cx,
            n,
            &["pose", "inertial", "collision", "visual"],
            &format!("<link> `{name}`"),
        );
        let pose = pose_of(cx, n, "link", &name)?;
        let inertial = inertial_of(cx, n, &name)?;
        let mut collisions = Vec::new();
        for c in n
            .children()
            .filter(|c| c.is_element() && c.has_tag_name("collision"))
        {
            warn_unknown(
                cx,
                c,
                &["pose", "geometry"],
                &format!("a <collision> of link `{name}`"),
            );
            let p = pose_of(cx, c, "link", &name)?;
            if let Some(g) = geometry_of(cx, c, &name)? {
                collisions.push((c, p, g));
            }
        }
        let mut visual = None;
        if let Some(v) = n.children().find(|c| c.is_element() && c.has_tag_name("visual")) {
            let p = pose_of(cx, v, "link", &name)?;
            let mut quiet = Ctx::new(cx.origin, cx.doc);
            if let Ok(Some(g)) = geometry_of(&mut quiet, v, &name) {
                visual = Some((p, g));
            }
        }
        Ok(Link {
            name,
            node: n,
            pose,
            inertial,
            collisions,
            visual,
        })
    }

    fn index_names(&mut self, cx: &Ctx<'_, '_>) -> Result<(), UrdfError> {
        let mut names = HashMap::new();
        names.insert("world".to_owned(), Frame::World);
        names.insert("__model__".to_owned(), Frame::Model);
        let entries = self
            .links
            .iter()
            .enumerate()
            .map(|(k, l)| (l.name.as_str(), l.node, "link", Frame::Link(k)))
            .chain(
                self.joints
                    .iter()
                    .enumerate()
                    .map(|(k, j)| (j.name.as_str(), j.node, "joint", Frame::Joint(k))),
            )
            .chain(
                self.frames
                    .iter()
                    .enumerate()
                    .map(|(k, (n, f))| (n.as_str(), f.node, "frame", Frame::Explicit(k))),
            );
        for (name, node, what, f) in entries {
            if name.is_empty() {
                return Err(cx.invalid(Some(node), what, "", "missing attribute `name`"));
            }
            if name.contains("::") {
                return Err(cx.invalid(
                    Some(node),
                    what,
                    name,
                    "scoped names (`::`) need nested models, which bushkit does not import",
                ));
            }
            if names.insert(name.to_owned(), f).is_some() {
                return Err(cx.invalid(
                    Some(node),
                    what,
                    name,
                    "the name is already used by a link, joint or frame of the model (SDFormat requires unique names)",
                ));
            }
        }
        self.names = names;
        Ok(())
    }

    fn lookup(
        &self,
        cx: &Ctx<'_, '_>,
        name: &str,
        at: Node<'_, '_>,
        element: &str,
        id: &str,
    ) -> Result<Frame, UrdfError> {
        self.names.get(name).copied().ok_or_else(|| {
            let hint = suggest(name, self.names.keys().map(String::as_str));
            cx.unknown(Some(at), element, id, "frame", name, hint)
        })
    }

    /// The canonical link's name: `canonical_link`, else the first link.
    fn canonical_link(&self) -> Option<&str> {
        self.canonical
            .as_deref()
            .or_else(|| self.links.first().map(|l| l.name.as_str()))
    }

    /// `X_WF` of a named frame, through the `relative_to` chain.
    fn world_from(
        &self,
        cx: &Ctx<'_, '_>,
        name: &str,
        at: Node<'_, '_>,
        depth: usize,
    ) -> Result<DPose3, UrdfError> {
        if depth > self.names.len() + 1 {
            return Err(cx.invalid(
                Some(at),
                "pose",
                name,
                "the `relative_to` / `attached_to` references form a cycle",
            ));
        }
        let f = self.lookup(cx, name, at, "pose", name)?;
        let (base, pose, node): (String, DPose3, Node<'_, '_>) = match f {
            Frame::World => return Ok(DPose3::IDENTITY),
            Frame::Model => return Ok(self.world_from_model),
            Frame::Link(k) => {
                let l = &self.links[k];
                (
                    l.pose.relative_to.clone().unwrap_or_else(|| "__model__".into()),
                    l.pose.pose,
                    l.node,
                )
            }
            Frame::Joint(k) => {
                let j = &self.joints[k];
                (
                    j.pose.relative_to.clone().unwrap_or_else(|| j.child.clone()),
                    j.pose.pose,
                    j.node,
                )
            }
            Frame::Explicit(k) => {
                let fr = &self.frames[k].1;
                let base = fr
                    .pose
                    .relative_to
                    .clone()
                    .or_else(|| fr.attached_to.clone())
                    .unwrap_or_else(|| "__model__".into());
                (base, fr.pose.pose, fr.node)
            }
        };
        Ok(self.world_from(cx, &base, node, depth + 1)? * pose)
    }

    /// The link (or `world`) a named frame is attached to.
    fn attached_link(
        &self,
        cx: &Ctx<'_, '_>,
        name: &str,
        at: Node<'_, '_>,
        depth: usize,
    ) -> Result<String, UrdfError> {
        if depth > self.names.len() + 1 {
            return Err(cx.invalid(
                Some(at),
                "frame",
                name,
                "the `attached_to` references form a cycle",
            ));
        }
        match self.lookup(cx, name, at, "frame", name)? {
            Frame::World => Ok("world".into()),
            Frame::Model => {
                if self.is_static {
                    return Ok("world".into());
                }
                self.canonical_link()
                    .map(str::to_owned)
                    .ok_or_else(|| cx.invalid(Some(self.node), "model", &self.name, "the model has no link"))
            }
            Frame::Link(k) => Ok(self.links[k].name.clone()),
            Frame::Joint(k) => {
                let j = &self.joints[k];
                self.attached_link(cx, &j.child, j.node, depth + 1)
            }
            Frame::Explicit(k) => {
                let fr = &self.frames[k].1;
                let to = fr.attached_to.clone().unwrap_or_else(|| "__model__".into());
                self.attached_link(cx, &to, fr.node, depth + 1)
            }
        }
    }

    fn into_imported(self, mut cx: Ctx<'_, '_>) -> Result<Imported, UrdfError> {
        // World poses of the links.
        let mut world_from_link: HashMap<String, DPose3> = HashMap::new();
        world_from_link.insert("world".into(), DPose3::IDENTITY);
        for l in &self.links {
            world_from_link.insert(l.name.clone(), self.world_from(&cx, &l.name, l.node, 0)?);
        }
        // Resolved parent and child links of every joint.
        let mut ends = Vec::with_capacity(self.joints.len());
        for j in &self.joints {
            let p = self.attached_link(&cx, &j.parent, child(j.node, "parent").unwrap_or(j.node), 0)?;
            let c = self.attached_link(&cx, &j.child, child(j.node, "child").unwrap_or(j.node), 0)?;
            ends.push((p, c));
        }
        check_link_tree(&cx, &self.joints, &ends)?;

        // Bodies: links with mass; massless links merged through fixed joints; massless roots.
        let mut body_of: HashMap<String, String> = HashMap::new();
        body_of.insert("world".into(), "ground".into());
        let mut ground_links = HashSet::new();
        for (j, (p, c)) in self.joints.iter().zip(&ends) {
            if c == "ground" && p == "world" && j.kind == "fixed" {
                ground_links.insert(c.clone());
            }
        }
        let mut massive: HashSet<String> = HashSet::new();
        for l in &self.links {
            if !ground_links.contains(&l.name) && child(l.node, "inertial").is_none() {
                cx.warn(
                    l.node,
                    format!(
                        "link `{}` has no <inertial>: SDFormat's default applies (1 kg, inertia diag(1, 1, 1) \
                         kg·m², as in Drake)",
                        l.name
                    ),
                );
            }
            if ground_links.contains(&l.name) {
                body_of.insert(l.name.clone(), "ground".into());
            } else if l.inertial.is_some() {
                body_of.insert(l.name.clone(), l.name.clone());
                massive.insert(l.name.clone());
            }
        }
        let merge = |body_of: &mut HashMap<String, String>, massive: &HashSet<String>| loop {
            let mut changed = false;
            for (j, (p, c)) in self.joints.iter().zip(&ends) {
                if j.kind != "fixed" {
                    continue;
                }
                if let (Some(b), false) = (body_of.get(p).cloned(), body_of.contains_key(c))
                    && !massive.contains(c)
                {
                    body_of.insert(c.clone(), b);
                    changed = true;
                } else if let (Some(b), false) = (body_of.get(c).cloned(), body_of.contains_key(p))
                    && !massive.contains(p)
                {
                    body_of.insert(p.clone(), b);
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        };
        merge(&mut body_of, &massive);
        let children: HashSet<&str> = ends.iter().map(|(_, c)| c.as_str()).collect();
        let mut fixed_bodies: HashSet<String> = HashSet::new();
        for l in &self.links {
            if !body_of.contains_key(&l.name) && !children.contains(l.name.as_str()) {
                cx.warn(
                    l.node,
                    format!(
                        "link `{}` has mass 0 and no parent joint: bushkit takes it as the fixed base (mass 0), \
                         as ROS tools do; Drake leaves it a free body until it is welded",
                        l.name
                    ),
                );
                body_of.insert(l.name.clone(), l.name.clone());
                massive.insert(l.name.clone());
                fixed_bodies.insert(l.name.clone());
            }
        }
        merge(&mut body_of, &massive);
        if let Some(l) = self.links.iter().find(|l| !body_of.contains_key(&l.name)) {
            return Err(cx.invalid(
                Some(l.node),
                "link",
                &l.name,
                "the link has mass 0 and is not welded by fixed joints to a link that has mass, to `world` \
                 or to a massless root: bushkit's joints connect bodies with mass; give it an <inertial>",
            ));
        }
        let world_from_body = |b: &str| -> DPose3 {
            if b == "ground" {
                DPose3::IDENTITY
            } else {
                world_from_link.get(b).copied().unwrap_or(DPose3::IDENTITY)
            }
        };
        let body_from_world_pose = |body: &str, x_w: DPose3| world_from_body(body).inverse() * x_w;

        // Joints.
        let mut joints = Vec::new();
        for (j, (pl, cl)) in self.joints.iter().zip(&ends) {
            let source = cx.source(j.node);
            let joint_error = |message: String| {
                UrdfError::Joints(ModelError::Joint {
                    location: source.clone(),
                    joint: j.name.clone(),
                    message,
                })
            };
            let pb = body_of.get(pl).cloned().unwrap_or_else(|| "ground".into());
            let cb = body_of.get(cl).cloned().unwrap_or_else(|| "ground".into());
            let x_wj = self.world_from(&cx, &j.name, j.node, 0)?;
            if self.is_static && j.kind != "fixed" {
                return Err(joint_error(format!(
                    "a {} joint in a static model: only fixed joints are permitted (as in Drake)",
                    j.kind
                )));
            }
            let axis_dir = |a: &Axis<'_, '_>| -> Result<[f64; 3], UrdfError> {
                let v = DVec3::from_array(a.xyz);
                let v = match &a.expressed_in {
                    None => v,
                    Some(f) => {
                        let x_wf = self.world_from(&cx, f, a.node, 0)?;
                        x_wj.rotation.inverse() * (x_wf.rotation * v)
                    }
                };
                Ok(if v.length() > 0.0 {
                    v.normalize().to_array()
                } else {
                    v.to_array()
                })
            };
            let needs_axis = || {
                cx.invalid(
                    Some(j.node),
                    "joint",
                    &j.name,
                    format!("a {} joint needs an <axis> (as in Drake)", j.kind),
                )
            };
            let limits = |a: &Axis<'_, '_>| -> Option<[f64; 2]> {
                let lo = a
                    .lower
                    .filter(|x| *x > -SDF_NO_LIMIT)
                    .unwrap_or(f64::NEG_INFINITY);
                let hi = a.upper.filter(|x| *x < SDF_NO_LIMIT).unwrap_or(f64::INFINITY);
                (lo.is_finite() || hi.is_finite()).then_some([lo, hi])
            };
            let kind = match j.kind.as_str() {
                "fixed" => JointKind::Fixed,
                "revolute" => {
                    let a = j.axis.as_ref().ok_or_else(needs_axis)?;
                    JointKind::Revolute {
                        axis: axis_dir(a)?,
                        limits: limits(a),
                    }
                }
                "continuous" => {
                    let a = j.axis.as_ref().ok_or_else(needs_axis)?;
                    JointKind::Revolute {
                        axis: axis_dir(a)?,
                        limits: None,
                    }
                }
                "prismatic" => {
                    let a = j.axis.as_ref().ok_or_else(needs_axis)?;
                    JointKind::Prismatic {
                        axis: axis_dir(a)?,
                        limits: limits(a),
                    }
                }
                // "ball": read_joint accepts only these five kinds.
                _ => JointKind::Spherical,
            };
            let (mut damping, mut spring) = (0.0, None);
            if let Some(a) = &j.axis
                && j.kind == "continuous"
                && (a.lower.is_some() || a.upper.is_some())
            {
                cx.warn(
                    a.node,
                    format!(
                        "the limits of continuous joint `{}` are ignored (as in Drake)",
                        j.name
                    ),
                );
            }
            if let Some(a) = &j.axis {
                if a.friction != 0.0 {
                    cx.warn(a.node, format!("<friction> of joint `{}` is not modelled (bushkit and Drake have no joint friction)", j.name));
                }
                if a.spring_stiffness != 0.0 {
                    if matches!(kind, JointKind::Fixed | JointKind::Spherical) {
                        return Err(joint_error(format!(
                            "a {} joint has no single coordinate for a spring (<spring_stiffness> {} given); \
                             use a revolute or prismatic joint, or a bushing",
                            j.kind, a.spring_stiffness
                        )));
                    }
                    if matches!(kind, JointKind::Prismatic { .. }) {
                        cx.warn(
                            a.node,
                            format!(
                                "<spring_stiffness> of prismatic joint `{}` is read by bushkit; Drake's SDFormat \
                                 parser reads joint springs on revolute and continuous joints only",
                                j.name
                            ),
                        );
                    }
                    spring = Some(JointSpring {
                        stiffness: a.spring_stiffness,
                        reference: a.spring_reference,
                    });
                }
                damping = a.damping;
                if kind == JointKind::Fixed && damping != 0.0 {
                    cx.warn(
                        a.node,
                        format!(
                            "<damping> of fixed joint `{}` is ignored (it has no coordinate)",
                            j.name
                        ),
                    );
                    damping = 0.0;
                }
            }
            if kind == JointKind::Fixed {
                if pb == cb {
                    continue;
                }
                if pb == "ground" && massive.contains(cl) && body_of.get(cl) == Some(cl) && cb == *cl {
                    fixed_bodies.insert(cl.clone());
                    continue;
                }
            } else if pb == cb {
                return Err(joint_error(format!(
                    "links `{pl}` and `{cl}` are both part of body `{pb}` (welded by fixed joints to it)"
                )));
            }
            joints.push(ModelJoint {
                name: j.name.clone(),
                kind,
                parent: pb.clone(),
                child: cb.clone(),
                parent_from_joint: ModelPose::from_pose(&body_from_world_pose(&pb, x_wj)),
                child_from_joint: ModelPose::from_pose(&body_from_world_pose(&cb, x_wj)),
                damping,
                spring,
                source,
            });
        }

        // Bodies and shapes.
        let mut bodies = Vec::new();
        let mut colliders = Vec::new();
        let mut shapes: HashMap<String, (ModelShape, bool)> = HashMap::new();
        for l in &self.links {
            let body = body_of[&l.name].clone();
            let x_wl = world_from_link[&l.name];
            let own = body == l.name;
            let in_link = |p: &RelPose, at: Node<'_, '_>| -> Result<DPose3, UrdfError> {
                Ok(match &p.relative_to {
                    None => p.pose,
                    Some(r) => x_wl.inverse() * self.world_from(&cx, r, at, 0)? * p.pose,
                })
            };
            for (c, p, g) in &l.collisions {
                let body_from_shape = body_from_world_pose(&body, x_wl * in_link(p, *c)?);
                if own
                    && !shapes.contains_key(&body)
                    && let Some(s) = model_shape(&body_from_shape, g)
                {
                    shapes.insert(body.clone(), (s, true));
                    continue;
                }
                colliders.push(ColliderSpec {
                    link: l.name.clone(),
                    body: body.clone(),
                    body_from_shape: ModelPose::from_pose(&body_from_shape),
                    geometry: *g,
                });
            }
            if own
                && l.collisions.is_empty()
                && let Some((p, g)) = &l.visual
                && let Ok(pl) = in_link(p, l.node)
                && let Some(s) = model_shape(&pl, g)
            {
                shapes.insert(body.clone(), (s, false));
            }
        }
        for l in &self.links {
            // A link welded to the world under the name `ground` is the ground, not a body.
            if ground_links.contains(&l.name) || body_of.get(&l.name) != Some(&l.name) {
                continue;
            }
            let (mass, com, inertia) = match &l.inertial {
                Some(i) => (i.mass, i.com, i.inertia),
                None => (0.0, [0.0; 3], [[0.0; 3]; 3]),
            };
            let (shape, collider) = match shapes.remove(&l.name) {
                Some((s, c)) => (Some(s), c),
                None => (None, false),
            };
            bodies.push(ModelBody {
                name: l.name.clone(),
                assembly_from_body: ModelPose::from_pose(&world_from_link[&l.name]),
                mass,
                com,
                inertia,
                lock_rotations: false,
                fixed: self.is_static || fixed_bodies.contains(&l.name),
                shape,
                collider,
                tags: Vec::new(),
                source: cx.source(l.node),
            });
        }

        // Drake's elements.
        let mut element_names = HashSet::new();
        let mut bushings = Vec::new();
        for n in &self.bushings {
            bushings.push(self.bushing(&mut cx, *n, &body_of, &world_from_body, &mut element_names)?);
        }
        let mut springs = Vec::new();
        for n in &self.springs {
            springs.push(self.spring(
                &mut cx,
                *n,
                &body_of,
                &world_from_link,
                &world_from_body,
                &mut element_names,
            )?);
        }

        let model = Model {
            name: self.name.clone(),
            gravity: GRAVITY,
            parameters: Vec::new(),
            bodies,
            bushings,
            springs,
            inputs: Vec::new(),
            outputs: Vec::new(),
            joints,
            axes: None,
        };
        model.validate_joints().map_err(UrdfError::Joints)?;
        Ok(Imported {
            model,
            colliders,
            warnings: cx.warnings,
        })
    }

    fn bushing(
        &self,
        cx: &mut Ctx<'_, '_>,
        n: Node<'_, '_>,
        body_of: &HashMap<String, String>,
        world_from_body: &dyn Fn(&str) -> DPose3,
        names: &mut HashSet<String>,
    ) -> Result<ModelBushing, UrdfError> {
        const EL: &str = "drake:linear_bushing_rpy";
        let given = n.attribute("name").unwrap_or("");
        let text = |cx: &Ctx<'_, '_>, t: &str, id: &str| -> Result<(String, u32), UrdfError> {
            let mut it = n.children().filter(|c| is_drake(*c, t));
            let c = it
                .next()
                .ok_or_else(|| cx.invalid(Some(n), EL, id, format!("missing <drake:{t}>")))?;
            if let Some(second) = it.next() {
                return Err(cx.invalid(Some(second), EL, id, format!("<drake:{t}> given twice")));
            }
            Ok((text_of(c).to_owned(), cx.pos(c).0))
        };
        let (frame_a, _) = text(cx, "bushing_frameA", given)?;
        let (frame_c, _) = text(cx, "bushing_frameC", given)?;
        let label = if given.is_empty() {
            format!("{frame_a}-{frame_c}")
        } else {
            given.to_owned()
        };
        let v3 = |cx: &Ctx<'_, '_>, t: &str| -> Result<[f64; 3], UrdfError> {
            let (s, _) = text(cx, t, &label)?;
            let v = vec3(&s).ok_or_else(|| {
                cx.invalid(
                    Some(n),
                    EL,
                    &label,
                    format!("<drake:{t}> `{s}` must be three finite numbers"),
                )
            })?;
            if v.iter().any(|x| *x < 0.0) {
                return Err(cx.invalid(Some(n), EL, &label, format!("<drake:{t}> must be ≥ 0, got {v:?}")));
            }
            Ok(v)
        };
        let kt = v3(cx, "bushing_torque_stiffness")?;
        let ct = v3(cx, "bushing_torque_damping")?;
        let kf = v3(cx, "bushing_force_stiffness")?;
        let cf = v3(cx, "bushing_force_damping")?;
        for c in n.children().filter(Node::is_element) {
            let known = [
                "bushing_frameA",
                "bushing_frameC",
                "bushing_torque_stiffness",
                "bushing_torque_damping",
                "bushing_force_stiffness",
                "bushing_force_damping",
            ];
            if !known.iter().any(|k| is_drake(c, k)) {
                let t = tag(c);
                cx.warn(c, format!("<{t}> inside <{EL}> is not supported and is ignored"));
            }
        }
        let resolve = |cx: &Ctx<'_, '_>, frame: &str| -> Result<(String, DPose3), UrdfError> {
            if !self.names.contains_key(frame) {
                let hint = suggest(frame, self.names.keys().map(String::as_str));
                return Err(cx.unknown(Some(n), EL, &label, "frame", frame, hint));
            }
            let link = self.attached_link(cx, frame, n, 0)?;
            let body = body_of.get(&link).cloned().unwrap_or_else(|| "ground".into());
            let x_wf = self.world_from(cx, frame, n, 0)?;
            Ok((body.clone(), world_from_body(&body).inverse() * x_wf))
        };
        let (body_a, a_from) = resolve(cx, &frame_a)?;
        let (body_c, c_from) = resolve(cx, &frame_c)?;
        if body_a == body_c {
            return Err(cx.invalid(
                Some(n),
                EL,
                &label,
                format!("frames `{frame_a}` and `{frame_c}` are both on body `{body_a}`"),
            ));
        }
        Ok(drake::drake_bushing(
            unique(names, label),
            (body_a, &a_from),
            (body_c, &c_from),
            [kf, kt, cf, ct],
            cx.source(n),
        ))
    }

    fn spring(
        &self,
        cx: &mut Ctx<'_, '_>,
        n: Node<'_, '_>,
        body_of: &HashMap<String, String>,
        world_from_link: &HashMap<String, DPose3>,
        world_from_body: &dyn Fn(&str) -> DPose3,
        names: &mut HashSet<String>,
    ) -> Result<ModelSpring, UrdfError> {
        const EL: &str = "drake:linear_spring_damper";
        let given = n.attribute("name").unwrap_or("");
        cx.warn(
            n,
            format!(
                "<{EL}> is read by bushkit (its SDFormat writer emits it); Drake's SDFormat parser does not \
                 read it (use the URDF export to load the spring in Drake)"
            ),
        );
        let text = |cx: &Ctx<'_, '_>, t: &str, id: &str| -> Result<String, UrdfError> {
            let mut it = n.children().filter(|c| is_drake(*c, t));
            let c = it
                .next()
                .ok_or_else(|| cx.invalid(Some(n), EL, id, format!("missing <drake:{t}>")))?;
            if let Some(second) = it.next() {
                return Err(cx.invalid(Some(second), EL, id, format!("<drake:{t}> given twice")));
            }
            Ok(text_of(c).to_owned())
        };
        let link_a = text(cx, "linear_spring_damper_body_A", given)?;
        let link_b = text(cx, "linear_spring_damper_body_B", given)?;
        let label = if given.is_empty() {
            format!("{link_a}-{link_b}")
        } else {
            given.to_owned()
        };
        let v3 = |cx: &Ctx<'_, '_>, t: &str| -> Result<[f64; 3], UrdfError> {
            let s = text(cx, t, &label)?;
            vec3(&s).ok_or_else(|| {
                cx.invalid(
                    Some(n),
                    EL,
                    &label,
                    format!("<drake:{t}> `{s}` must be three finite numbers"),
                )
            })
        };
        let s1 = |cx: &Ctx<'_, '_>, t: &str| -> Result<f64, UrdfError> {
            let s = text(cx, t, &label)?;
            scalar(&s).filter(|x| *x >= 0.0).ok_or_else(|| {
                cx.invalid(
                    Some(n),
                    EL,
                    &label,
                    format!("<drake:{t}> `{s}` must be one finite number ≥ 0"),
                )
            })
        };
        let p_ap = v3(cx, "linear_spring_damper_p_AP")?;
        let p_bq = v3(cx, "linear_spring_damper_p_BQ")?;
        let free_length = s1(cx, "linear_spring_damper_free_length")?;
        let stiffness = s1(cx, "linear_spring_damper_stiffness")?;
        let damping = s1(cx, "linear_spring_damper_damping")?;
        let resolve = |cx: &Ctx<'_, '_>, link: &str| -> Result<(String, DPose3), UrdfError> {
            let Some(body) = body_of.get(link) else {
                let hint = suggest(link, self.links.iter().map(|l| l.name.as_str()));
                return Err(cx.unknown(Some(n), EL, &label, "link", link, hint));
            };
            let x_wl = world_from_link.get(link).copied().unwrap_or(DPose3::IDENTITY);
            Ok((body.clone(), world_from_body(body).inverse() * x_wl))
        };
        let (body_a, a_from) = resolve(cx, &link_a)?;
        let (body_b, b_from) = resolve(cx, &link_b)?;
        if body_a == body_b {
            return Err(cx.invalid(
                Some(n),
                EL,
                &label,
                format!("links `{link_a}` and `{link_b}` are both on body `{body_a}`"),
            ));
        }
        let point = |p: DPose3, v: [f64; 3]| (p * DPose3::from_translation(v.into())).translation.to_array();
        Ok(ModelSpring {
            name: unique(names, label),
            body_a,
            point_a: point(a_from, p_ap),
            body_b,
            point_b: point(b_from, p_bq),
            stiffness,
            damping,
            free_length,
            source: cx.source(n),
        })
    }
}

fn unique(names: &mut HashSet<String>, wanted: String) -> String {
    let mut n = wanted.clone();
    let mut i = 2;
    while names.contains(&n) {
        n = format!("{wanted}#{i}");
        i += 1;
    }
    names.insert(n.clone());
    n
}

fn read_joint<'a, 'i>(
    cx: &mut Ctx<'_, '_>,
    n: Node<'a, 'i>,
    name: String,
) -> Result<Joint<'a, 'i>, UrdfError> {
    let kind = n.attribute("type").unwrap_or("").to_owned();
    match kind.as_str() {
        "fixed" | "revolute" | "continuous" | "prismatic" | "ball" => {}
        "" => return Err(cx.invalid(Some(n), "joint", &name, "missing attribute `type`")),
        other => {
            return Err(cx.invalid(
                Some(n),
                "joint",
                &name,
                format!(
                    "joint type `{other}` is not supported by bushkit (fixed, revolute, continuous, prismatic, ball)"
                ),
            ));
        }
    }
    warn_unknown(
        cx,
        n,
        &["parent", "child", "pose", "axis"],
        &format!("<joint> `{name}`"),
    );
    let link = |cx: &Ctx<'_, '_>, role: &str| -> Result<String, UrdfError> {
        let c =
            child(n, role).ok_or_else(|| cx.invalid(Some(n), "joint", &name, format!("missing <{role}>")))?;
        let t = text_of(c);
        if t.is_empty() {
            return Err(cx.invalid(Some(c), "joint", &name, format!("<{role}> is empty")));
        }
        Ok(t.to_owned())
    };
    let parent = link(cx, "parent")?;
    let child_link = link(cx, "child")?;
    if child_link == "world" {
        return Err(cx.invalid(Some(n), "joint", &name, "`world` cannot be a child"));
    }
    let pose = pose_of(cx, n, "joint", &name)?;
    let axis = axis_of(cx, n, &name)?;
    Ok(Joint {
        name,
        node: n,
        kind,
        parent,
        child: child_link,
        pose,
        axis,
    })
}

/// Before merging links into bodies: every link is the child of one joint at most, and the
/// joints between links form no loop; errors name the joint as [`Model::validate_joints`] does.
fn check_link_tree(
    cx: &Ctx<'_, '_>,
    joints: &[Joint<'_, '_>],
    ends: &[(String, String)],
) -> Result<(), UrdfError> {
    let err = |j: &Joint<'_, '_>, message: String| {
        UrdfError::Joints(ModelError::Joint {
            location: cx.source(j.node),
            joint: j.name.clone(),
            message,
        })
    };
    for (j, (p, c)) in joints.iter().zip(ends) {
        if p == c {
            return Err(err(j, format!("parent and child are the same link `{c}`")));
        }
    }
    let pairs: Vec<(&str, &str)> = ends.iter().map(|(p, c)| (p.as_str(), c.as_str())).collect();
    if let Some((k, path)) = crate::graph::first_loop(&pairs) {
        let names: Vec<&str> = joints.iter().map(|j| j.name.as_str()).collect();
        let through_world = path
            .iter()
            .chain(std::iter::once(&k))
            .any(|i| pairs[*i].0 == "world" || pairs[*i].1 == "world");
        return Err(err(
            &joints[k],
            crate::graph::loop_message(&names, k, &path, through_world),
        ));
    }
    let mut parent_of: HashMap<&str, (usize, &str)> = HashMap::new();
    for (k, (j, (p, c))) in joints.iter().zip(ends).enumerate() {
        if p == c {
            return Err(err(j, format!("parent and child are the same link `{c}`")));
        }
        if let Some((other, _)) = parent_of.insert(c.as_str(), (k, p.as_str())) {
            return Err(err(
                j,
                format!(
                    "link `{c}` is already the child of joint `{}`: a link has one parent joint; close the \
                     loop with a bushing (drake:linear_bushing_rpy) instead of a second joint",
                    joints[other].name
                ),
            ));
        }
    }
    Ok(())
}
