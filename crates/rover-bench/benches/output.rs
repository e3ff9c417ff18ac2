//! Writing results (docs/performance.md, "Writing the time series"): the straight line's
//! time series on the slip model (4 001 rows of 57 numbers) formatted as `timeseries.csv`
//! formats it, and the whole run written to a directory as `rover run` writes it, against
//! the same run with nothing written.

use std::fmt::Write as _;
use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rover_scenarios::output::{TimeseriesColumns, push_number};
use rover_scenarios::{Discard, FrictionKind, builtin, run, run_to_dir};

fn output(c: &mut Criterion) {
    let scenario = builtin("straight-line").unwrap();
    let kind = FrictionKind::Slip;
    let mut columns = TimeseriesColumns::default();
    run(&scenario, kind, &mut columns).unwrap();
    let rows = columns.values[0].len();
    let mut group = c.benchmark_group("output");
    // The rows' numbers, as `TimeseriesWriter::record` lays them out, one row at a time
    // into a line buffer (its write to the file is in `written-run`). `rows-std`: the same
    // by the standard library's formatting, the formatter before zmij.
    group.throughput(Throughput::Elements((rows * columns.values.len()) as u64));
    let mut line = String::with_capacity(1024);
    for (name, format) in [("rows", push_number as fn(&mut String, f64)), ("rows-std", push_number_by_std)] {
        group.bench_function(format!("straight-line/slip/{name}"), |b| {
            b.iter(|| {
                let mut bytes = 0;
                for i in 0..rows {
                    line.clear();
                    for (j, column) in columns.values.iter().enumerate() {
                        if j > 0 {
                            line.push(',');
                        }
                        format(&mut line, black_box(column[i]));
                    }
                    line.push('\n');
                    bytes += black_box(&line).len();
                }
                bytes
            });
        });
    }
    // The run simulated and written (`timeseries.csv` and `summary.json`, each synced and
    // renamed into place over the previous iteration's), and the same run with its rows
    // discarded (`scenario/straight-line/slip`, here for the difference: the writing).
    group.throughput(Throughput::Elements(rows as u64));
    group.sample_size(20);
    let dir = std::env::temp_dir().join(format!("rover-bench-output-{}", std::process::id()));
    group.bench_function("straight-line/slip/written-run", |b| b.iter(|| run_to_dir(&scenario, kind, &dir).unwrap()));
    group
        .bench_function("straight-line/slip/discarded-run", |b| b.iter(|| run(&scenario, kind, &mut Discard).unwrap()));
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

/// `push_number` as it was before zmij: `{value}` where plain decimal is short, `{value:e}`
/// elsewhere (the same bytes).
fn push_number_by_std(out: &mut String, value: f64) {
    if value == 0.0 || (1e-5..1e15).contains(&value.abs()) {
        let _ = write!(out, "{value}");
    } else {
        let _ = write!(out, "{value:e}");
    }
}

criterion_group!(benches, output);
criterion_main!(benches);
