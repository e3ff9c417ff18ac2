"""How much faster than real time the FMU runs the straight line from FMPy: the figure
of docs/performance.md, printed, not asserted (timings belong to benchmarks, not tests).

    python bench_fmu.py straight-line.fmu [repeats]
"""

import sys
import time

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu

TABLE_ONE = [10.0, 6.0, 2.0, 0.0, -2.0, -6.0, -10.0, 0.0]


def main():
    fmu = sys.argv[1]
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    unzipped = extract(fmu)
    description = read_model_description(unzipped)
    steps = np.arange(4001)
    table = np.zeros(len(steps), dtype=[("time", float)] + [(f"V_{k}", float) for k in range(1, 5)])
    table["time"] = steps * 0.01
    for k in range(1, 5):
        table[f"V_{k}"] = np.array(TABLE_ONE)[np.minimum(steps // 500, 7)]
    walls = []
    for _ in range(repeats):
        start = time.perf_counter()
        simulate_fmu(unzipped, model_description=description, stop_time=40.0, output_interval=0.01, input=table,
                     output=["x", "u", "omega_1", "i_1", "fx_1"])
        walls.append(time.perf_counter() - start)
    best, median = min(walls), float(np.median(walls))
    print(f"straight line, 40 s simulated in steps of 0.01 s through FMPy: best {best * 1e3:.0f} ms, "
          f"median {median * 1e3:.0f} ms over {repeats} runs: {40.0 / median:.0f} times faster than real time")


if __name__ == "__main__":
    main()
