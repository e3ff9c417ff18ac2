//! One FMU instance as safe Rust: FMI 2.0's co-simulation state machine (3.0's, without
//! event mode, maps onto it) over the same [`Simulation`] that `rover run` steps. The C
//! functions (`ffi/`) only translate pointers and statuses to and from this.

use rover_scenarios::{FrictionKind, Scenario, from_toml, prepare, to_toml, value_at_mut};
use rover_sim::{Simulation, Snapshot};
use toml::{Table, Value};

use crate::FmuError;
use crate::variables::{BaseType, Causality, Role, Start, Variables, WheelQuantity};

/// Where an instance is in FMI 2.0's co-simulation state machine (standard section 4.2.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// After `fmi2Instantiate`: parameters and start values may be set.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    Initialization,
    /// Stepping: inputs set, `fmi2DoStep`, outputs read.
    StepComplete,
    /// After `fmi2Terminate`: outputs may still be read.
    Terminated,
    /// After an error: only `fmi2Reset` and `fmi2FreeInstance` help.
    Error,
}

/// A running (or not yet started) rover FMU.
#[derive(Debug)]
pub struct Instance {
    variables: Variables,
    /// The scenario as packed, the defaults of every parameter.
    document: Table,
    source_name: String,
    default_friction: String,
    /// The current value of every variable, by value reference - 1 (outputs: unused).
    values: Vec<Start>,
    phase: Phase,
    /// Built when the parameters are final (or earlier, when outputs are read in
    /// initialisation mode); dropped when a parameter changes before that.
    simulation: Option<Simulation>,
    /// The importer's start time; the simulation's clock starts at 0.
    start_time: f64,
    /// The voltages last given to the simulation.
    applied: Vec<f64>,
    /// The outputs at the current state and inputs, once read (`None` after a step or an
    /// input change): one evaluation answers every `fmi2GetReal` until then.
    snapshot: Snapshot,
    snapshot_valid: bool,
}

/// Where `fmi2GetReal` finds a variable's value.
enum Read {
    /// In the snapshot's `eta`, then `nu`.
    Body(usize),
    /// In a wheel's snapshot.
    Wheel(usize, WheelQuantity),
    /// In the values the importer set (inputs, parameters).
    Stored,
}

/// Relative tolerance on the importer's times: its communication points are sums or
/// products of its step size, ours whole control periods.
const TIME_TOLERANCE: f64 = 1e-9;

impl Instance {
    /// An instance of the scenario `scenario_toml` (as packed in the FMU's resources),
    /// with the `friction` model unless a parameter changes it.
    ///
    /// # Errors
    /// [`FmuError::Scenario`] if the scenario does not read or is a study, and
    /// [`FmuError::Unsupported`] for parts an FMU cannot carry.
    pub fn new(scenario_toml: &str, source_name: &str, friction: &str) -> Result<Self, FmuError> {
        let scenario = from_toml(scenario_toml, source_name)?;
        let (document, wheels) = canonical_document(&scenario)?;
        FrictionKind::from_name(friction).ok_or_else(|| FmuError::Invalid {
            variable: "friction".into(),
            message: format!("unknown friction model `{friction}`; the FMU runs slip, torque or soil"),
        })?;
        let variables = Variables::new(&document, wheels, friction);
        let values = variables.all().iter().map(|v| v.start.clone().unwrap_or(Start::Real(0.0))).collect();
        Ok(Self {
            variables,
            document,
            source_name: source_name.to_owned(),
            default_friction: friction.to_owned(),
            values,
            phase: Phase::Instantiated,
            simulation: None,
            start_time: 0.0,
            applied: vec![f64::NAN; wheels],
            snapshot: Snapshot::default(),
            snapshot_valid: false,
        })
    }

    /// The variable table.
    #[must_use]
    pub fn variables(&self) -> &Variables {
        &self.variables
    }

    /// Where the instance is.
    #[must_use]
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The importer's time now: its start time plus the simulated time.
    #[must_use]
    pub fn time(&self) -> f64 {
        self.start_time + self.simulation.as_ref().map_or(0.0, Simulation::time)
    }

    /// The simulation, once built.
    #[must_use]
    pub fn simulation(&self) -> Option<&Simulation> {
        self.simulation.as_ref()
    }

    /// `fmi2SetupExperiment`: the start time (the tolerance and stop time are the
    /// scenario's: its integrator settings are parameters).
    ///
    /// # Errors
    /// Outside the instantiated phase, or for a non-finite start time.
    pub fn setup_experiment(&mut self, start_time: f64) -> Result<(), FmuError> {
        self.expect(&[Phase::Instantiated], "fmi2SetupExperiment")?;
        if !start_time.is_finite() {
            return Err(FmuError::Invalid {
                variable: "startTime".into(),
                message: format!("must be finite, got {start_time}"),
            });
        }
        self.start_time = start_time;
        Ok(())
    }

