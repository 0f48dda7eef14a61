//! `assets/urdf/bushing_pair.urdf` imports with the masses, inertias, frames, stiffnesses and
//! spring that its comment derives, and builds a world that holds them, moves as Newton's second
//! law says on its first step and settles at the static deflections.

use bushkit_urdf::import_urdf_file;
use rapier3d_f64::glamx::glam::DVec3;

fn asset() -> String {
    format!(
        "{}/../../assets/urdf/bushing_pair.urdf",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn diag(m: &[[f64; 6]; 6]) -> [f64; 6] {
    std::array::from_fn(|i| m[i][i])
}

fn off_diagonal_zero(m: &[[f64; 6]; 6]) -> bool {
    (0..6).all(|i| (0..6).all(|j| i == j || m[i][j] == 0.0))
}

#[test]
fn imports_the_documented_numbers() {
    let imp = import_urdf_file(asset()).expect("import");
    assert!(imp.warnings.is_empty(), "{:?}", imp.warnings);
    assert!(
        imp.model.joints.is_empty(),
        "floating and ground joints make no rapier joint"
    );
    let m = &imp.model;
    assert_eq!(m.gravity, [0.0, 0.0, -9.81]);
    assert_eq!(m.bodies.len(), 2, "world and ground are the ground, not bodies");

    let upper = m.body("upper").expect("upper");
    assert_eq!(upper.mass, 2.0);
    assert_eq!(upper.com, [0.0, 0.0, 0.01]);
    // 0.002, 0.003, 0.004 in an inertial frame yawed by +90°: x and y swap.
    let want = [[0.003, 0.0, 0.0], [0.0, 0.002, 0.0], [0.0, 0.0, 0.004]];
    for i in 0..3 {
        for j in 0..3 {
            assert!(
                (upper.inertia[i][j] - want[i][j]).abs() < 1e-15,
                "I[{i}][{j}] = {}",
                upper.inertia[i][j]
            );
        }
    }
    assert_eq!(upper.assembly_from_body.translation, [0.0, 0.0, 0.6]);
    assert_eq!(upper.assembly_from_body.rotation, [0.0, 0.0, 0.0, 1.0]);
    assert!(upper.collider, "the box collision is the body's shape");

    let lower = m.body("lower").expect("lower");
    assert_eq!(lower.mass, 1.0);
    assert_eq!(lower.com, [0.0; 3]);
    assert_eq!(
        lower.inertia,
        [[0.001, 0.0, 0.0], [0.0, 0.001, 0.0], [0.0, 0.0, 0.0015]]
    );
    assert_eq!(lower.assembly_from_body.translation, [0.0, 0.0, 0.5]);
    assert!(lower.shape.is_none() && !lower.collider);

    let pair = m.bushing("pair").expect("bushing `pair`");
    assert_eq!((pair.body_a.as_str(), pair.body_c.as_str()), ("upper", "lower"));
    assert_eq!(pair.body_a_from_frame_a.translation, [0.0, 0.0, -0.05]);
    assert_eq!(pair.body_c_from_frame_c.translation, [0.0, 0.0, 0.05]);
    assert_eq!(pair.body_a_from_frame_a.rotation, [0.0, 0.0, 0.0, 1.0]);
    // (x, y, z, rx, ry, rz) = (force ..., torque ...).
    assert_eq!(diag(&pair.stiffness), [1e5, 2e5, 3e5, 100.0, 200.0, 300.0]);
    assert_eq!(diag(&pair.damping), [10.0, 20.0, 30.0, 1.0, 2.0, 3.0]);
    assert!(off_diagonal_zero(&pair.stiffness) && off_diagonal_zero(&pair.damping));
    assert_eq!((pair.preload, pair.rest), ([0.0; 6], [0.0; 6]));
    assert!(pair.source.ends_with("bushing_pair.urdf:61:3"), "{}", pair.source);

    let hanger = m.spring("hanger").expect("spring `hanger`");
    assert_eq!(
        (hanger.body_a.as_str(), hanger.body_b.as_str()),
        ("ground", "upper")
    );
    // 0.9 m above the ground link, which is welded 0.1 m above world.
    assert!((hanger.point_a[2] - 1.0).abs() < 1e-15 && hanger.point_a[..2] == [0.0, 0.0]);
    assert_eq!(hanger.point_b, [0.0, 0.0, 0.05]);
    assert_eq!(
        (hanger.free_length, hanger.stiffness, hanger.damping),
        (0.3, 5000.0, 10.0)
    );
}

#[test]
fn builds_a_world_whose_bushing_is_at_rest() {
    let imp = import_urdf_file(asset()).expect("import");
    let (mut world, handles) = imp.build().expect("build");
    assert_eq!(world.bushings.len(), 1);
    assert_eq!(world.springs.len(), 1);
    assert_eq!(world.physics.colliders.len(), 1);
    let upper = handles.body("upper").expect("upper");
    let mass = world.body(upper).map(|b| b.mass()).expect("body");
    assert!((mass - 2.0).abs() < 1e-12, "{mass}");
    // The bushing frames coincide: no force on either body before gravity acts.
    let bh = handles.bushing("pair").expect("handle");
    let b = world.bushings.get(bh).expect("bushing");
    let lower = handles.body("lower").expect("lower");
    let (pu, pl) = (
        world.body(upper).expect("u").position(),
        world.body(lower).expect("l").position(),
    );
    let fa = *pu * b.frame_a();
    let fc = *pl * b.frame_c();
    assert!((fa.translation - fc.translation).length() < 1e-15);
    assert!((fa.translation - DVec3::new(0.0, 0.0, 0.55)).length() < 1e-15);
    world.set_gravity(DVec3::ZERO);
    // The hanger is not at rest: 1.0 − 0.65 = 0.35 m against a free length of 0.3 m, so it pulls
    // `upper` up with 5000 · 0.05 = 250 N along the axis through both centres of mass. The step
    // starts at rest with the bushing undeflected, so it gives `lower` nothing and `upper`
    // Δv = F/m · dt, with no lateral or angular velocity.
    let dt = world.options().dt;
    world.step().expect("step");
    let (vu, wu) = {
        let b = world.body(upper).expect("u");
        (b.linvel(), b.angvel())
    };
    let (vl, wl) = {
        let b = world.body(lower).expect("l");
        (b.linvel(), b.angvel())
    };
    let want = 250.0 / 2.0 * dt;
    // The bushing frames agree to rounding (1e-16 m, which 3e5 N/m turns into 3e-11 N), so
    // "nothing" is a billionth of the spring's effect.
    let nothing = 1e-9 * want;
    assert!((vu.z - want).abs() < nothing, "upper v_z {} vs {want}", vu.z);
    assert!(vu.x.abs() + vu.y.abs() < nothing, "upper v {vu}");
    assert!(vl.length() < nothing, "lower v {vl}");
    assert!(wu.length() + wl.length() < nothing, "angular {wu} {wl}");
}

/// Hung under gravity and left to settle, the pair sits where statics puts it: the hanger carries
/// both bodies, (2 + 1)·9.81 N, stretched by that over 5000 N/m; the bushing carries `lower`,
/// 1·9.81 N over k_z = 3e5 N/m. Every force acts on the vertical axis through both centres of
/// mass, so nothing moves sideways or turns.
#[test]
fn settles_at_the_static_deflection() {
    let imp = import_urdf_file(asset()).expect("import");
    let (mut world, handles) = imp.build().expect("build");
    let (upper, lower) = (
        handles.body("upper").expect("upper"),
        handles.body("lower").expect("lower"),
    );
    let g = 9.81;
    let dt = world.options().dt;
    // The slowest mode is the hanger's bounce, ω = √(5000/3) = 40.8 rad/s with ζ = 10/(2√(5000·3))
    // = 0.041: its 44 mm start decays as exp(−ζωt), to < 1e-8 m after 10 s.
    let steps = (10.0 / dt).round() as usize;
    for _ in 0..steps {
        world.step().expect("step");
    }
    let pu = world.body(upper).expect("u").position().translation;
    let pl = world.body(lower).expect("l").position().translation;
    // Spring from z = 1.0 m to upper's origin + 0.05 m.
    let want_upper = 1.0 - (0.3 + 3.0 * g / 5000.0) - 0.05;
    // The bushing frames sit 0.05 m below upper and 0.05 m above lower.
    let stretch_bushing = 1.0 * g / 3e5;
    let want_lower = want_upper - 0.1 - stretch_bushing;
    println!(
        "upper z {} (want {want_upper}), lower z {} (want {want_lower})",
        pu.z, pl.z
    );
    assert!(
        (pu.z - want_upper).abs() < 1e-7,
        "upper z {} vs {want_upper}",
        pu.z
    );
    // 1e-7 m resolves the bushing's 3.3e-5 m deflection to 0.3 %.
    assert!(
        ((pu.z - pl.z - 0.1) - stretch_bushing).abs() < 1e-7,
        "bushing stretch {} vs {stretch_bushing}",
        pu.z - pl.z - 0.1
    );
    assert!(
        (pl.z - want_lower).abs() < 2e-7,
        "lower z {} vs {want_lower}",
        pl.z
    );
    for (name, p) in [("upper", pu), ("lower", pl)] {
        assert!(p.x.abs() + p.y.abs() < 1e-12, "{name} moved sideways: {p}");
    }
    for h in [upper, lower] {
        let b = world.body(h).expect("body");
        assert!(b.angvel().length() < 1e-12, "{}", b.angvel());
        assert!(
            b.position()
                .rotation
                .angle_between(rapier3d_f64::glamx::glam::DQuat::IDENTITY)
                < 1e-12,
            "{:?}",
            b.position().rotation
        );
        assert!(b.linvel().length() < 1e-6, "{}", b.linvel());
    }
}
