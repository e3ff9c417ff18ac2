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
