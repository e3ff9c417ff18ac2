//! `rover calibrate --log`: scenario fields fitted to a drive log.

use std::process::ExitCode;

use rover_calibrate::{CalibrateError, Estimate, Fit};
use serde::Serialize;

use crate::calibrate_cmd::CalibrateArgs;

/// A fit as `estimates.json` writes it: the estimates keyed by name (with `parameter_order`
/// giving the rows and columns of `correlation`).
#[derive(Debug, Serialize)]
pub(crate) struct FitOut<'a> {
    parameters: std::collections::BTreeMap<&'a str, &'a Estimate>,
    parameter_order: Vec<&'a str>,
    correlation: &'a [Vec<Option<f64>>],
    covariance: &'a [Vec<Option<f64>>],
    rss: f64,
    n: usize,
    p: usize,
    residual_sd: Option<f64>,
    aic: f64,
    bic: f64,
    converged: bool,
    termination: &'a str,
    iterations: usize,
    evaluations: usize,
    t_quantile: Option<f64>,
    starts: usize,
    warnings: &'a [String],
}

impl<'a> FitOut<'a> {
    pub(crate) fn new(fit: &'a Fit) -> Self {
        Self {
            parameters: fit.parameters.iter().map(|e| (e.name.as_str(), e)).collect(),
            parameter_order: fit.parameters.iter().map(|e| e.name.as_str()).collect(),
            correlation: &fit.correlation,
            covariance: &fit.covariance,
            rss: fit.rss,
            n: fit.n,
            p: fit.p,
            residual_sd: fit.residual_sd,
            aic: fit.aic,
            bic: fit.bic,
            converged: fit.converged,
            termination: &fit.termination,
            iterations: fit.iterations,
            evaluations: fit.evaluations,
            t_quantile: fit.t_quantile,
            starts: fit.starts.len(),
            warnings: &fit.warnings,
        }
    }
}

pub(crate) fn main(_args: &CalibrateArgs) -> Result<ExitCode, CalibrateError> {
    Err(CalibrateError::Invalid { what: "--log".into(), message: "drive logs are not calibrated yet".into() })
}
