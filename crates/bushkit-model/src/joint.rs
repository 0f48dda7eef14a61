//! Joints of a model: what they leave free, their limits, springs and dampers, and their
//! rapier impulse joints.

use rapier3d_f64::dynamics::{
    FixedJointBuilder, GenericJoint, PrismaticJointBuilder, RevoluteJointBuilder, SphericalJointBuilder,
};
use rapier3d_f64::glamx::DPose3;
use rapier3d_f64::glamx::glam::{DQuat, DVec3};
use serde::{Deserialize, Serialize};

use crate::pose::ModelPose;

/// What a joint leaves free. Axes are unit vectors in the joint frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum JointKind {
    /// A weld: nothing is free.
    Fixed,
    /// Rotation about `axis` (URDF `revolute` with limits, `continuous` without).
    Revolute {
        /// Unit axis in the joint frame.
        axis: [f64; 3],
        /// `[lower, upper]` in rad, measured from the pose the file describes; `None` = free.
        limits: Option<[f64; 2]>,
    },
    /// Translation along `axis` (URDF `prismatic`).
    Prismatic {
        /// Unit axis in the joint frame.
        axis: [f64; 3],
        /// `[lower, upper]` in m; `None` = free.
        limits: Option<[f64; 2]>,
    },
    /// Rotation only, about a point (a ball joint: urdf-rs's `spherical`, Drake's `ball`).
    Spherical,
}

impl JointKind {
    /// The kind's name as the formats write it.
    #[must_use]
    pub fn label(&self) -> &'static str {
        match self {
            Self::Fixed => "fixed",
            Self::Revolute { limits: Some(_), .. } => "revolute",
            Self::Revolute { limits: None, .. } => "continuous",
            Self::Prismatic { .. } => "prismatic",
            Self::Spherical => "ball",
        }
    }
}

/// A linear spring on a joint's coordinate: generalized force `−stiffness·(q − reference)`
/// (N/m or N·m/rad; reference in m or rad, measured like the limits).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointSpring {
    /// Stiffness, N/m (prismatic) or N·m/rad (revolute).
    pub stiffness: f64,
    /// Coordinate at which the spring is relaxed, m or rad.
    pub reference: f64,
}

/// A joint between two bodies of the model.
///
/// The joint frame J is the child body's frame when the joint is at zero (URDF's convention):
/// `parent_from_joint` is J in the parent body's frame, `child_from_joint` is J in the child
/// body's frame (the identity unless the child link was merged into a body by fixed joints).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelJoint {
    /// Unique joint name.
    pub name: String,
    /// Its kind, axis and limits.
    pub kind: JointKind,
    /// Parent body (`"ground"` for the ground).
    pub parent: String,
    /// Child body.
    pub child: String,
    /// J in the parent body's frame.
    pub parent_from_joint: ModelPose,
    /// J in the child body's frame.
    pub child_from_joint: ModelPose,
    /// Viscous damping on the joint coordinate, N·s/m or N·m·s/rad (0: none).
    #[serde(default)]
    pub damping: f64,
    /// A spring on the joint coordinate.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spring: Option<JointSpring>,
    /// Where it is defined (`file:line:col`).
    pub source: String,
}

/// Values far beyond any motion, standing in for an infinite limit on one side.
const NO_LIMIT: f64 = 1e9;

fn finite_limits(l: [f64; 2]) -> [f64; 2] {
    [l[0].max(-NO_LIMIT), l[1].min(NO_LIMIT)]
}

impl ModelJoint {
    /// The rapier joint: the typed builder of the kind, then both local frames set in full
    /// (the joint X axis along `axis`) so that the limits count from the file's pose and the two
    /// frames agree about the tangent axes. Contacts between the two bodies are disabled, as in
    /// most robot simulators (adjacent links usually overlap at the joint).
    ///
    /// rapier's impulse joints carry no spring or damper on the coordinate: `damping` and
    /// `spring` are model data for the analyses (and the writers), not part of this joint.
    #[must_use]
    pub fn to_rapier(&self) -> GenericJoint {
        let f1 = self.parent_from_joint.to_pose();
        let f2 = self.child_from_joint.to_pose();
        let along = |axis: [f64; 3]| {
            let r = DQuat::from_rotation_arc(DVec3::X, DVec3::from_array(axis));
            (f1 * DPose3::from_rotation(r), f2 * DPose3::from_rotation(r))
        };
        match self.kind {
            JointKind::Fixed => FixedJointBuilder::new()
                .local_frame1(f1)
                .local_frame2(f2)
                .contacts_enabled(false)
                .build()
                .into(),
            JointKind::Revolute { axis, limits } => {
                let mut b = RevoluteJointBuilder::new(DVec3::X).contacts_enabled(false);
                if let Some(l) = limits {
                    b = b.limits(finite_limits(l));
                }
                let mut j = b.build();
                let (a1, a2) = along(axis);
                j.data.set_local_frame1(a1).set_local_frame2(a2);
                j.into()
            }
            JointKind::Prismatic { axis, limits } => {
                let mut b = PrismaticJointBuilder::new(DVec3::X).contacts_enabled(false);
                if let Some(l) = limits {
                    b = b.limits(finite_limits(l));
                }
                let mut j = b.build();
                let (a1, a2) = along(axis);
                j.data.set_local_frame1(a1).set_local_frame2(a2);
                j.into()
            }
            JointKind::Spherical => SphericalJointBuilder::new()
                .local_frame1(f1)
                .local_frame2(f2)
                .contacts_enabled(false)
                .build()
                .into(),
        }
    }
}
