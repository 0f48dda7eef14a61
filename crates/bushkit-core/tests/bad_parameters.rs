//! Bad parameters return errors that name the element; nothing panics.

mod common;
use bushkit_core::rapier::prelude::*;
use bushkit_core::{BushingBuilder, CoreError, Divergence, LinearSpringBuilder, TimeStepPolicy};
use common::*;
use nalgebra::Matrix6;

fn msg<T: std::fmt::Debug>(r: Result<T, CoreError>) -> String {
    r.expect_err("must be an error").to_string()
}

#[test]
fn negative_stiffness_is_rejected_by_name() {
    let m = msg(BushingBuilder::new(None, None)
        .name("L4-L5")
        .stiffness(Matrix6::from_diagonal(&[1.0, -2.0, 1.0, 1.0, 1.0, 1.0].into()))
        .build());
    assert!(m.contains("L4-L5") && m.contains("positive semi-definite"), "{m}");
}

#[test]
fn asymmetric_damping_is_rejected_by_name() {
    let mut c = Matrix6::identity();
    c[(0, 1)] = 0.5;
    let m = msg(BushingBuilder::new(None, None).name("T1-T2").damping(c).build());
    assert!(
        m.contains("T1-T2") && m.contains("damping") && m.contains("not symmetric"),
        "{m}"
    );
}

#[test]
fn nan_is_rejected_by_name() {
    let m = msg(BushingBuilder::new(None, None)
        .name("nan-bushing")
        .stiffness(Matrix6::from_diagonal(
            &[f64::NAN, 1.0, 1.0, 1.0, 1.0, 1.0].into(),
        ))
        .build());
    assert!(m.contains("nan-bushing") && m.contains("non-finite"), "{m}");
    let m = msg(LinearSpringBuilder::new(None, None)
        .name("visc")
        .stiffness(f64::NAN)
        .build());
    assert!(m.contains("visc") && m.contains("stiffness"), "{m}");
}

#[test]
fn unknown_body_is_an_error_naming_the_element() {
    let (mut w, h) = single_body(1.0, v(0.1, 0.1, 0.1), [10.0; 6], [0.0; 6], 1e-3);
    let removed = w.physics.remove_body(h);
    assert!(removed.is_some());
    let m = msg(w.step());
    assert!(m.contains("mount") && m.contains("not in the world"), "{m}");
}

/// A body removed and another inserted in its place (rapier reuses the index with a new
/// generation): the bushing still naming the removed body is reported, even while a new
/// element uses the new body in the same slot.
#[test]
fn stale_handle_in_a_reused_slot_is_an_error_naming_the_element() {
    let (mut w, h) = single_body(1.0, v(0.1, 0.1, 0.1), [10.0; 6], [0.0; 6], 1e-3);
    w.step().expect("first step");
    assert!(w.physics.remove_body(h).is_some());
    let newcomer = w
        .insert_body(
            "newcomer",
            RigidBodyBuilder::dynamic().additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                1.0,
                v(0.1, 0.1, 0.1),
            )),
        )
        .expect("insert");
    assert_eq!(
        newcomer.into_raw_parts().0,
        h.into_raw_parts().0,
        "rapier reused the index"
    );
    let b = BushingBuilder::new(Some(w.ground()), Some(newcomer))
        .name("new-mount")
        .stiffness(nalgebra::Matrix6::from_diagonal(&[10.0; 6].into()))
        .build()
        .expect("valid bushing");
    w.bushings.insert(b);
    let m = msg(w.step());
    assert!(
        m.contains("mount") && !m.contains("new-mount") && m.contains("not in the world"),
        "{m}"
    );
}

#[test]
fn dt_above_the_stable_limit_is_an_error_naming_the_element() {
    // ω = √(1e6/0.01) = 1e4 rad/s: explicit stepping needs dt < 2e-4 s.
    let (mut w, _) = single_body(
        0.01,
        v(1e-4, 1e-4, 1e-4),
        [1e6, 1.0, 1.0, 1e-3, 1e-3, 1e-3],
        [0.0; 6],
        1e-3,
    );
    let m = msg(w.step());
    assert!(
        m.contains("mount") && m.contains("exceeds the stable limit") && m.contains("body"),
        "{m}"
    );
    // Asked to substep, the same world steps (and stays bounded).
    w.set_time_step_policy(TimeStepPolicy::Substep);
    assert!(w.substeps().expect("substeps") >= 5);
    w.body_mut(w.body_handle("body").expect("named"))
        .expect("body")
        .set_linvel(v(0.01, 0.0, 0.0), true);
    for _ in 0..100 {
        w.step().expect("substepped step");
    }
    assert!(w.energy().total() < 1e-6 * 2.0);
}

#[test]
fn divergence_is_an_error_naming_the_body_and_time() {
    let (mut w, h) = single_body(
        0.01,
        v(1e-4, 1e-4, 1e-4),
        [1e6, 1.0, 1.0, 1e-3, 1e-3, 1e-3],
        [0.0; 6],
        1e-3,
    );
    w.set_time_step_policy(TimeStepPolicy::Unchecked);
    w.body_mut(h).expect("body").set_linvel(v(1.0, 0.0, 0.0), true);
    let mut err = None;
    for _ in 0..10_000 {
        if let Err(e) = w.step() {
            err = Some(e);
            break;
        }
    }
    let err = err.expect("an unstable explicit step must be reported");
    let m = err.to_string();
    assert!(m.contains("body") && m.contains("diverged at t ="), "{m}");
    // The same as data, for callers that branch on it.
    match err {
        CoreError::Diverged { body, time, what } => {
            assert_eq!(body, "body");
            assert!(time > 0.0 && time <= 10_000.0 * 1e-3, "t = {time}");
            assert!(
                matches!(what, Divergence::VelocityCap { cap_m_s } if cap_m_s > 0.0)
                    || what == Divergence::NonFinite,
                "{what:?}"
            );
        }
        e => panic!("expected Diverged, got {e:?}"),
    }
}

#[test]
fn quarantined_nan_body_is_an_error_naming_the_body() {
    let (mut w, h) = single_body(1.0, v(0.1, 0.1, 0.1), [10.0; 6], [0.0; 6], 1e-3);
    w.step().expect("a healthy step");
    w.body_mut(h)
        .expect("body")
        .set_linvel(v(f64::NAN, 0.0, 0.0), true);
    let err = w.step().expect_err("a NaN velocity must be reported");
    let m = err.to_string();
    assert!(m.contains("'body'") && m.contains("diverged at t ="), "{m}");
    // Caught when the state is read, before rapier steps with it.
    assert!(
        matches!(&err, CoreError::Diverged { body, what: Divergence::NonFinite, .. } if body == "body"),
        "{err:?}"
    );
}
