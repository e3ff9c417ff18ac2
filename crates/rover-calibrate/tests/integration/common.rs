//! Synthetic data: tables made by a known model with seeded Gaussian noise.

use rover_calibrate::tyre_fit::predict;
use rover_calibrate::{TyreFitSpec, WheelTable};
use rover_uncertainty::{Design, Sampling, normal_quantile};

/// `n` standard normal numbers from `seed` (independent ChaCha8 streams by index, through
/// the normal quantile).
pub fn normals(seed: u64, n: usize) -> Vec<f64> {
    let design = Design::new(Sampling::Random, seed, n, 1).unwrap();
    (0..n).map(|i| normal_quantile(design.unit_point_vec(i)[0])).collect()
}

/// A straight-ahead table of `n` tests from `model` at `values` (its default free
/// parameters in order), slips evenly over [-0.9, 0.9], loads 18 to 26 N, with noise of
/// standard deviation `sigma` on the coefficient.
pub fn synthetic_table(model: &str, values: &[f64], n: usize, sigma: f64, seed: u64) -> WheelTable {
    let spec = TyreFitSpec::new(model, &[], &[], false).unwrap();
    let (_, tyre, k_y) = spec.build(values).unwrap();
    let noise = normals(seed, n);
    let mut text = String::from("slip,skid_angle_deg,load_n,drawbar_pull_n\n");
    for k in 0..n {
        let slip = -0.9 + 1.8 * k as f64 / (n - 1) as f64;
        let load = 18.0 + 8.0 * ((k * 7) % n) as f64 / n as f64;
        let [mu, _] = predict(tyre.as_ref(), k_y, slip, 0.0, load);
        text += &format!("{slip},0,{load},{}\n", load * (mu + sigma * noise[k]));
    }
    WheelTable::parse(&text, "synthetic.csv").unwrap()
}

/// The free fields of the drive-log tests and their truths (the straight-line scenario's
/// rover with a heavier body, grippier tyres and more motor friction).
pub const LOG_FIELDS: [(&str, f64, f64, f64); 3] = [
    ("rover.mass", 2.6, 1.5, 4.0),
    ("rover.wheels[*].tyre.mu_max", 0.7, 0.3, 1.5),
    ("rover.wheels[*].motor.viscous_friction", 0.012, 0.001, 0.05),
];

/// Channels logged and their noise sd: speed (m/s), a wheel's speed (rad/s), a motor's current (A).
pub const LOG_CHANNELS: [(&str, f64); 3] = [("u", 0.005), ("omega_1", 0.05), ("i_1", 0.01)];

/// A drive log of `scenario` (its own voltage input) with `LOG_FIELDS` at their truths,
/// logged every `every` control periods over `duration` s, with seeded Gaussian noise.
pub fn synthetic_log(scenario: &str, duration: f64, every: usize, seed: u64) -> String {
    use rover_scenarios::monte_carlo::ScenarioFields;
    use rover_scenarios::output::TimeseriesColumns;
    let mut base = rover_scenarios::builtin(scenario).unwrap();
    base.duration = duration;
    let mut fields = ScenarioFields::new(&base, rover_scenarios::FrictionKind::Slip).unwrap();
    for (path, ..) in LOG_FIELDS {
        fields.add(path).unwrap();
    }
    let truth: Vec<f64> = LOG_FIELDS.iter().map(|f| f.1).collect();
    let (scenario, prepared) = fields.build(&truth).unwrap();
    let mut columns = TimeseriesColumns::default();
    rover_scenarios::run_prepared(&scenario, rover_scenarios::FrictionKind::Slip, prepared, &mut columns).unwrap();
    let col = |name: &str| columns.names.iter().position(|n| n == name).unwrap();
    let rows = columns.values[0].len();
    let noise = normals(seed, rows * LOG_CHANNELS.len());
    let mut text = String::from("t,V_1,V_2,V_3,V_4,u,omega_1,i_1\n");
    for row in (0..rows).step_by(every) {
        let mut line: Vec<String> = vec![columns.values[col("t")][row].to_string()];
        for k in 1..=4 {
            line.push(columns.values[col(&format!("V_{k}"))][row].to_string());
        }
        for (j, (name, sd)) in LOG_CHANNELS.iter().enumerate() {
            line.push((columns.values[col(name)][row] + sd * noise[row * LOG_CHANNELS.len() + j]).to_string());
        }
        text += &(line.join(",") + "\n");
    }
    text
}