    /// `fmi2EnterInitializationMode`.
    ///
    /// # Errors
    /// Outside the instantiated phase.
    pub fn enter_initialization(&mut self) -> Result<(), FmuError> {
        self.expect(&[Phase::Instantiated], "fmi2EnterInitializationMode")?;
        self.phase = Phase::Initialization;
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: the parameters are final, and the scenario is built
    /// with them, so a bad value is refused here with the scenario files' message.
    ///
    /// # Errors
    /// Outside initialisation mode, and [`FmuError::Scenario`] naming the key path.
    pub fn exit_initialization(&mut self) -> Result<(), FmuError> {
        self.expect(&[Phase::Initialization], "fmi2ExitInitializationMode")?;
        self.build()?;
        self.phase = Phase::StepComplete;
        Ok(())
    }

    /// `fmi2DoStep`: advances from `current` (which must be where the last step ended) by
    /// `step`, a whole number of control periods, with the inputs held.
    ///
    /// # Errors
    /// A time that is not the instance's, a step that is not a whole number of control
    /// periods, and the simulation's own errors (the instance then stays in error).
    pub fn do_step(&mut self, current: f64, step: f64) -> Result<(), FmuError> {
        self.expect(&[Phase::StepComplete], "fmi2DoStep")?;
        let start_time = self.start_time;
        let sim = self.simulation.as_mut().ok_or(FmuError::State { call: "fmi2DoStep", phase: Phase::StepComplete })?;
        let period = sim.control_period();
        let now = start_time + sim.time();
        if !current.is_finite() || (current - now).abs() > TIME_TOLERANCE * now.abs().max(1.0) {
            return Err(FmuError::Time { current, expected: now });
        }
        let periods = (step / period).round();
        if !(step.is_finite() && periods >= 1.0 && (periods * period - step).abs() <= TIME_TOLERANCE * step.max(period))
        {
            return Err(FmuError::StepSize { step, period });
        }
        self.apply_inputs()?;
        let sim = self.simulation.as_mut().ok_or(FmuError::State { call: "fmi2DoStep", phase: Phase::StepComplete })?;
        // The inputs hold over the whole communication step, so the integrator may step
        // across the control instants inside it, as `rover run` does under a schedule.
        let steps = periods as u64;
        let until = (sim.time() / period).round() + periods;
        sim.hold_inputs_until(until * period);
        self.snapshot_valid = false;
        for _ in 0..steps {
            if let Err(error) = sim.step() {
                self.phase = Phase::Error;
                return Err(FmuError::Simulation(error.to_string()));
            }
        }
        Ok(())
    }

    /// `fmi2Terminate`.
    ///
    /// # Errors
    /// Before initialisation or after an error.
    pub fn terminate(&mut self) -> Result<(), FmuError> {
        self.expect(&[Phase::StepComplete, Phase::Terminated], "fmi2Terminate")?;
        self.phase = Phase::Terminated;
        Ok(())
    }

    /// `fmi2Reset`: back to the state right after instantiation, every value at its start.
    pub fn reset(&mut self) {
        self.values = self.variables.all().iter().map(|v| v.start.clone().unwrap_or(Start::Real(0.0))).collect();
        self.phase = Phase::Instantiated;
        self.simulation = None;
        self.start_time = 0.0;
        self.applied.fill(f64::NAN);
        self.snapshot_valid = false;
    }

    /// `fmi2SetReal` of one variable.
    ///
    /// # Errors
    /// An unknown value reference, a variable that is not a real, an output, a parameter
    /// after initialisation, a non-finite value.
    pub fn set_real(&mut self, vr: u32, value: f64) -> Result<(), FmuError> {
        let index = self.settable(vr, BaseType::Real, "fmi2SetReal")?;
        if !value.is_finite() {
            return Err(FmuError::Invalid {
                variable: self.variables.all()[index].name.clone(),
                message: format!("must be finite, got {value}"),
            });
        }
        self.values[index] = Start::Real(value);
        Ok(())
    }

    /// `fmi2SetInteger` of one variable.
    ///
    /// # Errors
    /// As [`Instance::set_real`].
    pub fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), FmuError> {
        let index = self.settable(vr, BaseType::Integer, "fmi2SetInteger")?;
        self.values[index] = Start::Integer(i64::from(value));
        Ok(())
    }

    /// `fmi2SetString` of one variable (the friction model).
    ///
    /// # Errors
    /// As [`Instance::set_real`]; an unknown friction model.
    pub fn set_string(&mut self, vr: u32, value: &str) -> Result<(), FmuError> {
        let index = self.settable(vr, BaseType::String, "fmi2SetString")?;
        if !matches!(value, "slip" | "torque" | "soil") {
            return Err(FmuError::Invalid {
                variable: "friction".into(),
                message: format!("unknown friction model `{value}`; the FMU runs slip, torque or soil"),
            });
        }
        self.values[index] = Start::String(value.to_owned());
        Ok(())
    }

