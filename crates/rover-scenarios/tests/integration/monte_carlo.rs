//! Monte Carlo studies: sample values that depend only on the seed and the index, fields
//! kept inside their valid ranges, key paths, and what the aggregate says about physics.

use rover_scenarios::monte_carlo::aggregate::aggregate;
use rover_scenarios::monte_carlo::shard::Shard;
use rover_scenarios::monte_carlo::{MonteCarloConfig, Sampling, Study, VaryConfig};
use rover_scenarios::{FrictionKind, Scenario, ScenarioError, builtin};

/// The straight line, 6 s, with `vary`.
fn straight(samples: usize, sampling: Sampling, vary: Vec<VaryConfig>) -> Scenario {
    let mut scenario = builtin("straight-line").unwrap();
    scenario.duration = 6.0;
    scenario.monte_carlo = Some(MonteCarloConfig { samples, seed: 11, sampling, bootstrap: 200, vary });
    scenario
}

fn uniform(path: &str, low: f64, high: f64) -> VaryConfig {
    VaryConfig::Uniform { path: path.into(), low, high }
}

fn invalid_path(error: ScenarioError) -> String {
    match error {
        ScenarioError::Invalid { path, message } => format!("{path}: {message}"),
        other => panic!("not an Invalid error: {other}"),
    }
}

#[test]
fn sample_values_depend_only_on_the_seed_and_the_index() {
    for sampling in [Sampling::Random, Sampling::LatinHypercube, Sampling::Sobol] {
        let scenario =
            straight(16, sampling, vec![uniform("rover.mass", 1.5, 3.0), uniform("rover.cog_height", 0.05, 0.1)]);
        let study = Study::new(&scenario, FrictionKind::Slip).unwrap();
        let again = Study::new(&scenario, FrictionKind::Slip).unwrap();
        let forward: Vec<Vec<f64>> = (0..study.runs()).map(|i| study.values(i)).collect();
        let backward: Vec<Vec<f64>> = (0..study.runs()).rev().map(|i| again.values(i)).collect();
        assert_eq!(forward, backward.into_iter().rev().collect::<Vec<_>>(), "{sampling:?}");
        for v in &forward {
            assert!((1.5..=3.0).contains(&v[0]) && (0.05..=0.1).contains(&v[1]), "{v:?}");
        }
        // A different seed gives different values.
        let mut other = scenario.clone();
        other.monte_carlo.as_mut().unwrap().seed = 12;
        let other = Study::new(&other, FrictionKind::Slip).unwrap();
        assert_ne!(other.values(3), forward[3]);
        assert_ne!(other.hash(), study.hash());
    }
}

#[test]
fn a_wildcard_sets_every_wheel_and_the_scenario_is_the_sampled_one() {
    let scenario = straight(4, Sampling::Random, vec![uniform("rover.wheels[*].tyre.mu_max", 0.3, 0.9)]);
    let study = Study::new(&scenario, FrictionKind::Slip).unwrap();
    for sample in 0..4 {
        let value = study.values(sample)[0];
        let sampled = study.scenario(sample).unwrap();
        let toml = rover_scenarios::to_toml(&sampled).unwrap();
        assert_eq!(toml.matches(&format!("mu_max = {value}")).count(), 4, "{value}");
    }
}

#[test]
fn normal_and_lognormal_samples_stay_inside_the_fields_valid_range() {
    // mu_max >= 0 and cog_height > 0: a normal centred near the edge is truncated there (by
    // inverse-CDF sampling, so no sample is lost), never sampled outside it.
    let vary = vec![
        VaryConfig::Normal { path: "rover.wheels[*].tyre.mu_max".into(), mean: 0.05, sd: 0.5, low: None, high: None },
        VaryConfig::Lognormal {
            path: "rover.cog_height".into(),
            mu: 0.05_f64.ln(),
            sigma: 1.0,
            low: None,
            high: Some(0.2),
        },
        VaryConfig::Normal { path: "rover.wheels[*].tyre.c".into(), mean: 1.9, sd: 0.3, low: None, high: None },
    ];
    let scenario = straight(400, Sampling::LatinHypercube, vary);
    let study = Study::new(&scenario, FrictionKind::Slip).unwrap();
    for sample in 0..study.runs() {
        let v = study.values(sample);
        assert!(v[0] >= 0.0, "{v:?}");
        assert!(v[1] > 0.0 && v[1] <= 0.2, "{v:?}");
        // The shape factor is valid strictly between 1 and 2.
        assert!(v[2] > 1.0 && v[2] < 2.0, "{v:?}");
        study.scenario(sample).unwrap();
    }
}

