//! The six-component linear bushing (see `docs/bushing.md` for the full derivation).
//!
//! Frame A is fixed on body a, frame C on body c. The deflection is
//! `δ = (p_AoCo_A, θ_AC)`: the position of C's origin relative to A's origin in A's axes, and the
//! rotation vector of `R_AC` (`R_AC = exp([θ]×)`, |θ| ≤ π). The generalized bushing force is
//! `f = −K·(δ − δ₀) − C·δ̇ + f_p` (K, C symmetric PSD, in A's axes; `δ₀` neutral offset, `f_p`
//! preload), and it acts on the bodies through the transpose of the map `q̇ ↦ δ̇`, so that
//! `fᵀ·δ̇` is exactly the power: the elastic part derives from `U = ½(δ−δ₀)ᵀK(δ−δ₀) − f_pᵀδ`.
//! The force part acts at C's origin on both bodies (equal and opposite), the moment part as a
//! pure couple, so Newton's third law holds for forces and moments.

use nalgebra::Matrix6;
use rapier3d_f64::dynamics::RigidBodyHandle;
use rapier3d_f64::math::Pose;

use crate::element::{
    BodyState, DifferentiableElement, ForceElement, GenericState, PairJacobians, PairWrench, StiffnessBound,
    jacobians_by_dual, wrench_f64,
};
use crate::error::CoreError;
use crate::math::{LeftJacobianInv, M3, Scalar, V3, rotation_log_half};

/// A massless six-component linear bushing between frame A on body a and frame C on body c.
#[derive(Clone, Debug, PartialEq)]
pub struct Bushing {
    name: String,
    body_a: Option<RigidBodyHandle>,
    body_c: Option<RigidBodyHandle>,
    body_a_from_frame_a: Pose,
    body_c_from_frame_c: Pose,
    stiffness: Matrix6<f64>,
    damping: Matrix6<f64>,
    preload: [f64; 6],
    rest_offset: [f64; 6],
    /// Rotation matrices of the two frames in their bodies, `None` for the identity (cached
    /// from the poses at `build()`).
    frame_rotations: [Option<M3<f64>>; 2],
    /// The diagonals of K and C when both matrices are diagonal (cached at `build()`).
    diagonal: Option<([f64; 6], [f64; 6])>,
}

/// The deflection of a bushing and its rate, in frame A: `(x, y, z, θx, θy, θz)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Deflection {
    /// `δ` [m, rad].
    pub value: [f64; 6],
    /// `δ̇` [m/s, rad/s].
    pub rate: [f64; 6],
}

struct Kinematics<T> {
    delta: [T; 6],
    rate: [T; 6],
    world_from_a: M3<T>,
    jinv: LeftJacobianInv<T>,
    /// C's origin from body c's centre of mass, world axes.
    arm_c: V3<T>,
    /// C's origin from body a's centre of mass, world axes.
    arm_a_to_c: V3<T>,
}

impl Bushing {
    /// The element's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Body carrying frame A (`None` = world).
    pub fn body_a(&self) -> Option<RigidBodyHandle> {
        self.body_a
    }
    /// Body carrying frame C (`None` = world).
    pub fn body_c(&self) -> Option<RigidBodyHandle> {
        self.body_c
    }
    /// `X_aA`: frame A in body a's frame.
    pub fn frame_a(&self) -> Pose {
        self.body_a_from_frame_a
    }
    /// `X_cC`: frame C in body c's frame.
    pub fn frame_c(&self) -> Pose {
        self.body_c_from_frame_c
    }
    /// K in frame A, order (x, y, z, rx, ry, rz) [N/m, N·m/rad, N/rad].
    pub fn stiffness(&self) -> &Matrix6<f64> {
        &self.stiffness
    }
    /// C in frame A [N·s/m, N·m·s/rad].
    pub fn damping(&self) -> &Matrix6<f64> {
        &self.damping
    }
    /// Preload generalized force `f_p` [N, N·m].
    pub fn preload(&self) -> [f64; 6] {
        self.preload
    }
    /// Neutral deflection `δ₀` [m, rad].
    pub fn rest_offset(&self) -> [f64; 6] {
        self.rest_offset
    }
    /// The diagonals of K and C, if both matrices are diagonal.
    pub(crate) fn diagonal_terms(&self) -> Option<([f64; 6], [f64; 6])> {
        self.diagonal
    }
    /// `R_aA` and `R_cC` as matrices (`None` for the identity).
    pub(crate) fn frame_rotation_matrices(&self) -> [Option<M3<f64>>; 2] {
        self.frame_rotations
    }
    /// Re-point the bushing at other bodies (used when a world is rebuilt).
    pub fn set_bodies(&mut self, a: Option<RigidBodyHandle>, c: Option<RigidBodyHandle>) {
        self.body_a = a;
        self.body_c = c;
    }

