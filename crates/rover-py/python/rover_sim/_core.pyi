"""Types of the Rust extension module behind ``rover_sim``."""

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
    @property
    def name(self) -> str:
        """The scenario's name."""
    @property
    def description(self) -> str:
        """The scenario's one-line description."""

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

def builtin_names() -> list[str]:
    """The built-in scenarios' names."""

def load(name_or_path: str) -> Scenario:
    """A built-in scenario by name, or a scenario file by path."""

def run(scenario: Scenario, friction: str = "slip") -> Run:
    """Runs a scenario in memory with the friction model ``slip`` or ``torque``."""

def tyre_mu(
    model: str,
    slips: npt.NDArray[np.float64],
    preset: str | None = None,
    load: float = ...,
    speed: float = 0.0,
    **params: float,
) -> npt.NDArray[np.float64]:
    """The friction coefficient of a tyre model at every slip, vectorised."""
