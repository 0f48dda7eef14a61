//! Small 3-D math generic over the scalar, so that one implementation of an element's wrench
//! serves both stepping (`f64`) and exact Jacobians (forward-mode dual numbers, [`Dual`]).
//!
//! Rotations are 3×3 matrices here: the tangent perturbation `R ← (I + [ε]×)·R` is exact to
//! first order, which is all a dual number carries.

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

use rapier3d_f64::math::{Pose, Vector};

/// A real scalar: `f64` or a dual number.
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + Mul<f64, Output = Self>
    + Add<f64, Output = Self>
{
    /// A constant.
    fn c(x: f64) -> Self;
    /// The real (value) part.
    fn re(self) -> f64;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// Four-quadrant arctangent of `self / x`.
    fn atan2(self, x: Self) -> Self;
    /// True for dual numbers: their perturbed rotations are orthogonal only to first order, so
    /// [`rotation_log_half`] normalises the quaternion it extracts (for `f64` the quaternion of
    /// an orthonormal matrix is unit to round-off and the normalisation is skipped).
    const CARRIES_DERIVATIVES: bool = false;
}

impl Scalar for f64 {
    #[inline]
    fn c(x: f64) -> Self {
        x
    }
    #[inline]
    fn re(self) -> f64 {
        self
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline]
    fn sin(self) -> Self {
        f64::sin(self)
    }
    #[inline]
    fn cos(self) -> Self {
        f64::cos(self)
    }
    #[inline]
    fn atan2(self, x: Self) -> Self {
        f64::atan2(self, x)
    }
}

/// A forward-mode dual number with `N` derivative directions: `v + Σ dᵢ εᵢ`, `εᵢ εⱼ = 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual<const N: usize> {
    /// Value.
    pub v: f64,
    /// Derivatives along each seeded direction.
    pub d: [f64; N],
}

impl<const N: usize> Dual<N> {
    /// A variable seeded along direction `i`.
    pub fn var(v: f64, i: usize) -> Self {
        let mut d = [0.0; N];
        d[i] = 1.0;
        Self { v, d }
    }
    #[inline]
    fn chain(self, v: f64, dv: f64) -> Self {
        let mut d = self.d;
        for x in &mut d {
            *x *= dv;
        }
        Self { v, d }
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: Self) -> Self {
        self.v += o.v;
        for i in 0..N {
            self.d[i] += o.d[i];
        }
        self
    }
}
impl<const N: usize> Add<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: f64) -> Self {
        self.v += o;
        self
    }
}
impl<const N: usize> AddAssign for Dual<N> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    #[inline]
    fn sub(mut self, o: Self) -> Self {
        self.v -= o.v;
        for i in 0..N {
            self.d[i] -= o.d[i];
        }
        self
    }
}
impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        self.chain(-self.v, -1.0)
    }
}
impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        let mut d = [0.0; N];
        for i in 0..N {
            d[i] = self.d[i] * o.v + self.v * o.d[i];
        }
        Self { v: self.v * o.v, d }
    }
}
impl<const N: usize> Mul<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: f64) -> Self {
        self.chain(self.v * o, o)
    }
}
impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.v;
        let v = self.v * inv;
        let mut d = [0.0; N];
        for i in 0..N {
            d[i] = (self.d[i] - v * o.d[i]) * inv;
        }
        Self { v, d }
    }
}

impl<const N: usize> Scalar for Dual<N> {
    const CARRIES_DERIVATIVES: bool = true;
    fn c(x: f64) -> Self {
        Self { v: x, d: [0.0; N] }
    }
    fn re(self) -> f64 {
        self.v
    }
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        self.chain(s, 0.5 / s)
    }
    fn sin(self) -> Self {
        self.chain(self.v.sin(), self.v.cos())
    }
    fn cos(self) -> Self {
        self.chain(self.v.cos(), -self.v.sin())
    }
    fn atan2(self, x: Self) -> Self {
        let r2 = self.v * self.v + x.v * x.v;
        let mut d = [0.0; N];
        for i in 0..N {
            d[i] = (x.v * self.d[i] - self.v * x.d[i]) / r2;
        }
        Self {
            v: self.v.atan2(x.v),
            d,
        }
    }
}

