//! The paper's results, reproduced: every scenario of section IV with both friction
//! models, the figures (Figs. 5, 7, 8, 9, 10 and the slope sweep) as PNG and SVG, and one
//! self-contained `report.html` with the figures, every run's summary and the paper's
//! claims set beside our measurements. A section beyond the paper puts the soil model to
//! the same questions: one wheel on each soil of the catalogue, the steepest slope climbed
//! on each, and a traverse across a soft patch.
//!
//! ```no_run
//! use rover_report::{run_paper, NoProgress, PaperOptions};
//!
//! let results = run_paper(std::path::Path::new("out"), &PaperOptions::default(), &NoProgress)?;
//! for claim in &results.claims {
//!     println!("{}: {} -> {}", claim.section, claim.claim, claim.ours);
//! }
//! # Ok::<(), rover_report::ReportError>(())
//! ```

pub mod calibration;
mod compare;
pub mod curves;
mod error;
pub mod figures;
mod html;
pub mod monte_carlo;
mod record;
pub mod soil;
mod validation;

use std::path::{Path, PathBuf};

use rover_friction::TyreModel;
use rover_scenarios::monte_carlo::files::{StudyOptions, StudyOutcome, merge, run_study, write_results};
use rover_scenarios::monte_carlo::shard::Shard;
use rover_scenarios::monte_carlo::{SampleRow, Study};
use rover_scenarios::{
    Format, FrictionKind, RunSummary, SLOPE_PATH, Scenario, ScenarioError, SweepAxis, builtin, run_observed_to_dir,
};

pub use compare::{Comparison, run_compare};
pub use error::ReportError;
pub use record::Recording;
pub use soil::SoilSweep;
pub use validation::{Claim, Verdict};

/// Settings of the paper job.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PaperOptions {
    /// A quick check: sweep the slope in 10 degree steps instead of 1 degree, the soil
    /// slope sweep in 10 instead of 5, and draw the wheel-on-soil curves at 37 slips
    /// instead of 181.
    pub quick: bool,
    /// Replace results already in the output directory.
    pub force: bool,
    /// Continue an interrupted job in the same directory, keeping the runs it finished.
    pub resume: bool,
}

/// Told about each finished piece of work, for progress display.
pub trait Progress: Sync {
    /// The total number of steps, once known.
    fn start(&self, _total: u64) {}
    /// One step done.
    fn advance(&self, _what: &str) {}
}

/// Progress that shows nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoProgress;

impl Progress for NoProgress {}

/// Everything the paper job produced.
#[derive(Debug, Clone)]
pub struct PaperResults {
    /// Summaries of the single runs, in order.
    pub runs: Vec<RunSummary>,
    /// Slope sweep of the slip model: (slope in degrees, summary).
    pub sweep_slip: Vec<(f64, RunSummary)>,
    /// Slope sweep of the torque model.
    pub sweep_torque: Vec<(f64, RunSummary)>,
    /// The sand trap: the soil model's run, then the slip model's (rigid ground).
    pub sand_trap: Vec<RunSummary>,
    /// The soil slope sweep with the soil model, once per soil of the catalogue laid as ground.
    pub soil_sweeps: Vec<SoilSweep>,
    /// The soil slope sweep's mission on rigid ground with the slip model.
    pub soil_sweep_rigid: Vec<(f64, RunSummary)>,
    /// The paper's claims and our results, then the soil section's (section
    /// [`soil::SOIL_SECTION`]).
    pub claims: Vec<Claim>,
}

const SINGLE: [&str; 3] = ["straight-line", "serpentine-2d", "serpentine-3d"];

/// The sand trap's models: the soil model, then the slip model (rigid ground everywhere).
const SAND_TRAP_KINDS: [FrictionKind; 2] = [FrictionKind::Soil, FrictionKind::Slip];

/// Where the soil slope sweep on rigid ground goes, under `soil-slope-sweep/`.
const RIGID: &str = "rigid";

/// Where the slip model's sweep under the paper's own formulation goes.
const PAPER_FORMULATION_SWEEP: &str = "slope-sweep-paper-formulation";

