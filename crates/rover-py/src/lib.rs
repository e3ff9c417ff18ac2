//! `rover_sim._core`: the Rust side of the Python package `rover_sim` (PyO3). The package's
//! `__init__.py` re-exports it; `_core.pyi` types it. Every function releases the GIL while
//! the simulator works, and a Rust panic reaches Python as an exception, never a crash.

use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rover_friction::TyreConditions;
use rover_friction::tyre::mu_batch;
use rover_scenarios::output::TimeseriesColumns;
use rover_scenarios::{BUILTIN_NAMES, FrictionKind};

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

    fn __repr__(&self) -> String {
        format!("Scenario({:?})", self.inner.name)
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

    fn __repr__(&self, py: Python<'_>) -> String {
        let summary = self.summary.bind(py);
        let get = |key: &str| summary.get_item(key).ok().flatten().map(|v| v.to_string()).unwrap_or_default();
        format!("Run(scenario={}, friction={}, completed={})", get("scenario"), get("friction"), get("completed"))
    }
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

/// Runs `scenario` with the friction model `friction` (`"slip"` or `"torque"`) in memory and
/// returns its summary and time series; the GIL is released while it runs.
#[pyfunction]
#[pyo3(signature = (scenario, friction = "slip"))]
fn run(py: Python<'_>, scenario: &Scenario, friction: &str) -> PyResult<Run> {
    let kind = friction_kind(friction)?;
    let scenario = scenario.inner.clone();
    let (summary, columns) = py
        .detach(move || {
            let mut columns = TimeseriesColumns::default();
            rover_scenarios::run(&scenario, kind, &mut columns).map(|summary| (summary, columns))
        })
        .map_err(|e| scenario_error(&e))?;
    let text = serde_json::to_string(&summary).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let summary = py.import("json")?.call_method1("loads", (text,))?.cast_into::<PyDict>()?.unbind();
    let timeseries = PyDict::new(py);
    let TimeseriesColumns { names, values } = columns;
    for (name, column) in names.iter().zip(values) {
        timeseries.set_item(name, column.into_pyarray(py))?;
    }
    Ok(Run { summary, timeseries: timeseries.unbind(), columns: names })
}

/// The friction coefficient `mu(S)` of the tyre model `model` at every slip of `slips` (a
/// float64 array), as `rover tyre --model MODEL` prints it: vectorised in Rust, through
/// the model's batch kernel where it has one. `preset` names one of the model's presets,
/// `load` (N) and `speed` (m/s) are the conditions, and keyword arguments set parameters.
#[pyfunction]
#[pyo3(signature = (model, slips, preset = None, load = TyreConditions::REFERENCE.load, speed = 0.0, **params))]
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
    let slips = slips.as_array().to_vec();
    let conditions = TyreConditions { load, speed };
    let mu = py.detach(move || {
        let mut out = vec![0.0; slips.len()];
        mu_batch(tyre.as_ref(), &slips, &conditions, &mut out);
        out
    });
    Ok(mu.into_pyarray(py))
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ScenarioError", m.py().get_type::<ScenarioError>())?;
    m.add_class::<Scenario>()?;
    m.add_class::<Run>()?;
    m.add_function(wrap_pyfunction!(builtin_names, m)?)?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(tyre_mu, m)?)?;
    Ok(())
}