/// A 3-vector over a scalar.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct V3<T>(pub [T; 3]);

impl<T: Scalar> V3<T> {
    /// The zero vector.
    #[inline(always)]
    pub fn zero() -> Self {
        V3([T::c(0.0); 3])
    }
    /// From an `f64` glam vector.
    #[inline(always)]
    pub fn from_vec(v: Vector) -> Self {
        V3([T::c(v.x), T::c(v.y), T::c(v.z)])
    }
    /// Components.
    #[inline(always)]
    pub fn new(x: T, y: T, z: T) -> Self {
        V3([x, y, z])
    }
    /// Dot product.
    #[inline(always)]
    pub fn dot(&self, o: &Self) -> T {
        self.0[0] * o.0[0] + self.0[1] * o.0[1] + self.0[2] * o.0[2]
    }
    /// Cross product.
    #[inline(always)]
    pub fn cross(&self, o: &Self) -> Self {
        let (a, b) = (&self.0, &o.0);
        V3([
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ])
    }
    /// Euclidean norm squared.
    #[inline(always)]
    pub fn norm2(&self) -> T {
        self.dot(self)
    }
    /// Scale by a scalar.
    #[inline(always)]
    pub fn scale(&self, s: T) -> Self {
        V3([self.0[0] * s, self.0[1] * s, self.0[2] * s])
    }
    /// Real parts as glam.
    #[inline(always)]
    pub fn re(&self) -> Vector {
        Vector::new(self.0[0].re(), self.0[1].re(), self.0[2].re())
    }
}

impl<T: Scalar> Add for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        V3([self.0[0] + o.0[0], self.0[1] + o.0[1], self.0[2] + o.0[2]])
    }
}
impl<T: Scalar> Sub for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        V3([self.0[0] - o.0[0], self.0[1] - o.0[1], self.0[2] - o.0[2]])
    }
}
impl<T: Scalar> Neg for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        V3([-self.0[0], -self.0[1], -self.0[2]])
    }
}

/// A row-major 3×3 matrix over a scalar.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct M3<T>(pub [[T; 3]; 3]);

impl<T: Scalar> M3<T> {
    /// The identity.
    #[inline(always)]
    pub fn identity() -> Self {
        let (o, z) = (T::c(1.0), T::c(0.0));
        M3([[o, z, z], [z, o, z], [z, z, o]])
    }
    /// The rotation matrix of an `f64` unit quaternion.
    #[inline(always)]
    pub fn from_quat(q: rapier3d_f64::math::Rotation) -> Self {
        let m = rapier3d_f64::glamx::DMat3::from_quat(q);
        // glam is column-major: m.col(j)[i] = m[i][j].
        let mut r = [[T::c(0.0); 3]; 3];
        for (j, col) in [m.x_axis, m.y_axis, m.z_axis].iter().enumerate() {
            r[0][j] = T::c(col.x);
            r[1][j] = T::c(col.y);
            r[2][j] = T::c(col.z);
        }
        M3(r)
    }
    /// The skew matrix `[v]×` with `[v]× w = v × w`.
    #[inline(always)]
    pub fn skew(v: &V3<T>) -> Self {
        let z = T::c(0.0);
        let [x, y, w] = v.0;
        M3([[z, -w, y], [w, z, -x], [-y, x, z]])
    }
    /// `self · v`.
    #[inline(always)]
    pub fn mul_v(&self, v: &V3<T>) -> V3<T> {
        let m = &self.0;
        V3([
            m[0][0] * v.0[0] + m[0][1] * v.0[1] + m[0][2] * v.0[2],
            m[1][0] * v.0[0] + m[1][1] * v.0[1] + m[1][2] * v.0[2],
            m[2][0] * v.0[0] + m[2][1] * v.0[1] + m[2][2] * v.0[2],
        ])
    }
    /// `selfᵀ · v`.
    #[inline(always)]
    pub fn tmul_v(&self, v: &V3<T>) -> V3<T> {
        let m = &self.0;
        V3([
            m[0][0] * v.0[0] + m[1][0] * v.0[1] + m[2][0] * v.0[2],
            m[0][1] * v.0[0] + m[1][1] * v.0[1] + m[2][1] * v.0[2],
            m[0][2] * v.0[0] + m[1][2] * v.0[1] + m[2][2] * v.0[2],
        ])
    }
    /// `self · o`.
    #[inline(always)]
    pub fn mul_m(&self, o: &Self) -> Self {
        let mut r = [[T::c(0.0); 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                r[i][j] = self.0[i][0] * o.0[0][j] + self.0[i][1] * o.0[1][j] + self.0[i][2] * o.0[2][j];
            }
        }
        M3(r)
    }
    /// `selfᵀ · o`.
    #[inline(always)]
    pub fn tmul_m(&self, o: &Self) -> Self {
        let mut r = [[T::c(0.0); 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                r[i][j] = self.0[0][i] * o.0[0][j] + self.0[1][i] * o.0[1][j] + self.0[2][i] * o.0[2][j];
            }
        }
        M3(r)
    }
    /// Transpose.
    #[inline(always)]
    pub fn transpose(&self) -> Self {
        let m = &self.0;
        M3([
            [m[0][0], m[1][0], m[2][0]],
            [m[0][1], m[1][1], m[2][1]],
            [m[0][2], m[1][2], m[2][2]],
        ])
    }
    #[inline(always)]
    fn trace(&self) -> T {
        self.0[0][0] + self.0[1][1] + self.0[2][2]
    }
}

