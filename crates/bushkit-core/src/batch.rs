//! Bushings and point springs evaluated four at a time with AVX (ADR 0004).
//!
//! [`World::apply_forces`](crate::World::apply_forces) spends most of its time in elements. On
//! x86-64 CPUs with AVX (detected at run time) bushings with diagonal K and C ([`LaneBatch`]) and
//! point springs ([`SpringBatch`]) are evaluated [`LANES`] at a time in 256-bit registers by
//! [`Batch::wrenches`]: transcriptions of the scalar `f64` evaluation (`bushing/mod.rs`:
//! `kinematics` and `bushing_wrench`; `spring.rs`: `generic_wrench`) that perform the same IEEE
//! operations in the same order (no fused multiply-add), so that every lane is bit-identical to
//! [`ForceElement::wrench`](crate::ForceElement::wrench) — the tests
//! `batch_matches_scalar_bitwise` and `spring_batch_matches_scalar_bitwise` assert it on random
//! states, frames and parameters. The scalar code stays the one source of the physics (its
//! dual-number evaluation gives the Jacobians); a change there must be repeated here, and the
//! tests fail until it is.
//!
//! The bushing kernel evaluates only the small-rotation branch of the rotation logarithm
//! (|θ| < 0.2487 rad, where the scalar code sums a series instead of calling `atan2`), and the
//! spring kernel only springs longer than `LinearSpring`'s minimum length. Other lanes come out
//! NaN and the caller evaluates them in `f64`. Without AVX, and for bushings with a full K or C,
//! everything runs in `f64`.

use rapier3d_f64::math::Vector;

use crate::bushing::Bushing;
use crate::element::GenericState;
use crate::math::{M3, V3};
use crate::spring::LinearSpring;

/// The spring length below which `LinearSpring` applies no force (its direction is undefined).
pub(crate) use crate::spring::MIN_LENGTH as MIN_SPRING_LENGTH;

/// Bushings per batch (f64 lanes of a 256-bit register).
pub(crate) const LANES: usize = 4;

/// One bushing's constants, as a lane of a [`LaneBatch`] holds them.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LaneTerms {
    /// Frame A's origin in body a \[m\].
    pub translation_a: Vector,
    /// Frame C's origin in body c \[m\].
    pub translation_c: Vector,
    /// `R_aA`, `R_cC` (`None` = identity).
    pub rotations: [Option<M3<f64>>; 2],
    /// Diagonal stiffness [N/m, N·m/rad].
    pub k: [f64; 6],
    /// Diagonal damping [N·s/m, N·m·s/rad].
    pub c: [f64; 6],
    /// Preload [N, N·m].
    pub preload: [f64; 6],
    /// Neutral offset [m, rad].
    pub rest_offset: [f64; 6],
}

/// Which elements a batch holds: lane `l` is element `output[l]` of the caller's list, between
/// bodies `body_a[l]` and `body_b[l]` of its body table.
#[derive(Clone, Debug)]
pub(crate) struct Slots {
    /// Lanes in use (the rest repeat the last element and are ignored).
    pub used: usize,
    /// Element index per lane.
    pub output: [usize; LANES],
    /// First body per lane.
    pub body_a: [usize; LANES],
    /// Second body per lane.
    pub body_b: [usize; LANES],
}

impl Slots {
    /// Lanes for 1..=[`LANES`] `(element, body a, body b)` indices.
    fn new(items: impl ExactSizeIterator<Item = (usize, usize, usize)>) -> Self {
        let items: Vec<_> = items.collect();
        let pick = |l: usize| items[l.min(items.len().saturating_sub(1))];
        Self {
            used: items.len(),
            output: std::array::from_fn(|l| pick(l).0),
            body_a: std::array::from_fn(|l| pick(l).1),
            body_b: std::array::from_fn(|l| pick(l).2),
        }
    }
    /// The element indices of the lanes in use.
    pub fn elements(&self) -> &[usize] {
        &self.output[..self.used]
    }
}