/// `scenario` with the paper's own formulation of the slip model: slip normalised by
/// `max(|u_wc|, |r omega|)` (equations 8 and 9), the chassis-alone balance and no standstill
/// state (the velocity floor's damper).
fn with_papers_formulation(scenario: &Scenario) -> Scenario {
    let mut paper = scenario.clone();
    paper.rover.slip.low_speed.normalisation = rover_friction::SlipNormalisation::Paper;
    paper.rover.slip.load_balance = rover_friction::LoadBalance::Paper;
    paper.rover.slip.low_speed.standstill = rover_friction::Standstill::Damper;
    paper
}

/// The slope axis (`environment.terrain.slope_deg`) of a built-in slope sweep.
fn slope_axis(scenario: &mut Scenario) -> Option<&mut SweepAxis> {
    scenario.sweep.as_mut()?.axis.iter_mut().find(|axis| axis.path == SLOPE_PATH)
}

/// One slope sweep of the paper job, planned: the grid study of its scenario with one model,
/// the folder of its results, and how its progress lines name it.
struct PaperSweep {
    study: Study,
    dir: PathBuf,
    label: String,
}

impl PaperSweep {
    /// Plans the sweep (every point checked).
    fn plan(scenario: &Scenario, kind: FrictionKind, dir: PathBuf, label: String) -> Result<Self, ScenarioError> {
        Ok(Self { study: Study::new(scenario, kind)?, dir, label })
    }

    /// Runs the sweep into its folder and gives each point's (slope, summary), by slope. The
    /// folder holds the grid study's files (`sweep.csv`, `aggregate.json`) and its rows in
    /// `parts/part-1-of-1.json` (the study run as its one shard): with `resume`, a finished
    /// sweep is read back from there instead of run again, and an unfinished one continues
    /// from its journal.
    fn run(&self, resume: bool, progress: &dyn Progress) -> Result<Vec<(f64, RunSummary)>, ReportError> {
        // A slope sweep's one axis is the slope.
        let slope = |values: &[f64]| values.first().copied().unwrap_or(f64::NAN);
        let advance = |sample: usize| {
            progress.advance(&format!("{} / {} deg", self.label, slope(&self.study.values(sample))));
        };
        let whole = Shard::new(1, 1, "the paper's sweeps")?;
        let part = self.dir.join("parts").join(whole.file_name());
        let kept = if resume { self.kept_rows(&part) } else { None };
        let rows = match kept {
            Some(rows) => {
                rows.iter().for_each(|row| advance(row.sample));
                // A job stopped between the part file and the results writes the results now.
                if !(self.dir.join("sweep.csv").is_file() && self.dir.join("aggregate.json").is_file()) {
                    write_results(&self.dir, &self.study, &rows, Format::Csv)?;
                }
                rows
            }
            None => {
                let options =
                    StudyOptions { shard: Some(whole), resume, timeseries: false, format: Format::Csv, done: &advance };
                let (StudyOutcome::Part { rows, .. } | StudyOutcome::Complete { rows, .. }) =
                    run_study(&self.study, &self.dir, &options)?;
                write_results(&self.dir, &self.study, &rows, Format::Csv)?;
                rows
            }
        };
        Ok(rows.into_iter().map(|row| (slope(&row.values), row.summary)).collect())
    }

    /// The rows of this very study (the same scenario, model and points) that the part file
    /// of a finished sweep holds, if it is there and whole.
    fn kept_rows(&self, part: &Path) -> Option<Vec<SampleRow>> {
        if !part.is_file() {
            return None;
        }
        let (study, rows) = merge(&[part.to_path_buf()]).ok()?;
        (study.hash() == self.study.hash()).then_some(rows)
    }
}

