//! Frequency sweeps against the analytic SDOF base-excitation transmissibility, linear against
//! time domain on a multi-body assembly, thread-count determinism, and bad input.

use bushkit_core::rapier::prelude::*;
use bushkit_core::{BushingBuilder, LinearSpringBuilder, World, WorldOptions};
use bushkit_modal::{Axis, Equilibrium, EquilibriumOptions, equilibrium, linearize};
use bushkit_sweep::*;
use nalgebra::Matrix6;
use std::f64::consts::PI;

fn v(x: f64, y: f64, z: f64) -> Vector {
    Vector::new(x, y, z)
}

const M: f64 = 2.0;
const K: f64 = 8e3;
const ZETA: f64 = 0.08;

fn sdof() -> Result<World, String> {
    let mut w = World::new(WorldOptions::default());
    let g = w.ground();
    let h = w
        .insert_body(
            "mass",
            RigidBodyBuilder::dynamic()
                .translation(v(0.0, 0.2, 0.0))
                .additional_mass_properties(MassProperties::new(Vector::ZERO, M, v(0.01, 0.01, 0.01))),
        )
        .map_err(|e| e.to_string())?;
    let c = 2.0 * ZETA * (K * M).sqrt();
    let b = BushingBuilder::new(Some(g), Some(h))
        .name("mount")
        .frame_a(Pose::from_translation(v(0.0, 0.2, 0.0)))
        .stiffness(Matrix6::from_diagonal(&[5e4, K, 5e4, 500.0, 500.0, 500.0].into()))
        .damping(Matrix6::from_diagonal(&[1.0, c, 1.0, 0.1, 0.1, 0.1].into()))
        .build()
        .map_err(|e| e.to_string())?;
    w.bushings.insert(b);
    Ok(w)
}

fn analytic(f: f64) -> f64 {
    let r = f / ((K / M).sqrt() / (2.0 * PI));
    let n = 1.0 + (2.0 * ZETA * r).powi(2);
    let d = (1.0 - r * r).powi(2) + (2.0 * ZETA * r).powi(2);
    (n / d).sqrt()
}

#[test]
fn sdof_linear_and_time_domain_match_the_analytic_transmissibility() {
    let w = sdof().expect("world");
    let eq = Equilibrium::current(&w, false);
    let lin = linearize(&w, &eq).expect("lin");
    let resp = LinearResponse::new(&lin);
    let fn_hz = (K / M).sqrt() / (2.0 * PI);
    let freqs: Vec<f64> = [0.3, 0.5, 0.8, 0.95, 1.0, 1.05, 1.2, 1.5, 2.0, 3.0]
        .iter()
        .map(|r| r * fn_hz)
        .collect();
    let input = resp.base_body("ground").expect("ground");
    let out = OutputPoint {
        body: resp.free_body("mass").expect("mass"),
        offset: [0.0; 3],
    };
    let tr = resp
        .transmissibility(input, Axis::Y, &out, Axis::Y, &freqs)
        .expect("frf");
    assert_eq!(tr.len(), freqs.len(), "one value per frequency");
    for (f, t) in freqs.iter().zip(&tr) {
        let e = (t.norm() / analytic(*f) - 1.0).abs();
        assert!(
            e < 1e-9,
            "linear at {f:.3} Hz: {} vs {} ({e:.2e})",
            t.norm(),
            analytic(*f)
        );
    }
    let spec = TimeSweepSpec::new("ground", Axis::Y, "mass", Axis::Y, 1.15, freqs.clone());
    let pts = time_sweep(&sdof, &lin, &eq, &spec).expect("time sweep");
    let swept: Vec<f64> = pts.iter().map(|p| p.freq_hz).collect();
    assert_eq!(swept, freqs, "one point per requested frequency, in order");
    let mut worst: f64 = 0.0;
    for p in &pts {
        let a = analytic(p.freq_hz);
        let e = (p.tr_harmonic / a - 1.0).abs().max((p.tr / a - 1.0).abs());
        println!(
            "{:8.4} Hz: analytic {a:.5}, time-domain max {:.5}, harmonic {:.5}, {} periods, dt {:.2e}",
            p.freq_hz, p.tr, p.tr_harmonic, p.periods, p.dt
        );
        worst = worst.max(e);
        assert!(p.converged);
    }
    println!("worst time-domain error {worst:.2e}");
    assert!(worst < 5e-3, "{worst:.2e}");
}

