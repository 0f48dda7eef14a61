//! Changing a named parameter re-resolves the model, dependents follow, the change is written
//! back into the file, and a bad value changes nothing.

mod common;

use bushkit_assembly::Assembly;
use common::{data, without_sources};

fn seated() -> Assembly {
    Assembly::from_file(data("compose/seated.assembly.ron")).unwrap_or_else(|e| panic!("{e}"))
}

fn k_axial(a: &Assembly, bushing: &str) -> f64 {
    a.model()
        .bushing(bushing)
        .map(|b| b.stiffness[1][1])
        .unwrap_or_default()
}

#[test]
fn top_level_parameter_change_reaches_the_include() {
    let mut a = seated();
    let before = a.model().clone();
    a.set_parameter("seat_k_scale", 2.5)
        .unwrap_or_else(|e| panic!("{e}"));
    // left/k_scale = seat_k_scale * 2 (an override), left/k_axial = 2e5 * k_scale.
    assert_eq!(a.parameter("left/k_scale"), Some(5.0));
    assert_eq!(k_axial(&a, "left/base"), 1e6);
    assert_eq!(k_axial(&a, "right/base"), 2e5);
    // Ratio damping follows the stiffness: c ∝ √k.
    let c = |m: &bushkit_assembly::Model| {
        m.bushing("left/base")
            .map(|b| b.damping[1][1])
            .unwrap_or_default()
    };
    assert!((c(a.model()) / c(&before) - (5.0_f64 / 3.0).sqrt()).abs() < 1e-12);
    // Everything else is untouched.
    assert_eq!(a.model().bodies, before.bodies);
    assert!(before.bushing("crossbar").is_some());
    assert_eq!(a.model().bushing("crossbar"), before.bushing("crossbar"));
}

#[test]
fn included_parameter_change_is_written_as_an_override() {
    let mut a = seated();
    a.set_parameter("right/k_axial", 3e5)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(k_axial(&a, "right/base"), 3e5);
    // Dependents of k_axial follow (k_shear = k_axial / 2).
    let shear = a.model().bushing("right/base").map(|b| b.stiffness[0][0]);
    assert_eq!(shear, Some(1.5e5));
    // The top file now carries the calibrated value, and loading it again gives the same model.
    let text = a.to_ron_string().unwrap_or_else(|e| panic!("{e}"));
    assert!(text.contains("\"k_axial\": 300000.0"), "{text}");
    let origin = data("compose/seated.assembly.ron").display().to_string();
    let again = Assembly::from_str(&text, &origin).unwrap_or_else(|e| panic!("{e}"));
    assert!(without_sources(again.model()) == without_sources(a.model()));
}

#[test]
fn top_level_parameter_is_written_back() {
    let mut a = seated();
    a.set_parameter("seat_mass", 9.5)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(a.model().body("seat").map(|b| b.mass), Some(9.5));
    assert_eq!(
        a.file().parameters.get("seat_mass").and_then(|v| v.as_number()),
        Some(9.5)
    );
}

#[test]
fn invalid_value_is_refused_and_nothing_changes() {
    let mut a = seated();
    let before = a.model().clone();
    let file_before = a.file().clone();
    let e = match a.set_parameter("seat_mass", -1.0) {
        Ok(()) => panic!("negative mass accepted"),
        Err(e) => e,
    };
    let text = e.to_string();
    assert!(
        text.contains("body `seat`: mass must be > 0 kg, got -1"),
        "{text}"
    );
    assert!(text.contains("seated.assembly.ron:"), "{text}");
    assert_eq!(a.model(), &before);
    assert_eq!(a.file(), &file_before);
    assert_eq!(a.parameter("seat_mass"), Some(8.0));
    // Still usable afterwards.
    a.set_parameter("seat_mass", 7.0)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(a.model().body("seat").map(|b| b.mass), Some(7.0));
}

#[test]
fn unknown_or_non_finite_parameter_is_refused() {
    let mut a = seated();
    let e = a.set_parameter("seat_k_scal", 1.0).err().map(|e| e.to_string());
    assert!(
        e.as_deref()
            .is_some_and(|t| t.contains("unknown parameter `seat_k_scal`") && t.contains("`seat_k_scale`")),
        "{e:?}"
    );
    assert!(a.set_parameter("seat_mass", f64::NAN).is_err());
}

#[test]
fn several_parameters_at_once() {
    let mut a = seated();
    a.set_parameters(&[("left/k_bend", 60.0), ("right/k_bend", 90.0)])
        .unwrap_or_else(|e| panic!("{e}"));
    let kb = |n: &str| {
        a.model()
            .bushing(n)
            .map(|b| b.stiffness[3][3])
            .unwrap_or_default()
    };
    assert_eq!(kb("left/joint"), 60.0);
    assert_eq!(kb("right/joint"), 90.0);
    // resolve() recomputes the same model.
    assert_eq!(&a.resolve().unwrap_or_else(|e| panic!("{e}")), a.model());
}
