//! Tyre models fitted to single-wheel tables made by known models.

use rover_calibrate::{FitOptions, TyreFitSpec, fit_tyre, rank};

use crate::common::synthetic_table;

/// Burckhardt's dry asphalt (Kiencke and Nielsen): c1, c2, c3.
const BURCKHARDT: [f64; 3] = [1.2801, 23.99, 0.52];

#[test]
fn burckhardt_data_give_back_burckhardt_within_the_intervals() {
    // Noise of 0.02 in mu on 80 tests: the estimates must be near the truth, and the truth
    // inside each 95 % interval (a single seed; the coverage test below counts many).
    let table = synthetic_table("burckhardt", &BURCKHARDT, 80, 0.02, 11);
    let spec = TyreFitSpec::new("burckhardt", &[], &[], false).unwrap();
    let fitted = fit_tyre(&spec, &table, None, &FitOptions::default()).unwrap();
    assert!(fitted.fit.converged, "{}", fitted.fit.termination);
    for (estimate, truth) in fitted.fit.parameters.iter().zip(BURCKHARDT) {
        let (low, high) = (estimate.low95.unwrap(), estimate.high95.unwrap());
        assert!(low <= truth && truth <= high, "{}: {truth} not in [{low}, {high}]", estimate.name);
        assert!((estimate.estimate - truth).abs() < 0.25 * truth, "{}: {}", estimate.name, estimate.estimate);
    }
    // The residual sd estimates the noise's (0.02) to within its sampling error.
    let sd = fitted.fit.residual_sd.unwrap();
    assert!((0.016..0.024).contains(&sd), "{sd}");
}

#[test]
fn the_95_percent_intervals_cover_the_truth_88_to_100_percent_of_50_seeds() {
    // The Gauss-Newton intervals are exact for a linear model and asymptotically right for
    // a nonlinear one; with 60 tests and a 2 % noise the burckhardt curve is close enough
    // to linear that each parameter's interval must cover its truth in 88 % to 100 % of
    // 50 seeds (the binomial 95 % range around 0.95 for 50 draws is about 0.88 to 1).
    let spec = TyreFitSpec::new("burckhardt", &[], &[], false).unwrap();
    let mut covered = [0usize; 3];
    let seeds = 50;
    for seed in 0..seeds {
        let table = synthetic_table("burckhardt", &BURCKHARDT, 60, 0.02, 1000 + seed);
        let fitted = fit_tyre(&spec, &table, None, &FitOptions { seed, ..FitOptions::default() }).unwrap();
        for (k, e) in fitted.fit.parameters.iter().enumerate() {
            if e.low95.unwrap() <= BURCKHARDT[k] && BURCKHARDT[k] <= e.high95.unwrap() {
                covered[k] += 1;
            }
        }
    }
    for (k, &c) in covered.iter().enumerate() {
        let share = c as f64 / seeds as f64;
        assert!((0.88..=1.0).contains(&share), "parameter {k}: {share}");
    }
    println!("coverage of the 95 % intervals over {seeds} seeds (c1, c2, c3): {covered:?}");
}

#[test]
fn a_model_fitted_to_another_models_data_is_ranked_below_the_true_one() {
    // Data from the paper's Pacejka curve: Pacejka fits to the noise level; a linear
    // saturated curve cannot bend like it, so its RSS and AIC are worse, and the ranking
    // says so rather than hiding it.
    let truth = [0.8, 12.0, 1.6, 0.15];
    let table = synthetic_table("pacejka-paper", &truth, 120, 0.01, 5);
    let (fit_part, holdout) = table.split(0.2, 3);
    let options = FitOptions::default();
    let fits: Vec<_> = ["linear", "pacejka-paper", "coulomb"]
        .iter()
        .map(|m| fit_tyre(&TyreFitSpec::new(m, &[], &[], false).unwrap(), &fit_part, Some(&holdout), &options).unwrap())
        .collect();
    let ranking = rank(&fits);
    assert_eq!(ranking[0].model, "pacejka-paper", "{ranking:?}");
    assert_eq!(ranking[0].rank_bic, 1);
    assert_eq!(ranking[0].rank_holdout, Some(1));
    assert!(ranking[1].delta_aic > 10.0, "{ranking:?}");
    let pacejka = &fits[1];
    assert!((pacejka.fit.residual_sd.unwrap() - 0.01).abs() < 0.003);
    let linear = &fits[0];
    assert!(linear.fit.residual_sd.unwrap() > 2.0 * pacejka.fit.residual_sd.unwrap());
    // The held-out split: 24 of 120 rows, the rest fitted.
    assert_eq!((fit_part.tests.len(), holdout.tests.len()), (96, 24));
}

#[test]
fn lateral_forces_identify_the_lateral_attenuation() {
    // With skid angles and lateral forces, k_y of equation (14) is fitted beside the curve.
    let spec = TyreFitSpec::new("linear", &[], &[], true).unwrap();
    let truth = [15.0, 0.7, 0.8];
    let (_, tyre, _) = spec.build(&truth).unwrap();
    let mut text = String::from("slip,skid_angle_deg,load_n,drawbar_pull_n,lateral_force_n\n");
    for (k, beta) in [0.0, 3.0, 8.0].iter().enumerate() {
        for j in 0..15 {
            let slip = -0.3 + 0.04 * f64::from(j) + 0.001 * k as f64;
            let [mu_x, mu_y] = rover_calibrate::tyre_fit::predict(tyre.as_ref(), 0.8, slip, *beta, 20.0);
            text += &format!("{slip},{beta},20,{},{}\n", 20.0 * mu_x, 20.0 * mu_y);
        }
    }
    let table = rover_calibrate::WheelTable::parse(&text, "lateral.csv").unwrap();
    let fitted = fit_tyre(&spec, &table, None, &FitOptions::default()).unwrap();
    let values = fitted.fit.values();
    for (v, t) in values.iter().zip(truth) {
        assert!((v - t).abs() < 1e-5 * t.max(1.0), "{values:?}");
    }
    assert_eq!(fitted.fit.n, 90, "45 longitudinal and 45 lateral residuals");
}
