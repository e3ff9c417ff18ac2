//! The `rover` command line. Exit codes: 0 success, 1 a failure while running or
//! writing, 2 bad input (nothing run, nothing written).

mod tyre_cmd;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use rover_scenarios::{
    BUILTIN_NAMES, FrictionKind, RunOutcome, RunSummary, ScenarioError, load, to_commented_toml, validate,
};

#[derive(Parser)]
#[command(name = "rover", version, about = "Skid-steer rover simulator with slip-based friction")]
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
    /// Run a scenario and write DIR/SCENARIO/FRICTION/{timeseries.csv,summary.json};
    /// `paper` runs every scenario of the paper with both models and writes figures and DIR/report.html.
    Run {
        /// Built-in scenario name or path to a .toml file.
        scenario: String,
        /// Friction model(s) to run.
        #[arg(long, value_enum, default_value_t = FrictionChoice::Both)]
        friction: FrictionChoice,
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Print nothing but errors (no progress bar either).
        #[arg(long)]
        quiet: bool,
        /// `paper` only: sweep the slope in 10 degree steps instead of 1 (a quick check).
        #[arg(long)]
        quick: bool,
        /// Replace results already in the output directory (otherwise they are refused).
        #[arg(long)]
        force: bool,
        /// Sweeps only: continue an interrupted sweep in the same output directory, keeping
        /// the runs it finished.
        #[arg(long, conflicts_with = "force")]
        resume: bool,
    },
    /// Print (CSV), compare or plot the friction curves of the tyre models.
    Tyre(tyre_cmd::TyreArgs),
    /// Run one scenario with several friction models and tyres; write a table (CSV and
    /// Markdown) and overlay figures of the paths and speeds to DIR/compare/SCENARIO/.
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

#[derive(Clone, Copy, ValueEnum)]
enum FrictionChoice {
    Slip,
    Torque,
    Both,
}

impl FrictionChoice {
    fn kinds(self) -> &'static [FrictionKind] {
        match self {
            Self::Slip => &[FrictionKind::Slip],
            Self::Torque => &[FrictionKind::Torque],
            Self::Both => &FrictionKind::BOTH,
        }
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(error) => return usage_error(&error),
    };
    match execute(cli.command) {
        Ok(code) => code,
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::from(if error.is_input_error() { 2 } else { 1 })
        }
    }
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
    use std::io::IsTerminal;
    Bar((!quiet && std::io::stderr().is_terminal()).then(|| {
        let bar = indicatif::ProgressBar::new(total);
        if let Ok(style) = indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {elapsed} {msg}") {
            bar.set_style(style);
        }
        bar
    }))
}

fn run_paper(out: &std::path::Path, quiet: bool, quick: bool, force: bool) -> Result<ExitCode, ScenarioError> {
    let progress = progress_bar(quiet, 0);
    let options = rover_report::PaperOptions { quick, force };
    let started = std::time::Instant::now();
    let results = match rover_report::run_paper(out, &options, &progress) {
        Ok(results) => results,
        Err(error) => {
            if let Some(bar) = &progress.0 {
                bar.abandon();
            }
            eprintln!("error: {error}");
            return Ok(ExitCode::from(if error.is_input_error() { 2 } else { 1 }));
        }
    };
    if let Some(bar) = &progress.0 {
        bar.finish_and_clear();
    }
    if !quiet {
        for claim in &results.claims {
            println!("[{:>7}] {} {}: {}", claim.verdict.word(), claim.section, claim.claim, claim.ours);
        }
        println!("report: {} ({:.1} s wall)", out.join("report.html").display(), started.elapsed().as_secs_f64());
    }
    Ok(ExitCode::SUCCESS)
}

