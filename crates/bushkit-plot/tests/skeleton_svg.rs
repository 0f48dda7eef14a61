//! Skeleton views written to SVG: colours, equal aspect and common scale, symbols, NaN
//! handling, mode grids and errors.

mod common;

use bushkit_plot::{
    FrameGlyph, Link, Node, PlotError, Skeleton, View, ViewOptions, write_mode_grid_svg, write_views_svg,
    write_views_svg_with,
};

const RED: &str = "#FF0000";
const BLACK: &str = "#000000";
const GREY: &str = "#969696";
const FRAME_X: &str = "#D62728";
const FRAME_Y: &str = "#2CA02C";
const FRAME_Z: &str = "#1F77B4";

/// Ground, three bodies up the y axis joined by bushings, one spring from the ground to the
/// top body, a world-aligned frame on each body.
fn column() -> Skeleton {
    let mut s = Skeleton::new();
    let ground = s.add_node(Node::ground("pelvis", [0.0, 0.0, 0.0]));
    let mut previous = ground;
    for i in 1..=3 {
        let p = [0.0, 0.1 * f64::from(i), 0.02 * f64::from(i)];
        let body = s.add_node(Node::body(format!("V{i}"), p, 0.015));
        s.add_link(Link::bushing(previous, body));
        s.add_frame(FrameGlyph::world_aligned(p, 0.03));
        previous = body;
    }
    let anchor = s.add_node(Node::point("anchor", [0.05, 0.0, 0.05]));
    s.add_link(Link::spring(anchor, previous));
    s
}

fn displaced(s: &Skeleton, dx: f64) -> Skeleton {
    let mut d = s.clone();
    for (i, node) in d.nodes.iter_mut().enumerate() {
        node.position[0] += dx * i as f64;
    }
    for frame in &mut d.frames {
        frame.origin[0] += dx;
    }
    d
}

fn views() -> [View; 2] {
    [View::new("lateral (z–y)", 2, 1), View::new("frontal (x–y)", 0, 1)]
}

#[test]
fn undeformed_alone_is_black_and_deformed_is_red_over_grey() {
    let dir = common::out_dir("views_colours");
    let undeformed = column();
    let alone = dir.join("alone.svg");
    write_views_svg(
        &alone,
        "undeformed <L1–L3>",
        &undeformed,
        None,
        &views(),
        (800, 500),
    )
    .expect("write");
    let svg = common::read_svg(&alone);
    for text in [
        "undeformed &lt;L1–L3&gt;",
        "lateral (z–y)",
        "frontal (x–y)",
        "z [m]",
        "x [m]",
        "y [m]",
    ] {
        assert!(
            common::has_text(&svg, text),
            "missing {text:?} in {:?}",
            common::texts(&svg)
        );
    }
    assert!(!svg.contains(RED), "no red without a deformed shape");
    assert_eq!(
        common::circles(&svg, BLACK).len(),
        2 * 3,
        "three bodies in two views"
    );
    for axis in [FRAME_X, FRAME_Y, FRAME_Z] {
        assert!(
            !common::polylines(&svg, axis).is_empty(),
            "frame axis {axis} drawn"
        );
    }

    let both = dir.join("deformed.svg");
    let deformed = displaced(&undeformed, 0.01);
    write_views_svg(
        &both,
        "mode 1",
        &undeformed,
        Some(&deformed),
        &views(),
        (800, 500),
    )
    .expect("write");
    let svg = common::read_svg(&both);
    assert!(
        svg.contains(&format!("stroke=\"{RED}\"")),
        "deformed shape stroked in red"
    );
    assert_eq!(common::circles(&svg, RED).len(), 2 * 3, "deformed bodies in red");
    assert_eq!(
        common::circles(&svg, GREY).len(),
        2 * 3,
        "undeformed bodies in grey underneath"
    );
    assert!(
        common::has_text(&svg, "deformed") && common::has_text(&svg, "undeformed"),
        "legend"
    );
}

