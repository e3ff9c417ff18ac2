//! `rover_sim._core`: the Rust side of the Python package `rover_sim` (PyO3). The package's
//! `__init__.py` re-exports it; `_core.pyi` types it. Every function releases the GIL while
//! the simulator works, and a Rust panic reaches Python as an exception, never a crash.

use numpy::{IntoPyArray, PyArray1, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::{PyImportError, PyKeyError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rover_friction::TyreConditions;
use rover_friction::tyre::mu_batch;
use std::time::{Duration, Instant};

use rover_scenarios::RunObserver;
use rover_scenarios::output::TimeseriesColumns;
use rover_scenarios::{BUILTIN_NAMES, FrictionKind, Prepared, prepare};

pyo3::create_exception!(
    _core,
    ScenarioError,
    PyValueError,
    "A scenario that cannot be read, checked or run; the message names the key path of the value at fault."
);

fn scenario_error(error: &rover_scenarios::ScenarioError) -> PyErr {
    ScenarioError::new_err(error.to_string())
}

/// A scenario: the rover, its environment, its inputs and the simulation settings, as a
/// scenario file holds them (`rover show NAME` prints one).
#[pyclass(module = "rover_sim._core", name = "Scenario", frozen)]
#[derive(Clone)]
struct Scenario {
    inner: rover_scenarios::Scenario,
}

#[pymethods]
impl Scenario {
    /// Reads a scenario from the text of a TOML scenario file.
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        rover_scenarios::from_toml(text, "<string>").map(|inner| Self { inner }).map_err(|e| scenario_error(&e))
    }

    /// The scenario as the text of a TOML scenario file (it reads back unchanged).
    fn to_toml(&self) -> PyResult<String> {
        rover_scenarios::to_toml(&self.inner).map_err(|e| scenario_error(&e))
    }

    /// The scenario's name, used for output folders.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// The scenario's one-line description.
    #[getter]
    fn description(&self) -> String {
        self.inner.description.clone()
    }

    /// A scenario from a dict of a scenario file's tables and keys (as `to_dict` gives it),
    /// read and validated as a file is: errors name the key path.
    #[staticmethod]
    fn from_dict(py: Python<'_>, dict: &Bound<'_, PyDict>) -> PyResult<Self> {
        let json: String = py.import("json")?.call_method1("dumps", (dict,))?.extract()?;
        let table: toml::Table = serde_json::from_str(&json).map_err(|e| ScenarioError::new_err(e.to_string()))?;
        let text = toml::to_string(&table).map_err(|e| ScenarioError::new_err(e.to_string()))?;
        rover_scenarios::from_toml(&text, "<dict>").map(|inner| Self { inner }).map_err(|e| {
            // The line and column would be those of a text the caller never saw.
            let message = e.to_string();
            let message = message.rfind(" (line ").map_or(message.as_str(), |at| &message[..at]);
            ScenarioError::new_err(message.to_owned())
        })
    }

    /// The scenario as a dict of the scenario file's tables and keys.
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        // From the file's form, so that what a file leaves out (an absent sweep) is absent.
        let text = serde_json::to_string(&self.document()?).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(py.import("json")?.call_method1("loads", (text,))?.unbind())
    }

    /// The value at the key path `path` (`"rover.wheels[0].tyre.mu_max"`), as the file holds it.
    fn get(&self, py: Python<'_>, path: &str) -> PyResult<Py<PyAny>> {
        let doc = self.document()?;
        let value = navigate(&doc, path)?;
        let text = serde_json::to_string(value).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(py.import("json")?.call_method1("loads", (text,))?.unbind())
    }

    /// A copy of the scenario with the value at the key path `path` replaced by `value` (a
    /// number, string, bool, list or dict), read and validated as a scenario file is: a
    /// bad value raises `ScenarioError` naming the path.
    fn set(&self, py: Python<'_>, path: &str, value: &Bound<'_, PyAny>) -> PyResult<Self> {
        let mut doc = self.document()?;
        let json: String = py.import("json")?.call_method1("dumps", (value,))?.extract()?;
        let new: toml::Value =
            serde_json::from_str(&json).map_err(|e| PyValueError::new_err(format!("{path}: {e}")))?;
        *navigate_mut(&mut doc, path)? = new;
        let text = toml::to_string(&doc).map_err(|e| PyValueError::new_err(format!("{path}: {e}")))?;
        let inner = rover_scenarios::from_toml(&text, "<set>").map_err(|e| scenario_error(&e))?;
        rover_scenarios::validate(&inner, FrictionKind::Slip).map_err(|e| scenario_error(&e))?;
        Ok(Self { inner })
    }

    fn __repr__(&self) -> String {
        format!("Scenario({:?})", self.inner.name)
    }
}