    /// The generalized force `f = −K(δ−δ₀) − Cδ̇ + f_p` in frame A (what the bushing transmits to
    /// body c), and the deflection it comes from.
    pub fn generalized_force(&self, a: &BodyState, c: &BodyState) -> ([f64; 6], Deflection) {
        let k = kinematics(
            self,
            &GenericState::<f64>::from_state(a),
            &GenericState::<f64>::from_state(c),
        );
        (
            self.force_from(&k.delta, &k.rate),
            Deflection {
                value: k.delta,
                rate: k.rate,
            },
        )
    }

    fn force_from<T: Scalar>(&self, delta: &[T; 6], rate: &[T; 6]) -> [T; 6] {
        let e: [T; 6] = std::array::from_fn(|j| delta[j] + (-self.rest_offset[j]));
        if let Some((k, c)) = &self.diagonal {
            return std::array::from_fn(|i| T::c(self.preload[i]) - e[i] * k[i] - rate[i] * c[i]);
        }
        let mut f = [T::c(0.0); 6];
        for i in 0..6 {
            let mut s = T::c(self.preload[i]);
            for j in 0..6 {
                s = s - e[j] * self.stiffness[(i, j)] - rate[j] * self.damping[(i, j)];
            }
            f[i] = s;
        }
        f
    }
}

impl DifferentiableElement for Bushing {
    fn generic_wrench<T: Scalar>(&self, a: &GenericState<T>, c: &GenericState<T>) -> [V3<T>; 4] {
        bushing_wrench(self, a, c)
    }
}

/// The deflection, its rate and the frames they are expressed in. `crate::batch` repeats these
/// steps, operation for operation, four bushings at a time: change both together.
#[inline(always)]
fn kinematics<T: Scalar>(p: &Bushing, a: &GenericState<T>, c: &GenericState<T>) -> Kinematics<T> {
    let lever_a = V3::from_vec(p.body_a_from_frame_a.translation - a.local_com);
    let lever_c = V3::from_vec(p.body_c_from_frame_c.translation - c.local_com);
    let arm_a = a.rot.mul_v(&lever_a);
    let arm_c = c.rot.mul_v(&lever_c);
    let origin_a = a.com + arm_a;
    let origin_c = c.com + arm_c;
    let world_from_a = times_frame(&a.rot, &p.frame_rotations[0]);
    let world_from_c = times_frame(&c.rot, &p.frame_rotations[1]);
    let d = origin_c - origin_a;
    let pos = world_from_a.tmul_v(&d);
    let (theta, cos_half, sin2_half) = rotation_log_half(&world_from_a.tmul_m(&world_from_c));
    let vel_c = c.linvel + c.angvel.cross(&arm_c);
    let vel_a = a.linvel + a.angvel.cross(&arm_a);
    let pos_rate = world_from_a.tmul_v(&(vel_c - vel_a - a.angvel.cross(&d)));
    let jinv = LeftJacobianInv::from_half_angle(theta, cos_half, sin2_half);
    let theta_rate = jinv.mul_v(&world_from_a.tmul_v(&(c.angvel - a.angvel)));
    Kinematics {
        delta: [pos.0[0], pos.0[1], pos.0[2], theta.0[0], theta.0[1], theta.0[2]],
        rate: [
            pos_rate.0[0],
            pos_rate.0[1],
            pos_rate.0[2],
            theta_rate.0[0],
            theta_rate.0[1],
            theta_rate.0[2],
        ],
        world_from_a,
        jinv,
        arm_c,
        arm_a_to_c: arm_a + d,
    }
}

/// The bushing's wrench `[F_a, τ_a, F_c, τ_c]` (world axes, torques about the centres of mass).
#[inline(always)]
fn bushing_wrench<T: Scalar>(p: &Bushing, a: &GenericState<T>, c: &GenericState<T>) -> [V3<T>; 4] {
    let k = kinematics(p, a, c);
    let f = p.force_from(&k.delta, &k.rate);
    let force_on_c = k.world_from_a.mul_v(&V3([f[0], f[1], f[2]]));
    let couple = k.world_from_a.mul_v(&k.jinv.tmul_v(&V3([f[3], f[4], f[5]])));
    let torque_c = k.arm_c.cross(&force_on_c) + couple;
    // The same force acts at the same point (C's origin) on body a: no internal couple.
    let torque_a = -(k.arm_a_to_c.cross(&force_on_c) + couple);
    [-force_on_c, torque_a, force_on_c, torque_c]
}

