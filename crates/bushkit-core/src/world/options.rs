//! [`WorldOptions`] and the choices they hold: integrator, time-step policy and damping velocity.

use rapier3d_f64::math::Vector;

#[cfg(doc)]
use super::World;
#[cfg(doc)]
use crate::error::CoreError;

/// What [`World::step`] does when `dt` exceeds the stable explicit time step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TimeStepPolicy {
    /// Return [`CoreError::TimeStepTooLarge`].
    #[default]
    Error,
    /// Split the step into equal substeps, each within the limit (each substep is a full
    /// rapier step with `num_solver_iterations = 1`).
    Substep,
    /// Do not check (for users who know better, e.g. heavily damped toy models).
    Unchecked,
}

/// Options of a [`World`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldOptions {
    /// Time step \[s\].
    pub dt: f64,
    /// Gravity [m/s²], world axes.
    pub gravity: Vector,
    /// Behaviour when `dt` exceeds the stability estimate.
    pub time_step: TimeStepPolicy,
    /// Fraction of the estimated critical step that is accepted (0 < s ≤ 1).
    pub stability_safety: f64,
    /// Which velocity the elements' dampers see (explicit integrator only).
    pub damping_velocity: DampingVelocity,
    /// How the element forces are integrated.
    pub integrator: Integrator,
    /// When the implicit step re-evaluates the element Jacobians and refactors its matrix
    /// (implicit integrator, worlds without joints; ignored otherwise).
    pub jacobian_refresh: JacobianRefresh,
}

/// When the implicit step ([`Integrator::Implicit`]) re-evaluates the element Jacobians and
/// refactors its matrix.
///
/// Between refreshes the step keeps the factored matrix `M̃ − (h/2)·Ẽ − (h²/4)·D̃` of the refresh
/// state (a Rosenbrock-W, or frozen-Jacobian, trapezoid) and evaluates only the element wrenches
/// `F(x_n, v_n)` exactly in `f64`, scaled per body by `M̃·M⁻¹` so that the step stays consistent
/// when the world inertia has rotated. The stale Jacobian adds a local velocity error of about
/// `(h²/2)·M⁻¹(δD·v̄ + δE·ā)` per step (ADR 0006), where `δD`, `δE` are the changes of the
/// Jacobians since the refresh; the trapezoid's own local error is `O(h³)`.
///
/// Worlds with joints always refresh every step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JacobianRefresh {
    /// Evaluate the exact Jacobians and factor every step (the plain linearly implicit
    /// trapezoid).
    EveryStep,
    /// Keep the Jacobians and the factorization until a refresh is due: a body has rotated by
    /// more than `max_rotation` \[rad\] since the refresh, `max_steps` steps have passed, the step
    /// length changed, or the model changed.
    Frozen {
        /// Largest rotation of any dynamic body since the refresh \[rad\].
        max_rotation: f64,
        /// Largest number of steps between refreshes (≥ 1; 1 is [`JacobianRefresh::EveryStep`]).
        max_steps: usize,
    },
}

impl Default for JacobianRefresh {
    /// `Frozen { max_rotation: 0.01, max_steps: 100 }`.
    fn default() -> Self {
        JacobianRefresh::Frozen {
            max_rotation: 0.01,
            max_steps: 100,
        }
    }
}

/// How [`World::step`] integrates the element forces.
///
/// See the [`world`](super) module documentation (implicit integration) and ADR 0005.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Integrator {
    /// rapier's symplectic Euler with the element forces of the current state (the default):
    /// conditionally stable, checked by the [`TimeStepPolicy`].
    #[default]
    Explicit,
    /// Linearly implicit trapezoidal rule on the element forces, with the elements' Jacobians
    /// (exact at each refresh, see [`JacobianRefresh`]): A-stable, no numerical damping, relative period error ≈ (ω·dt)²/12 (see
    /// [`World::implicit_accuracy`]). The explicit stability check is skipped and the dampers
    /// see the state's own velocity ([`WorldOptions::damping_velocity`] is ignored).
    Implicit,
}

/// The velocity used for damping forces.
///
/// rapier's symplectic Euler keeps velocities half a step behind positions (`v_n` is the mean
/// velocity over the previous step). Damping forces evaluated with it lag by `dt/2`, which shifts
/// the effective mass by `c·dt/2` and gives O(ζωdt) errors near resonance. `HalfStep`
/// extrapolates `v + ½(v_n − v_{n−1})` (second order); `Raw` uses rapier's velocity as it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DampingVelocity {
    /// Second-order estimate of the velocity at the current time (default).
    #[default]
    HalfStep,
    /// rapier's velocity.
    Raw,
}

impl Default for WorldOptions {
    fn default() -> Self {
        Self {
            dt: 1e-4,
            gravity: Vector::ZERO,
            time_step: TimeStepPolicy::Error,
            stability_safety: 1.0,
            damping_velocity: DampingVelocity::HalfStep,
            integrator: Integrator::Explicit,
            jacobian_refresh: JacobianRefresh::default(),
        }
    }
}
