//! Assembly of closed loops: the configuration nearest a world's pose that minimises the elastic
//! energy of its elements, over its joint-tree coordinates, gravity off.
//!
//! A model imported with its loops open (a mechanism whose loops are closed by bushings, posed
//! with every joint at zero) stores a large elastic energy; simulated from there, the first
//! steps release it violently. [`assemble`] closes the loops first, as Drake's examples do with
//! inverse kinematics. It is a Levenberg–Marquardt Newton on the potential `V(θ)`:
//!
//! ```text
//! ∇V = −Q = −JᵀW          ∇²V ≈ K_r (the reduced tangent stiffness, ADR 0005)
//! (K_r + λ·D)·Δθ = Q       D = diag(max(|K_r,ii|, 10⁻⁹·max|K_r,ii|))
//! ```
//!
//! A step is accepted only when it lowers the energy (ratio of actual to predicted decrease
//! above 10⁻⁴); λ grows fourfold on a rejection and shrinks threefold on a good step, and a
//! matrix that is not positive definite (a Cholesky failure) raises λ too. The iteration hence
//! descends to a minimum of the energy, not to a saddle of the force residual. Rotations are
//! limited to 0.5 rad per step. Joint limits are not enforced; the joints outside theirs are
//! reported. A world without joints is assembled the same way in body coordinates.

use std::collections::HashMap;

use bushkit_core::rapier::dynamics::{JointAxis, RigidBodyHandle};
use bushkit_core::rapier::math::Vector;
use bushkit_core::tree::{CoordinateKind, JointKind};
use bushkit_core::{BodyState, World};
use nalgebra::{DMatrix, DVector};

use crate::error::ModalError;
use crate::linear::{Equilibrium, LinearizeOptions, linearize_with};
use crate::reduction;

/// Options of [`assemble`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AssembleOptions {
    /// Convergence: the largest generalized force `|Q|∞` [N, N·m] at most this, relative to the
    /// load scale (the total weight of the dynamic bodies under the world's gravity, or 1 N).
    pub tolerance: f64,
    /// Iteration limit (accepted and rejected steps together).
    pub max_iterations: usize,
    /// Keep revolute and prismatic joints within their limits (a joint outside them at the start
    /// may move towards them, not further away). `false`: limits are only reported.
    pub respect_limits: bool,
}

impl Default for AssembleOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-9,
            max_iterations: 500,
            respect_limits: false,
        }
    }
}

/// A joint outside its limits after [`assemble`] (limits are reported, not enforced).
#[derive(Clone, Debug, PartialEq)]
pub struct LimitViolation {
    /// The joint, `"<parent>-><child>"`.
    pub joint: String,
    /// Its position: angle \[rad\] (revolute) or slide \[m\] (prismatic).
    pub value: f64,
    /// The lower and upper limit, same units.
    pub limits: [f64; 2],
}

/// The result of [`assemble`]: the assembled pose and what it cost.
#[derive(Clone, Debug)]
pub struct Assembly {
    /// The assembled pose, at rest, gravity zero ([`Equilibrium::apply_to`] moves a world there).
    pub equilibrium: Equilibrium,
    /// Elastic energy of the elements at the world's pose \[J\].
    pub energy_before: f64,
    /// Elastic energy at the assembled pose \[J\].
    pub energy_after: f64,
    /// The bushing with the largest translational deflection `|δ_xyz − δ₀_xyz|` at the assembled
    /// pose, and that deflection \[m\] (`None` without bushings).
    pub largest_deflection: Option<(String, f64)>,
    /// The largest rotational deflection `|δ_rxyz − δ₀_rxyz|` of any bushing \[rad\].
    pub largest_rotation: f64,
    /// The smallest eigenvalue of the symmetrised tangent stiffness at the assembled pose
    /// [N/m, N·m/rad]: ≥ 0 (to rounding) at a minimum; zero for mechanisms and free bodies.
    pub min_stiffness: f64,
    /// The largest eigenvalue of the same matrix, for scale.
    pub max_stiffness: f64,
    /// Joints outside their limits at the assembled pose.
    pub limit_violations: Vec<LimitViolation>,
    /// `|Q|∞` reached the tolerance. `false` when the energy could not be lowered any further
    /// before (the iteration stalled at rounding level): see `equilibrium.residual`.
    pub converged: bool,
}

