//! Bounded nonlinear least squares: Levenberg-Marquardt (MINPACK's trust-region form, the
//! `levenberg-marquardt` crate) on parameters mapped smoothly into their bounds, from a
//! Latin-hypercube multi-start, with the covariance, intervals and information criteria of
//! the best start.
//!
//! - **Bounds.** Each parameter is `theta = low + (high - low) (1 + sin z) / 2` of a free
//!   `z` (the sine map of MINUIT, James and Roos 1975): every `z` is a valid parameter, so
//!   the unconstrained optimiser never leaves the box.
//! - **Jacobian.** Central differences in `z`, step [`Z_STEP`] or twice
//!   [`FitOptions::step`]; its `2p` shifted evaluations in parallel (rayon) when
//!   [`FitOptions::parallel_jacobian`], for residuals that cost a simulation each. A point
//!   the model refuses (two parameters valid alone but not together) gets the one-sided
//!   difference from the other side, and the optimiser a residual of [`PENALTY`] there,
//!   so that it steps back.
//! - **Starts.** Start 0 is the given initial values (when every parameter has one); the
//!   others are the points of a Latin hypercube ([`rover_uncertainty::Design`]) over the
//!   box, from the seed: deterministic. The start with the smallest RSS wins.
//! - **Uncertainty** (Bates and Watts 1988, section 2.3): `J` the Jacobian of the residuals
//!   in the original parameters at the optimum (central differences, step
//!   [`FitOptions::step`] of the bound width, one-sided at a bound), `s^2 = RSS / (n - p)`,
//!   `Cov = s^2 (J^T J)^-1`, standard errors its diagonal's roots, correlation
//!   `Cov_ij / (se_i se_j)`, and 95 % intervals `estimate +- t_{0.975, n-p} se`. This is the
//!   delta method through the sine map (`J_theta = J_z diag(dz/dtheta)`), computed directly
//!   in `theta` so that an estimate at its bound, where `dtheta/dz = 0`, still gets its error.

use std::sync::atomic::{AtomicUsize, Ordering};

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra_lm::{DMatrix, DVector, Dyn, Owned};
use rayon::prelude::*;
use rover_uncertainty::{Design, Sampling};
use serde::{Deserialize, Serialize};

use crate::stats;

/// Step of the central differences in the optimiser's free variables `z`.
pub const Z_STEP: f64 = 1e-5;
/// Step of the final Jacobian's central differences, as a fraction of each bound width.
pub const THETA_STEP: f64 = 1e-6;
/// The residual given to the optimiser at a point the model refuses.
pub const PENALTY: f64 = 1e6;

/// A least-squares model: `n` residuals from `p` parameters.
pub trait Residuals: Sync {
    /// The number of residuals.
    fn len(&self) -> usize;

    /// Whether there are no residuals.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Writes the residuals (weighted: measured minus modelled, over each one's standard
    /// deviation when known) at `theta` into `out`.
    ///
    /// # Errors
    /// A message when the model refuses these parameters.
    fn evaluate(&self, theta: &[f64], out: &mut [f64]) -> Result<(), String>;
}

/// One free parameter: its name, bounds and optional initial value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameter {
    /// The name (a tyre parameter's key or a key path).
    pub name: String,
    /// Lower bound.
    pub low: f64,
    /// Upper bound, greater than `low`.
    pub high: f64,
    /// The value to start from first (the model's default or the scenario's value), if any.
    pub initial: Option<f64>,
}

impl Parameter {
    fn width(&self) -> f64 {
        self.high - self.low
    }

    /// `theta(z)`.
    fn theta(&self, z: f64) -> f64 {
        (self.low + self.width() * 0.5 * (1.0 + z.sin())).clamp(self.low, self.high)
    }

    /// `z(theta)`, in `[-pi/2, pi/2]`.
    fn z(&self, theta: f64) -> f64 {
        (2.0 * (theta - self.low) / self.width() - 1.0).clamp(-1.0, 1.0).asin()
    }
}

