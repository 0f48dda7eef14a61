//! URDF collision shapes as rapier colliders (joints are the model's: [`bushkit_model::ModelJoint`]).

use bushkit_model::ModelPose;
use rapier3d_f64::geometry::ColliderBuilder;
use rapier3d_f64::glamx::DPose3;
use rapier3d_f64::glamx::glam::DQuat;

/// A URDF geometry, in its own frame (cylinders and capsules along z, as in URDF).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Geometry {
    /// `<box size>`.
    Box {
        /// Half of `size`, m.
        half_extents: [f64; 3],
    },
    /// `<sphere radius>`.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
    /// `<cylinder radius length>` along z.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Half of `length`, m.
        half_length: f64,
    },
    /// `<capsule radius length>` along z (`length` is the cylindrical part, as in Drake).
    Capsule {
        /// Radius, m.
        radius: f64,
        /// Half of `length`, m.
        half_length: f64,
    },
}

/// A collision shape that the model's single `shape` per body cannot hold (an offset or rotated
/// shape, a second shape, a shape on a link merged into another body); [`crate::Imported::build`]
/// adds it as a rapier collider with density 0 (the mass stays the `<inertial>`'s).
#[derive(Clone, Debug, PartialEq)]
pub struct ColliderSpec {
    /// The URDF link it was declared on.
    pub link: String,
    /// The body it is attached to (`"ground"` possible).
    pub body: String,
    /// The shape's frame in the body's frame.
    pub body_from_shape: ModelPose,
    /// The shape.
    pub geometry: Geometry,
}

impl ColliderSpec {
    /// The rapier collider (density 0, positioned relative to its body).
    pub fn to_rapier(&self) -> ColliderBuilder {
        let pose = self.body_from_shape.to_pose();
        // rapier's cylinder is along y; URDF's along z: Rx(π/2) takes y to z.
        let y_to_z = DPose3::from_rotation(DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2));
        let (builder, pose) = match self.geometry {
            Geometry::Box { half_extents: e } => (ColliderBuilder::cuboid(e[0], e[1], e[2]), pose),
            Geometry::Sphere { radius } => (ColliderBuilder::ball(radius), pose),
            Geometry::Cylinder { radius, half_length } => {
                (ColliderBuilder::cylinder(half_length, radius), pose * y_to_z)
            }
            Geometry::Capsule { radius, half_length } => {
                (ColliderBuilder::capsule_z(half_length, radius), pose)
            }
        };
        builder.position(pose).density(0.0)
    }
}
