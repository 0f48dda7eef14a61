//! `World::apply_forces` (compiled element table, batched kernels, fallbacks) puts on every body
//! exactly the sum of its elements' wrenches as `ForceElement::wrench` gives them one by one.

use bushkit_core::rapier::prelude::*;
use bushkit_core::testing::Rng;
use bushkit_core::{
    BodyState, BushingBuilder, ForceElement, LinearSpringBuilder, PairJacobians, PairWrench, StiffnessBound,
    World, WorldOptions, Wrench,
};
use nalgebra::Matrix6;

/// A constant pull between two bodies' origins: a custom element.
struct Pull {
    bodies: [Option<RigidBodyHandle>; 2],
    force: Vector,
}

impl ForceElement for Pull {
    fn name(&self) -> &str {
        "pull"
    }
    fn bodies(&self) -> [Option<RigidBodyHandle>; 2] {
        self.bodies
    }
    fn wrench(&self, a: &BodyState, b: &BodyState) -> PairWrench {
        let (pa, pb) = (a.world_from_body.translation, b.world_from_body.translation);
        PairWrench {
            on_a: Wrench {
                force: self.force,
                torque: (pa - a.world_com()).cross(self.force),
            },
            on_b: Wrench {
                force: -self.force,
                torque: (pb - b.world_com()).cross(-self.force),
            },
        }
    }
    fn potential_energy(&self, _: &BodyState, _: &BodyState) -> f64 {
        0.0
    }
    fn dissipated_power(&self, _: &BodyState, _: &BodyState) -> f64 {
        0.0
    }
    fn jacobians(&self, _: &BodyState, _: &BodyState) -> PairJacobians {
        PairJacobians {
            d_position: bushkit_core::Matrix12::zeros(),
            d_velocity: bushkit_core::Matrix12::zeros(),
        }
    }
    fn stiffness_bound(&self, _: &BodyState, _: &BodyState) -> (StiffnessBound, [f64; 2]) {
        (
            StiffnessBound {
                translational: 0.0,
                rotational: 0.0,
                translational_damping: 0.0,
                rotational_damping: 0.0,
            },
            [0.0, 0.0],
        )
    }
    fn kind(&self) -> &'static str {
        "pull"
    }
    fn attachment_points(&self, a: &BodyState, b: &BodyState) -> [Vector; 2] {
        [a.world_from_body.translation, b.world_from_body.translation]
    }
}

/// 12 bodies at random poses and velocities (some with offset centres of mass), joined by
/// bushings of every kind the evaluation distinguishes — diagonal K and C with and without frame
/// rotations, full K, one rotated past the batched kernel's small-rotation branch — springs (one
/// of zero length) and a custom element.
fn random_world(seed: u64) -> World {
    let mut rng = Rng(seed);
    let mut w = World::new(WorldOptions::default());
    let mut bodies = vec![w.ground()];
    for i in 0..12 {
        let com = if i % 3 == 0 { rng.vec(0.02) } else { Vector::ZERO };
        let h = w
            .insert_body(
                &format!("b{i}"),
                RigidBodyBuilder::dynamic()
                    .pose(Pose::from_parts(rng.vec(0.5), rng.rot(0.3)))
                    .linvel(rng.vec(1.0))
                    .angvel(rng.vec(2.0))
                    .additional_mass_properties(MassProperties::new(com, 1.0, Vector::new(0.01, 0.02, 0.03))),
            )
            .expect("unique name");
        bodies.push(h);
    }
    let diag = |rng: &mut Rng, s: f64| {
        Matrix6::from_diagonal(&std::array::from_fn::<f64, 6, _>(|_| (rng.uniform() + 1.5) * s).into())
    };
    for i in 0..bodies.len() - 1 {
        let (a, c) = (bodies[i], bodies[i + 1]);
        let rotated = i % 2 == 0;
        let frame = |rng: &mut Rng| {
            Pose::from_parts(
                rng.vec(0.05),
                if rotated { rng.rot(0.2) } else { Rotation::IDENTITY },
            )
        };
        let mut k = diag(&mut rng, 1e4);
        if i == 5 {
            // A full, symmetric positive-definite K: the scalar path.
            let coupling = 0.2 * k[(0, 0)].min(k[(4, 4)]);
            k[(0, 4)] = coupling;
            k[(4, 0)] = coupling;
        }
        // Bushing 7 carries a frame rotated by 0.6 rad: beyond the kernel's branch.
        let (fa, fc) = if i == 7 {
            (
                Pose::from_rotation(Rotation::from_rotation_x(0.6)),
                Pose::IDENTITY,
            )
        } else {
            (frame(&mut rng), frame(&mut rng))
        };
        let b = BushingBuilder::new(Some(a), Some(c))
            .name(format!("bushing{i}"))
            .frame_a(fa)
            .frame_c(fc)
            .stiffness(k)
            .damping(diag(&mut rng, 10.0))
            .preload(std::array::from_fn(|_| rng.uniform()))
            .rest_offset(std::array::from_fn(|_| rng.uniform() * 0.01))
            .build()
            .expect("valid bushing");
        w.bushings.insert(b);
    }
    for i in 0..6 {
        let (a, b) = (bodies[1 + i], bodies[12 - i]);
        let s = LinearSpringBuilder::new(Some(a), if i == 0 { Some(a) } else { Some(b) })
            .name(format!("spring{i}"))
            .point_a(Vector::ZERO)
            .point_b(if i == 0 { Vector::ZERO } else { rng.vec(0.05) })
            .stiffness(1e3)
            .damping(5.0)
            .free_length(0.1)
            .build()
            .expect("valid spring");
        w.springs.insert(s);
    }
    w.custom.insert(Box::new(Pull {
        bodies: [Some(bodies[3]), None],
        force: Vector::new(1.0, -2.0, 0.5),
    }));
    w
}

#[test]
fn applied_forces_are_the_sum_of_the_element_wrenches() {
    for seed in [1u64, 0x9e37_79b9, 0xdead_beef] {
        let mut w = random_world(seed);
        w.apply_forces().expect("finite forces");
        let mut expected: std::collections::HashMap<RigidBodyHandle, Wrench> = Default::default();
        for e in w.elements() {
            let [ha, hb] = e.bodies();
            let (sa, sb) = (w.state(ha).expect("state"), w.state(hb).expect("state"));
            let pw = e.wrench(&sa, &sb);
            for (h, wr) in [(ha, pw.on_a), (hb, pw.on_b)] {
                if let Some(h) = h.filter(|h| *h != w.ground()) {
                    let acc = expected.entry(h).or_default();
                    acc.force += wr.force;
                    acc.torque += wr.torque;
                }
            }
        }
        assert_eq!(expected.len(), 12);
        for (h, want) in expected {
            let rb = w.body(h).expect("body");
            let (f, t) = (rb.user_force(), rb.user_torque());
            let scale = want.force.length().max(want.torque.length()).max(1.0);
            let err = (f - want.force).length().max((t - want.torque).length()) / scale;
            assert!(
                err < 1e-12,
                "seed {seed}, {:?}: relative difference {err:e}",
                w.body_name(h)
            );
        }
    }
}
