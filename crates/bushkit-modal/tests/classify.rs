//! Generic mode description against expectations that do not use it: an engine on three rubber
//! mounts (z up, then up along −x and along an oblique axis, gravity off and on) whose modes are
//! picked by their effective masses along/about the declared axes; a five-body chain whose
//! bending, torsion and axial modes are picked by participation and whose strain sits where the
//! stiffness layout puts it; the axes' defaults and errors.

use bushkit_core::rapier::math::Rotation;
use bushkit_core::rapier::prelude::*;
use bushkit_core::{BushingBuilder, World, WorldOptions};
use bushkit_modal::classify::{BASE, UNTAGGED};
use bushkit_modal::*;

fn v(x: f64, y: f64, z: f64) -> Vector {
    Vector::new(x, y, z)
}

fn close(a: Vector, b: Vector) -> bool {
    (a - b).length() < 1e-12
}

// ---------------------------------------------------------------- engine on three mounts

/// Engine centre of mass in its own frame (x forward, y lateral, z up) [m].
const ENGINE_COM: [f64; 3] = [0.0, 0.0, 0.5];
/// Mounts 0.1 m below the centre of mass. Equal vertical stiffness and Σx = Σy = 0 put the
/// elastic centre under the centre of mass in plan (vertical and yaw decoupled); symmetry in y
/// decouples {x, ry, z} from {y, rx, rz}. Only fore-aft/pitch and lateral/roll couple, through
/// the 0.1 m height, weakly (mixing angles ≈ 5° and 14°).
const MOUNTS: [[f64; 3]; 3] = [[0.25, 0.2, 0.4], [0.25, -0.2, 0.4], [-0.5, 0.0, 0.4]];
/// Per mount, in its own axes (x forward, y lateral, z up): shear 8e4 / 5e4 N/m, vertical 2e5 N/m,
/// small rotational stiffness of the rubber [N·m/rad].
const MOUNT_K: [f64; 6] = [8e4, 5e4, 2e5, 50.0, 50.0, 50.0];

fn arr(a: [f64; 3]) -> Vector {
    Vector::new(a[0], a[1], a[2])
}

/// The engine with everything (body, mounts, gravity) turned by `world_from_engine`.
fn engine(world_from_engine: Rotation) -> World {
    let mut w = World::new(WorldOptions {
        gravity: world_from_engine * v(0.0, 0.0, -9.81),
        ..Default::default()
    });
    let g = w.ground();
    let com = arr(ENGINE_COM);
    let h = w
        .insert_body(
            "engine",
            RigidBodyBuilder::dynamic()
                .pose(Pose::from_parts(world_from_engine * com, world_from_engine))
                .additional_mass_properties(MassProperties::new(Vector::ZERO, 150.0, v(6.0, 8.0, 7.0))),
        )
        .expect("body");
    let ground_from_world = w.body(g).expect("ground").position().inverse();
    for (i, m) in MOUNTS.iter().enumerate() {
        let p = arr(*m);
        let world_from_mount = Pose::from_parts(world_from_engine * p, world_from_engine);
        let b = BushingBuilder::new(Some(g), Some(h))
            .name(format!("mount{i}"))
            .frame_a(ground_from_world * world_from_mount)
            .frame_c(Pose::from_translation(p - com))
            .stiffness_diagonal(MOUNT_K)
            .damping_diagonal([0.0; 6])
            .build()
            .expect("mount");
        w.bushings.insert(b);
    }
    w
}

struct Analysis {
    modes: Modes,
    desc: Vec<ModeDescription>,
}

fn analyse(w: &World, gravity: bool, axes: Axes) -> Analysis {
    let eq = if gravity {
        equilibrium(w, &EquilibriumOptions::default()).expect("equilibrium")
    } else {
        Equilibrium::current(w, false)
    };
    let lin = linearize(w, &eq).expect("linearize");
    // Participation about the centre of mass, so that rotations are rotations of the engine.
    let com = lin
        .bodies
        .iter()
        .find(|b| b.base.is_none())
        .expect("engine")
        .state
        .world_com();
    let modes = modes_with(
        &lin,
        &ModeOptions {
            reference_point: Some(com),
            ..Default::default()
        },
    )
    .expect("modes");
    let desc = describe(&lin, &modes, &ClassifyOptions::new(axes)).expect("describe");
    Analysis { modes, desc }
}

