//! [`World`]: a rapier [`PhysicsWorld`] plus bushkit's force elements and the explicit step loop.

use std::collections::HashMap;

use rapier3d_f64::dynamics::{RigidBody, RigidBodyBuilder, RigidBodyHandle};
use rapier3d_f64::math::Vector;
use rapier3d_f64::pipeline::PhysicsWorld;

use crate::batch::LANES;
use crate::batch::{Batch, Flat, LaneBatch, SpringBatch, flat, unflat};
use crate::bushing::Bushing;
use crate::element::{BodyState, DifferentiableElement, ForceElement, GenericState, PairWrench, Wrench};
use crate::error::CoreError;
use crate::set::{ElementHandle, ElementSet};
use crate::spring::LinearSpring;

/// A set of bushings.
pub type BushingSet = ElementSet<Bushing>;
/// Handle to a bushing.
pub type BushingHandle = ElementHandle<Bushing>;
/// A set of point springs.
pub type LinearSpringSet = ElementSet<LinearSpring>;
/// Handle to a point spring.
pub type LinearSpringHandle = ElementHandle<LinearSpring>;
/// A set of user-defined elements.
pub type CustomElementSet = ElementSet<Box<dyn ForceElement>>;

/// What [`World::step`] does when `dt` exceeds the stable explicit time step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TimeStepPolicy {
    /// Return [`CoreError::TimeStepTooLarge`].
    #[default]
    Error,
    /// Split the step into equal substeps, each within the limit (each substep is a full
    /// rapier step with `num_solver_iterations = 1`).
    Substep,
    /// Do not check (for users who know better, e.g. heavily damped toy models).
    Unchecked,
}

/// Options of a [`World`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldOptions {
    /// Time step \[s\].
    pub dt: f64,
    /// Gravity [m/s²], world axes.
    pub gravity: Vector,
    /// Behaviour when `dt` exceeds the stability estimate.
    pub time_step: TimeStepPolicy,
    /// Fraction of the estimated critical step that is accepted (0 < s ≤ 1).
    pub stability_safety: f64,
    /// Which velocity the elements' dampers see.
    pub damping_velocity: DampingVelocity,
}

/// The velocity used for damping forces.
///
/// rapier's symplectic Euler keeps velocities half a step behind positions (`v_n` is the mean
/// velocity over the previous step). Damping forces evaluated with it lag by `dt/2`, which shifts
/// the effective mass by `c·dt/2` and gives O(ζωdt) errors near resonance. `HalfStep`
/// extrapolates `v + ½(v_n − v_{n−1})` (second order); `Raw` uses rapier's velocity as it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DampingVelocity {
    /// Second-order estimate of the velocity at the current time (default).
    #[default]
    HalfStep,
    /// rapier's velocity.
    Raw,
}

impl Default for WorldOptions {
    fn default() -> Self {
        Self {
            dt: 1e-4,
            gravity: Vector::ZERO,
            time_step: TimeStepPolicy::Error,
            stability_safety: 1.0,
            damping_velocity: DampingVelocity::HalfStep,
        }
    }
}

/// A prescribed motion of a kinematic body: its full state at time t.
pub type Prescribed = Box<dyn Fn(f64) -> BodyState + Send + Sync>;

/// Estimated explicit stability limit.
#[derive(Clone, Debug, PartialEq)]
pub struct StabilityEstimate {
    /// Estimated largest angular frequency [rad/s] (an upper bound by Gershgorin's theorem).
    pub omega_max: f64,
    /// Critical time step for symplectic Euler with explicit damping \[s\].
    pub critical_dt: f64,
    /// The element that dominates.
    pub element: String,
    /// The body that dominates.
    pub body: String,
}

