//! The [`ForceElement`] trait, body states, wrenches and Jacobians.
//!
//! # Tangent coordinates
//!
//! Every body has six tangent coordinates `q = (Δx, Δφ)`: the translation of its centre of mass
//! and a small rotation about its centre of mass, both in world axes (`R ← exp([Δφ]×)·R`). Their
//! rates are the centre-of-mass velocity and the angular velocity in world axes, `q̇ = (v, ω)`,
//! which is exactly what rapier integrates. A wrench is `(force, torque about the centre of mass)`
//! in world axes, so `wrenchᵀ·q̇` is the power it delivers to the body.
//!
//! Element Jacobians are 12×12, ordered `(body a: Δx, Δφ; body b: Δx, Δφ)` for both columns and
//! rows (`(F_a, τ_a, F_b, τ_b)`).

use nalgebra::SMatrix;
use rapier3d_f64::dynamics::{RigidBody, RigidBodyHandle};
use rapier3d_f64::math::{Pose, Vector};

use crate::math::{Dual, M3, Scalar, V3};

/// 12×12 matrix over the two bodies' tangent coordinates.
pub type Matrix12 = SMatrix<f64, 12, 12>;

/// The kinematic state of one rigid body, as force elements see it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyState {
    /// Pose of the body frame in the world (`X_WB`).
    pub world_from_body: Pose,
    /// Centre of mass in the body frame.
    pub local_com: Vector,
    /// Velocity of the centre of mass, world axes [m/s].
    pub linvel: Vector,
    /// Angular velocity, world axes [rad/s].
    pub angvel: Vector,
}

impl BodyState {
    /// The world frame itself: at rest, at the identity.
    pub const WORLD: BodyState = BodyState {
        world_from_body: Pose::IDENTITY,
        local_com: Vector::ZERO,
        linvel: Vector::ZERO,
        angvel: Vector::ZERO,
    };

    /// A body at rest at `world_from_body` with its centre of mass at `local_com`.
    pub fn at_rest(world_from_body: Pose, local_com: Vector) -> Self {
        Self {
            world_from_body,
            local_com,
            linvel: Vector::ZERO,
            angvel: Vector::ZERO,
        }
    }

    /// The state of a rapier body.
    pub fn of(rb: &RigidBody) -> Self {
        Self {
            world_from_body: *rb.position(),
            local_com: rb.local_center_of_mass(),
            linvel: rb.linvel(),
            angvel: rb.angvel(),
        }
    }

    /// Centre of mass in the world.
    #[inline]
    pub fn world_com(&self) -> Vector {
        // The common case (body frame at the centre of mass) skips the rotation; the result is
        // the same.
        if self.local_com == Vector::ZERO {
            self.world_from_body.translation
        } else {
            self.world_from_body * self.local_com
        }
    }

    /// Velocity of a world point moving with the body.
    pub fn point_velocity(&self, world_point: Vector) -> Vector {
        self.linvel + self.angvel.cross(world_point - self.world_com())
    }

    /// True if every number is finite.
    pub fn is_finite(&self) -> bool {
        self.world_from_body.is_finite()
            && self.local_com.is_finite()
            && self.linvel.is_finite()
            && self.angvel.is_finite()
    }
}

/// A body state over a generic scalar: what elements compute with.
#[derive(Clone, Copy, Debug)]
pub struct GenericState<T> {
    /// Centre of mass in the world.
    pub com: V3<T>,
    /// Rotation world_from_body.
    pub rot: M3<T>,
    /// Centre of mass in the body frame (a constant).
    pub local_com: Vector,
    /// Centre-of-mass velocity, world.
    pub linvel: V3<T>,
    /// Angular velocity, world.
    pub angvel: V3<T>,
}