/// Index of the mode with the largest effective mass along (`rotation == false`) or about
/// `dir`: Γ for a direction is the projection of the world participation vector.
fn dominant(modes: &Modes, dir: Vector, rotation: bool) -> usize {
    let o = if rotation { 3 } else { 0 };
    let gamma = |m: &Mode| {
        let p = &m.participation;
        (p[o] * dir.x + p[o + 1] * dir.y + p[o + 2] * dir.z).powi(2)
    };
    (0..modes.modes.len())
        .max_by(|&a, &b| gamma(&modes.modes[a]).total_cmp(&gamma(&modes.modes[b])))
        .expect("modes")
}

/// The six engine modes, picked by effective mass, carry the six rigid-like labels; all its
/// strain is in the mounts. Returns the labels in frequency order.
fn check_engine(world_from_engine: Rotation, gravity: bool) -> Vec<Motion> {
    let up = world_from_engine * Vector::Z;
    let forward = world_from_engine * Vector::X;
    let axes = Axes::new(up, forward).expect("axes");
    let lateral = axes.lateral();
    assert!(
        close(lateral, world_from_engine * Vector::Y),
        "lateral {lateral:?}"
    );
    let a = analyse(&engine(world_from_engine), gravity, axes);
    assert_eq!(a.desc.len(), 6);
    let expected = [
        (dominant(&a.modes, up, false), Motion::Vertical),
        (dominant(&a.modes, forward, false), Motion::ForeAft),
        (dominant(&a.modes, lateral, false), Motion::Lateral),
        (dominant(&a.modes, forward, true), Motion::Roll),
        (dominant(&a.modes, lateral, true), Motion::Pitch),
        (dominant(&a.modes, up, true), Motion::Yaw),
    ];
    let mut picked: Vec<usize> = expected.iter().map(|(i, _)| *i).collect();
    picked.sort_unstable();
    picked.dedup();
    assert_eq!(
        picked.len(),
        6,
        "each direction dominates its own mode: {expected:?}"
    );
    for (i, motion) in expected {
        let d = &a.desc[i];
        assert_eq!(d.motion, motion, "mode {} ({:.2} Hz): {d:?}", d.index, d.freq_hz);
        // Every element touches the ground: all strain is in the base.
        assert!((d.base_strain_share - 1.0).abs() < 1e-12, "{d:?}");
        assert_eq!(d.region.as_deref(), Some(BASE));
        // One body: the shape is exactly a rigid motion.
        assert!((d.rigid_fraction - 1.0).abs() < 1e-9, "{d:?}");
    }
    a.desc.iter().map(|d| d.motion).collect()
}

#[test]
fn engine_z_up_labels_with_and_without_gravity() {
    let off = check_engine(Rotation::IDENTITY, false);
    let on = check_engine(Rotation::IDENTITY, true);
    assert_eq!(off, on, "gravity must not change the labels");
}

#[test]
fn engine_turned_up_minus_x_and_oblique_keeps_its_labels() {
    let reference = check_engine(Rotation::IDENTITY, false);
    // Rotating z about y by −90° sends it to −x.
    let minus_x = Rotation::from_rotation_y(-std::f64::consts::FRAC_PI_2);
    assert!(close(minus_x * Vector::Z, v(-1.0, 0.0, 0.0)));
    let oblique = Rotation::from_axis_angle(v(1.0, 2.0, 3.0).normalize(), 0.7);
    for r in [minus_x, oblique] {
        for gravity in [false, true] {
            assert_eq!(
                check_engine(r, gravity),
                reference,
                "rotation {r:?}, gravity {gravity}"
            );
        }
    }
}

// ---------------------------------------------------------------- chain of five bodies

