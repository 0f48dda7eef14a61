//! Calibration of a jointed RON model: the joint-spring stiffness of a compound pendulum (a
//! revolute joint with a spring, hung from the ground under gravity) fitted to a target
//! frequency from the hand formula f = √((k + m g l_c)/I_o)/(2π), I_o = I_c + m l_c², recovers
//! the stiffness the target was computed with.

use std::f64::consts::PI;

use bushkit_assembly::Assembly;
use bushkit_calibrate::*;

const G: f64 = 9.81;
/// Bob mass [kg], pivot-to-COM distance [m], inertia about the COM about the axis [kg·m²].
const M: f64 = 1.2;
const LC: f64 = 0.35;
const IC: f64 = 0.018;

fn model() -> String {
    format!(
        r#"
#![enable(implicit_some)]
Assembly(
    name: "sprung pendulum",
    gravity: (0.0, -{G}, 0.0),
    parameters: {{ "k_joint": 1.0 }},
    bodies: [
        Body(name: "bob", mass: {M}, inertia: Principal(moments: (0.012, 0.008, {IC}), rpy: (0, 0, 0)),
             pose: (xyz: (0.1, {y}, 0), rpy: (0, 0, 0))),
    ],
    joints: [
        Joint(name: "pivot", kind: Revolute(axis: (0, 0, 1)), parent: "ground", child: "bob",
              at: (xyz: (0.1, 1.0, 0)), damping: 0.02,
              spring: (stiffness: "2.5 * k_joint", reference: 0)),
    ],
)
"#,
        y = 1.0 - LC
    )
}

/// The hand frequency [Hz] for a joint stiffness k [N·m/rad].
fn hand_hz(k: f64) -> f64 {
    let io = IC + M * LC * LC;
    ((k + M * G * LC) / io).sqrt() / (2.0 * PI)
}

/// A spec fitting `k_joint` (bounds 0.1–100, prior centred on 1 when `prior_ln` is given) to the
/// swing mode at `target_hz` with standard deviation `sigma_hz`.
fn swing_spec(target_hz: f64, sigma_hz: f64, prior_ln: Option<f64>, iterations: usize) -> CalibrationSpec {
    CalibrationSpec {
        parameters: vec![ParameterSpec {
            name: "k_joint".into(),
            lower: 0.1,
            upper: 100.0,
            prior_sigma_ln: prior_ln,
            prior_center: prior_ln.map(|_| 1.0),
        }],
        targets: vec![Target {
            name: "swing".into(),
            kind: TargetKind::ModeFrequency(ModeSelector {
                near_hz: hand_hz(2.5),
                kind: None,
                relevant_in: None,
                min_eff_mass: None,
                window_hz: None,
                most_relevant_in: None,
            }),
            value: target_hz,
            sigma: sigma_hz,
        }],
        gravity: true,
        max_iterations: iterations,
        freq_grid_hz: Vec::new(),
    }
}

#[test]
fn a_joint_spring_stiffness_is_recovered_from_a_hand_frequency() {
    let truth = 3.7; // k_joint: stiffness 2.5·3.7 = 9.25 N·m/rad
    let target = hand_hz(2.5 * truth);
    let mut asm = Assembly::from_str(&model(), "pendulum.assembly.ron").unwrap_or_else(|e| panic!("{e}"));
    let spec = swing_spec(target, 0.001, None, 50);
    // The model's own frequency at the start is the hand value at k_joint = 1 (the selector's
    // guess), so the fit starts off target.
    let start = evaluate_targets(&asm, &spec).expect("targets");
    assert!(
        (start[0].achieved / hand_hz(2.5) - 1.0).abs() < 1e-9,
        "start {} Hz vs hand {} Hz",
        start[0].achieved,
        hand_hz(2.5)
    );
    let report = calibrate(&mut asm, &spec).expect("calibrate");
    assert!(report.converged, "{report:?}");
    let p = &report.parameters[0];
    println!("k_joint fitted {} (truth {truth}), target {target} Hz", p.fitted);
    assert!((p.fitted / truth - 1.0).abs() < 1e-6, "{} vs {truth}", p.fitted);
    assert!(p.constrained);
    assert!(
        report.targets[0].rel_error.abs() < 1e-9,
        "{:?}",
        report.targets[0]
    );
    assert!((asm.parameter("k_joint").expect("k_joint") / truth - 1.0).abs() < 1e-6);
    assert_eq!(
        asm.model()
            .joint("pivot")
            .and_then(|j| j.spring)
            .map(|s| s.stiffness)
            .map(|k| (k / (2.5 * truth) - 1.0).abs() < 1e-6),
        Some(true)
    );
}

/// The posterior standard deviation of ln(k_joint) by hand: one target of standard deviation
/// `sigma_hz` and a prior of width `prior_ln` give the Gauss–Newton information
/// `J² + 1/prior_ln²` with `J = (∂f/∂ln p)/sigma_hz`, `∂f/∂ln p = f·k/(2(k + m g l_c))` for the
/// joint stiffness `k = 2.5 p` (from `hand_hz`).
fn hand_posterior_sigma_ln(p: f64, sigma_hz: f64, prior_ln: f64) -> f64 {
    let k = 2.5 * p;
    let dfdx = hand_hz(k) * k / (2.0 * (k + M * G * LC));
    let j = dfdx / sigma_hz;
    1.0 / (j * j + 1.0 / (prior_ln * prior_ln)).sqrt()
}

#[test]
fn the_reported_uncertainty_is_that_of_the_returned_parameters() {
    let truth = 3.7;
    let (sigma_hz, prior_ln) = (0.01, 0.5);
    let spec = |iterations: usize| swing_spec(hand_hz(2.5 * truth), sigma_hz, Some(prior_ln), iterations);
    // Forward differences of step 1e-5 in ln p: a relative error of the order of the step in
    // ∂f/∂ln p, so 1e-4 is ten times what the difference can cost.
    let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-4;
    // No iteration: a report of the start point (it was all zeros before, as if unconstrained).
    let mut asm = Assembly::from_str(&model(), "pendulum.assembly.ron").unwrap_or_else(|e| panic!("{e}"));
    let r0 = calibrate(&mut asm, &spec(0)).expect("calibrate");
    let p0 = &r0.parameters[0];
    let want0 = hand_posterior_sigma_ln(1.0, sigma_hz, prior_ln);
    println!("start: σ ln p {} (hand {want0})", p0.posterior_sigma_ln);
    assert_eq!(p0.fitted, 1.0);
    assert!(
        close(p0.posterior_sigma_ln, want0),
        "{} vs {want0}",
        p0.posterior_sigma_ln
    );
    assert!(p0.constrained);
    // One iteration from off target: the step is accepted, so the uncertainty must be evaluated
    // at the new point, not at the start.
    let mut asm = Assembly::from_str(&model(), "pendulum.assembly.ron").unwrap_or_else(|e| panic!("{e}"));
    let r1 = calibrate(&mut asm, &spec(1)).expect("calibrate");
    let p1 = &r1.parameters[0];
    let want1 = hand_posterior_sigma_ln(p1.fitted, sigma_hz, prior_ln);
    println!(
        "one step: k_joint {} , σ ln p {} (hand at the result {want1}, at the start {want0})",
        p1.fitted, p1.posterior_sigma_ln
    );
    assert!((p1.fitted - 1.0).abs() > 0.1, "the step was taken: {}", p1.fitted);
    assert!(!close(want1, want0), "the two points must differ in uncertainty");
    assert!(
        close(p1.posterior_sigma_ln, want1),
        "{} vs {want1}",
        p1.posterior_sigma_ln
    );
}