/// Runs the paper's scenarios into `out` and writes `out/figures/` and `out/report.html`.
/// With `resume`, the runs an interrupted job finished in `out` are read back, not run again;
/// the files are then the same as an uninterrupted job's.
///
/// # Errors
/// [`ScenarioError::OutputExists`] if `out`
/// already holds results and neither `force` nor `resume` is on; scenario (an interruption
/// among them), figure and I/O errors otherwise.
pub fn run_paper(out: &Path, options: &PaperOptions, progress: &dyn Progress) -> Result<PaperResults, ReportError> {
    let report = out.join("report.html");
    let mut sweep_scenario = builtin("slope-sweep")?;
    let sand_trap = builtin("sand-trap")?;
    let mut soil_sweep = builtin("soil-slope-sweep")?;
    if options.quick {
        for scenario in [&mut sweep_scenario, &mut soil_sweep] {
            if let Some(axis) = slope_axis(scenario) {
                axis.step = Some(10.0);
            }
        }
    }
    let soil_sweep_step_deg = slope_axis(&mut soil_sweep).and_then(|axis| axis.step).unwrap_or(f64::NAN);
    // Validate everything first: bad input writes nothing. Planning a sweep's study checks
    // every one of its points.
    for name in SINGLE {
        for kind in FrictionKind::BOTH {
            rover_scenarios::validate(&builtin(name)?, kind)?;
        }
    }
    for kind in SAND_TRAP_KINDS {
        rover_scenarios::validate(&sand_trap, kind)?;
    }
    let [sweep_slip, sweep_torque] = FrictionKind::BOTH.map(|kind| {
        PaperSweep::plan(
            &sweep_scenario,
            kind,
            out.join("slope-sweep").join(kind.name()),
            format!("slope-sweep / {kind}"),
        )
    });
    let (sweep_slip, sweep_torque) = (sweep_slip?, sweep_torque?);
    // The slip model's sweep again under the paper's own formulation, beside ours.
    let sweep_slip_paper = PaperSweep::plan(
        &with_papers_formulation(&sweep_scenario),
        FrictionKind::Slip,
        out.join(PAPER_FORMULATION_SWEEP).join(FrictionKind::Slip.name()),
        "slope-sweep, paper's formulation / slip".into(),
    )?;
    // The soil sweep once per soil of the catalogue, laid as the ground, and on rigid ground.
    let soil_sweep_dir = out.join(&soil_sweep.name);
    let soil_sweeps = rover_terramechanics::CATALOGUE
        .iter()
        .map(|entry| {
            let mut scenario = soil_sweep.clone();
            scenario.environment.soil.ground = Some(entry.name.to_owned());
            PaperSweep::plan(
                &scenario,
                FrictionKind::Soil,
                soil_sweep_dir.join(entry.name).join(FrictionKind::Soil.name()),
                format!("{} / {} / soil", soil_sweep.name, entry.name),
            )
        })
        .collect::<Result<Vec<_>, ScenarioError>>()?;
    let soil_sweep_rigid = PaperSweep::plan(
        &soil_sweep,
        FrictionKind::Slip,
        soil_sweep_dir.join(RIGID).join(FrictionKind::Slip.name()),
        format!("{} / {RIGID} / slip", soil_sweep.name),
    )?;
    let owned = [
        "straight-line",
        "serpentine-2d",
        "serpentine-3d",
        "slope-sweep",
        PAPER_FORMULATION_SWEEP,
        "sand-trap",
        "soil-slope-sweep",
        "figures",
    ];
    if !options.resume && (report.exists() || owned.iter().any(|d| out.join(d).exists())) {
        if !options.force {
            return Err(ScenarioError::OutputExists { path: out.display().to_string(), resumable: true }.into());
        }
        for dir in owned {
            let path = out.join(dir);
            if path.exists() {
                std::fs::remove_dir_all(&path).map_err(|e| io(&path, e))?;
            }
        }
    }
    rover_scenarios::ensure_output_dir(out)?;
    let sweep_runs: usize = [&sweep_slip, &sweep_torque, &sweep_slip_paper, &soil_sweep_rigid]
        .into_iter()
        .chain(&soil_sweeps)
        .map(|sweep| sweep.study.runs())
        .sum();
    // Each single run, each sweep point, the figures and the report.
    progress.start((SINGLE.len() * 2 + SAND_TRAP_KINDS.len() + sweep_runs + 2) as u64);

    let mut recordings = Vec::new();
    let mut runs = Vec::new();
    for name in SINGLE {
        let scenario = builtin(name)?;
        for kind in FrictionKind::BOTH {
            let (summary, recording) = single_run(&scenario, kind, &out.join(name).join(kind.name()), options.resume)?;
            progress.advance(&format!("{name} / {kind}"));
            recordings.push(recording);
            runs.push(summary);
        }
    }
    let sweep_slip = sweep_slip.run(options.resume, progress)?;
    let sweep_torque = sweep_torque.run(options.resume, progress)?;
    let sweep_slip_paper = sweep_slip_paper.run(options.resume, progress)?;

    // Beyond the paper: the sand trap with the soil model and on rigid ground, and the soil
    // slope sweep on each soil of the catalogue and on rigid ground.
    let mut sand_trap_runs = Vec::new();
    for kind in SAND_TRAP_KINDS {
        let dir = out.join(&sand_trap.name).join(kind.name());
        sand_trap_runs.push(single_run(&sand_trap, kind, &dir, options.resume)?);
        progress.advance(&format!("{} / {kind}", sand_trap.name));
    }
    let soil_sweep_rows =
        soil_sweeps.iter().map(|sweep| sweep.run(options.resume, progress)).collect::<Result<Vec<_>, _>>()?;
    let soil_sweep_rigid = soil_sweep_rigid.run(options.resume, progress)?;
    // One wheel of the rover on each soil: the curves, and the slope its drawbar pull allows.
    let gravity = soil_sweep.environment.gravity;
    let wheel = soil::soil_wheel(&soil_sweep.rover);
    let load = soil::static_wheel_load(&soil_sweep.rover, gravity);
    let catalogue: Vec<(&str, rover_terramechanics::SoilParams)> =
        rover_terramechanics::CATALOGUE.iter().map(|e| (e.name, e.params)).collect();
    let soil_curves = soil::soil_curves(&catalogue, wheel, gravity, load, &soil::curve_slips(options.quick))?;
    let soil_sweeps = catalogue
        .iter()
        .zip(soil_sweep_rows)
        .map(|(&(name, params), rows)| {
            let contact = soil::wheel_on_soil(name, params, wheel, gravity)?;
            Ok(SoilSweep {
                soil: name.to_owned(),
                rows,
                tractive_limit_deg: soil::tractive_slope_limit_deg(&contact, load),
            })
        })
        .collect::<Result<Vec<_>, ScenarioError>>()?;
    let [(sand_soil, sand_soil_recording), (sand_rigid, sand_rigid_recording)] =
        <[(RunSummary, Recording); 2]>::try_from(sand_trap_runs).expect("two sand-trap runs");

    let [line_slip, line_torque, flat_slip, flat_torque, slope_slip, slope_torque] =
        <[Recording; 6]>::try_from(recordings).expect("six runs recorded");
    let serpentine = builtin("serpentine-2d")?;
    let (waypoints, radius) = waypoints_of(&serpentine);
    let figures_dir = out.join("figures");
    std::fs::create_dir_all(&figures_dir).map_err(|e| io(&figures_dir, e))?;
    let tyres: Vec<(String, Box<dyn TyreModel>)> = tyre_models();
    let slips: Vec<f64> = (0..=400).map(|i| f64::from(i) / 400.0).collect();
    let figure_list = [
        (
            "fig5_tyre_models",
            "Friction coefficient against slip, every model of the catalogue at its defaults (the paper's Fig. 5 idea)",
            curves::curves_figure(&tyres, &slips, &rover_friction::TyreConditions::REFERENCE),
        ),
        (
            "fig7_straight_line_wheels",
            "Fig. 7: wheel-centre and tangential velocity per wheel, straight line, slip model (this project's formulation; the paper's reproduces the earlier figure exactly)",
            figures::wheel_velocities("Fig. 7: straight line (Table I voltages), slip model", &line_slip),
        ),
        (
            "fig8_slip_vs_torque",
            "Fig. 8: rover velocity, slip model (this project's formulation) against torque model",
            figures::model_velocities(&line_slip, &line_torque),
        ),
        (
            "fig9_serpentine_wheels",
            "Fig. 9: wheel-centre and tangential velocity per wheel, 2D closed loop, slip model (this project's formulation)",
            figures::wheel_velocities("Fig. 9: 2D closed-loop serpentine, slip model", &flat_slip),
        ),
        (
            "fig10_paths",
            "Fig. 10: the serpentine on the 10 degree slope, and on flat ground (slip model in this project's formulation)",
            figures::fig10_paths([&slope_slip, &slope_torque], [&flat_slip, &flat_torque], &waypoints, radius),
        ),
        (
            "slope_sweep",
            "Slope sweep, both models (slip model in this project's formulation; the next figure sets it beside the paper's)",
            figures::slope_sweep(&sweep_slip, &sweep_torque),
        ),
        (
            "slope_sweep_formulations",
            "Slope sweep of the slip model under this project's formulation (slip normalised by the wheel-centre \
             speed, the wheels' spin in the pitch and roll balance, an elastic contact patch at standstill) and \
             under the paper's (equations 8-9, the chassis-alone balance, the velocity floor's damper)",
            figures::slope_sweep_formulations(&sweep_slip, &sweep_slip_paper),
        ),
    ];
    let soil_waypoints = soil_sweep.input.waypoints_to_draw().0.len();
    let sand_trap_caption = format!(
        "The sand trap ({}, the rest rigid ground): surge speed, mean longitudinal wheel slip, mean sinkage and \
         the energy drawn from the supply (the wheels' power sum V i integrated over the samples) against the \
         distance north, soil model against the slip model on rigid ground",
        soil::patch_words(&sand_trap)
    );
    let soil_figure_list = [
        (
            "soil_wheel_curves",
            "Drawbar pull and sinkage against slip per soil of the catalogue: one wheel of the reference rover \
             (rover_terramechanics::WheelOnSoil::under_load) at its static load m g / 4, straight ahead (the \
             paper's Fig. 5 question asked of soil)"
                .to_owned(),
            soil::soil_curves_figure(&soil_curves, &wheel, load),
        ),
        (
            "soil_slope_sweep",
            format!(
                "The soil slope sweep: the {:.1} m climb straight up each soil of the catalogue with the soil model, \
                 and on rigid ground with the slip model",
                soil_sweep.input.waypoints_to_draw().0.last().map_or(0.0, |w| w.0.hypot(w.1))
            ),
            soil::soil_sweep_figure(&soil_sweeps, &soil_sweep_rigid, soil_waypoints),
        ),
        (
            "sand_trap",
            sand_trap_caption,
            soil::sand_trap_figure(&sand_soil_recording, &sand_rigid_recording, &soil::patch_words(&sand_trap)),
        ),
    ];
    let rendered = save_figures(&figures_dir, &figure_list)?;
    let soil_rendered = save_figures(&figures_dir, &soil_figure_list)?;
    progress.advance("figures");

    let mut claims = validation::claims(&validation::Evidence {
        line_slip: &line_slip,
        line_torque: &line_torque,
        flat_slip: &flat_slip,
        slope_slip: &slope_slip,
        runs: &runs,
        sweep_slip: &sweep_slip,
        sweep_torque: &sweep_torque,
    });
    let soil_claims = soil::claims([&sand_soil, &sand_rigid], &soil_sweeps, soil_sweep_step_deg);
    let sand_trap_patch = soil::patch_words(&sand_trap);
    let sand_trap = vec![sand_soil, sand_rigid];
    let soil_section = html::SoilSection {
        figures: &soil_rendered,
        claims: &soil_claims,
        sand_trap: &sand_trap,
        sand_trap_patch: &sand_trap_patch,
        sweeps: &soil_sweeps,
        rigid: &soil_sweep_rigid,
        sweep_step_deg: soil_sweep_step_deg,
        curve_points: soil_curves.first().map_or(0, |c| c.slips.len()),
    };
    let text = html::report(&rendered, &runs, &sweep_slip, &sweep_torque, &claims, &soil_section, options.quick);
    write_atomic(&report, text.as_bytes())?;
    progress.advance("report");
    claims.extend(soil_claims);
    Ok(PaperResults { runs, sweep_slip, sweep_torque, sand_trap, soil_sweeps, soil_sweep_rigid, claims })
}