#[test]
fn views_have_equal_aspect_and_one_scale() {
    let path = common::out_dir("views_aspect").join("aspect.svg");
    let mut s = Skeleton::new();
    s.add_node(Node::body("a", [0.0, 0.0, 0.0], 0.01));
    s.add_node(Node::body("b", [0.1, 0.2, 0.1], 0.01));
    // Wide in the frontal view, narrow in the lateral one: one scale must fit both.
    s.add_node(Node::body("c", [0.4, 0.2, 0.0], 0.01));
    write_views_svg(
        &path,
        "aspect",
        &s,
        None,
        &[View::new("frontal", 0, 1), View::new("lateral", 2, 1)],
        (900, 500),
    )
    .expect("write");
    let svg = common::read_svg(&path);
    let c = common::circles(&svg, BLACK);
    assert_eq!(c.len(), 6);
    let (frontal, lateral) = c.split_at(3);
    // Frontal: a → b is 0.1 m right and 0.2 m up, so twice as many pixels up as right.
    let (dx, dy) = (frontal[1].0 - frontal[0].0, frontal[0].1 - frontal[1].1);
    assert!((dy - 2 * dx).abs() <= 2, "equal aspect: dx {dx} px, dy {dy} px");
    // Lateral: a → b is 0.1 m (z) right and 0.2 m up, at the same scale as the frontal view.
    let (lx, ly) = (lateral[1].0 - lateral[0].0, lateral[0].1 - lateral[1].1);
    assert!(
        (lx - dx).abs() <= 1 && (ly - dy).abs() <= 1,
        "same scale: frontal ({dx}, {dy}), lateral ({lx}, {ly})"
    );
    // Radii follow the scale: 0.01 m is a tenth of dx.
    assert!(
        frontal
            .iter()
            .chain(lateral)
            .all(|&(_, _, r)| (r * 10 - dx).abs() <= 10),
        "radii {c:?}"
    );
}

#[test]
fn springs_are_zigzags_and_bushings_straight() {
    let path = common::out_dir("views_springs").join("springs.svg");
    write_views_svg(&path, "springs", &column(), None, &views()[..1], (500, 500)).expect("write");
    let svg = common::read_svg(&path);
    let lines = common::polylines(&svg, BLACK);
    // The zig-zag has 16 points; the ground hatching, the next longest, 12.
    let zigzags: Vec<_> = lines.iter().filter(|l| l.len() >= 16).collect();
    let straight = lines.iter().filter(|l| l.len() == 2).count();
    assert_eq!(zigzags.len(), 1, "one spring");
    assert!(straight >= 3, "three bushings (and axis ticks)");

    // The lateral view (z right, y up) of the column: ground and V1..V3 at i·(0.02, 0.1) m, so
    // on the page at P0 + i·d with d 5 times as far up as right (equal aspect).
    let bodies = common::circles(&svg, BLACK);
    assert_eq!(bodies.len(), 3, "{bodies:?}");
    let p = |i: usize| (bodies[i].0, bodies[i].1);
    let d = (p(1).0 - p(0).0, p(1).1 - p(0).1);
    assert!(d.0 > 0 && d.1 < 0, "up and forward: {d:?}");
    assert!((d.1 + 5 * d.0).abs() <= 5, "dz : dy = 1 : 5, got {d:?}");
    let near = |a: (i32, i32), b: (i32, i32)| (a.0 - b.0).abs() <= 1 && (a.1 - b.1).abs() <= 1;
    assert!(
        near(p(2), (p(1).0 + d.0, p(1).1 + d.1)),
        "evenly spaced: {bodies:?}"
    );
    let ground = (p(0).0 - d.0, p(0).1 - d.1);
    // A straight bushing joins each pair of neighbours, ground → V1 → V2 → V3.
    let chain = [ground, p(0), p(1), p(2)];
    for pair in chain.windows(2) {
        assert!(
            lines
                .iter()
                .any(|l| l.len() == 2 && near(l[0], pair[0]) && near(l[1], pair[1])),
            "no bushing from {:?} to {:?} in {lines:?}",
            pair[0],
            pair[1]
        );
    }
    // The spring runs from the anchor (z = 0.05 m = 2.5 steps of z, at the ground's height) to
    // V3.
    let zigzag = zigzags[0];
    let anchor = (ground.0 + (2.5 * f64::from(d.0)).round() as i32, ground.1);
    let (first, last) = (zigzag[0], zigzag[zigzag.len() - 1]);
    assert!(
        (first.0 - anchor.0).abs() <= 2 && (first.1 - anchor.1).abs() <= 1,
        "spring starts at {first:?}, the anchor is at {anchor:?}"
    );
    assert!(near(last, p(2)), "spring ends at {last:?}, V3 is at {:?}", p(2));
}

