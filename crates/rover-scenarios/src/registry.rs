//! Models that scenario files can name without a change to the library: a [`Registry`] of
//! tyre models, friction models, actuators, terrains and controllers by name, extended by user code and installed for the
//! process ([`Registry::install`]), so that every path that reads or builds a scenario
//! (`rover run`, sweeps, `rover compare`, the Python package) resolves the same names.
//!
//! ```
//! use rover_friction::{TyreConditions, TyreModel};
//! use rover_scenarios::registry::Registry;
//!
//! #[derive(Debug)]
//! struct Plateau { mu: f64 }
//!
//! impl TyreModel for Plateau {
//!     fn name(&self) -> &'static str { "plateau" }
//!     fn mu(&self, slip: f64, _: &TyreConditions) -> f64 { self.mu * slip.clamp(-1.0, 1.0) }
//!     fn peak(&self, _: &TyreConditions) -> f64 { self.mu }
//!     fn parameters(&self) -> Vec<(&'static str, f64)> { vec![("mu", self.mu)] }
//! }
//!
//! Registry::new()
//!     .tyre("plateau", "saturating at mu", |p| {
//!         let mu = p.number_in("mu", 0.6, "in (0, 2]", |v| v > 0.0 && v <= 2.0)?;
//!         Ok(Box::new(Plateau { mu }))
//!     })
//!     .install();
//! // A scenario file may now say `tyre = { model = "plateau", mu = 0.5 }`.
//! ```

use std::cell::RefCell;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
use std::sync::{Arc, OnceLock, PoisonError, RwLock};

use rover_actuator::Actuator;
use rover_dynamics::Terrain;
use rover_friction::{Friction, SlipWheel, TyreModel, WheelGeometry};
use rover_sim::Rover;
use toml::{Table, Value};

/// The TOML types the parameters come in, for factories that read tables or arrays.
pub use toml;

use crate::ScenarioError;
use crate::controller::Controller;

/// A bad parameter of a registered model: the key (inside the model's table) and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParamError {
    /// The key, as written in the file.
    pub key: String,
    /// What is wrong, with the allowed range.
    pub message: String,
}

impl ParamError {
    /// An error about `key`.
    #[must_use]
    pub fn new(key: &str, message: impl Into<String>) -> Self {
        Self { key: key.into(), message: message.into() }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.key, self.message)
    }
}

/// The parameters a file gives a registered model, as the model's factory reads them: each
/// read names its key, so an error names it too, and a key the factory never read is an
/// unknown key ([`Params::finish`], called by the library after the factory).
#[derive(Debug)]
pub struct Params<'a> {
    table: &'a Table,
    read: RefCell<BTreeSet<String>>,
}

impl<'a> Params<'a> {
    /// The parameters in `table` (the model's table without its `model` or `kind` key).
    #[must_use]
    pub fn new(table: &'a Table) -> Self {
        Self { table, read: RefCell::new(BTreeSet::new()) }
    }

    fn mark(&self, key: &str) {
        self.read.borrow_mut().insert(key.to_owned());
    }

