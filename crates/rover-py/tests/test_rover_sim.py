"""The Python package against the ``rover`` command: the same numbers, bit for bit.

The command's binary is taken from ``ROVER_BIN`` (``.ci/run`` sets it to the workspace's
release build); tests that need it are skipped without it.
"""

import csv
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import rover_sim

ROVER = os.environ.get("ROVER_BIN")
needs_cli = pytest.mark.skipif(not ROVER, reason="set ROVER_BIN to the rover binary")


def cli_run(tmp_path: Path, name: str, friction: str) -> tuple[dict, dict]:
    """``rover run NAME --friction FRICTION``'s summary and time series."""
    subprocess.run([ROVER, "run", name, "--friction", friction, "--out", str(tmp_path), "--quiet"], check=True)
    folder = tmp_path / name / friction
    summary = json.loads((folder / "summary.json").read_text())
    with open(folder / "timeseries.csv", newline="") as f:
        rows = list(csv.reader(f))
    columns = {name: np.array([float(row[j]) for row in rows[1:]]) for j, name in enumerate(rows[0])}
    return summary, columns


def test_builtin_names_and_loading():
    names = rover_sim.builtin_names()
    assert "straight-line" in names and "serpentine-2d" in names
    scenario = rover_sim.load("straight-line")
    assert scenario.name == "straight-line"
    # A scenario file's text reads back unchanged.
    text = scenario.to_toml()
    assert rover_sim.Scenario.from_toml(text).to_toml() == text


@needs_cli
@pytest.mark.parametrize(
    "name,friction",
    [("straight-line", "slip"), ("straight-line", "torque"), ("serpentine-2d", "slip"), ("sand-trap", "soil")],
)
def test_runs_equal_the_command_bit_for_bit(tmp_path, name, friction):
    summary, columns = cli_run(tmp_path, name, friction)
    run = rover_sim.run(rover_sim.load(name), friction=friction)
    assert run.summary == summary
    assert run.columns == list(columns)
    for column, values in columns.items():
        ours = run.timeseries[column]
        assert ours.dtype == np.float64 and ours.shape == values.shape
        assert np.array_equal(ours.view(np.uint64), values.view(np.uint64)), column


def test_a_soil_run_reports_sinkage_per_wheel_and_in_its_summary():
    run = rover_sim.run(rover_sim.load("sand-trap"), friction="soil")
    assert [c for c in run.columns if c.startswith("sinkage_")] == [f"sinkage_{k}" for k in range(1, 5)]
    soil = run.summary["soil"]
    assert soil["max_sinkage_m"] > 0.0 and soil["immobilised"] is False
    assert float(run.timeseries["sinkage_1"].max()) <= soil["max_sinkage_m"]
    # Rigid ground has no sinkage and no soil block.
    assert "soil" not in rover_sim.run(rover_sim.load("straight-line"), friction="slip").summary


def test_errors_name_the_key_path():
    text = rover_sim.load("straight-line").to_toml().replace("mass = 2.148", 'mass = "heavy"')
    with pytest.raises(rover_sim.ScenarioError, match=r"rover\.mass: invalid type"):
        rover_sim.Scenario.from_toml(text)
    with pytest.raises(ValueError, match="did you mean `serpentine-3d`"):
        rover_sim.load("serpentin-3d")
    bad = rover_sim.Scenario.from_toml(rover_sim.load("straight-line").to_toml().replace("mass = 2.148", "mass = -1.0"))
    with pytest.raises(rover_sim.ScenarioError, match=r"rover\.mass: must be finite and greater than 0, got -1"):
        rover_sim.run(bad)
    with pytest.raises(ValueError, match="unknown model `sand`"):
        rover_sim.run(rover_sim.load("straight-line"), friction="sand")


@needs_cli
@pytest.mark.parametrize("model,preset", [("pacejka-paper", None), ("burckhardt", "snow"), ("lugre", None)])
def test_tyre_mu_equals_rover_tyre(model, preset):
    args = [ROVER, "tyre", "--model", model, "--slip", "0:1:0.01", "--speed", "0.5"]
    if preset:
        args += ["--preset", preset]
    rows = subprocess.run(args, check=True, capture_output=True, text=True).stdout.strip().splitlines()[1:]
    # The command evaluates at the slips it prints (FROM + STEP i as written); the same here.
    slips = np.array([float(r.split(",")[0]) for r in rows])
    expected = np.array([float(r.split(",")[1]) for r in rows])
    mu = rover_sim.tyre_mu(model, slips, preset=preset, speed=0.5)
    assert np.array_equal(mu, expected)