/// A batch of up to [`LANES`] elements of one kind.
pub(crate) trait Batch: Sized {
    /// Its elements and bodies.
    fn slots(&self) -> &Slots;
    /// The AVX kernel that evaluates it.
    #[cfg(target_arch = "x86_64")]
    const KERNEL: unsafe fn(&Self, &[Flat], &mut Out);
    /// Every lane's `[F_a, τ_a, F_b, τ_b]` (world axes, torques about the centres of mass) into
    /// `out`, given the states of all bodies (`bodies[i]` is the body with index `i`); `false`
    /// (nothing written) if the CPU lacks AVX.
    fn wrenches(&self, bodies: &[Flat], out: &mut Out) -> bool {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the kernels are `#[target_feature(enable = "avx")]` functions, whose only
            // requirement is that the CPU supports AVX, detected just above. This is the
            // workspace's only `unsafe` (ADR 0004).
            #[allow(unsafe_code)]
            unsafe {
                Self::KERNEL(self, bodies, out)
            };
            return true;
        }
        let _ = (bodies, out);
        false
    }
}

/// The output of a kernel: `[F_a, τ_a, F_b, τ_b]` per lane.
type Out = [[Vector; 4]; LANES];

impl Batch for LaneBatch {
    fn slots(&self) -> &Slots {
        &self.slots
    }
    #[cfg(target_arch = "x86_64")]
    const KERNEL: unsafe fn(&Self, &[Flat], &mut Out) = avx::kernel;
}

/// A lane whose spring is shorter than `LinearSpring`'s minimum length comes out NaN.
impl Batch for SpringBatch {
    fn slots(&self) -> &Slots {
        &self.slots
    }
    #[cfg(target_arch = "x86_64")]
    const KERNEL: unsafe fn(&Self, &[Flat], &mut Out) = avx::spring_kernel;
}

/// Four values, one per lane.
type L4 = [f64; LANES];

/// A body's state as the kernels read it, in six rows of four (one load each): centre of
/// mass, rotation (row-major), velocity, angular velocity, local centre of mass, 3 zeros.
pub(crate) type Flat = [[f64; 4]; 6];

/// A state back from its [`Flat`] (the same numbers).
#[inline]
pub(crate) fn unflat(f: &Flat) -> GenericState<f64> {
    GenericState {
        com: V3([f[0][0], f[0][1], f[0][2]]),
        rot: M3([
            [f[0][3], f[1][0], f[1][1]],
            [f[1][2], f[1][3], f[2][0]],
            [f[2][1], f[2][2], f[2][3]],
        ]),
        linvel: V3([f[3][0], f[3][1], f[3][2]]),
        angvel: V3([f[3][3], f[4][0], f[4][1]]),
        local_com: Vector::new(f[4][2], f[4][3], f[5][0]),
    }
}

/// [`Flat`] of a state.
#[inline]
pub(crate) fn flat(g: &GenericState<f64>) -> Flat {
    let (c, r, v, w, l) = (&g.com.0, &g.rot.0, &g.linvel.0, &g.angvel.0, g.local_com);
    [
        [c[0], c[1], c[2], r[0][0]],
        [r[0][1], r[0][2], r[1][0], r[1][1]],
        [r[1][2], r[2][0], r[2][1], r[2][2]],
        [v[0], v[1], v[2], w[0]],
        [w[1], w[2], l.x, l.y],
        [l.z, 0.0, 0.0, 0.0],
    ]
}

/// Up to [`LANES`] bushings with diagonal K and C, packed lane by lane.
#[derive(Clone, Debug)]
pub(crate) struct LaneBatch {
    slots: Slots,
    translation_a: [L4; 3],
    translation_c: [L4; 3],
    /// `R_aA` and `R_cC` per lane (the identity where a bushing has none); `None` when no
    /// bushing of the batch has a frame rotation.
    rotations: Option<[[[L4; 3]; 3]; 2]>,
    k: [L4; 6],
    c: [L4; 6],
    preload: [L4; 6],
    neg_rest: [L4; 6],
}