impl GenericState<f64> {
    /// The world frame: at rest at the identity.
    pub const WORLD: GenericState<f64> = GenericState {
        com: V3([0.0; 3]),
        rot: M3([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
        local_com: Vector::ZERO,
        linvel: V3([0.0; 3]),
        angvel: V3([0.0; 3]),
    };
}

impl<T: Scalar> GenericState<T> {
    /// Plain conversion (no derivative seeds).
    #[inline]
    pub fn from_state(s: &BodyState) -> Self {
        Self {
            com: V3::from_vec(s.world_com()),
            rot: M3::from_quat(s.world_from_body.rotation),
            local_com: s.local_com,
            linvel: V3::from_vec(s.linvel),
            angvel: V3::from_vec(s.angvel),
        }
    }

    /// World position of a point given in the body frame.
    pub fn point(&self, body_point: Vector) -> V3<T> {
        self.com + self.rot.mul_v(&V3::from_vec(body_point - self.local_com))
    }
}

impl<const N: usize> GenericState<Dual<N>> {
    /// A state whose 12 tangent coordinates and rates are seeded as dual directions
    /// `offset..offset+6` (position, rotation) and `offset+12..offset+18` (velocity, angular
    /// velocity). Requires `N ≥ offset + 18`.
    pub fn seeded(s: &BodyState, offset: usize) -> Self {
        let mut g = Self::from_state(s);
        for i in 0..3 {
            g.com.0[i].d[offset + i] = 1.0;
            g.linvel.0[i].d[offset + 12 + i] = 1.0;
            g.angvel.0[i].d[offset + 15 + i] = 1.0;
        }
        // R ← (I + [ε]×)·R: derivative of R along ε_k is [e_k]×·R.
        let r0 = M3::<f64>::from_quat(s.world_from_body.rotation);
        for k in 0..3 {
            let mut e = V3::<f64>::zero();
            e.0[k] = 1.0;
            let dr = M3::skew(&e).mul_m(&r0);
            for i in 0..3 {
                for j in 0..3 {
                    g.rot.0[i][j].d[offset + 3 + k] = dr.0[i][j];
                }
            }
        }
        g
    }
}

/// Force and torque on a body, world axes; the torque is about the body's centre of mass.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench {
    /// Force \[N\].
    pub force: Vector,
    /// Torque about the centre of mass [N·m].
    pub torque: Vector,
}

impl Wrench {
    /// True if both parts are finite.
    pub fn is_finite(&self) -> bool {
        self.force.is_finite() && self.torque.is_finite()
    }
}

/// The wrenches an element applies on its two bodies.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairWrench {
    /// On body a.
    pub on_a: Wrench,
    /// On body b (the second body: frame C of a bushing, point Q of a spring).
    pub on_b: Wrench,
}

impl PairWrench {
    /// As a 12-vector `(F_a, τ_a, F_b, τ_b)`.
    pub fn to_array(&self) -> [f64; 12] {
        let mut r = [0.0; 12];
        for (i, v) in [
            self.on_a.force,
            self.on_a.torque,
            self.on_b.force,
            self.on_b.torque,
        ]
        .iter()
        .enumerate()
        {
            r[3 * i] = v.x;
            r[3 * i + 1] = v.y;
            r[3 * i + 2] = v.z;
        }
        r
    }
}

/// Jacobians of an element's wrench with respect to both bodies' tangent coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairJacobians {
    /// ∂W/∂q (12×12). The negative of the element's tangent stiffness.
    pub d_position: Matrix12,
    /// ∂W/∂q̇ (12×12). The negative of the element's damping matrix.
    pub d_velocity: Matrix12,
}

/// An upper bound on the stiffness an element presents, for the stable time-step estimate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StiffnessBound {
    /// Largest translational stiffness [N/m].
    pub translational: f64,
    /// Largest rotational stiffness [N·m/rad].
    pub rotational: f64,
    /// Largest damping [N·s/m] (translational) — damping also limits explicit steps.
    pub translational_damping: f64,
    /// Largest rotational damping [N·m·s/rad].
    pub rotational_damping: f64,
}

