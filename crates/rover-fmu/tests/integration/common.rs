//! Driving an instance as a co-simulation master does, and recording a CLI run.

use rover_fmu::{Instance, Variables};
use rover_scenarios::{FrictionKind, RunObserver, Scenario, ScenarioError, run, to_toml};
use rover_sim::Snapshot;

/// The outputs compared: every output of the FMU.
pub fn output_names(variables: &Variables) -> Vec<String> {
    variables.all().iter().filter(|v| v.causality == rover_fmu::Causality::Output).map(|v| v.name.clone()).collect()
}

/// An instance of `scenario`, initialised with its defaults.
pub fn started(scenario: &Scenario, friction: &str) -> Instance {
    let mut instance = Instance::new(&to_toml(scenario).unwrap(), &scenario.name, friction).unwrap();
    instance.setup_experiment(0.0).unwrap();
    instance.enter_initialization().unwrap();
    instance.exit_initialization().unwrap();
    instance
}

/// The value reference of `name`.
pub fn vr(instance: &Instance, name: &str) -> u32 {
    instance.variables().by_name(name).unwrap_or_else(|| panic!("no variable {name}")).value_reference
}

/// Every control instant of a CLI run (`rover run`'s rows), as snapshots.
#[derive(Default)]
pub struct Recorder(pub Vec<Snapshot>);

impl RunObserver for Recorder {
    fn record(&mut self, snapshot: &Snapshot) -> Result<(), ScenarioError> {
        self.0.push(snapshot.clone());
        Ok(())
    }
}

/// The rows `rover run` writes for `scenario` with `kind`.
pub fn cli_rows(scenario: &Scenario, kind: FrictionKind) -> Vec<Snapshot> {
    let mut recorder = Recorder::default();
    run(scenario, kind, &mut recorder).unwrap();
    recorder.0
}

/// A row's value of the output `name`, as `timeseries.csv` has it.
pub fn row_value(row: &Snapshot, name: &str) -> f64 {
    const BODY: [&str; 12] = ["x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"];
    if let Some(i) = BODY.iter().position(|b| *b == name) {
        return if i < 6 { row.eta[i] } else { row.nu[i - 6] };
    }
    let (stem, k) = name.rsplit_once('_').unwrap();
    let w = &row.wheels[k.parse::<usize>().unwrap() - 1];
    match stem {
        "omega" => w.omega,
        "i" => w.current,
        "sx" => w.contact.slip_x,
        "sy" => w.contact.slip_y,
        "fx" => w.contact.force_x,
        "fy" => w.contact.force_y,
        "fz" => w.contact.load,
        other => panic!("no column {other}"),
    }
}

/// Replays `voltages[n]` (one per wheel) over period `n`, as FMPy does with its input
/// table: outputs read at each communication point, then the inputs set, then one step of
/// `periods` control periods. Returns the outputs at each point.
pub fn replay(instance: &mut Instance, voltages: &[Vec<f64>], periods: usize, period: f64) -> Vec<Vec<f64>> {
    let names = output_names(instance.variables());
    let outputs: Vec<u32> = names.iter().map(|n| vr(instance, n)).collect();
    let inputs: Vec<u32> = (1..=voltages[0].len()).map(|k| vr(instance, &format!("V_{k}"))).collect();
    let mut rows = Vec::new();
    let mut n = 0;
    loop {
        rows.push(outputs.iter().map(|&r| instance.get_real(r).unwrap()).collect());
        if n + periods >= voltages.len() {
            break;
        }
        for (&r, &v) in inputs.iter().zip(&voltages[n]) {
            instance.set_real(r, v).unwrap();
        }
        let now = n as f64 * period;
        instance.do_step(now, periods as f64 * period).unwrap();
        n += periods;
    }
    rows
}
