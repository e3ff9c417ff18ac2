"""The rover FMU in FMPy, as an importer uses it: validation, the same results as
`rover run`, several instances, and errors that are statuses and log lines, not crashes,
for FMI 2.0 and FMI 3.0 alike.

Run by `scripts/fmu-test.sh` (in .ci/run) in a virtual environment with FMPy from PyPI;
ROVER_BIN names the `rover` program, whose build also holds the FMU's library.
"""

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.simulation import instantiate_fmu
from fmpy.validation import validate_fmu

ROVER = os.environ.get("ROVER_BIN", "rover")
TABLE_ONE = [10.0, 6.0, 2.0, 0.0, -2.0, -6.0, -10.0, 0.0]  # V, each held 5 s
OUTPUTS = ["x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"] + [
    f"{q}_{k}" for k in range(1, 5) for q in ("omega", "i", "sx", "sy", "fx", "fy", "fz")
]


def rover(*args, cwd=None):
    return subprocess.run([ROVER, *args], cwd=cwd, capture_output=True, text=True)


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("fmu")


VERSIONS = ["2", "3"]


def make_fmu(work: Path, scenario: str, version: str = "2") -> Path:
    path = work / f"{Path(scenario).stem}-fmi{version}.fmu"
    if not path.exists():
        done = rover("fmu", scenario, "--fmi", version, "--out", str(path), "--quiet")
        assert done.returncode == 0, done.stderr
    return path


def cli_series(work: Path, scenario: str, friction: str = "slip") -> np.ndarray:
    """The time series `rover run` writes for `scenario`."""
    out = work / "cli"
    done = rover("run", scenario, "--friction", friction, "--out", str(out), "--quiet", "--force")
    assert done.returncode == 0, done.stderr
    name = Path(scenario).stem
    return np.genfromtxt(out / name / friction / "timeseries.csv", delimiter=",", names=True)


def without_lookahead(work: Path) -> Path:
    """straight-line told not to step across control instants (simulation.input_lookahead)."""
    text = rover("show", "straight-line").stdout
    assert "input_lookahead = true" in text
    path = work / "straight-line-stepwise.toml"
    path.write_text(text.replace("input_lookahead = true", "input_lookahead = false"))
    return path


def held(times: np.ndarray, voltages: np.ndarray) -> np.ndarray:
    """An FMPy input table with one row per communication point, so that FMPy's
    interpolation lands exactly on each row's voltages (a row between two points would be
    mixed as w0 v0 + w1 v1, which is not v0 to the last bit)."""
    table = np.zeros(len(times), dtype=[("time", float)] + [(f"V_{k}", float) for k in range(1, 5)])
    table["time"] = times
    for k in range(1, 5):
        table[f"V_{k}"] = voltages[:, k - 1]
    return table


