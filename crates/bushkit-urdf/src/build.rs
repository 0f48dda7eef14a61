//! [`Imported`] → a bushkit [`World`]: the model builds bodies, bushings, springs and joints
//! ([`bushkit_model::Model::build`]); then the extra colliders are added.

use bushkit_core::World;
use bushkit_model::Handles;

use crate::error::UrdfError;
use crate::import::Imported;

impl Imported {
    /// Builds the world: [`bushkit_model::Model::build`] (default `WorldOptions`, the model's
    /// gravity; bodies, bushings, springs, and the joints as rapier impulse joints in
    /// `world.physics.impulse_joints`), then every [`crate::ColliderSpec`] (density 0).
    ///
    /// rapier solves joints as constraints, bushkit's elements are explicit forces: both work
    /// together in `World::step`, whose single solver iteration per step makes joints slightly
    /// soft at large `dt` (see `docs/urdf.md`).
    ///
    /// # Errors
    /// The model's or the core's rejection of a body, element or joint, or a collider naming a
    /// body that is not in the world.
    pub fn build(&self) -> Result<(World, Handles), UrdfError> {
        let built = self.model.build()?;
        let mut world = built.world;
        let handles = built.handles;
        let ground = world.ground();
        for c in &self.colliders {
            let h = if c.body == "ground" {
                Some(ground)
            } else {
                handles.body(&c.body)
            }
            .ok_or_else(|| UrdfError::JointBody {
                joint: format!("collider of link {}", c.link),
                body: c.body.clone(),
            })?;
            let physics = &mut world.physics;
            physics
                .colliders
                .insert_with_parent(c.to_rapier(), h, &mut physics.bodies);
        }
        Ok((world, handles))
    }
}