/// One run of `scenario` with `kind` into `dir`, recorded; with `resume`, the one an
/// interrupted job finished there, read back.
/// Saves each figure of `list` as PNG and SVG in `dir`, and gives the entries the report
/// embeds.
fn save_figures<'a, C: AsRef<str>>(
    dir: &Path,
    list: &'a [(&'a str, C, rover_plot::Figure)],
) -> Result<Vec<html::FigureEntry<'a>>, ReportError> {
    let mut rendered = Vec::with_capacity(list.len());
    for (name, caption, figure) in list {
        figure.save(dir.join(format!("{name}.png")))?;
        figure.save(dir.join(format!("{name}.svg")))?;
        rendered.push(html::FigureEntry { name, caption: caption.as_ref(), svg: figure.render_svg()? });
    }
    Ok(rendered)
}

fn single_run(
    scenario: &Scenario,
    kind: FrictionKind,
    dir: &Path,
    resume: bool,
) -> Result<(RunSummary, Recording), ReportError> {
    if resume && let Some(kept) = kept_run(dir) {
        return Ok(kept);
    }
    let mut recording = Recording::default();
    Ok((run_observed_to_dir(scenario, kind, dir, &mut recording)?, recording))
}

/// The summary and series of a run that an interrupted job finished in `dir`, if both files
/// are whole (they are written atomically, so a file under its final name is).
fn kept_run(dir: &Path) -> Option<(RunSummary, Recording)> {
    let summary = rover_scenarios::output::finished_run(&dir.join("summary.json"))?;
    let recording = Recording::read_timeseries(&dir.join("timeseries.csv")).ok()?;
    Some((summary, recording))
}