/// Close the loops of `world`: the pose nearest the current one that minimises the elements'
/// elastic energy, gravity off (see the [module docs](self)). The world is not changed.
///
/// # Errors
/// [`ModalError::NoDofs`] without free coordinates, [`ModalError::Tree`] when the joints do not
/// form a tree, [`ModalError::NoEquilibrium`] when the iteration limit is reached (naming the
/// body with the largest generalized force).
pub fn assemble(world: &World, opts: &AssembleOptions) -> Result<Assembly, ModalError> {
    // A joint tree that cannot be built is refused before any work.
    reduction::joint_tree(world)?;
    let mut eq = Equilibrium::current(world, false);
    for s in eq.states.values_mut() {
        s.linvel = Vector::ZERO;
        s.angvel = Vector::ZERO;
    }
    let weight: f64 = world
        .physics
        .bodies
        .iter()
        .filter(|(_, rb)| rb.is_dynamic())
        .map(|(_, rb)| rb.mass())
        .sum::<f64>()
        * world.options().gravity.length();
    let tol = opts.tolerance * weight.max(1.0);
    eq.tolerance = tol;
    let energy_before = elastic_energy(world, &eq.states);
    let mut energy = energy_before;
    let mut point = tangent(world, &eq)?;
    let mut bounds = Bounds::default();
    if opts.respect_limits {
        // Joints outside their limits start at the middle of their range; from there the
        // descent keeps every joint within its limits.
        let b = Bounds::new(world, &point, &eq);
        let mut dq = DVector::zeros(point.q.len());
        for (&(i, s, x, _, _), &[lo, hi]) in b.limited.iter().zip(&b.raw) {
            if x < lo || x > hi {
                dq[i] = s * (0.5 * (lo + hi) - x);
            }
        }
        if dq.amax() > 0.0 {
            eq = point.moved(&eq, &dq);
            point = tangent(world, &eq)?;
        }
        energy = elastic_energy(world, &eq.states);
        bounds = Bounds::new(world, &point, &eq);
    }
    let mut lambda = 1e-3;
    let mut iterations = 0;
    let mut converged = false;
    loop {
        let active = bounds.active(&point.q);
        let mut q = point.q.clone();
        for &i in &active {
            q[i] = 0.0;
        }
        let norm = q.amax();
        if norm <= tol {
            converged = true;
            break;
        }
        if iterations >= opts.max_iterations {
            return Err(ModalError::NoEquilibrium {
                iterations,
                residual: norm,
                tolerance: tol,
                body: point.worst_body(world),
            });
        }
        iterations += 1;
        let mut k = point.k.clone();
        for &i in &active {
            k.row_mut(i).fill(0.0);
            k.column_mut(i).fill(0.0);
            k[(i, i)] = 1.0;
        }
        let Some(dq) = damped_step(&k, &q, &mut lambda) else {
            return Err(ModalError::Eigen(
                "assembly: the damped stiffness stays indefinite for every damping factor".into(),
            ));
        };
        let dq = bounds.clamp(limit_turn(&point, dq));
        let predicted = point.q.dot(&dq) - 0.5 * dq.dot(&(&point.k * &dq));
        let trial = point.moved(&eq, &dq);
        let e_trial = elastic_energy(world, &trial.states);
        let ratio = (energy - e_trial) / predicted.max(f64::MIN_POSITIVE);
        if e_trial.is_finite() && e_trial <= energy && ratio > 1e-4 {
            bounds.advance(&dq);
            eq = trial;
            energy = e_trial;
            point = tangent(world, &eq)?;
            if ratio > 0.75 {
                lambda = (lambda / 3.0).max(1e-12);
            }
        } else {
            lambda *= 4.0;
            if lambda > 1e12 {
                // No descent left along the damped directions: the force is at rounding level.
                break;
            }
        }
    }
    eq.iterations = iterations;
    let active = bounds.active(&point.q);
    eq.residual = (0..point.q.len())
        .filter(|i| !active.contains(i))
        .fold(0.0f64, |m, i| m.max(point.q[i].abs()));
    let sym = (&point.k + point.k.transpose()) * 0.5;
    let eig = sym.symmetric_eigenvalues();
    let (largest_deflection, largest_rotation) = deflections(world, &eq.states);
    Ok(Assembly {
        limit_violations: limit_violations(world, &eq.states),
        energy_before,
        energy_after: energy,
        largest_deflection,
        largest_rotation,
        min_stiffness: eig.min(),
        max_stiffness: eig.max(),
        equilibrium: eq,
        converged,
    })
}

/// Generalized force and tangent stiffness at one pose, in the coordinates of the dynamics.
struct Tangent {
    q: DVector<f64>,
    k: DMatrix<f64>,
    /// Rotation coordinates (limited per step).
    angular: Vec<bool>,
    /// Body of each coordinate.
    bodies: Vec<RigidBodyHandle>,
    model: crate::linear::LinearModel,
}

impl Tangent {
    fn moved(&self, eq: &Equilibrium, dq: &DVector<f64>) -> Equilibrium {
        self.model.perturbed_coordinates(eq, dq)
    }

