//! Curve plots written to SVG: content, NaN handling, clipping, degenerate ranges, errors.

mod common;

use bushkit_plot::{CurvePlot, PlotError, Series};
use common::{Dir, Ticks};

const BLUE: &str = "#0072B2"; // palette colour 0
const VERMILLION: &str = "#D55E00"; // palette colour 1
const REFERENCE: &str = "#5A5A5A"; // reference lines and annotations

/// Pixels are whole numbers on both sides of the comparison (the ticks and the data): a point
/// is where the axes put it when it is within 1.5 px.
const PX_TOL: f64 = 1.5;

/// Asserts that pixel `(px, py)` shows data point `(x, y)` on the axes read from the SVG.
fn assert_at(what: &str, (px, py): (i32, i32), (x, y): (f64, f64), xt: &Ticks, yt: &Ticks) {
    let (ex, ey) = (xt.px(x), yt.px(y));
    assert!(
        (f64::from(px) - ex).abs() <= PX_TOL && (f64::from(py) - ey).abs() <= PX_TOL,
        "{what}: ({x}, {y}) drawn at ({px}, {py}), the axes put it at ({ex:.1}, {ey:.1})"
    );
}

/// The polylines of `color` without the legend swatch, the one drawn last.
fn curves(svg: &str, color: &str) -> Vec<Vec<(i32, i32)>> {
    let mut lines = common::polylines(svg, color);
    let swatch = lines.pop().expect("a legend swatch");
    assert_eq!(
        swatch.len(),
        2,
        "the legend swatch is one short segment: {swatch:?}"
    );
    assert_eq!(
        swatch[0].1, swatch[1].1,
        "the legend swatch is horizontal: {swatch:?}"
    );
    lines
}

fn transmissibility() -> CurvePlot {
    let curve: Vec<(f64, f64)> = (0..=200)
        .map(|i| f64::from(i) * 0.1)
        .map(|f| (f, 1.0 / ((1.0 - (f / 5.0).powi(2)).abs() + 0.3)))
        .collect();
    CurvePlot::new("Seat-to-head TR <model & paper>", "frequency [Hz]", "TR [-]")
        .with_series(Series::line("linear model", curve))
        .with_series(Series::markers(
            "time domain",
            vec![(2.0, 1.2), (5.0, 3.1), (8.0, 0.7)],
        ))
        .with_vertical_line(4.8, "paper peak 4.8 Hz")
        .with_annotation(5.0, 3.3, "paper: TR 3.3")
}

