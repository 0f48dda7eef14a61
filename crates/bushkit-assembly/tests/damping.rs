//! Paper eq. 2–3 (Valentini & Pennestrì 2016, §2): equal damping ratio on every axis, with the
//! reduced mass of the two bodies' spatial mass matrices at the bushing centre in bushing axes.
//! The reduced masses below are derived by hand, axis by axis, then combined.

use approx::assert_relative_eq;
use bushkit_assembly::Assembly;

const SRC: &str = r#"Assembly(
    name: "two bodies",
    gravity: (0, -9.81, 0),
    bodies: [
        // COM at (0, 0.51, 0) in the assembly frame.
        Body(name: "b1", mass: 2.0, com: (0, 0.01, 0),
             inertia: Principal(moments: (0.02, 0.03, 0.04)), pose: (xyz: (0, 0.5, 0))),
        // COM at (0.005, 0.6, 0).
        Body(name: "b2", mass: 1.0, com: (0.005, 0, 0),
             inertia: Principal(moments: (0.01, 0.012, 0.015)), pose: (xyz: (0, 0.6, 0))),
    ],
    elements: [
        Bushing(name: "g-b1", a: "ground", c: "b1", placement: World((xyz: (0, 0.45, 0))),
            stiffness: Diagonal((1e5, 2e5, 1e5, 20, 30, 40)),
            damping: EqualRatio(reference: Rx, value: 0.5)),
        // Frame axes: yaw 90°, so x_f = world y, y_f = −world x, z_f = world z.
        Bushing(name: "b1-b2", a: "b1", c: "b2", placement: World((xyz: (0, 0.55, 0), rpy: (0, 0, "pi / 2"))),
            stiffness: Diagonal((3e5, 1e5, 1e5, 10, 15, 25)),
            damping: EqualRatio(reference: Rx, value: 0.3)),
        Bushing(name: "b1-b2 ratio", a: "b1", c: "b2", placement: World((xyz: (0, 0.55, 0), rpy: (0, 0, "pi / 2"))),
            stiffness: Diagonal((3e5, 1e5, 1e5, 10, 15, 25)),
            damping: Ratio(zeta: 0.15)),
    ],
)"#;

fn diag(m: &bushkit_assembly::Model, name: &str) -> ([f64; 6], [f64; 6]) {
    let b = m.bushing(name).unwrap_or_else(|| panic!("no bushing {name}"));
    for i in 0..6 {
        for j in 0..6 {
            if i != j {
                assert_eq!(b.damping[i][j], 0.0, "{name}: off-diagonal damping");
            }
        }
    }
    (
        std::array::from_fn(|j| b.stiffness[j][j]),
        std::array::from_fn(|j| b.damping[j][j]),
    )
}

/// Eq. 2: c_jj = c_ref·√(k_jj·m_jj)/√(k_ref·m_ref).
fn eq2(k: &[f64; 6], m: &[f64; 6], reference: usize, c_ref: f64) -> [f64; 6] {
    std::array::from_fn(|j| c_ref * (k[j] * m[j]).sqrt() / (k[reference] * m[reference]).sqrt())
}

/// Eq. 3: m_a·m_c/(m_a + m_c).
fn eq3(a: f64, c: f64) -> f64 {
    a * c / (a + c)
}

#[test]
fn body_on_ground_uses_the_body_alone() {
    let a = Assembly::from_str(SRC, "two.ron").unwrap_or_else(|e| panic!("{e}"));
    let (k, c) = diag(a.model(), "g-b1");
    // Bushing centre (0, 0.45, 0), world axes; r = COM − centre = (0, 0.06, 0).
    // Ground: infinite mass, so m_jj is b1's own diagonal.
    let m = [
        2.0,
        2.0,
        2.0,
        0.02 + 2.0 * 0.06 * 0.06, // I_xx + m·(r_y² + r_z²)
        0.03,                     // I_yy + m·(r_x² + r_z²)
        0.04 + 2.0 * 0.06 * 0.06, // I_zz + m·(r_x² + r_y²)
    ];
    let expected = eq2(&k, &m, 3, 0.5);
    assert_eq!(c[3], 0.5);
    for j in 0..6 {
        assert_relative_eq!(c[j], expected[j], max_relative = 1e-12);
    }
    // One axis by hand: c_x = 0.5·√(1e5·2)/√(20·0.0272).
    assert_relative_eq!(
        c[0],
        0.5 * (2e5_f64).sqrt() / (20.0_f64 * 0.0272).sqrt(),
        max_relative = 1e-12
    );
}