    fn worst_body(&self, world: &World) -> String {
        let i = self.q.iamax();
        self.bodies
            .get(i)
            .and_then(|h| world.body_name(*h))
            .map_or_else(|| format!("coordinate {i}"), str::to_string)
    }
}

fn tangent(world: &World, eq: &Equilibrium) -> Result<Tangent, ModalError> {
    let model = linearize_with(
        world,
        eq,
        &LinearizeOptions {
            tolerance: f64::INFINITY,
        },
    )?;
    let q = crate::linear::generalized_residual(world, eq)?;
    let (k, angular, bodies) = match &model.reduction {
        Some(red) => (
            red.k.clone(),
            red.coordinates
                .iter()
                .map(|c| {
                    !matches!(
                        c.kind,
                        CoordinateKind::Prismatic | CoordinateKind::RootTranslation(_)
                    )
                })
                .collect(),
            red.coordinates.iter().map(|c| c.body).collect(),
        ),
        None => (
            model.k.clone(),
            model.dofs.iter().map(|(_, a)| a.index() >= 3).collect(),
            model.dofs.iter().map(|(b, _)| model.bodies[*b].handle).collect(),
        ),
    };
    Ok(Tangent {
        q,
        k,
        angular,
        bodies,
        model,
    })
}

/// Largest rotation of one step \[rad\].
const MAX_TURN: f64 = 0.5;

fn limit_turn(p: &Tangent, dq: DVector<f64>) -> DVector<f64> {
    let turn = dq
        .iter()
        .zip(&p.angular)
        .filter(|(_, a)| **a)
        .fold(0.0f64, |m, (x, _)| m.max(x.abs()));
    if turn > MAX_TURN {
        dq * (MAX_TURN / turn)
    } else {
        dq
    }
}

/// `(K + λD)·Δθ = Q` by Cholesky, raising λ until the matrix is positive definite.
fn damped_step(k: &DMatrix<f64>, q: &DVector<f64>, lambda: &mut f64) -> Option<DVector<f64>> {
    let n = k.nrows();
    let dmax = (0..n).map(|i| k[(i, i)].abs()).fold(0.0f64, f64::max).max(1e-300);
    let d: Vec<f64> = (0..n).map(|i| k[(i, i)].abs().max(1e-9 * dmax)).collect();
    let sym = (k + k.transpose()) * 0.5;
    for _ in 0..80 {
        let mut a = sym.clone();
        for (i, di) in d.iter().enumerate() {
            a[(i, i)] += *lambda * di;
        }
        if let Some(ch) = a.cholesky() {
            let x = ch.solve(q);
            if x.iter().all(|v| v.is_finite()) {
                return Some(x);
            }
        }
        *lambda = (*lambda * 4.0).max(1e-6);
    }
    None
}

fn state_in(
    world: &World,
    states: &HashMap<RigidBodyHandle, BodyState>,
    h: Option<RigidBodyHandle>,
) -> Option<BodyState> {
    match h {
        Some(h) => states.get(&h).copied().or_else(|| world.state(Some(h))),
        None => Some(BodyState::WORLD),
    }
}

/// Σ elastic energy of the world's elements at `states` \[J\].
fn elastic_energy(world: &World, states: &HashMap<RigidBodyHandle, BodyState>) -> f64 {
    world
        .elements()
        .filter_map(|el| {
            let [a, b] = el.bodies();
            Some(el.potential_energy(&state_in(world, states, a)?, &state_in(world, states, b)?))
        })
        .sum()
}

fn deflections(world: &World, states: &HashMap<RigidBodyHandle, BodyState>) -> (Option<(String, f64)>, f64) {
    let mut largest: Option<(String, f64)> = None;
    let mut rot = 0.0f64;
    for (_, b) in world.bushings.iter() {
        let (Some(sa), Some(sc)) = (
            state_in(world, states, b.body_a()),
            state_in(world, states, b.body_c()),
        ) else {
            continue;
        };
        let (_, d) = b.generalized_force(&sa, &sc);
        let e: Vec<f64> = (0..6).map(|i| d.value[i] - b.rest_offset()[i]).collect();
        let t = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
        rot = rot.max((e[3] * e[3] + e[4] * e[4] + e[5] * e[5]).sqrt());
        if largest.as_ref().is_none_or(|(_, m)| t > *m) {
            largest = Some((b.name().to_string(), t));
        }
    }
    (largest, rot)
}

/// Joint limits as bounds on the coordinates (see [`AssembleOptions::respect_limits`]).
#[derive(Default)]
struct Bounds {
    /// Per limited coordinate: index, sign of the joint position per unit coordinate, position,
    /// lower and upper bound (the start position widens a bound it violates).
    limited: Vec<(usize, f64, f64, f64, f64)>,
    /// The joints' own limits, per entry of `limited`.
    raw: Vec<[f64; 2]>,
}

