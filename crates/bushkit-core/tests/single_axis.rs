//! One body on one bushing to ground, each of the six axes alone: the simulated natural frequency
//! matches √(k/m)/2π or √(k/I)/2π, and the logarithmic decrement gives the damping ratio.

mod common;
use common::*;
use std::f64::consts::PI;

const MASS: f64 = 2.0;
const INERTIA: [f64; 3] = [0.02, 0.03, 0.05];
const K: [f64; 6] = [2.0e4, 5.0e4, 3.0e4, 40.0, 90.0, 150.0];

fn axis_mass(axis: usize) -> f64 {
    if axis < 3 { MASS } else { INERTIA[axis - 3] }
}

/// Simulate with an initial velocity along `axis`; return the coordinate time history.
fn simulate(axis: usize, c: [f64; 6], cycles: f64) -> (Vec<f64>, f64) {
    let omega = (K[axis] / axis_mass(axis)).sqrt();
    let dt = 2.0 * PI / omega / 400.0;
    let (mut w, h) = single_body(MASS, v(INERTIA[0], INERTIA[1], INERTIA[2]), K, c, dt);
    let mut e = [0.0; 3];
    e[axis % 3] = if axis < 3 { 1e-3 * omega } else { 1e-2 * omega };
    let rb = w.body_mut(h).expect("body");
    if axis < 3 {
        rb.set_linvel(v(e[0], e[1], e[2]), true);
    } else {
        rb.set_angvel(v(e[0], e[1], e[2]), true);
    }
    let n = (cycles * 400.0) as usize;
    let mut xs = Vec::with_capacity(n);
    for _ in 0..n {
        w.step().expect("step");
        let rb = w.body(h).expect("body");
        let x = if axis < 3 {
            rb.translation()[axis]
        } else {
            bushkit_core::math::rotation_log(&bushkit_core::math::M3::<f64>::from_quat(
                rb.position().rotation,
            ))
            .0[axis - 3]
        };
        xs.push(x);
    }
    (xs, dt)
}

/// Upward zero crossings, linearly interpolated \[s\].
fn crossings(xs: &[f64], dt: f64) -> Vec<f64> {
    let mut t = Vec::new();
    for i in 1..xs.len() {
        if xs[i - 1] < 0.0 && xs[i] >= 0.0 {
            let f = xs[i - 1] / (xs[i - 1] - xs[i]);
            t.push((i as f64 + f) * dt);
        }
    }
    t
}

#[test]
fn natural_frequency_each_axis_within_0_1_percent() {
    for axis in 0..6 {
        let (xs, dt) = simulate(axis, [0.0; 6], 20.5);
        let t = crossings(&xs, dt);
        let periods = (t.len() - 1) as f64;
        let f_sim = periods / (t[t.len() - 1] - t[0]);
        let f_exact = (K[axis] / axis_mass(axis)).sqrt() / (2.0 * PI);
        let err = (f_sim / f_exact - 1.0).abs();
        println!("axis {axis}: simulated {f_sim:.6} Hz, analytic {f_exact:.6} Hz, error {err:.2e}");
        assert!(err < 1e-3, "axis {axis}: {f_sim} vs {f_exact} (error {err:.2e})");
    }
}

#[test]
fn log_decrement_gives_damping_ratio_within_1_percent() {
    let zeta = 0.05;
    for axis in 0..6 {
        let mut c = [0.0; 6];
        c[axis] = 2.0 * zeta * (K[axis] * axis_mass(axis)).sqrt();
        let (xs, _) = simulate(axis, c, 6.0);
        // Peaks (local maxima), refined by a parabola through three samples.
        let mut peaks = Vec::new();
        for i in 1..xs.len() - 1 {
            if xs[i] > xs[i - 1] && xs[i] >= xs[i + 1] && xs[i] > 0.0 {
                let (a, b, cc) = (xs[i - 1], xs[i], xs[i + 1]);
                let denom = a - 2.0 * b + cc;
                let off = 0.5 * (a - cc) / denom;
                peaks.push(b - 0.25 * (a - cc) * off);
            }
        }
        let n = peaks.len() - 1;
        let delta = (peaks[0] / peaks[n]).ln() / n as f64;
        let zeta_sim = delta / (4.0 * PI * PI + delta * delta).sqrt();
        let err = (zeta_sim / zeta - 1.0).abs();
        println!("axis {axis}: ζ from log decrement {zeta_sim:.6} (target {zeta}), error {err:.2e}");
        assert!(err < 0.01, "axis {axis}: ζ = {zeta_sim}");
    }
}
