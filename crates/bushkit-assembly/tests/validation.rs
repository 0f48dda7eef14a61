//! One test per validation rule: each asserts that the message names the problem and the items
//! involved, and points at the right `file:line:col` (computed here from the text itself).

mod common;

use bushkit_assembly::{Assembly, Severity};
use common::{at, at_nth, data, expect_error, load_err, mutate};

/// A valid assembly that the tests break one way at a time.
const BASE: &str = r#"Assembly(
    name: "rules",
    gravity: (0, -9.81, 0),
    parameters: { "k": 1e5, "c": 10, "kr": "k / 1e4" },
    bodies: [
        Body(name: "b1", mass: 1.0, inertia: Principal(moments: (0.01, 0.02, 0.025)), pose: (xyz: (0, 0.5, 0))),
        Body(name: "b2", mass: 2.0, inertia: Principal(moments: (0.01, 0.02, 0.025)), pose: (xyz: (0, 0.7, 0))),
    ],
    frames: [
        Frame(name: "f1", body: "b1", pose: (xyz: (0, 0.1, 0))),
        Frame(name: "f2", body: "b2", pose: (xyz: (0, -0.1, 0))),
    ],
    elements: [
        Bushing(name: "g-b1", a: "ground", c: "b1", placement: World((xyz: (0, 0.45, 0))),
            stiffness: Diagonal(("k", "k", "k", "kr", "kr", "kr")),
            damping: Diagonal(("c", "c", "c", 0.1, 0.1, 0.1))),
        Bushing(name: "b1-b2", a: "b1", c: "b2", placement: Frames(a: "f1", c: "f2"),
            stiffness: Diagonal(("k", "k", "k", 10, 10, 10)), damping: Ratio(zeta: 0.1)),
        Spring(name: "s1", a: "ground", point_a: (0.1, 0, 0), b: "b2", point_b: (0.1, 0, 0),
            stiffness: 100, damping: 1),
    ],
)"#;

const F: &str = "rule.ron";

#[test]
fn base_is_valid() {
    let a = Assembly::from_str(BASE, F).map_err(|e| e.to_string());
    assert!(a.is_ok(), "{a:?}");
}

#[test]
fn ron_syntax_error_is_positioned() {
    let src = mutate(BASE, "gravity: (0, -9.81, 0)", "gravity: (0, -9.81 0)");
    let e = load_err(&src);
    let (line, col) = at(&src, "0)");
    // ron reports where the tuple should have continued.
    let d = &e.diagnostics[0];
    assert_eq!((d.file.as_str(), d.line), (F, line), "{e}");
    assert!(d.col <= col && d.col >= col - 1, "{e}");
    assert!(e.to_string().starts_with(&format!("{F}:{line}:")), "{e}");
}

