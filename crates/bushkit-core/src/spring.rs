//! A point-to-point linear spring-damper with a free length (§9 of the [bushing](crate::bushing)
//! textbook, whose frames, energy conventions and step loop it shares).
//!
//! [`LinearSpring`] joins point P on body a to point Q on body b, each given in its body's frame
//! ([`point_a`](LinearSpringBuilder::point_a), [`point_b`](LinearSpringBuilder::point_b)), in
//! metres. With `d = p_Q − p_P`, `L = |d|` and `u = d/L`:
//!
//! ```text
//! tension   T = k·(L − L₀) + c·L̇,      L̇ = u·(v_Q − v_P)          [N]
//! body a:   +T·u at P               body b:   −T·u at Q
//! energy    U = ½·k·(L − L₀)²   [J]      dissipation  P_d = c·L̇²   [W]
//! ```
//!
//! with k \[N/m\], c \[N·s/m\] and L₀ \[m\]. Positive T pulls the points together. The force
//! acts along the line PQ, so both force and moment balance hold. Below L = 10⁻¹² m the direction
//! is undefined and the spring transmits nothing, so do not build zero-length springs between
//! coincident points; use a bushing with translational stiffness only for that.
//! [`LinearSpringBuilder::build`] requires k, c and L₀ to be finite and ≥ 0, and the points to be
//! finite. A stretched spring also has a transverse (geometric) stiffness `|k·(L − L₀)|/L`; the
//! stability estimate ([`World::stability`](crate::World::stability), §12 of the bushing
//! textbook) includes it.

use rapier3d_f64::dynamics::RigidBodyHandle;
use rapier3d_f64::math::Vector;

use crate::element::{
    BodyState, DifferentiableElement, ForceElement, GenericState, PairJacobians, PairWrench, StiffnessBound,
    jacobians_by_dual, wrench_f64,
};
use crate::error::CoreError;
use crate::math::{Scalar, V3};

pub(crate) const MIN_LENGTH: f64 = 1e-12;

/// A massless point-to-point spring-damper.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearSpring {
    name: String,
    body_a: Option<RigidBodyHandle>,
    body_b: Option<RigidBodyHandle>,
    point_a: Vector,
    point_b: Vector,
    stiffness: f64,
    damping: f64,
    free_length: f64,
}

impl LinearSpring {
    /// Name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Point P in body a's frame \[m\].
    pub fn point_a(&self) -> Vector {
        self.point_a
    }
    /// Point Q in body b's frame \[m\].
    pub fn point_b(&self) -> Vector {
        self.point_b
    }
    /// k [N/m].
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }
    /// c [N·s/m].
    pub fn damping(&self) -> f64 {
        self.damping
    }
    /// L₀ \[m\].
    pub fn free_length(&self) -> f64 {
        self.free_length
    }
    /// Body a (`None` = world).
    pub fn body_a(&self) -> Option<RigidBodyHandle> {
        self.body_a
    }
    /// Body b (`None` = world).
    pub fn body_b(&self) -> Option<RigidBodyHandle> {
        self.body_b
    }
    /// Re-point the spring at other bodies.
    pub fn set_bodies(&mut self, a: Option<RigidBodyHandle>, b: Option<RigidBodyHandle>) {
        self.body_a = a;
        self.body_b = b;
    }

    /// Current length and its rate.
    pub fn length_and_rate(&self, a: &BodyState, b: &BodyState) -> (f64, f64) {
        let p = a.world_from_body * self.point_a;
        let q = b.world_from_body * self.point_b;
        let d = q - p;
        let l = d.length();
        let rate = if l > MIN_LENGTH {
            d.dot(b.point_velocity(q) - a.point_velocity(p)) / l
        } else {
            0.0
        };
        (l, rate)
    }
}

impl DifferentiableElement for LinearSpring {
    fn generic_wrench<T: Scalar>(&self, a: &GenericState<T>, b: &GenericState<T>) -> [V3<T>; 4] {
        let p = a.point(self.point_a);
        let q = b.point(self.point_b);
        let d = q - p;
        let l2 = d.norm2();
        if l2.re() < MIN_LENGTH * MIN_LENGTH {
            return [V3::zero(); 4];
        }
        let l = l2.sqrt();
        let u = d.scale(T::c(1.0) / l);
        let vp = a.linvel + a.angvel.cross(&(p - a.com));
        let vq = b.linvel + b.angvel.cross(&(q - b.com));
        let rate = u.dot(&(vq - vp));
        let tension = (l + (-self.free_length)) * self.stiffness + rate * self.damping;
        let f_a = u.scale(tension);
        [f_a, (p - a.com).cross(&f_a), -f_a, (q - b.com).cross(&(-f_a))]
    }
}

