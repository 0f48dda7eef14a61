// The walk-through of docs/analysis-api.md, shown there verbatim and run by
// `cargo test --release -p bushkit-cli --test docs_examples` from the repository root.
use bushkit_assembly::Assembly;
use bushkit_modal::{
    Axis, Equilibrium, EquilibriumOptions, classify_options, describe, equilibrium, linearize, modes,
};
use bushkit_sweep::{LinearResponse, OutputPoint, TimeSweepSpec, time_sweep};

/// Load → build → operating point → linearize → modes → linear response → time sweep, on the
/// quick-start model with a softer mount. Returns the vertical mode [Hz] and the linear TR at
/// 9 Hz [-].
fn quickstart_analysis() -> anyhow::Result<(f64, f64)> {
    // 1. Load: parse, resolve includes and parameters, check every name (errors carry file:line:col).
    let mut asm = Assembly::from_file("docs/examples/quickstart.assembly.ron")?;
    asm.set_parameters(&[("k_scale", 0.8)])?; // what `--set k_scale=0.8` does

    // 2. Build the rapier world (bodies with explicit mass properties, bushings, springs).
    let built = asm.build()?;

    // 3. Operating point: the posture as written, without gravity (`--gravity off`) ...
    let eq = Equilibrium::current(&built.world, false);
    // ... or the static equilibrium under the file's gravity (`--gravity on`; Newton with line search).
    let eq_gravity = equilibrium(&built.world, &EquilibriumOptions::default())?;
    assert!(eq_gravity.iterations > 0);

    // 4. Linearize there: M, K (with the geometric stiffness of loaded elements), C, base coupling.
    let lin = linearize(&built.world, &eq)?;

    // 5. Undamped modes, lowest first, with damping ratio and effective masses; their
    //    description (vertical, pitch, bending, …) from the model's declared axes and tags.
    //    (`bushkit_modal::analyze(asm.model(), gravity)` does steps 2–5 in one call.)
    let m = modes(&lin)?;
    let described = describe(&lin, &m, &classify_options(asm.model())?)?;
    let (axial, what) = m
        .modes
        .iter()
        .zip(&described)
        .find(|(mode, _)| mode.relevant_in[Axis::Y.index()])
        .expect("a vertical mode");
    println!("vertical mode {:.3} Hz ({})", axial.freq_hz, what.motion.label());

    // 6. Linear response: transmissibility from the ground to the sensor's centre of mass [-] ...
    let resp = LinearResponse::new(&lin);
    let ground = resp.base_body("ground")?;
    let sensor = OutputPoint {
        body: resp.free_body("sensor")?,
        offset: [0.0; 3],
    };
    let freqs_hz = [5.0, 9.0, 15.0];
    let tr = resp.transmissibility(ground, Axis::Y, &sensor, Axis::Y, &freqs_hz)?;
    // ... and the driving-point apparent mass [kg] (→ the total mass at low frequency).
    let am = resp.apparent_mass(ground, Axis::Y, &freqs_hz)?;
    for ((f, t), a) in freqs_hz.iter().zip(&tr).zip(&am) {
        println!(
            "{f:5.1} Hz  TR {:.3}  phase {:6.1}°  |M| {:.2} kg",
            t.norm(),
            t.arg().to_degrees(),
            a.norm()
        );
    }

    // 7. Time-domain sweep of the nonlinear model (the paper's method): each frequency runs in a
    //    fresh world from the factory, in parallel.
    let factory = || asm.build().map(|b| b.world);
    let mut spec = TimeSweepSpec::new("ground", Axis::Y, "sensor", Axis::Y, 1.15, vec![9.0]);
    spec.progress = false; // no progress bar
    let points = time_sweep(&factory, &lin, &eq, &spec)?;
    println!(
        "time domain at 9 Hz: TR {:.3} (converged: {})",
        points[0].tr, points[0].converged
    );
    Ok((axial.freq_hz, tr[1].norm()))
}