#[test]
fn distributions_outside_a_fields_range_and_bad_tables_are_refused_by_entry() {
    let refused = |vary: Vec<VaryConfig>| {
        invalid_path(Study::new(&straight(4, Sampling::Random, vary), FrictionKind::Slip).unwrap_err())
    };
    let message = refused(vec![uniform("rover.mass", -1.0, 3.0)]);
    assert!(
        message.starts_with("monte_carlo.vary[0].low: -1 is outside the valid range of rover.mass: rover.mass:"),
        "{message}"
    );
    let message = refused(vec![uniform("rover.mass", 1.0, 3.0), uniform("rover.wheels[*].tyre.c", 1.5, 2.5)]);
    assert!(
        message.starts_with("monte_carlo.vary[1].high: 2.5 is outside the valid range of rover.wheels[*].tyre.c"),
        "{message}"
    );
    let message = refused(vec![uniform("rover.wheels[9].radius", 0.05, 0.07)]);
    assert!(message.contains("monte_carlo.vary[0].path") && message.contains("no such field"), "{message}");
    let message =
        refused(vec![VaryConfig::Choice { path: "rover.slip.max_load_iterations".into(), values: vec![10.0, 20.5] }]);
    assert!(message.contains("takes whole numbers"), "{message}");
    let message = refused(vec![uniform("rover.mass", 1.0, 3.0), uniform("rover.mass", 2.0, 3.0)]);
    assert!(message.contains("varied twice"), "{message}");
    let message =
        refused(vec![VaryConfig::Normal { path: "rover.mass".into(), mean: 2.0, sd: -1.0, low: None, high: None }]);
    assert!(message.starts_with("monte_carlo.vary[0].sd"), "{message}");
    let mut zero = straight(1, Sampling::Random, vec![uniform("rover.mass", 1.0, 3.0)]);
    zero.monte_carlo.as_mut().unwrap().samples = 0;
    assert!(invalid_path(Study::new(&zero, FrictionKind::Slip).unwrap_err()).starts_with("monte_carlo.samples"));
}

#[test]
fn integer_fields_take_choices_of_whole_numbers() {
    let vary =
        vec![VaryConfig::Choice { path: "rover.slip.max_load_iterations".into(), values: vec![10.0, 30.0, 50.0] }];
    let study = Study::new(&straight(30, Sampling::Random, vary), FrictionKind::Slip).unwrap();
    let mut seen = std::collections::BTreeSet::new();
    for sample in 0..30 {
        let v = study.values(sample)[0];
        seen.insert(v as i64);
        let toml = rover_scenarios::to_toml(&study.scenario(sample).unwrap()).unwrap();
        assert!(toml.contains(&format!("max_load_iterations = {}\n", v as i64)));
    }
    assert_eq!(seen.into_iter().collect::<Vec<_>>(), vec![10, 30, 50]);
}

#[test]
fn shards_partition_the_samples() {
    for count in 1..6 {
        let mut seen = vec![0; 23];
        for index in 1..=count {
            let shard = Shard::new(index, count, "--shard").unwrap();
            for sample in shard.samples(23) {
                assert!(shard.owns(sample));
                seen[sample] += 1;
            }
        }
        assert!(seen.iter().all(|&n| n == 1), "{count}: {seen:?}");
    }
    assert!(Shard::parse("5/4").is_err() && Shard::parse("0/4").is_err() && Shard::parse("x").is_err());
    let env = |pairs: &'static [(&'static str, &'static str)]| {
        move |name: &str| pairs.iter().find(|(k, _)| *k == name).map(|(_, v)| (*v).to_string())
    };
    let slurm = env(&[("SLURM_ARRAY_TASK_ID", "7"), ("SLURM_ARRAY_TASK_MIN", "5"), ("SLURM_ARRAY_TASK_COUNT", "4")]);
    assert_eq!(Shard::from_env(None, &slurm).unwrap(), Some(Shard { index: 3, count: 4 }));
    let k8s = env(&[("JOB_COMPLETION_INDEX", "0")]);
    assert_eq!(Shard::from_env(Some(2), &k8s).unwrap(), Some(Shard { index: 1, count: 2 }));
    assert!(Shard::from_env(Some(2), &env(&[])).is_err(), "--shards without an index");
    assert_eq!(Shard::from_env(None, &env(&[])).unwrap(), None);
}

