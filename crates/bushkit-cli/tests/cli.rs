//! The `bushkit` binary, run as a user runs it, on the small assemblies of `tests/data/`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn data(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
        .display()
        .to_string()
}

/// A fresh scratch directory for one test.
fn scratch(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("bushkit-cli")
        .join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create scratch dir");
    dir
}

fn bushkit(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bushkit"))
        .args(args)
        .env("CI", "1")
        .output()
        .expect("run bushkit")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs, asserts success, returns standard output.
fn ok(args: &[&str]) -> String {
    let o = bushkit(args);
    assert!(
        o.status.success(),
        "bushkit {args:?} failed:\n{}{}",
        stdout(&o),
        stderr(&o)
    );
    stdout(&o)
}

/// Runs, asserts exit code `code`, returns standard error.
fn fails(args: &[&str], code: i32) -> String {
    let o = bushkit(args);
    assert_eq!(
        o.status.code(),
        Some(code),
        "bushkit {args:?}:\n{}{}",
        stdout(&o),
        stderr(&o)
    );
    stderr(&o)
}

fn json(text: &str) -> Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("not JSON ({e}):\n{text}"))
}

/// The value after `key` on the summary line that starts with it.
fn summary<'a>(out: &'a str, key: &str) -> &'a str {
    out.lines()
        .map(str::trim)
        .find_map(|l| l.strip_prefix(key).map(str::trim))
        .unwrap_or_else(|| panic!("no `{key}` line in:\n{out}"))
}

#[test]
fn check_prints_the_summary() {
    let out = ok(&["check", &data("chain.assembly.ron")]);
    assert!(out.lines().next().is_some_and(|l| l.ends_with(": OK")), "{out}");
    assert_eq!(summary(&out, "assembly"), "chain");
    assert_eq!(summary(&out, "bodies"), "3 (3 free, 0 fixed)");
    assert_eq!(summary(&out, "bushings"), "3");
    assert_eq!(summary(&out, "springs"), "1");
    // 10 + 20 + 5 kg.
    assert_eq!(summary(&out, "total mass"), "35.000 kg (free bodies)");
    assert_eq!(summary(&out, "gravity"), "(0, -9.81, 0) m/s²");
    assert_eq!(summary(&out, "inputs"), "seat → ground");
    assert_eq!(summary(&out, "outputs"), "top → head (centre of mass)");
    assert_eq!(summary(&out, "parameters"), "4");
    assert_eq!(summary(&out, "warnings"), "0");
}

#[test]
fn check_of_a_broken_file_exits_1_with_positions() {
    let file = data("broken.assembly.ron");
    let err = fails(&["check", &file], 1);
    // Every error line is `file:line:col: error: message`.
    let errors: Vec<&str> = err.lines().filter(|l| l.contains(": error: ")).collect();
    assert_eq!(errors.len(), 2, "{err}");
    for line in &errors {
        let rest = line
            .strip_prefix(&format!("{file}:"))
            .unwrap_or_else(|| panic!("no file in {line}"));
        let mut parts = rest.splitn(3, ':');
        let line_no: usize = parts.next().and_then(|s| s.parse().ok()).expect("line number");
        let col: usize = parts.next().and_then(|s| s.parse().ok()).expect("column");
        assert!(line_no > 0 && col > 0, "{line}");
    }
    assert!(err.contains("unknown body `haed`"), "{err}");
    assert!(
        err.contains("`k_scal`") && err.contains("did you mean `k_scale`"),
        "{err}"
    );
}

#[test]
fn modes_json_has_the_keys_and_ascending_frequencies() {
    let out = ok(&["modes", &data("chain.assembly.ron"), "--json", "--count", "0"]);
    let v = json(&out);
    let modes = v["modes"].as_array().expect("modes array");
    assert_eq!(modes.len(), 18, "3 free bodies × 6 DOF");
    let mut keys: Vec<&str> = modes[0]
        .as_object()
        .expect("object")
        .keys()
        .map(String::as_str)
        .collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "damping_ratio",
            "eff_mass",
            "freq_hz",
            "index",
            "kind",
            "region",
            "relevant"
        ]
    );
    let mut eff_keys: Vec<&str> = modes[0]["eff_mass"]
        .as_object()
        .expect("eff_mass")
        .keys()
        .map(String::as_str)
        .collect();
    eff_keys.sort_unstable();
    assert_eq!(eff_keys, ["rx", "ry", "rz", "x", "y", "z"]);
    let freqs: Vec<f64> = modes
        .iter()
        .map(|m| m["freq_hz"].as_f64().expect("freq_hz"))
        .collect();
    assert!(freqs[0] > 0.0, "the chain is held: no rigid-body mode");
    assert!(freqs.windows(2).all(|w| w[0] <= w[1]), "{freqs:?}");
    for (i, m) in modes.iter().enumerate() {
        assert_eq!(m["index"].as_u64(), Some(i as u64 + 1));
        assert!(
            m["relevant"]
                .as_array()
                .is_some_and(|r| r.iter().all(Value::is_string))
        );
        assert!(m["kind"].is_string() && m["region"].is_string());
    }
    // Effective masses are fractions that add up to one per direction over all modes.
    for d in ["x", "y", "z", "rx", "ry", "rz"] {
        let each: Vec<f64> = modes
            .iter()
            .map(|m| m["eff_mass"][d].as_f64().expect("eff_mass value"))
            .collect();
        assert!(
            each.iter().all(|e| (0.0..=1.0 + 1e-9).contains(e)),
            "{d}: {each:?}"
        );
        let sum: f64 = each.iter().sum();
        assert!((sum - 1.0).abs() < 1e-6, "{d}: Σ = {sum}");
    }
    // The default count shows fewer.
    let v = json(&ok(&[
        "modes",
        &data("chain.assembly.ron"),
        "--json",
        "--count",
        "3",
    ]));
    assert_eq!(v["modes"].as_array().map(Vec::len), Some(3));
}