fn chain() -> Result<World, String> {
    let mut w = World::new(WorldOptions {
        gravity: v(0.0, -9.81, 0.0),
        ..Default::default()
    });
    let g = w.ground();
    let mut prev = g;
    let mut handles = Vec::new();
    for n in 0..6 {
        let y = 0.1 + 0.08 * n as f64;
        let z = 0.01 * n as f64;
        let h = w
            .insert_body(
                &format!("T{}", n + 1),
                RigidBodyBuilder::dynamic()
                    .translation(v(0.0, y, z))
                    .additional_mass_properties(MassProperties::new(
                        v(0.0, 0.0, 0.005),
                        1.0 + 0.2 * n as f64,
                        v(0.004, 0.006, 0.005),
                    )),
            )
            .map_err(|e| e.to_string())?;
        let at = v(0.0, y - 0.04, z);
        let pa = w.body(prev).ok_or("prev")?.position().inverse() * at;
        let pc = w.body(h).ok_or("h")?.position().inverse() * at;
        let k = [4e4, 9e4, 5e4, 150.0, 90.0, 120.0];
        let c = [30.0, 40.0, 30.0, 0.3, 0.2, 0.25];
        let b = BushingBuilder::new(Some(prev), Some(h))
            .name(format!("j{n}"))
            .frame_a(Pose::from_translation(pa))
            .frame_c(Pose::from_translation(pc))
            .stiffness(Matrix6::from_diagonal(&k.into()))
            .damping(Matrix6::from_diagonal(&c.into()))
            .build()
            .map_err(|e| e.to_string())?;
        w.bushings.insert(b);
        prev = h;
        handles.push(h);
    }
    let vis = w
        .insert_body(
            "V",
            RigidBodyBuilder::dynamic()
                .translation(v(0.0, 0.3, 0.08))
                .locked_axes(LockedAxes::ROTATION_LOCKED)
                .additional_mass_properties(MassProperties::new(Vector::ZERO, 0.8, v(1e-3, 1e-3, 1e-3))),
        )
        .map_err(|e| e.to_string())?;
    let pa = w.body(handles[2]).ok_or("t3")?.position().inverse() * v(0.0, 0.3, 0.08);
    let b = BushingBuilder::new(Some(handles[2]), Some(vis))
        .name("visc")
        .frame_a(Pose::from_translation(pa))
        .stiffness(Matrix6::from_diagonal(&[2e3, 4e3, 2e3, 0.0, 0.0, 0.0].into()))
        .damping(Matrix6::from_diagonal(&[5.0, 5.0, 5.0, 0.0, 0.0, 0.0].into()))
        .build()
        .map_err(|e| e.to_string())?;
    w.bushings.insert(b);
    let s = LinearSpringBuilder::new(Some(handles[5]), Some(vis))
        .name("spring")
        .stiffness(3e3)
        .damping(4.0)
        .free_length(0.18)
        .build()
        .map_err(|e| e.to_string())?;
    w.springs.insert(s);
    Ok(w)
}

#[test]
fn multibody_time_domain_matches_linear_within_one_percent_on_the_paper_preset() {
    let w = chain().expect("world");
    let eq = equilibrium(&w, &EquilibriumOptions::default()).expect("eq");
    let lin = linearize(&w, &eq).expect("lin");
    let resp = LinearResponse::new(&lin);
    // The paper's 40 frequencies, 0.5 … 20 Hz (the spine study's preset).
    let preset_freqs_hz: Vec<f64> = (1..=40).map(|i| 0.5 * f64::from(i)).collect();
    let input = resp.base_body("ground").expect("ground");
    let out = OutputPoint {
        body: resp.free_body("T6").expect("T6"),
        offset: [0.0; 3],
    };
    let mut worst: f64 = 0.0;
    for ch in [Axis::Y, Axis::Z] {
        let tr = resp
            .transmissibility(input, ch, &out, ch, &preset_freqs_hz)
            .expect("frf");
        let spec = TimeSweepSpec::new("ground", ch, "T6", ch, 0.01, preset_freqs_hz.clone());
        let pts = time_sweep(&chain, &lin, &eq, &spec).expect("sweep");
        assert!(!preset_freqs_hz.is_empty());
        assert_eq!(tr.len(), preset_freqs_hz.len());
        assert_eq!(pts.len(), preset_freqs_hz.len());
        for (p, t) in pts.iter().zip(&tr) {
            let e = (p.tr_harmonic / t.norm() - 1.0).abs();
            worst = worst.max(e);
            assert!(
                e < 0.01,
                "{ch:?} {} Hz: time {} vs linear {}",
                p.freq_hz,
                p.tr_harmonic,
                t.norm()
            );
        }
    }
    println!(
        "worst time-vs-linear relative difference: {worst:.2e}; bandwidth {}",
        resp.bandwidth()
    );
}

