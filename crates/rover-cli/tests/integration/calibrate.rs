//! `rover calibrate`: tyre models fitted to single-wheel tables and scenario fields to drive
//! logs, their files, and bad input refused with exit code 2 and nothing written.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const CMU: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/soil/cmu-k10mini-smooth-beta0.csv");

fn rover(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rover")).args(args).output().expect("the rover binary runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rover-calibrate-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// A straight-ahead table from a linear tyre of slope 12 saturating at 0.55, with a small
/// deterministic wiggle so that the residual variance is not zero.
fn linear_table(dir: &Path) -> PathBuf {
    let mut text = String::from("# synthetic\nslip,skid_angle_deg,load_n,drawbar_pull_n\n");
    for k in 0..40 {
        let s = -0.6 + 0.03 * f64::from(k);
        let wiggle = 0.004 * (f64::from(k) * 1.7).sin();
        text += &format!("{s},0,20,{}\n", 20.0 * ((12.0 * s).clamp(-0.55, 0.55) + wiggle));
    }
    let path = dir.join("linear.csv");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_wheel_table_fit_writes_estimates_the_fitted_tyre_plots_and_a_page() {
    // The data are a linear tyre's: the fit must give its slope and saturation back inside
    // the intervals it reports, and every promised file.
    let dir = temp_dir("single");
    let table = linear_table(&dir);
    let out = dir.join("out");
    let args = ["calibrate", "--wheel-table", table.to_str().unwrap(), "--radius", "0.058", "--width", "0.05"];
    let result = rover(&[&args[..], &["--model", "linear", "--out", out.to_str().unwrap()]].concat());
    assert!(result.status.success(), "{}", stderr(&result));
    let estimates = json(&out.join("estimates.json"));
    assert_eq!(estimates["converged"], true);
    assert_eq!(estimates["n"], 40);
    for (name, truth) in [("slope", 12.0), ("mu_max", 0.55)] {
        let e = &estimates["parameters"][name];
        let (low, high) = (e["low95"].as_f64().unwrap(), e["high95"].as_f64().unwrap());
        assert!(low <= truth && truth <= high, "{name}: {truth} not in [{low}, {high}]");
        assert!(e["std_error"].as_f64().unwrap() > 0.0);
    }
    assert_eq!(estimates["correlation"][0][0], 1.0);
    let tyre = std::fs::read_to_string(out.join("fitted_tyre.toml")).unwrap();
    assert!(tyre.contains("model = \"linear\""), "{tyre}");
    for file in ["report.html", "figures/calibration_fit.png", "figures/calibration_residuals.svg"] {
        assert!(out.join(file).metadata().unwrap().len() > 0, "{file}");
    }
    // A second run into the same folder is refused without --force, and writes nothing.
    let again = rover(&[&args[..], &["--model", "linear", "--out", out.to_str().unwrap()]].concat());
    assert_eq!(again.status.code(), Some(2), "{}", stderr(&again));
    assert!(stderr(&again).contains("--force"));
}

#[test]
fn a_fit_that_runs_out_of_budget_says_so_and_exits_3() {
    // Never a silent success: with a budget of one evaluation round per parameter the
    // optimiser stops before converging; the results are written all the same, marked
    // converged: false, with a warning that gives the last values, and the exit code is 3.
    let dir = temp_dir("budget");
    let table = linear_table(&dir);
    let out = dir.join("out");
    let result = rover(&[
        "calibrate",
        "--wheel-table",
        table.to_str().unwrap(),
        "--radius",
        "0.058",
        "--width",
        "0.05",
        "--model",
        "tmeasy",
        "--starts",
        "1",
        "--patience",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(result.status.code(), Some(3), "{}", stderr(&result));
    assert!(
        stderr(&result).contains("did not converge") && stderr(&result).contains("its last values: dmu0 = "),
        "{}",
        stderr(&result)
    );
    let estimates = json(&out.join("estimates.json"));
    assert_eq!(estimates["converged"], false);
    assert!(estimates["termination"].as_str().unwrap().contains("LostPatience"));
}

#[test]
fn compare_ranks_models_on_the_measured_cmu_table() {
    // The public CMU single-wheel data (docs/validation.md): the soil's drawbar pull is
    // far from odd in slip (-1.9 locked, +0.06 at s = 0.9), which no tyre curve is; the
    // ranking reports the fits as they are, sorted by AIC, with BIC and held-out ranks.
    let dir = temp_dir("compare");
    let out = dir.join("out");
    let result = rover(&[
        "calibrate",
        "--wheel-table",
        CMU,
        "--radius",
        "0.058",
        "--width",
        "0.05",
        "--compare",
        "linear,burckhardt,kiencke",
        "--holdout-fraction",
        "0.2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(result.status.success(), "{}", stderr(&result));
    let ranking = json(&out.join("ranking.json"));
    let models = ranking["models"].as_array().unwrap();
    assert_eq!(models.len(), 3);
    let aics: Vec<f64> = models.iter().map(|m| m["aic"].as_f64().unwrap()).collect();
    assert!(aics.windows(2).all(|w| w[0] <= w[1]), "{aics:?}");
    assert_eq!(models[0]["rank_aic"], 1);
    for m in models {
        assert!(m["holdout_rmse"].as_f64().unwrap() > 0.0);
        let name = m["model"].as_str().unwrap();
        let estimates = json(&out.join(name).join("estimates.json"));
        assert_eq!(estimates["tests_fitted"], 22, "27 tests, 5 held out");
        // No tyre curve fits this soil within the noise of repeated trials (about 0.02).
        assert!(estimates["residual_sd"].as_f64().unwrap() > 0.2);
    }
    let page = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(page.contains("<h2>Ranking</h2>") && page.contains("kiencke"));
}

/// The authors' values for the CMU wheel that the soil fit holds (docs/validation.md,
/// "Against a measured wheel", setup A): Bekker with k_c = 0, their density, stress angles
/// and rear angle.
const CMU_FIXED: [&str; 10] = [
    "--fix",
    "k_c=0",
    "--fix",
    "density=1330",
    "--fix",
    "a0=0.412",
    "--fix",
    "a1=0.4546",
    "--fix",
    "rear_ratio=0.0503",
];

#[test]
fn a_soil_fitted_to_the_cmu_table_beats_the_authors_unfitted_values() {
    // With the authors' own parameters, nothing fitted, the soil model misses the measured
    // drawbar pull by 7.78 N RMS and the sinkage by 15.3 mm RMS (setup A, measured.rs).
    // Fitting the exponent, the frictional modulus, cohesion, friction angle and shear
    // modulus to the same 27 trials must do better on both; it cannot do much better,
    // because the model's skid side has no law for the locked wheel's deep rut.
    let dir = temp_dir("soil");
    let out = dir.join("out");
    let result = rover(
        &[
            &["calibrate", "--wheel-table", CMU, "--radius", "0.058", "--width", "0.05", "--soil", "dry-sand"][..],
            &CMU_FIXED,
            &["--out", out.to_str().unwrap()],
        ]
        .concat(),
    );
    assert!(result.status.success(), "{}", stderr(&result));
    let estimates = json(&out.join("estimates.json"));
    assert_eq!(estimates["kind"], "wheel-table-soil");
    assert_eq!(estimates["p"], 5);
    let rms = |name: &str| {
        estimates["channels"].as_array().unwrap().iter().find(|c| c["name"] == name).unwrap()["rms_residual"]
            .as_f64()
            .unwrap()
    };
    assert!(rms("drawbar_pull_n") < 7.78, "{}", rms("drawbar_pull_n"));
    assert!(rms("sinkage_m") < 0.0153, "{}", rms("sinkage_m"));
    assert!(rms("drawbar_pull_n") > 3.0, "the skid side stays out of reach");
    assert_eq!(estimates["soil"]["density"], 1330.0);
    let soil = std::fs::read_to_string(out.join("fitted_soil.toml")).unwrap();
    assert!(soil.contains("k_phi = "), "{soil}");
    assert!(out.join("figures/calibration_soil.svg").exists());
}

#[test]
fn bad_wheel_tables_and_options_exit_2_and_write_nothing() {
    // Every refusal names what is wrong (file, line and column, or the option) and leaves
    // no output folder behind.
    let dir = temp_dir("bad");
    let missing = dir.join("missing.csv");
    std::fs::write(&missing, "slip,load_n\n0.1,20\n").unwrap();
    let nan = dir.join("nan.csv");
    std::fs::write(&nan, "slip,load_n,drawbar_pull_n\n0.1,20,1\n0.2,20,nan\n").unwrap();
    let good = linear_table(&dir);
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    let base = |table: &Path| -> Vec<String> {
        ["calibrate", "--wheel-table", table.to_str().unwrap(), "--radius", "0.058", "--width", "0.05", "--out", o]
            .map(String::from)
            .to_vec()
    };
    let cases: Vec<(Vec<String>, String)> = vec![
        (
            [base(&missing), vec!["--model".into(), "linear".into()]].concat(),
            format!("{}: missing required column `drawbar_pull_n`", missing.display()),
        ),
        (
            [base(&nan), vec!["--model".into(), "linear".into()]].concat(),
            format!("{}: line 3, column `drawbar_pull_n`: must be a finite number, got `nan`", nan.display()),
        ),
        ([base(&good), vec!["--model".into(), "nope".into()]].concat(), "unknown tyre model `nope`".into()),
        (
            [base(&good), ["--model", "pacejka-paper", "--free", "c=1.5:2.5"].map(String::from).to_vec()].concat(),
            "--free c: the bound 2.5 is outside the valid range".into(),
        ),
        (
            [base(&good), ["--model", "linear", "--free", "slope=3"].map(String::from).to_vec()].concat(),
            "--free: give KEY=LOW:HIGH".into(),
        ),
        (
            [base(&good), ["--model", "linear", "--holdout-fraction", "0.95"].map(String::from).to_vec()].concat(),
            "--holdout-fraction: must lie in [0, 0.9]".into(),
        ),
        (
            [
                "calibrate",
                "--wheel-table",
                good.to_str().unwrap(),
                "--radius",
                "-1",
                "--width",
                "0.05",
                "--model",
                "linear",
                "--out",
                o,
            ]
            .map(String::from)
            .to_vec(),
            "--radius: must be finite and greater than 0, got -1".into(),
        ),
    ];
    for (args, expected) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let result = rover(&args);
        assert_eq!(result.status.code(), Some(2), "{args:?}: {}", stderr(&result));
        assert!(stderr(&result).contains(&expected), "{args:?}: {}", stderr(&result));
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}

const LOG: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/calibration/straight-line-log.csv");
const FREE: [&str; 6] = [
    "--free",
    "rover.mass=1.5:4",
    "--free",
    "rover.wheels[*].tyre.mu_max=0.3:1.5",
    "--free",
    "rover.wheels[*].motor.viscous_friction=0.001:0.05",
];

#[test]
fn a_drive_log_fit_writes_a_scenario_that_rover_run_runs() {
    // The committed log was made by the simulator with mass 2.6 kg, mu_max 0.7 and motor
    // friction 0.012 (scripts/make-calibration-log.py): the fit must land near them, and
    // the fitted scenario, with the estimates in it, must run as it is.
    let dir = temp_dir("log");
    let out = dir.join("out");
    let result = rover(
        &[&["calibrate", "--log", LOG, "--scenario", "straight-line"][..], &FREE, &["--out", out.to_str().unwrap()]]
            .concat(),
    );
    assert!(result.status.success(), "{}", stderr(&result));
    let estimates = json(&out.join("estimates.json"));
    assert_eq!(estimates["kind"], "drive-log");
    assert_eq!(estimates["n"], 3 * 801);
    for (path, truth, tolerance) in [
        ("rover.mass", 2.6, 0.05),
        ("rover.wheels[*].tyre.mu_max", 0.7, 0.05),
        ("rover.wheels[*].motor.viscous_friction", 0.012, 1e-4),
    ] {
        let e = &estimates["parameters"][path];
        let value = e["estimate"].as_f64().unwrap();
        assert!((value - truth).abs() < tolerance, "{path}: {value}");
        assert!(e["std_error"].as_f64().unwrap() > 0.0);
    }
    for channel in estimates["channels"].as_array().unwrap() {
        assert_eq!(channel["sigma_given"], false);
    }
    let mass = estimates["parameters"]["rover.mass"]["estimate"].as_f64().unwrap();
    let fitted = std::fs::read_to_string(out.join("fitted_scenario.toml")).unwrap();
    assert!(fitted.contains(&format!("mass = {mass}")), "the estimate is in the scenario");
    let run = rover(&[
        "run",
        out.join("fitted_scenario.toml").to_str().unwrap(),
        "--friction",
        "slip",
        "--out",
        dir.join("run").to_str().unwrap(),
        "--quiet",
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(dir.join("run/fitted_scenario/slip/summary.json").exists());
    for file in ["report.html", "figures/calibration_channels.png", "figures/calibration_residuals.svg"] {
        assert!(out.join(file).metadata().unwrap().len() > 0, "{file}");
    }
}

#[test]
fn bad_drive_logs_and_free_paths_exit_2_and_write_nothing() {
    // Each refusal names the file, line and column, or the option and key path.
    let dir = temp_dir("badlog");
    let good = std::fs::read_to_string(LOG).unwrap();
    let write = |name: &str, text: &str| -> String {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path.display().to_string()
    };
    let no_t = write("no_t.csv", &good.replacen("t,V_1", "time,V_1", 1));
    let three_v = write("three_v.csv", "t,V_1,V_2,V_3,u\n0,1,1,1,0\n0.1,1,1,1,0.1\n");
    let backwards = write("backwards.csv", "t,V_1,V_2,V_3,V_4,u\n0,1,1,1,1,0\n0.2,1,1,1,1,0.1\n0.1,1,1,1,1,0.2\n");
    let nan = write("nan.csv", "t,V_1,V_2,V_3,V_4,u\n0,1,1,1,1,0\n0.1,1,1,1,1,NaN\n");
    let unknown = write("unknown.csv", "t,V_1,V_2,V_3,V_4,speed\n0,1,1,1,1,0\n");
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    let cases: Vec<(Vec<&str>, String)> = vec![
        (vec!["--log", &no_t, "--free", "rover.mass=1:3"], format!("{no_t}: missing required column `t`")),
        (
            vec!["--log", &three_v, "--free", "rover.mass=1:3"],
            "3 voltage columns (V_1, V_2, V_3) for a rover of 4 wheels".into(),
        ),
        (
            vec!["--log", &backwards, "--free", "rover.mass=1:3"],
            format!("{backwards}: line 4, column `t`: time must increase: 0.1 after 0.2"),
        ),
        (
            vec!["--log", &nan, "--free", "rover.mass=1:3"],
            format!("{nan}: line 3, column `u`: must be a finite number, got `NaN`"),
        ),
        (vec!["--log", &unknown, "--free", "rover.mass=1:3"], "column `speed`: not a time-series column".into()),
        (vec!["--log", LOG, "--free", "rover.mas=1:3"], "--free rover.mas: rover.mas: no such field".into()),
        (
            vec!["--log", LOG, "--free", "rover.slip.combined=0:1"],
            "--free rover.slip.combined: rover.slip.combined holds string".into(),
        ),
        (vec!["--log", LOG, "--free", "rover.slip.max_load_iterations=10:60"], "holds whole numbers".into()),
        (
            vec!["--log", LOG, "--free", "rover.mass=-1:3"],
            "--free rover.mass: the bound -1 is outside the valid range of rover.mass".into(),
        ),
        (vec!["--log", LOG, "--free", "rover.mass=1:3", "--sigma", "x=0.1"], "--sigma x:".into()),
    ];
    for (more, expected) in cases {
        let args = [&["calibrate", "--scenario", "straight-line", "--out", o][..], &more].concat();
        let result = rover(&args);
        assert_eq!(result.status.code(), Some(2), "{args:?}: {}", stderr(&result));
        assert!(stderr(&result).contains(&expected), "{args:?}: {}", stderr(&result));
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}

/// A 15 s drive log of the straight-line rover on slippery tyres: `pacejka-paper` with
/// `mu_max` 0.12 (the other parameters its defaults), run by `rover run`, with u, omega_1
/// and i_1 logged every 0.05 s with seeded Gaussian noise (sd 0.005, 0.05 and 0.01, as
/// scripts/make-calibration-log.py). At 10 V such tyres spin: slips reach 0.8, so the log
/// sees the curve past its peak, where the models differ.
fn slippery_log(dir: &Path) -> PathBuf {
    let shown = rover(&["show", "straight-line"]);
    assert!(shown.status.success());
    let text = String::from_utf8(shown.stdout).unwrap();
    let text = text.replace("duration = 40.0", "duration = 15.0").replace("mu_max = 1.0", "mu_max = 0.12");
    let truth = dir.join("truth.toml");
    std::fs::write(&truth, text).unwrap();
    let run = rover(&["run", truth.to_str().unwrap(), "--friction", "slip", "--out", dir.to_str().unwrap(), "--quiet"]);
    assert!(run.status.success(), "{}", stderr(&run));
    let series = std::fs::read_to_string(dir.join("truth/slip/timeseries.csv")).unwrap();
    let mut lines = series.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    // SplitMix64 and Box-Muller: deterministic standard normals.
    let mut state = 20_261_222_u64;
    let mut uniform = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut normal = || (-2.0 * (1.0 - uniform()).ln()).sqrt() * (std::f64::consts::TAU * uniform()).cos();
    let mut log = String::from("# slippery_log: pacejka-paper, mu_max 0.12\nt,V_1,V_2,V_3,V_4,u,omega_1,i_1\n");
    for line in lines.step_by(5) {
        let cells: Vec<&str> = line.split(',').collect();
        let mut row: Vec<String> =
            ["t", "V_1", "V_2", "V_3", "V_4"].iter().map(|c| cells[col(c)].to_string()).collect();
        for (name, sd) in [("u", 0.005), ("omega_1", 0.05), ("i_1", 0.01)] {
            row.push((cells[col(name)].parse::<f64>().unwrap() + sd * normal()).to_string());
        }
        log += &(row.join(",") + "\n");
    }
    let path = dir.join("slippery-log.csv");
    std::fs::write(&path, log).unwrap();
    path
}

#[test]
fn compare_on_a_drive_log_ranks_the_true_tyre_model_first() {
    // The log was made by pacejka-paper tyres, so pacejka-paper with its four curve
    // parameters free contains the truth: its RSS can only be the noise's. The linear
    // curve (slope, cut off at mu_max) cannot bend over past the peak, which these
    // spinning wheels reach, so it must fall behind by more than any noise could explain.
    // Measured in this draw of the noise: 72 AIC and 63 BIC behind (350 and 341 on the
    // committed data/calibration/slippery-log.csv, another draw, all of it fitted).
    // Asserted: more than 10 by both, the two extra parameters' penalty included. The
    // channels' shared weights come from the best model's residuals: near the noise. The
    // held-out tail (t >= 11.25 s, 2 V) is cruising at small slip, where both curves are
    // near their slopes: its error must be finite for each, and is not asserted to rank them.
    let dir = temp_dir("logcompare");
    let log = slippery_log(&dir);
    let out = dir.join("out");
    let started = std::time::Instant::now();
    let result = rover(&[
        "calibrate",
        "--log",
        log.to_str().unwrap(),
        "--scenario",
        "straight-line",
        "--compare",
        "linear,pacejka-paper",
        "--free",
        "rover.wheels[*].tyre.slope=1:150",
        "--holdout-fraction",
        "0.25",
        "--out",
        out.to_str().unwrap(),
    ]);
    println!("compare of two models on a 15 s log: {:.2} s", started.elapsed().as_secs_f64());
    assert!(result.status.success(), "{}", stderr(&result));
    let stdout = String::from_utf8_lossy(&result.stdout);
    assert!(stdout.contains("pacejka-paper: rover.wheels[*].tyre.slope skipped"), "{stdout}");
    let ranking = json(&out.join("ranking.json"));
    let models = ranking["models"].as_array().unwrap();
    println!("{} behind by {} AIC and {} BIC", models[1]["model"], models[1]["delta_aic"], models[1]["delta_bic"]);
    assert_eq!(models[0]["model"], "pacejka-paper", "{ranking}");
    assert_eq!(models[0]["rank_bic"], 1);
    assert!(models[1]["delta_aic"].as_f64().unwrap() > 10.0, "{ranking}");
    assert!(models[1]["delta_bic"].as_f64().unwrap() > 10.0, "{ranking}");
    assert_eq!(models[0]["p"], 4);
    assert_eq!(models[1]["p"], 2);
    for m in models {
        let held = m["holdout_rmse"].as_f64().unwrap();
        assert!(held.is_finite() && held > 0.0, "{m}");
        assert_eq!(m["converged"], true);
        assert_eq!(m["n"], models[0]["n"], "the same residuals for every model");
    }
    for (channel, (name, sd)) in
        ranking["weights"].as_array().unwrap().iter().zip([("u", 0.005), ("omega_1", 0.05), ("i_1", 0.01)])
    {
        assert_eq!(channel[0], name);
        let sigma = channel[1].as_f64().unwrap();
        assert!((sigma / sd - 1.0).abs() < 0.2, "{name}: weight {sigma} for noise {sd}");
    }
    let linear = json(&out.join("linear/estimates.json"));
    assert_eq!(linear["parameters"]["rover.wheels[*].tyre.slope"]["bounds"][1], 150.0, "the user's bounds");
    assert!(linear["holdout_n"].as_u64().unwrap() > 0);
    let pacejka = json(&out.join("pacejka-paper/estimates.json"));
    let mu = pacejka["parameters"]["rover.wheels[*].tyre.mu_max"]["estimate"].as_f64().unwrap();
    assert!((mu - 0.12).abs() < 0.02, "mu_max {mu}");
    for model in ["linear", "pacejka-paper"] {
        for file in ["fitted_scenario.toml", "report.html", "figures/calibration_channels.png"] {
            assert!(out.join(model).join(file).metadata().unwrap().len() > 0, "{model}/{file}");
        }
        let fitted = std::fs::read_to_string(out.join(model).join("fitted_scenario.toml")).unwrap();
        assert!(fitted.contains(&format!("model = \"{model}\"")), "{model}: the tyre replaced");
    }
}

#[test]
fn bad_compare_options_on_a_drive_log_exit_2_and_write_nothing() {
    let dir = temp_dir("badlogcompare");
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--compare", "linear,nope"], "--compare: unknown tyre model `nope`"),
        (vec!["--compare", "linear,lugre"], "--compare: lugre has no default free parameters"),
        (
            vec!["--compare", "linear", "--holdout-fraction", "0.95"],
            "--holdout-fraction: must lie in [0, 0.9], got 0.95",
        ),
        (vec!["--compare", "linear", "--holdout-fraction", "-0.1"], "--holdout-fraction: must lie in [0, 0.9]"),
        (
            vec!["--compare", "linear,burckhardt", "--free", "rover.wheels[*].tyre.s_crit=0.05:0.5"],
            "--free rover.wheels[*].tyre.s_crit: none of the compared models (linear, burckhardt) has a parameter `s_crit`",
        ),
        (
            vec!["--compare", "linear", "--free", "rover.wheels[0].tyre.slope=1:50"],
            "--free rover.wheels[0].tyre.slope: --compare puts each model on every wheel",
        ),
        (vec!["--compare", "linear", "--holdout", "missing.csv"], "missing.csv: cannot read the file"),
        (vec!["--holdout-fraction", "0.2", "--free", "rover.mass=1:3"], "--holdout: applies to --compare"),
    ];
    for (more, expected) in cases {
        let args = [&["calibrate", "--log", LOG, "--scenario", "straight-line", "--out", o][..], &more].concat();
        let result = rover(&args);
        assert_eq!(result.status.code(), Some(2), "{args:?}: {}", stderr(&result));
        assert!(stderr(&result).contains(expected), "{args:?}: {}", stderr(&result));
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}

#[test]
fn compare_on_a_drive_log_scores_a_second_log_held_out() {
    // --holdout LOG2 replays the committed 40 s log (another rover: mass 2.6 kg, mu_max 0.7)
    // with each model fitted to the slippery 15 s log: every row of it is scored.
    let dir = temp_dir("logholdout");
    let log = slippery_log(&dir);
    let out = dir.join("out");
    let result = rover(&[
        "calibrate",
        "--log",
        log.to_str().unwrap(),
        "--scenario",
        "straight-line",
        "--compare",
        "linear",
        "--starts",
        "1",
        "--holdout",
        LOG,
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(result.status.success(), "{}", stderr(&result));
    let estimates = json(&out.join("linear/estimates.json"));
    assert_eq!(estimates["holdout_n"], 3 * 801);
    assert!(estimates["holdout_rmse"].as_f64().unwrap().is_finite());
    let ranking = json(&out.join("ranking.json"));
    assert_eq!(ranking["holdout"], LOG);
    assert_eq!(ranking["models"][0]["rank_holdout"], 1);
}

#[test]
fn a_drive_log_compare_whose_fit_runs_out_of_budget_writes_it_and_exits_3() {
    // One residual evaluation per parameter and start cannot converge: every file is still
    // written, with converged false in the ranking and the model's estimates.
    let dir = temp_dir("logcompare3");
    let log = slippery_log(&dir);
    let out = dir.join("out");
    let result = rover(&[
        "calibrate",
        "--log",
        log.to_str().unwrap(),
        "--scenario",
        "straight-line",
        "--compare",
        "linear",
        "--starts",
        "1",
        "--patience",
        "1",
        "--holdout-fraction",
        "0",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(result.status.code(), Some(3), "{}", stderr(&result));
    assert!(stderr(&result).contains("did not converge"), "{}", stderr(&result));
    let ranking = json(&out.join("ranking.json"));
    assert_eq!(ranking["models"][0]["converged"], false);
    assert!(ranking["holdout"].is_null(), "a fraction of 0 holds nothing out");
    assert_eq!(json(&out.join("linear/estimates.json"))["converged"], false);
    assert!(out.join("linear/fitted_scenario.toml").exists());
}
