//! Poses as the model stores them, and the roll-pitch-yaw and 3×3-matrix conversions that both
//! front ends (RON and URDF/SDFormat) use.

use rapier3d_f64::glamx::DPose3;
use rapier3d_f64::glamx::glam::{DMat3, DQuat, DVec3, EulerRot};
use serde::{Deserialize, Serialize};

/// A rigid transform: translation (m) and unit quaternion `(x, y, z, w)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelPose {
    /// Translation, m.
    pub translation: [f64; 3],
    /// Unit quaternion `(x, y, z, w)`.
    pub rotation: [f64; 4],
}

impl Default for ModelPose {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl ModelPose {
    /// The identity.
    pub const IDENTITY: Self = Self {
        translation: [0.0; 3],
        rotation: [0.0, 0.0, 0.0, 1.0],
    };

    /// From rapier's pose type.
    #[must_use]
    pub fn from_pose(p: &DPose3) -> Self {
        Self {
            translation: p.translation.to_array(),
            rotation: p.rotation.to_array(),
        }
    }

    /// To rapier's pose type.
    #[must_use]
    pub fn to_pose(&self) -> DPose3 {
        DPose3::from_parts(
            DVec3::from_array(self.translation),
            DQuat::from_array(self.rotation),
        )
    }

    /// From a translation (m) and roll, pitch, yaw (rad), R = Rz(yaw)·Ry(pitch)·Rx(roll).
    #[must_use]
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        Self::from_pose(&pose_from_xyz_rpy(xyz, rpy))
    }

    /// Roll, pitch, yaw (rad) of the rotation, R = Rz(yaw)·Ry(pitch)·Rx(roll).
    #[must_use]
    pub fn rpy(&self) -> [f64; 3] {
        quat_to_rpy(DQuat::from_array(self.rotation))
    }
}

/// R = Rz(yaw)·Ry(pitch)·Rx(roll): rotations about the fixed X, then Y, then Z axes (URDF's
/// `rpy`, and the RON format's).
#[must_use]
pub fn rpy_to_quat(rpy: [f64; 3]) -> DQuat {
    DQuat::from_rotation_z(rpy[2]) * DQuat::from_rotation_y(rpy[1]) * DQuat::from_rotation_x(rpy[0])
}

/// The inverse of [`rpy_to_quat`] (pitch in [−π/2, π/2]; near ±π/2 roll and yaw are coupled
/// and the split between them is arbitrary, the rotation is not).
#[must_use]
pub fn quat_to_rpy(q: DQuat) -> [f64; 3] {
    let (yaw, pitch, roll) = q.normalize().to_euler(EulerRot::ZYX);
    [roll, pitch, yaw]
}

/// A pose from a translation (m) and roll-pitch-yaw angles (rad).
#[must_use]
pub fn pose_from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> DPose3 {
    DPose3::from_parts(DVec3::from_array(xyz), rpy_to_quat(rpy))
}

/// A 3×3 matrix from rows.
#[must_use]
pub fn mat3_from_rows(m: &[[f64; 3]; 3]) -> DMat3 {
    DMat3::from_cols_array_2d(m).transpose()
}

/// The rows of a 3×3 matrix.
#[must_use]
pub fn mat3_rows(m: &DMat3) -> [[f64; 3]; 3] {
    m.transpose().to_cols_array_2d()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rpy_is_extrinsic_xyz() {
        // Roll 90° maps y to z; then yaw 90° maps z to z (unchanged), x to y.
        let q = rpy_to_quat([std::f64::consts::FRAC_PI_2, 0.0, std::f64::consts::FRAC_PI_2]);
        let y = q * DVec3::Y;
        assert!((y - DVec3::Z).length() < 1e-15);
        let x = q * DVec3::X;
        assert!((x - DVec3::Y).length() < 1e-15);
        let rpy = [0.3, -0.4, 1.2];
        let back = quat_to_rpy(rpy_to_quat(rpy));
        for k in 0..3 {
            assert!((back[k] - rpy[k]).abs() < 1e-14);
        }
    }

    #[test]
    fn rows_round_trip() {
        let m = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]];
        let g = mat3_from_rows(&m);
        assert_eq!(g.row(0).x, 1.0);
        assert_eq!(g.row(0).y, 2.0);
        assert_eq!(mat3_rows(&g), m);
    }

    #[test]
    fn pose_from_xyz_rpy_matches_its_parts() {
        let p = ModelPose::from_xyz_rpy([1.0, 2.0, 3.0], [0.1, 0.2, 0.3]);
        assert_eq!(p.translation, [1.0, 2.0, 3.0]);
        let rpy = p.rpy();
        for (a, b) in rpy.iter().zip([0.1, 0.2, 0.3]) {
            assert!((a - b).abs() < 1e-14, "{rpy:?}");
        }
    }
}
