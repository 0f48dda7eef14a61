//! # bushkit-urdf
//!
//! URDF in, URDF and SDFormat out, with Drake's extensions for compliant elements:
//! `<frame>`, `<drake:linear_bushing_rpy>` and `<drake:linear_spring_damper>`.
//!
//! ```no_run
//! # fn main() -> Result<(), bushkit_urdf::UrdfError> {
//! let imported = bushkit_urdf::import_urdf_file("assets/urdf/arm_on_mount.urdf")?;
//! for w in &imported.warnings {
//!     eprintln!("{w}");
//! }
//! let (mut world, handles) = imported.build()?; // bodies, bushings, springs, rapier joints
//! let sdf = bushkit_urdf::export_sdf(&imported.model)?; // for Drake, with the poses kept
//! # let _ = (&mut world, handles, sdf);
//! # Ok(()) }
//! ```
//!
//! * **Import** ([`import_urdf_str`], [`import_urdf_file`]): links with an `<inertial>` become
//!   bodies (mass, COM at the inertial origin, tensor rotated into the link axes), posed by the
//!   joint tree at zero joint values; `floating` joints leave them free; `fixed`, `revolute`,
//!   `continuous`, `prismatic` joints become the model's [`ModelJoint`]s, built as rapier impulse joints;
//!   `world`, and a `ground` link welded to it, are the ground; Drake's bushings and springs
//!   become bushkit's with diagonal K and C in the order (x, y, z, rx, ry, rz) = (force
//!   stiffness, torque stiffness). Gravity is (0, 0, −9.81) m/s². Everything not read is a
//!   warning in [`Imported::warnings`].
//! * **Export** ([`export_urdf`], [`export_sdf`]): a [`bushkit_model::Model`] as links on
//!   its joints (free bodies on floating joints) (URDF) or posed links (SDFormat 1.9, which Drake loads with the poses;
//!   Drake's URDF parser drops floating-joint origins).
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
