//! The self-contained report page: inline SVG figures, tables, no external resources.

use std::fmt::Write as _;

use rover_scenarios::RunSummary;

use crate::Claim;
use crate::soil::{SOIL_SECTION, SoilSweep, climb_limit, degrees, max_sinkage_mm};

pub(crate) struct FigureEntry<'a> {
    pub name: &'a str,
    pub caption: &'a str,
    pub svg: String,
}

pub(crate) fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// What the soil section shows: its figures and claims, the sand trap's runs (soil model,
/// then rigid ground) and the soil slope sweeps.
pub(crate) struct SoilSection<'a> {
    pub figures: &'a [FigureEntry<'a>],
    pub claims: &'a [Claim],
    pub sand_trap: &'a [RunSummary],
    /// The sand trap's patch in words.
    pub sand_trap_patch: &'a str,
    pub sweeps: &'a [SoilSweep],
    pub rigid: &'a [(f64, RunSummary)],
    /// The soil sweep's step (deg) and the number of slips of the wheel curves.
    pub sweep_step_deg: f64,
    pub curve_points: usize,
}

fn claims_table(html: &mut String, claims: &[&Claim]) {
    html.push_str("<table><tr><th>section</th><th>claim</th><th>our result</th><th>verdict</th></tr>\n");
    for c in claims {
        let word = c.verdict.word();
        let _ = writeln!(
            html,
            "<tr class=\"{word}\"><td>{}</td><td>{}</td><td>{}</td><td>{word}</td></tr>",
            c.section,
            escape(c.claim),
            escape(&c.ours)
        );
    }
    html.push_str("</table>\n");
}

pub(crate) fn figure(html: &mut String, f: &FigureEntry<'_>) {
    let _ = writeln!(
        html,
        "<figure id=\"{0}\">{1}<figcaption>{2} (<a href=\"figures/{0}.png\">PNG</a>, <a href=\"figures/{0}.svg\">SVG</a>)</figcaption></figure>",
        f.name,
        strip_prolog(&f.svg),
        escape(f.caption)
    );
}

/// A number for tables, `-` when not a number.
pub(crate) fn number(value: f64, decimals: usize) -> String {
    if value.is_finite() { format!("{value:.decimals$}") } else { "-".into() }
}