impl ForceElement for Bushing {
    fn name(&self) -> &str {
        &self.name
    }
    fn bodies(&self) -> [Option<RigidBodyHandle>; 2] {
        [self.body_a, self.body_c]
    }
    fn wrench(&self, a: &BodyState, b: &BodyState) -> PairWrench {
        wrench_f64(self, a, b)
    }
    fn potential_energy(&self, a: &BodyState, b: &BodyState) -> f64 {
        let (_, d) = self.generalized_force(a, b);
        let mut u = 0.0;
        for i in 0..6 {
            let ei = d.value[i] - self.rest_offset[i];
            for j in 0..6 {
                u += 0.5 * ei * self.stiffness[(i, j)] * (d.value[j] - self.rest_offset[j]);
            }
            u -= self.preload[i] * d.value[i];
        }
        u
    }
    fn dissipated_power(&self, a: &BodyState, b: &BodyState) -> f64 {
        let (_, d) = self.generalized_force(a, b);
        let mut p = 0.0;
        for i in 0..6 {
            for j in 0..6 {
                p += d.rate[i] * self.damping[(i, j)] * d.rate[j];
            }
        }
        p
    }
    fn jacobians(&self, a: &BodyState, b: &BodyState) -> PairJacobians {
        jacobians_by_dual(self, a, b)
    }
    fn stiffness_bound(&self, a: &BodyState, b: &BodyState) -> (StiffnessBound, [f64; 2]) {
        let row_sum = |m: &Matrix6<f64>, rows: std::ops::Range<usize>| {
            rows.map(|i| (0..6).map(|j| m[(i, j)].abs()).sum::<f64>())
                .fold(0.0, f64::max)
        };
        let oa = a.world_from_body * self.body_a_from_frame_a.translation;
        let oc = b.world_from_body * self.body_c_from_frame_c.translation;
        (
            StiffnessBound {
                translational: row_sum(&self.stiffness, 0..3),
                rotational: row_sum(&self.stiffness, 3..6),
                translational_damping: row_sum(&self.damping, 0..3),
                rotational_damping: row_sum(&self.damping, 3..6),
            },
            [
                (oc - a.world_com()).length().max((oa - a.world_com()).length()),
                (oc - b.world_com()).length(),
            ],
        )
    }
    fn kind(&self) -> &'static str {
        "bushing"
    }
    fn attachment_points(&self, a: &BodyState, b: &BodyState) -> [rapier3d_f64::math::Vector; 2] {
        [
            a.world_from_body * self.body_a_from_frame_a.translation,
            b.world_from_body * self.body_c_from_frame_c.translation,
        ]
    }
}

/// Builds a [`Bushing`], checking its parameters.
#[derive(Clone, Debug)]
#[must_use]
pub struct BushingBuilder {
    b: Bushing,
}

