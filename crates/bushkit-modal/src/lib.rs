//! # bushkit-modal
//!
//! Static equilibrium, linearization and modal analysis of a bushkit [`World`](bushkit_core::World):
//!
//! ```text
//! let eq    = equilibrium(&world, &EquilibriumOptions::default())?;  // Newton + line search
//! let lin   = linearize(&world, &eq)?;                               // M, C, K (+ base coupling)
//! let modes = modes(&lin)?;                                          // sorted, mass-normalised
//! ```
//!
//! Coordinates are 6 per dynamic body (centre-of-mass translation and small rotation in world
//! axes, minus locked axes); K includes the geometric stiffness of elements loaded by gravity or
//! preload, and comes from the elements' exact Jacobians. Modes carry participation factors,
//! effective masses, the relevance rule of Valentini & Pennestrì (2016) and a classification.
//!
//! [`describe`] names each mode in generic words (vertical, pitch, fore-aft bending, torsion, …)
//! relative to the `up`/`forward` [`Axes`] the model declares, with its region from the model's
//! tags (see [`classify`]). It supersedes [`ModeKind`], [`Mode::region`] and [`body_region`],
//! which assume y up and vertebra names and stay only until their callers have moved.

pub mod classify;
pub mod error;
pub mod linear;
pub mod modes;

pub use classify::{
    Axes, ClassifyOptions, DirectionShares, ModeDescription, Motion, describe, describe_mode,
};
pub use error::ModalError;
pub use linear::{
    Axis, BodyInfo, ElementStiffness, Equilibrium, EquilibriumOptions, LinearModel, LinearizeOptions,
    equilibrium, linearize, linearize_with, residual,
};
pub use modes::{
    DampedMode, Mode, ModeKind, ModeOptions, Modes, body_region, critical_time_step, damped_modes, modes,
    modes_with, rigid_directions,
};