fn soil_section(html: &mut String, soil: &SoilSection<'_>, quick: bool) {
    html.push_str("<h2>Soil (beyond the paper)</h2>\n");
    html.push_str("<p>The paper's questions asked of the soil model (<code>--friction soil</code>: terramechanics of a rigid wheel on deformable soil, <code>docs/soils.md</code> of the repository; <code>rover soil --list</code> gives the catalogue and its sources): one wheel of the reference rover on each soil of the catalogue, the steepest slope the rover climbs on each (<code>rover run soil-slope-sweep --friction soil</code>, run once per soil laid as <code>environment.soil.ground</code>), and the <code>sand-trap</code> traverse across a soft patch beside the same mission on rigid ground. Every number below comes from these runs; their files are in <code>sand-trap/</code> and <code>soil-slope-sweep/</code> beside this file.</p>\n");
    if quick {
        let _ = writeln!(
            html,
            "<p><b>Quick run:</b> the soil slope sweep used {} degree steps and the wheel curves {} slips.</p>",
            soil.sweep_step_deg, soil.curve_points
        );
    }
    let claims: Vec<&Claim> = soil.claims.iter().collect();
    claims_table(html, &claims);
    for f in soil.figures {
        figure(html, f);
    }
    let _ = writeln!(html, "<h3>Sand trap: {}</h3>", escape(soil.sand_trap_patch));
    html.push_str("<table><tr><th>run</th><th>completed</th><th>time (s)</th><th>waypoints</th><th>energy (J)</th><th>largest sinkage (mm)</th><th>mean slip straight</th><th>largest cross-track (m)</th><th>failure</th></tr>\n");
    for s in soil.sand_trap {
        let ground = if s.soil.is_some() { "soil model (the patch)" } else { "rigid ground" };
        let _ = writeln!(
            html,
            "<tr><td>{} / {}: {ground}</td><td>{}</td><td>{:.2}</td><td>{}/{}</td><td>{:.1}</td><td>{}</td><td>{:.4}</td><td>{:.3}</td><td>{}</td></tr>",
            escape(&s.scenario),
            escape(&s.friction),
            if s.completed { "yes" } else { "<b>no</b>" },
            s.sim_time_s,
            s.waypoints_reached,
            s.waypoints_total,
            s.supply_energy_j,
            number(max_sinkage_mm(s), 2),
            s.mean_slip_straight,
            s.max_cross_track_m,
            escape(s.failure.as_deref().unwrap_or("")),
        );
    }
    html.push_str("</table>\n<h3>Slope limit per soil</h3>\n");
    html.push_str("<p>The steepest slope up to which every run of the sweep reached its last waypoint, the first slope that did not (and why), and the slope a single wheel's drawbar pull allows at its share of the weight (slips up to 95 %, the immobilisation threshold).</p>\n");
    html.push_str("<table><tr><th>ground</th><th>climbs up to</th><th>first failure</th><th>why</th><th>single wheel allows</th><th>largest sinkage at the steepest climb (mm)</th><th>energy at the steepest climb (J)</th></tr>\n");
    let mut row = |label: &str, rows: &[(f64, RunSummary)], limit: Option<String>| {
        let (climbs, failed) = climb_limit(rows);
        let steepest = climbs.map(|(_, s)| s);
        let _ = writeln!(
            html,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(label),
            degrees(climbs.map(|c| c.0)),
            degrees(failed.map(|f| f.0)),
            escape(failed.and_then(|f| f.1.failure.as_deref()).unwrap_or("")),
            limit.unwrap_or_else(|| "-".into()),
            steepest.map_or_else(|| "-".into(), |s| number(max_sinkage_mm(s), 2)),
            steepest.map_or_else(|| "-".into(), |s| number(s.supply_energy_j, 1)),
        );
    };
    for sweep in soil.sweeps {
        let limit = sweep
            .tractive_limit_deg
            .map_or_else(|| "no slope (no positive pull on the level)".into(), |d| format!("{d:.1} deg"));
        row(&sweep.soil, &sweep.rows, Some(limit));
    }
    row("rigid ground (slip model)", soil.rigid, None);
    html.push_str("</table>\n<h3>Soil slope sweep runs</h3>\n<table>");
    html.push_str(HEADER);
    for sweep in soil.sweeps {
        for (slope, s) in &sweep.rows {
            summary_row(html, &format!("{} {slope} deg", sweep.soil), s);
        }
    }
    for (slope, s) in soil.rigid {
        summary_row(html, &format!("rigid {slope} deg"), s);
    }
    html.push_str("</table>\n");
}

pub(crate) const HEADER: &str = "<tr><th>run</th><th>friction</th><th>completed</th><th>time (s)</th><th>waypoints</th><th>max cross-track (m)</th><th>max sideslip (deg)</th><th>slip turning</th><th>slip straight</th><th>energy (J)</th><th>rhs evaluations</th><th>failure</th></tr>\n";

fn summary_row(html: &mut String, label: &str, s: &RunSummary) {
    let waypoints =
        if s.waypoints_total > 0 { format!("{}/{}", s.waypoints_reached, s.waypoints_total) } else { "-".into() };
    let _ = writeln!(
        html,
        "<tr><td>{}</td><td>{}</td><td>{}</td><td>{:.2}</td><td>{waypoints}</td><td>{:.3}</td><td>{:.1}</td><td>{:.4}</td><td>{:.4}</td><td>{:.1}</td><td>{}</td><td>{}</td></tr>",
        escape(label),
        escape(&s.friction),
        if s.completed { "yes" } else { "<b>no</b>" },
        s.sim_time_s,
        s.max_cross_track_m,
        s.max_sideslip_deg,
        s.mean_slip_turning,
        s.mean_slip_straight,
        s.supply_energy_j,
        s.rhs_evals,
        escape(s.failure.as_deref().unwrap_or("")),
    );
}

