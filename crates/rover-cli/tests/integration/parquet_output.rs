//! `--format parquet`: the time series as `timeseries.parquet` (not CSV) with the CSV run's
//! values bit for bit, and the tables of runs as `.parquet` beside their CSV files.

use std::path::PathBuf;
use std::process::Command;

use rover_scenarios::columnar::{ColumnData, SCENARIO_TOML_KEY, read_table};

fn rover(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_rover")).args(args).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rover-parquet-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_parquet_time_series_holds_the_csv_runs_values_bit_for_bit() {
    let dir = temp_dir("series");
    let (csv_out, pq_out) = (dir.join("csv"), dir.join("pq"));
    rover(&["run", "straight-line", "--friction", "slip", "--out", csv_out.to_str().unwrap(), "--quiet"]);
    rover(&[
        "run",
        "straight-line",
        "--friction",
        "slip",
        "--out",
        pq_out.to_str().unwrap(),
        "--quiet",
        "--format",
        "parquet",
    ]);
    let folder = pq_out.join("straight-line/slip");
    assert!(!folder.join("timeseries.csv").exists());
    let (columns, metadata) = read_table(&folder.join("timeseries.parquet")).unwrap();
    let text = std::fs::read_to_string(csv_out.join("straight-line/slip/timeseries.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(columns.iter().map(|c| c.name.as_str()).collect::<Vec<_>>(), header);
    for (j, column) in columns.iter().enumerate() {
        let ColumnData::F64(values) = &column.data else { panic!("{} is not DOUBLE", column.name) };
        assert_eq!(values.len(), rows.len());
        assert!(values.iter().zip(&rows).all(|(v, row)| v.to_bits() == row[j].to_bits()), "{}", column.name);
    }
    let scenario = metadata.iter().find(|(k, _)| k == SCENARIO_TOML_KEY).map(|(_, v)| v.clone()).unwrap();
    assert_eq!(
        rover_scenarios::from_toml(&scenario, "meta").unwrap(),
        rover_scenarios::builtin("straight-line").unwrap()
    );
    // The summaries are the same file.
    assert_eq!(
        std::fs::read(folder.join("summary.json")).unwrap(),
        std::fs::read(csv_out.join("straight-line/slip/summary.json")).unwrap()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
