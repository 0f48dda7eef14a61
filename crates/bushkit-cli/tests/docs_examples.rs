//! The `console` blocks of the documentation are run as tests, so the pages cannot drift from
//! the command: every `$ bushkit …` line is executed (trycmd) and its output, standard output
//! and standard error together, is compared with the lines below it (`...` matches any lines,
//! `[..]` any text within a line: what depends on the machine, such as wall times). `? 1`
//! under a command is its expected exit status. Paths in the blocks are relative to the
//! repository root.

use std::path::Path;

/// The pages whose `console` blocks are run. A page listed here must give every other fenced
/// block a language (`text`, `ron`, `rust`, `sh`, …): trycmd reads a bare fence as a command
/// block. `docs/bushing.md` and the ADRs show no command.
const PAGES: &[&str] = &[
    "docs/cli.md",
    "docs/quickstart.md",
    "docs/calibration-spec.md",
    "docs/report-formats.md",
    "docs/seat.md",
    "docs/spine-model.md",
];

// The Rust walk-through of docs/analysis-api.md: compiled and run here, shown there verbatim.
include!("../../../docs/examples/analysis_api.rs");

fn repo_root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

#[test]
fn docs_console_blocks() {
    // trycmd runs each command in the process's working directory. Every test of this binary
    // that needs it sets it to the same directory, so their order does not matter.
    std::env::set_current_dir(repo_root()).expect("the repository root exists");
    let cases = trycmd::TestCases::new();
    // Cargo builds the binary for integration tests and names it here (what trycmd's
    // deprecated `cargo::cargo_bin` guessed from the target directory).
    cases.register_bin("bushkit", Path::new(env!("CARGO_BIN_EXE_bushkit")));
    for page in PAGES {
        assert!(Path::new(page).is_file(), "{page} is missing");
        cases.case(page);
    }
}

/// The quick start shows its model file inline; the commands run the file. Both must be the
/// same text, or the page teaches a model the commands do not use.
#[test]
fn quickstart_shows_its_model_file() {
    let root = repo_root();
    let page = std::fs::read_to_string(root.join("docs/quickstart.md")).expect("page exists");
    let file =
        std::fs::read_to_string(root.join("docs/examples/quickstart.assembly.ron")).expect("model exists");
    let marker = "<!-- quickstart.assembly.ron: the test compares the next block with the file -->\n```ron\n";
    let start = page.find(marker).expect("the page marks its model block") + marker.len();
    let len = page[start..].find("```\n").expect("the block is closed");
    assert_eq!(
        &page[start..start + len],
        file,
        "docs/quickstart.md shows another model than docs/examples/quickstart.assembly.ron"
    );
}

/// The analysis API walk-through runs and agrees with the command line: with `k_scale = 0.8`
/// `bushkit modes docs/examples/quickstart.assembly.ron --set k_scale=0.8` prints the vertical
/// mode at 8.9737 Hz, and at 9 Hz, just above it, the transmissibility is near its peak (the
/// damping ratio is 0.044, so the peak is about 1/(2ζ) ≈ 11).
#[test]
fn analysis_api_walkthrough_runs() {
    std::env::set_current_dir(repo_root()).expect("the repository root exists");
    let (vertical_hz, tr_9hz) = quickstart_analysis().unwrap_or_else(|e| panic!("{e:#}"));
    assert!(
        (vertical_hz - 8.9737).abs() < 5e-4,
        "vertical mode {vertical_hz} Hz"
    );
    assert!(tr_9hz > 8.0 && tr_9hz < 13.0, "TR at 9 Hz {tr_9hz}");
}

/// docs/analysis-api.md shows the walk-through that [`analysis_api_walkthrough_runs`] runs.
#[test]
fn analysis_api_page_shows_the_tested_code() {
    let root = repo_root();
    let page = std::fs::read_to_string(root.join("docs/analysis-api.md")).expect("page exists");
    let file = std::fs::read_to_string(root.join("docs/examples/analysis_api.rs")).expect("code exists");
    let marker = "<!-- analysis_api.rs: the test compares the next block with the file -->\n```rust\n";
    let start = page.find(marker).expect("the page marks its code block") + marker.len();
    let len = page[start..].find("```\n").expect("the block is closed");
    assert_eq!(
        &page[start..start + len],
        file,
        "docs/analysis-api.md shows other code than docs/examples/analysis_api.rs"
    );
}
