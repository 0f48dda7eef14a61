//! An engine on three mounts, z up and x forward (`assets/engine-mounts.assembly.ron`): its
//! bounce mode is labelled vertical and its pitch mode pitch, with gravity on or off. The bounce
//! and pitch modes are found here from the mode shapes themselves (kinetic energy of the body's
//! z translation and of its rotation about y), not from the classifier under test.

use bushkit::assembly::Assembly;
use bushkit::modal::{Analysis, Motion, analyze};

fn engine() -> Assembly {
    Assembly::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/engine-mounts.assembly.ron"
    ))
    .unwrap_or_else(|e| panic!("{e}"))
}

/// The mode whose kinetic energy is most in coordinate `dof` (0..6: x, y, z, rx, ry, rz of the
/// engine's centre of mass, world axes).
fn dominant(an: &Analysis, dof: usize) -> usize {
    let n = an.lin.n();
    assert_eq!(n, 6, "one free body");
    let share = |c: usize| {
        let phi = an.modes.shapes.column(c);
        let m_phi = &an.lin.m * phi;
        phi[dof] * m_phi[dof] / phi.dot(&m_phi)
    };
    (0..n)
        .max_by(|&a, &b| share(a).total_cmp(&share(b)))
        .expect("modes")
}

#[test]
fn bounce_is_vertical_and_pitch_is_pitch_with_gravity_on_and_off() {
    let asm = engine();
    for gravity in [false, true] {
        let an = analyze(asm.model(), gravity).unwrap_or_else(|e| panic!("{e}"));
        let (bounce, pitch) = (dominant(&an, 2), dominant(&an, 4));
        assert_ne!(bounce, pitch);
        let motion = |i: usize| an.descriptions[i].motion;
        assert_eq!(
            motion(bounce),
            Motion::Vertical,
            "gravity {gravity}: {:?}",
            an.descriptions[bounce]
        );
        assert_eq!(
            motion(pitch),
            Motion::Pitch,
            "gravity {gravity}: {:?}",
            an.descriptions[pitch]
        );
        // The other four rigid-body motions, found the same way.
        for (dof, want) in [
            (0, Motion::ForeAft),
            (1, Motion::Lateral),
            (3, Motion::Roll),
            (5, Motion::Yaw),
        ] {
            let i = dominant(&an, dof);
            assert_eq!(
                motion(i),
                want,
                "gravity {gravity}, dof {dof}: {:?}",
                an.descriptions[i]
            );
        }
        // Bounce on mounts of 3 × 2e5 N/m under 150 kg: f = √(3k/m)/2π = 10.066 Hz (the mounts'
        // rotational stiffness and the 0.1 m offset do not couple into z: Σx = Σy = 0 over the
        // mounts' vertical stiffness).
        let f = (3.0 * 2e5 / 150.0_f64).sqrt() / (2.0 * std::f64::consts::PI);
        let got = an.modes.modes[bounce].freq_hz;
        assert!((got - f).abs() < 1e-9 * f, "bounce {got} Hz vs {f} Hz");
    }
}
