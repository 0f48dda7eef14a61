//! Joints in the linearization: equilibrium and linear model in the minimal coordinates of the
//! world's joint tree (ADR 0005).
//!
//! With θ the joint-tree coordinates ([`bushkit_core::tree::JointTree`]), the bodies' tangent
//! motion is `x = J(θ)·δθ + B·u` (u: motion of the base bodies the joints are anchored to). The
//! elements and gravity give every body's wrench W exactly as for a jointless world, with
//! `K = −∂W/∂x`, `C = −∂W/∂ẋ`, `K_fb`, `C_fb` (coupling to base bodies through elements) and the
//! block-diagonal mass matrix M. The generalized force is `Q = JᵀW` and
//!
//! ```text
//! M_r = JᵀMJ        C_r = JᵀCJ        K_r = JᵀKJ − H_θθᵀ
//! M_b,r = JᵀMB      C_b,r = Jᵀ(CB + C_fb)      K_b,r = Jᵀ(KB + K_fb) − H_uθᵀ
//! ```
//!
//! with `H[k, j] = Σ_b ∂J_{b,j}/∂z_k · W_b` over `z = [θ; u]` ([`JointTree::jacobian_derivative`]),
//! the joints' geometric stiffness (a pendulum's m·g·l). K enters unsymmetrised; `K_r` is
//! symmetrised afterwards and its relative asymmetry reported. The linear equations are
//! `M_r θ̈ + C_r θ̇ + K_r θ = −M_b,r ü − C_b,r u̇ − K_b,r u`.

use std::collections::HashMap;

use bushkit_core::rapier::dynamics::RigidBodyHandle;
use bushkit_core::rapier::math::Vector;
use bushkit_core::tree::{Coordinate, CoordinateKind, JointTree};
use bushkit_core::{BodyState, World};
use nalgebra::{DMatrix, DVector};

use crate::error::ModalError;
use crate::linear::{
    Assembled, Equilibrium, EquilibriumOptions, Layout, LinearModel, LinearizeOptions, assemble, layout,
    load_scale, mass_matrix,
};

/// The joint-coordinate dynamics of a jointed [`LinearModel`] (see the [module docs](self)).
///
/// Rows of [`Reduction::basis`] and [`Reduction::base_basis`] are the model's free coordinates
/// ([`LinearModel::dofs`]); columns of the base matrices are the model's base coordinates (6 per
/// fixed or kinematic body, as [`LinearModel::k_base`]).
#[derive(Clone, Debug)]
pub struct Reduction {
    /// The joint tree the coordinates come from.
    pub tree: JointTree,
    /// The coordinates (labels, kinds, joints), in column order.
    pub coordinates: Vec<Coordinate>,
    /// J: body tangent motion per unit coordinate (n × r).
    pub basis: DMatrix<f64>,
    /// B: body tangent motion per unit base motion (n × n_base); nonzero for bodies jointed,
    /// through their component, to a base body.
    pub base_basis: DMatrix<f64>,
    /// Reduced mass matrix `JᵀMJ` (r × r) [kg, kg·m, kg·m²].
    pub m: DMatrix<f64>,
    /// Reduced tangent stiffness `JᵀKJ − Hᵀ`, symmetrised (r × r) [N/m, N, N·m/rad].
    pub k: DMatrix<f64>,
    /// Reduced damping `JᵀCJ`, symmetrised (r × r).
    pub c: DMatrix<f64>,
    /// Stiffness coupling to the base coordinates (r × n_base).
    pub k_base: DMatrix<f64>,
    /// Damping coupling to the base coordinates (r × n_base).
    pub c_base: DMatrix<f64>,
    /// Inertial coupling to the base coordinates `JᵀMB` (r × n_base): bodies jointed to a moving
    /// base are carried by it.
    pub m_base: DMatrix<f64>,
    /// ‖K_r − K_rᵀ‖/‖K_r‖ before symmetrisation.
    pub asymmetry: f64,
}

impl Reduction {
    /// Number of joint coordinates.
    pub fn n(&self) -> usize {
        self.coordinates.len()
    }

    /// Index of a coordinate by label.
    pub fn coordinate_index(&self, label: &str) -> Option<usize> {
        self.coordinates.iter().position(|c| c.label == label)
    }
}

/// Largest rotation of one Newton step in joint coordinates \[rad\].
const MAX_TURN: f64 = 0.5;

