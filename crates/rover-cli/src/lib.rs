//! The `rover` command line. One exit-code rule for every command (`rover --help` lists it).
//!
//! The binary is [`main_with`] on an empty registry; a lab's own binary passes its
//! [`Registry`] of tyre models and controllers, which its scenario files then name.

mod calibrate_cmd;
mod calibrate_log;
mod calibrate_log_compare;
mod calibrate_soil;
mod curve_command;
mod discard;
mod fmu_cmd;
mod soil_cmd;
mod study_cmd;
mod tyre_cmd;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use rover_scenarios::registry::Registry;
use rover_scenarios::{
    BUILTIN_NAMES, Format, FrictionKind, RunOutcome, RunSummary, Scenario, ScenarioError, load, locate, results_name,
    to_commented_toml, validate,
};

/// The exit codes, as `rover --help` shows them and `docs/cli.md` explains them.
const EXIT_CODES: &str = "\
Exit codes, the same for every command:
  0    finished: every result written, every run reached its goal
  1    a failure while running or writing (the message says which file)
  2    refused: bad input or an unusable --out; nothing was run or written
  3    finished and every result written, but a run missed its goal (a waypoint or time
       limit not reached, or a breakdown): a result, not a crash; its summary says why
  130  interrupted (Ctrl-C): finished runs kept, the unfinished one removed; --resume continues";

/// Exit code: every result written, but a run missed its goal.
const GOALS_MISSED: u8 = 3;
/// Exit code: interrupted by Ctrl-C (128 + SIGINT, as shells report it).
const INTERRUPTED: u8 = 130;