/// rapier's physics world, bushkit's force elements and the simulation time.
///
/// `step()` resets all user forces, applies every element, and steps rapier with
/// `num_solver_iterations = 1` (rapier holds user forces constant across its substeps, which makes
/// explicit springs gain energy; bushkit substeps by stepping again instead).
pub struct World {
    /// The rapier world (bodies, colliders, joints, pipeline). Add colliders and joints freely.
    pub physics: PhysicsWorld,
    /// Bushings.
    pub bushings: BushingSet,
    /// Point springs.
    pub springs: LinearSpringSet,
    /// User-defined force elements.
    pub custom: CustomElementSet,
    options: WorldOptions,
    time: f64,
    ground: RigidBodyHandle,
    names: HashMap<RigidBodyHandle, String>,
    handles: HashMap<String, RigidBodyHandle>,
    prescribed: Vec<(RigidBodyHandle, Prescribed)>,
    /// Velocities of dynamic bodies before the last step (for the half-step damping velocity).
    /// Indexed like `scratch`; `None` for bodies without history.
    previous_velocity: Vec<Option<(Vector, Vector)>>,
    /// rapier's velocities of dynamic bodies as `apply_forces` read them (becomes
    /// `previous_velocity` when the step is taken).
    current_velocity: Vec<Option<(Vector, Vector)>>,
    /// The states custom elements see, indexed like `scratch` (filled only when there are
    /// custom elements).
    states: Vec<BodyState>,
    /// `apply_forces`'s per-body buffer: entry 0 is the world, entry `i + 1` the body with raw
    /// index `i` (reused allocation).
    scratch: Vec<Slot>,
    /// The states the elements see, indexed like `scratch`, in the batched kernels' layout
    /// ([`unflat`] gives them back as [`GenericState`]s).
    flat: Vec<Flat>,
    /// Batched bushings `apply_forces` redoes one at a time (reused allocation).
    redo: Vec<usize>,
    /// The element sets compiled for `apply_forces` (rebuilt when a set or the body count changes).
    program: Option<Program>,
    stability_cache: Option<((u64, u64, u64, usize), StabilityEstimate)>,
}

/// One body's entry in [`World::apply_forces`]'s buffer.
#[derive(Clone, Copy)]
struct Slot {
    handle: Option<RigidBodyHandle>,
    wrench: Wrench,
    dynamic: bool,
    write: bool,
}

impl Slot {
    const EMPTY: Slot = Slot {
        handle: None,
        wrench: Wrench {
            force: Vector::ZERO,
            torque: Vector::ZERO,
        },
        dynamic: false,
        write: false,
    };
}

/// The slot of a body handle (`None` = the world, slot 0).
fn slot_of(h: Option<RigidBodyHandle>) -> usize {
    h.map_or(0, |h| h.into_raw_parts().0 as usize + 1)
}

/// An element as `apply_forces` runs it: its bodies and their slots.
struct Entry<E> {
    handle: ElementHandle<E>,
    bodies: [Option<RigidBodyHandle>; 2],
    slots: [usize; 2],
}

impl<E> Entry<E> {
    fn new(handle: ElementHandle<E>, bodies: [Option<RigidBodyHandle>; 2]) -> Self {
        Self {
            handle,
            bodies,
            slots: bodies.map(slot_of),
        }
    }
}

/// The element sets compiled for [`World::apply_forces`]: element order is bushings, springs,
/// custom elements, each in its set's order; bushings with diagonal K and C are packed into
/// [`LaneBatch`]es.
struct Program {
    key: (u64, u64, u64, usize),
    /// The body each slot must hold for the entries' slots to be right (`None`: any).
    expected: Vec<Option<RigidBodyHandle>>,
    /// Some slot is claimed for two different handles (see `compile`).
    conflict: bool,
    bushings: Vec<Entry<Bushing>>,
    springs: Vec<Entry<LinearSpring>>,
    custom: Vec<Entry<Box<dyn ForceElement>>>,
    batches: Vec<LaneBatch>,
    /// Bushings (indices into `bushings`) evaluated one at a time.
    scalar_bushings: Vec<usize>,
    /// All springs, batched (empty without AVX).
    spring_batches: Vec<SpringBatch>,
}

impl Program {
    fn key(w: &World) -> (u64, u64, u64, usize) {
        (
            w.bushings.version(),
            w.springs.version(),
            w.custom.version(),
            w.physics.bodies.len(),
        )
    }

