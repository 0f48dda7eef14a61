//! A generic description of modes: what the assembly does (vertical, pitch, torsion, …) relative
//! to axes the model declares, and where the strain is, by region tags the model declares.
//!
//! Nothing here knows a body by its name or assumes a coordinate axis is "up": the caller gives
//! [`Axes`] (`up` and `forward`, any unit directions) and, optionally, a region tag per body or
//! element. A study maps these generic words to its own vocabulary from the shares kept in each
//! [`ModeDescription`].
//!
//! # Energies
//!
//! The tangent coordinates of [`LinearModel`] are, per free body b, the translation `x_b` of its
//! centre of mass and a small rotation `θ_b` about it, both in world axes. For a mass-normalised
//! shape φ and the axis basis `E = [up, forward, lateral]` (rows, orthonormal):
//!
//! * **Kinetic shares** ([`ModeDescription::kinetic`]): per body, `q = (Eᵀ·x_b, Eᵀ·θ_b)` and
//!   `M' = blockdiag(E, E)·M_b·blockdiag(E, E)ᵀ`; the share of direction k is `|q_k (M' q)_k|`,
//!   summed over bodies and normalised to 1. Translations contribute `m (x_b·e_k)²` exactly;
//!   a rotation share takes the absolute value because an inertia that is not diagonal in the
//!   declared axes couples rotation directions.
//! * **Rigid fit** ([`ModeDescription::rigid_fit`]): the mass-weighted least-squares rigid motion
//!   `α = (RᵀMR)⁺ RᵀMφ` of all free bodies about their common centre of mass (`R` from
//!   [`rigid_directions`]), split over the declared axes the same way. About the centre of mass
//!   `RᵀMR = blockdiag(m_tot·I, J)`, so this is the engine-mount "kinetic energy distribution" of
//!   the assembly as one body. [`ModeDescription::rigid_fraction`] = `αᵀRᵀMRα / φᵀMφ` says how
//!   close the shape is to that rigid motion (1 for a single body).
//! * **Strain shares**: per element, `U_e = max(0, ½ φ_eᵀ K_e φ_e)` with `K_e` the element's
//!   tangent stiffness ([`ElementStiffness`](crate::ElementStiffness)); negative values (from the
//!   geometric stiffness of preloaded elements) are clamped so that shares stay in [0, 1].
//!   Elements touching a base body or the world frame are the base.
//!
//! # Motion
//!
//! * zero frequency → [`Motion::RigidBody`];
//! * base strain share ≥ [`ClassifyOptions::base_strain_threshold`] (the assembly moves as one
//!   body on its base): the largest of the six rigid-fit shares → [`Motion::Vertical`],
//!   [`Motion::ForeAft`], [`Motion::Lateral`], [`Motion::Yaw`], [`Motion::Roll`],
//!   [`Motion::Pitch`] (the mode's own kinetic shares when `rigid_fraction < 0.5`: a body
//!   vibrating on its mount while the rest of the assembly hardly moves);
//! * otherwise (internal elements carry the strain): the largest of four kinetic groups —
//!   along up → [`Motion::Axial`]; along forward + about lateral → [`Motion::ForeAftBending`];
//!   along lateral + about forward → [`Motion::LateralBending`]; about up → [`Motion::Torsion`].
//!
//! # Region
//!
//! An element's strain goes to its own tag if [`ClassifyOptions::element_regions`] names it, else
//! half to the tag of each of its two bodies ([`ClassifyOptions::body_regions`]; a body without a
//! tag counts as [`UNTAGGED`]); base elements go to [`BASE`]. The region is the tag with the
//! largest share; `None` when that is [`UNTAGGED`] or the mode strains nothing.

use std::collections::BTreeMap;

use bushkit_core::rapier::math::Vector;
use nalgebra::{DMatrix, DVector, Matrix6, Vector6};

use crate::error::ModalError;
use crate::linear::LinearModel;
use crate::modes::{Modes, rigid_directions};

/// Region name of the strain in elements attached to a base body or to the world frame.
pub const BASE: &str = "base";
/// Region name of the strain in bodies (and elements) that carry no tag.
pub const UNTAGGED: &str = "untagged";

/// Below this |forward'| (after removing its component along up) the axes count as parallel.
const PARALLEL_TOLERANCE: f64 = 1e-6;

