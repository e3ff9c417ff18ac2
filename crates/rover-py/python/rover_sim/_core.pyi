"""Types of the Rust extension module behind ``rover_sim``."""

import os
from typing import Any

import numpy as np
import numpy.typing as npt

class ScenarioError(ValueError):
    """A scenario that cannot be read, checked or run; the message names the key path."""

class Scenario:
    """A scenario, as a scenario file holds it."""

    @staticmethod
    def from_toml(text: str) -> Scenario:
        """Reads a scenario from the text of a TOML scenario file."""
    def to_toml(self) -> str:
        """The scenario as the text of a TOML scenario file."""
    @staticmethod
    def from_dict(d: dict[str, Any]) -> Scenario:
        """A scenario from a dict of a file's tables and keys, validated."""
    @property
    def name(self) -> str:
        """The scenario's name."""
    @property
    def description(self) -> str:
        """The scenario's one-line description."""
    def to_dict(self) -> dict[str, Any]:
        """The scenario as a dict of the file's tables and keys."""
    def get(self, path: str) -> Any:
        """The value at a key path such as ``"rover.wheels[0].tyre.mu_max"``."""
    def set(self, path: str, value: Any) -> Scenario:
        """A validated copy with the value at ``path`` replaced."""

class Simulation:
    """A scenario's simulation for your own control loop."""

    def __init__(self, scenario: Scenario, friction: str = "slip") -> None: ...
    def set_voltages(self, voltages: list[float]) -> None:
        """One voltage per wheel (V), held from now on."""
    def step(self, n: int = 1) -> None:
        """Advances ``n`` control periods."""
    @property
    def time(self) -> float:
        """The simulated time (s)."""
    @property
    def control_period(self) -> float:
        """The control period (s)."""
    @property
    def steps(self) -> int:
        """The scenario's number of control periods."""
    @property
    def state(self) -> npt.NDArray[np.float64]:
        """A copy of the state vector."""
    def snapshot(self) -> dict[str, Any]:
        """Pose, velocities and every wheel's contact at this instant."""
    def reset(self) -> None:
        """Back to the start."""

class Run:
    """The result of one run."""

    @property
    def summary(self) -> dict[str, Any]:
        """The summary, equal to ``summary.json``."""
    @property
    def timeseries(self) -> dict[str, npt.NDArray[np.float64]]:
        """Column name to values, equal to ``timeseries.csv``."""
    @property
    def columns(self) -> list[str]:
        """The column names, in the file's order."""
    def to_pandas(self) -> Any:
        """The time series as a pandas DataFrame (ImportError without pandas)."""
    def to_polars(self) -> Any:
        """The time series as a polars DataFrame (ImportError without polars)."""

def builtin_names() -> list[str]:
    """The built-in scenarios' names."""

def load(name_or_path: str) -> Scenario:
    """A built-in scenario by name, or a scenario file by path."""

def run(scenario: Scenario, friction: str = "slip") -> Run:
    """Runs a scenario in memory with the friction model ``slip`` or ``torque``."""

def run_many(scenarios: list[Scenario], friction: str = "slip", threads: int | None = None) -> list[Run]:
    """Runs every scenario in parallel, results in order."""

def tyre_mu(
    model: str,
    slips: npt.NDArray[np.float64],
    preset: str | None = None,
    load: float = ...,
    speed: float = 0.0,
    **params: float,
) -> npt.NDArray[np.float64]:
    """The friction coefficient of a tyre model at every slip, vectorised."""

def calibrate_wheel_table(
    path: str | os.PathLike[str],
    radius: float,
    width: float,
    model: str | None = None,
    compare: list[str] | None = None,
    holdout_fraction: float | None = None,
    seed: int = 1,
    starts: int = 8,
    free: dict[str, tuple[float, float]] | None = None,
    fix: dict[str, float] | None = None,
) -> dict[str, Any]:
    """A tyre model fitted to a single-wheel table, as ``rover calibrate --wheel-table``."""

def calibrate_log(
    path: str | os.PathLike[str],
    scenario: Scenario,
    free: dict[str, tuple[float, float]],
    friction: str = "slip",
    sigma: dict[str, float] | None = None,
    seed: int = 1,
    starts: int = 2,
) -> dict[str, Any]:
    """Scenario fields fitted to a drive log, as ``rover calibrate --log``; ``["scenario"]`` is the fitted Scenario."""

def calibrate_soil_table(
    path: str | os.PathLike[str],
    radius: float,
    width: float,
    soil: str,
    free: dict[str, tuple[float, float]] | None = None,
    fix: dict[str, float] | None = None,
    sigma: dict[str, float] | None = None,
    seed: int = 1,
    starts: int = 8,
) -> dict[str, Any]:
    """A catalogue soil fitted to a single-wheel table, as ``rover calibrate --soil``."""
