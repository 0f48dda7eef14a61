//! Drake's URDF extensions: `<frame>`, `<drake:linear_bushing_rpy>`, `<drake:linear_spring_damper>`.

use std::collections::{HashMap, HashSet};

use bushkit_model::{ModelBushing, ModelPose, ModelSpring};
use rapier3d_f64::glamx::DPose3;
use roxmltree::Node;

use crate::error::UrdfError;
use crate::math::{pose_from_xyz_rpy, suggest};
use crate::xml::{Ctx, is_drake, is_urdf, scalar, tag, vec3};

/// A Drake `<frame name link xyz rpy>`.
pub(crate) struct FrameDef {
    pub link: String,
    pub link_from_frame: DPose3,
}

/// Where a link sits in the model: the body it belongs to and its pose in that body.
pub(crate) trait LinkPlacement {
    /// `(body, body_from_link)`, or `None` for an unknown link.
    fn place(&self, link: &str) -> Option<(String, DPose3)>;
    /// Every link name (for hints).
    fn link_names(&self) -> Vec<&str>;
}

/// Reads an optional `xyz`/`rpy` style attribute (default zero).
fn attr3(
    cx: &Ctx<'_, '_>,
    node: Node<'_, '_>,
    attr: &str,
    element: &str,
    name: &str,
) -> Result<[f64; 3], UrdfError> {
    match node.attribute(attr) {
        None => Ok([0.0; 3]),
        Some(v) => vec3(v).ok_or_else(|| {
            cx.invalid(
                Some(node),
                element,
                name,
                format!("`{attr}=\"{v}\"` must be three finite numbers"),
            )
        }),
    }
}

/// Every top-level `<frame>`. Names must be unique and must not be link names (Drake puts
/// frames and links in one namespace); the link must exist.
pub(crate) fn frames(
    cx: &Ctx<'_, '_>,
    root: Node<'_, '_>,
    links: &HashSet<String>,
) -> Result<HashMap<String, FrameDef>, UrdfError> {
    let mut out = HashMap::new();
    for node in root.children().filter(|n| is_urdf(*n, "frame")) {
        let Some(name) = node.attribute("name") else {
            return Err(cx.invalid(Some(node), "frame", "", "missing attribute `name`"));
        };
        let Some(link) = node.attribute("link") else {
            return Err(cx.invalid(Some(node), "frame", name, "missing attribute `link`"));
        };
        if !links.contains(link) {
            let hint = suggest(link, links.iter().map(String::as_str));
            return Err(cx.unknown(Some(node), "frame", name, "link", link, hint));
        }
        if links.contains(name) || out.contains_key(name) {
            return Err(cx.invalid(
                Some(node),
                "frame",
                name,
                "the name is already used by a link or another frame",
            ));
        }
        let xyz = attr3(cx, node, "xyz", "frame", name)?;
        let rpy = attr3(cx, node, "rpy", "frame", name)?;
        out.insert(
            name.to_owned(),
            FrameDef {
                link: link.to_owned(),
                link_from_frame: pose_from_xyz_rpy(xyz, rpy),
            },
        );
    }
    Ok(out)
}

/// The single `drake:<child>` of `node`, or an error naming it.
fn child<'a, 'i>(
    cx: &Ctx<'_, '_>,
    node: Node<'a, 'i>,
    child: &str,
    element: &str,
    name: &str,
) -> Result<Node<'a, 'i>, UrdfError> {
    let mut it = node.children().filter(|n| is_drake(*n, child));
    let first = it
        .next()
        .ok_or_else(|| cx.invalid(Some(node), element, name, format!("missing <drake:{child}>")))?;
    if let Some(second) = it.next() {
        return Err(cx.invalid(
            Some(second),
            element,
            name,
            format!("<drake:{child}> given twice"),
        ));
    }
    Ok(first)
}

/// `drake:<child> name="..."`.
fn child_name<'a, 'i>(
    cx: &Ctx<'_, '_>,
    node: Node<'a, 'i>,
    tag_: &str,
    element: &str,
    name: &str,
) -> Result<(String, Node<'a, 'i>), UrdfError> {
    let c = child(cx, node, tag_, element, name)?;
    let v = c.attribute("name").ok_or_else(|| {
        cx.invalid(
            Some(c),
            element,
            name,
            format!("<drake:{tag_}> needs a `name` attribute"),
        )
    })?;
    Ok((v.to_owned(), c))
}

/// `drake:<child> value="x y z"`.
fn child_vec3(
    cx: &Ctx<'_, '_>,
    node: Node<'_, '_>,
    tag_: &str,
    element: &str,
    name: &str,
) -> Result<[f64; 3], UrdfError> {
    let c = child(cx, node, tag_, element, name)?;
    let v = c.attribute("value").unwrap_or("");
    vec3(v).ok_or_else(|| {
        cx.invalid(
            Some(c),
            element,
            name,
            format!("<drake:{tag_} value=\"{v}\"> must be three finite numbers"),
        )
    })
}

