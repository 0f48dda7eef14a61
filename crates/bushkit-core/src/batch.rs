//! Bushings and point springs evaluated four at a time in SIMD lanes (ADR 0004, ADR 0007).
//!
//! [`World::apply_forces`](crate::World::apply_forces) spends most of its time in elements. On
//! x86-64, bushings with diagonal K and C ([`LaneBatch`]) and point springs ([`SpringBatch`]) are
//! evaluated [`LANES`] at a time by [`Batch::wrenches`], with one of two kernels written once
//! (the `kernels!` macro) over two lane types: 256-bit AVX registers (four lanes in one) or
//! 128-bit SSE2 registers (two pairs of lanes; SSE2 is part of x86-64). Both are transcriptions
//! of the scalar `f64` evaluation (`bushing/mod.rs`: `kinematics` and `bushing_wrench`;
//! `spring.rs`: `generic_wrench`) that perform the same IEEE operations in the same order (no
//! fused multiply-add), so that every lane is bit-identical to
//! [`ForceElement::wrench`](crate::ForceElement::wrench) with either kernel — the tests
//! `batch_matches_scalar_bitwise` and `spring_batch_matches_scalar_bitwise` assert it for each
//! kernel on random states, frames and parameters. The scalar code stays the one source of the
//! physics (its dual-number evaluation gives the Jacobians); a change there must be repeated
//! here, and the tests fail until it is.
//!
//! Which kernel runs is chosen once per process ([`kernel`]): the one the environment variable
//! `BUSHKIT_KERNEL` names (`avx`, `sse2` or `scalar`; an unknown name or an unavailable kernel
//! is ignored), else the faster of the two in a one-time calibration (about 0.3 ms) on
//! synthetic bushings — on CPUs that split 256-bit operations in two, SSE2 can win (issue 18).
//! [`select_kernel`] changes it at run time. Results are the same bits whichever runs.
//!
//! The bushing kernel evaluates only the small-rotation branch of the rotation logarithm
//! (|θ| < 0.2487 rad, where the scalar code sums a series instead of calling `atan2`), and the
//! spring kernel only springs longer than `LinearSpring`'s minimum length. Other lanes come out
//! NaN and the caller evaluates them in `f64`. Off x86-64, with `BUSHKIT_KERNEL=scalar`, and for
//! bushings with a full K or C, everything runs in `f64`.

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

/// A way to evaluate batches.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kernel {
    /// One element at a time in `f64` (no batching).
    Scalar,
    /// Four lanes as two pairs of 128-bit SSE2 registers (every x86-64 CPU).
    Sse2,
    /// Four lanes in one 256-bit AVX register (x86-64 CPUs with AVX, detected at run time).
    Avx,
}

impl Kernel {
    /// Lower-case name (`scalar`, `sse2`, `avx`), as `BUSHKIT_KERNEL` takes it.
    pub fn label(self) -> &'static str {
        match self {
            Kernel::Scalar => "scalar",
            Kernel::Sse2 => "sse2",
            Kernel::Avx => "avx",
        }
    }

    /// Parse a [`Kernel::label`] (case-insensitive).
    pub fn parse(s: &str) -> Option<Kernel> {
        [Kernel::Scalar, Kernel::Sse2, Kernel::Avx]
            .into_iter()
            .find(|k| k.label().eq_ignore_ascii_case(s.trim()))
    }

    /// Whether this CPU can run it.
    pub fn available(self) -> bool {
        match self {
            Kernel::Scalar => true,
            #[cfg(target_arch = "x86_64")]
            Kernel::Sse2 => true,
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx => std::arch::is_x86_feature_detected!("avx"),
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }
}

/// What the one-time calibration measured and chose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelCalibration {
    /// Fastest time of one bushing batch (four lanes) with the SSE2 kernel \[ns\] (`None` off
    /// x86-64).
    pub sse2_ns: Option<f64>,
    /// The same with the AVX kernel \[ns\] (`None` without AVX).
    pub avx_ns: Option<f64>,
    /// The kernel chosen: `BUSHKIT_KERNEL`'s if it names an available one, else the faster.
    pub chosen: Kernel,
    /// Whether `BUSHKIT_KERNEL` made the choice.
    pub from_environment: bool,
}

/// 0: no override; else `1 + Kernel as u8` (set by [`select_kernel`]).
static OVERRIDE: std::sync::atomic::AtomicU8 = std::sync::atomic::AtomicU8::new(0);
static CALIBRATION: std::sync::OnceLock<KernelCalibration> = std::sync::OnceLock::new();

/// The calibration (run on first use: timing both kernels on synthetic bushings, about 0.3 ms).
pub fn kernel_calibration() -> KernelCalibration {
    *CALIBRATION.get_or_init(calibrate)
}

