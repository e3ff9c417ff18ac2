//! `modelDescription.xml` (FMI 2.0 standard, section 2.2) for one scenario's FMU.
//!
//! Written by hand: a flat list of elements whose only variable text is attribute values,
//! escaped here; FMPy's `validate_fmu` checks the result against the standard's schema in
//! CI (docs/fmu.md).

use std::fmt::Write as _;

use rover_scenarios::{FrictionKind, MotorConfig, Scenario};
use sha2::{Digest, Sha256};

use crate::FmuError;
use crate::instance::canonical_document;
use crate::variables::{BaseType, Causality, Start, Variable, Variables};

/// The FMU's model identifier: the shared library is `binaries/<platform>/rover_fmu.so`.
pub const MODEL_IDENTIFIER: &str = "rover_fmu";

/// The units of the variables, as FMI base-unit exponents (kg, m, s, A, rad).
const UNITS: [(&str, &str); 9] = [
    ("s", r#"s="1""#),
    ("m", r#"m="1""#),
    ("rad", r#"rad="1""#),
    ("m/s", r#"m="1" s="-1""#),
    ("rad/s", r#"s="-1" rad="1""#),
    ("A", r#"A="1""#),
    ("V", r#"kg="1" m="2" s="-3" A="-1""#),
    ("N", r#"kg="1" m="1" s="-2""#),
    ("1", ""),
];

/// The FMU's GUID: a digest of this library's version, the scenario as packed (complete,
/// canonical TOML) and the default friction model. The library recomputes it from its
/// resources when instantiated and refuses a description made for something else.
#[must_use]
pub fn guid(scenario_toml: &str, friction: &str) -> String {
    let mut hasher = Sha256::new();
    hasher.update(env!("CARGO_PKG_VERSION").as_bytes());
    hasher.update(b"\0");
    hasher.update(scenario_toml.as_bytes());
    hasher.update(b"\0friction=");
    hasher.update(friction.as_bytes());
    let hex: String = hasher.finalize().iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!("{{{}-{}-{}-{}-{}}}", &hex[0..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..32])
}

/// Which version of the standard a model description follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    /// FMI 2.0 (the library's `fmi2…` functions; `binaries/linux64/`).
    Fmi2,
    /// FMI 3.0 (the library's `fmi3…` functions; `binaries/x86_64-linux/`).
    Fmi3,
}

/// The model description of `scenario`'s FMU for `version` of the standard, with the
/// `friction` model by default, and the scenario's canonical TOML that goes with it into
/// `resources/scenario.toml`.
///
/// # Errors
/// As [`canonical_document`]; a friction model the FMU cannot carry (a registered one).
pub fn model_description(
    scenario: &Scenario,
    friction: FrictionKind,
    version: FmiVersion,
) -> Result<(String, String), FmuError> {
    if matches!(friction, FrictionKind::Registered(_)) {
        return Err(FmuError::Unsupported(format!(
            "the friction model `{friction}` is registered by the program that runs it; the FMU's library carries slip, torque and soil only"
        )));
    }
    let (document, wheels) = canonical_document(scenario)?;
    let toml_text = rover_scenarios::to_toml(scenario)?;
    let variables = Variables::new(&document, wheels, friction.name());
    let mut xml = String::with_capacity(64 * 1024);
    let description = format!("{}: {}", scenario.name, scenario.description);
    let token = guid(&toml_text, friction.name());
    let _ = writeln!(xml, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let (name, text, tool) = (escape(&scenario.name), escape(&description), env!("CARGO_PKG_VERSION"));
    match version {
        FmiVersion::Fmi2 => {
            let _ = writeln!(
                xml,
                r#"<fmiModelDescription fmiVersion="2.0" modelName="{name}" guid="{token}" description="{text}" generationTool="rover-slip-sim {tool}" variableNamingConvention="flat" numberOfEventIndicators="0">"#
            );
            let _ = writeln!(
                xml,
                r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="false" canSerializeFMUstate="false" providesDirectionalDerivative="false"/>"#
            );
        }
        FmiVersion::Fmi3 => {
            let _ = writeln!(
                xml,
                r#"<fmiModelDescription fmiVersion="3.0" modelName="{name}" instantiationToken="{token}" description="{text}" generationTool="rover-slip-sim {tool}" variableNamingConvention="flat">"#
            );
            let _ = writeln!(
                xml,
                r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="false" canSerializeFMUState="false" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" hasEventMode="false" canReturnEarlyAfterIntermediateUpdate="false" providesIntermediateUpdate="false" maxOutputDerivativeOrder="0"/>"#
            );
        }
    }
    let _ = writeln!(xml, "  <UnitDefinitions>");
    for (name, exponents) in UNITS {
        let _ = writeln!(xml, r#"    <Unit name="{}"><BaseUnit {exponents}/></Unit>"#, escape(name));
    }
    let _ = writeln!(xml, "  </UnitDefinitions>");
    let _ = writeln!(xml, "  <LogCategories>");
    let _ = writeln!(xml, r#"    <Category name="logStatusError" description="Why a call returned an error"/>"#);
    let _ = writeln!(xml, r#"    <Category name="logAll" description="Every message"/>"#);
    let _ = writeln!(xml, "  </LogCategories>");
    let _ = writeln!(
        xml,
        r#"  <DefaultExperiment startTime="0" stopTime="{}" stepSize="{}"/>"#,
        scenario.duration, scenario.simulation.control_period
    );
    let _ = writeln!(xml, "  <ModelVariables>");
    match version {
        FmiVersion::Fmi2 => write_variables_fmi2(&mut xml, &variables),
        FmiVersion::Fmi3 => write_variables_fmi3(&mut xml, &variables),
    }
    let _ = writeln!(xml, "  </ModelVariables>");
    // With an inductance in every motor the outputs are functions of the state alone: an
    // input acts on them through the state's derivatives, so none depends on the inputs
    // directly, and importers see no algebraic loop. A quasi-static current (inductance 0)
    // or an actuator of the user's may pass the voltage straight through.
    let no_feedthrough =
        scenario.rover.wheels.iter().all(|w| matches!(&w.motor, MotorConfig::Dc(params) if params.inductance > 0.0));
    let dependencies = if no_feedthrough { r#" dependencies="""# } else { "" };
    let outputs: Vec<(usize, u32)> = variables
        .all()
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| (i + 1, v.value_reference))
        .collect();
    let _ = writeln!(xml, "  <ModelStructure>");
    match version {
        FmiVersion::Fmi2 => {
            // FMI 2 refers to variables by their 1-based place in ModelVariables.
            let _ = writeln!(xml, "    <Outputs>");
            for (index, _) in &outputs {
                let _ = writeln!(xml, r#"      <Unknown index="{index}"{dependencies}/>"#);
            }
            let _ = writeln!(xml, "    </Outputs>");
            let _ = writeln!(xml, "    <InitialUnknowns>");
            for (index, _) in &outputs {
                let _ = writeln!(xml, r#"      <Unknown index="{index}"/>"#);
            }
            let _ = writeln!(xml, "    </InitialUnknowns>");
        }
        FmiVersion::Fmi3 => {
            // FMI 3 by value reference.
            for (_, vr) in &outputs {
                let _ = writeln!(xml, r#"    <Output valueReference="{vr}"{dependencies}/>"#);
            }
            for (_, vr) in &outputs {
                let _ = writeln!(xml, r#"    <InitialUnknown valueReference="{vr}"/>"#);
            }
        }
    }
    let _ = writeln!(xml, "  </ModelStructure>");
    let _ = writeln!(xml, "</fmiModelDescription>");
    Ok((xml, toml_text))
}

/// The value reference of FMI 3's independent variable `time` (FMI 2 has none).
pub const TIME_VALUE_REFERENCE: u32 = 0;

fn causality_of(variable: &Variable) -> (&'static str, &'static str) {
    match variable.causality {
        Causality::Input => ("input", "continuous"),
        Causality::Output => ("output", "continuous"),
        Causality::Parameter => ("parameter", "fixed"),
    }
}

fn write_variables_fmi2(xml: &mut String, variables: &Variables) {
    for (index, variable) in variables.all().iter().enumerate() {
        let _ = writeln!(xml, "    <!-- index {} -->", index + 1);
        let (causality, variability) = causality_of(variable);
        let _ = write!(
            xml,
            r#"    <ScalarVariable name="{}" valueReference="{}" causality="{causality}" variability="{}""#,
            escape(&variable.name),
            variable.value_reference,
            if variable.base_type == BaseType::String { "fixed" } else { variability },
        );
        if variable.causality == Causality::Parameter {
            let _ = write!(xml, r#" initial="exact""#);
        }
        if !variable.description.is_empty() {
            let _ = write!(xml, r#" description="{}""#, escape(&variable.description));
        }
        let _ = write!(xml, ">");
        let unit = variable.unit.map(|u| format!(r#" unit="{}""#, escape(u))).unwrap_or_default();
        let _ = match (&variable.base_type, &variable.start) {
            (BaseType::Real, Some(Start::Real(x))) => write!(xml, r#"<Real{unit} start="{}"/>"#, real(*x)),
            (BaseType::Real, _) => write!(xml, "<Real{unit}/>"),
            (BaseType::Integer, Some(Start::Integer(i))) => write!(xml, r#"<Integer start="{i}"/>"#),
            (BaseType::Integer, _) => write!(xml, "<Integer/>"),
            (BaseType::String, Some(Start::String(s))) => write!(xml, r#"<String start="{}"/>"#, escape(s)),
            (BaseType::String, _) => write!(xml, "<String/>"),
        };
        let _ = writeln!(xml, "</ScalarVariable>");
    }
}

fn write_variables_fmi3(xml: &mut String, variables: &Variables) {
    let _ = writeln!(
        xml,
        r#"    <Float64 name="time" valueReference="{TIME_VALUE_REFERENCE}" causality="independent" variability="continuous" unit="s" description="simulation time"/>"#
    );
    for variable in variables.all() {
        let (causality, variability) = causality_of(variable);
        let element = match variable.base_type {
            BaseType::Real => "Float64",
            BaseType::Integer => "Int32",
            BaseType::String => "String",
        };
        let _ = write!(
            xml,
            r#"    <{element} name="{}" valueReference="{}" causality="{causality}" variability="{variability}""#,
            escape(&variable.name),
            variable.value_reference,
        );
        if !variable.description.is_empty() {
            let _ = write!(xml, r#" description="{}""#, escape(&variable.description));
        }
        if let Some(unit) = variable.unit {
            let _ = write!(xml, r#" unit="{}""#, escape(unit));
        }
        let _ = match &variable.start {
            Some(Start::Real(x)) => writeln!(xml, r#" start="{}"/>"#, real(*x)),
            Some(Start::Integer(i)) => writeln!(xml, r#" start="{i}"/>"#),
            // FMI 3 gives a string's start value as a child element.
            Some(Start::String(s)) => writeln!(xml, r#"><Start value="{}"/></{element}>"#, escape(s)),
            None => writeln!(xml, "/>"),
        };
    }
}

/// A real as XML Schema's `xs:double`: Rust's shortest round-trip digits.
fn real(x: f64) -> String {
    format!("{x:?}")
}

/// `text` escaped for an attribute value in double quotes.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\n' => out.push_str("&#10;"),
            '\t' => out.push_str("&#9;"),
            c if (c as u32) < 0x20 => {}
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn attribute_text_is_escaped() {
        assert_eq!(escape(r#"a<b & "c">"#), "a&lt;b &amp; &quot;c&quot;&gt;");
    }

    #[test]
    fn the_guid_changes_with_the_scenario_and_the_friction_model() {
        let a = guid("x = 1", "slip");
        assert_ne!(a, guid("x = 2", "slip"));
        assert_ne!(a, guid("x = 1", "torque"));
        assert_eq!(a.len(), 38);
    }
}
