//! The fitter on problems whose answer is known in closed form.

use approx::assert_relative_eq;
use rover_calibrate::{FitOptions, Parameter, Residuals, fit};

/// y = a + b x with given data: linear least squares, whose estimates, standard errors
/// and correlation have closed forms (Bates and Watts 1988, section 1.1).
struct Line {
    x: Vec<f64>,
    y: Vec<f64>,
}

impl Residuals for Line {
    fn len(&self) -> usize {
        self.x.len()
    }
    fn evaluate(&self, theta: &[f64], out: &mut [f64]) -> Result<(), String> {
        for ((o, x), y) in out.iter_mut().zip(&self.x).zip(&self.y) {
            *o = y - (theta[0] + theta[1] * x);
        }
        Ok(())
    }
}

#[test]
fn a_straight_line_gets_the_closed_form_estimates_and_errors() {
    // For a model linear in its parameters the Gauss-Newton covariance s^2 (X^T X)^-1 is
    // exact: se(b) = s / sqrt(Sxx), se(a) = s sqrt(1/n + mean(x)^2 / Sxx).
    let x: Vec<f64> = (0..12).map(f64::from).collect();
    let wiggle = [0.3, -0.2, 0.1, -0.4, 0.25, 0.0, -0.1, 0.35, -0.3, 0.2, -0.05, -0.15];
    let y: Vec<f64> = x.iter().zip(wiggle).map(|(x, w)| 1.5 + 0.7 * x + w).collect();
    let n = x.len() as f64;
    let mean_x = x.iter().sum::<f64>() / n;
    let mean_y = y.iter().sum::<f64>() / n;
    let sxx: f64 = x.iter().map(|x| (x - mean_x).powi(2)).sum();
    let sxy: f64 = x.iter().zip(&y).map(|(x, y)| (x - mean_x) * (y - mean_y)).sum();
    let b = sxy / sxx;
    let a = mean_y - b * mean_x;
    let rss: f64 = x.iter().zip(&y).map(|(x, y)| (y - a - b * x).powi(2)).sum();
    let s = (rss / (n - 2.0)).sqrt();
    let line = Line { x, y };
    let parameters = [
        Parameter { name: "a".into(), low: -10.0, high: 10.0, initial: None },
        Parameter { name: "b".into(), low: -5.0, high: 5.0, initial: None },
    ];
    let result = fit(&line, &parameters, &FitOptions::default());
    assert!(result.converged, "{}", result.termination);
    assert_relative_eq!(result.parameters[0].estimate, a, epsilon = 1e-7);
    assert_relative_eq!(result.parameters[1].estimate, b, epsilon = 1e-8);
    assert_relative_eq!(result.rss, rss, max_relative = 1e-9);
    assert_relative_eq!(result.parameters[1].std_error.unwrap(), s / sxx.sqrt(), max_relative = 1e-5);
    assert_relative_eq!(
        result.parameters[0].std_error.unwrap(),
        s * (1.0 / n + mean_x * mean_x / sxx).sqrt(),
        max_relative = 1e-5
    );
    // corr(a, b) = -mean(x) / sqrt(mean(x^2)).
    let mean_x2 = line.x.iter().map(|x| x * x).sum::<f64>() / n;
    assert_relative_eq!(result.correlation[0][1].unwrap(), -mean_x / mean_x2.sqrt(), max_relative = 1e-5);
    // The 95 % interval uses t with n - p = 10 degrees of freedom (2.228).
    let half = result.parameters[1].high95.unwrap() - result.parameters[1].estimate;
    assert_relative_eq!(half / result.parameters[1].std_error.unwrap(), 2.228_138_85, max_relative = 1e-6);
}

/// The exponential decay y = exp(-k t), whose RSS over k in [0.01, 10] has a single
/// minimum; the bound keeps the fit inside the box even when the truth is beyond it.
struct Decay {
    k: f64,
}

impl Residuals for Decay {
    fn len(&self) -> usize {
        20
    }
    fn evaluate(&self, theta: &[f64], out: &mut [f64]) -> Result<(), String> {
        for (i, o) in out.iter_mut().enumerate() {
            let t = 0.1 * i as f64;
            *o = (-self.k * t).exp() - (-theta[0] * t).exp();
        }
        Ok(())
    }
}

#[test]
fn a_truth_beyond_the_bounds_gives_the_bound_and_says_so() {
    // The sine map keeps every iterate inside [low, high]: the best the box allows is
    // its edge, flagged at_bound, with a warning naming it.
    let parameters = [Parameter { name: "k".into(), low: 0.01, high: 2.0, initial: Some(1.0) }];
    let result = fit(&Decay { k: 5.0 }, &parameters, &FitOptions::default());
    let k = &result.parameters[0];
    assert!(k.estimate <= 2.0 && k.estimate > 2.0 - 1e-5, "{}", k.estimate);
    assert!(k.at_bound);
    assert!(result.warnings.iter().any(|w| w.contains("at its bound")), "{:?}", result.warnings);
    // Inside the box the truth is found exactly (no noise: RSS 0).
    let inside = fit(&Decay { k: 1.3 }, &parameters, &FitOptions::default());
    assert_relative_eq!(inside.parameters[0].estimate, 1.3, epsilon = 1e-8);
    assert!(!inside.parameters[0].at_bound);
}

#[test]
fn the_same_seed_gives_the_same_fit_bit_for_bit() {
    // Starts come from the seed's Latin hypercube and run in parallel, but each start is
    // deterministic and the best is chosen by (RSS, index): same seed, same bits.
    let parameters = [Parameter { name: "k".into(), low: 0.01, high: 10.0, initial: None }];
    let options = FitOptions { seed: 7, ..FitOptions::default() };
    let a = fit(&Decay { k: 3.0 }, &parameters, &options);
    let b = fit(&Decay { k: 3.0 }, &parameters, &options);
    assert_eq!(a.parameters[0].estimate.to_bits(), b.parameters[0].estimate.to_bits());
    assert_eq!(a.starts.len(), 8);
    let c = fit(&Decay { k: 3.0 }, &parameters, &FitOptions { seed: 8, ..options });
    assert_ne!(a.starts[0].initial, c.starts[0].initial, "another seed, other starts");
}