/// How to fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// Number of starts (at least 1).
    pub starts: usize,
    /// Seed of the Latin hypercube of starts.
    pub seed: u64,
    /// The optimiser's budget: at most `patience (p + 1)` residual evaluations a start.
    pub patience: usize,
    /// Relative tolerance on the RSS and the step (MINPACK's `ftol`, `xtol`, `gtol`).
    pub tolerance: f64,
    /// Jacobian columns in parallel (expensive residuals); otherwise the starts run in parallel.
    pub parallel_jacobian: bool,
    /// Finite-difference step as a fraction of each bound width: [`THETA_STEP`] for
    /// residuals computed to rounding error; larger (1e-3) for residuals from an adaptive
    /// integrator, whose error control makes them noisy at the level of its tolerance.
    pub step: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self { starts: 8, seed: 1, patience: 100, tolerance: 1e-10, parallel_jacobian: false, step: THETA_STEP }
    }
}

/// One parameter's estimate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// The parameter's name.
    pub name: String,
    /// The estimate.
    pub estimate: f64,
    /// Its standard error (`None` when `J^T J` is singular or `n <= p`).
    pub std_error: Option<f64>,
    /// Lower end of the 95 % interval.
    pub low95: Option<f64>,
    /// Upper end of the 95 % interval.
    pub high95: Option<f64>,
    /// The bounds searched.
    pub bounds: [f64; 2],
    /// Whether the estimate sits at a bound (within 1e-6 of the width): the interval then
    /// describes the model's curvature there, not a minimum inside the box.
    pub at_bound: bool,
}

/// How one start ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Start {
    /// Where it started.
    pub initial: Vec<f64>,
    /// Where it ended.
    pub end: Vec<f64>,
    /// Its residual sum of squares.
    pub rss: f64,
    /// Whether the optimiser reported convergence.
    pub converged: bool,
    /// The optimiser's reason for stopping.
    pub termination: String,
}

/// A finished fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fit {
    /// One per parameter, in the given order.
    pub parameters: Vec<Estimate>,
    /// Residual sum of squares at the estimate.
    pub rss: f64,
    /// Number of residuals.
    pub n: usize,
    /// Number of parameters.
    pub p: usize,
    /// Residual standard deviation `sqrt(RSS / (n - p))` (`None` when `n <= p`).
    pub residual_sd: Option<f64>,
    /// `n ln(RSS / n) + 2 p`.
    pub aic: f64,
    /// `n ln(RSS / n) + p ln n`.
    pub bic: f64,
    /// Whether the best start's optimiser converged.
    pub converged: bool,
    /// Its reason for stopping.
    pub termination: String,
    /// Jacobians computed by the best start (the optimiser's outer iterations).
    pub iterations: usize,
    /// Residual evaluations over all starts.
    pub evaluations: usize,
    /// The t quantile of the intervals, `t_{0.975, n - p}`.
    pub t_quantile: Option<f64>,
    /// The correlation matrix of the estimates (`None` entries where undefined).
    pub correlation: Vec<Vec<Option<f64>>>,
    /// The covariance matrix.
    pub covariance: Vec<Vec<Option<f64>>>,
    /// Every start.
    pub starts: Vec<Start>,
    /// Warnings: not converged, singular Jacobian, estimates at a bound.
    pub warnings: Vec<String>,
    /// The residuals at the estimate.
    #[serde(skip)]
    pub residuals: Vec<f64>,
}

impl Fit {
    /// The estimates, in parameter order.
    #[must_use]
    pub fn values(&self) -> Vec<f64> {
        self.parameters.iter().map(|e| e.estimate).collect()
    }
}

/// The optimiser's view: `z` and the counters.
struct Problem<'a, R: Residuals> {
    model: &'a R,
    parameters: &'a [Parameter],
    z: DVector<f64>,
    parallel: bool,
    /// Central-difference step in `z`.
    z_step: f64,
    evaluations: &'a AtomicUsize,
    jacobians: AtomicUsize,
}

