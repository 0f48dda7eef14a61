//! The frozen-Jacobian implicit step ([`JacobianRefresh::Frozen`]) against the exact-Jacobian
//! one ([`JacobianRefresh::EveryStep`]) on a nonlinear, rotating model: two free bodies joined by
//! a stiff bushing, spinning about z (so the Jacobians rotate with the bodies) and vibrating.
//!
//! The bound is ADR 0006's local error of the stale Jacobian, evaluated along the frozen run with
//! the 24-direction dual Jacobians (`jacobians_by_dual`, independent of the step's 12-direction
//! ones): a step with the refresh state's `D̃`, `Ẽ` instead of the current `D`, `E` changes the
//! velocity by `e_n = (h/2)·M⁻¹·(δD·Δq + δE·Δq̇)` to first order, where `δD = D − D̃`, `δE = E − Ẽ`
//! and `Δq`, `Δq̇` are the step's position (twist) and velocity increments. The trapezoid carries
//! a velocity perturbation without growth in the energy norm `‖·‖_M` (|λ| = 1 for an undamped
//! linear system), so after `n` steps the runs differ by at most `Σ ‖e_k‖_M` in that norm; the
//! test allows twice that (the centrifugal stiffening and the second-order terms of the
//! linearisation), and asserts that the relative speed of the bodies (invariant under the
//! common rotation, whose phase the two runs need not share) stays within it.

mod common;

use bushkit_core::element::jacobians_by_dual;
use bushkit_core::rapier::prelude::*;
use bushkit_core::world::{Integrator, JacobianRefresh};
use bushkit_core::{BodyState, Bushing, BushingBuilder, World, WorldOptions};
use common::v;
use nalgebra::{Matrix6, SVector};

const M_A: f64 = 1.0;
const M_B: f64 = 0.5;
/// Isotropic inertias: the world inertia does not change with rotation, so `M̃ = M`.
const I_A: f64 = 0.02;
const I_B: f64 = 0.01;
const SPIN: f64 = 3.0;
const ARM: f64 = 0.3;

fn arm_bushing(a: RigidBodyHandle, b: RigidBodyHandle) -> Bushing {
    let k = Matrix6::from_diagonal(&[2e3, 3e3, 2.5e3, 4.0, 5.0, 6.0].into());
    BushingBuilder::new(Some(a), Some(b))
        .name("arm")
        .frame_a(Pose::from_translation(v(ARM, 0.0, 0.0)))
        .stiffness(k)
        .damping(k * 2e-4)
        .build()
        .expect("bushing")
}

fn spinning_pair(refresh: JacobianRefresh, dt: f64) -> (World, RigidBodyHandle, RigidBodyHandle) {
    let mut w = World::new(WorldOptions {
        dt,
        integrator: Integrator::Implicit,
        jacobian_refresh: refresh,
        ..Default::default()
    });
    // The pair spins about its common centre of mass; B starts 2 mm off its rest radius and
    // 1 mm out of plane, so the bushing vibrates while it turns.
    let c = ARM * M_B / (M_A + M_B);
    let (xa, xb) = (-c, ARM - c + 2e-3);
    let a = w
        .insert_body(
            "a",
            RigidBodyBuilder::dynamic()
                .translation(v(xa, 0.0, 0.0))
                .linvel(v(0.0, SPIN * xa, 0.0))
                .angvel(v(0.0, 0.0, SPIN))
                .additional_mass_properties(MassProperties::new(Vector::ZERO, M_A, v(I_A, I_A, I_A))),
        )
        .expect("a");
    let b = w
        .insert_body(
            "b",
            RigidBodyBuilder::dynamic()
                .translation(v(xb, 0.0, 1e-3))
                .linvel(v(0.0, SPIN * (ARM - c), 0.0))
                .angvel(v(0.0, 0.0, SPIN))
                .additional_mass_properties(MassProperties::new(Vector::ZERO, M_B, v(I_B, I_B, I_B))),
        )
        .expect("b");
    w.bushings.insert(arm_bushing(a, b));
    (w, a, b)
}

fn twist(s: &BodyState) -> [f64; 6] {
    [
        s.linvel.x, s.linvel.y, s.linvel.z, s.angvel.x, s.angvel.y, s.angvel.z,
    ]
}

fn rotation_between(a: &BodyState, b: &BodyState) -> Vector {
    (b.world_from_body.rotation * a.world_from_body.rotation.inverse())
        .normalize()
        .to_scaled_axis()
}

