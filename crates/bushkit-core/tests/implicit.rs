//! The implicit integrator ([`Integrator::Implicit`]) against independent computations: the
//! trapezoidal rule's exact discrete step matrix (SDOF), the linear 2-DOF frequency response by a
//! direct complex solve (stiff two-body model), energy bounds (pendulum closed by a bushing), and
//! the explicit path unchanged (a hand-written explicit loop).

mod common;

use bushkit_core::rapier::prelude::*;
use bushkit_core::world::Integrator;
use bushkit_core::{BodyState, BushingBuilder, DampingVelocity, World, WorldOptions};
use common::v;
use nalgebra::{Complex, Matrix2, Matrix6, Vector2};

fn diag6(d: [f64; 6]) -> Matrix6<f64> {
    Matrix6::from_diagonal(&d.into())
}

/// One body of mass `m` on a bushing to ground with stiffness `k` and damping `c` along x only
/// (the other axes are free), released from `x0` at rest, stepped implicitly with `dt`.
fn sdof(m: f64, k: f64, c: f64, dt: f64, x0: f64) -> (World, RigidBodyHandle) {
    let mut w = World::new(WorldOptions {
        dt,
        integrator: Integrator::Implicit,
        ..Default::default()
    });
    let h = w
        .insert_body(
            "mass",
            RigidBodyBuilder::dynamic()
                .translation(v(x0, 0.0, 0.0))
                .additional_mass_properties(MassProperties::new(Vector::ZERO, m, v(0.1, 0.1, 0.1))),
        )
        .expect("insert");
    let g = w.ground();
    let b = BushingBuilder::new(Some(g), Some(h))
        .name("stiff")
        .stiffness(diag6([k, 0.0, 0.0, 0.0, 0.0, 0.0]))
        .damping(diag6([c, 0.0, 0.0, 0.0, 0.0, 0.0]))
        .build()
        .expect("bushing");
    w.bushings.insert(b);
    (w, h)
}

/// The trapezoidal rule's step matrix for ẍ = −ω²x − 2ζωẋ, derived by hand:
/// `[1, −h/2; h/2·ω², 1 + hζω]·(x, v)_{n+1} = [1, h/2; −h/2·ω², 1 − hζω]·(x, v)_n`.
fn trapezoid_step(omega: f64, zeta: f64, h: f64) -> Matrix2<f64> {
    let lhs = Matrix2::new(1.0, -h / 2.0, h / 2.0 * omega * omega, 1.0 + h * zeta * omega);
    let rhs = Matrix2::new(1.0, h / 2.0, -h / 2.0 * omega * omega, 1.0 - h * zeta * omega);
    lhs.try_inverse().expect("invertible") * rhs
}