/// The declared directions of an assembly: `up`, `forward` and `lateral = up × forward`, unit
/// vectors in world axes, orthonormal and right-handed (`up × forward = lateral`,
/// `forward × lateral = up`). For y up and z forward, lateral is +x; for z up and x forward,
/// lateral is +y.
///
/// The fields are private so that an `Axes` is always orthonormal: build it with [`Axes::new`]
/// or [`Axes::from_gravity`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axes {
    up: Vector,
    forward: Vector,
}

impl Axes {
    /// y up, z forward, x lateral: the convention of a world without gravity.
    pub const Y_UP_Z_FORWARD: Axes = Axes {
        up: Vector::Y,
        forward: Vector::Z,
    };

    /// Axes from an up and a forward direction (any length and direction). Both are normalised;
    /// a forward that is not perpendicular to up keeps only its perpendicular part
    /// (Gram–Schmidt), so `up` is exact and `forward` is the nearest perpendicular direction.
    ///
    /// Errors: [`ModalError::ZeroAxis`] when either is zero or not finite,
    /// [`ModalError::ParallelAxes`] when they are (anti)parallel.
    pub fn new(up: Vector, forward: Vector) -> Result<Self, ModalError> {
        for (name, v) in [("up", up), ("forward", forward)] {
            let len = v.length();
            if !len.is_finite() || len <= 0.0 {
                return Err(ModalError::ZeroAxis {
                    axis: name,
                    value: v.to_array(),
                });
            }
        }
        Self::orthonormal(up, forward).ok_or(ModalError::ParallelAxes {
            up: up.to_array(),
            forward: forward.to_array(),
        })
    }

    fn orthonormal(up: Vector, forward: Vector) -> Option<Self> {
        let up = up.normalize();
        let forward = forward.normalize();
        let perpendicular = forward - up * forward.dot(up);
        if perpendicular.length() < PARALLEL_TOLERANCE {
            return None;
        }
        Some(Self {
            up,
            forward: perpendicular.normalize(),
        })
    }

    /// Axes from gravity [m/s²]: up opposite to gravity, +y when there is no gravity (zero or
    /// not finite). Forward is +z when up is closest to ±y and +x otherwise, except that an up
    /// closest to ±x takes +z (+x would be parallel to it); forward keeps only its part
    /// perpendicular to up. So y-up gravity gives y up, z forward, x lateral; z-up gravity gives
    /// z up, x forward, y lateral.
    pub fn from_gravity(gravity: Vector) -> Self {
        let len = gravity.length();
        if !len.is_finite() || len <= 0.0 {
            return Self::Y_UP_Z_FORWARD;
        }
        let up = -gravity / len;
        let a = up.abs();
        let forward = if a.y >= a.x && a.y >= a.z {
            Vector::Z
        } else if a.z >= a.x {
            Vector::X
        } else {
            Vector::Z
        };
        // The chosen forward is a non-dominant axis of up, so |forward'|² ≥ ½: never parallel.
        Self::orthonormal(up, forward).unwrap_or(Self::Y_UP_Z_FORWARD)
    }

    /// Unit up direction, world axes.
    pub fn up(&self) -> Vector {
        self.up
    }

    /// Unit forward direction, world axes (perpendicular to up).
    pub fn forward(&self) -> Vector {
        self.forward
    }

    /// Unit lateral direction `up × forward`, world axes.
    pub fn lateral(&self) -> Vector {
        self.up.cross(self.forward)
    }

    /// `blockdiag(E, E)` with `E` the rows up, forward, lateral: maps a world (translation,
    /// rotation) 6-vector to its components along/about up, forward, lateral.
    fn basis6(&self) -> Matrix6<f64> {
        let rows = [self.up(), self.forward(), self.lateral()];
        let mut b = Matrix6::zeros();
        for (k, r) in rows.iter().enumerate() {
            for j in 0..3 {
                b[(k, j)] = r[j];
                b[(3 + k, 3 + j)] = r[j];
            }
        }
        b
    }
}

impl Default for Axes {
    fn default() -> Self {
        Self::Y_UP_Z_FORWARD
    }
}