/// Five 2 kg bodies stacked along z (0.2 m apart), each on a bushing at the midpoint below it;
/// the bottom one on the ground. Stiffness per joint `[x, y, z, rx, ry, rz]`: translations far
/// stiffer than rotations, so the low modes bend and twist at the joints. Bending about y
/// (fore-aft, 300 N·m/rad) differs from bending about x (lateral, 500). Torsion is soft (60) in
/// the two top joints and stiff (400) below, so the first torsion mode twists the top. The base
/// joint is ten times stiffer than the internal ones, so deformation modes strain the chain.
fn chain() -> World {
    let mut w = World::new(WorldOptions {
        gravity: Vector::ZERO,
        ..Default::default()
    });
    let g = w.ground();
    let ground_from_world = w.body(g).expect("ground").position().inverse();
    let mut below: Option<RigidBodyHandle> = None;
    for i in 0..5 {
        let z = 0.1 + 0.2 * i as f64;
        let h = w
            .insert_body(
                &format!("b{i}"),
                RigidBodyBuilder::dynamic()
                    .translation(v(0.0, 0.0, z))
                    .additional_mass_properties(MassProperties::new(Vector::ZERO, 2.0, v(0.02, 0.02, 0.01))),
            )
            .expect("body");
        let joint = v(0.0, 0.0, z - 0.1);
        let (a, k) = match below {
            None => (g, [2e6, 2e6, 3e6, 5000.0, 3000.0, 4000.0]),
            Some(b) => {
                let torsion = if i >= 3 { 60.0 } else { 400.0 };
                (b, [2e5, 2e5, 3e5, 500.0, 300.0, torsion])
            }
        };
        let a_from_world = if a == g {
            ground_from_world
        } else {
            w.body(a).expect("a").position().inverse()
        };
        let c_from_world = w.body(h).expect("c").position().inverse();
        let b = BushingBuilder::new(Some(a), Some(h))
            .name(format!("joint{i}"))
            .frame_a(a_from_world * Pose::from_translation(joint))
            .frame_c(c_from_world * Pose::from_translation(joint))
            .stiffness_diagonal(k)
            .damping_diagonal([0.0; 6])
            .build()
            .expect("joint");
        w.bushings.insert(b);
        below = Some(h);
    }
    w
}

/// The lowest mode whose largest translational (or rotational) effective mass is along
/// (about) world axis `axis` (0 = x, 1 = y, 2 = z).
fn first_dominated_by(modes: &Modes, axis: usize, rotation: bool) -> usize {
    let o = if rotation { 3 } else { 0 };
    modes
        .modes
        .iter()
        .position(|m| {
            let e = &m.eff_mass_fraction[o..o + 3];
            e[axis] > 1e-3 && (0..3).all(|k| e[axis] >= e[k])
        })
        .expect("a mode dominated by that axis")
}

#[test]
fn chain_bends_twists_and_stretches_where_its_tags_say() {
    let w = chain();
    let lin = linearize(&w, &Equilibrium::current(&w, false)).expect("linearize");
    let modes = modes(&lin).expect("modes");
    let axes = Axes::new(Vector::Z, Vector::X).expect("axes");
    let tagged = ClassifyOptions::new(axes)
        .body_region("b0", "lower")
        .body_region("b1", "lower")
        .body_region("b2", "upper")
        .body_region("b3", "upper")
        .body_region("b4", "upper");
    let desc = describe(&lin, &modes, &tagged).expect("describe");

    let fore_aft = &desc[first_dominated_by(&modes, 0, false)];
    assert_eq!(fore_aft.motion, Motion::ForeAftBending, "{fore_aft:?}");
    assert!(fore_aft.base_strain_share < 0.5, "{fore_aft:?}");
    // A cantilever's bending moment is largest at the root: the lower joints hold the strain.
    assert_eq!(fore_aft.region.as_deref(), Some("lower"), "{fore_aft:?}");

    let lateral = &desc[first_dominated_by(&modes, 1, false)];
    assert_eq!(lateral.motion, Motion::LateralBending, "{lateral:?}");
    assert_eq!(lateral.region.as_deref(), Some("lower"), "{lateral:?}");
    assert!(lateral.freq_hz > fore_aft.freq_hz, "stiffer about x than about y");

    let torsion = &desc[first_dominated_by(&modes, 2, true)];
    assert_eq!(torsion.motion, Motion::Torsion, "{torsion:?}");
    // The two soft torsion joints are between upper bodies.
    assert_eq!(torsion.region.as_deref(), Some("upper"), "{torsion:?}");

    let axial = &desc[first_dominated_by(&modes, 2, false)];
    assert_eq!(axial.motion, Motion::Axial, "{axial:?}");

    for d in &desc {
        let sum: f64 = d.region_shares.values().sum();
        assert!((sum - 1.0).abs() < 1e-9, "shares sum to one: {d:?}");
        assert!(
            !d.region_shares.contains_key(UNTAGGED),
            "every body is tagged: {d:?}"
        );
        let k: f64 = d.kinetic.to_array().iter().sum();
        assert!((k - 1.0).abs() < 1e-9, "{d:?}");
    }

    // Without tags the internal strain belongs to no region.
    let untagged = describe(&lin, &modes, &ClassifyOptions::new(axes)).expect("describe");
    let u = &untagged[first_dominated_by(&modes, 0, false)];
    assert_eq!(u.motion, Motion::ForeAftBending);
    assert_eq!(u.region, None, "{u:?}");
    assert_eq!(u.region_label(), UNTAGGED);
    assert!(u.region_shares[UNTAGGED] > u.region_shares[BASE], "{u:?}");

    // An element tag overrides its bodies' tags.
    let by_element = ClassifyOptions::new(axes)
        .element_region("joint1", "root")
        .element_region("joint2", "root");
    let e = &describe(&lin, &modes, &by_element).expect("describe")[first_dominated_by(&modes, 0, false)];
    assert_eq!(e.region.as_deref(), Some("root"), "{e:?}");

    // A tag naming a body the model lacks is refused.
    assert_eq!(
        describe(
            &lin,
            &modes,
            &ClassifyOptions::new(axes).body_region("b9", "upper")
        ),
        Err(ModalError::UnknownTagTarget {
            what: "body",
            name: "b9".into()
        })
    );
    assert!(matches!(
        describe_mode(&lin, &modes, modes.modes.len(), &tagged),
        Err(ModalError::ModeOutOfRange { .. })
    ));
}

