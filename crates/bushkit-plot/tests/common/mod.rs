//! Helpers shared by the SVG tests: an output directory and a small well-formedness check.

#![allow(dead_code, reason = "each test file uses a different subset")]

use std::path::PathBuf;

/// The output directory of one test, `bushkit-plot-tests/TEST` under the system temporary
/// directory (overwritten by each run, so the figures can be inspected afterwards).
pub fn out_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join("bushkit-plot-tests").join(test);
    std::fs::create_dir_all(&dir).expect("create the test output directory");
    dir
}

/// Reads an SVG file and checks it is well-formed enough for a viewer: it starts with `<svg`
/// or `<?xml`, every tag is closed in order, the root ends the file, and `&` only starts an
/// entity.
pub fn read_svg(path: &std::path::Path) -> String {
    let svg = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        svg.starts_with("<svg") || svg.starts_with("<?xml"),
        "{}: starts with {:?}",
        path.display(),
        &svg[..20.min(svg.len())]
    );
    assert!(
        svg.trim_end().ends_with("</svg>"),
        "{}: does not end with </svg>",
        path.display()
    );
    let mut open: Vec<&str> = Vec::new();
    let mut rest = svg.as_str();
    while let Some(start) = rest.find('<') {
        check_entities(&rest[..start]);
        let end = rest[start..]
            .find('>')
            .map(|e| start + e)
            .expect("unterminated tag");
        let tag = &rest[start + 1..end];
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(open.pop(), Some(name.trim()), "mismatched closing tag </{name}>");
        } else if !tag.starts_with('?') && !tag.starts_with('!') && !tag.ends_with('/') {
            open.push(tag.split_whitespace().next().expect("tag name"));
        }
        check_entities(tag);
        rest = &rest[end + 1..];
    }
    assert!(open.is_empty(), "unclosed tags {open:?}");
    svg
}

fn check_entities(text: &str) {
    for (i, _) in text.match_indices('&') {
        let entity = &text[i..];
        assert!(
            ["&amp;", "&lt;", "&gt;", "&quot;", "&apos;", "&#"]
                .iter()
                .any(|e| entity.starts_with(e)),
            "bare & in {text:?}"
        );
    }
}

/// The `(x, y)` pixel coordinates of every `<polyline>` whose stroke is `color` (e.g. "#0072B2").
pub fn polylines(svg: &str, color: &str) -> Vec<Vec<(i32, i32)>> {
    elements(svg, "<polyline")
        .filter(|e| e.contains(&format!("stroke=\"{color}\"")))
        .map(|e| {
            attribute(e, "points")
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').expect("x,y");
                    (x.parse().expect("x"), y.parse().expect("y"))
                })
                .collect()
        })
        .collect()
}

/// `(cx, cy, r)` of every `<circle>` whose stroke is `color`.
pub fn circles(svg: &str, color: &str) -> Vec<(i32, i32, i32)> {
    elements(svg, "<circle")
        .filter(|e| e.contains(&format!("stroke=\"{color}\"")))
        .map(|e| {
            let n = |a| attribute(e, a).parse().expect("integer attribute");
            (n("cx"), n("cy"), n("r"))
        })
        .collect()
}

fn elements<'a>(svg: &'a str, open: &'a str) -> impl Iterator<Item = &'a str> {
    svg.match_indices(open).map(move |(i, _)| {
        let end = svg[i..].find('>').expect("closed tag");
        &svg[i..i + end]
    })
}

fn attribute<'a>(element: &'a str, name: &str) -> &'a str {
    let key = format!(" {name}=\"");
    let start = element
        .find(&key)
        .unwrap_or_else(|| panic!("no {name} in {element}"))
        + key.len();
    let len = element[start..].find('"').expect("closing quote");
    &element[start..start + len]
}

/// The text content of every `<text>` element, trimmed.
pub fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .map(|chunk| {
            let content = &chunk[chunk.find('>').expect("closed tag") + 1..];
            content[..content.find("</text>").expect("closed text")]
                .trim()
                .to_owned()
        })
        .collect()
}

/// Whether some `<text>` element reads exactly `text` (as escaped in the SVG).
pub fn has_text(svg: &str, text: &str) -> bool {
    texts(svg).iter().any(|t| t == text)
}

/// The labelled ticks of one axis, `(value, pixel)`, read from the SVG: each tick label is a
/// `<text>` followed by its 5 px black tick mark, vertical for the x axis and horizontal for the
/// y axis. Values are the labels parsed as numbers (the labels are short, so exact only to
/// their four significant digits).
#[derive(Debug, Clone)]
pub struct Ticks {
    /// `(label, pixel)` in the order drawn.
    pub labels: Vec<(String, f64)>,
    /// Whether the axis is logarithmic (pixels linear in log10 of the value).
    pub log: bool,
}

/// Which axis [`ticks`] reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dir {
    X,
    Y,
}