impl LaneBatch {
    /// Pack 1..=[`LANES`] bushings: `(terms, output index, body a index, body c index)`.
    pub fn new(items: &[(LaneTerms, usize, usize, usize)]) -> Self {
        let pick = |l: usize| &items[l.min(items.len().saturating_sub(1))];
        let lanes = |f: &dyn Fn(&LaneTerms) -> f64| -> L4 { std::array::from_fn(|l| f(&pick(l).0)) };
        let v3 = |f: &dyn Fn(&LaneTerms) -> Vector| -> [L4; 3] {
            std::array::from_fn(|i| lanes(&|t| f(t).to_array()[i]))
        };
        let six =
            |f: &dyn Fn(&LaneTerms) -> [f64; 6]| -> [L4; 6] { std::array::from_fn(|i| lanes(&|t| f(t)[i])) };
        let id = M3::<f64>::identity();
        let m3 = |which: usize| -> [[L4; 3]; 3] {
            std::array::from_fn(|i| {
                std::array::from_fn(|j| lanes(&|t| t.rotations[which].unwrap_or(id).0[i][j]))
            })
        };
        let rotated = items.iter().any(|it| it.0.rotations.iter().any(Option::is_some));
        Self {
            slots: Slots::new(items.iter().map(|it| (it.1, it.2, it.3))),
            translation_a: v3(&|t| t.translation_a),
            translation_c: v3(&|t| t.translation_c),
            rotations: rotated.then(|| [m3(0), m3(1)]),
            k: six(&|t| t.k),
            c: six(&|t| t.c),
            preload: six(&|t| t.preload),
            neg_rest: six(&|t| t.rest_offset.map(|x| -x)),
        }
    }

    /// True if this CPU runs the batched kernel.
    pub fn available() -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            std::arch::is_x86_feature_detected!("avx")
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            false
        }
    }
}

/// Up to [`LANES`] point springs, packed lane by lane (same layout rules as [`LaneBatch`]).
#[derive(Clone, Debug)]
pub(crate) struct SpringBatch {
    slots: Slots,
    point_a: [L4; 3],
    point_b: [L4; 3],
    stiffness: L4,
    damping: L4,
    neg_free_length: L4,
}

impl SpringBatch {
    /// Pack 1..=[`LANES`] springs: `(spring, output index, body a index, body b index)`.
    pub fn new(items: &[(&LinearSpring, usize, usize, usize)]) -> Self {
        let pick = |l: usize| &items[l.min(items.len().saturating_sub(1))];
        let lanes = |f: &dyn Fn(&LinearSpring) -> f64| -> L4 { std::array::from_fn(|l| f(pick(l).0)) };
        let v3 = |f: &dyn Fn(&LinearSpring) -> Vector| -> [L4; 3] {
            std::array::from_fn(|i| lanes(&|t| f(t).to_array()[i]))
        };
        Self {
            slots: Slots::new(items.iter().map(|it| (it.1, it.2, it.3))),
            point_a: v3(&|t| t.point_a()),
            point_b: v3(&|t| t.point_b()),
            stiffness: lanes(&|t| t.stiffness()),
            damping: lanes(&|t| t.damping()),
            neg_free_length: lanes(&|t| -t.free_length()),
        }
    }
}

impl Bushing {
    /// The constants of the batched kernel, or `None` if K or C is not diagonal.
    pub(crate) fn lane_terms(&self) -> Option<LaneTerms> {
        let (k, c) = self.diagonal_terms()?;
        Some(LaneTerms {
            translation_a: self.frame_a().translation,
            translation_c: self.frame_c().translation,
            rotations: self.frame_rotation_matrices(),
            k,
            c,
            preload: self.preload(),
            rest_offset: self.rest_offset(),
        })
    }
}

#[cfg(target_arch = "x86_64")]
mod avx {
    //! The kernel in AVX intrinsics. Every function carries `#[target_feature(enable = "avx")]`,
    //! which makes the intrinsics safe to call; none of them enables FMA.
    use std::arch::x86_64::*;

    use rapier3d_f64::math::Vector;

    use super::{Flat, L4, LANES, LaneBatch};
    use crate::math::{ATAN_SERIES, JINV_SERIES, SMALL_ROTATION_TAN2};

    type X = __m256d;
    type V = [X; 3];
    type M = [[X; 3]; 3];