    /// The raw value of `key`, if given (marks it read): for parameters that are not numbers.
    #[must_use]
    pub fn value(&self, key: &str) -> Option<&'a Value> {
        self.mark(key);
        self.table.get(key)
    }

    /// The number `key`, or `default` when it is left out.
    ///
    /// # Errors
    /// [`ParamError`] when the value is not a number.
    pub fn number(&self, key: &str, default: f64) -> Result<f64, ParamError> {
        match self.value(key) {
            None => Ok(default),
            Some(Value::Float(v)) => Ok(*v),
            Some(Value::Integer(v)) => Ok(*v as f64),
            Some(other) => Err(ParamError::new(key, format!("expected a number, got {}", other.type_str()))),
        }
    }

    /// [`Params::number`] that must satisfy `allowed`, described by `rule` ("in (0, 1]").
    ///
    /// # Errors
    /// [`ParamError`] naming the key, the rule and the value.
    pub fn number_in(
        &self,
        key: &str,
        default: f64,
        rule: &str,
        allowed: impl Fn(f64) -> bool,
    ) -> Result<f64, ParamError> {
        let value = self.number(key, default)?;
        if value.is_finite() && allowed(value) {
            Ok(value)
        } else {
            Err(ParamError::new(key, format!("must be {rule}, got {value}")))
        }
    }

    /// Checks that the factory read every key given.
    ///
    /// # Errors
    /// [`ParamError`] for the first key that was not read, listing those that were.
    pub fn finish(&self) -> Result<(), ParamError> {
        let read = self.read.borrow();
        match self.table.keys().find(|key| !read.contains(*key)) {
            None => Ok(()),
            Some(key) => {
                let known: Vec<&str> = read.iter().map(String::as_str).collect();
                Err(ParamError::new(key, format!("unknown parameter; this model reads {}", known.join(", "))))
            }
        }
    }
}

/// Builds a registered tyre model from the parameters a file gives it.
pub type TyreFactory = dyn Fn(&Params<'_>) -> Result<Box<dyn TyreModel>, ParamError> + Send + Sync;

/// What a friction-model factory knows of the rover it is built for.
#[derive(Debug, Clone, Copy)]
pub struct FrictionContext<'a> {
    /// The wheels' positions and radii, in the rover's order.
    pub wheels: &'a [WheelGeometry],
    /// Each wheel's tyre as the file gives it, built (wheels with the same tyre share one).
    pub tyres: &'a [Arc<dyn TyreModel>],
    /// The rover's mass (kg) and the height of its centre of gravity (m).
    pub mass: f64,
    /// Height of the centre of gravity above the ground (m).
    pub cog_height: f64,
    /// Gravitational acceleration (m/s^2).
    pub gravity: f64,
}

impl FrictionContext<'_> {
    /// Each wheel with its tyre, as the slip model takes them (`SlipFriction::new`): the
    /// start of a friction model built on the slip model's.
    #[must_use]
    pub fn slip_wheels(&self) -> Vec<SlipWheel> {
        self.wheels
            .iter()
            .zip(self.tyres)
            .map(|(&geometry, tyre)| SlipWheel { geometry, tyre: Arc::clone(tyre) })
            .collect()
    }
}

/// Builds a registered friction model from the parameters a file gives it.
pub type FrictionFactory =
    dyn Fn(&Params<'_>, &FrictionContext<'_>) -> Result<Box<dyn Friction>, ParamError> + Send + Sync;

/// A registered friction model: its name, interned for [`crate::FrictionKind`], and factory.
#[derive(Clone)]
pub struct RegisteredFriction {
    /// The name, for the life of the process.
    pub name: &'static str,
    /// The factory.
    pub build: Arc<FrictionFactory>,
}

impl fmt::Debug for RegisteredFriction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("RegisteredFriction").field("name", &self.name).finish_non_exhaustive()
    }
}

/// Builds a registered wheel actuator from the parameters a file gives it.
pub type ActuatorFactory = dyn Fn(&Params<'_>) -> Result<Box<dyn Actuator>, ParamError> + Send + Sync;

/// Builds a registered terrain from the parameters a file gives it.
pub type TerrainFactory = dyn Fn(&Params<'_>) -> Result<Box<dyn Terrain>, ParamError> + Send + Sync;

/// What a controller factory knows of the run it is built for.
#[derive(Debug, Clone, Copy)]
pub struct ControllerContext<'a> {
    /// The rover, built: its wheels' geometry and motors.
    pub rover: &'a Rover,
    /// The control period (s): the controller is updated this often.
    pub control_period: f64,
}

/// Builds a registered controller from the parameters a file gives it.
pub type ControllerFactory =
    dyn Fn(&Params<'_>, &ControllerContext<'_>) -> Result<Box<dyn Controller>, ParamError> + Send + Sync;

/// A registered tyre model.
#[derive(Clone)]
pub struct RegisteredTyre {
    /// One line on what the model is, for `rover tyre --list`.
    pub summary: String,
    /// The factory.
    pub build: Arc<TyreFactory>,
}

impl fmt::Debug for RegisteredTyre {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("RegisteredTyre").field("summary", &self.summary).finish_non_exhaustive()
    }
}

