//! The Parquet files (`columnar`): the time series against the in-memory columns and the CSV
//! header, bit for bit, read back with the `parquet` crate's own reader; tables of every
//! column type; the same bytes for the same input; atomic writes that leave nothing behind on
//! failure; a grid's table of runs with the columns of its `sweep.csv`.

use std::path::{Path, PathBuf};

use ::parquet::basic::{Compression, Repetition, Type as PhysicalType};
use ::parquet::file::reader::{FileReader, SerializedFileReader};
use ::parquet::record::RowAccessor;
use rover_scenarios::columnar::{
    self, CREATED_BY, Column, ColumnData, ParquetTimeseriesWriter, ROW_GROUP_ROWS, SCENARIO_HASH_KEY,
    SCENARIO_TOML_KEY, read_table,
};
use rover_scenarios::monte_carlo::files::{samples_csv, write_samples_parquet};
use rover_scenarios::monte_carlo::{SampleRow, Study};
use rover_scenarios::output::{RowLayout, TimeseriesColumns};
use rover_scenarios::{
    FrictionKind, RunObserver, RunSummary, SLOPE_PATH, ScenarioError, SweepAxis, SweepConfig, builtin, run, run_to_dir,
    to_toml,
};
use rover_sim::{Snapshot, WheelSnapshot};

/// A fresh, empty folder of this test's own.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rover-parquet-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The names of the files in `dir`.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

/// Feeds a run to two observers.
struct Tee<'a>(&'a mut dyn RunObserver, &'a mut dyn RunObserver);

impl RunObserver for Tee<'_> {
    fn start(&mut self, layout: &RowLayout) -> Result<(), ScenarioError> {
        self.0.start(layout)?;
        self.1.start(layout)
    }

    fn record(&mut self, snapshot: &Snapshot) -> Result<(), ScenarioError> {
        self.0.record(snapshot)?;
        self.1.record(snapshot)
    }
}

/// The scenario's metadata as a caller gives it, with one key of its own.
fn metadata(toml: &str) -> Vec<(String, String)> {
    vec![
        (SCENARIO_TOML_KEY.to_string(), toml.to_string()),
        (SCENARIO_HASH_KEY.to_string(), "0123456789abcdef".to_string()),
        ("rover.friction".to_string(), "slip".to_string()),
    ]
}

/// Runs 2 s of `straight-line` with the slip model into `path`, returning the columns in memory.
fn write_straight_line(path: &Path) -> (TimeseriesColumns, Vec<(String, String)>) {
    let mut scenario = builtin("straight-line").unwrap();
    scenario.duration = 2.0;
    let metadata = metadata(&to_toml(&scenario).unwrap());
    let mut writer = ParquetTimeseriesWriter::create(path, &metadata).unwrap();
    let mut columns = TimeseriesColumns::default();
    run(&scenario, FrictionKind::Slip, &mut Tee(&mut writer, &mut columns)).unwrap();
    writer.finish().unwrap();
    (columns, metadata)
}

