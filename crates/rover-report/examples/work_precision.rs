//! Work-precision study of the integrators on the slip model (docs/performance.md).
//!
//! Runs a scenario with each integrator at several settings, measures the error against a
//! converged reference (Rosenbrock 2(3) at rtol 1e-10) as the final-position error and the
//! worst sampled surge/sway velocity error, counts the right-hand-side evaluations (the
//! cost axis: deterministic) and times each run (median of 3, printed), and writes
//! `DIR/work_precision.csv` and `DIR/work_precision.{png,svg}`.
//!
//! `cargo run --release -p rover-report --example work_precision -- [SCENARIO] [DIR]`

use std::time::Instant;

use rover_plot::{Figure, Legend, Panel, Series};
use rover_scenarios::{FrictionKind, RunObserver, Scenario, ScenarioError, builtin, run};
use rover_sim::integrate::STIFF_MAX_STEP;
use rover_sim::{IntegratorConfig, RosenbrockSettings, Snapshot, Tolerances};

#[derive(Default)]
struct Trace {
    uv: Vec<(f64, f64)>,
    end: (f64, f64),
}

impl RunObserver for Trace {
    fn record(&mut self, s: &Snapshot) -> Result<(), ScenarioError> {
        self.uv.push((s.nu[0], s.nu[1]));
        self.end = (s.eta[0], s.eta[1]);
        Ok(())
    }
}

fn with(scenario: &Scenario, integrator: IntegratorConfig) -> Scenario {
    let mut s = scenario.clone();
    s.simulation.slip_integrator = integrator;
    s
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("straight-line", String::as_str);
    let dir = std::path::PathBuf::from(args.get(2).map_or("docs/figures", String::as_str));
    // Optional: only the methods whose label contains this (a quick look; files are still written).
    let only = args.get(3).cloned().unwrap_or_default();
    std::fs::create_dir_all(&dir)?;
    let scenario = builtin(name)?;
    let reference_config = IntegratorConfig::Rosenbrock23(RosenbrockSettings::new(
        Tolerances { rtol: 1e-10, atol: 1e-12, min_step: 1e-14, max_step: 0.01 },
        1,
    ));
    let mut reference = Trace::default();
    run(&with(&scenario, reference_config), FrictionKind::Slip, &mut reference)?;

    // The stiff default's largest step for every adaptive method: closed loop each control
    // instant ends a step anyway; open loop only Rosenbrock 2(3) steps across instants.
    let tol = |rtol: f64| Tolerances { rtol, atol: rtol * 1e-2, min_step: 1e-12, max_step: STIFF_MAX_STEP };
    let mut methods: Vec<(String, Vec<IntegratorConfig>)> = vec![
        ("RK4, fixed step".into(), [1, 2, 4, 8, 16].map(|substeps| IntegratorConfig::Rk4 { substeps }).to_vec()),
        (
            "Dormand-Prince 5(4)".into(),
            [1e-3, 1e-4, 1e-5, 1e-6, 1e-7].map(|r| IntegratorConfig::Dopri5(tol(r))).to_vec(),
        ),
    ];
    for age in [1, 5, 20, 50] {
        methods.push((
            format!("Rosenbrock 2(3), Jacobian age {age}"),
            [1e-3, 1e-4, 1e-5, 1e-6, 1e-7]
                .map(|r| IntegratorConfig::Rosenbrock23(RosenbrockSettings::new(tol(r), age)))
                .to_vec(),
        ));
    }
    for age in [20, 50] {
        methods.push((
            format!("ROS2, Jacobian age {age}"),
            [1e-3, 1e-4, 1e-5, 1e-6, 1e-7]
                .map(|r| IntegratorConfig::Ros2(RosenbrockSettings::new(tol(r), age)))
                .to_vec(),
        ));
    }
    let mut csv = String::from("method,setting,wall_s,rhs_evals,position_error_m,velocity_error_mps\n");
    let mut panel = Panel::new()
        .title(format!("{name}, slip model: error against cost"))
        .x_label("cost: right-hand-side evaluations (log10)")
        .y_label("error (log10): max(position m, velocity m/s)")
        .legend(Legend::UpperRight);
    for (label, configs) in methods.into_iter().filter(|(label, _)| label.contains(&only)) {
        let (mut xs, mut ys) = (Vec::new(), Vec::new());
        for config in configs {
            let mut times = Vec::new();
            let mut trace = Trace::default();
            let mut evals = 0;
            for _ in 0..3 {
                trace = Trace::default();
                let started = Instant::now();
                let summary = run(&with(&scenario, config), FrictionKind::Slip, &mut trace)?;
                times.push(started.elapsed().as_secs_f64());
                evals = summary.rhs_evals;
            }
            times.sort_by(f64::total_cmp);
            let wall = times[1];
            let position = (trace.end.0 - reference.end.0).hypot(trace.end.1 - reference.end.1);
            let n = trace.uv.len().min(reference.uv.len());
            let velocity = trace.uv[..n]
                .iter()
                .zip(&reference.uv[..n])
                .map(|(a, b)| (a.0 - b.0).abs().max((a.1 - b.1).abs()))
                .fold(0.0, f64::max);
            let setting = match config {
                IntegratorConfig::Rk4 { substeps } => format!("h = {} s", 0.01 / f64::from(substeps)),
                IntegratorConfig::Dopri5(t) => format!("rtol = {:e}", t.rtol),
                IntegratorConfig::Rosenbrock23(s) | IntegratorConfig::Ros2(s) => format!("rtol = {:e}", s.rtol),
            };
            csv.push_str(&format!("\"{label}\",{setting},{wall},{evals},{position:e},{velocity:e}\n"));
            println!(
                "{label:38} {setting:18} {:8.2} ms {evals:9} evals  position {position:9.2e} m  velocity {velocity:9.2e} m/s",
                1e3 * wall
            );
            let error = position.max(velocity);
            if error.is_finite() && error > 0.0 {
                xs.push((evals as f64).log10());
                ys.push(error.log10());
            }
        }
        // Dashed for ROS2, so that no two curves share a colour and a style.
        let series =
            if label.starts_with("ROS2") { Series::dashed(label, &xs, &ys) } else { Series::line(label, &xs, &ys) };
        panel = panel.series(series);
    }
    std::fs::write(dir.join(format!("work_precision_{name}.csv")), csv)?;
    let figure = Figure::new(1000, 650).panel(panel);
    figure.save(dir.join(format!("work_precision_{name}.png")))?;
    figure.save(dir.join(format!("work_precision_{name}.svg")))?;
    Ok(())
}
