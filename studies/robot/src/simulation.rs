//! The simulated robot: the import's world in rapier with servos on its revolute joints, the
//! floor's contact force and the servos' deflection.

use anyhow::{Context, Result};
use bushkit_core::World;
use bushkit_core::rapier::dynamics::{JointAxis, MotorModel, RigidBodyHandle};
use bushkit_urdf::{Handles, Imported};

use crate::DT_S;
use crate::linear::servo;

/// The simulated robot: the import's world with the servos on its joints.
///
/// # Errors
/// The import's build errors, or a joint missing from the world.
pub fn simulation_world(imported: &Imported) -> Result<(World, Handles)> {
    let (mut world, handles) = imported.build()?;
    for (name, h) in &handles.joints {
        let s = servo(name);
        let joint = world
            .physics
            .impulse_joints
            .get_mut(*h, true)
            .with_context(|| format!("joint `{name}`"))?;
        joint
            .data
            .set_motor_model(JointAxis::AngX, MotorModel::ForceBased);
        joint
            .data
            .set_motor_position(JointAxis::AngX, 0.0, s.stiffness, s.damping);
    }
    world.set_dt(DT_S);
    Ok((world, handles))
}

/// Normal force of the floor on the plate \[N\], from the last step's contact impulses.
pub fn floor_force(world: &World, plate: RigidBodyHandle) -> f64 {
    let ground = world.ground();
    let parent = |c| world.physics.colliders.get(c).and_then(|c| c.parent());
    world
        .physics
        .narrow_phase
        .contact_pairs()
        .filter(|p| {
            let (a, b) = (parent(p.collider1), parent(p.collider2));
            (a == Some(plate) && b == Some(ground)) || (a == Some(ground) && b == Some(plate))
        })
        .map(|p| p.total_impulse().z.abs() / world.options().dt)
        .sum()
}

/// Largest deviation of a revolute joint from its commanded angle (zero at the file's pose).
pub fn joint_error(world: &World, imported: &Imported, handles: &Handles) -> f64 {
    let mut worst: f64 = 0.0;
    for j in &imported.model.joints {
        let (Some(p), Some(c)) = (handles.body(&j.parent), handles.body(&j.child)) else {
            continue;
        };
        let (Some(p), Some(c)) = (world.body(p), world.body(c)) else {
            continue;
        };
        let fp = *p.position() * j.parent_from_joint.to_pose();
        let fc = *c.position() * j.child_from_joint.to_pose();
        worst = worst.max((fp.rotation.inverse() * fc.rotation).to_scaled_axis().length());
    }
    worst
}
