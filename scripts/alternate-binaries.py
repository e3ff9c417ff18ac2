#!/usr/bin/env python3
"""Times one command line under several binaries, alternating them round by round, so that
a host whose speed drifts (a shared VM) slows every binary alike; prints the median and the
quartiles of each. Used for the "Writing the time series" figures in docs/performance.md.

    python3 scripts/alternate-binaries.py --rounds 40 \
        "run straight-line --friction slip --out /tmp/alt --quiet --force" \
        OLD/rover target/release/rover
"""
import argparse
import statistics
import subprocess
import time


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--rounds", type=int, default=40, help="rounds, each running every binary once (default 40)")
    parser.add_argument("arguments", help="the command's arguments, as one string")
    parser.add_argument("binaries", nargs="+", help="the binaries to compare")
    options = parser.parse_args()
    if options.rounds < 1:
        parser.error("--rounds must be at least 1")
    times: dict[str, list[float]] = {binary: [] for binary in options.binaries}
    for _ in range(options.rounds):
        for binary in options.binaries:
            start = time.perf_counter()
            subprocess.run([binary, *options.arguments.split()], check=True)
            times[binary].append(time.perf_counter() - start)
    for binary, values in times.items():
        values.sort()
        quartile = len(values) // 4
        print(
            f"{binary}: median {statistics.median(values) * 1e3:.1f} ms "
            f"(quartiles {values[quartile] * 1e3:.1f} to {values[-1 - quartile] * 1e3:.1f}, min {values[0] * 1e3:.1f})"
        )


if __name__ == "__main__":
    main()