def test_tyre_mu_takes_parameters_and_refuses_bad_ones():
    half = np.linspace(0.0, 1.0, 501)
    slips = np.concatenate([-half[::-1], half])
    low = rover_sim.tyre_mu("pacejka-paper", slips, mu_max=0.5)
    assert np.max(np.abs(low)) <= 0.5 and low[500] == 0.0
    # Odd in the slip.
    assert np.array_equal(low[::-1], -low)
    with pytest.raises(ValueError, match="unknown parameter `mu`"):
        rover_sim.tyre_mu("pacejka-paper", slips, mu=0.5)
    with pytest.raises(ValueError, match="load: must be finite"):
        rover_sim.tyre_mu("pacejka-paper", slips, load=-1.0)


def test_key_paths_read_and_set_values_with_the_files_validation():
    scenario = rover_sim.load("straight-line")
    assert scenario.get("rover.mass") == 2.148
    assert scenario.to_dict()["rover"]["mass"] == 2.148
    assert scenario.get("rover.wheels[3].tyre.model") == "pacejka-paper"
    heavier = scenario.set("rover.mass", 3.0)
    assert heavier.get("rover.mass") == 3.0 and scenario.get("rover.mass") == 2.148
    grippy = scenario.set("rover.wheels[0].tyre.mu_max", 1.2)
    assert grippy.get("rover.wheels[0].tyre.mu_max") == 1.2
    with pytest.raises(rover_sim.ScenarioError, match=r"rover\.mass: must be finite and greater than 0, got -1"):
        scenario.set("rover.mass", -1.0)
    with pytest.raises(rover_sim.ScenarioError, match=r"rover\.wheels\[0\]\.tyre\.mu_max: invalid type"):
        scenario.set("rover.wheels[0].tyre.mu_max", "high")
    with pytest.raises(KeyError, match="no such key"):
        scenario.get("rover.mas")


def replay(scenario, friction):
    """The scenario's voltage schedule fed to a Simulation, one row per control instant."""
    segments = scenario.get("input.segments")
    sim = rover_sim.Simulation(scenario, friction=friction)
    rows = []
    for _ in range(sim.steps + 1):
        t = sim.time + 1e-9  # the schedule's own margin
        voltage = next((s["voltage"] for s in segments if t < s["until"]), 0.0)
        sim.set_voltages([voltage] * 4)
        rows.append(sim.snapshot())
        if len(rows) <= sim.steps:
            sim.step()
    return sim, rows


def test_a_simulation_loop_fed_table_one_reproduces_run():
    scenario = rover_sim.load("straight-line")
    for friction, exact in [("torque", True), ("slip", False)]:
        run = rover_sim.run(scenario, friction=friction)
        sim, rows = replay(scenario, friction)
        x = np.array([r["x"] for r in rows])
        omega = np.array([r["wheels"][0]["omega"] for r in rows])
        if exact:
            # Fixed-step RK4: the same steps as the runner, so the same bits.
            assert np.array_equal(x, run.timeseries["x"]) and np.array_equal(omega, run.timeseries["omega_1"])
        else:
            # The runner lets the stiff integrator step across instants where the schedule
            # holds; a loop that does not say so takes other steps: the same run within the
            # integrator's tolerance (rtol 1e-4), the wheel speeds within 0.2 % of their range.
            assert np.max(np.abs(x - run.timeseries["x"])) < 1e-4
            scale = np.max(np.abs(run.timeseries["omega_1"]))
            assert np.max(np.abs(omega - run.timeseries["omega_1"])) < 2e-3 * scale
        end = sim.state.copy()
        sim.reset()
        assert sim.time == 0.0 and sim.snapshot()["x"] == 0.0 and not np.array_equal(sim.state, end)


