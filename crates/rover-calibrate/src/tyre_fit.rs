//! A tyre model's parameters from a single-wheel table: the longitudinal coefficient
//! `drawbar pull / load` against slip (and the lateral one, `lateral force / load`, where
//! the table has it) by the paper's combined-slip rule, equation (14):
//!
//! ```text
//! S_x = s,  S_y = tan(beta) (1 - max(s, 0)),  S = sqrt(S_x^2 + S_y^2)
//! mu_x = mu(S) S_x / S,   mu_y = -k_y mu(S) S_y / S
//! ```
//!
//! `S_y` is the lateral slip of equation (9) for a wheel whose slip is `s` and whose
//! velocity makes the angle `beta` with its heading (`v_y = v_x tan(beta)` over the larger
//! of `r omega` and `v_x`); with `beta = 0` the model is `mu(s)`. `k_y` is fitted when the
//! table has lateral forces. The residuals are coefficients (dimensionless), equally weighted.

use rover_friction::{TyreConditions, TyreModel, TyreSpec, catalogue};
use serde::{Deserialize, Serialize};

use crate::fit::{Fit, FitOptions, Parameter, Residuals, fit};
use crate::wheel_table::WheelTable;
use crate::{CalibrateError, stats};

/// The name of the lateral attenuation parameter fitted with lateral data.
pub const K_Y: &str = "k_y";

/// Default bounds of each model's fitted parameters. A parameter not listed is held at the
/// model's default unless `--free` frees it (speed terms, offsets, lateral stiffnesses).
#[must_use]
pub fn default_bounds(model: &str) -> &'static [(&'static str, f64, f64)] {
    match model {
        "pacejka-paper" => &[("mu_max", 0.01, 3.0), ("b", 0.5, 60.0), ("c", 1.01, 1.99), ("s_crit", 0.01, 1.0)],
        "magic-formula" => &[("b", 0.5, 60.0), ("c", 0.5, 3.0), ("d", 0.01, 3.0), ("e", -5.0, 1.0)],
        "linear" => &[("slope", 0.1, 200.0), ("mu_max", 0.01, 3.0)],
        "burckhardt" => &[("c1", 0.01, 3.0), ("c2", 0.5, 400.0), ("c3", 0.0, 2.0)],
        "kiencke" => &[("k_s", 0.01, 500.0), ("c1", 0.0, 5000.0)],
        "dugoff" | "brush" => &[("mu", 0.01, 3.0), ("c_x", 0.1, 1000.0)],
        "tmeasy" => {
            &[("dmu0", 0.1, 200.0), ("s_m", 0.01, 0.9), ("mu_m", 0.01, 3.0), ("s_s", 0.02, 1.0), ("mu_s", 0.0, 3.0)]
        }
        "coulomb" => &[("mu", 0.01, 3.0), ("s_reg", 1e-4, 1.0)],
        _ => &[],
    }
}

/// What to fit: a model, the bounds of its free parameters and the values it holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TyreFitSpec {
    /// The model's name (`rover tyre --list`).
    pub model: String,
    /// The free parameters with bounds and initial values (the model's defaults).
    pub free: Vec<Parameter>,
    /// Parameters held at given values.
    pub fixed: Vec<(String, f64)>,
}

