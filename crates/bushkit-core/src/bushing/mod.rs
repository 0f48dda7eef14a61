//! The six-component linear bushing, documented like a textbook: equation, frames, SI units,
//! valid ranges, how to choose values, how it is evaluated and its limitations.
//!
//! A **bushing** ([`Bushing`], built by [`BushingBuilder`]) is a massless, six-component, linear
//! spring-damper between two frames: frame A fixed on body a and frame C fixed on body c. It resists
//! the relative translation and rotation of C with respect to A. This page describes the element as
//! implemented here, with the rotation maths in [`crate::math`], the body-level conventions in
//! [`crate::element`] and the step loop in [`crate::world`]. The point-to-point spring, which uses
//! the same machinery, is documented in [`crate::spring`] (§9).
//!
//! Contents: 1 frames and notation · 2 the deflection · 3 why a rotation vector · 4 singularities ·
//! 5 the force law · 6 from generalized force to body wrenches · 7 energy and dissipation ·
//! 8 tangent coordinates and exact Jacobians · 9 the point spring · 10 units and valid ranges ·
//! 11 choosing k and c · 12 explicit integration on rapier · 13 limitations · 14 example.
//!
//! # 1. Frames and notation
//!
//! | Symbol | Meaning | In code |
//! |---|---|---|
//! | W | world frame | `BodyState::WORLD`, or `None` as a body |
//! | a, c | the two bodies (either may be the world) | `body_a()`, `body_c()` |
//! | A | bushing frame fixed on body a | `frame_a()` = `X_aA` |
//! | C | bushing frame fixed on body c | `frame_c()` = `X_cC` |
//! | `X_aA`, `X_cC` | poses of A and C **in their body's frame** (constant) | `body_a_from_frame_a`, `body_c_from_frame_c` |
//! | `X_WA`, `X_WC` | poses of A and C in the world (they change with the bodies) | `world_from_a` |
//! | Ao, Co | origins of A and C | `origin_c` |
//! | `R_AC` | orientation of C relative to A | `world_from_aᵀ · world_from_c` |
//! | `p_AoCo_A` | position of Co relative to Ao, in A's axes | `p_ao_co_in_a` |
//!
//! Transforms read right to left: `X_WA = X_Wa · X_aA` ("world from A = world from body a · body a
//! from A"). A vector's last subscript is the frame its components are in: `p_AoCo_A` is expressed
//! in A.
//!
//! Frames are given **in body frames**, not in the world, so a bushing attached at construction
//! stays attached wherever the bodies go. `BushingBuilder::new(body_a, body_c)` puts both frames at
//! the body origins. Move them with `.frame_a(X_aA)` and `.frame_c(X_cC)`. Either body may be `None`,
//! the world frame itself. A fixed rapier body such as `World::ground()` works the same way.
//!
//! A typical mount puts A on the supporting body and C on the supported one, with the two frames
//! coincident in the unloaded configuration. The deflection is then zero there, or equal to `δ₀` if
//! you give a neutral offset (§5).
//!
//! # 2. The deflection
//!
//! The bushing measures C relative to A with six numbers, ordered `(x, y, z, rx, ry, rz)`:
//!
//! ```text
//! δ = (p, θ),    p = p_AoCo_A = R_WAᵀ · (p_WCo − p_WAo)         [m]
//!                θ = log(R_AC),  R_AC = R_WAᵀ · R_WC,  |θ| ≤ π   [rad]
//! ```
//!
//! θ is the **rotation vector** (axis × angle) of `R_AC`, so that `R_AC = exp([θ]×)`.
//! [`rotation_log`](crate::math::rotation_log) computes it in one of two ways:
//!
//! * **Small rotations** (`tan²(θ/2) < 1/64`, |θ| < 0.2487 rad = 14.2°, the normal state of a
//!   bushing). With `p = 1 + tr R = 4cos²(θ/2)` and `Δ = (R₃₂−R₂₃, R₁₃−R₃₁, R₂₁−R₁₂) = 2 sin θ·n`,
//!   `u = tan(θ/2) = |Δ|/p` and `θ = Δ · 2·(atan(u)/u) / p`. The ratio `atan(u)/u` is the series
//!   `Σ (−u²)ᵏ/(2k+1)`, k = 0..8, whose first omitted term is below 3·10⁻¹⁸ there. No square root,
//!   no `atan2`, one division; it is smooth at θ = 0, so derivatives stay finite.
//! * **Otherwise**, through the unit quaternion of `R_AC` by Shepperd's method, which stays
//!   accurate near π, takes the hemisphere w ≥ 0 (so that |θ| ≤ π), and `θ = v·2·atan2(|v|, w)/|v|`.
//!
//! The deflection rate is
//!
//! ```text
//! ṗ = R_WAᵀ · (v_Co − v_Ao − ω_A × (p_WCo − p_WAo))      (the rate of p as seen in A)
//! θ̇ = J_l⁻¹(θ) · w,   w = R_WAᵀ · (ω_C − ω_A)             (relative angular velocity in A)
//! ```
//!
//! Here `v_Co` and `v_Ao` are the velocities of the two origins, each moving with its own body, and
//! `ω_A = ω_a` and `ω_C = ω_c` are the bodies' angular velocities in world axes. `J_l` is the left
//! Jacobian of SO(3). Since `Ṙ_AC = [w]×·R_AC`, it gives `w = J_l(θ)·θ̇`. Its inverse is
//!
//! ```text
//! J_l⁻¹(θ) = I − ½[θ]× + β(θ)·[θ]×²,    β = 1/θ² − (1 + cos θ) / (2θ·sin θ)
//! ```
//!
//! Below θ² = 1/4 the code uses the series `β = Σₙ |B₂ₙ| θ²⁽ⁿ⁻¹⁾/(2n)! = 1/12 + θ²/720 +
//! θ⁴/30240 + …` (B = Bernoulli numbers, 8 terms, round-off accurate there; the closed form loses
//! digits to cancellation at small θ). At θ = 0, J_l⁻¹ = I and θ̇ = w.
//!
//! [`Bushing::generalized_force`]`(&state_a, &state_c)` returns both δ and δ̇ as a [`Deflection`]
//! (`value`, `rate`), together with the force of §5.
//!
//! # 3. Why a rotation vector
//!
//! Three-parameter rotation measures differ in where they break down, and in whether a quadratic
//! energy on them gives a clean torque.
//!
//! * **No gimbal lock.** Drake's `LinearBushingRollPitchYaw` measures `R_AC` with roll-pitch-yaw
//!   angles. Simbody's `Force::LinearBushing` and OpenSim's `BushingForce` use body-fixed x-y-z Euler
//!   angles. Both are singular when the middle angle (pitch) reaches ±90°: the angle rates, and
//!   therefore the torque map `Nᵀ`, blow up. Drake throws near that configuration; Simbody and
//!   OpenSim document the element as meant for small rotations. The rotation vector has no such
//!   configuration inside |θ| < π.
//! * **Single-axis rotations are exact.** If C turns relative to A by φ about a fixed unit axis n
//!   (|φ| < π), then θ = φ·n exactly, for any axis, not only the coordinate axes. If n is a principal
//!   axis of the rotational stiffness, then `f_r = −k·φ·n` is parallel to θ. `J_l⁻ᵀ(θ)` leaves
//!   vectors parallel to θ unchanged, because both `[θ]×` terms vanish on them. The couple is
//!   therefore exactly `−k·φ·n`: a linear torsion spring up to 180°. The test
//!   `tests/wrench_by_hand.rs` checks this at 0.4 rad on each axis.
//! * **Potential-derived torques.** The rotational part of the generalized force is mapped to a
//!   physical couple through `J_l⁻ᵀ(θ)` (§6). This is the map that makes `fᵀ·δ̇` equal to the power
//!   delivered to the bodies. The elastic torque is then exactly `−∂U/∂(rotation)` for the quadratic
//!   energy U of §7, for any symmetric K, including anisotropic and coupled K at large rotation. An
//!   undamped bushing therefore conserves energy, apart from the integrator's own bounded error.
//!   `tests/conservation.rs` rotates a body 30° about a skewed axis with anisotropic K and sees a
//!   worst relative energy error below 10⁻³ over 10 s at dt = 10⁻⁴ s. Applying `−K·θ` directly as a
//!   torque, which is the shortcut some rotation-vector implementations take, derives from a
//!   potential only when K is isotropic.
//! * The Euler-angle elements damp the **Euler-angle rates**, not the angular velocity. Here the
//!   damping acts on θ̇, which equals the relative angular velocity w at θ = 0 and stays dissipative
//!   at any angle (§7).
//!
//! # 4. Where it is singular or discontinuous
//!
//! * **The branch cut at |θ| = π.** `log` returns the rotation vector with |θ| ≤ π. As a relative
//!   rotation passes 180°, θ jumps from `+π·n` to `−π·n`. U is continuous there, because it is
//!   quadratic in θ and `U(πn) = U(−πn)` when the rotational parts of δ₀ and f_p are zero. Its
//!   gradient is not: the elastic torque reverses. A bushing twisted past 180° pushes on towards 360°
//!   (the identity) rather than winding up. There is no turn counting. Exactly at π the sign of the
//!   quaternion, and so the side of the cut, is decided by rounding. Jacobians taken there are
//!   one-sided.
//! * **J_l⁻¹ is singular at |θ| = 2π**, where `sin θ → 0` while `1 + cos θ → 2`. That point lies
//!   outside the range `rotation_log` returns, so the element never evaluates it. At |θ| = π,
//!   β = 1/π² is finite.
//! * **Translation** has no singularity. It is expressed in A's axes,
//!   though, so a rotation of A alone changes p (see §13, the A-frame asymmetry).
//!
//! In practice, keep bushing rotations well inside ±π. For physiological joints and engineering
//! mounts they are a few degrees to a few tens of degrees.
//!
//! # 5. The force law
//!
//! The **generalized bushing force**, in A's components and in the same order as δ, is
//!
//! ```text
//! f = −K·(δ − δ₀) − C·δ̇ + f_p
//! ```
//!
//! * K: the 6×6 stiffness, symmetric positive semi-definite, in frame A. Off-diagonal blocks couple
//!   translation and rotation (§10 gives the units).
//! * C: the 6×6 damping, symmetric positive semi-definite, in frame A.
//! * δ₀: the neutral deflection (`rest_offset`), at which the elastic part vanishes.
//! * f_p: the preload (`preload`), the generalized force transmitted at δ = δ₀ and δ̇ = 0.
//!
//! f is what the bushing transmits **to body c**, and body a receives the reaction. With A's axes
//! along the world's, a preload `f_p = (0, m·g, 0, 0, 0, 0)` holds a body of mass m against gravity
//! (−y) at zero deflection.
//!
//! [`BushingBuilder::build`] checks the parameters and returns
//! [`CoreError::InvalidParameter`](crate::CoreError::InvalidParameter), naming the element, if:
//!
//! * a frame pose is not finite, or its quaternion norm differs from 1 by more than 10⁻⁶;
//! * K or C has a non-finite entry, is not symmetric (to 10⁻⁹ of its largest entry), or has an
//!   eigenvalue below −10⁻¹² of its largest entry;
//! * the preload or the rest offset is not finite;
//! * both frames are on the same body.
//!
//! Use `stiffness_diagonal` and `damping_diagonal` for the common uncoupled case.
//!
//! # 6. From generalized force to body wrenches
//!
//! The generalized force acts through the transpose of the map `(v, ω) ↦ δ̇`. Split
//! `f = (f_t, f_r)` into its translational and rotational triples. Then
//!
//! ```text
//! F        = R_WA · f_t                      force on c, applied at Co       [N]
//! τ_couple = R_WA · J_l⁻ᵀ(θ) · f_r           pure couple on c                [N·m]
//!
//! on body c:  force  F,   torque about c's centre of mass   (p_Co − p_c,com) × F + τ_couple
//! on body a:  force −F,   torque about a's centre of mass  −((p_Co − p_a,com) × F + τ_couple)
//! ```
//!
//! Both bodies see the force **at the same spatial point, Co**, and the couple is equal and opposite.
//! The forces therefore cancel and so do their moments about any point: Newton's third law holds for
//! forces *and* moments. Linear and angular momentum of an isolated pair are conserved.
//! `tests/conservation.rs` checks this for two free bodies with offset, rotated frames, coupled K and
//! damping, to a relative drift below 10⁻⁹ over 10⁴ steps. Simbody makes the same choice of point.
//! Drake applies the pair at the midpoint of Ao and Co.
//!
//! **Power.** The point of a that coincides with Co moves at `v_Ao + ω_a × (p_WCo − p_WAo)`. The
//! power of the pair is then
//!
//! ```text
//! F·(v_Co − v_Ao − ω_a × (p_WCo − p_WAo)) + τ_couple·(ω_c − ω_a)
//!     = (R_WA f_t)·(R_WA ṗ) + (R_WA J_l⁻ᵀ f_r)·(R_WA w)
//!     = f_t·ṗ + f_r·(J_l⁻¹ w) = fᵀ·δ̇
//! ```
//!
//! This is exact at any deflection, and it is why `J_l⁻ᵀ` appears in the couple.
//!
//! In code, `generic_wrench` returns `[F_a, τ_a, F_c, τ_c]` in world axes, torques about each body's
//! centre of mass, which is what rapier's `add_force`/`add_torque` expect. [`ForceElement::wrench`]
//! returns it as a [`PairWrench`]` { on_a, on_b }`, where `on_b` is body c.
//!
//! # 7. Energy and dissipation
//!
//! The elastic part of f derives from
//!
//! ```text
//! U(δ) = ½·(δ − δ₀)ᵀ·K·(δ − δ₀) − f_pᵀ·δ                                    [J]
//! ```
//!
//! With K symmetric, `−∂U/∂δ = −K(δ − δ₀) + f_p`, the elastic part of f. Since `fᵀ·δ̇` is the power
//! delivered to the bodies (§6), `dU/dt = −(power of the elastic forces)`, exactly and at any
//! deflection. The damper dissipates
//!
//! ```text
//! P_d = δ̇ᵀ·C·δ̇ ≥ 0                                                          [W]
//! ```
//!
//! This is non-negative for any positive semi-definite C, including at large rotation, where C acts
//! on θ̇ = J_l⁻¹·w. The preload term `−f_pᵀ·δ` is the potential of a constant generalized force. It
//! makes U negative for a preloaded bushing at rest, so read U as a potential, not as stored strain
//! energy.
//!
//! [`ForceElement::potential_energy`] and [`ForceElement::dissipated_power`] return U and P_d.
//! [`World::energy()`](crate::World::energy) sums them with the kinetic energy and the gravitational
//! energy (zero at the world origin) into an [`Energy`](crate::Energy)` { kinetic, elastic, gravity,
//! dissipation_rate }`. For a damped run, `total()` should fall at the rate `dissipation_rate`,
//! within the integrator's error. Check this budget first when something looks wrong.
//!
//! # 8. Tangent coordinates and exact Jacobians
//!
//! Linearization and implicit methods need `∂W/∂q` and `∂W/∂q̇`. Each body has six **tangent
//! coordinates** `q = (Δx, Δφ)`:
//!
//! * Δx, the translation of its centre of mass;
//! * Δφ, a small rotation about its centre of mass in world axes (`R ← exp([Δφ]×)·R`).
//!
//! Their rates are exactly what rapier integrates, `q̇ = (v_com, ω)` in world axes. A wrench is
//! `(force, torque about the centre of mass)` in world axes, so `wrenchᵀ·q̇` is its power. Element
//! Jacobians are 12×12 ([`Matrix12`](crate::Matrix12)), with columns `(a: Δx, Δφ; c: Δx, Δφ)` and
//! rows `(F_a, τ_a, F_c, τ_c)`:
//!
//! * [`PairJacobians::d_position`]` = ∂W/∂q`, the negative of the element's tangent stiffness. Away
//!   from equilibrium, and with a preload, this includes geometric terms and need not be symmetric.
//! * [`PairJacobians::d_velocity`]` = ∂W/∂q̇`, the negative of its damping matrix. At rest with
//!   coincident frames it is `−JᵀCJ`, symmetric negative semi-definite.
//!
//! **One source of physics.** The wrench is written once, generically over a scalar type
//! ([`DifferentiableElement::generic_wrench`]`<T: Scalar>`). Stepping evaluates it with `T = f64`
//! ([`wrench_f64`]). [`jacobians_by_dual`] evaluates the *same code* with `T = Dual<24>`, a
//! forward-mode dual number with 24 derivative directions: the 12 tangent positions and 12 tangent
//! rates of the two bodies. [`GenericState::seeded`] seeds the centre of mass and the velocities
//! directly, and seeds the rotation as `R ← (I + [ε]×)·R`, whose derivative along `ε_k` is
//! `[e_k]×·R`. That is exact to first order, which is all a dual number carries. One evaluation gives
//! all 2 × 144 entries, with no step size and no truncation error. The rotation maths is written to
//! stay differentiable: the small-rotation logarithm is a smooth function of R's entries, and on the
//! Shepperd branch dual numbers renormalize the quaternion (harmless to first order).
//! `tests/jacobians.rs` compares the result with central finite differences of the `f64` wrench, for
//! random states with large rotations, full K and C, preload and rest offset, to a relative 10⁻⁶.
//!
//! A custom element gets the same guarantee by implementing `DifferentiableElement` and forwarding
//! `ForceElement::jacobians` to `jacobians_by_dual`. The rest of `ForceElement` is the name, the
//! bodies, energy and dissipation, the stiffness bound of §12, and `attachment_points`, the world
//! positions where the element acts on each body (for a bushing, Ao and Co), which are used for plots
//! and reports.
//!
//! # 9. The point spring
//!
//! [`LinearSpring`](crate::LinearSpring) joins a point on one body to a point on another along the
//! line between them. Its equations, energy, valid ranges and its zero-length limitation are in the
//! [`crate::spring`] module documentation.
//!
//! # 10. Units and valid ranges
//!
//! All quantities are SI.
//!
//! | Parameter | Builder call | Unit | Valid range |
//! |---|---|---|---|
//! | `X_aA`, `X_cC` translation | `frame_a`, `frame_c` | m | finite |
//! | `X_aA`, `X_cC` rotation | `frame_a`, `frame_c` | unit quaternion | norm 1 ± 10⁻⁶ |
//! | K translational block `K_tt` | `stiffness`, `stiffness_diagonal[0..3]` | N/m | K symmetric PSD |
//! | K rotational block `K_rr` | `stiffness`, `stiffness_diagonal[3..6]` | N·m/rad | " |
//! | K coupling `K_tr` (force per rotation) | `stiffness` rows 0–2, cols 3–5 | N/rad | `K_tr = K_rtᵀ` |
//! | K coupling `K_rt` (moment per translation) | `stiffness` rows 3–5, cols 0–2 | N·m/m = N | " |
//! | C translational / rotational | `damping`, `damping_diagonal` | N·s/m, N·m·s/rad | C symmetric PSD |
//! | C coupling blocks | `damping` | N·s/rad, N·s | " |
//! | preload `f_p` | `preload` | N (0–2), N·m (3–5) | finite |
//! | neutral deflection `δ₀` | `rest_offset` | m (0–2), rad (3–5) | finite; keep \|δ₀,r\| < π |
//! | spring k, c, L₀ | `LinearSpringBuilder` | N/m, N·s/m, m | finite, ≥ 0 |
//! | `dt` | `WorldOptions::dt` | s | finite, > 0 (§12) |
//!
//! All bushing quantities are in **frame A's axes**. A diagonal K is diagonal in A, not in the world.
//!
//! # 11. Choosing k and c
//!
//! For one axis of a body of mass m (or moment of inertia I) on one bushing, the undamped natural
//! frequency f \[Hz\] and the damping ratio ζ give
//!
//! ```text
//! translational:  k = m·(2π·f)²,     c = 2ζ·√(k·m)
//! rotational:     k_r = I·(2π·f)²,   c_r = 2ζ·√(k_r·I)
//! ```
//!
//! These are exact when the body's centre of mass is at C's origin and its principal axes are along
//! C's axes. Each axis is then an independent oscillator, with damped frequency `f·√(1 − ζ²)` and
//! logarithmic decrement `Λ = 2πζ/√(1 − ζ²)`. `examples/bushing.rs` builds exactly this case. For
//! m = 2 kg it picks f = 6 Hz and ζ = 0.05 (k = 2842 N/m, c = 7.54 N·s/m), and it recovers both
//! numbers from the simulation on all six axes.
//!
//! When the centre of mass is offset from C's origin by r, translation and rotation couple. The
//! moment of inertia about the bushing's rotation point, `I + m·r²` (parallel axes), is a better
//! starting point, but the real modes are those of the linearized model (§8), not of the recipe. In a
//! chain, each bushing sees the combined motion of its neighbours. Use the recipe for first values,
//! then check the modes.
//!
//! Measured data are usually a static stiffness (force over deflection, moment over angle) plus a
//! damping ratio or a loss factor at one frequency. Enter the stiffness directly. For the damping,
//! `c = 2ζ·√(k·m)` holds at the mode you care about, while a loss factor η at frequency f gives
//! `c = η·k/(2π·f)`. A linear viscous damper matches either only near that frequency.
//!
//! Mind the time step. A stiffer bushing on a lighter body raises ω = √(k/m) and shrinks the stable
//! explicit step (§12). For example, a single disc with k = 1.3·10⁶ N/m on a 0.2 kg vertebra has
//! ω ≈ 2.5·10³ rad/s and needs dt < 0.8 ms just to be stable. In a chain, where each vertebra sits
//! between two discs, [`World::stability`](crate::World::stability) allows about half of that.
//!
//! # 12. Explicit integration on rapier
//!
//! rapier has no force-element hook, so `World` owns the loop. [`World::step()`](crate::World::step):
//!
//! 1. decides the number of substeps n ([`TimeStepPolicy`](crate::TimeStepPolicy)) and takes n equal
//!    substeps of `h = dt/n`;
//! 2. in each substep, `apply_forces()` computes every body's state once (checking that it is
//!    finite), evaluates every element on the states at the start of the substep, accumulates the
//!    wrenches per body in a fixed order, and **replaces** the user force and torque of every body
//!    that is loaded or still carries an old user force (rapier never clears them; untouched bodies
//!    stay off rapier's modified list). Prescribed bodies are seen at `motion(t)`. With the default
//!    `DampingVelocity::HalfStep`, the velocities the elements see are corrected as described in
//!    [`crate::world`];
//! 3. sets the next kinematic pose of prescribed bodies, records the bodies' velocities for the next
//!    correction, forces `num_solver_iterations = 1`, and calls rapier's `step()`;
//! 4. advances the time, and turns rapier's quarantine of a non-finite body, a non-finite state, or a
//!    body at rapier's velocity cap (≥ 0.999 × `normalized_max_linear_velocity · length_unit`) into
//!    [`CoreError::Diverged`](crate::CoreError::Diverged)` { body, time, what }`, with `what` a
//!    [`Divergence`](crate::Divergence) saying which of the three was seen. An element that returns
//!    a non-finite wrench from finite states is reported as
//!    [`CoreError::NonFiniteForce`](crate::CoreError::NonFiniteForce)` { element, time }`.
//!
//! The element forces are held constant over the step. rapier updates velocities from them and then
//! positions from the new velocities, which is symplectic (semi-implicit) Euler.
//!
//! **How the elements are evaluated.** `apply_forces` compiles the element sets once (rebuilt when a
//! set is changed or the number of bodies changes): each element's two bodies become slots of a
//! per-step table, and on CPUs with AVX the bushings with diagonal K and C and the point springs are
//! packed four to a batch. Each step reads every body once into that table, runs the batches in
//! 256-bit registers, and adds each wrench to its two bodies. The batched kernels perform the same
//! IEEE operations in the same order as the scalar code above, so they give bit-identical wrenches
//! (tested); a bushing rotated by more than 0.2487 rad (the kernel handles only the small-rotation
//! branch of the logarithm) or a spring of zero length is evaluated in `f64` instead. See ADR 0004
//! (`docs/adr/0004-batched-avx-kernels.md`). Measured with `cargo bench --bench step` (33 bodies, 33
//! bushings, 8 springs, gravity, dt = 10⁻⁴ s, 2-core machine, divan medians of 500 samples):
//! `World::step` 11.13 µs against 7.69 µs for the same rapier world without elements (1.45×);
//! `apply_forces` alone 1.62 µs. Part of the difference is rapier processing the 33 bodies whose
//! forces were set (every mutable access puts a body on rapier's modified list): callgrind counts
//! 98.4k instructions per rapier step inside `World` against 83.8k alone.
//!
//! **Why `num_solver_iterations = 1`.** rapier splits each step into `num_solver_iterations` internal
//! substeps but keeps the user forces constant across them. With more than one, the bodies move while
//! the spring force lags behind, and an explicit spring gains energy. bushkit keeps rapier at one
//! iteration and substeps by calling rapier's step again, re-evaluating the forces each time.
//!
//! **Stability.** For one undamped oscillator of frequency ω, symplectic Euler is stable if and only
//! if `ω·h < 2`. With damping ratio ζ and `Raw` velocities, the update has characteristic polynomial
//! `z² − (2 − ω²h² − 2ζωh)·z + (1 − 2ζωh)`. Its root reaches −1 at
//!
//! ```text
//! Raw:       h_crit = (2/ω)·(√(1 + ζ²) − ζ)          (h_crit = 2m/c for a pure damper, k = 0)
//! HalfStep:  h_crit = (2/ω)·(√(1 + 4ζ²) − 2ζ)        (h_crit = m/c for a pure damper)
//! ```
//!
//! so damping *lowers* the explicit limit. The `HalfStep` line follows from the `Raw` one because at
//! the limit the mode alternates sign every step (z = −1), so `v_{n−1} = −v_n` and the extrapolated
//! velocity is `2·v_n`: the damping counts double. Both lines were checked against the eigenvalues
//! of the discrete update. With light damping they differ little (ω·h < 1.90 and < 1.81 at ζ = 0.05).
//! At ζ = 1 they are 0.83 and 0.47.
//!
//! **Accuracy.** Below the limit, the simulated undamped frequency is too high by a relative
//! `(ω·h)²/24`. Damping adds an error that depends on the velocity the dampers see:
//!
//! | | relative error of ζ | relative error of the damped frequency |
//! |---|---|---|
//! | `Raw` | `≈ ζ·ω·h/2` (first order) | `≈ ζ·ω·h/2` |
//! | `HalfStep` (light damping) | `≈ (11/24)·(ω·h)²` | `≈ (ω·h)²/24` |
//!
//! At the example's settings (6 Hz, dt = 10⁻⁴ s, so ω·h = 0.0038, and ζ = 0.05) these are 5.9·10⁻⁷
//! for the undamped frequency, 6.5·10⁻⁶ for ζ with `HalfStep` and 9.4·10⁻⁵ with `Raw`. Those are the
//! errors `examples/bushing.rs` prints. Accuracy wants ω·h well below the stability limit: ω·h ≤ 0.1
//! keeps all of these errors below 0.5 % with `HalfStep`.
//!
//! **Which velocity the dampers see, the estimate `World::stability()` and `TimeStepPolicy`** are
//! properties of the step loop, documented with it in [`crate::world`].
//!
//! # 13. Limitations
//!
//! * **Small-strain linear law.** K and C are constant. There is no stiffening, no bilinear
//!   flexion/extension asymmetry, no per-axis nonlinear curve, and no hysteresis. The geometry is
//!   exact at large deflection, but a constant K is a small-strain model of real tissue or rubber.
//!   Nonlinear laws can be written as custom [`ForceElement`]s (through
//!   [`DifferentiableElement`] for exact Jacobians).
//! * **Asymmetry between A and C.** The translation is measured in A's axes from Ao to Co, and the
//!   force acts at Co. Swapping the two bodies gives a different element at large deflection. For
//!   instance, a rotation of A with Co fixed changes p and turns the restoring force with A. About an
//!   unloaded, coincident-frame state the two choices agree to first order. With a large neutral
//!   offset or preload they do not. Drake's
//!   element reduces this asymmetry by measuring in a halfway frame and applying the force at the
//!   midpoint. bushkit chooses the Simbody-style point Co, for which force and moment balance are
//!   exact and the power identity of §6 holds.
//! * **The rotation branch cut at π** (§4): no winding, and the torque reverses past 180°.
//! * **The damping acts on θ̇, not on the relative angular velocity.** The two coincide at θ = 0 and
//!   differ by `J_l⁻¹(θ)` otherwise. Both are dissipative.
//! * **No contact, no limits.** Elements do not know about geometry: bodies joined by bushings pass
//!   through each other, and a bushing has no end stops. Bodies have no colliders unless you add
//!   them.
//! * **Massless.** The element carries no inertia. Mass must be lumped into the bodies.
//! * **Explicit.** Stiff elements on light bodies force small steps (§11, §12). rapier's implicit
//!   joint motors are not a substitute for modal or frequency-response work, because they are
//!   strongly dissipative.
//! * **The stability estimate is cached** and misses mass changes ([`crate::world`]). It is a bound,
//!   not a guarantee, when lever arms or spring tensions grow far beyond their values when it was
//!   made.
//! * **The stability estimate is per body, not per mode.** Its Gershgorin sums bound ω for spring
//!   networks but treat translation–rotation coupling through lever arms only approximately; for a
//!   linear model prefer the exact modal limit (`bushkit_modal::critical_time_step`).
//!
//! # 14. Example
//!
//! A 20 kg seat on a ground mount, tuned to 4 Hz vertically with 10 % damping, preloaded so that
//! gravity leaves it at zero deflection. After a kick, its free vibration is simulated for one
//! second, and the recipe of §11 is checked against the simulation: the seat must ring at the damped
//! frequency `f·√(1 − ζ²)` and decay by the logarithmic decrement `2πζ/√(1 − ζ²)` per period.
//!
//! ```
//! use std::f64::consts::PI;
//!
//! use bushkit_core::rapier::prelude::*;
//! use bushkit_core::{BodyState, BushingBuilder, World, WorldOptions};
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let g = 9.81;
//! let mut world = World::new(WorldOptions {
//!     dt: 1e-4,
//!     gravity: Vector::new(0.0, -g, 0.0),
//!     ..Default::default()
//! });
//! let (mass_kg, inertia_kg_m2) = (20.0, Vector::new(0.4, 0.5, 0.3));
//! let seat = world.insert_body(
//!     "seat",
//!     RigidBodyBuilder::dynamic()
//!         .translation(Vector::new(0.0, 0.5, 0.0))
//!         .additional_mass_properties(MassProperties::new(Vector::ZERO, mass_kg, inertia_kg_m2)),
//! )?;
//!
//! // k = m(2πf)², c = 2ζ√(km); rotations tuned to 6 Hz about the seat's own x axis.
//! let (freq_hz, zeta) = (4.0, 0.1);
//! let k = mass_kg * (2.0 * PI * freq_hz).powi(2);
//! let c = 2.0 * zeta * (k * mass_kg).sqrt();
//! let k_r = inertia_kg_m2.x * (2.0 * PI * 6.0).powi(2);
//! let c_r = 2.0 * zeta * (k_r * inertia_kg_m2.x).sqrt();
//!
//! let mount = BushingBuilder::new(Some(world.ground()), Some(seat))
//!     .name("seat-mount")
//!     // Frame A on the ground at the seat's origin; frame C at the seat's origin.
//!     .frame_a(Pose::from_translation(Vector::new(0.0, 0.5, 0.0)))
//!     .frame_c(Pose::IDENTITY)
//!     .stiffness_diagonal([k, k, k, k_r, k_r, k_r])
//!     .damping_diagonal([c, c, c, c_r, c_r, c_r])
//!     // Carries the weight at zero deflection (A's y axis is the world's).
//!     .preload([0.0, mass_kg * g, 0.0, 0.0, 0.0, 0.0])
//!     .build()?;
//! let mount = world.bushings.insert(mount);
//!
//! world
//!     .body_mut(seat)
//!     .ok_or("seat")?
//!     .set_linvel(Vector::new(0.0, 0.05, 0.0), true);
//! let e0 = world.energy().total();
//! // The vertical deflection δ_y [m] after each step [s]. The ground is a fixed body at the
//! // identity, so `BodyState::WORLD` is its state (as is `world.state(Some(world.ground()))`).
//! let mut history = Vec::new();
//! for _ in 0..10_000 {
//!     world.step()?; // Err on divergence or on a dt above the stable limit
//!     let seat_state = world.state(Some(seat)).ok_or("seat state")?;
//!     let (_, deflection) = world
//!         .bushings
//!         .get(mount)
//!         .ok_or("mount")?
//!         .generalized_force(&BodyState::WORLD, &seat_state);
//!     history.push((world.time(), deflection.value[1]));
//! }
//!
//! // δ_y = (v₀/ω_d)·exp(−ζωt)·sin(ω_d·t): downward zero crossings one damped period apart, and
//! // the peak of each positive lobe exp(−2πζ/√(1 − ζ²)) times the one before.
//! let mut crossings = Vec::new();
//! let (mut peaks, mut lobe_max) = (Vec::new(), 0.0_f64);
//! for w in history.windows(2) {
//!     let ((t0, d0), (t1, d1)) = (w[0], w[1]);
//!     lobe_max = lobe_max.max(d1);
//!     if d0 > 0.0 && d1 <= 0.0 {
//!         crossings.push(t0 + (t1 - t0) * d0 / (d0 - d1));
//!         peaks.push(lobe_max);
//!         lobe_max = 0.0;
//!     }
//! }
//! let damped_hz = freq_hz * (1.0 - zeta * zeta).sqrt();
//! let measured_hz = 1.0 / (crossings[1] - crossings[0]);
//! // The integrator's own errors at ω·h = 0.0025 are orders of magnitude smaller (§12).
//! let error = measured_hz / damped_hz - 1.0;
//! assert!(error.abs() < 1e-5, "{measured_hz} Hz, expected {damped_hz} Hz");
//! let decrement = (peaks[0] / peaks[1]).ln();
//! let expected = 2.0 * PI * zeta / (1.0 - zeta * zeta).sqrt();
//! assert!((decrement / expected - 1.0).abs() < 1e-4, "Λ = {decrement}, expected {expected}");
//! // The damper only takes energy out, and the step stays below the stable limit.
//! assert!(world.energy().total() < e0);
//! assert!(world.stability().critical_dt > world.options().dt);
//! # Ok(())
//! # }
//! ```
//!
//! For the full six-axis check, run `cargo run --release --example bushing`.

