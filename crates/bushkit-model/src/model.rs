//! The fully resolved model: numbers only, every name checked, every rule applied.
//!
//! A [`Model`] is what both front ends produce (the RON assembly format of `bushkit-assembly`,
//! URDF and SDFormat of `bushkit-urdf`) and what [`Model::build`] turns into a
//! [`bushkit_core::World`]. It serializes to JSON (the "fully resolved model" export). SI units
//! throughout.

use nalgebra::{Matrix3, Matrix6};
use serde::{Deserialize, Serialize};

use crate::error::ModelError;
use crate::joint::ModelJoint;
use crate::pose::ModelPose;

/// A resolved rigid body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelBody {
    /// Unique name (prefixed if it comes from an include).
    pub name: String,
    /// `assembly_from_body` (the assembly frame is rapier's world frame).
    pub assembly_from_body: ModelPose,
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in the body frame, m.
    pub com: [f64; 3],
    /// Inertia tensor about the centre of mass, body axes, kg·m² (rows).
    pub inertia: [[f64; 3]; 3],
    /// Translation only.
    pub lock_rotations: bool,
    /// Fixed in the assembly frame.
    pub fixed: bool,
    /// Visual shape.
    pub shape: Option<ModelShape>,
    /// Whether `shape` is also a collider.
    pub collider: bool,
    /// Tags declared in the model file (e.g. the region a body belongs to); analyses group
    /// bodies by them, never by their names.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub tags: Vec<String>,
    /// Where it is defined (`file:line:col`).
    pub source: String,
}

impl ModelBody {
    /// The inertia tensor as a nalgebra matrix.
    #[must_use]
    pub fn inertia_matrix(&self) -> Matrix3<f64> {
        Matrix3::from_fn(|i, j| self.inertia[i][j])
    }
}

/// A resolved shape (m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum ModelShape {
    /// Sphere.
    Ball {
        /// Radius, m.
        radius: f64,
    },
    /// Box.
    Cuboid {
        /// Half extents, m.
        half_extents: [f64; 3],
    },
    /// Capsule along y.
    Capsule {
        /// Half height, m.
        half_height: f64,
        /// Radius, m.
        radius: f64,
    },
    /// Cylinder along y.
    Cylinder {
        /// Half height, m.
        half_height: f64,
        /// Radius, m.
        radius: f64,
    },
}

/// A resolved bushing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelBushing {
    /// Unique element name.
    pub name: String,
    /// Body of frame A (`"ground"` for the ground).
    pub body_a: String,
    /// Body of frame C.
    pub body_c: String,
    /// Frame A in body a's frame.
    pub body_a_from_frame_a: ModelPose,
    /// Frame C in body c's frame.
    pub body_c_from_frame_c: ModelPose,
    /// K in frame A, (x, y, z, rx, ry, rz), N/m, N/rad, N·m/m, N·m/rad (rows).
    pub stiffness: [[f64; 6]; 6],
    /// C in frame A, N·s/m ... N·m·s/rad (rows).
    pub damping: [[f64; 6]; 6],
    /// Preload, N and N·m in frame A.
    pub preload: [f64; 6],
    /// Neutral deflection, m and rad.
    pub rest: [f64; 6],
    /// Where it is defined (`file:line:col`).
    pub source: String,
}

impl ModelBushing {
    /// K as a nalgebra matrix.
    #[must_use]
    pub fn stiffness_matrix(&self) -> Matrix6<f64> {
        Matrix6::from_fn(|i, j| self.stiffness[i][j])
    }

    /// C as a nalgebra matrix.
    #[must_use]
    pub fn damping_matrix(&self) -> Matrix6<f64> {
        Matrix6::from_fn(|i, j| self.damping[i][j])
    }
}

/// A resolved point spring.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelSpring {
    /// Unique element name.
    pub name: String,
    /// First body.
    pub body_a: String,
    /// Point in body a's frame, m.
    pub point_a: [f64; 3],
    /// Second body.
    pub body_b: String,
    /// Point in body b's frame, m.
    pub point_b: [f64; 3],
    /// Stiffness, N/m.
    pub stiffness: f64,
    /// Damping, N·s/m.
    pub damping: f64,
    /// Free length, m (the rest distance when the file says None).
    pub free_length: f64,
    /// Where it is defined (`file:line:col`).
    pub source: String,
}

/// A resolved input.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelInput {
    /// Input name.
    pub name: String,
    /// Excited body (`"ground"` possible).
    pub body: String,
}

/// A resolved output.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelOutput {
    /// Output name.
    pub name: String,
    /// Measured body.
    pub body: String,
    /// Point in the body frame, m (the centre of mass when the file says None).
    pub point: [f64; 3],
}

/// A parameter and its resolved value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelParameter {
    /// Name (prefixed if it comes from an include).
    pub name: String,
    /// Value.
    pub value: f64,
}

/// A fully resolved assembly.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Model {
    /// Assembly name.
    pub name: String,
    /// Gravity in the assembly frame, m/s².
    pub gravity: [f64; 3],
    /// Every parameter with its value, in definition order.
    pub parameters: Vec<ModelParameter>,
    /// Bodies (the ground is implicit and not listed).
    pub bodies: Vec<ModelBody>,
    /// Bushings.
    pub bushings: Vec<ModelBushing>,
    /// Springs.
    pub springs: Vec<ModelSpring>,
    /// Inputs.
    pub inputs: Vec<ModelInput>,
    /// Outputs.
    pub outputs: Vec<ModelOutput>,
    /// Joints (rapier impulse joints when built).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub joints: Vec<ModelJoint>,
    /// The declared up and forward axes (unit vectors in the assembly frame); `None`: not
    /// declared (analyses then take up opposite to gravity, +y without gravity).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axes: Option<ModelAxes>,
}