impl BushingBuilder {
    /// A bushing from frame A on `body_a` to frame C on `body_c` (`None` = world), frames at the
    /// body origins, zero stiffness and damping.
    pub fn new(body_a: Option<RigidBodyHandle>, body_c: Option<RigidBodyHandle>) -> Self {
        Self {
            b: Bushing {
                name: String::from("bushing"),
                body_a,
                body_c,
                body_a_from_frame_a: Pose::IDENTITY,
                body_c_from_frame_c: Pose::IDENTITY,
                stiffness: Matrix6::zeros(),
                damping: Matrix6::zeros(),
                preload: [0.0; 6],
                rest_offset: [0.0; 6],
                frame_rotations: [None, None],
                diagonal: None,
            },
        }
    }
    /// Name used in errors and reports.
    pub fn name(mut self, name: impl Into<String>) -> Self {
        self.b.name = name.into();
        self
    }
    /// `X_aA`, frame A in body a's frame.
    pub fn frame_a(mut self, body_a_from_frame_a: Pose) -> Self {
        self.b.body_a_from_frame_a = body_a_from_frame_a;
        self
    }
    /// `X_cC`, frame C in body c's frame.
    pub fn frame_c(mut self, body_c_from_frame_c: Pose) -> Self {
        self.b.body_c_from_frame_c = body_c_from_frame_c;
        self
    }
    /// Full 6×6 stiffness in frame A (symmetric PSD).
    pub fn stiffness(mut self, k: Matrix6<f64>) -> Self {
        self.b.stiffness = k;
        self
    }
    /// Diagonal stiffness `(kx, ky, kz, krx, kry, krz)` [N/m, N·m/rad].
    pub fn stiffness_diagonal(self, k: [f64; 6]) -> Self {
        self.stiffness(Matrix6::from_diagonal(&k.into()))
    }
    /// Full 6×6 damping in frame A (symmetric PSD).
    pub fn damping(mut self, c: Matrix6<f64>) -> Self {
        self.b.damping = c;
        self
    }
    /// Diagonal damping [N·s/m, N·m·s/rad].
    pub fn damping_diagonal(self, c: [f64; 6]) -> Self {
        self.damping(Matrix6::from_diagonal(&c.into()))
    }
    /// Preload generalized force, frame A [N, N·m].
    pub fn preload(mut self, f: [f64; 6]) -> Self {
        self.b.preload = f;
        self
    }
    /// Neutral deflection `δ₀` [m, rad].
    pub fn rest_offset(mut self, d: [f64; 6]) -> Self {
        self.b.rest_offset = d;
        self
    }
    /// Check and build.
    pub fn build(self) -> Result<Bushing, CoreError> {
        let mut b = self.b;
        let rotation = |p: &Pose| {
            (p.rotation != rapier3d_f64::math::Rotation::IDENTITY).then(|| M3::from_quat(p.rotation))
        };
        b.frame_rotations = [rotation(&b.body_a_from_frame_a), rotation(&b.body_c_from_frame_c)];
        let is_diagonal = |m: &Matrix6<f64>| (0..6).all(|i| (0..6).all(|j| i == j || m[(i, j)] == 0.0));
        b.diagonal = (is_diagonal(&b.stiffness) && is_diagonal(&b.damping)).then(|| {
            (
                std::array::from_fn(|i| b.stiffness[(i, i)]),
                std::array::from_fn(|i| b.damping[(i, i)]),
            )
        });
        let bad = |reason: String| CoreError::InvalidParameter {
            element: b.name.clone(),
            reason,
        };
        check_pose(&b.body_a_from_frame_a).map_err(|r| bad(format!("frame A: {r}")))?;
        check_pose(&b.body_c_from_frame_c).map_err(|r| bad(format!("frame C: {r}")))?;
        check_spd("stiffness", &b.stiffness).map_err(bad)?;
        check_spd("damping", &b.damping).map_err(|r| CoreError::InvalidParameter {
            element: b.name.clone(),
            reason: r,
        })?;
        if b.preload.iter().chain(&b.rest_offset).any(|x| !x.is_finite()) {
            return Err(CoreError::InvalidParameter {
                element: b.name.clone(),
                reason: "preload or rest offset is not finite".into(),
            });
        }
        if b.body_a.is_some() && b.body_a == b.body_c {
            return Err(CoreError::InvalidParameter {
                element: b.name.clone(),
                reason: "both frames are on the same body".into(),
            });
        }
        Ok(b)
    }
}

/// `world_from_body · body_from_frame`, skipping the product for an identity frame rotation.
fn times_frame<T: Scalar>(m: &M3<T>, r: &Option<M3<f64>>) -> M3<T> {
    let Some(r) = r else { return *m };
    let mut out = [[T::c(0.0); 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = m.0[i][0] * r.0[0][j] + m.0[i][1] * r.0[1][j] + m.0[i][2] * r.0[2][j];
        }
    }
    M3(out)
}

pub(crate) fn check_pose(p: &Pose) -> Result<(), String> {
    if !p.is_finite() {
        return Err("pose is not finite".into());
    }
    if (p.rotation.length() - 1.0).abs() > 1e-6 {
        return Err(format!(
            "rotation quaternion has norm {} (must be 1)",
            p.rotation.length()
        ));
    }
    Ok(())
}

/// Check that a 6×6 matrix is finite, symmetric and positive semi-definite.
pub fn check_spd(what: &str, m: &Matrix6<f64>) -> Result<(), String> {
    if m.iter().any(|x| !x.is_finite()) {
        return Err(format!("{what} matrix has a non-finite entry"));
    }
    let scale = m.amax().max(f64::MIN_POSITIVE);
    for i in 0..6 {
        for j in (i + 1)..6 {
            if (m[(i, j)] - m[(j, i)]).abs() > 1e-9 * scale {
                return Err(format!(
                    "{what} matrix is not symmetric: [{i}][{j}] = {} but [{j}][{i}] = {}",
                    m[(i, j)],
                    m[(j, i)]
                ));
            }
        }
    }
    let eig = m.symmetric_eigenvalues();
    let min = eig.iter().copied().fold(f64::INFINITY, f64::min);
    if min < -1e-12 * scale {
        return Err(format!(
            "{what} matrix is not positive semi-definite (smallest eigenvalue {min:.6e})"
        ));
    }
    Ok(())
}
