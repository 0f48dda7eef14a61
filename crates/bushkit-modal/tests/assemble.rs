//! Assembly of closed loops (`bushkit_modal::assemble`) against hand computations:
//!
//! 1. a 3-bar loop (ground, two links on revolute joints, the second link's tip tied to a ground
//!    point by a bushing) started with the loop open by 0.2 rad: the energy before is the
//!    bushing's ½·k·gap² from the hand forward kinematics, and the assembled angles are the
//!    closed-form loop-closure (two-link inverse kinematics) angles of the start's branch;
//! 2. the same loop started on the other branch, with an elbow limit that excludes it:
//!    `respect_limits` closes it on the allowed branch (closed form again);
//! 3. Drake's Strandbeest (36 bushings closing the leg loops, 139 joints), imported with its
//!    loops open: assembled, every bushing's frame origins coincide (gap computed here from the
//!    frame poses) and the elastic energy is below 1e-9 J; with `respect_limits` no joint is
//!    left outside its limits.

use std::f64::consts::PI;

use bushkit_core::rapier::glamx::DPose3;
use bushkit_core::rapier::glamx::glam::{DQuat, DVec3};
use bushkit_core::{BodyState, World};
use bushkit_modal::{AssembleOptions, Assembly, assemble};
use bushkit_model::{JointKind, Model, ModelBody, ModelBushing, ModelJoint, ModelPose};

const L1: f64 = 0.4;
const L2: f64 = 0.3;
const P: [f64; 2] = [0.5, 0.2];
const K_T: f64 = 2.0e4;

fn rot_z(a: f64) -> DPose3 {
    DPose3::from_rotation(DQuat::from_rotation_z(a))
}

fn at(x: f64, y: f64) -> DPose3 {
    DPose3::from_translation(DVec3::new(x, y, 0.0))
}

/// The closed-form closure of the two-link loop: elbow angle `sign·acos(…)`, shoulder angle.
fn closed_form(sign: f64) -> (f64, f64) {
    let r2 = P[0] * P[0] + P[1] * P[1];
    let t2 = sign * ((r2 - L1 * L1 - L2 * L2) / (2.0 * L1 * L2)).acos();
    let t1 = P[1].atan2(P[0]) - (L2 * t2.sin()).atan2(L1 + L2 * t2.cos());
    (t1, t2)
}

/// The 3-bar loop posed at shoulder `t1`, elbow `t2`; the elbow may carry limits. The joints'
/// zero is both links along world x (URDF's convention: the frames at the file's pose), so the
/// joints read `t1` and `t2` at the start.
fn three_bar(t1: f64, t2: f64, elbow_limits: Option<[f64; 2]>) -> bushkit_model::Built {
    let pose1 = rot_z(t1);
    let pose2 = at(L1 * t1.cos(), L1 * t1.sin()) * rot_z(t1 + t2);
    let mut model = Model::new("three-bar");
    for (name, pose, len) in [("upper", pose1, L1), ("lower", pose2, L2)] {
        let mut b = ModelBody::new(name, 1.0, [[1e-3, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.01]]);
        b.assembly_from_body = ModelPose::from_pose(&pose);
        b.com = [0.5 * len, 0.0, 0.0];
        model.bodies.push(b);
    }
    let joint = |name: &str, parent: &str, child: &str, pfj: DPose3, limits| ModelJoint {
        name: name.into(),
        kind: JointKind::Revolute {
            axis: [0.0, 0.0, 1.0],
            limits,
        },
        parent: parent.into(),
        child: child.into(),
        parent_from_joint: ModelPose::from_pose(&pfj),
        child_from_joint: ModelPose::IDENTITY,
        damping: 0.0,
        spring: None,
        source: format!("assemble.rs:{name}"),
    };
    model
        .joints
        .push(joint("shoulder", "ground", "upper", DPose3::IDENTITY, None));
    model
        .joints
        .push(joint("elbow", "upper", "lower", at(L1, 0.0), elbow_limits));
    // Translation and out-of-plane rotations held; free about z, so the closed loop stores nothing.
    let mut tie = ModelBushing::diagonal(
        "tie",
        "ground",
        "lower",
        [K_T, K_T, K_T, 50.0, 50.0, 0.0],
        [0.0; 6],
    );
    tie.body_a_from_frame_a = ModelPose::from_pose(&at(P[0], P[1]));
    tie.body_c_from_frame_c = ModelPose::from_pose(&at(L2, 0.0));
    model.bushings.push(tie);
    model.build().expect("build")
}

fn angle_z(s: &BodyState) -> f64 {
    let q = s.world_from_body.rotation;
    2.0 * q.z.atan2(q.w)
}

fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}

fn angles(a: &Assembly, built: &bushkit_model::Built) -> (f64, f64) {
    let s = |n: &str| a.equilibrium.states[&built.handles.body(n).expect("body")];
    let (u, l) = (angle_z(&s("upper")), angle_z(&s("lower")));
    (wrap(u), wrap(l - u))
}

