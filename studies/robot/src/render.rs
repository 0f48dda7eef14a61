//! The report as text.

use std::fmt::Write as _;

use crate::{RobotReport, TAP_N_S};

/// The report as the text the example prints. Writing to a `String` cannot fail, so the
/// `fmt::Result`s are dropped.
pub fn render(r: &RobotReport) -> String {
    let mut s = String::new();
    let (b, k, j, c) = r.counts;
    let _ = writeln!(
        s,
        "Robot (assets/urdf/isolated_arm.urdf): {b} bodies, {k} bushings (isolators, wrist), {j} revolute joints held by servos, {c} colliders"
    );
    let _ = writeln!(
        s,
        "The isolators carry {:.2} kg; the floor carries {:.2} kg by contact (contact force / weight at the tap: {:.4})",
        r.masses.0, r.masses.1, r.contact_ratio
    );
    let _ = writeln!(
        s,
        "Import warnings: {}",
        if r.warnings.is_empty() {
            "none".to_string()
        } else {
            r.warnings.join("; ")
        }
    );
    let _ = writeln!(
        s,
        "\nLinear model (plate fixed, the arm on its revolute joints with the servos, {} coordinates; equilibrium under gravity):",
        r.linear_coordinates
    );
    let _ = writeln!(
        s,
        " #   f [Hz]  f_d [Hz]   ζ [-]   eff. mass x/y/z [%]   motion                 most kinetic energy"
    );
    for m in &r.modes {
        let _ = writeln!(
            s,
            "{:>2}  {:7.3}  {:7.3}  {:6.4}   {:5.1} {:5.1} {:5.1}      {:<22} {} ({:.0} %)",
            m.index,
            m.freq_hz,
            m.damped_freq_hz,
            m.damping_ratio,
            m.eff_mass_pct[0],
            m.eff_mass_pct[1],
            m.eff_mass_pct[2],
            m.motion.label(),
            m.body.0,
            100.0 * m.body.1
        );
    }
    let rigid: Vec<String> = r.rigid_arm_freqs_hz.iter().map(|f| format!("{f:.2}")).collect();
    let _ = writeln!(
        s,
        "With the joints welded instead (the arm one rigid assembly): {} Hz",
        rigid.join(", ")
    );
    let _ = writeln!(
        s,
        "\nTaps of {TAP_N_S} N·s on the turret, rapier simulation (joints, contacts) against the linear model:"
    );
    let _ = writeln!(
        s,
        "tap        channel   simulated DFT peak   linear mode   linear f   difference"
    );
    for t in &r.taps {
        let _ = writeln!(
            s,
            "{:<10} {:<7}   {:10.3} Hz        #{:<3}        {:7.3} Hz   {:+6.2} %",
            t.tap.name,
            t.tap.channel.label(),
            t.sim_freq_hz,
            t.mode,
            t.linear_freq_hz,
            100.0 * t.rel_error
        );
    }
    let _ = writeln!(
        s,
        "Largest servo deflection from the commanded pose: {:.2e} rad",
        r.max_joint_error_rad
    );
    s
}
