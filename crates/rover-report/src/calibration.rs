//! The page of a calibration (`report.html` beside `estimates.json`): the data against the
//! fitted model(s), the residuals, the estimates with their intervals, the correlation
//! matrix, the ranking of the models and every warning of the fit.

use std::fmt::Write as _;
use std::path::Path;

use rover_calibrate::soil_fit::{SOIL_CHANNELS, predict_soil};
use rover_calibrate::{Fit, LogFit, RankedModel, SoilFit, TyreFit, WheelTable, tyre_fit::predict};
use rover_plot::{Figure, Panel, Series, palette};

use crate::html::{escape, figure, number, page_head};
use crate::{ReportError, io, save_figures, write_atomic};

/// Writes `dir/report.html` and `dir/figures/calibration_{fit,residuals}.{png,svg}` for tyre
/// models fitted to a single-wheel table (`ranking` when several were compared).
///
/// # Errors
/// Plot and I/O errors.
pub fn write_wheel_table_page(
    dir: &Path,
    table: &WheelTable,
    fits: &[TyreFit],
    ranking: Option<&[RankedModel]>,
) -> Result<(), ReportError> {
    let figures_dir = dir.join("figures");
    std::fs::create_dir_all(&figures_dir).map_err(|e| io(&figures_dir, e))?;
    let list = [
        (
            "calibration_fit",
            "Drawbar pull over load against slip: the tests and each fitted model at the tests' mean load".to_string(),
            curves(table, fits),
        ),
        (
            "calibration_residuals",
            "Residuals (measured minus modelled coefficient) against slip, one panel per model".to_string(),
            residuals(table, fits),
        ),
    ];
    let entries = save_figures(&figures_dir, &list)?;
    let mut html = page_head("Calibration: tyre models from a single-wheel table");
    let _ = writeln!(
        html,
        "<h1>Calibration from a single-wheel table</h1>\n<p>Data: <code>{}</code>, {} tests{}. Method: bounded Levenberg-Marquardt from a Latin-hypercube multi-start; standard errors from <i>s</i><sup>2</sup> (<i>J</i><sup>T</sup><i>J</i>)<sup>-1</sup>, 95 % intervals with Student's t (docs/calibration.md).</p>",
        escape(&table.file),
        table.tests.len(),
        if table.has_lateral { " with lateral forces" } else { "" }
    );
    if let Some(ranking) = ranking {
        ranking_table(&mut html, ranking);
    }
    for f in fits {
        let _ = writeln!(html, "<h2>{}</h2>", escape(&f.spec.model));
        estimates_table(&mut html, &f.fit);
        if let Some(rmse) = f.holdout_rmse {
            let _ = writeln!(html, "<p>Held-out RMS error: {} ({} residuals).</p>", number(rmse, 4), f.holdout_n);
        }
    }
    for entry in &entries {
        figure(&mut html, entry);
    }
    html.push_str("</body></html>\n");
    write_atomic(&dir.join("report.html"), html.as_bytes())
}

/// The estimates, the fit's figures of merit, its warnings and the correlation matrix.
/// The measured channels' table: name, count, sigma, where the sigma came from, RMS residual.
fn channels_table<'a>(html: &mut String, channels: impl Iterator<Item = (&'a str, usize, f64, bool, f64)>) {
    html.push_str(
        "<table><tr><th>channel</th><th>values</th><th>sigma</th><th>sigma from</th><th>RMS residual</th></tr>\n",
    );
    for (name, n, sigma, given, rms) in channels {
        let _ = writeln!(
            html,
            "<tr><td><code>{}</code></td><td>{n}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(name),
            sci(sigma),
            if given { "--sigma" } else { "the residuals" },
            sci(rms)
        );
    }
    html.push_str("</table>\n");
}

