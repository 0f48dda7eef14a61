//! A time-domain sweep of a jointed model: a compound pendulum on a damped revolute joint hung
//! from the ground, the ground moved along x. The time-domain transmissibility (rapier's
//! impulse joint, the explicit integrator) at small amplitude matches the linear
//! response of the same model within 1 %, and both match the hand 1-DOF formula: with the joint
//! angle θ, I_o θ̈ + c θ̇ + m g l_c θ = −m l_c ẍ_p (I_o = I_c + m l_c²), so for a base motion
//! x_p = e^{iωt}, θ = m l_c ω² / (m g l_c − ω² I_o + iωc) and the COM moves x_com = 1 + l_c θ.

use std::f64::consts::PI;

use bushkit_core::World;
use bushkit_core::world::Integrator;
use bushkit_modal::{Axis, EquilibriumOptions, equilibrium, linearize};
use bushkit_model::{JointKind, Model, ModelBody, ModelJoint, ModelPose};
use bushkit_sweep::*;
use nalgebra::Complex;

const G: f64 = 9.81;
const M: f64 = 0.9;
const LC: f64 = 0.3;
const IC: f64 = 0.012;
const C: f64 = 0.04;

fn model() -> Model {
    let mut model = Model::new("hung pendulum");
    model.gravity = [0.0, -G, 0.0];
    let pivot = ModelPose::from_pose(&bushkit_core::rapier::glamx::DPose3::from_translation(
        bushkit_core::rapier::glamx::glam::DVec3::new(0.2, 1.0, 0.0),
    ));
    let mut bob = ModelBody::new("bob", M, [[0.02, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, IC]]);
    bob.assembly_from_body = pivot;
    bob.com = [0.0, -LC, 0.0];
    model.bodies.push(bob);
    model.joints.push(ModelJoint {
        name: "pivot".into(),
        kind: JointKind::Revolute {
            axis: [0.0, 0.0, 1.0],
            limits: None,
        },
        parent: "ground".into(),
        child: "bob".into(),
        parent_from_joint: pivot,
        child_from_joint: ModelPose::IDENTITY,
        damping: C,
        spring: None,
        source: "jointed.rs:pivot".into(),
    });
    model
}

fn world() -> Result<World, String> {
    model().build().map(|b| b.world).map_err(|e| e.to_string())
}

/// The hand transmissibility |x_com / x_base| at f Hz.
fn hand(f: f64) -> f64 {
    let w = 2.0 * PI * f;
    let io = IC + M * LC * LC;
    let d = Complex::new(M * G * LC - w * w * io, w * C);
    let theta = Complex::new(M * LC * w * w, 0.0) / d;
    (Complex::new(1.0, 0.0) + theta * LC).norm()
}

#[test]
fn a_jointed_pendulum_on_a_moving_base_sweeps_as_its_linear_response_and_the_hand_formula() {
    let w0 = world().expect("build");
    let eq = equilibrium(&w0, &EquilibriumOptions::default()).expect("equilibrium");
    let lin = linearize(&w0, &eq).expect("linearize");
    assert_eq!(lin.reduction.as_ref().expect("reduced").n(), 1);
    // Below, near (ω_n = √(m g l_c / I_o) = 0.849 Hz) and above the resonance.
    let freqs = vec![0.4, 0.75, 1.6];
    let resp = LinearResponse::new(&lin);
    let ground = resp.base_body("ground").expect("ground");
    let bob = resp.free_body("bob").expect("bob");
    let com = OutputPoint {
        body: bob,
        offset: [0.0; 3],
    };
    let linear = resp
        .transmissibility(ground, Axis::X, &com, Axis::X, &freqs)
        .expect("linear");
    for (f, t) in freqs.iter().zip(&linear) {
        assert!(
            (t.norm() / hand(*f) - 1.0).abs() < 1e-9,
            "{f} Hz: linear {} vs hand {}",
            t.norm(),
            hand(*f)
        );
    }
    // 0.05 m/s²: at 0.75 Hz the swing is ≈ 0.04 rad (nonlinearity ≈ θ²/8 ≈ 2e-4).
    // Both integrators. The implicit one first missed the joints' geometric stiffness (the
    // gravity restoring torque through the joint was stepped explicitly: 3.974 at 0.75 Hz with
    // dt = 6.67e-3 s, 2.0 % above the linear 3.897, a numerical damping of −ωh/4); with the
    // Hᵀ term in the reduced solve it measures 3.9085 (+0.29 %).
    for integrator in [Integrator::Explicit, Integrator::Implicit] {
        let mut spec = TimeSweepSpec::new("ground", Axis::X, "bob", Axis::X, 0.05, freqs.clone());
        spec.integrator = integrator;
        spec.progress = false;
        spec.max_periods = 80;
        let pts = time_sweep(&world, &lin, &eq, &spec).expect("time sweep");
        assert_eq!(pts.len(), freqs.len());
        for (p, t) in pts.iter().zip(&linear) {
            let (e_lin, e_hand) = (
                (p.tr_harmonic / t.norm() - 1.0).abs(),
                (p.tr_harmonic / hand(p.freq_hz) - 1.0).abs(),
            );
            println!(
                "{integrator:?} {:5.2} Hz: time {:.6} (max {:.6}), linear {:.6}, hand {:.6}, rel {e_lin:.2e}, {} periods, dt {:.2e}",
                p.freq_hz,
                p.tr_harmonic,
                p.tr,
                t.norm(),
                hand(p.freq_hz),
                p.periods,
                p.dt
            );
            assert!(p.converged, "{integrator:?} {} Hz did not settle", p.freq_hz);
            assert!(
                e_lin < 0.01,
                "{integrator:?} {} Hz: time {} vs linear {}",
                p.freq_hz,
                p.tr_harmonic,
                t.norm()
            );
            assert!(
                e_hand < 0.01,
                "{integrator:?} {} Hz: time {} vs hand {}",
                p.freq_hz,
                p.tr_harmonic,
                hand(p.freq_hz)
            );
            let e_max = (p.tr / hand(p.freq_hz) - 1.0).abs();
            assert!(
                e_max < 0.01,
                "{integrator:?} {} Hz: max TR {} vs hand {}",
                p.freq_hz,
                p.tr,
                hand(p.freq_hz)
            );
        }
    }
}