impl TyreFitSpec {
    /// The model `model` with its default free parameters, `free` added or re-bounded
    /// (`(key, low, high)`), `fixed` held; `lateral` adds [`K_Y`] in (0, 1].
    ///
    /// # Errors
    /// An unknown or dynamic model, an unknown or derived key, bounds not finite and
    /// increasing, a key both free and fixed.
    pub fn new(
        model: &str,
        free: &[(String, f64, f64)],
        fixed: &[(String, f64)],
        lateral: bool,
    ) -> Result<Self, CalibrateError> {
        let info = catalogue().into_iter().find(|m| m.name == model).ok_or_else(|| {
            CalibrateError::invalid(
                "--model",
                format!("unknown tyre model `{model}`; the models are: {}", TyreSpec::MODEL_NAMES.join(", ")),
            )
        })?;
        if info.states > 0 {
            return Err(CalibrateError::invalid(
                "--model",
                format!("{model} is a dynamic model (states of its own): a steady-state table does not determine it"),
            ));
        }
        let settable: Vec<(&str, f64)> =
            info.parameters.iter().filter(|(k, _)| !k.ends_with("(derived)")).map(|(k, v)| (*k, *v)).collect();
        let default_of = |key: &str| settable.iter().find(|(k, _)| *k == key).map(|(_, v)| *v);
        let keys = || settable.iter().map(|(k, _)| *k).collect::<Vec<_>>().join(", ");
        let mut parameters: Vec<Parameter> = default_bounds(model)
            .iter()
            .map(|&(name, low, high)| Parameter { name: name.into(), low, high, initial: default_of(name) })
            .collect();
        if lateral {
            parameters.push(Parameter { name: K_Y.into(), low: 0.05, high: 1.0, initial: Some(1.0) });
        }
        for (key, low, high) in free {
            let initial = if key == K_Y { Some(1.0) } else { default_of(key) };
            if initial.is_none() {
                return Err(CalibrateError::invalid(
                    format!("--free {key}"),
                    format!("{model} has no settable parameter `{key}`; its parameters are: {}", keys()),
                ));
            }
            if !(low.is_finite() && high.is_finite() && low < high) {
                return Err(CalibrateError::invalid(
                    format!("--free {key}"),
                    format!("the bounds must be finite with LOW < HIGH, got {low}:{high}"),
                ));
            }
            // The bounds must be values the model accepts (its own validation, as a file's).
            for value in [*low, *high] {
                let mut with = vec![(key.clone(), value)];
                with.extend(fixed.iter().cloned());
                if key != K_Y
                    && let Err(message) = rover_scenarios::tyre_spec(model, None, &with)
                        .and_then(|s| s.build().map(drop).map_err(|e| e.to_string()))
                {
                    return Err(CalibrateError::invalid(
                        format!("--free {key}"),
                        format!("the bound {value} is outside the valid range: {message}"),
                    ));
                }
            }
            parameters.retain(|p| &p.name != key);
            parameters.push(Parameter { name: key.clone(), low: *low, high: *high, initial });
        }
        for (key, _) in fixed {
            if default_of(key).is_none() {
                return Err(CalibrateError::invalid(
                    format!("--fix {key}"),
                    format!("{model} has no settable parameter `{key}`; its parameters are: {}", keys()),
                ));
            }
            if free.iter().any(|(k, ..)| k == key) {
                return Err(CalibrateError::invalid(format!("--fix {key}"), "also given with --free"));
            }
            parameters.retain(|p| &p.name != key);
        }
        if parameters.is_empty() {
            return Err(CalibrateError::invalid("--model", format!("{model}: no parameter left to fit")));
        }
        Ok(Self { model: model.into(), free: parameters, fixed: fixed.to_vec() })
    }

    /// The tyre model at `values` of the free parameters, and `k_y`.
    ///
    /// # Errors
    /// The model's refusal of the values.
    pub fn build(&self, values: &[f64]) -> Result<(TyreSpec, Box<dyn TyreModel>, f64), String> {
        let mut params: Vec<(String, f64)> = self.fixed.clone();
        let mut k_y = 1.0;
        for (p, &v) in self.free.iter().zip(values) {
            if p.name == K_Y {
                k_y = v;
            } else {
                params.push((p.name.clone(), v));
            }
        }
        let spec = rover_scenarios::tyre_spec(&self.model, None, &params)?;
        let model = spec.build().map_err(|e| e.to_string())?;
        Ok((spec, model, k_y))
    }
}

/// The coefficients `[mu_x, mu_y]` the model gives a test, by equation (14).
#[must_use]
pub fn predict(tyre: &dyn TyreModel, k_y: f64, slip: f64, skid_angle_deg: f64, load: f64) -> [f64; 2] {
    let s_x = slip;
    let s_y = skid_angle_deg.to_radians().tan() * (1.0 - slip.max(0.0));
    let resultant = s_x.hypot(s_y);
    let conditions = TyreConditions { load, speed: 0.0 };
    let per_slip = tyre.mu_over_slip(resultant, &conditions);
    [per_slip * s_x, -k_y * per_slip * s_y]
}

