//! Models that scenario files name through the registry (issue 13, part 2). A process of
//! its own: the registry is process-wide, and the other tests expect the built-ins alone.

use rover_actuator::{DcMotor, DcMotorParams};
use rover_dynamics::InclinedPlane;
use rover_friction::{SlipFriction, SlipModelParams, TyreConditions, TyreModel};
use rover_scenarios::monte_carlo::Study;
use rover_scenarios::registry::{ParamError, Registry};
use rover_scenarios::{
    ControlStatus, Controller, Discard, FrictionKind, InputConfig, MotorConfig, SLOPE_PATH, ScenarioError, SweepAxis,
    TerrainConfig, TyreConfig, builtin, from_toml, run, to_toml, tyre_config_from_label,
};
use rover_sim::Simulation;

/// `mu = mu_max (1 - exp(-|S| / s0)) sign(S)`: Janosi-Hanamoto's shear curve.
#[derive(Debug)]
struct Shear {
    mu_max: f64,
    s0: f64,
}

impl TyreModel for Shear {
    fn name(&self) -> &'static str {
        "shear-curve"
    }

    fn mu(&self, slip: f64, _: &TyreConditions) -> f64 {
        self.mu_max * (1.0 - (-slip.abs() / self.s0).exp()) * slip.signum()
    }

    fn peak(&self, _: &TyreConditions) -> f64 {
        self.mu_max
    }

    fn parameters(&self) -> Vec<(&'static str, f64)> {
        vec![("mu_max", self.mu_max), ("s0", self.s0)]
    }
}

/// Every motor at one voltage: the simplest controller a file can name.
#[derive(Debug)]
struct Hold {
    voltage: f64,
}

impl Controller for Hold {
    fn update(&mut self, _: &Simulation, voltages: &mut [f64]) -> ControlStatus {
        voltages.fill(self.voltage);
        ControlStatus::default()
    }

    fn reset(&mut self) {}
}

fn install() {
    Registry::new()
        .tyre("shear-curve", "Janosi-Hanamoto shear", |p| {
            let mu_max = p.number_in("mu_max", 0.6, "in (0, 2]", |v| v > 0.0 && v <= 2.0)?;
            let s0 = p.number_in("s0", 0.08, "greater than 0", |v| v > 0.0)?;
            Ok(Box::new(Shear { mu_max, s0 }))
        })
        // The built-in plane under another name: a registered terrain must run exactly as
        // the built-in one with the same parameters.
        .terrain("tilted", |p| {
            let slope = p.number_in("slope_deg", 0.0, "in (-90, 90)", |v| v.abs() < 90.0)?;
            let uphill = p.number("uphill_deg", 0.0)?;
            InclinedPlane::new(slope.to_radians(), uphill.to_radians())
                .map(|plane| Box::new(plane) as Box<dyn rover_dynamics::Terrain>)
                .map_err(|e| ParamError::new("slope_deg", e.to_string()))
        })
        // The built-in motor under another name, with one parameter of its own.
        .actuator("lynxmotion", |p| {
            let supply_limit = p.number_in("supply_limit", 12.0, "greater than 0", |v| v > 0.0)?;
            let motor = DcMotor::new(DcMotorParams { supply_limit, ..DcMotorParams::LYNXMOTION })
                .map_err(|e| ParamError::new("supply_limit", e.to_string()))?;
            Ok(Box::new(motor) as Box<dyn rover_actuator::Actuator>)
        })
        // The paper's slip model under another name, with k_y its one key.
        .friction("slip-again", |p, context| {
            let k_y = p.number_in("k_y", 0.9, "in (0, 1]", |v| v > 0.0 && v <= 1.0)?;
            let params = SlipModelParams { k_y, cog_height: context.cog_height, ..SlipModelParams::default() };
            let model =
                SlipFriction::new(context.slip_wheels(), params).map_err(|e| ParamError::new("k_y", e.to_string()))?;
            Ok(Box::new(model) as Box<dyn rover_friction::Friction>)
        })
        .controller("hold-voltage", |p, context| {
            let limit = 12.0;
            let voltage = p.number_in("voltage", 0.0, "in [-12, 12]", |v| v.abs() <= limit)?;
            if context.rover.wheel_count() == 0 {
                return Err(ParamError::new("voltage", "no wheels to drive"));
            }
            Ok(Box::new(Hold { voltage }))
        })
        .install();
}

/// The straight line with `tyre` on every wheel, as a file would say it.
fn with_tyre_table(tyre: &str) -> Result<rover_scenarios::Scenario, ScenarioError> {
    on_every_wheel("tyre", tyre)
}