    fn compile(w: &World) -> Self {
        let bushings: Vec<_> = w
            .bushings
            .iter()
            .map(|(h, e)| Entry::new(h, e.bodies()))
            .collect();
        let springs: Vec<_> = w.springs.iter().map(|(h, e)| Entry::new(h, e.bodies())).collect();
        let custom: Vec<_> = w.custom.iter().map(|(h, e)| Entry::new(h, e.bodies())).collect();
        let batched = LaneBatch::available();
        let mut lanes = Vec::new();
        let mut scalar_bushings = Vec::new();
        for (i, (entry, (_, b))) in bushings.iter().zip(w.bushings.iter()).enumerate() {
            match b.lane_terms().filter(|_| batched) {
                Some(t) => lanes.push((t, i, entry.slots[0], entry.slots[1])),
                None => scalar_bushings.push(i),
            }
        }
        // Bushings without frame rotations first, so that most batches skip the products.
        lanes.sort_by_key(|(t, ..)| t.rotations.iter().any(Option::is_some));
        let mut expected = Vec::new();
        let ends = bushings.iter().map(|e| (e.bodies, e.slots));
        let ends = ends.chain(springs.iter().map(|e| (e.bodies, e.slots)));
        let ends = ends.chain(custom.iter().map(|e| (e.bodies, e.slots)));
        // Two elements naming different handles for one slot (a removed body's index reused):
        // one of them is stale, so every step checks element by element and reports it.
        let mut conflict = false;
        for (bodies, slots) in ends {
            for (h, i) in bodies.into_iter().zip(slots) {
                if expected.len() <= i {
                    expected.resize(i + 1, None);
                }
                conflict |= h.is_some() && expected[i].is_some_and(|e| Some(e) != h);
                expected[i] = h.or(expected[i]);
            }
        }
        let spring_batches = if batched {
            let items: Vec<_> = springs
                .iter()
                .zip(w.springs.iter())
                .enumerate()
                .map(|(i, (e, (_, s)))| (s, i, e.slots[0], e.slots[1]))
                .collect();
            items.chunks(LANES).map(SpringBatch::new).collect()
        } else {
            Vec::new()
        };
        Self {
            key: Self::key(w),
            expected,
            conflict,
            spring_batches,
            bushings,
            springs,
            custom,
            batches: lanes.chunks(LANES).map(LaneBatch::new).collect(),
            scalar_bushings,
        }
    }
}

/// `Err(UnknownBody)` naming the first element of `set` whose bodies are not in the slot table.
fn check_set<E: ForceElement>(
    slots: &[Slot],
    entries: &[Entry<E>],
    set: &ElementSet<E>,
) -> Result<(), CoreError> {
    for e in entries {
        for (k, which) in [(0, "first body"), (1, "second body")] {
            let known = match e.bodies[k] {
                None => true,
                Some(h) => slots.get(e.slots[k]).is_some_and(|s| s.handle == Some(h)),
            };
            if !known {
                return Err(CoreError::UnknownBody {
                    element: set
                        .get(e.handle)
                        .map_or_else(String::new, |x| x.name().to_string()),
                    which: which.to_string(),
                });
            }
        }
    }
    Ok(())
}

/// Add `[F_a, τ_a, F_b, τ_b]` to the two bodies' sums.
fn add_wrench(slots: &mut [Slot], [ia, ib]: [usize; 2], w: &[Vector; 4]) {
    for (i, f, tq) in [(ia, w[0], w[1]), (ib, w[2], w[3])] {
        let s = &mut slots[i];
        s.wrench.force += f;
        s.wrench.torque += tq;
        s.write |= s.dynamic;
    }
}

/// Run the batches, adding each finite lane's wrench to its bodies and listing the other lanes
/// (all of them without AVX) in `redo`.
fn run_batches<B: Batch, E>(
    batches: &[B],
    entries: &[Entry<E>],
    flats: &[Flat],
    slots: &mut [Slot],
    redo: &mut Vec<usize>,
) {
    let mut w = [[Vector::ZERO; 4]; LANES];
    for batch in batches {
        let lanes = batch.slots().elements();
        if !batch.wrenches(flats, &mut w) {
            redo.extend(lanes);
            continue;
        }
        for (w, &i) in w.iter().zip(lanes) {
            if is_finite4(w) {
                add_wrench(slots, entries[i].slots, w);
            } else {
                redo.push(i);
            }
        }
    }
}

/// Evaluate the elements `which` of `set` one at a time in `f64`.
fn run_scalar<E: DifferentiableElement + ForceElement>(
    set: &ElementSet<E>,
    entries: &[Entry<E>],
    which: &[usize],
    flats: &[Flat],
    slots: &mut [Slot],
    time: f64,
) -> Result<(), CoreError> {
    for &i in which {
        let e = &entries[i];
        let Some(x) = set.get(e.handle) else { continue };
        let w = x
            .generic_wrench(&unflat(&flats[e.slots[0]]), &unflat(&flats[e.slots[1]]))
            .map(|v| v.re());
        if !is_finite4(&w) {
            return Err(CoreError::NonFiniteForce {
                element: x.name().to_string(),
                time,
            });
        }
        add_wrench(slots, e.slots, &w);
    }
    Ok(())
}

