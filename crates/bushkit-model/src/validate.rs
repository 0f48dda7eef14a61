//! The joint checks every front end shares: each joint on its own (axis, limits, spring,
//! damper, bodies) and the joints together (unique names, one parent joint per body, no loops).

use std::collections::{HashMap, HashSet};

use crate::error::ModelError;
use crate::joint::{JointKind, ModelJoint};
use crate::model::Model;
use crate::names::suggest;

/// How far an axis may be from unit length (the front ends normalize what they read).
const UNIT_TOLERANCE: f64 = 1e-9;

fn defect(j: &ModelJoint, message: impl Into<String>) -> ModelError {
    ModelError::Joint {
        location: j.source.clone(),
        joint: j.name.clone(),
        message: message.into(),
    }
}

impl Model {
    /// Checks the joints, in model order, and returns the first defect as
    /// [`ModelError::Joint`] (or [`ModelError::UnknownBody`]) naming the joint and where it is
    /// defined:
    ///
    /// * a duplicate joint name;
    /// * a parent or child that is not a body of the model (`"ground"` is allowed as the
    ///   parent, not as the child), or a joint between a body and itself;
    /// * a revolute or prismatic axis that is not a finite unit vector (a zero axis);
    /// * limits that are NaN or have lower > upper;
    /// * a spring on a fixed or ball joint (they have no single coordinate), a spring with a
    ///   negative or non-finite stiffness or a non-finite reference;
    /// * a negative or non-finite damping, or damping on a fixed joint (a ball joint's damping is
    ///   an isotropic rotational damper, see [`crate::JointSpringElement`]);
    /// * a body that is the child of two joints;
    /// * a loop of joints (also through the ground): bushkit's joints form a tree, and a loop
    ///   is closed with a bushing instead (as Drake's Strandbeest closes its linkage).
    ///
    /// # Errors
    /// The first defect found.
    pub fn validate_joints(&self) -> Result<(), ModelError> {
        let mut names = HashSet::new();
        for j in &self.joints {
            if !names.insert(j.name.as_str()) {
                return Err(defect(j, "duplicate joint name"));
            }
            self.check_bodies(j)?;
            check_kind(j)?;
        }
        self.check_loops()?;
        let mut parent_joint: HashMap<&str, &ModelJoint> = HashMap::new();
        for j in &self.joints {
            if let Some(other) = parent_joint.insert(j.child.as_str(), j) {
                return Err(defect(
                    j,
                    format!(
                        "body `{}` is already the child of joint `{}` ({}): a body has one parent joint; \
                         connect it with a bushing instead of a second joint",
                        j.child, other.name, other.source
                    ),
                ));
            }
        }
        Ok(())
    }

    fn check_bodies(&self, j: &ModelJoint) -> Result<(), ModelError> {
        let unknown = |body: &str| ModelError::UnknownBody {
            location: j.source.clone(),
            what: "joint",
            name: j.name.clone(),
            body: body.to_owned(),
            hint: suggest(body, self.body_names().chain(std::iter::once("ground"))),
        };
        if j.parent != "ground" && self.body(&j.parent).is_none() {
            return Err(unknown(&j.parent));
        }
        if j.child == "ground" {
            return Err(defect(
                j,
                "the ground cannot be a joint's child (swap parent and child)",
            ));
        }
        if self.body(&j.child).is_none() {
            return Err(unknown(&j.child));
        }
        if j.parent == j.child {
            return Err(defect(
                j,
                format!("parent and child are the same body `{}`", j.child),
            ));
        }
        Ok(())
    }

