//! The FMU's variables, from its scenario: the wheel voltages in, the body's pose and
//! velocities and each wheel's speed, current, slips and forces out (named and in the units
//! of docs/output.md's `timeseries.csv`), and the scenario's numeric fields as parameters
//! (named by their key paths, as `rover show` prints them and scenario errors name them).
//!
//! One table serves both the model description and the running instance, so that the two
//! cannot disagree on a value reference.

use toml::{Table, Value};

/// What an importer may do with a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set by the importer before every communication step.
    Input,
    /// Computed by the FMU.
    Output,
    /// Fixed before the simulation starts (FMI variability `fixed`).
    Parameter,
}

/// A variable's FMI base type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaseType {
    /// `fmi2Real`.
    Real,
    /// `fmi2Integer`.
    Integer,
    /// `fmi2String`.
    String,
}

/// The body outputs, in the order of `eta` then `nu` (`timeseries.csv`'s columns).
pub const BODY_OUTPUTS: [(&str, &str, &str); 12] = [
    ("x", "m", "CoG position, north (NED)"),
    ("y", "m", "CoG position, east (NED)"),
    ("z", "m", "CoG position, down (NED); follows the ground"),
    ("phi", "rad", "roll (imposed by the terrain)"),
    ("theta", "rad", "pitch (imposed by the terrain)"),
    ("psi", "rad", "yaw"),
    ("u", "m/s", "body velocity, forward"),
    ("v", "m/s", "body velocity, right"),
    ("w", "m/s", "body velocity, down (0 on the ground)"),
    ("p", "rad/s", "body roll rate (0 on the ground)"),
    ("q", "rad/s", "body pitch rate (0 on the ground)"),
    ("r", "rad/s", "body yaw rate"),
];

/// A wheel output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WheelQuantity {
    /// `omega_k`: wheel angular speed.
    Omega,
    /// `i_k`: armature current.
    Current,
    /// `sx_k`: signed longitudinal slip.
    SlipX,
    /// `sy_k`: signed lateral slip.
    SlipY,
    /// `fx_k`: longitudinal tyre force on the body, body frame.
    ForceX,
    /// `fy_k`: lateral tyre force on the body, body frame.
    ForceY,
    /// `fz_k`: vertical wheel load.
    Load,
}

impl WheelQuantity {
    /// Every wheel output, in the order of the variable table.
    pub const ALL: [Self; 7] =
        [Self::Omega, Self::Current, Self::SlipX, Self::SlipY, Self::ForceX, Self::ForceY, Self::Load];

    /// The column name's stem (`omega` of `omega_1`), unit and meaning.
    #[must_use]
    pub fn describe(self) -> (&'static str, &'static str, &'static str) {
        match self {
            Self::Omega => ("omega", "rad/s", "wheel angular speed"),
            Self::Current => ("i", "A", "armature current"),
            Self::SlipX => ("sx", "1", "signed longitudinal slip (positive driving)"),
            Self::SlipY => ("sy", "1", "signed lateral slip"),
            Self::ForceX => ("fx", "N", "longitudinal tyre force on the body, body frame"),
            Self::ForceY => ("fy", "N", "lateral tyre force on the body, body frame"),
            Self::Load => ("fz", "N", "vertical wheel load"),
        }
    }
}

/// What a variable is to the instance.
#[derive(Debug, Clone, PartialEq)]
pub enum Role {
    /// The voltage of wheel `k` (0-based), `V_{k+1}`.
    Voltage(usize),
    /// `BODY_OUTPUTS[i]`.
    Body(usize),
    /// A wheel's output.
    Wheel {
        /// 0-based wheel.
        wheel: usize,
        /// Which quantity.
        quantity: WheelQuantity,
    },
    /// A numeric field of the scenario, at every key path listed (one, or every wheel's
    /// field for a `rover.wheels[*]` parameter).
    Field(Vec<String>),
    /// The friction model's name.
    Friction,
}

/// A start value.
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    /// A real.
    Real(f64),
    /// An integer.
    Integer(i64),
    /// A string.
    String(String),
}

/// One variable of the FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// The name in the model description.
    pub name: String,
    /// The value reference (unique over all base types, from 1 on).
    pub value_reference: u32,
    /// Input, output or parameter.
    pub causality: Causality,
    /// Its base type.
    pub base_type: BaseType,
    /// Its unit, as docs/output.md writes it (`m/s`), for reals.
    pub unit: Option<&'static str>,
    /// One line on what it is.
    pub description: String,
    /// The start value (inputs and parameters only).
    pub start: Option<Start>,
    /// What it is to the instance.
    pub role: Role,
}

/// The variables of one scenario's FMU, by value reference.
#[derive(Debug, Clone, PartialEq)]
pub struct Variables {
    list: Vec<Variable>,
    wheels: usize,
}

/// Top-level keys whose fields are not parameters: `duration` is the importer's stop time,
/// `[input]` is replaced by the FMU's inputs, and studies are refused.
const NOT_PARAMETERS: [&str; 4] = ["duration", "input", "monte_carlo", "sweep"];

