//! Support for bushkit's own property tests (not part of the API): a small deterministic
//! generator, so that every test run draws the same "random" states.

use rapier3d_f64::math::{Rotation, Vector};

/// xorshift64: reproducible numbers, no dependency.
#[derive(Clone, Debug)]
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in [-1, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    /// Each component uniform in [-s, s).
    pub fn vec(&mut self, s: f64) -> Vector {
        Vector::new(self.uniform() * s, self.uniform() * s, self.uniform() * s)
    }
    /// A rotation about a random axis by an angle uniform in [0, max_angle) [rad].
    pub fn rot(&mut self, max_angle: f64) -> Rotation {
        let axis = self.vec(1.0).normalize_or(Vector::X);
        Rotation::from_axis_angle(axis, self.uniform().abs() * max_angle)
    }
}