#[test]
fn the_time_series_reads_back_bit_for_bit_under_the_csv_names_with_its_metadata() {
    // The Parquet file is the CSV file's table in another encoding: the same columns under
    // the same names, and the very bits that the run produced (the CSV's numbers read back
    // to them exactly, see columns.rs).
    let dir = scratch("timeseries");
    let path = dir.join("timeseries.parquet");
    let (columns, metadata) = write_straight_line(&path);
    assert_eq!(listing(&dir), ["timeseries.parquet"], "no temporary file is left");

    let mut scenario = builtin("straight-line").unwrap();
    scenario.duration = 2.0;
    run_to_dir(&scenario, FrictionKind::Slip, &dir.join("csv")).unwrap();
    let csv = std::fs::read_to_string(dir.join("csv/timeseries.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();

    let reader = SerializedFileReader::new(std::fs::File::open(&path).unwrap()).unwrap();
    let file = reader.metadata().file_metadata();
    let schema = file.schema_descr();
    let names: Vec<String> = schema.columns().iter().map(|c| c.name().to_string()).collect();
    assert_eq!(names, header);
    assert_eq!(names, columns.names);
    for column in schema.columns() {
        assert_eq!(column.physical_type(), PhysicalType::DOUBLE, "{}", column.name());
        assert_eq!(column.self_type().get_basic_info().repetition(), Repetition::REQUIRED, "{}", column.name());
    }
    assert_eq!(file.created_by(), Some(CREATED_BY));
    let pairs: Vec<(String, String)> = file
        .key_value_metadata()
        .unwrap()
        .iter()
        .map(|kv| (kv.key.clone(), kv.value.clone().unwrap_or_default()))
        .collect();
    assert_eq!(pairs, metadata);
    for group in reader.metadata().row_groups() {
        assert!(group.columns().iter().all(|c| matches!(c.compression(), Compression::ZSTD(_))));
    }

    let rows = columns.values[0].len();
    assert_eq!(usize::try_from(file.num_rows()).unwrap(), rows);
    assert!(rows > 100, "{rows} rows");
    for (i, row) in reader.get_row_iter(None).unwrap().enumerate() {
        let row = row.unwrap();
        for (j, values) in columns.values.iter().enumerate() {
            assert_eq!(row.get_double(j).unwrap().to_bits(), values[i].to_bits(), "row {i}, {}", names[j]);
        }
    }

    // Our own reader gives the same.
    let (table, pairs) = read_table(&path).unwrap();
    assert_eq!(pairs, metadata);
    assert_eq!(table.iter().map(|c| c.name.as_str()).collect::<Vec<_>>(), header);
    for (column, values) in table.iter().zip(&columns.values) {
        let ColumnData::F64(read) = &column.data else { panic!("{} is not DOUBLE", column.name) };
        assert!(read.iter().zip(values).all(|(a, b)| a.to_bits() == b.to_bits()), "{}", column.name);
        assert_eq!(read.len(), values.len());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn long_series_are_written_in_bounded_row_groups() {
    // The writer keeps one row group in memory: a run of more rows than that is split.
    let dir = scratch("row-groups");
    let path = dir.join("long.parquet");
    let layout = RowLayout { wheels: 2, sinkage: true };
    let rows = 2 * ROW_GROUP_ROWS + 1000;
    let mut writer = ParquetTimeseriesWriter::create(&path, &[]).unwrap();
    writer.start(&layout).unwrap();
    let mut snapshot = Snapshot { wheels: vec![WheelSnapshot::default(); 2], ..Snapshot::default() };
    for i in 0..rows {
        snapshot.t = i as f64 * 0.01;
        snapshot.wheels[1].contact.sinkage = -(i as f64);
        writer.record(&snapshot).unwrap();
    }
    writer.finish().unwrap();
    let reader = SerializedFileReader::new(std::fs::File::open(&path).unwrap()).unwrap();
    let sizes: Vec<i64> = reader.metadata().row_groups().iter().map(|g| g.num_rows()).collect();
    let full = i64::try_from(ROW_GROUP_ROWS).unwrap();
    assert_eq!(sizes, [full, full, 1000]);
    let (table, _) = read_table(&path).unwrap();
    assert_eq!(table.len(), 13 + 2 * 11 + 2);
    assert_eq!(table.last().unwrap().name, "sinkage_2");
    let ColumnData::F64(t) = &table[0].data else { panic!("t is not DOUBLE") };
    let ColumnData::F64(sinkage) = &table.last().unwrap().data else { panic!("sinkage_2 is not DOUBLE") };
    assert_eq!(t.len(), rows);
    assert!((0..rows).all(|i| t[i].to_bits() == (i as f64 * 0.01).to_bits()));
    assert!((0..rows).all(|i| sinkage[i].to_bits() == (-(i as f64)).to_bits()));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A table of every column type, with the values that are easy to get wrong.
fn every_type() -> Vec<Column> {
    let column = |name: &str, data| Column { name: name.to_string(), data };
    vec![
        column(
            "x",
            ColumnData::F64(vec![-0.0, 0.0, f64::from_bits(0x7ff8_0000_dead_beef), f64::MIN_POSITIVE / 2.0, 1e300]),
        ),
        column("n", ColumnData::I64(vec![i64::MIN, -1, 0, 1, i64::MAX])),
        column("ok", ColumnData::Bool(vec![true, false, false, true, true])),
        column(
            "why",
            ColumnData::Text(vec![String::new(), "a, \"b\"".into(), "Größe μ".into(), "x\ny".into(), "".into()]),
        ),
    ]
}

#[test]
fn a_table_of_every_type_reads_back_as_written() {
    let dir = scratch("table");
    let path = dir.join("table.parquet");
    let columns = every_type();
    let metadata = vec![("rover.study".to_string(), "monte-carlo".to_string()), ("empty".to_string(), String::new())];
    columnar::write_table(&path, &columns, &metadata).unwrap();
    assert_eq!(listing(&dir), ["table.parquet"]);
    let (read, pairs) = read_table(&path).unwrap();
    assert_eq!(pairs, metadata);
    assert_eq!(read.len(), columns.len());
    for (a, b) in read.iter().zip(&columns) {
        assert_eq!(a.name, b.name);
        match (&a.data, &b.data) {
            // By the bits: -0.0 and a NaN's payload too.
            (ColumnData::F64(a), ColumnData::F64(b)) => {
                assert_eq!(
                    a.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                    b.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
                );
            }
            (ColumnData::I64(a), ColumnData::I64(b)) => assert_eq!(a, b),
            (ColumnData::Bool(a), ColumnData::Bool(b)) => assert_eq!(a, b),
            (ColumnData::Text(a), ColumnData::Text(b)) => assert_eq!(a, b),
            _ => panic!("{}: another type read back", a.name),
        }
    }
    // The types, as the format names them.
    let reader = SerializedFileReader::new(std::fs::File::open(&path).unwrap()).unwrap();
    let schema = reader.metadata().file_metadata().schema_descr_ptr();
    let types: Vec<PhysicalType> = schema.columns().iter().map(|c| c.physical_type()).collect();
    assert_eq!(types, [PhysicalType::DOUBLE, PhysicalType::INT64, PhysicalType::BOOLEAN, PhysicalType::BYTE_ARRAY]);
    assert_eq!(schema.column(3).logical_type_ref(), Some(&::parquet::basic::LogicalType::String));

    // No rows: the columns and their types all the same.
    let empty: Vec<Column> = columns.iter().map(|c| Column { name: c.name.clone(), data: emptied(&c.data) }).collect();
    columnar::write_table(&path, &empty, &[]).unwrap();
    assert_eq!(read_table(&path).unwrap(), (empty, vec![]));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The same type with no values.
fn emptied(data: &ColumnData) -> ColumnData {
    match data {
        ColumnData::F64(_) => ColumnData::F64(Vec::new()),
        ColumnData::I64(_) => ColumnData::I64(Vec::new()),
        ColumnData::Bool(_) => ColumnData::Bool(Vec::new()),
        ColumnData::Text(_) => ColumnData::Text(Vec::new()),
    }
}

#[test]
fn the_same_input_gives_the_same_bytes() {
    // Result files depend on the input alone (docs/output.md): no time stamp, no writer
    // version of the library, no hash-table order reaches the file.
    let dir = scratch("bytes");
    let (a, b) = (dir.join("a.parquet"), dir.join("b.parquet"));
    write_straight_line(&a);
    write_straight_line(&b);
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    let metadata = metadata("name = \"t\"");
    columnar::write_table(&a, &every_type(), &metadata).unwrap();
    columnar::write_table(&b, &every_type(), &metadata).unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_path_that_cannot_be_written_is_an_io_error_naming_it_and_leaves_nothing() {
    let dir = scratch("unwritable");
    let path = dir.join("missing").join("t.parquet");
    let shown = path.display().to_string();
    let is_io = |e: ScenarioError| matches!(e, ScenarioError::Io { path, .. } if path == shown);
    assert!(is_io(ParquetTimeseriesWriter::create(&path, &[]).unwrap_err()));
    assert!(is_io(columnar::write_table(&path, &every_type(), &[]).unwrap_err()));
    assert!(is_io(read_table(&path).unwrap_err()));
    // A folder in the file's place: the rename fails after everything was written.
    let folder = dir.join("taken.parquet");
    std::fs::create_dir(&folder).unwrap();
    let error = columnar::write_table(&folder, &every_type(), &[]).unwrap_err();
    assert!(matches!(error, ScenarioError::Io { ref path, .. } if *path == folder.display().to_string()), "{error}");
    // Columns of different lengths: refused before anything is created.
    let mut uneven = every_type();
    uneven[2].data = ColumnData::Bool(vec![true]);
    let error = columnar::write_table(&dir.join("uneven.parquet"), &uneven, &[]).unwrap_err();
    assert!(error.to_string().contains("column ok has 1 rows"), "{error}");
    // Not a Parquet file.
    std::fs::write(dir.join("text.parquet"), "t,x\n0,1\n").unwrap();
    assert!(matches!(read_table(&dir.join("text.parquet")), Err(ScenarioError::Io { .. })));
    assert_eq!(listing(&dir), ["taken.parquet", "text.parquet"]);
    assert!(listing(&folder).is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_writer_dropped_before_finish_leaves_nothing() {
    // An interrupted or failed run must not leave a file that looks finished, nor a
    // temporary one.
    let dir = scratch("dropped");
    let mut scenario = builtin("straight-line").unwrap();
    scenario.duration = 0.5;
    let mut writer = ParquetTimeseriesWriter::create(&dir.join("t.parquet"), &[]).unwrap();
    run(&scenario, FrictionKind::Slip, &mut writer).unwrap();
    assert_eq!(listing(&dir).len(), 1, "the temporary file is there while the writer is");
    drop(writer);
    assert!(listing(&dir).is_empty(), "{:?}", listing(&dir));
    // A row before the layout is an error, not a panic.
    let mut writer = ParquetTimeseriesWriter::create(&dir.join("t.parquet"), &[]).unwrap();
    assert!(matches!(writer.record(&Snapshot::default()), Err(ScenarioError::Io { .. })));
    drop(writer);
    assert!(listing(&dir).is_empty());
    // Finished without a run, it is a file with no columns.
    ParquetTimeseriesWriter::create(&dir.join("t.parquet"), &[]).unwrap().finish().unwrap();
    assert_eq!(read_table(&dir.join("t.parquet")).unwrap(), (vec![], vec![]));
    std::fs::remove_file(dir.join("t.parquet")).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Summaries of three runs, one of them of the soil model, one that failed with a quoted reason.
fn summaries() -> Vec<RunSummary> {
    let base = r#""scenario":"s","friction":"slip","tyre":"t","integrator":"i","sim_time_s":12.25,"steps":3,
        "integrator_steps":4,"rejected_steps":0,"rhs_evals":9,"waypoints_reached":3,"waypoints_total":7,
        "max_sideslip_deg":1.5e-7,"max_cross_track_m":0.1,"mean_slip_turning":0.3333333333333333,
        "mean_slip_straight":0.25,"supply_energy_j":1234.5,"lift_off_steps":0,"load_unconverged_steps":17,
        "final":{"x":1,"y":2,"psi":0,"u":0,"v":0}"#;
    let soil = r#""soil":{"max_sinkage_m":0.0125,"max_sinkage_wheel":2,"max_sinkage_t_s":3.0,"immobilised":true,
        "immobilised_at_s":4.0,"immobilised_cause":"embedded"}"#;
    let parse = |extra: &str| serde_json::from_str::<RunSummary>(&format!("{{{base},{extra}}}")).unwrap();
    vec![
        parse(r#""completed":true,"failure":null"#),
        parse(r#""completed":false,"failure":"stopped \"here\", then""#),
        parse(&format!(r#""completed":false,"failure":"immobilised",{soil}"#)),
    ]
}

#[test]
fn a_grids_table_has_the_columns_of_its_sweep_csv_typed() {
    let dir = scratch("sweep");
    let mut scenario = builtin("serpentine-3d").unwrap();
    let slopes =
        SweepAxis { path: SLOPE_PATH.into(), values: Some(vec![-5.0, 0.0, 12.5]), from: None, to: None, step: None };
    scenario.sweep = Some(SweepConfig { axis: vec![slopes] });
    let study = Study::new(&scenario, FrictionKind::Slip).unwrap();
    let rows: Vec<SampleRow> = summaries()
        .into_iter()
        .enumerate()
        .map(|(sample, summary)| SampleRow { sample, values: study.values(sample), summary })
        .collect();
    let mut soil_rows = rows.clone();
    for row in &mut soil_rows {
        row.summary.soil = rows[2].summary.soil.clone();
    }
    for (rows, soil) in [(rows, false), (soil_rows, true)] {
        std::fs::write(dir.join("sweep.csv"), samples_csv(&study, &rows)).unwrap();
        write_samples_parquet(&dir.join("sweep.parquet"), &study, &rows).unwrap();
        let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
        let (table, pairs) = read_table(&dir.join("sweep.parquet")).unwrap();
        assert_eq!(pairs, columnar::scenario_metadata(study.scenario_toml(), FrictionKind::Slip));
        let names: Vec<&str> = table.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names.join(","), csv.lines().next().unwrap());
        assert_eq!(names.len(), if soil { 15 } else { 13 });
        let column = |name: &str| &table.iter().find(|c| c.name == name).unwrap().data;
        assert_eq!(column("point"), &ColumnData::I64(vec![0, 1, 2]));
        assert_eq!(column(SLOPE_PATH), &ColumnData::F64(vec![-5.0, 0.0, 12.5]));
        assert_eq!(column("completed"), &ColumnData::Bool(vec![true, false, false]));
        assert_eq!(column("waypoints_reached"), &ColumnData::I64(vec![3, 3, 3]));
        assert_eq!(column("load_unconverged_steps"), &ColumnData::I64(vec![17, 17, 17]));
        let failures = ["", "stopped \"here\", then", "immobilised"].map(String::from).to_vec();
        assert_eq!(column("failure"), &ColumnData::Text(failures));
        // Every number as the CSV file prints it.
        for (i, line) in csv.lines().skip(1).enumerate() {
            for (cell, c) in line.split(',').zip(&table) {
                if let ColumnData::F64(values) = &c.data {
                    assert_eq!(cell.parse::<f64>().unwrap().to_bits(), values[i].to_bits(), "{}", c.name);
                }
            }
        }
        if soil {
            assert_eq!(column("max_sinkage_m"), &ColumnData::F64(vec![0.0125; 3]));
            assert_eq!(column("immobilised"), &ColumnData::Bool(vec![true; 3]));
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
