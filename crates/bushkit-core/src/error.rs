//! Errors of the core crate.

use thiserror::Error;

/// Everything that can go wrong in bushkit-core. Every variant names the element or body.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CoreError {
    /// A parameter of an element is invalid.
    #[error("element '{element}': {reason}")]
    InvalidParameter {
        /// Element name.
        element: String,
        /// What is wrong.
        reason: String,
    },
    /// An element refers to a body that is not in the world.
    #[error("element '{element}' refers to a body that is not in the world ({which})")]
    UnknownBody {
        /// Element name.
        element: String,
        /// Which attachment.
        which: String,
    },
    /// The time step exceeds the explicit stability limit.
    #[error(
        "time step {dt:.3e} s exceeds the stable limit {limit:.3e} s set by element '{element}' on body '{body}' \
         (ω_max ≈ {omega_max:.1} rad/s); use a smaller dt or WorldOptions::time_step = TimeStepPolicy::Substep"
    )]
    TimeStepTooLarge {
        /// Requested step \[s\].
        dt: f64,
        /// Estimated stable step \[s\].
        limit: f64,
        /// Estimated largest angular frequency [rad/s].
        omega_max: f64,
        /// The element that sets the limit.
        element: String,
        /// The body that sets the limit.
        body: String,
    },
    /// The simulation produced NaN/inf, a body reached rapier's velocity cap, or rapier
    /// quarantined a body.
    #[error("simulation diverged at t = {time:.6} s: body '{body}' {what}")]
    Diverged {
        /// Body name.
        body: String,
        /// Simulation time \[s\].
        time: f64,
        /// What was seen.
        what: Divergence,
    },
    /// An element produced a non-finite force from finite states.
    #[error("element '{element}' produced a non-finite force at t = {time:.6} s")]
    NonFiniteForce {
        /// Element name.
        element: String,
        /// Simulation time \[s\].
        time: f64,
    },
    /// The linear system of an implicit step could not be solved (a body without mass or
    /// inertia on an unlocked axis, or non-finite element Jacobians).
    #[error(
        "implicit step at t = {time:.6} s: the linear system over {bodies} dynamic bodies is singular \
         (a dynamic body without mass or inertia, or non-finite element Jacobians?)"
    )]
    SingularImplicitStep {
        /// Simulation time \[s\].
        time: f64,
        /// Number of dynamic bodies in the system.
        bodies: usize,
    },
    /// Bad world options.
    #[error("invalid world option: {0}")]
    InvalidOption(String),
    /// A body name is already taken.
    #[error("a body named '{0}' is already in the world")]
    DuplicateBody(String),
    /// The joints of the world do not form trees ([`crate::tree`]).
    #[error(transparent)]
    Tree(#[from] crate::tree::TreeError),
}

/// How a body was seen to diverge ([`CoreError::Diverged`]).
#[derive(Debug, Error, Clone, Copy, PartialEq)]
pub enum Divergence {
    /// Its pose or velocity is NaN or infinite.
    #[error("has a non-finite pose or velocity")]
    NonFinite,
    /// Its speed reached rapier's velocity cap (rapier clamps velocities instead of letting them
    /// overflow, so an explicit instability shows up as a body pinned at the cap).
    #[error("reached rapier's velocity cap of {cap_m_s} m/s (explicit instability?)")]
    VelocityCap {
        /// The cap, `normalized_max_linear_velocity · length_unit` [m/s].
        cap_m_s: f64,
    },
    /// rapier found it non-finite during its step and quarantined it.
    #[error("went non-finite and was quarantined by rapier")]
    Quarantined,
}