#[derive(Parser)]
#[command(name = "rover", version, about = "Skid-steer rover simulator with slip-based friction", after_help = EXIT_CODES)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Name the built-in scenarios.
    List,
    /// Print a scenario (built-in name or TOML file) as a complete TOML file.
    Show {
        /// Built-in scenario name or path to a .toml file.
        scenario: String,
    },
    /// Run a scenario and write DIR/NAME/FRICTION/{timeseries.csv,summary.json}, NAME being
    /// the built-in's name or the scenario file's stem; `paper` runs every scenario of the
    /// paper with both models and writes DIR/paper/ with the figures and report.html.
    #[command(after_help = EXIT_CODES)]
    Run {
        /// Built-in scenario name or path to a .toml file.
        scenario: String,
        /// Friction model(s) to run: slip, torque, both, all (both and every registered
        /// model) or a registered model's name.
        #[arg(long, default_value = "both", value_parser = friction_choice)]
        friction: FrictionChoice,
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Print nothing but errors (no progress bar either).
        #[arg(long)]
        quiet: bool,
        /// `paper` only: sweep the slope in 10 degree steps instead of 1, the soil slope sweep
        /// in 10 instead of 5, and fewer slips in the wheel-on-soil curves (a quick check).
        #[arg(long)]
        quick: bool,
        /// Replace results already in the output directory (otherwise they are refused):
        /// deletes DIR/NAME/FRICTION (for `paper`, DIR/paper) first.
        #[arg(long)]
        force: bool,
        /// Continue an interrupted command in the same output directory: the runs it
        /// finished are kept and read back, the rest are run.
        #[arg(long, conflicts_with = "force")]
        resume: bool,
        /// Monte Carlo studies: run only shard K of N (samples i with i % N == K - 1) and
        /// write DIR/NAME/FRICTION/parts/part-K-of-N.json for `rover merge`. Without it, a
        /// Slurm array task's SLURM_ARRAY_TASK_ID, _MIN and _COUNT give the shard.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        /// Monte Carlo studies in a Kubernetes Indexed Job: N shards, this one from
        /// JOB_COMPLETION_INDEX (0-based).
        #[arg(long, value_name = "N", conflicts_with = "shard")]
        shards: Option<usize>,
        /// Monte Carlo studies: also write each run's time series,
        /// DIR/NAME/FRICTION/timeseries/sample_NNNNNN.csv (.parquet).
        #[arg(long)]
        timeseries: bool,
        /// csv, or parquet: time series as timeseries.parquet instead of timeseries.csv, and
        /// the tables (sweep.csv, samples.csv) also as .parquet beside them.
        #[arg(long, default_value = "csv", value_parser = format_choice)]
        format: Format,
    },
    /// Merge the part files of a sharded Monte Carlo study into OUT: exactly the files the
    /// unsharded run writes (samples.csv, aggregate.json, report.html, figures/). Refuses
    /// parts of different studies, duplicates and missing samples, naming them.
    #[command(after_help = EXIT_CODES)]
    Merge {
        /// Folder of the merged results.
        out: PathBuf,
        /// The part files (DIR/parts/part-*.json).
        #[arg(required = true)]
        parts: Vec<PathBuf>,
        /// Replace merged results already in OUT.
        #[arg(long)]
        force: bool,
        /// Print nothing but errors.
        #[arg(long)]
        quiet: bool,
        /// csv, or parquet: the table also as .parquet beside its CSV file.
        #[arg(long, default_value = "csv", value_parser = format_choice)]
        format: Format,
    },
    /// Fit parameters to measurements: a tyre model (--model, --compare) or a soil (--soil)
    /// to a single-wheel table (--wheel-table), or scenario fields to a drive log (--log);
    /// write DIR/estimates.json
    /// (estimates, standard errors, 95 % intervals, correlations, AIC, BIC), the fitted
    /// model, plots and report.html (docs/calibration.md).
    #[command(after_help = calibrate_cmd::AFTER_HELP)]
    Calibrate(calibrate_cmd::CalibrateArgs),
    /// Pack a scenario as an FMI 2.0 (or 3.0) co-simulation FMU: the wheel voltages in; the pose,
    /// the body velocities and each wheel's speed, current, slips and forces out; the
    /// scenario's numeric fields as parameters (docs/fmu.md).
    #[command(after_help = EXIT_CODES)]
    Fmu(fmu_cmd::FmuArgs),
    /// Print (CSV), compare or plot the friction curves of the tyre models.
    Tyre(tyre_cmd::TyreArgs),
    /// Print (CSV) or plot the sinkage, drawbar pull, lateral force and torque of one rigid
    /// wheel on a soil of the catalogue against slip.
    Soil(soil_cmd::SoilArgs),
    /// Run one scenario with several friction models and tyres; write a table (CSV and
    /// Markdown) and overlay figures of the paths and speeds to DIR/compare/NAME/.
    #[command(after_help = EXIT_CODES)]
    Compare {
        /// Built-in scenario name or path to a .toml file.
        scenario: String,
        /// Friction models, comma separated.
        #[arg(long, default_value = "slip,torque")]
        friction: String,
        /// Tyre models for the slip model, comma separated, each MODEL or MODEL:PRESET
        /// (see `rover tyre --list`); default: the scenario's own tyres.
        #[arg(long, default_value = "")]
        tyre: String,
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Replace an earlier comparison of the same scenario.
        #[arg(long)]
        force: bool,
        /// Print nothing but errors.
        #[arg(long)]
        quiet: bool,
    },
}

/// `--friction`: `slip`, `torque`, `both` (those two), `all` (those and every registered
/// model) or a registered model's name.
#[derive(Clone, Debug)]
struct FrictionChoice {
    name: String,
    kinds: Vec<FrictionKind>,
}

impl FrictionChoice {
    /// The name on the command line.
    fn name(&self) -> &str {
        &self.name
    }

    fn kinds(&self) -> &[FrictionKind] {
        &self.kinds
    }
}

/// Parses `--format`.
fn format_choice(name: &str) -> Result<Format, String> {
    Format::from_name(name).ok_or_else(|| "give csv or parquet".to_string())
}

/// Parses `--friction` (the registry is installed before the arguments are parsed).
fn friction_choice(name: &str) -> Result<FrictionChoice, String> {
    let kinds = match name {
        "both" => FrictionKind::BOTH.to_vec(),
        "all" => FrictionKind::names().iter().filter_map(|n| FrictionKind::from_name(n)).collect(),
        one => match FrictionKind::from_name(one) {
            Some(kind) => vec![kind],
            None => {
                let registered = rover_scenarios::registry::current().friction_names();
                let registered =
                    if registered.is_empty() { "none is registered".to_owned() } else { registered.join(", ") };
                return Err(format!(
                    "unknown model; give slip, torque, soil, both, all or a registered model ({registered})"
                ));
            }
        },
    };
    Ok(FrictionChoice { name: name.to_owned(), kinds })
}