def table_one_inputs(period: float = 0.01) -> np.ndarray:
    steps = np.arange(4001)
    volts = np.array(TABLE_ONE)[np.minimum(steps // 500, 7)]
    return held(steps * period, np.repeat(volts[:, None], 4, axis=1))


def largest_difference(result, series, rows=slice(None)) -> float:
    return max(float(np.abs(result[n] - series[n][rows]).max()) for n in OUTPUTS)


@pytest.mark.parametrize("version", VERSIONS)
def test_the_fmu_validates(work, version):
    for scenario in ["straight-line", "serpentine-2d", "serpentine-3d"]:
        fmu = make_fmu(work, scenario, version)
        assert validate_fmu(str(fmu)) == [], scenario
        assert read_model_description(str(fmu)).fmiVersion == f"{version}.0"


@pytest.mark.parametrize("version", VERSIONS)
def test_table_one_voltages_reproduce_the_cli_run(work, version):
    # FMPy's steps of one control period: the CLI run that also sees one period ahead.
    fmu = make_fmu(work, "straight-line", version)
    series = cli_series(work, str(without_lookahead(work)))
    result = simulate_fmu(str(fmu), stop_time=40.0, output_interval=0.01, input=table_one_inputs(), output=OUTPUTS)
    assert len(result) == len(series) == 4001
    assert np.array_equal(result["time"], series["t"])
    assert largest_difference(result, series) <= 1e-9


@pytest.mark.parametrize("version", VERSIONS)
def test_steps_to_each_voltage_change_reproduce_the_default_cli_run(work, version):
    # Steps of 5 s end where Table I changes: the FMU knows what `rover run` knows.
    fmu = make_fmu(work, "straight-line", version)
    series = cli_series(work, "straight-line")
    result = simulate_fmu(str(fmu), stop_time=40.0, output_interval=5.0, input=table_one_inputs(), output=OUTPUTS)
    assert len(result) == 9
    assert largest_difference(result, series, slice(None, None, 500)) <= 1e-9


@pytest.mark.parametrize("version", VERSIONS)
def test_the_serpentines_voltages_reproduce_its_closed_loop_run(work, version):
    fmu = make_fmu(work, "serpentine-2d", version)
    series = cli_series(work, "serpentine-2d")
    voltages = np.column_stack([series[f"V_{k}"] for k in range(1, 5)])
    result = simulate_fmu(
        str(fmu), stop_time=float(series["t"][-1]), output_interval=0.01, input=held(series["t"], voltages), output=OUTPUTS
    )
    assert len(result) == len(series)
    assert largest_difference(result, series) <= 1e-9


@pytest.mark.parametrize("version", VERSIONS)
def test_the_torque_model_as_a_parameter_reproduces_its_cli_run(work, version):
    fmu = make_fmu(work, "straight-line", version)
    series = cli_series(work, "straight-line", friction="torque")
    result = simulate_fmu(
        str(fmu), stop_time=40.0, output_interval=0.01, input=table_one_inputs(), output=OUTPUTS,
        start_values={"friction": "torque"},
    )
    assert largest_difference(result, series) <= 1e-9


class Log:
    """The FMU's log lines: FMI 2 calls (component, instance, status, category, message),
    FMI 3 (environment, status, category, message)."""

    def __init__(self):
        self.lines = []

    def __call__(self, *args):
        self.lines.append((args[-3], args[-1].decode()))


class Api:
    """One instance through FMPy, the same calls in either version."""

    def __init__(self, work: Path, fmu: Path, log: Log):
        unzipped = work / f"unzipped-{fmu.stem}"
        if not unzipped.exists():
            extract(str(fmu), str(unzipped))
        self.description = read_model_description(str(unzipped))
        self.version = self.description.fmiVersion[0]
        self.fmu = instantiate_fmu(str(unzipped), self.description, fmi_type="CoSimulation", logger=log)
        self.refs = {v.name: v.valueReference for v in self.description.modelVariables}

    def start(self, before_initialisation=lambda api: None):
        if self.version == "2":
            self.fmu.setupExperiment(startTime=0.0)
            before_initialisation(self)
            self.fmu.enterInitializationMode()
        else:
            before_initialisation(self)
            self.fmu.enterInitializationMode(startTime=0.0)
        self.fmu.exitInitializationMode()

    def set(self, names, values):
        refs = [self.refs[n] if isinstance(n, str) else n for n in names]
        (self.fmu.setReal if self.version == "2" else self.fmu.setFloat64)(refs, values)

    def get(self, names):
        refs = [self.refs[n] if isinstance(n, str) else n for n in names]
        return (self.fmu.getReal if self.version == "2" else self.fmu.getFloat64)(refs)

    def step(self, t, h):
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def get_state(self):
        return self.fmu.getFMUstate() if self.version == "2" else self.fmu.getFMUState()

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


@pytest.mark.parametrize("version", VERSIONS)
def test_two_instances_in_one_process_give_identical_results(work, version):
    fmu = make_fmu(work, "straight-line", version)
    log = Log()
    a, b = Api(work, fmu, log), Api(work, fmu, log)
    for api in (a, b):
        api.start()
    inputs = [f"V_{k}" for k in range(1, 5)]
    for n in range(1000):
        rows = []
        for api in (a, b):
            api.set(inputs, [TABLE_ONE[n // 500]] * 4)
            api.step(n * 0.01, 0.01)
            rows.append(api.get(OUTPUTS))
        assert rows[0] == rows[1], f"step {n}"
    assert rows[0][OUTPUTS.index("u")] > 0.5
    for api in (a, b):
        api.close()
    assert log.lines == []


@pytest.mark.parametrize("version", VERSIONS)
def test_errors_are_statuses_with_a_log_line_not_crashes(work, version):
    fmu = make_fmu(work, "straight-line", version)
    log = Log()
    api = Api(work, fmu, log)
    api.start()
    with pytest.raises(FMICallException):
        api.get([99999])
    assert "no variable has value reference 99999" in log.lines[-1][1]
    with pytest.raises(FMICallException):
        api.step(0.0, 0.015)
    assert "not a whole multiple of the control period 0.01 s" in log.lines[-1][1]
    with pytest.raises(FMICallException):
        api.set(["x"], [1.0])
    assert "x cannot be set: it is an output" in log.lines[-1][1]
    with pytest.raises(FMICallException):
        api.get_state()
    assert "cannot save and restore its state" in log.lines[-1][1]
    # Still usable: a valid step goes on from 0, and with the inputs at their start (0 V)
    # the rover stays where it is on flat ground.
    api.step(0.0, 0.02)
    assert api.get(["x", "u"]) == [0.0, 0.0]
    assert all(status == 3 for status, _ in log.lines)
    api.close()


@pytest.mark.parametrize("version", VERSIONS)
def test_an_invalid_parameter_is_refused_at_initialisation_with_the_scenario_files_message(work, version):
    fmu = make_fmu(work, "straight-line", version)
    log = Log()
    api = Api(work, fmu, log)
    with pytest.raises(FMICallException):
        api.start(lambda api: api.set(["rover.wheels[*].tyre.c"], [2.5]))
    api.fmu.freeInstance()
    # `rover run` on the same scenario with that value.
    text = rover("show", "straight-line").stdout.replace("c = 1.9 ", "c = 2.5 ")
    edited = work / "straight-line-c.toml"
    edited.write_text(text)
    refused = rover("run", str(edited), "--friction", "slip", "--out", str(work / "refused"))
    assert refused.returncode == 2
    message = log.lines[-1][1]
    assert message.startswith("rover.wheels[0].tyre.c: ")
    assert message in refused.stderr, (message, refused.stderr)


@pytest.mark.parametrize("version", VERSIONS)
def test_a_description_from_another_fmu_is_refused(work, version):
    fmu = make_fmu(work, "straight-line", version)
    unzipped = work / f"mismatched-{version}"
    if unzipped.exists():
        shutil.rmtree(unzipped)
    extract(str(fmu), str(unzipped))
    (unzipped / "resources" / "friction.txt").write_text("torque\n")
    description = read_model_description(str(unzipped))
    log = Log()
    with pytest.raises(Exception):
        instantiate_fmu(str(unzipped), description, fmi_type="CoSimulation", logger=log)
    assert "different `rover fmu` runs" in log.lines[-1][1]


def test_bad_input_to_rover_fmu_is_refused_with_exit_code_2(work):
    for args, message in [
        (["no-such-scenario"], "no-such-scenario"),
        (["serpentine-mc"], "an FMU is one rover"),
        (["straight-line", "--friction", "ice"], "--friction ice"),
        (["straight-line", "--fmi", "1"], "--fmi 1: give 2 or 3"),
    ]:
        out = work / "refused.fmu"
        done = rover("fmu", *args, "--out", str(out))
        assert done.returncode == 2, (args, done.stderr)
        assert message in done.stderr, (args, done.stderr)
        assert not out.exists()
