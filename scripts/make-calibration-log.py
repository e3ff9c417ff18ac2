#!/usr/bin/env python3
"""Writes data/calibration/straight-line-log.csv: a synthetic drive log for `rover calibrate --log`.

The straight-line scenario (Table I's voltage steps, 40 s) with a rover of known values
(mass 2.6 kg, tyre mu_max 0.7, motor viscous friction 0.012 N m s/rad on every wheel),
run by `rover run`; every fifth control instant (0.05 s) is logged with seeded Gaussian
noise: u (sd 0.005 m/s), omega_1 (sd 0.05 rad/s), i_1 (sd 0.01 A). Usage, from the
repository's root after `cargo build --release`:

    python3 scripts/make-calibration-log.py
"""
import csv, random, re, subprocess, tempfile, pathlib

ROOT = pathlib.Path(__file__).resolve().parent.parent
ROVER = ROOT / "target" / "release" / "rover"
TRUTH = {"mass": 2.6, "mu_max": 0.7, "viscous_friction": 0.012}
NOISE = {"u": 0.005, "omega_1": 0.05, "i_1": 0.01}

text = subprocess.run([ROVER, "show", "straight-line"], check=True, capture_output=True, text=True).stdout
for key, value in TRUTH.items():
    text = re.sub(rf"^{key} = [^ ]+", f"{key} = {value}", text, flags=re.M)
with tempfile.TemporaryDirectory() as tmp:
    scenario = pathlib.Path(tmp) / "truth.toml"
    scenario.write_text(text)
    subprocess.run([ROVER, "run", scenario, "--friction", "slip", "--out", tmp, "--quiet"], check=True)
    rows = list(csv.DictReader(open(pathlib.Path(tmp) / "truth" / "slip" / "timeseries.csv")))
rng = random.Random(20261222)
out = ROOT / "data" / "calibration" / "straight-line-log.csv"
with open(out, "w") as f:
    f.write("# Synthetic drive log made by scripts/make-calibration-log.py (straight-line, mass 2.6 kg,\n")
    f.write("# mu_max 0.7, viscous_friction 0.012; noise sd u 0.005 m/s, omega_1 0.05 rad/s, i_1 0.01 A).\n")
    f.write("t,V_1,V_2,V_3,V_4,u,omega_1,i_1\n")
    for row in rows[::5]:
        cells = [row["t"]] + [row[f"V_{k}"] for k in range(1, 5)]
        cells += [f"{float(row[c]) + rng.gauss(0.0, sd):.6g}" for c, sd in NOISE.items()]
        f.write(",".join(cells) + "\n")
print(f"wrote {out}")
