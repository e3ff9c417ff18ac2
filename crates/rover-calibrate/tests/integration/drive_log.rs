//! Scenario fields fitted to drive logs made by the simulator with known values.

use rover_calibrate::{DriveLog, FitOptions, fit_log};
use rover_scenarios::FrictionKind;
use rover_scenarios::monte_carlo::ScenarioFields;

use crate::common::{LOG_CHANNELS, LOG_FIELDS, synthetic_log};

fn fields(duration: f64) -> ScenarioFields {
    let mut base = rover_scenarios::builtin("straight-line").unwrap();
    base.duration = duration;
    let mut fields = ScenarioFields::new(&base, FrictionKind::Slip).unwrap();
    for (path, ..) in LOG_FIELDS {
        fields.add(path).unwrap();
    }
    fields
}

#[test]
fn a_synthetic_log_gives_back_its_parameters_within_their_intervals() {
    // The log is the straight-line run (Table I's voltage steps) of a rover with known
    // mass, tyre peak and motor friction, its speed, a wheel's speed and a current logged
    // every 0.05 s with Gaussian noise of known sd. Replaying its voltages must recover the
    // three values inside their 95 % intervals, and the sigmas estimated from the
    // residuals must be near the noise's.
    let text = synthetic_log("straight-line", 40.0, 5, 3);
    let mut log = DriveLog::parse(&text, "log.csv", 4, false).unwrap();
    assert_eq!(log.times.len(), 801);
    for c in &mut log.channels {
        c.sigma_given = false;
    }
    let bounds: Vec<(f64, f64)> = LOG_FIELDS.iter().map(|f| (f.2, f.3)).collect();
    let started = std::time::Instant::now();
    let fitted =
        fit_log(&fields(40.0), &log, FrictionKind::Slip, &bounds, &FitOptions { starts: 2, ..FitOptions::default() })
            .unwrap();
    println!(
        "40 s log, 3 free parameters: {:.2} s, {} evaluations",
        started.elapsed().as_secs_f64(),
        fitted.fit.evaluations
    );
    assert!(fitted.fit.converged, "{}", fitted.fit.termination);
    for (e, (path, truth, ..)) in fitted.fit.parameters.iter().zip(LOG_FIELDS) {
        let (low, high) = (e.low95.unwrap(), e.high95.unwrap());
        println!("{path}: {} +- {} (truth {truth})", e.estimate, e.std_error.unwrap());
        assert!(low <= truth && truth <= high, "{path}: {truth} not in [{low}, {high}]");
    }
    for (c, (name, sd)) in fitted.channels.iter().zip(LOG_CHANNELS) {
        assert_eq!(c.name, name);
        assert!((c.sigma / sd - 1.0).abs() < 0.15, "{name}: sigma {} for noise {sd}", c.sigma);
    }
}

#[test]
#[ignore = "50 drive-log fits, about 80 s on two cores: run with --ignored (docs/calibration.md, coverage)"]
fn drive_log_intervals_cover_the_truth_over_50_seeds() {
    // As for the wheel tables: each parameter's 95 % interval should hold its truth in
    // 88 % to 100 % of 50 noise seeds. Also prints, per seed, RSS(truth) - RSS(estimate)
    // in units of s^2, which for a correct model is about chi-square with 3 degrees of
    // freedom (95 % below 7.8).
    use rover_calibrate::{LogProblem, Residuals};
    let bounds: Vec<(f64, f64)> = LOG_FIELDS.iter().map(|f| (f.2, f.3)).collect();
    let truth: Vec<f64> = LOG_FIELDS.iter().map(|f| f.1).collect();
    let fields = fields(40.0);
    let mut covered = [0usize; 3];
    let seeds = 50;
    for seed in 0..seeds {
        let text = synthetic_log("straight-line", 40.0, 5, 100 + seed);
        let log = DriveLog::parse(&text, "log.csv", 4, false).unwrap();
        let fitted = fit_log(
            &fields,
            &log,
            FrictionKind::Slip,
            &bounds,
            &FitOptions { starts: 2, seed, ..FitOptions::default() },
        )
        .unwrap();
        let problem = LogProblem { fields: &fields, log: &fitted.log, kind: FrictionKind::Slip };
        let mut r = vec![0.0; problem.len()];
        problem.evaluate(&truth, &mut r).unwrap();
        let rss_truth: f64 = r.iter().map(|x| x * x).sum();
        let s2 = fitted.fit.residual_sd.unwrap().powi(2);
        let mut line = format!("seed {seed}: delta RSS {:.2}", (rss_truth - fitted.fit.rss) / s2);
        for (k, e) in fitted.fit.parameters.iter().enumerate() {
            let inside = e.low95.unwrap() <= truth[k] && truth[k] <= e.high95.unwrap();
            covered[k] += usize::from(inside);
            line += &format!(", {} {:.3}σ", e.name, (e.estimate - truth[k]) / e.std_error.unwrap());
        }
        println!("{line}");
    }
    println!("drive-log coverage over {seeds} seeds: {covered:?}");
    for (k, &c) in covered.iter().enumerate() {
        let share = c as f64 / seeds as f64;
        assert!((0.88..=1.0).contains(&share), "{}: {share}", LOG_FIELDS[k].0);
    }
}