/// Free vibration at ω·h = 0.1, 1 and 20: every step matches the trapezoid's exact discrete
/// solution; the measured period (zero crossings) and decay match its eigenvalue; without damping
/// the invariant ω²x² + v² is constant to 1e-9 over 1000 steps (A-stable, no numerical damping).
#[test]
fn sdof_free_vibration_matches_the_trapezoid() {
    let (m, k) = (2.0, 2.0e6);
    let omega = (k / m).sqrt();
    for &wh in &[0.1, 1.0, 20.0] {
        for &zeta in &[0.0, 0.05] {
            let h = wh / omega;
            let c = 2.0 * zeta * (k * m).sqrt();
            let x0 = 1e-3;
            let (mut w, body) = sdof(m, k, c, h, x0);
            let s = trapezoid_step(omega, zeta, h);
            let mut exact = Vector2::new(x0, 0.0);
            let (mut worst, mut inv_worst) = (0.0f64, 0.0f64);
            let mut crossings = Vec::new();
            let mut prev_x = x0;
            let inv0 = omega * omega * x0 * x0;
            let steps = 1000;
            for n in 1..=steps {
                w.step().expect("step");
                exact = s * exact;
                let rb = w.body(body).expect("body");
                let (x, vx) = (rb.translation().x, rb.linvel().x);
                let scale = x0 * (1.0 + omega * h);
                worst = worst.max((x - exact.x).abs() / scale);
                worst = worst.max((vx - exact.y).abs() / (omega * scale));
                if zeta == 0.0 {
                    inv_worst = inv_worst.max(((omega * omega * x * x + vx * vx) / inv0 - 1.0).abs());
                }
                if prev_x > 0.0 && x <= 0.0 {
                    // Linear interpolation of the downward zero crossing.
                    crossings.push((n as f64 - 1.0 + prev_x / (prev_x - x)) * h);
                }
                prev_x = x;
            }
            // The eigenvalue of the step matrix: λ = ρ·e^{iθ} per step.
            let tr = s.trace();
            let det = s.determinant();
            let disc = tr * tr / 4.0 - det;
            assert!(disc < 0.0, "ωh = {wh}, ζ = {zeta}: complex eigenvalues expected");
            let theta = (-disc).sqrt().atan2(tr / 2.0);
            let rho = det.sqrt();
            let period = std::f64::consts::TAU / theta * h;
            println!(
                "ωh = {wh}, ζ = {zeta}: worst step error {worst:.2e}, invariant drift {inv_worst:.2e}, \
                 discrete period {period:.4e} s (continuous {:.4e} s), |λ| = {rho:.9}",
                std::f64::consts::TAU / omega
            );
            assert!(
                worst < 1e-9,
                "ωh = {wh}, ζ = {zeta}: trajectory off the trapezoid by {worst:e}"
            );
            if zeta == 0.0 {
                assert!((rho - 1.0).abs() < 1e-15);
                assert!(inv_worst < 1e-9, "ωh = {wh}: invariant drifted by {inv_worst:e}");
            } else {
                assert!(rho < 1.0);
            }
            // Measured period from the zero crossings (when there are enough of them).
            if crossings.len() >= 3 {
                let measured = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
                let err = (measured - period).abs() / period;
                println!("  measured period {measured:.6e} s, relative to discrete {err:.2e}");
                assert!(err < 1e-3, "ωh = {wh}, ζ = {zeta}: period {measured} vs {period}");
            }
            // Measured amplitude decay: the invariant of the damped step, from the exact state.
            if zeta > 0.0 {
                let rb = w.body(body).expect("body");
                let now = Vector2::new(rb.translation().x, rb.linvel().x);
                // ‖P⁻¹·state‖ decays exactly as ρⁿ for the eigenbasis P of S (here checked
                // through the ratio of the energy-like norms of simulated and exact states).
                let ratio = now.norm() / exact.norm();
                assert!((ratio - 1.0).abs() < 1e-6, "ωh = {wh}: amplitude ratio {ratio}");
            }
        }
    }
}

/// The stiff two-body model: base (prescribed) —soft bushing— heavy body —stiff bushing— light
/// body, along x. Soft mode 3 Hz with ζ = 0.1; stiff mode ω ≈ 3.2e4 rad/s (ω·dt ≈ 32 at 1 ms).
struct TwoBody {
    m1: f64,
    m2: f64,
    k1: f64,
    c1: f64,
    k2: f64,
    c2: f64,
}

const TWO_BODY: TwoBody = TwoBody {
    m1: 1.0,
    m2: 0.01,
    k1: 355.305_758_439_217_3, // (2π·3 Hz)²·1 kg
    c1: 3.769_911_184_307_752, // 2·0.1·√(k1·m1)
    k2: 1.0e7,
    c2: 20.0,
};

/// |a_2 / a_base| of the linear 2-DOF model at angular frequency ω (direct complex solve of
/// (K + iωC − ω²M)·x = (k1 + iωc1)·x_b·e₁; the acceleration ratio equals the displacement ratio).
fn linear_tr(p: &TwoBody, omega: f64) -> f64 {
    let i = Complex::new(0.0, 1.0);
    let z = |k: f64, c: f64| Complex::new(k, 0.0) + i * omega * c;
    let (z1, z2) = (z(p.k1, p.c1), z(p.k2, p.c2));
    let a11 = z1 + z2 - Complex::new(omega * omega * p.m1, 0.0);
    let a22 = z2 - Complex::new(omega * omega * p.m2, 0.0);
    let a12 = -z2;
    let det = a11 * a22 - a12 * a12;
    // x2 = −a12·z1/det (Cramer's rule with right-hand side (z1, 0)).
    (-a12 * z1 / det).norm()
}