/// A massless force element acting between two bodies (`None` = the world frame).
///
/// Implementors give their wrench, energy and Jacobians from one source of physics: implement
/// [`DifferentiableElement`] and forward to [`jacobians_by_dual`] to get exact Jacobians from the
/// same code that computes the wrench.
pub trait ForceElement: Send + Sync {
    /// The element's name (for errors and reports).
    fn name(&self) -> &str;
    /// The two bodies; `None` is the world frame.
    fn bodies(&self) -> [Option<RigidBodyHandle>; 2];
    /// Wrenches on both bodies at the given states.
    fn wrench(&self, a: &BodyState, b: &BodyState) -> PairWrench;
    /// Stored elastic potential energy \[J\].
    fn potential_energy(&self, a: &BodyState, b: &BodyState) -> f64;
    /// Power dissipated by damping \[W\] (≥ 0).
    fn dissipated_power(&self, a: &BodyState, b: &BodyState) -> f64;
    /// Exact Jacobians of [`ForceElement::wrench`].
    fn jacobians(&self, a: &BodyState, b: &BodyState) -> PairJacobians;
    /// Stiffness bound for the stable time-step estimate, and the lever arms from each body's
    /// centre of mass to the element's attachment point \[m\].
    fn stiffness_bound(&self, a: &BodyState, b: &BodyState) -> (StiffnessBound, [f64; 2]);
    /// World positions where the element attaches to each body (a bushing's frame origins, a
    /// spring's end points) — for plots, reports and reference points.
    fn attachment_points(&self, a: &BodyState, b: &BodyState) -> [Vector; 2];
    /// A short label of the element type (`"bushing"`, `"spring"`, …) for reports and plots.
    fn kind(&self) -> &'static str {
        "element"
    }
}

/// An element whose wrench is written once, generically over the scalar type.
pub trait DifferentiableElement {
    /// `(F_a, τ_a, F_b, τ_b)` in world axes, torques about each body's centre of mass.
    fn generic_wrench<T: Scalar>(&self, a: &GenericState<T>, b: &GenericState<T>) -> [V3<T>; 4];
}

/// Exact Jacobians of a [`DifferentiableElement`] by forward-mode dual numbers (24 directions).
pub fn jacobians_by_dual<E: DifferentiableElement>(e: &E, a: &BodyState, b: &BodyState) -> PairJacobians {
    // Directions: 0..6 q_a, 6..12 q_b, 12..18 q̇_a, 18..24 q̇_b.
    let ga = GenericState::<Dual<24>>::seeded(a, 0);
    let gb = GenericState::<Dual<24>>::seeded(b, 6);
    let w = e.generic_wrench(&ga, &gb);
    let mut jq = Matrix12::zeros();
    let mut jv = Matrix12::zeros();
    for (blk, v) in w.iter().enumerate() {
        for i in 0..3 {
            let row = 3 * blk + i;
            for col in 0..12 {
                jq[(row, col)] = v.0[i].d[col];
                jv[(row, col)] = v.0[i].d[12 + col];
            }
        }
    }
    PairJacobians {
        d_position: jq,
        d_velocity: jv,
    }
}

/// Evaluate a [`DifferentiableElement`]'s wrench in `f64`.
pub fn wrench_f64<E: DifferentiableElement>(e: &E, a: &BodyState, b: &BodyState) -> PairWrench {
    let w = e.generic_wrench(
        &GenericState::<f64>::from_state(a),
        &GenericState::<f64>::from_state(b),
    );
    PairWrench {
        on_a: Wrench {
            force: w[0].re(),
            torque: w[1].re(),
        },
        on_b: Wrench {
            force: w[2].re(),
            torque: w[3].re(),
        },
    }
}

impl<E: ForceElement + ?Sized> ForceElement for Box<E> {
    fn name(&self) -> &str {
        (**self).name()
    }
    fn bodies(&self) -> [Option<RigidBodyHandle>; 2] {
        (**self).bodies()
    }
    fn wrench(&self, a: &BodyState, b: &BodyState) -> PairWrench {
        (**self).wrench(a, b)
    }
    fn potential_energy(&self, a: &BodyState, b: &BodyState) -> f64 {
        (**self).potential_energy(a, b)
    }
    fn dissipated_power(&self, a: &BodyState, b: &BodyState) -> f64 {
        (**self).dissipated_power(a, b)
    }
    fn jacobians(&self, a: &BodyState, b: &BodyState) -> PairJacobians {
        (**self).jacobians(a, b)
    }
    fn stiffness_bound(&self, a: &BodyState, b: &BodyState) -> (StiffnessBound, [f64; 2]) {
        (**self).stiffness_bound(a, b)
    }
    fn attachment_points(&self, a: &BodyState, b: &BodyState) -> [Vector; 2] {
        (**self).attachment_points(a, b)
    }
    fn kind(&self) -> &'static str {
        (**self).kind()
    }
}
