//! URDF with Drake's extensions → a bushkit [`Model`] plus rapier joints.
//!
//! urdf-rs reads the links and joints; a second pass with roxmltree reads what urdf-rs drops
//! (Drake's `<frame>`, `<drake:linear_bushing_rpy>`, `<drake:linear_spring_damper>`), the
//! positions for messages, and everything unsupported, which becomes a warning.

use std::collections::{HashMap, HashSet};
use std::path::Path;

use bushkit_model::{Model, ModelBody, ModelPose, ModelShape};
use nalgebra::Matrix3;
use rapier3d_f64::glamx::DPose3;
use rapier3d_f64::glamx::glam::{DMat3, DVec3};
use roxmltree::Node;
use urdf_rs::JointType;

use crate::drake::{self, LinkPlacement};
use crate::error::UrdfError;
use crate::joint::{ColliderSpec, Geometry};
use crate::math::{mat3_from_rows, mat3_rows, pose_from_xyz_rpy, suggest};
use crate::xml::{self, Ctx, DRAKE_NS, is_urdf, scalar, tag};
use bushkit_model::{JointKind, ModelJoint};

/// Gravity of an imported model: URDF has none; Drake's default, −z.
pub const GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// The result of an import: the model (bodies, bushings, springs, joints), the collision shapes
/// it cannot hold, and every warning.
#[derive(Clone, Debug, PartialEq)]
pub struct Imported {
    /// Bodies (one per link with mass), bushings, springs and joints; gravity (0, 0, −9.81).
    pub model: Model,
    /// Collision shapes not held by [`ModelBody::shape`].
    pub colliders: Vec<ColliderSpec>,
    /// `file:line:col: warning: ...` for everything ignored or approximated.
    pub warnings: Vec<String>,
}

/// Reads a URDF file ([`import_urdf_str`]).
///
/// # Errors
/// The file cannot be read, or as [`import_urdf_str`].
pub fn import_urdf_file(path: impl AsRef<Path>) -> Result<Imported, UrdfError> {
    let (text, origin) = xml::read_file(path.as_ref())?;
    import_urdf_str(&text, &origin)
}