    #[target_feature(enable = "avx")]
    #[inline]
    fn add(a: X, b: X) -> X {
        _mm256_add_pd(a, b)
    }
    #[target_feature(enable = "avx")]
    #[inline]
    fn sub(a: X, b: X) -> X {
        _mm256_sub_pd(a, b)
    }
    #[target_feature(enable = "avx")]
    #[inline]
    fn mul(a: X, b: X) -> X {
        _mm256_mul_pd(a, b)
    }
    #[target_feature(enable = "avx")]
    #[inline]
    fn div(a: X, b: X) -> X {
        _mm256_div_pd(a, b)
    }
    /// `−a`: flips the sign bit, as `f64` negation does.
    #[target_feature(enable = "avx")]
    #[inline]
    fn neg(a: X) -> X {
        _mm256_xor_pd(a, _mm256_set1_pd(-0.0))
    }
    #[target_feature(enable = "avx")]
    #[inline]
    fn splat(x: f64) -> X {
        _mm256_set1_pd(x)
    }
    #[target_feature(enable = "avx")]
    #[inline]
    fn load(x: &L4) -> X {
        bytemuck::cast(*x)
    }
    #[target_feature(enable = "avx")]
    #[inline]
    fn lanes(x: X) -> L4 {
        bytemuck::cast(x)
    }

    #[target_feature(enable = "avx")]
    #[inline]
    fn vadd(a: V, b: V) -> V {
        [add(a[0], b[0]), add(a[1], b[1]), add(a[2], b[2])]
    }
    #[target_feature(enable = "avx")]
    #[inline]
    fn vsub(a: V, b: V) -> V {
        [sub(a[0], b[0]), sub(a[1], b[1]), sub(a[2], b[2])]
    }
    #[target_feature(enable = "avx")]
    #[inline]
    fn vneg(a: V) -> V {
        [neg(a[0]), neg(a[1]), neg(a[2])]
    }
    #[target_feature(enable = "avx")]
    #[inline]
    fn scale(a: V, s: X) -> V {
        [mul(a[0], s), mul(a[1], s), mul(a[2], s)]
    }
    #[target_feature(enable = "avx")]
    #[inline]
    fn dot(a: V, b: V) -> X {
        add(add(mul(a[0], b[0]), mul(a[1], b[1])), mul(a[2], b[2]))
    }
    #[target_feature(enable = "avx")]
    #[inline]
    fn cross(a: V, b: V) -> V {
        [
            sub(mul(a[1], b[2]), mul(a[2], b[1])),
            sub(mul(a[2], b[0]), mul(a[0], b[2])),
            sub(mul(a[0], b[1]), mul(a[1], b[0])),
        ]
    }
    /// `m·v`.
    #[target_feature(enable = "avx")]
    #[inline]
    fn mul_v(m: &M, v: V) -> V {
        let mut r = [_mm256_setzero_pd(); 3];
        for i in 0..3 {
            r[i] = add(add(mul(m[i][0], v[0]), mul(m[i][1], v[1])), mul(m[i][2], v[2]));
        }
        r
    }
    /// `mᵀ·v`.
    #[target_feature(enable = "avx")]
    #[inline]
    fn tmul_v(m: &M, v: V) -> V {
        let mut r = [_mm256_setzero_pd(); 3];
        for j in 0..3 {
            r[j] = add(add(mul(m[0][j], v[0]), mul(m[1][j], v[1])), mul(m[2][j], v[2]));
        }
        r
    }
    /// `a·b`.
    #[target_feature(enable = "avx")]
    #[inline]
    fn mul_m(a: &M, b: &M) -> M {
        let mut r = [[_mm256_setzero_pd(); 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                r[i][j] = add(
                    add(mul(a[i][0], b[0][j]), mul(a[i][1], b[1][j])),
                    mul(a[i][2], b[2][j]),
                );
            }
        }
        r
    }
    /// `aᵀ·b`.
    #[target_feature(enable = "avx")]
    #[inline]
    fn tmul_m(a: &M, b: &M) -> M {
        let mut r = [[_mm256_setzero_pd(); 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                r[i][j] = add(
                    add(mul(a[0][i], b[0][j]), mul(a[1][i], b[1][j])),
                    mul(a[2][i], b[2][j]),
                );
            }
        }
        r
    }
    /// `J_l⁻¹·v = (v − ½ θ×v) + β θ×(θ×v)` (`sign` = −1), or `J_l⁻ᵀ·v` (`sign` = +1).
    #[target_feature(enable = "avx")]
    #[inline]
    fn jinv(theta: V, beta: X, v: V, transpose: bool) -> V {
        let tv = cross(theta, v);
        let ttv = cross(theta, tv);
        let half = scale(tv, splat(0.5));
        let first = if transpose { vadd(v, half) } else { vsub(v, half) };
        vadd(first, scale(ttv, beta))
    }