#[test]
fn frozen_jacobians_stay_within_the_stale_jacobian_error_bound() {
    let (h, steps, max_rotation) = (1e-3, 1500, 0.02);
    let frozen_policy = JacobianRefresh::Frozen {
        max_rotation,
        max_steps: usize::MAX,
    };
    let (mut exact, ea, eb) = spinning_pair(JacobianRefresh::EveryStep, h);
    let (mut frozen, fa, fb) = spinning_pair(frozen_policy, h);
    let bushing = arm_bushing(fa, fb);
    let masses = [M_A, M_A, M_A, I_A, I_A, I_A, M_B, M_B, M_B, I_B, I_B, I_B];
    let rel_speed = |w: &World, a, b| {
        let (sa, sb) = (w.state(Some(a)).expect("a"), w.state(Some(b)).expect("b"));
        (sb.linvel - sa.linvel).length()
    };
    let speed_scale = rel_speed(&exact, ea, eb);
    // The refresh schedule of the frozen run, replayed: refresh when a body has turned by more
    // than max_rotation since the last refresh.
    let mut reference: Option<(BodyState, BodyState)> = None;
    let mut refreshes = 0;
    let mut bound_sum = 0.0f64;
    let (mut worst_ratio, mut worst_dev, mut final_rotation) = (0.0f64, 0.0f64, 0.0);
    for n in 0..steps {
        let (sa, sb) = (
            frozen.state(Some(fa)).expect("a"),
            frozen.state(Some(fb)).expect("b"),
        );
        let due = reference.is_none_or(|(ra, rb)| {
            rotation_between(&ra, &sa).length() > max_rotation
                || rotation_between(&rb, &sb).length() > max_rotation
        });
        if due {
            reference = Some((sa, sb));
            refreshes += 1;
        }
        let (ra, rb) = reference.expect("set above");
        exact.step().expect("exact step");
        frozen.step().expect("frozen step");
        let (na, nb) = (
            frozen.state(Some(fa)).expect("a"),
            frozen.state(Some(fb)).expect("b"),
        );
        // The step's increments: twist of the motion (Δx, Δφ) and of the velocities.
        let mut dq = [0.0; 12];
        let mut dqdot = [0.0; 12];
        for (k, (s0, s1)) in [(sa, na), (sb, nb)].iter().enumerate() {
            let dx = s1.world_com() - s0.world_com();
            let dphi = rotation_between(s0, s1);
            dq[6 * k..6 * k + 6].copy_from_slice(&[dx.x, dx.y, dx.z, dphi.x, dphi.y, dphi.z]);
            let (t0, t1) = (twist(s0), twist(s1));
            for i in 0..6 {
                dqdot[6 * k + i] = t1[i] - t0[i];
            }
        }
        let now = jacobians_by_dual(&bushing, &sa, &sb);
        let stale = jacobians_by_dual(&bushing, &ra, &rb);
        let delta = (now.d_position - stale.d_position) * SVector::<f64, 12>::from(dq)
            + (now.d_velocity - stale.d_velocity) * SVector::<f64, 12>::from(dqdot);
        let e_m: f64 = (0..12)
            .map(|i| {
                let e = 0.5 * h * delta[i] / masses[i];
                masses[i] * e * e
            })
            .sum::<f64>()
            .sqrt();
        bound_sum += e_m;
        // |δ(v_B − v_A)| ≤ (1/√m_A + 1/√m_B)·‖δv‖_M, and twice the summed injection.
        let bound = 2.0 * (1.0 / M_A.sqrt() + 1.0 / M_B.sqrt()) * bound_sum;
        let dev = (rel_speed(&frozen, fa, fb) - rel_speed(&exact, ea, eb)).abs();
        assert!(
            dev <= bound,
            "step {n}: relative speed differs by {dev:.3e} m/s, above the stale-Jacobian bound {bound:.3e} m/s"
        );
        worst_dev = worst_dev.max(dev);
        if bound > 0.0 {
            worst_ratio = worst_ratio.max(dev / bound);
        }
        final_rotation = rotation_between(&BodyState::WORLD, &na).length();
    }
    let bound = 2.0 * (1.0 / M_A.sqrt() + 1.0 / M_B.sqrt()) * bound_sum;
    eprintln!(
        "frozen vs exact Jacobians: {refreshes} refreshes in {steps} steps, worst deviation {worst_dev:.3e} m/s \
         (bound at the end {bound:.3e} m/s, relative speed {speed_scale:.3} m/s), worst deviation/bound {worst_ratio:.3}, \
         body a turned {final_rotation:.2} rad (mod 2π)"
    );
    // The model turns far enough that the Jacobians are refreshed many times, the frozen run does
    // differ from the exact one, and the bound is a small fraction of the motion.
    assert!(refreshes >= 50, "{refreshes} refreshes");
    assert!(worst_dev > 0.0);
    assert!(
        bound < 0.25 * speed_scale,
        "bound {bound:.3e} m/s against {speed_scale:.3} m/s"
    );
}