impl<R: Residuals> Problem<'_, R> {
    fn theta(&self, z: &[f64]) -> Vec<f64> {
        self.parameters.iter().zip(z).map(|(p, &z)| p.theta(z)).collect()
    }

    /// The residuals at `z`, `None` where the model refuses it.
    fn at(&self, z: &[f64]) -> Option<Vec<f64>> {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        let mut out = vec![0.0; self.model.len()];
        self.model.evaluate(&self.theta(z), &mut out).ok()?;
        out.iter().all(|r| r.is_finite()).then_some(out)
    }
}

impl<R: Residuals> LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_, R> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.z.copy_from(x);
    }

    fn params(&self) -> DVector<f64> {
        self.z.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        let n = self.model.len();
        Some(DVector::from_vec(self.at(self.z.as_slice()).unwrap_or_else(|| vec![PENALTY; n])))
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        self.jacobians.fetch_add(1, Ordering::Relaxed);
        let z = self.z.as_slice();
        let n = self.model.len();
        let shifted = |task: usize| {
            let (j, h) = (task / 2, if task.is_multiple_of(2) { self.z_step } else { -self.z_step });
            let mut moved = z.to_vec();
            moved[j] += h;
            self.at(&moved)
        };
        // The 2p shifted evaluations, each a task of its own so that two cores share
        // them evenly (a simulation each, for a drive log).
        let mut points: Vec<Option<Vec<f64>>> = if self.parallel {
            (0..2 * z.len()).into_par_iter().map(shifted).collect()
        } else {
            (0..2 * z.len()).map(shifted).collect()
        };
        let centre = std::cell::OnceCell::new();
        let columns: Vec<Vec<f64>> = (0..z.len())
            .map(|j| {
                let minus = points[2 * j + 1].take();
                let plus = points[2 * j].take();
                derivative(plus, minus, || centre.get_or_init(|| self.at(z)).clone(), self.z_step, n)
            })
            .collect();
        Some(DMatrix::from_fn(self.model.len(), z.len(), |i, j| columns[j][i]))
    }
}

/// The central difference of `plus` and `minus` (at `+h`, `-h`), one-sided from `centre`
/// when one side is refused, zero when both are.
fn derivative(
    plus: Option<Vec<f64>>,
    minus: Option<Vec<f64>>,
    centre: impl FnOnce() -> Option<Vec<f64>>,
    h: f64,
    n: usize,
) -> Vec<f64> {
    let plus_given = plus.is_some();
    match (plus, minus) {
        (Some(p), Some(m)) => p.iter().zip(&m).map(|(p, m)| (p - m) / (2.0 * h)).collect(),
        (Some(side), None) | (None, Some(side)) => {
            let sign = if plus_given { 1.0 } else { -1.0 };
            match centre() {
                Some(c) => side.iter().zip(&c).map(|(s, c)| sign * (s - c) / h).collect(),
                None => vec![0.0; n],
            }
        }
        (None, None) => vec![0.0; n],
    }
}

