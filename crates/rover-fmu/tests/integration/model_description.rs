//! The model description: its variables are the time series' columns and the scenario's
//! key paths, with unique value references.

use rover_fmu::{Causality, FmiVersion, guid, model_description};
use rover_scenarios::output::{RowLayout, timeseries_header};
use rover_scenarios::{FrictionKind, builtin, to_toml, value_at};

#[test]
fn the_outputs_are_columns_of_the_time_series_with_their_units() {
    let scenario = builtin("straight-line").unwrap();
    let (xml, toml_text) = model_description(&scenario, FrictionKind::Slip, FmiVersion::Fmi2).unwrap();
    let header = timeseries_header(&RowLayout { wheels: 4, sinkage: false });
    let columns: Vec<&str> = header.split(',').collect();
    let instance = rover_fmu::Instance::new(&toml_text, "sl", "slip").unwrap();
    let variables = instance.variables();
    let outputs: Vec<_> = variables.all().iter().filter(|v| v.causality == Causality::Output).collect();
    assert_eq!(outputs.len(), 12 + 4 * 7);
    for output in &outputs {
        assert!(columns.contains(&output.name.as_str()), "{} is not a timeseries.csv column", output.name);
        assert!(xml.contains(&format!(r#"name="{}" valueReference="{}""#, output.name, output.value_reference)));
    }
    for (name, unit) in
        [("x", "m"), ("psi", "rad"), ("u", "m/s"), ("r", "rad/s"), ("i_2", "A"), ("fz_4", "N"), ("sx_1", "1")]
    {
        assert_eq!(variables.by_name(name).unwrap().unit, Some(unit), "{name}");
    }
    for k in 1..=4 {
        let input = variables.by_name(&format!("V_{k}")).unwrap();
        assert_eq!((input.causality, input.unit), (Causality::Input, Some("V")));
    }
    assert!(xml.contains(&guid(&to_toml(&scenario).unwrap(), "slip")));
}

#[test]
fn value_references_are_unique_and_parameters_are_key_paths_of_the_scenario() {
    let scenario = builtin("serpentine-2d").unwrap();
    let (_, toml_text) = model_description(&scenario, FrictionKind::Slip, FmiVersion::Fmi2).unwrap();
    let document: toml::Table = toml_text.parse().unwrap();
    let instance = rover_fmu::Instance::new(&toml_text, "s", "slip").unwrap();
    let all = instance.variables().all();
    for (i, v) in all.iter().enumerate() {
        assert_eq!(v.value_reference as usize, i + 1);
    }
    let mut names: Vec<&str> = all.iter().map(|v| v.name.as_str()).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), all.len(), "names are unique");
    let parameters: Vec<_> =
        all.iter().filter(|v| v.causality == Causality::Parameter && v.name != "friction").collect();
    assert!(parameters.iter().any(|p| p.name == "rover.mass"));
    assert!(parameters.iter().any(|p| p.name == "rover.wheels[*].tyre.mu_max"), "one knob for the four tyres");
    assert!(parameters.iter().any(|p| p.name == "rover.wheels[0].x"), "wheel positions differ: one each");
    assert!(!parameters.iter().any(|p| p.name.starts_with("input.") || p.name == "duration"));
    for p in parameters {
        let concrete = p.name.replace("[*]", "[0]");
        assert!(matches!(value_at(&document, &concrete), Ok(Some(_))), "{} is not in the scenario", p.name);
    }
}

#[test]
fn a_registered_friction_model_cannot_be_packed() {
    let scenario = builtin("straight-line").unwrap();
    let error = model_description(&scenario, FrictionKind::Registered("lab-model"), FmiVersion::Fmi3).unwrap_err();
    assert!(error.to_string().contains("carries slip, torque and soil only"), "{error}");
}

#[test]
fn the_fmi_3_description_has_the_same_variables_by_value_reference_and_the_independent_time() {
    let scenario = builtin("straight-line").unwrap();
    let (fmi2, _) = model_description(&scenario, FrictionKind::Slip, FmiVersion::Fmi2).unwrap();
    let (fmi3, toml_text) = model_description(&scenario, FrictionKind::Slip, FmiVersion::Fmi3).unwrap();
    assert!(fmi3.contains(r#"fmiVersion="3.0""#) && fmi2.contains(r#"fmiVersion="2.0""#));
    assert!(fmi3.contains(&format!(r#"instantiationToken="{}""#, guid(&toml_text, "slip"))));
    assert!(fmi3.contains(r#"<Float64 name="time" valueReference="0" causality="independent""#));
    let instance = rover_fmu::Instance::new(&toml_text, "sl", "slip").unwrap();
    for variable in instance.variables().all() {
        let reference =
            format!(r#"name="{}" valueReference="{}""#, variable.name.replace('"', "&quot;"), variable.value_reference);
        assert!(fmi2.contains(&reference) && fmi3.contains(&reference), "{}", variable.name);
        if variable.causality == Causality::Output {
            assert!(
                fmi3.contains(&format!(r#"<Output valueReference="{}" dependencies=""/>"#, variable.value_reference))
            );
        }
    }
    assert!(fmi3.contains(r#"<String name="friction""#) && fmi3.contains(r#"<Start value="slip"/>"#));
}
