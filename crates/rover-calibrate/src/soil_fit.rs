//! A soil's parameters from a single-wheel table: each test's drawbar pull (and its lateral
//! force, torque and sinkage where the table has them) against the terramechanics of one
//! rigid wheel, [`WheelOnSoil::under_load`] at the test's measured load, slip and skid angle
//! (Bekker or Reece pressure, Wong-Reece stress distribution, Janosi-Hanamoto shear;
//! docs/soils.md).
//!
//! The channels are in different units (N, N m, m), so each is weighted by its noise
//! standard deviation: given (`--sigma drawbar_pull_n=0.5`), or estimated in two stages as
//! for drive logs (first the spread of its measured values, then the RMS of that fit's
//! residuals on it).

use rover_terramechanics::{ContactKinematics, PressureSinkage, SOIL_KEYS, SoilParams, SoilWheel, WheelOnSoil, named};
use serde::{Deserialize, Serialize};

use crate::CalibrateError;
use crate::fit::{Fit, FitOptions, Parameter, Residuals, fit};
use crate::wheel_table::{WheelTable, WheelTest};

/// The measured channels a soil fit can use, in the order of the residuals.
pub const SOIL_CHANNELS: [&str; 4] = ["drawbar_pull_n", "lateral_force_n", "torque_nm", "sinkage_m"];

/// Default bounds of the fitted soil parameters, by pressure law: the sinkage exponent,
/// the frictional modulus, cohesion, friction angle and shear modulus.
#[must_use]
pub fn default_soil_bounds(pressure: PressureSinkage) -> &'static [(&'static str, f64, f64)] {
    match pressure {
        PressureSinkage::Bekker => {
            &[("n", 0.4, 2.0), ("k_phi", 1e4, 5e7), ("c", 0.0, 10_000.0), ("phi", 15.0, 50.0), ("k", 0.002, 0.08)]
        }
        PressureSinkage::Reece => &[
            ("n", 0.4, 2.0),
            ("k_phi_prime", 10.0, 5000.0),
            ("c", 0.0, 10_000.0),
            ("phi", 15.0, 50.0),
            ("k", 0.002, 0.08),
        ],
    }
}

/// What to fit: the catalogue soil, the values held, the free parameters, the wheel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SoilFitSpec {
    /// The catalogue soil the fit starts from.
    pub soil: String,
    /// Its parameters with the held values written in (the free ones at their initial values).
    pub base: SoilParams,
    /// The free parameters.
    pub free: Vec<Parameter>,
    /// The tested wheel.
    pub wheel: SoilWheel,
    /// Gravity (m/s^2), for the bulldozing.
    pub gravity: f64,
}

impl SoilFitSpec {
    /// The soil `soil` of the catalogue with `fixed` values written in, and `free` (or, if
    /// empty, the default parameters of its pressure law) fitted.
    ///
    /// # Errors
    /// An unknown soil or key, bounds not increasing or outside the parameter's range, a
    /// held value out of range, a wheel out of range.
    pub fn new(
        soil: &str,
        free: &[(String, f64, f64)],
        fixed: &[(String, f64)],
        wheel: SoilWheel,
        gravity: f64,
    ) -> Result<Self, CalibrateError> {
        let entry = named(soil).map_err(|e| CalibrateError::invalid("--soil", e.to_string()))?;
        let mut base = entry.params;
        for (key, value) in fixed {
            base.set(key, *value).map_err(|e| CalibrateError::invalid(format!("--fix {key}"), e))?;
        }
        base.validate().map_err(|e| CalibrateError::invalid("--fix", format!("{soil}: {e}")))?;
        wheel.validate().map_err(|e| CalibrateError::invalid("--radius", e.to_string()))?;
        let chosen: Vec<(String, f64, f64)> = if free.is_empty() {
            default_soil_bounds(base.pressure).iter().map(|&(k, l, h)| (k.to_string(), l, h)).collect()
        } else {
            free.to_vec()
        };
        let mut parameters = Vec::with_capacity(chosen.len());
        for (key, low, high) in chosen {
            if fixed.iter().any(|(k, _)| *k == key) {
                return Err(CalibrateError::invalid(format!("--fix {key}"), "also given with --free"));
            }
            if !SOIL_KEYS.iter().any(|(k, _)| *k == key) {
                let keys: Vec<&str> = SOIL_KEYS.iter().map(|(k, _)| *k).collect();
                return Err(CalibrateError::invalid(
                    format!("--free {key}"),
                    format!("unknown soil parameter `{key}`; the keys are {}", keys.join(", ")),
                ));
            }
            if !(low.is_finite() && high.is_finite() && low < high) {
                return Err(CalibrateError::invalid(
                    format!("--free {key}"),
                    format!("the bounds must be finite with LOW < HIGH, got {low}:{high}"),
                ));
            }
            for value in [low, high] {
                let mut probe = base;
                probe.set(&key, value).map_err(|e| CalibrateError::invalid(format!("--free {key}"), e))?;
                probe.validate().map_err(|e| {
                    CalibrateError::invalid(
                        format!("--free {key}"),
                        format!("the bound {value} is outside the valid range: {e}"),
                    )
                })?;
            }
            let initial = Some(value_of(&base, &key)).filter(|v| (low..=high).contains(v));
            parameters.push(Parameter { name: key, low, high, initial });
        }
        Ok(Self { soil: soil.into(), base, free: parameters, wheel, gravity })
    }

