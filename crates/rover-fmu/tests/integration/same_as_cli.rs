//! The FMU advances the same simulation as `rover run`: given what the CLI knows of its
//! inputs, it gives the CLI's rows bit for bit.

use rover_scenarios::{FrictionKind, builtin};

use crate::common::{cli_rows, output_names, replay, row_value, started};

fn voltages_of(rows: &[rover_sim::Snapshot]) -> Vec<Vec<f64>> {
    rows.iter().map(|r| r.wheels.iter().map(|w| w.voltage).collect()).collect()
}

fn assert_same(fmu: &[Vec<f64>], cli: &[&rover_sim::Snapshot], names: &[String]) {
    assert_eq!(fmu.len(), cli.len());
    for (n, (f, c)) in fmu.iter().zip(cli).enumerate() {
        for (value, name) in f.iter().zip(names) {
            let expected = row_value(c, name);
            assert!(value.to_bits() == expected.to_bits(), "{name} at row {n}: FMU {value}, CLI {expected}");
        }
    }
}

#[test]
fn the_table_one_run_in_steps_of_one_period_is_the_cli_run_without_lookahead() {
    // A master that sees its inputs one step at a time: the CLI told not to look ahead.
    let mut scenario = builtin("straight-line").unwrap();
    scenario.simulation.input_lookahead = false;
    let cli = cli_rows(&scenario, FrictionKind::Slip);
    let mut instance = started(&builtin("straight-line").unwrap(), "slip");
    let names = output_names(instance.variables());
    let fmu = replay(&mut instance, &voltages_of(&cli), 1, 0.01);
    assert_same(&fmu, &cli.iter().collect::<Vec<_>>(), &names);
}

#[test]
fn the_table_one_run_in_steps_of_five_seconds_is_the_cli_run_with_its_lookahead() {
    // Steps that end where the schedule changes: the FMU knows what the CLI knows.
    let scenario = builtin("straight-line").unwrap();
    let cli = cli_rows(&scenario, FrictionKind::Slip);
    let mut instance = started(&scenario, "slip");
    let names = output_names(instance.variables());
    let fmu = replay(&mut instance, &voltages_of(&cli), 500, 0.01);
    let at_changes: Vec<_> = cli.iter().step_by(500).collect();
    assert_same(&fmu, &at_changes, &names);
}

#[test]
fn the_serpentine_replayed_from_its_voltages_is_the_closed_loop_run() {
    let scenario = builtin("serpentine-2d").unwrap();
    let cli = cli_rows(&scenario, FrictionKind::Slip);
    let mut instance = started(&scenario, "slip");
    let names = output_names(instance.variables());
    let fmu = replay(&mut instance, &voltages_of(&cli), 1, scenario.simulation.control_period);
    assert_same(&fmu, &cli.iter().collect::<Vec<_>>(), &names);
}

#[test]
fn the_friction_parameter_runs_the_torque_model_as_the_cli_does() {
    let scenario = builtin("straight-line").unwrap();
    let cli = cli_rows(&scenario, FrictionKind::Torque);
    let mut instance = rover_fmu::Instance::new(&rover_scenarios::to_toml(&scenario).unwrap(), "sl", "slip").unwrap();
    let friction = crate::common::vr(&instance, "friction");
    instance.set_string(friction, "torque").unwrap();
    instance.enter_initialization().unwrap();
    instance.exit_initialization().unwrap();
    let names = output_names(instance.variables());
    let fmu = replay(&mut instance, &voltages_of(&cli), 1, 0.01);
    assert_same(&fmu, &cli.iter().collect::<Vec<_>>(), &names);
}

#[test]
fn two_instances_stepped_in_turn_give_the_same_results() {
    let scenario = builtin("straight-line").unwrap();
    let mut a = started(&scenario, "slip");
    let mut b = started(&scenario, "slip");
    let (va, vb) = (crate::common::vr(&a, "V_1"), crate::common::vr(&a, "u"));
    for k in 1..=4 {
        let r = crate::common::vr(&a, &format!("V_{k}"));
        a.set_real(r, 10.0).unwrap();
        b.set_real(r, 10.0).unwrap();
    }
    for n in 0..300 {
        let t = n as f64 * 0.01;
        a.do_step(t, 0.01).unwrap();
        b.do_step(t, 0.01).unwrap();
        assert_eq!(a.get_real(vb).unwrap().to_bits(), b.get_real(vb).unwrap().to_bits(), "u at step {n}");
    }
    assert!(a.get_real(vb).unwrap() > 1.0, "10 V drives the rover at over 1 m/s after 3 s");
    assert_eq!(a.get_real(va).unwrap().to_bits(), 10.0f64.to_bits());
}

#[test]
fn a_reset_instance_runs_again_from_the_start() {
    let scenario = builtin("straight-line").unwrap();
    let mut instance = started(&scenario, "slip");
    let u = crate::common::vr(&instance, "u");
    let first: Vec<f64> = (0..100)
        .map(|n| {
            instance.set_real(1, 6.0).unwrap();
            instance.do_step(n as f64 * 0.01, 0.01).unwrap();
            instance.get_real(u).unwrap()
        })
        .collect();
    instance.reset();
    assert_eq!(instance.get_real(1).unwrap().to_bits(), 0.0f64.to_bits(), "inputs back at their start values");
    instance.enter_initialization().unwrap();
    instance.exit_initialization().unwrap();
    let second: Vec<f64> = (0..100)
        .map(|n| {
            instance.set_real(1, 6.0).unwrap();
            instance.do_step(n as f64 * 0.01, 0.01).unwrap();
            instance.get_real(u).unwrap()
        })
        .collect();
    assert_eq!(first, second);
}

#[test]
fn a_heavier_rover_accelerates_more_slowly_to_the_same_speed() {
    // On flat ground the steady speed is the motors' (voltage against back-EMF and
    // friction); the mass sets only how fast it is reached. The four rotors, referred to the
    // body (4 Jm / r^2 = 5.0 kg), outweigh the 2.1 kg chassis, so twice the chassis mass
    // is 30 % more inertia in all, not 100 %.
    let scenario = builtin("straight-line").unwrap();
    let speeds = |mass: Option<f64>| {
        let mut instance =
            rover_fmu::Instance::new(&rover_scenarios::to_toml(&scenario).unwrap(), "sl", "slip").unwrap();
        if let Some(mass) = mass {
            let r = crate::common::vr(&instance, "rover.mass");
            instance.set_real(r, mass).unwrap();
        }
        instance.enter_initialization().unwrap();
        instance.exit_initialization().unwrap();
        for k in 1..=4 {
            instance.set_real(k, 10.0).unwrap();
        }
        let u = crate::common::vr(&instance, "u");
        instance.do_step(0.0, 0.2).unwrap();
        let early = instance.get_real(u).unwrap();
        instance.do_step(0.2, 4.8).unwrap();
        (early, instance.get_real(u).unwrap())
    };
    let ((nominal_early, nominal_late), (heavy_early, heavy_late)) = (speeds(None), speeds(Some(4.296)));
    assert!(
        heavy_early < 0.97 * nominal_early,
        "after 0.2 s: {heavy_early} m/s (twice the mass) against {nominal_early} m/s"
    );
    assert!((heavy_late / nominal_late - 1.0).abs() < 0.01, "after 5 s: {heavy_late} against {nominal_late} m/s");
}
