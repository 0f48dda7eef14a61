//! RON round trips (file → text → file is exact), the JSON export of the resolved model, the
//! flat export, and a world written back as an assembly.

mod common;

use approx::assert_relative_eq;
use bushkit_assembly::{Assembly, AssemblyFile, Model};
use common::{data, without_sources};

fn files() -> Vec<(String, String)> {
    [
        "compose/chain.assembly.ron",
        "compose/seated.assembly.ron",
        "cycle/a.assembly.ron",
    ]
    .iter()
    .map(|p| {
        let path = data(p);
        (
            path.display().to_string(),
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display())),
        )
    })
    .collect()
}

#[test]
fn ron_round_trip_is_exact() {
    for (name, text) in files() {
        let parsed = AssemblyFile::from_ron_str(&text, &name).unwrap_or_else(|e| panic!("{e}"));
        let written = parsed.to_ron_string().unwrap_or_else(|e| panic!("{e}"));
        let again = AssemblyFile::from_ron_str(&written, &name).unwrap_or_else(|e| panic!("{e}\n{written}"));
        assert_eq!(again, parsed, "{name}");
        assert_eq!(
            again.to_ron_string().ok().as_deref(),
            Some(written.as_str()),
            "{name}"
        );
    }
}

#[test]
fn awkward_numbers_survive() {
    let text = r#"Assembly(name: "n", gravity: (1e-300, 0.1, -9.80665),
        parameters: { "tiny": 5e-324, "big": 1.7976931348623157e308, "third": 0.3333333333333333, "e": "2 * third" })"#;
    let parsed = AssemblyFile::from_ron_str(text, "n.ron").unwrap_or_else(|e| panic!("{e}"));
    let written = parsed.to_ron_string().unwrap_or_else(|e| panic!("{e}"));
    let again = AssemblyFile::from_ron_str(&written, "n.ron").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(again, parsed);
    assert_eq!(
        again.parameters.get("tiny").and_then(|v| v.as_number()),
        Some(5e-324)
    );
}

#[test]
fn assembly_to_ron_reloads_to_the_same_model() {
    let path = data("compose/seated.assembly.ron");
    let a = Assembly::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
    let text = a.to_ron_string().unwrap_or_else(|e| panic!("{e}"));
    let b = Assembly::from_str(&text, &path.display().to_string()).unwrap_or_else(|e| panic!("{e}"));
    assert!(without_sources(b.model()) == without_sources(a.model()));
}

#[test]
fn resolved_model_json_round_trip() {
    let a = Assembly::from_file(data("compose/seated.assembly.ron")).unwrap_or_else(|e| panic!("{e}"));
    let json = a.model().to_json().unwrap_or_else(|e| panic!("{e}"));
    assert!(json.contains("\"assembly_from_body\"") && json.contains("\"left/base\""));
    let back = Model::from_json(&json, "model.json").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(&back, a.model());
    let bad = Model::from_json("{\"name\": 1}", "model.json")
        .err()
        .map(|e| e.to_string());
    assert!(bad.is_some_and(|t| t.starts_with("model.json:1:")));
}

