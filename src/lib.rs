//! # bushkit
//!
//! Flexible multibody assemblies: rigid bodies joined by six-component bushings and point
//! springs on rapier3d-f64, described as data (RON, URDF and SDFormat with Drake's tags),
//! analysed by linearization (equilibrium, M/C/K, modes, participation) and frequency sweeps
//! (transmissibility, apparent mass). This façade re-exports the generic crates; the studies
//! (the spine of Valentini & Pennestrì 2016, a seat, a robot) are the crates under `studies/`,
//! run by the root examples.

pub use bushkit_assembly as assembly;
pub use bushkit_calibrate as calibrate;
pub use bushkit_core as core;
pub use bushkit_iso2631 as iso2631;
pub use bushkit_modal as modal;
pub use bushkit_model as model;
pub use bushkit_plot as plot;
pub use bushkit_sweep as sweep;
pub use bushkit_urdf as urdf;