impl Variables {
    /// The table for a scenario document (`to_toml` of a scenario, parsed) with `wheels`
    /// wheels, whose friction model is `friction` by default.
    #[must_use]
    pub fn new(doc: &Table, wheels: usize, friction: &str) -> Self {
        let mut list = Vec::new();
        let mut push = |name: String, causality, base_type, unit, description: String, start, role| {
            let value_reference = u32::try_from(list.len() + 1).unwrap_or(u32::MAX);
            list.push(Variable { name, value_reference, causality, base_type, unit, description, start, role });
        };
        for k in 0..wheels {
            push(
                format!("V_{}", k + 1),
                Causality::Input,
                BaseType::Real,
                Some("V"),
                format!("motor voltage of wheel {}, held over the communication step (clamped to the supply)", k + 1),
                Some(Start::Real(0.0)),
                Role::Voltage(k),
            );
        }
        for (i, (name, unit, description)) in BODY_OUTPUTS.iter().enumerate() {
            push(
                (*name).to_owned(),
                Causality::Output,
                BaseType::Real,
                Some(*unit),
                (*description).to_owned(),
                None,
                Role::Body(i),
            );
        }
        for k in 0..wheels {
            for quantity in WheelQuantity::ALL {
                let (stem, unit, description) = quantity.describe();
                push(
                    format!("{stem}_{}", k + 1),
                    Causality::Output,
                    BaseType::Real,
                    Some(unit),
                    format!("{description}, wheel {}", k + 1),
                    None,
                    Role::Wheel { wheel: k, quantity },
                );
            }
        }
        push(
            "friction".to_owned(),
            Causality::Parameter,
            BaseType::String,
            None,
            "friction model: slip (the paper's), torque (the baseline) or soil".to_owned(),
            Some(Start::String(friction.to_owned())),
            Role::Friction,
        );
        for field in parameter_fields(doc) {
            let doc_line = rover_scenarios::annotate::key_doc(&field.paths[0]).unwrap_or("");
            let (base_type, start) = match field.value {
                Value::Integer(i) => (BaseType::Integer, Start::Integer(i)),
                Value::Float(x) => (BaseType::Real, Start::Real(x)),
                _ => continue,
            };
            push(
                field.name,
                Causality::Parameter,
                base_type,
                None,
                doc_line.to_owned(),
                Some(start),
                Role::Field(field.paths),
            );
        }
        Self { list, wheels }
    }

    /// Every variable, by value reference (the first is 1).
    #[must_use]
    pub fn all(&self) -> &[Variable] {
        &self.list
    }

    /// The variable with value reference `vr`.
    #[must_use]
    pub fn get(&self, vr: u32) -> Option<&Variable> {
        let index = usize::try_from(vr).ok()?.checked_sub(1)?;
        self.list.get(index)
    }

    /// The variable called `name`.
    #[must_use]
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.list.iter().find(|v| v.name == name)
    }

    /// Number of wheels (of inputs).
    #[must_use]
    pub fn wheels(&self) -> usize {
        self.wheels
    }
}

/// A parameter found in the document.
struct Field {
    name: String,
    paths: Vec<String>,
    value: Value,
}

/// The numeric fields of `doc` as parameters. The fields of `rover.wheels` that every wheel
/// gives the same value become one `rover.wheels[*].…` parameter (one knob for all four
/// tyres' `mu_max`); the others are one per wheel.
fn parameter_fields(doc: &Table) -> Vec<Field> {
    let mut leaves = Vec::new();
    for (key, value) in doc {
        if !NOT_PARAMETERS.contains(&key.as_str()) {
            collect(value, key.clone(), &mut leaves);
        }
    }
    let mut fields: Vec<Field> = Vec::new();
    for (path, value) in leaves {
        let Some(rest) = wheel_field(&path) else {
            fields.push(Field { name: path.clone(), paths: vec![path], value });
            continue;
        };
        let shared = format!("rover.wheels[*]{rest}");
        if fields.iter().any(|f| f.name == shared || f.paths.contains(&path)) {
            continue;
        }
        let wheels: Vec<(String, Value)> = siblings(doc, rest);
        if wheels.iter().all(|(_, v)| v == &value) && wheels.len() > 1 {
            fields.push(Field { name: shared, paths: wheels.into_iter().map(|(p, _)| p).collect(), value });
        } else {
            fields.push(Field { name: path.clone(), paths: vec![path], value });
        }
    }
    fields
}

/// `.tyre.mu_max` of `rover.wheels[2].tyre.mu_max`.
fn wheel_field(path: &str) -> Option<&str> {
    let rest = path.strip_prefix("rover.wheels[")?;
    let close = rest.find(']')?;
    Some(&rest[close + 1..])
}

/// Every wheel's field `rest`, with its value, where the wheel has it.
fn siblings(doc: &Table, rest: &str) -> Vec<(String, Value)> {
    let count = match doc.get("rover").and_then(|r| r.get("wheels")) {
        Some(Value::Array(wheels)) => wheels.len(),
        _ => 0,
    };
    (0..count)
        .filter_map(|k| {
            let path = format!("rover.wheels[{k}]{rest}");
            match rover_scenarios::value_at(doc, &path) {
                Ok(Some(value)) => Some((path, value.clone())),
                _ => None,
            }
        })
        .collect()
}

/// The numeric leaves under `value`, at `path`, in document order.
fn collect(value: &Value, path: String, out: &mut Vec<(String, Value)>) {
    match value {
        Value::Float(_) | Value::Integer(_) => out.push((path, value.clone())),
        Value::Table(table) => {
            for (key, child) in table {
                collect(child, format!("{path}.{key}"), out);
            }
        }
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                collect(item, format!("{path}[{i}]"), out);
            }
        }
        _ => {}
    }
}