#[test]
fn non_finite_nodes_and_frames_are_skipped() {
    let dir = common::out_dir("views_nan");
    let mut s = column();
    s.nodes[2].position[1] = f64::NAN;
    s.nodes[3].radius = f64::INFINITY;
    s.frames[0].axes[1][1] = f64::NAN;
    s.frames[1].scale = f64::NAN;
    let mut deformed = s.clone();
    deformed.nodes[1].position = [f64::INFINITY; 3];
    let path = dir.join("nan.svg");
    write_views_svg(&path, "NaN", &s, Some(&deformed), &views(), (800, 500))
        .expect("NaN does not stop the figure");
    let svg = common::read_svg(&path);
    assert_eq!(
        common::circles(&svg, GREY).len(),
        2 * 2,
        "body 2 is skipped in both views"
    );
    assert_eq!(
        common::circles(&svg, RED).len(),
        2,
        "bodies 1 and 2 are skipped in the deformed shape"
    );
    assert!(
        !svg.contains("NaN\"") && !svg.contains("inf"),
        "no non-finite coordinate in the SVG"
    );

    // Degenerate extents: nothing at all, one point, everything at one place.
    let mut single = Skeleton::new();
    single.add_node(Node::body("only", [1.0, 2.0, 3.0], 0.0));
    let mut stacked = Skeleton::new();
    let a = stacked.add_node(Node::body("a", [0.0; 3], 0.0));
    let b = stacked.add_node(Node::body("b", [0.0; 3], 0.0));
    stacked.add_link(Link::spring(a, b));
    stacked.add_frame(FrameGlyph::world_aligned([0.0; 3], 0.0));
    for (name, skeleton) in [
        ("empty", Skeleton::new()),
        ("single", single),
        ("stacked", stacked),
    ] {
        let path = dir.join(format!("{name}.svg"));
        write_views_svg(&path, name, &skeleton, Some(&skeleton), &views(), (600, 400))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let svg = common::read_svg(&path);
        // Every body of the skeleton in both views, in grey underneath and red on top.
        let n = skeleton.nodes.len();
        assert_eq!(common::circles(&svg, GREY).len(), 2 * n, "{name}");
        assert_eq!(common::circles(&svg, RED).len(), 2 * n, "{name}");
        assert!(common::has_text(&svg, name), "{name}: title");
    }
}

#[test]
fn node_labels_are_optional() {
    let dir = common::out_dir("views_labels");
    let options = ViewOptions {
        node_labels: true,
        ..ViewOptions::default()
    };
    let path = dir.join("labels.svg");
    write_views_svg_with(&path, "labels", &column(), None, &views(), (800, 500), &options).expect("write");
    assert!(common::has_text(&common::read_svg(&path), "V2"));
    let path = dir.join("no_labels.svg");
    write_views_svg(&path, "no labels", &column(), None, &views(), (800, 500)).expect("write");
    assert!(!common::has_text(&common::read_svg(&path), "V2"));
    let path = dir.join("no_axes.svg");
    let bare = ViewOptions {
        axes: false,
        ..ViewOptions::default()
    };
    write_views_svg_with(&path, "no axes", &column(), None, &views(), (800, 500), &bare).expect("write");
    assert!(!common::has_text(&common::read_svg(&path), "y [m]"));
}

#[test]
fn mode_grid_puts_each_mode_in_its_own_captioned_panel() {
    let dir = common::out_dir("mode_grid");
    let undeformed = column();
    let panels: Vec<(String, Skeleton)> = (1..=3)
        .map(|k| {
            (
                format!("mode {k} — {:.1} Hz", 4.0 * f64::from(k)),
                displaced(&undeformed, 0.01 * f64::from(k)),
            )
        })
        .collect();
    let view = View::new("frontal (x–y)", 0, 1);
    let path = dir.join("grid.svg");
    write_mode_grid_svg(&path, "first modes", &panels, &undeformed, &view, (900, 450)).expect("write");
    let svg = common::read_svg(&path);
    for text in [
        "first modes",
        "mode 1 — 4.0 Hz",
        "mode 2 — 8.0 Hz",
        "mode 3 — 12.0 Hz",
    ] {
        assert!(common::has_text(&svg, text), "missing {text:?}");
    }
    let (red, grey) = (common::circles(&svg, RED), common::circles(&svg, GREY));
    assert_eq!(red.len(), 3 * 3);
    assert_eq!(grey.len(), 3 * 3);
    // Panel k shows node i moved by 0.01·k·i m along x (V1..V3 are nodes 1..3), at the scale
    // of the undeformed column, whose bodies are 0.1 m apart in y.
    let px_per_m = f64::from(grey[0].1 - grey[1].1) / 0.1;
    assert!(px_per_m > 0.0, "{grey:?}");
    for k in 0..3 {
        for i in 0..3 {
            let (r, g) = (red[3 * k + i], grey[3 * k + i]);
            let want = 0.01 * (k + 1) as f64 * (i + 1) as f64 * px_per_m;
            assert!(
                (f64::from(r.0 - g.0) - want).abs() <= 1.5 && (r.1 - g.1).abs() <= 1,
                "mode {}, V{}: deformed {r:?}, undeformed {g:?}, want dx {want:.1} px",
                k + 1,
                i + 1
            );
        }
    }

    // More panels than fit one row wrap onto a second.
    let many: Vec<(String, Skeleton)> = (0..8)
        .map(|k| (format!("m{k}"), displaced(&undeformed, 0.002)))
        .collect();
    let path = dir.join("grid8.svg");
    write_mode_grid_svg(&path, "eight", &many, &undeformed, &view, (1200, 700)).expect("write");
    let rows: std::collections::BTreeSet<i32> = common::circles(&common::read_svg(&path), RED)
        .iter()
        .map(|c| c.1 / 350)
        .collect();
    assert_eq!(rows.len(), 2, "two rows of panels");
}