/// Options for [`describe`] and [`describe_mode`].
#[derive(Clone, Debug, PartialEq)]
pub struct ClassifyOptions {
    /// Declared up/forward/lateral directions.
    pub axes: Axes,
    /// Region tag of each body, by body name (as in [`BodyInfo::name`](crate::BodyInfo::name)).
    /// Bodies not listed are [`UNTAGGED`]; a region is never derived from a name.
    pub body_regions: BTreeMap<String, String>,
    /// Region tag of an element, by element name, overriding the tags of its two bodies.
    pub element_regions: BTreeMap<String, String>,
    /// Base strain share from which a mode is a motion of the whole assembly on its base
    /// (rigid-like) rather than a deformation (default 0.5: most of the strain).
    pub base_strain_threshold: f64,
}

impl Default for ClassifyOptions {
    fn default() -> Self {
        Self {
            axes: Axes::default(),
            body_regions: BTreeMap::new(),
            element_regions: BTreeMap::new(),
            base_strain_threshold: 0.5,
        }
    }
}

impl ClassifyOptions {
    /// Options with these axes, no tags and the default threshold.
    pub fn new(axes: Axes) -> Self {
        Self {
            axes,
            ..Self::default()
        }
    }

    /// Tag a body (by name) with a region.
    #[must_use]
    pub fn body_region(mut self, body: impl Into<String>, region: impl Into<String>) -> Self {
        self.body_regions.insert(body.into(), region.into());
        self
    }

    /// Tag an element (by name) with a region, overriding its bodies' tags.
    #[must_use]
    pub fn element_region(mut self, element: impl Into<String>, region: impl Into<String>) -> Self {
        self.element_regions.insert(element.into(), region.into());
        self
    }
}

/// What a mode does, in generic words relative to the declared [`Axes`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Motion {
    /// A zero-frequency mode.
    RigidBody,
    /// The assembly translates along up on its base.
    Vertical,
    /// … translates along forward.
    ForeAft,
    /// … translates along lateral.
    Lateral,
    /// … rotates about forward.
    Roll,
    /// … rotates about lateral.
    Pitch,
    /// … rotates about up.
    Yaw,
    /// Internal deformation in the up–forward plane (translation along forward, rotation about
    /// lateral).
    ForeAftBending,
    /// Internal deformation in the up–lateral plane (translation along lateral, rotation about
    /// forward).
    LateralBending,
    /// Internal twist about up.
    Torsion,
    /// Internal stretch along up.
    Axial,
}

impl Motion {
    /// Plain generic label ("vertical", "fore-aft bending", …).
    pub fn label(self) -> &'static str {
        match self {
            Motion::RigidBody => "rigid body",
            Motion::Vertical => "vertical",
            Motion::ForeAft => "fore-aft",
            Motion::Lateral => "lateral",
            Motion::Roll => "roll",
            Motion::Pitch => "pitch",
            Motion::Yaw => "yaw",
            Motion::ForeAftBending => "fore-aft bending",
            Motion::LateralBending => "lateral bending",
            Motion::Torsion => "torsion",
            Motion::Axial => "axial",
        }
    }

    /// A motion of the whole assembly on its base (vertical … yaw).
    pub fn is_rigid_like(self) -> bool {
        matches!(
            self,
            Motion::Vertical | Motion::ForeAft | Motion::Lateral | Motion::Roll | Motion::Pitch | Motion::Yaw
        )
    }

    /// An internal deformation (bending, torsion, axial).
    pub fn is_deformation(self) -> bool {
        matches!(
            self,
            Motion::ForeAftBending | Motion::LateralBending | Motion::Torsion | Motion::Axial
        )
    }
}

impl std::fmt::Display for Motion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.label())
    }
}

/// Shares of an energy over the six declared directions (sum 1, or all 0 for no motion).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DirectionShares {
    /// Translation along up.
    pub along_up: f64,
    /// Translation along forward.
    pub along_forward: f64,
    /// Translation along lateral.
    pub along_lateral: f64,
    /// Rotation about up.
    pub about_up: f64,
    /// Rotation about forward.
    pub about_forward: f64,
    /// Rotation about lateral.
    pub about_lateral: f64,
}

impl DirectionShares {
    /// From `[along up, along forward, along lateral, about up, about forward, about lateral]`.
    pub fn from_array(a: [f64; 6]) -> Self {
        Self {
            along_up: a[0],
            along_forward: a[1],
            along_lateral: a[2],
            about_up: a[3],
            about_forward: a[4],
            about_lateral: a[5],
        }
    }

    /// `[along up, along forward, along lateral, about up, about forward, about lateral]`.
    pub fn to_array(&self) -> [f64; 6] {
        [
            self.along_up,
            self.along_forward,
            self.along_lateral,
            self.about_up,
            self.about_forward,
            self.about_lateral,
        ]
    }

