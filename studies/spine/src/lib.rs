//! The spine study of Valentini & Pennestrì 2016: the seated human spine of *An improved
//! three-dimensional multibody model of the human spine for vibrational investigations*,
//! Multibody Syst. Dyn. 36:363–375, rebuilt from the literature (`docs/spine-model.md`).
//!
//! [`generator`] writes `assets/spine/literature.assembly.ron` and its derived tables from
//! `assets/spine/levels.csv` (`cargo run --release -p bushkit-spine --bin generate-spine`).

pub mod generator;
