//! The soil built-ins on the command line: listed, shown, and run with `--friction soil`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn rover(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rover")).args(args).output().expect("the rover binary runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rover-soil-scenarios-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn summary(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

/// The value of `"key": VALUE` in a pretty-printed summary, as written.
fn field<'a>(summary: &'a str, key: &str) -> &'a str {
    let start =
        summary.find(&format!("\"{key}\": ")).unwrap_or_else(|| panic!("no {key} in {summary}")) + key.len() + 4;
    summary[start..].split([',', '\n']).next().unwrap().trim()
}

fn number(summary: &str, key: &str) -> f64 {
    field(summary, key).parse().unwrap_or_else(|e| panic!("{key}: {e} in {summary}"))
}

#[test]
fn the_soil_builtins_are_listed_and_their_files_are_what_show_prints() {
    let listed = String::from_utf8(rover(&["list"]).stdout).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for name in ["sand-trap", "soil-slope-sweep"] {
        assert!(listed.lines().any(|l| l == name), "{name} not in {listed}");
        let shown = rover(&["show", name]);
        assert!(shown.status.success());
        let file = std::fs::read_to_string(root.join("scenarios").join(format!("{name}.toml"))).unwrap();
        let shown = String::from_utf8(shown.stdout).unwrap();
        // The first line that differs, not both files whole.
        let differs = shown.lines().zip(file.lines()).enumerate().find(|(_, (a, b))| a != b);
        assert_eq!(differs, None, "scenarios/{name}.toml differs from `rover show {name}` (regenerate it)");
        assert_eq!(shown.lines().count(), file.lines().count(), "scenarios/{name}.toml");
    }
}

#[test]
fn the_sand_trap_runs_with_the_soil_model_and_reports_its_sinkage() {
    let dir = temp_dir("sand-trap");
    let out = rover(&["run", "sand-trap", "--friction", "soil", "--out", dir.to_str().unwrap(), "--quiet"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let run = dir.join("sand-trap").join("soil");
    let s = summary(&run.join("summary.json"));
    assert_eq!(field(&s, "completed"), "true", "{s}");
    assert!(number(&s, "max_sinkage_m") > 0.0, "{s}");
    assert_eq!(field(&s, "immobilised"), "false", "{s}");
    let csv = std::fs::read_to_string(run.join("timeseries.csv")).unwrap();
    assert!(csv.lines().next().unwrap().ends_with("sinkage_1,sinkage_2,sinkage_3,sinkage_4"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_soil_slope_sweep_sweeps_with_the_soil_model() {
    // A copy with two slopes, to keep the test short.
    let dir = temp_dir("sweep");
    let shown = String::from_utf8(rover(&["show", "soil-slope-sweep"]).stdout).unwrap();
    let text = shown
        .replace("name = \"soil-slope-sweep\"", "name = \"short\"")
        .replacen("\nto = 30.0", "\nto = 20.0", 1)
        .replacen("\nstep = 5.0", "\nstep = 20.0", 1);
    let file = dir.join("short.toml");
    std::fs::write(&file, text).unwrap();
    let out = rover(&["run", file.to_str().unwrap(), "--friction", "soil", "--out", dir.to_str().unwrap(), "--quiet"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let table = std::fs::read_to_string(dir.join("short").join("soil").join("sweep.csv")).unwrap();
    let mut lines = table.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 2, "{table}");
    // Each point's index and slope, then its summary.
    assert_eq!(header[..3], ["point", "environment.terrain.slope_deg", "completed"], "{table}");
    assert!(rows[0].starts_with("0,0,true,") && rows[1].starts_with("1,20,"), "{table}");
    let sinkage = header.iter().position(|&c| c == "max_sinkage_m").expect("a soil sweep's sinkage column");
    let level: f64 = rows[0].split(',').nth(sinkage).unwrap().parse().unwrap();
    assert!(level > 0.0, "{table}");
    std::fs::remove_dir_all(&dir).unwrap();
}