/// `drake:<child> value="x"`.
fn child_scalar<'a, 'i>(
    cx: &Ctx<'_, '_>,
    node: Node<'a, 'i>,
    tag_: &str,
    element: &str,
    name: &str,
) -> Result<(f64, Node<'a, 'i>), UrdfError> {
    let c = child(cx, node, tag_, element, name)?;
    let v = c.attribute("value").unwrap_or("");
    let x = scalar(v).ok_or_else(|| {
        cx.invalid(
            Some(c),
            element,
            name,
            format!("<drake:{tag_} value=\"{v}\"> must be one finite number"),
        )
    })?;
    Ok((x, c))
}

/// Warns about children that are not in `known`.
fn warn_unknown_children(cx: &mut Ctx<'_, '_>, node: Node<'_, '_>, known: &[&str], element: &str) {
    for c in node.children().filter(Node::is_element) {
        if !known.iter().any(|k| is_drake(c, k)) {
            let t = tag(c);
            cx.warn(
                c,
                format!("<{t}> inside <{element}> is not supported and is ignored"),
            );
        }
    }
}

/// A unique element name: the `name` attribute, or `default`, with `#2`, `#3`… if taken.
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

fn non_negative(
    cx: &Ctx<'_, '_>,
    node: Node<'_, '_>,
    element: &str,
    name: &str,
    what: &str,
    v: &[f64],
) -> Result<(), UrdfError> {
    if v.iter().any(|x| *x < 0.0) {
        return Err(cx.invalid(
            Some(node),
            element,
            name,
            format!("{what} must be ≥ 0, got {v:?}"),
        ));
    }
    Ok(())
}

/// Every `<drake:linear_bushing_rpy>`: diagonal K = (force_stiffness, torque_stiffness), C alike,
/// no preload, no rest offset.
pub(crate) fn bushings(
    cx: &mut Ctx<'_, '_>,
    root: Node<'_, '_>,
    frames: &HashMap<String, FrameDef>,
    links: &dyn LinkPlacement,
    names: &mut HashSet<String>,
) -> Result<Vec<ModelBushing>, UrdfError> {
    const EL: &str = "drake:linear_bushing_rpy";
    const KNOWN: [&str; 6] = [
        "bushing_frameA",
        "bushing_frameC",
        "bushing_torque_stiffness",
        "bushing_torque_damping",
        "bushing_force_stiffness",
        "bushing_force_damping",
    ];
    let mut out = Vec::new();
    for node in root.children().filter(|n| is_drake(*n, "linear_bushing_rpy")) {
        let given = node.attribute("name").unwrap_or("");
        let (frame_a, na) = child_name(cx, node, "bushing_frameA", EL, given)?;
        let (frame_c, nc) = child_name(cx, node, "bushing_frameC", EL, given)?;
        let label = if given.is_empty() {
            format!("{frame_a}-{frame_c}")
        } else {
            given.to_owned()
        };
        let kt = child_vec3(cx, node, "bushing_torque_stiffness", EL, &label)?;
        let ct = child_vec3(cx, node, "bushing_torque_damping", EL, &label)?;
        let kf = child_vec3(cx, node, "bushing_force_stiffness", EL, &label)?;
        let cf = child_vec3(cx, node, "bushing_force_damping", EL, &label)?;
        for (what, v) in [
            ("torque stiffness", kt),
            ("torque damping", ct),
            ("force stiffness", kf),
            ("force damping", cf),
        ] {
            non_negative(cx, node, EL, &label, what, &v)?;
        }
        let resolve = |frame: &str, at: Node<'_, '_>| -> Result<(String, DPose3), UrdfError> {
            let (link, link_from_frame) = match frames.get(frame) {
                Some(f) => (f.link.as_str(), f.link_from_frame),
                None => (frame, DPose3::IDENTITY),
            };
            match links.place(link) {
                Some((body, body_from_link)) => Ok((body, body_from_link * link_from_frame)),
                None => {
                    let names = links.link_names();
                    let hint = suggest(frame, frames.keys().map(String::as_str).chain(names));
                    Err(cx.unknown(Some(at), EL, &label, "frame", frame, hint))
                }
            }
        };
        let (body_a, a_from_frame) = resolve(&frame_a, na)?;
        let (body_c, c_from_frame) = resolve(&frame_c, nc)?;
        if body_a == body_c {
            return Err(cx.invalid(
                Some(node),
                EL,
                &label,
                format!("frames `{frame_a}` and `{frame_c}` are both on body `{body_a}`"),
            ));
        }
        warn_unknown_children(cx, node, &KNOWN, EL);
        out.push(drake_bushing(
            unique(names, label),
            (body_a, &a_from_frame),
            (body_c, &c_from_frame),
            [kf, kt, cf, ct],
            cx.source(node),
        ));
    }
    Ok(out)
}