/// Models that scenario files can name, beside the built-in ones.
#[derive(Clone, Default)]
pub struct Registry {
    tyres: BTreeMap<String, RegisteredTyre>,
    frictions: BTreeMap<String, RegisteredFriction>,
    actuators: BTreeMap<String, Arc<ActuatorFactory>>,
    terrains: BTreeMap<String, Arc<TerrainFactory>>,
    controllers: BTreeMap<String, Arc<ControllerFactory>>,
}

impl fmt::Debug for Registry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Registry")
            .field("tyres", &self.tyres.keys().collect::<Vec<_>>())
            .field("frictions", &self.frictions.keys().collect::<Vec<_>>())
            .field("actuators", &self.actuators.keys().collect::<Vec<_>>())
            .field("terrains", &self.terrains.keys().collect::<Vec<_>>())
            .field("controllers", &self.controllers.keys().collect::<Vec<_>>())
            .finish()
    }
}

impl Registry {
    /// An empty registry: the built-in models only.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Registers the tyre model `name` (`tyre = { model = "NAME", ... }` in a file), with a
    /// one-line summary. A built-in model's name is refused at [`Registry::install`].
    #[must_use]
    pub fn tyre(
        mut self,
        name: &str,
        summary: &str,
        build: impl Fn(&Params<'_>) -> Result<Box<dyn TyreModel>, ParamError> + Send + Sync + 'static,
    ) -> Self {
        self.tyres.insert(name.into(), RegisteredTyre { summary: summary.into(), build: Arc::new(build) });
        self
    }

    /// Registers the friction model `name`: `rover run FILE --friction NAME` (and `rover
    /// compare --friction`) run it, with the keys of the file's `[rover.friction.NAME]`.
    #[must_use]
    pub fn friction(
        mut self,
        name: &str,
        build: impl Fn(&Params<'_>, &FrictionContext<'_>) -> Result<Box<dyn Friction>, ParamError> + Send + Sync + 'static,
    ) -> Self {
        // Interned once per registration, so that `FrictionKind` stays `Copy`: a few bytes
        // for the life of the process.
        let interned: &'static str = Box::leak(name.to_owned().into_boxed_str());
        self.frictions.insert(name.into(), RegisteredFriction { name: interned, build: Arc::new(build) });
        self
    }

    /// Registers the wheel actuator `name` (`motor = { model = "NAME", ... }` in a file, where
    /// the built-in DC motor is written as its parameters alone).
    #[must_use]
    pub fn actuator(
        mut self,
        name: &str,
        build: impl Fn(&Params<'_>) -> Result<Box<dyn Actuator>, ParamError> + Send + Sync + 'static,
    ) -> Self {
        self.actuators.insert(name.into(), Arc::new(build));
        self
    }

    /// Registers the terrain `name` (`[environment.terrain] kind = "NAME"` and its keys in a file).
    #[must_use]
    pub fn terrain(
        mut self,
        name: &str,
        build: impl Fn(&Params<'_>) -> Result<Box<dyn Terrain>, ParamError> + Send + Sync + 'static,
    ) -> Self {
        self.terrains.insert(name.into(), Arc::new(build));
        self
    }

    /// Registers the controller `name` (`[input] kind = "NAME"` and its keys in a file).
    #[must_use]
    pub fn controller(
        mut self,
        name: &str,
        build: impl Fn(&Params<'_>, &ControllerContext<'_>) -> Result<Box<dyn Controller>, ParamError>
        + Send
        + Sync
        + 'static,
    ) -> Self {
        self.controllers.insert(name.into(), Arc::new(build));
        self
    }

    /// Makes the registry's models available to every scenario read or built from now on in
    /// this process, beside those installed before (a name registered again replaces the
    /// earlier model).
    ///
    /// # Panics
    /// If a name is that of a built-in tyre model, terrain or input kind: a file naming it
    /// must keep meaning the built-in.
    pub fn install(self) {
        for name in self.tyres.keys() {
            assert!(
                !rover_friction::TyreSpec::MODEL_NAMES.contains(&name.as_str()),
                "the tyre model name {name:?} is built in"
            );
        }
        for name in self.frictions.keys() {
            assert!(!BUILTIN_FRICTIONS.contains(&name.as_str()), "the friction model name {name:?} is built in");
        }
        for name in self.terrains.keys() {
            assert!(!BUILTIN_TERRAINS.contains(&name.as_str()), "the terrain kind {name:?} is built in");
        }
        for name in self.controllers.keys() {
            assert!(!BUILTIN_INPUTS.contains(&name.as_str()), "the input kind {name:?} is built in");
        }
        let mut installed = installed().write().unwrap_or_else(PoisonError::into_inner);
        // Copy on write: readers hold the registry they were given, unchanged.
        let mut next = Registry::clone(&installed);
        next.tyres.extend(self.tyres);
        next.frictions.extend(self.frictions);
        next.actuators.extend(self.actuators);
        next.terrains.extend(self.terrains);
        next.controllers.extend(self.controllers);
        *installed = Arc::new(next);
    }

    /// The registered tyre model `name`.
    #[must_use]
    pub fn tyre_model(&self, name: &str) -> Option<&RegisteredTyre> {
        self.tyres.get(name)
    }

    /// The registered friction model `name`.
    #[must_use]
    pub fn friction_model(&self, name: &str) -> Option<&RegisteredFriction> {
        self.frictions.get(name)
    }

    /// The run kind of the registered friction model `name`.
    #[must_use]
    pub fn friction_kind(&self, name: &str) -> Option<crate::FrictionKind> {
        self.frictions.get(name).map(|f| crate::FrictionKind::Registered(f.name))
    }

    /// The registered friction models' names, in order.
    #[must_use]
    pub fn friction_names(&self) -> Vec<String> {
        self.frictions.keys().cloned().collect()
    }

    /// The registered actuator `name`.
    #[must_use]
    pub fn actuator_factory(&self, name: &str) -> Option<&Arc<ActuatorFactory>> {
        self.actuators.get(name)
    }

    /// The registered terrain `name`.
    #[must_use]
    pub fn terrain_factory(&self, name: &str) -> Option<&Arc<TerrainFactory>> {
        self.terrains.get(name)
    }

    /// The registered controller `name`.
    #[must_use]
    pub fn controller_factory(&self, name: &str) -> Option<&Arc<ControllerFactory>> {
        self.controllers.get(name)
    }

    /// The registered tyre models' names, in order.
    #[must_use]
    pub fn tyre_names(&self) -> Vec<String> {
        self.tyres.keys().cloned().collect()
    }

    /// The registered actuators' names, in order.
    #[must_use]
    pub fn actuator_names(&self) -> Vec<String> {
        self.actuators.keys().cloned().collect()
    }

    /// The registered terrains' names, in order.
    #[must_use]
    pub fn terrain_names(&self) -> Vec<String> {
        self.terrains.keys().cloned().collect()
    }

    /// The registered controllers' names, in order.
    #[must_use]
    pub fn controller_names(&self) -> Vec<String> {
        self.controllers.keys().cloned().collect()
    }
}

/// The input kinds a scenario file has built in.
pub const BUILTIN_INPUTS: [&str; 2] = ["voltage-schedule", "autopilot"];

/// The friction-model names the command line has built in (`both` and `all` name sets).
pub const BUILTIN_FRICTIONS: [&str; 4] = ["slip", "torque", "both", "all"];

/// The terrain kinds a scenario file has built in.
pub const BUILTIN_TERRAINS: [&str; 3] = ["flat", "inclined-plane", "height-map"];

fn installed() -> &'static RwLock<Arc<Registry>> {
    static INSTALLED: OnceLock<RwLock<Arc<Registry>>> = OnceLock::new();
    INSTALLED.get_or_init(|| RwLock::new(Arc::new(Registry::new())))
}

/// The registry installed in this process, shared: reading every tyre table of every file
/// asks for it, and this costs a reference count, not a copy.
#[must_use]
pub fn current() -> Arc<Registry> {
    Arc::clone(&installed().read().unwrap_or_else(PoisonError::into_inner))
}

/// The error for a file that names a `what` (`tyre model`, `terrain`) called `name` that
/// this program has not registered; `path` is the key that names it.
pub(crate) fn not_registered(path: String, what: &str, name: &str) -> ScenarioError {
    ScenarioError::Invalid { path, message: format!("no {what} {name:?} is registered in this program") }
}

/// Runs a registered model's `factory` on the file's `params` (the table at `path`), then
/// checks that it read every key: errors name the key under `path`.
pub(crate) fn build_registered<T>(
    path: &str,
    params: &Table,
    factory: impl FnOnce(&Params<'_>) -> Result<T, ParamError>,
) -> Result<T, ScenarioError> {
    let params = Params::new(params);
    let invalid = |e: ParamError| ScenarioError::Invalid { path: format!("{path}.{}", e.key), message: e.message };
    let built = factory(&params).map_err(invalid)?;
    params.finish().map_err(invalid)?;
    Ok(built)
}

/// Reads the tag `tag` of a scenario table that names a built-in variant (`builtin`) or a
/// registered model: `Ok(Some(name))`, the tag removed, for a registered one; `Ok(None)` for
/// a table to read as a built-in (serde then reports a bad or missing tag itself); and, for
/// a name that is neither while models of the kind are registered (`names`, asked for only
/// then), serde's "unknown variant" message with the registered `what`s listed too.
pub(crate) fn registered_tag(
    table: &mut Table,
    tag: &str,
    builtin: &[&str],
    names: impl FnOnce() -> Vec<String>,
    what: &str,
) -> Result<Option<String>, String> {
    let Some(name) = table.get(tag).and_then(Value::as_str).map(str::to_owned) else { return Ok(None) };
    if builtin.contains(&name.as_str()) {
        return Ok(None);
    }
    let names = names();
    if names.contains(&name) {
        table.remove(tag);
        return Ok(Some(name));
    }
    if names.is_empty() {
        return Ok(None);
    }
    let quoted = |names: &mut dyn Iterator<Item = &str>| names.map(|n| format!("`{n}`")).collect::<Vec<_>>();
    // As serde words the list of its variants.
    let expected = match quoted(&mut builtin.iter().copied()).as_slice() {
        [one] => one.clone(),
        [a, b] => format!("{a} or {b}"),
        all => format!("one of {}", all.join(", ")),
    };
    let registered = quoted(&mut names.iter().map(String::as_str)).join(", ");
    Err(format!("unknown variant `{name}`, expected {expected}, or a registered {what}: {registered}"))
}

/// Writes a registered model's table as a file has it: `tag_key = tag` first, then its keys.
pub(crate) fn serialize_tagged<S: serde::Serializer>(
    serializer: S,
    tag_key: &str,
    tag: &str,
    params: &Table,
) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeMap as _;
    let mut map = serializer.serialize_map(Some(params.len() + 1))?;
    map.serialize_entry(tag_key, tag)?;
    for (key, value) in params {
        map.serialize_entry(key, value)?;
    }
    map.end()
}