/// The straight line as a file, changed by `edit`, read back.
fn straight_line_edited(edit: impl FnOnce(&mut toml::Table)) -> Result<rover_scenarios::Scenario, ScenarioError> {
    let text = to_toml(&builtin("straight-line").unwrap()).unwrap();
    let mut doc: toml::Table = text.parse().unwrap();
    edit(&mut doc);
    from_toml(&toml::to_string(&doc).unwrap(), "edited.toml")
}

/// The straight line with the table `table` as every wheel's `key`.
fn on_every_wheel(key: &str, table: &str) -> Result<rover_scenarios::Scenario, ScenarioError> {
    let table: toml::Table = table.parse().unwrap();
    straight_line_edited(|doc| {
        for wheel in doc["rover"]["wheels"].as_array_mut().unwrap() {
            wheel.as_table_mut().unwrap().insert(key.into(), toml::Value::Table(table.clone()));
        }
    })
}

#[test]
fn a_registered_tyre_is_named_in_a_file_and_runs_like_a_builtin() {
    install();
    let scenario = with_tyre_table("model = \"shear-curve\"\nmu_max = 0.5\ns0 = 0.1").unwrap();
    let TyreConfig::Registered { model, params } = &scenario.rover.wheels[0].tyre else { panic!("registered") };
    assert_eq!(model, "shear-curve");
    assert_eq!(params.get("mu_max").and_then(toml::Value::as_float), Some(0.5));
    // The file round-trips, model first.
    let again = from_toml(&to_toml(&scenario).unwrap(), "again").unwrap();
    assert_eq!(again, scenario);
    let summary = run(&scenario, FrictionKind::Slip, &mut Discard).unwrap();
    assert!(summary.completed && summary.tyre == "shear-curve", "{summary:?}");
    // Lower grip than the paper's tyre: the slope sweep's work rises on it as on any model.
    let mut sweep_scenario = scenario.clone();
    sweep_scenario.duration = 5.0;
    sweep_scenario.input =
        InputConfig::VoltageSchedule { segments: vec![rover_scenarios::VoltageSegment { until: 5.0, voltage: 6.0 }] };
    sweep_scenario.environment.terrain = TerrainConfig::InclinedPlane { slope_deg: 0.0, uphill_deg: 0.0 };
    let slopes = SweepAxis::range(SLOPE_PATH, 0.0, 10.0, 10.0);
    sweep_scenario.sweep = Some(rover_scenarios::SweepConfig { axis: vec![slopes] });
    let study = Study::new(&sweep_scenario, FrictionKind::Slip).unwrap();
    let rows: Vec<_> = (0..study.runs()).map(|point| study.run_quietly(point).unwrap()).collect();
    assert_eq!(rows.len(), 2);
    assert!(rows[1].summary.final_state.x < rows[0].summary.final_state.x, "uphill is slower: {rows:?}");
    // And by label, as `rover compare --tyre shear-curve` takes it.
    assert!(matches!(tyre_config_from_label("shear-curve"), Ok(TyreConfig::Registered { .. })));
}

#[test]
fn a_registered_models_bad_parameters_are_named_with_their_full_path() {
    install();
    let error = |tyre: &str| match with_tyre_table(tyre) {
        Ok(scenario) => rover_scenarios::prepare(&scenario, FrictionKind::Slip).err().unwrap().to_string(),
        Err(error) => error.to_string(),
    };
    let range = error("model = \"shear-curve\"\nmu_max = 5.0");
    assert!(range.contains("rover.wheels[0].tyre.mu_max") && range.contains("in (0, 2], got 5"), "{range}");
    let unknown = error("model = \"shear-curve\"\nmu = 0.5");
    assert!(unknown.contains("rover.wheels[0].tyre.mu") && unknown.contains("reads mu_max, s0"), "{unknown}");
    let kind = error("model = \"shear-curve\"\ns0 = \"soft\"");
    assert!(kind.contains("rover.wheels[0].tyre.s0") && kind.contains("expected a number, got string"), "{kind}");
    let model = error("model = \"shear-curvy\"");
    assert!(model.contains("shear-curvy") && model.contains("a registered model: `shear-curve`"), "{model}");
}

#[test]
fn a_registered_controller_drives_a_file_scenario() {
    install();
    let mut text = to_toml(&builtin("straight-line").unwrap()).unwrap();
    let input = text.find("[input]").unwrap();
    text.truncate(input);
    text.push_str("[input]\nkind = \"hold-voltage\"\nvoltage = 6.0\n");
    let scenario = from_toml(&text, "held.toml").unwrap();
    assert!(matches!(&scenario.input, InputConfig::Registered { kind, .. } if kind == "hold-voltage"));
    assert_eq!(from_toml(&to_toml(&scenario).unwrap(), "again").unwrap(), scenario);
    let summary = run(&scenario, FrictionKind::Slip, &mut Discard).unwrap();
    // 6 V on every motor for 40 s: the Table I cruise at 6 V, 0.820 m/s (docs/validation.md).
    assert!((summary.final_state.u - 0.820).abs() < 0.01, "{}", summary.final_state.u);
    let bad = from_toml(&text.replace("voltage = 6.0", "voltage = 60.0"), "held.toml").unwrap();
    let message = rover_scenarios::prepare(&bad, FrictionKind::Slip).err().unwrap().to_string();
    assert!(message.contains("input.voltage") && message.contains("in [-12, 12], got 60"), "{message}");
}