def test_run_many_equals_serial_runs_at_any_thread_count():
    scenarios = [rover_sim.load("straight-line").set("rover.mass", m) for m in (1.8, 2.148, 2.6)]
    serial = [rover_sim.run(s) for s in scenarios]
    for threads in (1, 2):
        runs = rover_sim.run_many(scenarios, threads=threads)
        assert [r.summary for r in runs] == [r.summary for r in serial]
        for a, b in zip(runs, serial):
            assert all(np.array_equal(a.timeseries[c], b.timeseries[c]) for c in b.columns)


def test_ctrl_c_during_a_long_run_raises_keyboard_interrupt_within_a_second():
    import signal
    import threading
    import time

    # An hour of the straight line: about 0.7 s of work on the CI machine, 14 times the
    # moment the signal comes.
    scenario = rover_sim.load("straight-line").set("duration", 3600.0)
    timer = threading.Timer(0.05, lambda: signal.raise_signal(signal.SIGINT))
    timer.start()
    started = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        rover_sim.run(scenario, friction="slip")
    assert time.monotonic() - started < 0.05 + 1.0
    timer.join()


def test_dataframes_have_the_columns_or_name_the_missing_package():
    import importlib.util

    run = rover_sim.run(rover_sim.load("straight-line"))
    for package, method in [("pandas", run.to_pandas), ("polars", run.to_polars)]:
        if importlib.util.find_spec(package) is None:
            with pytest.raises(ImportError, match=f"needs the {package} package"):
                method()
            continue
        frame = method()
        assert list(frame.columns) == run.columns
        assert np.array_equal(frame["x"].to_numpy(), run.timeseries["x"])


def test_a_dict_reads_back_and_its_errors_name_the_key_path():
    scenario = rover_sim.load("serpentine-3d")
    d = scenario.to_dict()
    assert rover_sim.Scenario.from_dict(d).to_toml() == scenario.to_toml()
    d["rover"]["wheels"][2]["tyre"]["c"] = "x"
    with pytest.raises(rover_sim.ScenarioError, match=r"rover\.wheels\[2\]\.tyre\.c: invalid type") as error:
        rover_sim.Scenario.from_dict(d)
    assert "line" not in str(error.value)


CMU = Path(__file__).resolve().parents[3] / "data" / "soil" / "cmu-k10mini-smooth-beta0.csv"


def test_calibrate_wheel_table_recovers_a_linear_tyre(tmp_path):
    # A linear tyre of slope 12 saturating at 0.55, with a small deterministic wiggle:
    # the estimates and their 95 % intervals must hold the truth.
    lines = ["slip,load_n,drawbar_pull_n"]
    for k in range(40):
        s = -0.6 + 0.03 * k
        mu = max(-0.55, min(0.55, 12 * s)) + 0.004 * np.sin(1.7 * k)
        lines.append(f"{s},20,{20 * mu}")
    table = tmp_path / "linear.csv"
    table.write_text("\n".join(lines) + "\n")
    fit = rover_sim.calibrate_wheel_table(table, radius=0.058, width=0.05, model="linear")
    assert fit["converged"] and fit["n"] == 40 and fit["p"] == 2
    for name, truth in [("slope", 12.0), ("mu_max", 0.55)]:
        e = fit["parameters"][name]
        assert e["low95"] <= truth <= e["high95"], (name, e)
    assert fit["tyre"]["model"] == "linear"
    assert fit["parameter_order"] == ["slope", "mu_max"]


@needs_cli
def test_calibrate_wheel_table_equals_the_command(tmp_path):
    # Same table, model, seed and held-out split: the same estimates, bit for bit, as the
    # command's estimates.json (both are the same Rust code), and the same ranking.
    out = tmp_path / "out"
    models = ["linear", "burckhardt", "kiencke"]
    subprocess.run(
        [ROVER, "calibrate", "--wheel-table", str(CMU), "--radius", "0.058", "--width", "0.05",
         "--compare", ",".join(models), "--holdout-fraction", "0.2", "--out", str(out), "--quiet"],
        check=True,
    )
    ours = rover_sim.calibrate_wheel_table(CMU, 0.058, 0.05, compare=models, holdout_fraction=0.2)
    ranking = json.loads((out / "ranking.json").read_text())
    assert [m["model"] for m in ours["ranking"]] == [m["model"] for m in ranking["models"]]
    for model in models:
        theirs = json.loads((out / model / "estimates.json").read_text())
        for name, e in theirs["parameters"].items():
            assert ours["fits"][model]["parameters"][name]["estimate"] == e["estimate"], (model, name)
            assert ours["fits"][model]["parameters"][name]["std_error"] == e["std_error"], (model, name)
        assert ours["fits"][model]["aic"] == theirs["aic"]
        assert ours["fits"][model]["holdout_rmse"] == theirs["holdout_rmse"]