pub(crate) fn report(
    figures: &[FigureEntry<'_>],
    runs: &[RunSummary],
    sweep_slip: &[(f64, RunSummary)],
    sweep_torque: &[(f64, RunSummary)],
    claims: &[Claim],
    soil: &SoilSection<'_>,
    quick: bool,
) -> String {
    let mut html = String::with_capacity(4 << 20);
    html.push_str(&page_head("Friction modelling with slip: reproduced results"));
    html.push_str("<h1>Friction modelling with slip for planetary exploration rovers: results reproduced</h1>\n");
    html.push_str("<p>Every scenario of the paper's section IV on the reference Lynxmotion rover, with the slip model and the torque model. Time series and summaries are in the folders beside this file; the model and its choices are documented in <code>docs/model.md</code> of the repository. A last section asks the same questions of the soil model, beyond the paper.</p>\n");
    if quick {
        html.push_str("<p><b>Quick run:</b> the slope sweep used 10 degree steps.</p>\n");
    }
    html.push_str("<h2>The paper's claims</h2>\n");
    let paper: Vec<&Claim> = claims.iter().filter(|c| c.section != SOIL_SECTION).collect();
    claims_table(&mut html, &paper);
    html.push_str("<h2>Figures</h2>\n");
    for f in figures {
        figure(&mut html, f);
    }
    let header = HEADER;
    html.push_str("<h2>Runs</h2>\n<table>");
    html.push_str(header);
    for s in runs {
        summary_row(&mut html, &s.scenario, s);
    }
    html.push_str("</table>\n<h2>Slope sweep</h2>\n<table>");
    html.push_str(header);
    for (slope, s) in sweep_slip.iter().chain(sweep_torque) {
        summary_row(&mut html, &format!("{slope} deg"), s);
    }
    html.push_str("</table>\n");
    soil_section(&mut html, soil, quick);
    html.push_str("</body></html>\n");
    html
}

/// The page's head and style, shared by every report page.
pub(crate) fn page_head(title: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title>\n<style>\nbody{{font-family:sans-serif;max-width:1250px;margin:2em auto;padding:0 1em;color:#222}}\ntable{{border-collapse:collapse;margin:1em 0;font-size:0.9em}}td,th{{border:1px solid #bbb;padding:0.25em 0.5em;text-align:left}}th{{background:#eee}}\nfigure{{margin:2em 0}}figure svg{{max-width:100%;height:auto}}figcaption{{font-style:italic}}\n.agrees{{background:#e3f4e3}}.partly{{background:#fff4d6}}.differs{{background:#fbe0e0}}\n</style></head><body>\n",
        escape(title)
    )
}

/// Inline SVG must not carry an XML declaration.
fn strip_prolog(svg: &str) -> &str {
    match svg.find("<svg") {
        Some(i) => &svg[i..],
        None => svg,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Claim, Verdict};

    #[test]
    fn the_page_is_self_contained_and_escaped() {
        // Opened straight from disk, the page must not need any other file or the network.
        let figure = FigureEntry {
            name: "f",
            caption: "a < b & c",
            svg: "<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"></svg>".into(),
        };
        let claim = Claim { section: "IV-A", claim: "x > y", ours: "\"quoted\"".into(), verdict: Verdict::Partly };
        let soil = SoilSection {
            figures: &[],
            claims: &[],
            sand_trap: &[],
            sand_trap_patch: "a < patch",
            sweeps: &[],
            rigid: &[],
            sweep_step_deg: 10.0,
            curve_points: 3,
        };
        let html = report(&[figure], &[], &[], &[], &[claim], &soil, true);
        assert!(html.contains("Sand trap: a &lt; patch"));
        assert!(html.contains("<figure id=\"f\"><svg"), "the XML prolog is stripped for inline SVG");
        assert!(html.contains("a &lt; b &amp; c") && html.contains("x &gt; y") && html.contains("&quot;quoted&quot;"));
        assert!(html.contains("class=\"partly\""));
        for external in ["<script", "<link", "src=\"http", "@import", "url("] {
            assert!(!html.contains(external), "{external}");
        }
    }
}