/// A model's declared directions, used to name motions (vertical, fore-aft, lateral, roll,
/// pitch, yaw); lateral is `up × forward`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelAxes {
    /// Up, unit vector in the assembly frame.
    pub up: [f64; 3],
    /// Forward, unit vector in the assembly frame, perpendicular to `up`.
    pub forward: [f64; 3],
}

impl Model {
    /// A body by name.
    #[must_use]
    pub fn body(&self, name: &str) -> Option<&ModelBody> {
        self.bodies.iter().find(|b| b.name == name)
    }

    /// A bushing by name.
    #[must_use]
    pub fn bushing(&self, name: &str) -> Option<&ModelBushing> {
        self.bushings.iter().find(|b| b.name == name)
    }

    /// A spring by name.
    #[must_use]
    pub fn spring(&self, name: &str) -> Option<&ModelSpring> {
        self.springs.iter().find(|b| b.name == name)
    }

    /// A parameter's value.
    #[must_use]
    pub fn parameter(&self, name: &str) -> Option<f64> {
        self.parameters.iter().find(|p| p.name == name).map(|p| p.value)
    }

    /// A joint by name.
    #[must_use]
    pub fn joint(&self, name: &str) -> Option<&ModelJoint> {
        self.joints.iter().find(|j| j.name == name)
    }

    /// The names of every body, bushing, spring and joint, for "did you mean" hints.
    pub fn body_names(&self) -> impl Iterator<Item = &str> {
        self.bodies.iter().map(|b| b.name.as_str())
    }

    /// The bodies carrying `tag`, in model order.
    pub fn tagged<'a>(&'a self, tag: &'a str) -> impl Iterator<Item = &'a ModelBody> + 'a {
        self.bodies
            .iter()
            .filter(move |b| b.tags.iter().any(|t| t == tag))
    }

    /// Total mass of the non-fixed bodies, kg.
    #[must_use]
    pub fn total_mass(&self) -> f64 {
        // `Sum` of no floats is −0.0; a model with only fixed bodies carries 0 kg.
        self.bodies
            .iter()
            .filter(|b| !b.fixed)
            .map(|b| b.mass)
            .sum::<f64>()
            + 0.0
    }

    /// The model as pretty JSON.
    ///
    /// # Errors
    /// If a number cannot be written (JSON has no NaN; a resolved model has none).
    pub fn to_json(&self) -> Result<String, ModelError> {
        serde_json::to_string_pretty(self).map_err(|e| ModelError::JsonWrite {
            model: self.name.clone(),
            message: e.to_string(),
        })
    }

    /// A model from its JSON export.
    ///
    /// # Errors
    /// Malformed JSON, with its line and column.
    pub fn from_json(text: &str, origin: &str) -> Result<Self, ModelError> {
        serde_json::from_str(text).map_err(|e| ModelError::JsonRead {
            origin: origin.to_owned(),
            line: e.line(),
            col: e.column(),
            message: e.to_string(),
        })
    }
}

impl Model {
    /// An empty model without gravity.
    #[must_use]
    pub fn new(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            gravity: [0.0; 3],
            parameters: Vec::new(),
            bodies: Vec::new(),
            bushings: Vec::new(),
            springs: Vec::new(),
            inputs: Vec::new(),
            outputs: Vec::new(),
            joints: Vec::new(),
            axes: None,
        }
    }
}

impl ModelBody {
    /// A free body at the origin with its centre of mass at the body origin (mass in kg,
    /// inertia about the centre of mass in kg·m², rows), no shape, no tags.
    #[must_use]
    pub fn new(name: impl Into<String>, mass: f64, inertia: [[f64; 3]; 3]) -> Self {
        Self {
            name: name.into(),
            assembly_from_body: ModelPose::IDENTITY,
            mass,
            com: [0.0; 3],
            inertia,
            lock_rotations: false,
            fixed: false,
            shape: None,
            collider: false,
            tags: Vec::new(),
            source: String::new(),
        }
    }
}

impl ModelBushing {
    /// A bushing with diagonal K (N/m, N·m/rad) and C (N·s/m, N·m·s/rad) in the order
    /// (x, y, z, rx, ry, rz), both frames at the body origins, no preload or rest offset.
    #[must_use]
    pub fn diagonal(
        name: impl Into<String>,
        body_a: impl Into<String>,
        body_c: impl Into<String>,
        stiffness: [f64; 6],
        damping: [f64; 6],
    ) -> Self {
        let diag = |d: [f64; 6]| -> [[f64; 6]; 6] {
            std::array::from_fn(|i| std::array::from_fn(|j| if i == j { d[i] } else { 0.0 }))
        };
        Self {
            name: name.into(),
            body_a: body_a.into(),
            body_c: body_c.into(),
            body_a_from_frame_a: ModelPose::IDENTITY,
            body_c_from_frame_c: ModelPose::IDENTITY,
            stiffness: diag(stiffness),
            damping: diag(damping),
            preload: [0.0; 6],
            rest: [0.0; 6],
            source: String::new(),
        }
    }
}
