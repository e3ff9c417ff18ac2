//! A wheel's tyre in a scenario file: a built-in model or one from the installed registry.

use std::sync::Arc;

use rover_friction::{TyreModel, TyreSpec};
use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use toml::{Table, Value};

use crate::ScenarioError;
use crate::registry;

/// A tyre as a scenario names it: `model = "NAME"` and the model's keys beside it.
#[derive(Debug, Clone, PartialEq)]
pub enum TyreConfig {
    /// One of the library's models ([`TyreSpec`]).
    Builtin(TyreSpec),
    /// A model registered by user code ([`crate::registry::Registry::tyre`]).
    Registered {
        /// Its name.
        model: String,
        /// Its keys, as the file gives them.
        params: Table,
    },
}

impl Default for TyreConfig {
    fn default() -> Self {
        Self::Builtin(TyreSpec::default())
    }
}

impl From<TyreSpec> for TyreConfig {
    fn from(spec: TyreSpec) -> Self {
        Self::Builtin(spec)
    }
}

impl TyreConfig {
    /// The model's name as written in files.
    #[must_use]
    pub fn model_name(&self) -> &str {
        match self {
            Self::Builtin(spec) => spec.model_name(),
            Self::Registered { model, .. } => model,
        }
    }

    /// The built-in model, if it is one.
    #[must_use]
    pub fn as_builtin(&self) -> Option<&TyreSpec> {
        match self {
            Self::Builtin(spec) => Some(spec),
            Self::Registered { .. } => None,
        }
    }

    /// Builds the validated model; errors name the key under `path` (`rover.wheels[2].tyre`).
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] for a bad parameter, an unknown key or a model that is not
    /// registered in this process.
    pub fn build(&self, path: &str) -> Result<Arc<dyn TyreModel>, ScenarioError> {
        self.build_boxed(path).map(Arc::from)
    }

    /// As [`TyreConfig::build`], boxed (for the curve tools).
    ///
    /// # Errors
    /// As [`TyreConfig::build`].
    pub fn build_boxed(&self, path: &str) -> Result<Box<dyn TyreModel>, ScenarioError> {
        match self {
            Self::Builtin(spec) => spec.build().map_err(|e| crate::error::at(path, e)),
            Self::Registered { model, params } => {
                let registry = registry::current();
                let Some(registered) = registry.tyre_model(model) else {
                    return Err(registry::not_registered(format!("{path}.model"), "tyre model", model));
                };
                registry::build_registered(path, params, |p| (registered.build)(p))
            }
        }
    }
}

impl Serialize for TyreConfig {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::Builtin(spec) => spec.serialize(serializer),
            Self::Registered { model, params } => registry::serialize_tagged(serializer, "model", model, params),
        }
    }
}

impl<'de> Deserialize<'de> for TyreConfig {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let mut table = Table::deserialize(deserializer)?;
        let names = || registry::current().tyre_names();
        if let Some(model) = registry::registered_tag(&mut table, "model", &TyreSpec::MODEL_NAMES, names, "model")
            .map_err(D::Error::custom)?
        {
            return Ok(Self::Registered { model, params: table });
        }
        TyreSpec::deserialize(Value::Table(table)).map(Self::Builtin).map_err(|e| D::Error::custom(e.message()))
    }
}