/// The joint tree of a world with joints on its dynamic bodies; `None` for a jointless world
/// (or one whose joints all join base bodies), which keeps the body-coordinate path.
pub(crate) fn joint_tree(world: &World) -> Result<Option<JointTree>, ModalError> {
    if world.physics.impulse_joints.is_empty() {
        return Ok(None);
    }
    let tree = JointTree::from_world(world)?;
    Ok(tree.has_joints().then_some(tree))
}

/// Where the tree's rows and anchor columns are in a [`Layout`].
struct TreeMap {
    /// Model free coordinate of each tree row `6i + a` (`None`: a locked axis).
    rows: Vec<Option<usize>>,
    /// First model base coordinate of each anchor.
    anchor_cols: Vec<usize>,
}

fn tree_map(tree: &JointTree, lay: &Layout) -> Result<TreeMap, ModalError> {
    let missing =
        |h: RigidBodyHandle| ModalError::Eigen(format!("joint tree body {h:?} is not in the world"));
    let mut rows = Vec::with_capacity(6 * tree.bodies().len());
    for &h in tree.bodies() {
        let i = *lay.index_of.get(&h).ok_or_else(|| missing(h))?;
        rows.extend(lay.bodies[i].dofs);
    }
    let mut anchor_cols = Vec::with_capacity(tree.anchors().len());
    for &h in tree.anchors() {
        let i = *lay.index_of.get(&h).ok_or_else(|| missing(h))?;
        anchor_cols.push(lay.bodies[i].base.ok_or_else(|| missing(h))?);
    }
    Ok(TreeMap { rows, anchor_cols })
}

impl TreeMap {
    /// Tree rows → model free-coordinate rows.
    fn rows_to_model(&self, t: &DMatrix<f64>, n: usize) -> DMatrix<f64> {
        let mut out = DMatrix::zeros(n, t.ncols());
        for (tr, r) in self.rows.iter().enumerate() {
            if let Some(r) = r {
                out.row_mut(*r).copy_from(&t.row(tr));
            }
        }
        out
    }

    /// The anchor Jacobian (tree rows, anchor columns) → model rows and base columns.
    fn anchors_to_model(&self, t: &DMatrix<f64>, n: usize, n_base: usize) -> DMatrix<f64> {
        let rows = self.rows_to_model(t, n);
        let mut out = DMatrix::zeros(n, n_base);
        for (k, &c0) in self.anchor_cols.iter().enumerate() {
            out.columns_mut(c0, 6).copy_from(&rows.columns(6 * k, 6));
        }
        out
    }

    /// Model free-coordinate wrenches → tree rows (locked axes read as zero).
    fn wrench_to_tree(&self, w: &DVector<f64>) -> DVector<f64> {
        DVector::from_iterator(self.rows.len(), self.rows.iter().map(|r| r.map_or(0.0, |r| w[r])))
    }
}

fn states_of(lay: &Layout) -> impl Fn(RigidBodyHandle) -> BodyState + '_ {
    |h| {
        lay.index_of
            .get(&h)
            .map_or(BodyState::WORLD, |&i| lay.bodies[i].state)
    }
}

/// Everything at one operating point: the body-coordinate assembly, J and Q = JᵀW.
struct Point {
    assembled: Assembled,
    j: DMatrix<f64>,
    q: DVector<f64>,
}

fn evaluate(
    world: &World,
    tree: &JointTree,
    map: &TreeMap,
    lay: &Layout,
    gravity: Vector,
    with_matrices: bool,
) -> Result<Point, ModalError> {
    let assembled = assemble(world, lay, gravity, with_matrices)?;
    let j = map.rows_to_model(&tree.jacobian(&states_of(lay)), lay.dofs.len());
    let q = j.tr_mul(&assembled.residual);
    Ok(Point { assembled, j, q })
}

/// The contraction H of the Jacobian's derivative with the wrenches at `p`, extended
/// coordinates (r + 6·n_anchors square).
fn jacobian_derivative(tree: &JointTree, map: &TreeMap, lay: &Layout, p: &Point) -> DMatrix<f64> {
    let w = map.wrench_to_tree(&p.assembled.residual);
    tree.jacobian_derivative(&states_of(lay), &w)
}