#[test]
fn bit_identical_with_one_and_two_threads() {
    let w = chain().expect("world");
    let eq = equilibrium(&w, &EquilibriumOptions::default()).expect("eq");
    let lin = linearize(&w, &eq).expect("lin");
    let mut spec = TimeSweepSpec::new("ground", Axis::Y, "T6", Axis::Y, 1.15, vec![1.0, 3.0, 5.0, 7.0]);
    spec.progress = false;
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool")
            .install(|| time_sweep(&chain, &lin, &eq, &spec).expect("sweep"))
    };
    let (a, b) = (run(1), run(2));
    assert_eq!((a.len(), b.len()), (4, 4), "one point per frequency");
    for (p, q) in a.iter().zip(&b) {
        assert_eq!(p.tr.to_bits(), q.tr.to_bits());
        assert_eq!(p.tr_harmonic.to_bits(), q.tr_harmonic.to_bits());
        assert_eq!(p.phase_deg.to_bits(), q.phase_deg.to_bits());
    }
}

#[test]
fn bad_input_gives_clear_errors() {
    let w = sdof().expect("world");
    let eq = Equilibrium::current(&w, false);
    let lin = linearize(&w, &eq).expect("lin");
    let run = |spec: TimeSweepSpec| {
        time_sweep(&sdof, &lin, &eq, &spec)
            .expect_err("must fail")
            .to_string()
    };
    let m = run(TimeSweepSpec::new(
        "nowhere",
        Axis::Y,
        "mass",
        Axis::Y,
        1.0,
        vec![1.0],
    ));
    assert!(m.contains("nowhere"), "{m}");
    let m = run(TimeSweepSpec::new(
        "mass",
        Axis::Y,
        "mass",
        Axis::Y,
        1.0,
        vec![1.0],
    ));
    assert!(m.contains("free body"), "{m}");
    for a in [0.0, -1.0, f64::NAN] {
        let m = run(TimeSweepSpec::new(
            "ground",
            Axis::Y,
            "mass",
            Axis::Y,
            a,
            vec![1.0],
        ));
        assert!(m.contains("amplitude"), "{m}");
    }
    let m = run(TimeSweepSpec::new(
        "ground",
        Axis::Y,
        "mass",
        Axis::Y,
        1.0,
        vec![-2.0],
    ));
    assert!(m.contains("frequency"), "{m}");
    let mut s = TimeSweepSpec::new("ground", Axis::Y, "mass", Axis::Y, 1.0, vec![100.0]);
    s.dt = Some(1e-3);
    let m = run(s);
    assert!(m.contains("not resolved"), "{m}");
    // A fixed dt above the stability limit diverges → reported, naming the element.
    let mut s = TimeSweepSpec::new("ground", Axis::Y, "mass", Axis::Y, 1.0, vec![1.0]);
    s.dt = Some(0.02);
    let m = run(s);
    assert!(
        m.contains("1 Hz") && m.contains("stable limit") && m.contains("mount"),
        "{m}"
    );
    assert!(parse_freqs("0.5:20:0.5").expect("range").len() == 40);
    assert!(parse_freqs("1,2,x").is_err());
}

/// Apparent mass of the SDOF (force through the base over base acceleration) is m·T(ω), and the
/// 6×6 channel matrix holds the same transmissibility on its y–y entry and nothing across axes.
#[test]
fn apparent_mass_and_channel_matrix_of_the_sdof() {
    let w = sdof().expect("world");
    let lin = linearize(&w, &Equilibrium::current(&w, false)).expect("lin");
    let resp = LinearResponse::new(&lin);
    let input = resp.base_body("ground").expect("ground");
    let out = OutputPoint {
        body: resp.free_body("mass").expect("mass"),
        offset: [0.0; 3],
    };
    let freqs = [2.0, 6.0, 10.07, 15.0];
    let am = resp.apparent_mass(input, Axis::Y, &freqs).expect("apparent mass");
    let tr = resp
        .transmissibility(input, Axis::Y, &out, Axis::Y, &freqs)
        .expect("tr");
    let cm = resp.channel_matrix(input, &out, &freqs).expect("channel matrix");
    for k in 0..freqs.len() {
        assert!(
            (am[k] - tr[k] * M).norm() < 1e-9 * M * tr[k].norm(),
            "{} Hz",
            freqs[k]
        );
        assert!((am[k].norm() / (M * analytic(freqs[k])) - 1.0).abs() < 1e-9);
        assert!((cm[k][1][1] - tr[k]).norm() < 1e-12);
        assert!(
            cm[k][0][1].norm() < 1e-12 && cm[k][2][1].norm() < 1e-12,
            "no cross-axis response"
        );
    }
    assert!(resp.apparent_mass(input, Axis::Rx, &freqs).is_err());
}