#[test]
fn modes_table_and_plots() {
    let dir = scratch("modes_plot");
    let out = ok(&[
        "modes",
        &data("chain.assembly.ron"),
        "--count",
        "4",
        "--plot",
        &dir.display().to_string(),
    ]);
    assert!(out.contains("showing 4 of 18 modes"), "{out}");
    assert!(
        out.contains("relevant") && out.contains("kind") && out.contains("region"),
        "{out}"
    );
    for i in 1..=4 {
        let svg = std::fs::read_to_string(dir.join(format!("mode_{i:02}.svg"))).expect("mode SVG");
        assert!(
            svg.contains("<svg") && svg.trim_end().ends_with("</svg>"),
            "mode {i}"
        );
        assert!(
            svg.contains("lateral (z–y)") && svg.contains("frontal (x–y)"),
            "mode {i}"
        );
        // Each of the three bodies in both views, deformed (red) over undeformed (grey).
        for colour in ["#FF0000", "#969696"] {
            let bodies = svg
                .split("<circle")
                .skip(1)
                .filter(|rest| {
                    rest.split('>')
                        .next()
                        .is_some_and(|tag| tag.contains(&format!("stroke=\"{colour}\"")))
                })
                .count();
            assert_eq!(bodies, 2 * 3, "mode {i}: {colour} bodies");
        }
    }
    assert!(!dir.join("mode_05.svg").exists());
}

#[test]
fn gravity_off_refuses_a_preloaded_posture_and_on_solves_it() {
    let file = data("preloaded.assembly.ron");
    let err = fails(&["modes", &file], 1);
    assert!(
        err.contains("not an equilibrium") && err.contains("--gravity on"),
        "{err}"
    );
    let out = ok(&["modes", &file, "--gravity", "on"]);
    assert!(out.contains("static equilibrium under gravity"), "{out}");
}

#[test]
fn linear_sweep_json_has_40_points() {
    let out = ok(&[
        "sweep",
        &data("chain.assembly.ron"),
        "--input",
        "seat",
        "--output",
        "top",
        "--channel",
        "y",
        "--method",
        "linear",
        "--freqs",
        "0.5:20:0.5",
        "--json",
    ]);
    let v = json(&out);
    let points = v["points"].as_array().expect("points");
    assert_eq!(points.len(), 40);
    for (i, p) in points.iter().enumerate() {
        let f = p["freq_hz"].as_f64().expect("freq_hz");
        assert!((f - 0.5 * (i + 1) as f64).abs() < 1e-9, "{f}");
        let (tr, h) = (
            p["tr"].as_f64().expect("tr"),
            p["tr_harmonic"].as_f64().expect("tr_harmonic"),
        );
        assert!(tr > 0.0 && tr == h, "linear: tr = tr_harmonic = |T|");
        assert!(p["phase_deg"].as_f64().is_some_and(|x| x.abs() <= 180.0));
    }
    // Quasi-static at 0.5 Hz, far below the first vertical mode (5.1 Hz): TR ≈ 1, in phase.
    let tr0 = points[0]["tr"].as_f64().unwrap_or(f64::NAN);
    assert!((tr0 - 1.0).abs() < 0.05, "{tr0}");
}

