//! `World::step` gives the same bits whichever batch kernel runs (scalar, SSE2, AVX): the
//! kernels perform the scalar evaluation's IEEE operations in its order (ADR 0004, ADR 0007).
//! One test in this binary, so that nothing else switches the process-wide kernel meanwhile.

use bushkit_core::rapier::prelude::*;
use bushkit_core::testing::Rng;
use bushkit_core::{BushingBuilder, Kernel, LinearSpringBuilder, World, WorldOptions, select_kernel};
use nalgebra::Matrix6;

/// A chain of 10 bodies on diagonal bushings (half with rotated frames, small deflections: the
/// kernels' branch) with a full-K bushing (scalar path) and springs, under gravity.
fn chain(seed: u64) -> World {
    let mut rng = Rng(seed);
    let mut w = World::new(WorldOptions {
        dt: 2e-4,
        gravity: Vector::new(0.0, -9.81, 0.0),
        ..Default::default()
    });
    let mut bodies = vec![w.ground()];
    for i in 0..10 {
        let h = w
            .insert_body(
                &format!("b{i}"),
                RigidBodyBuilder::dynamic()
                    .pose(Pose::from_parts(
                        Vector::new(0.0, 0.05 * (i + 1) as f64, 0.0) + rng.vec(0.002),
                        rng.rot(0.02),
                    ))
                    .linvel(rng.vec(0.1))
                    .angvel(rng.vec(0.2))
                    .additional_mass_properties(MassProperties::new(
                        rng.vec(0.005),
                        1.0,
                        Vector::new(0.01, 0.02, 0.015),
                    )),
            )
            .expect("unique name");
        bodies.push(h);
    }
    for i in 0..10 {
        let mut k = Matrix6::from_diagonal(&[2e4, 4e4, 2e4, 50.0, 60.0, 50.0].into());
        if i == 4 {
            k[(0, 4)] = 10.0;
            k[(4, 0)] = 10.0;
        }
        let r = if i % 2 == 0 {
            rng.rot(0.1)
        } else {
            Rotation::IDENTITY
        };
        let b = BushingBuilder::new(Some(bodies[i]), Some(bodies[i + 1]))
            .name(format!("bushing{i}"))
            .frame_a(Pose::from_parts(Vector::new(0.0, 0.025, 0.0), r))
            .frame_c(Pose::from_parts(Vector::new(0.0, -0.025, 0.0), r))
            .stiffness(k)
            .damping(Matrix6::from_diagonal(
                &[20.0, 20.0, 20.0, 0.05, 0.05, 0.05].into(),
            ))
            .build()
            .expect("valid bushing");
        w.bushings.insert(b);
    }
    for i in 1..8 {
        let s = LinearSpringBuilder::new(Some(bodies[i]), Some(bodies[i + 2]))
            .name(format!("spring{i}"))
            .point_a(Vector::new(0.01, 0.0, 0.0))
            .point_b(Vector::new(0.01, 0.0, 0.0))
            .stiffness(500.0)
            .damping(2.0)
            .free_length(0.09)
            .build()
            .expect("valid spring");
        w.springs.insert(s);
    }
    w
}

/// Every body's pose and velocities after `steps` steps, as bits.
fn run(kernel: Kernel, steps: usize) -> Vec<u64> {
    assert!(select_kernel(kernel), "{kernel:?} unavailable");
    assert_eq!(bushkit_core::kernel(), kernel);
    let mut w = chain(0x5eed);
    for _ in 0..steps {
        w.step().expect("stable step");
    }
    let mut bits = Vec::new();
    for (_, rb) in w.physics.bodies.iter() {
        let p = rb.position();
        let q = p.rotation;
        for x in p.translation.to_array().into_iter().chain([q.x, q.y, q.z, q.w]) {
            bits.push(x.to_bits());
        }
        for x in rb.linvel().to_array().into_iter().chain(rb.angvel().to_array()) {
            bits.push(x.to_bits());
        }
    }
    bits
}

/// FNV-1a over the numbers' bits.
fn fingerprint(bits: &[u64]) -> u64 {
    bits.iter().fold(0xcbf2_9ce4_8422_2325, |h, &x| {
        x.to_le_bytes()
            .iter()
            .fold(h, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
    })
}

/// The fingerprint of the 2000-step result, recorded before the step's own work was reworked
/// (issue 18): a change of the order of operations anywhere in `apply_forces` (the kernels, the
/// wrench sums per body, the state read) changes it. Recorded on x86-64 Linux; rapier's use of
/// the platform's `sin`/`cos` could change it elsewhere.
const FINGERPRINT_2000: u64 = 0x8133_fa78_3f6d_aa83;

#[test]
fn every_kernel_steps_the_same_bits() {
    let steps = 2000;
    let scalar = run(Kernel::Scalar, steps);
    println!("fingerprint of {steps} steps: {:#018x}", fingerprint(&scalar));
    #[cfg(all(target_arch = "x86_64", target_os = "linux"))]
    assert_eq!(fingerprint(&scalar), FINGERPRINT_2000, "the step's bits changed");
    // The chain moved (the comparison is not of a model at rest).
    let start = run(Kernel::Scalar, 0);
    assert_ne!(scalar, start);
    let mut kernels = vec![];
    if Kernel::Sse2.available() {
        kernels.push(Kernel::Sse2);
    }
    if Kernel::Avx.available() {
        kernels.push(Kernel::Avx);
    }
    #[cfg(target_arch = "x86_64")]
    assert!(kernels.contains(&Kernel::Sse2));
    for k in kernels {
        let got = run(k, steps);
        let differ = got.iter().zip(&scalar).filter(|(a, b)| a != b).count();
        assert_eq!(
            differ,
            0,
            "{k:?}: {differ} of {} numbers differ from scalar",
            scalar.len()
        );
    }
}