impl PaperResults {
    /// The runs whose outcome is not the one the paper reports for them, each named with
    /// what happened. The paper has the torque model break down on the 10 degree slope
    /// (section IV-C), so that run's goal is to break down; every other single run, and the
    /// slip model's sweep up to 30 degrees, must reach its last waypoint or its end. Beyond
    /// the paper, the sand trap is laid for the rover to get through: both its runs must.
    #[must_use]
    pub fn missed_goals(&self) -> Vec<String> {
        let expected_breakdown = |s: &RunSummary| s.scenario == "serpentine-3d" && s.friction == "torque";
        let mut missed = Vec::new();
        for s in &self.runs {
            if expected_breakdown(s) {
                if s.completed {
                    missed
                        .push(format!("{} / {}: completed, where the paper has it break down", s.scenario, s.friction));
                }
            } else if !s.completed {
                missed.push(format!(
                    "{} / {}: {}",
                    s.scenario,
                    s.friction,
                    s.failure.as_deref().unwrap_or("not completed")
                ));
            }
        }
        for s in self.sand_trap.iter().filter(|s| !s.completed) {
            missed.push(format!(
                "{} / {}: {}",
                s.scenario,
                s.friction,
                s.failure.as_deref().unwrap_or("not completed")
            ));
        }
        for (slope, s) in self.sweep_slip.iter().filter(|(slope, s)| *slope <= SLIP_SWEEP_GOAL_DEG && !s.completed) {
            missed.push(format!(
                "slope-sweep / slip at {slope} deg: {}",
                s.failure.as_deref().unwrap_or("not completed")
            ));
        }
        missed
    }
}