fn execute(command: Command) -> Result<ExitCode, ScenarioError> {
    match command {
        Command::Tyre(args) => return Ok(tyre_cmd::main(args)),
        Command::Compare { scenario, friction, tyre, out, force, quiet } => {
            return Ok(compare(&scenario, &friction, &tyre, &out, force, quiet));
        }
        Command::List => {
            println!("paper");
            for name in BUILTIN_NAMES {
                println!("{name}");
            }
        }
        Command::Run { scenario, out, quiet, quick, force, .. } if scenario == "paper" => {
            return run_paper(&out, quiet, quick, force);
        }
        Command::Show { scenario } => print!("{}", to_commented_toml(&load(&scenario)?)?),
        Command::Run { scenario, friction, out, quiet, force, resume, .. } => {
            let scenario = load(&scenario)?;
            // Validate every requested model (and sweep point) before anything is run or written.
            for &kind in friction.kinds() {
                validate(&scenario, kind)?;
            }
            // Never mix a new run's files with an earlier run's.
            for &kind in friction.kinds() {
                let dir = out.join(&scenario.name).join(kind.name());
                if resume && scenario.sweep.is_none() {
                    eprintln!("error: --resume continues a sweep; {} has no [sweep] section", scenario.name);
                    return Ok(ExitCode::from(2));
                }
                if dir.exists() && !resume {
                    if !force {
                        eprintln!(
                            "error: {} already holds results; choose another --out or pass --force to replace them",
                            dir.display()
                        );
                        return Ok(ExitCode::from(2));
                    }
                    if let Err(e) = std::fs::remove_dir_all(&dir) {
                        eprintln!("error: {}: {e}", dir.display());
                        return Ok(ExitCode::from(1));
                    }
                }
            }
            let mut all_completed = true;
            for &kind in friction.kinds() {
                let dir = out.join(&scenario.name).join(kind.name());
                let points = match &scenario.sweep {
                    Some(sweep) => rover_scenarios::sweep::slopes(sweep)?.len() as u64,
                    None => 0,
                };
                let bar = progress_bar(quiet || points == 0, points);
                // Wall time is printed, never written: result files must not differ between runs.
                let started = std::time::Instant::now();
                let outcome = rover_scenarios::run_to_dir_with(&scenario, kind, &dir, resume, &|slope| {
                    rover_report::Progress::advance(&bar, &format!("{} / {kind} / {slope} deg", scenario.name));
                })?;
                let wall_s = started.elapsed().as_secs_f64();
                if let Some(b) = &bar.0 {
                    b.finish_and_clear();
                }
                if let RunOutcome::Sweep(rows) = &outcome
                    && !quiet
                {
                    let done = rows.iter().filter(|(_, s)| s.completed).count();
                    println!(
                        "{} / {}: {done} of {} sweep runs completed in {wall_s:.3} s wall -> {}",
                        scenario.name,
                        kind,
                        rows.len(),
                        dir.join("sweep.csv").display()
                    );
                }
                for summary in outcome.summaries() {
                    all_completed &= summary.completed;
                    if !quiet && matches!(outcome, RunOutcome::Single(_)) {
                        print_summary(summary, &dir, wall_s);
                    }
                    if let Some(reason) = &summary.failure
                        && matches!(outcome, RunOutcome::Single(_))
                    {
                        eprintln!("error: {} / {}: {reason}", summary.scenario, summary.friction);
                    }
                }
            }
            if !all_completed {
                return Ok(ExitCode::from(1));
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn print_summary(summary: &RunSummary, dir: &std::path::Path, wall_s: f64) {
    let f = &summary.final_state;
    let waypoints = if summary.waypoints_total > 0 {
        format!(", waypoints {}/{}", summary.waypoints_reached, summary.waypoints_total)
    } else {
        String::new()
    };
    println!(
        "{} / {}: {} at t = {:.2} s in {:.3} s wall, {} rhs evaluations{waypoints}; final x = {:.4} m, y = {:.4} m, u = {:.4} m/s -> {}",
        summary.scenario,
        summary.friction,
        if summary.completed { "completed" } else { "NOT completed" },
        summary.sim_time_s,
        wall_s,
        summary.rhs_evals,
        f.x,
        f.y,
        f.u,
        dir.display()
    );
}

fn compare(scenario: &str, friction: &str, tyre: &str, out: &std::path::Path, force: bool, quiet: bool) -> ExitCode {
    let bad = |message: String| {
        eprintln!("error: {message}");
        ExitCode::from(2)
    };
    let scenario = match load(scenario) {
        Ok(s) => s,
        Err(e) => return bad(e.to_string()),
    };
    let mut kinds = Vec::new();
    for name in friction.split(',').map(str::trim).filter(|n| !n.is_empty()) {
        match FrictionKind::BOTH.iter().find(|k| k.name() == name) {
            Some(&kind) => kinds.push(kind),
            None => return bad(format!("--friction: unknown model `{name}`; the models are: slip, torque")),
        }
    }
    if kinds.is_empty() {
        return bad("--friction: give at least one of slip, torque".into());
    }
    let mut tyres = Vec::new();
    for label in tyre.split(',').map(str::trim).filter(|n| !n.is_empty()) {
        match rover_scenarios::tyre_spec_from_label(label) {
            Ok(spec) => tyres.push((label.to_string(), spec)),
            Err(message) => return bad(format!("--tyre: {message}")),
        }
    }
    let dir = out.join("compare").join(&scenario.name);
    let bar = progress_bar(quiet, 0);
    let result = rover_report::run_compare(&scenario, &kinds, &tyres, &dir, force, &bar);
    if let Some(b) = &bar.0 {
        b.finish_and_clear();
    }
    match result {
        Ok(rows) => {
            if !quiet {
                for row in &rows {
                    let s = &row.summary;
                    println!(
                        "{} / {}: {} at {:.2} s, waypoints {}/{}, max cross-track {:.3} m, energy {:.1} J",
                        row.friction,
                        row.tyre,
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
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(if e.is_input_error() { 2 } else { 1 })
        }
    }
}