/// Time-domain transmissibility base → light body by a sine run: base acceleration A·sin ωt
/// (displacement −A/ω²·sin ωt, velocity −A/ω·cos ωt), from rest at the mean position; after
/// `settle` periods the first harmonic of the light body's acceleration ((v_{n+1} − v_n)/h, a
/// sample at t_n + h/2) is fitted over whole periods.
fn time_tr(p: &TwoBody, freq_hz: f64, dt_target: f64) -> f64 {
    let omega = std::f64::consts::TAU * freq_hz;
    let period = 1.0 / freq_hz;
    let steps = (period / dt_target).round() as usize;
    let h = period / steps as f64;
    let mut w = World::new(WorldOptions {
        dt: h,
        integrator: Integrator::Implicit,
        ..Default::default()
    });
    let inertia = |m: f64| MassProperties::new(Vector::ZERO, m, v(0.01 * m, 0.01 * m, 0.01 * m));
    let base = w
        .insert_body("base", RigidBodyBuilder::kinematic_position_based())
        .expect("base");
    let b1 = w
        .insert_body(
            "heavy",
            RigidBodyBuilder::dynamic().additional_mass_properties(inertia(p.m1)),
        )
        .expect("heavy");
    let b2 = w
        .insert_body(
            "light",
            RigidBodyBuilder::dynamic().additional_mass_properties(inertia(p.m2)),
        )
        .expect("light");
    // All six axes carry stiffness so that nothing drifts; only x is excited.
    let six = |k: f64| diag6([k, k, k, k * 1e-2, k * 1e-2, k * 1e-2]);
    for (name, a, b, k, c) in [("soft", base, b1, p.k1, p.c1), ("stiff", b1, b2, p.k2, p.c2)] {
        let bushing = BushingBuilder::new(Some(a), Some(b))
            .name(name)
            .stiffness(six(k))
            .damping(six(c))
            .build()
            .expect("bushing");
        w.bushings.insert(bushing);
    }
    let amp = 1.0;
    w.prescribe(
        base,
        Box::new(move |t| {
            let mut s = BodyState::WORLD;
            s.world_from_body =
                Pose::from_translation(v(-amp / (omega * omega) * (omega * t).sin(), 0.0, 0.0));
            s.linvel = v(-amp / omega * (omega * t).cos(), 0.0, 0.0);
            s
        }),
    )
    .expect("prescribe");
    // Start with the bodies moving with the base (mean position, base velocity).
    for b in [b1, b2] {
        w.body_mut(b)
            .expect("body")
            .set_linvel(v(-amp / omega, 0.0, 0.0), true);
    }
    let settle = (20.0 * freq_hz / 3.0).ceil().max(20.0) as usize;
    let fit = 2;
    let mut v_prev = w.body(b2).expect("light").linvel().x;
    let (mut sc, mut ss) = (0.0, 0.0);
    for n in 0..(settle + fit) * steps {
        w.step().expect("implicit step");
        let vx = w.body(b2).expect("light").linvel().x;
        let a = (vx - v_prev) / h;
        v_prev = vx;
        if n >= settle * steps {
            let t = (n as f64 + 0.5) * h;
            sc += a * (omega * t).cos();
            ss += a * (omega * t).sin();
        }
    }
    let count = (fit * steps) as f64;
    let (ca, cb) = (2.0 * sc / count, 2.0 * ss / count);
    (ca * ca + cb * cb).sqrt() / amp
}

#[test]
fn stiff_two_body_transmissibility_at_one_millisecond() {
    let p = TWO_BODY;
    let dt = 1e-3;
    // The stiff mode: ω² ≈ k2·(1/m1 + 1/m2) (the soft spring is negligible next to it).
    let omega_stiff = (p.k2 * (1.0 / p.m1 + 1.0 / p.m2)).sqrt();
    println!("stiff mode ω·dt = {:.1}", omega_stiff * dt);
    assert!(omega_stiff * dt >= 20.0);
    let resonance = (p.k1 / (p.m1 + p.m2)).sqrt() / std::f64::consts::TAU;
    for (f, tol) in [
        (0.5, 0.01),
        (1.5, 0.01),
        (resonance, 0.03),
        (6.0, 0.01),
        (12.0, 0.01),
    ] {
        let lin = linear_tr(&p, std::f64::consts::TAU * f);
        let time = time_tr(&p, f, dt);
        let err = (time - lin).abs() / lin;
        println!(
            "f = {f:.3} Hz: time {time:.5}, linear {lin:.5}, error {:.3} %",
            100.0 * err
        );
        assert!(
            err < tol,
            "f = {f} Hz: TR {time} vs linear {lin} ({:.3} %)",
            100.0 * err
        );
    }
}