pub(crate) fn estimates_table(html: &mut String, fit: &Fit) {
    let _ = writeln!(
        html,
        "<p>{} residuals, {} parameters; RSS {}, residual sd {}, AIC {}, BIC {}; {} after {} iterations ({} evaluations over {} starts).</p>",
        fit.n,
        fit.p,
        sci(fit.rss),
        fit.residual_sd.map_or("-".into(), sci),
        number(fit.aic, 2),
        number(fit.bic, 2),
        if fit.converged {
            "converged".to_string()
        } else {
            format!("<b>not converged</b> ({})", escape(&fit.termination))
        },
        fit.iterations,
        fit.evaluations,
        fit.starts.len()
    );
    html.push_str(
        "<table><tr><th>parameter</th><th>estimate</th><th>std. error</th><th>95 % interval</th><th>bounds</th></tr>\n",
    );
    for e in &fit.parameters {
        let interval = match (e.low95, e.high95) {
            (Some(l), Some(h)) => format!("[{}, {}]", sci(l), sci(h)),
            _ => "-".into(),
        };
        let _ = writeln!(
            html,
            "<tr><td><code>{}</code></td><td>{}{}</td><td>{}</td><td>{interval}</td><td>[{}, {}]</td></tr>",
            escape(&e.name),
            sci(e.estimate),
            if e.at_bound { " (at bound)" } else { "" },
            e.std_error.map_or("-".into(), sci),
            sci(e.bounds[0]),
            sci(e.bounds[1])
        );
    }
    html.push_str("</table>\n");
    if fit.p > 1 {
        html.push_str("<table><tr><th>correlation</th>");
        for e in &fit.parameters {
            let _ = write!(html, "<th><code>{}</code></th>", escape(&e.name));
        }
        html.push_str("</tr>\n");
        for (e, row) in fit.parameters.iter().zip(&fit.correlation) {
            let _ = write!(html, "<tr><th><code>{}</code></th>", escape(&e.name));
            for c in row {
                let _ = write!(html, "<td>{}</td>", c.map_or("-".into(), |c| format!("{c:.3}")));
            }
            html.push_str("</tr>\n");
        }
        html.push_str("</table>\n");
    }
    if !fit.warnings.is_empty() {
        html.push_str("<ul>\n");
        for w in &fit.warnings {
            let _ = writeln!(html, "<li><b>warning:</b> {}</li>", escape(w));
        }
        html.push_str("</ul>\n");
    }
}

fn ranking_table(html: &mut String, ranking: &[RankedModel]) {
    html.push_str("<h2>Ranking</h2>\n<p>Sorted by AIC; the Akaike weight is the model's share of exp(-&Delta;AIC/2).</p>\n<table><tr><th>model</th><th>p</th><th>RMS error</th><th>AIC</th><th>&Delta;AIC</th><th>weight</th><th>BIC</th><th>&Delta;BIC</th><th>held-out RMS</th><th>ranks (AIC, BIC, held out)</th><th>converged</th></tr>\n");
    for r in ranking {
        let _ = writeln!(
            html,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}, {}, {}</td><td>{}</td></tr>",
            escape(&r.model),
            r.p,
            number(r.rmse, 4),
            number(r.aic, 2),
            number(r.delta_aic, 2),
            number(r.akaike_weight, 3),
            number(r.bic, 2),
            number(r.delta_bic, 2),
            r.holdout_rmse.map_or("-".into(), |h| number(h, 4)),
            r.rank_aic,
            r.rank_bic,
            r.rank_holdout.map_or("-".into(), |k| k.to_string()),
            if r.converged { "yes" } else { "no" }
        );
    }
    html.push_str("</table>\n");
}

/// A number in four significant digits.
pub(crate) fn sci(value: f64) -> String {
    if !value.is_finite() {
        return "-".into();
    }
    if value == 0.0 || (1e-3..1e5).contains(&value.abs()) {
        let digits = if value == 0.0 { 0 } else { (3 - value.abs().log10().floor() as i32).max(0) as usize };
        format!("{value:.digits$}")
    } else {
        format!("{value:.3e}")
    }
}

fn curves(table: &WheelTable, fits: &[TyreFit]) -> Figure {
    let slips: Vec<f64> = table.tests.iter().map(|t| t.slip).collect();
    let mus: Vec<f64> = table.tests.iter().map(|t| t.mu_x()).collect();
    let load = table.tests.iter().map(|t| t.load_n).sum::<f64>() / table.tests.len().max(1) as f64;
    let low = slips.iter().copied().fold(f64::INFINITY, f64::min);
    let high = slips.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut panel = Panel::new()
        .title("Longitudinal coefficient")
        .x_label("slip s")
        .y_label("drawbar pull / load")
        .series(Series::scatter("measured", slips, mus).color(rover_plot::Rgb::GREY));
    for (k, f) in fits.iter().enumerate() {
        if let Ok((_, tyre, k_y)) = f.spec.build(&f.fit.values()) {
            let xs: Vec<f64> = (0..=200).map(|i| low + (high - low) * f64::from(i) / 200.0).collect();
            let ys: Vec<f64> = xs.iter().map(|&s| predict(tyre.as_ref(), k_y, s, 0.0, load)[0]).collect();
            panel = panel.series(Series::line(f.spec.model.clone(), xs, ys).color(palette(k)));
        }
    }
    Figure::new(900, 560).panel(panel)
}