/// The `rover` command with the built-in models and those of `registry`: a lab's own
/// binary is `fn main() -> ExitCode { rover_cli::main_with(registry) }`, and its scenario
/// files, `rover tyre --list` and `rover compare --tyre` then know the lab's models.
#[must_use]
pub fn main_with(registry: Registry) -> ExitCode {
    main_with_args(registry, std::env::args_os())
}

/// [`main_with`] on the arguments `args` (the first is the program's name), as from a
/// shell: `main_with_args(registry, ["rover", "run", "my-scenario.toml"])`.
#[must_use]
pub fn main_with_args<I, T>(registry: Registry, args: I) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    registry.install();
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(error) => return usage_error(&error),
    };
    stop_on_ctrl_c();
    match execute(cli.command) {
        Ok(code) => code,
        Err(error) => fail(&error),
    }
}

/// Ctrl-C asks the runs to stop at their next control period, so that finished runs are
/// kept and the unfinished one's files removed; a second Ctrl-C quits at once.
fn stop_on_ctrl_c() {
    let handler = || {
        if rover_scenarios::interrupt::requested() {
            std::process::exit(i32::from(INTERRUPTED));
        }
        eprintln!("\nstopping at the next control period (Ctrl-C again to quit at once)");
        rover_scenarios::interrupt::request();
    };
    // Once per process: a program may run several commands (`main_with_args`).
    static INSTALLED: std::sync::Once = std::sync::Once::new();
    INSTALLED.call_once(|| {
        if let Err(error) = ctrlc::set_handler(handler) {
            eprintln!("warning: Ctrl-C will quit at once, without tidying up: {error}");
        }
    });
}

/// One line on stderr and the exit code of `error`.
fn fail(error: &ScenarioError) -> ExitCode {
    eprintln!("error: {error}");
    ExitCode::from(if error.is_input_error() { 2 } else { 1 })
}

/// What an interrupted command kept under `out`, and how to continue it.
fn interrupted(out: &std::path::Path, resume_command: &str) -> ExitCode {
    let kept = finished_runs(out);
    eprintln!(
        "interrupted: {kept} finished run{} kept under {}; the runs under way left no files. Continue with: {resume_command}",
        if kept == 1 { "" } else { "s" },
        out.display()
    );
    ExitCode::from(INTERRUPTED)
}

/// The finished runs under `dir`: their summaries (`summary.json`), and the rows of the
/// studies' journals and part files (where the paper job's sweeps keep theirs).
fn finished_runs(dir: &std::path::Path) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else { return 0 };
    let in_parts = dir.file_name().is_some_and(|n| n == "parts");
    entries
        .filter_map(Result::ok)
        .map(|entry| {
            let path = entry.path();
            if path.is_dir() {
                return finished_runs(&path);
            }
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
            let text = || std::fs::read_to_string(&path).unwrap_or_default();
            if name == "summary.json" {
                1
            } else if name.ends_with(".journal") {
                // A line per finished run below the study's hash.
                text().lines().count().saturating_sub(1)
            } else if in_parts && name.starts_with("part-") && name.ends_with(".json") {
                serde_json::from_str::<rover_scenarios::monte_carlo::files::Part>(&text()).map_or(0, |p| p.rows.len())
            } else {
                0
            }
        })
        .sum()
}

/// A built-in name or a scenario file, with errors that name the file and line; for `run`,
/// `paper` is among the names an unknown one is compared with.
fn load_scenario(name_or_path: &str, with_paper: bool) -> Result<Scenario, ScenarioError> {
    load(name_or_path).map_err(|error| match error {
        ScenarioError::UnknownScenario { name, .. } if with_paper => {
            let mut known = vec!["paper"];
            known.extend(BUILTIN_NAMES);
            ScenarioError::unknown_scenario(&name, &known)
        }
        other => other,
    })
}

