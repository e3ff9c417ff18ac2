//! The soil built-ins: `sand-trap` (a soft patch across a straight traverse) and
//! `soil-slope-sweep` (a short climb swept over slopes on a soil laid as ground) parse,
//! validate with every model and run as the physics says they should.

use rover_scenarios::monte_carlo::Study;
use rover_scenarios::monte_carlo::files::{SOIL_SUMMARY_COLUMNS, SUMMARY_COLUMNS, samples_csv};
use rover_scenarios::{
    Discard, FrictionKind, InputConfig, RunSummary, SLOPE_PATH, SweepAxis, SweepConfig, TerrainConfig, builtin,
    from_toml, run,
};

fn soil_run(name: &str, kind: FrictionKind) -> RunSummary {
    run(&builtin(name).unwrap(), kind, &mut Discard).unwrap_or_else(|e| panic!("{name} / {kind}: {e}"))
}

#[test]
fn both_read_back_from_their_files_and_validate_with_every_model() {
    for name in ["sand-trap", "soil-slope-sweep"] {
        let scenario = builtin(name).unwrap();
        let text = rover_scenarios::to_commented_toml(&scenario).unwrap();
        assert_eq!(from_toml(&text, name).unwrap(), scenario, "{name}");
        for kind in [FrictionKind::Slip, FrictionKind::Torque, FrictionKind::Soil] {
            rover_scenarios::validate(&scenario, kind).unwrap_or_else(|e| panic!("{name} / {kind}: {e}"));
        }
    }
}

#[test]
fn the_sand_trap_lays_a_soft_patch_across_a_straight_path_on_flat_rigid_ground() {
    let scenario = builtin("sand-trap").unwrap();
    assert_eq!(scenario.environment.terrain, TerrainConfig::Flat);
    let soil = &scenario.environment.soil;
    assert_eq!(soil.ground, None, "rigid ground beside the patch");
    let [patch] = soil.patches.as_slice() else { panic!("one patch: {:?}", soil.patches) };
    let rectangle = patch.rectangle.expect("a rectangle");
    let InputConfig::Autopilot { waypoints, .. } = &scenario.input else { panic!("closed loop") };
    // The path runs north along east = 0 from the start through the patch and beyond it.
    assert!(waypoints.iter().all(|w| w.y == 0.0));
    let last = waypoints.last().unwrap().x;
    assert!(rectangle.north[0] > 0.5 && rectangle.north[1] < last - 0.5, "{rectangle:?} inside the path to {last}");
    assert!(rectangle.north[1] - rectangle.north[0] >= 1.0, "a couple of metres long: {rectangle:?}");
    assert!(rectangle.east[0] < -0.3 && rectangle.east[1] > 0.3, "across the whole track: {rectangle:?}");
}

#[test]
fn the_rover_gets_through_the_sand_trap_and_pays_for_it() {
    let soil = soil_run("sand-trap", FrictionKind::Soil);
    let rigid = soil_run("sand-trap", FrictionKind::Slip);
    assert!(soil.completed, "{:?}", soil.failure);
    assert_eq!(soil.waypoints_reached, soil.waypoints_total);
    let sinkage = soil.soil.as_ref().expect("a soil run reports its soil");
    assert!(!sinkage.immobilised);
    assert!(sinkage.max_sinkage_m > 1e-3 && sinkage.max_sinkage_m < 0.0635, "{} m", sinkage.max_sinkage_m);
    // On rigid ground the same mission completes without sinking, with little slip and far
    // less energy: on the patch the wheels press the soil down (compaction resistance) and
    // must slip to shear it for the drawbar pull that overcomes it.
    assert!(rigid.completed, "{:?}", rigid.failure);
    assert!(rigid.soil.is_none());
    assert!(
        soil.supply_energy_j > 2.0 * rigid.supply_energy_j,
        "{} J, {} J",
        soil.supply_energy_j,
        rigid.supply_energy_j
    );
    assert!(soil.mean_slip_straight > 10.0 * rigid.mean_slip_straight.max(1e-3));
    assert!(soil.sim_time_s >= rigid.sim_time_s - 0.5, "{} s, {} s", soil.sim_time_s, rigid.sim_time_s);
}

#[test]
fn the_soil_slope_sweep_climbs_straight_up_a_soil_laid_as_ground() {
    let scenario = builtin("soil-slope-sweep").unwrap();
    let study = Study::new(&scenario, FrictionKind::Soil).unwrap();
    assert_eq!(study.labels(), [SLOPE_PATH]);
    let slopes: Vec<f64> = (0..study.runs()).map(|point| study.values(point)[0]).collect();
    assert_eq!((slopes[0], *slopes.last().unwrap()), (0.0, 30.0));
    assert!(slopes.len() <= 10, "a coarse sweep: {slopes:?}");
    assert!(scenario.environment.soil.ground.as_deref().is_some_and(|g| rover_terramechanics::named(g).is_ok()));
    let InputConfig::Autopilot { waypoints, .. } = &scenario.input else { panic!("closed loop") };
    // Straight up the slope: the waypoints lie along the plane's uphill direction.
    let TerrainConfig::InclinedPlane { uphill_deg, .. } = scenario.environment.terrain else { panic!("a plane") };
    let uphill = uphill_deg.to_radians();
    for w in waypoints {
        assert!((w.y * uphill.cos() - w.x * uphill.sin()).abs() < 1e-12, "{w:?} off the fall line");
    }
    assert!(scenario.duration <= 30.0, "short runs: {} s", scenario.duration);
}