#[test]
fn transmissibility_plot_contains_titles_series_and_reference_lines() {
    let path = common::out_dir("curve_content").join("tr.svg");
    transmissibility()
        .write_svg(&path, (800, 500))
        .expect("write the plot");
    let svg = common::read_svg(&path);
    for text in [
        "Seat-to-head TR &lt;model &amp; paper&gt;",
        "frequency [Hz]",
        "TR [-]",
        "linear model",
        "time domain",
        "paper peak 4.8 Hz",
        "paper: TR 3.3",
    ] {
        assert!(
            common::has_text(&svg, text),
            "missing text {text:?} in {:?}",
            common::texts(&svg)
        );
    }
    // The line in palette colour 0 (plus its legend swatch), markers filled in colour 1.
    assert!(common::polylines(&svg, BLUE).len() >= 2);
    assert_eq!(
        svg.matches(&format!("fill=\"{VERMILLION}\"")).count(),
        3 + 1,
        "3 markers + legend swatch"
    );
    // The x axis spans the data exactly (no padding), labelled every 2 Hz.
    let xt = common::ticks(&svg, Dir::X, false);
    let want: Vec<String> = (0..=10).map(|i| (2 * i).to_string()).collect();
    assert_eq!(xt.texts(), want);
    xt.assert_consistent(1.0);
    let yt = common::ticks(&svg, Dir::Y, false);
    assert!(yt.labels.len() >= 3, "{:?}", yt.labels);
    yt.assert_consistent(1.0);
    // y spans the data (1/15.3 at 20 Hz … 1/0.3 at 5 Hz) padded by 5 % of the span each side.
    let (lo, hi) = (1.0 / 15.3, 1.0 / 0.3);
    let pad = 0.05 * (hi - lo);
    let (_, _, top, bottom) = common::plot_area(&svg);
    assert!(
        (yt.px(lo - pad) - bottom).abs() <= PX_TOL,
        "{} vs {bottom}",
        yt.px(lo - pad)
    );
    assert!(
        (yt.px(hi + pad) - top).abs() <= PX_TOL,
        "{} vs {top}",
        yt.px(hi + pad)
    );
    // The curve: one polyline of all 201 points, each where the axes put its data point.
    let data = transmissibility().series[0].points.clone();
    assert_eq!(data.len(), 201);
    let lines = curves(&svg, BLUE);
    assert_eq!(lines.len(), 1, "one unbroken curve");
    assert_eq!(lines[0].len(), data.len());
    for (i, (&px, &d)) in lines[0].iter().zip(&data).enumerate() {
        assert_at(&format!("curve point {i}"), px, d, &xt, &yt);
    }
    // The three markers where their data are (the fourth circle is the legend's).
    let circles = common::filled_circles(&svg, VERMILLION);
    assert_eq!(circles.len(), 3 + 1);
    for (i, d) in [(2.0, 1.2), (5.0, 3.1), (8.0, 0.7)].into_iter().enumerate() {
        assert_at(&format!("marker {i}"), circles[i], d, &xt, &yt);
    }
    // The dashed reference line at 4.8 Hz, from the bottom of the plot to its top.
    let dashes = common::polylines(&svg, REFERENCE);
    assert!(dashes.len() >= 10, "{} dashes", dashes.len());
    for &(x, _) in dashes.iter().flatten() {
        assert!((f64::from(x) - xt.px(4.8)).abs() <= PX_TOL, "dash at x = {x}");
    }
    // The annotation's cross is centred on (5.0, 3.3): two strokes of the reference colour.
    let cross = common::lines(&svg, REFERENCE);
    assert_eq!(cross.len(), 2, "{cross:?}");
    for (x1, y1, x2, y2) in cross {
        assert_at("annotation", ((x1 + x2) / 2, (y1 + y2) / 2), (5.0, 3.3), &xt, &yt);
    }
}

#[test]
fn non_finite_points_are_skipped_and_break_the_line() {
    let path = common::out_dir("curve_nan").join("nan.svg");
    let points = vec![
        (0.0, 1.0),
        (1.0, 2.0),
        (2.0, f64::NAN),
        (3.0, 1.5),
        (f64::INFINITY, 1.0),
        (4.0, 1.0),
        (5.0, 3.0),
    ];
    CurvePlot::new("NaN", "x", "y")
        .with_series(Series::line_markers("broken", points))
        .with_series(Series::markers("all NaN", vec![(f64::NAN, f64::NAN); 3]))
        .with_series(Series::line("empty", Vec::new()))
        .write_svg(&path, (600, 400))
        .expect("NaN points do not stop the plot");
    let svg = common::read_svg(&path);
    assert!(
        !svg.contains("NaN\"") && !svg.contains("inf"),
        "no non-finite coordinate in the SVG"
    );
    // Pieces (0,1)-(1,2) and (4,1)-(5,3) plus the legend swatch; (3, 1.5) alone draws no line.
    assert_eq!(common::polylines(&svg, BLUE).len(), 2 + 1);
    let (xt, yt) = (
        common::ticks(&svg, Dir::X, false),
        common::ticks(&svg, Dir::Y, false),
    );
    xt.assert_consistent(1.0);
    yt.assert_consistent(1.0);
    // The x axis spans the finite x values, 0 … 5.
    assert_eq!(xt.labels.first().map(|l| l.0.as_str()), Some("0"));
    assert_eq!(xt.labels.last().map(|l| l.0.as_str()), Some("5"));
    let pieces = curves(&svg, BLUE);
    let want = [[(0.0, 1.0), (1.0, 2.0)], [(4.0, 1.0), (5.0, 3.0)]];
    assert_eq!(pieces.len(), want.len());
    for (piece, want) in pieces.iter().zip(&want) {
        assert_eq!(piece.len(), 2, "{piece:?}");
        for (&px, &d) in piece.iter().zip(want) {
            assert_at("line", px, d, &xt, &yt);
        }
    }
    // Markers at the five finite points only, none for the all-NaN series (colour 1), which
    // keeps its legend swatch.
    let markers = common::filled_circles(&svg, BLUE);
    let finite = [(0.0, 1.0), (1.0, 2.0), (3.0, 1.5), (4.0, 1.0), (5.0, 3.0)];
    assert_eq!(markers.len(), finite.len() + 1, "{markers:?}");
    for (&m, &d) in markers.iter().zip(&finite) {
        assert_at("marker", m, d, &xt, &yt);
    }
    assert_eq!(
        common::filled_circles(&svg, VERMILLION).len(),
        1,
        "legend swatch only"
    );
    assert!(
        common::has_text(&svg, "all NaN") && common::has_text(&svg, "empty"),
        "legend keeps empty series"
    );
}