impl Scenario {
    fn document(&self) -> PyResult<toml::Table> {
        let text = rover_scenarios::to_toml(&self.inner).map_err(|e| scenario_error(&e))?;
        text.parse::<toml::Table>().map_err(|e| PyValueError::new_err(e.to_string()))
    }
}

fn missing(path: &str) -> PyErr {
    PyKeyError::new_err(format!("{path}: no such key in this scenario (`rover show` prints every key)"))
}

/// The value at `path` in a scenario document, through the library's key-path reader.
fn navigate<'a>(doc: &'a toml::Table, path: &str) -> PyResult<&'a toml::Value> {
    rover_scenarios::value_at(doc, path).map_err(PyKeyError::new_err)?.ok_or_else(|| missing(path))
}

/// [`navigate`], to change.
fn navigate_mut<'a>(doc: &'a mut toml::Table, path: &str) -> PyResult<&'a mut toml::Value> {
    rover_scenarios::value_at_mut(doc, path).map_err(PyKeyError::new_err)?.ok_or_else(|| missing(path))
}

/// A scenario's simulation for your own control loop, in the pattern of MuJoCo's Python
/// API: set the voltages, step one or more control periods, read the time, the state and
/// a snapshot of the contact.
// Unsendable: a simulation belongs to the thread that made it (its integrator is not Sync).
#[pyclass(module = "rover_sim._core", name = "Simulation", unsendable)]
struct Simulation {
    scenario: rover_scenarios::Scenario,
    kind: FrictionKind,
    prepared: Prepared,
}

#[pymethods]
impl Simulation {
    /// The simulation of `scenario` with the friction model `friction`, at its start pose,
    /// at rest, with every motor at 0 V.
    #[new]
    #[pyo3(signature = (scenario, friction = "slip"))]
    fn new(scenario: &Scenario, friction: &str) -> PyResult<Self> {
        let kind = friction_kind(friction)?;
        let prepared = prepare(&scenario.inner, kind).map_err(|e| scenario_error(&e))?;
        Ok(Self { scenario: scenario.inner.clone(), kind, prepared })
    }