/// The rotation vector `θ = log(R)` (axis·angle, |θ| ≤ π) of a rotation matrix.
///
/// Goes through the unit quaternion (Shepperd's method) so that it is accurate near 0 and π,
/// and uses a series for small angles so that dual-number derivatives stay finite at θ = 0.
pub fn rotation_log<T: Scalar>(r: &M3<T>) -> V3<T> {
    rotation_log_half(r).0
}

/// `θ = log(R)` together with the half-angle terms `(cos(θ/2), sin²(θ/2))` of its quaternion,
/// which [`LeftJacobianInv::from_half_angle`] needs (no trigonometric call).
pub fn rotation_log_half<T: Scalar>(r: &M3<T>) -> (V3<T>, T, T) {
    log_half_branching(r)
}

/// Rotations with `tan²(θ/2) < 1/64` (|θ| < 0.2487 rad, 14.2°) take the small-rotation branch
/// of [`rotation_log_half`]: no square root, no `atan2`, one division.
pub(crate) const SMALL_ROTATION_TAN2: f64 = 1.0 / 64.0;
/// Below `|θ|² = 1/4` the `β` of `J_l⁻¹` is summed as a series (8 terms reach round-off there;
/// the closed form loses digits to cancellation at small angles). Every small rotation
/// ([`SMALL_ROTATION_TAN2`]) is inside it, which the batched bushing kernel relies on.
pub(crate) const JINV_SERIES_BELOW: f64 = 0.25;

/// `atan(u)/u = Σₖ (−u²)ᵏ/(2k+1)`, k = 0..8, in powers of `u²`: for `u² < 1/64` the first
/// omitted term is below 3·10⁻¹⁸.
pub(crate) const ATAN_SERIES: [f64; 9] = [
    1.0,
    -1.0 / 3.0,
    1.0 / 5.0,
    -1.0 / 7.0,
    1.0 / 9.0,
    -1.0 / 11.0,
    1.0 / 13.0,
    -1.0 / 15.0,
    1.0 / 17.0,
];

/// `β(θ) = (1 − (θ/2)·cot(θ/2))/θ² = Σₙ |B₂ₙ| θ²⁽ⁿ⁻¹⁾/(2n)!` (B = Bernoulli numbers), n = 1..8,
/// in powers of `θ²`.
pub(crate) const JINV_SERIES: [f64; 8] = [
    1.0 / 12.0,
    1.0 / 720.0,
    1.0 / 30240.0,
    1.0 / 1209600.0,
    1.0 / 47900160.0,
    691.0 / 1307674368000.0,
    1.0 / 74724249600.0,
    3617.0 / 10670622842880000.0,
];

