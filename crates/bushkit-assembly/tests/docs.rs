//! The minimal complete example of `docs/assembly-format.md` loads, resolves as the page says,
//! builds and steps within its energy budget; so the page stays true.

use approx::assert_relative_eq;
use bushkit_assembly::{Assembly, AssemblyFile};
use bushkit_core::TimeStepPolicy;

fn example() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/assembly-format.md");
    let page = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let section = page
        .split("## 16. Minimal complete example")
        .nth(1)
        .unwrap_or_else(|| panic!("no example section in {path}"));
    let start = section
        .find("```ron\n")
        .map(|i| i + 7)
        .unwrap_or_else(|| panic!("no ron block"));
    let len = section[start..]
        .find("```")
        .unwrap_or_else(|| panic!("unterminated block"));
    section[start..start + len].to_owned()
}

#[test]
fn minimal_example_loads_and_builds() {
    let text = example();
    let a = Assembly::from_str(&text, "docs/assembly-format.md").unwrap_or_else(|e| panic!("{e}"));
    assert!(a.warnings().is_empty(), "{:?}", a.warnings());
    let m = a.model();
    assert_eq!(m.bodies.len(), 2);
    assert_eq!((m.bushings.len(), m.springs.len()), (2, 1));
    assert_eq!(m.total_mass(), 3.0);
    assert_eq!(a.parameter("k_rot"), Some(20.0));
    // Ratio(zeta: 0.1) on a body hanging from the ground: c_y = 2·0.1·√(k·m).
    let g = m.bushing("ground-lower").unwrap_or_else(|| panic!());
    assert_relative_eq!(
        g.damping[1][1],
        0.2 * (2e5_f64 * 2.0).sqrt(),
        max_relative = 1e-14
    );
    // EqualRatio: the reference axis carries the given value.
    let u = m.bushing("lower-upper").unwrap_or_else(|| panic!());
    assert_eq!(u.damping[3][3], 0.05);
    // Free length None = the rest distance: point_b (0.05, 0, 0) lies on the axis of upper's
    // roll, so it is at (0.05, 0.5, 0) in the world, 0.15 m from point_a (0.2, 0.5, 0).
    let s = m.spring("stay").unwrap_or_else(|| panic!());
    assert_relative_eq!(s.free_length, 0.15, max_relative = 1e-12);

    let mut built = a.build().unwrap_or_else(|e| panic!("{e}"));
    let dt = 1e-4;
    built.world.set_dt(dt);
    built.world.set_time_step_policy(TimeStepPolicy::Substep);
    // Energy budget of a release from rest, where only gravity is out of balance: what gravity
    // gives up goes into motion, the elements, or their dampers,
    // E(t) + ∫ dissipated power dt = E(0), and the dampers never give energy back.
    let lower = built.handles.body("lower").unwrap_or_else(|| panic!("no lower"));
    let y0 = built
        .world
        .body(lower)
        .unwrap_or_else(|| panic!())
        .center_of_mass()
        .y;
    let e0 = built.world.energy();
    assert_eq!(e0.kinetic, 0.0, "released from rest");
    let (mut dissipated, mut rate) = (0.0, e0.dissipation_rate);
    let (mut worst, mut released) = (0.0_f64, 0.0_f64);
    for _ in 0..500 {
        built.world.step().unwrap_or_else(|e| panic!("{e}"));
        let e = built.world.energy();
        assert!(e.dissipation_rate >= 0.0, "a damper gives energy back: {e:?}");
        dissipated += 0.5 * (rate + e.dissipation_rate) * dt;
        rate = e.dissipation_rate;
        worst = worst.max((e.total() + dissipated - e0.total()).abs());
        released = released.max(e0.gravity - e.gravity);
    }
    let drop = y0
        - built
            .world
            .body(lower)
            .unwrap_or_else(|| panic!())
            .center_of_mass()
            .y;
    println!("released {released:.3e} J, budget error {worst:.3e} J, lower drop {drop:.3e} m");
    // The lower bushing carries both bodies' weight at k_y = 2e5 N/m: the bodies sink, by an
    // amount of the order of m·g/k = 3·9.81/2e5 = 1.5e-4 m (at most twice that as they overshoot).
    assert!(
        drop > 0.0 && drop < 2.0 * 3.0 * 9.81 / 2e5,
        "lower sank by {drop} m"
    );
    assert!(released > 0.0);
    assert!(
        worst < 1e-2 * released,
        "energy budget off by {worst:.3e} J of {released:.3e} J released"
    );
}