#[test]
fn time_and_both_sweeps_write_csv_and_plot() {
    let dir = scratch("sweep_both");
    let csv = dir.join("tr.csv");
    let svg = dir.join("tr.svg");
    let out = ok(&[
        "sweep",
        &data("chain.assembly.ron"),
        "--input",
        "ground",
        "--output",
        "head",
        "--channel",
        "z",
        "--method",
        "both",
        "--freqs",
        "1,3,8",
        "--json",
        "--csv",
        &csv.display().to_string(),
        "--plot",
        &svg.display().to_string(),
    ]);
    let v = json(&out);
    let time = v["points"].as_array().expect("time points");
    let linear = v["linear"].as_array().expect("linear points");
    assert_eq!((time.len(), linear.len()), (3, 3));
    for (t, l) in time.iter().zip(linear) {
        let (tt, tl) = (
            t["tr_harmonic"].as_f64().expect("tr"),
            l["tr"].as_f64().expect("tr"),
        );
        // Small amplitude, off resonance: the nonlinear model follows the linear one.
        assert!((tt - tl).abs() < 0.02 * tl, "time {tt} vs linear {tl}");
        assert_eq!(t["converged"].as_bool(), Some(true));
    }
    let text = std::fs::read_to_string(&csv).expect("csv");
    assert_eq!(
        text.lines().next(),
        Some("channel,method,freq_hz,tr,tr_harmonic,phase_deg,converged")
    );
    assert_eq!(text.lines().count(), 1 + 6);
    let svg = std::fs::read_to_string(&svg).expect("svg");
    assert!(svg.contains("<svg") && svg.trim_end().ends_with("</svg>"));
    // The linear curve through the three frequencies (palette colour 0), and the two
    // time-domain series as three markers each (colours 1 and 2), each also in the legend.
    let tags = |open: &str| -> Vec<String> {
        svg.split(open)
            .skip(1)
            .filter_map(|rest| rest.split('>').next().map(str::to_owned))
            .collect()
    };
    let attr = |tag: &str, name: &str| -> String {
        let key = format!(" {name}=\"");
        let start = tag.find(&key).map(|i| i + key.len()).expect("attribute");
        tag[start..].split('"').next().expect("value").to_owned()
    };
    let curves: Vec<Vec<String>> = tags("<polyline")
        .iter()
        .filter(|t| t.contains("stroke=\"#0072B2\""))
        .map(|t| attr(t, "points").split_whitespace().map(str::to_owned).collect())
        .collect();
    let curve = curves
        .iter()
        .find(|c| c.len() == 3)
        .unwrap_or_else(|| panic!("no 3-point linear curve in {curves:?}"));
    let curve_x: Vec<&str> = curve.iter().filter_map(|p| p.split(',').next()).collect();
    for colour in ["#D55E00", "#009E73"] {
        let markers: Vec<String> = tags("<circle")
            .iter()
            .filter(|t| t.contains(&format!("fill=\"{colour}\"")))
            .map(|t| attr(t, "cx"))
            .collect();
        assert_eq!(markers.len(), 3 + 1, "{colour}: 3 markers + legend");
        // The markers sit at the curve's frequencies.
        assert_eq!(markers[..3], curve_x, "{colour}");
    }
}

#[test]
fn export_json_has_the_bodies() {
    let dir = scratch("export");
    let out = ok(&["export", &data("chain.assembly.ron"), "--to", "json"]);
    let v = json(&out);
    let names: Vec<&str> = v["bodies"]
        .as_array()
        .expect("bodies")
        .iter()
        .filter_map(|b| b["name"].as_str())
        .collect();
    assert_eq!(names, ["pelvis", "trunk", "head"]);
    assert_eq!(v["bushings"].as_array().map(Vec::len), Some(3));
    // A --set change is resolved into the model: k_seat = 4e4 · k_scale.
    let file = dir.join("chain.json");
    ok(&[
        "export",
        &data("chain.assembly.ron"),
        "--to",
        "json",
        "--set",
        "k_scale=2",
        "-o",
        &file.display().to_string(),
    ]);
    let v = json(&std::fs::read_to_string(&file).expect("exported file"));
    assert_eq!(v["bushings"][0]["stiffness"][0][0].as_f64(), Some(8.0e4));
    // RON round trip.
    let ron = dir.join("chain.assembly.ron");
    ok(&[
        "export",
        &data("chain.assembly.ron"),
        "--to",
        "ron",
        "-o",
        &ron.display().to_string(),
    ]);
    let out = ok(&["check", &ron.display().to_string()]);
    assert_eq!(summary(&out, "bodies"), "3 (3 free, 0 fixed)");
}