fn flatten(w: &PairWrench) -> [Vector; 4] {
    [w.on_a.force, w.on_a.torque, w.on_b.force, w.on_b.torque]
}

fn is_finite4(w: &[Vector; 4]) -> bool {
    (w[0] + w[1] + w[2] + w[3]).is_finite()
}

/// The error for a body whose state `read_bodies` rejected (kept out of the hot loop).
#[cold]
#[inline(never)]
fn diverged(
    names: &HashMap<RigidBodyHandle, String>,
    h: RigidBodyHandle,
    time: f64,
    finite: bool,
    v_cap: f64,
) -> CoreError {
    CoreError::Diverged {
        body: name_of(names, h),
        time,
        what: if finite {
            format!("reached rapier's velocity cap of {v_cap} m/s (explicit instability?)")
        } else {
            "has a non-finite pose or velocity".into()
        },
    }
}

fn name_of(names: &HashMap<RigidBodyHandle, String>, h: RigidBodyHandle) -> String {
    names.get(&h).cloned().unwrap_or_else(|| format!("{h:?}"))
}

impl World {
    /// An empty world with a fixed `ground` body at the identity.
    pub fn new(options: WorldOptions) -> Self {
        let mut physics = PhysicsWorld {
            gravity: options.gravity,
            ..PhysicsWorld::default()
        };
        physics.integration_parameters.dt = options.dt;
        physics.integration_parameters.num_solver_iterations = 1;
        let ground = physics.insert_body(RigidBodyBuilder::fixed());
        let mut w = Self {
            physics,
            bushings: BushingSet::new(),
            springs: LinearSpringSet::new(),
            custom: CustomElementSet::new(),
            options,
            time: 0.0,
            ground,
            names: HashMap::new(),
            handles: HashMap::new(),
            prescribed: Vec::new(),
            previous_velocity: Vec::new(),
            current_velocity: Vec::new(),
            states: Vec::new(),
            scratch: Vec::new(),
            flat: Vec::new(),
            redo: Vec::new(),
            program: None,
            stability_cache: None,
        };
        w.names.insert(ground, "ground".into());
        w.handles.insert("ground".into(), ground);
        w
    }

    /// The fixed `ground` body.
    pub fn ground(&self) -> RigidBodyHandle {
        self.ground
    }
    /// Options.
    pub fn options(&self) -> &WorldOptions {
        &self.options
    }
    /// Change the time step \[s\].
    pub fn set_dt(&mut self, dt: f64) {
        self.options.dt = dt;
    }
    /// Change gravity [m/s²].
    pub fn set_gravity(&mut self, g: Vector) {
        self.options.gravity = g;
        self.physics.gravity = g;
    }
    /// Change the time-step policy.
    pub fn set_time_step_policy(&mut self, p: TimeStepPolicy) {
        self.options.time_step = p;
    }
    /// Simulation time \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Reset the simulation clock (e.g. before a new run).
    pub fn set_time(&mut self, t: f64) {
        self.time = t;
    }

    /// Insert a named body. It never sleeps; its mass properties are computed at once.
    pub fn insert_body(
        &mut self,
        name: &str,
        builder: RigidBodyBuilder,
    ) -> Result<RigidBodyHandle, CoreError> {
        if self.handles.contains_key(name) {
            return Err(CoreError::DuplicateBody(name.to_string()));
        }
        let h = self.physics.insert_body(builder.can_sleep(false));
        if let Some(rb) = self.physics.bodies.get_mut(h) {
            rb.recompute_mass_properties_from_colliders(&self.physics.colliders);
        }
        self.names.insert(h, name.to_string());
        self.handles.insert(name.to_string(), h);
        Ok(h)
    }
    /// A body's name (`"?"`-free: `None` if unnamed).
    pub fn body_name(&self, h: RigidBodyHandle) -> Option<&str> {
        self.names.get(&h).map(String::as_str)
    }
    /// A body by name.
    pub fn body_handle(&self, name: &str) -> Option<RigidBodyHandle> {
        self.handles.get(name).copied()
    }
    /// A body by handle.
    pub fn body(&self, h: RigidBodyHandle) -> Option<&RigidBody> {
        self.physics.bodies.get(h)
    }
    /// A mutable body.
    pub fn body_mut(&mut self, h: RigidBodyHandle) -> Option<&mut RigidBody> {
        self.physics.bodies.get_mut(h)
    }
    fn name_of(&self, h: RigidBodyHandle) -> String {
        name_of(&self.names, h)
    }