impl Bounds {
    fn new(world: &World, p: &Tangent, eq: &Equilibrium) -> Self {
        let Some(red) = &p.model.reduction else {
            return Self::default();
        };
        let mut limited = Vec::new();
        let mut raw = Vec::new();
        for (i, c) in red.coordinates.iter().enumerate() {
            let Some(joint) = c.joint else { continue };
            if !matches!(c.kind, CoordinateKind::Revolute | CoordinateKind::Prismatic) {
                continue;
            }
            let Some((x0, [lo, hi])) = joint_position(world, &eq.states, joint, c.kind) else {
                continue;
            };
            // The sign of the joint position per unit coordinate (the tree's parent may be the
            // joint's second body).
            let mut dq = DVector::zeros(red.coordinates.len());
            dq[i] = 1e-6;
            let moved = p.model.perturbed_coordinates(eq, &dq);
            let Some((x1, _)) = joint_position(world, &moved.states, joint, c.kind) else {
                continue;
            };
            let sign = if x1 >= x0 { 1.0 } else { -1.0 };
            if lo <= hi {
                limited.push((i, sign, x0, lo.min(x0), hi.max(x0)));
                raw.push([lo, hi]);
            }
        }
        Self { limited, raw }
    }

    /// Coordinates at a bound whose force pushes outwards.
    fn active(&self, q: &DVector<f64>) -> Vec<usize> {
        let eps = 1e-12;
        self.limited
            .iter()
            .filter(|(i, s, x, lo, hi)| {
                let push = s * q[*i];
                (*x <= lo + eps && push < 0.0) || (*x >= hi - eps && push > 0.0)
            })
            .map(|l| l.0)
            .collect()
    }

    /// A step cut back so that no limited coordinate leaves its bounds.
    fn clamp(&self, mut dq: DVector<f64>) -> DVector<f64> {
        for &(i, s, x, lo, hi) in &self.limited {
            let target = (x + s * dq[i]).clamp(lo, hi);
            dq[i] = s * (target - x);
        }
        dq
    }

    /// Record an accepted step; a bound violated at the start tightens as the joint moves in.
    fn advance(&mut self, dq: &DVector<f64>) {
        for l in self.limited.iter_mut() {
            l.2 = (l.2 + l.1 * dq[l.0]).clamp(l.3, l.4);
        }
    }
}

/// A revolute joint's angle \[rad\] (wrapped to (−π, π]) or a prismatic joint's slide \[m\] at
/// `states`, with its limits (`None` without limits).
fn joint_position(
    world: &World,
    states: &HashMap<RigidBodyHandle, BodyState>,
    handle: bushkit_core::rapier::dynamics::ImpulseJointHandle,
    kind: CoordinateKind,
) -> Option<(f64, [f64; 2])> {
    let j = world.physics.impulse_joints.get(handle)?;
    let axis = match kind {
        CoordinateKind::Revolute => JointAxis::AngX,
        CoordinateKind::Prismatic => JointAxis::LinX,
        _ => return None,
    };
    let lim = j.data.limits(axis)?;
    let s1 = state_in(world, states, Some(j.body1()))?;
    let s2 = state_in(world, states, Some(j.body2()))?;
    let rel =
        (s1.world_from_body * j.data.local_frame1).inverse() * (s2.world_from_body * j.data.local_frame2);
    let value = if axis == JointAxis::AngX {
        let a = 2.0 * rel.rotation.x.atan2(rel.rotation.w);
        (a + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
    } else {
        rel.translation.x
    };
    Some((value, [lim.min, lim.max]))
}

fn limit_violations(world: &World, states: &HashMap<RigidBodyHandle, BodyState>) -> Vec<LimitViolation> {
    let Ok(Some(tree)) = reduction::joint_tree(world) else {
        return Vec::new();
    };
    let name = |h: RigidBodyHandle| {
        world
            .body_name(h)
            .map_or_else(|| format!("#{}", h.into_raw_parts().0), str::to_string)
    };
    let mut out = Vec::new();
    for (handle, kind) in tree.joints() {
        let kind = match kind {
            JointKind::Revolute => CoordinateKind::Revolute,
            JointKind::Prismatic => CoordinateKind::Prismatic,
            _ => continue,
        };
        let (Some(j), Some((value, [lo, hi]))) = (
            world.physics.impulse_joints.get(handle),
            joint_position(world, states, handle, kind),
        ) else {
            continue;
        };
        let tol = 1e-9 * (1.0 + lo.abs().max(hi.abs()));
        if value < lo - tol || value > hi + tol {
            out.push(LimitViolation {
                joint: format!("{}->{}", name(j.body1()), name(j.body2())),
                value,
                limits: [lo, hi],
            });
        }
    }
    out
}
