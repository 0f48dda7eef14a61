//! Shared helpers for the core tests (included with `mod common;`).
#![allow(dead_code, missing_docs)]

use bushkit_core::rapier::prelude::*;
use bushkit_core::{BushingBuilder, World, WorldOptions};
use nalgebra::Matrix6;

pub fn v(x: f64, y: f64, z: f64) -> Vector {
    Vector::new(x, y, z)
}

/// One body, COM at its origin, principal inertia `inertia`, on a bushing to ground at its origin.
pub fn single_body(
    mass: f64,
    inertia: Vector,
    k: [f64; 6],
    c: [f64; 6],
    dt: f64,
) -> (World, RigidBodyHandle) {
    let mut w = World::new(WorldOptions {
        dt,
        ..Default::default()
    });
    let h = w
        .insert_body(
            "body",
            RigidBodyBuilder::dynamic().additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                mass,
                inertia,
            )),
        )
        .expect("insert");
    let g = w.ground();
    let b = BushingBuilder::new(Some(g), Some(h))
        .name("mount")
        .stiffness(Matrix6::from_diagonal(&k.into()))
        .damping(Matrix6::from_diagonal(&c.into()))
        .build()
        .expect("valid bushing");
    w.bushings.insert(b);
    (w, h)
}

#[allow(unused_imports)]
pub use bushkit_core::testing::Rng;