/// Fits `model` over `parameters`.
///
/// # Panics
/// If a parameter's bounds are not finite with `low < high`, or `options.starts` is 0 (the
/// callers check both).
#[must_use]
pub fn fit<R: Residuals>(model: &R, parameters: &[Parameter], options: &FitOptions) -> Fit {
    assert!(parameters.iter().all(|p| p.low.is_finite() && p.high.is_finite() && p.low < p.high));
    assert!(options.starts >= 1);
    let p = parameters.len();
    let initial_points = starting_points(parameters, options);
    let evaluations = AtomicUsize::new(0);
    let run_start = |initial: &Vec<f64>| -> (Start, usize) {
        let z = DVector::from_iterator(p, parameters.iter().zip(initial).map(|(q, &t)| q.z(t)));
        let problem = Problem {
            model,
            parameters,
            z,
            parallel: options.parallel_jacobian,
            // dtheta = (width / 2) cos(z) dz: the z step that moves theta by `step` widths mid-box.
            z_step: (2.0 * options.step).max(Z_STEP),
            evaluations: &evaluations,
            jacobians: AtomicUsize::new(0),
        };
        let (problem, report) = LevenbergMarquardt::new()
            .with_ftol(options.tolerance)
            .with_xtol(options.tolerance)
            .with_gtol(options.tolerance)
            .with_patience(options.patience)
            .minimize(problem);
        let end = problem.theta(problem.z.as_slice());
        let rss = problem.at(problem.z.as_slice()).map_or(f64::INFINITY, |r| r.iter().map(|r| r * r).sum());
        let start = Start {
            initial: initial.clone(),
            end,
            rss,
            converged: report.termination.was_successful(),
            termination: format!("{:?}", report.termination),
        };
        (start, problem.jacobians.load(Ordering::Relaxed))
    };
    let outcomes: Vec<(Start, usize)> = if options.parallel_jacobian {
        initial_points.iter().map(run_start).collect()
    } else {
        initial_points.par_iter().map(run_start).collect()
    };
    // The smallest RSS; among equals the first start, so the choice is deterministic.
    let best = outcomes
        .iter()
        .enumerate()
        .min_by(|(i, a), (j, b)| a.0.rss.total_cmp(&b.0.rss).then(i.cmp(j)))
        .map_or(0, |(i, _)| i);
    let (best_start, iterations) = outcomes[best].clone();
    let starts: Vec<Start> = outcomes.into_iter().map(|(s, _)| s).collect();
    summarise(model, parameters, best_start, iterations, starts, evaluations.load(Ordering::Relaxed), options.step)
}

/// Start 0 the initial values (if all are given), then Latin-hypercube points over the box.
fn starting_points(parameters: &[Parameter], options: &FitOptions) -> Vec<Vec<f64>> {
    let p = parameters.len();
    let mut points = Vec::with_capacity(options.starts);
    let initial: Option<Vec<f64>> =
        parameters.iter().map(|q| q.initial.map(|v| v.clamp(q.low, q.high))).collect::<Option<Vec<f64>>>();
    if let Some(initial) = initial {
        points.push(initial);
    }
    let wanted = options.starts - points.len();
    if wanted > 0
        && let Ok(design) = Design::new(Sampling::LatinHypercube, options.seed, wanted, p.max(1))
    {
        for run in 0..wanted {
            let u = design.unit_point_vec(run);
            points.push(parameters.iter().zip(&u).map(|(q, &u)| q.low + q.width() * u).collect());
        }
    }
    points
}