fn residuals(table: &WheelTable, fits: &[TyreFit]) -> Figure {
    let rows = fits.len().div_ceil(3).max(1);
    let cols = fits.len().clamp(1, 3);
    let mut figure = Figure::new(400 * cols as u32, 320 * rows as u32).grid(rows, cols).title("Residuals");
    let n = table.tests.len();
    for (k, f) in fits.iter().enumerate() {
        let xs: Vec<f64> = table.tests.iter().map(|t| t.slip).collect();
        let ys: Vec<f64> = f.fit.residuals.iter().take(n).copied().collect();
        let mut panel = Panel::new()
            .title(f.spec.model.clone())
            .x_label("slip s")
            .y_label("measured - model")
            .series(Series::scatter("longitudinal", xs, ys).color(palette(k)));
        if f.fit.residuals.len() > n {
            let lateral: Vec<f64> =
                table.tests.iter().filter(|t| t.lateral_force_n.is_some()).map(|t| t.slip).collect();
            let ys: Vec<f64> = f.fit.residuals[n..].to_vec();
            panel = panel.series(Series::scatter("lateral", lateral, ys).color(palette(k + 1)));
        }
        figure = figure.panel(panel);
    }
    figure
}

/// Writes `dir/report.html` and `dir/figures/calibration_{channels,residuals}.{png,svg}` for
/// scenario fields fitted to a drive log.
///
/// # Errors
/// Plot and I/O errors.
pub fn write_log_page(dir: &Path, fitted: &LogFit) -> Result<(), ReportError> {
    let figures_dir = dir.join("figures");
    std::fs::create_dir_all(&figures_dir).map_err(|e| io(&figures_dir, e))?;
    let log = &fitted.log;
    let grid = |title: &str| {
        let count = log.channels.len();
        let rows = count.div_ceil(3).max(1);
        let cols = count.clamp(1, 3);
        Figure::new(420 * cols as u32, 320 * rows as u32).grid(rows, cols).title(title)
    };
    let mut channels = grid("Measured channels and the simulation at the estimates");
    let mut residual = grid("Residuals, measured minus simulated");
    for (k, (c, sim)) in log.channels.iter().zip(&fitted.simulated.values).enumerate() {
        let times: Vec<f64> = c.values.iter().map(|&(row, _)| log.times[row]).collect();
        let measured: Vec<f64> = c.values.iter().map(|v| v.1).collect();
        let simulated: Vec<f64> = c.values.iter().map(|&(row, _)| sim[row]).collect();
        let r: Vec<f64> = measured.iter().zip(&simulated).map(|(m, s)| m - s).collect();
        channels = channels.panel(
            Panel::new()
                .title(c.name.clone())
                .x_label("t (s)")
                .y_label(c.name.clone())
                .series(Series::scatter("measured", times.clone(), measured).color(rover_plot::Rgb::GREY))
                .series(Series::line("simulated", times.clone(), simulated).color(palette(k))),
        );
        residual = residual.panel(
            Panel::new()
                .title(format!("{} (sigma {})", c.name, sci(c.sigma)))
                .x_label("t (s)")
                .y_label("residual")
                .series(Series::scatter("residual", times, r).color(palette(k))),
        );
    }
    let list = [
        ("calibration_channels", "Each measured channel against the simulation at the estimates".to_string(), channels),
        ("calibration_residuals", "Residuals of each channel against time".to_string(), residual),
    ];
    let entries = save_figures(&figures_dir, &list)?;
    let mut html = page_head("Calibration: scenario fields from a drive log");
    let _ = writeln!(
        html,
        "<h1>Calibration from a drive log</h1>\n<p>Data: <code>{}</code>, {} rows; the logged voltages replayed (zero-order hold) through the scenario's simulation. Method: bounded Levenberg-Marquardt from a Latin-hypercube multi-start; standard errors from <i>s</i><sup>2</sup> (<i>J</i><sup>T</sup><i>J</i>)<sup>-1</sup>, 95 % intervals with Student's t (docs/calibration.md). The fitted scenario is <a href=\"fitted_scenario.toml\">fitted_scenario.toml</a>.</p>",
        escape(&log.file),
        log.times.len()
    );
    estimates_table(&mut html, &fitted.fit);
    channels_table(
        &mut html,
        fitted.channels.iter().map(|c| (c.name.as_str(), c.n, c.sigma, c.sigma_given, c.rms_residual)),
    );
    if let Some(failure) = &fitted.simulated.failure {
        let _ = writeln!(html, "<p><b>warning:</b> the replay at the estimates stopped early: {}</p>", escape(failure));
    }
    for entry in &entries {
        figure(&mut html, entry);
    }
    html.push_str("</body></html>\n");
    write_atomic(&dir.join("report.html"), html.as_bytes())
}

