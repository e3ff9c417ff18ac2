//! What a study's samples say together (`aggregate.json`): the probability of success with
//! its Wilson interval, quantiles of the metrics, and which varied field matters most
//! (Spearman rank correlation; Sobol indices for Sobol designs).

use serde::{Deserialize, Serialize};

use rover_uncertainty::{
    Matrix, Role, Sampling, quantiles as sample_quantiles, sobol_indices, spearman as rank_correlation, wilson,
};

use super::{SampleRow, Study};
use crate::run::RunSummary;

/// Confidence of every interval.
pub const CONFIDENCE: f64 = 0.95;
/// The quantiles reported for each metric.
pub const QUANTILES: [f64; 3] = [0.05, 0.5, 0.95];

/// A metric of one run.
#[derive(Debug, Clone, Copy)]
pub struct Metric {
    /// Column name in `samples.csv` and key in `aggregate.json`.
    pub name: &'static str,
    /// Unit.
    pub unit: &'static str,
    /// Its value for a run (None where the run has no such value, e.g. sinkage on rigid ground).
    pub of: fn(&RunSummary) -> Option<f64>,
}

/// The metrics every study reports; `success` (1 for a completed run, 0 otherwise) is first,
/// so that the sensitivity of success to each field is ranked too.
pub const METRICS: [Metric; 8] = [
    Metric { name: "success", unit: "1", of: |s| Some(if s.completed { 1.0 } else { 0.0 }) },
    Metric { name: "time_s", unit: "s", of: |s| Some(s.sim_time_s) },
    Metric { name: "supply_energy_j", unit: "J", of: |s| Some(s.supply_energy_j) },
    Metric { name: "max_cross_track_m", unit: "m", of: |s| Some(s.max_cross_track_m) },
    Metric { name: "max_sideslip_deg", unit: "deg", of: |s| Some(s.max_sideslip_deg) },
    Metric { name: "mean_slip_turning", unit: "1", of: |s| Some(s.mean_slip_turning) },
    Metric { name: "mean_slip_straight", unit: "1", of: |s| Some(s.mean_slip_straight) },
    Metric { name: "max_sinkage_m", unit: "m", of: |s| s.soil.as_ref().map(|soil| soil.max_sinkage_m) },
];

/// `aggregate.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Aggregate {
    /// Scenario name.
    pub scenario: String,
    /// Friction model.
    pub friction: String,
    /// SHA-256 of the scenario and friction model (as in the part files).
    pub scenario_hash: String,
    /// The design: `random`, `latin-hypercube`, `sobol` or `grid`.
    pub design: String,
    /// Its seed (sampled studies).
    pub seed: Option<u64>,
    /// `[monte_carlo] samples` (base rows for Sobol sampling; a grid's points).
    pub samples: usize,
    /// Runs made.
    pub runs: usize,
    /// The varied fields' key paths.
    pub varied: Vec<String>,
    /// How many runs completed, and the probability with its interval.
    pub success: Success,
    /// Quantiles of each metric, over all runs and over completed runs.
    pub metrics: Vec<MetricSummary>,
    /// Spearman rank correlation of every varied field with every metric.
    pub spearman: Vec<Correlation>,
    /// Sobol first-order and total indices (Sobol sampling only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sobol: Option<Vec<SobolEntry>>,
    /// Per metric, the field with the largest |Spearman rho| (Sobol designs: total index).
    pub most_influential: Vec<Influence>,
}

/// Completed runs and the probability of completing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Success {
    /// Completed runs.
    pub completed: usize,
    /// All runs.
    pub runs: usize,
    /// `completed / runs`.
    pub probability: f64,
    /// Wilson score interval at [`CONFIDENCE`] (sampled studies; none for a grid).
    pub interval: Option<[f64; 2]>,
}

/// Quantiles of one metric.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MetricSummary {
    /// Metric name.
    pub name: String,
    /// Unit.
    pub unit: String,
    /// Over every run that has the metric.
    pub all: Quantiles,
    /// Over completed runs only.
    pub completed: Quantiles,
}

/// The 5, 50 and 95 % quantiles (Hyndman and Fan's type 7) of `n` values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Quantiles {
    /// Values.
    pub n: usize,
    /// 5 %.
    pub p05: Option<f64>,
    /// 50 %.
    pub p50: Option<f64>,
    /// 95 %.
    pub p95: Option<f64>,
}

/// Spearman's rho of a field and a metric (None: constant, or fewer than 3 runs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Correlation {
    /// Key path.
    pub parameter: String,
    /// Metric.
    pub metric: String,
    /// Rank correlation.
    pub rho: Option<f64>,
}

/// Sobol indices of a field for a metric, with bootstrap intervals.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SobolEntry {
    /// Key path.
    pub parameter: String,
    /// Metric.
    pub metric: String,
    /// First-order index (Saltelli 2010).
    pub first: f64,
    /// Its bootstrap interval.
    pub first_interval: [f64; 2],
    /// Total index (Jansen 1999).
    pub total: f64,
    /// Its bootstrap interval.
    pub total_interval: [f64; 2],
}

/// The field that matters most for a metric.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Influence {
    /// Metric.
    pub metric: String,
    /// Key path.
    pub parameter: String,
    /// `spearman` (the largest |rho|) or `sobol-total` (the largest total index).
    pub measure: String,
    /// The measure's value (rho with its sign).
    pub value: f64,
}

/// The metrics of `rows`' runs: those of [`METRICS`] that at least one run has.
#[must_use]
pub fn metrics_of(rows: &[SampleRow]) -> Vec<Metric> {
    METRICS.iter().copied().filter(|m| rows.iter().any(|r| (m.of)(&r.summary).is_some())).collect()
}