/// The kernel batches run with now: the last [`select_kernel`], else the calibration's choice.
pub fn kernel() -> Kernel {
    match OVERRIDE.load(std::sync::atomic::Ordering::Relaxed) {
        1 => Kernel::Scalar,
        2 => Kernel::Sse2,
        3 => Kernel::Avx,
        _ => kernel_calibration().chosen,
    }
}

/// Run batches with `k` from now on (all threads); `false` (nothing changed) if this CPU cannot
/// run it. Results do not depend on the kernel (same bits); this is for measurements and tests.
pub fn select_kernel(k: Kernel) -> bool {
    if !k.available() {
        return false;
    }
    OVERRIDE.store(1 + k as u8, std::sync::atomic::Ordering::Relaxed);
    true
}

fn calibrate() -> KernelCalibration {
    let env = std::env::var("BUSHKIT_KERNEL")
        .ok()
        .and_then(|s| Kernel::parse(&s))
        .filter(|k| k.available());
    let (sse2_ns, avx_ns) = time_kernels();
    let chosen = env.unwrap_or(match (sse2_ns, avx_ns) {
        (Some(s), Some(a)) if a <= s => Kernel::Avx,
        (Some(_), _) => Kernel::Sse2,
        (None, Some(_)) => Kernel::Avx,
        (None, None) => Kernel::Scalar,
    });
    KernelCalibration {
        sse2_ns,
        avx_ns,
        chosen,
        from_environment: env.is_some(),
    }
}

/// Fastest time per bushing batch of each available kernel, interleaved (so that a loaded
/// machine slows both alike) on four rotated, moving bodies and four bushings.
#[cfg(target_arch = "x86_64")]
fn time_kernels() -> (Option<f64>, Option<f64>) {
    use std::time::Instant;
    let bodies: Vec<Flat> = (0..5)
        .map(|i| {
            let t = 0.01 * i as f64;
            let (c, s) = (t.cos(), t.sin());
            flat(&GenericState {
                com: V3([0.1 * t, 0.3 * t, -0.2 * t]),
                rot: M3([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]),
                linvel: V3([0.1, -0.2, 0.3]),
                angvel: V3([0.5 * t, 0.2, -0.1]),
                local_com: Vector::new(0.01, 0.02, 0.0),
            })
        })
        .collect();
    let terms = |i: usize| LaneTerms {
        translation_a: Vector::new(0.0, 0.01 * i as f64, 0.0),
        translation_c: Vector::new(0.0, -0.01, 0.0),
        rotations: [None, None],
        k: [1e5, 2e5, 1e5, 2e3, 2e3, 2e3],
        c: [200.0, 200.0, 200.0, 2.0, 2.0, 2.0],
        preload: [0.0; 6],
        rest_offset: [0.0; 6],
    };
    let items: Vec<_> = (0..LANES).map(|i| (terms(i), i, i, i + 1)).collect();
    let batch = LaneBatch::new(&items);
    let mut out = [[Vector::ZERO; 4]; LANES];
    const REPEAT: u32 = 64;
    let mut best = [f64::INFINITY; 2];
    let avx = Kernel::Avx.available();
    for _ in 0..8 {
        for (slot, k) in [(0, Kernel::Sse2), (1, Kernel::Avx)] {
            if k == Kernel::Avx && !avx {
                continue;
            }
            let t = Instant::now();
            for _ in 0..REPEAT {
                batch.wrenches_with(k, std::hint::black_box(&bodies), &mut out);
            }
            best[slot] = best[slot].min(t.elapsed().as_secs_f64() * 1e9 / f64::from(REPEAT));
        }
    }
    (Some(best[0]), avx.then_some(best[1]))
}

#[cfg(not(target_arch = "x86_64"))]
fn time_kernels() -> (Option<f64>, Option<f64>) {
    (None, None)
}