    /// `fmi2GetReal` of one variable: an output from the simulation's state now, or the
    /// value an input or parameter holds.
    ///
    /// # Errors
    /// An unknown value reference or a variable that is not a real; building the
    /// simulation (outputs read during initialisation) or evaluating its snapshot.
    pub fn get_real(&mut self, vr: u32) -> Result<f64, FmuError> {
        let variable = self.variables.get(vr).ok_or(FmuError::ValueReference { vr, call: "fmi2GetReal" })?;
        if variable.base_type != BaseType::Real {
            return Err(FmuError::WrongType { vr, name: variable.name.clone(), call: "fmi2GetReal" });
        }
        // Copied out of the table (no allocation), so that the snapshot can borrow `self`.
        let read = match &variable.role {
            Role::Body(i) => Read::Body(*i),
            Role::Wheel { wheel, quantity } => Read::Wheel(*wheel, *quantity),
            _ => Read::Stored,
        };
        match read {
            Read::Body(i) => {
                let snapshot = self.snapshot()?;
                Ok(if i < 6 { snapshot.eta[i] } else { snapshot.nu[i - 6] })
            }
            Read::Wheel(wheel, quantity) => {
                let snapshot = self.snapshot()?;
                let w = &snapshot.wheels[wheel];
                let c = &w.contact;
                Ok(match quantity {
                    WheelQuantity::Omega => w.omega,
                    WheelQuantity::Current => w.current,
                    WheelQuantity::SlipX => c.slip_x,
                    WheelQuantity::SlipY => c.slip_y,
                    WheelQuantity::ForceX => c.force_x,
                    WheelQuantity::ForceY => c.force_y,
                    WheelQuantity::Load => c.load,
                })
            }
            Read::Stored => match &self.values[vr as usize - 1] {
                Start::Real(x) => Ok(*x),
                _ => Err(FmuError::WrongType {
                    vr,
                    name: self.variables.all()[vr as usize - 1].name.clone(),
                    call: "fmi2GetReal",
                }),
            },
        }
    }

    /// `fmi2GetInteger` of one variable.
    ///
    /// # Errors
    /// An unknown value reference or a variable that is not an integer.
    pub fn get_integer(&self, vr: u32) -> Result<i32, FmuError> {
        let index = self.typed(vr, BaseType::Integer, "fmi2GetInteger")?;
        match &self.values[index] {
            Start::Integer(i) => Ok(i32::try_from(*i).unwrap_or(if *i < 0 { i32::MIN } else { i32::MAX })),
            _ => {
                Err(FmuError::WrongType { vr, name: self.variables.all()[index].name.clone(), call: "fmi2GetInteger" })
            }
        }
    }

    /// `fmi2GetString` of one variable.
    ///
    /// # Errors
    /// An unknown value reference or a variable that is not a string.
    pub fn get_string(&self, vr: u32) -> Result<&str, FmuError> {
        let index = self.typed(vr, BaseType::String, "fmi2GetString")?;
        match &self.values[index] {
            Start::String(s) => Ok(s),
            _ => Err(FmuError::WrongType { vr, name: self.variables.all()[index].name.clone(), call: "fmi2GetString" }),
        }
    }

    /// The scenario with the parameters' current values, and its friction model.
    ///
    /// # Errors
    /// [`FmuError::Scenario`] naming the key path of a value the scenario refuses.
    pub fn scenario(&self) -> Result<(Scenario, FrictionKind), FmuError> {
        let mut document = self.document.clone();
        let mut friction = self.default_friction.as_str();
        for (variable, value) in self.variables.all().iter().zip(&self.values) {
            match (&variable.role, value) {
                (Role::Field(paths), value) => {
                    let value = match value {
                        Start::Real(x) => Value::Float(*x),
                        Start::Integer(i) => Value::Integer(*i),
                        Start::String(s) => Value::String(s.clone()),
                    };
                    for path in paths {
                        if let Ok(Some(slot)) = value_at_mut(&mut document, path) {
                            *slot = value.clone();
                        }
                    }
                }
                (Role::Friction, Start::String(name)) => friction = name,
                _ => {}
            }
        }
        let text = toml::to_string(&document).map_err(|e| FmuError::Unsupported(e.to_string()))?;
        let scenario = from_toml(&text, &self.source_name)?;
        let kind = FrictionKind::from_name(friction).ok_or_else(|| FmuError::Invalid {
            variable: "friction".into(),
            message: format!("unknown friction model `{friction}`"),
        })?;
        Ok((scenario, kind))
    }