    /// Motion in the up–forward plane other than along up: along forward + about lateral.
    pub fn fore_aft_plane(&self) -> f64 {
        self.along_forward + self.about_lateral
    }

    /// Motion in the up–lateral plane other than along up: along lateral + about forward.
    pub fn lateral_plane(&self) -> f64 {
        self.along_lateral + self.about_forward
    }

    fn normalised(raw: [f64; 6]) -> Self {
        let total: f64 = raw.iter().sum();
        if total > 0.0 && total.is_finite() {
            Self::from_array(raw.map(|x| x / total))
        } else {
            Self::default()
        }
    }
}

/// A mode in generic words, with the shares it was decided from.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ModeDescription {
    /// 1-based index in ascending frequency (as [`Mode::index`](crate::Mode::index)).
    pub index: usize,
    /// Natural frequency \[Hz\].
    pub freq_hz: f64,
    /// What the mode does.
    pub motion: Motion,
    /// Kinetic-energy shares of the mode itself over the declared directions (all bodies'
    /// translations and rotations about their own centres of mass).
    pub kinetic: DirectionShares,
    /// Kinetic-energy shares of the best rigid motion of the whole assembly about its centre
    /// of mass.
    pub rigid_fit: DirectionShares,
    /// Fraction of the mode's kinetic energy in that rigid motion, 0..1.
    pub rigid_fraction: f64,
    /// Fraction of the strain energy in elements attached to the base, 0..1 (0 for a mode that
    /// strains nothing).
    pub base_strain_share: f64,
    /// Tag holding the largest strain share ([`BASE`] included); `None` when untagged bodies
    /// hold it or nothing is strained.
    pub region: Option<String>,
    /// Strain share per tag, [`BASE`] and [`UNTAGGED`] included (empty if nothing is strained).
    pub region_shares: BTreeMap<String, f64>,
}

impl ModeDescription {
    /// The region, or [`UNTAGGED`].
    pub fn region_label(&self) -> &str {
        self.region.as_deref().unwrap_or(UNTAGGED)
    }
}

/// What is shared by all modes of one model: rigid directions, tags, axis basis.
struct Context<'a> {
    lin: &'a LinearModel,
    modes: &'a Modes,
    opts: &'a ClassifyOptions,
    basis: Matrix6<f64>,
    /// M·R, with R the rigid directions about the free bodies' centre of mass (n × 6, world
    /// axes).
    m_rigid: DMatrix<f64>,
    /// (RᵀMR)⁺.
    gram_pinv: Matrix6<f64>,
    /// RᵀMR.
    gram: Matrix6<f64>,
    /// Per element: (tag, weight) receiving its strain.
    element_tags: Vec<Vec<(String, f64)>>,
    /// Per element: whether it touches the base.
    element_base: Vec<bool>,
}

impl<'a> Context<'a> {
    fn new(lin: &'a LinearModel, modes: &'a Modes, opts: &'a ClassifyOptions) -> Result<Self, ModalError> {
        if modes.shapes.nrows() != lin.n() {
            return Err(ModalError::ShapeMismatch {
                rows: modes.shapes.nrows(),
                dofs: lin.n(),
            });
        }
        for name in opts.body_regions.keys() {
            if lin.body_index(name).is_none() {
                return Err(ModalError::UnknownTagTarget {
                    what: "body",
                    name: name.clone(),
                });
            }
        }
        for name in opts.element_regions.keys() {
            if !lin.elements.iter().any(|e| &e.name == name) {
                return Err(ModalError::UnknownTagTarget {
                    what: "element",
                    name: name.clone(),
                });
            }
        }
        let (mut mass, mut moment) = (0.0, Vector::ZERO);
        for b in lin.bodies.iter().filter(|b| b.base.is_none()) {
            mass += b.mass;
            moment += b.state.world_com() * b.mass;
        }
        let com = if mass > 0.0 { moment / mass } else { Vector::ZERO };
        let rigid = rigid_directions(lin, com);
        let m_rigid = &lin.m * &rigid;
        let gram_dyn = rigid.transpose() * &m_rigid;
        let gram = Matrix6::from_fn(|i, j| gram_dyn[(i, j)]);
        let gram_pinv = scaled_pseudo_inverse(&gram);
        let mut element_tags = Vec::with_capacity(lin.elements.len());
        let mut element_base = Vec::with_capacity(lin.elements.len());
        for e in &lin.elements {
            let is_base = e
                .bodies
                .iter()
                .any(|b| b.is_none_or(|i| lin.bodies[i].base.is_some()));
            element_base.push(is_base);
            let tags = if is_base {
                vec![(BASE.to_string(), 1.0)]
            } else if let Some(t) = opts.element_regions.get(&e.name) {
                vec![(t.clone(), 1.0)]
            } else {
                e.bodies
                    .iter()
                    .flatten()
                    .map(|&i| {
                        let tag = opts
                            .body_regions
                            .get(&lin.bodies[i].name)
                            .cloned()
                            .unwrap_or_else(|| UNTAGGED.to_string());
                        (tag, 0.5)
                    })
                    .collect()
            };
            element_tags.push(tags);
        }
        Ok(Self {
            lin,
            modes,
            opts,
            basis: opts.axes.basis6(),
            m_rigid,
            gram_pinv,
            gram,
            element_tags,
            element_base,
        })
    }

