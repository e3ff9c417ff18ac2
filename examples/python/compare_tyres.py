"""Which tyre model to trust on the paper's serpentine: three models, one figure.

Runs the closed-loop serpentine on the 10 degree slope (``serpentine-3d``) with the slip
model and three tyre models on every wheel, in parallel, prints a summary line per model
and draws the paths and the wheel-1 slip into ``compare_tyres.png``. On snow the rover
cannot hold the slope: its wheels spin and it never reaches the first waypoint.

    python examples/python/compare_tyres.py [OUT_DIR]
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np

import rover_sim

TYRES: dict[str, dict[str, object]] = {
    "pacejka-paper": {"model": "pacejka-paper"},
    "burckhardt, snow": {"model": "burckhardt", "surface": "snow"},
    "lugre": {"model": "lugre"},
}


def with_tyre(scenario: rover_sim.Scenario, tyre: dict[str, object]) -> rover_sim.Scenario:
    """The scenario with ``tyre`` on every wheel."""
    wheels = len(scenario.get("rover.wheels"))
    for k in range(wheels):
        scenario = scenario.set(f"rover.wheels[{k}].tyre", tyre)
    return scenario


def main() -> int:
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out/python")
    out.mkdir(parents=True, exist_ok=True)
    base = rover_sim.load("serpentine-3d")
    variants = [with_tyre(base, tyre) for tyre in TYRES.values()]
    runs = rover_sim.run_many(variants, friction="slip")

    figure, (paths, slips) = plt.subplots(1, 2, figsize=(11, 5), width_ratios=(1, 1.4))
    print(f"{'tyre':<18} {'waypoints':>9} {'time s':>7} {'energy J':>9} {'max slip':>9}")
    for (label, _), run in zip(TYRES.items(), runs):
        s = run.summary
        ts = run.timeseries
        slip = np.hypot(ts["sx_1"], ts["sy_1"])
        print(
            f"{label:<18} {s['waypoints_reached']:>4}/{s['waypoints_total']:<4} {s['sim_time_s']:>7.2f}"
            f" {s['supply_energy_j']:>9.1f} {float(np.max(slip)):>9.3f}"
        )
        paths.plot(ts["y"], ts["x"], label=label)
        slips.plot(ts["t"], slip, label=label)
    # The mission's region sets the scale: a rover sliding away down the slope leaves it.
    waypoints = base.get("input.waypoints")
    east = [w["y"] for w in waypoints] + [0.0]
    north = [w["x"] for w in waypoints] + [0.0]
    paths.plot(east[:-1], north[:-1], "k+", markersize=10, label="waypoints")
    paths.set_xlim(min(east) - 1.0, max(east) + 1.0)
    paths.set_ylim(min(north) - 1.0, max(north) + 1.0)
    for (label, _), run in zip(TYRES.items(), runs):
        x, y = run.timeseries["x"][-1], run.timeseries["y"][-1]
        if not (min(east) - 1.0 <= y <= max(east) + 1.0 and min(north) - 1.0 <= x <= max(north) + 1.0):
            paths.annotate(f"{label} leaves the plot, ends at east {y:.0f} m, north {x:.0f} m",
                           xy=(0.03, 0.97), xycoords="axes fraction", fontsize=8, va="top")
    paths.set(xlabel="east (m)", ylabel="north (m)", title="paths", aspect="equal")
    slips.set(xlabel="t (s)", ylabel="|slip| of wheel 1", title="slip")
    paths.legend(loc="lower right", fontsize=8)
    figure.tight_layout()
    figure.savefig(out / "compare_tyres.png", dpi=100)
    print(f"wrote {out / 'compare_tyres.png'}")
    # A tyre that cannot climb the slope is a finding, not a failure of the example.
    for (label, _), run in zip(TYRES.items(), runs):
        if not run.summary["completed"]:
            print(f"{label}: did not reach every waypoint ({run.summary['failure']})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