impl ForceElement for LinearSpring {
    fn name(&self) -> &str {
        &self.name
    }
    fn bodies(&self) -> [Option<RigidBodyHandle>; 2] {
        [self.body_a, self.body_b]
    }
    fn wrench(&self, a: &BodyState, b: &BodyState) -> PairWrench {
        wrench_f64(self, a, b)
    }
    fn potential_energy(&self, a: &BodyState, b: &BodyState) -> f64 {
        let (l, _) = self.length_and_rate(a, b);
        0.5 * self.stiffness * (l - self.free_length).powi(2)
    }
    fn dissipated_power(&self, a: &BodyState, b: &BodyState) -> f64 {
        let (_, rate) = self.length_and_rate(a, b);
        self.damping * rate * rate
    }
    fn jacobians(&self, a: &BodyState, b: &BodyState) -> PairJacobians {
        jacobians_by_dual(self, a, b)
    }
    fn stiffness_bound(&self, a: &BodyState, b: &BodyState) -> (StiffnessBound, [f64; 2]) {
        let p = a.world_from_body * self.point_a;
        let q = b.world_from_body * self.point_b;
        // A stretched spring also has a transverse (geometric) stiffness T/L.
        let (l, _) = self.length_and_rate(a, b);
        let geometric = if l > MIN_LENGTH {
            (self.stiffness * (l - self.free_length)).abs() / l
        } else {
            0.0
        };
        (
            StiffnessBound {
                translational: self.stiffness + geometric,
                rotational: 0.0,
                translational_damping: self.damping,
                rotational_damping: 0.0,
            },
            [(p - a.world_com()).length(), (q - b.world_com()).length()],
        )
    }
    fn kind(&self) -> &'static str {
        "spring"
    }
    fn attachment_points(&self, a: &BodyState, b: &BodyState) -> [Vector; 2] {
        [a.world_from_body * self.point_a, b.world_from_body * self.point_b]
    }
}

/// Builds a [`LinearSpring`].
#[derive(Clone, Debug)]
#[must_use]
pub struct LinearSpringBuilder {
    s: LinearSpring,
}

impl LinearSpringBuilder {
    /// A spring from a point on `body_a` to a point on `body_b` (`None` = world).
    pub fn new(body_a: Option<RigidBodyHandle>, body_b: Option<RigidBodyHandle>) -> Self {
        Self {
            s: LinearSpring {
                name: "spring".into(),
                body_a,
                body_b,
                point_a: Vector::ZERO,
                point_b: Vector::ZERO,
                stiffness: 0.0,
                damping: 0.0,
                free_length: 0.0,
            },
        }
    }
    /// Name.
    pub fn name(mut self, name: impl Into<String>) -> Self {
        self.s.name = name.into();
        self
    }
    /// P in body a's frame \[m\].
    pub fn point_a(mut self, p: Vector) -> Self {
        self.s.point_a = p;
        self
    }
    /// Q in body b's frame \[m\].
    pub fn point_b(mut self, p: Vector) -> Self {
        self.s.point_b = p;
        self
    }
    /// k [N/m] (≥ 0).
    pub fn stiffness(mut self, k: f64) -> Self {
        self.s.stiffness = k;
        self
    }
    /// c [N·s/m] (≥ 0).
    pub fn damping(mut self, c: f64) -> Self {
        self.s.damping = c;
        self
    }
    /// L₀ \[m\] (≥ 0).
    pub fn free_length(mut self, l: f64) -> Self {
        self.s.free_length = l;
        self
    }
    /// Check and build.
    pub fn build(self) -> Result<LinearSpring, CoreError> {
        let s = self.s;
        let check = |what: &str, v: f64| {
            if !v.is_finite() || v < 0.0 {
                Err(CoreError::InvalidParameter {
                    element: s.name.clone(),
                    reason: format!("{what} must be finite and ≥ 0, got {v}"),
                })
            } else {
                Ok(())
            }
        };
        check("stiffness", s.stiffness)?;
        check("damping", s.damping)?;
        check("free length", s.free_length)?;
        if !s.point_a.is_finite() || !s.point_b.is_finite() {
            return Err(CoreError::InvalidParameter {
                element: s.name.clone(),
                reason: "attachment point is not finite".into(),
            });
        }
        Ok(s)
    }
}
