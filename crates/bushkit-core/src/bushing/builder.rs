//! [`BushingBuilder`]: a bushing's parameters are checked here, once, where they enter.

use nalgebra::Matrix6;
use rapier3d_f64::dynamics::RigidBodyHandle;
use rapier3d_f64::math::Pose;

use super::Bushing;
use crate::error::CoreError;
use crate::math::M3;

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