/// Every `<drake:linear_spring_damper>`: f = k·(ℓ − ℓ₀) + c·ℓ̇ between P on body A and Q on body B.
pub(crate) fn springs(
    cx: &mut Ctx<'_, '_>,
    root: Node<'_, '_>,
    links: &dyn LinkPlacement,
    names: &mut HashSet<String>,
) -> Result<Vec<ModelSpring>, UrdfError> {
    const EL: &str = "drake:linear_spring_damper";
    const KNOWN: [&str; 7] = [
        "linear_spring_damper_body_A",
        "linear_spring_damper_body_B",
        "linear_spring_damper_p_AP",
        "linear_spring_damper_p_BQ",
        "linear_spring_damper_free_length",
        "linear_spring_damper_stiffness",
        "linear_spring_damper_damping",
    ];
    let mut out = Vec::new();
    for node in root.children().filter(|n| is_drake(*n, "linear_spring_damper")) {
        let given = node.attribute("name").unwrap_or("");
        let (link_a, na) = child_name(cx, node, "linear_spring_damper_body_A", EL, given)?;
        let (link_b, nb) = child_name(cx, node, "linear_spring_damper_body_B", EL, given)?;
        let label = if given.is_empty() {
            format!("{link_a}-{link_b}")
        } else {
            given.to_owned()
        };
        let p_ap = child_vec3(cx, node, "linear_spring_damper_p_AP", EL, &label)?;
        let p_bq = child_vec3(cx, node, "linear_spring_damper_p_BQ", EL, &label)?;
        let (free_length, nl) = child_scalar(cx, node, "linear_spring_damper_free_length", EL, &label)?;
        let (stiffness, _) = child_scalar(cx, node, "linear_spring_damper_stiffness", EL, &label)?;
        let (damping, _) = child_scalar(cx, node, "linear_spring_damper_damping", EL, &label)?;
        non_negative(
            cx,
            node,
            EL,
            &label,
            "free length, stiffness and damping",
            &[free_length, stiffness, damping],
        )?;
        if free_length == 0.0 {
            cx.warn(
                nl,
                format!("<{EL}> `{label}`: free length 0 (bushkit accepts it; Drake requires > 0)"),
            );
        }
        let resolve = |link: &str, at: Node<'_, '_>| -> Result<(String, DPose3), UrdfError> {
            links.place(link).ok_or_else(|| {
                let hint = suggest(link, links.link_names().into_iter());
                cx.unknown(Some(at), EL, &label, "link", link, hint)
            })
        };
        let (body_a, a_from_link) = resolve(&link_a, na)?;
        let (body_b, b_from_link) = resolve(&link_b, nb)?;
        if body_a == body_b {
            return Err(cx.invalid(
                Some(node),
                EL,
                &label,
                format!("links `{link_a}` and `{link_b}` are both on body `{body_a}`"),
            ));
        }
        warn_unknown_children(cx, node, &KNOWN, EL);
        let point = |p: DPose3, v: [f64; 3]| (p * DPose3::from_translation(v.into())).translation.to_array();
        out.push(ModelSpring {
            name: unique(names, label),
            body_a,
            point_a: point(a_from_link, p_ap),
            body_b,
            point_b: point(b_from_link, p_bq),
            stiffness,
            damping,
            free_length,
            source: cx.source(node),
        });
    }
    Ok(out)
}

/// A Drake `linear_bushing_rpy` as bushkit's bushing: frames A and C on their bodies, diagonal
/// K and C from `[force stiffness, torque stiffness, force damping, torque damping]` in the
/// order (x, y, z, rx, ry, rz), no preload or rest offset.
pub(crate) fn drake_bushing(
    name: String,
    (body_a, a_from_frame): (String, &DPose3),
    (body_c, c_from_frame): (String, &DPose3),
    [kf, kt, cf, ct]: [[f64; 3]; 4],
    source: String,
) -> ModelBushing {
    let six = |f: [f64; 3], t: [f64; 3]| [f[0], f[1], f[2], t[0], t[1], t[2]];
    ModelBushing {
        body_a_from_frame_a: ModelPose::from_pose(a_from_frame),
        body_c_from_frame_c: ModelPose::from_pose(c_from_frame),
        source,
        ..ModelBushing::diagonal(name, body_a, body_c, six(kf, kt), six(cf, ct))
    }
}