/// `JᵀKJ − H_θθᵀ` (unsymmetrised).
fn reduced_stiffness(p: &Point, h: &DMatrix<f64>) -> DMatrix<f64> {
    let r = p.j.ncols();
    let mut k = p.j.tr_mul(&(&p.assembled.k * &p.j));
    for a in 0..r {
        for b in 0..r {
            k[(a, b)] -= h[(b, a)];
        }
    }
    k
}

fn coordinate_body(world: &World, c: &Coordinate) -> String {
    world
        .body_name(c.body)
        .map_or_else(|| format!("{:?}", c.body), str::to_string)
}

fn worst(q: &DVector<f64>) -> usize {
    let mut best = (0.0, 0);
    for (i, x) in q.iter().enumerate() {
        if x.abs() >= best.0 {
            best = (x.abs(), i);
        }
    }
    best.1
}

fn set_states(lay: &mut Layout, states: &HashMap<RigidBodyHandle, BodyState>) {
    for b in lay.bodies.iter_mut() {
        if let Some(s) = states.get(&b.handle) {
            b.state = *s;
        }
    }
}

/// Static equilibrium in joint coordinates: Newton on `Q(θ) = 0` with `K_r`, backtracking line
/// search, poses moved by [`JointTree::advance`].
pub(crate) fn equilibrium(
    world: &World,
    opts: &EquilibriumOptions,
    tree: &JointTree,
) -> Result<Equilibrium, ModalError> {
    let start = Equilibrium::current(world, opts.gravity);
    let gravity = start.gravity;
    let mut states = start.states;
    for s in states.values_mut() {
        s.linvel = Vector::ZERO;
        s.angvel = Vector::ZERO;
    }
    if tree.n_coordinates() == 0 {
        return Err(ModalError::NoDofs);
    }
    let mut lay = layout(world, &states);
    let map = tree_map(tree, &lay)?;
    let tol = opts.tolerance * load_scale(&lay, gravity);
    let mut p = evaluate(world, tree, &map, &lay, gravity, true)?;
    let mut norm = p.q.amax();
    let mut iterations = 0;
    while norm > tol {
        if iterations >= opts.max_iterations {
            let c = &tree.coordinates()[worst(&p.q)];
            return Err(ModalError::NoEquilibrium {
                iterations,
                residual: norm,
                tolerance: tol,
                body: coordinate_body(world, c),
            });
        }
        iterations += 1;
        let h = jacobian_derivative(tree, &map, &lay, &p);
        let k = reduced_stiffness(&p, &h);
        let dq = newton_step(&k, &p.q, tol).map_err(|i| unconstrained(world, tree, i, p.q[i]))?;
        // A trust region on the angles: a Newton step of more than MAX_TURN rad (far from the
        // equilibrium, or along a soft mechanism) is scaled down, keeping its direction.
        let turn = tree
            .coordinates()
            .iter()
            .zip(dq.iter())
            .filter(|(c, _)| {
                !matches!(
                    c.kind,
                    CoordinateKind::Prismatic | CoordinateKind::RootTranslation(_)
                )
            })
            .fold(0.0f64, |m, (_, x)| m.max(x.abs()));
        let dq = if turn > MAX_TURN {
            dq * (MAX_TURN / turn)
        } else {
            dq
        };
        let mut step = 1.0;
        loop {
            let mut trial = states.clone();
            tree.advance(&mut trial, &(&dq * step));
            set_states(&mut lay, &trial);
            let tn = evaluate(world, tree, &map, &lay, gravity, false)?.q.amax();
            if tn < norm || step < 1e-6 {
                states = trial;
                break;
            }
            step *= 0.5;
        }
        set_states(&mut lay, &states);
        p = evaluate(world, tree, &map, &lay, gravity, true)?;
        norm = p.q.amax();
    }
    Ok(Equilibrium {
        states: lay.bodies.iter().map(|b| (b.handle, b.state)).collect(),
        gravity,
        residual: norm,
        tolerance: tol,
        iterations,
    })
}

