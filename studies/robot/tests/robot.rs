//! The robot study runs headless in its short mode, and the resonances rapier simulates with the
//! implicit integrator (revolute joints with servos, colliders, the plate on the floor by contact)
//! match the linear model in joint coordinates within 2 %.

use bushkit_robot::{RobotOptions, TAPS, render, run};

#[test]
fn simulated_resonances_match_the_linear_model() -> anyhow::Result<()> {
    let report = run(&RobotOptions::new(true))?;
    println!("{}", render(&report));
    assert_eq!(report.taps.len(), TAPS.len());
    // Joint coordinates, not a bushing in each joint's place: turret 6 + shoulder + elbow +
    // gripper 6.
    assert_eq!(report.linear_coordinates, 14);
    for t in &report.taps {
        assert!(
            t.rel_error.abs() < 0.02,
            "tap {}: simulated {:.3} Hz, linear mode {} at {:.3} Hz ({:+.2} %)",
            t.tap.name,
            t.sim_freq_hz,
            t.mode,
            t.linear_freq_hz,
            100.0 * t.rel_error
        );
    }
    // The robot really stands on the floor (contact carries its weight) and the servos hold.
    assert!(
        (report.contact_ratio - 1.0).abs() < 0.02,
        "floor contact force / weight = {}",
        report.contact_ratio
    );
    assert!(
        report.max_joint_error_rad < 0.01,
        "servo deflection {} rad",
        report.max_joint_error_rad
    );
    Ok(())
}