#[test]
fn compare_setups_put_each_model_on_every_wheel_with_its_default_bounds() {
    // What `--compare` fits on a log, without fitting: the user's non-tyre field first, then
    // the model's curve parameters with the wheel-table bounds; a user tyre path re-bounds
    // the models that have it and is skipped for the others.
    use rover_calibrate::log_compare::{compare_models, log_models};
    use rover_calibrate::tyre_fit::default_bounds;
    let base = rover_scenarios::builtin("straight-line").unwrap();
    let models = compare_models("linear, burckhardt").unwrap();
    let free = vec![("rover.mass".to_string(), 1.5, 4.0), ("rover.wheels[*].tyre.slope".to_string(), 1.0, 100.0)];
    let setups = log_models(&base, FrictionKind::Slip, &models, &free).unwrap();
    let linear = &setups[0];
    assert_eq!(linear.fields.labels(), ["rover.mass", "rover.wheels[*].tyre.slope", "rover.wheels[*].tyre.mu_max"]);
    assert_eq!(linear.bounds, [(1.5, 4.0), (1.0, 100.0), (0.01, 3.0)]);
    assert!(linear.skipped.is_empty());
    assert!(linear.scenario.rover.wheels.iter().all(|w| w.tyre.model_name() == "linear"));
    let burckhardt = &setups[1];
    let expected: Vec<(f64, f64)> =
        [(1.5, 4.0)].into_iter().chain(default_bounds("burckhardt").iter().map(|&(_, l, h)| (l, h))).collect();
    assert_eq!(burckhardt.bounds, expected);
    assert_eq!(burckhardt.skipped, ["rover.wheels[*].tyre.slope"]);
    // Each setup builds at its defaults, a burckhardt rover on every wheel.
    let values: Vec<f64> = (0..burckhardt.bounds.len()).map(|k| burckhardt.fields.value(k).unwrap()).collect();
    assert!(burckhardt.fields.build(&values).is_ok());
    assert!(compare_models("linear,nope").unwrap_err().to_string().contains("unknown tyre model `nope`"));
    assert!(compare_models("linear,linear").unwrap_err().to_string().contains("named twice"));
}

#[test]
fn a_held_out_fraction_is_the_logs_contiguous_tail() {
    let text = synthetic_log("straight-line", 10.0, 5, 3);
    let log = DriveLog::parse(&text, "log.csv", 4, false).unwrap();
    let (head, cut) = log.split_tail(0.25).unwrap();
    let end = *log.times.last().unwrap();
    assert_eq!(head.times.len(), cut);
    assert!(head.times.iter().all(|&t| t < 0.75 * end));
    assert!(log.times[cut] >= 0.75 * end);
    assert!(head.channels.iter().all(|c| c.values.iter().all(|&(row, _)| row < cut)));
    assert_eq!(log.split_tail(0.0).unwrap().1, log.times.len());
    for bad in [-0.1, 0.95, f64::NAN] {
        assert!(log.split_tail(bad).unwrap_err().to_string().starts_with("--holdout-fraction: must lie in [0, 0.9]"));
    }
}
