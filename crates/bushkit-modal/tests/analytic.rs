//! Modal analysis against hand calculations: single bodies and a 2-DOF chain (frequencies within
//! 1e-9), eigen residuals, M-orthonormality, completeness of effective masses, gravity's
//! destiffening of an inverted pendulum, and time-domain free vibration of a bushing with offset
//! and rotated frames.

use bushkit_core::rapier::prelude::*;
use bushkit_core::{BushingBuilder, LinearSpringBuilder, TimeStepPolicy, World, WorldOptions};
use bushkit_modal::*;
use nalgebra::{DMatrix, DVector, Matrix6};
use std::f64::consts::PI;

fn v(x: f64, y: f64, z: f64) -> Vector {
    Vector::new(x, y, z)
}

fn body(w: &mut World, name: &str, pos: Vector, m: f64, i: Vector) -> RigidBodyHandle {
    w.insert_body(
        name,
        RigidBodyBuilder::dynamic()
            .translation(pos)
            .additional_mass_properties(MassProperties::new(Vector::ZERO, m, i)),
    )
    .expect("body")
}

fn bushing(
    w: &mut World,
    a: Option<RigidBodyHandle>,
    c: RigidBodyHandle,
    at: Vector,
    k: [f64; 6],
    cc: [f64; 6],
) {
    let pa = match a {
        Some(h) => w.body(h).expect("a").position().inverse() * at,
        None => at,
    };
    let pc = w.body(c).expect("c").position().inverse() * at;
    let b = BushingBuilder::new(a, Some(c))
        .name(format!("bushing{}", w.bushings.len()))
        .frame_a(Pose::from_translation(pa))
        .frame_c(Pose::from_translation(pc))
        .stiffness(Matrix6::from_diagonal(&k.into()))
        .damping(Matrix6::from_diagonal(&cc.into()))
        .build()
        .expect("bushing");
    w.bushings.insert(b);
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn single_body_six_frequencies_exact() {
    let mut w = World::new(WorldOptions::default());
    let g = w.ground();
    let k = [1e4, 2e4, 3e4, 10.0, 20.0, 30.0];
    let (m, i) = (2.0, v(0.01, 0.02, 0.04));
    let h = body(&mut w, "b", v(0.0, 0.3, 0.0), m, i);
    bushing(&mut w, Some(g), h, v(0.0, 0.3, 0.0), k, [0.0; 6]);
    let eq = Equilibrium::current(&w, false);
    let modes = modes(&linearize(&w, &eq).expect("lin")).expect("modes");
    let mut expected: Vec<f64> = (0..6)
        .map(|a| (k[a] / if a < 3 { m } else { i[a - 3] }).sqrt() / (2.0 * PI))
        .collect();
    expected.sort_by(f64::total_cmp);
    assert_eq!(modes.modes.len(), expected.len(), "one mode per rigid-body DOF");
    for (mode, f) in modes.modes.iter().zip(&expected) {
        assert!(rel(mode.freq_hz, *f) < 1e-9, "{} vs {f}", mode.freq_hz);
    }
}

#[test]
fn two_dof_axial_chain_exact() {
    let mut w = World::new(WorldOptions::default());
    let g = w.ground();
    let (m1, m2, k1, k2) = (3.0, 1.5, 4e4, 2.5e4);
    let i = v(0.01, 0.01, 0.01);
    let b1 = body(&mut w, "b1", v(0.0, 0.1, 0.0), m1, i);
    let b2 = body(&mut w, "b2", v(0.0, 0.2, 0.0), m2, i);
    bushing(
        &mut w,
        Some(g),
        b1,
        v(0.0, 0.1, 0.0),
        [5e3, k1, 5e3, 50.0, 50.0, 50.0],
        [0.0; 6],
    );
    bushing(
        &mut w,
        Some(b1),
        b2,
        v(0.0, 0.2, 0.0),
        [5e3, k2, 5e3, 50.0, 50.0, 50.0],
        [0.0; 6],
    );
    let lin = linearize(&w, &Equilibrium::current(&w, false)).expect("lin");
    let modes = modes(&lin).expect("modes");
    // Axial 2-DOF: det(K − λM) = 0 with K = [[k1+k2, −k2], [−k2, k2]], M = diag(m1, m2).
    let (a, b, c) = (m1 * m2, -((k1 + k2) * m2 + k2 * m1), k1 * k2);
    let disc = (b * b - 4.0 * a * c).sqrt();
    for lam in [(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)] {
        let f = lam.sqrt() / (2.0 * PI);
        let best = modes
            .modes
            .iter()
            .map(|m| rel(m.freq_hz, f))
            .fold(f64::INFINITY, f64::min);
        assert!(
            best < 1e-9,
            "axial frequency {f} Hz not found (closest rel. error {best:.2e})"
        );
        let found = modes
            .modes
            .iter()
            .position(|m| rel(m.freq_hz, f) < 1e-9)
            .expect("mode");
        // Both bodies move along y, the default up without gravity: a motion along up, on the
        // base (vertical) or stretching the chain (axial).
        let d = describe_mode(&lin, &modes, found, &ClassifyOptions::default()).expect("describe");
        assert!(matches!(d.motion, Motion::Vertical | Motion::Axial), "{d:?}");
    }
}

/// A chain with springs, offsets, rotated frames and locked rotations: a generic test bed.
fn chain(gravity: bool) -> World {
    let mut w = World::new(WorldOptions {
        gravity: if gravity { v(0.0, -9.81, 0.0) } else { Vector::ZERO },
        ..Default::default()
    });
    let g = w.ground();
    let mut prev = None;
    let mut handles = Vec::new();
    for n in 0..6 {
        let y = 0.1 + 0.08 * n as f64;
        let h = w
            .insert_body(
                &format!("T{}", n + 1),
                RigidBodyBuilder::dynamic()
                    .translation(v(0.0, y, 0.01 * n as f64))
                    .rotation(v(0.05 * n as f64, 0.0, 0.02))
                    .additional_mass_properties(MassProperties::with_principal_inertia_frame(
                        v(0.0, 0.0, 0.005),
                        1.0 + 0.2 * n as f64,
                        v(0.004, 0.006, 0.005),
                        Rotation::from_rotation_z(0.3),
                    )),
            )
            .expect("body");
        let at = v(0.0, y - 0.04, 0.01 * n as f64);
        bushing(
            &mut w,
            prev.or(Some(g)),
            h,
            at,
            [4e4, 9e4, 5e4, 150.0, 90.0, 120.0],
            [30.0, 40.0, 30.0, 0.3, 0.2, 0.25],
        );
        prev = Some(h);
        handles.push(h);
    }
    let vis = w
        .insert_body(
            "V_1",
            RigidBodyBuilder::dynamic()
                .translation(v(0.0, 0.3, 0.08))
                .locked_axes(LockedAxes::ROTATION_LOCKED)
                .additional_mass_properties(MassProperties::new(Vector::ZERO, 0.8, v(1e-3, 1e-3, 1e-3))),
        )
        .expect("v");
    bushing(
        &mut w,
        Some(handles[2]),
        vis,
        v(0.0, 0.3, 0.08),
        [2e3, 4e3, 2e3, 0.0, 0.0, 0.0],
        [5.0; 6],
    );
    let s = LinearSpringBuilder::new(Some(handles[5]), Some(vis))
        .name("spring")
        .point_b(Vector::ZERO)
        .stiffness(3e3)
        .damping(4.0)
        .free_length(0.2)
        .build()
        .expect("spring");
    w.springs.insert(s);
    w
}

#[test]
fn eigen_residuals_orthonormality_and_completeness() {
    let w = chain(true);
    let eq = equilibrium(&w, &EquilibriumOptions::default()).expect("eq");
    let lin = linearize(&w, &eq).expect("lin");
    let modes = modes(&lin).expect("modes");
    let phi = &modes.shapes;
    // Six free bodies and one rotation-locked body: 6·6 + 3 DOFs, one mode each.
    assert_eq!(lin.n(), 39);
    assert_eq!(modes.modes.len(), lin.n());
    assert_eq!(phi.ncols(), lin.n());
    let mut worst_res: f64 = 0.0;
    for (c, m) in modes.modes.iter().enumerate() {
        let p = phi.column(c);
        let kp = &lin.k * p;
        let r = (&kp - (&lin.m * p) * m.omega2).norm() / kp.norm();
        worst_res = worst_res.max(r);
    }
    let orth = (phi.transpose() * &lin.m * phi - DMatrix::identity(lin.n(), lin.n())).amax();
    let total = lin.free_mass();
    println!(
        "worst residual {worst_res:.2e}, orthonormality {orth:.2e}, asymmetry {:.2e}",
        lin.asymmetry
    );
    assert!(worst_res < 1e-10, "{worst_res:.2e}");
    assert!(orth < 1e-10, "{orth:.2e}");
    for d in 0..3 {
        let sum: f64 = modes.modes.iter().map(|m| m.participation[d].powi(2)).sum();
        assert!(
            rel(sum, total) < 1e-9,
            "direction {d}: Σ m_eff = {sum}, total {total}"
        );
        assert!(rel(modes.total_mass[d], total) < 1e-12);
        let pct: f64 = modes.modes.iter().map(|m| m.eff_mass_fraction[d]).sum();
        assert!((pct - 1.0).abs() < 1e-9);
    }
    // Frequencies ascending and all modes elastic.
    assert!(modes.modes.windows(2).all(|p| p[0].freq_hz <= p[1].freq_hz));
    assert!(modes.modes.iter().all(|m| !m.rigid));
}

#[test]
fn stiffness_matches_finite_differences_of_the_residual() {
    let w = chain(true);
    let eq = equilibrium(&w, &EquilibriumOptions::default()).expect("eq");
    let lin = linearize(&w, &eq).expect("lin");
    let n = lin.n();
    let h = 1e-7;
    let mut fd = DMatrix::zeros(n, n);
    for j in 0..n {
        let mut dq = DVector::zeros(n);
        dq[j] = h;
        let rp = residual(&w, &lin.perturbed(&eq, &dq)).expect("r+");
        dq[j] = -h;
        let rm = residual(&w, &lin.perturbed(&eq, &dq)).expect("r-");
        fd.set_column(j, &(-(rp - rm) / (2.0 * h)));
    }
    let err = (&fd - &lin.k).amax() / lin.k.amax();
    println!(
        "K vs finite differences: {err:.2e}; equilibrium iterations {}",
        eq.iterations
    );
    assert!(err < 1e-6, "{err:.2e}");
}

/// Inverted pendulum: one body whose COM is h above a bushing at the ground. In the sagittal
/// plane (z, θ about x) the potential U = ½k_y(Y − h cos θ)² + ½k_z(Z − h sin θ)² + ½k_r θ² + mgY
/// gives, at equilibrium Y₀ = h − mg/k_y, K = [[k_z, −k_z h], [−k_z h, k_z h² + k_r − m g h]].
#[test]
fn gravity_lowers_rocking_by_the_hand_calculation() {
    let (m, h, ic) = (5.0, 0.4, 0.05);
    let (ky, kz, kr) = (2e5, 1e5, 60.0);
    let build = |gravity: bool| {
        let mut w = World::new(WorldOptions {
            gravity: if gravity { v(0.0, -9.81, 0.0) } else { Vector::ZERO },
            ..Default::default()
        });
        let g = w.ground();
        let b = body(&mut w, "stack", v(0.0, h, 0.0), m, v(ic, ic, ic));
        bushing(
            &mut w,
            Some(g),
            b,
            Vector::ZERO,
            [1e5, ky, kz, kr, 80.0, 70.0],
            [0.0; 6],
        );
        w
    };
    let sagittal = |gravity: bool| {
        let kth = kz * h * h + kr - if gravity { m * 9.81 * h } else { 0.0 };
        // det([[kz − λm, −kz h], [−kz h, kth − λ ic]]) = 0
        let (a, b, c) = (m * ic, -(kz * ic + kth * m), kz * kth - kz * kz * h * h);
        let disc = (b * b - 4.0 * a * c).sqrt();
        ((-b - disc) / (2.0 * a)).sqrt() / (2.0 * PI)
    };
    for gravity in [false, true] {
        let w = build(gravity);
        let eq = equilibrium(&w, &EquilibriumOptions::default()).expect("eq");
        let lin = linearize(&w, &eq).expect("lin");
        let modes = modes(&lin).expect("modes");
        let f = sagittal(gravity);
        let best = modes
            .modes
            .iter()
            .map(|md| rel(md.freq_hz, f))
            .fold(f64::INFINITY, f64::min);
        println!("gravity {gravity}: hand {f:.6} Hz, closest relative error {best:.2e}");
        assert!(best < 1e-9, "gravity {gravity}: {f} Hz not found ({best:.2e})");
    }
    assert!(sagittal(true) < 0.9 * sagittal(false));
}

#[test]
fn unstable_equilibrium_is_reported_with_its_body() {
    let mut w = World::new(WorldOptions {
        gravity: v(0.0, -9.81, 0.0),
        ..Default::default()
    });
    let g = w.ground();
    let b = body(&mut w, "head", v(0.0, 0.5, 0.0), 5.0, v(0.02, 0.02, 0.02));
    // m g h = 24.5 N·m/rad > k_r = 5: buckles.
    bushing(
        &mut w,
        Some(g),
        b,
        Vector::ZERO,
        [1e6, 1e6, 1e6, 5.0, 50.0, 50.0],
        [0.0; 6],
    );
    let eq = equilibrium(&w, &EquilibriumOptions::default()).expect("the upright posture is an equilibrium");
    let err = modes(&linearize(&w, &eq).expect("lin"))
        .expect_err("unstable")
        .to_string();
    assert!(err.contains("unstable") && err.contains("head"), "{err}");
}

#[test]
fn unheld_body_and_non_equilibrium_are_clear_errors() {
    let mut w = World::new(WorldOptions {
        gravity: v(0.0, -9.81, 0.0),
        ..Default::default()
    });
    let g = w.ground();
    let a = body(&mut w, "held", v(0.0, 0.1, 0.0), 1.0, v(0.01, 0.01, 0.01));
    bushing(&mut w, Some(g), a, Vector::ZERO, [1e4; 6], [0.0; 6]);
    let _free = body(&mut w, "floating", v(0.0, 0.5, 0.0), 1.0, v(0.01, 0.01, 0.01));
    let err = equilibrium(&w, &EquilibriumOptions::default())
        .expect_err("nothing holds 'floating'")
        .to_string();
    assert!(err.contains("floating"), "{err}");
    // Linearizing at the unloaded posture under gravity is refused.
    let mut w = World::new(WorldOptions {
        gravity: v(0.0, -9.81, 0.0),
        ..Default::default()
    });
    let g = w.ground();
    let a = body(&mut w, "held", v(0.0, 0.1, 0.0), 1.0, v(0.01, 0.01, 0.01));
    bushing(&mut w, Some(g), a, Vector::ZERO, [1e4; 6], [0.0; 6]);
    let err = linearize(&w, &Equilibrium::current(&w, true))
        .expect_err("not an equilibrium")
        .to_string();
    assert!(
        err.contains("not an equilibrium") && err.contains("held"),
        "{err}"
    );
}

#[test]
fn singular_mass_is_reported() {
    let mut w = World::new(WorldOptions::default());
    let g = w.ground();
    let a = body(&mut w, "massless", v(0.0, 0.1, 0.0), 1.0, v(0.0, 0.0, 0.0));
    bushing(&mut w, Some(g), a, Vector::ZERO, [1e4; 6], [0.0; 6]);
    let err = modes(&linearize(&w, &Equilibrium::current(&w, false)).expect("lin"))
        .expect_err("singular")
        .to_string();
    assert!(err.contains("massless") && err.contains("mass matrix"), "{err}");
}

/// A bushing whose frames are offset from the COM and rotated: the lowest linear mode's frequency
/// equals the frequency of rapier free vibration started along that mode shape.
#[test]
fn offset_rotated_frames_match_time_domain_within_half_percent() {
    let mut w = World::new(WorldOptions {
        dt: 2e-5,
        time_step: TimeStepPolicy::Error,
        ..Default::default()
    });
    let g = w.ground();
    let h = w
        .insert_body(
            "b",
            RigidBodyBuilder::dynamic()
                .translation(v(0.05, 0.3, -0.02))
                .rotation(v(0.2, -0.4, 0.1))
                .additional_mass_properties(MassProperties::with_principal_inertia_frame(
                    v(0.01, -0.02, 0.0),
                    2.0,
                    v(0.01, 0.02, 0.015),
                    Rotation::from_rotation_x(0.4),
                )),
        )
        .expect("b");
    let b = BushingBuilder::new(Some(g), Some(h))
        .name("mount")
        .frame_a(Pose::new(v(0.03, 0.2, 0.0), v(0.3, 0.1, -0.2)))
        .frame_c(w.body(h).expect("b").position().inverse() * Pose::new(v(0.03, 0.2, 0.0), v(0.3, 0.1, -0.2)))
        .stiffness(Matrix6::from_diagonal(&[3e4, 5e4, 4e4, 30.0, 60.0, 45.0].into()))
        .build()
        .expect("bushing");
    w.bushings.insert(b);
    let eq = Equilibrium::current(&w, false);
    let lin = linearize(&w, &eq).expect("lin");
    let modes = modes(&lin).expect("modes");
    let f = modes.modes[0].freq_hz;
    let phi = modes.shapes.column(0);
    let scale = 1e-3 / phi.amax();
    let rb = w.body_mut(h).expect("b");
    rb.set_linvel(v(phi[0], phi[1], phi[2]) * scale, true);
    rb.set_angvel(v(phi[3], phi[4], phi[5]) * scale, true);
    let dominant = (0..6)
        .max_by(|&a, &b| phi[a].abs().total_cmp(&phi[b].abs()))
        .expect("dof");
    let mut prev = 0.0;
    let mut crossings = Vec::new();
    let com0 = w.body(h).expect("b").center_of_mass();
    let steps = (20.0 / f / 2e-5) as usize;
    for s in 0..steps {
        w.step().expect("step");
        let rb = w.body(h).expect("b");
        let x = if dominant < 3 {
            (rb.center_of_mass() - com0)[dominant]
        } else {
            rb.angvel()[dominant - 3]
        };
        if s > 0 && prev < 0.0 && x >= 0.0 {
            crossings.push((s as f64 + prev / (prev - x)) * 2e-5);
        }
        prev = x;
    }
    // 20 periods give 19 or 20 upward crossings.
    assert!(
        crossings.len() >= 19,
        "{} crossings in 20 periods",
        crossings.len()
    );
    let f_sim = (crossings.len() - 1) as f64 / (crossings[crossings.len() - 1] - crossings[0]);
    println!("linear {f:.5} Hz, rapier free vibration {f_sim:.5} Hz");
    assert!(rel(f_sim, f) < 5e-3, "{f_sim} vs {f}");
}

/// Damped modes from the state-space problem: one body on a bushing to ground, each axis with its
/// own damping ratio; the eigenvalues are −ζω ± iω√(1−ζ²) exactly.
#[test]
fn damped_modes_match_the_sdof_formula_per_axis() {
    let mut w = World::new(WorldOptions::default());
    let g = w.ground();
    let (m, i) = (2.0, v(0.01, 0.03, 0.05));
    let k = [1e4, 2e4, 3e4, 10.0, 20.0, 30.0];
    let zeta = [0.02, 0.05, 0.1, 0.2, 0.3, 0.6];
    let mass = |a: usize| if a < 3 { m } else { i[a - 3] };
    let c: [f64; 6] = std::array::from_fn(|a| 2.0 * zeta[a] * (k[a] * mass(a)).sqrt());
    let h = body(&mut w, "b", v(0.0, 0.3, 0.0), m, i);
    bushing(&mut w, Some(g), h, v(0.0, 0.3, 0.0), k, c);
    let lin = linearize(&w, &Equilibrium::current(&w, false)).expect("lin");
    let damped = damped_modes(&lin).expect("damped");
    assert_eq!(damped.len(), 6);
    for a in 0..6 {
        let wn = (k[a] / mass(a)).sqrt();
        let f = wn / (2.0 * PI);
        let d = damped
            .iter()
            .find(|d| rel(d.freq_hz, f) < 1e-9)
            .expect("axis mode");
        assert!(
            (d.damping_ratio - zeta[a]).abs() < 1e-9,
            "axis {a}: ζ {} vs {}",
            d.damping_ratio,
            zeta[a]
        );
        assert!(rel(d.damped_freq_hz, f * (1.0 - zeta[a] * zeta[a]).sqrt()) < 1e-9);
    }
}
