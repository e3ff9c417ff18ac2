"""The rover slip-friction simulator from Python.

Scenarios are the scenario files of the ``rover`` command; runs return their summary (a
dict equal to ``summary.json``) and their time series (numpy arrays equal, bit for bit,
to ``timeseries.csv``)::

    import rover_sim

    scenario = rover_sim.load("serpentine-2d")
    run = rover_sim.run(scenario, friction="slip")
    print(run.summary["completed"], run.timeseries["x"][-1])
"""

from ._core import (
    Run,
    Scenario,
    ScenarioError,
    Simulation,
    builtin_names,
    calibrate_log,
    calibrate_soil_table,
    calibrate_wheel_table,
    load,
    run,
    run_many,
    tyre_mu,
)

__all__ = [
    "Run",
    "Scenario",
    "ScenarioError",
    "Simulation",
    "builtin_names",
    "calibrate_log",
    "calibrate_soil_table",
    "calibrate_wheel_table",
    "load",
    "run",
    "run_many",
    "tyre_mu",
]