    /// Prescribe the motion of a body (made kinematic): elements see `motion(t)` exactly,
    /// including its velocity, and rapier moves the body there.
    pub fn prescribe(&mut self, h: RigidBodyHandle, motion: Prescribed) -> Result<(), CoreError> {
        let Some(rb) = self.physics.bodies.get_mut(h) else {
            return Err(CoreError::InvalidOption(format!("prescribe: no body {h:?}")));
        };
        rb.set_body_type(
            rapier3d_f64::dynamics::RigidBodyType::KinematicPositionBased,
            true,
        );
        let s = motion(self.time);
        rb.set_position(s.world_from_body, true);
        self.previous_velocity.clear();
        self.prescribed.retain(|(p, _)| *p != h);
        self.prescribed.push((h, motion));
        Ok(())
    }

    /// The state of a body as elements see it (prescribed bodies at the current time).
    pub fn state(&self, h: Option<RigidBodyHandle>) -> Option<BodyState> {
        let Some(h) = h else {
            return Some(BodyState::WORLD);
        };
        if let Some((_, m)) = self.prescribed.iter().find(|(p, _)| *p == h) {
            return Some(m(self.time));
        }
        self.physics.bodies.get(h).map(BodyState::of)
    }

    /// Every element, as trait objects, in a fixed order: bushings, springs, custom.
    pub fn elements(&self) -> impl Iterator<Item = &dyn ForceElement> {
        self.bushings
            .iter()
            .map(|(_, e)| e as &dyn ForceElement)
            .chain(self.springs.iter().map(|(_, e)| e as &dyn ForceElement))
            .chain(self.custom.iter().map(|(_, e)| e.as_ref()))
    }

    /// Estimate the largest stable explicit step from each element's stiffness and damping and the
    /// masses and inertias it connects (Gershgorin bound per body: ω² ≤ 2·Σ k/m).
    pub fn stability(&self) -> StabilityEstimate {
        struct Acc {
            k_lin: f64,
            c_lin: f64,
            k_rot: f64,
            c_rot: f64,
            top: (f64, String),
        }
        let mut acc: HashMap<RigidBodyHandle, Acc> = HashMap::new();
        for e in self.elements() {
            let [ha, hb] = e.bodies();
            let (Some(sa), Some(sb)) = (self.state(ha), self.state(hb)) else {
                continue;
            };
            let (bound, levers) = e.stiffness_bound(&sa, &sb);
            for (h, lever) in [(ha, levers[0]), (hb, levers[1])] {
                let Some(h) = h else { continue };
                let a = acc.entry(h).or_insert(Acc {
                    k_lin: 0.0,
                    c_lin: 0.0,
                    k_rot: 0.0,
                    c_rot: 0.0,
                    top: (0.0, String::new()),
                });
                a.k_lin += bound.translational;
                a.c_lin += bound.translational_damping;
                a.k_rot += bound.rotational + bound.translational * lever * lever;
                a.c_rot += bound.rotational_damping + bound.translational_damping * lever * lever;
                let contribution = bound.translational.max(bound.rotational);
                if contribution > a.top.0 {
                    a.top = (contribution, e.name().to_string());
                }
            }
        }
        let mut best = StabilityEstimate {
            omega_max: 0.0,
            critical_dt: f64::INFINITY,
            element: String::new(),
            body: String::new(),
        };
        let damping_gain = match self.options.damping_velocity {
            DampingVelocity::HalfStep => 2.0,
            DampingVelocity::Raw => 1.0,
        };
        let mut keys: Vec<_> = acc.keys().copied().collect();
        keys.sort_by_key(|h| h.into_raw_parts());
        for h in keys {
            let Some(rb) = self.physics.bodies.get(h) else {
                continue;
            };
            if !rb.is_dynamic() {
                continue;
            }
            let a = &acc[&h];
            let mp = &rb.mass_properties().local_mprops;
            let m = mp.mass();
            let i_min = mp.principal_inertia().min_element();
            let rot_locked = rb
                .locked_axes()
                .contains(rapier3d_f64::dynamics::LockedAxes::ROTATION_LOCKED);
            let mut candidates = vec![(2.0 * a.k_lin / m, 2.0 * a.c_lin / m)];
            if !rot_locked && i_min > 0.0 {
                candidates.push((2.0 * a.k_rot / i_min, 2.0 * a.c_rot / i_min));
            }
            for (w2, c_over_m) in candidates {
                let omega = w2.sqrt();
                // Symplectic Euler with explicit damping: dt ≤ (2/ω)(√(1+ζ²) − ζ), ζ = c/(2mω);
                // with k = 0 the damping alone requires dt ≤ 2m/c. The half-step velocity
                // v + ½(v − v_prev) is 2v on the alternating mode that goes unstable, so it
                // doubles the effective damping there.
                let c_over_m = c_over_m * damping_gain;
                let dt = if omega > 0.0 {
                    let zeta = c_over_m / (2.0 * omega);
                    2.0 / omega * ((1.0 + zeta * zeta).sqrt() - zeta)
                } else if c_over_m > 0.0 {
                    2.0 / c_over_m
                } else {
                    f64::INFINITY
                };
                if dt < best.critical_dt {
                    best = StabilityEstimate {
                        omega_max: omega,
                        critical_dt: dt,
                        element: a.top.1.clone(),
                        body: self.name_of(h),
                    };
                }
            }
        }
        best
    }

