//! Calibration on a synthetic two-body assembly with known parameters recovers them from exact
//! targets (two tracked mode frequencies and a transmissibility peak).

use bushkit_assembly::Assembly;
use bushkit_calibrate::*;
use bushkit_modal::{Axis, Motion};

const MODEL: &str = r#"
#![enable(implicit_some)]
Assembly(
    name: "two-mass",
    gravity: (0.0, -9.81, 0.0),
    parameters: { "k_low": 1.0, "k_up": 1.0, "c_scale": 1.0 },
    bodies: [
        Body(name: "pelvis", mass: 10.0, inertia: Principal(moments: (0.1, 0.1, 0.1), rpy: (0, 0, 0)),
             pose: (xyz: (0, 0.1, 0), rpy: (0, 0, 0))),
        Body(name: "head", mass: 4.0, inertia: Principal(moments: (0.02, 0.02, 0.02), rpy: (0, 0, 0)),
             pose: (xyz: (0, 0.5, 0), rpy: (0, 0, 0))),
    ],
    elements: [
        Bushing(name: "seat", a: "ground", c: "pelvis", placement: World((xyz: (0, 0.1, 0), rpy: (0, 0, 0))),
                stiffness: Diagonal(("2e4*k_low", "5e4*k_low", "2e4*k_low", 400, 300, 400)),
                damping: Ratio(zeta: "0.1*c_scale")),
        Bushing(name: "spine", a: "pelvis", c: "head", placement: World((xyz: (0, 0.3, 0), rpy: (0, 0, 0))),
                stiffness: Diagonal(("1e4*k_up", "3e4*k_up", "1e4*k_up", "200*k_up", 150, "200*k_up")),
                damping: Ratio(zeta: "0.1*c_scale")),
    ],
    inputs: [Input(name: "seat", body: "ground")],
    outputs: [Output(name: "head", body: "head", point: None)],
)
"#;

fn spec(values: [f64; 4], prior: Option<f64>) -> CalibrationSpec {
    let grid: Vec<f64> = (1..=600).map(|i| 0.05 * i as f64).collect();
    // Both modes move along y, the default up: the lower one with the chain in phase on its
    // seat (vertical), the upper one stretching the spine bushing (axial).
    let axial = |near: f64, motion: Motion| ModeSelector {
        near_hz: near,
        kind: Some(motion),
        relevant_in: None,
        min_eff_mass: None,
        window_hz: None,
        most_relevant_in: None,
    };
    let peak = PeakSpec {
        input: "ground".into(),
        output: "head".into(),
        channel: Axis::Y,
        window_hz: (1.0, 30.0),
    };
    CalibrationSpec {
        parameters: ["k_low", "k_up", "c_scale"]
            .iter()
            .map(|n| ParameterSpec {
                name: (*n).into(),
                lower: 0.1,
                upper: 10.0,
                prior_sigma_ln: prior,
                prior_center: None,
            })
            .collect(),
        targets: vec![
            Target {
                name: "axial 1".into(),
                kind: TargetKind::ModeFrequency(axial(8.0, Motion::Vertical)),
                value: values[0],
                sigma: 0.01,
            },
            Target {
                name: "axial 2".into(),
                kind: TargetKind::ModeFrequency(axial(20.0, Motion::Axial)),
                value: values[1],
                sigma: 0.01,
            },
            Target {
                name: "peak".into(),
                kind: TargetKind::PeakFrequency(peak.clone()),
                value: values[2],
                sigma: 0.01,
            },
            Target {
                name: "peak amplitude".into(),
                kind: TargetKind::PeakAmplitude(peak),
                value: values[3],
                sigma: 0.01,
            },
        ],
        gravity: true,
        max_iterations: 50,
        freq_grid_hz: grid,
    }
}

#[test]
fn recovers_known_parameters_from_exact_targets() {
    let truth = [1.3, 0.8, 1.4];
    let mut asm = Assembly::from_str(MODEL, "two-mass.assembly.ron").expect("parse");
    asm.set_parameters(&[("k_low", truth[0]), ("k_up", truth[1]), ("c_scale", truth[2])])
        .expect("set");
    // Exact targets from the true model (selected from rough guesses, as a user would).
    let probe = spec([0.0; 4], None);
    let t = evaluate_targets(&asm, &probe).expect("targets");
    let values = [t[0].achieved, t[1].achieved, t[2].achieved, t[3].achieved];
    println!("targets from truth: {values:?}");
    // Start from the literature values (1, 1) and fit without a prior.
    asm.set_parameters(&[("k_low", 1.0), ("k_up", 1.0), ("c_scale", 1.0)])
        .expect("reset");
    let report = calibrate(&mut asm, &spec(values, None)).expect("calibrate");
    let names: Vec<&str> = report.parameters.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        names,
        ["k_low", "k_up", "c_scale"],
        "one result per parameter, in order"
    );
    for (p, want) in report.parameters.iter().zip(truth) {
        let rel = (p.fitted / want - 1.0).abs();
        println!(
            "{}: fitted {} (truth {want}), rel {rel:.2e}, constrained {}",
            p.name, p.fitted, p.constrained
        );
        assert!(rel < 1e-6, "{}: {} vs {want}", p.name, p.fitted);
        assert!(p.constrained);
    }
    assert!(report.converged);
    assert_eq!(report.targets.len(), 4, "one result per target");
    for (i, t) in report.targets.iter().enumerate() {
        assert!(t.rel_error.abs() < 1e-8, "{t:?}");
        // The two mode targets demand an axial mode, so their character is checked (and holds);
        // the peak targets have none to check.
        let want = if i < 2 { Some(true) } else { None };
        assert_eq!(t.character_ok, want, "{t:?}");
    }
    // The asset keeps the fitted values.
    assert!((asm.parameter("k_low").expect("k_low") / truth[0] - 1.0).abs() < 1e-6);
}

#[test]
fn prior_reports_unconstrained_parameters() {
    let mut asm = Assembly::from_str(MODEL, "two-mass.assembly.ron").expect("parse");
    let mut s = spec([9.0, 0.0, 0.0, 0.0], Some(0.5));
    // Only one target (the first axial mode's frequency): the damping scale is invisible to it.
    s.targets.truncate(1);
    let report = calibrate(&mut asm, &s).expect("calibrate");
    let c = report
        .parameters
        .iter()
        .find(|p| p.name == "c_scale")
        .expect("c_scale");
    assert!(!c.constrained, "{c:?}");
    assert!(
        (c.fitted - 1.0).abs() < 1e-6,
        "an unconstrained parameter stays at its prior: {c:?}"
    );
    assert!(
        report.targets[0].rel_error.abs() < 0.01,
        "{:?}",
        report.targets[0]
    );
}
