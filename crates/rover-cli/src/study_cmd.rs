//! `rover run` of a scenario with a `[monte_carlo]` table, and `rover merge`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use rover_scenarios::monte_carlo::Study;
use rover_scenarios::monte_carlo::aggregate::Aggregate;
use rover_scenarios::monte_carlo::files::{
    StudyOptions, StudyOutcome, journal_path, journal_rows, merge, run_study, write_results,
};
use rover_scenarios::monte_carlo::shard::Shard;
use rover_scenarios::{Format, FrictionKind, Scenario, ScenarioError, locate};

use crate::progress_bar_with;

/// How `rover run` was asked to run a study.
pub(crate) struct StudyRequest<'a> {
    pub argument: &'a str,
    pub name: &'a str,
    pub friction_name: &'a str,
    pub kinds: &'a [FrictionKind],
    pub out: &'a Path,
    pub quiet: bool,
    pub force: bool,
    pub resume: bool,
    pub shard: Option<&'a str>,
    pub shards: Option<usize>,
    pub timeseries: bool,
    pub format: Format,
}

impl StudyRequest<'_> {
    /// `DIR/NAME/FRICTION/`, where `study`'s results go.
    fn result_dir(&self, study: &Study) -> PathBuf {
        self.out.join(self.name).join(study.kind().name())
    }
}

/// Runs the study (or this process's shard of it) with every requested friction model.
pub(crate) fn run(scenario: &Scenario, request: &StudyRequest<'_>) -> Result<ExitCode, ScenarioError> {
    let shard = match request.shard {
        Some(text) => Some(Shard::parse(text)?),
        None => Shard::from_env(request.shards, &|name| std::env::var(name).ok())?,
    };
    // Plan every model's study (every field's range checked) before anything is written.
    let studies = request
        .kinds
        .iter()
        .map(|&kind| Study::new(scenario, kind).map_err(|e| locate(e, request.argument)))
        .collect::<Result<Vec<_>, _>>()?;
    for study in &studies {
        let dir = request.result_dir(study);
        let (existing, what) = match shard {
            Some(shard) => (dir.join("parts").join(shard.file_name()), "part"),
            None => (dir.join(study.table_name()), "study"),
        };
        let started = if shard.is_some() { journal_path(&dir, shard).exists() } else { dir.exists() };
        if (existing.exists() || started) && !request.resume {
            if !request.force {
                return Err(ScenarioError::OutputExists { path: existing.display().to_string(), resumable: true });
            }
            let removed = match shard {
                // Only this shard's files: other shards write beside it.
                Some(shard) => {
                    let _ = std::fs::remove_file(journal_path(&dir, Some(shard)));
                    if existing.exists() { std::fs::remove_file(&existing) } else { Ok(()) }
                }
                None => std::fs::remove_dir_all(&dir),
            };
            removed.map_err(|source| ScenarioError::Io { path: format!("{} ({what})", existing.display()), source })?;
        }
    }
    rover_scenarios::ensure_output_dir(&request.out.join(request.name))?;
    for study in &studies {
        let dir = request.result_dir(study);
        // `--friction both` stopped in its second study: the first, finished, stays as it is.
        if request.resume
            && shard.is_none()
            && let Some(aggregate) = finished_results(study, &dir, request)
        {
            if !request.quiet {
                print_study(&aggregate, &dir, "(kept from the earlier run)");
            }
            continue;
        }
        let runs = shard.map_or(study.runs(), |s| s.samples(study.runs()).count());
        let bar = progress_bar_with(request.quiet, runs as u64, "{bar:40} {pos}/{len} {per_sec} eta {eta} {msg}");
        let started = std::time::Instant::now();
        let done = |_sample: usize| rover_report::Progress::advance(&bar, "");
        let options = StudyOptions {
            shard,
            resume: request.resume,
            timeseries: request.timeseries,
            format: request.format,
            done: &done,
        };
        let outcome = run_study(study, &dir, &options);
        if let Some(b) = &bar.0 {
            b.finish_and_clear();
        }
        let outcome = match outcome {
            Err(error) if error.is_interrupted() => {
                let shard_flag = shard.map(|s| format!(" --shard {s}")).unwrap_or_default();
                let resume = format!(
                    "rover run {} --friction {} --out {}{shard_flag} --resume",
                    request.argument,
                    request.friction_name,
                    request.out.display()
                );
                let kept = journal_rows(study, &dir, shard);
                eprintln!(
                    "interrupted: {kept} finished run{} kept in the journal under {}; the runs under way left no files. Continue with: {resume}",
                    if kept == 1 { "" } else { "s" },
                    dir.display()
                );
                return Ok(ExitCode::from(crate::INTERRUPTED));
            }
            other => other?,
        };
        let wall_s = started.elapsed().as_secs_f64();
        match outcome {
            StudyOutcome::Complete { rows, aggregate } => {
                rover_report::monte_carlo::write_study_page(&dir, study, &rows, &aggregate).map_err(report_error)?;
                if !request.quiet {
                    print_study(&aggregate, &dir, &format!("in {wall_s:.1} s wall"));
                }
            }
            StudyOutcome::Part { path, rows } => {
                if !request.quiet {
                    println!(
                        "{} / {}: shard {} of {}: {} runs in {wall_s:.1} s wall -> {}; when every shard is done: rover merge {} {}",
                        study.base().name,
                        study.kind(),
                        shard.map_or(1, |s| s.index),
                        shard.map_or(1, |s| s.count),
                        rows.len(),
                        path.display(),
                        dir.display(),
                        dir.join("parts").join("part-*.json").display()
                    );
                }
            }
        }
    }
    // Runs that miss their goal are the study's result, not a failure of the command (a
    // Slurm array task's exit code gates the merge job).
    Ok(ExitCode::SUCCESS)
}