fn assert_models_close(a: &Model, b: &Model) {
    assert_eq!(a.bodies.len(), b.bodies.len());
    for (x, y) in a.bodies.iter().zip(&b.bodies) {
        assert_eq!(x.name, y.name);
        assert_relative_eq!(x.mass, y.mass, max_relative = 1e-14);
        for k in 0..3 {
            assert_relative_eq!(x.com[k], y.com[k], epsilon = 1e-15);
            assert_relative_eq!(
                x.assembly_from_body.translation[k],
                y.assembly_from_body.translation[k],
                epsilon = 1e-14
            );
            for l in 0..3 {
                assert_relative_eq!(x.inertia[k][l], y.inertia[k][l], epsilon = 1e-15);
            }
        }
        let (qa, qb) = (
            x.assembly_from_body.to_pose().rotation,
            y.assembly_from_body.to_pose().rotation,
        );
        assert!(qa.angle_between(qb) < 1e-7, "{}", x.name);
        assert_eq!(x.lock_rotations, y.lock_rotations);
        assert_eq!(x.fixed, y.fixed);
    }
    assert_eq!(a.bushings.len(), b.bushings.len());
    for (x, y) in a.bushings.iter().zip(&b.bushings) {
        assert_eq!((&x.name, &x.body_a, &x.body_c), (&y.name, &y.body_a, &y.body_c));
        assert_eq!(x.stiffness, y.stiffness);
        assert_eq!(x.damping, y.damping);
        for k in 0..3 {
            assert_relative_eq!(
                x.body_a_from_frame_a.translation[k],
                y.body_a_from_frame_a.translation[k],
                epsilon = 1e-14
            );
            assert_relative_eq!(
                x.body_c_from_frame_c.translation[k],
                y.body_c_from_frame_c.translation[k],
                epsilon = 1e-14
            );
        }
    }
    assert_eq!(a.springs.len(), b.springs.len());
    for (x, y) in a.springs.iter().zip(&b.springs) {
        assert_eq!((&x.name, &x.body_a, &x.body_b), (&y.name, &y.body_a, &y.body_b));
        assert_relative_eq!(x.free_length, y.free_length, max_relative = 1e-14);
        assert_eq!((x.stiffness, x.damping), (y.stiffness, y.damping));
    }
}

#[test]
fn flat_export_reloads_to_the_same_model() {
    let a = Assembly::from_file(data("compose/seated.assembly.ron")).unwrap_or_else(|e| panic!("{e}"));
    let flat = bushkit_assembly::AssemblyFile::from_model(a.model()).expect("no joints");
    assert!(flat.includes.is_empty() && flat.parameters.is_empty());
    let text = flat.to_ron_string().unwrap_or_else(|e| panic!("{e}"));
    let b = Assembly::from_str(&text, "flat.ron").unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_models_close(a.model(), b.model());
    assert_eq!(a.model().outputs.len(), b.model().outputs.len());
}

#[test]
fn world_state_is_written_back() {
    let a = Assembly::from_file(data("compose/seated.assembly.ron")).unwrap_or_else(|e| panic!("{e}"));
    let mut built = a.build().unwrap_or_else(|e| panic!("{e}"));
    // At rest the world is the model.
    let m0 = Model::from_world(&built.world, &built.handles).unwrap_or_else(|e| panic!("{e}"));
    assert_models_close(a.model(), &m0);
    // Move a body in the world; the export follows.
    let h = built.handles.body("seat").unwrap_or_else(|| panic!());
    let rb = built
        .world
        .body_mut(h)
        .unwrap_or_else(|| panic!("no seat in the world"));
    let mut p = *rb.position();
    p.translation.y += 0.01;
    rb.set_position(p, true);
    let file = Assembly::from_world(&built.world, &built.handles).unwrap_or_else(|e| panic!("{e}"));
    let text = file.to_ron_string().unwrap_or_else(|e| panic!("{e}"));
    let back = Assembly::from_str(&text, "world.ron").unwrap_or_else(|e| panic!("{e}\n{text}"));
    let y = back
        .model()
        .body("seat")
        .map(|b| b.assembly_from_body.translation[1]);
    assert_relative_eq!(y.unwrap_or_else(|| panic!("no seat")), 0.06, epsilon = 1e-15);
    // Updating the model keeps what the world does not hold: outputs, shapes, sources.
    assert!(
        a.model()
            .body("seat")
            .is_some_and(|b| b.shape.is_some() && !b.source.is_empty())
    );
    let kept = a
        .model()
        .updated_from_world(&built.world, &built.handles)
        .unwrap_or_else(|e| panic!("{e}"));
    let moved = kept.body("seat").map(|b| b.assembly_from_body.translation[1]);
    assert_relative_eq!(moved.unwrap_or_else(|| panic!("no seat")), 0.06, epsilon = 1e-15);
    assert_eq!(kept.outputs, a.model().outputs);
    assert_eq!(
        kept.body("seat").and_then(|b| b.shape),
        a.model().body("seat").and_then(|b| b.shape)
    );
    assert_eq!(
        kept.body("seat").map(|b| b.source.clone()),
        a.model().body("seat").map(|b| b.source.clone())
    );
}
