//! The page of a Monte Carlo study (`report.html` beside `samples.csv` and
//! `aggregate.json`): the probability of success with its interval, the metrics' quantiles,
//! the sensitivity of every metric to every varied field, histograms, and each metric
//! against the field that matters most for it. Written from the rows and the aggregate
//! alone, so that `rover merge` writes the same bytes as the unsharded run.

use std::fmt::Write as _;
use std::path::Path;

use rover_plot::{Figure, Panel, Rgb, Series};
use rover_scenarios::monte_carlo::aggregate::{Aggregate, METRICS, Metric};
use rover_scenarios::monte_carlo::{SampleRow, Study};

use crate::html::{FigureEntry, escape, figure, page_head};
use crate::{ReportError, io, save_figures, write_atomic};

/// Writes `dir/report.html` and `dir/figures/mc_{histograms,influence}.{png,svg}`.
///
/// # Errors
/// Plot and I/O errors.
pub fn write_study_page(
    dir: &Path,
    study: &Study,
    rows: &[SampleRow],
    aggregate: &Aggregate,
) -> Result<(), ReportError> {
    let figures_dir = dir.join("figures");
    std::fs::create_dir_all(&figures_dir).map_err(|e| io(&figures_dir, e))?;
    let metrics: Vec<Metric> =
        METRICS.iter().copied().filter(|m| aggregate.metrics.iter().any(|s| s.name == m.name)).collect();
    let list = [
        (
            "mc_histograms",
            "Histograms of the metrics over every run (all runs, and those that completed)".to_string(),
            histograms(rows, &metrics),
        ),
        (
            "mc_influence",
            "Each metric against the varied field that matters most for it (completed runs and the others)".to_string(),
            influence(study, rows, aggregate, &metrics),
        ),
    ];
    let entries = save_figures(&figures_dir, &list)?;
    let html = page(study, aggregate, &entries);
    write_atomic(&dir.join("report.html"), html.as_bytes())
}

/// Bins of a histogram of `n` values: the square-root rule, between 5 and 40.
fn bins(n: usize) -> usize {
    ((n as f64).sqrt().ceil() as usize).clamp(5, 40)
}

/// A histogram as a step outline over `[low, high]`.
fn histogram(name: &str, values: &[f64], low: f64, high: f64, count: usize) -> Series {
    let width = if high > low { (high - low) / count as f64 } else { 1.0 };
    let mut heights = vec![0.0; count];
    for &v in values {
        let bin = (((v - low) / width) as usize).min(count - 1);
        heights[bin] += 1.0;
    }
    let (mut xs, mut ys) = (vec![low], vec![0.0]);
    for (k, h) in heights.iter().enumerate() {
        let left = low + k as f64 * width;
        xs.extend([left, left + width]);
        ys.extend([*h, *h]);
    }
    xs.push(low + count as f64 * width);
    ys.push(0.0);
    Series::line(name, xs, ys)
}

/// A figure of `panels` panels, three to a row.
fn panel_grid(panels: usize, title: &str) -> Figure {
    let rows = panels.div_ceil(3).max(1);
    Figure::new(1200, 360 * rows as u32).grid(rows, 3).title(title)
}

fn histograms(rows: &[SampleRow], metrics: &[Metric]) -> Figure {
    let shown: Vec<&Metric> = metrics.iter().filter(|m| m.name != "success").collect();
    let mut figure = panel_grid(shown.len(), "Distribution of each metric over the runs");
    for metric in shown {
        let all: Vec<f64> = rows.iter().filter_map(|r| (metric.of)(&r.summary)).filter(|v| v.is_finite()).collect();
        let done: Vec<f64> = rows
            .iter()
            .filter(|r| r.summary.completed)
            .filter_map(|r| (metric.of)(&r.summary))
            .filter(|v| v.is_finite())
            .collect();
        let low = all.iter().copied().fold(f64::INFINITY, f64::min);
        let high = all.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let mut panel =
            Panel::new().title(metric.name).x_label(format!("{} ({})", metric.name, metric.unit)).y_label("runs");
        if low.is_finite() && high.is_finite() {
            let (low, high) = if high > low { (low, high) } else { (low - 0.5, high + 0.5) };
            let count = bins(all.len());
            panel = panel.series(histogram("all runs", &all, low, high, count).color(Rgb::GREY)).series(histogram(
                "completed",
                &done,
                low,
                high,
                count,
            ));
        }
        figure = figure.panel(panel);
    }
    figure
}

fn influence(study: &Study, rows: &[SampleRow], aggregate: &Aggregate, metrics: &[Metric]) -> Figure {
    let labels = study.labels();
    let shown: Vec<(&Metric, usize, String)> = metrics
        .iter()
        .filter_map(|m| {
            let top = aggregate.most_influential.iter().find(|i| i.metric == m.name)?;
            let j = labels.iter().position(|l| *l == top.parameter)?;
            Some((m, j, format!("{} = {:.3}", top.measure, top.value)))
        })
        .collect();
    let mut figure = panel_grid(shown.len(), "Each metric against its most influential field");
    for (metric, j, measure) in shown {
        let points = |completed: bool| -> (Vec<f64>, Vec<f64>) {
            rows.iter()
                .filter(|r| r.summary.completed == completed)
                .filter_map(|r| (metric.of)(&r.summary).map(|y| (r.values[j], y)))
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .unzip()
        };
        let (xd, yd) = points(true);
        let (xf, yf) = points(false);
        let mut panel = Panel::new()
            .title(format!("{} ({measure})", metric.name))
            .x_label(labels[j].to_string())
            .y_label(format!("{} ({})", metric.name, metric.unit));
        if !xd.is_empty() {
            panel = panel.series(Series::scatter("completed", xd, yd));
        }
        if !xf.is_empty() {
            panel = panel.series(Series::scatter("not completed", xf, yf).color(Rgb::GREY));
        }
        figure = figure.panel(panel);
    }
    figure
}

