//! Calls an FMU refuses: each an error with a message, never a panic, and the instance
//! still usable where the standard allows.

use rover_fmu::{FmuError, Instance, Phase};
use rover_scenarios::{FrictionKind, builtin, from_toml, prepare, to_toml};

use crate::common::{started, vr};

#[test]
fn a_step_that_is_not_a_whole_number_of_control_periods_is_refused() {
    let mut instance = started(&builtin("straight-line").unwrap(), "slip");
    let error = instance.do_step(0.0, 0.015).unwrap_err();
    assert!(matches!(error, FmuError::StepSize { .. }), "{error}");
    assert!(error.to_string().contains("not a whole multiple of the control period 0.01 s"), "{error}");
    // Nothing was stepped: a valid step still starts at 0.
    instance.do_step(0.0, 0.02).unwrap();
    assert_eq!(instance.time().to_bits(), 0.02f64.to_bits());
}

#[test]
fn a_communication_point_that_is_not_the_instances_time_is_refused() {
    let mut instance = started(&builtin("straight-line").unwrap(), "slip");
    instance.do_step(0.0, 0.1).unwrap();
    let error = instance.do_step(0.05, 0.01).unwrap_err();
    assert!(error.to_string().contains("is not the instance's time 0.1 s"), "{error}");
}

#[test]
fn unknown_value_references_and_wrong_types_are_errors() {
    let mut instance = started(&builtin("straight-line").unwrap(), "slip");
    let count = instance.variables().all().len() as u32;
    for bad in [0, count + 1, u32::MAX] {
        assert!(matches!(instance.get_real(bad), Err(FmuError::ValueReference { .. })));
        assert!(matches!(instance.set_real(bad, 1.0), Err(FmuError::ValueReference { .. })));
    }
    let friction = vr(&instance, "friction");
    assert!(matches!(instance.get_real(friction), Err(FmuError::WrongType { .. })));
    assert!(matches!(instance.get_integer(vr(&instance, "x")), Err(FmuError::WrongType { .. })));
    assert!(matches!(instance.set_real(vr(&instance, "x"), 1.0), Err(FmuError::NotSettable { .. })));
    assert!(matches!(instance.set_real(vr(&instance, "V_1"), f64::NAN), Err(FmuError::Invalid { .. })));
}

#[test]
fn parameters_are_fixed_once_initialised() {
    let mut instance = started(&builtin("straight-line").unwrap(), "slip");
    let error = instance.set_real(vr(&instance, "rover.mass"), 3.0).unwrap_err();
    assert!(error.to_string().contains("parameters are fixed after initialisation"), "{error}");
    assert_eq!(instance.get_real(vr(&instance, "rover.mass")).unwrap().to_bits(), 2.148f64.to_bits());
}

#[test]
fn an_invalid_parameter_is_refused_at_initialisation_with_the_scenario_files_message() {
    let scenario = builtin("straight-line").unwrap();
    let mut instance = Instance::new(&to_toml(&scenario).unwrap(), "straight-line", "slip").unwrap();
    instance.set_real(vr(&instance, "rover.wheels[*].tyre.c"), 2.5).unwrap();
    instance.enter_initialization().unwrap();
    let error = instance.exit_initialization().unwrap_err().to_string();
    // The same file with that value, as `rover run` reads it.
    let text = to_toml(&scenario).unwrap().replacen("c = 1.9", "c = 2.5", 4);
    let expected = match from_toml(&text, "straight-line") {
        Ok(edited) => prepare(&edited, FrictionKind::Slip).unwrap_err().to_string(),
        Err(e) => e.to_string(),
    };
    assert_eq!(error, expected);
    assert!(error.contains("rover.wheels[0].tyre.c"), "{error}");
    assert_eq!(instance.phase(), Phase::Initialization, "the importer may correct it");
}

#[test]
fn calls_out_of_order_are_refused() {
    let scenario = builtin("straight-line").unwrap();
    let mut instance = Instance::new(&to_toml(&scenario).unwrap(), "straight-line", "slip").unwrap();
    assert!(matches!(instance.do_step(0.0, 0.01), Err(FmuError::State { .. })));
    assert!(matches!(instance.exit_initialization(), Err(FmuError::State { .. })));
    instance.enter_initialization().unwrap();
    assert!(matches!(instance.setup_experiment(0.0), Err(FmuError::State { .. })));
}

#[test]
fn a_study_or_a_height_map_cannot_become_an_fmu() {
    for name in ["serpentine-mc", "slope-sweep"] {
        let scenario = builtin(name).unwrap();
        let error = Instance::new(&to_toml(&scenario).unwrap(), name, "slip").unwrap_err();
        assert!(error.to_string().contains("an FMU is one rover"), "{name}: {error}");
    }
}

#[test]
fn an_unknown_friction_model_is_refused() {
    let scenario = builtin("straight-line").unwrap();
    let mut instance = Instance::new(&to_toml(&scenario).unwrap(), "straight-line", "slip").unwrap();
    let error = instance.set_string(vr(&instance, "friction"), "ice").unwrap_err();
    assert!(error.to_string().contains("unknown friction model `ice`"), "{error}");
}