    /// Sets one voltage per wheel (V), held from now on (the motors saturate at their limit).
    fn set_voltages(&mut self, voltages: Vec<f64>) -> PyResult<()> {
        self.prepared.simulation.set_voltages(&voltages).map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// Advances `n` control periods (the GIL is released meanwhile).
    #[pyo3(signature = (n = 1))]
    fn step(&mut self, py: Python<'_>, n: u64) -> PyResult<()> {
        let sim = &mut self.prepared.simulation;
        py.detach(|| (0..n).try_for_each(|_| sim.step())).map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// The simulated time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.prepared.simulation.time()
    }

    /// The control period (s): one `step()`.
    #[getter]
    fn control_period(&self) -> f64 {
        self.prepared.simulation.control_period()
    }

    /// The number of control periods the scenario runs (its time limit).
    #[getter]
    fn steps(&self) -> u64 {
        self.prepared.steps
    }

    /// A copy of the state vector (x, y, psi, u, v, r, the supply energy, then each
    /// actuator's and each wheel's own states).
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.prepared.simulation.state())
    }

    /// The pose, the velocities and every wheel's contact at this instant, as a dict: `t`,
    /// `x`, `y`, `z`, `phi`, `theta`, `psi`, `u`, `v`, `w`, `p`, `q`, `r`,
    /// `supply_energy`, and `wheels`, a list of dicts with the per-wheel columns of
    /// `timeseries.csv` (`V`, `i`, `omega`, `u_wc`, `v_wc`, `u_tan`, `sx`, `sy`, `fx`, `fy`, `fz`).
    fn snapshot<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.prepared.simulation.snapshot().map_err(|e| PyValueError::new_err(e.to_string()))?;
        let out = PyDict::new(py);
        out.set_item("t", s.t)?;
        for (name, value) in ["x", "y", "z", "phi", "theta", "psi"].iter().zip(s.eta) {
            out.set_item(name, value)?;
        }
        for (name, value) in ["u", "v", "w", "p", "q", "r"].iter().zip(s.nu) {
            out.set_item(name, value)?;
        }
        out.set_item("supply_energy", s.supply_energy)?;
        let mut wheels = Vec::with_capacity(s.wheels.len());
        for w in &s.wheels {
            let c = &w.contact;
            let wheel = PyDict::new(py);
            for (name, value) in rover_scenarios::output::WHEEL_COLUMNS.iter().zip([
                w.voltage, w.current, w.omega, c.u_wc, c.v_wc, c.u_tan, c.slip_x, c.slip_y, c.force_x, c.force_y,
                c.load,
            ]) {
                wheel.set_item(name, value)?;
            }
            wheels.push(wheel);
        }
        out.set_item("wheels", wheels)?;
        Ok(out)
    }

    /// Back to the start: the start pose, at rest, 0 V, time 0.
    fn reset(&mut self) -> PyResult<()> {
        self.prepared = prepare(&self.scenario, self.kind).map_err(|e| scenario_error(&e))?;
        Ok(())
    }
}

/// The result of one run: its summary and its time series.
#[pyclass(module = "rover_sim._core", name = "Run", frozen)]
struct Run {
    summary: Py<PyDict>,
    timeseries: Py<PyDict>,
    columns: Vec<String>,
}

#[pymethods]
impl Run {
    /// The run's summary, a dict equal to the `summary.json` the command writes.
    #[getter]
    fn summary(&self, py: Python<'_>) -> Py<PyDict> {
        self.summary.clone_ref(py)
    }

    /// The time series: column name to a numpy float64 array, one value per control
    /// instant, the columns and values of `timeseries.csv` bit for bit.
    #[getter]
    fn timeseries(&self, py: Python<'_>) -> Py<PyDict> {
        self.timeseries.clone_ref(py)
    }

    /// The column names, in the order of `timeseries.csv`.
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.columns.clone()
    }

    /// The time series as a pandas DataFrame (one column per column of `timeseries.csv`).
    /// Raises ImportError naming pandas when it is not installed.
    fn to_pandas(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let pandas = import_for(py, "pandas", "to_pandas")?;
        Ok(pandas.call_method1("DataFrame", (self.timeseries.clone_ref(py),))?.unbind())
    }

    /// The time series as a polars DataFrame. Raises ImportError naming polars when it is
    /// not installed.
    fn to_polars(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let polars = import_for(py, "polars", "to_polars")?;
        Ok(polars.call_method1("DataFrame", (self.timeseries.clone_ref(py),))?.unbind())
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let summary = self.summary.bind(py);
        let get = |key: &str| summary.get_item(key).ok().flatten().map(|v| v.to_string()).unwrap_or_default();
        format!("Run(scenario={}, friction={}, completed={})", get("scenario"), get("friction"), get("completed"))
    }
}

/// The module `package`, or an ImportError that says `method` needs it and how to get it.
fn import_for<'py>(py: Python<'py>, package: &str, method: &str) -> PyResult<Bound<'py, PyModule>> {
    py.import(package).map_err(|_| {
        PyImportError::new_err(format!(
            "Run.{method}() needs the {package} package, which is not installed: pip install {package}"
        ))
    })
}