#[test]
fn two_bodies_use_the_reduced_mass_in_bushing_axes() {
    let a = Assembly::from_str(SRC, "two.ron").unwrap_or_else(|e| panic!("{e}"));
    let (k, c) = diag(a.model(), "b1-b2");
    // Centre (0, 0.55, 0). In frame axes (x_f = y, y_f = −x, z_f = z):
    // b1: r = (0, −0.04, 0) world → (−0.04, 0, 0) frame; I_f = diag(I_yy, I_xx, I_zz) = (0.03, 0.02, 0.04).
    let m1 = [
        2.0,
        2.0,
        2.0,
        0.03,                // r along x_f: no transfer term
        0.02 + 2.0 * 0.0016, // + m·r_xf²
        0.04 + 2.0 * 0.0016,
    ];
    // b2: r = (0.005, 0.05, 0) world → (0.05, −0.005, 0) frame; |r|² = 0.002525;
    // I_f = (0.012, 0.01, 0.015).
    let m2 = [
        1.0,
        1.0,
        1.0,
        0.012 + (0.002525 - 0.0025),
        0.01 + (0.002525 - 0.000025),
        0.015 + 0.002525,
    ];
    let m: [f64; 6] = std::array::from_fn(|j| eq3(m1[j], m2[j]));
    assert_relative_eq!(m[0], 2.0 / 3.0, max_relative = 1e-15);
    let expected = eq2(&k, &m, 3, 0.3);
    for j in 0..6 {
        assert_relative_eq!(c[j], expected[j], max_relative = 1e-10);
    }

    // Ratio(zeta): c_jj = 2ζ·√(k_jj·m_jj) with the same reduced masses.
    let (k, c) = diag(a.model(), "b1-b2 ratio");
    for j in 0..6 {
        assert_relative_eq!(c[j], 2.0 * 0.15 * (k[j] * m[j]).sqrt(), max_relative = 1e-10);
    }
}

#[test]
fn equal_ratio_gives_one_damping_ratio_on_every_axis() {
    // ζ_j = c_jj / (2√(k_jj m_jj)) is the same for all j: the point of eq. 2.
    let a = Assembly::from_str(SRC, "two.ron").unwrap_or_else(|e| panic!("{e}"));
    let (k, c) = diag(a.model(), "g-b1");
    let m = [2.0, 2.0, 2.0, 0.0272, 0.03, 0.0472];
    let zeta: Vec<f64> = (0..6).map(|j| c[j] / (2.0 * (k[j] * m[j]).sqrt())).collect();
    for z in &zeta {
        assert_relative_eq!(*z, zeta[0], max_relative = 1e-12);
    }
}

#[test]
fn reference_axis_without_stiffness_is_an_error() {
    let src = SRC.replacen("(1e5, 2e5, 1e5, 20, 30, 40)", "(1e5, 2e5, 1e5, 0, 30, 40)", 1);
    match Assembly::from_str(&src, "two.ron") {
        Ok(_) => panic!("loaded"),
        Err(e) => {
            let text = e.to_string();
            assert!(
                text.contains("bushing `g-b1`") && text.contains("EqualRatio reference axis Rx"),
                "{text}"
            );
        }
    }
}

#[test]
fn equal_ratio_factors_scale_each_axis_after_the_rule() {
    let with_factors = SRC.replace(
        "damping: EqualRatio(reference: Rx, value: 0.5)),",
        "damping: EqualRatio(reference: Rx, value: 0.5, factors: (1, 1, 1, \"2 * 3\", 6, 0.5))),",
    );
    assert_ne!(with_factors, SRC, "the test's edit applies");
    let plain = Assembly::from_str(SRC, "two.ron").unwrap_or_else(|e| panic!("{e}"));
    let scaled = Assembly::from_str(&with_factors, "two.ron").unwrap_or_else(|e| panic!("{e}"));
    let (_, c0) = diag(plain.model(), "g-b1");
    let (_, c1) = diag(scaled.model(), "g-b1");
    let f = [1.0, 1.0, 1.0, 6.0, 6.0, 0.5];
    for j in 0..6 {
        assert_relative_eq!(c1[j], c0[j] * f[j], max_relative = 1e-14);
    }
    let bad = SRC.replace(
        "damping: EqualRatio(reference: Rx, value: 0.5)),",
        "damping: EqualRatio(reference: Rx, value: 0.5, factors: (1, 1, 1, -1, 1, 1))),",
    );
    assert_ne!(bad, SRC, "the test's edit applies");
    let err = Assembly::from_str(&bad, "two.ron")
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(err.contains("factor rx") && err.contains("≥ 0"), "{err}");
}