/// With `Integrator::Explicit` (the default) a world steps exactly like the explicit loop written
/// by hand: apply the element forces, step rapier with one solver iteration (damping velocity
/// `Raw`, so there is no velocity history to replicate). Bit for bit, over 2000 steps.
#[test]
fn explicit_path_is_the_hand_written_loop_bit_for_bit() {
    let build = || {
        let mut w = World::new(WorldOptions {
            dt: 1e-4,
            gravity: v(0.0, -9.81, 0.0),
            damping_velocity: DampingVelocity::Raw,
            integrator: Integrator::Explicit,
            ..Default::default()
        });
        let g = w.ground();
        let mut prev = g;
        for i in 0..3 {
            let h = w
                .insert_body(
                    &format!("b{i}"),
                    RigidBodyBuilder::dynamic()
                        .translation(v(0.01 * i as f64, 0.1 * (i + 1) as f64, 0.0))
                        .angvel(v(0.3, -0.2, 0.1 * i as f64))
                        .additional_mass_properties(MassProperties::new(
                            Vector::ZERO,
                            1.0,
                            v(0.01, 0.02, 0.03),
                        )),
                )
                .expect("insert");
            let b = BushingBuilder::new(Some(prev), Some(h))
                .name(format!("k{i}"))
                .frame_a(Pose::from_translation(v(0.0, 0.05, 0.0)))
                .frame_c(Pose::from_translation(v(0.0, -0.05, 0.0)))
                .stiffness(diag6([2e4, 3e4, 2.5e4, 50.0, 60.0, 70.0]))
                .damping(diag6([20.0, 30.0, 25.0, 0.05, 0.06, 0.07]))
                .build()
                .expect("bushing");
            w.bushings.insert(b);
            prev = h;
        }
        w
    };
    let mut a = build();
    let mut b = build();
    for _ in 0..2000 {
        a.step().expect("step");
        b.apply_forces().expect("forces");
        b.physics.integration_parameters.dt = 1e-4;
        b.physics.integration_parameters.num_solver_iterations = 1;
        b.physics.step();
    }
    for name in ["b0", "b1", "b2"] {
        let ra = a.body(a.body_handle(name).expect("a")).expect("a");
        let rb = b.body(b.body_handle(name).expect("b")).expect("b");
        for (x, y) in [
            (ra.translation(), rb.translation()),
            (ra.linvel(), rb.linvel()),
            (ra.angvel(), rb.angvel()),
        ] {
            for i in 0..3 {
                assert_eq!(x[i].to_bits(), y[i].to_bits(), "{name}: {x} vs {y}");
            }
        }
        let (qa, qb) = (ra.rotation().to_array(), rb.rotation().to_array());
        for i in 0..4 {
            assert_eq!(qa[i].to_bits(), qb[i].to_bits(), "{name}: rotation");
        }
    }
}

/// A rod pendulum (mass `m`, length `L`, centre of mass at mid-length, hanging along −y) on a
/// rapier revolute joint about z at its top, its tip held to ground by a translational bushing of
/// stiffness `k` (the loop closed by a bushing). Gravity on; released with angular rate `w0`.
fn pendulum(k: f64, dt: f64, w0: f64) -> (World, RigidBodyHandle) {
    use std::f64::consts::FRAC_PI_2;
    let (m, l) = (1.0, 0.5);
    let mut w = World::new(WorldOptions {
        dt,
        gravity: v(0.0, -9.81, 0.0),
        integrator: Integrator::Implicit,
        ..Default::default()
    });
    let g = w.ground();
    let i_com = m * l * l / 12.0;
    let rod = w
        .insert_body(
            "rod",
            RigidBodyBuilder::dynamic()
                .translation(v(0.0, -0.5 * l, 0.0))
                .angvel(v(0.0, 0.0, w0))
                .linvel(v(0.5 * l * w0, 0.0, 0.0))
                .additional_mass_properties(MassProperties::new(Vector::ZERO, m, v(i_com, 1e-4, i_com))),
        )
        .expect("rod");
    // Joint frames: X along world z (the free axis of a revolute joint).
    let hinge = Rotation::from_rotation_y(-FRAC_PI_2);
    let mut joint: GenericJoint = RevoluteJointBuilder::new(Vector::X)
        .contacts_enabled(false)
        .into();
    joint
        .set_local_frame1(Pose::from_parts(Vector::ZERO, hinge))
        .set_local_frame2(Pose::from_parts(v(0.0, 0.5 * l, 0.0), hinge));
    w.physics.impulse_joints.insert(g, rod, joint, true);
    let tip = BushingBuilder::new(Some(g), Some(rod))
        .name("tip")
        .frame_a(Pose::from_translation(v(0.0, -l, 0.0)))
        .frame_c(Pose::from_translation(v(0.0, -0.5 * l, 0.0)))
        .stiffness(diag6([k, k, k, 0.0, 0.0, 0.0]))
        .build()
        .expect("bushing");
    w.bushings.insert(tip);
    (w, rod)
}