/// The aggregate of a complete study (`rows` sorted by sample, one per run).
#[must_use]
pub fn aggregate(study: &Study, rows: &[SampleRow]) -> Aggregate {
    let labels: Vec<String> = study.labels().iter().map(ToString::to_string).collect();
    let completed = rows.iter().filter(|r| r.summary.completed).count();
    // A grid's share of completed points is no estimate of a probability: no interval.
    let interval =
        if study.is_grid() { None } else { wilson(completed, rows.len(), CONFIDENCE).map(|i| [i.low, i.high]) };
    let metrics = metrics_of(rows);
    let column = |metric: &Metric, only_completed: bool| -> Vec<f64> {
        rows.iter().filter(|r| !only_completed || r.summary.completed).filter_map(|r| (metric.of)(&r.summary)).collect()
    };
    let quantiles = |values: &[f64]| {
        let q = sample_quantiles(values, &QUANTILES);
        Quantiles { n: values.len(), p05: q[0], p50: q[1], p95: q[2] }
    };
    let summaries = metrics
        .iter()
        .filter(|m| m.name != "success")
        .map(|m| MetricSummary {
            name: m.name.into(),
            unit: m.unit.into(),
            all: quantiles(&column(m, false)),
            completed: quantiles(&column(m, true)),
        })
        .collect();
    let mut spearman = Vec::new();
    for (j, label) in labels.iter().enumerate() {
        for metric in &metrics {
            let (x, y): (Vec<f64>, Vec<f64>) =
                rows.iter().filter_map(|r| (metric.of)(&r.summary).map(|y| (r.values[j], y))).unzip();
            let rho = rank_correlation(&x, &y).filter(|r| r.is_finite());
            spearman.push(Correlation { parameter: label.clone(), metric: metric.name.into(), rho });
        }
    }
    let sobol = (study.sampling() == Some(Sampling::Sobol)).then(|| sobol_table(study, rows, &labels, &metrics));
    let most_influential = influence(&metrics, &labels, &spearman, sobol.as_deref());
    Aggregate {
        scenario: study.base().name.clone(),
        friction: study.kind().name().into(),
        scenario_hash: study.hash().into(),
        design: study.design_name().into(),
        seed: study.monte_carlo().map(|c| c.seed),
        samples: study.monte_carlo().map_or(rows.len(), |c| c.samples),
        runs: rows.len(),
        varied: labels,
        success: Success {
            completed,
            runs: rows.len(),
            probability: if rows.is_empty() { 0.0 } else { completed as f64 / rows.len() as f64 },
            interval,
        },
        metrics: summaries,
        spearman,
        sobol,
        most_influential,
    }
}

/// Sobol indices from the A, B and AB_k runs of each base row.
fn sobol_table(study: &Study, rows: &[SampleRow], labels: &[String], metrics: &[Metric]) -> Vec<SobolEntry> {
    let Some(config) = study.monte_carlo() else { return Vec::new() };
    let base = config.samples;
    let dims = labels.len();
    let mut table = Vec::new();
    for metric in metrics {
        let mut y_a = vec![f64::NAN; base];
        let mut y_b = vec![f64::NAN; base];
        let mut y_ab = vec![vec![f64::NAN; base]; dims];
        for r in rows {
            let y = (metric.of)(&r.summary).unwrap_or(f64::NAN);
            if let Role::Saltelli { row, matrix } = study.role(r.sample) {
                match matrix {
                    Matrix::A => y_a[row] = y,
                    Matrix::B => y_b[row] = y,
                    Matrix::Ab(k) => y_ab[k][row] = y,
                }
            }
        }
        let complete = y_a.iter().chain(&y_b).chain(y_ab.iter().flatten()).all(|y| y.is_finite());
        let seed = config.seed ^ 0x5b0b_0115;
        let indices =
            if complete { sobol_indices(&y_a, &y_b, &y_ab, config.bootstrap, CONFIDENCE, seed) } else { None };
        // A metric that does not vary (or is missing in a run) has no indices.
        for (label, index) in labels.iter().zip(indices.into_iter().flatten()) {
            let finite = [index.first, index.total].iter().all(|v| v.is_finite());
            if finite {
                table.push(SobolEntry {
                    parameter: label.clone(),
                    metric: metric.name.into(),
                    first: index.first,
                    first_interval: [index.first_interval.low, index.first_interval.high],
                    total: index.total,
                    total_interval: [index.total_interval.low, index.total_interval.high],
                });
            }
        }
    }
    table
}

/// The most influential field per metric: by Sobol total index where there is one, else |rho|.
fn influence(
    metrics: &[Metric],
    labels: &[String],
    spearman: &[Correlation],
    sobol: Option<&[SobolEntry]>,
) -> Vec<Influence> {
    let mut out = Vec::new();
    for metric in metrics {
        let by_sobol = sobol.and_then(|table| {
            table
                .iter()
                .filter(|e| e.metric == metric.name)
                .max_by(|a, b| a.total.total_cmp(&b.total))
                .map(|e| (e.parameter.clone(), "sobol-total", e.total))
        });
        let by_rank = || {
            spearman
                .iter()
                .filter(|c| c.metric == metric.name)
                .filter_map(|c| c.rho.map(|rho| (c, rho)))
                .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
                .map(|(c, rho)| (c.parameter.clone(), "spearman", rho))
        };
        if let Some((parameter, measure, value)) = by_sobol.or_else(by_rank)
            && labels.contains(&parameter)
        {
            out.push(Influence { metric: metric.name.into(), parameter, measure: measure.into(), value });
        }
    }
    out
}