#[test]
fn unknown_field_is_named() {
    let src = mutate(BASE, r#"Body(name: "b1", mass"#, r#"Body(name: "b1", mas"#);
    let e = load_err(&src);
    expect_error(&e, F, at(&src, "mas:"), &["`mas`", "`Body`", "`mass`"]);
}

#[test]
fn duplicate_body() {
    let src = mutate(BASE, r#"name: "b2", mass"#, r#"name: "b1", mass"#);
    let e = load_err(&src);
    let (l1, c1) = at(&src, r#""b1", mass"#);
    expect_error(
        &e,
        F,
        at_nth(&src, r#""b1", mass"#, 1),
        &["duplicate body `b1`", &format!("first defined at {F}:{l1}:{c1}")],
    );
}

#[test]
fn body_named_ground_is_reserved() {
    let src = mutate(BASE, r#"name: "b2", mass"#, r#"name: "ground", mass"#);
    let e = load_err(&src);
    expect_error(&e, F, at(&src, r#""ground", mass"#), &["`ground`", "reserved"]);
}

#[test]
fn duplicate_frame() {
    let src = mutate(BASE, r#"Frame(name: "f2""#, r#"Frame(name: "f1""#);
    let e = load_err(&src);
    expect_error(&e, F, at_nth(&src, r#""f1", body"#, 1), &["duplicate frame `f1`"]);
}

#[test]
fn duplicate_element() {
    let src = mutate(BASE, r#"Spring(name: "s1""#, r#"Spring(name: "g-b1""#);
    let e = load_err(&src);
    expect_error(&e, F, at_nth(&src, r#""g-b1""#, 1), &["duplicate element `g-b1`"]);
}

#[test]
fn duplicate_parameter() {
    let src = mutate(BASE, r#""c": 10,"#, r#""c": 10, "k": 2,"#);
    let e = load_err(&src);
    expect_error(&e, F, at_nth(&src, r#""k":"#, 1), &["duplicate parameter `k`"]);
}

#[test]
fn unknown_body_in_element() {
    let src = mutate(BASE, r#"a: "b1", c: "b2""#, r#"a: "b1", c: "b3""#);
    let e = load_err(&src);
    expect_error(
        &e,
        F,
        at(&src, r#""b3""#),
        &[
            "bushing `b1-b2`",
            "`c`",
            "unknown body `b3`",
            "did you mean `b1`?",
        ],
    );
}

#[test]
fn frame_on_missing_body() {
    let src = mutate(BASE, r#"body: "b2", pose"#, r#"body: "bb2", pose"#);
    let e = load_err(&src);
    expect_error(
        &e,
        F,
        at(&src, r#""bb2""#),
        &["frame `f2`", "unknown body `bb2`", "did you mean `b2`?"],
    );
}

#[test]
fn unknown_frame_in_placement() {
    let src = mutate(BASE, r#"Frames(a: "f1", c: "f2")"#, r#"Frames(a: "f1", c: "f3")"#);
    let e = load_err(&src);
    expect_error(
        &e,
        F,
        at(&src, r#""f3""#),
        &["bushing `b1-b2`", "unknown frame `f3`"],
    );
}

#[test]
fn frame_on_the_wrong_body() {
    let src = mutate(BASE, r#"Frames(a: "f1", c: "f2")"#, r#"Frames(a: "f2", c: "f2")"#);
    let e = load_err(&src);
    expect_error(
        &e,
        F,
        at(&src, r#""f2", c"#),
        &["bushing `b1-b2`", "frame `f2` is on body `b2`", "`a` is `b1`"],
    );
}

#[test]
fn frame_needs_exactly_one_pose() {
    let src = mutate(
        BASE,
        r#"body: "b1", pose: (xyz: (0, 0.1, 0))"#,
        r#"body: "b1", pose: (xyz: (0, 0.1, 0)), world: ()"#,
    );
    let e = load_err(&src);
    expect_error(&e, F, at(&src, "()"), &["frame `f1`", "not both"]);
}

#[test]
fn bushing_on_one_body() {
    let src = mutate(BASE, r#"a: "ground", c: "b1""#, r#"a: "b1", c: "b1""#);
    let e = load_err(&src);
    expect_error(
        &e,
        F,
        at_nth(&src, r#""b1", place"#, 0),
        &["bushing `g-b1`", "same body `b1`"],
    );
}

#[test]
fn non_positive_mass() {
    let src = mutate(BASE, "mass: 2.0", "mass: -2.0");
    let e = load_err(&src);
    expect_error(&e, F, at(&src, "-2.0"), &["body `b2`", "mass must be > 0", "-2"]);
    let src = mutate(BASE, "mass: 2.0", r#"mass: "k * 0""#);
    let e = load_err(&src);
    expect_error(
        &e,
        F,
        at(&src, r#""k * 0""#),
        &["body `b2`", "mass must be > 0", "got 0"],
    );
}

#[test]
fn inertia_not_positive() {
    let src = mutate(
        BASE,
        "mass: 2.0, inertia: Principal(moments: (0.01, 0.02, 0.025))",
        "mass: 2.0, inertia: Tensor(ixx: 0.01, iyy: 0.01, izz: 0.02, ixy: 0.02)",
    );
    let e = load_err(&src);
    expect_error(
        &e,
        F,
        at(&src, "Tensor("),
        &[
            "body `b2`",
            "inertia must be positive definite",
            "principal moments",
        ],
    );
}

#[test]
fn inertia_triangle_inequality() {
    let src = mutate(
        BASE,
        "mass: 1.0, inertia: Principal(moments: (0.01, 0.02, 0.025))",
        "mass: 1.0, inertia: Principal(moments: (0.01, 0.02, 0.04))",
    );
    let e = load_err(&src);
    expect_error(
        &e,
        F,
        at(&src, "Principal(moments: (0.01, 0.02, 0.04))"),
        &["body `b1`", "triangle inequality", "0.01 + 0.02 < 0.04"],
    );
}

#[test]
fn stiffness_not_symmetric() {
    let src = mutate(
        BASE,
        r#"stiffness: Diagonal(("k", "k", "k", 10, 10, 10))"#,
        "stiffness: Full([[1e5,0,0,0,0,0],[0,1e5,0,0,0,0],[0,0,1e5,0,0,0],[0,0,0,10,0,0],[0,0,0,0,10,3],[0,0,0,0,0,10]])",
    );
    let e = load_err(&src);
    expect_error(
        &e,
        F,
        at(&src, "Full("),
        &["bushing `b1-b2`", "stiffness matrix is not symmetric", "[4][5]"],
    );
}

#[test]
fn damping_not_psd() {
    let src = mutate(
        BASE,
        r#"damping: Diagonal(("c", "c", "c", 0.1, 0.1, 0.1))"#,
        "damping: Full([[10,0,0,0,0,0],[0,10,20,0,0,0],[0,20,10,0,0,0],[0,0,0,1,0,0],[0,0,0,0,1,0],[0,0,0,0,0,1]])",
    );
    let e = load_err(&src);
    expect_error(
        &e,
        F,
        at(&src, "Full("),
        &["bushing `g-b1`", "damping matrix is not positive semi-definite"],
    );
}

#[test]
fn negative_diagonal_stiffness() {
    let src = mutate(
        BASE,
        r#"("k", "k", "k", 10, 10, 10)"#,
        r#"("k", "k", "k", 10, -10, 10)"#,
    );
    let e = load_err(&src);
    expect_error(
        &e,
        F,
        at(&src, "-10"),
        &["bushing `b1-b2`", "stiffness ry", "≥ 0", "-10"],
    );
}

#[test]
fn matrix_of_wrong_shape() {
    let src = mutate(
        BASE,
        r#"stiffness: Diagonal(("k", "k", "k", 10, 10, 10))"#,
        "stiffness: Full([[1,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],[0,0,0,1,0,0],[0,0,0,0,1],[0,0,0,0,0,1]])",
    );
    let e = load_err(&src);
    expect_error(
        &e,
        F,
        at(&src, "[0,0,0,0,1]"),
        &["bushing `b1-b2`", "row 5 has 5 entries"],
    );
}

#[test]
fn nan_and_inf_anywhere() {
    let src = mutate(BASE, "pose: (xyz: (0, 0.7, 0))", "pose: (xyz: (0, NaN, 0))");
    let e = load_err(&src);
    expect_error(&e, F, at(&src, "NaN"), &["body `b2`", "pose", "xyz[1]", "NaN"]);
    let src = mutate(BASE, "point_b: (0.1, 0, 0)", r#"point_b: (0.1, "1 / 0", 0)"#);
    let e = load_err(&src);
    expect_error(
        &e,
        F,
        at(&src, r#""1 / 0""#),
        &["spring `s1`", "point_b[1]", "inf"],
    );
    let src = mutate(BASE, r#""c": 10"#, r#""c": "sqrt(-1)""#);
    let e = load_err(&src);
    expect_error(&e, F, at(&src, r#""sqrt(-1)""#), &["parameter `c`", "NaN"]);
}

#[test]
fn unknown_parameter_in_expression() {
    let src = mutate(BASE, r#""kr": "k / 1e4""#, r#""kr": "kk / 1e4""#);
    let e = load_err(&src);
    let (line, col) = at(&src, "kk / 1e4");
    expect_error(
        &e,
        F,
        (line, col),
        &["unknown parameter `kk`", "\"kk / 1e4\"", "did you mean `k`?"],
    );
}

#[test]
fn expression_syntax_error() {
    let src = mutate(BASE, r#""kr": "k / 1e4""#, r#""kr": "k / (1e4""#);
    let e = load_err(&src);
    let (line, col) = at(&src, "k / (1e4");
    // The column points inside the string, at the end where `)` is missing.
    expect_error(
        &e,
        F,
        (line, col + 8),
        &["syntax error in expression", "expected `)`"],
    );
}

#[test]
fn parameter_cycle() {
    let src = mutate(BASE, r#""k": 1e5, "c": 10"#, r#""k": "c * 1e4", "c": "k / 1e4""#);
    let e = load_err(&src);
    let d = e
        .errors()
        .find(|d| d.message.contains("parameter cycle"))
        .unwrap_or_else(|| panic!("{e}"));
    assert!(d.message.contains("`k`") && d.message.contains("`c`"), "{d}");
    assert_eq!(d.line, at(&src, r#""c * 1e4""#).0, "{d}");
    // Reported once, not once per member.
    assert_eq!(
        e.errors().filter(|d| d.message.contains("cycle")).count(),
        1,
        "{e}"
    );
}

#[test]
fn include_cycle() {
    let path = data("cycle/a.assembly.ron");
    let e = match Assembly::from_file(&path) {
        Ok(_) => panic!("a cycle loaded"),
        Err(e) => e,
    };
    let b_path = data("cycle/b.assembly.ron");
    let b = std::fs::read_to_string(&b_path).unwrap_or_else(|e| panic!("{}: {e}", b_path.display()));
    let d = expect_error(
        &e,
        &b_path.display().to_string(),
        at(&b, r#""a.assembly.ron""#),
        &["include cycle", "a.assembly.ron -> ", "b.assembly.ron -> "],
    );
    assert!(d.message.matches("a.assembly.ron").count() == 2, "{d}");
}

#[test]
fn missing_include_file() {
    let origin = data("virtual.assembly.ron").display().to_string();
    let src = mutate(
        BASE,
        r#"gravity: (0, -9.81, 0),"#,
        r#"gravity: (0, -9.81, 0), includes: [Include(file: "no_such_part.assembly.ron", prefix: "p/")],"#,
    );
    let e = match Assembly::from_str(&src, &origin) {
        Ok(_) => panic!("loaded"),
        Err(e) => e,
    };
    expect_error(
        &e,
        &origin,
        at(&src, r#""no_such_part"#),
        &["cannot read include file `no_such_part.assembly.ron`"],
    );
}

#[test]
fn override_of_unknown_parameter() {
    let origin = data("virtual.assembly.ron").display().to_string();
    let src = mutate(
        BASE,
        r#"gravity: (0, -9.81, 0),"#,
        r#"gravity: (0, -9.81, 0), includes: [Include(file: "compose/chain.assembly.ron", prefix: "p/", overrides: { "k_scal": 2 })],"#,
    );
    let e = match Assembly::from_str(&src, &origin) {
        Ok(_) => panic!("loaded"),
        Err(e) => e,
    };
    expect_error(
        &e,
        &origin,
        at(&src, r#""k_scal""#),
        &["override `k_scal`", "not a parameter", "did you mean `k_scale`?"],
    );
}

#[test]
fn include_ground_must_be_a_body() {
    let origin = data("virtual.assembly.ron").display().to_string();
    let src = mutate(
        BASE,
        r#"gravity: (0, -9.81, 0),"#,
        r#"gravity: (0, -9.81, 0), includes: [Include(file: "compose/chain.assembly.ron", prefix: "p/", ground: "b7")],"#,
    );
    let e = match Assembly::from_str(&src, &origin) {
        Ok(_) => panic!("loaded"),
        Err(e) => e,
    };
    expect_error(
        &e,
        &origin,
        at(&src, r#""b7""#),
        &[
            "include `compose/chain.assembly.ron`: ground",
            "unknown body `b7`",
        ],
    );
    // The included part's own references to its ground are not reported again.
    assert_eq!(e.errors().count(), 1, "{e}");
}

#[test]
fn spring_with_coincident_points() {
    let src = mutate(BASE, "point_b: (0.1, 0, 0)", "point_b: (0.1, -0.7, 0)");
    let e = load_err(&src);
    expect_error(&e, F, at(&src, r#""s1""#), &["spring `s1`", "coincide"]);
}

#[test]
fn free_body_is_a_warning() {
    let src = mutate(
        BASE,
        "    ],\n    frames",
        "        Body(name: \"loose\", mass: 1, inertia: Principal(moments: (1, 1, 1))),\n        Body(name: \"loose2\", mass: 1, inertia: Principal(moments: (1, 1, 1))),\n    ],\n    frames",
    );
    let src = mutate(
        &src,
        "    ],\n)",
        "        Spring(name: \"pair\", a: \"loose\", b: \"loose2\", point_b: (1, 0, 0), stiffness: 1, damping: 0),\n    ],\n)",
    );
    let a = Assembly::from_str(&src, F).unwrap_or_else(|e| panic!("{e}"));
    let w = a.warnings();
    assert_eq!(w.len(), 1, "{w:?}");
    assert_eq!(w[0].severity, Severity::Warning);
    assert_eq!((w[0].line, w[0].col), at(&src, r#""loose""#));
    assert!(
        w[0].message.contains("`loose`, `loose2`") && w[0].message.contains("held by no element"),
        "{}",
        w[0]
    );
    assert!(w[0].to_string().starts_with(&format!("{F}:")) && w[0].to_string().contains(": warning: "));
}

#[test]
fn every_problem_in_one_pass() {
    let src = mutate(BASE, "mass: 2.0", "mass: -2.0");
    let src = mutate(&src, r#""kr": "k / 1e4""#, r#""kr": "kq / 1e4""#);
    let src = mutate(&src, r#"a: "b1", c: "b2""#, r#"a: "b1", c: "b9""#);
    let src = mutate(&src, "0.45", "\"0.45 +\"");
    let e = load_err(&src);
    let errors: Vec<_> = e.errors().collect();
    assert_eq!(errors.len(), 4, "{e}");
    let text = e.to_string();
    for part in [
        "mass must be > 0",
        "unknown parameter `kq`",
        "unknown body `b9`",
        "syntax error",
        "4 errors",
    ] {
        assert!(text.contains(part), "missing `{part}` in:\n{text}");
    }
    // Compiler-like lines, in file order.
    let lines: Vec<_> = errors.iter().map(|d| d.line).collect();
    let mut sorted = lines.clone();
    sorted.sort_unstable();
    assert_eq!(lines, sorted);
    assert!(
        text.lines()
            .all(|l| l.starts_with("rule.ron:") || l == "4 errors"),
        "{text}"
    );
}

#[test]
fn bad_files_never_panic() {
    // Every prefix of a valid file (and of a composed one) is an error, never a panic.
    let chain_path = data("compose/chain.assembly.ron");
    let chain =
        std::fs::read_to_string(&chain_path).unwrap_or_else(|e| panic!("{}: {e}", chain_path.display()));
    assert!(
        Assembly::from_str(&chain, F).is_ok(),
        "the whole composed file loads"
    );
    for text in [BASE, chain.as_str()] {
        let chars: Vec<(usize, char)> = text.char_indices().collect();
        for (i, _) in chars.iter().step_by(3) {
            let r = Assembly::from_str(&text[..*i], F);
            assert!(r.is_err(), "prefix of {i} bytes loaded");
        }
    }
    // Garbage of all sorts.
    for text in [
        "",
        "Assembly(",
        "Assembly(name: 1)",
        "[1, 2]",
        "Assembly(name: \"x\", gravity: (0,0,0), bodies: [Body(name: \"b\", mass: \"((\", inertia: Tensor(ixx: 1, iyy: 1, izz: 1))])",
    ] {
        assert!(Assembly::from_str(text, F).is_err());
    }
}