#[test]
fn unusable_requests_are_errors_that_name_the_file() {
    let dir = common::out_dir("views_errors");
    let path = dir.join("bad.svg");
    let s = column();

    let no_views = write_views_svg(&path, "t", &s, None, &[], (800, 500));
    assert!(
        matches!(no_views, Err(PlotError::Empty { what: "views", .. })),
        "{no_views:?}"
    );
    let no_panels = write_mode_grid_svg(&path, "t", &[], &s, &views()[0], (800, 500));
    assert!(
        matches!(no_panels, Err(PlotError::Empty { what: "panels", .. })),
        "{no_panels:?}"
    );
    for bad in [View::new("same", 1, 1), View::new("w", 3, 1)] {
        let r = write_views_svg(&path, "t", &s, None, &[bad], (800, 500));
        assert!(matches!(r, Err(PlotError::View { .. })), "{r:?}");
    }
    let mut dangling = s.clone();
    dangling.add_link(Link::bushing(0, 99));
    let r = write_mode_grid_svg(
        &path,
        "t",
        &[("mode 7".to_owned(), dangling)],
        &s,
        &views()[0],
        (800, 500),
    );
    match r {
        Err(PlotError::LinkNode { skeleton, b: 99, .. }) => assert_eq!(skeleton, "mode 7"),
        other => panic!("expected LinkNode, got {other:?}"),
    }
    let tiny = write_views_svg(&path, "t", &s, None, &views(), (239, 500));
    assert!(matches!(tiny, Err(PlotError::Size { .. })), "{tiny:?}");
    assert!(!path.exists(), "nothing is written on error");

    let err = write_views_svg(
        &dir.join("missing").join("v.svg"),
        "t",
        &s,
        None,
        &views(),
        (800, 500),
    )
    .expect_err("the directory does not exist");
    assert!(
        matches!(err, PlotError::Write { .. }) && err.to_string().contains("missing"),
        "{err}"
    );
}

#[test]
fn smallest_accepted_sizes_draw_without_panicking() {
    let dir = common::out_dir("views_small");
    let s = column();
    let many: Vec<(String, Skeleton)> = (0..12).map(|k| (format!("m{k}"), s.clone())).collect();
    let path = dir.join("small_grid.svg");
    write_mode_grid_svg(&path, "small", &many, &s, &views()[0], (720, 300)).expect("the minimum panel size");
    let svg = common::read_svg(&path);
    // Twelve panels of three bodies each, all drawn, and each panel captioned.
    assert_eq!(common::circles(&svg, RED).len(), 12 * 3);
    assert_eq!(common::circles(&svg, GREY).len(), 12 * 3);
    for k in 0..12 {
        assert!(common::has_text(&svg, &format!("m{k}")), "caption m{k}");
    }
    let path = dir.join("small_views.svg");
    write_views_svg(&path, "small", &s, Some(&s), &views(), (240, 180)).expect("the minimum panel size");
    let svg = common::read_svg(&path);
    assert_eq!(common::circles(&svg, RED).len(), 2 * 3);
    assert_eq!(common::circles(&svg, GREY).len(), 2 * 3);
    let path = dir.join("small_curve.svg");
    bushkit_plot::CurvePlot::new("small", "x", "y")
        .write_svg(&path, bushkit_plot::MIN_CURVE_SIZE)
        .expect("minimum");
    let svg = common::read_svg(&path);
    assert!(common::has_text(&svg, "small"), "title");
}