def test_calibrate_wheel_table_refuses_bad_input(tmp_path):
    table = tmp_path / "bad.csv"
    table.write_text("slip,load_n,drawbar_pull_n\n0.1,20,1\n0.2,20,nan\n")
    with pytest.raises(ValueError, match=r"bad.csv: line 3, column `drawbar_pull_n`: must be a finite number"):
        rover_sim.calibrate_wheel_table(table, 0.058, 0.05, model="linear")
    with pytest.raises(ValueError, match="unknown tyre model `nope`"):
        rover_sim.calibrate_wheel_table(CMU, 0.058, 0.05, model="nope")
    with pytest.raises(ValueError, match="the bound 2.5 is outside the valid range"):
        rover_sim.calibrate_wheel_table(CMU, 0.058, 0.05, model="pacejka-paper", free={"c": (1.5, 2.5)})


LOG = Path(__file__).resolve().parents[3] / "data" / "calibration" / "straight-line-log.csv"
LOG_FREE = {
    "rover.mass": (1.5, 4.0),
    "rover.wheels[*].tyre.mu_max": (0.3, 1.5),
    "rover.wheels[*].motor.viscous_friction": (0.001, 0.05),
}


@needs_cli
def test_calibrate_log_equals_the_command_and_its_scenario_runs(tmp_path):
    # The committed synthetic log (mass 2.6, mu_max 0.7, motor friction 0.012): the same
    # estimates as the command's, bit for bit, and the fitted Scenario runs.
    out = tmp_path / "out"
    args = [ROVER, "calibrate", "--log", str(LOG), "--scenario", "straight-line", "--out", str(out), "--quiet"]
    for path, (low, high) in LOG_FREE.items():
        args += ["--free", f"{path}={low}:{high}"]
    subprocess.run(args, check=True)
    theirs = json.loads((out / "estimates.json").read_text())
    ours = rover_sim.calibrate_log(LOG, rover_sim.load("straight-line"), LOG_FREE)
    for path in LOG_FREE:
        assert ours["parameters"][path]["estimate"] == theirs["parameters"][path]["estimate"], path
    assert abs(ours["parameters"]["rover.mass"]["estimate"] - 2.6) < 0.05
    fitted = ours["scenario"]
    assert fitted.get("rover.mass") == ours["parameters"]["rover.mass"]["estimate"]
    assert rover_sim.run(fitted, friction="slip").summary["completed"]


def test_calibrate_log_refuses_bad_paths_and_bounds():
    scenario = rover_sim.load("straight-line")
    with pytest.raises(ValueError, match="rover.mas: no such field"):
        rover_sim.calibrate_log(LOG, scenario, {"rover.mas": (1.0, 3.0)})
    with pytest.raises(ValueError, match="the bound -1 is outside the valid range of rover.mass"):
        rover_sim.calibrate_log(LOG, scenario, {"rover.mass": (-1.0, 3.0)})


def test_calibrate_soil_table_beats_the_unfitted_soil_on_the_cmu_table():
    # As the command's test: the fitted soil misses the measured drawbar pull by less
    # than the authors' unfitted values (7.78 N RMS) and the sinkage by less than 15.3 mm.
    fit = rover_sim.calibrate_soil_table(
        CMU, 0.058, 0.05, "dry-sand",
        fix={"k_c": 0.0, "density": 1330.0, "a0": 0.412, "a1": 0.4546, "rear_ratio": 0.0503},
    )
    rms = {c["name"]: c["rms_residual"] for c in fit["channels"]}
    assert rms["drawbar_pull_n"] < 7.78 and rms["sinkage_m"] < 0.0153
    assert fit["soil"]["density"] == 1330.0 and fit["p"] == 5