/// A command line that clap refuses: one line on stderr and exit code 2, as for any other
/// bad input (help and version go out as clap prints them).
fn usage_error(error: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    if matches!(
        error.kind(),
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        let _ = error.print();
        return ExitCode::from(if error.use_stderr() { 2 } else { 0 });
    }
    let text = error.render().to_string();
    let mut line = String::new();
    for part in text.lines().map(str::trim).filter(|l| !l.is_empty() && !l.starts_with("For more information")) {
        if !line.is_empty() {
            line.push_str(if line.ends_with(':') { " " } else { "; " });
        }
        line.push_str(part);
    }
    eprintln!("{line}; see --help");
    ExitCode::from(2)
}

/// A progress bar on a terminal; nothing otherwise.
struct Bar(Option<indicatif::ProgressBar>);

impl rover_report::Progress for Bar {
    fn start(&self, total: u64) {
        if let Some(bar) = &self.0 {
            bar.set_length(total);
        }
    }

    fn advance(&self, what: &str) {
        if let Some(bar) = &self.0 {
            bar.set_message(what.to_string());
            bar.inc(1);
        }
    }
}

/// A progress bar of `total` steps on a terminal, unless `quiet`; nothing otherwise.
fn progress_bar(quiet: bool, total: u64) -> Bar {
    progress_bar_with(quiet, total, "{bar:40} {pos}/{len} {elapsed} {msg}")
}

/// [`progress_bar`] with indicatif's `template`.
fn progress_bar_with(quiet: bool, total: u64, template: &str) -> Bar {
    use std::io::IsTerminal;
    Bar((!quiet && std::io::stderr().is_terminal()).then(|| {
        let bar = indicatif::ProgressBar::new(total);
        if let Ok(style) = indicatif::ProgressStyle::with_template(template) {
            bar.set_style(style);
        }
        bar
    }))
}

fn run_paper(out: &std::path::Path, quiet: bool, quick: bool, force: bool, resume: bool) -> ExitCode {
    let dir = out.join("paper");
    let progress = progress_bar(quiet, 0);
    let options = rover_report::PaperOptions { quick, force, resume };
    let started = std::time::Instant::now();
    let result = rover_report::run_paper(&dir, &options, &progress);
    if let Some(bar) = &progress.0 {
        bar.finish_and_clear();
    }
    let results = match result {
        Ok(results) => results,
        Err(error) if error.is_interrupted() => {
            let quick = if quick { " --quick" } else { "" };
            return interrupted(&dir, &format!("rover run paper{quick} --out {} --resume", out.display()));
        }
        Err(error) => {
            eprintln!("error: {error}");
            return ExitCode::from(if error.is_input_error() { 2 } else { 1 });
        }
    };
    if !quiet {
        for claim in &results.claims {
            println!("[{:>7}] {} {}: {}", claim.verdict.word(), claim.section, claim.claim, claim.ours);
        }
        println!("report: {} ({:.1} s wall)", dir.join("report.html").display(), started.elapsed().as_secs_f64());
    }
    let missed = results.missed_goals();
    for what in &missed {
        eprintln!("missed its goal: {what}");
    }
    if missed.is_empty() { ExitCode::SUCCESS } else { ExitCode::from(GOALS_MISSED) }
}

