//! Joints of a model: what they leave free, their limits, springs and dampers, and their
//! rapier impulse joints.

use bushkit_core::{
    BodyState, Bushing, BushingBuilder, CoreError, ForceElement, PairJacobians, PairWrench, StiffnessBound,
};
use nalgebra::Matrix6;
use rapier3d_f64::dynamics::{
    FixedJointBuilder, GenericJoint, PrismaticJointBuilder, RevoluteJointBuilder, RigidBodyHandle,
    SphericalJointBuilder,
};
use rapier3d_f64::glamx::DPose3;
use rapier3d_f64::glamx::glam::{DQuat, DVec3};
use serde::{Deserialize, Serialize};

use crate::error::ModelError;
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
    /// `spring` become a separate force element, [`ModelJoint::spring_element`], which
    /// [`Model::build`](crate::Model::build) adds to the world.
    #[must_use]
    pub fn to_rapier(&self) -> GenericJoint {
        let (f1, f2) = self.axis_frames();
        match self.kind {
            JointKind::Fixed => FixedJointBuilder::new()
                .local_frame1(f1)
                .local_frame2(f2)
                .contacts_enabled(false)
                .build()
                .into(),
            JointKind::Revolute { limits, .. } => {
                let mut b = RevoluteJointBuilder::new(DVec3::X).contacts_enabled(false);
                if let Some(l) = limits {
                    b = b.limits(finite_limits(l));
                }
                let mut j = b.build();
                j.data.set_local_frame1(f1).set_local_frame2(f2);
                j.into()
            }
            JointKind::Prismatic { limits, .. } => {
                let mut b = PrismaticJointBuilder::new(DVec3::X).contacts_enabled(false);
                if let Some(l) = limits {
                    b = b.limits(finite_limits(l));
                }
                let mut j = b.build();
                j.data.set_local_frame1(f1).set_local_frame2(f2);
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

    /// The rapier joint's two local frames: J in the parent's and in the child's frame, each
    /// turned so that its X axis is the joint axis (revolute, prismatic; J itself otherwise).
    #[must_use]
    pub fn axis_frames(&self) -> (DPose3, DPose3) {
        let f1 = self.parent_from_joint.to_pose();
        let f2 = self.child_from_joint.to_pose();
        match self.kind {
            JointKind::Revolute { axis, .. } | JointKind::Prismatic { axis, .. } => {
                let r = DPose3::from_rotation(DQuat::from_rotation_arc(DVec3::X, DVec3::from_array(axis)));
                (f1 * r, f2 * r)
            }
            JointKind::Fixed | JointKind::Spherical => (f1, f2),
        }
    }

    /// The force element of this joint's spring and damper, between `parent` and `child` (the
    /// world's handles of the two bodies), or `None` when the joint has neither (no spring and
    /// zero damping). See [`JointSpringElement`] for what it is.
    ///
    /// # Errors
    /// [`ModelError::Core`] naming the joint (an `InvalidParameter` of the core) when a fixed
    /// joint has a spring or damping, a ball joint has a spring (neither has one coordinate to act
    /// on; a ball joint's damping is the isotropic rotational damper of [`JointSpringElement`]),
    /// or when the stiffness or damping is negative or not finite.
    pub fn spring_element(
        &self,
        parent: RigidBodyHandle,
        child: RigidBodyHandle,
    ) -> Result<Option<JointSpringElement>, ModelError> {
        let invalid = |reason: String| ModelError::Core {
            location: self.source.clone(),
            what: "joint",
            name: self.name.clone(),
            error: Box::new(CoreError::InvalidParameter {
                element: self.name.clone(),
                reason,
            }),
        };
        if self.spring.is_none() && self.damping == 0.0 {
            return Ok(None);
        }
        let (f1, f2) = self.axis_frames();
        let (k, reference) = self.spring.map_or((0.0, 0.0), |s| (s.stiffness, s.reference));
        for (what, v) in [
            ("stiffness", k),
            ("reference", reference),
            ("damping", self.damping),
        ] {
            if !v.is_finite() {
                return Err(invalid(format!("joint spring {what} {v} is not finite")));
            }
        }
        // The components of the bushing the joint drives, and frame A at the reference: the one
        // coordinate of a revolute (rx) or prismatic (x) joint, the three rotations of a ball
        // joint's damper (it has no spring: JointSpring is one scalar coordinate).
        let (components, frame_a): (&[usize], DPose3) = match self.kind {
            JointKind::Revolute { .. } => (
                &[3],
                f1 * DPose3::from_rotation(DQuat::from_rotation_x(reference)),
            ),
            JointKind::Prismatic { .. } => (&[0], f1 * DPose3::from_translation(DVec3::X * reference)),
            JointKind::Spherical if self.spring.is_none() => (&[3, 4, 5], f1),
            JointKind::Fixed | JointKind::Spherical => {
                let what = if self.kind == JointKind::Fixed {
                    "a fixed joint has no coordinate for a spring or damper"
                } else {
                    "a ball joint has no single coordinate for a spring (its damping is isotropic)"
                };
                return Err(invalid(format!(
                    "{what} (stiffness {k}, damping {}); use a bushing between the two bodies instead",
                    self.damping
                )));
            }
        };
        let one = |x: f64| {
            let mut m = Matrix6::zeros();
            for &i in components {
                m[(i, i)] = x;
            }
            m
        };
        let bushing = BushingBuilder::new(Some(parent), Some(child))
            .name(self.name.clone())
            .frame_a(frame_a)
            .frame_c(f2)
            .stiffness(one(k))
            .damping(one(self.damping))
            .build()
            .map_err(|e| ModelError::Core {
                location: self.source.clone(),
                what: "joint",
                name: self.name.clone(),
                error: Box::new(e),
            })?;
        Ok(Some(JointSpringElement {
            joint: self.name.clone(),
            bushing,
        }))
    }
}

/// The kind label ([`ForceElement::kind`]) of a [`JointSpringElement`].
pub const JOINT_SPRING_KIND: &str = "joint spring";

/// A joint's spring and damper as a force element: `τ = −k·(q − reference) − c·q̇` on the
/// joint coordinate q (N·m about the axis for a revolute joint, N along it for a prismatic one),
/// applied equal and opposite to the joint's two bodies.
///
/// It is a [`Bushing`] whose frames are the joint's frames ([`ModelJoint::axis_frames`], X along
/// the axis) with K and C nonzero only in the component of the coordinate (`rx` for revolute,
/// `x` for prismatic); frame A on the parent is turned about X by the reference angle (moved
/// along X by the reference length), so the bushing is relaxed at q = reference. The bushing's
/// wrench and exact Jacobians are then the spring's, in the time domain and in a linearization
/// alike (one source of physics).
///
/// For a revolute joint the bushing's rotation is `R_AC = exp((q − reference)·X)`, whose rotation
/// vector is exactly `(q − reference)·X` for |q − reference| < π: the torque is exactly linear up
/// to half a turn from the reference. Past it the rotation vector wraps (to `q − reference − 2π`,
/// see the bushing's §4), so the spring pulls the short way round: there is no turn counting.
/// For a prismatic joint the translation is exactly `(q − reference, 0, 0)` at any q.
///
/// A ball joint has no spring (its [`JointSpring`] would be one scalar coordinate); its damping
/// `c` is the bushing between the two joint frames with K = 0 and C = c·I on the three rotations
/// `(rx, ry, rz)`, Drake's reading of `<dynamics><damping>` on a ball joint (its `BallRpyJoint`
/// damping, `τ = −c·ω` with ω the angular velocity of the child's joint frame relative to the
/// parent's). The bushing's couple on the child is `−c·J_l⁻ᵀ(θ)·J_l⁻¹(θ)·w` (bushing §5–6, θ the
/// joint's rotation vector, w the relative angular velocity): exactly `−c·w` when the joint is
/// at its zero rotation (the two frames aligned, as in a linearization about the file's pose) or
/// when w is along θ, and `−c·w·(1 + O(|θ|²))` otherwise (J_lᵀJ_l = I + O(|θ|²)); it dissipates
/// `c·|J_l⁻¹w|² ≥ 0` at any rotation.
///
/// Its [`kind`](ForceElement::kind) is [`JOINT_SPRING_KIND`], its name the joint's; it lives in
/// the world's custom set (`World::custom`), so [`Model::from_world`](crate::Model::from_world)
/// does not read it back as a bushing, while the stability estimate counts it like any element.
#[derive(Clone, Debug, PartialEq)]
pub struct JointSpringElement {
    joint: String,
    bushing: Bushing,
}

impl JointSpringElement {
    /// The joint's name.
    #[must_use]
    pub fn joint(&self) -> &str {
        &self.joint
    }

    /// The bushing that carries the spring and damper.
    #[must_use]
    pub fn bushing(&self) -> &Bushing {
        &self.bushing
    }
}

impl ForceElement for JointSpringElement {
    fn name(&self) -> &str {
        self.bushing.name()
    }
    fn bodies(&self) -> [Option<RigidBodyHandle>; 2] {
        self.bushing.bodies()
    }
    fn wrench(&self, a: &BodyState, b: &BodyState) -> PairWrench {
        self.bushing.wrench(a, b)
    }
    fn potential_energy(&self, a: &BodyState, b: &BodyState) -> f64 {
        self.bushing.potential_energy(a, b)
    }
    fn dissipated_power(&self, a: &BodyState, b: &BodyState) -> f64 {
        self.bushing.dissipated_power(a, b)
    }
    fn jacobians(&self, a: &BodyState, b: &BodyState) -> PairJacobians {
        self.bushing.jacobians(a, b)
    }
    fn stiffness_bound(&self, a: &BodyState, b: &BodyState) -> (StiffnessBound, [f64; 2]) {
        self.bushing.stiffness_bound(a, b)
    }
    fn attachment_points(&self, a: &BodyState, b: &BodyState) -> [rapier3d_f64::math::Vector; 2] {
        self.bushing.attachment_points(a, b)
    }
    fn kind(&self) -> &'static str {
        JOINT_SPRING_KIND
    }
}