#[test]
fn a_heavier_rover_draws_more_energy_and_the_aggregate_ranks_it_first() {
    // Open loop, same voltages: a heavier rover accelerates more slowly and its motors run
    // at a lower back-EMF for longer, drawing more energy over the same schedule. The supply
    // energy must rise with the mass (rho near 1) and hardly with an irrelevant field (the
    // air density on a rover at 0.5 m/s: drag ~1e-3 N).
    let vary = vec![uniform("rover.mass", 1.5, 3.5), uniform("environment.air_density", 1.0, 1.3)];
    let scenario = straight(24, Sampling::LatinHypercube, vary);
    let study = Study::new(&scenario, FrictionKind::Slip).unwrap();
    let rows: Vec<_> = (0..study.runs()).map(|i| study.run_quietly(i).unwrap()).collect();
    let a = aggregate(&study, &rows);
    let rho = |parameter: &str| {
        a.spearman
            .iter()
            .find(|c| c.parameter == parameter && c.metric == "supply_energy_j")
            .and_then(|c| c.rho)
            .unwrap()
    };
    assert!(rho("rover.mass") > 0.95, "{}", rho("rover.mass"));
    assert!(rho("environment.air_density").abs() < 0.5, "{}", rho("environment.air_density"));
    let top = a.most_influential.iter().find(|i| i.metric == "supply_energy_j").unwrap();
    assert_eq!(top.parameter, "rover.mass");
    assert_eq!(a.success.completed, 24);
    // Wilson's interval for n successes in n trials is [n / (n + z^2), 1].
    let z2 = 1.959_963_984_540_054_f64.powi(2);
    assert!((a.success.interval.unwrap()[0] - 24.0 / (24.0 + z2)).abs() < 1e-12, "{:?}", a.success.interval);
    assert!((a.success.interval.unwrap()[1] - 1.0).abs() < 1e-12, "{:?}", a.success.interval);
}

#[test]
fn sobol_indices_of_an_additive_response_match_the_variance_shares() {
    // Over a short straight run the supply energy is smooth in the mass and the supply
    // limit's voltage does not bind (10 V of 12): the mass carries the variance, the air
    // density nearly none, and first-order and total indices agree (no interaction).
    let vary = vec![uniform("rover.mass", 1.5, 3.5), uniform("environment.air_density", 1.0, 1.3)];
    let scenario = straight(64, Sampling::Sobol, vary);
    let study = Study::new(&scenario, FrictionKind::Slip).unwrap();
    assert_eq!(study.runs(), 64 * 4);
    let rows: Vec<_> = (0..study.runs()).map(|i| study.run_quietly(i).unwrap()).collect();
    let a = aggregate(&study, &rows);
    let sobol = a.sobol.as_ref().unwrap();
    let entry =
        |parameter: &str| sobol.iter().find(|e| e.parameter == parameter && e.metric == "supply_energy_j").unwrap();
    let mass = entry("rover.mass");
    assert!(mass.first > 0.9 && mass.total > 0.9 && mass.total < 1.1, "{mass:?}");
    assert!((mass.total - mass.first).abs() < 0.05, "{mass:?}");
    assert!(mass.total_interval[0] <= mass.total && mass.total <= mass.total_interval[1]);
    let air = entry("environment.air_density");
    assert!(air.total < 0.05, "{air:?}");
}

fn axis(path: &str, from: f64, to: f64, step: f64) -> rover_scenarios::SweepAxis {
    rover_scenarios::SweepAxis::range(path, from, to, step)
}

