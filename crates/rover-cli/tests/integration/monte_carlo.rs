//! `rover run` of a Monte Carlo study, its shards and `rover merge`: the merged files equal
//! the unsharded run's byte for byte, bad input is refused before anything is written, and
//! `--resume` keeps the runs a journal holds.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn rover(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_rover"));
    command.args(args);
    for var in ["SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_MIN", "SLURM_ARRAY_TASK_COUNT", "JOB_COMPLETION_INDEX"] {
        command.env_remove(var);
    }
    command.envs(env.iter().copied());
    command.output().unwrap()
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rover-mc-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `serpentine-mc` with `samples` samples (and the file's other lines replaced by `edits`).
fn study_file(dir: &Path, name: &str, samples: usize, edits: &[(&str, &str)]) -> PathBuf {
    let shown = rover(&["show", "serpentine-mc"], &[]);
    assert!(shown.status.success());
    let mut text = String::from_utf8(shown.stdout).unwrap();
    text = text.replacen("samples = 200", &format!("samples = {samples}"), 1);
    for (from, to) in edits {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

fn ok(out: &Output) {
    assert!(out.status.success(), "{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
}

/// Every file under `dir` but the `parts` folder, by relative path.
fn files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<PathBuf, Vec<u8>>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                if path.file_name().is_some_and(|n| n != "parts") {
                    walk(root, &path, out);
                }
            } else {
                out.insert(path.strip_prefix(root).unwrap().to_path_buf(), std::fs::read(&path).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

fn assert_same_files(a: &Path, b: &Path) {
    let (fa, fb) = (files(a), files(b));
    assert_eq!(fa.keys().collect::<Vec<_>>(), fb.keys().collect::<Vec<_>>());
    for (name, bytes) in &fa {
        assert!(bytes == &fb[name], "{} differs", name.display());
    }
}

#[test]
fn shards_merged_equal_the_unsharded_study_byte_for_byte() {
    let dir = temp_dir("shards");
    let file = study_file(&dir, "study", 9, &[]);
    let file = file.to_str().unwrap();
    let whole = dir.join("whole");
    ok(&rover(&["run", file, "--friction", "slip", "--out", whole.to_str().unwrap(), "--quiet"], &[]));
    let result = whole.join("study").join("slip");
    for name in
        ["samples.csv", "aggregate.json", "report.html", "figures/mc_histograms.svg", "figures/mc_influence.png"]
    {
        assert!(result.join(name).is_file(), "{name}");
    }
    let csv = std::fs::read_to_string(result.join("samples.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 9);
    assert!(csv.starts_with(
        "sample,environment.terrain.slope_deg,rover.wheels[*].tyre.mu_max,rover.mass,rover.cog_height,completed,"
    ));

    // Three shards: one from --shard, one from a Slurm array task (ids 4..6), one from a
    // Kubernetes Indexed Job's completion index.
    let sharded = dir.join("sharded");
    let out = sharded.to_str().unwrap();
    ok(&rover(&["run", file, "--friction", "slip", "--out", out, "--quiet", "--shard", "1/3"], &[]));
    ok(&rover(
        &["run", file, "--friction", "slip", "--out", out, "--quiet"],
        &[("SLURM_ARRAY_TASK_ID", "5"), ("SLURM_ARRAY_TASK_MIN", "4"), ("SLURM_ARRAY_TASK_COUNT", "3")],
    ));
    ok(&rover(
        &["run", file, "--friction", "slip", "--out", out, "--quiet", "--shards", "3"],
        &[("JOB_COMPLETION_INDEX", "2")],
    ));
    let parts_dir = sharded.join("study").join("slip").join("parts");
    let parts: Vec<String> =
        (1..=3).map(|k| parts_dir.join(format!("part-{k}-of-3.json")).to_str().unwrap().to_string()).collect();
    let merged = dir.join("merged");
    let mut args = vec!["merge", merged.to_str().unwrap(), "--quiet"];
    args.extend(parts.iter().map(String::as_str));
    ok(&rover(&args, &[]));
    assert_same_files(&result, &merged);
    // Merging into the sharded run's own folder (as the Slurm merge job does) gives the same.
    let own = sharded.join("study").join("slip");
    let mut args = vec!["merge", own.to_str().unwrap(), "--quiet"];
    args.extend(parts.iter().map(String::as_str));
    ok(&rover(&args, &[]));
    assert_same_files(&result, &own);
    std::fs::remove_dir_all(&dir).unwrap();
}

fn assert_refused(out: &Output, expect: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "one line: {stderr}");
    assert!(stderr.contains(expect), "expected `{expect}` in: {stderr}");
}

#[test]
fn merge_refuses_missing_duplicate_and_foreign_parts_and_writes_nothing() {
    let dir = temp_dir("merge-refusals");
    let a = study_file(&dir, "a", 4, &[]);
    let b = study_file(&dir, "b", 4, &[("seed = 20261222", "seed = 7")]);
    let out = dir.join("out");
    for file in [&a, &b] {
        for k in ["1/2", "2/2"] {
            ok(&rover(
                &[
                    "run",
                    file.to_str().unwrap(),
                    "--friction",
                    "slip",
                    "--out",
                    out.to_str().unwrap(),
                    "--quiet",
                    "--shard",
                    k,
                ],
                &[],
            ));
        }
    }
    let part = |name: &str, k: usize| out.join(name).join("slip").join("parts").join(format!("part-{k}-of-2.json"));
    let (a1, a2, b2) = (part("a", 1), part("a", 2), part("b", 2));
    let merged = dir.join("merged");
    let m = merged.to_str().unwrap();
    assert_refused(&rover(&["merge", m, a1.to_str().unwrap()], &[]), "the parts miss 2 of 4 samples: 1, 3");
    assert_refused(&rover(&["merge", m, a1.to_str().unwrap(), a1.to_str().unwrap()], &[]), "also in");
    assert_refused(&rover(&["merge", m, a1.to_str().unwrap(), b2.to_str().unwrap()], &[]), "a part of another study");
    assert!(!merged.exists(), "nothing written");
    ok(&rover(&["merge", m, a1.to_str().unwrap(), a2.to_str().unwrap(), "--quiet"], &[]));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A case's name, its edits of the file, and what the error must say.
type BadCase = (&'static str, &'static [(&'static str, &'static str)], &'static str);

#[test]
fn bad_studies_are_refused_naming_the_entry_and_nothing_is_written() {
    let dir = temp_dir("bad");
    let out = dir.join("out");
    let cases: [BadCase; 5] = [
        (
            "path",
            &[("path = \"rover.mass\"", "path = \"rover.mas\"")],
            "monte_carlo.vary[2].path: rover.mas: no such field",
        ),
        (
            "mass",
            &[
                ("distribution = \"lognormal\"", "distribution = \"uniform\""),
                ("mu = 0.7645371766466184", "low = -1.0"),
                ("sigma = 0.1", "high = 3.0"),
            ],
            "monte_carlo.vary[2].low: -1 is outside the valid range of rover.mass: rover.mass: must be",
        ),
        ("zero", &[("samples = 3", "samples = 0")], "monte_carlo.samples: must be at least 1"),
        (
            "integer",
            &[("path = \"rover.cog_height\"", "path = \"rover.slip.max_load_iterations\"")],
            "takes whole numbers",
        ),
        (
            "wild",
            &[("path = \"rover.wheels[*].tyre.mu_max\"", "path = \"rover.wheels[*].tyre\"")],
            "is a table, not a number",
        ),
    ];
    for (name, edits, expect) in cases {
        let file = study_file(&dir, name, 3, edits);
        let result = rover(&["run", file.to_str().unwrap(), "--friction", "slip", "--out", out.to_str().unwrap()], &[]);
        assert_refused(&result, expect);
        assert!(!out.exists(), "{name}: nothing written");
    }
    let file = study_file(&dir, "shard", 3, &[]);
    let result = rover(&["run", file.to_str().unwrap(), "--out", out.to_str().unwrap(), "--shard", "5/4"], &[]);
    assert_refused(&result, "--shard: shard 5 of 4");
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn resume_keeps_the_runs_a_journal_holds() {
    let dir = temp_dir("resume");
    let file = study_file(&dir, "study", 4, &[]);
    let file = file.to_str().unwrap();
    let out = dir.join("out");
    ok(&rover(&["run", file, "--friction", "slip", "--out", out.to_str().unwrap(), "--quiet", "--shard", "1/1"], &[]));
    let result = out.join("study").join("slip");
    let part: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(result.join("parts").join("part-1-of-1.json")).unwrap()).unwrap();
    // A journal as an interrupted run leaves it: two finished rows (one marked, to see that
    // it is kept rather than run again) and a torn last line.
    let mut kept = part["rows"][1].clone();
    kept["summary"]["supply_energy_j"] = serde_json::json!(12345.5);
    let journal = format!(
        "{}\n{}\n{}\n{{\"sample\": 3, \"val",
        serde_json::json!({ "scenario_hash": part["scenario_hash"] }),
        part["rows"][0],
        kept
    );
    std::fs::write(result.join(".samples.journal"), journal).unwrap();
    ok(&rover(&["run", file, "--friction", "slip", "--out", out.to_str().unwrap(), "--quiet", "--resume"], &[]));
    let csv = std::fs::read_to_string(result.join("samples.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5);
    assert!(csv.lines().nth(2).unwrap().contains(",12345.5,"), "sample 1 kept from the journal: {csv}");
    assert!(!result.join(".samples.journal").exists(), "the journal is removed once the results are in place");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_grid_of_axes_runs_shards_and_merges_like_a_study() {
    let dir = temp_dir("grid");
    let shown = rover(&["show", "straight-line"], &[]);
    let text = String::from_utf8(shown.stdout).unwrap().replace("duration = 40.0", "duration = 2.0")
        + "\n[[sweep.axis]]\npath = \"rover.mass\"\nvalues = [2.0, 3.0]\n\n[[sweep.axis]]\npath = \"rover.wheels[*].tyre.mu_max\"\nfrom = 0.5\nto = 1.0\nstep = 0.25\n";
    let file = dir.join("grid.toml");
    std::fs::write(&file, text).unwrap();
    let file = file.to_str().unwrap();
    let whole = dir.join("whole");
    ok(&rover(&["run", file, "--friction", "slip", "--out", whole.to_str().unwrap(), "--quiet"], &[]));
    let result = whole.join("grid").join("slip");
    let csv = std::fs::read_to_string(result.join("sweep.csv")).unwrap();
    let firsts: Vec<String> = csv.lines().map(|l| l.split(',').take(3).collect::<Vec<_>>().join(",")).collect();
    assert_eq!(
        firsts,
        [
            "point,rover.mass,rover.wheels[*].tyre.mu_max",
            "0,2,0.5",
            "1,2,0.75",
            "2,2,1",
            "3,3,0.5",
            "4,3,0.75",
            "5,3,1"
        ]
    );
    let sharded = dir.join("sharded");
    for k in ["1/2", "2/2"] {
        ok(&rover(
            &["run", file, "--friction", "slip", "--out", sharded.to_str().unwrap(), "--quiet", "--shard", k],
            &[],
        ));
    }
    let parts = sharded.join("grid").join("slip").join("parts");
    let merged = dir.join("merged");
    ok(&rover(
        &[
            "merge",
            merged.to_str().unwrap(),
            parts.join("part-1-of-2.json").to_str().unwrap(),
            parts.join("part-2-of-2.json").to_str().unwrap(),
            "--quiet",
        ],
        &[],
    ));
    assert_same_files(&result, &merged);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn ctrl_c_keeps_the_finished_runs_and_resume_completes_the_same_study() {
    // A study long enough to interrupt: 60 samples of the serpentine (about 40 ms each).
    let dir = temp_dir("ctrl-c");
    let file = study_file(&dir, "study", 60, &[]);
    let file = file.to_str().unwrap();
    let out = dir.join("out");
    let result = out.join("study").join("slip");
    let child = Command::new(env!("CARGO_BIN_EXE_rover"))
        .args(["run", file, "--friction", "slip", "--out", out.to_str().unwrap()])
        .stderr(std::process::Stdio::piped())
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Wait until some runs are in the journal, then interrupt as a terminal would.
    let journal = result.join(".samples.journal");
    let rows = || std::fs::read_to_string(&journal).map_or(0, |t| t.lines().count().saturating_sub(1));
    let started = std::time::Instant::now();
    while rows() < 3 && started.elapsed().as_secs() < 120 {
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    assert!(Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap().success());
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    if output.status.code() == Some(0) {
        // The machine finished the study before the signal arrived: nothing to check.
        std::fs::remove_dir_all(&dir).unwrap();
        return;
    }
    assert_eq!(output.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("finished runs kept in the journal") && stderr.contains("--resume"), "{stderr}");
    assert!(!result.join("samples.csv").exists() && !result.join("aggregate.json").exists(), "no result yet");
    ok(&rover(&["run", file, "--friction", "slip", "--out", out.to_str().unwrap(), "--quiet", "--resume"], &[]));
    let whole = dir.join("whole");
    ok(&rover(&["run", file, "--friction", "slip", "--out", whole.to_str().unwrap(), "--quiet"], &[]));
    assert_same_files(&whole.join("study").join("slip"), &result);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn resume_keeps_a_study_that_had_finished_and_runs_the_one_that_had_not() {
    // `--friction both` stopped before the torque model's study: the slip model's finished
    // study is kept as it is (not run again, its files not rewritten), the torque one runs.
    let dir = temp_dir("resume-finished");
    let file = study_file(&dir, "study", 4, &[]);
    let file = file.to_str().unwrap();
    let out = dir.join("out");
    let run = |resume: bool| {
        let mut args = vec!["run", file, "--friction", "both", "--out", out.to_str().unwrap()];
        if resume {
            args.push("--resume");
        }
        let output = rover(&args, &[]);
        ok(&output);
        String::from_utf8(output.stdout).unwrap()
    };
    run(false);
    let (slip, torque) = (out.join("study").join("slip"), out.join("study").join("torque"));
    let whole_torque = files(&torque);
    std::fs::remove_dir_all(&torque).unwrap();
    let modified = |path: &Path| std::fs::metadata(slip.join(path)).unwrap().modified().unwrap();
    let first_written: Vec<_> = files(&slip).into_keys().map(|p| (modified(&p), p)).collect();
    let printed = run(true);
    let kept = printed.lines().find(|l| l.contains("/ slip:")).unwrap_or_default();
    assert!(kept.contains("(kept from the earlier run)"), "{printed}");
    for (time, path) in &first_written {
        assert_eq!(modified(path), *time, "{} rewritten", path.display());
    }
    assert_eq!(files(&torque), whole_torque, "the torque study run again, the same files");
    std::fs::remove_dir_all(&dir).unwrap();
}