#[test]
fn a_plot_with_nothing_drawable_is_still_written() {
    let dir = common::out_dir("curve_empty");
    CurvePlot::new("empty", "x", "y")
        .write_svg(&dir.join("empty.svg"), (300, 200))
        .expect("empty plot");
    let svg = common::read_svg(&dir.join("empty.svg"));
    // Nothing drawable: unit ranges on both axes, and no legend.
    for dir in [Dir::X, Dir::Y] {
        let t = common::ticks(&svg, dir, false);
        t.assert_consistent(1.0);
        let texts = t.texts();
        assert_eq!(
            (texts.first(), texts.last()),
            (Some(&"0"), Some(&"1")),
            "{dir:?} {texts:?}"
        );
    }
    assert!(common::polylines(&svg, BLUE).is_empty());
    CurvePlot::new("only NaN, log", "x", "y")
        .with_series(Series::line(
            "nan",
            vec![(f64::NAN, 1.0), (1.0, -2.0), (2.0, 0.0)],
        ))
        .with_log_y(true)
        .write_svg(&dir.join("log_nothing.svg"), (300, 200))
        .expect("log plot without positive data");
    let svg = common::read_svg(&dir.join("log_nothing.svg"));
    // The unit plot-space range of a log axis is the decade 1 … 10.
    let yt = common::ticks(&svg, Dir::Y, true);
    let texts = yt.texts();
    assert_eq!(
        (texts.first(), texts.last()),
        (Some(&"1"), Some(&"10")),
        "{texts:?}"
    );
    yt.assert_consistent(1.0);
    assert_eq!(common::polylines(&svg, BLUE).len(), 1, "the legend swatch only");
}