    /// Lane `l` of the wrench vectors `w` into `out[l]`.
    #[target_feature(enable = "avx")]
    #[inline]
    fn scatter(w: &[V; 4], out: &mut [[Vector; 4]; LANES]) {
        for (k, v) in w.iter().enumerate() {
            let (x, y, z) = (lanes(v[0]), lanes(v[1]), lanes(v[2]));
            for (l, o) in out.iter_mut().enumerate() {
                o[k] = Vector::new(x[l], y[l], z[l]);
            }
        }
    }

    /// `math::poly8`: Estrin's tree for `Σ c[k]·xᵏ`, k = 0..7.
    #[target_feature(enable = "avx")]
    #[inline]
    fn poly8(c: &[f64], x: X) -> X {
        let x2 = mul(x, x);
        let x4 = mul(x2, x2);
        let p01 = add(mul(x, splat(c[1])), splat(c[0]));
        let p23 = add(mul(x, splat(c[3])), splat(c[2]));
        let p45 = add(mul(x, splat(c[5])), splat(c[4]));
        let p67 = add(mul(x, splat(c[7])), splat(c[6]));
        let p03 = add(mul(x2, p23), p01);
        let p47 = add(mul(x2, p67), p45);
        add(mul(x4, p47), p03)
    }

    /// The bodies `index[l]`, lane by lane.
    struct Bodies {
        com: V,
        rot: M,
        linvel: V,
        angvel: V,
        local_com: V,
    }

    /// The bodies `$index[l]` of `$bodies` (`&[Flat]`), lane by lane: each body's six rows
    /// (one load each), transposed four bodies at a time into one vector per number. A macro so
    /// that it is expanded inside the kernels (a `#[target_feature]` function cannot be forced
    /// inline, and returning 21 vectors through memory costs as much as the loads).
    macro_rules! gather {
        ($bodies:expr, $index:expr) => {{
            let (bodies, index): (&[Flat], &[usize; LANES]) = ($bodies, $index);
            let f = [
                &bodies[index[0]],
                &bodies[index[1]],
                &bodies[index[2]],
                &bodies[index[3]],
            ];
            let rows = |k: usize| transpose([load(&f[0][k]), load(&f[1][k]), load(&f[2][k]), load(&f[3][k])]);
            let (x0, x1, x2, x3, x4, x5) = (rows(0), rows(1), rows(2), rows(3), rows(4), rows(5));
            Bodies {
                com: [x0[0], x0[1], x0[2]],
                rot: [
                    [x0[3], x1[0], x1[1]],
                    [x1[2], x1[3], x2[0]],
                    [x2[1], x2[2], x2[3]],
                ],
                linvel: [x3[0], x3[1], x3[2]],
                angvel: [x3[3], x4[0], x4[1]],
                local_com: [x4[2], x4[3], x5[0]],
            }
        }};
    }

    /// Rows `r[i]` of a 4×4 block → its columns.
    #[target_feature(enable = "avx")]
    #[inline]
    fn transpose(r: [X; 4]) -> [X; 4] {
        let t0 = _mm256_unpacklo_pd(r[0], r[1]);
        let t1 = _mm256_unpackhi_pd(r[0], r[1]);
        let t2 = _mm256_unpacklo_pd(r[2], r[3]);
        let t3 = _mm256_unpackhi_pd(r[2], r[3]);
        [
            _mm256_permute2f128_pd::<0x20>(t0, t2),
            _mm256_permute2f128_pd::<0x20>(t1, t3),
            _mm256_permute2f128_pd::<0x31>(t0, t2),
            _mm256_permute2f128_pd::<0x31>(t1, t3),
        ]
    }

    #[target_feature(enable = "avx")]
    #[inline]
    fn load3(x: &[L4; 3]) -> V {
        [load(&x[0]), load(&x[1]), load(&x[2])]
    }
    #[target_feature(enable = "avx")]
    #[inline]
    fn load33(x: &[[L4; 3]; 3]) -> M {
        [load3(&x[0]), load3(&x[1]), load3(&x[2])]
    }

