//! [`Model`] → [`bushkit_core::World`], and the way back (a world's current state as a model).

use bushkit_core::{
    BushingBuilder, BushingHandle, CoreError, ElementHandle, ForceElement, LinearSpringBuilder,
    LinearSpringHandle, World, WorldOptions,
};
use nalgebra::Matrix6;
use rapier3d_f64::glamx::glam::DVec3;
use rapier3d_f64::prelude::{
    ColliderBuilder, ImpulseJointHandle, LockedAxes, MassProperties, RigidBodyBuilder, RigidBodyHandle,
};

use crate::error::ModelError;
use crate::model::{Model, ModelBody, ModelBushing, ModelShape, ModelSpring};
use crate::names::suggest;
use crate::pose::{ModelPose, mat3_from_rows, mat3_rows};

/// Name → handle maps of a built world, in model order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Handles {
    /// Bodies (the ground is `World::ground()` and is not listed).
    pub bodies: Vec<(String, RigidBodyHandle)>,
    /// Bushings.
    pub bushings: Vec<(String, BushingHandle)>,
    /// Springs.
    pub springs: Vec<(String, LinearSpringHandle)>,
    /// Joints (rapier impulse joints in `world.physics.impulse_joints`).
    pub joints: Vec<(String, ImpulseJointHandle)>,
    /// The force elements of joint springs and dampers, by joint name (in `world.custom`, see
    /// [`JointSpringElement`](crate::JointSpringElement)).
    pub joint_springs: Vec<(String, ElementHandle<Box<dyn ForceElement>>)>,
}

impl Handles {
    /// A body's handle (`"ground"` is not listed: use `World::ground()`).
    #[must_use]
    pub fn body(&self, name: &str) -> Option<RigidBodyHandle> {
        self.bodies.iter().find(|(n, _)| n == name).map(|(_, h)| *h)
    }

    /// A bushing's handle.
    #[must_use]
    pub fn bushing(&self, name: &str) -> Option<BushingHandle> {
        self.bushings.iter().find(|(n, _)| n == name).map(|(_, h)| *h)
    }

    /// A spring's handle.
    #[must_use]
    pub fn spring(&self, name: &str) -> Option<LinearSpringHandle> {
        self.springs.iter().find(|(n, _)| n == name).map(|(_, h)| *h)
    }

    /// A joint's handle.
    #[must_use]
    pub fn joint(&self, name: &str) -> Option<ImpulseJointHandle> {
        self.joints.iter().find(|(n, _)| n == name).map(|(_, h)| *h)
    }
}

/// A built world and its name maps.
pub struct Built {
    /// The world: rapier bodies with explicit mass properties, bushings, springs.
    pub world: World,
    /// Names → handles.
    pub handles: Handles,
}

fn core_error(source: &str, what: &'static str, name: &str, error: CoreError) -> ModelError {
    ModelError::Core {
        location: source.to_owned(),
        what,
        name: name.to_owned(),
        error: Box::new(error),
    }
}

fn matrix(rows: &[[f64; 6]; 6]) -> Matrix6<f64> {
    Matrix6::from_fn(|i, j| rows[i][j])
}

impl Model {
    /// Builds a world with default options (`WorldOptions::default()`, whose `dt` the caller
    /// sets later with `World::set_dt`) and this model's gravity.
    ///
    /// # Errors
    /// If the core rejects an element (it should not: the model was validated).
    pub fn build(&self) -> Result<Built, ModelError> {
        self.build_with(WorldOptions::default())
    }

