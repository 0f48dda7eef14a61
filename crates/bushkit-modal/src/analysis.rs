//! One call from a model to its modes: build, operating point, linearization, modes and their
//! generic description from the model's declared axes and tags.

use bushkit_core::rapier::math::Vector;
use bushkit_model::{Built, Model, ModelError};

use crate::classify::{Axes, ClassifyOptions, ModeDescription, describe};
use crate::error::ModalError;
use crate::linear::{Equilibrium, EquilibriumOptions, LinearModel, equilibrium, linearize};
use crate::modes::{Modes, modes};

/// What [`analyze`] computes.
pub struct Analysis {
    /// The built world and its name maps.
    pub built: Built,
    /// The operating point.
    pub eq: Equilibrium,
    /// The linear model there.
    pub lin: LinearModel,
    /// Its modes.
    pub modes: Modes,
    /// One description per mode (motion relative to the model's axes, region from its tags).
    pub descriptions: Vec<ModeDescription>,
}

/// Why [`analyze`] failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The model could not be built.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// Equilibrium, linearization, modes or their description failed.
    #[error(transparent)]
    Modal(#[from] ModalError),
}

/// The classification options a model declares: its `axes` (default: up opposite to the
/// model's gravity, +y without gravity — whether or not the analysis uses gravity, so labels do
/// not change with it) and each body's region, its first tag.
///
/// # Errors
/// [`ModalError::ZeroAxis`] or [`ModalError::ParallelAxes`] for declared axes that are not
/// directions (a validated model has none).
pub fn classify_options(model: &Model) -> Result<ClassifyOptions, ModalError> {
    let axes = match model.axes {
        Some(a) => Axes::new(Vector::from_array(a.up), Vector::from_array(a.forward))?,
        None => Axes::from_gravity(Vector::from_array(model.gravity)),
    };
    let mut opts = ClassifyOptions::new(axes);
    for b in &model.bodies {
        if let Some(tag) = b.tags.first() {
            opts = opts.body_region(b.name.clone(), tag.clone());
        }
    }
    Ok(opts)
}

/// Build, find the operating point (the static equilibrium under the model's gravity when
/// `gravity`, else the posture as given), linearize, compute the modes and describe them.
///
/// # Errors
/// The model's build errors, or the equilibrium's, linearization's or eigen solve's.
pub fn analyze(model: &Model, gravity: bool) -> Result<Analysis, AnalysisError> {
    let built = model.build()?;
    let eq = if gravity {
        equilibrium(&built.world, &EquilibriumOptions::default())?
    } else {
        Equilibrium::current(&built.world, false)
    };
    let lin = linearize(&built.world, &eq)?;
    let modes = modes(&lin)?;
    let descriptions = describe(&lin, &modes, &classify_options(model)?)?;
    Ok(Analysis {
        built,
        eq,
        lin,
        modes,
        descriptions,
    })
}
