//! The FMU's instance against `rover run` without files (docs/performance.md, "The FMU"):
//! the straight line in communication steps of one control period, every output read at
//! every point, as FMPy's loop does, but without Python in between.

use criterion::{Criterion, criterion_group, criterion_main};
use rover_fmu::{Causality, Instance};
use rover_scenarios::{Discard, FrictionKind, builtin, run, to_toml};

const TABLE_ONE: [f64; 8] = [10.0, 6.0, 2.0, 0.0, -2.0, -6.0, -10.0, 0.0];

fn fmu(c: &mut Criterion) {
    let mut group = c.benchmark_group("fmu");
    group.sample_size(10);
    let mut stepwise = builtin("straight-line").unwrap();
    stepwise.simulation.input_lookahead = false;
    group.bench_function("straight-line/rover-run-stepwise", |b| {
        b.iter(|| run(&stepwise, FrictionKind::Slip, &mut Discard).unwrap())
    });
    let text = to_toml(&builtin("straight-line").unwrap()).unwrap();
    group.bench_function("straight-line/instance", |b| {
        b.iter(|| {
            let mut instance = Instance::new(&text, "straight-line", "slip").unwrap();
            instance.enter_initialization().unwrap();
            instance.exit_initialization().unwrap();
            let outputs: Vec<u32> = instance
                .variables()
                .all()
                .iter()
                .filter(|v| v.causality == Causality::Output)
                .map(|v| v.value_reference)
                .collect();
            let mut sum = 0.0;
            for n in 0..4000_u32 {
                for k in 1..=4 {
                    instance.set_real(k, TABLE_ONE[(n / 500) as usize]).unwrap();
                }
                instance.do_step(f64::from(n) * 0.01, 0.01).unwrap();
                for &r in &outputs {
                    sum += instance.get_real(r).unwrap();
                }
            }
            sum
        })
    });
    group.finish();
}

criterion_group!(benches, fmu);
criterion_main!(benches);