/// The aggregate of the results of `study` that an earlier command finished in `dir`: its
/// page (written last) is there, no journal is left, the table is there (in every format
/// asked for, with the time series if asked for) and `aggregate.json` is of this very study.
fn finished_results(study: &Study, dir: &Path, request: &StudyRequest<'_>) -> Option<Aggregate> {
    let table = dir.join(study.table_name());
    let complete = dir.join("report.html").is_file()
        && !journal_path(dir, None).exists()
        && table.is_file()
        && (request.format != Format::Parquet || table.with_extension(Format::Parquet.extension()).is_file())
        && (!request.timeseries || dir.join("timeseries").is_dir());
    if !complete {
        return None;
    }
    let aggregate: Aggregate = serde_json::from_str(&std::fs::read_to_string(dir.join("aggregate.json")).ok()?).ok()?;
    (aggregate.scenario_hash == study.hash()).then_some(aggregate)
}

/// `rover merge OUT PART...`.
pub(crate) fn merge_parts(
    out: &Path,
    parts: &[PathBuf],
    force: bool,
    quiet: bool,
    format: Format,
) -> Result<ExitCode, ScenarioError> {
    let (study, rows) = merge(parts)?;
    for name in [study.table_name(), "aggregate.json", "report.html"] {
        let path = out.join(name);
        if path.exists() && !force {
            return Err(ScenarioError::OutputExists { path: path.display().to_string(), resumable: false });
        }
    }
    rover_scenarios::ensure_output_dir(out)?;
    let aggregate = write_results(out, &study, &rows, format)?;
    rover_report::monte_carlo::write_study_page(out, &study, &rows, &aggregate).map_err(report_error)?;
    if !quiet {
        print_study(&aggregate, out, &format!("merged from {} parts", parts.len()));
    }
    Ok(ExitCode::SUCCESS)
}

fn print_study(a: &Aggregate, dir: &Path, when: &str) {
    let s = &a.success;
    let share = match s.interval {
        Some([low, high]) => format!("probability {:.3}, 95 % interval [{low:.3}, {high:.3}]", s.probability),
        None => format!("{:.1} % of the grid", 100.0 * s.probability),
    };
    println!(
        "{} / {}: {} of {} runs completed ({share}) {when} -> {}",
        a.scenario,
        a.friction,
        s.completed,
        s.runs,
        dir.join("report.html").display()
    );
}

/// A report error as the scenario layer's (the page is written after the data files).
fn report_error(error: rover_report::ReportError) -> ScenarioError {
    ScenarioError::Io { path: "report.html".into(), source: std::io::Error::other(error.to_string()) }
}