    /// Builds a world with `options`; gravity always comes from the model (set
    /// [`Model::gravity`] to zero before building to simulate without it).
    ///
    /// Bodies are dynamic (fixed if `fixed`), never sleep, carry their mass properties
    /// explicitly and have no collider unless `collider` is set (then with density 0, so the
    /// mass stays exact). The ground is `World::ground()`. Joints become rapier impulse joints
    /// ([`crate::ModelJoint::to_rapier`]); a joint's spring and damper become a
    /// [`JointSpringElement`](crate::JointSpringElement) in `world.custom`
    /// ([`crate::ModelJoint::spring_element`]).
    ///
    /// # Errors
    /// If the core rejects a body or an element, located at its definition; a spring or damping
    /// on a fixed joint or a spring on a ball joint, naming the joint.
    pub fn build_with(&self, options: WorldOptions) -> Result<Built, ModelError> {
        self.validate_joints()?;
        let mut world = World::new(WorldOptions {
            gravity: DVec3::from_array(self.gravity),
            ..options
        });
        let mut handles = Handles::default();
        for b in &self.bodies {
            let mp = MassProperties::with_inertia_matrix(
                DVec3::from_array(b.com),
                b.mass,
                mat3_from_rows(&b.inertia),
            );
            let mut rb = if b.fixed {
                RigidBodyBuilder::fixed()
            } else {
                RigidBodyBuilder::dynamic()
            }
            .pose(b.assembly_from_body.to_pose())
            .additional_mass_properties(mp);
            if b.lock_rotations {
                rb = rb.lock_rotations();
            }
            let h = world
                .insert_body(&b.name, rb)
                .map_err(|e| core_error(&b.source, "body", &b.name, e))?;
            if b.collider
                && let Some(shape) = &b.shape
            {
                let cb = match *shape {
                    ModelShape::Ball { radius } => ColliderBuilder::ball(radius),
                    ModelShape::Cuboid { half_extents: e } => ColliderBuilder::cuboid(e[0], e[1], e[2]),
                    ModelShape::Capsule { half_height, radius } => {
                        ColliderBuilder::capsule_y(half_height, radius)
                    }
                    ModelShape::Cylinder { half_height, radius } => {
                        ColliderBuilder::cylinder(half_height, radius)
                    }
                };
                let physics = &mut world.physics;
                physics
                    .colliders
                    .insert_with_parent(cb.density(0.0), h, &mut physics.bodies);
            }
            handles.bodies.push((b.name.clone(), h));
        }
        let ground = world.ground();
        let handle = |body: &str, what: &'static str, name: &str, source: &str| {
            if body == "ground" {
                return Ok(ground);
            }
            handles.body(body).ok_or_else(|| ModelError::UnknownBody {
                location: source.to_owned(),
                what,
                name: name.to_owned(),
                body: body.to_owned(),
                hint: suggest(body, handles.bodies.iter().map(|(n, _)| n.as_str())),
            })
        };
        let mut bushings = Vec::with_capacity(self.bushings.len());
        for b in &self.bushings {
            let ha = handle(&b.body_a, "bushing", &b.name, &b.source)?;
            let hc = handle(&b.body_c, "bushing", &b.name, &b.source)?;
            let bushing = BushingBuilder::new(Some(ha), Some(hc))
                .name(b.name.clone())
                .frame_a(b.body_a_from_frame_a.to_pose())
                .frame_c(b.body_c_from_frame_c.to_pose())
                .stiffness(matrix(&b.stiffness))
                .damping(matrix(&b.damping))
                .preload(b.preload)
                .rest_offset(b.rest)
                .build()
                .map_err(|e| core_error(&b.source, "bushing", &b.name, e))?;
            bushings.push((b.name.clone(), bushing));
        }
        let mut springs = Vec::with_capacity(self.springs.len());
        for s in &self.springs {
            let ha = handle(&s.body_a, "spring", &s.name, &s.source)?;
            let hb = handle(&s.body_b, "spring", &s.name, &s.source)?;
            let spring = LinearSpringBuilder::new(Some(ha), Some(hb))
                .name(s.name.clone())
                .point_a(DVec3::from_array(s.point_a))
                .point_b(DVec3::from_array(s.point_b))
                .stiffness(s.stiffness)
                .damping(s.damping)
                .free_length(s.free_length)
                .build()
                .map_err(|e| core_error(&s.source, "spring", &s.name, e))?;
            springs.push((s.name.clone(), spring));
        }
        let mut joints = Vec::with_capacity(self.joints.len());
        for j in &self.joints {
            let hp = handle(&j.parent, "joint", &j.name, &j.source)?;
            let hc = handle(&j.child, "joint", &j.name, &j.source)?;
            let spring = j.spring_element(hp, hc)?;
            joints.push((j.name.clone(), hp, hc, j.to_rapier(), spring));
        }
        for (name, b) in bushings {
            handles.bushings.push((name, world.bushings.insert(b)));
        }
        for (name, s) in springs {
            handles.springs.push((name, world.springs.insert(s)));
        }
        for (name, hp, hc, joint, spring) in joints {
            let h = world.physics.impulse_joints.insert(hp, hc, joint, true);
            if let Some(e) = spring {
                let e: Box<dyn ForceElement> = Box::new(e);
                handles.joint_springs.push((name.clone(), world.custom.insert(e)));
            }
            handles.joints.push((name, h));
        }
        Ok(Built { world, handles })
    }

    /// The current state of a world as a model: body poses and mass properties as rapier has
    /// them, every bushing's frames, K, C, preload and rest offset, every spring.
    ///
    /// Shapes, tags, axes, inputs, outputs, parameters and joints (rapier keeps joints as
    /// constraints, not as the model's data) are not read from a world; see
    /// [`Model::updated_from_world`] to keep them from a template model.
    ///
    /// # Errors
    /// If a handle is not in the world, or an element is attached to a body that has no name.
    pub fn from_world(world: &World, handles: &Handles) -> Result<Self, ModelError> {
        let origin = "world";
        let missing = |what: &'static str, name: &str| ModelError::NotInWorld {
            what,
            name: name.to_owned(),
        };
        let name_of = |h: Option<RigidBodyHandle>, element: &str| -> Result<String, ModelError> {
            let h = h.unwrap_or_else(|| world.ground());
            if h == world.ground() {
                return Ok("ground".to_owned());
            }
            handles
                .bodies
                .iter()
                .find(|(_, x)| *x == h)
                .map(|(n, _)| n.clone())
                .or_else(|| world.body_name(h).map(str::to_owned))
                .ok_or_else(|| ModelError::UnnamedBody {
                    element: element.to_owned(),
                })
        };
        let mut bodies = Vec::with_capacity(handles.bodies.len());
        for (name, h) in &handles.bodies {
            let rb = world.body(*h).ok_or_else(|| missing("body", name))?;
            let mp = &rb.mass_properties().local_mprops;
            bodies.push(ModelBody {
                name: name.clone(),
                assembly_from_body: ModelPose::from_pose(rb.position()),
                mass: mp.mass(),
                com: mp.local_com.to_array(),
                inertia: mat3_rows(&mp.reconstruct_inertia_matrix()),
                lock_rotations: rb.locked_axes().contains(LockedAxes::ROTATION_LOCKED),
                fixed: rb.is_fixed(),
                shape: None,
                collider: false,
                tags: Vec::new(),
                source: origin.to_owned(),
            });
        }
        let rows = |m: &Matrix6<f64>| -> [[f64; 6]; 6] {
            std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
        };
        let mut bushings = Vec::with_capacity(handles.bushings.len());
        for (name, h) in &handles.bushings {
            let b = world.bushings.get(*h).ok_or_else(|| missing("bushing", name))?;
            bushings.push(ModelBushing {
                name: name.clone(),
                body_a: name_of(b.body_a(), name)?,
                body_c: name_of(b.body_c(), name)?,
                body_a_from_frame_a: ModelPose::from_pose(&b.frame_a()),
                body_c_from_frame_c: ModelPose::from_pose(&b.frame_c()),
                stiffness: rows(b.stiffness()),
                damping: rows(b.damping()),
                preload: b.preload(),
                rest: b.rest_offset(),
                source: origin.to_owned(),
            });
        }
        let mut springs = Vec::with_capacity(handles.springs.len());
        for (name, h) in &handles.springs {
            let s = world.springs.get(*h).ok_or_else(|| missing("spring", name))?;
            springs.push(ModelSpring {
                name: name.clone(),
                body_a: name_of(s.body_a(), name)?,
                point_a: s.point_a().to_array(),
                body_b: name_of(s.body_b(), name)?,
                point_b: s.point_b().to_array(),
                stiffness: s.stiffness(),
                damping: s.damping(),
                free_length: s.free_length(),
                source: origin.to_owned(),
            });
        }
        Ok(Self {
            name: origin.to_owned(),
            gravity: world.physics.gravity.to_array(),
            parameters: Vec::new(),
            bodies,
            bushings,
            springs,
            inputs: Vec::new(),
            outputs: Vec::new(),
            joints: Vec::new(),
            axes: None,
        })
    }

    /// This model with the world's current state ([`Model::from_world`]) written into it; names,
    /// shapes, colliders, tags, sources, parameters, inputs, outputs, joints and axes are kept.
    ///
    /// # Errors
    /// As [`Model::from_world`].
    pub fn updated_from_world(&self, world: &World, handles: &Handles) -> Result<Self, ModelError> {
        let mut m = Self::from_world(world, handles)?;
        for b in &mut m.bodies {
            if let Some(t) = self.body(&b.name) {
                b.shape = t.shape;
                b.collider = t.collider;
                b.tags.clone_from(&t.tags);
                b.source.clone_from(&t.source);
            }
        }
        for b in &mut m.bushings {
            if let Some(t) = self.bushing(&b.name) {
                b.source.clone_from(&t.source);
            }
        }
        for s in &mut m.springs {
            if let Some(t) = self.spring(&s.name) {
                s.source.clone_from(&t.source);
            }
        }
        m.name.clone_from(&self.name);
        m.parameters.clone_from(&self.parameters);
        m.inputs.clone_from(&self.inputs);
        m.outputs.clone_from(&self.outputs);
        m.joints.clone_from(&self.joints);
        m.axes = self.axes;
        Ok(m)
    }
}