/// A batch of up to [`LANES`] elements of one kind.
pub(crate) trait Batch: Sized {
    /// Its elements and bodies.
    fn slots(&self) -> &Slots;
    /// The AVX kernel that evaluates it.
    #[cfg(target_arch = "x86_64")]
    const AVX: unsafe fn(&Self, &[Flat], &mut Out) -> Finite;
    /// The SSE2 kernel that evaluates it.
    #[cfg(target_arch = "x86_64")]
    const SSE2: unsafe fn(&Self, &[Flat], &mut Out) -> Finite;
    /// Every lane's `[F_a, τ_a, F_b, τ_b]` (world axes, torques about the centres of mass) into
    /// `out`, given the states of all bodies (`bodies[i]` is the body with index `i`), with the
    /// selected [`kernel`], and per lane whether the sum of its four vectors is finite in every
    /// component (the scalar path's finiteness test, `(F_a + τ_a + F_b + τ_b).is_finite()`);
    /// `None` (nothing written) for [`Kernel::Scalar`].
    fn wrenches(&self, bodies: &[Flat], out: &mut Out) -> Option<Finite> {
        self.wrenches_with(kernel(), bodies, out)
    }
    /// The same with kernel `k`; `None` (nothing written) for [`Kernel::Scalar`] or a kernel
    /// this CPU cannot run.
    fn wrenches_with(&self, k: Kernel, bodies: &[Flat], out: &mut Out) -> Option<Finite> {
        #[cfg(target_arch = "x86_64")]
        {
            let run = match k {
                Kernel::Avx if std::arch::is_x86_feature_detected!("avx") => Some(Self::AVX),
                Kernel::Sse2 => Some(Self::SSE2),
                _ => None,
            };
            if let Some(run) = run {
                // SAFETY: the kernels are `#[target_feature(enable = "avx")]` or
                // `#[target_feature(enable = "sse2")]` functions, whose only requirement is that
                // the CPU supports the feature: AVX was detected just above, SSE2 is part of
                // x86-64. This is the workspace's only `unsafe` (ADR 0004).
                #[allow(unsafe_code)]
                let finite = unsafe { run(self, bodies, out) };
                return Some(finite);
            }
        }
        let _ = (k, bodies, out);
        None
    }
}

/// The output of a kernel: `[F_a, τ_a, F_b, τ_b]` per lane.
type Out = [[Vector; 4]; LANES];
/// Per lane, whether the kernel's wrench passed the finiteness test (see [`Batch::wrenches`]).
pub(crate) type Finite = [bool; LANES];

impl Batch for LaneBatch {
    fn slots(&self) -> &Slots {
        &self.slots
    }
    #[cfg(target_arch = "x86_64")]
    const AVX: unsafe fn(&Self, &[Flat], &mut Out) -> Finite = avx::kernel;
    #[cfg(target_arch = "x86_64")]
    const SSE2: unsafe fn(&Self, &[Flat], &mut Out) -> Finite = sse2::kernel;
}

/// A lane whose spring is shorter than `LinearSpring`'s minimum length comes out NaN.
impl Batch for SpringBatch {
    fn slots(&self) -> &Slots {
        &self.slots
    }
    #[cfg(target_arch = "x86_64")]
    const AVX: unsafe fn(&Self, &[Flat], &mut Out) -> Finite = avx::spring_kernel;
    #[cfg(target_arch = "x86_64")]
    const SSE2: unsafe fn(&Self, &[Flat], &mut Out) -> Finite = sse2::spring_kernel;
}

/// Four values, one per lane.
type L4 = [f64; LANES];

/// A body's state as the kernels read it, in six rows of four (one load each): first what the
/// kinematics need — centre of mass, local centre of mass, rotation (row-major), one zero —
/// then the velocities — velocity, angular velocity, two zeros — so that a kernel transposes
/// each group just before it uses it.
pub(crate) type Flat = [[f64; 4]; 6];

/// A state back from its [`Flat`] (the same numbers).
#[inline]
pub(crate) fn unflat(f: &Flat) -> GenericState<f64> {
    GenericState {
        com: V3([f[0][0], f[0][1], f[0][2]]),
        rot: M3([
            [f[1][2], f[1][3], f[2][0]],
            [f[2][1], f[2][2], f[2][3]],
            [f[3][0], f[3][1], f[3][2]],
        ]),
        linvel: V3([f[4][0], f[4][1], f[4][2]]),
        angvel: V3([f[4][3], f[5][0], f[5][1]]),
        local_com: Vector::new(f[0][3], f[1][0], f[1][1]),
    }
}