/// The Newton step `K dq = Q`. A singular K (a mechanism, free components) takes the
/// minimum-norm step of the pseudo-inverse, which is exact when Q has no component the stiffness
/// cannot react (internal forces of a free component, a mechanism at rest); otherwise (an
/// unreacted part above the tolerance and 10⁻⁶ of Q) the coordinate with the largest unreacted
/// generalized force is returned.
fn newton_step(k: &DMatrix<f64>, q: &DVector<f64>, tol: f64) -> Result<DVector<f64>, usize> {
    let scale = q.amax();
    let solved = |d: &DVector<f64>| d.iter().all(|x| x.is_finite()) && (k * d - q).amax() <= 1e-9 * scale;
    if let Some(d) = k.clone().lu().solve(q).filter(solved) {
        return Ok(d);
    }
    let svd = k.clone().svd(true, true);
    let smax = svd.singular_values.max();
    let d = svd
        .solve(q, 1e-10 * smax)
        .ok()
        .filter(|d| d.iter().all(|x| x.is_finite()));
    let unreacted = match &d {
        Some(d) => q - k * d,
        None => q.clone(),
    };
    match d {
        Some(d) if unreacted.amax() <= (1e-6 * scale).max(tol) => Ok(d),
        _ => Err(worst(&unreacted)),
    }
}

fn unconstrained(world: &World, tree: &JointTree, i: usize, load: f64) -> ModalError {
    let c = &tree.coordinates()[i];
    ModalError::Unconstrained {
        what: format!(
            "joint coordinate '{}' (body '{}') against its generalized force {load:.3e} N or N·m",
            c.label,
            coordinate_body(world, c)
        ),
    }
}

/// `Q = JᵀW` at the states of `eq`.
pub(crate) fn generalized_force(
    world: &World,
    eq: &Equilibrium,
    tree: &JointTree,
) -> Result<DVector<f64>, ModalError> {
    let lay = layout(world, &eq.states);
    let map = tree_map(tree, &lay)?;
    Ok(evaluate(world, tree, &map, &lay, eq.gravity, false)?.q)
}

fn symmetric(a: &DMatrix<f64>) -> DMatrix<f64> {
    (a + a.transpose()) * 0.5
}

/// Linearize a jointed world at an equilibrium of its generalized force.
pub(crate) fn linearize(
    world: &World,
    eq: &Equilibrium,
    opts: &LinearizeOptions,
    tree: JointTree,
) -> Result<LinearModel, ModalError> {
    let lay = layout(world, &eq.states);
    let (n, n_base, r) = (lay.dofs.len(), lay.n_base, tree.n_coordinates());
    if r == 0 {
        return Err(ModalError::NoDofs);
    }
    let map = tree_map(&tree, &lay)?;
    let p = evaluate(world, &tree, &map, &lay, eq.gravity, true)?;
    let residual = p.q.amax();
    let tol = opts.tolerance * load_scale(&lay, eq.gravity);
    if residual > tol {
        let c = &tree.coordinates()[worst(&p.q)];
        return Err(ModalError::NotEquilibrium {
            residual,
            tolerance: tol,
            body: coordinate_body(world, c),
        });
    }
    let b = map.anchors_to_model(&tree.anchor_jacobian(&states_of(&lay)), n, n_base);
    let h = jacobian_derivative(&tree, &map, &lay, &p);
    let m = mass_matrix(&lay);
    let j = &p.j;
    let a = &p.assembled;
    let k_raw = reduced_stiffness(&p, &h);
    let asymmetry = (&k_raw - k_raw.transpose()).norm() / k_raw.norm().max(f64::MIN_POSITIVE);
    let mut k_base = j.tr_mul(&(&a.k * &b + &a.k_base));
    for (kk, &c0) in map.anchor_cols.iter().enumerate() {
        for i in 0..6 {
            for col in 0..r {
                k_base[(col, c0 + i)] -= h[(r + 6 * kk + i, col)];
            }
        }
    }
    let reduction = Reduction {
        coordinates: tree.coordinates().to_vec(),
        m: symmetric(&j.tr_mul(&(&m * j))),
        k: symmetric(&k_raw),
        c: symmetric(&j.tr_mul(&(&a.c * j))),
        k_base,
        c_base: j.tr_mul(&(&a.c * &b + &a.c_base)),
        m_base: j.tr_mul(&(&m * &b)),
        basis: p.j.clone(),
        base_basis: b,
        asymmetry,
        tree,
    };
    let Point { assembled, .. } = p;
    Ok(LinearModel {
        m,
        k: symmetric(&assembled.k),
        c: symmetric(&assembled.c),
        k_base: assembled.k_base,
        c_base: assembled.c_base,
        dofs: lay.dofs,
        bodies: lay.bodies,
        elements: assembled.elements,
        asymmetry,
        gravity: eq.gravity,
        residual,
        reduction: Some(reduction),
    })
}