#[test]
fn three_bar_loop_open_by_0_2_rad_closes_at_the_closed_form_angles() {
    let (t1, t2) = closed_form(1.0);
    let start = t1 + 0.2;
    let built = three_bar(start, t2, None);
    let world = &built.world;
    let a = assemble(world, &AssembleOptions::default()).expect("assemble");
    // Hand: the tip at the start and the bushing's energy ½·k_t·gap².
    let tip = [
        L1 * start.cos() + L2 * (start + t2).cos(),
        L1 * start.sin() + L2 * (start + t2).sin(),
    ];
    let gap2 = (tip[0] - P[0]).powi(2) + (tip[1] - P[1]).powi(2);
    assert!(gap2.sqrt() > 0.05, "the loop starts open: gap {} m", gap2.sqrt());
    let e0 = 0.5 * K_T * gap2;
    assert!(
        (a.energy_before - e0).abs() <= 1e-9 * e0,
        "{} vs {e0}",
        a.energy_before
    );
    let (_, dx) = a.largest_deflection.clone().expect("a bushing");
    assert!(dx < 1e-9, "deflection {dx} m");
    assert!(a.energy_after < 1e-12, "energy after {} J", a.energy_after);
    assert!(a.converged);
    let (u, e) = angles(&a, &built);
    assert!((u - t1).abs() < 1e-8, "shoulder {u} vs {t1}");
    assert!((e - t2).abs() < 1e-8, "elbow {e} vs {t2}");
    // A minimum: the tangent stiffness is positive semi-definite (both coordinates held).
    assert!(a.min_stiffness > 0.0, "λ_min {}", a.min_stiffness);
    assert!(a.limit_violations.is_empty());
}

#[test]
fn respect_limits_closes_the_loop_on_the_allowed_branch() {
    // Started open on the negative-elbow branch, which the limits [0.1, 3] rad exclude.
    let (t1m, t2m) = closed_form(-1.0);
    let built = three_bar(t1m + 0.2, t2m, Some([0.1, 3.0]));
    let world = &built.world;
    let free = assemble(world, &AssembleOptions::default()).expect("assemble");
    let (_, e) = angles(&free, &built);
    assert!(
        (e - t2m).abs() < 1e-8,
        "without limits the start's branch: {e} vs {t2m}"
    );
    assert_eq!(free.limit_violations.len(), 1);
    assert_eq!(free.limit_violations[0].joint, "upper->lower");
    assert!(
        (free.limit_violations[0].value - t2m).abs() < 1e-8,
        "{} vs {t2m}",
        free.limit_violations[0].value
    );

    let opts = AssembleOptions {
        respect_limits: true,
        ..AssembleOptions::default()
    };
    let a = assemble(world, &opts).expect("assemble within limits");
    let (t1, t2) = closed_form(1.0);
    let (u, e) = angles(&a, &built);
    assert!((u - t1).abs() < 1e-8, "shoulder {u} vs {t1}");
    assert!((e - t2).abs() < 1e-8, "elbow {e} vs {t2}");
    assert!(a.largest_deflection.expect("bushing").1 < 1e-9);
    assert!(a.limit_violations.is_empty(), "{:?}", a.limit_violations);
}

fn strandbeest() -> World {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../bushkit-urdf/tests/data/StrandbeestBushings.urdf"
    );
    let imported = bushkit_urdf::import_urdf_file(file).expect("import");
    imported.model.build().expect("build").world
}

/// The largest distance between a bushing's frame origins, from the frame poses [m].
fn largest_gap(world: &World, a: &Assembly) -> f64 {
    let pose = |h: Option<_>| match h {
        Some(h) => a
            .equilibrium
            .states
            .get(&h)
            .copied()
            .or_else(|| world.state(Some(h))),
        None => Some(BodyState::WORLD),
    };
    world
        .bushings
        .iter()
        .map(|(_, b)| {
            let pa = pose(b.body_a()).expect("a").world_from_body * b.frame_a();
            let pc = pose(b.body_c()).expect("c").world_from_body * b.frame_c();
            (pa.translation - pc.translation).length()
        })
        .fold(0.0, f64::max)
}

#[test]
fn strandbeest_assembles_with_its_loops_closed() {
    let world = strandbeest();
    assert_eq!(world.bushings.len(), 36);
    let a = assemble(&world, &AssembleOptions::default()).expect("assemble");
    // The file's pose leaves the loops open by up to 1.5 m.
    let open = Assembly {
        equilibrium: bushkit_modal::Equilibrium::current(&world, false),
        ..a.clone()
    };
    assert!(largest_gap(&world, &open) > 1.0);
    assert!(a.energy_before > 1e5, "{} J", a.energy_before);
    assert!(a.energy_after < 1e-9, "{} J", a.energy_after);
    let gap = largest_gap(&world, &a);
    assert!(gap < 1e-9, "largest bushing gap {gap} m");

    let within = assemble(
        &world,
        &AssembleOptions {
            respect_limits: true,
            ..AssembleOptions::default()
        },
    )
    .expect("assemble within limits");
    assert!(within.energy_after < 1e-9, "{} J", within.energy_after);
    assert!(largest_gap(&world, &within) < 1e-9);
    assert!(
        within.limit_violations.is_empty(),
        "{:?}",
        within.limit_violations
    );
}