/// The steepest slope up to which the paper has the slip model follow the waypoints (section
/// IV-C, the slope sweep).
const SLIP_SWEEP_GOAL_DEG: f64 = 30.0;

/// Every model of the tyre catalogue at its defaults, for the Fig. 5 figure.
fn tyre_models() -> Vec<(String, Box<dyn TyreModel>)> {
    rover_friction::catalogue()
        .into_iter()
        .filter_map(|info| {
            let spec = rover_friction::TyreSpec::default_for(info.name)?;
            spec.build().ok().map(|model| (info.name.to_string(), model))
        })
        .collect()
}

fn waypoints_of(scenario: &Scenario) -> (Vec<(f64, f64)>, f64) {
    scenario.input.waypoints_to_draw()
}

fn io(path: &Path, source: std::io::Error) -> ReportError {
    ReportError::Io { path: path.display().to_string(), source }
}

/// `bytes` into `path` by a temporary file beside it, synced and renamed into place (removed
/// on failure), as every result file is written.
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ReportError> {
    use std::io::Write as _;
    let mut file = rover_scenarios::output::temporary_beside(path).map_err(|e| io(path, e))?;
    file.write_all(bytes).and_then(|()| file.as_file().sync_all()).map_err(|e| io(path, e))?;
    file.persist(path).map(|_| ()).map_err(|e| io(path, e.error))
}