/// The residuals of a table under a [`TyreFitSpec`].
#[derive(Debug, Clone)]
pub struct TyreResiduals<'a> {
    spec: &'a TyreFitSpec,
    table: &'a WheelTable,
    /// Which tests have a lateral residual, in order.
    lateral: Vec<usize>,
}

impl<'a> TyreResiduals<'a> {
    /// The residuals of `table` under `spec`.
    #[must_use]
    pub fn new(spec: &'a TyreFitSpec, table: &'a WheelTable) -> Self {
        let lateral =
            table.tests.iter().enumerate().filter(|(_, t)| t.lateral_force_n.is_some()).map(|(i, _)| i).collect();
        Self { spec, table, lateral }
    }
}

impl Residuals for TyreResiduals<'_> {
    fn len(&self) -> usize {
        self.table.tests.len() + self.lateral.len()
    }

    fn evaluate(&self, theta: &[f64], out: &mut [f64]) -> Result<(), String> {
        let (_, tyre, k_y) = self.spec.build(theta)?;
        let n = self.table.tests.len();
        for (k, test) in self.table.tests.iter().enumerate() {
            let [mu_x, _] = predict(tyre.as_ref(), k_y, test.slip, test.skid_angle_deg, test.load_n);
            out[k] = test.mu_x() - mu_x;
        }
        for (j, &k) in self.lateral.iter().enumerate() {
            let test = &self.table.tests[k];
            let [_, mu_y] = predict(tyre.as_ref(), k_y, test.slip, test.skid_angle_deg, test.load_n);
            out[n + j] = test.mu_y().unwrap_or(0.0) - mu_y;
        }
        Ok(())
    }
}

/// A fitted tyre model: the fit, the model's full parameters and the held-out error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TyreFit {
    /// What was fitted.
    pub spec: TyreFitSpec,
    /// The fit.
    pub fit: Fit,
    /// The fitted model as a scenario file's `tyre` table.
    pub tyre: TyreSpec,
    /// `k_y` (1 unless fitted).
    pub k_y: f64,
    /// RMS of the coefficient residuals on held-out tests, if any were held out.
    pub holdout_rmse: Option<f64>,
    /// The number of held-out residuals.
    pub holdout_n: usize,
}

/// Fits `spec` to `table`, and scores it on `holdout` if given.
///
/// # Errors
/// A fit whose best point the model refuses (cannot happen for a finished fit) or no tests.
pub fn fit_tyre(
    spec: &TyreFitSpec,
    table: &WheelTable,
    holdout: Option<&WheelTable>,
    options: &FitOptions,
) -> Result<TyreFit, CalibrateError> {
    let residuals = TyreResiduals::new(spec, table);
    let result = fit(&residuals, &spec.free, options);
    let (tyre, model, k_y) =
        spec.build(&result.values()).map_err(|m| CalibrateError::invalid("--model", format!("{}: {m}", spec.model)))?;
    let (holdout_rmse, holdout_n) = match holdout.filter(|h| !h.tests.is_empty()) {
        Some(h) => {
            let mut sum = 0.0;
            let mut count = 0;
            for t in &h.tests {
                let [mu_x, mu_y] = predict(model.as_ref(), k_y, t.slip, t.skid_angle_deg, t.load_n);
                sum += (t.mu_x() - mu_x).powi(2);
                count += 1;
                if let Some(measured) = t.mu_y() {
                    sum += (measured - mu_y).powi(2);
                    count += 1;
                }
            }
            (Some((sum / f64::from(count)).sqrt()), count as usize)
        }
        None => (None, 0),
    };
    Ok(TyreFit { spec: spec.clone(), fit: result, tyre, k_y, holdout_rmse, holdout_n })
}

