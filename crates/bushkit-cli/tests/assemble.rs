//! `bushkit simulate --assemble`, `--within-limits` and `--lift`, against numbers computed here:
//! Drake's Strandbeest assembled (energy before = the run's own initial elastic energy without
//! assembly, after < 1e-9 J, at rest without gravity), the open-loop warning, and the single
//! degree of freedom lifted by h (gravity potential + m·g·h, bushing energy ½·k·h²).

use std::path::Path;
use std::process::{Command, Output};

use serde_json::Value;

fn data(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
        .display()
        .to_string()
}

fn bushkit(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bushkit"))
        .args(args)
        .env("CI", "1")
        .output()
        .expect("run bushkit")
}

fn ok_json(args: &[&str]) -> (Value, String) {
    let o = bushkit(args);
    let (out, err) = (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    );
    assert!(o.status.success(), "bushkit {args:?} failed:\n{out}{err}");
    (serde_json::from_str(&out).expect("JSON"), err)
}

fn num(v: &Value, path: &[&str]) -> f64 {
    let mut v = v;
    for p in path {
        v = &v[*p];
    }
    v.as_f64()
        .unwrap_or_else(|| panic!("{path:?} is not a number: {v}"))
}

#[test]
fn strandbeest_assembled_starts_closed_and_stays_at_rest() {
    let file = data("drake/StrandbeestBushings.urdf");
    let common = [
        "simulate",
        file.as_str(),
        "--duration",
        "0.01",
        "--dt",
        "1e-3",
        "--integrator",
        "implicit",
        "--gravity",
        "off",
        "--json",
    ];
    let (open, err) = ok_json(&common);
    assert!(err.contains("loops left open?"), "{err}");
    let e_open = num(&open, &["energy", "initial", "elastic"]);
    assert!(e_open > 1e5, "{e_open} J");

    let mut args = common.to_vec();
    args.extend(["--assemble", "--within-limits"]);
    let (closed, err) = ok_json(&args);
    assert!(err.contains("assembled in"), "{err}");
    assert!(!err.contains("outside its limits"), "{err}");
    assert!(!err.contains("loops left open?"), "{err}");
    let a = &closed["assembly"];
    assert!((num(a, &["energy_before_j"]) - e_open).abs() <= 1e-9 * e_open);
    assert!(num(a, &["energy_after_j"]) < 1e-9);
    let dx = a["largest_deflection"][1].as_f64().expect("deflection");
    assert!(dx < 1e-9, "{dx} m");
    assert!(num(&closed, &["energy", "initial", "elastic"]) < 1e-9);
    // An equilibrium without gravity: nothing moves.
    assert!(num(&closed, &["energy", "final", "kinetic"]) < 1e-9);
}

#[test]
fn within_limits_needs_assemble() {
    let o = bushkit(&[
        "simulate",
        &data("sdof.assembly.ron"),
        "--duration",
        "0.01",
        "--within-limits",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--assemble"));
}

#[test]
fn lift_raises_the_bodies_against_gravity() {
    // 1 kg on a 1000 N/m bushing, gravity (0, -9.81, 0) m/s²: lifted by 0.5 m the potential rises
    // by m·g·h = 4.905 J and the bushing stores ½·k·h² = 125 J.
    let file = data("sdof.assembly.ron");
    let base = [
        "simulate",
        file.as_str(),
        "--duration",
        "0.001",
        "--dt",
        "1e-3",
        "--json",
    ];
    let (a, _) = ok_json(&base);
    let mut args = base.to_vec();
    args.extend(["--lift", "0.5"]);
    let (b, err) = ok_json(&args);
    assert!(
        err.contains("lifted every free body by 0.5 m along (0, 1, 0)"),
        "{err}"
    );
    let dg = num(&b, &["energy", "initial", "gravity"]) - num(&a, &["energy", "initial", "gravity"]);
    assert!((dg - 1.0 * 9.81 * 0.5).abs() < 1e-9, "{dg}");
    let e = num(&b, &["energy", "initial", "elastic"]);
    assert!((e - 0.5 * 1000.0 * 0.25).abs() < 1e-9, "{e}");
}