    /// The soil at `values` of the free parameters.
    ///
    /// # Errors
    /// The soil's refusal of the values.
    pub fn soil_at(&self, values: &[f64]) -> Result<SoilParams, String> {
        let mut soil = self.base;
        for (p, &v) in self.free.iter().zip(values) {
            soil.set(&p.name, v)?;
        }
        soil.validate().map_err(|e| e.to_string())?;
        Ok(soil)
    }

    /// The wheel on the soil at `values`.
    ///
    /// # Errors
    /// As [`SoilFitSpec::soil_at`], and the contact's refusal.
    pub fn contact(&self, values: &[f64]) -> Result<WheelOnSoil, String> {
        WheelOnSoil::new(self.soil_at(values)?, self.wheel, self.gravity).map_err(|e| e.to_string())
    }
}

/// The value of soil key `key` (one of [`SOIL_KEYS`]).
fn value_of(soil: &SoilParams, key: &str) -> f64 {
    match key {
        "n" => soil.n,
        "n1" => soil.n1,
        "k_c" => soil.k_c,
        "k_phi" => soil.k_phi,
        "k_c_prime" => soil.k_c_prime,
        "k_phi_prime" => soil.k_phi_prime,
        "c" => soil.c,
        "phi" => soil.phi,
        "k" => soil.k,
        "k_y" => soil.lateral_modulus(),
        "density" => soil.density,
        "a0" => soil.a0,
        "a1" => soil.a1,
        _ => soil.rear_ratio,
    }
}

/// The channels `[drawbar pull, lateral force, torque, sinkage]` the model gives a test.
#[must_use]
pub fn predict_soil(contact: &WheelOnSoil, test: &WheelTest) -> [f64; 4] {
    let kinematics = ContactKinematics::from_skid_angle(test.slip, test.skid_angle_deg.to_radians());
    let loaded = contact.under_load(test.load_n, &kinematics);
    [loaded.forces.drawbar_pull, loaded.forces.lateral, loaded.forces.torque, loaded.sinkage]
}

fn measured(test: &WheelTest, channel: usize) -> Option<f64> {
    match channel {
        0 => Some(test.drawbar_pull_n),
        1 => test.lateral_force_n,
        2 => test.torque_nm,
        _ => test.sinkage_m,
    }
}

/// A channel's weight in a soil fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SoilChannel {
    /// Its column.
    pub name: String,
    /// Measured values used.
    pub n: usize,
    /// Its noise standard deviation.
    pub sigma: f64,
    /// Given, or estimated from the residuals.
    pub sigma_given: bool,
    /// RMS of its unweighted residuals at the estimate.
    pub rms_residual: f64,
}

/// The residuals of a table under a [`SoilFitSpec`].
struct SoilResiduals<'a> {
    spec: &'a SoilFitSpec,
    table: &'a WheelTable,
    /// `(channel, sigma)` of the channels used.
    channels: Vec<(usize, f64)>,
    len: usize,
}

impl Residuals for SoilResiduals<'_> {
    fn len(&self) -> usize {
        self.len
    }

    fn evaluate(&self, theta: &[f64], out: &mut [f64]) -> Result<(), String> {
        let contact = self.spec.contact(theta)?;
        let predictions: Vec<[f64; 4]> = self.table.tests.iter().map(|t| predict_soil(&contact, t)).collect();
        let mut k = 0;
        for &(channel, sigma) in &self.channels {
            for (test, predicted) in self.table.tests.iter().zip(&predictions) {
                if let Some(m) = measured(test, channel) {
                    out[k] = (m - predicted[channel]) / sigma;
                    k += 1;
                }
            }
        }
        Ok(())
    }
}

