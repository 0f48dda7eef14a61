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
    /// The world's joints do not form a tree the linearization can use (a loop closed by joints,
    /// a component anchored twice, an unsupported joint): the message names the joints.
    #[error(transparent)]
    Tree(#[from] bushkit_core::tree::TreeError),
    /// Eigen solver failure.
    #[error("eigen solver failed: {0}")]
    Eigen(String),
    /// A declared axis of [`Axes`](crate::classify::Axes) is zero or not finite.
    #[error("the {axis} axis {value:?} is zero or not finite")]
    ZeroAxis {
        /// Which axis (`"up"` or `"forward"`).
        axis: &'static str,
        /// The value given (world axes).
        value: [f64; 3],
    },
    /// The declared up and forward axes are (anti)parallel.
    #[error("the up axis {up:?} and the forward axis {forward:?} are parallel")]
    ParallelAxes {
        /// Up as given.
        up: [f64; 3],
        /// Forward as given.
        forward: [f64; 3],
    },
    /// Mode shapes that do not belong to the linear model.
    #[error("mode shapes have {rows} rows but the linear model has {dofs} coordinates")]
    ShapeMismatch {
        /// Rows of the shapes.
        rows: usize,
        /// Coordinates of the model.
        dofs: usize,
    },
    /// A mode index past the last mode.
    #[error("mode {index} (0-based) asked of {count} modes")]
    ModeOutOfRange {
        /// Index asked.
        index: usize,
        /// Number of modes.
        count: usize,
    },
    /// A region tag names a body or element that the linear model lacks.
    #[error("a region tag names {what} '{name}', which the linear model lacks")]
    UnknownTagTarget {
        /// `"body"` or `"element"`.
        what: &'static str,
        /// The name.
        name: String,
    },
    /// No free degrees of freedom.
    #[error("the world has no free degrees of freedom")]
    NoDofs,
}