    fn describe(&self, column: usize) -> Result<ModeDescription, ModalError> {
        let count = self.modes.modes.len().min(self.modes.shapes.ncols());
        let mode = self
            .modes
            .modes
            .get(column)
            .filter(|_| column < count)
            .ok_or(ModalError::ModeOutOfRange { index: column, count })?;
        let phi = self.modes.shapes.column(column).into_owned();
        let kinetic = self.kinetic_shares(&phi);
        let (rigid_fit, rigid_fraction) = self.rigid_fit(&phi);
        let strain = self.strain(&phi);
        let motion = if mode.rigid {
            Motion::RigidBody
        } else if strain.base_share >= self.opts.base_strain_threshold {
            // A shape far from any rigid motion (one body rattling on its mount while the rest
            // stays still) is named by what that body does, not by a fit that misses it.
            let shares = if rigid_fraction >= 0.5 { rigid_fit } else { kinetic };
            rigid_like(&shares)
        } else {
            deformation(&kinetic)
        };
        Ok(ModeDescription {
            index: mode.index,
            freq_hz: mode.freq_hz,
            motion,
            kinetic,
            rigid_fit,
            rigid_fraction,
            base_strain_share: strain.base_share,
            region: strain.region,
            region_shares: strain.shares,
        })
    }

    fn kinetic_shares(&self, phi: &DVector<f64>) -> DirectionShares {
        let lin = self.lin;
        let mut raw = [0.0; 6];
        for b in lin.bodies.iter().filter(|b| b.base.is_none()) {
            let mut q = Vector6::zeros();
            let mut m = Matrix6::zeros();
            for (i, di) in b.dofs.iter().enumerate() {
                let Some(di) = *di else { continue };
                q[i] = phi[di];
                for (j, dj) in b.dofs.iter().enumerate() {
                    if let Some(dj) = *dj {
                        m[(i, j)] = lin.m[(di, dj)];
                    }
                }
            }
            let q_axes = self.basis * q;
            let mq_axes = self.basis * (m * q);
            for k in 0..6 {
                raw[k] += (q_axes[k] * mq_axes[k]).abs();
            }
        }
        DirectionShares::normalised(raw)
    }

