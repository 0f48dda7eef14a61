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

fn repo_root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

#[test]
fn docs_console_blocks() {
    // trycmd runs each command in the process's working directory; this test binary's other
    // test reads files by absolute path, so changing it affects nothing else.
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