/// A fitted soil.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SoilFit {
    /// What was fitted.
    pub spec: SoilFitSpec,
    /// The fit.
    pub fit: Fit,
    /// The soil at the estimates.
    pub soil: SoilParams,
    /// The channels and their weights.
    pub channels: Vec<SoilChannel>,
}

/// Fits `spec` to `table`, with the sigmas of `given` (`(channel, sigma)`) and the others
/// estimated in two stages.
///
/// # Errors
/// A `--sigma` channel the table does not have; the soil's refusal of the estimate.
pub fn fit_soil(
    spec: &SoilFitSpec,
    table: &WheelTable,
    given: &[(String, f64)],
    options: &FitOptions,
) -> Result<SoilFit, CalibrateError> {
    let present: Vec<usize> =
        (0..SOIL_CHANNELS.len()).filter(|&c| table.tests.iter().any(|t| measured(t, c).is_some())).collect();
    for (name, _) in given {
        if !present.iter().any(|&c| SOIL_CHANNELS[c] == name) {
            return Err(CalibrateError::invalid(
                format!("--sigma {name}"),
                format!(
                    "{} has no values in a column `{name}` (a soil fit uses {})",
                    table.file,
                    SOIL_CHANNELS.join(", ")
                ),
            ));
        }
    }
    let values_of = |c: usize| -> Vec<f64> { table.tests.iter().filter_map(|t| measured(t, c)).collect() };
    let mut channels: Vec<(usize, f64, bool)> = present
        .iter()
        .map(|&c| match given.iter().find(|(n, _)| n == SOIL_CHANNELS[c]) {
            Some(&(_, sigma)) => (c, sigma, true),
            None => {
                let v = values_of(c);
                let mean = v.iter().sum::<f64>() / v.len() as f64;
                let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64).sqrt();
                (c, if sd > 0.0 { sd } else { mean.abs().max(1e-3) }, false)
            }
        })
        .collect();
    let len: usize = present.iter().map(|&c| values_of(c).len()).sum();
    let problem = |channels: &[(usize, f64, bool)]| SoilResiduals {
        spec,
        table,
        channels: channels.iter().map(|&(c, s, _)| (c, s)).collect(),
        len,
    };
    let first = fit(&problem(&channels), &spec.free, options);
    let raw = |values: &[f64]| -> Result<Vec<Vec<f64>>, CalibrateError> {
        let contact = spec.contact(values).map_err(|m| CalibrateError::invalid("--soil", m))?;
        let predictions: Vec<[f64; 4]> = table.tests.iter().map(|t| predict_soil(&contact, t)).collect();
        Ok(present
            .iter()
            .map(|&c| {
                table.tests.iter().zip(&predictions).filter_map(|(t, p)| measured(t, c).map(|m| m - p[c])).collect()
            })
            .collect())
    };
    let result = if channels.iter().any(|c| !c.2) {
        let residuals = raw(&first.values())?;
        let p = spec.free.len() as f64;
        let correction = if len as f64 > p { (len as f64 / (len as f64 - p)).sqrt() } else { 1.0 };
        for (channel, r) in channels.iter_mut().zip(&residuals) {
            if !channel.2 {
                let rms = (r.iter().map(|x| x * x).sum::<f64>() / r.len() as f64).sqrt() * correction;
                if rms > 0.0 {
                    channel.1 = rms;
                }
            }
        }
        let mut parameters = spec.free.clone();
        for (q, v) in parameters.iter_mut().zip(first.values()) {
            q.initial = Some(v);
        }
        let mut second = fit(&problem(&channels), &parameters, &FitOptions { starts: 1, ..*options });
        second.evaluations += first.evaluations;
        second
    } else {
        first
    };
    let soil = spec.soil_at(&result.values()).map_err(|m| CalibrateError::invalid("--soil", m))?;
    let residuals = raw(&result.values())?;
    let channels = channels
        .iter()
        .zip(&residuals)
        .map(|(&(c, sigma, given), r)| SoilChannel {
            name: SOIL_CHANNELS[c].into(),
            n: r.len(),
            sigma,
            sigma_given: given,
            rms_residual: (r.iter().map(|x| x * x).sum::<f64>() / r.len().max(1) as f64).sqrt(),
        })
        .collect();
    Ok(SoilFit { spec: spec.clone(), fit: result, soil, channels })
}
