//! Errors of the modal crate.

use thiserror::Error;

/// What can go wrong in equilibrium, linearization and modal analysis.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModalError {
    /// The mass matrix is not positive definite.
    #[error("mass matrix is singular or not positive definite at body '{body}' ({detail})")]
    SingularMass {
        /// Body name.
        body: String,
        /// Detail.
        detail: String,
    },
    /// Newton did not converge.
    #[error(
        "no static equilibrium found after {iterations} iterations: residual {residual:.3e} (tolerance {tolerance:.3e}); \
         largest residual on body '{body}'"
    )]
    NoEquilibrium {
        /// Iterations done.
        iterations: usize,
        /// Final residual norm (∞-norm of forces \[N\] and torques [N·m]).
        residual: f64,
        /// Tolerance.
        tolerance: f64,
        /// Body with the largest residual.
        body: String,
    },
    /// The tangent stiffness is singular: a free body or direction is held by nothing.
    #[error("tangent stiffness is singular: nothing holds {what}")]
    Unconstrained {
        /// Which body/direction.
        what: String,
    },
    /// The equilibrium is unstable.
    #[error(
        "the equilibrium is unstable: a mode has negative stiffness (ω² = {omega2:.4e} rad²/s²), dominated by bodies {bodies:?}"
    )]
    Unstable {
        /// The negative eigenvalue.
        omega2: f64,
        /// Bodies with the largest share of that mode.
        bodies: Vec<String>,
    },
    /// Linearization asked at a point that is not an equilibrium.
    #[error(
        "not an equilibrium: residual force {residual:.3e} on body '{body}' exceeds {tolerance:.3e}; \
         compute one with bushkit_modal::equilibrium first"
    )]
    NotEquilibrium {
        /// Residual norm.
        residual: f64,
        /// Tolerance.
        tolerance: f64,
        /// Worst body.
        body: String,
    },
    /// An element refers to a body missing from the world.
    #[error(transparent)]
    Core(#[from] bushkit_core::CoreError),
    /// Eigen solver failure.
    #[error("eigen solver failed: {0}")]
    Eigen(String),
    /// No free degrees of freedom.
    #[error("the world has no free degrees of freedom")]
    NoDofs,
}