/// The built-in scenarios' names (`rover list` without `paper`).
#[pyfunction]
fn builtin_names() -> Vec<&'static str> {
    BUILTIN_NAMES.to_vec()
}

/// A built-in scenario by name, or a scenario file by path.
#[pyfunction]
fn load(name_or_path: &str) -> PyResult<Scenario> {
    rover_scenarios::load(name_or_path).map(|inner| Scenario { inner }).map_err(|e| scenario_error(&e))
}

fn friction_kind(name: &str) -> PyResult<FrictionKind> {
    FrictionKind::from_name(name).ok_or_else(|| {
        PyValueError::new_err(format!(
            "friction: unknown model `{name}`; the models are: {}",
            FrictionKind::names().join(", ")
        ))
    })
}

/// Runs `scenario` with the friction model `friction` (`"slip"`, `"torque"`, `"soil"` or a registered model) in memory and
/// returns its summary and time series; the GIL is released while it runs.
#[pyfunction]
#[pyo3(signature = (scenario, friction = "slip"))]
fn run(py: Python<'_>, scenario: &Scenario, friction: &str) -> PyResult<Run> {
    let kind = friction_kind(friction)?;
    let scenario = scenario.inner.clone();
    let mut observer = SignalChecking { columns: TimeseriesColumns::default(), last: Instant::now(), raised: None };
    let result = py.detach(|| rover_scenarios::run(&scenario, kind, &mut observer));
    if let Some(error) = observer.raised {
        return Err(error);
    }
    let summary = result.map_err(|e| scenario_error(&e))?;
    make_run(py, &summary, observer.columns)
}

/// Records the columns and, every 50 ms of wall time, takes the GIL back for a moment to
/// let Python run its signal handlers: Ctrl-C during a long run raises `KeyboardInterrupt`
/// within that time instead of when the run ends.
struct SignalChecking {
    columns: TimeseriesColumns,
    last: Instant,
    raised: Option<PyErr>,
}

impl RunObserver for SignalChecking {
    fn start(&mut self, layout: &rover_scenarios::output::RowLayout) -> Result<(), rover_scenarios::ScenarioError> {
        self.columns.start(layout)
    }

    fn record(&mut self, snapshot: &rover_sim::Snapshot) -> Result<(), rover_scenarios::ScenarioError> {
        self.columns.record(snapshot)?;
        if self.last.elapsed() >= SIGNAL_CHECK {
            self.last = Instant::now();
            if let Err(error) = Python::attach(|py| py.check_signals()) {
                self.raised = Some(error);
                return Err(rover_scenarios::ScenarioError::Interrupted);
            }
        }
        Ok(())
    }
}

/// How often a run lets Python handle signals.
const SIGNAL_CHECK: Duration = Duration::from_millis(50);

/// A [`Run`] from a finished run's summary and columns (the columns move into numpy).
fn make_run(py: Python<'_>, summary: &rover_scenarios::RunSummary, columns: TimeseriesColumns) -> PyResult<Run> {
    let text = serde_json::to_string(summary).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let summary = py.import("json")?.call_method1("loads", (text,))?.cast_into::<PyDict>()?.unbind();
    let timeseries = PyDict::new(py);
    let TimeseriesColumns { names, values, .. } = columns;
    for (name, column) in names.iter().zip(values) {
        timeseries.set_item(name, column.into_pyarray(py))?;
    }
    Ok(Run { summary, timeseries: timeseries.unbind(), columns: names })
}