use nalgebra::Matrix6;
use rapier3d_f64::dynamics::RigidBodyHandle;
use rapier3d_f64::math::Pose;

use crate::element::{
    BodyState, DifferentiableElement, ForceElement, GenericState, PairJacobians, PairWrench, StiffnessBound,
    jacobians_by_dual, wrench_f64,
};
use crate::math::{LeftJacobianInv, M3, Scalar, V3, rotation_log_half};

mod builder;

pub use builder::{BushingBuilder, check_spd};

/// A massless six-component linear bushing between frame A on body a and frame C on body c.
///
/// **Equation.** With the deflection `δ = (p_AoCo_A, θ)` — the position of C's origin from A's
/// origin in A's axes \[m\], and the rotation vector of `R_AC` \[rad\], `|θ| ≤ π` — and its rate
/// `δ̇`, the generalized force transmitted to body c is
///
/// ```text
/// f = −K·(δ − δ₀) − C·δ̇ + f_p            (components x, y, z [N], rx, ry, rz [N·m], in A)
/// ```
///
/// It acts on the bodies through the transpose of the map `(v, ω) ↦ δ̇`: the force `R_WA·f_t` at
/// C's origin on c and its opposite at the same point on a, plus a pure couple
/// `R_WA·J_l⁻ᵀ(θ)·f_r` on c and its opposite on a. So `fᵀ·δ̇` is exactly the power, the elastic
/// part derives from `U = ½(δ − δ₀)ᵀK(δ − δ₀) − f_pᵀδ`, and forces and moments balance.
///
/// **Frames and units.** `X_aA` ([`frame_a`](Self::frame_a)) and `X_cC`
/// ([`frame_c`](Self::frame_c)) are fixed in their bodies; either body may be `None`, the world.
/// K \[N/m, N·m/rad, N/rad\] and C \[N·s/m, N·m·s/rad, N·s/rad\] are 6×6, symmetric positive
/// semi-definite, in A's axes; the preload `f_p` \[N, N·m\] and neutral offset `δ₀` \[m, rad\] are
/// finite. [`BushingBuilder::build`] checks all of this.
///
/// **Choosing values.** For a body of mass m (or moment of inertia I) on one bushing, tuned to
/// `f` \[Hz\] with damping ratio ζ: `k = m·(2π·f)²`, `c = 2ζ·√(k·m)`.
///
/// **Limitations.** A small-strain linear law (constant K, C), a branch cut at `|θ| = π` (no turn
/// counting, the torque reverses past 180°), a translation measured in A and applied at C (so a
/// and c are not interchangeable at large deflection), massless, no contact and no end stops.
///
/// The [module documentation](self) derives all of this (§1–§8) and details units (§10),
/// recipes (§11), evaluation and integration (§12) and limitations (§13).
///
/// # Example
///
/// The wrench of a known deflection, by hand: body c sits 2 mm along x from frame A and is turned
/// by 0.1 rad about z, so `δ = (0.002, 0, 0, 0, 0, 0.1)`; a rotation about one axis is its own
/// rotation vector and `J_l⁻ᵀ` leaves it unchanged, so the couple is exactly `−k_rz·0.1` about z.
///
/// ```
/// use bushkit_core::rapier::prelude::*;
/// use bushkit_core::{BodyState, BushingBuilder, ForceElement, World, WorldOptions};
///
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let mut world = World::new(WorldOptions::default());
/// let c = world.insert_body(
///     "c",
///     RigidBodyBuilder::dynamic()
///         .translation(Vector::new(0.002, 0.0, 0.0))
///         .rotation(Vector::new(0.0, 0.0, 0.1)),
/// )?;
/// let (k_x, k_rz) = (5.0e4, 30.0); // [N/m], [N·m/rad]
/// // Frame A at the world origin, frame C at c's origin (also its centre of mass).
/// let bushing = BushingBuilder::new(None, Some(c))
///     .stiffness_diagonal([k_x, 0.0, 0.0, 0.0, 0.0, k_rz])
///     .build()?;
/// let state_c = world.state(Some(c)).ok_or("c")?;
///
/// let (f, deflection) = bushing.generalized_force(&BodyState::WORLD, &state_c);
/// let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * y.abs().max(1.0);
/// assert!(close(deflection.value[0], 0.002) && close(deflection.value[5], 0.1));
/// assert!(close(f[0], -k_x * 0.002) && close(f[5], -k_rz * 0.1));
///
/// // On c: −100 N along x at its centre of mass and a −3 N·m couple about z; on a (the world,
/// // torques about its origin): the opposite force at the same point, and the opposite couple.
/// let w = bushing.wrench(&BodyState::WORLD, &state_c);
/// let close3 = |v: Vector, e: [f64; 3]| (0..3).all(|i| close(v[i], e[i]));
/// assert!(close3(w.on_b.force, [-100.0, 0.0, 0.0]) && close3(w.on_b.torque, [0.0, 0.0, -3.0]));
/// assert!(close3(w.on_a.force, [100.0, 0.0, 0.0]) && close3(w.on_a.torque, [0.0, 0.0, 3.0]));
/// # Ok(())
/// # }
/// ```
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
    let p_ao_co_in_world = origin_c - origin_a;
    let p_ao_co_in_a = world_from_a.tmul_v(&p_ao_co_in_world);
    let (theta, cos_half, sin2_half) = rotation_log_half(&world_from_a.tmul_m(&world_from_c));
    let vel_c = c.linvel + c.angvel.cross(&arm_c);
    let vel_a = a.linvel + a.angvel.cross(&arm_a);
    let pos_rate = world_from_a.tmul_v(&(vel_c - vel_a - a.angvel.cross(&p_ao_co_in_world)));
    let jinv = LeftJacobianInv::from_half_angle(theta, cos_half, sin2_half);
    let theta_rate = jinv.mul_v(&world_from_a.tmul_v(&(c.angvel - a.angvel)));
    Kinematics {
        delta: [
            p_ao_co_in_a.0[0],
            p_ao_co_in_a.0[1],
            p_ao_co_in_a.0[2],
            theta.0[0],
            theta.0[1],
            theta.0[2],
        ],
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
        arm_a_to_c: arm_a + p_ao_co_in_world,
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