#[test]
fn on_soil_a_steeper_climb_costs_more_and_the_steepest_fails() {
    // The sweep's points on toyoura-sand: the level and 10 degrees complete, the 10 degree
    // climb slips more and draws more energy; no soil of the catalogue carries the rover up
    // 30 degrees, which the slip model climbs on rigid ground.
    let scenario = builtin("soil-slope-sweep").unwrap();
    let at = |slope: f64, kind: FrictionKind| {
        let study = Study::new(&scenario, kind).unwrap();
        let point = (0..study.runs()).find(|&point| study.values(point) == [slope]).unwrap();
        study.run_quietly(point).unwrap().summary
    };
    let (level, ten, thirty) =
        (at(0.0, FrictionKind::Soil), at(10.0, FrictionKind::Soil), at(30.0, FrictionKind::Soil));
    assert!(level.completed && ten.completed, "{:?} {:?}", level.failure, ten.failure);
    assert!(ten.mean_slip_straight > level.mean_slip_straight && ten.supply_energy_j > level.supply_energy_j);
    assert!(!thirty.completed, "toyoura-sand carries the rover up 30 degrees");
    assert!(thirty.soil.as_ref().is_some_and(|s| s.immobilised) || thirty.failure.is_some());
    assert!(at(30.0, FrictionKind::Slip).completed, "the slip model climbs 30 degrees on rigid ground");
}

#[test]
fn a_soil_sweep_table_gives_each_slopes_largest_sinkage_and_whether_it_stuck() {
    // The rows of sweep.csv, by the rows' summaries: a soil sweep adds `max_sinkage_m` and
    // `immobilised` before `failure`; a rigid sweep has the summary columns alone.
    let mut scenario = builtin("soil-slope-sweep").unwrap();
    let slopes = SweepAxis { path: SLOPE_PATH.into(), values: Some(vec![0.0, 30.0]), from: None, to: None, step: None };
    scenario.sweep = Some(SweepConfig { axis: vec![slopes] });
    let table = |kind: FrictionKind| {
        let study = Study::new(&scenario, kind).unwrap();
        let rows: Vec<_> = (0..study.runs()).map(|point| study.run_quietly(point).unwrap()).collect();
        samples_csv(&study, &rows)
    };
    let soil = table(FrictionKind::Soil);
    let mut lines = soil.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let (summary, failure) = SUMMARY_COLUMNS.split_at(SUMMARY_COLUMNS.len() - 1);
    let expected: Vec<&str> =
        ["point", SLOPE_PATH].iter().chain(summary).chain(&SOIL_SUMMARY_COLUMNS).chain(failure).copied().collect();
    assert_eq!(header, expected);
    let column = |name: &str| header.iter().position(|&c| c == name).unwrap();
    let (sinkage, immobilised) = (column("max_sinkage_m"), column("immobilised"));
    let level: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert!(level[sinkage].parse::<f64>().unwrap() > 0.0 && level[immobilised] == "false", "{level:?}");
    let steep: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(steep[immobilised], "true", "{steep:?}");
    let rigid = table(FrictionKind::Slip);
    let rigid_header: Vec<&str> = ["point", SLOPE_PATH].iter().chain(&SUMMARY_COLUMNS).copied().collect();
    assert_eq!(rigid.lines().next().unwrap(), rigid_header.join(","));
}

#[test]
fn a_wheel_with_a_width_of_its_own_sinks_by_its_own_width() {
    // Toyoura sand everywhere; wheel 1 twice as wide as [rover.soil]'s 0.06 m. At rest each
    // wheel carries about a quarter of the weight, and the wider one sinks less.
    let mut scenario = builtin("straight-line").unwrap();
    scenario.environment.soil.ground = Some("toyoura-sand".into());
    scenario.rover.wheels[0].soil =
        Some(rover_scenarios::RoverSoilConfig { wheel_width: 0.12, grouser_height: 0.0, grouser_count: 0 });
    let mut prepared = rover_scenarios::prepare(&scenario, FrictionKind::Soil).unwrap();
    let snapshot = prepared.simulation.snapshot().unwrap();
    let sinkage: Vec<f64> = snapshot.wheels.iter().map(|w| w.contact.sinkage).collect();
    assert!(sinkage.iter().all(|&z| z > 0.0), "{sinkage:?}");
    assert!(sinkage[0] < 0.8 * sinkage[2], "the wide wheel sinks less: {sinkage:?}");
    // Its own grouser height is checked against its own key path.
    scenario.rover.wheels[0].soil =
        Some(rover_scenarios::RoverSoilConfig { wheel_width: 0.12, grouser_height: 0.1, grouser_count: 8 });
    let error = rover_scenarios::prepare(&scenario, FrictionKind::Soil).unwrap_err().to_string();
    assert!(error.starts_with("rover.wheels[0].soil.grouser_height: "), "{error}");
}