/// The straight line on the terrain table `terrain`, as a file would say it.
fn on_terrain(terrain: &str) -> Result<rover_scenarios::Scenario, ScenarioError> {
    let terrain: toml::Table = terrain.parse().unwrap();
    straight_line_edited(|doc| {
        doc["environment"].as_table_mut().unwrap().insert("terrain".into(), toml::Value::Table(terrain));
    })
}

#[test]
fn a_registered_terrain_runs_exactly_as_the_builtin_it_reimplements() {
    install();
    let registered = on_terrain("kind = \"tilted\"\nslope_deg = 8.0\nuphill_deg = 30.0").unwrap();
    assert!(
        matches!(&registered.environment.terrain, TerrainConfig::Registered { kind, .. } if kind == "tilted"),
        "{:?}",
        registered.environment.terrain
    );
    assert_eq!(from_toml(&to_toml(&registered).unwrap(), "again").unwrap(), registered);
    let builtin_plane = on_terrain("kind = \"inclined-plane\"\nslope_deg = 8.0\nuphill_deg = 30.0").unwrap();
    for kind in [FrictionKind::Slip, FrictionKind::Torque] {
        let a = run(&registered, kind, &mut Discard).unwrap();
        let b = run(&builtin_plane, kind, &mut Discard).unwrap();
        assert_eq!(a.final_state, b.final_state, "{kind:?}");
        assert_eq!(a.supply_energy_j.to_bits(), b.supply_energy_j.to_bits(), "{kind:?}");
    }
}

#[test]
fn a_registered_terrains_bad_parameters_are_named_with_their_full_path() {
    install();
    let error = |terrain: &str| match on_terrain(terrain) {
        Ok(scenario) => rover_scenarios::prepare(&scenario, FrictionKind::Slip).err().unwrap().to_string(),
        Err(error) => error.to_string(),
    };
    let range = error("kind = \"tilted\"\nslope_deg = 95.0");
    assert!(range.contains("environment.terrain.slope_deg") && range.contains("in (-90, 90), got 95"), "{range}");
    let unknown = error("kind = \"tilted\"\nslope = 5.0");
    assert!(
        unknown.contains("environment.terrain.slope") && unknown.contains("reads slope_deg, uphill_deg"),
        "{unknown}"
    );
    let kind = error("kind = \"tilded\"");
    assert!(kind.contains("`tilded`") && kind.contains("a registered terrain: `tilted`"), "{kind}");
    // The built-ins keep their own checks.
    let builtin_range = error("kind = \"inclined-plane\"\nslope_deg = 95.0\nuphill_deg = 0.0");
    assert!(builtin_range.contains("environment.terrain.slope_deg"), "{builtin_range}");
}

/// The straight line with the motor table `motor` on every wheel.
fn with_motor_table(motor: &str) -> Result<rover_scenarios::Scenario, ScenarioError> {
    on_every_wheel("motor", motor)
}

#[test]
fn a_registered_actuator_runs_exactly_as_the_builtin_motor_it_reimplements() {
    install();
    let registered = with_motor_table("model = \"lynxmotion\"\nsupply_limit = 12.0").unwrap();
    assert!(
        matches!(&registered.rover.wheels[3].motor, MotorConfig::Registered { model, .. } if model == "lynxmotion")
    );
    assert_eq!(from_toml(&to_toml(&registered).unwrap(), "again").unwrap(), registered);
    let paper = builtin("straight-line").unwrap();
    let a = run(&registered, FrictionKind::Slip, &mut Discard).unwrap();
    let b = run(&paper, FrictionKind::Slip, &mut Discard).unwrap();
    assert_eq!(a.final_state, b.final_state);
    assert_eq!(a.supply_energy_j.to_bits(), b.supply_energy_j.to_bits());
    // The torque model needs the DC motor's torque constant, and says so.
    let torque = rover_scenarios::prepare(&registered, FrictionKind::Torque).err().unwrap().to_string();
    assert!(torque.contains("rover.wheels[0].motor") && torque.contains("torque_constant"), "{torque}");
}

