//! # bushkit-urdf
//!
//! URDF and SDFormat in, URDF and SDFormat out, with Drake's extensions for compliant elements:
//! `<frame>`, `<drake:linear_bushing_rpy>` and `<drake:linear_spring_damper>`.
//!
//! ```no_run
//! # fn main() -> Result<(), bushkit_urdf::UrdfError> {
//! let imported = bushkit_urdf::import_urdf_file("assets/urdf/arm_on_mount.urdf")?;
//! for w in &imported.warnings {
//!     eprintln!("{w}");
//! }
//! let (mut world, handles) = imported.build()?; // bodies, bushings, springs, joints and their springs
//! let sdf = bushkit_urdf::export_sdf(&imported.model)?; // for Drake, with the poses kept
//! let again = bushkit_urdf::import_sdf_str(&sdf, "arm.sdf")?;
//! # let _ = (&mut world, handles, again);
//! # Ok(()) }
//! ```
//!
//! * **URDF import** ([`import_urdf_str`], [`import_urdf_file`]), accepting what Drake's parser
//!   accepts: `world` is the ground whether declared or not; links with an `<inertial>` become
//!   bodies (mass, COM at the inertial origin, tensor rotated into the link axes), posed by the
//!   joint tree at zero joint values; massless links merge into what they are welded to, a
//!   massless root is the fixed base (a warning: Drake leaves it free until welded), any other
//!   massless link is an error saying why; `floating` joints leave bodies free; `fixed`,
//!   `revolute`, `continuous`, `prismatic` joints and Drake's `<drake:joint type="ball">` become
//!   the model's [`ModelJoint`]s with their limits (a missing side is no limit, as in Drake) and
//!   `<dynamics damping>` (friction is a warning); an undeclared `drake:` prefix is
//!   read as Drake's namespace (a warning); Drake's bushings and springs become bushkit's with
//!   diagonal K and C in the order (x, y, z, rx, ry, rz) = (force stiffness, torque stiffness).
//!   Gravity is (0, 0, −9.81) m/s². Everything not read (`mimic`, `safety_controller`,
//!   `calibration`, `<transmission>`, …) is a warning in [`Imported::warnings`].
//! * **SDFormat import** ([`import_sdf_str`], [`import_sdf_file`]), 1.6–1.10 as Drake reads
//!   it: one `<model>` with posed links (`relative_to` through links, joints and frames),
//!   joints with their frames, axes (`expressed_in`), limits, damping and springs
//!   (`<spring_stiffness>`, `<spring_reference>`), `<frame>`s, `<static>`, collision shapes, and
//!   Drake's bushings. A link without `<inertial>` has SDFormat's default (1 kg, unit inertia, a
//!   warning, as in Drake); a link with mass 0 and zero inertia is massless and follows the URDF
//!   rules; `<world>`, nested `<model>`s, `<include>` and joint types other than fixed, revolute,
//!   continuous, prismatic and ball are errors naming the element.
//! * Both importers check the joints with [`bushkit_model::Model::validate_joints`] (loops,
//!   zero axes, lower > upper, springs on fixed or ball joints, a joint between a body and
//!   itself, …): errors name the joint and its `file:line:col`. [`Imported::build`] makes the
//!   joints rapier impulse joints and each joint's damping and spring a
//!   [`bushkit_model::JointSpringElement`] (`τ = −k·(q − reference) − c·q̇` on the coordinate).
//! * **Export** ([`export_urdf`], [`export_sdf`]): a [`bushkit_model::Model`] as URDF (links on
//!   their joints, free bodies on `floating` joints, whose origins Drake's URDF parser drops) or
//!   as SDFormat 1.9 (posed links, which Drake loads with their poses). Joint damping is written
//!   to both; ball joints go to URDF as `<drake:joint type="ball">` (with `<dynamics damping>`,
//!   which Drake reads), a ball joint's damping to SDFormat in its first `<axis>` (where Drake
//!   reads it; the damper is isotropic, `τ = −c·ω`, see [`bushkit_model::JointSpringElement`]).
//!   Joint springs and joint frames away from the child link go to SDFormat only (URDF export
//!   refuses them, naming the joint).
//!
//! The import and export mappings, the massless-link rules, joint damping and springs format by
//! format, every warning, and Drake's example files the tests read: `docs/urdf.md`.
//!
//! ## Drake's bushing and bushkit's
//!
//! Both apply `f = −K·δ − C·δ̇` between frame A (on body a) and frame C (on body c) with the
//! same diagonal coefficients. The translational deflection is `p_AoCo` in both (bushkit expresses it
//! in A, current Drake in a frame "halfway" between A and C). The angular deflection is
//! where they differ: Drake uses the roll-pitch-yaw angles `q` of `R_AC` and the torque
//! `τ = N(q)ᵀ·(−K_θ q − C_θ q̇)` through the RPY rate map `N`; bushkit uses the rotation vector
//! `θ` with `R_AC = exp([θ]×)`. Since `q = θ + O(|θ|²)`, the two agree to first order: the
//! stiffness matrices, natural frequencies and linearized models are identical. For combined
//! rotations the angles differ at second order: with θ = (a, a, 0), |q − θ|/|θ| is 3.6 % at
//! a = 0.1 rad and 11 % at a = 0.3 rad, and the moments differ by the same order. Drake's element
//! is singular at pitch ±90°, bushkit's at |θ| = π. A rotation about x, y or z alone has `q = θ`.
//! See `docs/urdf.md`.

mod build;
mod drake;
mod error;
mod export;
mod graph;
mod import;
mod joint;
mod math;
mod sdf;
mod xml;

pub use bushkit_model::Handles;
pub use bushkit_model::{JointKind, JointSpring, ModelJoint};
pub use error::{UnknownName, UrdfError};
pub use export::{export_sdf, export_urdf};
pub use import::{GRAVITY, Imported, import_urdf_file, import_urdf_str};
pub use joint::{ColliderSpec, Geometry};
pub use sdf::{import_sdf_file, import_sdf_str};
pub use xml::DRAKE_NS;