/// The joint projection gives the tip its effective mass (I_pivot / L² = m/3): with a moderate
/// bushing (ω·dt ≈ 0.55) the measured period of the rod's swing about the hinge equals the
/// trapezoid's discrete period of ω² = (k·L² + m·g·L/2) / (m·L²/3), to 0.5 %. (Without the
/// projection the tip would move with the whole mass m and the period would be √3 longer.)
#[test]
fn pendulum_closed_by_a_bushing_has_the_projected_effective_mass() {
    let (m, l, k, dt) = (1.0, 0.5, 1.0e5, 1e-3);
    let i_pivot = m * l * l / 3.0;
    let omega = ((k * l * l + m * 9.81 * l / 2.0) / i_pivot).sqrt();
    let discrete = std::f64::consts::TAU * dt / (2.0 * (omega * dt / 2.0).atan());
    let (mut w, rod) = pendulum(k, dt, 0.01);
    let mut prev = w.body(rod).expect("rod").angvel().z;
    let mut crossings = Vec::new();
    for n in 1..=2000 {
        w.step().expect("implicit step");
        let wz = w.body(rod).expect("rod").angvel().z;
        if prev > 0.0 && wz <= 0.0 {
            crossings.push((n as f64 - 1.0 + prev / (prev - wz)) * dt);
        }
        prev = wz;
    }
    assert!(
        crossings.len() > 10,
        "the rod should oscillate: {} crossings",
        crossings.len()
    );
    let measured = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let err = (measured - discrete).abs() / discrete;
    println!(
        "pendulum: ω·dt = {:.3}, period {measured:.5e} s vs trapezoid {discrete:.5e} s ({:.3} %)",
        omega * dt,
        100.0 * err
    );
    assert!(err < 5e-3, "period {measured} vs {discrete}");
}

/// The same loop with a stiff bushing (ω·dt ≈ 24 at 1 ms, far beyond the explicit limit, which
/// the explicit integrator refuses) runs 5 s stably with its total energy bounded: it never rises
/// more than 1 % of the initial kinetic energy above the initial total.
#[test]
fn stiff_pendulum_loop_runs_five_seconds_at_one_millisecond() {
    let (m, l, k, dt) = (1.0, 0.5, 2.0e8, 1e-3);
    let omega = (k * l * l / (m * l * l / 3.0)).sqrt();
    println!("stiff loop: ω·dt = {:.1}", omega * dt);
    assert!(omega * dt > 20.0);
    let (mut explicit, _) = pendulum(k, dt, 0.5);
    explicit.set_integrator(Integrator::Explicit);
    assert!(matches!(
        explicit.step(),
        Err(bushkit_core::CoreError::TimeStepTooLarge { .. })
    ));
    let (mut w, rod) = pendulum(k, dt, 0.5);
    let e0 = w.energy();
    let (total0, kinetic0) = (e0.total(), e0.kinetic);
    let mut worst: f64 = 0.0;
    for _ in 0..5000 {
        w.step().expect("implicit step");
        worst = worst.max(w.energy().total() - total0);
    }
    let rb = w.body(rod).expect("rod");
    println!(
        "stiff loop after 5 s: energy rise at most {:.3e} J (initial kinetic {kinetic0:.3e} J), \
         tip speed {:.3e} m/s",
        worst,
        rb.linvel().length()
    );
    assert!(worst < 0.01 * kinetic0, "energy rose by {worst} J");
}
