//! The in-memory time series (`output::TimeseriesColumns`, what the Python package hands
//! out) against the file the command writes: the same names and the same bits.

use rover_scenarios::output::TimeseriesColumns;
use rover_scenarios::{FrictionKind, builtin, run, run_to_dir};

#[test]
fn the_columns_in_memory_are_the_files_bit_for_bit() {
    for (name, kind) in [
        ("straight-line", FrictionKind::Slip),
        ("straight-line", FrictionKind::Torque),
        ("serpentine-2d", FrictionKind::Slip),
    ] {
        let mut scenario = builtin(name).unwrap();
        scenario.duration = scenario.duration.min(8.0);
        let dir = std::env::temp_dir().join(format!("rover-columns-{}-{name}-{kind}", std::process::id()));
        run_to_dir(&scenario, kind, &dir).unwrap();
        let text = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        let mut columns = TimeseriesColumns::default();
        run(&scenario, kind, &mut columns).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(header, columns.names, "{name}");
        let mut rows = 0;
        for (i, line) in lines.enumerate() {
            for (j, cell) in line.split(',').enumerate() {
                let value: f64 = cell.parse().unwrap();
                assert_eq!(value.to_bits(), columns.values[j][i].to_bits(), "{name} {kind}: row {i}, {}", header[j]);
            }
            rows += 1;
        }
        assert!(rows > 100 && columns.values.iter().all(|c| c.len() == rows), "{name}: {rows} rows");
    }
}