/// [`Flat`] of a state.
#[inline]
pub(crate) fn flat(g: &GenericState<f64>) -> Flat {
    let (c, r, v, w, l) = (&g.com.0, &g.rot.0, &g.linvel.0, &g.angvel.0, g.local_com);
    [
        [c[0], c[1], c[2], l.x],
        [l.y, l.z, r[0][0], r[0][1]],
        [r[0][2], r[1][0], r[1][1], r[1][2]],
        [r[2][0], r[2][1], r[2][2], 0.0],
        [v[0], v[1], v[2], w[0]],
        [w[1], w[2], 0.0, 0.0],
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

    /// True if batches run in a SIMD kernel (the selected [`kernel`] is not scalar).
    pub fn available() -> bool {
        kernel() != Kernel::Scalar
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

/// The bodies `$index[l]` of `$bodies` (`&[Flat]`), lane by lane: the rows `$rows` of each
/// body's [`Flat`], transposed four bodies at a time into one lane vector per number by the
/// expanding module's `transpose`. A macro so that it is expanded inside the kernels (a
/// `#[target_feature]` function cannot be forced inline, and returning the vectors through
/// memory costs as much as the loads). `gather!(pose …)` gives `(com, rot, local_com)`,
/// `gather!(velocity …)` `(linvel, angvel)`: a kernel transposes the velocities only where it
/// needs them, so that they are not held (spilled) through the kinematics.
#[cfg(target_arch = "x86_64")]
macro_rules! gather {
    (@rows $bodies:expr, $index:expr, $k:expr) => {{
        let (bodies, index): (&[Flat], &[usize; LANES]) = ($bodies, $index);
        let k: usize = $k;
        transpose([
            &bodies[index[0]][k],
            &bodies[index[1]][k],
            &bodies[index[2]][k],
            &bodies[index[3]][k],
        ])
    }};
    (pose $bodies:expr, $index:expr) => {{
        let x0 = gather!(@rows $bodies, $index, 0);
        let x1 = gather!(@rows $bodies, $index, 1);
        let x2 = gather!(@rows $bodies, $index, 2);
        let x3 = gather!(@rows $bodies, $index, 3);
        let com: V = [x0[0], x0[1], x0[2]];
        let rot: M = [
            [x1[2], x1[3], x2[0]],
            [x2[1], x2[2], x2[3]],
            [x3[0], x3[1], x3[2]],
        ];
        let local_com: V = [x0[3], x1[0], x1[1]];
        (com, rot, local_com)
    }};
    (velocity $bodies:expr, $index:expr) => {{
        let x4 = gather!(@rows $bodies, $index, 4);
        let x5 = gather!(@rows $bodies, $index, 5);
        let linvel: V = [x4[0], x4[1], x4[2]];
        let angvel: V = [x4[3], x5[0], x5[1]];
        (linvel, angvel)
    }};
}

/// The kernels, written once over the lane operations of the module that expands them (`X`,
/// `add`, `sub`, `mul`, `div`, `neg`, `splat`, `zero`, `load`, `lanes`, `gt`, `lt`, `ge`,
/// `and`, `select`, `sqrt`, `transpose`), with the attributes `$attr` on every function (the
/// AVX module's `#[target_feature(enable = "avx")]`). Each operation is one IEEE operation per
/// lane, so the modules' results are the same bits.
#[cfg(target_arch = "x86_64")]
macro_rules! kernels {
    ($(#[$attr:meta])*) => {
        type V = [X; 3];
        type M = [[X; 3]; 3];

        $(#[$attr])*
        fn vadd(a: V, b: V) -> V {
            [add(a[0], b[0]), add(a[1], b[1]), add(a[2], b[2])]
        }
        $(#[$attr])*
        fn vsub(a: V, b: V) -> V {
            [sub(a[0], b[0]), sub(a[1], b[1]), sub(a[2], b[2])]
        }
        $(#[$attr])*
        fn vneg(a: V) -> V {
            [neg(a[0]), neg(a[1]), neg(a[2])]
        }
        $(#[$attr])*
        fn scale(a: V, s: X) -> V {
            [mul(a[0], s), mul(a[1], s), mul(a[2], s)]
        }
        $(#[$attr])*
        fn dot(a: V, b: V) -> X {
            add(add(mul(a[0], b[0]), mul(a[1], b[1])), mul(a[2], b[2]))
        }
        $(#[$attr])*
        fn cross(a: V, b: V) -> V {
            [
                sub(mul(a[1], b[2]), mul(a[2], b[1])),
                sub(mul(a[2], b[0]), mul(a[0], b[2])),
                sub(mul(a[0], b[1]), mul(a[1], b[0])),
            ]
        }
        /// `m·v`.
        $(#[$attr])*
        fn mul_v(m: &M, v: V) -> V {
            let mut r = [zero(); 3];
            for i in 0..3 {
                r[i] = add(add(mul(m[i][0], v[0]), mul(m[i][1], v[1])), mul(m[i][2], v[2]));
            }
            r
        }
        /// `mᵀ·v`.
        $(#[$attr])*
        fn tmul_v(m: &M, v: V) -> V {
            let mut r = [zero(); 3];
            for j in 0..3 {
                r[j] = add(add(mul(m[0][j], v[0]), mul(m[1][j], v[1])), mul(m[2][j], v[2]));
            }
            r
        }
        /// `a·b`.
        $(#[$attr])*
        fn mul_m(a: &M, b: &M) -> M {
            let mut r = [[zero(); 3]; 3];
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
        $(#[$attr])*
        fn tmul_m(a: &M, b: &M) -> M {
            let mut r = [[zero(); 3]; 3];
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
        /// `J_l⁻¹·v = (v − ½ θ×v) + β θ×(θ×v)`, or `J_l⁻ᵀ·v` (`transpose`: `+ ½ θ×v`).
        $(#[$attr])*
        fn jinv(theta: V, beta: X, v: V, transpose: bool) -> V {
            let tv = cross(theta, v);
            let ttv = cross(theta, tv);
            let half = scale(tv, splat(0.5));
            let first = if transpose { vadd(v, half) } else { vsub(v, half) };
            vadd(first, scale(ttv, beta))
        }

        /// Lane `l` of the wrench vectors `w` into `out[l]`; per lane, whether
        /// `w[0] + w[1] + w[2] + w[3]` (summed in that order, as the scalar path's
        /// `is_finite4` does) is finite in every component.
        $(#[$attr])*
        fn scatter(w: &[V; 4], out: &mut [[Vector; 4]; LANES]) -> [bool; LANES] {
            for (k, v) in w.iter().enumerate() {
                let (x, y, z) = (lanes(v[0]), lanes(v[1]), lanes(v[2]));
                for (l, o) in out.iter_mut().enumerate() {
                    o[k] = Vector::new(x[l], y[l], z[l]);
                }
            }
            let s0 = add(add(add(w[0][0], w[1][0]), w[2][0]), w[3][0]);
            let s1 = add(add(add(w[0][1], w[1][1]), w[2][1]), w[3][1]);
            let s2 = add(add(add(w[0][2], w[1][2]), w[2][2]), w[3][2]);
            // s − s is +0 for a finite s and NaN for ±∞ or NaN (which fails every comparison).
            let finite = and(
                and(ge(sub(s0, s0), zero()), ge(sub(s1, s1), zero())),
                ge(sub(s2, s2), zero()),
            );
            lanes(finite).map(|m| m.to_bits() != 0)
        }

        /// `math::poly8`: Estrin's tree for `Σ c[k]·xᵏ`, k = 0..7.
        $(#[$attr])*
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

        $(#[$attr])*
        fn load3(x: &[L4; 3]) -> V {
            [load(&x[0]), load(&x[1]), load(&x[2])]
        }
        $(#[$attr])*
        fn load33(x: &[[L4; 3]; 3]) -> M {
            [load3(&x[0]), load3(&x[1]), load3(&x[2])]
        }

        /// The batch's wrenches; see the module documentation for what it must match.
        $(#[$attr])*
        pub(super) fn kernel(b: &LaneBatch, bodies: &[Flat], out: &mut [[Vector; 4]; LANES]) -> [bool; LANES] {
            let (ia, ic) = (&b.slots.body_a, &b.slots.body_b);
            // Kinematics: frame origins, frame rotations, deflection.
            let (com_a, rot_a, local_com_a) = gather!(pose bodies, ia);
            let arm_a = mul_v(&rot_a, vsub(load3(&b.translation_a), local_com_a));
            let (com_c, rot_c, local_com_c) = gather!(pose bodies, ic);
            let arm_c = mul_v(&rot_c, vsub(load3(&b.translation_c), local_com_c));
            let origin_a = vadd(com_a, arm_a);
            let origin_c = vadd(com_c, arm_c);
            let (world_from_a, world_from_c) = match &b.rotations {
                Some([ra, rc]) => (mul_m(&rot_a, &load33(ra)), mul_m(&rot_c, &load33(rc))),
                None => (rot_a, rot_c),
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
            let small = and(
                gt(p, zero()),
                lt(mul(d2, splat(1.0 / SMALL_ROTATION_TAN2)), mul(p, p)),
            );
            let inv = div(one, p);
            let x = mul(mul(d2, inv), inv);
            let x4 = mul(mul(x, x), mul(x, x));
            let q = add(mul(mul(x4, x4), splat(ATAN_SERIES[8])), poly8(&ATAN_SERIES, x));
            let factor = select(small, mul(mul(q, splat(2.0)), inv), splat(f64::NAN));
            let theta = scale(delta, factor);
            // Rates (the velocities are transposed only now).
            let (linvel_c, angvel_c) = gather!(velocity bodies, ic);
            let (linvel_a, angvel_a) = gather!(velocity bodies, ia);
            let vel_c = vadd(linvel_c, cross(angvel_c, arm_c));
            let vel_a = vadd(linvel_a, cross(angvel_a, arm_a));
            let pos_rate = tmul_v(&world_from_a, vsub(vsub(vel_c, vel_a), cross(angvel_a, d)));
            // β of J_l⁻¹: its series branch holds for every lane the atan branch accepted.
            let beta = poly8(&JINV_SERIES, dot(theta, theta));
            let theta_rate = jinv(
                theta,
                beta,
                tmul_v(&world_from_a, vsub(angvel_c, angvel_a)),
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
            let mut f = [zero(); 6];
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
            scatter(&w, out)
        }

        /// The spring batch's wrenches: `LinearSpring::generic_wrench`, operation for operation.
        $(#[$attr])*
        pub(super) fn spring_kernel(b: &SpringBatch, bodies: &[Flat], out: &mut [[Vector; 4]; LANES]) -> [bool; LANES] {
            let (ia, ic) = (&b.slots.body_a, &b.slots.body_b);
            let (com_a, rot_a, local_com_a) = gather!(pose bodies, ia);
            let p = vadd(com_a, mul_v(&rot_a, vsub(load3(&b.point_a), local_com_a)));
            let (com_c, rot_c, local_com_c) = gather!(pose bodies, ic);
            let q = vadd(com_c, mul_v(&rot_c, vsub(load3(&b.point_b), local_com_c)));
            let d = vsub(q, p);
            let l2 = dot(d, d);
            let long = ge(l2, splat(MIN_SPRING_LENGTH * MIN_SPRING_LENGTH));
            let l = sqrt(l2);
            let u = scale(d, select(long, div(splat(1.0), l), splat(f64::NAN)));
            let (arm_a, arm_b) = (vsub(p, com_a), vsub(q, com_c));
            let (linvel_a, angvel_a) = gather!(velocity bodies, ia);
            let (linvel_c, angvel_c) = gather!(velocity bodies, ic);
            let vp = vadd(linvel_a, cross(angvel_a, arm_a));
            let vq = vadd(linvel_c, cross(angvel_c, arm_b));
            let rate = dot(u, vsub(vq, vp));
            let tension = add(
                mul(add(l, load(&b.neg_free_length)), load(&b.stiffness)),
                mul(rate, load(&b.damping)),
            );
            let f_a = scale(u, tension);
            let w = [f_a, cross(arm_a, f_a), vneg(f_a), cross(arm_b, vneg(f_a))];
            scatter(&w, out)
        }
    };
}

#[cfg(target_arch = "x86_64")]
mod avx {
    //! The kernels in 256-bit AVX intrinsics, one register per number of four lanes. Every
    //! function carries `#[target_feature(enable = "avx")]`, which makes the intrinsics safe to
    //! call; none of them enables FMA.
    use std::arch::x86_64::*;

    use rapier3d_f64::math::Vector;

    use super::{Flat, L4, LANES, LaneBatch, MIN_SPRING_LENGTH, SpringBatch};
    use crate::math::{ATAN_SERIES, JINV_SERIES, SMALL_ROTATION_TAN2};

    type X = __m256d;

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
    fn zero() -> X {
        _mm256_setzero_pd()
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
    /// All ones where `a > b` (false for NaN), else zero.
    #[target_feature(enable = "avx")]
    #[inline]
    fn gt(a: X, b: X) -> X {
        _mm256_cmp_pd::<_CMP_GT_OQ>(a, b)
    }
    /// All ones where `a < b` (false for NaN), else zero.
    #[target_feature(enable = "avx")]
    #[inline]
    fn lt(a: X, b: X) -> X {
        _mm256_cmp_pd::<_CMP_LT_OQ>(a, b)
    }
    /// All ones where `a ≥ b` (false for NaN), else zero.
    #[target_feature(enable = "avx")]
    #[inline]
    fn ge(a: X, b: X) -> X {
        _mm256_cmp_pd::<_CMP_GE_OQ>(a, b)
    }
    #[target_feature(enable = "avx")]
    #[inline]
    fn and(a: X, b: X) -> X {
        _mm256_and_pd(a, b)
    }
    /// `if_true` where `mask` (a comparison's result) is set, else `if_false`, bits unchanged.
    #[target_feature(enable = "avx")]
    #[inline]
    fn select(mask: X, if_true: X, if_false: X) -> X {
        _mm256_blendv_pd(if_false, if_true, mask)
    }
    /// Correctly rounded, as `f64::sqrt`.
    #[target_feature(enable = "avx")]
    #[inline]
    fn sqrt(a: X) -> X {
        _mm256_sqrt_pd(a)
    }
    /// Four rows `r[i]` of a 4×4 block → its columns.
    #[target_feature(enable = "avx")]
    #[inline]
    fn transpose(r: [&L4; 4]) -> [X; 4] {
        let r = [load(r[0]), load(r[1]), load(r[2]), load(r[3])];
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

    kernels!(#[target_feature(enable = "avx")] #[inline]);
}

#[cfg(target_arch = "x86_64")]
mod sse2 {
    //! The same kernels in 128-bit SSE2 intrinsics: each number of four lanes is a pair of
    //! registers (lanes 0–1, 2–3), every operation done on both halves. SSE2 is part of x86-64;
    //! the functions still carry `#[target_feature(enable = "sse2")]`, so that the intrinsics
    //! are safe to call in them. On CPUs that split a 256-bit operation into two 128-bit ones
    //! (issue 18) this variant can be the faster.
    use std::arch::x86_64::*;

    use rapier3d_f64::math::Vector;

    use super::{Flat, L4, LANES, LaneBatch, MIN_SPRING_LENGTH, SpringBatch};
    use crate::math::{ATAN_SERIES, JINV_SERIES, SMALL_ROTATION_TAN2};

    /// Lanes 0–1 and 2–3.
    #[derive(Clone, Copy)]
    struct X([__m128d; 2]);

    /// `fn $name(a: X, b: X) -> X` applying `$op` to both halves.
    macro_rules! binary {
        ($($(#[$doc:meta])* $name:ident = $op:ident;)*) => {$(
            $(#[$doc])*
            #[target_feature(enable = "sse2")]
            #[inline]
            fn $name(a: X, b: X) -> X {
                X([$op(a.0[0], b.0[0]), $op(a.0[1], b.0[1])])
            }
        )*};
    }

    binary! {
        add = _mm_add_pd;
        sub = _mm_sub_pd;
        mul = _mm_mul_pd;
        div = _mm_div_pd;
        xor = _mm_xor_pd;
        /// All ones where `a > b` (false for NaN), else zero.
        gt = _mm_cmpgt_pd;
        /// All ones where `a < b` (false for NaN), else zero.
        lt = _mm_cmplt_pd;
        /// All ones where `a ≥ b` (false for NaN), else zero.
        ge = _mm_cmpge_pd;
        and = _mm_and_pd;
        /// `!a & b`.
        andnot = _mm_andnot_pd;
        or = _mm_or_pd;
    }

    /// `−a`: flips the sign bit, as `f64` negation does.
    #[target_feature(enable = "sse2")]
    #[inline]
    fn neg(a: X) -> X {
        xor(a, splat(-0.0))
    }
    #[target_feature(enable = "sse2")]
    #[inline]
    fn splat(x: f64) -> X {
        X([_mm_set1_pd(x); 2])
    }
    #[target_feature(enable = "sse2")]
    #[inline]
    fn zero() -> X {
        X([_mm_setzero_pd(); 2])
    }
    #[inline]
    fn half(x: [f64; 2]) -> __m128d {
        bytemuck::cast(x)
    }
    #[target_feature(enable = "sse2")]
    #[inline]
    fn load(x: &L4) -> X {
        X([half([x[0], x[1]]), half([x[2], x[3]])])
    }
    #[target_feature(enable = "sse2")]
    #[inline]
    fn lanes(x: X) -> L4 {
        let (lo, hi): ([f64; 2], [f64; 2]) = (bytemuck::cast(x.0[0]), bytemuck::cast(x.0[1]));
        [lo[0], lo[1], hi[0], hi[1]]
    }
    /// `if_true` where `mask` (a comparison's result) is set, else `if_false`, bits unchanged.
    #[target_feature(enable = "sse2")]
    #[inline]
    fn select(mask: X, if_true: X, if_false: X) -> X {
        or(and(mask, if_true), andnot(mask, if_false))
    }
    /// Correctly rounded, as `f64::sqrt`.
    #[target_feature(enable = "sse2")]
    #[inline]
    fn sqrt(a: X) -> X {
        X([_mm_sqrt_pd(a.0[0]), _mm_sqrt_pd(a.0[1])])
    }
    /// Four rows `r[i]` of a 4×4 block → its columns.
    #[target_feature(enable = "sse2")]
    #[inline]
    fn transpose(r: [&L4; 4]) -> [X; 4] {
        let lo = [0, 1, 2, 3].map(|i| half([r[i][0], r[i][1]]));
        let hi = [0, 1, 2, 3].map(|i| half([r[i][2], r[i][3]]));
        [
            X([_mm_unpacklo_pd(lo[0], lo[1]), _mm_unpacklo_pd(lo[2], lo[3])]),
            X([_mm_unpackhi_pd(lo[0], lo[1]), _mm_unpackhi_pd(lo[2], lo[3])]),
            X([_mm_unpacklo_pd(hi[0], hi[1]), _mm_unpacklo_pd(hi[2], hi[3])]),
            X([_mm_unpackhi_pd(hi[0], hi[1]), _mm_unpackhi_pd(hi[2], hi[3])]),
        ]
    }

    kernels!(#[target_feature(enable = "sse2")] #[inline]);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::element::{BodyState, ForceElement};
    use crate::testing::Rng;
    use crate::{BushingBuilder, Wrench};
    use nalgebra::Matrix6;
    use rapier3d_f64::math::{Pose, Rotation};

    /// Run `batch` with kernel `k` and compare each lane with `elements[l].wrench` on the
    /// bodies `pairs[l]`: a finite lane must equal it exactly. Per lane, whether it was finite.
    ///
    /// The AVX callers are ignored (with a reason `cargo test` prints) unless `build.rs` found
    /// AVX on the build host; there the kernel must therefore run, and a CPU without AVX after
    /// all (tests built on one machine and run on another, or `--include-ignored`) is a
    /// failure, never a silent pass. SSE2 is part of x86-64: its tests always run there.
    fn compare<B: Batch, E: ForceElement>(
        k: Kernel,
        batch: &B,
        elements: &[E],
        pairs: &[(usize, usize)],
        bodies: &[BodyState],
        flats: &[Flat],
    ) -> Vec<bool> {
        let mut w = [[Vector::ZERO; 4]; LANES];
        let flags = batch.wrenches_with(k, flats, &mut w);
        assert!(
            flags.is_some(),
            "this CPU cannot run the {} kernel, so it cannot be tested here (built with \
             bushkit_host_avx = {}; run without --include-ignored on a CPU without AVX)",
            k.label(),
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
                let sum = w[0] + w[1] + w[2] + w[3];
                assert_eq!(
                    flags.map(|f| f[l]),
                    Some(sum.x.is_finite() && sum.y.is_finite() && sum.z.is_finite()),
                    "{} lane {l}: finiteness flag",
                    k.label()
                );
                if finite {
                    assert_eq!(lane, [s.on_a, s.on_b], "{} lane {l}", k.label());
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
    fn bushing_lanes_match_scalar(k: Kernel) {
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
            let finite = compare(k, &LaneBatch::new(&items), &bushings, &pairs, &bodies, &generic);
            exact += finite.iter().filter(|f| **f).count();
            flagged += finite.iter().filter(|f| !**f).count();
        }
        // Both kinds occurred, and most lanes are exact.
        assert!(
            exact > 3 * flagged && flagged > 10,
            "exact {exact}, flagged {flagged}"
        );
    }

    #[test]
    #[cfg_attr(not(bushkit_host_avx), ignore = "SKIPPED: this CPU has no AVX")]
    fn batch_matches_scalar_bitwise() {
        bushing_lanes_match_scalar(Kernel::Avx);
    }

    #[test]
    #[cfg(target_arch = "x86_64")]
    fn sse2_batch_matches_scalar_bitwise() {
        bushing_lanes_match_scalar(Kernel::Sse2);
    }

    /// The same for point springs; a spring of zero length comes out non-finite.
    fn spring_lanes_match_scalar(k: Kernel) {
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
            let finite = compare(k, &SpringBatch::new(&items), &springs, &pairs, &bodies, &generic);
            for (l, f) in finite.iter().enumerate() {
                assert!(*f || degenerate(l), "round {round} lane {l} flagged");
            }
            exact += finite.iter().filter(|f| **f).count();
            flagged += finite.iter().filter(|f| !**f).count();
        }
        assert!(exact > 500 && flagged > 10, "exact {exact}, flagged {flagged}");
    }

    #[test]
    #[cfg_attr(not(bushkit_host_avx), ignore = "SKIPPED: this CPU has no AVX")]
    fn spring_batch_matches_scalar_bitwise() {
        spring_lanes_match_scalar(Kernel::Avx);
    }

    #[test]
    #[cfg(target_arch = "x86_64")]
    fn sse2_spring_batch_matches_scalar_bitwise() {
        spring_lanes_match_scalar(Kernel::Sse2);
    }

    /// The calibration times every available kernel and chooses one this CPU runs.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn calibration_times_both_kernels() {
        let c = kernel_calibration();
        let sse2 = c.sse2_ns.expect("SSE2 timed on x86-64");
        assert!(sse2 > 0.0 && sse2 < 1e6, "SSE2 batch {sse2} ns");
        assert_eq!(c.avx_ns.is_some(), Kernel::Avx.available());
        assert!(c.chosen.available(), "{:?}", c);
        assert_eq!(Kernel::parse(" AVX "), Some(Kernel::Avx));
        assert_eq!(Kernel::parse("neon"), None);
    }
}