/// One model's row of a ranking.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RankedModel {
    /// The model.
    pub model: String,
    /// Parameters fitted.
    pub p: usize,
    /// Residuals fitted.
    pub n: usize,
    /// Residual sum of squares.
    pub rss: f64,
    /// RMS of the fitted residuals.
    pub rmse: f64,
    /// AIC and its difference from the best.
    pub aic: f64,
    /// `aic - min aic`.
    pub delta_aic: f64,
    /// Akaike weight `exp(-delta/2) / sum exp(-delta/2)` (Burnham and Anderson 2002).
    pub akaike_weight: f64,
    /// BIC.
    pub bic: f64,
    /// `bic - min bic`.
    pub delta_bic: f64,
    /// Held-out RMS error, if held out.
    pub holdout_rmse: Option<f64>,
    /// Ranks (1 best) by AIC, BIC and held-out error.
    pub rank_aic: usize,
    /// Rank by BIC.
    pub rank_bic: usize,
    /// Rank by held-out error (`None` without held-out data).
    pub rank_holdout: Option<usize>,
    /// Whether the fit converged.
    pub converged: bool,
}

/// Ranks fitted models by AIC (their order in the result), with BIC and held-out ranks.
#[must_use]
pub fn rank(fits: &[TyreFit]) -> Vec<RankedModel> {
    let rows: Vec<RankRow<'_>> = fits.iter().map(|f| (f.spec.model.as_str(), &f.fit, f.holdout_rmse)).collect();
    rank_fits(&rows)
}

/// A model to rank: its name, its fit and its held-out RMS error.
pub type RankRow<'a> = (&'a str, &'a Fit, Option<f64>);

/// As [`rank`], for any fits: `(model, fit, held-out RMS error)` (a drive log's, too).
#[must_use]
pub fn rank_fits(fits: &[RankRow<'_>]) -> Vec<RankedModel> {
    let min_aic = fits.iter().map(|f| f.1.aic).fold(f64::INFINITY, f64::min);
    let min_bic = fits.iter().map(|f| f.1.bic).fold(f64::INFINITY, f64::min);
    let weights: Vec<f64> = fits.iter().map(|f| (-(f.1.aic - min_aic) / 2.0).exp()).collect();
    let total: f64 = weights.iter().sum();
    let rank_by = |key: &dyn Fn(&RankRow<'_>) -> f64| -> Vec<usize> {
        let mut order: Vec<usize> = (0..fits.len()).collect();
        order.sort_by(|&a, &b| key(&fits[a]).total_cmp(&key(&fits[b])).then(a.cmp(&b)));
        let mut ranks = vec![0; fits.len()];
        for (r, &i) in order.iter().enumerate() {
            ranks[i] = r + 1;
        }
        ranks
    };
    let by_aic = rank_by(&|f| f.1.aic);
    let by_bic = rank_by(&|f| f.1.bic);
    let by_holdout = rank_by(&|f| f.2.filter(|h| !h.is_nan()).unwrap_or(f64::INFINITY));
    let mut rows: Vec<RankedModel> = fits
        .iter()
        .enumerate()
        .map(|(i, &(model, fit, holdout_rmse))| RankedModel {
            model: model.to_string(),
            p: fit.p,
            n: fit.n,
            rss: fit.rss,
            rmse: (fit.rss / fit.n as f64).sqrt(),
            aic: fit.aic,
            delta_aic: fit.aic - min_aic,
            akaike_weight: weights[i] / total,
            bic: fit.bic,
            delta_bic: fit.bic - min_bic,
            holdout_rmse,
            rank_aic: by_aic[i],
            rank_bic: by_bic[i],
            rank_holdout: holdout_rmse.map(|_| by_holdout[i]),
            converged: fit.converged,
        })
        .collect();
    rows.sort_by_key(|r| r.rank_aic);
    rows
}

/// `stats` re-exported for the intervals' users.
#[must_use]
pub fn t_quantile_95(dof: usize) -> f64 {
    stats::t_quantile(0.975, dof as f64)
}