/// The covariance, intervals and criteria at the best start's end.
fn summarise<R: Residuals>(
    model: &R,
    parameters: &[Parameter],
    best: Start,
    iterations: usize,
    starts: Vec<Start>,
    evaluations: usize,
    step: f64,
) -> Fit {
    let p = parameters.len();
    let n = model.len();
    let theta = best.end.clone();
    let mut residuals = vec![0.0; n];
    let feasible = model.evaluate(&theta, &mut residuals).is_ok();
    let rss: f64 = if feasible { residuals.iter().map(|r| r * r).sum() } else { f64::INFINITY };
    let mut warnings = Vec::new();
    if !best.converged {
        warnings.push(format!(
            "the fit did not converge ({}); its last values: {}",
            best.termination,
            describe(parameters, &theta)
        ));
    }
    let jacobian = theta_jacobian(model, parameters, &theta, n, step);
    let dof = n.saturating_sub(p);
    let s2 = (dof > 0).then(|| rss / dof as f64);
    let covariance: Option<DMatrix<f64>> = s2.and_then(|s2| {
        let jtj = jacobian.transpose() * &jacobian;
        jtj.cholesky().map(|c| c.inverse() * s2)
    });
    if dof == 0 {
        warnings.push(format!("{n} residuals for {p} parameters: no degrees of freedom left for the errors"));
    } else if covariance.is_none() {
        warnings.push(
            "J^T J is singular at the estimate: some parameters (or combinations) are not identified by these data; no standard errors"
                .into(),
        );
    }
    let t = (dof > 0).then(|| stats::t_quantile(0.975, dof as f64));
    let mut estimates = Vec::with_capacity(p);
    for (j, q) in parameters.iter().enumerate() {
        let se = covariance.as_ref().map(|c| c[(j, j)].max(0.0).sqrt()).filter(|s| s.is_finite());
        let half = se.zip(t).map(|(se, t)| se * t);
        let at_bound = (theta[j] - q.low).min(q.high - theta[j]) <= 1e-6 * q.width();
        if at_bound {
            warnings.push(format!("{} = {} is at its bound [{}, {}]", q.name, theta[j], q.low, q.high));
        }
        estimates.push(Estimate {
            name: q.name.clone(),
            estimate: theta[j],
            std_error: se,
            low95: half.map(|h| theta[j] - h),
            high95: half.map(|h| theta[j] + h),
            bounds: [q.low, q.high],
            at_bound,
        });
    }
    let entry = |i: usize, j: usize| covariance.as_ref().map(|c| c[(i, j)]).filter(|v| v.is_finite());
    let cov: Vec<Vec<Option<f64>>> = (0..p).map(|i| (0..p).map(|j| entry(i, j)).collect()).collect();
    let correlation = (0..p)
        .map(|i| {
            (0..p)
                .map(|j| match (entry(i, j), estimates[i].std_error, estimates[j].std_error) {
                    (Some(c), Some(a), Some(b)) if a > 0.0 && b > 0.0 => Some((c / (a * b)).clamp(-1.0, 1.0)),
                    _ => None,
                })
                .collect()
        })
        .collect();
    Fit {
        parameters: estimates,
        rss,
        n,
        p,
        residual_sd: s2.map(f64::sqrt),
        aic: stats::aic(rss, n, p),
        bic: stats::bic(rss, n, p),
        converged: best.converged,
        termination: best.termination.clone(),
        iterations,
        evaluations,
        t_quantile: t,
        correlation,
        covariance: cov,
        starts,
        warnings,
        residuals,
    }
}

/// `name = value, ...`.
#[must_use]
pub fn describe(parameters: &[Parameter], values: &[f64]) -> String {
    let pairs: Vec<String> = parameters.iter().zip(values).map(|(q, v)| format!("{} = {v}", q.name)).collect();
    pairs.join(", ")
}

/// The Jacobian of the residuals in `theta`, central differences of step
/// [`THETA_STEP`] times the bound width, one-sided where a side leaves the box.
fn theta_jacobian<R: Residuals>(
    model: &R,
    parameters: &[Parameter],
    theta: &[f64],
    n: usize,
    step: f64,
) -> DMatrix<f64> {
    let at = |t: &[f64]| -> Option<Vec<f64>> {
        let mut out = vec![0.0; n];
        model.evaluate(t, &mut out).ok()?;
        out.iter().all(|r| r.is_finite()).then_some(out)
    };
    let column = |j: usize| -> Vec<f64> {
        let q = &parameters[j];
        let h = step * q.width();
        let shifted = |d: f64| {
            let value = theta[j] + d;
            if value < q.low || value > q.high {
                return None;
            }
            let mut moved = theta.to_vec();
            moved[j] = value;
            at(&moved)
        };
        derivative(shifted(h), shifted(-h), || at(theta), h, n)
    };
    let columns: Vec<Vec<f64>> = (0..parameters.len()).into_par_iter().map(column).collect();
    DMatrix::from_fn(n, parameters.len(), |i, j| columns[j][i])
}