    fn rigid_fit(&self, phi: &DVector<f64>) -> (DirectionShares, f64) {
        let rhs_dyn = self.m_rigid.transpose() * phi;
        let rhs = Vector6::from_fn(|i, _| rhs_dyn[i]);
        let alpha = self.gram_pinv * rhs;
        let fit_energy = alpha.dot(&(self.gram * alpha));
        let mode_energy = phi.dot(&(&self.lin.m * phi));
        let fraction = if mode_energy > 0.0 {
            (fit_energy / mode_energy).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let a_axes = self.basis * alpha;
        let ga_axes = self.basis * (self.gram * alpha);
        let raw: [f64; 6] = std::array::from_fn(|k| (a_axes[k] * ga_axes[k]).abs());
        (DirectionShares::normalised(raw), fraction)
    }

    fn strain(&self, phi: &DVector<f64>) -> Strain {
        let lin = self.lin;
        let mut shares: BTreeMap<String, f64> = BTreeMap::new();
        let (mut total, mut base) = (0.0, 0.0);
        for ((e, tags), &is_base) in lin
            .elements
            .iter()
            .zip(&self.element_tags)
            .zip(&self.element_base)
        {
            let mut q = [0.0; 12];
            for (k, bi) in e.bodies.iter().enumerate() {
                let Some(bi) = bi else { continue };
                for a in 0..6 {
                    if let Some(d) = lin.bodies[*bi].dofs[a] {
                        q[6 * k + a] = phi[d];
                    }
                }
            }
            let mut u = 0.0;
            for i in 0..12 {
                for j in 0..12 {
                    u += q[i] * e.stiffness[(i, j)] * q[j];
                }
            }
            let u = (0.5 * u).max(0.0);
            total += u;
            if is_base {
                base += u;
            }
            for (tag, w) in tags {
                *shares.entry(tag.clone()).or_insert(0.0) += w * u;
            }
        }
        if total <= 0.0 || !total.is_finite() {
            return Strain {
                base_share: 0.0,
                region: None,
                shares: BTreeMap::new(),
            };
        }
        for s in shares.values_mut() {
            *s /= total;
        }
        let region = shares
            .iter()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(t, _)| t.clone())
            .filter(|t| t != UNTAGGED);
        Strain {
            base_share: base / total,
            region,
            shares,
        }
    }
}

struct Strain {
    base_share: f64,
    region: Option<String>,
    shares: BTreeMap<String, f64>,
}

/// Pseudo-inverse of a symmetric PSD matrix with mixed units (kg, kg·m, kg·m²): scaled to a unit
/// diagonal first so that one relative threshold fits every block. Directions with no mass
/// (locked everywhere) get a zero.
fn scaled_pseudo_inverse(g: &Matrix6<f64>) -> Matrix6<f64> {
    let d = Vector6::from_fn(|i, _| {
        let x = g[(i, i)];
        if x > 0.0 { 1.0 / x.sqrt() } else { 0.0 }
    });
    let scaled = Matrix6::from_fn(|i, j| d[i] * g[(i, j)] * d[j]);
    let eig = scaled.symmetric_eigen();
    let lam_max = eig.eigenvalues.iter().fold(0.0f64, |m, &x| m.max(x.abs()));
    let mut inv = Matrix6::zeros();
    for (k, &lam) in eig.eigenvalues.iter().enumerate() {
        if lam > 1e-10 * lam_max {
            let v = eig.eigenvectors.column(k);
            inv += v * v.transpose() / lam;
        }
    }
    Matrix6::from_fn(|i, j| d[i] * inv[(i, j)] * d[j])
}

fn argmax(values: &[f64]) -> usize {
    let mut best = 0;
    for (i, v) in values.iter().enumerate() {
        if *v > values[best] {
            best = i;
        }
    }
    best
}

fn rigid_like(s: &DirectionShares) -> Motion {
    const MOTIONS: [Motion; 6] = [
        Motion::Vertical,
        Motion::ForeAft,
        Motion::Lateral,
        Motion::Yaw,
        Motion::Roll,
        Motion::Pitch,
    ];
    MOTIONS[argmax(&s.to_array())]
}

fn deformation(s: &DirectionShares) -> Motion {
    let groups = [s.along_up, s.fore_aft_plane(), s.lateral_plane(), s.about_up];
    [
        Motion::Axial,
        Motion::ForeAftBending,
        Motion::LateralBending,
        Motion::Torsion,
    ][argmax(&groups)]
}

/// Describe every mode of `modes` (computed from `lin`), in ascending frequency.
///
/// Errors: [`ModalError::ShapeMismatch`] when `modes` belongs to another model,
/// [`ModalError::UnknownTagTarget`] when a tag names a body or element `lin` lacks.
pub fn describe(
    lin: &LinearModel,
    modes: &Modes,
    opts: &ClassifyOptions,
) -> Result<Vec<ModeDescription>, ModalError> {
    let ctx = Context::new(lin, modes, opts)?;
    (0..modes.modes.len()).map(|c| ctx.describe(c)).collect()
}

/// Describe one mode: `mode` is its 0-based position in `modes.modes` (its
/// [`Mode::index`](crate::Mode::index) minus one). Errors as [`describe`], and
/// [`ModalError::ModeOutOfRange`].
pub fn describe_mode(
    lin: &LinearModel,
    modes: &Modes,
    mode: usize,
    opts: &ClassifyOptions,
) -> Result<ModeDescription, ModalError> {
    Context::new(lin, modes, opts)?.describe(mode)
}
