//! The `rover` binary: exit codes, files written and not written.

use std::path::Path;
use std::process::Command;

fn rover(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rover")).args(args).output().unwrap()
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("rover-cli-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn list_names_the_builtins() {
    let out = rover(&["list"]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).lines().any(|l| l == "straight-line"));
}

#[test]
fn a_shown_scenario_runs_like_the_builtin() {
    // `rover show NAME > f.toml; rover run f.toml` must give the same result as `rover run NAME`.
    let dir = temp_dir("show");
    std::fs::create_dir_all(&dir).unwrap();
    let shown = rover(&["show", "straight-line"]);
    assert!(shown.status.success());
    let text = String::from_utf8(shown.stdout).unwrap().replace("duration = 40.0", "duration = 2.0");
    let file = dir.join("short.toml");
    std::fs::write(&file, text.replace("name = \"straight-line\"", "name = \"short\"")).unwrap();
    let out_a = dir.join("a");
    let run = rover(&["run", file.to_str().unwrap(), "--out", out_a.to_str().unwrap(), "--quiet"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    for friction in ["slip", "torque"] {
        let csv = std::fs::read_to_string(out_a.join("short").join(friction).join("timeseries.csv")).unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 1 + 201, "header plus one row per control step");
        assert!(lines[0].starts_with(
            "t,x,y,z,phi,theta,psi,u,v,w,p,q,r,V_1,i_1,omega_1,u_wc_1,v_wc_1,u_tan_1,sx_1,sy_1,fx_1,fy_1,fz_1,V_2"
        ));
        let summary = std::fs::read_to_string(out_a.join("short").join(friction).join("summary.json")).unwrap();
        for key in [
            "scenario",
            "friction",
            "tyre",
            "sim_time_s",
            "steps",
            "rhs_evals",
            "completed",
            "waypoints_reached",
            "waypoints_total",
            "max_sideslip_deg",
            "\"final\"",
        ] {
            assert!(summary.contains(key), "{key} missing from {summary}");
        }
        assert!(!summary.contains("wall"), "no wall-clock time in result files: {summary}");
        assert_eq!(temporaries(&out_a.join("short").join(friction)), Vec::<String>::new());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

fn assert_bad_input(args: &[&str], out_dir: &Path, expect: &str) {
    let out = rover(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.lines().count(), 1, "one-line error: {stderr}");
    assert!(stderr.contains(expect), "{stderr}");
    assert!(!out_dir.exists(), "nothing may be written on bad input");
}

#[test]
fn bad_input_exits_with_2_and_writes_nothing() {
    let dir = temp_dir("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    assert_bad_input(&["run", "no-such-scenario", "--out", o], &out, "straight-line");
    let missing = dir.join("missing.toml");
    assert_bad_input(&["run", missing.to_str().unwrap(), "--out", o], &out, "missing.toml");
    let scenario = String::from_utf8(rover(&["show", "straight-line"]).stdout).unwrap();
    // The file and the line of the value, found after reading (the first wheel's c).
    let range_error = format!(
        "range.toml, line {}: rover.wheels[0].tyre.c: must be strictly between 1 and 2, got 0.8",
        scenario[..scenario.find("c = 1.9").unwrap()].matches('\n').count() + 1
    );
    for (name, text, expect) in [
        ("syntax.toml", "name = [".to_string(), "syntax.toml: "),
        ("unknown.toml", scenario.replacen("radius = ", "radios = ", 1), "radios"),
        ("negative-mass.toml", scenario.replacen("mass = 2.148", "mass = -1.0", 1), "negative-mass.toml, line "),
        ("range.toml", scenario.replacen("c = 1.9", "c = 0.8", 1), range_error.as_str()),
        ("negative.toml", scenario.replacen("mass = 2.148", "mass = -1.0", 1), "rover.mass"),
        (
            "type.toml",
            {
                // The second wheel's resistance.
                let at = scenario.match_indices("resistance = 4.0").nth(1).unwrap().0;
                format!("{}resistance = \"x\"{}", &scenario[..at], &scenario[at + 16..])
            },
            "rover.wheels[1].motor.resistance: invalid type: string \"x\", expected f64 (line",
        ),
    ] {
        let file = dir.join(name);
        std::fs::write(&file, text).unwrap();
        assert_bad_input(&["run", file.to_str().unwrap(), "--out", o], &out, expect);
    }
    // A slope sweep written before it became a grid: refused, with the axis to write instead.
    let sweep = String::from_utf8(rover(&["show", "slope-sweep"]).stdout).unwrap();
    let grid_axis = sweep.find("# A grid axis").unwrap();
    let old =
        format!("{}[sweep]\nfrom_deg = 0.0\nto_deg = 35.0\nstep_deg = 1.0\nuphill_deg = 90.0\n", &sweep[..grid_axis]);
    let file = dir.join("old-slope-sweep.toml");
    std::fs::write(&file, old).unwrap();
    for expect in [
        "old-slope-sweep.toml: sweep: `from_deg`, `to_deg`, `step_deg`, `uphill_deg`: the old slope-sweep shorthand",
        "[[sweep.axis]] with path = \"environment.terrain.slope_deg\", from = 0.0, to = 35.0, step = 1.0",
        "put uphill_deg = 90.0 in [environment.terrain] beside kind = \"inclined-plane\"",
    ] {
        assert_bad_input(&["run", file.to_str().unwrap(), "--out", o], &out, expect);
    }
    // `rover compare` names the file and line of an out-of-range value too.
    let range = dir.join("range.toml");
    assert_bad_input(&["compare", range.to_str().unwrap(), "--out", o], &out, &range_error);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn command_line_errors_are_one_line_with_exit_code_2() {
    // What clap refuses (an unknown value, option or command, a missing argument) is bad
    // input like any other: one line, exit code 2, nothing written.
    let dir = temp_dir("usage");
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    for (args, expect) in [
        (vec!["run", "straight-line", "--friction", "nope", "--out", o], "invalid value 'nope' for '--friction"),
        (vec!["run", "straight-line", "--frction", "slip", "--out", o], "a similar argument exists: '--friction'"),
        (vec!["run", "--out", o], "<SCENARIO>"),
        (vec!["run", "straight-line", "--out"], "a value is required for '--out"),
        (vec!["run", "slope-sweep", "--resume", "--force", "--out", o], "cannot be used with"),
        (vec!["nope"], "unrecognized subcommand 'nope'"),
        (vec!["compare", "straight-line", "--friction", "slip,nope", "--out", o], "unknown model `nope`"),
    ] {
        assert_bad_input(&args, &out, expect);
    }
}

#[test]
fn compare_writes_a_table_and_figures_and_refuses_to_mix_results() {
    // Two tyres on the slip model plus the torque model: three rows; a second run into the
    // same place must not silently mix with the first.
    let dir = temp_dir("compare");
    std::fs::create_dir_all(&dir).unwrap();
    let text = String::from_utf8(rover(&["show", "straight-line"]).stdout)
        .unwrap()
        .replace("duration = 40.0", "duration = 1.0");
    let file = dir.join("short.toml");
    std::fs::write(&file, text.replace("name = \"straight-line\"", "name = \"short\"")).unwrap();
    let out = dir.join("out");
    let args = [
        "compare",
        file.to_str().unwrap(),
        "--tyre",
        "linear,burckhardt:wet-asphalt",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ];
    let first = rover(&args);
    assert!(first.status.success(), "{}", String::from_utf8_lossy(&first.stderr));
    let table = std::fs::read_to_string(out.join("compare/short/compare.csv")).unwrap();
    assert_eq!(table.lines().count(), 1 + 3, "{table}");
    assert!(table.contains("burckhardt:wet-asphalt") && table.contains("torque,-"));
    for figure in ["compare_paths.png", "compare_paths.svg", "compare_speeds.png", "compare_speeds.svg", "compare.md"] {
        assert!(out.join("compare/short").join(figure).exists(), "{figure}");
    }
    let again = rover(&args);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
    let other = dir.join("other");
    let bad = rover(&["compare", file.to_str().unwrap(), "--tyre", "no-such-tyre", "--out", other.to_str().unwrap()]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("no-such-tyre"));
    assert!(!other.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_second_run_into_the_same_place_is_refused_unless_forced() {
    // New results must never be silently mixed with earlier ones.
    let dir = temp_dir("force");
    std::fs::create_dir_all(&dir).unwrap();
    let text = String::from_utf8(rover(&["show", "straight-line"]).stdout)
        .unwrap()
        .replace("duration = 40.0", "duration = 0.5");
    let file = dir.join("short.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    let args = ["run", file.to_str().unwrap(), "--friction", "torque", "--out", out.to_str().unwrap(), "--quiet"];
    assert!(rover(&args).status.success());
    let again = rover(&args);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
    let mut forced = args.to_vec();
    forced.push("--force");
    assert!(rover(&forced).status.success());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Every file under `dir`, by path relative to it, with its bytes.
/// The temporary files (`.NAME.XXXXXX.tmp`) in `dir`, if it exists.
fn temporaries(dir: &Path) -> Vec<String> {
    let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
    entries
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|name| name.starts_with('.') && name.ends_with(".tmp"))
        .collect()
}

fn files(dir: &Path) -> std::collections::BTreeMap<std::path::PathBuf, Vec<u8>> {
    let mut out = std::collections::BTreeMap::new();
    let mut pending = vec![dir.to_path_buf()];
    while let Some(folder) = pending.pop() {
        for entry in std::fs::read_dir(&folder).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                pending.push(path);
            } else {
                out.insert(path.strip_prefix(dir).unwrap().to_path_buf(), std::fs::read(&path).unwrap());
            }
        }
    }
    out
}

fn assert_same_files(a: &Path, b: &Path) {
    let (a, b) = (files(a), files(b));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>(), "the same files");
    for (path, bytes) in &a {
        assert!(bytes == &b[path], "{} differs", path.display());
    }
}

#[test]
fn the_same_input_gives_byte_identical_files_at_any_thread_count() {
    // Results are data: two runs of the same input, and a sweep on 1 or 2 threads, must write
    // exactly the same bytes (no wall-clock time, no order that depends on scheduling).
    let dir = temp_dir("identical");
    std::fs::create_dir_all(&dir).unwrap();
    let shown = |name: &str| String::from_utf8(rover(&["show", name]).stdout).unwrap();
    let single = dir.join("single.toml");
    std::fs::write(&single, shown("straight-line").replace("duration = 40.0", "duration = 1.0")).unwrap();
    let sweep = dir.join("sweep.toml");
    let text = shown("slope-sweep")
        .replace("duration = 200.0", "duration = 2.0")
        .replace("\nto = 35.0", "\nto = 20.0")
        .replace("\nstep = 1.0", "\nstep = 10.0");
    std::fs::write(&sweep, text).unwrap();
    let run = |file: &Path, out: &Path, threads: &str| {
        let status = Command::new(env!("CARGO_BIN_EXE_rover"))
            .args(["run", file.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"])
            .env("RAYON_NUM_THREADS", threads)
            .status()
            .unwrap();
        // The short sweep's runs stop at their time limit (exit code 3): results all the same.
        assert!(matches!(status.code(), Some(0 | 3)), "{}: {status}", file.display());
    };
    for (file, name) in [(&single, "single"), (&sweep, "sweep")] {
        let (a, b) = (dir.join(format!("{name}-a")), dir.join(format!("{name}-b")));
        run(file, &a, "1");
        run(file, &b, "2");
        assert!(files(&a).len() >= 4, "{name}: {:?}", files(&a).keys());
        assert_same_files(&a, &b);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A short copy of a built-in scenario in `dir`, named `name.toml`.
fn short_copy(dir: &Path, builtin: &str, name: &str, duration: &str) -> std::path::PathBuf {
    let text = String::from_utf8(rover(&["show", builtin]).stdout).unwrap();
    let line = text.lines().find(|l| l.starts_with("duration = ")).unwrap();
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(&file, text.replacen(line, &format!("duration = {duration}"), 1)).unwrap();
    file
}

#[test]
fn exit_codes_follow_one_rule() {
    // 0 done, 3 done but a run missed its goal, 2 refused with nothing written, 1 a failure
    // while writing; each from the command a user would type.
    let dir = temp_dir("exit-codes");
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("out");
    let o = out.to_str().unwrap();

    let line = short_copy(&dir, "straight-line", "line", "0.5");
    let done = rover(&["run", line.to_str().unwrap(), "--friction", "torque", "--out", o, "--quiet"]);
    assert_eq!(done.status.code(), Some(0), "{}", String::from_utf8_lossy(&done.stderr));

    // Five seconds of a mission that needs eighty: every file written, the goal missed.
    let serpentine = short_copy(&dir, "serpentine-2d", "serpentine", "5.0");
    let missed = rover(&["run", serpentine.to_str().unwrap(), "--friction", "slip", "--out", o, "--quiet"]);
    assert_eq!(missed.status.code(), Some(3));
    let stderr = String::from_utf8_lossy(&missed.stderr);
    assert!(stderr.contains("missed its goal") && stderr.contains("0 of 6 waypoints"), "{stderr}");
    let summary = std::fs::read_to_string(out.join("serpentine/slip/summary.json")).unwrap();
    assert!(summary.contains("\"completed\": false"), "{summary}");
    assert!(out.join("serpentine/slip/timeseries.csv").is_file());

    // An --out below a file cannot hold results: refused before anything runs.
    let file = dir.join("a-file");
    std::fs::write(&file, "").unwrap();
    let below = file.join("out");
    let refused = rover(&["run", line.to_str().unwrap(), "--out", below.to_str().unwrap()]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("is a file, not a folder"));
    assert_eq!(std::fs::read(&file).unwrap(), b"", "nothing written");

    // The summary's place taken by a folder: the run goes ahead and its last write fails.
    let blocked = out.join("line/slip/summary.json");
    std::fs::create_dir_all(&blocked).unwrap();
    let failed = rover(&["run", line.to_str().unwrap(), "--friction", "slip", "--out", o, "--resume"]);
    assert_eq!(failed.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&failed.stderr);
    assert!(stderr.contains("summary.json"), "{stderr}");
    assert_eq!(temporaries(&out.join("line/slip")), Vec::<String>::new(), "no temporary file left");

    // `rover --help` states the rule.
    let help = String::from_utf8(rover(&["--help"]).stdout).unwrap();
    for code in ["0 ", "1 ", "2 ", "3 ", "130 "] {
        assert!(help.lines().any(|l| l.trim_start().starts_with(code)), "exit code {code}in --help:\n{help}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn ctrl_c_stops_the_run_removes_its_unfinished_files_and_says_how_to_continue() {
    // Ten simulated hours would take minutes: Ctrl-C must end it at the next control period.
    let dir = temp_dir("ctrl-c");
    std::fs::create_dir_all(&dir).unwrap();
    let long = short_copy(&dir, "straight-line", "long", "36000.0");
    let out = dir.join("out");
    let child = Command::new(env!("CARGO_BIN_EXE_rover"))
        .args(["run", long.to_str().unwrap(), "--friction", "slip", "--out", out.to_str().unwrap()])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until the run is writing its time series, then interrupt it as a terminal would.
    let run_dir = out.join("long/slip");
    let writing = || temporaries(&run_dir).iter().any(|name| name.starts_with(".timeseries.csv."));
    let started = std::time::Instant::now();
    while !writing() && started.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    assert!(writing(), "the run never started writing");
    let status = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(status.success());
    let output = child.wait_with_output().unwrap();
    assert_eq!(output.status.code(), Some(130));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("interrupted: 0 finished runs kept"), "{stderr}");
    assert!(stderr.contains("--resume"), "{stderr}");
    assert_eq!(temporaries(&run_dir), Vec::<String>::new(), "the unfinished time series is removed");
    assert!(!out.join("long/slip/timeseries.csv").exists() && !out.join("long/slip/summary.json").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unknown_scenario_gets_the_nearest_name_and_the_full_list() {
    let out = rover(&["run", "serpentine3d"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("did you mean `serpentine-3d`?"), "{stderr}");
    assert!(stderr.contains("paper, straight-line"), "{stderr}");
    let paper = rover(&["run", "papper"]);
    assert!(String::from_utf8_lossy(&paper.stderr).contains("did you mean `paper`?"));
}

#[test]
fn the_readme_walk_through_works_line_by_line() {
    // A newcomer runs the README's rover commands in order, in one folder, right after the
    // first one: none may fail (exit 0), and each writes where the README says.
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md")).unwrap();
    let prefix = "cargo run --release --bin rover -- ";
    // (command, the exit code it must give: 3 where the README's comment says so).
    let commands: Vec<(&str, i32)> = readme
        .lines()
        .filter_map(|l| l.strip_prefix(prefix))
        .map(|l| {
            let (command, comment) = l.split_once("  #").unwrap_or((l, ""));
            (command.trim(), if comment.contains("(exit 3)") { 3 } else { 0 })
        })
        .collect();
    assert!(commands.len() >= 6, "{commands:?}");
    assert!(commands[0].0.starts_with("run paper"), "the first command is the paper job: {commands:?}");
    let dir = temp_dir("readme");
    std::fs::create_dir_all(&dir).unwrap();
    for &(command, code) in &commands {
        let line = format!("{} {command}", env!("CARGO_BIN_EXE_rover"));
        let output = Command::new("sh").arg("-c").arg(&line).current_dir(&dir).output().unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(code), "`rover {command}`: {stderr}");
        if let Some(svg) = command.split_whitespace().skip_while(|w| *w != "--plot").nth(1) {
            assert!(String::from_utf8_lossy(&output.stdout).contains(svg), "`rover {command}` names its file");
        }
    }
    for written in [
        "out/paper/report.html",
        "out/serpentine-3d/slip/summary.json",
        "my.toml",
        "out/my/slip/summary.json",
        "out/serpentine-mc/slip/report.html",
        "rover.fmu",
    ] {
        assert!(dir.join(written).is_file(), "{written}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn force_replaces_earlier_results_and_leaves_nothing_of_them_behind() {
    // The earlier results are renamed away at once and removed while the new run computes:
    // after the command, only the new run's files are there, under the usual names.
    let dir = temp_dir("force-discard");
    let out = dir.to_str().unwrap();
    assert!(rover(&["run", "straight-line", "--friction", "both", "--out", out, "--quiet"]).status.success());
    let stale = dir.join("straight-line").join("slip").join("stale.txt");
    std::fs::write(&stale, "from before").unwrap();
    assert!(
        rover(&["run", "straight-line", "--friction", "both", "--out", out, "--quiet", "--force"]).status.success()
    );
    assert!(!stale.exists(), "the earlier results are gone");
    let mut names: Vec<String> = std::fs::read_dir(dir.join("straight-line"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["slip", "torque"], "no hidden leftovers");
    for kind in ["slip", "torque"] {
        assert!(dir.join("straight-line").join(kind).join("timeseries.csv").is_file());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