/// A number for the tables, `-` for none.
fn cell(value: Option<f64>) -> String {
    value.map_or_else(|| "-".into(), |v| format!("{v:.4}"))
}

fn page(study: &Study, a: &Aggregate, figures: &[FigureEntry<'_>]) -> String {
    let kind = if study.is_grid() { "Grid study" } else { "Monte Carlo study" };
    let mut html = page_head(&format!("{kind}: {}", a.scenario));
    let _ = writeln!(html, "<h1>{kind}: {} ({} model)</h1>", escape(&a.scenario), escape(&a.friction));
    let design = match (a.design.as_str(), a.seed) {
        ("grid", _) => "every point of a grid".to_string(),
        ("sobol", Some(seed)) => format!("Sobol sampling (Saltelli's scheme) on {} base rows, seed {seed}", a.samples),
        ("latin-hypercube", Some(seed)) => format!("Latin-hypercube sampling, seed {seed}"),
        (other, seed) => format!("{other} sampling, seed {}", seed.map_or("-".into(), |s| s.to_string())),
    };
    let _ = writeln!(
        html,
        "<p>{} runs of <code>{}</code> ({}): {design}. Each run's values and summary are in <code>{}</code>, these numbers in <code>aggregate.json</code> (scenario hash <code>{}</code>); the method is in <code>docs/monte-carlo.md</code> of the repository.</p>",
        a.runs,
        escape(&a.scenario),
        escape(&study.base().description),
        study.table_name(),
        escape(&a.scenario_hash)
    );
    let what = if study.is_grid() { "values" } else { "distribution" };
    let _ = writeln!(html, "<h2>Varied fields</h2>\n<table><tr><th>key path</th><th>{what}</th></tr>");
    for (path, description) in study.field_descriptions() {
        let _ = writeln!(html, "<tr><td><code>{}</code></td><td>{}</td></tr>", escape(path), escape(description));
    }
    html.push_str("</table>\n<h2>Success</h2>\n");
    let s = &a.success;
    let share = match s.interval {
        Some([low, high]) => format!("probability {:.4}, 95 % Wilson interval [{low:.4}, {high:.4}]", s.probability),
        None => format!("{:.1} % of the grid's points", 100.0 * s.probability),
    };
    let _ = writeln!(html, "<p><b>{} of {} runs completed</b>: {share}.</p>", s.completed, s.runs);
    html.push_str("<h2>Metrics</h2>\n<table><tr><th>metric</th><th>unit</th><th>runs</th><th>5 %</th><th>50 %</th><th>95 %</th><th>completed runs</th><th>5 %</th><th>50 %</th><th>95 %</th></tr>\n");
    for m in &a.metrics {
        let _ = writeln!(
            html,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&m.name),
            escape(&m.unit),
            m.all.n,
            cell(m.all.p05),
            cell(m.all.p50),
            cell(m.all.p95),
            m.completed.n,
            cell(m.completed.p05),
            cell(m.completed.p50),
            cell(m.completed.p95)
        );
    }
    html.push_str("</table>\n<h2>Sensitivity: Spearman rank correlation</h2>\n<table><tr><th>field</th>");
    let metric_names: Vec<&str> = {
        let mut names: Vec<&str> = Vec::new();
        for c in &a.spearman {
            if !names.contains(&c.metric.as_str()) {
                names.push(&c.metric);
            }
        }
        names
    };
    for name in &metric_names {
        let _ = write!(html, "<th>{}</th>", escape(name));
    }
    html.push_str("</tr>\n");
    for label in &a.varied {
        let _ = write!(html, "<tr><td><code>{}</code></td>", escape(label));
        for name in &metric_names {
            let rho = a.spearman.iter().find(|c| &c.parameter == label && c.metric == *name).and_then(|c| c.rho);
            let _ = write!(html, "<td>{}</td>", cell(rho));
        }
        html.push_str("</tr>\n");
    }
    html.push_str("</table>\n");
    if let Some(sobol) = &a.sobol {
        html.push_str("<h2>Sensitivity: Sobol indices</h2>\n<p>First-order (Saltelli et al. 2010) and total (Jansen 1999) indices, with 95 % bootstrap intervals over the base rows.</p>\n<table><tr><th>metric</th><th>field</th><th>first order</th><th>interval</th><th>total</th><th>interval</th></tr>\n");
        for e in sobol {
            let _ = writeln!(
                html,
                "<tr><td>{}</td><td><code>{}</code></td><td>{:.4}</td><td>[{:.4}, {:.4}]</td><td>{:.4}</td><td>[{:.4}, {:.4}]</td></tr>",
                escape(&e.metric),
                escape(&e.parameter),
                e.first,
                e.first_interval[0],
                e.first_interval[1],
                e.total,
                e.total_interval[0],
                e.total_interval[1]
            );
        }
        html.push_str("</table>\n");
    }
    html.push_str(
        "<h2>Most influential field per metric</h2>\n<table><tr><th>metric</th><th>field</th><th>measure</th></tr>\n",
    );
    for i in &a.most_influential {
        let _ = writeln!(
            html,
            "<tr><td>{}</td><td><code>{}</code></td><td>{} = {:.4}</td></tr>",
            escape(&i.metric),
            escape(&i.parameter),
            escape(&i.measure),
            i.value
        );
    }
    html.push_str("</table>\n<h2>Figures</h2>\n");
    for f in figures {
        figure(&mut html, f);
    }
    html.push_str("</body></html>\n");
    html
}