/// Runs every scenario of `scenarios` with the friction model `friction`, in parallel on
/// `threads` threads (default: one per core) with the GIL released; the results are in
/// the order of `scenarios` and the same at any thread count (each run is independent).
#[pyfunction]
#[pyo3(signature = (scenarios, friction = "slip", threads = None))]
fn run_many(
    py: Python<'_>,
    scenarios: Vec<PyRef<'_, Scenario>>,
    friction: &str,
    threads: Option<usize>,
) -> PyResult<Vec<Run>> {
    use rayon::prelude::*;
    let kind = friction_kind(friction)?;
    let list: Vec<rover_scenarios::Scenario> = scenarios.iter().map(|s| s.inner.clone()).collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| PyValueError::new_err(format!("threads: {e}")))?;
    let results: Vec<_> = py.detach(|| {
        pool.install(|| {
            list.par_iter()
                .map(|scenario| {
                    let mut columns = TimeseriesColumns::default();
                    rover_scenarios::run(scenario, kind, &mut columns).map(|summary| (summary, columns))
                })
                .collect()
        })
    });
    results
        .into_iter()
        .map(|result| {
            let (summary, columns) = result.map_err(|e| scenario_error(&e))?;
            make_run(py, &summary, columns)
        })
        .collect()
}

/// The friction coefficient `mu(S)` of the tyre model `model` at every slip of `slips` (a
/// float64 array), as `rover tyre --model MODEL` prints it: vectorised in Rust, through
/// the model's batch kernel where it has one. `preset` names one of the model's presets,
/// `load` (N; default the reference rover's static wheel load, 2.148 kg g / 4) and `speed`
/// (m/s) are the conditions, and keyword arguments set parameters.
#[pyfunction]
#[pyo3(
    signature = (model, slips, preset = None, load = TyreConditions::REFERENCE.load, speed = 0.0, **params),
    text_signature = "(model, slips, preset=None, load=5.26797, speed=0.0, **params)"
)]
fn tyre_mu<'py>(
    py: Python<'py>,
    model: &str,
    slips: PyReadonlyArray1<'py, f64>,
    preset: Option<&str>,
    load: f64,
    speed: f64,
    params: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    if !(load.is_finite() && load >= 0.0) {
        return Err(PyValueError::new_err(format!("load: must be finite and at least 0, got {load}")));
    }
    if !speed.is_finite() {
        return Err(PyValueError::new_err(format!("speed: must be finite, got {speed}")));
    }
    let mut values = Vec::new();
    if let Some(params) = params {
        for (key, value) in params.iter() {
            values.push((key.extract::<String>()?, value.extract::<f64>()?));
        }
    }
    let spec = rover_scenarios::tyre_spec(model, preset, &values).map_err(PyValueError::new_err)?;
    let tyre = spec.build().map_err(|e| PyValueError::new_err(format!("{model}: {e}")))?;
    let conditions = TyreConditions { load, speed };
    // Read in place when the array is contiguous, and written straight into numpy's array.
    let copied;
    let slips: &[f64] = match slips.as_slice() {
        Ok(slice) => slice,
        Err(_) => {
            copied = slips.as_array().to_vec();
            &copied
        }
    };
    let mu = PyArray1::<f64>::zeros(py, slips.len(), false);
    {
        let mut out = mu.readwrite();
        let out = out.as_slice_mut().map_err(|e| PyValueError::new_err(e.to_string()))?;
        py.detach(|| mu_batch(tyre.as_ref(), slips, &conditions, out));
    }
    Ok(mu)
}