#[test]
fn the_slope_sweeps_points_are_the_runs_on_the_plane_at_each_slope_set_by_hand() {
    // The paper's slope sweeps are one grid axis on the inclined plane's slope. Each point
    // must be the very run the slope shorthand gave before the grid (the scenario on a plane
    // rising towards its `uphill_deg`: 90 for slope-sweep, 0 for soil-slope-sweep, at the
    // point's slope), every number of its summary bit for bit.
    use rover_scenarios::{Discard, SLOPE_PATH, TerrainConfig, run};
    let cases = [
        ("slope-sweep", FrictionKind::Slip, 90.0, [(0, 0.0), (12, 12.0), (30, 30.0)]),
        ("slope-sweep", FrictionKind::Torque, 90.0, [(0, 0.0), (10, 10.0), (35, 35.0)]),
        ("soil-slope-sweep", FrictionKind::Soil, 0.0, [(0, 0.0), (2, 10.0), (6, 30.0)]),
        ("soil-slope-sweep", FrictionKind::Slip, 0.0, [(1, 5.0), (3, 15.0), (6, 30.0)]),
    ];
    for (name, kind, uphill_deg, points) in cases {
        let scenario = builtin(name).unwrap();
        let study = Study::new(&scenario, kind).unwrap();
        assert_eq!(study.labels(), [SLOPE_PATH], "{name}");
        for (point, slope_deg) in points {
            let row = study.run_quietly(point).unwrap();
            assert_eq!(row.values, [slope_deg], "{name} point {point}");
            let mut by_hand = scenario.clone();
            by_hand.sweep = None;
            by_hand.environment.terrain = TerrainConfig::InclinedPlane { slope_deg, uphill_deg };
            let summary = run(&by_hand, kind, &mut Discard).unwrap();
            assert_eq!(row.summary, summary, "{name} / {kind} at {slope_deg} deg");
            // As written (-0 and 0 apart, NaN equal to itself): the same bits.
            let json = |s: &rover_scenarios::RunSummary| serde_json::to_string(s).unwrap();
            assert_eq!(json(&row.summary), json(&summary), "{name} / {kind} at {slope_deg} deg");
        }
    }
}

#[test]
fn grid_axes_combine_last_fastest_and_bad_axes_are_refused_by_entry() {
    use rover_scenarios::{SweepAxis, SweepConfig};
    let mut scenario = builtin("straight-line").unwrap();
    scenario.duration = 1.0;
    let listed =
        SweepAxis { path: "rover.mass".into(), values: Some(vec![2.0, 3.0]), from: None, to: None, step: None };
    scenario.sweep = Some(SweepConfig { axis: vec![listed.clone(), axis("rover.cog_height", 0.05, 0.15, 0.05)] });
    let study = Study::new(&scenario, FrictionKind::Torque).unwrap();
    let points: Vec<Vec<f64>> = (0..study.runs()).map(|i| study.values(i)).collect();
    let expected: Vec<Vec<f64>> = [2.0, 3.0].iter().flat_map(|&m| [0.05, 0.1, 0.15].map(|h| vec![m, h])).collect();
    assert_eq!(points.len(), 6);
    for (p, e) in points.iter().zip(&expected) {
        assert!((p[0] - e[0]).abs() < 1e-15 && (p[1] - e[1]).abs() < 1e-15, "{points:?}");
    }
    let refused = |axes: Vec<SweepAxis>| {
        let mut s = scenario.clone();
        s.sweep = Some(SweepConfig { axis: axes });
        invalid_path(Study::new(&s, FrictionKind::Torque).unwrap_err())
    };
    let message = refused(vec![axis("rover.mass", -1.0, 2.0, 1.0)]);
    assert!(message.starts_with("sweep.axis[0].from: -1 is outside the valid range of rover.mass"), "{message}");
    let message = refused(vec![listed.clone(), axis("rover.cog_height", 0.1, 0.05, 0.01)]);
    assert!(message.starts_with("sweep.axis[1].to: must be at least from"), "{message}");
    let mut both = listed.clone();
    both.from = Some(1.0);
    assert!(refused(vec![both]).starts_with("sweep.axis[0]: give either values"));
    let message = refused(vec![SweepAxis { path: "rover.nope".into(), ..listed }]);
    assert!(message.starts_with("sweep.axis[0].path: rover.nope: no such field"), "{message}");
}

#[test]
fn shards_started_at_once_in_one_folder_all_find_it_usable() {
    // A Slurm array starts its shards together in the study's folder, and each first checks
    // that the folder can hold results by writing and removing a probe: a probe shared by
    // name let one shard remove another's, which then failed with "cannot remove a file".
    let dir = std::env::temp_dir().join(format!("rover-probe-race-{}", std::process::id()));
    std::thread::scope(|scope| {
        let shards: Vec<_> = (0..8)
            .map(|_| scope.spawn(|| (0..200).map(|_| rover_scenarios::ensure_output_dir(&dir)).collect::<Vec<_>>()))
            .collect();
        for shard in shards {
            for result in shard.join().unwrap() {
                assert!(result.is_ok(), "{result:?}");
            }
        }
    });
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "no probe left behind");
    std::fs::remove_dir_all(&dir).unwrap();
}