/// Writes `dir/report.html` and `dir/figures/calibration_{soil,residuals}.{png,svg}` for a
/// soil fitted to a single-wheel table.
///
/// # Errors
/// Plot and I/O errors.
pub fn write_soil_page(dir: &Path, table: &WheelTable, fitted: &SoilFit) -> Result<(), ReportError> {
    let figures_dir = dir.join("figures");
    std::fs::create_dir_all(&figures_dir).map_err(|e| io(&figures_dir, e))?;
    let contact = fitted.spec.contact(&fitted.fit.values()).ok();
    let predictions: Vec<[f64; 4]> = match &contact {
        Some(c) => table.tests.iter().map(|t| predict_soil(c, t)).collect(),
        None => vec![[f64::NAN; 4]; table.tests.len()],
    };
    let measured = |t: &rover_calibrate::WheelTest, k: usize| match k {
        0 => Some(t.drawbar_pull_n),
        1 => t.lateral_force_n,
        2 => t.torque_nm,
        _ => t.sinkage_m,
    };
    let shown: Vec<usize> = (0..4).filter(|&k| table.tests.iter().any(|t| measured(t, k).is_some())).collect();
    let cols = shown.len().clamp(1, 3);
    let rows = shown.len().div_ceil(3).max(1);
    let mut curves =
        Figure::new(420 * cols as u32, 320 * rows as u32).grid(rows, cols).title("Measured and fitted, per test");
    let mut residual =
        Figure::new(420 * cols as u32, 320 * rows as u32).grid(rows, cols).title("Residuals, measured minus model");
    for (j, &k) in shown.iter().enumerate() {
        let name = SOIL_CHANNELS[k];
        let points: Vec<(f64, f64, f64)> = table
            .tests
            .iter()
            .zip(&predictions)
            .filter_map(|(t, p)| measured(t, k).map(|m| (t.slip, m, p[k])))
            .collect();
        let xs: Vec<f64> = points.iter().map(|p| p.0).collect();
        curves = curves.panel(
            Panel::new()
                .title(name)
                .x_label("slip s")
                .y_label(name)
                .series(
                    Series::scatter("measured", xs.clone(), points.iter().map(|p| p.1)).color(rover_plot::Rgb::GREY),
                )
                .series(Series::scatter("model", xs.clone(), points.iter().map(|p| p.2)).color(palette(j))),
        );
        residual = residual.panel(
            Panel::new()
                .title(name)
                .x_label("slip s")
                .y_label("residual")
                .series(Series::scatter("residual", xs, points.iter().map(|p| p.1 - p.2)).color(palette(j))),
        );
    }
    let list = [
        (
            "calibration_soil",
            "Each measured channel and the fitted soil's prediction at the test's load and slip".to_string(),
            curves,
        ),
        ("calibration_residuals", "Residuals against slip".to_string(), residual),
    ];
    let entries = save_figures(&figures_dir, &list)?;
    let mut html = page_head("Calibration: a soil from a single-wheel table");
    let _ = writeln!(
        html,
        "<h1>Calibration of a soil from a single-wheel table</h1>\n<p>Data: <code>{}</code>, {} tests; start: the catalogue soil <code>{}</code>; wheel r = {} m, b = {} m. Each test's forces and sinkage from the rigid-wheel terramechanics at its measured load and slip (docs/soils.md); bounded Levenberg-Marquardt, errors from <i>s</i><sup>2</sup> (<i>J</i><sup>T</sup><i>J</i>)<sup>-1</sup> (docs/calibration.md).</p>",
        escape(&table.file),
        table.tests.len(),
        escape(&fitted.spec.soil),
        fitted.spec.wheel.radius,
        fitted.spec.wheel.width
    );
    estimates_table(&mut html, &fitted.fit);
    channels_table(
        &mut html,
        fitted.channels.iter().map(|c| (c.name.as_str(), c.n, c.sigma, c.sigma_given, c.rms_residual)),
    );
    for entry in &entries {
        figure(&mut html, entry);
    }
    html.push_str("</body></html>\n");
    write_atomic(&dir.join("report.html"), html.as_bytes())
}