    /// The batch's wrenches; see the module documentation for what it must match.
    #[target_feature(enable = "avx")]
    pub(super) fn kernel(b: &LaneBatch, bodies: &[Flat], out: &mut [[Vector; 4]; LANES]) {
        let (a, c) = (gather!(bodies, &b.slots.body_a), gather!(bodies, &b.slots.body_b));
        // Kinematics: frame origins, frame rotations, deflection.
        let arm_a = mul_v(&a.rot, vsub(load3(&b.translation_a), a.local_com));
        let arm_c = mul_v(&c.rot, vsub(load3(&b.translation_c), c.local_com));
        let origin_a = vadd(a.com, arm_a);
        let origin_c = vadd(c.com, arm_c);
        let (world_from_a, world_from_c) = match &b.rotations {
            Some([ra, rc]) => (mul_m(&a.rot, &load33(ra)), mul_m(&c.rot, &load33(rc))),
            None => (a.rot, c.rot),
        };
        let d = vsub(origin_c, origin_a);
        let pos = tmul_v(&world_from_a, d);
        // Rotation vector of R_AC, small-rotation branch: θ = Δ·2·(atan(u)/u)/p.
        let r = tmul_m(&world_from_a, &world_from_c);
        let tr = add(add(r[0][0], r[1][1]), r[2][2]);
        let one = splat(1.0);
        let p = add(tr, one);
        let delta = [
            sub(r[2][1], r[1][2]),
            sub(r[0][2], r[2][0]),
            sub(r[1][0], r[0][1]),
        ];
        let d2 = dot(delta, delta);
        let small = _mm256_and_pd(
            _mm256_cmp_pd::<_CMP_GT_OQ>(p, _mm256_setzero_pd()),
            _mm256_cmp_pd::<_CMP_LT_OQ>(mul(d2, splat(1.0 / SMALL_ROTATION_TAN2)), mul(p, p)),
        );
        let inv = div(one, p);
        let x = mul(mul(d2, inv), inv);
        let x4 = mul(mul(x, x), mul(x, x));
        let q = add(mul(mul(x4, x4), splat(ATAN_SERIES[8])), poly8(&ATAN_SERIES, x));
        let factor = _mm256_blendv_pd(splat(f64::NAN), mul(mul(q, splat(2.0)), inv), small);
        let theta = scale(delta, factor);
        // Rates.
        let vel_c = vadd(c.linvel, cross(c.angvel, arm_c));
        let vel_a = vadd(a.linvel, cross(a.angvel, arm_a));
        let pos_rate = tmul_v(&world_from_a, vsub(vsub(vel_c, vel_a), cross(a.angvel, d)));
        // β of J_l⁻¹: its series branch holds for every lane the atan branch accepted.
        let beta = poly8(&JINV_SERIES, dot(theta, theta));
        let theta_rate = jinv(
            theta,
            beta,
            tmul_v(&world_from_a, vsub(c.angvel, a.angvel)),
            false,
        );
        // Force law: f = f_p − K(δ − δ₀) − C·δ̇ (diagonal K, C).
        let delta = [pos[0], pos[1], pos[2], theta[0], theta[1], theta[2]];
        let rate = [
            pos_rate[0],
            pos_rate[1],
            pos_rate[2],
            theta_rate[0],
            theta_rate[1],
            theta_rate[2],
        ];
        let mut f = [_mm256_setzero_pd(); 6];
        for i in 0..6 {
            let e = add(delta[i], load(&b.neg_rest[i]));
            f[i] = sub(
                sub(load(&b.preload[i]), mul(e, load(&b.k[i]))),
                mul(rate[i], load(&b.c[i])),
            );
        }
        // Wrenches on the bodies.
        let force_on_c = mul_v(&world_from_a, [f[0], f[1], f[2]]);
        let couple = mul_v(&world_from_a, jinv(theta, beta, [f[3], f[4], f[5]], true));
        let torque_c = vadd(cross(arm_c, force_on_c), couple);
        let torque_a = vneg(vadd(cross(vadd(arm_a, d), force_on_c), couple));
        let w = [vneg(force_on_c), torque_a, force_on_c, torque_c];
        scatter(&w, out);
    }

