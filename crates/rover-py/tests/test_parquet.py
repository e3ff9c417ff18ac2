"""The command's Parquet files, read with pyarrow: the same columns and bits as the CSV
files and as the package's own run, with the scenario in the metadata."""

import csv
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import rover_sim

pq = pytest.importorskip("pyarrow.parquet")
ROVER = os.environ.get("ROVER_BIN")
pytestmark = pytest.mark.skipif(not ROVER, reason="set ROVER_BIN to the rover binary")


def rover(*args: str) -> None:
    subprocess.run([ROVER, *args, "--quiet"], check=True)


def test_timeseries_parquet_holds_the_runs_values_bit_for_bit(tmp_path: Path):
    rover("run", "serpentine-2d", "--friction", "slip", "--out", str(tmp_path), "--format", "parquet")
    folder = tmp_path / "serpentine-2d" / "slip"
    assert not (folder / "timeseries.csv").exists()
    table = pq.read_table(folder / "timeseries.parquet")
    run = rover_sim.run(rover_sim.load("serpentine-2d"), friction="slip")
    assert table.column_names == run.columns
    for name in run.columns:
        ours = table.column(name).to_numpy()
        assert ours.dtype == np.float64
        assert np.array_equal(ours.view(np.uint64), run.timeseries[name].view(np.uint64)), name
    metadata = table.schema.metadata
    shown = metadata[b"rover.scenario_toml"].decode()
    assert rover_sim.Scenario.from_toml(shown).to_toml() == rover_sim.load("serpentine-2d").to_toml()
    assert len(metadata[b"rover.scenario_hash"]) == 64
    assert json.loads((folder / "summary.json").read_text()) == run.summary


def test_a_studys_samples_parquet_equals_its_csv(tmp_path: Path):
    shown = subprocess.run([ROVER, "show", "serpentine-mc"], check=True, capture_output=True, text=True).stdout
    study = tmp_path / "study.toml"
    study.write_text(shown.replace("samples = 200", "samples = 6", 1))
    rover("run", str(study), "--friction", "slip", "--out", str(tmp_path), "--format", "parquet")
    folder = tmp_path / "study" / "slip"
    table = pq.read_table(folder / "samples.parquet")
    with open(folder / "samples.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert table.column_names == rows[0]
    assert table.num_rows == 6
    for j, name in enumerate(rows[0]):
        values = table.column(name).to_pylist()
        for value, text in zip(values, (row[j] for row in rows[1:])):
            if isinstance(value, bool):
                assert str(value).lower() == text
            elif isinstance(value, (int, float)):
                assert value == float(text), name
            else:
                assert value == text, name
    assert table.schema.field("completed").type == "bool"
    assert table.schema.field("sample").type == "int64"