#[test]
fn minimal_example_round_trips() {
    let text = example();
    let file = AssemblyFile::from_ron_str(&text, "example.ron").unwrap_or_else(|e| panic!("{e}"));
    let text = file.to_ron_string().unwrap_or_else(|e| panic!("{e}"));
    let again = AssemblyFile::from_ron_str(&text, "example.ron").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(again, file);
}

#[test]
fn contract_example_parses() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/contracts/assembly-schema.md"
    );
    let page = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let start = page
        .find("```ron\n")
        .map(|i| i + 7)
        .unwrap_or_else(|| panic!("no ron block"));
    let len = page[start..]
        .find("```")
        .unwrap_or_else(|| panic!("unterminated block"));
    let file = AssemblyFile::from_ron_str(&page[start..start + len], "assembly-schema.md")
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(file.bodies.len(), 1);
    assert_eq!(file.elements.len(), 2);
    assert_eq!(file.includes[0].ground.as_deref(), Some("seat_pan"));
}

/// The `joints:` block of the page's joints section (§8).
fn joints_block() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/assembly-format.md");
    let page = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let section = page
        .split("## 8. Joints")
        .nth(1)
        .unwrap_or_else(|| panic!("no joints section in {path}"));
    let start = section
        .find("```ron\n")
        .map(|i| i + 7)
        .unwrap_or_else(|| panic!("no ron block"));
    let len = section[start..]
        .find("```")
        .unwrap_or_else(|| panic!("unterminated block"));
    section[start..start + len].to_owned()
}

#[test]
fn joints_example_loads_with_the_values_the_page_gives() {
    use bushkit_assembly::JointKind;
    // The page's block in a file with its three bodies: the upper arm fixed, the base where the
    // mount puts it, the forearm where the elbow at zero puts it: upper_arm · (0.25, 0, 0) with
    // the 90° yaw.
    let text = format!(
        r#"Assembly(
    name: "page arm",
    gravity: (0, 0, -9.81),
    parameters: {{ "elbow_max": 2 }},
    bodies: [
        Body(name: "base", mass: 5, inertia: Principal(moments: (0.1, 0.1, 0.1)), pose: (xyz: (0, 0, 0.1))),
        Body(name: "upper_arm", mass: 2, inertia: Principal(moments: (0.02, 0.02, 0.01)), pose: (xyz: (0, 0, 0.5)), fixed: true),
        Body(name: "forearm", mass: 1, inertia: Principal(moments: (0.01, 0.01, 0.005)), pose: (xyz: (0.25, 0, 0.5), rpy: (0, 0, "pi / 2"))),
    ],
{}
)"#,
        joints_block()
    );
    let a = Assembly::from_str(&text, "docs/assembly-format.md").unwrap_or_else(|e| panic!("{e}"));
    let m = a.model();
    let elbow = m.joint("elbow").unwrap_or_else(|| panic!("no elbow"));
    assert_eq!(
        elbow.kind,
        JointKind::Revolute {
            axis: [0.0, 0.0, 1.0],
            limits: Some([-2.0, 2.0])
        }
    );
    assert_eq!(elbow.damping, 0.1);
    assert_eq!(elbow.spring.map(|s| (s.stiffness, s.reference)), Some((2.0, 0.3)));
    assert_eq!(elbow.parent_from_joint.translation, [0.25, 0.0, 0.0]);
    // Yaw π/2: (0, 0, sin π/4, cos π/4).
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let q = elbow.parent_from_joint.rotation;
    assert!(
        (q[2] - h).abs() < 2e-16 && (q[3] - h).abs() < 2e-16 && q[0] == 0.0 && q[1] == 0.0,
        "{q:?}"
    );
    let c = elbow.child_from_joint;
    assert!(
        c.translation.iter().all(|x| x.abs() < 1e-15) && (c.rotation[3].abs() - 1.0).abs() < 1e-15,
        "{c:?}"
    );
    let mount = m.joint("mount").unwrap_or_else(|| panic!("no mount"));
    assert_eq!((mount.kind, mount.parent.as_str()), (JointKind::Fixed, "ground"));
    assert_eq!(mount.child_from_joint.translation, [0.0; 3]);
}
