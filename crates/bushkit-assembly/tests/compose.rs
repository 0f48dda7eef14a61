//! A composed assembly: two copies of a chain included with prefixes, poses, a remapped ground
//! and overrides, plus bushings connecting the parts. It resolves, its mass is the sum of its
//! parts, and it builds into a world that steps.

mod common;

use approx::assert_relative_eq;
use bushkit_assembly::Assembly;
use bushkit_core::TimeStepPolicy;
use common::data;

fn seated() -> Assembly {
    Assembly::from_file(data("compose/seated.assembly.ron")).unwrap_or_else(|e| panic!("{e}"))
}

fn chain() -> Assembly {
    Assembly::from_file(data("compose/chain.assembly.ron")).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn names_are_prefixed() {
    let a = seated();
    let m = a.model();
    let bodies: Vec<&str> = m.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(
        bodies,
        ["left/lower", "left/upper", "right/lower", "right/upper", "seat"]
    );
    let bushings: Vec<&str> = m.bushings.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(
        bushings,
        [
            "left/base",
            "left/joint",
            "right/base",
            "right/joint",
            "seat-ground",
            "crossbar"
        ]
    );
    let springs: Vec<&str> = m.springs.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(springs, ["left/tendon", "right/tendon"]);
    let inputs: Vec<(&str, &str)> = m
        .inputs
        .iter()
        .map(|i| (i.name.as_str(), i.body.as_str()))
        .collect();
    assert_eq!(
        inputs,
        [("left/base", "seat"), ("right/base", "seat"), ("floor", "ground")]
    );
    let outputs: Vec<&str> = m.outputs.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(outputs, ["left/top", "right/top"]);
    assert!(a.parameter_names().any(|n| n == "right/k_axial"));
    assert!(a.warnings().is_empty(), "{:?}", a.warnings());
}

#[test]
fn total_mass_is_the_sum_of_the_parts() {
    let seated = seated();
    let chain = chain();
    let seat = seated.model().body("seat").map(|b| b.mass).unwrap_or_default();
    assert_eq!(seat, 8.0);
    // The right copy overrides m_lower from 1.5 to 2.0.
    let expected = seat + chain.model().total_mass() + (chain.model().total_mass() + 0.5);
    assert_eq!(seated.model().total_mass(), expected);
    assert_eq!(expected, 13.5);

    let built = seated.build().unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(built.handles.bodies.len(), seated.model().bodies.len());
    let in_world: f64 = built
        .handles
        .bodies
        .iter()
        .map(|(name, h)| {
            built
                .world
                .body(*h)
                .unwrap_or_else(|| panic!("{name} not in the world"))
        })
        .map(|rb| rb.mass())
        .sum();
    assert_relative_eq!(in_world, expected, max_relative = 1e-14);
}

#[test]
fn include_poses_compose() {
    let m = seated().into_model();
    let left = m
        .body("left/lower")
        .map(|b| b.assembly_from_body)
        .unwrap_or_else(|| panic!());
    assert_eq!(left.translation, [0.3, 0.2, 0.0]);
    assert_eq!(left.rotation, [0.0, 0.0, 0.0, 1.0]);
    let right = m
        .body("right/lower")
        .map(|b| b.assembly_from_body)
        .unwrap_or_else(|| panic!());
    let yaw: f64 = 0.2;
    let t = right.translation;
    assert_relative_eq!(t[0], -0.3 - 0.2 * yaw.sin(), epsilon = 1e-15);
    assert_relative_eq!(t[1], 0.2 * yaw.cos(), epsilon = 1e-15);
    assert_relative_eq!(t[2], 0.0);
    assert_relative_eq!(right.rpy()[2], yaw, epsilon = 1e-15);
    // upper: included yaw then its own pitch.
    let up = m
        .body("right/upper")
        .map(|b| b.assembly_from_body.rpy())
        .unwrap_or_default();
    assert_relative_eq!(up[1], 0.1, epsilon = 1e-14);
    assert_relative_eq!(up[2], yaw, epsilon = 1e-14);
}

#[test]
fn ground_is_remapped_to_the_seat() {
    let m = seated().into_model();
    let base = m.bushing("left/base").unwrap_or_else(|| panic!());
    assert_eq!(
        (base.body_a.as_str(), base.body_c.as_str()),
        ("seat", "left/lower")
    );
    // Frame A was (0, 0.1, 0) in the chain's ground = the chain's frame, placed at x = 0.3;
    // the seat's origin is at (0, 0.05, 0).
    let fa = base.body_a_from_frame_a.translation;
    assert_relative_eq!(fa[0], 0.3, epsilon = 1e-15);
    assert_relative_eq!(fa[1], 0.05, epsilon = 1e-15);
    assert_relative_eq!(fa[2], 0.0);
    let tendon = m.spring("left/tendon").unwrap_or_else(|| panic!());
    assert_eq!(tendon.body_a, "seat");
    assert_relative_eq!(tendon.point_a[0], 0.35, epsilon = 1e-15);
    assert_relative_eq!(tendon.point_a[1], 0.05, epsilon = 1e-15);
    // Free length None = the rest distance: the same in both copies.
    let right = m.spring("right/tendon").unwrap_or_else(|| panic!());
    assert_relative_eq!(tendon.free_length, right.free_length, epsilon = 1e-15);
    // In the chain's frame: point_a (0.05, 0.1, 0); point_b (0.05, 0, 0) on `upper` at
    // (0, 0.4, 0), pitched by 0.1 rad, so 0.3 m up and 0.05·(cos 0.1 − 1, ·, ∓sin 0.1) across.
    let rest = (0.3_f64.powi(2) + 2.0 * 0.05_f64.powi(2) * (1.0 - 0.1_f64.cos())).sqrt();
    assert_relative_eq!(tendon.free_length, rest, max_relative = 1e-12);
}

#[test]
fn overrides_are_evaluated_in_the_including_file() {
    let a = seated();
    assert_eq!(a.parameter("left/k_scale"), Some(3.0)); // "seat_k_scale * 2"
    assert_eq!(a.parameter("left/k_axial"), Some(6e5));
    assert_eq!(a.parameter("right/k_scale"), Some(1.0));
    assert_eq!(a.parameter("right/m_lower"), Some(2.0));
    let m = a.model();
    let k = |name: &str| m.bushing(name).map(|b| b.stiffness[1][1]).unwrap_or_default();
    assert_eq!(k("left/base"), 6e5);
    assert_eq!(k("right/base"), 2e5);
}

#[test]
fn named_frames_coincide_at_rest() {
    let m = seated().into_model();
    let j = m.bushing("right/joint").unwrap_or_else(|| panic!());
    let pose = |n: &str| {
        m.body(n)
            .map(|b| b.assembly_from_body.to_pose())
            .unwrap_or_else(|| panic!("no body {n}"))
    };
    let wa = pose("right/lower") * j.body_a_from_frame_a.to_pose();
    let wc = pose("right/upper") * j.body_c_from_frame_c.to_pose();
    assert!((wa.translation - wc.translation).length() < 1e-15);
    assert!(wa.rotation.angle_between(wc.rotation) < 1e-7);
    // The crossbar connects the two included parts.
    let x = m.bushing("crossbar").unwrap_or_else(|| panic!());
    assert_eq!(
        (x.body_a.as_str(), x.body_c.as_str()),
        ("left/upper", "right/upper")
    );
    assert_eq!(x.stiffness[2][5], 50.0);
    assert_eq!(x.stiffness[5][2], 50.0);
}

#[test]
fn composed_assembly_builds_and_steps() {
    let a = seated();
    let mut built = a.build().unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(built.world.bushings.len(), 6);
    assert_eq!(built.world.springs.len(), 2);
    assert_eq!(built.handles.bodies.len(), 5);
    for (name, h) in &built.handles.bodies {
        assert_eq!(built.world.body_name(*h), Some(name.as_str()));
    }
    built.world.set_dt(1e-4);
    built.world.set_time_step_policy(TimeStepPolicy::Substep);
    for _ in 0..100 {
        built.world.step().unwrap_or_else(|e| panic!("{e}"));
    }
    // Under gravity the seat sinks into its bushing.
    let seat = built.handles.body("seat").and_then(|h| built.world.body(h));
    let y = seat
        .map(|rb| rb.position().translation.y)
        .unwrap_or_else(|| panic!("no seat in the world"));
    println!("seat sank by {:.3e} m", 0.05 - y);
    assert!(y < 0.05, "seat at y = {y}");
}
