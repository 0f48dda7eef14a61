//! Evaluation of the parameter table with bushkit-assembly's expression language (the one
//! evaluator of the format), for the derived tables written beside the RON file.

use std::collections::HashMap;

use bushkit_assembly::expr::Expr;

use super::error::GeneratorError;
use super::model::{Parameter, Quantity};

/// Evaluated parameters by name.
#[derive(Clone, Debug, Default)]
pub struct ParamValues(HashMap<String, f64>);

impl ParamValues {
    /// A parameter's value.
    #[must_use]
    pub fn get(&self, name: &str) -> Option<f64> {
        self.0.get(name).copied()
    }

    /// Evaluates every parameter (numbers or expressions over other parameters), with
    /// `overrides` replacing values by name.
    ///
    /// # Errors
    /// An expression that does not parse, or names that are unknown or form a cycle.
    pub fn evaluate(params: &[Parameter], overrides: &[(&str, f64)]) -> Result<Self, GeneratorError> {
        let mut pending: Vec<(&str, Expr)> = Vec::new();
        let mut done = HashMap::new();
        for p in params {
            if let Some((_, v)) = overrides.iter().find(|(n, _)| *n == p.name) {
                done.insert(p.name.clone(), *v);
                continue;
            }
            match &p.value {
                Quantity::Value(v) => {
                    done.insert(p.name.clone(), *v);
                }
                Quantity::Expr(s) => pending.push((&p.name, parse(s)?)),
            }
        }
        // Each pass evaluates the expressions whose names are all known; a pass without
        // progress means an unknown name or a cycle.
        while !pending.is_empty() {
            let before = pending.len();
            pending.retain(|(name, e)| match e.eval(&|n| done.get(n).copied()) {
                Some(v) => {
                    done.insert((*name).to_owned(), v);
                    false
                }
                None => true,
            });
            if pending.len() == before {
                return Err(GeneratorError::Unresolved {
                    names: pending.iter().map(|(n, _)| (*n).to_owned()).collect(),
                });
            }
        }
        Ok(Self(done))
    }

    /// The value of a quantity at these parameters.
    ///
    /// # Errors
    /// An expression that does not parse or uses an unknown name.
    pub fn value(&self, q: &Quantity) -> Result<f64, GeneratorError> {
        match q {
            Quantity::Value(v) => Ok(*v),
            Quantity::Expr(s) => self.eval(s),
        }
    }

    /// The value of an expression at these parameters.
    ///
    /// # Errors
    /// An expression that does not parse or uses an unknown name.
    pub fn eval(&self, text: &str) -> Result<f64, GeneratorError> {
        parse(text)?
            .eval(&|n| self.get(n))
            .ok_or_else(|| GeneratorError::Unresolved {
                names: vec![text.to_owned()],
            })
    }
}

fn parse(text: &str) -> Result<Expr, GeneratorError> {
    Expr::parse(text).map_err(|source| GeneratorError::Expr {
        text: text.to_owned(),
        source,
    })
}
