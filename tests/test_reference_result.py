"""The FMU reproduces its shipped reference result (fmu_src/reference/, written by build_scripts/make_reference.py).

This guards the numerics against unintended change: a deliberate change regenerates the reference
and shows up in review as a diff of the CSV.  Tolerance: 1e-9 of each output's largest magnitude
(the same code and inputs give identical numbers; the margin covers a different BLAS kernel), and
the integer outputs exactly.
"""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from fosusp_fmu.roads import RoadSamples
from fosusp_fmu.suspension import Suspension

REFERENCE = Path(__file__).resolve().parents[1] / "fmu_src" / "reference"


def read_columns(path: Path) -> dict:
    with path.open(newline="") as handle:
        rows = list(csv.reader(handle))
    return {name: np.array([float(r[i]) for r in rows[1:] if r[i] != ""]) for i, name in enumerate(rows[0])}


def test_fmu_reproduces_its_reference_result(session):
    options = dict(line.split(", ") for line in (REFERENCE / "SAFOIBSuspension_ref.opt").read_text().splitlines())
    suspension = Suspension(**{k: float(options[k]) if k != "control" else int(options[k])
                               for k in Suspension().as_dict()})
    inputs = read_columns(REFERENCE / "SAFOIBSuspension_in.csv")
    reference = read_columns(REFERENCE / "SAFOIBSuspension_ref.csv")
    road = RoadSamples(time=inputs["time"], value=inputs["x0_at_time"], midpoint=inputs["x0_held"])
    result = session.run(suspension, road)
    assert np.array_equal(result.time, reference["time"])
    for name, expected in reference.items():
        if name == "time":
            continue
        if name in ("inertance_state", "valve_sliding", "switch_count"):
            assert np.array_equal(result[name], expected), name
        else:
            scale = max(np.max(np.abs(expected)), 1e-300)
            assert np.max(np.abs(result[name] - expected)) <= 1e-9 * scale, name