#[test]
fn a_registered_actuators_bad_parameters_are_named_with_their_full_path() {
    install();
    let error = |motor: &str| match with_motor_table(motor) {
        Ok(scenario) => rover_scenarios::prepare(&scenario, FrictionKind::Slip).err().unwrap().to_string(),
        Err(error) => error.to_string(),
    };
    let range = error("model = \"lynxmotion\"\nsupply_limit = -1.0");
    assert!(
        range.contains("rover.wheels[0].motor.supply_limit") && range.contains("greater than 0, got -1"),
        "{range}"
    );
    let unknown = error("model = \"lynxmotion\"\nresistance = 1.0");
    assert!(
        unknown.contains("rover.wheels[0].motor.resistance") && unknown.contains("reads supply_limit"),
        "{unknown}"
    );
    let model = error("model = \"lynxmation\"");
    assert!(model.contains("`lynxmation`") && model.contains("registered models are `lynxmotion`"), "{model}");
    // The built-in motor's keys keep their full paths.
    let builtin_key = error(
        "resistance = \"x\"\ninductance = 0.0\ntorque_constant = 0.1\nback_emf_constant = 0.1\ninertia = 1e-4\nviscous_friction = 0.0\nwheel_friction = 0.0\nsupply_limit = 12.0",
    );
    assert!(builtin_key.contains("rover.wheels[0].motor.resistance: invalid type"), "{builtin_key}");
}

#[test]
fn a_registered_friction_model_runs_exactly_as_the_builtin_it_reimplements() {
    install();
    let kind = FrictionKind::from_name("slip-again").unwrap();
    assert_eq!(kind.name(), "slip-again");
    assert!(FrictionKind::names().contains(&"slip-again".to_string()));
    for name in ["serpentine-2d", "straight-line"] {
        let scenario = builtin(name).unwrap();
        let a = run(&scenario, kind, &mut Discard).unwrap();
        let b = run(&scenario, FrictionKind::Slip, &mut Discard).unwrap();
        assert_eq!(a.final_state, b.final_state, "{name}");
        assert_eq!(a.supply_energy_j.to_bits(), b.supply_energy_j.to_bits(), "{name}");
        assert_eq!(a.friction, "slip-again");
    }
    // Its keys come from `[rover.friction.NAME]`, written back only when given.
    let mut text = to_toml(&builtin("straight-line").unwrap()).unwrap();
    assert!(!text.contains("[rover.friction"));
    text.push_str("\n[rover.friction.slip-again]\nk_y = 1.0\n");
    let scenario = from_toml(&text, "isotropic.toml").unwrap();
    assert_eq!(from_toml(&to_toml(&scenario).unwrap(), "again").unwrap(), scenario);
    let isotropic = run(&scenario, kind, &mut Discard).unwrap();
    assert!(isotropic.completed);
}

#[test]
fn a_registered_friction_models_bad_parameters_are_named_with_their_full_path() {
    install();
    let kind = FrictionKind::from_name("slip-again").unwrap();
    let base = to_toml(&builtin("straight-line").unwrap()).unwrap();
    let error = |table: &str, kind: FrictionKind| {
        let scenario = from_toml(&format!("{base}\n{table}"), "bad.toml").unwrap();
        rover_scenarios::prepare(&scenario, kind).err().unwrap().to_string()
    };
    let range = error("[rover.friction.slip-again]\nk_y = 2.0", kind);
    assert!(range.contains("rover.friction.slip-again.k_y") && range.contains("in (0, 1], got 2"), "{range}");
    // Checked whichever model runs: a file is valid or not as a whole.
    let other = error("[rover.friction.slip-again]\nky = 0.5", FrictionKind::Torque);
    assert!(other.contains("rover.friction.slip-again.ky") && other.contains("reads k_y"), "{other}");
    let unknown = error("[rover.friction.slip-agian]\nk_y = 0.5", FrictionKind::Slip);
    assert!(unknown.contains("rover.friction.slip-agian") && unknown.contains("registered: slip-again"), "{unknown}");
    assert_eq!(FrictionKind::from_name("slip-agian"), None);
}

#[test]
#[should_panic(expected = "built in")]
fn a_builtin_friction_name_cannot_be_registered() {
    Registry::new().friction("all", |_, _| Err(ParamError::new("x", "never built"))).install();
}

#[test]
#[should_panic(expected = "built in")]
fn a_builtin_terrain_name_cannot_be_registered() {
    Registry::new().terrain("flat", |_| Err(ParamError::new("x", "never built"))).install();
}

#[test]
#[should_panic(expected = "built in")]
fn a_builtin_name_cannot_be_registered() {
    Registry::new().tyre("brush", "a second brush", |_| Err(ParamError::new("x", "never built"))).install();
}