// ---------------------------------------------------------------- axes

#[test]
fn axes_from_gravity_defaults_and_errors() {
    // y up, z forward: lateral = y × z = +x.
    for g in [v(0.0, -9.81, 0.0), Vector::ZERO] {
        let a = Axes::from_gravity(g);
        assert!(close(a.up(), Vector::Y) && close(a.forward(), Vector::Z), "{a:?}");
        assert!(close(a.lateral(), Vector::X), "{a:?}");
    }
    assert_eq!(Axes::default(), Axes::from_gravity(Vector::ZERO));
    // z up: forward +x, lateral = z × x = +y.
    let a = Axes::from_gravity(v(0.0, 0.0, -9.81));
    assert!(close(a.up(), Vector::Z) && close(a.forward(), Vector::X) && close(a.lateral(), Vector::Y));
    // Gravity along +y: up −y, forward +z, lateral −x.
    let a = Axes::from_gravity(v(0.0, 9.81, 0.0));
    assert!(close(a.up(), -Vector::Y) && close(a.forward(), Vector::Z) && close(a.lateral(), -Vector::X));
    // x up would make +x parallel: forward falls back to +z.
    let a = Axes::from_gravity(v(-9.81, 0.0, 0.0));
    assert!(close(a.up(), Vector::X) && close(a.forward(), Vector::Z), "{a:?}");
    // Slightly tilted gravity: forward stays +z, made perpendicular to up.
    let a = Axes::from_gravity(v(0.0, -9.81, 0.5));
    assert!(
        a.up().dot(a.forward()).abs() < 1e-15 && a.forward().z > 0.99,
        "{a:?}"
    );

    // Normalised, and forward made perpendicular to up.
    let a = Axes::new(v(0.0, 0.0, 3.0), v(2.0, 0.0, 1.0)).expect("axes");
    assert!(close(a.up(), Vector::Z) && close(a.forward(), Vector::X) && close(a.lateral(), Vector::Y));

    assert_eq!(
        Axes::new(v(0.0, 0.0, 1.0), v(0.0, 0.0, -2.0)),
        Err(ModalError::ParallelAxes {
            up: [0.0, 0.0, 1.0],
            forward: [0.0, 0.0, -2.0]
        })
    );
    assert!(matches!(
        Axes::new(Vector::ZERO, Vector::X),
        Err(ModalError::ZeroAxis { axis: "up", .. })
    ));
    assert!(matches!(
        Axes::new(Vector::Z, v(f64::NAN, 0.0, 0.0)),
        Err(ModalError::ZeroAxis { axis: "forward", .. })
    ));
}

#[test]
fn motion_labels_are_generic_words() {
    let labels: Vec<&str> = [
        Motion::RigidBody,
        Motion::Vertical,
        Motion::ForeAft,
        Motion::Lateral,
        Motion::Roll,
        Motion::Pitch,
        Motion::Yaw,
        Motion::ForeAftBending,
        Motion::LateralBending,
        Motion::Torsion,
        Motion::Axial,
    ]
    .iter()
    .map(|m| m.label())
    .collect();
    assert_eq!(
        labels,
        [
            "rigid body",
            "vertical",
            "fore-aft",
            "lateral",
            "roll",
            "pitch",
            "yaw",
            "fore-aft bending",
            "lateral bending",
            "torsion",
            "axial"
        ]
    );
}
