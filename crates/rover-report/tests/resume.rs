//! An interrupted paper job, resumed, writes the same bytes as one that ran straight
//! through. A test binary of its own: the interrupt flag is process-wide and would stop the
//! runs of any test beside it.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use rover_report::{NoProgress, PaperOptions, PaperResults, Progress, run_paper};
use rover_scenarios::interrupt;

/// Asks for a stop once `after` pieces of work have finished, as Ctrl-C would.
struct InterruptAfter {
    after: u64,
    done: AtomicU64,
}

impl Progress for InterruptAfter {
    fn advance(&self, _what: &str) {
        if self.done.fetch_add(1, Ordering::Relaxed) + 1 == self.after {
            interrupt::request();
        }
    }
}

fn files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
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

#[test]
fn an_interrupted_paper_job_resumes_to_the_same_files() {
    let root = std::env::temp_dir().join(format!("rover-report-resume-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let (straight, resumed) = (root.join("straight"), root.join("resumed"));
    let quick = PaperOptions { quick: true, ..PaperOptions::default() };
    let results = run_paper(&straight, &quick, &NoProgress).unwrap();
    soil_section_is_in_the_report(&straight, &results);

    // Stopped in the torque model's slope sweep, after the six single runs, the slip model's
    // four slopes (--quick) and two of the torque model's: the single runs and the finished
    // sweep are kept, the torque sweep's finished points are in its journal.
    let stop = InterruptAfter { after: 6 + 4 + 2, done: AtomicU64::new(0) };
    let error = run_paper(&resumed, &quick, &stop).unwrap_err();
    assert!(error.is_interrupted(), "{error}");
    interrupt::clear();
    let kept = files(&resumed);
    let modified = |path: &Path| std::fs::metadata(resumed.join(path)).unwrap().modified().unwrap();
    let first_written: Vec<_> = kept.keys().map(|p| (p.clone(), modified(p))).collect();
    assert_eq!(kept.keys().filter(|p| p.ends_with("summary.json")).count(), 6, "{:?}", kept.keys());
    assert!(kept.keys().all(|p| p.extension().is_none_or(|e| e != "tmp")), "no temporary file: {:?}", kept.keys());
    for finished in ["slope-sweep/slip/sweep.csv", "slope-sweep/slip/parts/part-1-of-1.json"] {
        assert!(kept.contains_key(Path::new(finished)), "{finished}: {:?}", kept.keys());
    }
    let journal = Path::new("slope-sweep/torque/parts/.part-1-of-1.json.journal");
    let journal_rows = kept.get(journal).map_or(0, |text| text.split(|&b| b == b'\n').count().saturating_sub(2));
    assert!(journal_rows >= 2, "the torque sweep's journal holds its finished points: {:?}", kept.keys());
    assert!(!resumed.join("slope-sweep/torque/sweep.csv").exists());
    assert!(!resumed.join("report.html").exists());

    // Without --resume (or --force) the kept results are refused, not mixed or replaced.
    assert!(run_paper(&resumed, &quick, &NoProgress).unwrap_err().is_input_error());
    run_paper(&resumed, &PaperOptions { resume: true, ..quick }, &NoProgress).unwrap();
    let (a, b) = (files(&straight), files(&resumed));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (path, bytes) in &a {
        assert!(bytes == &b[path], "{} differs after resuming", path.display());
    }
    // The kept runs were read back, not run again: their files are the ones first written;
    // the journal has gone into the torque sweep's results.
    assert!(!resumed.join(journal).exists());
    for (path, time) in first_written.iter().filter(|(path, _)| path != journal) {
        assert_eq!(modified(path), *time, "{} rewritten", path.display());
    }
    std::fs::remove_dir_all(&root).unwrap();
}

/// The quick paper job's section on soil: the sand trap with the soil model and on rigid
/// ground, the soil slope sweep once per catalogue soil, their figures, and the report
/// showing the runs' own numbers.
fn soil_section_is_in_the_report(dir: &Path, results: &PaperResults) {
    let [soil, rigid] = results.sand_trap.as_slice() else { panic!("two sand-trap runs: {:?}", results.sand_trap) };
    assert_eq!((soil.friction.as_str(), rigid.friction.as_str()), ("soil", "slip"));
    assert!(soil.completed && rigid.completed, "{:?} {:?}", soil.failure, rigid.failure);
    let sinkage = soil.soil.as_ref().expect("the soil run's soil block").max_sinkage_m;
    assert!(sinkage > 0.0);
    assert!(soil.supply_energy_j > rigid.supply_energy_j, "the patch costs energy");
    assert!(results.missed_goals().is_empty(), "{:?}", results.missed_goals());
    let names: Vec<&str> = results.soil_sweeps.iter().map(|s| s.soil.as_str()).collect();
    let catalogue: Vec<&str> = rover_terramechanics::CATALOGUE.iter().map(|e| e.name).collect();
    assert_eq!(names, catalogue);
    for sweep in &results.soil_sweeps {
        // --quick: 0 to 30 degrees in 10 degree steps.
        let slopes: Vec<f64> = sweep.rows.iter().map(|r| r.0).collect();
        assert_eq!(slopes, [0.0, 10.0, 20.0, 30.0], "{}", sweep.soil);
        assert!(sweep.rows.iter().all(|(_, s)| s.friction == "soil" && s.soil.is_some()), "{}", sweep.soil);
        let csv = dir.join("soil-slope-sweep").join(&sweep.soil).join("soil").join("sweep.csv");
        assert!(csv.is_file(), "{}", csv.display());
    }
    assert_eq!(results.soil_sweep_rigid.len(), 4);
    let soil_claims = results.claims.iter().filter(|c| c.section == "soil").count();
    assert_eq!(soil_claims, 3);
    for name in ["soil_wheel_curves", "soil_slope_sweep", "sand_trap"] {
        for ext in ["png", "svg"] {
            assert!(dir.join("figures").join(format!("{name}.{ext}")).is_file(), "{name}.{ext}");
        }
    }
    for run in ["sand-trap/soil/summary.json", "sand-trap/slip/timeseries.csv"] {
        assert!(dir.join(run).is_file(), "{run}");
    }
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let section = &html[html.find("<h2>Soil (beyond the paper)</h2>").expect("the soil section")..];
    for expected in [
        "id=\"soil_wheel_curves\"".to_owned(),
        "id=\"sand_trap\"".to_owned(),
        "id=\"soil_slope_sweep\"".to_owned(),
        "Slope limit per soil".to_owned(),
        format!("{:.1}", soil.supply_energy_j),
        format!("{:.1}", rigid.supply_energy_j),
        format!("{:.2}", 1e3 * sinkage),
    ] {
        assert!(section.contains(&expected), "{expected} missing from the soil section");
    }
    for sweep in &results.soil_sweeps {
        assert!(section.contains(&format!("<tr><td>{}</td>", sweep.soil)), "{} has no row", sweep.soil);
    }
}
