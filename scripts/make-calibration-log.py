#!/usr/bin/env python3
"""Writes data/calibration/straight-line-log.csv: a synthetic drive log for `rover calibrate --log`.

The straight-line scenario (Table I's voltage steps, 40 s) with a rover of known values
(mass 2.6 kg, tyre mu_max 0.7, motor viscous friction 0.012 N m s/rad on every wheel),
run by `rover run`; every fifth control instant (0.05 s) is logged with seeded Gaussian
noise: u (sd 0.005 m/s), omega_1 (sd 0.05 rad/s), i_1 (sd 0.01 A). Usage, from the
repository's root after `cargo build --release`:

    python3 scripts/make-calibration-log.py
    python3 scripts/make-calibration-log.py --slippery

`--slippery` writes data/calibration/slippery-log.csv instead: the first 15 s of the same
drive with the scenario's own mass and motors but tyres of peak mu_max 0.12 (pacejka-paper,
its other parameters the defaults), on which the wheels spin (slips up to 0.8), for
`rover calibrate --log --compare` (docs/calibration.md).
"""
import csv, random, re, subprocess, sys, tempfile, pathlib

ROOT = pathlib.Path(__file__).resolve().parent.parent
ROVER = ROOT / "target" / "release" / "rover"
TRUTH = {"mass": 2.6, "mu_max": 0.7, "viscous_friction": 0.012}
NAME, DURATION = "straight-line-log.csv", None
HEADER = ("straight-line, mass 2.6 kg,\n# mu_max 0.7, viscous_friction 0.012")
if "--slippery" in sys.argv[1:]:
    TRUTH = {"mu_max": 0.12}
    NAME, DURATION = "slippery-log.csv", 15.0
    HEADER = ("straight-line's first 15 s,\n# pacejka-paper tyres with mu_max 0.12")
NOISE = {"u": 0.005, "omega_1": 0.05, "i_1": 0.01}

text = subprocess.run([ROVER, "show", "straight-line"], check=True, capture_output=True, text=True).stdout
for key, value in TRUTH.items():
    text = re.sub(rf"^{key} = [^ ]+", f"{key} = {value}", text, flags=re.M)
if DURATION is not None:
    text = re.sub(r"^duration = [^ ]+", f"duration = {DURATION}", text, flags=re.M)
with tempfile.TemporaryDirectory() as tmp:
    scenario = pathlib.Path(tmp) / "truth.toml"
    scenario.write_text(text)
    subprocess.run([ROVER, "run", scenario, "--friction", "slip", "--out", tmp, "--quiet"], check=True)
    rows = list(csv.DictReader(open(pathlib.Path(tmp) / "truth" / "slip" / "timeseries.csv")))
rng = random.Random(20261222)
out = ROOT / "data" / "calibration" / NAME
with open(out, "w") as f:
    f.write(f"# Synthetic drive log made by scripts/make-calibration-log.py ({HEADER}; noise sd u 0.005 m/s, omega_1 0.05 rad/s, i_1 0.01 A).\n")
    f.write("t,V_1,V_2,V_3,V_4,u,omega_1,i_1\n")
    for row in rows[::5]:
        cells = [row["t"]] + [row[f"V_{k}"] for k in range(1, 5)]
        cells += [f"{float(row[c]) + rng.gauss(0.0, sd):.6g}" for c, sd in NOISE.items()]
        f.write(",".join(cells) + "\n")
print(f"wrote {out}")