fn execute(command: Command) -> Result<ExitCode, ScenarioError> {
    match command {
        Command::Calibrate(args) => Ok(calibrate_cmd::main(&args)),
        Command::Tyre(args) => Ok(tyre_cmd::main(args)),
        Command::Fmu(args) => Ok(fmu_cmd::main(args)),
        Command::Soil(args) => Ok(soil_cmd::main(args)),
        Command::Compare { scenario, friction, tyre, out, force, quiet } => {
            Ok(compare(&scenario, &friction, &tyre, &out, force, quiet))
        }
        Command::Merge { out, parts, force, quiet, format } => {
            study_cmd::merge_parts(&out, &parts, force, quiet, format)
        }
        Command::List => {
            println!("paper");
            for name in BUILTIN_NAMES {
                println!("{name}");
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Show { scenario } => {
            print!("{}", to_commented_toml(&load_scenario(&scenario, false)?)?);
            Ok(ExitCode::SUCCESS)
        }
        Command::Run { scenario, out, quiet, quick, force, resume, .. } if scenario == "paper" => {
            Ok(run_paper(&out, quiet, quick, force, resume))
        }
        Command::Run {
            scenario: argument,
            friction,
            out,
            quiet,
            force,
            resume,
            shard,
            shards,
            timeseries,
            format,
            ..
        } => {
            let scenario = load_scenario(&argument, true)?;
            let name = results_name(&argument, &scenario);
            if rover_scenarios::is_study(&scenario) {
                let request = study_cmd::StudyRequest {
                    argument: &argument,
                    name: &name,
                    friction_name: friction.name(),
                    kinds: friction.kinds(),
                    out: &out,
                    quiet,
                    force,
                    resume,
                    shard: shard.as_deref(),
                    shards,
                    timeseries,
                    format,
                };
                return study_cmd::run(&scenario, &request);
            }
            if shard.is_some() || shards.is_some() || timeseries {
                return Err(ScenarioError::Invalid {
                    path: "--shard, --shards, --timeseries".into(),
                    message: "apply to studies (a [monte_carlo] table, or a [sweep] of [[sweep.axis]] entries) only"
                        .into(),
                });
            }
            // Validate every requested model before anything is run or written.
            for &kind in friction.kinds() {
                validate(&scenario, kind).map_err(|e| locate(e, &argument))?;
            }
            // Never mix a new run's files with an earlier run's.
            let mut discards = discard::Discards::default();
            for &kind in friction.kinds() {
                let dir = out.join(&name).join(kind.name());
                if dir.exists() && !resume {
                    if !force {
                        return Err(ScenarioError::OutputExists { path: dir.display().to_string(), resumable: true });
                    }
                    discards
                        .discard(&dir)
                        .map_err(|source| ScenarioError::Io { path: dir.display().to_string(), source })?;
                }
            }
            rover_scenarios::ensure_output_dir(&out.join(&name))?;
            let mut all_completed = true;
            for &kind in friction.kinds() {
                let dir = out.join(&name).join(kind.name());
                let outcome = match run_one(&scenario, kind, &dir, resume, quiet, format) {
                    Err(error) if error.is_interrupted() => {
                        let resume_command = format!(
                            "rover run {argument} --friction {} --out {} --resume",
                            friction.name(),
                            out.display()
                        );
                        return Ok(interrupted(&out.join(&name), &resume_command));
                    }
                    other => other?,
                };
                let summary = outcome.summary();
                all_completed &= summary.completed;
                if let Some(reason) = &summary.failure {
                    eprintln!("missed its goal: {} / {}: {reason}", summary.scenario, summary.friction);
                }
            }
            discards
                .finish()
                .map_err(|(path, source)| ScenarioError::Io { path: path.display().to_string(), source })?;
            Ok(if all_completed { ExitCode::SUCCESS } else { ExitCode::from(GOALS_MISSED) })
        }
    }
}

/// Runs (or, with `resume`, keeps) one friction model's results in `dir` and reports them.
fn run_one(
    scenario: &Scenario,
    kind: FrictionKind,
    dir: &std::path::Path,
    resume: bool,
    quiet: bool,
    format: Format,
) -> Result<RunOutcome, ScenarioError> {
    // Wall time is printed, never written: result files must not differ between runs.
    let started = std::time::Instant::now();
    let outcome = rover_scenarios::run_to_dir_as(scenario, kind, dir, resume, format)?;
    let wall_s = started.elapsed().as_secs_f64();
    if !quiet {
        match &outcome {
            RunOutcome::Single(summary) => print_summary(summary, dir, &format!("in {wall_s:.3} s wall")),
            RunOutcome::Kept(summary) => print_summary(summary, dir, "(kept from the earlier run)"),
        }
    }
    Ok(outcome)
}

fn print_summary(summary: &RunSummary, dir: &std::path::Path, when: &str) {
    let f = &summary.final_state;
    let waypoints = if summary.waypoints_total > 0 {
        format!(", waypoints {}/{}", summary.waypoints_reached, summary.waypoints_total)
    } else {
        String::new()
    };
    println!(
        "{} / {}: {} at t = {:.2} s {when}, {} rhs evaluations{waypoints}; final x = {:.4} m, y = {:.4} m, u = {:.4} m/s -> {}",
        summary.scenario,
        summary.friction,
        if summary.completed { "completed" } else { "NOT completed" },
        summary.sim_time_s,
        summary.rhs_evals,
        f.x,
        f.y,
        f.u,
        dir.display()
    );
}

fn compare(argument: &str, friction: &str, tyre: &str, out: &std::path::Path, force: bool, quiet: bool) -> ExitCode {
    let bad = |message: String| {
        eprintln!("error: {message}");
        ExitCode::from(2)
    };
    let scenario = match load_scenario(argument, false) {
        Ok(s) => s,
        Err(e) => return bad(e.to_string()),
    };
    let mut kinds = Vec::new();
    for name in friction.split(',').map(str::trim).filter(|n| !n.is_empty()) {
        match FrictionKind::from_name(name) {
            Some(kind) => kinds.push(kind),
            None => {
                return bad(format!(
                    "--friction: unknown model `{name}`; the models are: {}",
                    FrictionKind::names().join(", ")
                ));
            }
        }
    }
    if kinds.is_empty() {
        return bad(format!("--friction: give at least one of {}", FrictionKind::names().join(", ")));
    }
    let mut tyres = Vec::new();
    for label in tyre.split(',').map(str::trim).filter(|n| !n.is_empty()) {
        match rover_scenarios::tyre_config_from_label(label) {
            Ok(spec) => tyres.push((label.to_string(), spec)),
            Err(message) => return bad(format!("--tyre: {message}")),
        }
    }
    let dir = out.join("compare").join(results_name(argument, &scenario));
    let bar = progress_bar(quiet, 0);
    let result = rover_report::run_compare(&scenario, &kinds, &tyres, &dir, force, &bar).map_err(|e| match e {
        // An out-of-range value of a scenario file: name the file and line.
        rover_report::ReportError::Scenario(e) => rover_report::ReportError::Scenario(locate(e, argument)),
        other => other,
    });
    if let Some(b) = &bar.0 {
        b.finish_and_clear();
    }
    match result {
        Ok(rows) => {
            if !quiet {
                for row in &rows {
                    let s = &row.summary;
                    println!(
                        "{}: {} at {:.2} s, waypoints {}/{}, max cross-track {:.3} m, energy {:.1} J",
                        comparison_label(row),
                        if s.completed { "completed" } else { "NOT completed" },
                        s.sim_time_s,
                        s.waypoints_reached,
                        s.waypoints_total,
                        s.max_cross_track_m,
                        s.supply_energy_j
                    );
                }
                println!("table and figures: {}", dir.display());
            }
            let missed: Vec<&rover_report::Comparison> = rows.iter().filter(|row| !row.summary.completed).collect();
            for row in &missed {
                let reason = row.summary.failure.as_deref().unwrap_or("not completed");
                eprintln!("missed its goal: {}: {reason}", comparison_label(row));
            }
            if missed.is_empty() { ExitCode::SUCCESS } else { ExitCode::from(GOALS_MISSED) }
        }
        Err(e) if e.is_interrupted() => {
            // A comparison writes its table and figures only at the end: nothing is kept.
            let _ = std::fs::remove_dir_all(&dir);
            eprintln!("interrupted: nothing kept (a comparison writes its files at the end); run it again to continue");
            ExitCode::from(INTERRUPTED)
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(if e.is_input_error() { 2 } else { 1 })
        }
    }
}

/// `slip model, TYRE` or `torque model` (which has no tyre).
fn comparison_label(row: &rover_report::Comparison) -> String {
    match row.friction {
        FrictionKind::Torque => "torque model".to_string(),
        FrictionKind::Slip => format!("slip model, {}", row.tyre),
        FrictionKind::Soil => format!("soil model, {}", row.tyre),
        FrictionKind::Registered(name) => format!("{name}, {}", row.tyre),
    }
}