/// `{key: (low, high)}` in the dict's order (the parameters' order, which decides the
/// starts' Latin hypercube: the same order as the command's `--free` options gives the
/// same fit).
fn bounds_in_order(free: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<(String, f64, f64)>> {
    let mut out = Vec::new();
    if let Some(free) = free {
        for (key, value) in free.iter() {
            let (low, high): (f64, f64) = value.extract()?;
            out.push((key.extract()?, low, high));
        }
    }
    Ok(out)
}

/// `{key: value}` in the dict's order.
fn values_in_order(values: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<(String, f64)>> {
    let mut out = Vec::new();
    if let Some(values) = values {
        for (key, value) in values.iter() {
            out.push((key.extract()?, value.extract()?));
        }
    }
    Ok(out)
}

/// A fit as a dict: its fields, with `parameters` keyed by name (`parameter_order` gives
/// the rows and columns of `correlation` and `covariance`).
fn fit_value(fit: &rover_calibrate::Fit) -> Result<serde_json::Value, serde_json::Error> {
    let mut value = serde_json::to_value(fit)?;
    if let serde_json::Value::Object(map) = &mut value {
        let mut parameters = serde_json::Map::new();
        for e in &fit.parameters {
            parameters.insert(e.name.clone(), serde_json::to_value(e)?);
        }
        map.insert("parameters".into(), serde_json::Value::Object(parameters));
        let order = fit.parameters.iter().map(|e| serde_json::Value::String(e.name.clone())).collect();
        map.insert("parameter_order".into(), serde_json::Value::Array(order));
        map.insert("starts".into(), serde_json::Value::from(fit.starts.len()));
    }
    Ok(value)
}

/// One fitted tyre model as a dict.
fn tyre_fit_value(f: &rover_calibrate::TyreFit) -> Result<serde_json::Value, serde_json::Error> {
    let mut value = fit_value(&f.fit)?;
    if let serde_json::Value::Object(map) = &mut value {
        map.insert("model".into(), serde_json::Value::String(f.spec.model.clone()));
        map.insert("tyre".into(), serde_json::to_value(f.tyre)?);
        map.insert("k_y".into(), serde_json::Value::from(f.k_y));
        map.insert("holdout_rmse".into(), serde_json::to_value(f.holdout_rmse)?);
        map.insert("holdout_n".into(), serde_json::Value::from(f.holdout_n));
    }
    Ok(value)
}

/// Fits a tyre model to a single-wheel table (a CSV with `slip`, `load_n`,
/// `drawbar_pull_n` and optionally `skid_angle_deg`, `lateral_force_n`, ...), as
/// `rover calibrate --wheel-table PATH --model MODEL` does, and returns what its
/// `estimates.json` holds: `parameters` (each with `estimate`, `std_error`, `low95`,
/// `high95`, `bounds`, `at_bound`), `rss`, `n`, `p`, `aic`, `bic`, `converged`,
/// `correlation`, `warnings`, the fitted `tyre`. With `compare` (a list of models) it
/// returns `{"fits": {model: ...}, "ranking": [...]}`, the ranking sorted by AIC.
/// `free` maps a parameter to `(low, high)`, `fix` to a value (in the dict's order, as the
/// command takes its options); `holdout_fraction` holds
/// out a share of the tests, chosen by `seed` as the command does. Bad input raises
/// `ValueError` naming the file, line and column or the parameter.
#[pyfunction]
#[pyo3(signature = (path, radius, width, model = None, compare = None, holdout_fraction = None, seed = 1, starts = 8, free = None, fix = None))]
#[allow(clippy::too_many_arguments)]
fn calibrate_wheel_table(
    py: Python<'_>,
    path: std::path::PathBuf,
    radius: f64,
    width: f64,
    model: Option<String>,
    compare: Option<Vec<String>>,
    holdout_fraction: Option<f64>,
    seed: u64,
    starts: usize,
    free: Option<&Bound<'_, PyDict>>,
    fix: Option<&Bound<'_, PyDict>>,
) -> PyResult<Py<PyAny>> {
    use rover_calibrate::{FitOptions, TyreFitSpec, WheelTable, fit_tyre, rank};
    for (name, value) in [("radius", radius), ("width", width)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(PyValueError::new_err(format!("{name}: must be finite and greater than 0, got {value}")));
        }
    }
    at_least_one_start(starts)?;
    let models: Vec<String> = match (model, &compare) {
        (Some(m), None) => vec![m],
        (None, Some(list)) if !list.is_empty() => list.clone(),
        _ => return Err(PyValueError::new_err("give model=NAME or compare=[NAME, ...]")),
    };
    let free = bounds_in_order(free)?;
    let fix = values_in_order(fix)?;
    let text = py
        .detach(|| -> Result<String, rover_calibrate::CalibrateError> {
            let table = WheelTable::read(&path)?;
            let (fitted, holdout) = match holdout_fraction {
                Some(fraction) if !(0.0..=0.9).contains(&fraction) => {
                    return Err(rover_calibrate::CalibrateError::Invalid {
                        what: "holdout_fraction".into(),
                        message: format!("must lie in [0, 0.9], got {fraction}"),
                    });
                }
                Some(fraction) => {
                    let (fit, held) = table.split(fraction, seed);
                    (fit, Some(held))
                }
                None => (table, None),
            };
            let options = FitOptions { starts, seed, ..FitOptions::default() };
            let mut fits = Vec::with_capacity(models.len());
            for m in &models {
                let spec = TyreFitSpec::new(m, &free, &fix, fitted.has_lateral)?;
                fits.push(fit_tyre(&spec, &fitted, holdout.as_ref(), &options)?);
            }
            let value = if compare.is_some() {
                let mut map = serde_json::Map::new();
                for f in &fits {
                    map.insert(f.spec.model.clone(), tyre_fit_value(f).map_err(result_error)?);
                }
                serde_json::json!({ "fits": map, "ranking": rank(&fits) })
            } else {
                tyre_fit_value(&fits[0]).map_err(result_error)?
            };
            serde_json::to_string(&value).map_err(result_error)
        })
        .map_err(calibrate_error)?;
    Ok(py.import("json")?.call_method1("loads", (text,))?.unbind())
}

/// Fits fields of `scenario` (a `Scenario`) to a drive log (a CSV with `t`, `V_1..V_n`
/// and measured `timeseries.csv` columns), as `rover calibrate --log PATH` does: the
/// logged voltages replayed through the simulation. `free` maps key paths to `(low,
/// high)` (`{"rover.wheels[*].tyre.mu_max": (0.3, 1.5)}`), `sigma` channels to their noise
/// sd (the others estimated). Returns the dict of `estimates.json` (`parameters` by key
/// path, `channels`, ...) with `scenario`, the fitted `Scenario`. Bad input raises
/// `ValueError` naming the file, line and column or the key path.
#[pyfunction]
#[pyo3(signature = (path, scenario, free, friction = "slip", sigma = None, seed = 1, starts = 2))]
#[allow(clippy::too_many_arguments)]
fn calibrate_log(
    py: Python<'_>,
    path: std::path::PathBuf,
    scenario: &Scenario,
    free: &Bound<'_, PyDict>,
    friction: &str,
    sigma: Option<&Bound<'_, PyDict>>,
    seed: u64,
    starts: usize,
) -> PyResult<Py<PyAny>> {
    use rover_calibrate::{DriveLog, FitOptions, drive_log::free_fields, fit_log};
    at_least_one_start(starts)?;
    let kind = friction_kind(friction)?;
    let free = bounds_in_order(Some(free))?;
    let sigma = values_in_order(sigma)?;
    let base = scenario.inner.clone();
    let (text, fitted) = py
        .detach(|| -> Result<(String, rover_scenarios::Scenario), rover_calibrate::CalibrateError> {
            let (fields, bounds) = free_fields(&base, kind, &free)?;
            let wheels = prepare(&base, kind)?.simulation.rover().wheel_count();
            let mut log = DriveLog::read(&path, wheels, kind == FrictionKind::Soil)?;
            for (name, value) in &sigma {
                log.set_sigma(name, *value)?;
            }
            let options = FitOptions { starts, seed, ..FitOptions::default() };
            let result = fit_log(&fields, &log, kind, &bounds, &options)?;
            let mut value = fit_value(&result.fit).map_err(result_error)?;
            if let serde_json::Value::Object(map) = &mut value {
                map.insert("channels".into(), serde_json::to_value(&result.channels).map_err(result_error)?);
                map.insert(
                    "replay_failure".into(),
                    serde_json::to_value(&result.simulated.failure).map_err(result_error)?,
                );
                map.insert("logged_rows".into(), serde_json::Value::from(log.times.len()));
            }
            Ok((serde_json::to_string(&value).map_err(result_error)?, result.scenario))
        })
        .map_err(calibrate_error)?;
    let dict = py.import("json")?.call_method1("loads", (text,))?.cast_into::<PyDict>()?;
    dict.set_item("scenario", Scenario { inner: fitted })?;
    Ok(dict.into_any().unbind())
}

/// Fits a catalogue soil's parameters to a single-wheel table through the rigid-wheel
/// terramechanics, as `rover calibrate --wheel-table PATH --soil SOIL` does: `free` maps
/// soil keys to `(low, high)` (default: `n`, the frictional modulus, `c`, `phi`, `k`),
/// `fix` holds values, `sigma` gives channels' noise sd (`drawbar_pull_n`, `sinkage_m`,
/// ...; the others estimated). Returns the dict of `estimates.json`, with `soil`, every
/// parameter of the fitted soil.
#[pyfunction]
#[pyo3(signature = (path, radius, width, soil, free = None, fix = None, sigma = None, seed = 1, starts = 8))]
#[allow(clippy::too_many_arguments)]
fn calibrate_soil_table(
    py: Python<'_>,
    path: std::path::PathBuf,
    radius: f64,
    width: f64,
    soil: &str,
    free: Option<&Bound<'_, PyDict>>,
    fix: Option<&Bound<'_, PyDict>>,
    sigma: Option<&Bound<'_, PyDict>>,
    seed: u64,
    starts: usize,
) -> PyResult<Py<PyAny>> {
    use rover_calibrate::{FitOptions, SoilFitSpec, WheelTable, fit_soil};
    at_least_one_start(starts)?;
    let free = bounds_in_order(free)?;
    let fix = values_in_order(fix)?;
    let sigma = values_in_order(sigma)?;
    if let Some((name, value)) = sigma.iter().find(|(_, v)| !(v.is_finite() && *v > 0.0)) {
        return Err(PyValueError::new_err(format!("--sigma {name}: must be finite and greater than 0, got {value}")));
    }
    let wheel = rover_terramechanics::SoilWheel { radius, width, grouser_height: 0.0, grouser_count: 0 };
    let text = py
        .detach(|| -> Result<String, rover_calibrate::CalibrateError> {
            let spec = SoilFitSpec::new(soil, &free, &fix, wheel, 9.81)?;
            let table = WheelTable::read(&path)?;
            let result = fit_soil(&spec, &table, &sigma, &FitOptions { starts, seed, ..FitOptions::default() })?;
            let mut value = fit_value(&result.fit).map_err(result_error)?;
            if let serde_json::Value::Object(map) = &mut value {
                map.insert("channels".into(), serde_json::to_value(&result.channels).map_err(result_error)?);
                map.insert("soil".into(), serde_json::to_value(result.soil).map_err(result_error)?);
            }
            serde_json::to_string(&value).map_err(result_error)
        })
        .map_err(calibrate_error)?;
    Ok(py.import("json")?.call_method1("loads", (text,))?.unbind())
}

/// The multi-start count of a fit, which must start somewhere.
fn at_least_one_start(starts: usize) -> PyResult<()> {
    if starts == 0 {
        return Err(PyValueError::new_err("starts: must be at least 1, got 0"));
    }
    Ok(())
}

/// A calibration's error, raised as `ValueError` with its message (file, row and column,
/// or the key path).
fn calibrate_error(e: rover_calibrate::CalibrateError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A fit's result that could not be written as JSON.
fn result_error(e: serde_json::Error) -> rover_calibrate::CalibrateError {
    rover_calibrate::CalibrateError::Invalid { what: "result".into(), message: e.to_string() }
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ScenarioError", m.py().get_type::<ScenarioError>())?;
    m.add_class::<Scenario>()?;
    m.add_class::<Run>()?;
    m.add_class::<Simulation>()?;
    m.add_function(wrap_pyfunction!(builtin_names, m)?)?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(run_many, m)?)?;
    m.add_function(wrap_pyfunction!(tyre_mu, m)?)?;
    m.add_function(wrap_pyfunction!(calibrate_wheel_table, m)?)?;
    m.add_function(wrap_pyfunction!(calibrate_log, m)?)?;
    m.add_function(wrap_pyfunction!(calibrate_soil_table, m)?)?;
    Ok(())
}