    fn cached_stability(&mut self) -> &StabilityEstimate {
        let key = (
            self.bushings.version(),
            self.springs.version(),
            self.custom.version(),
            self.physics.bodies.len(),
        );
        let entry = match self.stability_cache.take() {
            Some((k, s)) if k == key => (k, s),
            _ => (key, self.stability()),
        };
        &self.stability_cache.insert(entry).1
    }

    /// Number of substeps `step()` will take, or the error it will return.
    pub fn substeps(&mut self) -> Result<usize, CoreError> {
        let dt = self.options.dt;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(CoreError::InvalidOption(format!(
                "dt must be finite and > 0, got {dt}"
            )));
        }
        if self.options.time_step == TimeStepPolicy::Unchecked {
            return Ok(1);
        }
        let (safety, policy) = (self.options.stability_safety, self.options.time_step);
        let s = self.cached_stability();
        let limit = s.critical_dt * safety;
        if dt <= limit {
            return Ok(1);
        }
        match policy {
            TimeStepPolicy::Substep => Ok((dt / limit).ceil() as usize),
            _ => Err(CoreError::TimeStepTooLarge {
                dt,
                limit,
                omega_max: s.omega_max,
                element: s.element.clone(),
                body: s.body.clone(),
            }),
        }
    }

    /// Advance by `dt` (in substeps if the policy asks for them).
    pub fn step(&mut self) -> Result<(), CoreError> {
        let n = self.substeps()?;
        let h = self.options.dt / n as f64;
        for _ in 0..n {
            self.advance(h)?;
        }
        Ok(())
    }

    /// Apply all element forces for the current state without stepping (user forces are reset
    /// first). Useful to inspect `user_force()` or to drive rapier from another loop.
    pub fn apply_forces(&mut self) -> Result<(), CoreError> {
        self.read_bodies()?;
        if self.program.as_ref().is_none_or(|p| p.key != Program::key(self)) {
            self.program = Some(Program::compile(self));
        }
        let Some(program) = self.program.take() else {
            return Ok(());
        };
        let result = self.evaluate(&program);
        self.program = Some(program);
        result?;
        // One mutable access per loaded body: every mutable access puts the body on rapier's
        // modified list, which rapier's next step processes body by body.
        for s in self.scratch.iter().filter(|s| s.write) {
            if let Some(rb) = s.handle.and_then(|h| self.physics.bodies.get_mut(h)) {
                rb.reset_forces(false);
                rb.reset_torques(false);
                rb.add_force(s.wrench.force, false);
                rb.add_torque(s.wrench.torque, false);
            }
        }
        Ok(())
    }

    /// One pass over the bodies: each body's state is read once and shared by all its
    /// elements; the finiteness check and the half-step velocity are done here too.
    #[inline(never)]
    fn read_bodies(&mut self) -> Result<(), CoreError> {
        let t = self.time;
        let (v_cap, v_warn2) = self.velocity_cap();
        let half_step = self.options.damping_velocity == DampingVelocity::HalfStep;
        let keep_states = !self.custom.is_empty();
        let (slots, raw) = (&mut self.scratch, &mut self.current_velocity);
        let flats = &mut self.flat;
        slots.iter_mut().for_each(|s| s.handle = None);
        raw.iter_mut().for_each(|r| *r = None);
        if slots.is_empty() {
            slots.push(Slot::EMPTY);
            flats.push(flat(&GenericState::<f64>::WORLD));
            self.states.push(BodyState::WORLD);
        }
        for (h, rb) in self.physics.bodies.iter() {
            let i = slot_of(Some(h));
            if slots.len() <= i {
                slots.resize(i + 1, Slot::EMPTY);
                flats.resize(i + 1, flat(&GenericState::<f64>::WORLD));
                self.states.resize(i + 1, BodyState::WORLD);
            }
            if raw.len() <= i {
                raw.resize(i + 1, None);
            }
            let dynamic = rb.is_dynamic();
            let mut state = BodyState::of(rb);
            if dynamic {
                let (p, v, w) = (&state.world_from_body, state.linvel, state.angvel);
                // One sum is finite iff every term is (an overflow to ∞ is a divergence too).
                let sum = p.translation.element_sum() + p.rotation.to_array().iter().sum::<f64>();
                let finite = (sum + v.element_sum() + w.element_sum()).is_finite();
                if !finite || v.length_squared() >= v_warn2 {
                    return Err(diverged(&self.names, h, t, finite, v_cap));
                }
                raw[i] = Some((v, w));
            }
            if !self.prescribed.is_empty()
                && let Some((_, m)) = self.prescribed.iter().find(|(p, _)| *p == h)
            {
                state = m(t);
            } else if let Some(Some((v0, w0))) = self.previous_velocity.get(i).filter(|_| half_step) {
                state.linvel += 0.5 * (state.linvel - *v0);
                state.angvel += 0.5 * (state.angvel - *w0);
            }
            flats[i] = flat(&GenericState::from_state(&state));
            if keep_states {
                self.states[i] = state;
            }
            let s = &mut slots[i];
            s.handle = Some(h);
            s.wrench = Wrench::default();
            s.dynamic = dynamic;
            s.write = dynamic && (rb.user_force() != Vector::ZERO || rb.user_torque() != Vector::ZERO);
        }
        Ok(())
    }

    /// Every element's wrench for the states `read_bodies` left, summed per body.
    #[inline(never)]
    fn evaluate(&mut self, program: &Program) -> Result<(), CoreError> {
        let t = self.time;
        let (slots, flats) = (&mut self.scratch, &self.flat);
        // Every slot an element uses holds the body it expects (else find the element to blame).
        let known = !program.conflict
            && program.expected.len() <= slots.len()
            && program
                .expected
                .iter()
                .zip(slots.iter())
                .all(|(e, s)| e.is_none() || *e == s.handle);
        if !known {
            check_set(slots, &program.bushings, &self.bushings)?;
            check_set(slots, &program.springs, &self.springs)?;
            check_set(slots, &program.custom, &self.custom)?;
        }
        // Each wrench is added to its bodies as soon as it is known, in a fixed order (batches,
        // then bushings one at a time, springs likewise, custom elements); slot 0, the world,
        // collects and is never written. A batched lane that comes out non-finite (a rotation
        // beyond the kernel's branch, a spring of zero length) is redone one at a time.
        let redo = &mut self.redo;
        redo.clear();
        run_batches(&program.batches, &program.bushings, flats, slots, redo);
        redo.extend(&program.scalar_bushings);
        run_scalar(&self.bushings, &program.bushings, redo, flats, slots, t)?;
        redo.clear();
        run_batches(&program.spring_batches, &program.springs, flats, slots, redo);
        if program.spring_batches.is_empty() {
            redo.extend(0..program.springs.len());
        }
        run_scalar(&self.springs, &program.springs, redo, flats, slots, t)?;
        for e in &program.custom {
            if let Some(c) = self.custom.get(e.handle) {
                let w = flatten(&c.wrench(&self.states[e.slots[0]], &self.states[e.slots[1]]));
                if !is_finite4(&w) {
                    return Err(CoreError::NonFiniteForce {
                        element: c.name().to_string(),
                        time: t,
                    });
                }
                add_wrench(slots, e.slots, &w);
            }
        }
        Ok(())
    }

    /// Forget the velocity history used by [`DampingVelocity::HalfStep`] (call after setting
    /// velocities by hand mid-run; the next step then uses rapier's velocities as they are).
    pub fn reset_velocity_history(&mut self) {
        self.previous_velocity.clear();
    }

    fn advance(&mut self, h: f64) -> Result<(), CoreError> {
        self.apply_forces()?;
        let t_next = self.time + h;
        for (hb, m) in &self.prescribed {
            if let Some(rb) = self.physics.bodies.get_mut(*hb) {
                rb.set_next_kinematic_position(m(t_next).world_from_body);
            }
        }
        if self.options.damping_velocity == DampingVelocity::HalfStep {
            // This step's velocities become the history of the next one.
            std::mem::swap(&mut self.previous_velocity, &mut self.current_velocity);
        }
        self.physics.gravity = self.options.gravity;
        self.physics.integration_parameters.dt = h;
        self.physics.integration_parameters.num_solver_iterations = 1;
        self.physics.step();
        self.time = t_next;
        if let Some(&bad) = self.physics.quarantine().bodies().first() {
            return Err(CoreError::Diverged {
                body: self.name_of(bad),
                time: self.time,
                what: "went non-finite and was quarantined by rapier".into(),
            });
        }
        self.check_finite()
    }

    fn check_finite(&self) -> Result<(), CoreError> {
        let (v_cap, v_warn2) = self.velocity_cap();
        for (hb, rb) in self.physics.bodies.iter() {
            if !rb.is_dynamic() {
                continue;
            }
            let (v, w) = (rb.linvel(), rb.angvel());
            // One sum is finite iff every term is (an overflow to ∞ is a divergence too). The
            // pose was finite before the step (`read_bodies` checks it) and moved by these
            // velocities, so they decide. rapier clamps velocities instead of letting them
            // overflow: an explicit instability shows up as a body pinned at the cap.
            let finite = (v.element_sum() + w.element_sum()).is_finite();
            if !finite || v.length_squared() >= v_warn2 {
                return Err(diverged(&self.names, hb, self.time, finite, v_cap));
            }
        }
        Ok(())
    }

    /// rapier's velocity cap [m/s], and the squared speed (0.999 of it) taken as reaching it.
    fn velocity_cap(&self) -> (f64, f64) {
        let ip = &self.physics.integration_parameters;
        let v_cap = ip.normalized_max_linear_velocity * ip.length_unit;
        (v_cap, (0.999 * v_cap) * (0.999 * v_cap))
    }

    /// Energy bookkeeping at the current state.
    pub fn energy(&self) -> Energy {
        let mut e = Energy::default();
        for (_, rb) in self.physics.bodies.iter() {
            if !rb.is_dynamic() {
                continue;
            }
            let mp = &rb.mass_properties().local_mprops;
            let m = mp.mass();
            let v = rb.linvel();
            let w_body = rb.position().rotation.inverse() * rb.angvel();
            let i_body = mp.reconstruct_inertia_matrix();
            e.kinetic += 0.5 * m * v.length_squared() + 0.5 * w_body.dot(i_body * w_body);
            e.gravity -= m * self.options.gravity.dot(rb.center_of_mass());
        }
        for el in self.elements() {
            let [ha, hb] = el.bodies();
            if let (Some(a), Some(b)) = (self.state(ha), self.state(hb)) {
                e.elastic += el.potential_energy(&a, &b);
                e.dissipation_rate += el.dissipated_power(&a, &b);
            }
        }
        e
    }
}

/// Energy of a world \[J\] and the power its dampers dissipate \[W\].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energy {
    /// Kinetic energy of dynamic bodies.
    pub kinetic: f64,
    /// Elastic energy stored in elements.
    pub elastic: f64,
    /// Gravitational potential energy (zero at the world origin).
    pub gravity: f64,
    /// Power dissipated by element damping (≥ 0).
    pub dissipation_rate: f64,
}

impl Energy {
    /// Kinetic + elastic + gravitational.
    pub fn total(&self) -> f64 {
        self.kinetic + self.elastic + self.gravity
    }
}