    /// A loop among the joints, the ground being one node: each joint joins two bodies; a
    /// joint whose bodies are already connected closes a loop, reported with the joints of
    /// the path between them.
    fn check_loops(&self) -> Result<(), ModelError> {
        // Adjacency of the joints seen so far: body -> [(other body, joint)].
        let mut adjacent: HashMap<&str, Vec<(&str, &ModelJoint)>> = HashMap::new();
        for j in &self.joints {
            if let Some(path) = path_between(&adjacent, &j.parent, &j.child) {
                let mut joints: Vec<String> = path.iter().map(|p| format!("`{}`", p.name)).collect();
                joints.push(format!("`{}`", j.name));
                let through = if path
                    .iter()
                    .chain(std::iter::once(&j))
                    .any(|p| p.parent == "ground")
                {
                    " through the ground"
                } else {
                    ""
                };
                return Err(defect(
                    j,
                    format!(
                        "joints {} form a loop{through}: bushkit's joints form a tree; close the loop \
                         with a stiff bushing in place of `{}` (Drake's linear_bushing_rpy, as in its \
                         Strandbeest)",
                        joints.join(", "),
                        j.name
                    ),
                ));
            }
            adjacent.entry(&j.parent).or_default().push((&j.child, j));
            adjacent.entry(&j.child).or_default().push((&j.parent, j));
        }
        Ok(())
    }
}

/// The joints on the path from `from` to `to` in the forest `adjacent`, if they are connected.
fn path_between<'m>(
    adjacent: &HashMap<&'m str, Vec<(&'m str, &'m ModelJoint)>>,
    from: &'m str,
    to: &'m str,
) -> Option<Vec<&'m ModelJoint>> {
    let mut came_by: HashMap<&str, Option<(&str, &ModelJoint)>> = HashMap::new();
    came_by.insert(from, None);
    let mut queue = std::collections::VecDeque::from([from]);
    while let Some(at) = queue.pop_front() {
        if at == to {
            let mut path = Vec::new();
            let mut cur = at;
            while let Some(Some((prev, j))) = came_by.get(cur) {
                path.push(*j);
                cur = prev;
            }
            path.reverse();
            return Some(path);
        }
        for (next, j) in adjacent.get(at).into_iter().flatten() {
            if !came_by.contains_key(next) {
                came_by.insert(next, Some((at, j)));
                queue.push_back(next);
            }
        }
    }
    None
}

fn check_kind(j: &ModelJoint) -> Result<(), ModelError> {
    let (axis, limits) = match j.kind {
        JointKind::Revolute { axis, limits } | JointKind::Prismatic { axis, limits } => (Some(axis), limits),
        JointKind::Fixed | JointKind::Spherical => (None, None),
    };
    if let Some(a) = axis {
        let norm = a.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !norm.is_finite() || a.iter().any(|x| !x.is_finite()) || norm == 0.0 {
            return Err(defect(
                j,
                format!("the axis {a:?} is not a direction (zero or not finite)"),
            ));
        }
        if (norm - 1.0).abs() > UNIT_TOLERANCE {
            return Err(defect(j, format!("the axis {a:?} has length {norm}, not 1")));
        }
    }
    if let Some([lo, hi]) = limits {
        if lo.is_nan() || hi.is_nan() {
            return Err(defect(j, format!("limits [{lo}, {hi}] are not numbers")));
        }
        if lo > hi {
            return Err(defect(j, format!("limits: lower {lo} > upper {hi}")));
        }
    }
    if let Some(s) = j.spring {
        if matches!(j.kind, JointKind::Fixed | JointKind::Spherical) {
            return Err(defect(
                j,
                format!(
                    "a {} joint has no single coordinate for a spring (stiffness {} given); \
                     use a revolute or prismatic joint, or a bushing",
                    j.kind.label(),
                    s.stiffness
                ),
            ));
        }
        if !s.stiffness.is_finite() || s.stiffness < 0.0 {
            return Err(defect(
                j,
                format!("spring stiffness {} must be finite and ≥ 0", s.stiffness),
            ));
        }
        if !s.reference.is_finite() {
            return Err(defect(
                j,
                format!("spring reference {} must be finite", s.reference),
            ));
        }
    }
    if !j.damping.is_finite() || j.damping < 0.0 {
        return Err(defect(j, format!("damping {} must be finite and ≥ 0", j.damping)));
    }
    if j.damping != 0.0 && j.kind == JointKind::Fixed {
        return Err(defect(
            j,
            format!(
                "a fixed joint has no single coordinate for a damper (damping {} given); use a bushing \
                 with damping between the two bodies instead",
                j.damping
            ),
        ));
    }
    Ok(())
}