/// Imports URDF text; `origin` names it in messages.
///
/// See `docs/urdf.md` for the mapping. In short: links with mass become bodies posed by the
/// joint tree at zero joint values; massless links are frames of the body they are welded to;
/// `world` (and a `ground` link welded to it) is the ground; `floating` joints leave bodies
/// free; other joints become the model's [`ModelJoint`]s; Drake's bushings and springs become bushkit's.
///
/// # Errors
/// Malformed XML, urdf-rs's errors, bad numbers, unknown names, duplicate names, joint loops,
/// massless links that nothing holds: each with the element and its name.
pub fn import_urdf_str(text: &str, origin: &str) -> Result<Imported, UrdfError> {
    let patched = xml::declare_drake(text, origin);
    let text = patched.as_ref().map_or(text, |(t, _)| t.as_str());
    let doc = xml::parse(text, origin)?;
    let mut cx = Ctx::new(origin, &doc);
    if let Some((_, w)) = &patched {
        cx.warnings.push(w.clone());
    }
    let root = doc.root_element();
    if !is_urdf(root, "robot") {
        return Err(cx.invalid(Some(root), &tag(root), "", "the root element must be <robot>"));
    }
    let robot =
        urdf_rs::read_from_string(&with_urdf_rs_attributes(&doc, text)).map_err(|e| UrdfError::Urdf {
            origin: origin.to_owned(),
            message: e.to_string(),
        })?;
    scan(&mut cx, root);
    check_drake_joints(&cx, root)?;

    let tree = Tree::new(&mut cx, root, &robot)?;
    let frames = drake::frames(&cx, root, &tree.names)?;
    let mut element_names = HashSet::new();
    let bushings = drake::bushings(&mut cx, root, &frames, &tree, &mut element_names)?;
    let springs = drake::springs(&mut cx, root, &tree, &mut element_names)?;
    let (bodies, colliders) = bodies(&mut cx, &robot, &tree)?;
    let joints = joints(&mut cx, &robot, &tree)?;

    let model = Model {
        name: robot.name.clone(),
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

/// Whether `n` is a joint: URDF's `<joint>` or Drake's `<drake:joint>`.
fn is_joint(n: Node<'_, '_>) -> bool {
    is_urdf(n, "joint") || xml::is_drake(n, "joint")
}

/// Drake's `<drake:joint>`s: `ball` is read (as urdf-rs's `spherical`), other types are an
/// error naming the joint (bushkit has no planar or universal joint).
fn check_drake_joints(cx: &Ctx<'_, '_>, root: Node<'_, '_>) -> Result<(), UrdfError> {
    for n in root.children().filter(|n| xml::is_drake(*n, "joint")) {
        let name = n.attribute("name").unwrap_or("");
        match n.attribute("type") {
            Some("ball") => {}
            Some(t) => {
                return Err(cx.invalid(
                    Some(n),
                    "drake:joint",
                    name,
                    format!(
                        "joint type `{t}` is not supported by bushkit (of Drake's custom joints, only `ball`)"
                    ),
                ));
            }
            None => return Err(cx.invalid(Some(n), "drake:joint", name, "missing attribute `type`")),
        }
    }
    Ok(())
}

/// The text urdf-rs reads: the attributes it requires and Drake does not (`<limit velocity>`,
/// `<safety_controller k_velocity>`) set to 0 where missing (bushkit reads limits itself, from
/// the original text, and never these two values), and Drake's `<drake:joint type="ball">` as
/// urdf-rs's `<joint type="spherical">`. Positions in messages come from the original text.
fn with_urdf_rs_attributes(doc: &roxmltree::Document<'_>, text: &str) -> String {
    let mut edits: Vec<(std::ops::Range<usize>, String)> = Vec::new();
    for j in doc.root_element().children().filter(|n| is_joint(*n)) {
        if xml::is_drake(j, "joint") {
            let r = j.range();
            let qname_len = text[r.start + 1..]
                .find(|c: char| c.is_whitespace() || c == '>' || c == '/')
                .unwrap_or(0);
            let qname = &text[r.start + 1..r.start + 1 + qname_len];
            edits.push((r.start + 1..r.start + 1 + qname_len, "joint".to_owned()));
            if let Some(t) = j.attribute_node("type") {
                edits.push((t.range_value(), "spherical".to_owned()));
            }
            let close = format!("</{qname}>");
            if text[r.clone()].ends_with(&close) {
                edits.push((r.end - close.len()..r.end, "</joint>".to_owned()));
            }
        }
        for (element, attribute) in [("limit", "velocity"), ("safety_controller", "k_velocity")] {
            for c in j.children().filter(|c| is_urdf(*c, element)) {
                if c.attribute(attribute).is_none() {
                    let at = c.range().start + 1 + c.tag_name().name().len();
                    edits.push((at..at, format!(" {attribute}=\"0\"")));
                }
            }
        }
    }
    let mut out = text.to_owned();
    edits.sort_by_key(|(r, _)| std::cmp::Reverse(r.start));
    for (r, with) in edits {
        out.replace_range(r, &with);
    }
    out
}

/// Mass properties of a link with mass, in the link frame.
struct Inertial {
    mass: f64,
    com: [f64; 3],
    /// About the COM, link axes.
    inertia: [[f64; 3]; 3],
}

/// Links, joints and where every link is.
struct Tree<'r, 'a, 'i> {
    names: HashSet<String>,
    nodes: HashMap<String, Node<'a, 'i>>,
    joint_nodes: HashMap<String, Node<'a, 'i>>,
    inertials: HashMap<String, Inertial>,
    /// The joint whose child is the link.
    parent_joint: HashMap<String, &'r urdf_rs::Joint>,
    world_from_link: HashMap<String, DPose3>,
    /// `"ground"` or the name of the body (a link with mass) each link belongs to.
    body_of: HashMap<String, String>,
    /// Bodies welded to the world (fixed joint to a ground link), and massless roots.
    fixed_bodies: HashSet<String>,
    /// Whether the file declares `<link name="world"/>` (Drake and bushkit accept it undeclared).
    declared_world: bool,
}

impl LinkPlacement for Tree<'_, '_, '_> {
    fn place(&self, link: &str) -> Option<(String, DPose3)> {
        let body = self.body_of.get(link)?;
        Some((body.clone(), self.body_from_link(link)))
    }

    fn link_names(&self) -> Vec<&str> {
        self.names.iter().map(String::as_str).collect()
    }
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

impl<'r, 'a, 'i> Tree<'r, 'a, 'i> {
    fn world_from_body(&self, body: &str) -> DPose3 {
        if body == "ground" {
            return DPose3::IDENTITY;
        }
        self.world_from_link
            .get(body)
            .copied()
            .unwrap_or(DPose3::IDENTITY)
    }

    fn body_from_link(&self, link: &str) -> DPose3 {
        let body = self.body_of.get(link).map_or("ground", String::as_str);
        if body == link && body != "ground" {
            return DPose3::IDENTITY;
        }
        let w = self
            .world_from_link
            .get(link)
            .copied()
            .unwrap_or(DPose3::IDENTITY);
        self.world_from_body(body).inverse() * w
    }

    fn link_node(&self, name: &str) -> Option<Node<'a, 'i>> {
        self.nodes.get(name).copied()
    }

    fn new(cx: &mut Ctx<'_, '_>, root: Node<'a, 'i>, robot: &'r urdf_rs::Robot) -> Result<Self, UrdfError> {
        let nodes: HashMap<String, Node<'a, 'i>> = root
            .children()
            .filter(|n| is_urdf(*n, "link"))
            .filter_map(|n| n.attribute("name").map(|a| (a.to_owned(), n)))
            .collect();
        let joint_nodes: HashMap<String, Node<'a, 'i>> = root
            .children()
            .filter(|n| is_joint(*n))
            .filter_map(|n| n.attribute("name").map(|a| (a.to_owned(), n)))
            .collect();
        let mut names = HashSet::new();
        for l in &robot.links {
            if !names.insert(l.name.clone()) {
                return Err(cx.invalid(
                    nodes.get(&l.name).copied(),
                    "link",
                    &l.name,
                    "duplicate link name",
                ));
            }
        }
        // `world` is Drake's world body whether or not the file declares it.
        let declared_world = names.contains("world");
        names.insert("world".to_owned());
        let mut inertials = HashMap::new();
        for l in &robot.links {
            if let Some(i) = inertial(cx, l, nodes.get(&l.name).copied())? {
                inertials.insert(l.name.clone(), i);
            }
        }

        let ends: Vec<(&str, &str)> = robot
            .joints
            .iter()
            .map(|j| (j.parent.link.as_str(), j.child.link.as_str()))
            .collect();
        if let Some((k, path)) = crate::graph::first_loop(&ends) {
            let names: Vec<&str> = robot.joints.iter().map(|j| j.name.as_str()).collect();
            let through_world = path.iter().chain(std::iter::once(&k)).any(|i| {
                let (p, c) = ends[*i];
                p == "world" || c == "world"
            });
            let j = &robot.joints[k];
            return Err(UrdfError::Joints(bushkit_model::ModelError::Joint {
                location: joint_nodes
                    .get(&j.name)
                    .map_or_else(|| cx.origin.to_owned(), |n| cx.source(*n)),
                joint: j.name.clone(),
                message: crate::graph::loop_message(&names, k, &path, through_world),
            }));
        }
        let mut joint_names = HashSet::new();
        let mut parent_joint: HashMap<String, &'r urdf_rs::Joint> = HashMap::new();
        for j in &robot.joints {
            let node = joint_nodes.get(&j.name).copied();
            if !joint_names.insert(j.name.as_str()) {
                return Err(cx.invalid(node, "joint", &j.name, "duplicate joint name"));
            }
            for (role, link) in [("parent", &j.parent.link), ("child", &j.child.link)] {
                if !names.contains(link) {
                    let hint = suggest(link, names.iter().map(String::as_str));
                    return Err(cx.unknown(node, "joint", &j.name, "link", link, format!("{hint} ({role})")));
                }
            }
            if j.parent.link == j.child.link {
                return Err(cx.invalid(node, "joint", &j.name, "parent and child are the same link"));
            }
            if !finite(&j.origin.xyz[..]) || !finite(&j.origin.rpy[..]) {
                return Err(cx.invalid(node, "joint", &j.name, "<origin> must be finite numbers"));
            }
            if let Some(other) = parent_joint.insert(j.child.link.clone(), j) {
                return Err(cx.invalid(
                    node,
                    "joint",
                    &j.name,
                    format!(
                        "link `{}` already has the parent joint `{}` (URDF is a tree; close loops with bushings)",
                        j.child.link, other.name
                    ),
                ));
            }
        }
        if let Some(w) = parent_joint.get("world") {
            return Err(cx.invalid(
                joint_nodes.get(&w.name).copied(),
                "joint",
                &w.name,
                "`world` cannot be a child link",
            ));
        }

        // Poses at zero joint values, roots at the identity, in file order per depth.
        let mut world_from_link: HashMap<String, DPose3> = HashMap::new();
        let mut children: HashMap<&str, Vec<&'r urdf_rs::Joint>> = HashMap::new();
        for j in &robot.joints {
            children.entry(j.parent.link.as_str()).or_default().push(j);
        }
        let mut stack: Vec<&str> = robot
            .links
            .iter()
            .filter(|l| !parent_joint.contains_key(&l.name))
            .map(|l| l.name.as_str())
            .collect();
        if !declared_world {
            stack.push("world");
        }
        for r in &stack {
            world_from_link.insert((*r).to_owned(), DPose3::IDENTITY);
        }
        while let Some(p) = stack.pop() {
            let wp = world_from_link.get(p).copied().unwrap_or(DPose3::IDENTITY);
            for j in children.get(p).into_iter().flatten() {
                let wc = wp * pose_from_xyz_rpy(j.origin.xyz.0, j.origin.rpy.0);
                world_from_link.insert(j.child.link.clone(), wc);
                stack.push(&j.child.link);
            }
        }
        if let Some(l) = robot
            .links
            .iter()
            .find(|l| !world_from_link.contains_key(&l.name))
        {
            let j = parent_joint.get(&l.name).map(|j| j.name.as_str()).unwrap_or("");
            return Err(cx.invalid(
                joint_nodes.get(j).copied(),
                "joint",
                j,
                format!("the joints form a loop through link `{}`", l.name),
            ));
        }

        let mut tree = Self {
            names,
            nodes,
            joint_nodes,
            inertials,
            parent_joint,
            world_from_link,
            body_of: HashMap::new(),
            fixed_bodies: HashSet::new(),
            declared_world,
        };
        tree.assign_bodies(cx, robot)?;
        Ok(tree)
    }

    /// Ground links, bodies (links with mass), and massless links merged into what they are
    /// welded to.
    fn assign_bodies(&mut self, cx: &mut Ctx<'_, '_>, robot: &'r urdf_rs::Robot) -> Result<(), UrdfError> {
        if self.names.contains("world") {
            self.body_of.insert("world".into(), "ground".into());
        }
        if self.names.contains("ground") {
            let node = self.link_node("ground");
            match self.parent_joint.get("ground") {
                None => {
                    if self.declared_world {
                        cx.warn_here(
                            "link `ground` is not welded to `world`; bushkit treats it as the ground anyway \
                             (Drake would make it a free body)",
                        );
                    }
                }
                Some(j) if j.joint_type == JointType::Fixed && j.parent.link == "world" => {}
                Some(j) => {
                    return Err(cx.invalid(
                        node,
                        "link",
                        "ground",
                        format!(
                            "`ground` is bushkit's fixed ground: weld it to `world` with a fixed joint \
                             (found {:?} joint `{}` from `{}`)",
                            j.joint_type, j.name, j.parent.link
                        ),
                    ));
                }
            }
            self.body_of.insert("ground".into(), "ground".into());
        }
        for g in ["world", "ground"] {
            if self.body_of.contains_key(g)
                && self.inertials.remove(g).is_some()
                && let Some(n) = self.link_node(g)
            {
                cx.warn(
                    n,
                    format!("the <inertial> of link `{g}` is ignored: it is the fixed ground"),
                );
            }
        }
        for l in &robot.links {
            if self.inertials.contains_key(&l.name) {
                self.body_of.insert(l.name.clone(), l.name.clone());
            }
        }
        // Massless links: frames of whatever they are welded to, parent side first.
        self.merge_massless(robot);
        // A massless root that nothing with mass is welded to: the fixed base, as ROS tools
        // take it (Drake leaves it free until it is welded).
        let roots: Vec<String> = robot
            .links
            .iter()
            .filter(|l| !self.body_of.contains_key(&l.name) && !self.parent_joint.contains_key(&l.name))
            .map(|l| l.name.clone())
            .collect();
        for r in &roots {
            let message = format!(
                "link `{r}` has no mass and no parent joint: bushkit takes it as the fixed base (mass 0), \
                 as ROS tools do; Drake leaves it a free body until it is welded (e.g. with \
                 plant.WeldFrames(plant.world_frame(), plant.GetFrameByName(\"{r}\")))"
            );
            match self.link_node(r) {
                Some(n) => cx.warn(n, message),
                None => cx.warn_here(message),
            }
            self.inertials.insert(
                r.clone(),
                Inertial {
                    mass: 0.0,
                    com: [0.0; 3],
                    inertia: [[0.0; 3]; 3],
                },
            );
            self.body_of.insert(r.clone(), r.clone());
            self.fixed_bodies.insert(r.clone());
        }
        if !roots.is_empty() {
            self.merge_massless(robot);
        }
        if let Some(l) = robot.links.iter().find(|l| !self.body_of.contains_key(&l.name)) {
            let holder = self
                .parent_joint
                .get(&l.name)
                .map(|j| {
                    let kind = format!("{:?}", j.joint_type).to_lowercase();
                    format!(" (it hangs on the {kind} joint `{}`)", j.name)
                })
                .unwrap_or_default();
            return Err(cx.invalid(
                self.link_node(&l.name),
                "link",
                &l.name,
                format!(
                    "the link has no mass (no <inertial>, or mass 0){holder} and is not welded by fixed \
                     joints to a link that has mass, to `world` or to a massless root: bushkit's joints \
                     connect bodies with mass, and a massless link that moves has no inertia to move \
                     (Drake rejects it too); give it an <inertial> or weld it to a body"
                ),
            ));
        }
        // Bodies welded to a ground link are fixed bodies.
        for l in &robot.links {
            if !self.inertials.contains_key(&l.name) {
                continue;
            }
            if let Some(j) = self.parent_joint.get(&l.name)
                && j.joint_type == JointType::Fixed
                && self.body_of.get(&j.parent.link).map(String::as_str) == Some("ground")
            {
                self.fixed_bodies.insert(l.name.clone());
            }
        }
        Ok(())
    }
}

impl Tree<'_, '_, '_> {
    /// Massless links become frames of whatever they are welded to (parent side first), until
    /// nothing changes.
    fn merge_massless(&mut self, robot: &urdf_rs::Robot) {
        loop {
            let mut changed = false;
            for j in robot.joints.iter().filter(|j| j.joint_type == JointType::Fixed) {
                let (p, c) = (&j.parent.link, &j.child.link);
                let massless = |l: &str| !self.inertials.contains_key(l);
                if let (Some(b), false) = (self.body_of.get(p), self.body_of.contains_key(c))
                    && massless(c)
                {
                    let b = b.clone();
                    self.body_of.insert(c.clone(), b);
                    changed = true;
                } else if let (Some(b), false) = (self.body_of.get(c), self.body_of.contains_key(p))
                    && massless(p)
                {
                    let b = b.clone();
                    self.body_of.insert(p.clone(), b);
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
    }
}

/// The link's mass properties if it has mass; validates the numbers.
fn inertial(
    cx: &mut Ctx<'_, '_>,
    l: &urdf_rs::Link,
    node: Option<Node<'_, '_>>,
) -> Result<Option<Inertial>, UrdfError> {
    let has_inertial = match node {
        Some(n) => n.children().any(|c| is_urdf(c, "inertial")),
        None => l.inertial.mass.value != 0.0,
    };
    if !has_inertial {
        return Ok(None);
    }
    let i = &l.inertial;
    let m = i.mass.value;
    let t = &i.inertia;
    let tensor = [
        [t.ixx, t.ixy, t.ixz],
        [t.ixy, t.iyy, t.iyz],
        [t.ixz, t.iyz, t.izz],
    ];
    if !(m.is_finite()
        && finite(&i.origin.xyz[..])
        && finite(&i.origin.rpy[..])
        && tensor.iter().all(|r| finite(r)))
    {
        return Err(cx.invalid(node, "link", &l.name, "<inertial> values must be finite numbers"));
    }
    if m < 0.0 {
        return Err(cx.invalid(node, "link", &l.name, format!("negative mass {m} kg")));
    }
    if m == 0.0 {
        if let Some(n) = node {
            cx.warn(
                n,
                format!(
                    "link `{}` has mass 0: treated as massless (a frame of the body it is welded to)",
                    l.name
                ),
            );
        }
        return Ok(None);
    }
    let r = DMat3::from_quat(pose_from_xyz_rpy([0.0; 3], i.origin.rpy.0).rotation);
    let body = r * mat3_from_rows(&tensor) * r.transpose();
    let rows = mat3_rows(&body);
    let eig = Matrix3::from_fn(|a, b| rows[a][b]).symmetric_eigenvalues();
    let scale = eig.iter().fold(0.0_f64, |s, x| s.max(x.abs()));
    if eig.iter().any(|e| *e < -1e-12 * scale) {
        return Err(cx.invalid(
            node,
            "link",
            &l.name,
            format!("the inertia tensor is not positive semi-definite (principal moments {eig:?})"),
        ));
    }
    let mut e: Vec<f64> = eig.iter().copied().collect();
    e.sort_by(f64::total_cmp);
    if let (Some(n), [a, b, c]) = (node, e.as_slice()) {
        if a + b < c * (1.0 - 1e-9) {
            cx.warn(
                n,
                format!(
                    "link `{}`: principal moments {e:?} violate the triangle inequality (no real body has them)",
                    l.name
                ),
            );
        }
        if *a <= 0.0 {
            cx.warn(
                n,
                format!(
                    "link `{}`: a principal moment of inertia is 0; rapier treats it as infinite (no rotation about that axis)",
                    l.name
                ),
            );
        }
    }
    Ok(Some(Inertial {
        mass: m,
        com: i.origin.xyz.0,
        inertia: rows,
    }))
}

/// Warnings for every element bushkit does not read.
fn scan(cx: &mut Ctx<'_, '_>, root: Node<'_, '_>) {
    const TOP: [&str; 4] = ["link", "joint", "material", "frame"];
    for n in root.children().filter(Node::is_element) {
        let t = tag(n);
        let known_drake = xml::is_drake(n, "linear_bushing_rpy")
            || xml::is_drake(n, "linear_spring_damper")
            || xml::is_drake(n, "joint");
        if known_drake || TOP.iter().any(|k| is_urdf(n, k)) {
            match n.tag_name().name() {
                "link" => scan_link(cx, n),
                "joint" => scan_joint(cx, n),
                _ => {}
            }
            continue;
        }
        let local = n.tag_name().name();
        let hint = if (local == "linear_bushing_rpy" || local == "linear_spring_damper")
            && n.tag_name().namespace() != Some(DRAKE_NS)
        {
            format!(" (Drake's tag must be in the namespace xmlns:drake=\"{DRAKE_NS}\")")
        } else {
            String::new()
        };
        cx.warn(
            n,
            format!("<{t}> is not supported by bushkit and is ignored{hint}"),
        );
    }
}

fn warn_children(cx: &mut Ctx<'_, '_>, n: Node<'_, '_>, known: &[&str], parent: &str, name: &str) {
    for c in n.children().filter(Node::is_element) {
        if !known.iter().any(|k| is_urdf(c, k)) {
            let t = tag(c);
            cx.warn(
                c,
                format!("<{t}> in <{parent}> `{name}` is not supported and is ignored"),
            );
        }
    }
}

fn scan_link(cx: &mut Ctx<'_, '_>, n: Node<'_, '_>) {
    let name = n.attribute("name").unwrap_or("");
    warn_children(cx, n, &["inertial", "visual", "collision"], "link", name);
    for c in n.children().filter(Node::is_element) {
        match c.tag_name().name() {
            "inertial" => warn_children(cx, c, &["origin", "mass", "inertia"], "inertial", name),
            "collision" => {
                warn_children(cx, c, &["origin", "geometry"], "collision", name);
                for g in c.children().filter(|g| is_urdf(*g, "geometry")) {
                    warn_children(
                        cx,
                        g,
                        &["box", "sphere", "cylinder", "capsule", "mesh"],
                        "geometry",
                        name,
                    );
                }
            }
            _ => {}
        }
    }
}

fn scan_joint(cx: &mut Ctx<'_, '_>, n: Node<'_, '_>) {
    let name = n.attribute("name").unwrap_or("");
    warn_children(
        cx,
        n,
        &["origin", "parent", "child", "axis", "limit", "dynamics"],
        "joint",
        name,
    );
    for d in n.children().filter(|c| is_urdf(*c, "dynamics")) {
        if d.attribute("friction").and_then(scalar).is_some_and(|x| x != 0.0) {
            cx.warn(
                d,
                format!(
                    "<dynamics friction> of joint `{name}` is not modelled (bushkit and Drake have no joint \
                     friction); its damping is read"
                ),
            );
        }
        for a in d.attributes() {
            if !matches!(a.name(), "damping" | "friction") {
                cx.warn(
                    d,
                    format!(
                        "<dynamics {}> of joint `{name}` is not supported and is ignored",
                        a.name()
                    ),
                );
            }
        }
    }
    if n.attribute("type") == Some("planar") {
        cx.warn(
            n,
            format!("planar joint `{name}` is not supported: ignored, its child link is a free body"),
        );
    }
}

/// Geometry of a urdf-rs shape, or a warning.
fn geometry(g: &urdf_rs::Geometry) -> Result<Geometry, String> {
    let positive = |v: &[f64]| v.iter().all(|x| x.is_finite() && *x > 0.0);
    let out = match g {
        urdf_rs::Geometry::Box { size } if positive(&size[..]) => Geometry::Box {
            half_extents: [size[0] / 2.0, size[1] / 2.0, size[2] / 2.0],
        },
        urdf_rs::Geometry::Sphere { radius } if positive(&[*radius]) => Geometry::Sphere { radius: *radius },
        urdf_rs::Geometry::Cylinder { radius, length } if positive(&[*radius, *length]) => {
            Geometry::Cylinder {
                radius: *radius,
                half_length: length / 2.0,
            }
        }
        urdf_rs::Geometry::Capsule { radius, length } if positive(&[*radius, *length]) => Geometry::Capsule {
            radius: *radius,
            half_length: length / 2.0,
        },
        urdf_rs::Geometry::Mesh { filename, .. } => {
            return Err(format!(
                "mesh `{filename}` is not supported as a collider (and never gives mass: only <inertial> does); ignored"
            ));
        }
        _ => return Err("a shape with non-positive or non-finite dimensions is ignored".into()),
    };
    Ok(out)
}

/// The model's own shape for a geometry in the body frame, when it holds it exactly (boxes and
/// spheres centred on the body axes, cylinders and capsules along the body y axis).
pub(crate) fn model_shape(body_from_shape: &DPose3, g: &Geometry) -> Option<ModelShape> {
    const TOL: f64 = 1e-12;
    let centred = body_from_shape.translation.length() <= TOL;
    let aligned = body_from_shape
        .rotation
        .angle_between(rapier3d_f64::glamx::glam::DQuat::IDENTITY)
        <= TOL;
    let z_on_y = || (body_from_shape.rotation * DVec3::Z).cross(DVec3::Y).length() <= 1e-9;
    match *g {
        Geometry::Box { half_extents } if centred && aligned => Some(ModelShape::Cuboid { half_extents }),
        Geometry::Sphere { radius } if centred => Some(ModelShape::Ball { radius }),
        Geometry::Cylinder { radius, half_length } if centred && z_on_y() => Some(ModelShape::Cylinder {
            half_height: half_length,
            radius,
        }),
        Geometry::Capsule { radius, half_length } if centred && z_on_y() => Some(ModelShape::Capsule {
            half_height: half_length,
            radius,
        }),
        _ => None,
    }
}

/// One model body per link with mass, and the collision shapes.
fn bodies(
    cx: &mut Ctx<'_, '_>,
    robot: &urdf_rs::Robot,
    tree: &Tree<'_, '_, '_>,
) -> Result<(Vec<ModelBody>, Vec<ColliderSpec>), UrdfError> {
    let mut bodies = Vec::new();
    let mut colliders = Vec::new();
    let mut shapes: HashMap<String, (ModelShape, bool)> = HashMap::new();
    for l in &robot.links {
        let node = tree.link_node(&l.name);
        let Some((body, body_from_link)) = tree.place(&l.name) else {
            continue;
        };
        let own = body == l.name;
        for (k, c) in l.collision.iter().enumerate() {
            if !finite(&c.origin.xyz[..]) || !finite(&c.origin.rpy[..]) {
                return Err(cx.invalid(
                    node,
                    "link",
                    &l.name,
                    "<collision> <origin> must be finite numbers",
                ));
            }
            let g = match geometry(&c.geometry) {
                Ok(g) => g,
                Err(w) => {
                    match node {
                        Some(n) => cx.warn(n, format!("link `{}`, collision {}: {w}", l.name, k + 1)),
                        None => cx.warn_here(format!("link `{}`, collision {}: {w}", l.name, k + 1)),
                    }
                    continue;
                }
            };
            let body_from_shape = body_from_link * pose_from_xyz_rpy(c.origin.xyz.0, c.origin.rpy.0);
            if own
                && !shapes.contains_key(&body)
                && let Some(s) = model_shape(&body_from_shape, &g)
            {
                shapes.insert(body.clone(), (s, true));
                continue;
            }
            colliders.push(ColliderSpec {
                link: l.name.clone(),
                body: body.clone(),
                body_from_shape: ModelPose::from_pose(&body_from_shape),
                geometry: g,
            });
        }
        // A visual shape only where there is no collision shape (visuals carry no physics).
        if own
            && l.collision.is_empty()
            && let Some(v) = l.visual.first()
            && finite(&v.origin.xyz[..])
            && finite(&v.origin.rpy[..])
            && let Ok(g) = geometry(&v.geometry)
            && let Some(s) = model_shape(&pose_from_xyz_rpy(v.origin.xyz.0, v.origin.rpy.0), &g)
        {
            shapes.insert(body.clone(), (s, false));
        }
    }
    for l in &robot.links {
        let Some(i) = tree.inertials.get(&l.name) else {
            continue;
        };
        if tree.body_of.get(&l.name) != Some(&l.name) {
            continue;
        }
        let node = tree.link_node(&l.name);
        let (shape, collider) = match shapes.remove(&l.name) {
            Some((s, c)) => (Some(s), c),
            None => (None, false),
        };
        bodies.push(ModelBody {
            name: l.name.clone(),
            assembly_from_body: ModelPose::from_pose(&tree.world_from_body(&l.name)),
            mass: i.mass,
            com: i.com,
            inertia: i.inertia,
            lock_rotations: false,
            fixed: tree.fixed_bodies.contains(&l.name),
            shape,
            collider,
            tags: Vec::new(),
            source: node.map_or_else(|| cx.origin.to_owned(), |n| cx.source(n)),
        });
    }
    Ok((bodies, colliders))
}

/// A `lower`/`upper` limit attribute: missing means no limit on that side (as in Drake).
fn limit_attr(
    cx: &Ctx<'_, '_>,
    limit: Node<'_, '_>,
    attr: &str,
    joint: &str,
) -> Result<Option<f64>, UrdfError> {
    match limit.attribute(attr) {
        None => Ok(None),
        Some(v) => match v.trim().parse::<f64>() {
            Ok(x) if !x.is_nan() => Ok(x.is_finite().then_some(x)),
            _ => Err(cx.invalid(
                Some(limit),
                "joint",
                joint,
                format!("<limit {attr}=\"{v}\"> is not a number"),
            )),
        },
    }
}

/// `<dynamics damping>` of a revolute, continuous or prismatic joint (N·m·s/rad or N·s/m, as
/// Drake reads it); on a fixed joint a nonzero value is a warning (Drake ignores it too); on a
/// ball joint (Drake's `<drake:joint type="ball">`) it is the isotropic rotational damper Drake
/// reads there (N·m·s/rad on the relative angular velocity).
fn joint_damping(
    cx: &mut Ctx<'_, '_>,
    node: Option<Node<'_, '_>>,
    joint: &str,
    kind: &JointKind,
) -> Result<f64, UrdfError> {
    let Some(d) = node.and_then(|n| n.children().find(|c| is_urdf(*c, "dynamics"))) else {
        return Ok(0.0);
    };
    let Some(v) = d.attribute("damping") else {
        return Ok(0.0);
    };
    let damping = scalar(v).ok_or_else(|| {
        cx.invalid(
            Some(d),
            "joint",
            joint,
            format!("<dynamics damping=\"{v}\"> must be one finite number"),
        )
    })?;
    if damping < 0.0 {
        return Err(cx.invalid(
            Some(d),
            "joint",
            joint,
            format!("<dynamics damping=\"{v}\"> must be ≥ 0 N·m·s/rad (N·s/m)"),
        ));
    }
    if *kind == JointKind::Fixed {
        if damping != 0.0 {
            cx.warn(
                d,
                format!(
                    "<dynamics damping> of {} joint `{joint}` is ignored (it has no coordinate to damp)",
                    kind.label()
                ),
            );
        }
        return Ok(0.0);
    }
    Ok(damping)
}

/// The joints between distinct bodies.
fn joints(
    cx: &mut Ctx<'_, '_>,
    robot: &urdf_rs::Robot,
    tree: &Tree<'_, '_, '_>,
) -> Result<Vec<ModelJoint>, UrdfError> {
    let mut out = Vec::new();
    let mut actuator_limits = Vec::new();
    for j in &robot.joints {
        let node = tree.joint_nodes.get(&j.name).copied();
        let (Some(parent), Some(child)) = (tree.body_of.get(&j.parent.link), tree.body_of.get(&j.child.link))
        else {
            continue;
        };
        let axis = || -> Result<[f64; 3], UrdfError> {
            let a = DVec3::from_array(j.axis.xyz.0);
            if !a.is_finite() || a.length() < 1e-12 {
                return Err(cx.invalid(
                    node,
                    "joint",
                    &j.name,
                    format!("<axis xyz> {:?} is not a direction", j.axis.xyz.0),
                ));
            }
            Ok(a.normalize().to_array())
        };
        let limit_node = node.and_then(|n| n.children().find(|c| is_urdf(*c, "limit")));
        if let Some(l) = limit_node
            && ["effort", "velocity"]
                .iter()
                .any(|a| l.attribute(*a).and_then(scalar).is_some_and(|x| x != 0.0))
        {
            actuator_limits.push(j.name.clone());
        }
        let limits = |kind: &str| -> Result<Option<[f64; 2]>, UrdfError> {
            let Some(l) = limit_node else {
                return Ok(None);
            };
            let lo = limit_attr(cx, l, "lower", &j.name)?;
            let hi = limit_attr(cx, l, "upper", &j.name)?;
            if let (Some(a), Some(b)) = (lo, hi)
                && a > b
            {
                return Err(cx.invalid(
                    Some(l),
                    "joint",
                    &j.name,
                    format!("{kind} limits: lower {a} > upper {b}"),
                ));
            }
            Ok(match (lo, hi) {
                (None, None) => None,
                (a, b) => Some([a.unwrap_or(f64::NEG_INFINITY), b.unwrap_or(f64::INFINITY)]),
            })
        };
        let kind = match j.joint_type {
            JointType::Floating | JointType::Planar => continue,
            JointType::Fixed => JointKind::Fixed,
            JointType::Continuous => JointKind::Revolute {
                axis: axis()?,
                limits: None,
            },
            JointType::Revolute => JointKind::Revolute {
                axis: axis()?,
                limits: limits("revolute")?,
            },
            JointType::Prismatic => JointKind::Prismatic {
                axis: axis()?,
                limits: limits("prismatic")?,
            },
            JointType::Spherical => JointKind::Spherical,
        };
        if matches!(j.joint_type, JointType::Revolute | JointType::Prismatic)
            && limit_node.is_none()
            && let Some(n) = node
        {
            cx.warn(
                n,
                format!(
                    "joint `{}` has no <limit> (URDF requires one): treated as unlimited",
                    j.name
                ),
            );
        }
        if parent == child {
            if kind == JointKind::Fixed {
                continue;
            }
            return Err(cx.invalid(
                node,
                "joint",
                &j.name,
                format!(
                    "links `{}` and `{}` are both part of body `{parent}` (welded by fixed joints to it)",
                    j.parent.link, j.child.link
                ),
            ));
        }
        if kind == JointKind::Fixed && tree.fixed_bodies.contains(&j.child.link) && parent == "ground" {
            continue;
        }
        let damping = joint_damping(cx, node, &j.name, &kind)?;
        let origin = pose_from_xyz_rpy(j.origin.xyz.0, j.origin.rpy.0);
        out.push(ModelJoint {
            name: j.name.clone(),
            kind,
            parent: parent.clone(),
            child: child.clone(),
            parent_from_joint: ModelPose::from_pose(&(tree.body_from_link(&j.parent.link) * origin)),
            child_from_joint: ModelPose::from_pose(&tree.body_from_link(&j.child.link)),
            damping,
            spring: None,
            source: node.map_or_else(|| cx.origin.to_owned(), |n| cx.source(n)),
        });
    }
    if !actuator_limits.is_empty() {
        cx.warn_here(format!(
            "effort and velocity limits are ignored (bushkit has no actuators): joints {}",
            actuator_limits
                .iter()
                .map(|n| format!("`{n}`"))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    Ok(out)
}
