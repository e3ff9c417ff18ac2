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
use crate::variables::{BaseType, Causality, Start, Variables};

/// The FMU's model identifier: the shared library is `binaries/<platform>/rover_fmu.so`.
pub const MODEL_IDENTIFIER: &str = "rover_fmu";

/// The units of the variables, as FMI base-unit exponents (kg, m, s, A, rad).
const UNITS: [(&str, &str); 8] = [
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

/// The model description of `scenario`'s FMU with the `friction` model by default, and the
/// scenario's canonical TOML that goes with it into `resources/scenario.toml`.
///
/// # Errors
/// As [`canonical_document`]; a friction model the FMU cannot carry (a registered one).
pub fn model_description(scenario: &Scenario, friction: FrictionKind) -> Result<(String, String), FmuError> {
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
    let _ = writeln!(xml, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        xml,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}" generationTool="rover-slip-sim {}" variableNamingConvention="flat" numberOfEventIndicators="0">"#,
        escape(&scenario.name),
        guid(&toml_text, friction.name()),
        escape(&description),
        env!("CARGO_PKG_VERSION"),
    );
    let _ = writeln!(
        xml,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="false" canSerializeFMUstate="false" providesDirectionalDerivative="false"/>"#
    );
    let _ = writeln!(xml, "  <UnitDefinitions>");
    for (name, exponents) in UNITS {
        let _ = writeln!(xml, r#"    <Unit name="{}"><BaseUnit {exponents}/></Unit>"#, escape(name));
    }
    let _ = writeln!(xml, "  </UnitDefinitions>");
    let _ = writeln!(xml, "  <LogCategories>");
    let _ = writeln!(xml, r#"    <Category name="logStatusError" description="Why a call returned fmi2Error"/>"#);
    let _ = writeln!(xml, r#"    <Category name="logAll" description="Every message"/>"#);
    let _ = writeln!(xml, "  </LogCategories>");
    let _ = writeln!(
        xml,
        r#"  <DefaultExperiment startTime="0" stopTime="{}" stepSize="{}"/>"#,
        scenario.duration, scenario.simulation.control_period
    );
    let _ = writeln!(xml, "  <ModelVariables>");
    for (index, variable) in variables.all().iter().enumerate() {
        let _ = writeln!(xml, "    <!-- index {} -->", index + 1);
        let (causality, variability, initial) = match variable.causality {
            Causality::Input => ("input", "continuous", None),
            Causality::Output => ("output", "continuous", None),
            Causality::Parameter => ("parameter", "fixed", Some("exact")),
        };
        let _ = write!(
            xml,
            r#"    <ScalarVariable name="{}" valueReference="{}" causality="{causality}" variability="{}""#,
            escape(&variable.name),
            variable.value_reference,
            if variable.base_type == BaseType::String { "fixed" } else { variability },
        );
        if let Some(initial) = initial {
            let _ = write!(xml, r#" initial="{initial}""#);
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
    let _ = writeln!(xml, "  </ModelVariables>");
    // With an inductance in every motor the outputs are functions of the state alone: an
    // input acts on them through the state's derivatives, so none depends on the inputs
    // directly, and importers see no algebraic loop. A quasi-static current (inductance 0)
    // or an actuator of the user's may pass the voltage straight through.
    let no_feedthrough =
        scenario.rover.wheels.iter().all(|w| matches!(&w.motor, MotorConfig::Dc(params) if params.inductance > 0.0));
    let dependencies = if no_feedthrough { r#" dependencies="""# } else { "" };
    let _ = writeln!(xml, "  <ModelStructure>");
    let _ = writeln!(xml, "    <Outputs>");
    let outputs: Vec<usize> = variables
        .all()
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i + 1)
        .collect();
    for index in &outputs {
        let _ = writeln!(xml, r#"      <Unknown index="{index}"{dependencies}/>"#);
    }
    let _ = writeln!(xml, "    </Outputs>");
    let _ = writeln!(xml, "    <InitialUnknowns>");
    for index in &outputs {
        let _ = writeln!(xml, r#"      <Unknown index="{index}"/>"#);
    }
    let _ = writeln!(xml, "    </InitialUnknowns>");
    let _ = writeln!(xml, "  </ModelStructure>");
    let _ = writeln!(xml, "</fmiModelDescription>");
    Ok((xml, toml_text))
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