    /// The spring batch's wrenches: `LinearSpring::generic_wrench`, operation for operation.
    #[target_feature(enable = "avx")]
    pub(super) fn spring_kernel(b: &super::SpringBatch, bodies: &[Flat], out: &mut [[Vector; 4]; LANES]) {
        let (a, c) = (gather!(bodies, &b.slots.body_a), gather!(bodies, &b.slots.body_b));
        let p = vadd(a.com, mul_v(&a.rot, vsub(load3(&b.point_a), a.local_com)));
        let q = vadd(c.com, mul_v(&c.rot, vsub(load3(&b.point_b), c.local_com)));
        let d = vsub(q, p);
        let l2 = dot(d, d);
        let long =
            _mm256_cmp_pd::<_CMP_GE_OQ>(l2, splat(super::MIN_SPRING_LENGTH * super::MIN_SPRING_LENGTH));
        let l = _mm256_sqrt_pd(l2);
        let u = scale(d, _mm256_blendv_pd(splat(f64::NAN), div(splat(1.0), l), long));
        let (arm_a, arm_b) = (vsub(p, a.com), vsub(q, c.com));
        let vp = vadd(a.linvel, cross(a.angvel, arm_a));
        let vq = vadd(c.linvel, cross(c.angvel, arm_b));
        let rate = dot(u, vsub(vq, vp));
        let tension = add(
            mul(add(l, load(&b.neg_free_length)), load(&b.stiffness)),
            mul(rate, load(&b.damping)),
        );
        let f_a = scale(u, tension);
        let w = [f_a, cross(arm_a, f_a), vneg(f_a), cross(arm_b, vneg(f_a))];
        scatter(&w, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::element::{BodyState, ForceElement};
    use crate::testing::Rng;
    use crate::{BushingBuilder, Wrench};
    use nalgebra::Matrix6;
    use rapier3d_f64::math::{Pose, Rotation};

    /// Run `batch` and compare each lane with `elements[l].wrench` on the bodies `pairs[l]`:
    /// a finite lane must equal it exactly. Per lane, whether it was finite.
    ///
    /// The callers are ignored (with a reason `cargo test` prints) unless `build.rs` found AVX
    /// on the build host; here the kernel must therefore run, and a CPU without AVX after all
    /// (tests built on one machine and run on another, or `--include-ignored`) is a failure,
    /// never a silent pass.
    fn compare<B: Batch, E: ForceElement>(
        batch: &B,
        elements: &[E],
        pairs: &[(usize, usize)],
        bodies: &[BodyState],
        flats: &[Flat],
    ) -> Vec<bool> {
        let mut w = [[Vector::ZERO; 4]; LANES];
        assert!(
            batch.wrenches(flats, &mut w),
            "this CPU has no AVX, so the batched kernel cannot be tested here (built with \
             bushkit_host_avx = {}; run without --include-ignored on a CPU without AVX)",
            cfg!(bushkit_host_avx)
        );
        let finite = elements
            .iter()
            .zip(pairs)
            .zip(&w)
            .enumerate()
            .map(|(l, ((e, &(a, b)), w))| {
                let s = e.wrench(&bodies[a], &bodies[b]);
                let lane = [
                    Wrench {
                        force: w[0],
                        torque: w[1],
                    },
                    Wrench {
                        force: w[2],
                        torque: w[3],
                    },
                ];
                let finite = lane.iter().all(Wrench::is_finite);
                if finite {
                    assert_eq!(lane, [s.on_a, s.on_b], "lane {l}");
                }
                finite
            });
        finite.collect()
    }

    fn random_bushing(rng: &mut Rng, rotated: bool) -> Bushing {
        let pose = |rng: &mut Rng| {
            let r = if rotated { rng.rot(0.1) } else { Rotation::IDENTITY };
            Pose::from_parts(rng.vec(0.1), r)
        };
        let d = |rng: &mut Rng, s: f64| {
            Matrix6::from_fn(|i, j| if i == j { (rng.uniform() + 1.5) * s } else { 0.0 })
        };
        BushingBuilder::new(None, None)
            .frame_a(pose(rng))
            .frame_c(pose(rng))
            .stiffness(d(rng, 1e4))
            .damping(d(rng, 10.0))
            .preload(std::array::from_fn(|_| rng.uniform()))
            .rest_offset(std::array::from_fn(|_| rng.uniform() * 0.01))
            .build()
            .expect("valid bushing")
    }

    fn random_state(rng: &mut Rng, max_angle: f64) -> BodyState {
        BodyState {
            world_from_body: Pose::from_parts(rng.vec(0.01), rng.rot(max_angle)),
            local_com: rng.vec(0.02),
            linvel: rng.vec(1.0),
            angvel: rng.vec(2.0),
        }
    }

    /// Every lane equals the scalar wrench bit for bit (small rotations), and lanes beyond
    /// the small-rotation branch come out non-finite (so the caller redoes them in f64).
    #[test]
    #[cfg_attr(not(bushkit_host_avx), ignore = "SKIPPED: this CPU has no AVX")]
    fn batch_matches_scalar_bitwise() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let (mut exact, mut flagged) = (0, 0);
        for round in 0..500 {
            let rotated = round % 2 == 1;
            let max_angle = if round % 5 == 0 { 3.0 } else { 0.1 };
            let bodies: Vec<BodyState> = (0..5).map(|_| random_state(&mut rng, max_angle)).collect();
            let generic: Vec<Flat> = bodies
                .iter()
                .map(|b| flat(&GenericState::from_state(b)))
                .collect();
            let n = 1 + round % LANES;
            let bushings: Vec<Bushing> = (0..n).map(|_| random_bushing(&mut rng, rotated)).collect();
            let items: Vec<_> = bushings
                .iter()
                .enumerate()
                .map(|(l, b)| (b.lane_terms().expect("diagonal"), l, l % 5, (l + 1 + round) % 5))
                .collect();
            let pairs: Vec<_> = items.iter().map(|it| (it.2, it.3)).collect();
            let finite = compare(&LaneBatch::new(&items), &bushings, &pairs, &bodies, &generic);
            exact += finite.iter().filter(|f| **f).count();
            flagged += finite.iter().filter(|f| !**f).count();
        }
        // Both kinds occurred, and most lanes are exact.
        assert!(
            exact > 3 * flagged && flagged > 10,
            "exact {exact}, flagged {flagged}"
        );
    }

    /// The same for point springs; a spring of zero length comes out non-finite.
    #[test]
    #[cfg_attr(not(bushkit_host_avx), ignore = "SKIPPED: this CPU has no AVX")]
    fn spring_batch_matches_scalar_bitwise() {
        use crate::LinearSpringBuilder;
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        let (mut exact, mut flagged) = (0, 0);
        for round in 0..300 {
            let bodies: Vec<BodyState> = (0..5).map(|_| random_state(&mut rng, 1.0)).collect();
            let generic: Vec<Flat> = bodies
                .iter()
                .map(|b| flat(&GenericState::from_state(b)))
                .collect();
            let n = 1 + round % LANES;
            // Round 7k, lane 0: both ends at the same point of the same body (zero length).
            let degenerate = |l: usize| round % 7 == 0 && l == 0;
            let springs: Vec<LinearSpring> = (0..n)
                .map(|l| {
                    let pa = rng.vec(0.1);
                    let pb = if degenerate(l) { pa } else { rng.vec(0.1) };
                    LinearSpringBuilder::new(None, None)
                        .point_a(pa)
                        .point_b(pb)
                        .stiffness((rng.uniform() + 1.5) * 1e3)
                        .damping((rng.uniform() + 1.5) * 5.0)
                        .free_length((rng.uniform() + 1.0) * 0.05)
                        .build()
                        .expect("valid spring")
                })
                .collect();
            let items: Vec<_> = springs
                .iter()
                .enumerate()
                .map(|(l, s)| {
                    let (a, b) = if degenerate(l) {
                        (0, 0)
                    } else {
                        (l % 5, (l + 1 + round) % 5)
                    };
                    (s, l, a, b)
                })
                .collect();
            let pairs: Vec<_> = items.iter().map(|it| (it.2, it.3)).collect();
            let finite = compare(&SpringBatch::new(&items), &springs, &pairs, &bodies, &generic);
            for (l, f) in finite.iter().enumerate() {
                assert!(*f || degenerate(l), "round {round} lane {l} flagged");
            }
            exact += finite.iter().filter(|f| **f).count();
            flagged += finite.iter().filter(|f| !**f).count();
        }
        assert!(exact > 500 && flagged > 10, "exact {exact}, flagged {flagged}");
    }
}
