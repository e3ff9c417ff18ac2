//! A wheel's actuator in a scenario file: the built-in DC motor (its parameters, no `model`
//! key) or a model from the installed registry (`model = "NAME"` and its keys).

use rover_actuator::{Actuator, DcMotor, DcMotorParams};
use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use toml::{Table, Value};

use crate::ScenarioError;
use crate::error::at;
use crate::registry;

/// A wheel's actuator as a scenario names it.
#[derive(Debug, Clone, PartialEq)]
pub enum MotorConfig {
    /// The built-in DC motor (paper section II-B), written as its parameters.
    Dc(DcMotorParams),
    /// An actuator registered by user code ([`crate::registry::Registry::actuator`]).
    Registered {
        /// Its name.
        model: String,
        /// Its keys, as the file gives them.
        params: Table,
    },
}

impl Default for MotorConfig {
    fn default() -> Self {
        Self::Dc(DcMotorParams::LYNXMOTION)
    }
}

impl From<DcMotorParams> for MotorConfig {
    fn from(params: DcMotorParams) -> Self {
        Self::Dc(params)
    }
}

impl MotorConfig {
    /// The DC motor's parameters, if it is the built-in motor.
    #[must_use]
    pub fn as_dc(&self) -> Option<&DcMotorParams> {
        match self {
            Self::Dc(params) => Some(params),
            Self::Registered { .. } => None,
        }
    }

    /// The DC motor's parameters to change, if it is the built-in motor.
    pub fn as_dc_mut(&mut self) -> Option<&mut DcMotorParams> {
        match self {
            Self::Dc(params) => Some(params),
            Self::Registered { .. } => None,
        }
    }

    /// Builds the validated actuator; errors name the key under `path` (`rover.wheels[2].motor`).
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] for a bad parameter, an unknown key of a registered model or
    /// a model that is not registered in this process.
    pub fn build(&self, path: &str) -> Result<Box<dyn Actuator>, ScenarioError> {
        match self {
            Self::Dc(params) => Ok(Box::new(DcMotor::new(*params).map_err(|e| at(path, e))?)),
            Self::Registered { model, params } => {
                let registry = registry::current();
                let Some(factory) = registry.actuator_factory(model) else {
                    return Err(registry::not_registered(format!("{path}.model"), "actuator model", model));
                };
                registry::build_registered(path, params, |p| factory(p))
            }
        }
    }
}

impl Serialize for MotorConfig {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::Dc(params) => params.serialize(serializer),
            Self::Registered { model, params } => registry::serialize_tagged(serializer, "model", model, params),
        }
    }
}

impl<'de> Deserialize<'de> for MotorConfig {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let mut table = Table::deserialize(deserializer)?;
        if let Some(model) = table.get("model").and_then(Value::as_str).map(str::to_owned) {
            let registered = registry::current();
            if registered.actuator_factory(&model).is_some() {
                table.remove("model");
                return Ok(Self::Registered { model, params: table });
            }
            let names = registered.actuator_names();
            let known = if names.is_empty() {
                "none is registered in this program".to_owned()
            } else {
                format!(
                    "the registered models are {}",
                    names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
                )
            };
            return Err(D::Error::custom(format!(
                "unknown actuator model `{model}`: the built-in DC motor takes no `model` key, and {known}"
            )));
        }
        DcMotorParams::deserialize(Value::Table(table)).map(Self::Dc).map_err(|e| D::Error::custom(e.message()))
    }
}