#[test]
fn calibrate_with_a_tiny_spec() {
    let dir = scratch("calibrate");
    let report = dir.join("report.json");
    let written = dir.join("calibrated.assembly.ron");
    let out = ok(&[
        "calibrate",
        &data("chain.assembly.ron"),
        "--spec",
        &data("chain.calibration.ron"),
        "--json",
        &report.display().to_string(),
        "--write",
        &written.display().to_string(),
    ]);
    assert!(
        out.contains("axial mode 5.5 Hz") && out.contains("correlation"),
        "{out}"
    );
    let v = json(&std::fs::read_to_string(&report).expect("report"));
    let achieved = v["targets"][0]["achieved"].as_f64().expect("achieved");
    assert!((achieved - 5.5).abs() < 0.05, "{achieved}");
    let k = v["parameters"][0]["fitted"].as_f64().expect("fitted");
    // The axial mode sits on the seat bushing (∝ √k_scale): 5.10 Hz → 5.5 Hz wants k_scale ≈ 1.16..1.2.
    assert!(k > 1.1 && k < 1.3, "{k}");
    // The calibrated file loads and reproduces the fitted value.
    let out = ok(&["modes", &written.display().to_string(), "--json", "--count", "3"]);
    let f = json(&out)["modes"][2]["freq_hz"].as_f64().expect("freq");
    assert!((f - achieved).abs() < 1e-6, "{f} vs {achieved}");
}

#[test]
fn bad_input_gives_clear_errors() {
    let chain = data("chain.assembly.ron");
    let err = fails(&["modes", &chain, "--set", "k_scale"], 2);
    assert!(err.contains("NAME=VALUE"), "{err}");
    let err = fails(&["modes", &chain, "--set", "k_scale=abc"], 2);
    assert!(err.contains("not a number"), "{err}");
    let err = fails(&["modes", &chain, "--set", "k_scael=2"], 1);
    assert!(err.contains("unknown parameter `k_scael`"), "{err}");
    let err = fails(&["modes", &chain, "--set", "k_scale=-1"], 1);
    assert!(err.contains("--set k_scale=-1"), "{err}");
    let sweep = |output: &str, channel: &str| {
        vec![
            "sweep".to_owned(),
            chain.clone(),
            "--input".to_owned(),
            "ground".to_owned(),
            "--output".to_owned(),
            output.to_owned(),
            "--channel".to_owned(),
            channel.to_owned(),
        ]
    };
    let args = sweep("nose", "y");
    let err = fails(&args.iter().map(String::as_str).collect::<Vec<_>>(), 1);
    assert!(
        err.contains("unknown output or body `nose`") && err.contains("head"),
        "{err}"
    );
    let args = sweep("head", "w");
    let err = fails(&args.iter().map(String::as_str).collect::<Vec<_>>(), 2);
    assert!(err.contains("'w'") && err.contains("rx"), "{err}");
    let err = fails(
        &[
            "sweep",
            &chain,
            "--input",
            "trunk",
            "--output",
            "head",
            "--channel",
            "y",
        ],
        1,
    );
    assert!(err.contains("free body"), "{err}");
    let err = fails(&["sweep", &chain, "--preset", "paper", "--freqs", "3:1:1"], 1);
    assert!(err.contains("bad frequency list"), "{err}");
    let err = fails(&["check", "no/such/file.assembly.ron"], 1);
    assert!(err.contains("no/such/file.assembly.ron"), "{err}");
    let err = fails(&["calibrate", &chain, "--spec", &chain], 1);
    assert!(
        err.contains("chain.assembly.ron:") && err.contains("CalibrationSpec"),
        "{err}"
    );
}

#[test]
fn help_teaches_every_command() {
    let top = ok(&["--help"]);
    for cmd in ["check", "modes", "sweep", "export", "calibrate"] {
        assert!(top.contains(cmd), "{cmd} missing from --help");
        let help = ok(&["help", cmd]);
        assert!(help.contains("Example"), "{cmd}: no example");
    }
    let sweep = ok(&["sweep", "--help"]);
    assert!(
        sweep.contains("m/s²") && sweep.contains("[Hz]"),
        "units in sweep help"
    );
}

#[test]
fn export_urdf_and_sdf() {
    let chain = data("chain.assembly.ron");
    let urdf = ok(&["export", &chain, "--to", "urdf"]);
    assert!(urdf.contains("<robot name=\"chain\""), "{urdf}");
    for name in ["pelvis", "trunk", "head"] {
        assert!(urdf.contains(&format!("<link name=\"{name}\"")), "{name}");
    }
    assert_eq!(urdf.matches("<drake:linear_bushing_rpy").count(), 3);
    let sdf = ok(&["export", &chain, "--to", "sdf"]);
    assert!(sdf.contains("<sdf"), "{sdf}");
    for name in ["pelvis", "trunk", "head"] {
        assert!(sdf.contains(&format!("<link name=\"{name}\">")), "{name}");
    }
    assert_eq!(sdf.matches("<drake:linear_bushing_rpy").count(), 3);
    assert_eq!(sdf.matches("<drake:linear_spring_damper ").count(), 1, "{sdf}");
    // What Drake cannot hold is refused by name, not dropped.
    let err = fails(&["export", &data("preloaded.assembly.ron"), "--to", "urdf"], 1);
    assert!(err.contains("block-ground") && err.contains("preload"), "{err}");
}