/// `Σ c[k]·xᵏ` for 8 coefficients by Estrin's scheme (a tree of depth 3 instead of Horner's
/// chain of 7: shorter latency, the same accuracy for these small `x`). The batched bushing
/// kernel evaluates the same tree.
#[inline(always)]
pub(crate) fn poly8<T: Scalar>(c: &[f64], x: T) -> T {
    let x2 = x * x;
    let x4 = x2 * x2;
    let p01 = x * c[1] + c[0];
    let p23 = x * c[3] + c[2];
    let p45 = x * c[5] + c[4];
    let p67 = x * c[7] + c[6];
    let p03 = x2 * p23 + p01;
    let p47 = x2 * p67 + p45;
    x4 * p47 + p03
}

/// [`ATAN_SERIES`] at `x = u²`: [`poly8`] of the first eight terms plus `c₈·x⁸`.
#[inline(always)]
pub(crate) fn atan_ratio_series<T: Scalar>(x: T) -> T {
    let x4 = (x * x) * (x * x);
    (x4 * x4) * ATAN_SERIES[8] + poly8(&ATAN_SERIES[..8], x)
}

/// The quaternion `(w, x, y, z)` of `R` from the branch of Shepperd's method where `w` is the
/// largest component (`tr` = trace of `R`), not yet normalised.
#[inline(always)]
fn quat_w_major<T: Scalar>(m: &[[T; 3]; 3], tr: T) -> (T, T, T, T) {
    let one = T::c(1.0);
    let s = (tr + one).sqrt() * 2.0; // 4w
    let inv = one / s;
    (
        s * 0.25,
        (m[2][1] - m[1][2]) * inv,
        (m[0][2] - m[2][0]) * inv,
        (m[1][0] - m[0][1]) * inv,
    )
}

/// `1/|q|` for dual numbers (see [`Scalar::CARRIES_DERIVATIVES`]), 1 otherwise: normalising
/// does not change first derivatives of a unit quaternion.
#[inline(always)]
fn inv_norm<T: Scalar>(w: T, x: T, y: T, z: T) -> T {
    if T::CARRIES_DERIVATIVES {
        T::c(1.0) / (w * w + x * x + y * y + z * z).sqrt()
    } else {
        T::c(1.0)
    }
}

#[inline(always)]
fn jinv_beta_series<T: Scalar>(t2: T) -> T {
    poly8(&JINV_SERIES, t2)
}

#[inline(always)]
fn jinv_beta_closed<T: Scalar>(t2: T, w: T, s2: T) -> T {
    T::c(1.0) / t2 - w / (t2.sqrt() * s2.sqrt() * 2.0)
}