/// With [`JacobianRefresh::EveryStep`] and with a frozen policy that is due every step
/// (`max_steps: 1`), the runs are bit for bit the same.
#[test]
fn a_frozen_policy_due_every_step_is_the_exact_step() {
    let (mut exact, ea, _) = spinning_pair(JacobianRefresh::EveryStep, 1e-3);
    let (mut each, fa, _) = spinning_pair(
        JacobianRefresh::Frozen {
            max_rotation: 1.0,
            max_steps: 1,
        },
        1e-3,
    );
    for _ in 0..200 {
        exact.step().expect("exact");
        each.step().expect("frozen");
    }
    let (x, y) = (
        exact.state(Some(ea)).expect("a"),
        each.state(Some(fa)).expect("a"),
    );
    assert_eq!(twist(&x), twist(&y));
    assert_eq!(x.world_from_body.translation, y.world_from_body.translation);
}

/// One step from the same state: the frozen step minus the exact step equals the predicted local
/// error `−e`, `e = (h/2)·M⁻¹·(δD·Δq + δE·Δq̇)` (ADR 0006), up to the second-order remainder,
/// checked every step of a rotating run (the exact world is put into the frozen world's state
/// before each step).
#[test]
fn the_frozen_steps_local_error_is_the_stale_jacobian_term() {
    let (h, max_rotation) = (1e-3, 0.05);
    let (mut frozen, fa, fb) = spinning_pair(
        JacobianRefresh::Frozen {
            max_rotation,
            max_steps: usize::MAX,
        },
        h,
    );
    let (mut exact, ea, eb) = spinning_pair(JacobianRefresh::EveryStep, h);
    let bushing = arm_bushing(fa, fb);
    let masses = [M_A, M_A, M_A, I_A, I_A, I_A, M_B, M_B, M_B, I_B, I_B, I_B];
    let mut reference: Option<(BodyState, BodyState)> = None;
    let (mut checked, mut worst) = (0, 0.0f64);
    for n in 0..400 {
        let (sa, sb) = (
            frozen.state(Some(fa)).expect("a"),
            frozen.state(Some(fb)).expect("b"),
        );
        if reference.is_none_or(|(ra, rb)| {
            rotation_between(&ra, &sa).length() > max_rotation
                || rotation_between(&rb, &sb).length() > max_rotation
        }) {
            reference = Some((sa, sb));
        }
        let (ra, rb) = reference.expect("set above");
        for (hb, s) in [(ea, sa), (eb, sb)] {
            let rb = exact.body_mut(hb).expect("body");
            rb.set_position(s.world_from_body, true);
            rb.set_linvel(s.linvel, true);
            rb.set_angvel(s.angvel, true);
        }
        exact.step().expect("exact");
        frozen.step().expect("frozen");
        let ends = [
            (
                sa,
                frozen.state(Some(fa)).expect("a"),
                exact.state(Some(ea)).expect("a"),
            ),
            (
                sb,
                frozen.state(Some(fb)).expect("b"),
                exact.state(Some(eb)).expect("b"),
            ),
        ];
        let mut dq = [0.0; 12];
        let mut dqdot = [0.0; 12];
        let mut measured = [0.0; 12];
        for (k, (s0, s1, x1)) in ends.iter().enumerate() {
            let dx = s1.world_com() - s0.world_com();
            let dphi = rotation_between(s0, s1);
            dq[6 * k..6 * k + 6].copy_from_slice(&[dx.x, dx.y, dx.z, dphi.x, dphi.y, dphi.z]);
            let (t0, t1, tx) = (twist(s0), twist(s1), twist(x1));
            for i in 0..6 {
                dqdot[6 * k + i] = t1[i] - t0[i];
                measured[6 * k + i] = t1[i] - tx[i];
            }
        }
        let now = jacobians_by_dual(&bushing, &sa, &sb);
        let stale = jacobians_by_dual(&bushing, &ra, &rb);
        let delta = (now.d_position - stale.d_position) * SVector::<f64, 12>::from(dq)
            + (now.d_velocity - stale.d_velocity) * SVector::<f64, 12>::from(dqdot);
        // The frozen step uses D̃ where the exact one uses D: Δv_frozen − Δv_exact = −e.
        let predicted: Vec<f64> = (0..12).map(|i| -0.5 * h * delta[i] / masses[i]).collect();
        let size = predicted.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let miss = (0..12).fold(0.0f64, |m, i| m.max((measured[i] - predicted[i]).abs()));
        if size > 1e-9 {
            worst = worst.max(miss / size);
            checked += 1;
            assert!(
                miss <= 0.02 * size,
                "step {n}: frozen − exact velocity {measured:?} against the predicted stale-Jacobian error {predicted:?}"
            );
        }
    }
    eprintln!(
        "local stale-Jacobian error: {checked} steps checked, worst |measured − predicted| / |predicted| = {worst:.3e}"
    );
    assert!(checked >= 300, "{checked} steps with a stale Jacobian");
}
