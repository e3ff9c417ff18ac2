//! Saving writes through a temporary file and a rename: old files are replaced whole, failures leave nothing behind.

use crate::common;

use std::fs;

use common::{scratch_dir, wheel_figure};
use rover_plot::{Figure, Panel, PlotError, Series};

#[test]
fn saving_replaces_an_old_file_and_leaves_no_temporary_files() {
    // A report that is being regenerated must never link to half a figure,
    // and the figure directory must hold only the figures afterwards.
    let dir = scratch_dir("atomic_replace");
    let path = dir.join("fig.svg");
    fs::write(&path, "old").unwrap();
    wheel_figure().save(&path).unwrap();
    assert!(fs::read_to_string(&path).unwrap().starts_with("<svg"));
    let names: Vec<String> =
        fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert_eq!(names, ["fig.svg"]);
}

#[cfg(unix)]
#[test]
fn a_figure_gets_the_permissions_of_any_file_the_user_creates() {
    // Not tempfile's owner-only 0600: a report's figures are served and shared like any
    // file the user makes (0666 less the umask).
    use std::os::unix::fs::PermissionsExt;
    let dir = scratch_dir("atomic_mode");
    let path = dir.join("fig.svg");
    wheel_figure().save(&path).unwrap();
    let plain = dir.join("plain.txt");
    fs::File::create(&plain).unwrap();
    let mode = |p: &std::path::Path| fs::metadata(p).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode(&path), mode(&plain), "{:o} against {:o}", mode(&path), mode(&plain));
}

#[test]
fn a_missing_directory_is_an_io_error_naming_the_path() {
    // The caller creates the output directory; a wrong one must be reported
    // with the path, not panic or write elsewhere.
    let dir = scratch_dir("atomic_missing_dir");
    let path = dir.join("no-such-dir").join("fig.png");
    let err = Figure::new(50, 50).panel(Panel::new().series(Series::line("u", [0.0], [0.0]))).save(&path).unwrap_err();
    assert!(matches!(err, PlotError::Io { .. }), "{err:?}");
    assert!(err.to_string().contains("no-such-dir"), "{err}");
    assert_eq!(fs::read_dir(&dir).unwrap().count(), 0);
}

#[test]
fn concurrent_saves_of_one_path_leave_one_whole_file() {
    // Two threads writing the same figure path (two runs sharing an output
    // directory) must not interleave: each writes its own temporary file.
    let dir = scratch_dir("atomic_concurrent");
    let path = dir.join("fig.png");
    let figure = wheel_figure();
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| figure.save(&path).unwrap());
        }
    });
    assert_eq!(fs::read(&path).unwrap(), figure.render_png().unwrap());
    assert_eq!(fs::read_dir(&dir).unwrap().count(), 1);
}