/// The scalar implementation of [`rotation_log_half`].
///
/// Small rotations: with `p = 1 + tr R = 4cos²(θ/2)` and `Δ = (R₃₂−R₂₃, R₁₃−R₃₁, R₂₁−R₁₂) =
/// 2 sin θ·n`, `u = tan(θ/2) = |Δ|/p` and `θ = Δ·2·(atan(u)/u)/p`, the ratio summed as a
/// series in `u²`. Otherwise Shepperd's method picks the largest quaternion component and
/// `θ = v·2·atan2(s, w)/s` with `s = |v|`.
fn log_half_branching<T: Scalar>(r: &M3<T>) -> (V3<T>, T, T) {
    let m = &r.0;
    let tr = r.trace();
    let one = T::c(1.0);
    let p = tr + one;
    let delta = V3([m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1]]);
    let d2 = delta.norm2();
    if p.re() > 0.0 && (d2 * (1.0 / SMALL_ROTATION_TAN2)).re() < (p * p).re() {
        let inv = one / p;
        let q = atan_ratio_series(d2 * inv * inv);
        // cos(θ/2) = √p/2 and sin²(θ/2) = |Δ|²/(4p), for the closed form of β.
        return (delta.scale(q * 2.0 * inv), p.sqrt() * 0.5, d2 * inv * 0.25);
    }
    // (w, x, y, z) scaled by 4·(largest component), then normalised.
    let (w, x, y, z) = if tr.re() >= m[0][0].re() && tr.re() >= m[1][1].re() && tr.re() >= m[2][2].re() {
        quat_w_major(m, tr)
    } else if m[0][0].re() >= m[1][1].re() && m[0][0].re() >= m[2][2].re() {
        let s = (one + m[0][0] - m[1][1] - m[2][2]).sqrt() * 2.0; // 4x
        let inv = one / s;
        (
            (m[2][1] - m[1][2]) * inv,
            s * 0.25,
            (m[0][1] + m[1][0]) * inv,
            (m[0][2] + m[2][0]) * inv,
        )
    } else if m[1][1].re() >= m[2][2].re() {
        let s = (one + m[1][1] - m[0][0] - m[2][2]).sqrt() * 2.0; // 4y
        let inv = one / s;
        (
            (m[0][2] - m[2][0]) * inv,
            (m[0][1] + m[1][0]) * inv,
            s * 0.25,
            (m[1][2] + m[2][1]) * inv,
        )
    } else {
        let s = (one + m[2][2] - m[0][0] - m[1][1]).sqrt() * 2.0; // 4z
        let inv = one / s;
        (
            (m[1][0] - m[0][1]) * inv,
            (m[0][2] + m[2][0]) * inv,
            (m[1][2] + m[2][1]) * inv,
            s * 0.25,
        )
    };
    let inv_n = inv_norm(w, x, y, z);
    let inv_n = if w.re() < 0.0 { -inv_n } else { inv_n };
    let (w, v) = (w * inv_n, V3([x * inv_n, y * inv_n, z * inv_n]));
    let s2 = v.norm2();
    let s = s2.sqrt();
    (v.scale(s.atan2(w) * 2.0 / s), w, s2)
}

/// `J_l⁻¹(θ) = I − ½[θ]× + β[θ]×²`, kept as `(θ, β)` and applied with cross products.
#[derive(Clone, Copy, Debug)]
pub struct LeftJacobianInv<T> {
    theta: V3<T>,
    beta: T,
}

impl<T: Scalar> LeftJacobianInv<T> {
    /// From `θ` and its quaternion's `cos(θ/2)`, `sin²(θ/2)`: `β = 1/θ² − cos(θ/2)/(2θ·sin(θ/2))`,
    /// which equals `1/θ² − (1 + cos θ)/(2θ sin θ)` without a trigonometric call.
    #[inline(always)]
    pub fn from_half_angle(theta: V3<T>, w: T, s2: T) -> Self {
        let t2 = theta.norm2();
        Self {
            theta,
            beta: if t2.re() < JINV_SERIES_BELOW {
                jinv_beta_series(t2)
            } else {
                jinv_beta_closed(t2, w, s2)
            },
        }
    }
    /// `J_l⁻¹·v = v − ½ θ×v + β θ×(θ×v)`.
    #[inline(always)]
    pub fn mul_v(&self, v: &V3<T>) -> V3<T> {
        let tv = self.theta.cross(v);
        let ttv = self.theta.cross(&tv);
        *v - tv.scale(T::c(0.5)) + ttv.scale(self.beta)
    }
    /// `J_l⁻ᵀ·v = v + ½ θ×v + β θ×(θ×v)`.
    #[inline(always)]
    pub fn tmul_v(&self, v: &V3<T>) -> V3<T> {
        let tv = self.theta.cross(v);
        let ttv = self.theta.cross(&tv);
        *v + tv.scale(T::c(0.5)) + ttv.scale(self.beta)
    }
}