/// The ticks of the x or y axis of a curve plot.
pub fn ticks(svg: &str, dir: Dir, log: bool) -> Ticks {
    let mut labels = Vec::new();
    for chunk in svg.split("<text").skip(1) {
        let content = &chunk[chunk.find('>').expect("closed tag") + 1..];
        let close = content.find("</text>").expect("closed text");
        let label = content[..close].trim().to_owned();
        let after = content[close + "</text>".len()..].trim_start();
        if !after.starts_with("<polyline") {
            continue;
        }
        let element = &after[..after.find('>').expect("closed polyline")];
        if !element.contains("stroke=\"#000000\"") {
            continue;
        }
        let pts: Vec<(i32, i32)> = attribute(element, "points")
            .split_whitespace()
            .map(|p| {
                let (x, y) = p.split_once(',').expect("x,y");
                (x.parse().expect("x"), y.parse().expect("y"))
            })
            .collect();
        let [(x0, y0), (x1, y1)] = pts[..] else {
            continue;
        };
        match dir {
            Dir::X if x0 == x1 && (y1 - y0).abs() == 5 => labels.push((label, f64::from(x0))),
            Dir::Y if y0 == y1 && (x1 - x0).abs() == 5 => labels.push((label, f64::from(y0))),
            _ => {}
        }
    }
    Ticks { labels, log }
}

impl Ticks {
    /// The label texts.
    pub fn texts(&self) -> Vec<&str> {
        self.labels.iter().map(|(t, _)| t.as_str()).collect()
    }

    fn value(&self, i: usize) -> (f64, f64) {
        let (text, px) = &self.labels[i];
        let v: f64 = text
            .parse()
            .unwrap_or_else(|e| panic!("tick label {text:?}: {e}"));
        (if self.log { v.log10() } else { v }, *px)
    }

    /// The pixel of data value `v`, interpolated between the first and last tick (which must
    /// differ). Panics with fewer than two ticks: an axis without them cannot be checked.
    pub fn px(&self, v: f64) -> f64 {
        assert!(self.labels.len() >= 2, "fewer than two ticks: {:?}", self.labels);
        let (t0, p0) = self.value(0);
        let (t1, p1) = self.value(self.labels.len() - 1);
        let t = if self.log { v.log10() } else { v };
        p0 + (t - t0) / (t1 - t0) * (p1 - p0)
    }

    /// Checks that every tick sits where the first and last put its value, within `tol_px`
    /// (the pixels are rounded to integers): evenly spaced labels on a linear axis, evenly
    /// spaced decades on a log axis.
    pub fn assert_consistent(&self, tol_px: f64) {
        for i in 0..self.labels.len() {
            let (t, p) = self.value(i);
            let v = if self.log { 10f64.powf(t) } else { t };
            assert!(
                (self.px(v) - p).abs() <= tol_px,
                "tick {:?} at {p} px, but the axis puts it at {} px: {:?}",
                self.labels[i].0,
                self.px(v),
                self.labels
            );
        }
    }
}

/// The `(cx, cy)` of every `<circle>` filled with `color` (the markers of a curve plot).
pub fn filled_circles(svg: &str, color: &str) -> Vec<(i32, i32)> {
    elements(svg, "<circle")
        .filter(|e| e.contains(&format!("fill=\"{color}\"")))
        .map(|e| {
            let n = |a| attribute(e, a).parse().expect("integer attribute");
            (n("cx"), n("cy"))
        })
        .collect()
}

/// Every `<polyline>` point of stroke `color`, as pixel pairs (e.g. the dashes of a line).
pub fn polyline_points(svg: &str, color: &str) -> Vec<(i32, i32)> {
    polylines(svg, color).into_iter().flatten().collect()
}

/// `(x1, y1, x2, y2)` of every `<line>` of stroke `color` (grid lines, annotation crosses).
pub fn lines(svg: &str, color: &str) -> Vec<(i32, i32, i32, i32)> {
    elements(svg, "<line ")
        .filter(|e| e.contains(&format!("stroke=\"{color}\"")))
        .map(|e| {
            let n = |a| attribute(e, a).parse().expect("integer attribute");
            (n("x1"), n("y1"), n("x2"), n("y2"))
        })
        .collect()
}

/// The plotting area `(left, right, top, bottom)` in pixels, from the extent of the major grid
/// lines (`#D2D2D2`): horizontal lines span its width, vertical lines its height.
pub fn plot_area(svg: &str) -> (f64, f64, f64, f64) {
    let grid = lines(svg, "#D2D2D2");
    let horizontal: Vec<_> = grid.iter().filter(|l| l.1 == l.3).collect();
    let vertical: Vec<_> = grid.iter().filter(|l| l.0 == l.2).collect();
    assert!(
        !horizontal.is_empty() && !vertical.is_empty(),
        "grid lines in both directions: {grid:?}"
    );
    let (h, v) = (horizontal[0], vertical[0]);
    (
        f64::from(h.0.min(h.2)),
        f64::from(h.0.max(h.2)),
        f64::from(v.1.min(v.3)),
        f64::from(v.1.max(v.3)),
    )
}