#[test]
fn degenerate_ranges_are_widened() {
    let dir = common::out_dir("curve_degenerate");
    let r10 = 10f64.sqrt();
    // (file, plot, log axes, expected x range, expected y range, what is drawn in colour 0:
    // markers or line points).
    type Range = (f64, f64);
    type Drawn = (Vec<(f64, f64)>, Vec<(f64, f64)>);
    type Case = (&'static str, CurvePlot, bool, Range, Range, Drawn);
    let cases: [Case; 4] = [
        (
            // A single point: ±10 % of its magnitude on both axes, the marker in the centre.
            "point.svg",
            CurvePlot::new("one point", "x", "y").with_series(Series::markers("p", vec![(2.0, 2.0)])),
            false,
            (1.8, 2.2),
            (1.8, 2.2),
            (vec![(2.0, 2.0)], vec![]),
        ),
        (
            // A flat line at zero: y widened to ±1, x spans the data, the line across the middle.
            "flat.svg",
            CurvePlot::new("flat", "x", "y").with_series(Series::line("y = 0", vec![(0.0, 0.0), (1.0, 0.0)])),
            false,
            (0.0, 1.0),
            (-1.0, 1.0),
            (vec![], vec![(0.0, 0.0), (1.0, 0.0)]),
        ),
        (
            // Equal explicit bounds: 3 ± 0.3 and 0 ± 1; the line (x in 0 … 1) is outside.
            "equal_bounds.svg",
            CurvePlot::new("equal bounds", "x", "y")
                .with_series(Series::line("l", vec![(0.0, 1.0), (1.0, 2.0)]))
                .with_x_range(3.0, 3.0)
                .with_y_range(0.0, 0.0),
            false,
            (2.7, 3.3),
            (-1.0, 1.0),
            (vec![], vec![]),
        ),
        (
            // A single point on log axes: half a decade each side, 10/√10 … 10·√10.
            "log_point.svg",
            CurvePlot::new("log point", "x", "y")
                .with_series(Series::markers("p", vec![(10.0, 10.0)]))
                .with_log_x(true)
                .with_log_y(true),
            true,
            (10.0 / r10, 10.0 * r10),
            (10.0 / r10, 10.0 * r10),
            (vec![(10.0, 10.0)], vec![]),
        ),
    ];
    for (name, plot, log, (x_lo, x_hi), (y_lo, y_hi), (markers, line)) in cases {
        let path = dir.join(name);
        plot.write_svg(&path, (400, 300))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let svg = common::read_svg(&path);
        let (xt, yt) = (common::ticks(&svg, Dir::X, log), common::ticks(&svg, Dir::Y, log));
        xt.assert_consistent(1.0);
        yt.assert_consistent(1.0);
        let (left, right, top, bottom) = common::plot_area(&svg);
        for (what, got, want) in [
            ("x lo", xt.px(x_lo), left),
            ("x hi", xt.px(x_hi), right),
            ("y lo", yt.px(y_lo), bottom),
            ("y hi", yt.px(y_hi), top),
        ] {
            assert!(
                (got - want).abs() <= PX_TOL,
                "{name}: {what} at {got:.1} px, the plot edge at {want} px"
            );
        }
        let circles = common::filled_circles(&svg, BLUE);
        assert_eq!(
            circles.len(),
            markers.len() + usize::from(!markers.is_empty()),
            "{name}"
        );
        for (&c, &d) in circles.iter().zip(&markers) {
            assert_at(name, c, d, &xt, &yt);
        }
        if !markers.is_empty() {
            // A markers-only series: its legend swatch is a marker too.
            assert!(common::polylines(&svg, BLUE).is_empty(), "{name}");
            continue;
        }
        let pieces = curves(&svg, BLUE);
        if line.is_empty() {
            assert!(pieces.is_empty(), "{name}: {pieces:?}");
        } else {
            assert_eq!(pieces.len(), 1, "{name}");
            assert_eq!(pieces[0].len(), line.len(), "{name}");
            for (&p, &d) in pieces[0].iter().zip(&line) {
                assert_at(name, p, d, &xt, &yt);
            }
        }
    }
}

#[test]
fn lines_outside_an_explicit_range_are_clipped() {
    let path = common::out_dir("curve_clip").join("clip.svg");
    let size = (500, 400);
    let steep: Vec<(f64, f64)> = (-100..=100)
        .map(|i| f64::from(i) * 0.1)
        .map(|x| (x, x * x))
        .collect();
    CurvePlot::new("clipped", "x", "y")
        .with_series(Series::line("x²", steep))
        .with_x_range(-1.0, 1.0)
        .with_y_range(0.0, 0.5)
        .write_svg(&path, size)
        .expect("write");
    let svg = common::read_svg(&path);
    let lines = common::polylines(&svg, BLUE);
    assert!(
        lines.len() >= 2,
        "the parabola leaves the range twice: {} pieces",
        lines.len() - 1
    );
    for (x, y) in lines.iter().flatten() {
        assert!(
            (0..=size.0 as i32).contains(x) && (0..=size.1 as i32).contains(y),
            "({x}, {y}) off the page"
        );
    }
    // Inside the plot, y = x² enters and leaves through the top edge at x = ∓√0.5; between
    // the two clipped ends lie the 15 data points x = −0.7 … 0.7.
    let (xt, yt) = (
        common::ticks(&svg, Dir::X, false),
        common::ticks(&svg, Dir::Y, false),
    );
    xt.assert_consistent(1.0);
    yt.assert_consistent(1.0);
    let (left, right, top, bottom) = common::plot_area(&svg);
    for &(x, y) in lines.iter().flatten() {
        assert!(
            (left - PX_TOL..=right + PX_TOL).contains(&f64::from(x))
                && (top - PX_TOL..=bottom + PX_TOL).contains(&f64::from(y)),
            "({x}, {y}) outside the plot area"
        );
    }
    let pieces = curves(&svg, BLUE);
    assert_eq!(pieces.len(), 1, "{pieces:?}");
    let piece = &pieces[0];
    assert_eq!(piece.len(), 15 + 2, "{piece:?}");
    let edge = 0.5_f64.sqrt();
    assert_at("entry", piece[0], (-edge, 0.5), &xt, &yt);
    assert_at("exit", piece[16], (edge, 0.5), &xt, &yt);
    for (i, &p) in piece[1..16].iter().enumerate() {
        let x = f64::from(i as i32 - 7) * 0.1;
        assert_at("parabola", p, (x, x * x), &xt, &yt);
    }
}

#[test]
fn log_axes_drop_non_positive_values() {
    let path = common::out_dir("curve_log").join("log.svg");
    let history = vec![
        (0.0, 1.0),
        (1.0, 0.1),
        (2.0, 0.0),
        (3.0, -1.0),
        (4.0, 1e-3),
        (5.0, 1e-4),
    ];
    CurvePlot::new("convergence", "iteration", "residual")
        .with_series(Series::line_markers("residual", history))
        .with_log_y(true)
        .write_svg(&path, (500, 350))
        .expect("write");
    let svg = common::read_svg(&path);
    assert_eq!(
        common::polylines(&svg, BLUE).len(),
        2 + 1,
        "two pieces around the non-positive values + legend"
    );
    assert_eq!(
        svg.matches(&format!("fill=\"{BLUE}\"")).count(),
        4 + 1,
        "4 positive markers + legend swatch"
    );
    // The positive values 1e-4 … 1, padded by 5 % in log space, extend to the decades
    // 1e-5 … 10: one label per decade, evenly spaced.
    let yt = common::ticks(&svg, Dir::Y, true);
    assert_eq!(yt.texts(), ["1e-5", "1e-4", "0.001", "0.01", "0.1", "1", "10"]);
    yt.assert_consistent(1.0);
    let (_, _, top, bottom) = common::plot_area(&svg);
    assert!((yt.px(1e-5) - bottom).abs() <= PX_TOL && (yt.px(10.0) - top).abs() <= PX_TOL);
    let xt = common::ticks(&svg, Dir::X, false);
    xt.assert_consistent(1.0);
    assert_eq!(xt.labels.first().map(|l| l.0.as_str()), Some("0"));
    assert_eq!(xt.labels.last().map(|l| l.0.as_str()), Some("5"));
    let pieces = curves(&svg, BLUE);
    let want = [[(0.0, 1.0), (1.0, 0.1)], [(4.0, 1e-3), (5.0, 1e-4)]];
    assert_eq!(pieces.len(), want.len());
    for (piece, want) in pieces.iter().zip(&want) {
        assert_eq!(piece.len(), 2, "{piece:?}");
        for (&p, &d) in piece.iter().zip(want) {
            assert_at("log line", p, d, &xt, &yt);
        }
    }
    let markers = common::filled_circles(&svg, BLUE);
    let positive = [(0.0, 1.0), (1.0, 0.1), (4.0, 1e-3), (5.0, 1e-4)];
    assert_eq!(markers.len(), positive.len() + 1);
    for (&m, &d) in markers.iter().zip(&positive) {
        assert_at("log marker", m, d, &xt, &yt);
    }
}

#[test]
fn unusable_requests_are_errors_that_name_the_file() {
    let dir = common::out_dir("curve_errors");
    let path = dir.join("bad.svg");
    let plot = || CurvePlot::new("t", "x", "y").with_series(Series::line("l", vec![(1.0, 1.0), (2.0, 2.0)]));

    let reversed = plot().with_x_range(2.0, 1.0).write_svg(&path, (400, 300));
    assert!(
        matches!(reversed, Err(PlotError::Range { axis: "x", .. })),
        "{reversed:?}"
    );
    let log_zero = plot()
        .with_log_y(true)
        .with_y_range(0.0, 1.0)
        .write_svg(&path, (400, 300));
    assert!(
        matches!(log_zero, Err(PlotError::Range { axis: "y", .. })),
        "{log_zero:?}"
    );
    let nan_range = plot().with_y_range(f64::NAN, 1.0).write_svg(&path, (400, 300));
    assert!(
        matches!(nan_range, Err(PlotError::Range { axis: "y", .. })),
        "{nan_range:?}"
    );
    let tiny = plot().write_svg(&path, (10, 10));
    assert!(matches!(tiny, Err(PlotError::Size { .. })), "{tiny:?}");
    assert!(!path.exists(), "nothing is written on error");

    let missing_dir = dir.join("no such dir").join("plot.svg");
    let err = plot()
        .write_svg(&missing_dir, (400, 300))
        .expect_err("the directory does not exist");
    assert!(matches!(err, PlotError::Write { .. }), "{err:?}");
    assert!(
        err.to_string().contains("no such dir"),
        "message names the file: {err}"
    );
}