/// `J_l⁻¹(θ)`, the inverse left Jacobian of SO(3): `θ̇ = J_l⁻¹(θ)·w` when `Ṙ = [w]×·R`.
///
/// `J_l⁻¹ = I − ½[θ]× + β(θ)[θ]×²` with `β = 1/θ² − (1 + cos θ)/(2θ sin θ)`; singular only at
/// |θ| = 2π, outside the |θ| ≤ π range that [`rotation_log`] returns.
pub fn left_jacobian_inv<T: Scalar>(theta: &V3<T>) -> M3<T> {
    let t2 = theta.norm2();
    let beta = if t2.re() < 1e-6 {
        T::c(1.0 / 12.0) + t2 * (1.0 / 720.0) + t2 * t2 * (1.0 / 30240.0)
    } else {
        let t = t2.sqrt();
        T::c(1.0) / t2 - (T::c(1.0) + t.cos()) / (t * t.sin() * 2.0)
    };
    let k = M3::skew(theta);
    let k2 = k.mul_m(&k);
    let mut r = M3::identity();
    for i in 0..3 {
        for j in 0..3 {
            r.0[i][j] = r.0[i][j] - k.0[i][j] * 0.5 + k2.0[i][j] * beta;
        }
    }
    r
}

/// The rotation of a rotation vector, `exp([θ]×)`, in `f64` (used by tests, tools and solvers).
pub fn rotation_exp(theta: Vector) -> rapier3d_f64::math::Rotation {
    let angle = theta.length();
    if angle < 1e-300 {
        rapier3d_f64::math::Rotation::IDENTITY
    } else {
        rapier3d_f64::math::Rotation::from_axis_angle(theta / angle, angle)
    }
}

/// Apply a tangent-space perturbation to a pose of a body: the centre of mass `com_local` moves by
/// `dx` (world) and the body rotates by `dphi` (world axes, rotation vector) about its centre of mass.
pub fn perturb_pose(world_from_body: &Pose, com_local: Vector, dx: Vector, dphi: Vector) -> Pose {
    let com = world_from_body * com_local;
    let rot = (rotation_exp(dphi) * world_from_body.rotation).normalize();
    let new_com = com + dx;
    Pose::from_parts(new_com - rot * com_local, rot)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rapier3d_f64::math::Rotation;

    fn axis(i: usize) -> Vector {
        Vector::new(0.3 + i as f64, -0.7, 0.2 * i as f64 - 0.5).normalize()
    }

    /// `log(exp(θ))` returns θ on both branches and across the switch between them, and β
    /// (series and closed form) matches `1/θ² − (1 + cos θ)/(2θ sin θ)`.
    #[test]
    fn rotation_log_and_jinv_beta_are_accurate_on_both_branches() {
        let switch = 2.0 * (1.0f64 / 8.0).atan();
        let angles = [
            1e-12,
            1e-6,
            1e-3,
            0.1,
            switch * (1.0 - 1e-9),
            switch * (1.0 + 1e-9),
            0.3,
            1.0,
            2.5,
            3.1,
        ];
        for (i, &angle) in angles.iter().enumerate() {
            let n = axis(i);
            let r = M3::<f64>::from_quat(Rotation::from_axis_angle(n, angle));
            let (theta, w, s2) = rotation_log_half(&r);
            let expect = n * angle;
            let err = (theta.re() - expect).length() / angle;
            assert!(err < 1e-14, "angle {angle}: relative error {err:e}");
            assert!((w - (angle / 2.0).cos()).abs() < 1e-15, "angle {angle}: cos(θ/2)");
            assert!(
                (s2 - (angle / 2.0).sin().powi(2)).abs() < 1e-15,
                "angle {angle}: sin²(θ/2)"
            );
            // (The closed form itself loses digits to cancellation below a few hundredths.)
            if angle > 0.05 {
                let beta = LeftJacobianInv::from_half_angle(theta, w, s2).beta;
                let closed = 1.0 / (angle * angle) - (1.0 + angle.cos()) / (2.0 * angle * angle.sin());
                assert!(
                    (beta - closed).abs() < 1e-9 * closed,
                    "angle {angle}: β {beta} vs {closed}"
                );
            }
        }
    }
}