    fn build(&mut self) -> Result<(), FmuError> {
        if self.simulation.is_none() {
            let (scenario, kind) = self.scenario()?;
            let prepared = prepare(&scenario, kind)?;
            self.simulation = Some(prepared.simulation);
            self.applied.fill(f64::NAN);
            self.snapshot_valid = false;
        }
        Ok(())
    }

    /// Gives the simulation the inputs' voltages if they changed (so that an unchanged
    /// input keeps the integrator's steps going, as in `rover run`).
    fn apply_inputs(&mut self) -> Result<(), FmuError> {
        let Some(sim) = self.simulation.as_mut() else { return Ok(()) };
        let mut changed = false;
        for (k, applied) in self.applied.iter_mut().enumerate() {
            let Start::Real(v) = self.values[k] else { continue };
            if v.to_bits() != applied.to_bits() {
                *applied = v;
                changed = true;
            }
        }
        if changed {
            sim.set_voltages(&self.applied).map_err(|e| FmuError::Simulation(e.to_string()))?;
            self.snapshot_valid = false;
        }
        Ok(())
    }

    fn snapshot(&mut self) -> Result<&Snapshot, FmuError> {
        self.build()?;
        self.apply_inputs()?;
        if !self.snapshot_valid {
            let sim = self.simulation.as_mut().ok_or(FmuError::State { call: "fmi2GetReal", phase: self.phase })?;
            let now = sim.snapshot().map_err(|e| FmuError::Simulation(e.to_string()))?;
            // Field by field, into the buffers of the last one: no allocation per step.
            let kept = &mut self.snapshot;
            kept.t = now.t;
            kept.eta = now.eta;
            kept.nu = now.nu;
            kept.supply_energy = now.supply_energy;
            kept.mechanical_energy = now.mechanical_energy;
            kept.lift_off = now.lift_off;
            kept.load_converged = now.load_converged;
            kept.wheels.clear();
            kept.wheels.extend_from_slice(&now.wheels);
            self.snapshot_valid = true;
        }
        Ok(&self.snapshot)
    }

    fn expect(&self, phases: &[Phase], call: &'static str) -> Result<(), FmuError> {
        if phases.contains(&self.phase) { Ok(()) } else { Err(FmuError::State { call, phase: self.phase }) }
    }

    fn typed(&self, vr: u32, base_type: BaseType, call: &'static str) -> Result<usize, FmuError> {
        let variable = self.variables.get(vr).ok_or(FmuError::ValueReference { vr, call })?;
        if variable.base_type != base_type {
            return Err(FmuError::WrongType { vr, name: variable.name.clone(), call });
        }
        Ok(vr as usize - 1)
    }

    /// The index of a variable the importer may set now.
    fn settable(&mut self, vr: u32, base_type: BaseType, call: &'static str) -> Result<usize, FmuError> {
        let index = self.typed(vr, base_type, call)?;
        let variable = &self.variables.all()[index];
        match variable.causality {
            Causality::Output => Err(FmuError::NotSettable { name: variable.name.clone(), why: "it is an output" }),
            Causality::Parameter if !matches!(self.phase, Phase::Instantiated | Phase::Initialization) => {
                Err(FmuError::NotSettable {
                    name: variable.name.clone(),
                    why: "parameters are fixed after initialisation",
                })
            }
            Causality::Parameter => {
                // A parameter changed: what was built from the old value is stale.
                self.simulation = None;
                Ok(index)
            }
            Causality::Input if self.phase == Phase::Error => Err(FmuError::State { call, phase: self.phase }),
            Causality::Input => Ok(index),
        }
    }

    /// Marks the instance as failed (after an error the importer must reset it).
    pub fn fail(&mut self) {
        self.phase = Phase::Error;
    }
}

/// The scenario as a document with every field present (what `rover show` prints), and its
/// wheel count.
///
/// # Errors
/// For a study, and for a height map (its file is not packed).
pub fn canonical_document(scenario: &Scenario) -> Result<(Table, usize), FmuError> {
    if rover_scenarios::is_study(scenario) {
        return Err(FmuError::Unsupported(
            "a study or sweep runs many scenarios; an FMU is one rover: give it one of the scenario's runs".into(),
        ));
    }
    let text = to_toml(scenario)?;
    let document: Table = text.parse().map_err(|e: toml::de::Error| FmuError::Unsupported(e.to_string()))?;
    let terrain_kind =
        document.get("environment").and_then(|e| e.get("terrain")).and_then(|t| t.get("kind")).and_then(Value::as_str);
    if terrain_kind == Some("height-map") {
        return Err(FmuError::Unsupported(
            "environment.terrain: a height map reads its file at run time, which the FMU does not pack yet; use flat or inclined-plane".into(),
        ));
    }
    Ok((document, scenario.rover.wheels.len()))
}
